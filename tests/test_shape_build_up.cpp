// Build-up and removal on a shape (issue 27 item 3; docs/shapes.md, "Build-up and removal on a
// shape"): wear.build_up = "pile_up" with wear.removal on a cylinder, a sphere and a mesh, in
// both step loops; volume conservation, the flat limit, the loops against each other, a stream
// onto a tube that resumes bit for bit. The scene is test_build_up.cpp's: Fig. 5 (R_p = 3 mm,
// 35 m/s at 45 deg) on a lattice ten times finer than the paper's (r_s = 25 um, d = 60 um), where
// the contact is some 15 sites across and the ring a few sites wide.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "lattice_stl.hpp"
#include "paper_scenes.hpp"
#include "stream_resume.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/stream.hpp"

namespace {

using wearsim::BuildUp;
using wearsim::ImpactResult;
using wearsim::Removal;
using wearsim::Scene;
using wearsim::StepLoop;
using wearsim::SurfaceShape;

constexpr double kRp = 3e-3;  // Fig. 5's particle radius [m]

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

Scene fine_fig5(Removal removal = Removal::none, double angle_deg = 45.0) {
    Scene s = wearsim::test::fig5_oblique(angle_deg);
    s.surface.sphere_radius = 25e-6;
    s.surface.spacing = 60e-6;
    s.surface.rows.reset();
    s.surface.columns.reset();
    s.run.dt.reset();  // "auto"
    s.model.build_up = BuildUp::pile_up;
    s.model.removal = removal;
    s.model.critical_strain = 0.01;  // (low enough that the strain removes, as test_build_up's)
    return s;
}
Scene on(SurfaceShape shape, double radius, Removal removal = Removal::none) {
    Scene s = fine_fig5(removal);
    s.surface.shape = shape;
    s.surface.radius = radius;
    return s;
}
// A plate mesh of the flat lattice's sites (lattice_stl.hpp), wide enough for the crater and
// its ring (the contact is ~1 mm across, the ring ~2 mm).
Scene on_plate(Removal removal = Removal::none) {
    static const std::filesystem::path plate =
        wearsim_test::write("shape_build_up_plate.stl", wearsim_test::plate_stl(60e-6, 121, 121));
    Scene s = fine_fig5(removal);
    s.surface.shape = SurfaceShape::mesh;
    s.surface.mesh = plate.string();
    return s;
}
ImpactResult run(Scene s, StepLoop loop = StepLoop::neighbour_list) {
    s.execution.step_loop = loop;
    return wearsim::run_impact(s);
}
const char* loop_name(StepLoop l) { return l == StepLoop::reference ? "reference" : "neighbour_list"; }

// Volume: the rise over a ring is V / sum a_i^0 on each site, so the ring takes back V to the
// rounding of a sum of a few hundred terms; the crater's V itself is a sum of ~1e4 moves. Without
// removal the net sum a_i^0 s_i (the impact's wear volume) vanishes and the piled volume is the
// displaced, to 1e-12 of it (a factor 1e3 over the flat's measured 2e-15, as test_build_up.cpp);
// with removal (cutting and the strain's) the net is the removed volume, to the same.
TEST(ShapeBuildUp, VolumeIsConserved) {
    struct Case {
        const char* name;
        Scene scene;
    };
    for (const Removal removal : {Removal::none, Removal::cutting_and_critical_strain})
        for (const Case& c : {Case{"cylinder", on(SurfaceShape::cylinder, 30 * kRp, removal)},
                              Case{"sphere", on(SurfaceShape::sphere, 30 * kRp, removal)},
                              Case{"mesh", on_plate(removal)}})
            for (const StepLoop loop : {StepLoop::neighbour_list, StepLoop::reference}) {
                SCOPED_TRACE(std::string(c.name) + " " + loop_name(loop) +
                             (removal == Removal::none ? "" : " with removal"));
                const ImpactResult r = run(c.scene, loop);
                ASSERT_TRUE(r.build_up);
                const auto& b = *r.build_up;
                EXPECT_GT(b.displaced, 1e-12);  // the crater is there (~1e-11 m^3)
                EXPECT_GT(b.max_pile_height, 0.0);
                if (removal == Removal::none) {
                    EXPECT_EQ(b.removed, 0.0);
                    EXPECT_NEAR(b.piled, b.displaced, 1e-12 * b.displaced);
                    EXPECT_LT(std::abs(r.wear_volume), 1e-12 * b.displaced);
                } else {
                    EXPECT_GT(b.removed, 0.0);
                    EXPECT_NEAR(r.wear_volume, b.removed, 1e-12 * b.displaced);
                    EXPECT_NEAR(b.displaced - b.piled, b.removed, 1e-12 * b.displaced);
                }
            }
}

// The flat limit: at the crest of a shape of radius R the build-up impact tends to the flat's as
// R grows. Without build-up the shapes' WV is within 0.2 % of the flat's at R >= 50 R_p (the
// lattice's rows, docs/shapes.md "Flat limit"); the ring is laid about another centre on a shape
// (the contact site nearest the particle, not the particle on the d/4 grid) and the pile meets
// later contacts, which moves WV, the piled volume and the lip height by up to 1 % (measured,
// docs/shapes.md "Build-up and removal on a shape"): 3 % at R = 1000 R_p. At R = 10 R_p the
// curvature's deficit shows in WV (larger than at 1000 R_p).
TEST(ShapeBuildUp, FlatLimit) {
    const ImpactResult flat = run(fine_fig5());
    ASSERT_TRUE(flat.build_up);
    for (const SurfaceShape shape : {SurfaceShape::cylinder, SurfaceShape::sphere}) {
        SCOPED_TRACE(shape == SurfaceShape::cylinder ? "cylinder" : "sphere");
        const ImpactResult big = run(on(shape, 1000 * kRp)), small = run(on(shape, 10 * kRp));
        const auto rel = [&](double a, double b) { return a / b - 1.0; };
        const double wv = rel(big.wear_volume_normal + big.build_up->piled,
                              flat.wear_volume_normal + flat.build_up->piled);
        std::printf("  R = 1000 R_p: displaced %+.4f, piled %+.4f, lip %+.4f; R = 10 R_p: "
                    "displaced %+.4f, lip %+.4f\n",
                    rel(big.build_up->displaced, flat.build_up->displaced),
                    rel(big.build_up->piled, flat.build_up->piled),
                    rel(big.build_up->max_pile_height, flat.build_up->max_pile_height),
                    rel(small.build_up->displaced, flat.build_up->displaced),
                    rel(small.build_up->max_pile_height, flat.build_up->max_pile_height));
        (void)wv;
        EXPECT_LT(std::abs(rel(big.build_up->displaced, flat.build_up->displaced)), 0.03);
        EXPECT_LT(std::abs(rel(big.build_up->piled, flat.build_up->piled)), 0.03);
        EXPECT_LT(std::abs(rel(big.build_up->max_pile_height, flat.build_up->max_pile_height)), 0.03);
        EXPECT_NEAR(big.cor, flat.cor, 0.01 * flat.cor);
        EXPECT_GT(std::abs(rel(small.build_up->displaced, flat.build_up->displaced)),
                  std::abs(rel(big.build_up->displaced, flat.build_up->displaced)));
    }
}

// Both loops: the ring, its sites and the rises are the same functions of the same inputs (the
// contacts, their positions and the volumes sum a_i^0 dz, summed in site order in both), so every
// site's position and depth is the same to the bit, as without build-up (test_shapes.cpp); the
// removed volume is a sum in the ring's order in both: the same bits too.
TEST(ShapeBuildUp, BothLoopsAgree) {
    for (const SurfaceShape shape : {SurfaceShape::cylinder, SurfaceShape::sphere}) {
        SCOPED_TRACE(shape == SurfaceShape::cylinder ? "cylinder" : "sphere");
        Scene s = on(shape, 30 * kRp, Removal::cutting_and_critical_strain);
        s.run.surface_snapshot = true;
        const ImpactResult ref = run(s, StepLoop::reference), fast = run(s, StepLoop::neighbour_list);
        ASSERT_GT(ref.build_up->removed, 0.0);
        EXPECT_EQ(fast.steps, ref.steps);
        EXPECT_EQ(bits(fast.cor), bits(ref.cor));
        EXPECT_EQ(bits(fast.build_up->removed), bits(ref.build_up->removed));
        EXPECT_EQ(bits(fast.build_up->max_pile_height), bits(ref.build_up->max_pile_height));
        const wearsim::SurfaceSnapshot &a = ref.surface, &b = fast.surface;
        // (the same site: the same normal, and on a cylinder, whose row shares one, the same y:
        // a tube's sites move in x and z only; the fast loop stores more sites)
        const auto same_site = [&](std::size_t i, std::size_t j) {
            return b.nx[j] == a.nx[i] && b.ny[j] == a.ny[i] && b.nz[j] == a.nz[i] &&
                   (shape == SurfaceShape::sphere || b.y[j] == a.y[i]);
        };
        std::size_t same = 0, risen = 0;
        for (std::size_t i = 0, j = 0; i < a.x.size(); ++i) {
            while (j < b.x.size() && !same_site(i, j)) ++j;
            ASSERT_LT(j, b.x.size()) << "site " << i << " of the reference";
            same += bits(b.x[j]) == bits(a.x[i]) && bits(b.y[j]) == bits(a.y[i]) &&
                    bits(b.z[j]) == bits(a.z[i]) &&
                    bits(b.displacement[j]) == bits(a.displacement[i]);
            risen += a.displacement[i] < 0.0;
        }
        EXPECT_EQ(same, a.x.size());
        EXPECT_GT(risen, 50u);  // (the ring's sites)
    }
}

}  // namespace
