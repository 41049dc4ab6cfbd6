// The stability matrix of issue 6: extreme changes of the Fig. 5 scene (dt = "auto"), shared by
// tests/test_stability.cpp (each finishes soundly or stops with a guard) and
// tests/test_converge.cpp (the auto step meets run.tolerance on those that finish).
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <utility>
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

// Two changes at once, in this order.
inline MatrixCase both(std::string name, const MatrixCase& a, const MatrixCase& b) {
    return {std::move(name), [a, b](wearsim::Scene& s) {
                a.change(s);
                b.change(s);
            }};
}

inline std::vector<MatrixCase> stability_matrix() {
    const MatrixCase v_0_1{"V_0_1", [](auto& s) { set_speed(s, 0.1); }};
    const MatrixCase v_1000{"V_1000", [](auto& s) { set_speed(s, 1000); }};
    const MatrixCase grazing{"angle_0_5", [](auto& s) { s.impact.angle = 0.5 * kDeg; }};
    const MatrixCase h_10mpa{"H_10MPa", [](auto& s) { s.surface.hardness = 1e7; }};
    const MatrixCase h_50gpa{"H_50GPa", [](auto& s) { s.surface.hardness = 5e10; }};
    const MatrixCase e_1gpa{"E_1GPa", [](auto& s) { s.surface.youngs_modulus = 1e9; }};
    const MatrixCase e_10tpa{"E_10TPa", [](auto& s) { s.surface.youngs_modulus = 1e13; }};
    const MatrixCase rp_2rs{"Rp_2rs",
                            [](auto& s) { s.projectile.radius = 2 * s.surface.sphere_radius; }};
    const MatrixCase rp_200rs{"Rp_200rs",
                              [](auto& s) { s.projectile.radius = 200 * s.surface.sphere_radius; }};
    const MatrixCase no_friction{"no_friction", [](auto& s) { s.surface.friction = 0; }};
    const MatrixCase rigid{"rigid", [](auto& s) { s.projectile.rigid = true; }};
    return {v_0_1,
            MatrixCase{"V_1", [](auto& s) { set_speed(s, 1); }},
            MatrixCase{"V_100", [](auto& s) { set_speed(s, 100); }},
            v_1000,
            grazing,
            MatrixCase{"angle_5", [](auto& s) { s.impact.angle = 5 * kDeg; }},
            MatrixCase{"angle_90", [](auto& s) { s.impact.angle = 90 * kDeg; }},
            h_10mpa,
            h_50gpa,
            e_1gpa,
            e_10tpa,
            rp_2rs,
            rp_200rs,
            no_friction,
            both("no_friction_grazing", no_friction, grazing),
            both("V_1000_H_10MPa", v_1000, h_10mpa),
            both("V_0_1_H_50GPa", v_0_1, h_50gpa),
            both("V_1000_grazing", v_1000, grazing),
            both("V_1000_E_1GPa", v_1000, e_1gpa),
            both("V_1000_E_10TPa", v_1000, e_10tpa),
            both("V_1000_Rp_2rs", v_1000, rp_2rs),
            both("V_0_1_Rp_200rs", v_0_1, rp_200rs),
            both("rigid_V_1000", v_1000, rigid)};
}

}  // namespace wearsim::test
