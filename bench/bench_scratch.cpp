// Scratching benchmarks (issues 3 and 12): the issue-12 goal, a 40 mm scratch at 5 kN with its
// indentation, in each step loop; one constant-load scratch of the paper's indenter at 5 kN and
// 21 kN (wall time per scratch and per million steps), in each step loop; and the whole Fig. 10
// study (indentation to 21 kN + 10 loads x 0.4 s) on 1 and 2 threads. Arg reference: 0 = the
// fast loop (run.step_loop = "neighbour_list", the default), 1 = the reference loop.
// Run: build/bench/wearsim_bench --benchmark_filter=scratch
#include <benchmark/benchmark.h>

#include <cstdint>

#include <string>
#include <vector>

#include <wearsim/scene_file.hpp>
#include <wearsim/scratch.hpp>

namespace {

// The shipped Fig. 10 scene with the given loads (scenes/paper_fig10_scratch.toml: 0.4 s at
// 0.2 m/s, dt 1 us, indentation at 2 us), in the fast loop or the reference loop, and further
// overrides.
wearsim::Scene fig10_scene(const std::vector<double>& loads, bool reference = false,
                           std::vector<wearsim::Override> more = {}) {
    std::string list = "[";
    for (double l : loads) list += (list.size() > 1 ? ", " : "") + std::to_string(l);
    more.push_back({"scratch.loads", list + "]"});
    more.push_back({"run.step_loop", reference ? "\"reference\"" : "\"neighbour_list\""});
    return wearsim::load_scene(std::string(WEARSIM_SOURCE_DIR) + "/scenes/paper_fig10_scratch.toml",
                               more);
}

using C = benchmark::Counter;

// Issue 12, part 6: the LAMMPS anchor's scene C (tests/test_scratch.cpp, ScratchAnchor): the
// Fig. 10 scene aimed at the origin sphere, indented to 5 kN (36,885 steps of 2 us), then
// 40 mm at 0.2 m/s (200,000 steps of 1 us), fitted over 10-40 mm; both phases timed.
void BM_scratch_40mm_5kN(benchmark::State& state) {
    const wearsim::Scene scene =
        fig10_scene({5000}, state.range(0) != 0,
                    {{"indentation.aim", "[\"0 mm\", \"0 mm\"]"},
                     {"scratch.duration", "\"0.2 s\""},
                     {"scratch.fit_window", "[\"10 mm\", \"40 mm\"]"}});
    std::int64_t steps = 0;
    double rate = 0, indentation = 0;
    for (auto _ : state) {
        const wearsim::IndentationResult in = wearsim::run_indentation(scene, {5000});
        const wearsim::ScratchResult r = wearsim::run_scratch(scene, in.states[0]);
        benchmark::DoNotOptimize(r);
        steps += in.steps + r.steps;
        rate = r.wear_rate;
        indentation += in.wall_time;
    }
    state.counters["steps"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
    state.counters["indentation_s"] = indentation / static_cast<double>(state.iterations());
    state.counters["time_per_Msteps"] = C(static_cast<double>(steps) / 1e6, C::kIsRate | C::kInvert);
    state.counters["wear_rate_mm3_per_mm"] = rate * 1e6;
}
BENCHMARK(BM_scratch_40mm_5kN)->ArgName("reference")->Arg(0)->Arg(1)
    ->Unit(benchmark::kMillisecond)->UseRealTime();

// One load's scratch from its saved state, 0.4 s of simulated time (400,000 steps).
void BM_scratch_one_load(benchmark::State& state) {
    const double load = static_cast<double>(state.range(0));
    const wearsim::Scene scene = fig10_scene({load}, state.range(1) != 0);
    const wearsim::IndentationResult in = wearsim::run_indentation(scene, {load});
    std::int64_t steps = 0;
    double rate = 0;
    for (auto _ : state) {
        const wearsim::ScratchResult r = wearsim::run_scratch(scene, in.states[0]);
        benchmark::DoNotOptimize(r);
        steps += r.steps;
        rate = r.wear_rate;
    }
    state.counters["time_per_Msteps"] = C(static_cast<double>(steps) / 1e6, C::kIsRate | C::kInvert);
    state.counters["wear_rate_mm3_per_mm"] = rate * 1e6;
}
BENCHMARK(BM_scratch_one_load)->ArgNames({"load", "reference"})
    ->ArgsProduct({{5000, 21000}, {0, 1}})->Unit(benchmark::kSecond)->UseRealTime()
    ->Iterations(1);

// The whole Fig. 10 study: indentation once, every load's scratch concurrently.
void BM_scratch_fig10_study(benchmark::State& state) {
    const wearsim::Scene scene =
        fig10_scene({500, 1000, 1500, 2000, 3000, 5000, 8000, 12000, 16000, 21000},
                    state.range(1) != 0);
    for (auto _ : state) {
        const wearsim::ScratchStudy study =
            wearsim::run_scratch_study(scene, static_cast<int>(state.range(0)));
        benchmark::DoNotOptimize(study);
    }
}
BENCHMARK(BM_scratch_fig10_study)->ArgNames({"threads", "reference"})
    ->ArgsProduct({{1, 2}, {0, 1}})->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
