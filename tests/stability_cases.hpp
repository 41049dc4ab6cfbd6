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

// How a run of the matrices ends: it finishes, or one guard stops it (RunError). The guards
// are told apart by a phrase of their message (engine/src/protocols/impact_run.hpp, step/stepper.hpp,
// step/half_space_response.hpp), so a test can require the guard it expects.
enum class Outcome {
    finishes,
    edge,            // the contact reached the edge of the surface patch
    omega_dt,        // the time step is too large for the contact stiffness
    energy_balance,  // the energy balance is off
    passed_through,  // the particle passed through the sphere layer
    tunnelling,      // the particle moves more than a tenth of r_s per step
    non_finite,      // the state became non-finite
    max_steps,       // the step cap, run.max_steps
    half_space_solve,  // the half-space contact problem did not converge
    half_space_depth,  // the particle sank too deep for the elastic half-space
    unknown,         // a RunError that is none of these
};

inline const char* outcome_name(Outcome o) {
    switch (o) {
    case Outcome::finishes: return "finishes";
    case Outcome::edge: return "edge of the patch";
    case Outcome::omega_dt: return "omega dt";
    case Outcome::energy_balance: return "energy balance";
    case Outcome::passed_through: return "passed through";
    case Outcome::tunnelling: return "tunnelling";
    case Outcome::non_finite: return "non-finite state";
    case Outcome::max_steps: return "max_steps";
    case Outcome::half_space_solve: return "half-space solve";
    case Outcome::half_space_depth: return "half-space depth";
    case Outcome::unknown: return "unknown guard";
    }
    return "?";
}
inline void PrintTo(Outcome o, std::ostream* os) { *os << outcome_name(o); }

// The guard whose message `m` is.
inline Outcome guard_of(const std::string& m) {
    const std::pair<const char*, Outcome> guards[] = {
        {"edge of the surface patch", Outcome::edge},
        {"too large for the contact stiffness", Outcome::omega_dt},
        {"energy balance is off", Outcome::energy_balance},
        {"passed through the sphere layer", Outcome::passed_through},
        {"more than a tenth of surface.sphere_radius", Outcome::tunnelling},
        {"non-finite", Outcome::non_finite},
        {"reached run.max_steps", Outcome::max_steps},
        {"half-space contact problem did not converge", Outcome::half_space_solve},
        {"sank too deep for the elastic half-space", Outcome::half_space_depth}};
    for (const auto& [text, guard] : guards)
        if (m.find(text) != std::string::npos) return guard;
    return Outcome::unknown;
}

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
