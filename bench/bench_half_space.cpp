// The elastic half-space (surface.elasticity = "half_space"; engine/src/lattice/half_space.hpp): the
// cost of one step's contact problem against the contact count, and a whole Fig. 5 impact with
// and without the half-space (issue 13's goal: at r_s = 31 um at most 20x the impact without).
//   build/bench/wearsim_bench --benchmark_filter=half_space --benchmark_repetitions=3
//
// BM_half_space_solve/N/fft: the sites under a paraboloid (R = 1 cm) pressed into the lattice
// (d = 20 um) to the depth at which Hertz's contact holds about N of them, the contact problem
// solved from the loads of a press 1 % shallower (a step's warm start), by the dense matrix
// (fft = 0, its build included) or by FFT (1); counters: contacts, solver iterations, time per
// contact.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include <wearsim/impact.hpp>
#include <wearsim/scene.hpp>

#include "bench_scenes.hpp"
#include "lattice/half_space.hpp"
#include "wearsim/kernels/wear.hpp"

namespace {

struct Contacts {
    std::vector<std::int64_t> rows, sites;
    std::vector<double> h, h_before, cap;
    double depth = 0;
};

// About n sites within the contact of a paraboloid of R = 1 cm on the lattice of spacing d.
Contacts press(int n, double d) {
    const double R = 0.01, a = d * std::sqrt(n * std::sqrt(3.0) / 2 / std::numbers::pi);
    const double D = a * a / R;
    const auto g = wearsim::LatticeGeometry::of_spacing(d);
    Contacts c;
    c.depth = D;
    const auto reach = static_cast<std::int64_t>(std::ceil(a / g.row_pitch)) + 1;
    // H = 20 GPa, above Hertz's p0 (<= 7 GPa here): an elastic contact, the solver's work
    const double cap = wearsim::kernels::lattice_area_per_sphere(d) * 20e9;
    for (std::int64_t I = -reach; I <= reach; ++I)
        for (std::int64_t J = -reach - 1; J <= reach + 1; ++J) {
            const double x = g.x(I), y = g.y(I, J), s2 = x * x + y * y;
            if (s2 >= a * a) continue;
            c.rows.push_back(I);
            c.sites.push_back(J);
            c.h.push_back(D - s2 / (2 * R));
            c.h_before.push_back(0.99 * D - s2 / (2 * R));
            c.cap.push_back(cap);
        }
    return c;
}

void BM_half_space_solve(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    const bool fft = state.range(1) != 0;
    const double d = 20e-6;
    const Contacts c = press(n, d);
    wearsim::InfluenceTable table(d, 110e9);
    wearsim::FftConvolver convolver(table);
    const auto solve = [&](const std::vector<double>& h, const std::vector<double>& start) {
        if (fft) {
            const wearsim::FftContactSetInfluence g(convolver, c.rows, c.sites);
            return wearsim::solve_contact(g, h, c.cap, 1e-9 * c.depth, start);
        }
        const wearsim::ContactSetInfluence g(table, c.rows, c.sites);
        return wearsim::solve_contact(g, h, c.cap, 1e-9 * c.depth, start);
    };
    const std::vector<double> start = solve(c.h_before, {}).load;
    int iterations = 0;
    for (auto _ : state) {
        const wearsim::ContactSolution s = solve(c.h, start);
        iterations = s.iterations;
        benchmark::DoNotOptimize(s.load.data());
    }
    state.counters["contacts"] = static_cast<double>(c.rows.size());
    state.counters["iterations"] = iterations;
    state.counters["per_contact"] = benchmark::Counter(
        static_cast<double>(c.rows.size()), benchmark::Counter::kIsIterationInvariantRate |
                                               benchmark::Counter::kInvert);
}
BENCHMARK(BM_half_space_solve)
    ->ArgNames({"contacts", "fft"})
    ->ArgsProduct({{100, 300, 1000, 3000, 10000}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

// Fig. 5 (R_p = 3 mm, 35 m/s, 45 deg) on the unbounded lattice at r_s = 31.25 um, d = 75 um,
// dt = "auto": Arg 0 the paper's surface, 1 the half-space.
void BM_half_space_fig5(benchmark::State& state) {
    wearsim::Scene s = wearsim::bench::on_unbounded_lattice(wearsim::bench::fig5_scene(), 31.25e-6, 75e-6);
    if (state.range(0)) s.model.elasticity = wearsim::SurfaceElasticity::half_space;
    wearsim::Workspace workspace;
    wearsim::ImpactResult r = wearsim::run_impact(s, workspace);
    for (auto _ : state) {
        r = wearsim::run_impact(s, workspace);
        benchmark::DoNotOptimize(r.wear_volume);
    }
    state.counters["steps"] = static_cast<double>(r.steps);
    state.counters["max_contacts"] = r.max_contacts;
}
BENCHMARK(BM_half_space_fig5)->ArgName("half_space")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
