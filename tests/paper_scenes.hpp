// Scenes of the paper built in code (the same values as scenes/*.toml), shared by the tests.
#pragma once

#include "wearsim/scene.hpp"

namespace wearsim::test {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Fig. 4: normal impact, R_p = 1 cm, 8 g/cm^3, H = 1.7 GPa, 45 m/s (docs/model.md section 4).
inline Scene fig4_normal(double speed = 45.0, double hardness = 1.7e9) {
    Scene s;
    s.projectile.radius = 0.01;
    s.projectile.density = 8000.0;
    s.surface.hardness = hardness;
    s.impact.speed = speed;
    s.impact.angle = 90.0 * kDeg;
    s.surface.rows = 179;  // the paper's patch
    s.surface.columns = 28;
    s.run.dt = 1e-8;
    return s;
}

// Figs. 5-7: oblique impact, R_p = 3 mm, 2.5 g/cm^3, H = 6.6 GPa, 35 m/s, mu_a = 0.25.
inline Scene fig5_oblique(double angle_deg = 45.0, double speed = 35.0, double mu_a = 0.25) {
    Scene s;
    s.projectile.radius = 3e-3;
    s.projectile.density = 2500.0;
    s.surface.hardness = 6.6e9;
    s.surface.shear_hardness_ratio = mu_a;
    s.impact.speed = speed;
    s.impact.angle = angle_deg * kDeg;
    s.surface.rows = 179;  // the paper's patch
    s.surface.columns = 28;
    s.run.dt = 1e-8;
    return s;
}

// Fig. 10 (scene C of the LAMMPS anchor): the paper's indenter (R = 1 cm, 8 g/cm^3) and surface
// (H = 1.7 GPa, mu_a = 0.25, the paper's patch), indented at 2 us steps to 5 kN, then scratched
// at 0.2 m/s over `distance` [m] with dt = 1 us.
inline Scene fig10_scratch(double distance) {
    Scene s;
    s.projectile.radius = 0.01;
    s.projectile.density = 8000;
    s.surface.hardness = 1.7e9;
    s.surface.shear_hardness_ratio = 0.25;
    s.surface.rows = 179;  // the paper's patch
    s.surface.columns = 28;
    s.run.dt = 1e-6;
    s.indentation.emplace();
    s.indentation->dt = 2e-6;
    s.scratch.emplace();
    s.scratch->loads = {5000};
    s.scratch->distance = distance;
    return s;
}

// A rigid steel-like sphere (R = 1 cm, 8000 kg/m^3) hitting head-on a surface of E = 200 GPa,
// nu = 0.3 (E* = 219.8 GPa), unbounded, frictionless, with the half-space on.
inline Scene half_space_impact(double spacing, double speed, double hardness) {
    Scene s;
    s.surface.sphere_radius = spacing / 2.4;
    s.surface.spacing = spacing;
    s.surface.hardness = hardness;
    s.surface.youngs_modulus = 200e9;
    s.surface.poisson_ratio = 0.3;
    s.surface.friction = 0.0;
    s.surface.shear_hardness_ratio = 0.25;
    s.model.elasticity = SurfaceElasticity::half_space;
    s.projectile.radius = 0.01;
    s.projectile.density = 8000;
    s.projectile.rigid = true;
    s.impact.speed = speed;
    s.impact.angle = 1.5707963267948966;  // pi / 2, the normal impact exactly
    s.run.dt.reset();
    s.run.surface_snapshot = false;
    return s;
}

}  // namespace wearsim::test
