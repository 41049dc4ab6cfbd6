// Error against run time: engine/include/wearsim/converge.hpp.
#include "wearsim/converge.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <stdexcept>

#include "model/richardson.hpp"
#include "util/text.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/scratch.hpp"
#include "wearsim/sweep.hpp"

namespace wearsim {
namespace {

// A rung's identity: its ladder and level, and the scene's step and lattice.
ConvergeRung rung_of(const Scene& scene, const std::string& ladder, int level) {
    ConvergeRung rung;
    rung.ladder = ladder;
    rung.level = level;
    rung.dt = time_step(scene);
    rung.sphere_radius = scene.surface.sphere_radius;
    rung.spacing = scene.surface.spacing;
    rung.rows = scene.surface.rows;
    rung.columns = scene.surface.columns;
    return rung;
}

// One rung: the scene at every aim point (in parallel, one Workspace per thread), averaged in
// aim order so that the result does not depend on the thread count.
ConvergeRung run_rung(const Scene& scene, const ConvergeOptions& o, const std::string& ladder,
                      int level) {
    ConvergeRung rung = rung_of(scene, ladder, level);
    rung.aims = o.aims > 0 ? o.aims : 1;
    std::vector<ImpactResult> results(static_cast<std::size_t>(rung.aims));
    std::vector<std::string> errors(results.size());
    tbb::enumerable_thread_specific<Workspace> workspaces;
    tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(std::size_t{0}, results.size(), [&](std::size_t k) {
            Scene s = scene;
            s.run.surface_snapshot = false;  // only the scalars are compared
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
    rung.cor = rung.rebound_angle_deg = 0;
    rung.wear_volume_normal = rung.wear_volume_scratch = 0;
    rung.deviation_angle_deg = rung.estimated_error = 0;
    for (const ImpactResult& r : results) {
        rung.wear_volume += r.wear_volume / n;
        rung.wear_volume_normal += r.wear_volume_normal / n;
        rung.wear_volume_scratch += r.wear_volume_scratch / n;
        rung.cor += r.cor / n;
        rung.rebound_angle_deg += r.rebound_angle_deg / n;
        rung.deviation_angle_deg += r.deviation_angle_deg / n;
        rung.estimated_error += r.resolution.estimated_error / n;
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

// One rung of a scratch scene: one indentation and every load's scratch (as run_scratch_study,
// without the H_l fit), a rung per load.
std::vector<ConvergeRung> run_scratch_rung(const Scene& scene, const ConvergeOptions& o,
                                           const std::string& ladder, int level) {
    std::vector<ConvergeRung> rungs;
    for (double load : scene.scratch->loads) {
        rungs.push_back(rung_of(scene, ladder, level));
        rungs.back().load = load;
    }
    // One indentation, then each load's scratch; a load that stops (a guard) does not stop
    // the others.
    IndentationResult indentation;
    try {
        indentation = run_indentation(scene, scene.scratch->loads);
    } catch (const std::exception& e) {
        for (ConvergeRung& rung : rungs) rung.status = e.what();
        return rungs;
    }
    tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(std::size_t{0}, rungs.size(), [&](std::size_t k) {
            ConvergeRung& rung = rungs[k];
            try {
                const ScratchResult r = run_scratch(scene, indentation.states[k]);
                rung.wall_time = indentation.wall_time + r.wall_time;
                rung.steps = r.steps;
                rung.wear_volume = r.wear_volume_added;
                rung.wear_rate = r.wear_rate;
                rung.lateral_force = r.mean_lateral_force;
                rung.depth = r.steady_depth;
                rung.energy_balance_error = r.energy_balance_error;
            } catch (const std::exception& e) {
                rung.status = e.what();
            }
        });
    });
    return rungs;
}

// The reference of one quantity along a ladder: the observed order and Richardson limit from
// the three finest rungs, refined by `ratio` each (detail::richardson3, model/richardson.hpp:
// kept only for a monotone sequence with 0.3 < p < 4), else the finest rung is the reference. Every rung's error is relative to it.
struct Reference {
    double value = 0, order = std::numeric_limits<double>::quiet_NaN();
    bool richardson = false;
};
Reference reference_of(ConvergeLadder& l, double ratio, double ConvergeRung::*value,
                       double ConvergeRung::*error, const char* name, bool absolute = false) {
    std::vector<const ConvergeRung*> ok;
    for (const ConvergeRung& r : l.rungs)
        if (r.status == "ok" && std::isfinite(r.*value)) ok.push_back(&r);
    Reference ref;
    if (ok.empty()) return ref;
    ref.value = ok.back()->*value;
    if (ok.size() >= 3) {
        const detail::Richardson r = detail::richardson3(
            ok[ok.size() - 3]->*value, ok[ok.size() - 2]->*value, ref.value, ratio);
        if (r.ok) {
            ref.order = r.order;
            ref.value = r.value;
            ref.richardson = true;
        }
    }
    for (ConvergeRung& r : l.rungs)
        if (r.status == "ok" && std::isfinite(r.*value))
            r.*error = absolute ? std::abs(r.*value - ref.value) : relative(r.*value, ref.value);
    l.limits.push_back({name, ref.value, ref.order, ref.richardson});
    return ref;
}

// Errors of every quantity of the ladder's kind, and the main quantity's reference and order.
void finish(ConvergeLadder& l, double ratio, bool scratch) {
    using R = ConvergeRung;
    const Reference main =
        scratch ? reference_of(l, ratio, &R::wear_rate, &R::error_wear_rate, "wear_rate")
                : reference_of(l, ratio, &R::wear_volume, &R::error_wear_volume, "wear_volume");
    l.quantity = scratch ? "wear_rate" : "wear_volume";
    l.reference = main.value;
    l.observed_order = main.order;
    l.richardson = main.richardson;
    if (scratch) {
        reference_of(l, ratio, &R::wear_volume, &R::error_wear_volume, "wear_volume");
        reference_of(l, ratio, &R::lateral_force, &R::error_lateral_force, "lateral_force");
        reference_of(l, ratio, &R::depth, &R::error_depth, "depth");
    } else {
        reference_of(l, ratio, &R::wear_volume_normal, &R::error_wear_volume_normal,
                     "wear_volume_normal");
        reference_of(l, ratio, &R::wear_volume_scratch, &R::error_wear_volume_scratch,
                     "wear_volume_scratch");
        reference_of(l, ratio, &R::cor, &R::error_cor, "cor");
        reference_of(l, ratio, &R::rebound_angle_deg, &R::error_rebound_angle,
                     "rebound_angle_deg");
        reference_of(l, ratio, &R::deviation_angle_deg, &R::error_deviation_angle,
                     "deviation_angle_deg", /*absolute=*/true);
    }
}

// The rungs of one ladder (impact) or of one ladder per load (scratch), finished.
void add_ladders(ConvergeStudy& study, const std::string& name,
                 const std::vector<std::vector<ConvergeRung>>& levels, const Scene& scene,
                 double ratio) {
    if (levels.empty()) return;  // a ladder of no rungs is left out
    bool scratch = false;  // a ladder per load
    switch (scene.kind()) {
    case SceneKind::impact: break;
    case SceneKind::scratch: scratch = true; break;
    case SceneKind::stream: throw std::logic_error("add_ladders: a stream scene");  // refused before
    }
    const std::size_t count = scratch ? scene.scratch->loads.size() : 1;
    for (std::size_t k = 0; k < count; ++k) {
        ConvergeLadder l;
        l.name = name;
        l.load = scratch ? scene.scratch->loads[k] : 0.0;
        for (const std::vector<ConvergeRung>& level : levels) l.rungs.push_back(level[k]);
        finish(l, ratio, scratch);
        study.ladders.push_back(std::move(l));
    }
}

}  // namespace

const ConvergeLadder& ConvergeStudy::ladder(const std::string& name, double load) const {
    for (const ConvergeLadder& l : ladders)
        if (l.name == name && l.load == load) return l;
    throw RunError("no " + name + " ladder in this convergence study");
}

void check_convergence_options(const Scene& input, const ConvergeOptions& o) {
    validate(input);
    switch (input.kind()) {
    case SceneKind::impact: break;
    case SceneKind::scratch:
        if (o.aims > 0)
            throw InputError("--aims", std::to_string(o.aims),
                             "0 for a scratch scene (a scratch averages over the lattice along its "
                             "path; its start is indentation.aim)");
        break;
    case SceneKind::stream:
        throw InputError("stream", "", "an impact or scratch scene: wearsim converge runs ladders "
                                       "of single runs (converge one impact of the stream: its "
                                       "mean impact as an [impact] scene)");
    }
    if (input.surface.sphere_radius_limit)
        throw InputError("surface.sphere_radius", "limit",
                         "a length or \"auto\" for wearsim converge (it runs ladders of its own; "
                         "\"limit\" is one, of wearsim run)");
    // surface.sphere_radius = "auto": the ladders start from the lattice the rule chose
    const Scene scene = resolve_lattice(input);
    if (o.dt_levels < 0 || o.dt_levels > 12)
        throw InputError("--dt-levels", std::to_string(o.dt_levels), "0 to 12 rungs");
    if (o.resolution_levels < 0 || o.resolution_levels > 16)
        throw InputError("--resolution-levels", std::to_string(o.resolution_levels),
                         "0 to 16 rungs (r_s down to 2^-7.5 of the scene's)");
    if (o.dt_levels == 0 && o.resolution_levels == 0)
        throw InputError("--dt-levels", "0", "at least one rung (--resolution-levels is 0 too: "
                                             "the study would run nothing)");
    // The resolution ladder keeps the patch: its last rung has 2^(levels - 1) times the
    // spheres. Refuse what cannot fit rather than run out of memory hours later.
    // (The unbounded lattice stores only the spheres near the crater: nothing to refuse.)
    if (o.resolution_levels > 0 && !scene.surface.unbounded()) {
        const double grow = std::pow(2.0, o.resolution_levels - 1);
        const double spheres = static_cast<double>(*scene.surface.rows) *
                               static_cast<double>(*scene.surface.columns) * grow;
        constexpr double kMostSpheres = 2e7;
        if (spheres > kMostSpheres) {
            // rung L - 1 holds rows columns 2^(L - 1) spheres
            const double fit = std::floor(std::log2(kMostSpheres * grow / spheres)) + 1;
            throw InputError("--resolution-levels", std::to_string(o.resolution_levels),
                             "at most " + detail::format_g(fit, 3) +
                                 " rungs on this patch (its finest rung would hold " +
                                 detail::format_g(spheres, 3) +
                                 " spheres, more than 2e7): leave out surface.rows and "
                                 "surface.columns (the unbounded lattice), or make them just "
                                 "large enough for the crater");
        }
    }
    if (o.aims < 0) throw InputError("--aims", std::to_string(o.aims), "a number >= 0");
}

ConvergeStudy run_convergence(const Scene& input, const ConvergeOptions& o) {
    check_convergence_options(input, o);
    // surface.sphere_radius = "auto": the ladders start from the lattice the rule chose
    const Scene scene = resolve_lattice(input);
    auto rung = [&](const Scene& s, const std::string& ladder, int level) {
        switch (s.kind()) {
        case SceneKind::scratch: return run_scratch_rung(s, o, ladder, level);
        case SceneKind::impact: break;
        case SceneKind::stream: throw std::logic_error("run_convergence: a stream scene");  // refused
        }
        return std::vector<ConvergeRung>{run_rung(s, o, ladder, level)};
    };
    ConvergeStudy study;
    const double dt0 = time_step(scene);
    std::vector<std::vector<ConvergeRung>> levels;
    for (int k = 0; k < o.dt_levels; ++k) {
        Scene s = scene;
        s.run.dt = dt0 / std::ldexp(1.0, k);
        levels.push_back(rung(s, "dt", k));
    }
    add_ladders(study, "dt", levels, scene, 2.0);
    // r_s and d scaled by 2^(-k/2); a patch keeps its size, so rows and columns grow (the
    // unbounded lattice has none). With a given dt it is kept; with dt = "auto" each rung takes
    // its own.
    levels.clear();
    for (int k = 0; k < o.resolution_levels; ++k) {
        Scene s = scene;
        const double f = std::pow(2.0, -0.5 * k);
        s.surface.sphere_radius *= f;
        s.surface.spacing *= f;
        if (!scene.surface.unbounded()) {
            s.surface.rows = static_cast<int>(std::lround(*scene.surface.rows / f));
            s.surface.columns = static_cast<int>(std::lround(*scene.surface.columns / f));
        }
        levels.push_back(rung(s, "resolution", k));
    }
    add_ladders(study, "resolution", levels, scene, std::sqrt(2.0));
    return study;
}

std::vector<AutoStepCheck> check_auto_time_step(const Scene& scene, ConvergeOptions o) {
    Scene s = scene;
    s.run.dt.reset();
    s.run.dt_adaptive = false;  // the check of "auto"
    o.resolution_levels = 0;
    if (o.dt_levels < 3)
        throw InputError("--dt-levels", std::to_string(o.dt_levels),
                         "at least 3 rungs to check dt = \"auto\" (a reference needs two finer)");
    const ConvergeStudy study = run_convergence(s, o);
    std::vector<AutoStepCheck> checks;
    for (const ConvergeLadder& l : study.ladders) {
        const ConvergeRung& r = l.rungs.front();
        AutoStepCheck c;
        c.load = l.load;
        c.dt = r.dt;
        c.tolerance = s.run.tolerance;
        c.status = r.status;
        for (const ConvergeRung& x : l.rungs)
            if (x.status != "ok" && c.status == "ok") c.status = x.status;
        switch (s.kind()) {  // (a stream is refused by run_convergence)
        case SceneKind::scratch: c.value = r.wear_rate; c.error = r.error_wear_rate; break;
        case SceneKind::impact: case SceneKind::stream:
            c.value = r.wear_volume;
            c.error = r.error_wear_volume;
            break;
        }
        c.error_lateral_force = r.error_lateral_force;
        c.observed_order = l.observed_order;
        c.richardson = l.richardson;
        c.meets = c.status == "ok" && c.error <= c.tolerance;
        checks.push_back(c);
    }
    return checks;
}

}  // namespace wearsim
