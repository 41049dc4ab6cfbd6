// Stability matrix (issue 6): extreme scenes with dt = "auto" either finish with finite
// results and an energy balance within 2 %, or stop with a guard's message. None may hang
// (CTest's timeout), crash or return a non-finite number.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "paper_scenes.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"

namespace {

using wearsim::test::kDeg;

struct MatrixCase {
    std::string name;
    std::function<void(wearsim::Scene&)> change;  // applied to the Fig. 5 scene
};
void PrintTo(const MatrixCase& c, std::ostream* os) { *os << c.name; }

// Guards have these messages (engine/src/stepper.hpp, impact.cpp): each names the remedy.
bool is_guard_message(const std::string& m) {
    for (const char* g : {"edge of the surface patch", "too large for the contact stiffness",
                          "energy balance is off", "passed through the sphere layer",
                          "moves ", "non-finite", "run.max_steps"})
        if (m.find(g) != std::string::npos) return true;
    return false;
}

class StabilityMatrix : public ::testing::TestWithParam<MatrixCase> {};

TEST_P(StabilityMatrix, FinishesSoundlyOrStopsWithAGuard) {
    wearsim::Scene s = wearsim::test::fig5_oblique();
    s.run.dt.reset();            // auto
    s.run.max_steps = 3'000'000;  // a bound on the time a case may take
    GetParam().change(s);
    try {
        const wearsim::ImpactResult r = wearsim::run_impact(s);
        std::printf("%-22s finished: WV %.3e m^3, COR %.4f, balance %.2e, %lld steps of %.2e s, "
                    "omega dt %.3f\n",
                    GetParam().name.c_str(), r.wear_volume, r.cor, r.energy_balance_error_max,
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
        std::printf("%-22s stopped: %s\n", GetParam().name.c_str(), e.what());
        EXPECT_TRUE(is_guard_message(e.what())) << e.what();
    }
}

void speed(wearsim::Scene& s, double v) { s.impact.speed = v; }

INSTANTIATE_TEST_SUITE_P(
    ExtremeScenes, StabilityMatrix,
    ::testing::Values(
        MatrixCase{"V_0_1", [](auto& s) { speed(s, 0.1); }},
        MatrixCase{"V_1", [](auto& s) { speed(s, 1); }},
        MatrixCase{"V_100", [](auto& s) { speed(s, 100); }},
        MatrixCase{"V_1000", [](auto& s) { speed(s, 1000); }},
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
            speed(s, 1000);
            s.surface.hardness = 1e7;
        }},
        MatrixCase{"V_0_1_H_50GPa", [](auto& s) {
            speed(s, 0.1);
            s.surface.hardness = 5e10;
        }},
        MatrixCase{"V_1000_grazing", [](auto& s) {
            speed(s, 1000);
            s.impact.angle = 0.5 * kDeg;
        }},
        MatrixCase{"V_1000_E_1GPa", [](auto& s) {
            speed(s, 1000);
            s.surface.youngs_modulus = 1e9;
        }},
        MatrixCase{"V_1000_E_10TPa", [](auto& s) {
            speed(s, 1000);
            s.surface.youngs_modulus = 1e13;
        }},
        MatrixCase{"V_1000_Rp_2rs", [](auto& s) {
            speed(s, 1000);
            s.projectile.radius = 2 * s.surface.sphere_radius;
        }},
        MatrixCase{"V_0_1_Rp_200rs", [](auto& s) {
            speed(s, 0.1);
            s.projectile.radius = 200 * s.surface.sphere_radius;
        }},
        MatrixCase{"rigid_V_1000", [](auto& s) {
            speed(s, 1000);
            s.projectile.rigid = true;
        }}),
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
