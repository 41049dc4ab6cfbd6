// The resolution measures of an impact (wearsim/results.hpp Resolution) and the rule that
// turns them into an estimated error of the wear volume (docs/accuracy.md, "Resolution").
// Internal.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "wearsim/results.hpp"
#include "wearsim/scene.hpp"

namespace wearsim::detail {

// The rule (docs/accuracy.md, "Resolution"): the relative error of the wear volume against
// its resolution limit (r_s, d -> 0 at fixed d / r_s) is at most
//     delta_f / max_depth,
// with delta_f the Hertz overlap at which one sphere of the flat lattice carries its flow force
// a_s H (flow_overlap, scene.hpp) and max_depth the particle's deepest penetration below the
// sphere tops. Why: every sphere in contact gives elastically by about delta_f before it flows,
// a compliance of the lattice (it scales with r_s) that the continuum limit does not have, so
// the plastic part of the penetration, and with it the wear volume, falls short by about that
// fraction. No fitted constant: on the calibration ladders (tools/resolution_study.py, the
// ratios of measured to estimated error in docs/accuracy.md, "Resolution") it bounds the
// measured error from above wherever that error is between 1 % and 50 %, closely near normal
// incidence and loosely for oblique, shallow contacts; above 50 % it can fall short. Above 1
// the lattice cannot tell whether the particle wears at all: capped at 1.
inline constexpr const char* kResolutionRule =
    "delta_f / max_depth: the flow overlap of one sphere over the particle's deepest "
    "penetration, an upper bound on 9 calibration ladders below 50 % (docs/accuracy.md, "
    "Resolution)";

inline constexpr const char* kHalfSpaceResolutionRule =
    "none for surface.elasticity = \"half_space\" yet; under_resolved: fewer than 20 spheres "
    "across the contact (docs/model.md, Elastic surface)";
inline constexpr double kHalfSpaceSpheresAcross = 20.0;

// patch_radius2: the largest (x_p - x_i)^2 + (y_p - y_i)^2 of a contact over the run (0 if
// there was one contact at most); contacts: whether there was any; max_depth: the particle's
// deepest penetration below the surface it met (below the sphere tops of a fresh flat; a
// particle that stayed above the worn surface under its aim gives 0 or less, and the capped
// estimate 1).
inline Resolution resolution_of(const Scene& scene, double patch_radius2, bool contacts,
                                double crater_depth, double max_depth) {
    Resolution r;
    r.sphere_radius = scene.surface.sphere_radius;
    r.spacing = scene.surface.spacing;
    const double d = scene.surface.spacing;
    r.spheres_across_contact = contacts ? (2.0 * std::sqrt(patch_radius2) + d) / d : 0.0;
    r.crater_depth_over_rs = crater_depth / scene.surface.sphere_radius;
    if (!contacts) {
        r.estimated_error = std::numeric_limits<double>::quiet_NaN();
        r.estimated_error_method = "none: the particle did not touch the surface";
        r.under_resolved = false;
        return r;
    }
    if (scene.model.elasticity == SurfaceElasticity::half_space) {
        // The rule above measures the compliance of each sphere's own contact, which the
        // half-space does not have. No rule for its wear volume is calibrated yet; a contact
        // narrower than 20 spacings across is flagged (the elastic press is within 0.1 % of
        // Hertz's force from 10 spacings of radius: tests/test_half_space.cpp).
        r.estimated_error = std::numeric_limits<double>::quiet_NaN();
        r.estimated_error_method = kHalfSpaceResolutionRule;
        r.under_resolved = r.spheres_across_contact < kHalfSpaceSpheresAcross;
        return r;
    }
    r.estimated_error = max_depth > 0.0 ? std::min(1.0, flow_overlap(scene) / max_depth) : 1.0;
    r.estimated_error_method = kResolutionRule;
    r.under_resolved = r.estimated_error > scene.run.resolution_tolerance;
    return r;
}

// A scratch (docs/accuracy.md, "Resolution of a scratch"): no error rule holds yet. On the
// Fig. 10 ladders (tools/scratch_resolution_study.py: 30 mm scratches, r_s 250 -> 22 um, loads
// 3-21 kN, mu_a 0.25 and 0.4) WV/x converges at orders from 0.3 to 2.3 with the load and mu_a,
// and not monotonically at 12 kN: neither delta_f / depth (the impact rule) nor the groove's
// width in spacings bounds the error on every ladder. What the ladders do show: a groove fewer
// than 60 spheres across was 1.2 to 66 % from its ladder's limit (30 rungs; 1.2 % where the
// non-monotone 12 kN ladder crosses its limit, else 1.5 % or more), so it is flagged
// under-resolved; a wider one is not shown to be resolved (near the wear threshold, 3 kN, WV/x
// still moved 4 % per rung at 59 spheres across).
inline constexpr double kScratchSpheresAcross = 60.0;
inline constexpr const char* kScratchResolutionRule =
    "none for scratches yet; under_resolved: fewer than 60 spheres across the groove, where "
    "WV/x was 1.2-66 % from its limit on the Fig. 10 ladders; converge a scratch with wearsim "
    "converge (docs/accuracy.md, Resolution of a scratch)";

// patch_radius2: the largest (x_p - x_i)^2 + (y_p - y_i)^2 of a contact over the fit window;
// steady_depth: the mean depth there.
inline Resolution scratch_resolution_of(const Scene& scene, double patch_radius2, double steady_depth) {
    Resolution r;
    r.sphere_radius = scene.surface.sphere_radius;
    r.spacing = scene.surface.spacing;
    const double d = scene.surface.spacing;
    r.spheres_across_contact = (2.0 * std::sqrt(patch_radius2) + d) / d;
    r.crater_depth_over_rs = steady_depth / scene.surface.sphere_radius;
    r.estimated_error = std::numeric_limits<double>::quiet_NaN();
    r.estimated_error_method = kScratchResolutionRule;
    r.under_resolved = r.spheres_across_contact < kScratchSpheresAcross;
    return r;
}

}  // namespace wearsim::detail
