// Error against run time (wearsim/converge.hpp): the dt ladder of the paper's flow rule shows
// its first order, errors fall along the ladder, and the study does not depend on threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "paper_scenes.hpp"
#include "stability_cases.hpp"
#include "wearsim/error.hpp"
#include "wearsim/converge.hpp"

namespace {

TEST(Converge, TimeStepLadderOfTheFig4SceneIsFirstOrder) {
    wearsim::Scene s = wearsim::test::fig4_normal();
    s.run.dt.reset();
    // dt0 = 9.3 ns: a coarse, fast ladder (from 8.4 ns, tolerance 1e-2, the differences of the
    // three finest rungs are not monotone: the wear volume jitters with dt by a few 1e-4 as
    // flow decisions move between steps, engine/src/model/material.cpp)
    s.run.tolerance = 1e-2 / 0.9;
    wearsim::ConvergeOptions o;
    o.dt_levels = 4;
    o.resolution_levels = 0;
    const wearsim::ConvergeStudy study = wearsim::run_convergence(s, o);
    const wearsim::ConvergeLadder& c = study.ladder("dt");
    ASSERT_EQ(c.rungs.size(), 4u);
    for (const auto& r : c.rungs)
        std::printf("dt %.3g s: WV %.6e, error %.2e\n", r.dt, r.wear_volume, r.error_wear_volume);
    std::printf("observed order %.3f, Richardson %d\n", c.observed_order, c.richardson);
    EXPECT_TRUE(c.richardson);
    // the explicit flow rule is first order in dt; this coarse ladder is not yet asymptotic
    // (measured 1.47), hence the wide band
    EXPECT_GT(c.observed_order, 0.6);
    EXPECT_LT(c.observed_order, 1.6);
    for (std::size_t k = 1; k < c.rungs.size(); ++k)
        EXPECT_LT(c.rungs[k].error_wear_volume, c.rungs[k - 1].error_wear_volume);
    EXPECT_LT(c.rungs.front().error_wear_volume, 1e-2);  // the tolerance asked for
    EXPECT_DOUBLE_EQ(c.rungs[1].dt, 0.5 * c.rungs[0].dt);
}

TEST(Converge, AimAveragedLaddersDoNotDependOnTheThreadCount) {
    wearsim::Scene s = wearsim::test::fig5_oblique(45);
    s.run.dt.reset();
    wearsim::ConvergeOptions o;
    o.dt_levels = 2;
    o.resolution_levels = 2;
    o.aims = 4;
    o.threads = 1;
    const wearsim::ConvergeStudy one = wearsim::run_convergence(s, o);
    o.threads = 2;
    const wearsim::ConvergeStudy two = wearsim::run_convergence(s, o);
    for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(std::memcmp(&one.ladder("dt").rungs[k].wear_volume,
                              &two.ladder("dt").rungs[k].wear_volume, 8), 0);
        EXPECT_EQ(std::memcmp(&one.ladder("resolution").rungs[k].wear_volume,
                              &two.ladder("resolution").rungs[k].wear_volume, 8), 0);
    }
    // the finer lattice keeps the patch: rows and columns grow by sqrt(2)
    EXPECT_EQ(one.ladder("resolution").rungs[1].rows, 253);
    EXPECT_EQ(one.ladder("resolution").rungs[1].columns, 40);
    EXPECT_NEAR(one.ladder("resolution").rungs[1].sphere_radius, 0.25e-3 / std::sqrt(2.0), 1e-15);
}

}  // namespace

namespace {

using wearsim::test::MatrixCase;

bool listed(const std::string& name, std::initializer_list<const char*> names) {
    for (const char* n : names)
        if (name == n) return true;
    return false;
}

// dt = "auto" against run.tolerance = 1e-3 on the finishing cases of the stability matrix
// (tests/stability_cases.hpp): the dt ladder auto, /2, /4, /8 and the error of the wear volume at
// the auto step against the ladder's reference (Richardson where the order allows). Single aims:
// the aim average of 16 gives the same verdicts on the wearing cases (docs/accuracy.md, "dt = auto").
//  - stopped by a guard in tests/test_stability.cpp, not run here: Rp_200rs (patch edge),
//    V_1000_H_10MPa (step cap);
//  - H_10MPa takes 2.7 million steps per run (16 s for the ladder): only with
//    WEARSIM_LONG_TESTS=1 (measured: error 1.2e-4 with auto, /2, /4);
//  - V_1000_E_10TPa (620,000 steps per run): the ladder auto, /2, /4 only;
//  - V_1000_E_1GPa misses (5-9 %: the flow overlap is 13 r_s, the wear volume converges with
//    order 0.6): the scene warns about it, and the test checks the warning.
class AutoStepOnTheStabilityMatrix : public ::testing::TestWithParam<MatrixCase> {};

TEST_P(AutoStepOnTheStabilityMatrix, MeetsTheToleranceOrTheSceneWarns) {
    const std::string name = GetParam().name;
    if (listed(name, {"Rp_200rs", "V_1000_H_10MPa"}))
        GTEST_SKIP() << "stops with a guard (StabilityMatrix)";
    const char* long_tests = std::getenv("WEARSIM_LONG_TESTS");
    if (listed(name, {"H_10MPa"}) && !(long_tests && std::string(long_tests) == "1"))
        GTEST_SKIP() << "16 s: run with WEARSIM_LONG_TESTS=1";
    wearsim::Scene s = wearsim::test::matrix_scene(GetParam());
    s.run.max_steps = 20'000'000;
    wearsim::ConvergeOptions o;
    o.dt_levels = listed(name, {"V_1000_E_10TPa", "H_10MPa"}) ? 3 : 4;
    const std::vector<wearsim::AutoStepCheck> checks = wearsim::check_auto_time_step(s, o);
    ASSERT_EQ(checks.size(), 1u);
    const wearsim::AutoStepCheck& c = checks.front();
    std::printf("%-22s dt %.3e s: WV %.4e m^3, error %.2e (%s, order %.2f): %s\n", name.c_str(),
                c.dt, c.value, c.error, c.richardson ? "Richardson" : "finest rung",
                c.observed_order, c.meets ? "meets 1e-3" : "misses 1e-3");
    if (listed(name, {"V_1000_E_1GPa"})) {
        // Out of the resolved range: where it finishes it misses; it may also stop with the
        // guard of the sphere layer (whether it does depends on rounding at this dt).
        if (c.status == "ok")
            EXPECT_FALSE(c.meets);
        else
            EXPECT_NE(c.status.find("passed through the sphere layer"), std::string::npos)
                << c.status;
        bool warned = false;
        for (const std::string& w : wearsim::scene_warnings(s))
            warned = warned || w.find("may miss run.tolerance") != std::string::npos;
        EXPECT_TRUE(warned);
    } else {
        ASSERT_EQ(c.status, "ok");
        EXPECT_TRUE(c.meets) << "error " << c.error;
    }
}

INSTANTIATE_TEST_SUITE_P(ExtremeScenes, AutoStepOnTheStabilityMatrix,
                         ::testing::ValuesIn(wearsim::test::stability_matrix()),
                         [](const auto& info) { return info.param.name; });

// The impact rule's flow constant c (engine/src/model/material.cpp, impact_flow_error_constant):
// exactly 1 on every scene of the paper's lattice, so their automatic steps are today's
// tol delta_f / V bit for bit; max(0.8 sin^2(theta), 0.1) where the lattice resolves the
// contact (N >= 30 spheres across the plastic contact), linear in N from N = 20.
TEST(AutoTimeStep, PaperLatticeKeepsTheFlowConstantOfOne) {
    std::vector<wearsim::Scene> paper;
    for (const double v : {5.0, 10.0, 15.0, 30.0, 45.0})
        for (const double h : {0.85e9, 1.7e9, 3.4e9}) paper.push_back(wearsim::test::fig4_normal(v, h));
    for (double angle = 5; angle <= 90; angle += 2.5)
        for (const double v : {30.0, 35.0, 40.0})
            for (const double mu_a : {0.1, 0.15, 0.25})
                paper.push_back(wearsim::test::fig5_oblique(angle, v, mu_a));
    for (wearsim::Scene& s : paper) {
        s.run.dt.reset();
        EXPECT_EQ(wearsim::impact_flow_error_constant(s), 1.0);
        EXPECT_EQ(wearsim::auto_time_step(s),
                  std::min(s.run.tolerance * wearsim::flow_overlap(s) / s.impact.speed,
                           0.05 * s.surface.sphere_radius / s.impact.speed));
        s.surface.rows.reset();  // the unbounded lattice: the same rule
        s.surface.columns.reset();
        EXPECT_EQ(wearsim::impact_flow_error_constant(s), 1.0);
    }
    // the most resolved of them, Fig. 4 at 0.85 GPa: 15.8 spheres across, below the 20 where
    // the fine branch starts
    EXPECT_NEAR(wearsim::auto_time_step(wearsim::test::fig4_normal(45, 0.85e9)), 0.53e-9, 0.01e-9);
    // Fig. 5 at r_s = 7.8 um: the fine branch at every angle of the 15-90 deg curve
    wearsim::Scene f = wearsim::test::fig5_oblique(45);
    f.surface.sphere_radius = 7.8e-6;
    f.surface.spacing = 2.4 * 7.8e-6;
    EXPECT_DOUBLE_EQ(wearsim::impact_flow_error_constant(f), 0.4);
    f.impact.angle = 90 * wearsim::test::kDeg;
    EXPECT_DOUBLE_EQ(wearsim::impact_flow_error_constant(f), 0.8);
    f.impact.angle = 15 * wearsim::test::kDeg;  // 30.4 spheres across: the floor
    EXPECT_DOUBLE_EQ(wearsim::impact_flow_error_constant(f), 0.1);
    // between the branches: Fig. 5 at 90 deg, r_s = 15.6 um has N = 30.1; at 19.5 um, 24
    f.impact.angle = 90 * wearsim::test::kDeg;
    f.surface.sphere_radius = 19.5e-6;
    f.surface.spacing = 2.4 * 19.5e-6;
    const double c = wearsim::impact_flow_error_constant(f);
    EXPECT_GT(c, 0.8);
    EXPECT_LT(c, 1.0);
}

// The fine branch on a dt ladder (docs/accuracy.md, "dt = auto on fine lattices"): Fig. 5 on
// the unbounded lattice at r_s = 12.5 um (N = 31.6 at 45 deg, 37.6 at 90), dt auto, /2, /4,
// 2 aims (on this lattice the aims' constants agree to 5 %), the error of the wear volume at the
// auto step against the ladder's Richardson limit. Measured (2 aims): 6.1e-4 at 45 deg
// (c = 0.4; measured constant 0.245), 8.1e-4 at 90 deg (c = 0.8; 0.645). Fails for a rule
// 25 % less cautious at 90 deg; and the error is above 0.4 tol: the rule does use its margin.
TEST(AutoTimeStep, FineLatticeRuleMeetsTheTolerance) {
    for (const double angle : {45.0, 90.0}) {
        wearsim::Scene s = wearsim::test::fig5_oblique(angle);
        s.surface.rows.reset();
        s.surface.columns.reset();
        s.surface.sphere_radius = 12.5e-6;
        s.surface.spacing = 2.4 * 12.5e-6;
        s.run.dt.reset();
        s.run.surface_snapshot = false;
        EXPECT_DOUBLE_EQ(wearsim::impact_flow_error_constant(s), angle == 90 ? 0.8 : 0.4);
        wearsim::ConvergeOptions o;
        o.dt_levels = 3;
        o.aims = 2;
        const std::vector<wearsim::AutoStepCheck> checks = wearsim::check_auto_time_step(s, o);
        ASSERT_EQ(checks.size(), 1u);
        const wearsim::AutoStepCheck& c = checks.front();
        std::printf("%2.0f deg, r_s 12.5 um: auto dt %.4g ns, WV %.6e m^3, error %.2e (%s, order "
                    "%.2f)\n",
                    angle, c.dt * 1e9, c.value, c.error, c.richardson ? "Richardson" : "finest rung",
                    c.observed_order);
        ASSERT_EQ(c.status, "ok");
        EXPECT_TRUE(c.richardson);
        EXPECT_TRUE(c.meets) << "error " << c.error;
        EXPECT_GT(c.error, 0.4 * c.tolerance);
    }
}

// The Fig. 10 scratch (tests: 10 mm at 5 and 21 kN, fit 5-10 mm; docs/accuracy.md: 30 mm, fit 10-30 mm):
// dt = "auto" is 1.58 us, set by the indenter's frequency on its contacts at 21 kN.
wearsim::Scene fig10_short(double distance, std::array<double, 2> window) {
    wearsim::Scene s = wearsim::test::fig10_scratch(distance);
    s.run.dt.reset();
    s.indentation->aim = {-40e-3, 0.0};
    s.scratch->loads = {5000, 21000};
    s.scratch->fit_window = window;
    return s;
}

TEST(AutoTimeStep, ScratchRule) {
    // dt = min(tol delta_f / (0.1 V_x), 0.25 / omega_F) (engine/src/model/material.cpp)
    wearsim::Scene s = fig10_short(10e-3, {5e-3, 10e-3});
    EXPECT_NEAR(wearsim::flow_overlap(s), 37.7e-6, 0.1e-6);
    EXPECT_NEAR(wearsim::auto_time_step(s), 1.584e-6, 0.002e-6);  // 21 kN: the omega term
    s.scratch->loads = {5000};
    EXPECT_NEAR(wearsim::auto_time_step(s), 1.89e-6, 0.01e-6);  // the flow term
    s.run.tolerance = 1e-4;
    EXPECT_NEAR(wearsim::auto_time_step(s), 0.189e-6, 0.001e-6);
    s.run.dt = 1e-6;  // a given step is kept
    EXPECT_EQ(wearsim::time_step(s), 1e-6);
}

// A scratch scene's ladders: one per load, over WV/x, F_x and depth; the auto step meets the
// tolerance of WV/x at both loads (measured on 10 mm: errors below 3e-4).
TEST(Converge, ScratchLaddersAndTheAutoStep) {
    const wearsim::Scene s = fig10_short(10e-3, {5e-3, 10e-3});
    wearsim::ConvergeOptions o;
    o.dt_levels = 4;
    o.resolution_levels = 0;
    const std::vector<wearsim::AutoStepCheck> checks = wearsim::check_auto_time_step(s, o);
    ASSERT_EQ(checks.size(), 2u);
    for (const wearsim::AutoStepCheck& c : checks) {
        std::printf("scratch %g N: auto dt %.3g s, WV/x %.6e, error %.2e, F_x error %.2e\n",
                    c.load, c.dt, c.value, c.error, c.error_lateral_force);
        EXPECT_EQ(c.status, "ok");
        EXPECT_TRUE(c.meets) << c.load;
        EXPECT_LT(c.error_lateral_force, 1e-3) << c.load;
    }
    EXPECT_EQ(checks[0].load, 5000);
    EXPECT_EQ(checks[1].load, 21000);
    // WV/x grows faster than the load (Fig. 10: 16 times from 5 to 21 kN over 20-80 mm; 10 times
    // over this window, still in the transition from the indentation)
    EXPECT_GT(checks[1].value, 5 * checks[0].value);
}

// The resolution ladder of a scratch keeps the patch and the scratch, and is written per load.
TEST(Converge, ScratchResolutionLadder) {
    wearsim::Scene s = fig10_short(4e-3, {2e-3, 4e-3});
    s.scratch->loads = {5000};
    wearsim::ConvergeOptions o;
    o.dt_levels = 0;
    o.resolution_levels = 2;
    const wearsim::ConvergeStudy c = wearsim::run_convergence(s, o);
    ASSERT_EQ(c.ladders.size(), 1u);
    const wearsim::ConvergeLadder& l = c.ladder("resolution", 5000);
    ASSERT_EQ(l.rungs.size(), 2u);
    EXPECT_EQ(l.quantity, "wear_rate");
    for (const auto& r : l.rungs) {
        EXPECT_EQ(r.status, "ok");
        EXPECT_GT(r.wear_rate, 0);
        EXPECT_GT(r.lateral_force, 0);
        EXPECT_TRUE(std::isnan(r.cor));
        std::printf("r_s %.4g mm: dt %.3g s, WV/x %.6e, F_x %.2f, depth %.2f um\n",
                    r.sphere_radius * 1e3, r.dt, r.wear_rate, r.lateral_force, r.depth * 1e6);
    }
    EXPECT_EQ(l.rungs[1].rows, 253);
    EXPECT_THROW(wearsim::run_convergence(s, [] {
                     wearsim::ConvergeOptions a;
                     a.aims = 4;
                     return a;
                 }()),
                 wearsim::InputError);
}

}  // namespace

namespace {

// The resolution ladder reports a limit for every quantity (WV, its parts, COR, rebound and
// deviation angles), accepts more than a dozen rungs on a patch sized to the crater, and
// refuses a ladder whose finest rung would not fit in memory.
TEST(Converge, ResolutionLadderHasALimitForEveryQuantity) {
    wearsim::Scene s = wearsim::test::fig5_oblique(90);
    s.surface.rows = 31;  // 16 mm x 9 mm: a patch just large enough for the crater
    s.surface.columns = 15;
    s.run.dt.reset();
    wearsim::ConvergeOptions o;
    o.dt_levels = 0;
    o.resolution_levels = 5;  // 250 um to 62.5 um
    o.aims = 2;
    const wearsim::ConvergeStudy c = wearsim::run_convergence(s, o);
    const wearsim::ConvergeLadder& l = c.ladder("resolution");
    ASSERT_EQ(l.rungs.size(), 5u);
    std::vector<std::string> names;
    for (const wearsim::ConvergeLimit& q : l.limits) names.push_back(q.quantity);
    EXPECT_EQ(names, (std::vector<std::string>{"wear_volume", "wear_volume_normal",
                                               "wear_volume_scratch", "cor",
                                               "rebound_angle_deg", "deviation_angle_deg"}));
    EXPECT_EQ(l.limits.front().value, l.reference);
    for (const wearsim::ConvergeRung& r : l.rungs) {
        EXPECT_EQ(r.status, "ok");
        // a normal impact: all of the wear is normal; an off-centre aim tilts the rebound a
        // little off the normal (the mean over 8 aims is -0.75 deg at 250 um and falls to 0
        // as the lattice is refined, docs/accuracy.md), never past it (theta_r <= 90 deg)
        EXPECT_DOUBLE_EQ(r.wear_volume_normal, r.wear_volume);
        EXPECT_LE(r.deviation_angle_deg, 0.0);
        EXPECT_GT(r.deviation_angle_deg, -2.0);
        EXPECT_GT(r.estimated_error, 0.0);
    }
    // the estimate falls as the lattice is refined (delta_f / max_depth ~ r_s)
    EXPECT_LT(l.rungs.back().estimated_error, 0.6 * l.rungs.front().estimated_error);

    o.resolution_levels = 17;
    EXPECT_THROW(wearsim::run_convergence(s, o), wearsim::InputError);
    o.resolution_levels = 0;  // and o.dt_levels = 0: a study of nothing was "done" with status 0
    EXPECT_THROW(wearsim::run_convergence(s, o), wearsim::InputError);
    o.resolution_levels = 14;  // the paper's 179 x 28 patch would reach 4e7 spheres
    EXPECT_THROW(wearsim::run_convergence(wearsim::test::fig5_oblique(90), o),
                 wearsim::InputError);
}

}  // namespace
