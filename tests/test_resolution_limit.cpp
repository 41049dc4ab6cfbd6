// surface.sphere_radius = "limit" (docs/accuracy.md, "sphere_radius = limit";
// engine/src/protocols/impact_limit.cpp): the extrapolation rule on exact power laws, the
// impact's outputs (the limit for wear_volume, the finest rung's for everything else), the
// refusals, and on a cheap scene the limit against a finer wearsim converge ladder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "paper_scenes.hpp"
#include "protocols/impact_limit.hpp"
#include "wearsim/converge.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/output.hpp"

namespace {

using wearsim::detail::extrapolate_limit;

// X(r) = L (1 - c r^p) on rungs r = 2, sqrt(2), 1: the measured order and the limit are exact,
// the limit lies beyond the finest rung on the side the ladder moves to (from below and from
// above), and the uncertainty is at least 0.25 of the correction.
TEST(ResolutionLimitRule, RecoversAPowerLawAndLiesBeyondTheFinestRung) {
    const double ratio = std::sqrt(2.0);
    for (const double p : {0.81, 1.0, 1.46}) {
        for (const double c : {0.05, -0.03}) {  // rising towards the limit, and falling
            const double L = 1.3e-11;
            double x[3];
            for (int k = 0; k < 3; ++k) x[k] = L * (1.0 - c * std::pow(std::pow(ratio, 2 - k), p));
            wearsim::ResolutionLimit l;
            extrapolate_limit(x, ratio, l);
            EXPECT_NEAR(l.order, p, 1e-9) << p;
            EXPECT_NEAR(l.wear_volume / L, 1.0, 1e-12) << p << " " << c;
            EXPECT_NE(std::string(l.order_method).find("measured"), std::string::npos);
            // beyond the finest rung, in the ladder's direction
            EXPECT_GT((l.wear_volume - x[2]) * (x[2] - x[1]), 0.0);
            EXPECT_GE(l.uncertainty, 0.25 * std::abs(l.wear_volume - x[2]) * (1 - 1e-12));
            // and at least the limit's change at either end of the calibrated orders
            for (const double q : {0.8, 1.5})
                EXPECT_GE(l.uncertainty * (1 + 1e-12),
                          std::abs(x[2] + (x[2] - x[1]) / (std::pow(ratio, q) - 1.0) - l.wear_volume));
        }
    }
}

// Not monotone: the finest two rungs at the assumed order 1, and an uncertainty of at least the
// whole correction; three equal rungs: the rung itself, no uncertainty.
TEST(ResolutionLimitRule, NotMonotoneAssumesTheCalibratedOrder) {
    const double ratio = std::sqrt(2.0);
    const double x[3] = {1.0, 1.2, 1.1};
    wearsim::ResolutionLimit l;
    extrapolate_limit(x, ratio, l);
    EXPECT_EQ(l.order, 1.0);
    EXPECT_NE(std::string(l.order_method).find("assumed"), std::string::npos);
    EXPECT_DOUBLE_EQ(l.wear_volume, 1.1 + (1.1 - 1.2) / (ratio - 1.0));
    EXPECT_GE(l.uncertainty, std::abs(l.wear_volume - 1.1));
    // monotone but slow (order 0.17, Fig. 5 at 15 deg on rungs of 2.1-1.1 um): the orders down
    // to 0.3 widen the uncertainty
    const double slow[3] = {1.8916, 1.9075, 1.9225};
    extrapolate_limit(slow, ratio, l);
    EXPECT_EQ(l.order, 1.0);
    EXPECT_NEAR(l.uncertainty, std::abs(1.9225 + 0.015 / (std::pow(ratio, 0.3) - 1) - l.wear_volume),
                1e-12);
    EXPECT_GT(l.uncertainty, 2.5 * std::abs(l.wear_volume - 1.9225));
    const double same[3] = {1.0, 1.0, 1.0};
    extrapolate_limit(same, ratio, l);
    EXPECT_EQ(l.wear_volume, 1.0);
    EXPECT_EQ(l.uncertainty, 0.0);
}

wearsim::Scene limit_scene(double angle_deg, double tolerance) {
    wearsim::Scene s = wearsim::test::fig5_oblique(angle_deg);
    s.surface.rows.reset();
    s.surface.columns.reset();
    s.surface.sphere_radius_limit = true;
    s.run.resolution_tolerance = tolerance;
    s.run.dt.reset();  // auto
    return s;
}

// The impact: three rungs r_s = 1.6 r_auto sqrt(2)^(2 - k); wear_volume is the limit, every
// other output the finest rung's, bit for bit (the finest rung run on its own); the estimated
// error is the limit's relative uncertainty.
TEST(ResolutionLimit, WearVolumeIsTheLimitAndTheRestTheFinestRungs) {
    const wearsim::Scene s = limit_scene(90, 0.1);
    const wearsim::ImpactResult r = wearsim::run_impact(s);
    ASSERT_TRUE(r.resolution.limit);
    const wearsim::ResolutionLimit& l = *r.resolution.limit;
    ASSERT_EQ(l.rungs.size(), 3u);
    wearsim::Scene auto_scene = s;
    auto_scene.surface.sphere_radius_limit = false;
    auto_scene.surface.sphere_radius_auto = true;
    const double r_auto = wearsim::resolve_lattice(auto_scene).surface.sphere_radius;
    for (int k = 0; k < 3; ++k) {
        EXPECT_DOUBLE_EQ(l.rungs[k].sphere_radius, 1.6 * r_auto * std::pow(std::sqrt(2.0), 2 - k));
        EXPECT_DOUBLE_EQ(l.rungs[k].spacing, 2.4 * l.rungs[k].sphere_radius);
        EXPECT_GT(l.rungs[k].contact_steps, l.rungs[k].steps);  // many contacts a step
    }
    // the trend: WV rises as the lattice is refined, and the limit lies beyond the finest rung
    EXPECT_LT(l.rungs[0].wear_volume, l.rungs[1].wear_volume);
    EXPECT_LT(l.rungs[1].wear_volume, l.rungs[2].wear_volume);
    EXPECT_GT(r.wear_volume, l.rungs[2].wear_volume);
    EXPECT_EQ(r.wear_volume, l.wear_volume);
    EXPECT_NE(std::string(l.order_method).find("measured"), std::string::npos);
    EXPECT_EQ(r.resolution.estimated_error, l.uncertainty / l.wear_volume);
    EXPECT_EQ(r.resolution.under_resolved, r.resolution.estimated_error > 0.1);

    const wearsim::Scene finest = wearsim::limit_rung_scene(s, 2);
    EXPECT_EQ(wearsim::resolve_lattice(s).surface.sphere_radius, finest.surface.sphere_radius);
    const wearsim::ImpactResult f = wearsim::run_impact(finest);
    EXPECT_EQ(f.wear_volume, l.rungs[2].wear_volume);
    int compared = 0;
    wearsim::visit_scalar_results(f, [&](const std::string& name, auto v) {
        if (name == "wear_volume" || name.rfind("resolution.estimated_error", 0) == 0 ||
            name == "resolution.under_resolved")
            return;
        double mine = 0;
        wearsim::visit_scalar_results(r, [&](const std::string& n, auto w) {
            if (n == name) mine = static_cast<double>(w);
        });
        const double theirs = static_cast<double>(v);
        if (std::isnan(theirs)) EXPECT_TRUE(std::isnan(mine)) << name;
        else EXPECT_EQ(mine, theirs) << name;
        ++compared;
    });
    EXPECT_GT(compared, 30);
}

// Bad input: what cannot work with "limit" is refused naming the key.
TEST(ResolutionLimit, RefusesWhatItIsNotCalibratedFor) {
    const auto key_of = [](const wearsim::Scene& s) {
        try {
            wearsim::validate(s);
        } catch (const wearsim::InputError& e) {
            return e.key();
        }
        return std::string("(accepted)");
    };
    EXPECT_EQ(key_of(limit_scene(45, 0.05)), "(accepted)");
    wearsim::Scene s = limit_scene(45, 0.05);
    s.surface.rows = 21;
    s.surface.columns = 21;
    EXPECT_EQ(key_of(s), "surface.rows");
    s = limit_scene(45, 0.05);
    s.model.elasticity = wearsim::SurfaceElasticity::half_space;
    EXPECT_EQ(key_of(s), "surface.elasticity");
    s = limit_scene(45, 0.05);
    s.projectile.shape = "dimer";
    EXPECT_EQ(key_of(s), "projectile.shape");
    s = limit_scene(45, 0.05);
    s.surface.sphere_radius_auto = true;
    EXPECT_EQ(key_of(s), "surface.sphere_radius");
    s = limit_scene(45, 1e-4);  // a finest rung of far more than 2e6 contacts
    EXPECT_EQ(key_of(s), "surface.sphere_radius");
    wearsim::ConvergeOptions o;
    o.dt_levels = 2;
    o.resolution_levels = 0;
    try {
        wearsim::run_convergence(limit_scene(45, 0.1), o);
        ADD_FAILURE() << "converge accepted \"limit\"";
    } catch (const wearsim::InputError& e) {
        EXPECT_EQ(e.key(), "surface.sphere_radius");
    }
}

// On cheap scenes (Fig. 5 at 45 and 90 deg, a tolerance of 10 %: rungs of 29-14.5 and 41-20.5
// um), the limit agrees with the Richardson limit of a wearsim converge ladder that starts at
// the same coarsest rung and goes three rungs finer (its limit from its three finest, 10.3-5.1
// and 14.5-7.3 um), within the stated uncertainty; and the reference step loop gives the same
// limit.
TEST(ResolutionLimitLadder, MatchesAFinerConvergeLadderWithinItsUncertainty) {
    for (const double angle : {45.0, 90.0}) {
        const wearsim::Scene s = limit_scene(angle, 0.1);
        const wearsim::ImpactResult r = wearsim::run_impact(s);
        const wearsim::ResolutionLimit& l = *r.resolution.limit;
        wearsim::Scene coarsest = wearsim::limit_rung_scene(s, 0);
        wearsim::ConvergeOptions o;
        o.dt_levels = 0;
        o.resolution_levels = 6;
        o.aims = 0;  // the scene's aim, as the limit's rungs
        const wearsim::ConvergeStudy c = wearsim::run_convergence(coarsest, o);
        const wearsim::ConvergeLadder& ladder = c.ladder("resolution");
        ASSERT_TRUE(ladder.richardson);
        // the converge ladder's first three rungs are the limit's
        // (the same lattices to rounding: r_0 2^(-k/2) there, 1.6 r_auto sqrt(2)^(2 - k) here)
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(ladder.rungs[k].sphere_radius / l.rungs[k].sphere_radius, 1.0, 1e-14) << k;
            EXPECT_NEAR(ladder.rungs[k].wear_volume / l.rungs[k].wear_volume, 1.0, 1e-6) << k;
        }
        std::printf("%4.0f deg  limit %.5e +- %.2e (order %.2f)  converge ladder %.5e (order %.2f)"
                    "  distance %.4f\n",
                    angle, r.wear_volume, l.uncertainty, l.order, ladder.reference,
                    ladder.observed_order, r.wear_volume / ladder.reference - 1);
        EXPECT_LE(std::abs(r.wear_volume - ladder.reference), l.uncertainty) << angle;
    }
    // the same limit from the reference step loop, to the rounding the loops differ by
    // (tests/test_step_loops.cpp: 1e-9), and bit for bit on a rerun
    wearsim::Scene s = limit_scene(90, 0.1);
    const wearsim::ImpactResult fast = wearsim::run_impact(s);
    EXPECT_EQ(wearsim::run_impact(s).wear_volume, fast.wear_volume);
    s.execution.step_loop = wearsim::StepLoop::reference;
    const wearsim::ImpactResult ref = wearsim::run_impact(s);
    EXPECT_NEAR(fast.wear_volume, ref.wear_volume, 1e-9 * ref.wear_volume);
    EXPECT_NEAR(fast.resolution.limit->uncertainty, ref.resolution.limit->uncertainty,
                1e-9 * ref.wear_volume);
    EXPECT_NEAR(fast.cor, ref.cor, 1e-9);
}

}  // namespace
