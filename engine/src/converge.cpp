// Error against run time: engine/include/wearsim/converge.hpp.
#include "wearsim/converge.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>

#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/sweep.hpp"

namespace wearsim {
namespace {

// One rung: the scene at every aim point (in parallel, one Workspace per thread), averaged in
// aim order so that the result does not depend on the thread count.
ConvergeRung run_rung(const Scene& scene, const ConvergeOptions& o, const std::string& ladder,
                      int level) {
    ConvergeRung rung;
    rung.ladder = ladder;
    rung.level = level;
    rung.dt = time_step(scene);
    rung.sphere_radius = scene.surface.sphere_radius;
    rung.spacing = scene.surface.spacing;
    rung.rows = scene.surface.rows;
    rung.columns = scene.surface.columns;
    rung.aims = o.aims > 0 ? o.aims : 1;
    std::vector<ImpactResult> results(static_cast<std::size_t>(rung.aims));
    std::vector<std::string> errors(results.size());
    tbb::enumerable_thread_specific<Workspace> workspaces;
    tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(std::size_t{0}, results.size(), [&](std::size_t k) {
            Scene s = scene;
            if (o.aims > 0) s.impact.aim = aim_point(o.seed, k, s.surface.spacing);
            try {
                results[k] = run_impact(s, workspaces.local());
            } catch (const std::exception& e) {
                errors[k] = e.what();
            }
        });
    });
    for (const std::string& e : errors)
        if (!e.empty()) {
            rung.status = e;
            return rung;
        }
    const double n = static_cast<double>(results.size());
    double sum2 = 0, steps = 0;
    for (const ImpactResult& r : results) {
        rung.wear_volume += r.wear_volume / n;
        rung.cor += r.cor / n;
        rung.rebound_angle_deg += r.rebound_angle_deg / n;
        rung.energy_balance_error += r.energy_balance_error_max / n;
        rung.wall_time += r.wall_time;
        steps += static_cast<double>(r.steps) / n;
    }
    for (const ImpactResult& r : results) sum2 += (r.wear_volume - rung.wear_volume) * (r.wear_volume - rung.wear_volume);
    rung.wear_volume_se = n > 1 ? std::sqrt(sum2 / (n - 1) / n) : 0.0;
    rung.steps = static_cast<std::int64_t>(std::llround(steps));
    return rung;
}

double relative(double x, double ref) {
    return ref != 0 ? std::abs(x / ref - 1.0) : std::abs(x);
}

// Observed order and Richardson limit from the three finest rungs, refined by `ratio` each:
// p = log(|X1 - X2| / |X2 - X3|) / log(ratio), X = X3 + (X3 - X2)/(ratio^p - 1). Kept only for
// a monotone sequence with 0.3 < p < 4, else the finest rung is the reference.
void finish(ConvergeLadder& l, double ratio) {
    std::vector<const ConvergeRung*> ok;
    for (const ConvergeRung& r : l.rungs)
        if (r.status == "ok") ok.push_back(&r);
    if (ok.empty()) return;
    const ConvergeRung& finest = *ok.back();
    l.reference_wear_volume = finest.wear_volume;
    if (ok.size() >= 3) {
        const double x1 = ok[ok.size() - 3]->wear_volume, x2 = ok[ok.size() - 2]->wear_volume,
                     x3 = finest.wear_volume;
        const double d12 = x1 - x2, d23 = x2 - x3;
        if (d12 != 0 && d23 != 0 && (d12 > 0) == (d23 > 0)) {
            const double p = std::log(std::abs(d12 / d23)) / std::log(ratio);
            if (p > 0.3 && p < 4) {
                l.observed_order = p;
                l.reference_wear_volume = x3 + (x3 - x2) / (std::pow(ratio, p) - 1.0);
                l.richardson = true;
            }
        }
    }
    for (ConvergeRung& r : l.rungs) {
        if (r.status != "ok") continue;
        r.error_wear_volume = relative(r.wear_volume, l.reference_wear_volume);
        if (&r != &finest) {
            r.error_cor = relative(r.cor, finest.cor);
            r.error_rebound_angle = relative(r.rebound_angle_deg, finest.rebound_angle_deg);
        }
    }
}

}  // namespace

ConvergeStudy run_convergence(const Scene& scene, const ConvergeOptions& o) {
    validate(scene);
    if (scene.is_scratch())
        throw InputError("scratch", "", "an impact scene: converge runs impacts");
    if (o.dt_levels < 0 || o.dt_levels > 12)
        throw InputError("--dt-levels", std::to_string(o.dt_levels), "0 to 12 rungs");
    if (o.resolution_levels < 0 || o.resolution_levels > 6)
        throw InputError("--resolution-levels", std::to_string(o.resolution_levels), "0 to 6 rungs");
    if (o.aims < 0) throw InputError("--aims", std::to_string(o.aims), "a number >= 0");
    ConvergeStudy study;
    const double dt0 = time_step(scene);
    for (int k = 0; k < o.dt_levels; ++k) {
        Scene s = scene;
        s.run.dt = dt0 / std::ldexp(1.0, k);
        study.dt.rungs.push_back(run_rung(s, o, "dt", k));
    }
    finish(study.dt, 2.0);
    // r_s and d scaled by 2^(-k/2); the patch keeps its size, so rows and columns grow. With a
    // given dt it is kept; with dt = "auto" each rung takes its own.
    for (int k = 0; k < o.resolution_levels; ++k) {
        Scene s = scene;
        const double f = std::pow(2.0, -0.5 * k);
        s.surface.sphere_radius *= f;
        s.surface.spacing *= f;
        s.surface.rows = static_cast<int>(std::lround(scene.surface.rows / f));
        s.surface.columns = static_cast<int>(std::lround(scene.surface.columns / f));
        study.resolution.rungs.push_back(run_rung(s, o, "resolution", k));
    }
    finish(study.resolution, std::sqrt(2.0));
    return study;
}

}  // namespace wearsim
