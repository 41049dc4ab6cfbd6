// Streams onto a ball, a mesh and a height map (docs/shapes.md, "Streams onto a sphere, a mesh or
// a height map"). On a ball the stream comes straight down (-z), each impact's local angle and
// polar angle follow from where it lands, sphere_wear.csv the wear in rings of the polar angle;
// on a mesh or a height map the stream's direction and aims are the flat's, and every drawn aim
// must reach the target. The material is the tiny CLI scene's (a 1 mm ball at 30 m/s, r_s =
// 0.25 mm, d = 0.6 mm).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "lattice_stl.hpp"
#include "stored_sites_checks.hpp"
#include "stream_resume.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/kernels/erosion_laws.hpp"
#include "wearsim/stream.hpp"

namespace {

using wearsim::Scene;
using wearsim::StreamImpact;
using wearsim::StreamResult;

constexpr double kR = 20e-3;  // the ball's radius [m]
constexpr double kDeg = std::numbers::pi / 180.0;

Scene tiny_stream(std::int64_t impacts) {
    Scene s;
    s.surface.sphere_radius = 0.25e-3;
    s.surface.spacing = 0.6e-3;
    s.surface.hardness = 1.7e9;
    s.projectile.radius = 1e-3;
    s.projectile.density = 8000;
    s.run.dt.reset();  // "auto"
    wearsim::StreamSpec st;
    st.impacts = impacts;
    st.area = std::array<double, 2>{2e-3, 2e-3};
    st.speed = 30;
    st.angle = std::numbers::pi / 2;
    st.speed_sd = 2;
    st.radius_sd = 0.05e-3;
    st.seed = 5;
    s.stream = st;
    return s;
}

// A ball of R = 20 mm hit over a square of side `side` about its pole.
Scene ball_stream(std::int64_t impacts, double side = 20e-3) {
    Scene s = tiny_stream(impacts);
    s.surface.shape = wearsim::SurfaceShape::sphere;
    s.surface.radius = kR;
    s.stream->area = std::array<double, 2>{side, side};
    return s;
}

// The plate of 41 x 41 vertices on the flat lattice's sites (x within 10.4 mm, y within 12 mm
// of the origin): the stream of tiny_stream at 60 deg +- 5 deg over 2 mm x 2 mm stays on it.
Scene plate_stream(std::int64_t impacts) {
    static const std::filesystem::path plate =
        wearsim_test::write("shape_stream_plate.stl", wearsim_test::plate_stl(0.6e-3, 41, 41));
    Scene s = tiny_stream(impacts);
    s.surface.shape = wearsim::SurfaceShape::mesh;
    s.surface.mesh = plate.string();
    s.stream->angle = 60 * kDeg;
    s.stream->angle_sd = 5 * kDeg;
    return s;
}

StreamResult run(const Scene& s, int threads = 1) {
    wearsim::StreamOptions o;
    o.threads = threads;
    return wearsim::run_stream(s, o);
}

std::string key_of(const Scene& s) {
    try {
        wearsim::run_stream(s);
    } catch (const wearsim::InputError& e) {
        return e.key();
    }
    return "";
}

// Impact 1 of a ball stream is the single impact of its scene on a fresh ball, bit for bit, in
// both step loops; its local angle is the single impact's, its polar angle and azimuth those of
// the first touch's normal, and (the stream coming along -z) the local angle is 90 deg minus the
// polar angle.
TEST(SphereStream, FirstImpactIsTheSingleImpactOnTheBall) {
    for (const auto loop : {wearsim::StepLoop::neighbour_list, wearsim::StepLoop::reference}) {
        SCOPED_TRACE(loop == wearsim::StepLoop::reference ? "reference" : "neighbour_list");
        Scene s = ball_stream(1);
        s.execution.step_loop = loop;
        const StreamResult st = run(s);
        const wearsim::ImpactResult r = wearsim::run_impact(wearsim::stream_impact_scene(s, 1));
        wearsim_test::expect_first_row_is_the_single_impact(st, r);
        ASSERT_FALSE(st.impacts.empty());
        ASSERT_TRUE(r.shape_impact.has_value());
        const StreamImpact& row = st.impacts[0];
        const auto& n = r.shape_impact->normal;
        EXPECT_EQ(row.phi_deg, std::acos(n[2]) / kDeg);
        EXPECT_EQ(row.azimuth_deg, std::atan2(n[1], n[0]) / kDeg);
    }
}

// Where the impacts land: at aim (x, y), the first touch of the vertical line on the ball's
// sites' surface offset by r = R_p + r_s, whose normal is at sin(polar) = |aim| / (R + r) from
// the pole, and the azimuth of the aim; an aim at the pole lands at polar 0 and 90 deg exactly.
TEST(SphereStream, PolarAngleAzimuthAndLocalAngle) {
    Scene pole = ball_stream(1, 0.0);
    pole.stream->speed_sd = 0;
    pole.stream->radius_sd = 0;
    const StreamImpact at = run(pole).impacts.at(0);
    EXPECT_EQ(at.aim_x, 0.0);
    EXPECT_EQ(at.phi_deg, 0.0);
    EXPECT_EQ(at.local_angle_deg, 90.0);
    const StreamResult many = run(ball_stream(20, 24e-3));
    for (const StreamImpact& r : many.impacts) {
        const double reach = r.radius + 0.25e-3, b = std::hypot(r.aim_x, r.aim_y);
        EXPECT_NEAR(r.phi_deg, std::asin(b / (kR + reach)) / kDeg, 1e-9);
        EXPECT_NEAR(r.local_angle_deg, 90.0 - r.phi_deg, 1e-9);
        EXPECT_NEAR(r.azimuth_deg, std::atan2(r.aim_y, r.aim_x) / kDeg, 1e-9);
    }
}

// Both step loops give the same stream on the ball, to the bit; the displaced sites are the same
// (the reference loop stores every sphere it finds, the fast loop lists those its lists held).
TEST(SphereStream, BothStepLoopsGiveTheSameStream) {
    Scene fast = ball_stream(12, 6e-3);  // (craters that overlap)
    fast.stream->erosion_laws = true;
    Scene reference = fast;
    reference.execution.step_loop = wearsim::StepLoop::reference;
    const StreamResult a = run(reference), b = run(fast);
    EXPECT_GT(a.summary.wear_volume, 0.0);
    wearsim_test::expect_loops_agree_on_stream(a, b, true, false);
    ASSERT_EQ(a.tube_wear.size(), b.tube_wear.size());
    for (std::size_t k = 0; k < a.tube_wear.size(); ++k)
        EXPECT_EQ(a.tube_wear[k].displaced_volume, b.tube_wear[k].displaced_volume);
    const auto displaced = [](const wearsim::SurfaceSnapshot& s) {
        std::vector<std::array<double, 5>> v;
        for (std::size_t i = 0; i < s.x.size(); ++i)
            if (s.displacement[i] != 0.0) v.push_back({s.x[i], s.y[i], s.z[i], s.nz[i], s.displacement[i]});
        std::sort(v.begin(), v.end());
        return v;
    };
    EXPECT_FALSE(displaced(a.surface).empty());
    EXPECT_EQ(displaced(a.surface), displaced(b.surface));
}

// A stop and a resume give the uninterrupted stream bit for bit (the checkpoint keeps the ball's
// sites, stored again with their frames from its lattice, their x and y, and each row's local
// angle, polar angle and azimuth), for 1 and 2 threads.
TEST(SphereStream, StopAndResumeIsTheUninterruptedStream) {
    Scene s = ball_stream(30, 8e-3);
    s.stream->erosion_laws = true;
    const StreamResult whole = run(s);
    for (const int threads : {1, 2}) {
        SCOPED_TRACE(std::to_string(threads) + " threads");
        const wearsim_test::StoppedStream r = wearsim_test::stop_and_resume(s, threads, 11, "ball");
        ASSERT_FALSE(r.first.complete);
        ASSERT_EQ(r.first.impacts.size(), 11u);
        ASSERT_TRUE(r.rest.complete);
        EXPECT_EQ(r.rest.resumed, 11);
        ASSERT_EQ(whole.impacts.size(), r.rest.impacts.size());
        for (std::size_t k = 0; k < whole.impacts.size(); ++k)
            EXPECT_EQ(wearsim::stream_csv_row(whole.impacts[k], true, false, true, false, true),
                      wearsim::stream_csv_row(r.rest.impacts[k], true, false, true, false, true));
        EXPECT_EQ(whole.surface.x, r.rest.surface.x);
        EXPECT_EQ(whole.surface.z, r.rest.surface.z);
        EXPECT_EQ(whole.surface.displacement, r.rest.surface.displacement);
        ASSERT_EQ(whole.tube_wear.size(), r.rest.tube_wear.size());
        for (std::size_t k = 0; k < whole.tube_wear.size(); ++k)
            EXPECT_EQ(whole.tube_wear[k].displaced_volume, r.rest.tube_wear[k].displaced_volume);
        EXPECT_EQ(whole.summary.tube->wear_volume, r.rest.summary.tube->wear_volume);
    }
}

// The wear down the ball: 36 rings of 5 deg of the polar angle from 0 to 180 deg, their displaced
// volumes adding up to the stream's wear (to rounding: sites against impacts' changes), their
// impacts to the stream's; a stream from above lands nothing below the equator and wears
// nothing far below it; the closed-form laws take each impact's local angle.
TEST(SphereStream, WearDownTheBallAndLawsAtTheLocalAngle) {
    Scene s = ball_stream(60, 28e-3);
    s.stream->erosion_laws = true;
    const StreamResult r = run(s);
    ASSERT_EQ(r.tube_wear.size(), 36u);
    EXPECT_EQ(r.tube_wear.front().phi_lo, 0.0);
    EXPECT_EQ(r.tube_wear.back().phi_hi, 180.0);
    std::int64_t impacts = 0;
    double displaced = 0, impact_wear = 0;
    for (const wearsim::TubeWearBin& b : r.tube_wear) {
        impacts += b.impacts;
        displaced += b.displaced_volume;
        impact_wear += b.impact_wear_volume;
        if (b.phi_lo >= 100.0) EXPECT_EQ(b.displaced_volume, 0.0) << b.phi_lo;
        if (b.phi_lo >= 90.0) EXPECT_EQ(b.impacts, 0) << b.phi_lo;
    }
    EXPECT_EQ(impacts, 60);
    ASSERT_TRUE(r.summary.tube.has_value());
    EXPECT_EQ(r.summary.tube->wear_volume, displaced);
    EXPECT_NEAR(displaced, r.summary.wear_volume, 1e-12 * r.summary.wear_volume);
    EXPECT_NEAR(impact_wear, r.summary.wear_volume, 1e-12 * r.summary.wear_volume);
    EXPECT_TRUE(std::isnan(r.summary.ra));
    for (const StreamImpact& row : r.impacts)
        EXPECT_EQ(row.oka_volume, wearsim::kernels::oka_volume(row.mass, row.speed,
                                                               row.local_angle_deg * kDeg,
                                                               2 * row.radius, 1.7, 7800.0));
    // sphere_wear.csv: its head names the polar rings
    EXPECT_EQ(wearsim::tube_wear_csv(r.tube_wear, false, true).rfind("polar_lo,polar_hi,", 0), 0u);
}

// The keys a ball stream refuses, each naming its key: the rectangle's corner beyond the ball's
// disc (one at R exactly runs), a jet wider than R, another angle, an angle spread, build-up.
TEST(SphereStream, RefusedKeys) {
    const double side = kR * std::sqrt(2.0);  // (its half diagonal R, to rounding)
    Scene s = ball_stream(1, side * 1.001);
    EXPECT_EQ(key_of(s), "stream.area");
    s = ball_stream(1);
    s.stream->area = std::array<double, 2>{2 * kR, 0.0};  // (corner at R: allowed)
    EXPECT_EQ(key_of(s), "");
    s.stream->area = std::array<double, 2>{2 * kR, 1e-4};
    EXPECT_EQ(key_of(s), "stream.area");
    s = ball_stream(1);
    s.stream->area.reset();
    s.stream->jet_diameter = 1.01 * kR;
    EXPECT_EQ(key_of(s), "stream.jet_diameter");
    s.stream->jet_diameter = kR;
    EXPECT_EQ(key_of(s), "");
    s = ball_stream(1);
    s.stream->angle = 60 * kDeg;
    EXPECT_EQ(key_of(s), "stream.angle");
    s = ball_stream(1);
    s.stream->angle_sd = 0.01;
    EXPECT_EQ(key_of(s), "stream.angle_sd");
    s = ball_stream(1);
    s.model.build_up = wearsim::BuildUp::pile_up;  // (build-up runs on every shape)
    EXPECT_EQ(key_of(s), "");
    s.model.removal = wearsim::Removal::critical_strain;
    s.model.removal_reference = wearsim::RemovalReference::mean_surface;
    EXPECT_EQ(key_of(s), "wear.removal_reference");  // (the flat lattice's only)
}

// A plate whose vertices are the flat lattice's sites gives the flat's stream: each impact's
// wear, COR and depth to 1e-11 relative and the same steps, in both loops (the single impacts'
// bound, test_mesh_impact.cpp: the same sites, starts and normals, the areas a_s but for their
// rounding, the sums in another order; the stream adds nothing of its own that differs, as each
// impact's wear is its sites' change of height times their area).
TEST(MeshStream, PlateStreamIsTheFlatStream) {
    for (const auto loop : {wearsim::StepLoop::neighbour_list, wearsim::StepLoop::reference}) {
        SCOPED_TRACE(loop == wearsim::StepLoop::reference ? "reference" : "neighbour_list");
        Scene mesh = plate_stream(16);
        mesh.execution.step_loop = loop;
        Scene flat = mesh;
        flat.surface.shape = wearsim::SurfaceShape::flat;
        flat.surface.mesh.reset();
        const StreamResult a = run(flat), b = run(mesh);
        ASSERT_EQ(a.impacts.size(), b.impacts.size());
        std::size_t worn = 0;
        for (std::size_t k = 0; k < a.impacts.size(); ++k) {
            const StreamImpact &f = a.impacts[k], &m = b.impacts[k];
            SCOPED_TRACE("impact " + std::to_string(k + 1));
            EXPECT_EQ(m.angle, f.angle);
            EXPECT_EQ(m.steps, f.steps);
            EXPECT_NEAR(m.wear_volume, f.wear_volume, 1e-11 * a.summary.wear_volume);
            EXPECT_NEAR(m.cor, f.cor, 1e-11);
            EXPECT_NEAR(m.max_depth, f.max_depth, 1e-11 * f.max_depth);
            EXPECT_NEAR(m.local_angle_deg, f.angle / kDeg, 1e-9);
            worn += f.wear_volume > 0.0;
        }
        EXPECT_GT(worn, 8u);
        EXPECT_NEAR(b.summary.wear_volume, a.summary.wear_volume, 1e-11 * a.summary.wear_volume);
    }
}

// A height map of the plane z = 0 (4 x 3 irregular nodes, as HeightMap's flat limit: a plane
// needs no more) gives the flat's stream too, to the same bound: the flat's sites in its site
// order, normals +z, areas a_s exactly, the same starts (t = 0).
TEST(MeshStream, PlaneHeightMapStreamIsTheFlatStream) {
    std::string map = "x,y,z\n";
    for (const double y : {-20e-3, 0.4e-3, 20e-3})
        for (const double x : {-25e-3, -3.1e-3, 7e-3, 45e-3})
            map += wearsim_test::num(x) + "," + wearsim_test::num(y) + ",0\n";
    Scene h = plate_stream(16);
    h.surface.mesh.reset();
    h.surface.shape = wearsim::SurfaceShape::height_map;
    h.surface.height_map = wearsim_test::write("shape_stream_plane.csv", map).string();
    Scene flat = h;
    flat.surface.shape = wearsim::SurfaceShape::flat;
    flat.surface.height_map.reset();
    const StreamResult a = run(flat), b = run(h);
    ASSERT_EQ(a.impacts.size(), b.impacts.size());
    for (std::size_t k = 0; k < a.impacts.size(); ++k) {
        SCOPED_TRACE("impact " + std::to_string(k + 1));
        EXPECT_EQ(b.impacts[k].steps, a.impacts[k].steps);
        EXPECT_NEAR(b.impacts[k].wear_volume, a.impacts[k].wear_volume, 1e-11 * a.summary.wear_volume);
        EXPECT_NEAR(b.impacts[k].cor, a.impacts[k].cor, 1e-11);
    }
    EXPECT_GT(a.summary.wear_volume, 0.0);
}

// Both loops, to the bit, and a stop and resume the uninterrupted stream (the checkpoint holds the
// mesh's sites as they are, checked against the mesh's own, their x and y and each row's local
// angle), on the plate.
TEST(MeshStream, BothLoopsAgreeAndResumeIsTheUninterruptedStream) {
    Scene fast = plate_stream(10);
    Scene reference = fast;
    reference.execution.step_loop = wearsim::StepLoop::reference;
    const StreamResult a = run(reference), b = run(fast);
    EXPECT_GT(a.summary.wear_volume, 0.0);
    wearsim_test::expect_loops_agree_on_stream(a, b, false, true);
    EXPECT_EQ(b.surface.x.size(), 41u * 41u);  // (every vertex, as a single impact's)
    const wearsim_test::StoppedStream r = wearsim_test::stop_and_resume(fast, 1, 4, "plate");
    ASSERT_FALSE(r.first.complete);
    ASSERT_TRUE(r.rest.complete);
    EXPECT_EQ(r.rest.resumed, 4);
    wearsim_test::expect_loops_agree_on_stream(b, r.rest, false, true);
}

// A drawn aim whose line misses the target is refused before the first impact, naming the
// stream's key and the impact: a rectangle wider than the plate, a jet off a height map's
// rectangle; one within them runs. (The aims are checked, not the rectangle's corners: a mesh may
// have holes, and an oblique line may leave a map's rectangle before it touches.)
TEST(MeshStream, AimsThatMissAreRefused) {
    Scene s = plate_stream(30);
    s.stream->area = std::array<double, 2>{30e-3, 1e-3};
    try {
        wearsim::run_stream(s);
        ADD_FAILURE() << "not refused";
    } catch (const wearsim::InputError& e) {
        EXPECT_EQ(e.key(), "stream.area");
        EXPECT_NE(e.expected().find("'s aim ["), std::string::npos) << e.what();
    }
    s.stream->area.reset();
    s.stream->jet_diameter = 40e-3;
    EXPECT_EQ(key_of(s), "stream.jet_diameter");
    // a height map of 4 mm x 4 mm (a plate, 9 x 9 nodes)
    std::string map = "x,y,z\n";
    for (int i = 0; i <= 8; ++i)
        for (int j = 0; j <= 8; ++j)
            map += std::to_string((i - 4) * 0.5e-3) + "," + std::to_string((j - 4) * 0.5e-3) + ",0\n";
    Scene h = tiny_stream(3);
    h.surface.shape = wearsim::SurfaceShape::height_map;
    h.surface.height_map = wearsim_test::write("shape_stream_map.csv", map).string();
    h.stream->area.reset();
    h.stream->jet_diameter = 6e-3;  // (aims up to 6 mm from the origin: off the map)
    EXPECT_EQ(key_of(h), "stream.jet_diameter");
    h.stream->jet_diameter = 0.5e-3;
    EXPECT_EQ(key_of(h), "");
    h.model.build_up = wearsim::BuildUp::pile_up;  // (build-up runs on every shape)
    EXPECT_EQ(key_of(h), "");
}

}  // namespace
