// The stability matrix of issue 6: extreme changes of the Fig. 5 scene (dt = "auto"), shared by
// tests/test_stability.cpp (each finishes soundly or stops with a guard) and
// tests/test_converge.cpp (the auto step meets run.tolerance on those that finish).
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "paper_scenes.hpp"

namespace wearsim::test {

struct MatrixCase {
    std::string name;
    std::function<void(wearsim::Scene&)> change;  // applied to the Fig. 5 scene
};
inline void PrintTo(const MatrixCase& c, std::ostream* os) { *os << c.name; }

inline void set_speed(wearsim::Scene& s, double v) { s.impact.speed = v; }

// The Fig. 5 scene with dt = "auto" and the case's change.
inline wearsim::Scene matrix_scene(const MatrixCase& c) {
    wearsim::Scene s = fig5_oblique();
    s.run.dt.reset();             // auto
    s.run.max_steps = 3'000'000;  // a bound on the time a case may take
    c.change(s);
    return s;
}

inline std::vector<MatrixCase> stability_matrix() {
    return {
            MatrixCase{"V_0_1", [](auto& s) { set_speed(s, 0.1); }},
            MatrixCase{"V_1", [](auto& s) { set_speed(s, 1); }},
            MatrixCase{"V_100", [](auto& s) { set_speed(s, 100); }},
            MatrixCase{"V_1000", [](auto& s) { set_speed(s, 1000); }},
            MatrixCase{"angle_0_5", [](auto& s) { s.impact.angle = 0.5 * kDeg; }},
            MatrixCase{"angle_5", [](auto& s) { s.impact.angle = 5 * kDeg; }},
            MatrixCase{"angle_90", [](auto& s) { s.impact.angle = 90 * kDeg; }},
            MatrixCase{"H_10MPa", [](auto& s) { s.surface.hardness = 1e7; }},
            MatrixCase{"H_50GPa", [](auto& s) { s.surface.hardness = 5e10; }},
            MatrixCase{"E_1GPa", [](auto& s) { s.surface.youngs_modulus = 1e9; }},
            MatrixCase{"E_10TPa", [](auto& s) { s.surface.youngs_modulus = 1e13; }},
            MatrixCase{"Rp_2rs", [](auto& s) { s.projectile.radius = 2 * s.surface.sphere_radius; }},
            MatrixCase{"Rp_200rs", [](auto& s) { s.projectile.radius = 200 * s.surface.sphere_radius; }},
            MatrixCase{"no_friction", [](auto& s) { s.surface.friction = 0; }},
            MatrixCase{"no_friction_grazing", [](auto& s) {
                s.surface.friction = 0;
                s.impact.angle = 0.5 * kDeg;
            }},
            MatrixCase{"V_1000_H_10MPa", [](auto& s) {
                set_speed(s, 1000);
                s.surface.hardness = 1e7;
            }},
            MatrixCase{"V_0_1_H_50GPa", [](auto& s) {
                set_speed(s, 0.1);
                s.surface.hardness = 5e10;
            }},
            MatrixCase{"V_1000_grazing", [](auto& s) {
                set_speed(s, 1000);
                s.impact.angle = 0.5 * kDeg;
            }},
            MatrixCase{"V_1000_E_1GPa", [](auto& s) {
                set_speed(s, 1000);
                s.surface.youngs_modulus = 1e9;
            }},
            MatrixCase{"V_1000_E_10TPa", [](auto& s) {
                set_speed(s, 1000);
                s.surface.youngs_modulus = 1e13;
            }},
            MatrixCase{"V_1000_Rp_2rs", [](auto& s) {
                set_speed(s, 1000);
                s.projectile.radius = 2 * s.surface.sphere_radius;
            }},
            MatrixCase{"V_0_1_Rp_200rs", [](auto& s) {
                set_speed(s, 0.1);
                s.projectile.radius = 200 * s.surface.sphere_radius;
            }},
            MatrixCase{"rigid_V_1000", [](auto& s) {
                set_speed(s, 1000);
                s.projectile.rigid = true;
            }}};
}

}  // namespace wearsim::test
