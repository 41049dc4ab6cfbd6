// Build-up and removal (docs/model.md section 3, "Build-up and removal"; wear.build_up =
// "pile_up", wear.removal = "critical_strain"): where the volume of a step's flow goes, and when
// piled material leaves. Pure, stateless functions; the engine (engine/src/step/build_up.hpp)
// applies them to the surface's sites in step 1, with the flow moves of the last step.
//
// The rule, per step, in the manner of the Prandtl-Hill slip-line field of a rigid-perfectly-
// plastic solid under a punch: the material under a contact of radius a is pushed down and out,
// and rises in the rigid region beside it, from the contact edge out to about the contact
// radius beyond it (docs/model.md derives it). So the step's displaced volume a_s sum dz iV goes,
// as a uniform rise, to the sites of the ring a < rho < max(2 a, a + 2 d) around the contact's
// centre (rho the horizontal distance, d the lattice spacing: the ring always holds a site), and
// the lateral flow's a_s sum dz_x iL (Eq. 5: material pushed along the motion) to the ring's
// half ahead of the motion. Every site of the ring is outside the contact (rho > a, the largest
// rho of a contact), so no force acts on it as it rises.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "wearsim/kernels/batch.hpp"  // WEARSIM_RESTRICT

namespace wearsim::kernels {

// The ring of one step's pile-up: centre (cx, cy) (the particle's, horizontally), a^2 and the
// outer radius^2, and the unit horizontal direction of motion (0, 0 if none).
struct PileRing {
    double cx, cy;
    double inner2, outer2;
    double ex, ey;
};

// The ring of a contact whose largest horizontal centre distance is sqrt(contact_radius2), on
// a lattice of spacing d.
inline PileRing pile_ring(double cx, double cy, double contact_radius2, double spacing, double ex,
                          double ey) {
    const double a = std::sqrt(contact_radius2);
    const double outer = std::max(2.0 * a, a + 2.0 * spacing);
    return {cx, cy, contact_radius2, outer * outer, ex, ey};
}

// Whether a site at (x, y) receives the ring's rise.
inline bool in_pile_ring(const PileRing& r, double x, double y) {
    const double dx = x - r.cx, dy = y - r.cy;
    const double rho2 = dx * dx + dy * dy;
    return rho2 > r.inner2 && rho2 < r.outer2;
}
// Whether a site of the ring is ahead of the motion (and so also receives the lateral rise).
inline bool ahead_in_pile_ring(const PileRing& r, double x, double y) {
    return (x - r.cx) * r.ex + (y - r.cy) * r.ey > 0.0;
}

// The rises [m] of one step: `all` on every site of the ring, `ahead` on those ahead as well;
// volume_all = a_s sum dz iV, volume_ahead = a_s sum dz_x iL [m^3]; n_all, n_ahead the sites.
// Without a site ahead (no motion) the lateral volume goes to the whole ring. The rises times
// a_s times the counts give the volumes back to rounding: volume is conserved.
struct PileRise {
    double all = 0, ahead = 0;
};
inline PileRise pile_rise(double volume_all, double volume_ahead, long n_all, long n_ahead,
                          double area_per_sphere) {
    if (n_ahead == 0) return {(volume_all + volume_ahead) / (area_per_sphere * n_all), 0.0};
    return {volume_all / (area_per_sphere * n_all), volume_ahead / (area_per_sphere * n_ahead)};
}

// The same on a curved target, whose sites differ in area: area_all = sum a_i^0 over the ring's
// sites, area_ahead over those ahead (docs/shapes.md, "Build-up and removal on a shape"). The
// rises times the areas give the volumes back to rounding.
inline PileRise curved_pile_rise(double volume_all, double volume_ahead, double area_all,
                                 double area_ahead) {
    if (area_ahead == 0.0) return {(volume_all + volume_ahead) / area_all, 0.0};
    return {volume_all / area_all, volume_ahead / area_ahead};
}

// The plastic strain of a site that moves by |dz| (down in the contact, up in the ring) under a
// contact of radius a (inv_a = 1 / a): the shear of the plastic zone, whose depth in the
// slip-line field is of the order of the contact radius, d(eps) = |dz| / a. Summed over a site's
// moves, impact after impact: a site under the centre of an indentation of depth h gathers
// h / a = a / (2 R), the same order as Tabor's representative strain 0.2 a / R.
inline double strain_increment(double dz, double inv_a) { return std::abs(dz) * inv_a; }

// The same over a working set of n slots (engine/src/lattice/neighbour_list.hpp): each slot in
// contact adds the strain of its move dz_normal + dz_scratch; one out of contact adds +0, which
// leaves its strain as it is, so the loop has no branch and vectorises (inv_a may be infinite in
// a step without flow, where the slots in contact have dz = 0: the increment is then not used).
inline void add_flow_strains(std::int32_t n, const double* WEARSIM_RESTRICT contact,
                             const double* WEARSIM_RESTRICT dz_normal,
                             const double* WEARSIM_RESTRICT dz_scratch, double inv_a,
                             double* WEARSIM_RESTRICT strain) {
    for (std::int32_t k = 0; k < n; ++k) {
        const double d = strain_increment(dz_normal[k] + dz_scratch[k], inv_a);
        strain[k] += contact[k] != 0.0 ? d : 0.0;
    }
}

// Removal (Hutchings 1981): a site above its start height whose accumulated plastic strain has
// reached eps_c loses what stands above z0 (the lip or platelet is detached). Returns the
// height removed [m] (0 if the site stays).
inline double removed_height(double z, double z0, double strain, double critical_strain) {
    return strain >= critical_strain && z > z0 ? z - z0 : 0.0;
}

}  // namespace wearsim::kernels
