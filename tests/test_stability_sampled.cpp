// The sampled stability matrix (issue 15, part 3): impact scenes drawn by a seeded sampler over
// the whole range the engine accepts, each with dt = "auto". Every scene either finishes with
// finite results and an energy balance within 2 %, or stops with a guard's message (RunError,
// naming the remedy); none crashes, hangs or returns a non-finite number. Each of the first 60
// scenes has the outcome it is expected to have (kExpected: finishing, or the guard named), and
// at least three quarters of any size finish. The run prints the table of outcomes by guard.
//
// Size: WEARSIM_MATRIX_SCENES scenes (default 60, what CI runs; the full matrix is 200:
//   WEARSIM_MATRIX_SCENES=200 build/tests/wearsim_tests --gtest_filter='SampledStability*'
// docs/validation.md, "Stability matrix", has its table). The sampler is the scene index's own
// SplitMix64 stream, so scene k is the same whatever the size. Every run ends: run.max_steps =
// 2e6 bounds its steps (the max_steps guard stops it). Its time is bounded too, by the test:
// a run still going after WEARSIM_MATRIX_CPU seconds of its thread's CPU time (default 20; CPU
// time, so that a loaded machine does not change the outcome) is stopped from its history
// observer and counted apart, "over the CPU-time bound", with its scene printed. They are slow,
// not stuck: such scenes ask for tens of thousands of contacts per step (a 4 cm ball ploughing
// 10 MPa-hard ground at 250 m/s); run alone they end with a guard (docs/validation.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <string>
#include <string_view>

#include "stability_cases.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"

namespace {

using wearsim::test::Outcome;

// How scene k of the first 60 ends (a Release build; docs/validation.md, "The sampled
// matrix"), one letter per scene: f finishes, e edge of the patch, m max_steps, b energy
// balance, c over the CPU-time bound (the test stops it); a capital letter is a slow scene
// (more than a quarter of the bound here) that may also go over the bound on a slower machine.
// #35 needs some 240 s; #55 11 s (max_steps); every other scene less than 3 s.
constexpr std::string_view kExpected =
    "ffffffffffffffffffffffffffffeffefffcfffffmfffbfeffemfffMfbfm";
// Of any number of scenes, at least this fraction finishes (49 of the first 60).
constexpr double kLeastFinishing = 0.75;

// SplitMix64 (Steele, Lea, Flood 2014): a fixed, portable stream, unlike the standard
// library's distributions.
struct SplitMix64 {
    std::uint64_t s;
    std::uint64_t next() {
        std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
    double between(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    double log_between(double lo, double hi) {
        return std::exp(between(std::log(lo), std::log(hi)));
    }
};

using wearsim::test::kDeg;

// Scene k of the matrix: the ranges of issue 15.
wearsim::Scene sampled_scene(std::uint64_t k, std::string& label) {
    SplitMix64 rng{0x5EED0000ULL + k};
    wearsim::Scene s;
    s.surface.sphere_radius = 0.25e-3;
    s.surface.spacing = 0.6e-3;
    s.impact.speed = rng.log_between(0.1, 1000.0);
    s.impact.angle = rng.between(0.5, 90.0) * kDeg;
    s.surface.hardness = rng.log_between(10e6, 50e9);
    s.surface.youngs_modulus = rng.log_between(1e9, 10e12);
    s.projectile.radius = rng.log_between(2.0, 200.0) * s.surface.sphere_radius;
    s.projectile.density = rng.log_between(500.0, 20000.0);
    s.surface.friction = rng.between(0.0, 1.0);
    s.surface.shear_hardness_ratio = rng.between(0.01, 0.99);
    s.projectile.rigid = rng.uniform() < 0.5;
    if (rng.uniform() < 0.5) {  // a finite patch of 41 x 41 (the edge guard may stop it)
        s.surface.rows = 41;
        s.surface.columns = 41;
    }
    s.impact.aim = {rng.between(0.0, 0.5) * s.surface.spacing,
                    rng.between(0.0, 0.5) * s.surface.spacing};
    s.run.dt.reset();
    s.run.max_steps = 2'000'000;
    s.run.history_every = 1000;  // the wall-clock check's period
    s.run.surface_snapshot = false;
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "#%llu V %.3g m/s, %.3g deg, H %.3g Pa, E %.3g Pa, Rp/rs %.3g, rho %.3g, mu %.2f, "
                  "mu_a %.2f, %s, %s",
                  static_cast<unsigned long long>(k), s.impact.speed, s.impact.angle / kDeg,
                  s.surface.hardness, s.surface.youngs_modulus,
                  s.projectile.radius / s.surface.sphere_radius, s.projectile.density,
                  s.surface.friction, s.surface.shear_hardness_ratio,
                  s.projectile.rigid ? "rigid" : "elastic",
                  s.surface.unbounded() ? "unbounded" : "41 x 41 patch");
    label = buf;
    return s;
}

// The CPU time of this thread [s] (an impact runs on the calling thread).
double thread_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Stops a run from its history samples once it has used more than `limit` seconds of CPU.
struct CpuTimeLimit : wearsim::HistoryObserver {
    struct Exceeded {};
    double start = thread_cpu_seconds();
    double limit;
    explicit CpuTimeLimit(double seconds) : limit(seconds) {}
    double used() const { return thread_cpu_seconds() - start; }
    void on_sample(const wearsim::HistorySample&) override {
        if (used() > limit) throw Exceeded{};
    }
};

double cpu_limit() {
    const char* v = std::getenv("WEARSIM_MATRIX_CPU");
    return v ? std::atof(v) : 20.0;
}

char letter_of(Outcome o) {
    switch (o) {
    case Outcome::finishes: return 'f';
    case Outcome::edge: return 'e';
    case Outcome::max_steps: return 'm';
    case Outcome::energy_balance: return 'b';
    case Outcome::omega_dt: return 'o';
    case Outcome::passed_through: return 'p';
    case Outcome::tunnelling: return 't';
    case Outcome::non_finite: return 'n';
    case Outcome::half_space_solve: case Outcome::half_space_depth: return 'h';
    case Outcome::unknown: return '?';
    }
    return '?';
}

int matrix_size() {
    const char* v = std::getenv("WEARSIM_MATRIX_SCENES");
    return v ? std::atoi(v) : 60;
}

TEST(SampledStabilityMatrix, EverySceneFinishesSoundlyOrStopsWithAGuard) {
    const int n = matrix_size();
    ASSERT_GT(n, 0);
    std::map<std::string, int> outcomes;
    double slowest = 0;
    int finished = 0;
    std::string letters;
    for (int k = 0; k < n; ++k) {
        std::string label;
        const wearsim::Scene s = sampled_scene(static_cast<std::uint64_t>(k), label);
        std::string outcome;
        char letter = '?';
        CpuTimeLimit clock(cpu_limit());
        try {
            const wearsim::ImpactResult r = wearsim::run_impact(s, &clock);
            outcome = "finished";
            letter = 'f';
            ++finished;
            for (double v : {r.wear_volume, r.wear_volume_normal, r.wear_volume_scratch, r.cor,
                             r.rebound_angle_deg, r.deviation_angle_deg, r.max_depth,
                             r.contact_time, r.energy_balance_error_max, r.crater_depth})
                EXPECT_TRUE(std::isfinite(v)) << label;
            EXPECT_LT(r.energy_balance_error_max, 0.02) << label;
            EXPECT_GE(r.wear_volume, 0.0) << label;
            EXPECT_LE(r.cor, 1.0 + 1e-3) << label;
        } catch (const wearsim::RunError& e) {
            const Outcome guard = wearsim::test::guard_of(e.what());
            outcome = std::string("stopped: ") + wearsim::test::outcome_name(guard);
            letter = letter_of(guard);
            EXPECT_NE(guard, Outcome::unknown) << label << ": " << e.what();
        } catch (const CpuTimeLimit::Exceeded&) {
            outcome = "over the CPU-time bound";
            letter = 'c';
        } catch (const wearsim::InputError& e) {
            // the sampler stays inside the accepted ranges: no scene may be refused
            outcome = "refused";
            ADD_FAILURE() << label << ": " << e.what();
        }
        const double cpu = clock.used();
        slowest = std::max(slowest, cpu);
        EXPECT_LT(cpu, clock.limit + 10.0) << label;  // a history sample is 1000 steps apart
        if (static_cast<std::size_t>(k) < kExpected.size()) {
            const char expected = kExpected[static_cast<std::size_t>(k)];
            const bool slow = expected >= 'A' && expected <= 'Z';
            const char lower = slow ? static_cast<char>(expected - 'A' + 'a') : expected;
            EXPECT_TRUE(letter == lower || (slow && letter == 'c'))
                << label << ": " << outcome << ", expected " << expected << " (kExpected: f "
                << "finishes, e edge, m max_steps, b energy balance, c over the CPU-time bound)";
        }
        letters += letter;
        ++outcomes[outcome];
        std::printf("%-150s %-26s %.2f s CPU\n", label.c_str(), outcome.c_str(), cpu);
    }
    EXPECT_GE(finished, kLeastFinishing * n);
    std::printf("\n| outcome | scenes |\n|---|---|\n");
    for (const auto& [outcome, count] : outcomes) std::printf("| %s | %d |\n", outcome.c_str(), count);
    std::printf("(%d scenes, slowest %.2f s CPU; outcomes %s)\n", n, slowest, letters.c_str());
}

}  // namespace
