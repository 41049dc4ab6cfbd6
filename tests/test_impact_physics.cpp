// Impact physics against closed forms (docs/model.md section 6) and the paper's claims.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "paper_scenes.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/kernels/contact.hpp"

namespace {

using wearsim::test::kDeg;
constexpr double kPi = 3.14159265358979323846;

double mass_of(const wearsim::Scene& s) {
    return s.projectile.density * 4.0 / 3.0 * kPi * std::pow(s.projectile.radius, 3);
}

// One sphere under the particle: the lattice spacing is so wide that no neighbour is reached,
// the hardness so high that nothing flows, no friction: a head-on elastic Hertz impact.
wearsim::Scene single_sphere(double e_star_rigid) {
    wearsim::Scene s = wearsim::test::fig5_oblique(90.0, 1.0);
    s.surface.spacing = 4 * s.projectile.radius;
    s.surface.rows = 3;
    s.surface.columns = 3;
    s.surface.hardness = 1e15;
    s.surface.friction = 0.0;
    s.projectile.rigid = e_star_rigid > 0;
    s.run.dt.reset();  // auto: t_c / 1000 here
    return s;
}

void expect_hertz(const wearsim::Scene& s, double e_star) {
    const double r_star = s.projectile.radius * s.surface.sphere_radius /
                          (s.projectile.radius + s.surface.sphere_radius);
    const double m = mass_of(s), v = s.impact.speed;
    const double delta_max = std::pow(15 * m * v * v / (16 * e_star * std::sqrt(r_star)), 0.4);
    const double t_c = 2.9432 * delta_max / v;
    const double f_max = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(delta_max, 1.5);
    const wearsim::ImpactResult r = wearsim::run_impact(s);
    std::printf("Hertz: delta_max %.6e (closed %.6e)  F_max %.6e (%.6e)  t_c %.6e (%.6e)  COR %.8f\n",
                r.max_depth, delta_max, r.max_normal_force, f_max, r.contact_time, t_c, r.cor);
    EXPECT_EQ(r.max_contacts, 1);
    EXPECT_NEAR(r.max_depth, delta_max, 0.01 * delta_max);  // the sphere never moves: depth = overlap
    EXPECT_NEAR(r.max_normal_force, f_max, 0.01 * f_max);
    EXPECT_NEAR(r.contact_time, t_c, 0.01 * t_c);
    EXPECT_NEAR(r.cor, 1.0, 1e-3);
    EXPECT_EQ(r.wear_volume, 0.0);
}

TEST(HertzClosedForm, SameMaterialParticle) {
    const wearsim::Scene s = single_sphere(0);
    expect_hertz(s, 200e9 / (2 * (1 - 0.3 * 0.3)));  // docs/model.md section 2 default
}

TEST(HertzClosedForm, RigidParticle) {
    const wearsim::Scene s = single_sphere(1);
    expect_hertz(s, 200e9 / (1 - 0.3 * 0.3));
}

// No friction, elastic, one sphere, 60 deg: the rebound mirrors the approach about the contact
// normal. The path aims at the sphere's top, but the first touch (10 um above it) is slightly
// before it, which tilts the normal: measured deviation -0.20 deg. No tangential law, so no spin
// at all, and nothing sideways.
TEST(HertzClosedForm, ObliqueFrictionlessReboundMirrorsTheApproach) {
    wearsim::Scene s = single_sphere(0);
    s.impact.angle = 60 * kDeg;
    const wearsim::ImpactResult r = wearsim::run_impact(s);
    EXPECT_NEAR(r.cor, 1.0, 1e-3);
    EXPECT_NEAR(r.deviation_angle_deg, 0.0, 0.5);
    EXPECT_LT(r.deviation_angle_deg, 0.0);  // the early touch tilts the rebound flatter
    EXPECT_EQ(r.energy_final.kinetic_rotational, 0.0);
    EXPECT_EQ(r.rebound_velocity[1], 0.0);
}

// Eq. 16: WV ~ m V^2/(2H), held between bounds that follow from the model itself:
//  - upper: a flowing sphere carries F_z > a_i H >= a_s H, so H WV <= E_wear <= E_0 (exact);
//  - lower: H WV / E_wear = 1 / (mean of F_z/(a_s H)) and F_z/(a_s H) exceeds 1 only by the
//    effective-area factor a_i/a_s = r/(r - h) <= r/(r - h_max) (Eq. A.1) and the explicit
//    rule's per-step overshoot 1.5 V dt/delta_f (< 2 % at 10 ns, engine/src/model/material.cpp);
//    and E_wear >= E_0 (1 - COR^2 - 0.01): after separation no strain energy is left, friction
//    is nil in a normal impact and the balance closes to 1 %.
// So ratio >= (1 - COR^2 - 0.01) / (1.02 r/(r - h_max)): about 0.8-0.9 here, and < 1.
struct Fig4Case {
    double speed, hardness;
};
void PrintTo(const Fig4Case& c, std::ostream* os) {
    *os << c.speed << " m/s, " << c.hardness / 1e9 << " GPa";
}
class Fig4Ratio : public ::testing::TestWithParam<Fig4Case> {};

TEST_P(Fig4Ratio, WearVolumeAgainstEq16) {
    const auto [v, h] = GetParam();
    const wearsim::Scene s = wearsim::test::fig4_normal(v, h);
    const wearsim::ImpactResult r = wearsim::run_impact(s);
    const double eq16 = mass_of(s) * v * v / (2 * h);
    const double ratio = r.wear_volume / eq16;
    const double e0 = r.energy_initial.total();
    std::printf("Fig. 4: V = %4.0f m/s, H = %.2f GPa: WV = %.4f mm^3, m V^2/(2H) = %.4f mm^3, "
                "ratio %.4f, E_wear/E0 %.4f, COR %.4f\n",
                v, h / 1e9, r.wear_volume * 1e9, eq16 * 1e9, ratio, r.energy_final.wear / e0, r.cor);
    EXPECT_LE(h * r.wear_volume, r.energy_final.wear);
    EXPECT_LE(r.energy_final.wear, e0);
    const double reach = s.projectile.radius + s.surface.sphere_radius;
    const double area_factor = reach / (reach - r.max_depth);
    EXPECT_GT(h * r.wear_volume / r.energy_final.wear, 1.0 / (1.02 * area_factor));
    EXPECT_GT(r.energy_final.wear / e0, 1.0 - r.cor * r.cor - 0.01);
    EXPECT_LT(ratio, 1.0);
    EXPECT_GT(ratio, (1.0 - r.cor * r.cor - 0.01) / (1.02 * area_factor));
    EXPECT_LE(r.wear_volume_scratch, 1e-9 * r.wear_volume);  // a normal impact does not scratch
    EXPECT_NEAR(r.wear_volume_normal, r.wear_volume, 1e-9 * r.wear_volume);
}

INSTANTIATE_TEST_SUITE_P(PaperFig4, Fig4Ratio,
                         ::testing::Values(Fig4Case{45, 1.7e9}, Fig4Case{30, 1.7e9},
                                           Fig4Case{15, 1.7e9}, Fig4Case{45, 0.85e9},
                                           Fig4Case{45, 3.4e9}),
                         [](const auto& info) {
                             return "V" + std::to_string(static_cast<int>(info.param.speed)) +
                                    "_H" + std::to_string(static_cast<int>(info.param.hardness / 1e7));
                         });

// Energy balance (docs/model.md section 5) within 1 % of E_0 at every step of the run.
TEST(EnergyBalance, NormalImpactFig4) {
    const wearsim::ImpactResult r = wearsim::run_impact(wearsim::test::fig4_normal());
    std::printf("Fig. 4 normal: balance error end %.2e, max %.2e\n", r.energy_balance_error,
                r.energy_balance_error_max);
    EXPECT_LT(r.energy_balance_error_max, 0.01);
    EXPECT_LE(r.energy_balance_error, r.energy_balance_error_max);
}

TEST(EnergyBalance, ObliqueImpactFig5At45Degrees) {
    const wearsim::ImpactResult r = wearsim::run_impact(wearsim::test::fig5_oblique(45));
    const double e0 = r.energy_initial.total();
    std::printf("Fig. 5 45 deg: balance error end %.2e, max %.2e; friction %.3f E0, wear %.4f E0, "
                "stiffness work %.4f E0\n",
                r.energy_balance_error, r.energy_balance_error_max, r.energy_final.friction / e0,
                r.energy_final.wear / e0, r.energy_final.stiffness_work / e0);
    EXPECT_LT(r.energy_balance_error_max, 0.01);
    EXPECT_GT(r.energy_final.friction, 0.05 * e0);  // friction matters here: the test has teeth
}

TEST(Fig5Oblique, WearGrowsWithSpeedAndIsNonZeroAt90Degrees) {
    double last = 0;
    for (double v : {30.0, 35.0, 40.0}) {
        const wearsim::ImpactResult r = wearsim::run_impact(wearsim::test::fig5_oblique(45, v));
        std::printf("Fig. 5: 45 deg, %2.0f m/s: WV = %.4e mm^3\n", v, r.wear_volume * 1e9);
        EXPECT_GT(r.wear_volume, last);
        last = r.wear_volume;
    }
    const wearsim::ImpactResult r90 = wearsim::run_impact(wearsim::test::fig5_oblique(90));
    EXPECT_GT(r90.wear_volume, 0.0);
    EXPECT_EQ(r90.wear_volume_scratch, 0.0);
}

TEST(Determinism, SameSceneTwiceIsBitIdentical) {
    const wearsim::Scene s = wearsim::test::fig5_oblique(30);
    const wearsim::ImpactResult a = wearsim::run_impact(s), b = wearsim::run_impact(s);
    auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
    EXPECT_TRUE(same(a.wear_volume, b.wear_volume));
    EXPECT_TRUE(same(a.wear_volume_normal, b.wear_volume_normal));
    EXPECT_TRUE(same(a.wear_volume_scratch, b.wear_volume_scratch));
    EXPECT_TRUE(same(a.cor, b.cor));
    EXPECT_TRUE(same(a.rebound_angle_deg, b.rebound_angle_deg));
    EXPECT_TRUE(same(a.max_depth, b.max_depth));
    EXPECT_TRUE(same(a.energy_balance_error, b.energy_balance_error));
    EXPECT_EQ(a.steps, b.steps);
    for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(same(a.rebound_velocity[k], b.rebound_velocity[k]));
        EXPECT_TRUE(same(a.rebound_angular_velocity[k], b.rebound_angular_velocity[k]));
    }
    ASSERT_EQ(a.surface.z.size(), b.surface.z.size());
    EXPECT_EQ(std::memcmp(a.surface.z.data(), b.surface.z.data(), a.surface.z.size() * sizeof(double)), 0);
}

TEST(Determinism, ReusedWorkspaceGivesTheSameBits) {
    wearsim::Workspace ws;
    const wearsim::Scene first = wearsim::test::fig5_oblique(60);
    const wearsim::Scene second = wearsim::test::fig5_oblique(30);
    wearsim::run_impact(first, ws);  // leaves a worn surface and springs behind
    const wearsim::ImpactResult reused = wearsim::run_impact(second, ws);
    const wearsim::ImpactResult fresh = wearsim::run_impact(second);
    EXPECT_EQ(std::memcmp(&reused.wear_volume, &fresh.wear_volume, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&reused.cor, &fresh.cor, sizeof(double)), 0);
    EXPECT_EQ(reused.steps, fresh.steps);
    EXPECT_EQ(std::memcmp(reused.surface.z.data(), fresh.surface.z.data(),
                          fresh.surface.z.size() * sizeof(double)), 0);
}

TEST(Guards, CraterAtThePatchEdgeStopsTheRun) {
    wearsim::Scene s = wearsim::test::fig4_normal();
    s.surface.rows = 15;
    s.surface.columns = 15;  // 9 mm wide: the 1 cm particle's contact reaches the edge
    try {
        wearsim::run_impact(s);
        FAIL() << "expected RunError";
    } catch (const wearsim::RunError& e) {
        EXPECT_NE(std::string(e.what()).find("edge of the surface patch"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("surface.rows"), std::string::npos);
    }
}

TEST(Guards, AimOffThePatchIsBadInput) {
    wearsim::Scene s = wearsim::test::fig5_oblique();
    s.impact.aim = {0.0, 0.02};  // the patch spans y in [-8.4, 8.4] mm
    try {
        wearsim::run_impact(s);
        FAIL() << "expected InputError";
    } catch (const wearsim::InputError& e) {
        EXPECT_EQ(e.key(), "impact.aim");
        EXPECT_NE(std::string(e.what()).find("on the surface patch"), std::string::npos);
    }
}

// The step cap, and nothing else, stops the run: the Fig. 5 impact finishes with a cap of its
// own step count, and one step less (or 100) stops it with the cap's message.
TEST(Guards, StepCapStopsTheRun) {
    wearsim::Scene s = wearsim::test::fig5_oblique();
    s.run.surface_snapshot = false;
    const std::int64_t steps = wearsim::run_impact(s).steps;
    ASSERT_GT(steps, 100);
    s.run.max_steps = steps;
    EXPECT_EQ(wearsim::run_impact(s).steps, steps);
    for (const std::int64_t cap : {steps - 1, std::int64_t{100}}) {
        s.run.max_steps = cap;
        try {
            wearsim::run_impact(s);
            ADD_FAILURE() << "run.max_steps = " << cap << ": expected RunError";
        } catch (const wearsim::RunError& e) {
            EXPECT_EQ(std::string(e.what()).rfind("the run reached run.max_steps = " +
                                                      std::to_string(cap) + " steps (t = ", 0),
                      0u)
                << e.what();
        }
    }
}

TEST(AutoTimeStep, RuleOnThePaperScenes) {
    // dt = min(t_c/1000, tol delta_f/V, 0.05 r_s/V) (engine/src/model/material.cpp)
    wearsim::Scene a = wearsim::test::fig4_normal(), b = wearsim::test::fig5_oblique();
    EXPECT_NEAR(wearsim::auto_time_step(a), 0.838e-9, 0.01e-9);
    EXPECT_NEAR(wearsim::auto_time_step(b), 2.71e-9, 0.01e-9);
    b.run.dt.reset();
    const wearsim::ImpactResult r = wearsim::run_impact(b);
    EXPECT_DOUBLE_EQ(r.dt, wearsim::auto_time_step(b));
    // auto-stepped Fig. 5 at 45 deg stays within the anchor's 2 % of the 10 ns LAMMPS result
    EXPECT_NEAR(r.wear_volume, 2.47848443564e-12, 0.02 * 2.47848443564e-12);
}

// run.tolerance: on the Fig. 4 scene the auto step meets the requested error of the wear
// volume, measured against the Richardson limit of dt/8 and dt/64 (first order in dt).
TEST(AutoTimeStep, MeetsTheToleranceOnTheFig4Scene) {
    wearsim::Scene s = wearsim::test::fig4_normal();
    s.run.dt.reset();
    s.run.tolerance = 1e-2;
    const wearsim::ImpactResult coarse = wearsim::run_impact(s);
    s.run.dt = coarse.dt / 8;
    const wearsim::ImpactResult fine = wearsim::run_impact(s);
    s.run.dt = coarse.dt / 64;
    const wearsim::ImpactResult finest = wearsim::run_impact(s);
    const double limit = finest.wear_volume + (finest.wear_volume - fine.wear_volume) / 7.0;
    const double error = std::abs(coarse.wear_volume / limit - 1.0);
    std::printf("tolerance 1e-2: dt %.3g s, WV %.6e, limit %.6e, error %.2e\n", coarse.dt,
                coarse.wear_volume, limit, error);
    EXPECT_LT(error, 1e-2);
    EXPECT_GT(error, 1e-3);  // and the step is not needlessly small
}

}  // namespace

namespace {

// wear.flow_rule = "return_map" (an option, not the paper's): the balance closes to 1 % and
// halving dt from 5 ns changes WV by less than 0.5 % on the Fig. 5 scene (measured 0.08 %).
TEST(ReturnMapFlowRule, ConvergesAndClosesTheBalance) {
    wearsim::Scene s = wearsim::test::fig5_oblique(45);
    s.model.flow_rule = wearsim::FlowRule::return_map;
    s.run.dt = 5e-9;
    const wearsim::ImpactResult coarse = wearsim::run_impact(s);
    s.run.dt = 2.5e-9;
    const wearsim::ImpactResult fine = wearsim::run_impact(s);
    std::printf("return map, Fig. 5 45 deg: WV %.6e (5 ns), %.6e (2.5 ns); balance %.2e\n",
                coarse.wear_volume, fine.wear_volume, fine.energy_balance_error_max);
    EXPECT_NEAR(coarse.wear_volume, fine.wear_volume, 0.005 * fine.wear_volume);
    EXPECT_LT(fine.energy_balance_error_max, 0.01);
    EXPECT_GT(fine.wear_volume, 0.0);
}

}  // namespace
