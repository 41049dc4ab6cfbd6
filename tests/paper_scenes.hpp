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

}  // namespace wearsim::test
