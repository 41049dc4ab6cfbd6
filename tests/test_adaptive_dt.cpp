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

// A clump's rule member by member (kernels::adaptive_clump_time_step), on the same bounds.
TEST(AdaptiveStepKernel, ClumpMembersByHand) {
    using wearsim::kernels::AdaptiveClumpMember;
    using wearsim::kernels::AdaptiveClumpState;
    using wearsim::kernels::adaptive_clump_time_step;
    const AdaptiveStepBounds b = hand_bounds();
    const auto step = [&](const AdaptiveClumpState& s, std::vector<AdaptiveClumpMember> m) {
        return adaptive_clump_time_step(b, s, m.data(), m.size());
    };
    AdaptiveClumpState s;
    // free flight: each member halves its clearance, the lowest bound wins (and it is longer
    // than the travel bound 1e-6 / 10, as the sphere's)
    AdaptiveClumpMember low{-6, 8, 3e-6, 6, false}, high{-6, 8, 5e-6, 7, false};
    auto r = step(s, {high, low});
    EXPECT_DOUBLE_EQ(r.dt, 0.5 * 3e-6 / 6);
    EXPECT_FALSE(r.clear);
    // ... but not less than the approach's step, "auto"'s flow term, once the clearance is small
    low.clearance = 1e-12;
    EXPECT_DOUBLE_EQ(step(s, {high, low}).dt, 2e-9 / 10);
    // a member in the layer moving down, nothing flowing: the approach's step, from the faster of
    // w_0 and the member's own flow speed (a spinning clump's member can outrun its centre)
    AdaptiveClumpMember down{-20, 5, -1e-7, 0, false};
    s.contacts = 1;
    EXPECT_DOUBLE_EQ(step(s, {down, high}).dt, 2e-9 / std::sqrt(400.0 + 0.25));
    down.vz = -6;
    down.vh = 8;
    EXPECT_DOUBLE_EQ(step(s, {down, high}).dt, 2e-9 / 10);
    // flow: the largest w of the members that flow or move down in the layer
    AdaptiveClumpMember flowing{-3, 4, -1e-7, 0, true}, other{-5, 0, -1e-8, 0, false};
    EXPECT_DOUBLE_EQ(step(s, {flowing, other, high}).dt, 2e-9 / 5.0);
    EXPECT_DOUBLE_EQ(step(s, {flowing, high}).dt, 2e-9 / std::sqrt(9.0 + 0.16));
    // ... at least kappa w_0 = 1
    flowing.vz = 2;
    flowing.vh = 8;
    EXPECT_DOUBLE_EQ(step(s, {flowing}).dt, 2e-9 / 1.0);
    // unloading: in contact, every member in the layer moving up: the travel bound of the
    // fastest member centre, or the stability bound
    AdaptiveClumpMember up{2, 0, -1e-7, 0, false}, fast_up{3, 4, -2e-7, 0, false};
    EXPECT_DOUBLE_EQ(step(s, {up, fast_up}).dt, 1e-6 / 5.0);
    s.omega = 1e6;
    EXPECT_DOUBLE_EQ(step(s, {up, fast_up}).dt, 0.03 / 1e6);
    s.omega = 0;
    // no contact, a member still in the layer moving up, none that can come down: unloading
    s.contacts = 0;
    AdaptiveClumpMember rising{2, 0, 4e-6, -1, false};
    r = step(s, {up, rising});
    EXPECT_DOUBLE_EQ(r.dt, 1e-6 / 2.0);
    EXPECT_FALSE(r.clear);
    // every member above the tops and none can come down: nothing can touch again
    r = step(s, {rising, rising});
    EXPECT_TRUE(r.clear);
    // ... but one that can (a spinning clump): its clearance halves
    AdaptiveClumpMember swinging{2, 0, 4e-6, 1, false};
    r = step(s, {rising, swinging});
    EXPECT_FALSE(r.clear);
    EXPECT_DOUBLE_EQ(r.dt, 0.5 * 4e-6 / 1.0);
    // ... and never while in contact (a contact is in the layer, rounding aside)
    s.contacts = 1;
    EXPECT_FALSE(step(s, {rising, rising}).clear);
}

// A clump's bounds are the sphere's for the built-in shapes (members of radius R_p): the same
// kappa, so the same first step, dt = "auto"'s.
TEST(AdaptiveStepKernel, ClumpBoundsAreTheSpheres) {
    for (const char* shape : {"dimer", "tetrahedron"}) {
        Scene s = adaptive(wearsim::test::fig5_oblique(45));
        s.projectile.shape = shape;
        const AdaptiveStepBounds b = wearsim::detail::adaptive_step_bounds(s);
        EXPECT_DOUBLE_EQ(b.lateral_weight, std::sqrt(2.0 * wearsim::plastic_penetration(s) / 3e-3)) << shape;
        EXPECT_NEAR(b.flow_length / b.first_flow_speed, wearsim::auto_time_step(with_auto(s)),
                    1e-14 * wearsim::auto_time_step(with_auto(s))) << shape;
    }
    // a CSV clump of unequal members: the largest kappa, that of the smallest member
    Scene csv = adaptive(wearsim::test::fig5_oblique(45));
    csv.projectile.shape = "two.csv";
    csv.projectile.spheres = {{-2e-3, 0, 0, 2e-3}, {1.5e-3, 0, 0, 1e-3}};
    const AdaptiveStepBounds b = wearsim::detail::adaptive_step_bounds(csv);
    const double m = wearsim::particle_mass(csv), vn = 35 * std::sin(45 * wearsim::test::kDeg);
    const double h = vn * std::sqrt(m / (2 * M_PI * 1e-3 * 6.6e9));
    EXPECT_NEAR(b.lateral_weight, std::sqrt(2 * h / 1e-3), 1e-14);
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

// Clumps (kernels::adaptive_clump_time_step), fixed orientations off every symmetry: a
// tetrahedron (members of R = 1.89 mm, the mass of Fig. 5's 3 mm ball) at 45 and 90 deg on the
// unbounded lattice at r_s = 125 um (R / r_s = 15: on the paper's, 7.6, one or two spheres
// flow, laterally, and each flow onset is 0.4 % of WV: at 45 deg "auto" errs by +1.9e-3 there,
// "adaptive" by -4.6e-3, -3.2e-3 and -1.4e-3 at tol = 1e-3, 5e-4, 2.5e-4; docs/accuracy.md,
// "dt = adaptive", Clumps), and a spinning dimer at 60 deg on the paper's lattice. Measured:
// -6.9e-4 (auto -5.8e-5) in 10.9x fewer steps, -1.1e-3 (auto -1.6e-4) in 5.3x fewer, -1.1e-3
// (auto -1.6e-4) in 18.7x fewer: most of "auto"'s steps are the flight after the contact, until
// the bounding sphere is above the tops.
Scene tetrahedron(double angle_deg) {
    Scene s = wearsim::test::fig5_oblique(angle_deg);
    s.surface.sphere_radius = 125e-6;
    s.surface.spacing = 300e-6;
    s.surface.rows.reset();
    s.surface.columns.reset();
    s.projectile.shape = "tetrahedron";
    s.projectile.radius = 1.89e-3;
    s.projectile.orientation_axis = {1, 2, 3};
    s.projectile.orientation_angle = 0.7;
    s.impact.aim = {0.05e-3, 0.08e-3};
    return s;
}
Scene spinning_dimer() {
    Scene s = wearsim::test::fig5_oblique(60);
    s.projectile.shape = "dimer";
    s.projectile.radius = 2.38e-3;
    s.projectile.orientation_axis = {1, 1, 0};
    s.projectile.orientation_angle = 0.6;
    s.projectile.spin = {300, -500, 200};
    return s;
}

INSTANTIATE_TEST_SUITE_P(
    Clumps, AdaptiveDtAccuracy,
    ::testing::Values(AccuracyCase{"tetra_45deg", tetrahedron(45)},
                      AccuracyCase{"tetra_90deg", tetrahedron(90)},
                      AccuracyCase{"dimer_60deg_spinning", spinning_dimer()}),
    [](const auto& info) { return std::string(info.param.name); });

// On a shape (docs/shapes.md): the state in the nominal contact's frame, its normal n the
// kernel's vertical (impact_run.hpp); the bounds, as dt = "auto", the scene's (its angle). Fig. 4
// (R_p = 1 cm, the paper's lattice) falling vertically onto a cylinder of R = 1 m at b = 0.5 m
// (local angle 60.3 deg: a lateral flow in the tangent plane, which the global frame's
// horizontal speed of 0 misses) and onto a sphere of R = 0.5 m off its pole at (0.15, 0.1) m
// (local angle 70 deg, the tangent off both axes), and at 30 deg head-on onto the cylinder's
// flank (phi = -60 deg, local angle 90 deg, the line through the axis): there the contact's flow
// speed is V, the scene's first-contact w_0 = 0.56 V, so the first contact's step is that much
// shorter than "auto"'s (the global frame, V / 2 down, took auto's step: a.dt = auto's, and
// erred by -9.8e-4 against the local frame's -6.1e-4; measured with the frame switched off).
// Measured: -4.5e-4 (auto -2.9e-4) in 2.0x fewer steps; -5.3e-4 (auto -3.4e-4) in 1.9x fewer;
// -6.1e-4 (auto -5.1e-4) in 1.09x fewer. The flat's bound, 1.5 tol against the ladder's limit,
// in fewer steps than auto. About 5 s each (the curved loops are scalar and the ladder's
// dt / 16 is most of it): validation.
struct ShapeCase {
    const char* name;
    Scene scene;
    bool head_on = false;
};
void PrintTo(const ShapeCase& c, std::ostream* os) { *os << c.name; }
class AdaptiveDtOnShapes : public ::testing::TestWithParam<ShapeCase> {};

TEST_P(AdaptiveDtOnShapes, WearVolumeWithinTheToleranceOfTheLadderLimitInFewerSteps) {
    const Scene& s = GetParam().scene;
    const double limit = ladder_limit(s);
    const auto a = run(adaptive(s));
    const auto fixed = run(with_auto(s));
    std::printf("%-24s limit %.9g  auto %.9g (%+.1e, %lld steps)  adaptive %.9g (%+.1e, %lld "
                "steps, shortest %.3g of auto's)\n",
                GetParam().name, limit, fixed.wear_volume, fixed.wear_volume / limit - 1,
                static_cast<long long>(fixed.steps), a.wear_volume, a.wear_volume / limit - 1,
                static_cast<long long>(a.steps), a.dt / fixed.dt);
    EXPECT_NEAR(a.wear_volume / limit - 1.0, 0.0, 1.5 * s.run.tolerance);
    EXPECT_LT(a.steps, fixed.steps);
    EXPECT_NEAR(a.cor, fixed.cor, 1e-3);
    if (GetParam().head_on) EXPECT_LT(a.dt, 0.8 * fixed.dt);  // (measured 0.557)
}

Scene on_shape(wearsim::SurfaceShape shape, double R, double aim_x, double aim_y) {
    Scene s = wearsim::test::fig4_normal();
    s.surface.rows.reset();
    s.surface.columns.reset();
    s.surface.shape = shape;
    s.surface.radius = R;
    s.impact.aim = {aim_x, aim_y};
    return s;
}
Scene flank_head_on() {
    Scene s = on_shape(wearsim::SurfaceShape::cylinder, 1.0, 0.0, 0.0);
    s.impact.angle = 30 * wearsim::test::kDeg;
    const double reach = s.projectile.radius + s.surface.sphere_radius;
    s.impact.aim = {-(1.0 + reach) / std::tan(s.impact.angle), 0.0};
    return s;
}
INSTANTIATE_TEST_SUITE_P(
    Shapes, AdaptiveDtOnShapes,
    ::testing::Values(
        ShapeCase{"cylinder_b0_5", on_shape(wearsim::SurfaceShape::cylinder, 1.0, 0.5, 0.0)},
        ShapeCase{"sphere_off_pole", on_shape(wearsim::SurfaceShape::sphere, 0.5, 0.15, 0.1)},
        ShapeCase{"cylinder_flank_head_on", flank_head_on(), true}),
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

// ... and so do they with clumps, whose loops agree to rounding at a fixed dt (tests/test_clump.cpp
// expect_loops_agree: 1e-11): the same steps (the members' flow flags are the same in both), the
// same numbers to that bound. A cube of 8 spheres (a CSV shape) besides the built-in shapes.
TEST(AdaptiveDt, ClumpsBothStepLoopsTakeTheSameStepsAndAgree) {
    Scene cube = tetrahedron(45);
    cube.projectile.shape = "cube.csv";
    const double h = 0.9e-3;
    for (int i = 0; i < 8; ++i)
        cube.projectile.spheres.push_back({(i & 1 ? h : -h), (i & 2 ? h : -h), (i & 4 ? h : -h), h});
    for (const Scene& s0 : {tetrahedron(45), spinning_dimer(), cube}) {
        SCOPED_TRACE(s0.projectile.shape);
        const Scene s = adaptive(s0);
        const auto fast = run(s, wearsim::StepLoop::neighbour_list);
        const auto ref = run(s, wearsim::StepLoop::reference);
        ASSERT_GT(ref.wear_volume, 0.0);
        EXPECT_EQ(fast.steps, ref.steps);
        EXPECT_EQ(fast.counters.contacts, ref.counters.contacts);
        EXPECT_EQ(fast.contact_intervals, ref.contact_intervals);
        EXPECT_NEAR(fast.wear_volume, ref.wear_volume, 1e-11 * ref.wear_volume);
        EXPECT_NEAR(fast.contact_time, ref.contact_time, 1e-11 * ref.contact_time);
        EXPECT_NEAR(fast.end_time, ref.end_time, 1e-11 * ref.end_time);
        EXPECT_NEAR(fast.cor, ref.cor, 1e-11 * ref.cor);
        EXPECT_NEAR(fast.max_depth, ref.max_depth, 1e-11 * ref.max_depth);
        EXPECT_NEAR(fast.rebound_angle_deg, ref.rebound_angle_deg, 1e-11 * 90);
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(fast.rebound_angular_velocity[k], ref.rebound_angular_velocity[k],
                        1e-11 * s.impact.speed / s.projectile.radius);
        EXPECT_EQ(bits(fast.dt), bits(ref.dt));  // the shortest step
        std::printf("%s adaptive: %lld steps (auto %lld)\n", s.projectile.shape.c_str(),
                    static_cast<long long>(fast.steps),
                    static_cast<long long>(run(with_auto(s0)).steps));
    }
}

// A clump of one sphere at its centre of mass takes the sphere's adaptive steps through the
// contact (kernels::adaptive_clump_time_step reduces to adaptive_time_step: v_0 = V, its
// clearance the sphere's gap, u = -V_z, rho = 1), so its results are the sphere's to the
// rounding of the clump loop (tests/test_clump.cpp OneSphereClumpIsTheSphere: 1e-12 at a fixed
// dt); a step of another size anywhere in the contact would move WV by ~1e-4. It then runs on
// until nothing can touch again, where the sphere's run ends at once.
TEST(AdaptiveDt, OneSphereClumpTakesTheSpheresSteps) {
    for (const auto loop : {wearsim::StepLoop::reference, wearsim::StepLoop::neighbour_list})
        for (const double angle : {45.0, 90.0}) {
            SCOPED_TRACE(std::to_string(angle) + " deg");
            Scene sphere = adaptive(wearsim::test::fig5_oblique(angle));
            sphere.execution.rotation = wearsim::Rotation::always;  // (a clump always spins)
            Scene one = sphere;
            one.projectile.shape = "one_sphere.csv";
            one.projectile.spheres = {{0.0, 0.0, 0.0, sphere.projectile.radius}};
            const auto a = run(sphere, loop), b = run(one, loop);
            ASSERT_GT(a.wear_volume, 0.0);
            EXPECT_NEAR(b.wear_volume, a.wear_volume, 1e-12 * a.wear_volume);
            EXPECT_NEAR(b.cor, a.cor, 1e-12 * a.cor);
            EXPECT_NEAR(b.rebound_angle_deg, a.rebound_angle_deg, 1e-12 * 90);
            EXPECT_NEAR(b.crater_depth, a.crater_depth, 1e-12 * a.crater_depth);
            EXPECT_NEAR(b.contact_time, a.contact_time, 1e-12 * a.contact_time);
            EXPECT_NEAR(b.dt, a.dt, 1e-12 * a.dt);
            EXPECT_EQ(b.max_contacts, a.max_contacts);
            EXPECT_EQ(b.contact_intervals, 1);
            EXPECT_GE(b.steps, a.steps);
            EXPECT_LT(b.steps, a.steps + 100);  // (the flight after the contact is short)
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
    Scene scratch = adaptive(wearsim::test::fig10_scratch(1e-3));
    expect_refused(scratch, "scratch");
    Scene clump = adaptive(wearsim::test::fig5_oblique(45));  // (built: ClumpMembersByHand)
    clump.projectile.shape = "dimer";
    EXPECT_NO_THROW(wearsim::validate(clump));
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
    EXPECT_NO_THROW(wearsim::validate(adaptive(flank_head_on())));  // (AdaptiveDtOnShapes)
    Scene clump_on_shape = adaptive(flank_head_on());
    clump_on_shape.projectile.shape = "dimer";
    expect_refused(clump_on_shape, "flat's sphere tops");
}

}  // namespace
