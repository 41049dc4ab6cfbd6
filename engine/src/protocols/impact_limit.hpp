// surface.sphere_radius = "limit" (docs/accuracy.md, "sphere_radius = limit"): an impact run on
// kLimitRungs lattices (limit_rung_scene) and its wear volume extrapolated to the resolution
// limit. Internal; called by run_impact (engine/src/protocols/impact.cpp).
#pragma once

#include "wearsim/impact.hpp"
#include "wearsim/results.hpp"
#include "wearsim/scene.hpp"

namespace wearsim::detail {

// The orders in r_s of WV measured on the calibration ladders (tools/resolution_study.py,
// docs/accuracy.md "Resolution": 0.81 to 1.46 on the 9 monotone ladders), and the order
// assumed when the three rungs give none (not monotone, or an order outside (0.3, 4)).
inline constexpr double kLimitOrderLow = 0.8, kLimitOrderHigh = 1.5, kLimitAssumedOrder = 1.0;
// The lowest order a ladder's Richardson limit is kept at (richardson3, as wearsim converge).
inline constexpr double kLimitOrderSlowest = 0.3;
// The safety factor of Roache's grid convergence index for an observed order: its band about
// the finest rung is 1.25 |limit - finest rung|, so 0.25 of the correction about the limit.
inline constexpr double kLimitSafetyFactor = 1.25;

// The limit of three rungs' wear volumes x[0..2] (coarse to fine, r_s ratio `ratio`), filled
// into `limit` (order, wear_volume, uncertainty and their methods; not the rungs).
void extrapolate_limit(const double (&x)[3], double ratio, ResolutionLimit& limit);

// The impact of a validated scene with sphere_radius_limit: the rungs coarsest first, on
// `workspace`; `history` observes the finest rung only. Returns the finest rung's result with
// wear_volume the limit and resolution.limit filled (see ResolutionLimit).
ImpactResult run_impact_limit(const Scene& scene, Workspace& workspace, HistoryObserver* history);

}  // namespace wearsim::detail
