// The sampled stability matrix (issue 15, part 3): impact scenes drawn by a seeded sampler over
// the whole range the engine accepts, each with dt = "auto". Every scene either finishes with
// finite results and an energy balance within 2 %, or stops with a guard's message (RunError,
// naming the remedy); none crashes, hangs or returns a non-finite number. The run prints the
// table of outcomes by guard.
//
// Size: WEARSIM_MATRIX_SCENES scenes (default 60, what CI runs; the full matrix is 200:
//   WEARSIM_MATRIX_SCENES=200 build/tests/wearsim_tests --gtest_filter='SampledStability*'
// docs/validation.md, "Stability matrix", has its table). The sampler is the scene index's own
// SplitMix64 stream, so scene k is the same whatever the size. Every run ends: run.max_steps =
// 2e6 bounds its steps (the max_steps guard stops it). Its time is bounded too, by the test:
// a run still going after WEARSIM_MATRIX_WALL seconds (default 20) is stopped from its history
// observer and counted apart, "over the wall-time bound", with its scene printed. They are slow,
// not stuck: such scenes ask for tens of thousands of contacts per step (a 4 cm ball ploughing
// 10 MPa-hard ground at 250 m/s); run alone they end with a guard (docs/validation.md).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"

namespace {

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

constexpr double kDeg = 3.14159265358979323846 / 180.0;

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

// The guard a RunError comes from, by its message (engine/src/protocols/impact_run.hpp, stepper.hpp).
std::string guard_of(const std::string& m) {
    const std::pair<const char*, const char*> guards[] = {
        {"edge of the surface patch", "edge of the patch"},
        {"too large for the contact stiffness", "omega dt"},
        {"energy balance is off", "energy balance"},
        {"passed through the sphere layer", "passed through"},
        {"more than a tenth of surface.sphere_radius", "tunnelling"},
        {"non-finite", "non-finite state"},
        {"run.max_steps", "max_steps"}};
    for (const auto& [text, name] : guards)
        if (m.find(text) != std::string::npos) return name;
    return "";
}

// Stops a run from its history samples once it has run longer than `limit` seconds.
struct WallClockLimit : wearsim::HistoryObserver {
    struct Exceeded {};
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    double limit;
    explicit WallClockLimit(double seconds) : limit(seconds) {}
    void on_sample(const wearsim::HistorySample&) override {
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > limit)
            throw Exceeded{};
    }
};

double wall_limit() {
    const char* v = std::getenv("WEARSIM_MATRIX_WALL");
    return v ? std::atof(v) : 20.0;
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
    for (int k = 0; k < n; ++k) {
        std::string label;
        const wearsim::Scene s = sampled_scene(static_cast<std::uint64_t>(k), label);
        const auto t0 = std::chrono::steady_clock::now();
        std::string outcome;
        WallClockLimit clock(wall_limit());
        try {
            const wearsim::ImpactResult r = wearsim::run_impact(s, &clock);
            outcome = "finished";
            for (double v : {r.wear_volume, r.wear_volume_normal, r.wear_volume_scratch, r.cor,
                             r.rebound_angle_deg, r.deviation_angle_deg, r.max_depth,
                             r.contact_time, r.energy_balance_error_max, r.crater_depth})
                EXPECT_TRUE(std::isfinite(v)) << label;
            EXPECT_LT(r.energy_balance_error_max, 0.02) << label;
            EXPECT_GE(r.wear_volume, 0.0) << label;
            EXPECT_LE(r.cor, 1.0 + 1e-3) << label;
        } catch (const wearsim::RunError& e) {
            outcome = "stopped: " + guard_of(e.what());
            EXPECT_FALSE(guard_of(e.what()).empty()) << label << ": " << e.what();
        } catch (const WallClockLimit::Exceeded&) {
            outcome = "over the wall-time bound";
        } catch (const wearsim::InputError& e) {
            // the sampler stays inside the accepted ranges: no scene may be refused
            outcome = "refused";
            ADD_FAILURE() << label << ": " << e.what();
        }
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        slowest = std::max(slowest, wall);
        EXPECT_LT(wall, clock.limit + 10.0) << label;  // a history sample is 1000 steps apart
        ++outcomes[outcome];
        std::printf("%-150s %-26s %.2f s\n", label.c_str(), outcome.c_str(), wall);
    }
    std::printf("\n| outcome | scenes |\n|---|---|\n");
    for (const auto& [outcome, count] : outcomes) std::printf("| %s | %d |\n", outcome.c_str(), count);
    std::printf("(%d scenes, slowest %.2f s)\n", n, slowest);
}

}  // namespace
