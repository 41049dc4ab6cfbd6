// A stream's impacts on a lattice that resolves the crater (docs/streams.md, "Speed"): Fig. 5's
// stream (scenes/stream_fig5.toml: a 3 mm glass ball at 35 +- 1 m/s, 45 +- 2 deg on hard steel,
// aims over 4 mm x 4 mm, unbounded lattice) at r_s = 12.5 um, d = 30 um, 4 impacts per
// iteration on a fresh surface (the first crater and three that land on or beside it). Args:
// adaptive 0 = run.dt "auto", 1 = "adaptive"; threads 1 or 2 (over 4 mm every footprint meets
// every other: the impacts run one after the other whatever the threads, and 2 threads must
// cost what 1 does). Counters: time and steps per impact.
//   build/bench/wearsim_bench --benchmark_filter=BM_stream_fine --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <array>
#include <numbers>

#include <wearsim/stream.hpp>

#include "bench_scenes.hpp"

namespace {

wearsim::Scene fine_stream(bool adaptive) {
    wearsim::Scene s = wearsim::bench::on_unbounded_lattice(wearsim::bench::fig5_scene(), 12.5e-6, 30e-6);
    s.run.dt_adaptive = adaptive;
    s.impact = {};
    wearsim::StreamSpec st;
    st.impacts = 4;
    st.area = std::array<double, 2>{4e-3, 4e-3};
    st.speed = 35.0;
    st.speed_sd = 1.0;
    st.angle = 45.0 * std::numbers::pi / 180.0;
    st.angle_sd = 2.0 * std::numbers::pi / 180.0;
    st.seed = 1;
    s.stream = st;
    return s;
}

void BM_stream_fine(benchmark::State& state) {
    const wearsim::Scene s = fine_stream(state.range(0) == 1);
    wearsim::StreamOptions o;
    o.threads = static_cast<int>(state.range(1));
    std::int64_t impacts = 0, steps = 0;
    for (auto _ : state) {
        const wearsim::StreamResult r = wearsim::run_stream(s, o);
        benchmark::DoNotOptimize(r.summary.wear_volume);
        impacts += r.summary.impacts;
        steps += r.summary.steps;
    }
    using C = benchmark::Counter;
    state.counters["time_per_impact"] = C(static_cast<double>(impacts), C::kIsRate | C::kInvert);
    state.counters["steps_per_impact"] =
        static_cast<double>(steps) / static_cast<double>(impacts > 0 ? impacts : 1);
}
BENCHMARK(BM_stream_fine)->ArgNames({"adaptive", "threads"})->ArgsProduct({{0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
