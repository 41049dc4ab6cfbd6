// A whole impact: the paper's Fig. 5 oblique scene (Capozza et al. 2022), built in code.
// Counters: steps per impact, time per step, impacts per second (wall clock: UseRealTime).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <numbers>

#include <wearsim/impact.hpp>
#include <wearsim/results.hpp>
#include <wearsim/scene.hpp>

namespace {

wearsim::Scene fig5_scene() {
    wearsim::Scene s;
    s.surface.sphere_radius = 0.25e-3;
    s.surface.spacing = 0.6e-3;
    s.surface.rows = 179;
    s.surface.columns = 28;
    s.surface.hardness = 6.6e9;
    s.surface.youngs_modulus = 200e9;
    s.surface.poisson_ratio = 0.3;
    s.surface.friction = 0.5;
    s.surface.shear_hardness_ratio = 0.25;
    s.projectile.radius = 3e-3;
    s.projectile.density = 2500.0;
    s.impact.speed = 35.0;
    s.impact.angle = 45.0 * std::numbers::pi / 180.0;
    s.run.dt = 1e-8;
    s.run.history_every = 1'000'000;  // no observer is given anyway
    return s;
}

void BM_impact_fig5(benchmark::State& state) {
    const wearsim::Scene scene = fig5_scene();
    std::int64_t steps = 0;
    double wear = 0.0, cor = 0.0;
    for (auto _ : state) {
        const wearsim::ImpactResult r = wearsim::run_impact(scene);
        // The const overload: benchmark 1.7's non-const DoNotOptimize("+m,r") can hand a double
        // through a general-purpose register under GCC and corrupt it.
        benchmark::DoNotOptimize(r);
        steps += r.steps;
        wear = r.wear_volume;
        cor = r.cor;
    }
    using C = benchmark::Counter;
    const auto total = static_cast<double>(steps);
    state.counters["steps_per_impact"] = C(total, C::kAvgIterations);
    // Inverted rate: wall seconds per step, printed with an SI prefix ("2.7us"; JSON: seconds).
    state.counters["time_per_step"] = C(total, C::kIsRate | C::kInvert);
    state.counters["steps_per_s"] = C(total, C::kIsRate);
    state.counters["impacts_per_s"] = C(static_cast<double>(state.iterations()), C::kIsRate);
    state.counters["wear_volume_mm3"] = wear * 1e9;
    state.counters["cor"] = cor;
}
BENCHMARK(BM_impact_fig5)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
