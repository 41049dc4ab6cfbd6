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
#include <numbers>
#include <string>

#include "lattice_stl.hpp"
#include "protocols/impact_run.hpp"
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
// with removal (cutting and the strain's) the net is the removed volume, to the same. Without
// removal in the fast loop, with it in the reference (BothLoopsAgree: the loops give the same).
enum class Target { cylinder, sphere, mesh };
Scene target(Target t, Removal removal) {
    return t == Target::cylinder ? on(SurfaceShape::cylinder, 30 * kRp, removal)
           : t == Target::sphere ? on(SurfaceShape::sphere, 30 * kRp, removal)
                                 : on_plate(removal);
}
class ShapeBuildUpVolume : public ::testing::TestWithParam<Target> {};
TEST_P(ShapeBuildUpVolume, IsConserved) {
    for (const Removal removal : {Removal::none, Removal::cutting_and_critical_strain}) {
        SCOPED_TRACE(removal == Removal::none ? "no removal" : "removal");
        const ImpactResult r = run(target(GetParam(), removal),
                                   removal == Removal::none ? StepLoop::neighbour_list
                                                            : StepLoop::reference);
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
INSTANTIATE_TEST_SUITE_P(ShapeBuildUp, ShapeBuildUpVolume,
                         ::testing::Values(Target::cylinder, Target::sphere, Target::mesh),
                         [](const auto& i) {
                             return std::string(i.param == Target::cylinder ? "cylinder"
                                                : i.param == Target::sphere ? "sphere"
                                                                            : "mesh");
                         });

// With build-up a later impact can come down over the pile of an earlier one, which stands
// above the undisturbed shape: it must start clear of it, as the flat's starts start_gap above
// surface.top (impact_run.hpp: the first touch of the shape offset by CurvedSites::sink). A
// normal impact on a cylinder, then a second aimed straight over the highest site of its lip,
// with start_gap (10 nm) far below the lip's height: the second's first step has no contact.
// (Started start_gap above the undisturbed shape, it begins inside the lip: contacts at step 0.)
TEST(ShapeBuildUp, AnImpactStartsClearOfThePilesOfEarlierOnes) {
    Scene s = on(SurfaceShape::cylinder, 1000 * kRp);
    s.impact.angle = std::numbers::pi / 2;
    s.run.start_gap = 1e-8;
    std::unique_ptr<wearsim::detail::ImpactStorage> storage;
    wearsim::detail::reset_surface(s, storage);
    wearsim::Surface& surface = storage->surface;
    const ImpactResult first = wearsim::detail::impact_on_surface_with_scene_laws(
        s, surface, storage->loops, storage->skin_per_sphere_radius, nullptr);
    ASSERT_GT(first.max_depth, 0.0);
    wearsim::clear_contact_state(surface);
    const wearsim::SurfaceArrays& a = surface.spheres;
    std::size_t top = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (-(a.wear_normal[i] + a.wear_scratch[i]) > -(a.wear_normal[top] + a.wear_scratch[top]))
            top = i;
    const double lip = -(a.wear_normal[top] + a.wear_scratch[top]);
    ASSERT_GT(lip, 100 * s.run.start_gap);
    struct FirstSteps final : wearsim::HistoryObserver {
        int contacts = 0;  // over steps 0 and 1
        std::int64_t seen = 0;
        void on_sample(const wearsim::HistorySample& h) override {
            if (h.step <= 1) contacts += h.contacts, ++seen;
        }
    } observer;
    Scene second = s;
    second.impact.aim = {a.x[top], a.y[top]};
    const ImpactResult r = wearsim::detail::impact_on_surface_with_scene_laws(
        second, surface, storage->loops, storage->skin_per_sphere_radius, &observer);
    EXPECT_EQ(observer.seen, 2);
    EXPECT_EQ(observer.contacts, 0) << "lip " << lip << " m";
    EXPECT_GT(r.max_depth, 0.0);
}

// The flat limit: at the crest of a shape of radius R the build-up impact tends to the flat's as
// R grows. Without build-up the shapes' WV is within 0.2 % of the flat's at R >= 50 R_p (the
// lattice's rows, docs/shapes.md "Flat limit"); with it the ring's centre is snapped to d/4 in
// the tangents about the site under the particle, where the flat's grid is fixed, and the pile
// meets later contacts: at R = 1000 R_p the displaced and piled volumes are 0.01 % below the
// flat's, the lip 0.4 % (cylinder) and 0.2 % (sphere) higher, as on a plate mesh of the flat's
// own sites (0.34 %: the rule's, not the shape's; docs/shapes.md, "Build-up and removal on a
// shape"); bounded here by 1 %. As R falls the convex target's contact narrows: at R = 10 R_p
// the crater is 0.3-0.5 % larger and the lip 0.8 % (cylinder) and 5.6 % (sphere) higher, both
// more than at 1000 R_p.
TEST(ShapeBuildUp, FlatLimit) {
    const ImpactResult flat = run(fine_fig5());
    ASSERT_TRUE(flat.build_up);
    const auto rel = [](double a, double b) { return a / b - 1.0; };
    for (const SurfaceShape shape : {SurfaceShape::cylinder, SurfaceShape::sphere}) {
        SCOPED_TRACE(shape == SurfaceShape::cylinder ? "cylinder" : "sphere");
        const ImpactResult big = run(on(shape, 1000 * kRp)), small = run(on(shape, 10 * kRp));
        const double lip_big = rel(big.build_up->max_pile_height, flat.build_up->max_pile_height);
        const double crater_big = rel(big.build_up->displaced, flat.build_up->displaced);
        EXPECT_LT(std::abs(crater_big), 0.01);
        EXPECT_LT(std::abs(rel(big.build_up->piled, flat.build_up->piled)), 0.01);
        EXPECT_LT(std::abs(lip_big), 0.01);
        EXPECT_NEAR(big.cor, flat.cor, 0.002 * flat.cor);  // (measured 0.01 %)
        EXPECT_GT(rel(small.build_up->max_pile_height, flat.build_up->max_pile_height), lip_big);
        EXPECT_GT(std::abs(rel(small.build_up->displaced, flat.build_up->displaced)),
                  std::abs(crater_big));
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

// A stream onto a tube with build-up and removal (test_tube_stream.cpp's tube: R = 20 mm, a 1 mm
// ball at 30 m/s in a cross flow over 4 mm about the crest): each impact's net change of sum a_i^0 s_i (its wear volume)
// is its removed volume and displaced - piled is too, to the rounding of the sums (1e-12 of the
// moved volume, as test_build_up.cpp's flat stream); both loops give the same rows to the bit (as
// a single impact: BothLoopsAgree); a stop after impact 5 and a resume give the uninterrupted
// stream bit for bit (the checkpoint holds the sites' x, y, depths and strains and each row's
// removed_in_area, which the shape's block follows).
Scene tube_stream(std::int64_t impacts) {
    Scene s;
    s.surface.sphere_radius = 0.25e-3;
    s.surface.spacing = 0.6e-3;
    s.surface.hardness = 1.7e9;
    s.surface.shape = SurfaceShape::cylinder;
    s.surface.radius = 20e-3;
    s.projectile.radius = 1e-3;
    s.projectile.density = 8000;
    s.run.dt.reset();  // "auto"
    s.model.build_up = BuildUp::pile_up;
    s.model.removal = Removal::cutting_and_critical_strain;
    s.model.critical_strain = 0.002;
    wearsim::StreamSpec st;
    st.impacts = impacts;
    st.area = std::array<double, 2>{4e-3, 2e-3};
    st.speed = 30;
    st.angle = std::numbers::pi / 2;  // (a tube's cross flow: the local angles from the aims)
    st.seed = 5;
    s.stream = st;
    return s;
}
TEST(ShapeBuildUp, TubeStreamRemovesAndResumesBitForBit) {
    const Scene s = tube_stream(12);
    const wearsim::StreamResult whole = wearsim::run_stream(s);
    ASSERT_TRUE(whole.summary.build_up);
    EXPECT_GT(whole.summary.build_up->removed_volume, 0.0);
    for (const wearsim::StreamImpact& r : whole.impacts) {
        const double scale = std::abs(r.displaced_volume) + std::abs(r.piled_volume) + 1e-30;
        EXPECT_NEAR(r.displaced_volume - r.piled_volume, r.removed_volume, 1e-12 * scale) << r.impact;
        EXPECT_NEAR(r.wear_volume, r.removed_volume, 1e-12 * scale) << r.impact;
    }
    Scene ref = s;
    ref.execution.step_loop = StepLoop::reference;
    const wearsim::StreamResult slow = wearsim::run_stream(ref);
    ASSERT_EQ(slow.impacts.size(), whole.impacts.size());
    for (std::size_t k = 0; k < whole.impacts.size(); ++k) {
        EXPECT_EQ(bits(slow.impacts[k].cor), bits(whole.impacts[k].cor)) << k;
        EXPECT_EQ(bits(slow.impacts[k].removed_volume), bits(whole.impacts[k].removed_volume)) << k;
        EXPECT_EQ(bits(slow.impacts[k].piled_volume), bits(whole.impacts[k].piled_volume)) << k;
    }
    const wearsim_test::StoppedStream stopped =
        wearsim_test::stop_and_resume(s, 1, 5, "shape_build_up");
    ASSERT_FALSE(stopped.first.complete);
    const wearsim::StreamResult& resumed = stopped.rest;
    ASSERT_TRUE(resumed.complete);
    EXPECT_EQ(resumed.resumed, 5);
    ASSERT_EQ(resumed.impacts.size(), whole.impacts.size());
    for (std::size_t k = 0; k < whole.impacts.size(); ++k) {
        EXPECT_EQ(bits(resumed.impacts[k].wear_volume), bits(whole.impacts[k].wear_volume)) << k;
        EXPECT_EQ(bits(resumed.impacts[k].cor), bits(whole.impacts[k].cor)) << k;
        EXPECT_EQ(bits(resumed.impacts[k].removed_volume), bits(whole.impacts[k].removed_volume)) << k;
        EXPECT_EQ(bits(resumed.impacts[k].removed_in_area), bits(whole.impacts[k].removed_in_area)) << k;
        EXPECT_EQ(bits(resumed.impacts[k].piled_volume), bits(whole.impacts[k].piled_volume)) << k;
    }
    EXPECT_EQ(resumed.surface.x, whole.surface.x);
    EXPECT_EQ(resumed.surface.z, whole.surface.z);
    EXPECT_EQ(resumed.surface.displacement, whole.surface.displacement);
}

}  // namespace
