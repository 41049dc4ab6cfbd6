// Sweep throughput (issue 4): the Fig. 5 scene (45 deg, 35 m/s) at 256 aim points, through
// run_sweep (scene parsing, the impacts, results.csv and points.csv), on 1 and 2 threads.
// Counter impacts_per_s; the speedup is the ratio of the two rows.
// Run: build/bench/wearsim_bench --benchmark_filter=sweep
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include <wearsim/sweep.hpp>

namespace {

void BM_sweep_fig5(benchmark::State& state) {
    namespace fs = std::filesystem;
    const wearsim::SweepPlan plan(fs::path(WEARSIM_SOURCE_DIR) / "scenes" / "paper_fig5_oblique.toml",
                                  {}, {}, /*aims=*/256);
    const fs::path dir = fs::temp_directory_path() / ("wearsim_bench_sweep_" + std::to_string(::getpid()));
    wearsim::SweepOptions options;
    options.out = dir;
    options.threads = static_cast<int>(state.range(0));
    std::size_t impacts = 0;
    for (auto _ : state) {
        fs::remove_all(dir);  // a fresh sweep, not a resumed one (two files: negligible)
        const wearsim::SweepSummary s = wearsim::run_sweep(plan, options);
        impacts += s.progress.ran;
        if (s.progress.failed != 0) state.SkipWithError("a case failed");
    }
    fs::remove_all(dir);
    using C = benchmark::Counter;
    state.counters["impacts_per_s"] = C(static_cast<double>(impacts), C::kIsRate);
    state.counters["threads"] = static_cast<double>(options.threads);
}
BENCHMARK(BM_sweep_fig5)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
