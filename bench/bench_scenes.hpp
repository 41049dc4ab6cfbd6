// The paper's scenes as the benchmarks build them (in code, without a scene file): shared by
// bench_impact.cpp, bench_half_space.cpp and bench_stream.cpp.
#pragma once

#include <numbers>

#include <wearsim/scene.hpp>

namespace wearsim::bench {

// Fig. 5: R_p = 3 mm, 2.5 g/cm^3, H = 6.6 GPa, 35 m/s at 45 deg, mu_a = 0.25, dt = 10 ns.
inline wearsim::Scene fig5_scene() {
    wearsim::Scene s;
    s.surface.sphere_radius = 0.25e-3;
    s.surface.spacing = 0.6e-3;
    s.surface.rows = 179;
    s.surface.columns = 28;
    s.surface.hardness = 6.6e9;
    s.surface.youngs_modulus = 200e9;
    s.surface.poisson_ratio = 0.3;
    s.surface.friction = 0.5;
    s.surface.shear_hardness_ratio = 0.25;
    s.projectile.radius = 3e-3;
    s.projectile.density = 2500.0;
    s.impact.speed = 35.0;
    s.impact.angle = 45.0 * std::numbers::pi / 180.0;
    s.run.dt = 1e-8;
    s.run.surface_snapshot = false;  // as a sweep runs it
    return s;
}

// Fig. 4: R_p = 1 cm, 8 g/cm^3, H = 1.7 GPa, 45 m/s normal, dt = 10 ns.
inline wearsim::Scene fig4_scene() {
    wearsim::Scene s = fig5_scene();
    s.surface.hardness = 1.7e9;
    s.projectile.radius = 0.01;
    s.projectile.density = 8000.0;
    s.impact.speed = 45.0;
    s.impact.angle = std::numbers::pi / 2;
    return s;
}

// A scene on the unbounded lattice of sphere radius r_s and spacing d, at dt = "auto" (its
// step follows the lattice).
inline wearsim::Scene on_unbounded_lattice(wearsim::Scene s, double sphere_radius, double spacing) {
    s.surface.sphere_radius = sphere_radius;
    s.surface.spacing = spacing;
    s.surface.rows.reset();
    s.surface.columns.reset();
    s.run.dt.reset();
    return s;
}

}  // namespace wearsim::bench
