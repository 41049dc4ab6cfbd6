// surface.sphere_radius = "limit": engine/src/protocols/impact_limit.hpp.
#include "protocols/impact_limit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/richardson.hpp"

namespace wearsim::detail {
namespace {

constexpr const char* kMeasuredOrder = "measured from 3 rungs (Richardson, as wearsim converge)";
constexpr const char* kAssumedOrder =
    "assumed 1 (the 3 rungs were not monotone or their order was outside (0.3, 4)); the "
    "calibration ladders measured 0.81-1.46";
constexpr const char* kMeasuredUncertainty =
    "the larger of 0.25 |limit - finest rung| (Roache's grid convergence index, safety factor "
    "1.25, less the correction itself) and the limit's change from the finest two rungs at any order in 0.8-1.5 (the "
    "calibration ladders' range; docs/accuracy.md, sphere_radius = limit)";
constexpr const char* kAssumedUncertainty =
    "the larger of |limit - finest rung| (the whole correction) and the limit's change from "
    "the finest two rungs at any order in 0.8-1.5 (the calibration ladders' range), or in "
    "0.3-1.5 where the rungs converge monotonically at an order below 0.3";
constexpr const char* kFinestRungOutputs =
    "wear_volume is the limit; every other output (wear_volume_normal, wear_volume_scratch, "
    "cor, rebound and deviation angles, depths, contact time, steps, dt, forces, energies, "
    "history.csv, surface.csv, resolution.sphere_radius and spacing, spheres_across_contact, "
    "crater_depth_over_rs) is the finest rung's; wall_time is the sum over the rungs";
constexpr const char* kLimitErrorMethod =
    "surface.sphere_radius = \"limit\": the uncertainty of the extrapolated wear volume over "
    "its magnitude (resolution.limit)";

}  // namespace

void extrapolate_limit(const double (&x)[3], double ratio, ResolutionLimit& limit) {
    const Richardson r = richardson3(x[0], x[1], x[2], ratio);
    const double finest = x[2];
    double spread = 0;
    const auto spread_from = [&](double value, double low) {
        for (double q : {low, kLimitOrderHigh})
            spread = std::max(spread, std::abs(richardson_at_order(x[1], x[2], ratio, q) - value));
    };
    if (r.ok) {
        limit.order = r.order;
        limit.order_method = kMeasuredOrder;
        limit.wear_volume = r.value;
        spread_from(r.value, kLimitOrderLow);
        limit.uncertainty =
            std::max((kLimitSafetyFactor - 1.0) * std::abs(r.value - finest), spread);
        limit.uncertainty_method = kMeasuredUncertainty;
    } else {
        limit.order = kLimitAssumedOrder;
        limit.order_method = kAssumedOrder;
        limit.wear_volume = richardson_at_order(x[1], x[2], ratio, kLimitAssumedOrder);
        // monotone but slower than order 0.3 (the ladder may not converge at these rungs):
        // the orders down to 0.3 are in the spread, else those of the calibration ladders
        const double d12 = x[0] - x[1], d23 = x[1] - x[2];
        const bool slow = d12 != 0 && d23 != 0 && (d12 > 0) == (d23 > 0) &&
                          std::abs(d12 / d23) < std::pow(ratio, kLimitOrderSlowest);
        spread_from(limit.wear_volume, slow ? kLimitOrderSlowest : kLimitOrderLow);
        limit.uncertainty = std::max(std::abs(limit.wear_volume - finest), spread);
        limit.uncertainty_method = kAssumedUncertainty;
    }
}

ImpactResult run_impact_limit(const Scene& scene, Workspace& workspace, HistoryObserver* history) {
    ResolutionLimit limit;
    limit.ratio = std::sqrt(2.0);
    ImpactResult finest;
    double wall = 0;
    for (int k = 0; k < kLimitRungs; ++k) {
        const bool last = k == kLimitRungs - 1;
        Scene s = limit_rung_scene(scene, k);
        if (!last) s.run.surface_snapshot = false;  // only the finest rung's surface is kept
        ImpactResult r = run_impact(s, workspace, last ? history : nullptr);
        limit.rungs.push_back({s.surface.sphere_radius, s.surface.spacing, r.wear_volume,
                               r.steps, r.counters.contacts, r.wall_time});
        wall += r.wall_time;
        if (last) finest = std::move(r);
    }
    static_assert(kLimitRungs == 3, "extrapolate_limit takes three rungs");
    const double x[3] = {limit.rungs[0].wear_volume, limit.rungs[1].wear_volume,
                         limit.rungs[2].wear_volume};
    extrapolate_limit(x, limit.ratio, limit);
    limit.finest_rung_outputs = kFinestRungOutputs;
    finest.wear_volume = limit.wear_volume;
    finest.wall_time = wall;
    Resolution& res = finest.resolution;
    if (std::isfinite(res.estimated_error)) {  // (NaN: the particle did not touch the surface)
        const double m = std::abs(limit.wear_volume);
        res.estimated_error = limit.uncertainty == 0 ? 0.0
                              : m > 0 ? limit.uncertainty / m
                                      : std::numeric_limits<double>::infinity();
        res.estimated_error_method = kLimitErrorMethod;
        res.under_resolved = res.estimated_error > scene.run.resolution_tolerance;
    }
    res.limit = std::move(limit);
    return finest;
}

}  // namespace wearsim::detail
