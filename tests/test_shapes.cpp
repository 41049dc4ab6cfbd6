// Impacts of a sphere on curved targets (issue 27 step 2; docs/shapes.md): surface.shape =
// "cylinder" or "sphere" of radius surface.radius, the wear law in each site's local frame
// (kernels/curved_site.hpp), in both step loops. The scene is the paper's Fig. 4 impact
// (R_p = 1 cm, 45 m/s, its lattice r_s = 0.25 mm, d = 0.6 mm) on the unbounded lattice.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "paper_scenes.hpp"
#include "stored_sites_checks.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/output.hpp"

namespace {

using wearsim::Scene;
using wearsim::SurfaceShape;
using wearsim::test::kDeg;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Fig. 4 on the unbounded flat, normal or at `angle_deg`.
Scene flat(double angle_deg = 90.0) {
    Scene s = wearsim::test::fig4_normal();
    s.surface.rows.reset();
    s.surface.columns.reset();
    s.impact.angle = angle_deg * kDeg;
    return s;
}
Scene on(SurfaceShape shape, double radius, double aim_x = 0.0) {
    Scene s = flat();
    s.surface.shape = shape;
    s.surface.radius = radius;
    s.impact.aim = {aim_x, 0.0};
    return s;
}
wearsim::ImpactResult run(Scene s, wearsim::StepLoop loop = wearsim::StepLoop::neighbour_list) {
    s.execution.step_loop = loop;
    return wearsim::run_impact(s);
}
const char* name(SurfaceShape s) { return s == SurfaceShape::cylinder ? "cylinder" : "sphere"; }

// ---- the flat limit -------------------------------------------------------------------------------
// A normal impact at the crest of a shape of radius R tends to the flat's as R grows. The
// curvature's own deficit is of order R_p / R (measured, docs/shapes.md "Flat limit": about
// -5 % R_p / R on the cylinder, -9 % R_p / R on the sphere, whose two curvatures both narrow the
// contact), on top of the lattice's noise: the shape's rows are the flat's only to the rounding of
// their pitch, which moves WV by up to 0.2 % at any R. Issue 27 asks for 2 % at R = 100 R_p (the
// runs give 0.1 %); at R = 10 R_p the deficit (0.5 %, 0.9 %) must exceed that at 100 R_p and stay
// below R_p / R = 10 %. (At the crest the sites' normals are within R_p / R of +z, so this checks
// the shapes' geometry, lattice, areas and start more than the local frame, which the energy and
// local-angle tests below check.)
TEST(ShapeImpact, FlatLimitOfANormalImpact) {
    const double Rp = 0.01;
    const double wv_flat = run(flat()).wear_volume;
    ASSERT_GT(wv_flat, 0.0);
    for (const SurfaceShape shape : {SurfaceShape::cylinder, SurfaceShape::sphere}) {
        SCOPED_TRACE(name(shape));
        const double err100 = run(on(shape, 100 * Rp)).wear_volume / wv_flat - 1.0;
        const double err10 = run(on(shape, 10 * Rp)).wear_volume / wv_flat - 1.0;
        EXPECT_LT(std::abs(err100), 0.02);
        EXPECT_LT(std::abs(err10), 0.1);
        EXPECT_GT(std::abs(err10), std::abs(err100));
        EXPECT_LT(err10, 0.0);  // the convex target narrows the contact
    }
}

// ---- both loops ---------------------------------------------------------------------------------
// On curved sites both loops evaluate each contact with the same functions
// (kernels/curved_site.hpp) and sum the step's forces, torques and moves in the same order (site
// order: the reference's searches visit the sites so, the fast loop walks its working set so),
// so the particle's trajectory and every site's position are the same to the bit; only the run's
// energy and wear sums are added in a different grouping (the fast loop adds a step's total at
// once), which the 1e-12 bound (relative to the impact energy) covers by far.
TEST(ShapeImpact, BothLoopsAgree) {
    struct Case {
        SurfaceShape shape;
        double aim_x;
    };
    for (const Case c : {Case{SurfaceShape::cylinder, 0.0}, Case{SurfaceShape::sphere, 0.0},
                         Case{SurfaceShape::cylinder, 0.5}, Case{SurfaceShape::sphere, 0.3}}) {
        SCOPED_TRACE(std::string(name(c.shape)) + " aim " + std::to_string(c.aim_x));
        Scene s = on(c.shape, 1.0, c.aim_x);
        s.run.surface_snapshot = true;
        const auto ref = run(s, wearsim::StepLoop::reference);
        const auto fast = run(s, wearsim::StepLoop::neighbour_list);
        ASSERT_GT(ref.wear_volume, 0.0);
        wearsim_test::expect_loops_agree_on_results(ref, fast);
        // the fast loop stores more sites (its list reaches a skin further); those it shares
        // with the reference are where the reference has them
        ASSERT_GE(fast.surface.x.size(), ref.surface.x.size());
        const wearsim::SurfaceSnapshot &a = ref.surface, &b = fast.surface;
        // the same site: the same normal (a sphere's are all distinct), and on a cylinder, whose
        // row shares one, the same y (a cylinder's sites move in x and z only)
        const auto same_site = [&](std::size_t i, std::size_t j) {
            return b.nx[j] == a.nx[i] && b.ny[j] == a.ny[i] && b.nz[j] == a.nz[i] &&
                   (c.shape == SurfaceShape::sphere || b.y[j] == a.y[i]);
        };
        std::size_t same = 0;
        for (std::size_t i = 0, j = 0; i < ref.surface.x.size(); ++i) {
            // (both snapshots in site order: find the reference's site in the fast one)
            while (j < b.x.size() && !same_site(i, j)) ++j;
            ASSERT_LT(j, fast.surface.x.size()) << "site " << i << " of the reference";
            same += bits(fast.surface.x[j]) == bits(ref.surface.x[i]) &&
                    bits(fast.surface.y[j]) == bits(ref.surface.y[i]) &&
                    bits(fast.surface.z[j]) == bits(ref.surface.z[i]) &&
                    bits(fast.surface.displacement[j]) == bits(ref.surface.displacement[i]);
        }
        EXPECT_EQ(same, ref.surface.x.size());
    }
}

// ---- energy ---------------------------------------------------------------------------------------
// The balance (docs/model.md section 5) closes on a shape as on the flat: the wear term is the
// work F_n,i ds of each move along -n_i, and the tangential spring sees each site's velocity along
// its own normal. The balance error is velocity Verlet's at this dt; on a shape it follows the
// contact history, which the lattice changes by a few %: at most 1.5 times the flat's, normal
// (1.5e-5) and at the local angle of an impact off the crest (3e-4). Measured with the law broken
// on purpose: the site's velocity taken along +z instead of n_i gives 2.9e-4 at the crest (20
// times the flat's) and stops the run off the crest (the balance off by 2 %); the flow rule in the
// global frame (n_i = +z) gives 2.3e-5 at the crest and stops the run off the crest.
TEST(ShapeImpact, EnergyBalanceClosesAsOnTheFlat) {
    const double flat_normal = run(flat()).energy_balance_error;
    for (const SurfaceShape shape : {SurfaceShape::cylinder, SurfaceShape::sphere}) {
        SCOPED_TRACE(name(shape));
        const auto r = run(on(shape, 1.0));
        EXPECT_LT(r.energy_balance_error, 1.5 * flat_normal);
    }
    const double b = 0.5, R = 1.0, reach = 0.01 + 0.25e-3;
    const double local = 90.0 - std::asin(b / (R + reach)) / kDeg;
    const double flat_oblique = run(flat(local)).energy_balance_error;
    for (const auto loop : {wearsim::StepLoop::reference, wearsim::StepLoop::neighbour_list}) {
        const auto r = run(on(SurfaceShape::cylinder, R, b), loop);
        EXPECT_LT(r.energy_balance_error, 1.5 * flat_oblique);
        EXPECT_LT(r.energy_balance_error_max, 1.5 * run(flat(local)).energy_balance_error_max);
    }
}

// ---- sites far from the contact -------------------------------------------------------------------
// A site moves only while the particle touches it: every site that moved is within the
// particle's reach r = R_p + r_s of its path (here the z axis: a normal impact at the crest),
// along its own normal, and every other site the run stored (the searches store what they visit,
// out to a skin and the crater's depth beyond the reach) is where the lattice put it: its height
// unchanged, on the sphere of radius R (the sites no search visited are not stored at all).
TEST(ShapeImpact, SphereSitesFarFromTheContactNeverMove) {
    const double R = 0.5, reach = 0.01 + 0.25e-3;
    for (const auto loop : {wearsim::StepLoop::reference, wearsim::StepLoop::neighbour_list}) {
        Scene s = on(SurfaceShape::sphere, R);
        s.run.surface_snapshot = true;
        s.execution.step_loop = loop;
        const auto r = wearsim::run_impact(s);
        const wearsim::SurfaceSnapshot& sf = r.surface;
        std::size_t far = 0, moved = 0;
        for (std::size_t i = 0; i < sf.x.size(); ++i) {
            const double rho = std::hypot(sf.x[i], sf.y[i]);
            if (sf.displacement[i] > 0.0) {
                ++moved;
                EXPECT_LT(rho, reach) << i;
                // moved along -n: the centre is at R - s from the sphere's centre, on its normal
                const double cx = sf.x[i], cy = sf.y[i], cz = sf.z[i] + R;
                EXPECT_NEAR(std::sqrt(cx * cx + cy * cy + cz * cz), R - sf.displacement[i], 1e-12 * R);
                EXPECT_NEAR(cx * sf.ny[i] - cy * sf.nx[i], 0.0, 1e-12 * R);
            }
            if (sf.displacement[i] == 0.0) {
                ++far;
                EXPECT_EQ(sf.displacement[i], 0.0) << i;
                EXPECT_EQ(sf.depth_normal[i], 0.0) << i;
                EXPECT_EQ(sf.z[i], sf.z0[i]) << i;
                EXPECT_NEAR(std::hypot(sf.x[i], sf.y[i], sf.z[i] + R), R, 1e-13 * R) << i;
            }
        }
        EXPECT_GT(far, loop == wearsim::StepLoop::neighbour_list ? 10u : 0u);
        EXPECT_GT(moved, 10u);
        // the wear volume is sum a_i^0 s_i over the sites
        double wv = 0.0;
        for (std::size_t i = 0; i < sf.x.size(); ++i) wv += sf.area[i] * sf.displacement[i];
        EXPECT_NEAR(r.wear_volume, wv, 1e-12 * wv);
    }
}

// ---- the local angle ------------------------------------------------------------------------------
// A vertical impact on a cylinder at impact parameter b meets the surface at the local angle
// 90 deg - asin(b / (R + r)) (summary.json "shape"): for R = 100 R_p, much larger than the
// contact (a few mm), it is the flat oblique impact at that angle to within 5 % (issue 27), in
// wear volume and rebound speed. The lattice is the same in both (Fig. 4's: the contact is about
// 13 to 27 spacings across, where the resolution estimate puts the error against the limit near
// 5 %; both runs share it, so the comparison is like for like). The runs agree to 0.4 %; the flow
// rule evaluated in the global frame instead (n_i = +z: F_z for F_n, the horizontal velocity for
// e_i) stops the off-crest run with the energy balance off by 2 % (measured).
TEST(ShapeImpact, LocalAngleOfAnOffCrestImpact) {
    const double R = 1.0, reach = 0.01 + 0.25e-3;
    for (const double b : {0.3, 0.6}) {
        SCOPED_TRACE("b = " + std::to_string(b));
        const double local = 90.0 - std::asin(b / (R + reach)) / kDeg;
        const auto c = run(on(SurfaceShape::cylinder, R, b));
        const auto f = run(flat(local));
        ASSERT_TRUE(c.shape_impact.has_value());
        EXPECT_NEAR(c.shape_impact->local_angle_deg, local, 1e-9);
        EXPECT_NEAR(c.shape_impact->contact_point[0], b * R / (R + reach), 1e-12);
        EXPECT_NEAR(c.wear_volume, f.wear_volume, 0.05 * f.wear_volume);
        EXPECT_NEAR(c.cor, f.cor, 0.05 * f.cor);
    }
}

// ---- the lattice rules --------------------------------------------------------------------------
// surface.sphere_radius = "auto" and "limit" choose r_s and d from the particle's contact, which
// on a shape of R much larger than the contact radius is the flat's: the same lattice as the
// flat's rule, to the bit, and the flat's result to the flat limit's error. At R = 100 R_p a
// fixed lattice gives the flat's WV within 0.2 % (the lattice's noise, the convex deficit
// -0.05 % / -0.09 %: above); "auto" measured -0.23 % / -0.27 % (cylinder / sphere), checked at
// 1 %. The limit's rungs amplify that noise (Richardson): the shape's limit must lie within
// the two limits' stated uncertainties of the flat's (measured -0.32 % / -0.92 % against
// +-1.5 % and +-1.4 %).
TEST(ShapeImpact, LatticeRulesGiveTheFlatsLatticeAndResult) {
    const double Rp = 0.01;
    Scene automatic = flat();
    automatic.surface.sphere_radius_auto = true;
    Scene limit = flat();
    limit.surface.sphere_radius_limit = true;
    const wearsim::ImpactResult flat_auto = run(automatic), flat_limit = run(limit);
    ASSERT_TRUE(flat_limit.resolution.limit);
    for (const SurfaceShape shape : {SurfaceShape::cylinder, SurfaceShape::sphere}) {
        SCOPED_TRACE(name(shape));
        for (Scene* s : {&automatic, &limit}) {
            s->surface.shape = shape;
            s->surface.radius = 100 * Rp;
        }
        const wearsim::ImpactResult a = run(automatic), l = run(limit);
        EXPECT_EQ(bits(a.resolution.sphere_radius), bits(flat_auto.resolution.sphere_radius));
        EXPECT_EQ(bits(a.resolution.spacing), bits(flat_auto.resolution.spacing));
        EXPECT_NEAR(a.wear_volume, flat_auto.wear_volume, 0.01 * flat_auto.wear_volume);
        ASSERT_TRUE(l.resolution.limit);
        EXPECT_EQ(bits(l.resolution.sphere_radius), bits(flat_limit.resolution.sphere_radius));
        EXPECT_NEAR(l.wear_volume, flat_limit.wear_volume,
                    l.resolution.limit->uncertainty + flat_limit.resolution.limit->uncertainty);
        EXPECT_NE(bits(l.wear_volume), bits(flat_limit.wear_volume));  // (the shape's own run)
    }
}

// ---- what is refused ------------------------------------------------------------------------------
TEST(ShapeImpact, UnsupportedProtocolsAreRefusedNamingTheShape) {
    const auto key_of = [](const Scene& s) {
        try {
            wearsim::validate(s);
        } catch (const wearsim::InputError& e) {
            return e.key();
        }
        return std::string("(accepted)");
    };
    Scene s = on(SurfaceShape::sphere, 1.0);
    EXPECT_EQ(key_of(s), "(accepted)");
    Scene clump = s;
    clump.projectile.shape = "dimer";  // (clumps run on shapes, without build-up: docs/shapes.md)
    EXPECT_EQ(key_of(clump), "(accepted)");
    clump.model.build_up = wearsim::BuildUp::pile_up;
    EXPECT_EQ(key_of(clump), "wear.build_up");
    Scene pile = s;
    pile.model.build_up = wearsim::BuildUp::pile_up;  // (build-up runs on every shape)
    EXPECT_EQ(key_of(pile), "(accepted)");
    pile.model.removal = wearsim::Removal::critical_strain;
    pile.model.removal_reference = wearsim::RemovalReference::mean_surface;
    EXPECT_EQ(key_of(pile), "wear.removal_reference");  // (the flat lattice's only)
    Scene half = s;
    half.model.elasticity = wearsim::SurfaceElasticity::half_space;
    EXPECT_EQ(key_of(half), "surface.shape");
    Scene patch = s;
    patch.surface.rows = 21;
    patch.surface.columns = 21;
    EXPECT_EQ(key_of(patch), "surface.shape");
    Scene small = s;
    small.surface.radius = 0.01;  // below R_p + r_s
    EXPECT_EQ(key_of(small), "surface.radius");
    Scene none = s;
    none.surface.radius.reset();
    EXPECT_EQ(key_of(none), "surface.radius");
    Scene flat_with = flat();
    flat_with.surface.radius = 1.0;
    EXPECT_EQ(key_of(flat_with), "surface.radius");
    Scene miss = on(SurfaceShape::cylinder, 1.0, 1.02);  // beyond R + r
    EXPECT_EQ(key_of(miss), "impact.aim");
}

}  // namespace
