// Derived constants of a scene: contact material (docs/model.md section 2) and the time step.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <limits>

#include "wearsim/kernels/half_space.hpp"
#include "wearsim/kernels/contact.hpp"
#include "wearsim/kernels/wear.hpp"
#include "wearsim/scene.hpp"
#include "clump.hpp"

namespace wearsim {

namespace {
constexpr double kPi = std::numbers::pi;

double particle_modulus(const Scene& s) {
    if (s.projectile.rigid) return std::numeric_limits<double>::infinity();
    return s.projectile.youngs_modulus.value_or(s.surface.youngs_modulus);
}
double particle_poisson(const Scene& s) {
    return s.projectile.poisson_ratio.value_or(s.surface.poisson_ratio);
}
}  // namespace

ContactMaterial contact_material(const Scene& s) {
    const double ep = particle_modulus(s), nup = particle_poisson(s);
    return {kernels::effective_radius(s.projectile.radius, s.surface.sphere_radius),
            kernels::effective_modulus(s.surface.youngs_modulus, s.surface.poisson_ratio, ep, nup),
            kernels::effective_shear_modulus(s.surface.youngs_modulus, s.surface.poisson_ratio, ep,
                                             nup)};
}

namespace {

// a_s H: the force at which the paper's rule starts to move a sphere of the flat surface.
double flow_force(const Scene& s) {
    return kernels::lattice_area_per_sphere(s.surface.spacing) * s.surface.hardness;
}
// delta(f) = (f / (4/3 E* sqrt(R*)))^(2/3): the Hertz overlap of one contact carrying f;
// delta_f = delta(a_s H), the flow overlap.
double hertz_overlap(double force, const kernels::HertzNormal& normal) {
    return std::pow(force / normal.coeff, 2.0 / 3.0);
}

}  // namespace

// The flow-rule error constant c of an impact's time step (docs/accuracy.md, "dt = auto on
// fine lattices"), a function of N = 2 a / d, the spheres across the plastic contact of the
// resolution limit (a = sqrt(2 R_p h), capped at R_p, h = plastic_penetration: the a priori
// form of resolution.spheres_across_contact, 4-10 % below it: 50.5 against 52.5 on Fig. 5 at
// 45 deg and 7.8 um, 60 against 61.7 at 90 deg), and of the impact angle theta:
//   c = 1                                   for N <= 20 (kCoarse),
//   c = max(0.8 sin^2(theta), 0.1)          for N >= 30 (kFine), linear in N between.
// Measured with tools/dt_study.py (docs/accuracy.md): dt ladders 2^k tol delta_f / V, k = 5
// down to -2, 8 aims, unbounded lattice at d = 2.4 r_s, each aim against its own Richardson
// limit (order 0.93-1.19 wherever N > 6), the constant of a rung
// c = error / (V dt / delta_f):
//  - where N >= 25 the constant is the same on every rung and every aim (the error is smooth
//    and first order in dt, the aims agree to 5 %) and does not depend on the lattice (15.6 to
//    3.9 um), the speed (15-70 m/s), the hardness (2-13 GPa), mu_a or the friction: it is the
//    flow rule's overshoot, as above.
//    It does depend on the angle: the worst aim of Fig. 5 at 7.8 um is 0.021, 0.072, 0.13, 0.20,
//    0.26, 0.32, 0.37, 0.40, 0.44, 0.47, 0.65 at 15 to 90 deg by 7.5 (0.67 at 15.6 um, 90
//    deg; Fig. 4, normal, 0.63-0.65 at N = 27-53): c / sin^2(theta) is 0.47-0.55 from 22.5 to
//    89 deg and 0.63-0.67 at 90 deg (no horizontal motion, no lateral flow, which relieves
//    the overshoot of a sphere that also flows laterally). kNormal = 0.8 is 1.2 times the
//    largest (0.668: 90 deg, 15.6 um), 1.45 times the largest oblique one (0.275 at 45 deg,
//    no friction); the floor kFloor = 0.1 (the scratch rule's c_s, the lateral flow's error
//    per V_x) holds grazing impacts, where sin^2 vanishes but the lateral flow does not
//    (15 deg: 0.021 measured, 5x below it; 0.028 at 5 deg, which stays at c = 1, N = 17.7);
//  - where N is small the error jitters with dt, aim by aim (which sphere flows at which step;
//    the 8-aim mean is smoother, not smooth): the worst aim's c at 90 deg is 0.74 at N = 15,
//    0.85 at N = 7.5, 1.1 at N = 3.8 and 20 at N = 1.9 (the paper's lattice, r_s = 250 um,
//    where a step of 2 dt moves WV by 1e-2); Fig. 4 (N = 13 at 45 m/s, 7.7 at 15 m/s) needs
//    the c = 1 found above. kCoarse = 20 keeps c = 1 on every scene of the paper's lattice
//    (the most resolved is Fig. 4 at 0.85 GPa, N = 15.8) and above the worst aim measured at
//    N = 15; kFine = 30 is where the aims stop jittering (N = 25-30: within 5 % of the mean).
// With it the error at the automatic step is at most 8.1e-4 on every ladder measured (8 aims;
// Fig. 5 at 90 deg, 15.6 um), 6.8e-4 for oblique impacts.
// N grows as sqrt(sin theta) / d, so at r_s = 7.8 um every angle from 15 deg (N = 30.5) is on
// the fine branch (Fig. 5, 45 deg: c = 0.4, dt 2.5 times the c = 1 step; 90 deg: 1.25 times).
double impact_flow_error_constant(const Scene& s) {
    constexpr double kCoarse = 20, kFine = 30, kNormal = 0.8, kFloor = 0.1;
    const double rp = s.projectile.radius;
    const double a = std::min(std::sqrt(2.0 * rp * plastic_penetration(s)), rp);
    const double across = 2.0 * a / s.surface.spacing;
    if (!(across > kCoarse)) return 1.0;  // exactly 1: the paper's lattice keeps its steps
    const double sin_t = std::sin(s.impact.angle);
    const double fine = std::max(kNormal * sin_t * sin_t, kFloor);
    if (across >= kFine) return fine;
    return 1.0 + (fine - 1.0) * (across - kCoarse) / (kFine - kCoarse);
}

namespace {

// An impact: dt = min(t_c / 1000, tol delta_f / (c V), 0.05 r_s / V) with c = 1 (on a lattice
// that resolves the contact, less: impact_flow_error_constant above), where
//  - t_c is the Hertz contact time of the particle on a single fixed sphere at the impact
//    speed V (docs/model.md section 6). 1000 steps per elastic contact keep the velocity-Verlet
//    error of the rebound far below 1e-3 (it is of order (dt/t_c)^2);
//  - delta_f is the flow overlap above. The paper's flow rule moves a flowing sphere by
//    |V_z| dt per step, so its force overshoots the cap a_i H by up to k_n |V_z| dt, with the
//    Hertz stiffness k_n = 3/2 a_s H / delta_f at the cap: a relative overshoot of
//    1.5 V dt / delta_f at the end of a step, 0.75 V dt / delta_f on average over it. The
//    particle is stopped by that larger force, so the wear volume (the work of the flow
//    forces over H) is low by a relative c V dt / delta_f with c of that order: measured c
//    (rung 1 of the dt ladders, against their Richardson limits) 0.55-0.75 on the Fig. 4
//    scene at 5-45 m/s and 0.85-3.4 GPa. On top of it the wear volume jitters with dt by a few
//    1e-4 (which sphere flows at which step), so at the coarse end the error is not smooth in
//    dt: at tol = 1e-3 the largest errors are 0.97e-3 (15 m/s) with c = 0.9, and 8.5e-4 (5
//    m/s) with c = 1 (all seven scenes meet it; with c = 1.1 the 5 m/s one misses again:
//    1.02e-3). Hence c = 1: an envelope of the measurements, not a bound. Single-aim oblique
//    impacts near the flow threshold are not controlled this way (flow decisions jump with
//    dt): docs/accuracy.md, "dt = auto";
//  - and a step moves the particle by at most 0.05 r_s, half of what the tunnelling guard of
//    the impact protocol allows (engine/src/impact.cpp).
// At the default tolerance this gives 0.84 ns for the Fig. 4 scene (set by delta_f) and
// 2.7 ns for Fig. 5 (set by delta_f).
// On a lattice that resolves the contact, c is smaller: impact_flow_error_constant below.
double impact_time_step(const Scene& s, const ContactMaterial& cm,
                        const kernels::HertzNormal& normal) {
    const double mass = particle_mass(s);
    const double speed = s.impact.speed;
    if (s.model.elasticity == SurfaceElasticity::half_space) {
        // The half-space (engine/src/half_space_response.hpp): no contact has an overlap of its
        // own, so there is no delta_f term (a sphere at its cap moves exactly as far as keeps it
        // on the particle: no overshoot); t_c is the Hertz contact time of the particle on the
        // half-space (R* = R_p), the elastic bound of the contact's duration. And a step moves
        // the particle by at most the elastic deflection of a cell under the pressure H, 2 c H /
        // E* (a disc of radius c, Johnson Eq. 3.39 at its centre): a sphere that sinks with the
        // particle's advance (Eq. 5) by more than that in one step goes in and out of contact
        // and the balance errs at first order in dt. It binds only where E*/H is extreme:
        // Fig. 5 at r_s = 125 um with H = 10 MPa (E*/H = 1e4), 0.8 ns, where the balance closes
        // to 6e-4 at 1 ns, 3e-3 at 3 ns, 1.4e-2 at 6.6 ns (the contact-time term); at H = 6.6
        // GPa it is 20x the contact-time term.
        const double deflection_at_cap =
            2.0 * kernels::cell_disc_radius(s.surface.spacing) * s.surface.hardness /
            cm.effective_modulus;
        const double t_half_space = kernels::hertz_contact_time(mass, speed, cm.effective_modulus,
                                                                s.projectile.radius);
        return std::min({t_half_space / 1000.0, 0.05 * s.surface.sphere_radius / speed,
                         deflection_at_cap / speed});
    }
    const double t_contact = kernels::hertz_contact_time(mass, speed, cm.effective_modulus,
                                                         cm.effective_radius);
    const double c = impact_flow_error_constant(s);
    return std::min({t_contact / 1000.0, s.run.tolerance / c * hertz_overlap(flow_force(s), normal) / speed,
                     0.05 * s.surface.sphere_radius / speed});
}

// A scratch (the constant-load phase; the indentation uses it too unless indentation.dt is
// given): dt = min(tol delta_f / (c_s V_x), 0.25 / omega_F), where
//  - the first term is the flow rule's step error, as for an impact: a laterally flowing
//    sphere moves by dz_x = sqrt(2 r h - h^2) V_x dt / (r - h) per step (Eq. 5 for small dx),
//    a fraction sqrt(2 h / r) < 1 of V_x dt, so c_s is smaller than the impact's c. Measured on
//    the Fig. 10 scene (30 mm scratches, fit 10-30 mm, against the 0.25 us rung): the errors of
//    WV/x and of the mean F_x are at most 0.061 V_x dt / delta_f (5 kN at 2-5 us, 21 kN at 1-2
//    us); c_s = 0.1 keeps a margin of 1.6 over that envelope;
//  - omega_F = sqrt(K / m) is the angular frequency of the indenter (mass m) on its contacts at
//    the largest scratch load F, velocity Verlet's stability scale (stable below omega dt = 2;
//    the step's guard stops a run at omega dt = 0.6, engine/src/stepper.hpp). The contacts
//    of a flowing indenter carry at most their flow force a_s H each, at the overlap delta_f,
//    where the Hertz stiffness is 3/2 F_i / delta_f; so K ~ 3/2 F / delta(min(F, a_s H)), with
//    delta(f) = (f / (4/3 E* sqrt(R*)))^(2/3) (below the flow force: one contact carrying F).
//    Measured omega on the Fig. 10 scene: 1.08 times this estimate at 5 kN, 1.27 times at 21 kN
//    (the lightly loaded rim contacts of the scratch are stiffer per newton), so 0.25 / omega_F
//    keeps omega dt at about 0.32, half the guard's limit, where WV/x is within 5e-4 (21 kN,
//    2 us). This term is a stability bound and does not depend on the tolerance.
// At the default tolerance this gives 1.58 us for the Fig. 10 scene (21 kN: the omega term),
// 1.9 us with 5 kN as its largest load (the flow term).
// WV/x is the fit over a window; the errors above are for a given scratch.fit_window. A
// detected window (steady_window) can start elsewhere at another dt, and WV/x moves with it
// (the 2 mm indenter of tests/cli/tiny_scratch.toml: 2.7e-3 at 300 N, 4.8e-4 with a window).
double scratch_time_step(const Scene& s, const kernels::HertzNormal& normal) {
    const double delta_f = hertz_overlap(flow_force(s), normal);
    double load = 0;
    for (double l : s.scratch->loads) load = std::max(load, l);
    const double overlap = hertz_overlap(std::min(load, flow_force(s)), normal);
    const double omega = std::sqrt(1.5 * load / overlap / particle_mass(s));
    constexpr double c_s = 0.1;
    return std::min(s.run.tolerance / c_s * delta_f / s.scratch->speed, 0.25 / omega);
}

}  // namespace

double flow_overlap(const Scene& s) {
    const ContactMaterial cm = contact_material(s);
    return hertz_overlap(flow_force(s),
                         kernels::HertzNormal::from(cm.effective_modulus, cm.effective_radius));
}

double plastic_penetration(const Scene& s) {
    const double vn = s.impact.speed * std::sin(s.impact.angle);
    return vn * std::sqrt(particle_mass(s) / (2.0 * kPi * s.projectile.radius * s.surface.hardness));
}

// The rule of docs/accuracy.md, "Automatic resolution": the resolution estimate of a run is
// delta_f / max_depth (engine/src/resolution.hpp), and max_depth >= h (the elastic sinking
// only adds to the plastic penetration), so delta_f(r_s) = tol h keeps it within tol. The
// estimate itself was 0.86-1.02 of the measured error near normal incidence (0.95-0.97 at 45
// deg) on the calibration ladders, and an 8-aim mean carries a few % of aim noise, so the rule
// aims at kAutoMargin = 0.9 of the tolerance: at 10 %, the 45 deg Fig. 5 ladder measured a
// distance of 10.1 % of its limit without it (tests/test_resolution.cpp). delta_f
// grows with r_s at fixed d / r_s (as r_s where R_p >> r_s, as r_s^(4/3) beyond), so r_s is
// found by bisection on it, in log r_s: 200 halvings from [1e-9 R_p, R_p] pin it to the last
// bit, deterministically.
double auto_sphere_radius(const Scene& scene) {
    constexpr double kAutoMargin = 0.9;
    Scene s = scene;
    const double target =
        kAutoMargin * scene.run.resolution_tolerance * plastic_penetration(scene);
    auto overlap_at = [&](double rs) {
        s.surface.sphere_radius = rs;
        s.surface.spacing = scene.surface.spacing_ratio * rs;
        return flow_overlap(s);
    };
    double lo = 1e-9 * scene.projectile.radius, hi = scene.projectile.radius;
    if (overlap_at(hi) <= target) return hi;
    if (!(overlap_at(lo) < target)) return lo;
    for (int k = 0; k < 200; ++k) {
        const double mid = std::sqrt(lo * hi);
        if (!(mid > lo && mid < hi)) break;
        (overlap_at(mid) <= target ? lo : hi) = mid;
    }
    return lo;
}

Scene resolve_lattice(const Scene& scene) {
    if (!scene.surface.sphere_radius_auto) return scene;
    Scene s = scene;
    s.surface.sphere_radius = auto_sphere_radius(scene);
    s.surface.spacing = scene.surface.spacing_ratio * s.surface.sphere_radius;
    s.surface.sphere_radius_auto = false;
    return s;
}

// dt = "auto" (docs/accuracy.md, "dt = auto"): impact_time_step or scratch_time_step above.
double auto_time_step(const Scene& s) {
    const ContactMaterial cm = contact_material(s);
    const auto normal = kernels::HertzNormal::from(cm.effective_modulus, cm.effective_radius);
    return s.is_scratch() ? scratch_time_step(s, normal) : impact_time_step(s, cm, normal);
}

double particle_mass(const Scene& s) {
    // a clump's: projectile.mass, or density times the union's volume (engine/src/clump.cpp)
    if (detail::is_clump(s)) return detail::make_clump(s).mass;
    return s.projectile.density * 4.0 / 3.0 * kPi * std::pow(s.projectile.radius, 3);
}

double time_step(const Scene& s) { return s.run.dt ? *s.run.dt : auto_time_step(s); }

}  // namespace wearsim
