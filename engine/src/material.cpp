// Derived constants of a scene: contact material (MODEL.md section 2) and the time step.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <limits>

#include "wearsim/kernels/contact.hpp"
#include "wearsim/kernels/wear.hpp"
#include "wearsim/scene.hpp"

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

// dt = "auto": dt = min(t_c / 1000, (tol / 0.9) delta_f / V, 0.05 r_s / V), where
//  - t_c is the Hertz contact time of the particle on a single fixed sphere at the impact
//    speed V (MODEL.md section 6). 1000 steps per elastic contact keep the velocity-Verlet
//    error of the rebound far below 1e-3 (it is of order (dt/t_c)^2);
//  - delta_f = (a_s H / (4/3 E* sqrt(R*)))^(2/3) is the overlap at which one sphere carries its
//    flow force a_s H. The paper's flow rule moves a flowing sphere by |V_z| dt per step, so
//    the force overshoots its cap by about 1.5 V dt / delta_f, and the wear volume converges to
//    first order in dt with a relative error of c V dt / delta_f. Measured c (against the
//    Richardson limit of dt and dt/8): 0.66 for the Fig. 4 scene and up to 0.8 at its other
//    speeds and hardnesses; taking 0.9 keeps the error below tol = run.tolerance (default
//    1e-3) on all of them. Single-aim oblique impacts near the flow threshold are not
//    controlled this way (flow decisions jump with dt): README, "dt = auto";
//  - and a step moves the particle by at most 0.05 r_s, half of what the tunnelling guard of
//    the impact protocol allows (engine/src/impact.cpp).
// At the default tolerance this gives 0.93 ns for the Fig. 4 scene (set by delta_f) and
// 3.3 ns for Fig. 5 (set by delta_f).
double auto_time_step(const Scene& s) {
    const ContactMaterial cm = contact_material(s);
    const double mass = particle_mass(s);
    const double speed = s.impact.speed;
    const double t_contact = kernels::hertz_contact_time(mass, speed, cm.effective_modulus,
                                                         cm.effective_radius);
    const auto normal = kernels::HertzNormal::from(cm.effective_modulus, cm.effective_radius);
    const double flow_force =
        kernels::lattice_area_per_sphere(s.surface.spacing) * s.surface.hardness;
    const double flow_overlap = std::pow(flow_force / normal.coeff, 2.0 / 3.0);
    return std::min({t_contact / 1000.0, s.run.tolerance / 0.9 * flow_overlap / speed,
                     0.05 * s.surface.sphere_radius / speed});
}

double particle_mass(const Scene& s) {
    return s.projectile.density * 4.0 / 3.0 * kPi * std::pow(s.projectile.radius, 3);
}

double time_step(const Scene& s) { return s.run.dt ? *s.run.dt : auto_time_step(s); }

}  // namespace wearsim
