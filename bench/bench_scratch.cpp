// Scratching benchmarks (issue 3): one constant-load scratch of the paper's indenter at 5 kN
// and 21 kN (wall time per scratch and per million steps), and the whole Fig. 10 study
// (indentation to 21 kN + 10 loads x 0.4 s) on 1 and 2 threads.
// Run: build/bench/wearsim_bench --benchmark_filter=scratch
#include <benchmark/benchmark.h>

#include <cstdint>

#include <string>
#include <vector>

#include <wearsim/scene_file.hpp>
#include <wearsim/scratch.hpp>

namespace {

// The shipped Fig. 10 scene with the given loads (scenes/paper_fig10_scratch.toml: 0.4 s at
// 0.2 m/s, dt 1 us, indentation at 2 us).
wearsim::Scene fig10_scene(const std::vector<double>& loads) {
    std::string list = "[";
    for (double l : loads) list += (list.size() > 1 ? ", " : "") + std::to_string(l);
    return wearsim::load_scene(std::string(WEARSIM_SOURCE_DIR) + "/scenes/paper_fig10_scratch.toml",
                               {{"scratch.loads", list + "]"}});
}

// One load's scratch from its saved state, 0.4 s of simulated time (400,000 steps).
void BM_scratch_one_load(benchmark::State& state) {
    const double load = static_cast<double>(state.range(0));
    const wearsim::Scene scene = fig10_scene({load});
    const wearsim::IndentationResult in = wearsim::run_indentation(scene, {load});
    std::int64_t steps = 0;
    double rate = 0;
    for (auto _ : state) {
        const wearsim::ScratchResult r = wearsim::run_scratch(scene, in.states[0]);
        benchmark::DoNotOptimize(r);
        steps += r.steps;
        rate = r.wear_rate;
    }
    using C = benchmark::Counter;
    state.counters["time_per_Msteps"] = C(static_cast<double>(steps) / 1e6, C::kIsRate | C::kInvert);
    state.counters["wear_rate_mm3_per_mm"] = rate * 1e6;
}
BENCHMARK(BM_scratch_one_load)->Arg(5000)->Arg(21000)->Unit(benchmark::kSecond)->UseRealTime()
    ->Iterations(1);

// The whole Fig. 10 study: indentation once, every load's scratch concurrently.
void BM_scratch_fig10_study(benchmark::State& state) {
    const wearsim::Scene scene =
        fig10_scene({500, 1000, 1500, 2000, 3000, 5000, 8000, 12000, 16000, 21000});
    for (auto _ : state) {
        const wearsim::ScratchStudy study =
            wearsim::run_scratch_study(scene, static_cast<int>(state.range(0)));
        benchmark::DoNotOptimize(study);
    }
}
BENCHMARK(BM_scratch_fig10_study)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()
    ->Iterations(1);

}  // namespace
