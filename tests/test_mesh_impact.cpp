// Impacts of a sphere on an STL mesh target (issue 27; docs/shapes.md, "Impacts on a mesh"):
// surface.shape = "mesh", the mesh's vertices as the sites (area-weighted normals, barycentric
// areas), stored up front with a cell grid, in both step loops. The scene is the paper's Fig. 4
// impact (R_p = 1 cm, 45 m/s, r_s = 0.25 mm, d = 0.6 mm). The meshes are written here, as the
// tools/mesh_stl.py generator writes them: a plate whose vertices are the flat lattice's sites and
// a patch of a cylinder whose vertices are the analytic cylinder's sites (CylinderLattice), each
// triangulated as the triangular lattice, in ASCII STL with 17 digits (so the same bits).
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "lattice_stl.hpp"
#include "paper_scenes.hpp"
#include "stored_sites_checks.hpp"
#include "temp_path.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"

namespace {

using wearsim::Scene;
using wearsim::SurfaceShape;
using wearsim::test::kDeg;
using wearsim_test::P;
using wearsim_test::lattice_stl;
using wearsim_test::plate_stl;
using wearsim_test::site_y;
using wearsim_test::Tube;
using wearsim_test::write;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

Scene fig4(double angle_deg = 90.0) {
    Scene s = wearsim::test::fig4_normal();
    s.surface.rows.reset();
    s.surface.columns.reset();
    s.impact.angle = angle_deg * kDeg;
    return s;
}
Scene on_mesh(const std::filesystem::path& file, double angle_deg = 90.0) {
    Scene s = fig4(angle_deg);
    s.surface.shape = SurfaceShape::mesh;
    s.surface.mesh = file.string();
    return s;
}
wearsim::ImpactResult run(Scene s, wearsim::StepLoop loop = wearsim::StepLoop::neighbour_list) {
    s.execution.step_loop = loop;
    return wearsim::run_impact(s);
}

// ---- the flat limit -------------------------------------------------------------------------------
// A plate whose vertices are the flat lattice's sites is the flat to round-off: the same sites,
// normals exactly +z (every facet's cross product has zero x and y components), each interior
// vertex's area a third of six facets' of d sqrt(3)/4 d, the flat's a_s but for its rounding, and
// the same start (the aim at a site: the first touch at t = 0 exactly). The step loops differ:
// the mesh runs the curved loops (scalar, in site order, the spin always computed), the flat its
// masked vector loops (lane sums, no spin on a normal impact), so the numbers agree to the
// rounding of differently ordered sums, not to the bit. Measured: WV and COR within 1e-13
// relative of the flat's; the bound is 1e-11.
TEST(MeshImpact, FlatPlateGivesTheFlatLatticesImpact) {
    const double d = 0.6e-3;
    for (const double angle : {90.0, 45.0}) {
        SCOPED_TRACE("angle " + std::to_string(angle));
        // the patch: the crater and, at 45 deg, the particle's slide along +x (a few R_p)
        const long rows = angle == 90.0 ? 51 : 121;
        Scene s = on_mesh(write("plate.stl", plate_stl(d, rows, 51)), angle);
        if (angle != 90.0) {  // centre the plate on the slide: rows -20 .. 100
            const double pitch = d * std::sqrt(3.0) / 2.0;
            s.surface.mesh = write("plate_long.stl",
                                   lattice_stl([&](long I, long J) {
                                       return P{static_cast<double>(I) * pitch, site_y(I, J, d), 0.0};
                                   }, [](const P&) { return P{0.0, 0.0, 1.0}; }, -40, rows, 51))
                                 .string();
        }
        for (const auto loop : {wearsim::StepLoop::reference, wearsim::StepLoop::neighbour_list}) {
            Scene f = fig4(angle);
            f.execution.step_loop = loop;
            const auto flat = wearsim::run_impact(f);
            const auto mesh = run(s, loop);
            wearsim_test::expect_flat_impact(mesh, flat);
            EXPECT_NEAR(mesh.shape_impact->local_angle_deg, angle, 1e-12);
        }
    }
}

// ---- the analytic cylinder ------------------------------------------------------------------------
// A patch of a cylinder whose vertices are the analytic cylinder's sites: the same centres to the
// bit, normals radial to rounding (each interior vertex's six facets are symmetric about its row
// and its radial plane), and areas the facets', whose triangles are chords of the arcs: a site's
// a third of six of them, the analytic (2 pi R / N) d times sin(dtheta/2) / (dtheta/2) =
// 1 - dtheta^2/24 (dtheta = 2 pi / N: 2.8e-7 at R = 0.2 m, 1.1e-8 at 1 m). The one other
// difference is the start: run.start_gap before the first touch of the facets offset by
// r = R_p + r_s, which lie inside the cylinder by up to R (1 - cos(dtheta/2)), 2.6e-8 m at the
// touch of b = 0.3 m on R = 1 m; at the crest (a vertex, the highest point) the same as the
// analytic's.
//  - With the start made the same (the analytic's start_gap moved by the difference) the
//    impacts agree as the sites do: measured WV 7.5e-8, COR 2.7e-8 relative, the rebound angle
//    2.3e-5 deg; bounds 1e-6 and 1e-4 deg.
//  - With each its own start, the runs differ by the start's phase against the time step (2.6e-8
//    m of the 4.5e-7 m a step travels): over start gaps spanning one step the analytic impact's
//    WV spans 2.8e-4 relative, its COR 2.1e-4, its rebound angle 0.032 deg (measured, run.dt =
//    10 ns); the mesh's own impact is inside that (WV 1.5e-4, COR 6.3e-5, 0.011 deg): bounds
//    5e-4 and 0.05 deg, the time step's own error at this dt.
//  - The local angle is the touched facet's, within dtheta/2 of the exact radial normal there.
struct FirstPosition : wearsim::HistoryObserver {
    std::array<double, 3> x{};
    bool got = false;
    void on_sample(const wearsim::HistorySample& h) override {
        if (!got) x = h.position, got = true;
    }
};

TEST(MeshImpact, CylinderMeshGivesTheAnalyticCylinder) {
    const double d = 0.6e-3, reach = 0.01 + 0.25e-3;
    struct Case {
        double R, b;
    };
    for (const Case c : {Case{0.2, 0.0}, Case{1.0, 0.3}}) {
        SCOPED_TRACE("R " + std::to_string(c.R) + " b " + std::to_string(c.b));
        const Tube tube(c.R, d);
        // rows about the touch (theta = asin(b / (R + r))) and down the slide toward +x
        const long ib = std::lround(std::asin(c.b / (c.R + reach)) / tube.step);
        const long i0 = c.b == 0.0 ? -25 : ib - 30, rows = c.b == 0.0 ? 51 : 100;
        Scene m = on_mesh(write("tube.stl", tube.stl(i0, rows, 51)));
        m.impact.aim = {c.b, 0.0};
        m.run.history_every = 1000000;
        Scene a = m;
        a.surface.shape = SurfaceShape::cylinder;
        a.surface.mesh.reset();
        a.surface.radius = c.R;
        FirstPosition fm, fa;
        const auto rm = wearsim::run_impact(m, &fm), ra = wearsim::run_impact(a, &fa);
        ASSERT_GT(ra.wear_volume, 0.0);
        ASSERT_TRUE(rm.shape_impact && ra.shape_impact);
        EXPECT_NEAR(rm.shape_impact->local_angle_deg, ra.shape_impact->local_angle_deg,
                    0.5 * tube.step / kDeg);
        EXPECT_LT(rm.energy_balance_error, 1.5 * ra.energy_balance_error);
        // each its own start
        EXPECT_NEAR(rm.wear_volume / ra.wear_volume, 1.0, 5e-4);
        EXPECT_NEAR(rm.cor / ra.cor, 1.0, 5e-4);
        EXPECT_NEAR(rm.rebound_angle_deg, ra.rebound_angle_deg, 0.05);
        // the same start (the line is vertical: the start gap moves the start along z)
        if (c.b == 0.0) {
            EXPECT_EQ(fm.x, fa.x);
        } else {
            EXPECT_GT(std::abs(fm.x[2] - fa.x[2]), 1e-9);  // (the facets' sag)
            a.run.start_gap += fm.x[2] - fa.x[2];
        }
        const auto rs = wearsim::run_impact(a);
        EXPECT_NEAR(rm.wear_volume / rs.wear_volume, 1.0, 1e-6);
        EXPECT_NEAR(rm.cor / rs.cor, 1.0, 1e-6);
        EXPECT_NEAR(rm.rebound_angle_deg, rs.rebound_angle_deg, 1e-4);
    }
}

// ---- both loops ---------------------------------------------------------------------------------
// As on the analytic shapes (tests/test_shapes.cpp): the reference loop's grid search returns its
// sites in site order (sorted), the fast loop walks its working set's slots in site order, so the
// trajectory and every site are the same to the bit; the energy sums only group differently.
TEST(MeshImpact, BothLoopsAgreeToTheBit) {
    const double d = 0.6e-3, reach = 0.01 + 0.25e-3;
    const Tube tube(1.0, d);
    const long ib = std::lround(std::asin(0.5 / (1.0 + reach)) / tube.step);
    Scene s = on_mesh(write("tube.stl", tube.stl(ib - 30, 100, 51)));
    s.impact.aim = {0.5, 0.0};
    s.run.surface_snapshot = true;
    const auto ref = run(s, wearsim::StepLoop::reference);
    const auto fast = run(s, wearsim::StepLoop::neighbour_list);
    ASSERT_GT(ref.wear_volume, 0.0);
    wearsim_test::expect_loops_agree_on_stored_sites(s, ref, fast);
}

// ---- what is refused ------------------------------------------------------------------------------
std::string key_of_validate(const Scene& s) {
    try {
        wearsim::validate(s);
    } catch (const wearsim::InputError& e) {
        return e.key();
    }
    return "(accepted)";
}
std::string message_of_run(const Scene& s) {
    try {
        wearsim::run_impact(s);
    } catch (const wearsim::InputError& e) {
        return e.key() + ": " + e.what();
    }
    return "(ran)";
}

TEST(MeshImpact, BadKeysAndFilesAreRefusedNamingTheKey) {
    const auto plate = write("plate.stl", plate_stl(0.6e-3, 21, 21));
    Scene s = on_mesh(plate);
    EXPECT_EQ(key_of_validate(s), "(accepted)");
    Scene none = s;
    none.surface.mesh.reset();
    EXPECT_EQ(key_of_validate(none), "surface.mesh");
    Scene radius = s;
    radius.surface.radius = 1.0;
    EXPECT_EQ(key_of_validate(radius), "surface.radius");
    Scene lattice = s;
    lattice.surface.mesh_sites = wearsim::MeshSiteRule::lattice;
    EXPECT_EQ(key_of_validate(lattice), "(accepted)");  // (tests/test_mesh_lattice.cpp)
    Scene scale = s;
    scale.surface.mesh_scale = 0.0;
    EXPECT_EQ(key_of_validate(scale), "surface.mesh_scale");
    Scene cylinder = fig4();
    cylinder.surface.shape = SurfaceShape::cylinder;
    cylinder.surface.radius = 1.0;
    cylinder.surface.mesh = plate.string();
    EXPECT_EQ(key_of_validate(cylinder), "surface.mesh");
    Scene flat = fig4();
    flat.surface.mesh = plate.string();
    EXPECT_EQ(key_of_validate(flat), "surface.mesh");
    // everything but single impacts of a sphere: refused naming surface.shape
    Scene clump = s;
    clump.projectile.shape = "dimer";  // (clumps run on shapes, without build-up: docs/shapes.md)
    EXPECT_EQ(key_of_validate(clump), "(accepted)");
    clump.model.build_up = wearsim::BuildUp::pile_up;
    EXPECT_EQ(key_of_validate(clump), "wear.build_up");
    Scene pile = s;
    pile.model.build_up = wearsim::BuildUp::pile_up;  // (build-up runs on every shape)
    EXPECT_EQ(key_of_validate(pile), "(accepted)");
    pile.model.removal = wearsim::Removal::critical_strain;
    pile.model.removal_reference = wearsim::RemovalReference::mean_surface;
    EXPECT_EQ(key_of_validate(pile), "wear.removal_reference");  // (the flat lattice's only)
    Scene half = s;
    half.model.elasticity = wearsim::SurfaceElasticity::half_space;
    EXPECT_EQ(key_of_validate(half), "surface.shape");
    Scene patch = s;
    patch.surface.rows = 21;
    patch.surface.columns = 21;
    EXPECT_EQ(key_of_validate(patch), "surface.shape");
    Scene adaptive = s;  // (runs on every shape: tests/test_adaptive_dt.cpp AdaptiveDtOnShapes)
    adaptive.run.dt.reset();
    adaptive.run.dt_adaptive = true;
    EXPECT_EQ(key_of_validate(adaptive), "(accepted)");
    // at run time: the file's problems name surface.mesh and the facet; a missed mesh the aim
    Scene missing = on_mesh(wearsim_test::temp_path("none.stl"));
    EXPECT_NE(message_of_run(missing).find("surface.mesh"), std::string::npos);
    // (the reader's checks, tests/test_stl.cpp, each reach a run so: two of them here)
    std::string text = plate_stl(0.6e-3, 5, 5);
    const std::string nan = text;
    text.replace(text.find("vertex ") + 7, 0, "nan ");  // facet 1's first vertex: a 4th number
    std::string bad = message_of_run(on_mesh(write("nan.stl", text)));
    EXPECT_EQ(bad.rfind("surface.mesh: ", 0), 0u) << bad;
    EXPECT_NE(bad.find("line 4"), std::string::npos) << bad;
    // facet 3 turned over: two of its vertices swapped, its winding against its neighbours'
    text = nan;
    std::size_t at = 0;
    for (int k = 0; k < 3; ++k) at = text.find("facet normal", at) + 1;
    const std::size_t v1 = text.find("vertex ", text.find("vertex ", at) + 1);
    const std::size_t v2 = text.find("vertex ", v1 + 1), end2 = text.find('\n', v2);
    const std::string l1 = text.substr(v1, text.find('\n', v1) - v1), l2 = text.substr(v2, end2 - v2);
    text.replace(v2, l2.size(), l1);
    text.replace(v1, l1.size(), l2);
    bad = message_of_run(on_mesh(write("turned.stl", text)));
    EXPECT_EQ(bad.rfind("surface.mesh: ", 0), 0u) << bad;
    EXPECT_NE(bad.find("facet 3"), std::string::npos) << bad;
    Scene miss = s;
    miss.impact.aim = {0.5, 0.0};  // far beyond the 12 mm plate
    EXPECT_EQ(message_of_run(miss).rfind("impact.aim: ", 0), 0u) << message_of_run(miss);
}

}  // namespace
