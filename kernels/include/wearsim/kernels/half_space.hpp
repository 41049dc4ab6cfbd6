// The elastic half-space under the surface spheres (issue 13; docs/model.md, "Elastic
// surface"). The paper's surface spheres do not interact (its Sec. 5 names this as the model's
// first limitation); with `surface.elasticity = "half_space"` each sphere's height also carries
// the vertical deflection of an elastic half-space under the loads of all of them.
//
// A sphere's load is spread over its share of the surface, a_s = (sqrt(3)/2) d^2, taken as a
// disc of the same area (radius c = sqrt(a_s / pi) = 0.525 d) under uniform pressure: the
// simplest element that has a finite deflection under its own load, and whose far field is
// Boussinesq's point load. The half-space carries the composite compliance of Hertz theory,
// 1/E* = (1 - nu_s^2)/E_s + (1 - nu_p^2)/E_p, so that a rigid-shaped punch reproduces Hertz
// with that E* (both bodies deform as half-spaces in Hertz theory).
//
// Pure, stateless functions; the engine tabulates them once per lattice (engine/src/lattice/half_space.hpp).
#pragma once

#include <cmath>
#include <numbers>

namespace wearsim::kernels {

// The radius of the disc of area a_s = (sqrt(3)/2) d^2: c = d sqrt(sqrt(3) / (2 pi)).
inline double cell_disc_radius(double spacing) {
    return spacing * std::sqrt(std::sqrt(3.0) / (2.0 * std::numbers::pi));
}

// Vertical deflection [m per N of load] at distance s from the centre of a disc of radius c
// carrying a unit load as uniform pressure p = 1 / (pi c^2), on a half-space of plane-strain
// modulus E* (Johnson, Contact Mechanics, 1985, Sec. 3.4, Eqs. 3.38-3.39, with E/(1 - nu^2) =
// E*; K and E the complete elliptic integrals of modulus k):
//   s <= c: u = 4 p c / (pi E*) E(s/c)                         (the centre: 2 p c / E*)
//   s >  c: u = 4 p s / (pi E*) [E(c/s) - (1 - c^2/s^2) K(c/s)]
// The two meet at s = c (4 p c / (pi E*)), and far away u -> 1 / (pi E* s), Boussinesq's point
// load (E - (1 - k^2) K = pi k^2 / 4 + O(k^4)).
inline double disc_load_deflection(double s, double c, double e_star) {
    const double p = 1.0 / (std::numbers::pi * c * c);
    if (s <= c) return 4.0 * p * c / (std::numbers::pi * e_star) * std::comp_ellint_2(s / c);
    const double k = c / s;
    return 4.0 * p * s / (std::numbers::pi * e_star) *
           (std::comp_ellint_2(k) - (1.0 - k * k) * std::comp_ellint_1(k));
}

// The normal law of a contact on the half-space: its force is not a function of an overlap but
// the load the half-space solution gave it (engine/src/step/half_space_response.hpp), so it is fixed
// per contact; the contact law (batch.hpp contact_terms) takes it as its normal law for the
// force's direction, the tangential spring and the torque. Its strain energy is the contact's
// share of the half-space's elastic energy, 1/2 P u; its stiffness is not used (the step loop
// sums the half-space's own).
struct PrescribedNormal {
    double normal_force;   // F_n [N]
    double strain;         // 1/2 P u [J]
    template <class V>
    V force(V) const { return normal_force; }
    template <class V>
    V stiffness(V) const { return 0.0; }
    template <class V>
    V strain_energy(V) const { return strain; }
};

}  // namespace wearsim::kernels
