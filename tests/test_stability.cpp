// Stability matrix (issue 6): extreme scenes with dt = "auto" either finish with finite
// results and an energy balance within 2 %, or stop with the guard each case expects. None
// may hang (CTest's timeout), crash or return a non-finite number.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>

#include "stability_cases.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"

namespace {

using wearsim::test::MatrixCase;
using wearsim::test::Outcome;

// How each case ends on the sphere lattice and on the elastic half-space (docs/validation.md,
// "Stability matrix"): it finishes, or the guard named stops it. A run that a different guard
// stops, or that finishes where a guard was expected (or the reverse), fails.
struct Expected {
    Outcome lattice, half_space;
};
const std::map<std::string, Expected>& expected_outcomes() {
    constexpr Outcome ok = Outcome::finishes;
    static const std::map<std::string, Expected> table = {
        {"V_0_1", {ok, ok}},
        {"V_1", {ok, ok}},
        {"V_100", {ok, ok}},
        {"V_1000", {ok, ok}},
        {"angle_0_5", {ok, ok}},
        {"angle_5", {ok, ok}},
        {"angle_90", {ok, ok}},
        {"H_10MPa", {ok, ok}},
        {"H_50GPa", {ok, ok}},
        {"E_1GPa", {ok, ok}},
        {"E_10TPa", {ok, ok}},
        {"Rp_2rs", {ok, ok}},
        {"Rp_200rs", {Outcome::edge, Outcome::edge}},
        {"no_friction", {ok, ok}},
        {"no_friction_grazing", {ok, ok}},
        {"V_1000_H_10MPa", {Outcome::max_steps, Outcome::half_space_depth}},
        {"V_0_1_H_50GPa", {ok, ok}},
        {"V_1000_grazing", {ok, ok}},
        {"V_1000_E_1GPa", {Outcome::passed_through, Outcome::half_space_depth}},
        {"V_1000_E_10TPa", {ok, ok}},
        {"V_1000_Rp_2rs", {ok, ok}},
        {"V_0_1_Rp_200rs", {ok, ok}},
        {"rigid_V_1000", {ok, ok}}};
    return table;
}
// Of the 23 cases, at least this many finish (the table above may not turn finishing cases
// into expected stops unnoticed).
constexpr int kFinishOnTheLattice = 20;
constexpr int kFinishOnTheHalfSpace = 20;

class StabilityMatrix : public ::testing::TestWithParam<MatrixCase> {};

// Runs the scene: a finished run must have finite results and a balance within 2 %; a stopped
// one a guard's message. Returns how it ended.
Outcome run_case(const wearsim::Scene& s, const std::string& name) {
    try {
        const wearsim::ImpactResult r = wearsim::run_impact(s);
        std::printf("%-22s finished: WV %.3e m^3, COR %.4f, balance %.2e, %lld steps of %.2e s, "
                    "omega dt %.3f\n",
                    name.c_str(), r.wear_volume, r.cor, r.energy_balance_error_max,
                    static_cast<long long>(r.steps), r.dt, r.max_omega_dt);
        for (double v : {r.wear_volume, r.wear_volume_normal, r.wear_volume_scratch, r.cor,
                         r.rebound_angle_deg, r.deviation_angle_deg, r.max_depth,
                         r.contact_time, r.energy_balance_error_max})
            EXPECT_TRUE(std::isfinite(v));
        EXPECT_LT(r.energy_balance_error_max, 0.02);
        EXPECT_GE(r.wear_volume, 0.0);
        EXPECT_GT(r.cor, 0.0);
        EXPECT_LE(r.cor, 1.0 + 1e-3);
        return Outcome::finishes;
    } catch (const wearsim::RunError& e) {
        std::printf("%-22s stopped: %s\n", name.c_str(), e.what());
        const Outcome guard = wearsim::test::guard_of(e.what());
        EXPECT_NE(guard, Outcome::unknown) << e.what();
        return guard;
    }
}

const Expected& expected_of(const std::string& name) {
    static const Expected none{Outcome::unknown, Outcome::unknown};
    const auto it = expected_outcomes().find(name);
    if (it == expected_outcomes().end()) {
        ADD_FAILURE() << name << ": no expected outcome (expected_outcomes)";
        return none;
    }
    return it->second;
}

TEST_P(StabilityMatrix, FinishesSoundlyOrStopsWithAGuard) {
    const Outcome o = run_case(wearsim::test::matrix_scene(GetParam()), GetParam().name);
    EXPECT_EQ(o, expected_of(GetParam().name).lattice);
}

// The same scenes on the elastic half-space (surface.elasticity = "half_space", issue 13).
TEST_P(StabilityMatrix, OnTheHalfSpaceFinishesSoundlyOrStopsWithAGuard) {
    wearsim::Scene s = wearsim::test::matrix_scene(GetParam());
    s.model.elasticity = wearsim::SurfaceElasticity::half_space;
    EXPECT_EQ(run_case(s, GetParam().name), expected_of(GetParam().name).half_space);
}

INSTANTIATE_TEST_SUITE_P(ExtremeScenes, StabilityMatrix,
                         ::testing::ValuesIn(wearsim::test::stability_matrix()),
                         [](const auto& info) { return info.param.name; });

// Every case has its expected outcome, no other is listed, and most finish.
TEST(StabilityGuards, EveryCaseExpectsAnOutcomeAndMostFinish) {
    const auto cases = wearsim::test::stability_matrix();
    EXPECT_EQ(expected_outcomes().size(), cases.size());
    int lattice = 0, half_space = 0;
    for (const MatrixCase& c : cases) {
        ASSERT_EQ(expected_outcomes().count(c.name), 1u) << c.name;
        lattice += expected_of(c.name).lattice == Outcome::finishes;
        half_space += expected_of(c.name).half_space == Outcome::finishes;
    }
    EXPECT_GE(lattice, kFinishOnTheLattice);
    EXPECT_GE(half_space, kFinishOnTheHalfSpace);
}

// The guards are told apart: each message names one.
TEST(StabilityGuards, EachGuardMessageIsRecognised) {
    using wearsim::test::guard_of;
    EXPECT_EQ(guard_of("the run reached run.max_steps = 100 steps (t = 1e-06 s) before the "
                       "particle left the surface; raise run.max_steps or check the scene"),
              Outcome::max_steps);
    EXPECT_EQ(guard_of("the particle moves 4.5 um per step, more than a tenth of "
                       "surface.sphere_radius: it could pass through contacts; use a time step of "
                       "at most 1e-9 s (or run.dt = \"auto\")"),
              Outcome::tunnelling);
    EXPECT_EQ(guard_of("the contact reached the edge of the surface patch at sphere (1 mm, 2 mm)"),
              Outcome::edge);
    EXPECT_EQ(guard_of("something else went wrong"), Outcome::unknown);
}

// A fixed dt far too large for the scene: the guards stop it and name a good one.
TEST(StabilityGuards, ATooLargeTimeStepStopsWithTheLargestGoodOne) {
    // a stiff contact (E = 10 TPa) at 1 m/s: omega dt = 0.77 at the eleventh step
    wearsim::Scene s = wearsim::test::fig5_oblique(90, 1.0);
    s.surface.youngs_modulus = 1e13;
    s.run.dt = 1e-6;
    try {
        wearsim::run_impact(s);
        FAIL() << "expected RunError";
    } catch (const wearsim::RunError& e) {
        std::printf("stiff contact: %s\n", e.what());
        EXPECT_NE(std::string(e.what()).find("too large for the contact stiffness"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("at most"), std::string::npos);
    }
    // the Fig. 4 particle at 10 us moves 450 um per step: it could pass through contacts
    s = wearsim::test::fig4_normal();
    s.run.dt = 1e-5;
    try {
        wearsim::run_impact(s);
        FAIL() << "expected RunError";
    } catch (const wearsim::RunError& e) {
        EXPECT_NE(std::string(e.what()).find("per step"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("at most"), std::string::npos) << e.what();
    }
}

}  // namespace
