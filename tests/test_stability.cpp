// Stability matrix (issue 6): extreme scenes with dt = "auto" either finish with finite
// results and an energy balance within 2 %, or stop with a guard's message. None may hang
// (CTest's timeout), crash or return a non-finite number.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "stability_cases.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"

namespace {

using wearsim::test::MatrixCase;

// Guards have these messages (engine/src/step/stepper.hpp, impact.cpp): each names the remedy.
bool is_guard_message(const std::string& m) {
    for (const char* g : {"edge of the surface patch", "too large for the contact stiffness",
                          "energy balance is off", "passed through the sphere layer",
                          "moves ", "non-finite", "run.max_steps",
                          "half-space contact problem did not converge",
                          "sank too deep for the elastic half-space"})
        if (m.find(g) != std::string::npos) return true;
    return false;
}

class StabilityMatrix : public ::testing::TestWithParam<MatrixCase> {};

void finishes_soundly_or_stops_with_a_guard(const wearsim::Scene& s, const std::string& name) {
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
    } catch (const wearsim::RunError& e) {
        std::printf("%-22s stopped: %s\n", name.c_str(), e.what());
        EXPECT_TRUE(is_guard_message(e.what())) << e.what();
    }
}

TEST_P(StabilityMatrix, FinishesSoundlyOrStopsWithAGuard) {
    finishes_soundly_or_stops_with_a_guard(wearsim::test::matrix_scene(GetParam()),
                                           GetParam().name);
}

// The same scenes on the elastic half-space (surface.elasticity = "half_space", issue 13).
TEST_P(StabilityMatrix, OnTheHalfSpaceFinishesSoundlyOrStopsWithAGuard) {
    wearsim::Scene s = wearsim::test::matrix_scene(GetParam());
    s.model.elasticity = wearsim::SurfaceElasticity::half_space;
    finishes_soundly_or_stops_with_a_guard(s, GetParam().name);
}

INSTANTIATE_TEST_SUITE_P(ExtremeScenes, StabilityMatrix,
                         ::testing::ValuesIn(wearsim::test::stability_matrix()),
                         [](const auto& info) { return info.param.name; });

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
