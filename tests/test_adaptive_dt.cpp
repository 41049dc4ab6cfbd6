// run.dt = "adaptive" (kernels/adaptive_step.hpp; docs/accuracy.md, "dt = adaptive"): the rule
// by hand, its wear volume against the dt-ladder limit on the paper's lattice, its step count
// against dt = "auto", and its determinism (both step loops, threads, a reused workspace). That
// dt = "auto" is unchanged is the golden outputs' test (tests/golden/golden.py).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "model/adaptive_step.hpp"
#include "paper_scenes.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/kernels/adaptive_step.hpp"
#include "wearsim/output.hpp"
#include "wearsim/scene.hpp"

namespace {

using wearsim::Scene;
using wearsim::kernels::AdaptiveStepBounds;
using wearsim::kernels::AdaptiveStepState;
using wearsim::kernels::adaptive_time_step;

Scene adaptive(Scene s) {
    s.run.dt.reset();
    s.run.dt_adaptive = true;
    return s;
}
Scene with_auto(Scene s) {
    s.run.dt.reset();
    s.run.dt_adaptive = false;
    return s;
}
Scene with_dt(Scene s, double dt) {
    s.run.dt = dt;
    s.run.dt_adaptive = false;
    return s;
}
wearsim::ImpactResult run(Scene s, wearsim::StepLoop loop = wearsim::StepLoop::neighbour_list) {
    s.execution.step_loop = loop;
    return wearsim::run_impact(s);
}

// ---- the rule by hand ----------------------------------------------------------------------

AdaptiveStepBounds hand_bounds() {
    AdaptiveStepBounds b;
    b.contact_time_step = 1e-6;
    b.flow_length = 2e-9;     // [m]
    b.first_flow_speed = 10;  // [m/s]: dt = "auto"'s flow term 2e-10 s
    b.lateral_weight = 0.1;
    b.travel = 1e-6;          // [m]
    b.omega_dt = 0.03;
    return b;
}

TEST(AdaptiveStepKernel, EachStateByHand) {
    const AdaptiveStepBounds b = hand_bounds();
    AdaptiveStepState s;
    // approach: in contact, moving down, nothing flowing: dt = "auto"'s flow term
    s.vz = -6;
    s.vh = 8;
    s.contacts = 3;
    EXPECT_DOUBLE_EQ(adaptive_time_step(b, s), 2e-9 / 10);
    // flow: w = sqrt(6^2 + (0.1 * 8)^2)
    s.flowing_vertical = 1;
    EXPECT_DOUBLE_EQ(adaptive_time_step(b, s), 2e-9 / std::sqrt(36.0 + 0.64));
    // flowing laterally while moving up: only the lateral part, w = 0.1 * 20
    s.vz = 2;
    s.vh = 20;
    s.flowing_vertical = 0;
    s.flowing_lateral = 2;
    EXPECT_DOUBLE_EQ(adaptive_time_step(b, s), 2e-9 / 2.0);
    // ... but w at least kappa w_0 = 1: the step at most 1 / kappa times the first contact's
    s.vh = 8;
    EXPECT_DOUBLE_EQ(adaptive_time_step(b, s), 2e-9 / 1.0);
    // unloading: moving up, nothing flowing: the travel bound 1e-6 / |v| binds
    s.flowing_lateral = 0;
    EXPECT_DOUBLE_EQ(adaptive_time_step(b, s), 1e-6 / std::sqrt(4.0 + 64.0));
    // ... or the stability bound sqrt(tol) / omega
    s.omega = 1e6;
    EXPECT_DOUBLE_EQ(adaptive_time_step(b, s), 0.03 / 1e6);
    // ... or t_c / 1000 of a slow particle
    s.omega = 0;
    s.vz = 1e-3;
    s.vh = 0;
    EXPECT_DOUBLE_EQ(adaptive_time_step(b, s), 1e-6);
    // free flight before the first contact: half the time to the highest sphere top
    AdaptiveStepState f;
    f.vz = -6;
    f.vh = 8;
    f.before_first_contact = true;
    f.gap = 3e-6;
    EXPECT_DOUBLE_EQ(adaptive_time_step(b, f), 0.5 * 3e-6 / 6);
    // ... but not less than the contact's step once the gap is small
    f.gap = 1e-9;
    EXPECT_DOUBLE_EQ(adaptive_time_step(b, f), 2e-10);
    // after a contact (a bounce that leaves the surface) the gap does not count
    f.gap = 3e-6;
    f.before_first_contact = false;
    EXPECT_DOUBLE_EQ(adaptive_time_step(b, f), 2e-10);
}

TEST(AdaptiveStepKernel, BoundsAreThoseOfAuto) {
    // The approach step is dt = "auto"'s flow term, and the other terms are auto's, so the step
    // of the first contact is auto's dt (on the paper's Fig. 5 scene the flow term binds).
    const Scene s = adaptive(wearsim::test::fig5_oblique(45));
    const AdaptiveStepBounds b = wearsim::detail::adaptive_step_bounds(s);
    const double dt_auto = wearsim::auto_time_step(s);
    EXPECT_NEAR(b.flow_length / b.first_flow_speed, dt_auto, 1e-14 * dt_auto);
    EXPECT_GE(b.contact_time_step, dt_auto);
    EXPECT_GE(b.travel / s.impact.speed, dt_auto);
    EXPECT_DOUBLE_EQ(b.omega_dt, std::sqrt(s.run.tolerance));
    EXPECT_DOUBLE_EQ(b.lateral_weight, std::sqrt(2.0 * wearsim::plastic_penetration(s) / 3e-3));
}

// ---- accuracy and cost against fixed steps ---------------------------------------------------

// The wear volume of the fixed-dt ladder's limit: Richardson on dt_auto / 8 and / 16 (the
// paper's flow rule is first order in dt: docs/performance.md, "Fine lattices").
double ladder_limit(const Scene& s) {
    const double dt = wearsim::auto_time_step(with_auto(s));
    const double w8 = run(with_dt(s, dt / 8)).wear_volume;
    const double w16 = run(with_dt(s, dt / 16)).wear_volume;
    return 2.0 * w16 - w8;
}

struct AccuracyCase {
    const char* name;
    Scene scene;
};
void PrintTo(const AccuracyCase& c, std::ostream* os) { *os << c.name; }

class AdaptiveDtAccuracy : public ::testing::TestWithParam<AccuracyCase> {};

// On the paper's lattice (R_p / r_s = 12-40, a hundred contacts). dt = "auto" errs by 2e-4 to
// 7.5e-4 here at run.tolerance = 1e-3, and by 6e-3 at 30 deg (a single aim near the flow
// threshold: few spheres flow, and each flow decision shows in WV). "adaptive" keeps every
// step's overshoot at auto's first-contact level, where auto's step keeps it lower later on, so
// its error is nearer the tolerance: measured 2e-5 to 1.1e-3 (docs/accuracy.md, "dt =
// adaptive"); the bound is 1.5 tol. It fails at 30 deg (2.4 %) if the approach step takes the
// current flow speed instead of the first contact's (kernels/adaptive_step.hpp).
TEST_P(AdaptiveDtAccuracy, WearVolumeWithinTheToleranceOfTheLadderLimitInFewerSteps) {
    const Scene& s = GetParam().scene;
    const double limit = ladder_limit(s);
    const auto a = run(adaptive(s));
    const auto fixed = run(with_auto(s));
    std::printf("%-10s limit %.9g  auto %.9g (%+.1e, %lld steps)  adaptive %.9g (%+.1e, %lld steps)\n",
                GetParam().name, limit, fixed.wear_volume, fixed.wear_volume / limit - 1,
                static_cast<long long>(fixed.steps), a.wear_volume, a.wear_volume / limit - 1,
                static_cast<long long>(a.steps));
    EXPECT_NEAR(a.wear_volume / limit - 1.0, 0.0, 1.5 * s.run.tolerance);
    EXPECT_LT(static_cast<double>(a.steps), 0.7 * static_cast<double>(fixed.steps));
    // the shortest step is the first contact's, dt = "auto"'s
    EXPECT_NEAR(a.dt, fixed.dt, 1e-12 * fixed.dt);
    EXPECT_NEAR(a.cor, fixed.cor, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(
    PaperLattice, AdaptiveDtAccuracy,
    ::testing::Values(AccuracyCase{"fig4", wearsim::test::fig4_normal()},
                      AccuracyCase{"fig5_45deg", wearsim::test::fig5_oblique(45)},
                      AccuracyCase{"fig5_30deg", wearsim::test::fig5_oblique(30)}),
    [](const auto& info) { return std::string(info.param.name); });

// ---- determinism ------------------------------------------------------------------------------

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

using Fields = std::vector<std::pair<std::string, double>>;
Fields scalar_fields(const wearsim::ImpactResult& r) {
    Fields out;
    wearsim::visit_scalar_results(r, [&out](const std::string& name, auto v) {
        if (name != "wall_time") out.emplace_back(name, static_cast<double>(v));
    });
    return out;
}

void expect_identical(const wearsim::ImpactResult& a, const wearsim::ImpactResult& b) {
    const Fields x = scalar_fields(a), y = scalar_fields(b);
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t k = 0; k < x.size(); ++k)
        EXPECT_EQ(bits(x[k].second), bits(y[k].second)) << x[k].first;
    ASSERT_EQ(a.surface.z.size(), b.surface.z.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.surface.z.size(); ++i) differ += bits(a.surface.z[i]) != bits(b.surface.z[i]);
    EXPECT_EQ(differ, 0u);
}

// The two step loops take the same steps (the step is a function of the state, which they agree
// on to rounding) and agree as they do at a fixed dt (tests/test_step_loops.cpp: 1e-9).
TEST(AdaptiveDt, BothStepLoopsTakeTheSameStepsAndAgree) {
    for (const Scene& s0 : {wearsim::test::fig5_oblique(45), wearsim::test::fig4_normal()}) {
        const Scene s = adaptive(s0);
        const auto fast = run(s, wearsim::StepLoop::neighbour_list);
        const auto ref = run(s, wearsim::StepLoop::reference);
        EXPECT_EQ(fast.steps, ref.steps);
        EXPECT_NEAR(fast.wear_volume, ref.wear_volume, 1e-9 * ref.wear_volume);
        EXPECT_NEAR(fast.contact_time, ref.contact_time, 1e-9 * ref.contact_time);
        EXPECT_NEAR(fast.cor, ref.cor, 1e-9 * ref.cor);
        EXPECT_NEAR(fast.max_depth, ref.max_depth, 1e-9 * ref.max_depth);
        EXPECT_NEAR(fast.crater_depth, ref.crater_depth, 1e-9 * ref.crater_depth);
        EXPECT_NEAR(fast.rebound_angle_deg, ref.rebound_angle_deg, 1e-9 * 90);
        EXPECT_EQ(bits(fast.dt), bits(ref.dt));  // the first contact's step
    }
}

// Impacts on a reused workspace (after another impact), on other threads at once, and again:
// the same bits. (An impact has no saved state to resume from: a stream's resume is tested in
// tests/test_stream.cpp and tests/test_build_up.cpp; the step is a function of the particle, the
// step's contacts and whether the impact has touched yet, all of which a run recomputes.)
TEST(AdaptiveDt, SameBitsOnAReusedWorkspaceAndOnOtherThreads) {
    const Scene s = adaptive(wearsim::test::fig5_oblique(45));
    const auto once = run(s);
    wearsim::Workspace ws;
    (void)wearsim::run_impact(adaptive(wearsim::test::fig5_oblique(60)), ws);
    expect_identical(wearsim::run_impact(s, ws), once);
    std::vector<wearsim::ImpactResult> on_threads(2);
    {
        std::vector<std::thread> threads;
        for (auto& r : on_threads) threads.emplace_back([&] { r = run(s); });
        for (auto& t : threads) t.join();
    }
    for (const auto& r : on_threads) expect_identical(r, once);
}

// ---- where it is refused ----------------------------------------------------------------------

void expect_refused(const Scene& s, const std::string& expected_part) {
    try {
        wearsim::validate(s);
        FAIL() << "accepted";
    } catch (const wearsim::InputError& e) {
        EXPECT_EQ(e.key(), "run.dt");
        EXPECT_NE(std::string(e.what()).find(expected_part), std::string::npos) << e.what();
    }
}

TEST(AdaptiveDt, RefusedWhereItIsNotBuilt) {
    Scene clump = adaptive(wearsim::test::fig5_oblique(45));
    clump.projectile.shape = "dimer";
    expect_refused(clump, "clump");
    Scene half_space = adaptive(wearsim::test::half_space_impact(0.6e-3, 10, 1.7e9));
    expect_refused(half_space, "half_space");
    Scene stream = adaptive(wearsim::test::fig5_oblique(45));
    wearsim::StreamSpec st;
    st.impacts = 2;
    st.area = std::array<double, 2>{4e-3, 4e-3};
    st.speed = 30;
    st.angle = 1.0;
    stream.stream = st;
    stream.surface.rows.reset();
    stream.surface.columns.reset();
    EXPECT_NO_THROW(wearsim::validate(stream));  // (tests/test_stream.cpp, "AdaptiveDt")
    EXPECT_NO_THROW(wearsim::validate(adaptive(wearsim::test::fig5_oblique(45))));
}

}  // namespace
