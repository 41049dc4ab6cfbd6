// Streams onto a tube (surface.shape = "cylinder" in a [stream] scene; docs/shapes.md, "Streams
// onto a tube"): the cross flow comes straight down onto a tube whose axis is y, each impact runs
// in the curved loops (impact_run.hpp curved_impact_on_surface), stream.csv gets its local angle
// and phi, and tube_wear.csv the wear around the tube. The material is the tiny CLI scene's (a
// 1 mm ball at 30 m/s, r_s = 0.25 mm, d = 0.6 mm) on a tube of R = 20 mm.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/kernels/erosion_laws.hpp"
#include "wearsim/stream.hpp"
#include "lattice_stl.hpp"
#include "stored_sites_checks.hpp"
#include "stream_resume.hpp"

namespace {

using wearsim::Scene;
using wearsim::StreamImpact;
using wearsim::StreamResult;

constexpr double kR = 20e-3;  // the tube's radius [m]

Scene tube_stream(std::int64_t impacts, double side_y = 6e-3, double side_x = 2 * kR) {
    Scene s;
    s.surface.sphere_radius = 0.25e-3;
    s.surface.spacing = 0.6e-3;
    s.surface.hardness = 1.7e9;
    s.surface.shape = wearsim::SurfaceShape::cylinder;
    s.surface.radius = kR;
    s.projectile.radius = 1e-3;
    s.projectile.density = 8000;
    s.run.dt.reset();  // "auto"
    wearsim::StreamSpec st;
    st.impacts = impacts;
    st.area = std::array<double, 2>{side_x, side_y};
    st.speed = 30;
    st.angle = std::numbers::pi / 2;
    st.speed_sd = 2;
    st.radius_sd = 0.05e-3;
    st.seed = 5;
    s.stream = st;
    return s;
}

StreamResult run(const Scene& s, int threads = 1) {
    wearsim::StreamOptions o;
    o.threads = threads;
    return wearsim::run_stream(s, o);
}

void expect_same_surface(const wearsim::SurfaceSnapshot& a, const wearsim::SurfaceSnapshot& b) {
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.z, b.z);
    EXPECT_EQ(a.z0, b.z0);
    EXPECT_EQ(a.displacement, b.displacement);
    EXPECT_EQ(a.area, b.area);
    EXPECT_EQ(a.nx, b.nx);
}

void expect_same_stream(const StreamResult& a, const StreamResult& b) {
    ASSERT_EQ(a.impacts.size(), b.impacts.size());
    for (std::size_t k = 0; k < a.impacts.size(); ++k) {
        SCOPED_TRACE("impact " + std::to_string(k + 1));
        EXPECT_EQ(wearsim::stream_csv_row(a.impacts[k], true, false, true),
                  wearsim::stream_csv_row(b.impacts[k], true, false, true));
        EXPECT_EQ(a.impacts[k].wear_volume, b.impacts[k].wear_volume);
    }
    expect_same_surface(a.surface, b.surface);
    ASSERT_EQ(a.tube_wear.size(), b.tube_wear.size());
    for (std::size_t k = 0; k < a.tube_wear.size(); ++k) {
        EXPECT_EQ(a.tube_wear[k].displaced_volume, b.tube_wear[k].displaced_volume);
        EXPECT_EQ(a.tube_wear[k].impacts, b.tube_wear[k].impacts);
    }
}

// Impact 1 of a tube stream is the single impact of its scene on a fresh tube, bit for bit, in
// both step loops: its wear (sum a_i^0 s_i), the two parts, COR, steps; its local angle and phi
// the single impact's first touch.
TEST(TubeStream, FirstImpactIsTheSingleImpactOnTheTube) {
    for (const auto loop : {wearsim::StepLoop::neighbour_list, wearsim::StepLoop::reference}) {
        SCOPED_TRACE(loop == wearsim::StepLoop::reference ? "reference" : "neighbour_list");
        Scene s = tube_stream(1);
        s.execution.step_loop = loop;
        const StreamResult st = run(s);
        const wearsim::ImpactResult r = wearsim::run_impact(wearsim::stream_impact_scene(s, 1));
        wearsim_test::expect_first_row_is_the_single_impact(st, r);
        ASSERT_FALSE(st.impacts.empty());
        ASSERT_TRUE(r.shape_impact.has_value());
        const StreamImpact& row = st.impacts[0];
        EXPECT_EQ(row.phi_deg, std::atan2(r.shape_impact->normal[0], r.shape_impact->normal[2]) *
                                   (180.0 / std::numbers::pi));
    }
}

// An impact on the stagnation line (aim x = 0) lands at phi = 0 with the local angle 90 deg,
// exactly; off it, at aim x = b, phi = asin(b / (R + R_p + r_s)) and the local angle 90 deg - phi.
TEST(TubeStream, StagnationLineAndLocalAngles) {
    Scene s = tube_stream(1, 0.0, 0.0);
    s.stream->speed_sd = 0;
    s.stream->radius_sd = 0;
    const StreamImpact row = run(s).impacts.at(0);
    EXPECT_EQ(row.aim_x, 0.0);
    EXPECT_EQ(row.phi_deg, 0.0);
    EXPECT_EQ(row.local_angle_deg, 90.0);
    EXPECT_GT(row.wear_volume, 0.0);
    // the contact point: the crest below the aim (to the rounding of the first touch's t)
    EXPECT_EQ(row.contact_point[0], 0.0);
    EXPECT_EQ(row.contact_point[1], row.aim_y);
    EXPECT_NEAR(row.contact_point[2], 0.0, 1e-15);
    const StreamResult many = run(tube_stream(20, 6e-3));
    const double reach = 1e-3 + 0.25e-3;
    for (const StreamImpact& r : many.impacts) {
        const double phi = std::asin(r.aim_x / (kR + (r.radius - 1e-3) + reach)) * 180.0 / std::numbers::pi;
        EXPECT_NEAR(r.phi_deg, phi, 1e-9);
        EXPECT_NEAR(r.local_angle_deg, 90.0 - std::abs(phi), 1e-9);
        // on the tube's surface at phi, under the particle's line (y = aim_y)
        const auto& c = r.contact_point;
        EXPECT_NEAR(c[0], kR * std::sin(phi * std::numbers::pi / 180.0), 1e-12);
        EXPECT_NEAR(c[2], kR * std::cos(phi * std::numbers::pi / 180.0) - kR, 1e-12);
        EXPECT_EQ(c[1], r.aim_y);
    }
}

// Both step loops give the same stream on the tube, to the bit (the curved loops' trajectories
// and sites are the same to the bit: test_shapes.cpp ShapeImpact.BothLoopsAgree; the stream's
// wear is summed from the sites' depths, not from the runs' sums).
TEST(TubeStream, BothStepLoopsGiveTheSameStream) {
    Scene fast = tube_stream(12);
    Scene reference = fast;
    reference.execution.step_loop = wearsim::StepLoop::reference;
    const StreamResult a = run(fast), b = run(reference);
    EXPECT_GT(a.summary.wear_volume, 0.0);
    ASSERT_EQ(a.impacts.size(), b.impacts.size());
    for (std::size_t k = 0; k < a.impacts.size(); ++k)
        EXPECT_EQ(wearsim::stream_csv_row(a.impacts[k], false, false, true),
                  wearsim::stream_csv_row(b.impacts[k], false, false, true));
    for (std::size_t k = 0; k < a.tube_wear.size(); ++k)
        EXPECT_EQ(a.tube_wear[k].displaced_volume, b.tube_wear[k].displaced_volume);
    // surface.csv: the reference loop's holds the spheres stored, the fast loop's those its lists
    // held (as on the flat); the displaced ones are the same, to the bit
    const auto displaced = [](const wearsim::SurfaceSnapshot& s) {
        std::vector<std::array<double, 6>> v;
        for (std::size_t i = 0; i < s.x.size(); ++i)
            if (s.displacement[i] != 0.0) v.push_back({s.x[i], s.y[i], s.z[i], s.z0[i], s.nx[i], s.displacement[i]});
        std::sort(v.begin(), v.end());
        return v;
    };
    EXPECT_FALSE(displaced(a.surface).empty());
    EXPECT_EQ(displaced(a.surface), displaced(b.surface));
}

// 1 and 2 threads: the same bits (a tube's impacts run one at a time: docs/shapes.md).
TEST(TubeStream, OneAndTwoThreadsGiveTheSameStream) {
    const Scene s = tube_stream(40);
    const StreamResult a = run(s, 1), b = run(s, 2);
    expect_same_stream(a, b);
    EXPECT_EQ(b.largest_wave, 1);
}

// A stop and a resume give the uninterrupted stream bit for bit (the checkpoint keeps the tube's
// sites' x and y and each row's local angle and phi), for 1 and 2 threads, with the closed-form
// laws (at the local angle) recomputed from the restored rows.
TEST(TubeStream, StopAndResumeIsTheUninterruptedStream) {
    Scene s = tube_stream(30);
    s.stream->erosion_laws = true;
    const StreamResult whole = run(s);
    for (const int threads : {1, 2}) {
        SCOPED_TRACE(std::to_string(threads) + " threads");
        const wearsim_test::StoppedStream r = wearsim_test::stop_and_resume(s, threads, 11);
        ASSERT_FALSE(r.first.complete);
        ASSERT_EQ(r.first.impacts.size(), 11u);
        const StreamResult& rest = r.rest;
        ASSERT_TRUE(rest.complete);
        EXPECT_EQ(rest.resumed, 11);
        expect_same_stream(whole, rest);
        EXPECT_EQ(whole.summary.tube->wear_volume, rest.summary.tube->wear_volume);
        EXPECT_EQ(whole.summary.oka_volume, rest.summary.oka_volume);
    }
}

// The wear around the tube: the bins cover the circumference; their displaced volumes add up to
// the stream's wear (sum a_i^0 s_i over the sites against the impacts' changes of it: to
// rounding), their impacts to the stream's; a cross flow over the whole width wears only the
// upper half (|phi| below 90 deg and the crater's reach); the closed-form laws take each impact's
// local angle.
TEST(TubeStream, WearAroundTheTubeAndLawsAtTheLocalAngle) {
    Scene s = tube_stream(60, 20e-3);
    s.stream->erosion_laws = true;
    const StreamResult r = run(s);
    ASSERT_EQ(r.tube_wear.size(), 72u);
    EXPECT_EQ(r.tube_wear.front().phi_lo, -180.0);
    EXPECT_EQ(r.tube_wear.back().phi_hi, 180.0);
    std::int64_t impacts = 0;
    double displaced = 0, impact_wear = 0;
    for (const wearsim::TubeWearBin& b : r.tube_wear) {
        impacts += b.impacts;
        displaced += b.displaced_volume;
        impact_wear += b.impact_wear_volume;
        EXPECT_GE(b.displaced_volume, 0.0);
        if (b.phi_hi <= -100.0 || b.phi_lo >= 100.0) EXPECT_EQ(b.displaced_volume, 0.0) << b.phi_lo;
        if (b.phi_hi <= -90.0 || b.phi_lo >= 90.0) EXPECT_EQ(b.impacts, 0) << b.phi_lo;
    }
    EXPECT_EQ(impacts, 60);
    ASSERT_TRUE(r.summary.tube.has_value());
    EXPECT_EQ(r.summary.tube->wear_volume, displaced);
    EXPECT_NEAR(displaced, r.summary.wear_volume, 1e-12 * r.summary.wear_volume);
    EXPECT_NEAR(impact_wear, r.summary.wear_volume, 1e-12 * r.summary.wear_volume);
    EXPECT_EQ(r.summary.tube->erosion_value, displaced / r.summary.erodent_mass);
    EXPECT_EQ(r.summary.roughness_sites, 0);
    EXPECT_TRUE(std::isnan(r.summary.ra));
    const double deg = std::numbers::pi / 180.0;
    for (const StreamImpact& row : r.impacts) {
        EXPECT_EQ(row.oka_volume, wearsim::kernels::oka_volume(row.mass, row.speed,
                                                               row.local_angle_deg * deg,
                                                               2 * row.radius, 1.7, 7800.0));
        EXPECT_EQ(row.finnie_volume, wearsim::kernels::finnie_volume(
                                         row.mass, row.speed, row.local_angle_deg * deg, 1.7e9));
    }
}

// The tube in cross-flow as an STL mesh (issue 27: "the same on an STL tube within 2 % of the
// analytic"): an open patch of the analytic tube's sites (131 rows, +-97 deg about the crest, and
// 25 columns, +-7.5 mm along the axis: every site an impact of the 6 mm band can reach) as a
// mesh whose vertices are the sites, under the same stream (a mesh's stream takes the flat's
// aims and direction, the tube's the same draws). The sites are the same points; their normals
// (area-weighted over the facets) and areas (barycentric) differ from the exact ones by the
// facets' error, (d/R)^2 = 9e-4: the first impact's wear by 8e-4 of the mean, later ones by up to
// 0.37 % (the worn surfaces carry it on). Measured (these 100 impacts): the total within 6e-5 of
// the analytic, each 15 deg band of |phi| of the sites' displaced volume within 3.4e-4; checked
// at 0.5 % and, for the bands of over 4 % of the wear, 1 % (the issue asks for 2 %).
TEST(TubeStream, AnStlTubeOfTheSitesGivesTheAnalyticStream) {
    const Scene analytic = tube_stream(100);
    Scene mesh = analytic;
    mesh.surface.shape = wearsim::SurfaceShape::mesh;
    mesh.surface.radius.reset();
    const wearsim_test::Tube tube(kR, analytic.surface.spacing);
    mesh.surface.mesh = wearsim_test::write("stl_tube.stl", tube.stl(-65, 131, 25)).string();
    const StreamResult a = run(analytic), m = run(mesh);
    ASSERT_EQ(a.impacts.size(), m.impacts.size());
    for (std::size_t k = 0; k < a.impacts.size(); ++k) {  // the same draws
        EXPECT_EQ(a.impacts[k].aim_x, m.impacts[k].aim_x);
        EXPECT_EQ(a.impacts[k].speed, m.impacts[k].speed);
    }
    EXPECT_NEAR(m.summary.wear_volume, a.summary.wear_volume, 5e-3 * a.summary.wear_volume);
    const auto bands = [](const wearsim::SurfaceSnapshot& s) {
        std::array<double, 7> v{};
        for (std::size_t i = 0; i < s.x.size(); ++i) {
            const double phi = std::abs(std::atan2(s.nx[i], s.nz[i])) * 180.0 / std::numbers::pi;
            v[std::min<std::size_t>(6, static_cast<std::size_t>(phi / 15.0))] +=
                s.area[i] * s.displacement[i];
        }
        return v;
    };
    const auto ba = bands(a.surface), bm = bands(m.surface);
    double total = 0;
    for (const double v : ba) total += v;
    EXPECT_NEAR(total, a.summary.wear_volume, 1e-9 * total);  // (the bands hold all the wear)
    int checked = 0;
    for (std::size_t k = 0; k < ba.size(); ++k) {
        if (ba[k] < 0.04 * total) continue;
        ++checked;
        EXPECT_NEAR(bm[k], ba[k], 1e-2 * ba[k]) << "band " << 15 * k << " deg";
    }
    EXPECT_GE(checked, 4);  // (the 0-75 deg bands: 37, 21, 15, 21, 6 % of the wear)
}

// The keys a tube stream refuses, each naming its key.
TEST(TubeStream, RefusedKeys) {
    const auto key_of = [](const Scene& s) -> std::string {
        try {
            wearsim::run_stream(s);
        } catch (const wearsim::InputError& e) {
            return e.key();
        }
        return "";
    };
    Scene s = tube_stream(2);
    s.stream->angle = 60 * std::numbers::pi / 180;
    EXPECT_EQ(key_of(s), "stream.angle");
    s = tube_stream(2);
    s.stream->angle_sd = 0.01;
    EXPECT_EQ(key_of(s), "stream.angle_sd");
    s = tube_stream(2, 6e-3, 2 * kR * 1.001);
    EXPECT_EQ(key_of(s), "stream.area");
    s = tube_stream(2);
    s.stream->area.reset();
    s.stream->jet_diameter = 1.01 * kR;
    EXPECT_EQ(key_of(s), "stream.jet_diameter");
    s.stream->jet_diameter = kR;  // (allowed)
    EXPECT_EQ(key_of(s), "");
    s = tube_stream(2);  // (onto a ball the full-width band's corners lie beyond its disc)
    s.surface.shape = wearsim::SurfaceShape::sphere;
    EXPECT_EQ(key_of(s), "stream.area");
    s = tube_stream(2);
    s.model.build_up = wearsim::BuildUp::pile_up;  // (build-up runs on every shape)
    EXPECT_EQ(key_of(s), "");
    s.model.removal = wearsim::Removal::critical_strain;
    s.model.removal_reference = wearsim::RemovalReference::mean_surface;
    EXPECT_EQ(key_of(s), "wear.removal_reference");  // (the flat lattice's only)
}

}  // namespace
