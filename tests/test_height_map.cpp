// Impacts of a sphere on a height map (issue 27; docs/shapes.md, "Impacts on a height map"):
// surface.shape = "height_map", a CSV grid of heights z(x, y) triangulated, the flat's lattice laid
// over it (each site lifted onto its facet, the facet's normal, the area a_s / n_z), run as a
// mesh target in both step loops. The scene is the paper's Fig. 4 impact (R_p = 1 cm, 45 m/s,
// r_s = 0.25 mm, d = 0.6 mm), as tests/test_mesh_impact.cpp's.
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

#include "io/height_map.hpp"
#include "lattice_stl.hpp"
#include "lattice/height_map.hpp"
#include "lattice/surface.hpp"
#include "paper_scenes.hpp"
#include "stored_sites_checks.hpp"
#include "temp_path.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"

namespace {

using wearsim_test::lattice_stl;
using wearsim_test::num;

using wearsim::Scene;
using wearsim::SurfaceShape;
using wearsim::test::kDeg;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }


// The grid xs x ys of heights z(x, y) as a height-map CSV (17 digits: the same bits), the nodes
// in an order that is not the grid's (y major, x descending), after a comment.
std::string map_csv(const std::vector<double>& xs, const std::vector<double>& ys,
                    const std::function<double(double, double)>& z) {
    std::string s = "# a height map written by tests/test_height_map.cpp\nx,y,z\n";
    for (const double y : ys)
        for (auto x = xs.rbegin(); x != xs.rend(); ++x)
            s += num(*x) + "," + num(y) + "," + num(z(*x, y)) + "\n";
    return s;
}
std::vector<double> uniform(double lo, double hi, int n) {
    std::vector<double> v;
    for (int k = 0; k < n; ++k) v.push_back(lo + (hi - lo) * k / (n - 1));
    return v;
}

std::filesystem::path write(const std::string& stem, const std::string& text) {
    const std::filesystem::path f = wearsim_test::temp_path(stem);
    std::ofstream(f, std::ios::binary) << text;
    return f;
}

Scene fig4(double angle_deg = 90.0) {
    Scene s = wearsim::test::fig4_normal();
    s.surface.rows.reset();
    s.surface.columns.reset();
    s.impact.angle = angle_deg * kDeg;
    return s;
}
Scene on_map(const std::filesystem::path& file, double angle_deg = 90.0) {
    Scene s = fig4(angle_deg);
    s.surface.shape = SurfaceShape::height_map;
    s.surface.height_map = file.string();
    return s;
}
wearsim::ImpactResult run(Scene s, wearsim::StepLoop loop = wearsim::StepLoop::neighbour_list) {
    s.execution.step_loop = loop;
    return wearsim::run_impact(s);
}

// ---- the sites -----------------------------------------------------------------------------------
// On a plane the sites are the flat's, exactly; on a tilted plane the areas sum to the plane's
// area over the rectangle to the lattice's counting error, and every normal is the plane's.
TEST(HeightMap, SitesAreTheFlatLatticeLiftedOntoTheFacets) {
    const double d = 0.6e-3;
    const wearsim::LatticeGeometry L = wearsim::LatticeGeometry::of_spacing(d);
    wearsim::HeightGrid g;
    g.x = {-3e-3, -1e-3, 0.5e-3, 4e-3};  // irregular
    g.y = {-2e-3, 1e-3, 2.5e-3};
    g.z.assign(12, 0.0);
    const wearsim::MeshSites flat = wearsim::height_map_sites(g, L, "plane");
    ASSERT_EQ(flat.position.size(), wearsim::height_map_site_count(g, L));
    std::size_t k = 0;
    for (std::int64_t I = -10; I <= 10; ++I)
        for (std::int64_t J = -10; J <= 10; ++J) {
            const double x = L.x(I), y = L.y(I, J);
            if (x < g.x.front() || x > g.x.back() || y < g.y.front() || y > g.y.back()) continue;
            ASSERT_LT(k, flat.position.size());
            EXPECT_EQ(flat.position[k].x(), x);  // the flat's site (I, J), in site order
            EXPECT_EQ(flat.position[k].y(), y);
            EXPECT_EQ(flat.position[k].z(), 0.0);
            EXPECT_EQ(flat.normal[k].z(), 1.0);
            EXPECT_EQ(flat.area[k], std::sqrt(3.0) / 2.0 * d * d);
            ++k;
        }
    EXPECT_EQ(k, flat.position.size());
    // z = 0.3 x - 0.2 y: the plane's normal everywhere, areas a_s sqrt(1 + 0.13)
    for (std::size_t i = 0; i < g.x.size(); ++i)
        for (std::size_t j = 0; j < g.y.size(); ++j) g.z[i * g.y.size() + j] = 0.3 * g.x[i] - 0.2 * g.y[j];
    const wearsim::MeshSites tilted = wearsim::height_map_sites(g, L, "tilted");
    ASSERT_EQ(tilted.position.size(), flat.position.size());
    const Eigen::Vector3d n = Eigen::Vector3d(-0.3, 0.2, 1.0).normalized();
    for (std::size_t i = 0; i < tilted.position.size(); ++i) {
        EXPECT_NEAR((tilted.normal[i] - n).norm(), 0.0, 1e-15);
        EXPECT_NEAR(tilted.position[i].z(), 0.3 * tilted.position[i].x() - 0.2 * tilted.position[i].y(), 1e-18);
        EXPECT_NEAR(tilted.area[i] / (flat.area[i] * std::sqrt(1.13)), 1.0, 1e-14);
    }
    // the triangulated grid: 2 facets per cell, wound toward +z, its area the plane's
    const wearsim::TriangleMesh m = wearsim::height_map_mesh(g);
    EXPECT_EQ(m.facets.size(), 2u * 3u * 2u);
    EXPECT_EQ(m.boundary_edges, 2u * 3u + 2u * 2u);
    EXPECT_NEAR(wearsim::mesh_area(m) / (7e-3 * 4.5e-3 * std::sqrt(1.13)), 1.0, 1e-14);
    for (const Eigen::Vector3d& v : wearsim::facet_area_vectors(m)) EXPECT_NEAR((v.normalized() - n).norm(), 0.0, 1e-15);
    // a curved map (slopes up to 0.25): the sites' areas a_s / n_z sum to the map's area as the
    // flat's a_s sum to the rectangle's, to the lattice's discretisation (each facet's sites
    // stand for its projection's lattice cells)
    wearsim::HeightGrid b;
    b.x = uniform(-15e-3, 15e-3, 61);
    b.y = uniform(-12e-3, 12e-3, 49);
    for (const double x : b.x)
        for (const double y : b.y) b.z.push_back(1e-3 * std::sin(x / 4e-3) * std::cos(y / 5e-3));
    const wearsim::MeshSites bs = wearsim::height_map_sites(b, L, "bumps");
    double sum = 0;
    for (const double a : bs.area) sum += a;
    const double counted = static_cast<double>(bs.area.size()) * flat.area[0] / (30e-3 * 24e-3);
    const double ratio = sum / wearsim::mesh_area(wearsim::height_map_mesh(b));
    EXPECT_NEAR(ratio / counted, 1.0, 5e-4);  // (measured 2.2e-4: 0.999609 against 0.999826)
    EXPECT_GT(wearsim::mesh_area(wearsim::height_map_mesh(b)), 1.01 * 30e-3 * 24e-3);  // (curved)
}

// ---- the flat limit ------------------------------------------------------------------------------
// A map of the plane z = 0 is the flat to round-off, as the mesh plate of test_mesh_impact.cpp is:
// the same sites (the flat lattice's, in its site order), normals exactly +z and areas exactly the
// flat's a_s (a_s / n_z with n_z = 1), and the same start (the first touch at t = 0 exactly). The
// step loops differ: the map runs the curved loops (scalar, in site order, the spin always
// computed), the flat its masked vector loops, so the numbers agree to the rounding of
// differently ordered sums, not to the bit: the bound is test_mesh_impact.cpp's 1e-11 relative.
// The grid is a few irregular nodes: a plane needs no more, and the spacing need not be regular.
TEST(HeightMap, PlaneGivesTheFlatLatticesImpact) {
    const auto plane = write("plane.csv", map_csv({-25e-3, -3.1e-3, 7e-3, 45e-3},
                                                  {-20e-3, 0.4e-3, 20e-3},
                                                  [](double, double) { return 0.0; }));
    struct Case {
        double angle, ax, ay;
    };
    for (const Case c : {Case{90.0, 0.0, 0.0}, Case{45.0, 0.0, 0.0}, Case{90.0, 0.13e-3, 0.2e-3}}) {
        SCOPED_TRACE("angle " + std::to_string(c.angle) + " aim x " + std::to_string(c.ax));
        for (const auto loop : {wearsim::StepLoop::reference, wearsim::StepLoop::neighbour_list}) {
            Scene f = fig4(c.angle);
            f.impact.aim = {c.ax, c.ay};
            Scene s = on_map(plane, c.angle);
            s.impact.aim = f.impact.aim;
            f.execution.step_loop = loop;
            const auto flat = wearsim::run_impact(f);
            const auto map = run(s, loop);
            wearsim_test::expect_flat_impact(map, flat);
            EXPECT_NEAR(map.shape_impact->local_angle_deg, c.angle, 1e-12);
        }
    }
}

// ---- the analytic cylinder -----------------------------------------------------------------------
// A map of the cylinder's crest z = sqrt(R^2 - x^2) - R (R = 0.2 m, the axis along y at depth R,
// as surface.shape = "cylinder"), grid spacing h, against the analytic cylinder: a vertical
// impact at the crest (a node: both start at the same point, t = 0). Two things differ:
//  - the lattice: the map's sites are the flat's projected onto the map (x = I d sqrt(3)/2), the
//    cylinder's its rolled-up rows (arc pitch 2 pi R / N, the nearest to d sqrt(3)/2 that closes:
//    1.6e-4 longer here). Measured on its own with an STL mesh whose vertices are the projected
//    lattice's sites on the exact cylinder (exact heights, vertex normals radial, barycentric
//    areas within 1e-6): WV -5.9e-4, COR +1.3e-4 from the analytic's;
//  - the grid's facet error, the map against that mesh (the same sites in x and y): the sites
//    on the facets' chords, below the cylinder by up to h^2 / (8 R), with the facets' normals,
//    off the radial by up to h / (2 R). Measured (docs/shapes.md): WV +2.2e-4, +2.8e-4, +3.0e-4 at
//    h = 1, 0.5, 0.25 mm (h about d: each site samples its facet at another point), then falling
//    fast once the facets are finer than the lattice: +6.6e-5, +1.1e-5, +7.8e-7 at h = 0.125,
//    0.0625, 0.03125 mm; COR within 1.7e-4, then 2.6e-5, 1.1e-5, 4.2e-6.
// The bounds: the facet error 5e-4 for h <= 1 mm and 5e-5 at h = 0.0625 mm, and against the
// analytic cylinder the lattice's difference (measured here, from the mesh) plus that bound.
std::string projected_lattice_stl(double R, double d, long half) {
    const double p = d * std::sqrt(3.0) / 2.0;
    const auto site = [&](long I, long J) {
        const double x = static_cast<double>(I) * p;
        return std::array<double, 3>{x, static_cast<double>(J) * d + (I % 2 != 0 ? d / 2.0 : 0.0),
                                     std::sqrt(R * R - x * x) - R};
    };
    // rows and sites -half .. half, facets between them wound counter-clockwise seen from +z
    return lattice_stl(site, [](const wearsim_test::P&) { return wearsim_test::P{0, 0, 1}; }, -half,
                       2 * half + 1, 2 * half + 1);
}

TEST(HeightMap, CylinderCrestGivesTheAnalyticCylinder) {
    const double R = 0.2, d = 0.6e-3;
    Scene a = fig4();
    a.surface.shape = SurfaceShape::cylinder;
    a.surface.radius = R;
    const auto ra = wearsim::run_impact(a);
    ASSERT_GT(ra.wear_volume, 0.0);
    Scene m = fig4();
    m.surface.shape = SurfaceShape::mesh;
    m.surface.mesh = write("projected.stl", projected_lattice_stl(R, d, 25)).string();
    const auto rm = wearsim::run_impact(m);
    const double lattice_wv = std::abs(rm.wear_volume / ra.wear_volume - 1);
    const double lattice_cor = std::abs(rm.cor / ra.cor - 1);
    EXPECT_LT(lattice_wv, 1e-3);  // (5.9e-4: the lattices' difference, not the map's)
    const auto crest = [&](double x, double) { return std::sqrt(R * R - x * x) - R; };
    double coarse = 0, fine = 0;
    for (const double h : {1e-3, 0.5e-3, 0.25e-3, 0.0625e-3}) {
        SCOPED_TRACE("h " + std::to_string(h));
        const double bound = h > 0.1e-3 ? 5e-4 : 5e-5;
        const int n = static_cast<int>(std::lround(16e-3 / h)) + 1;  // |x|, |y| <= 8 mm, x = 0 a node
        const auto file = write("crest.csv", map_csv(uniform(-8e-3, 8e-3, n), uniform(-8e-3, 8e-3, n), crest));
        const auto rh = run(on_map(file));
        ASSERT_TRUE(rh.shape_impact.has_value());
        EXPECT_EQ(rh.shape_impact->local_angle_deg, 90.0);
        EXPECT_GT(rh.steps, 0);
        const double facet_wv = std::abs(rh.wear_volume / rm.wear_volume - 1);
        EXPECT_LT(facet_wv, bound);
        EXPECT_LT(std::abs(rh.cor / rm.cor - 1), bound);
        EXPECT_LT(std::abs(rh.wear_volume / ra.wear_volume - 1), lattice_wv + bound);
        EXPECT_LT(std::abs(rh.cor / ra.cor - 1), lattice_cor + bound);
        (h > 0.1e-3 ? coarse : fine) = std::max(h > 0.1e-3 ? coarse : fine, facet_wv);
    }
    EXPECT_LT(fine, 0.2 * coarse);  // the grid's error falls as the grid is refined
}

// ---- both loops ---------------------------------------------------------------------------------
// A rough map: a wavy surface on an irregular grid, an oblique impact off the origin. As on a mesh
// (test_mesh_impact.cpp): the reference loop's grid search returns its sites in site order, the
// fast loop walks its working set's slots in site order, so the trajectory and every site are the
// same to the bit; the energy sums only group differently.
std::filesystem::path wavy_map() {
    std::vector<double> xs, ys;
    for (int k = -30; k <= 60; ++k) xs.push_back(0.5e-3 * k + (k % 3 == 0 ? 0.11e-3 : 0.0));
    for (int k = -24; k <= 24; ++k) ys.push_back(0.55e-3 * k + (k % 2 == 0 ? -0.07e-3 : 0.0));
    return write("wavy.csv", map_csv(xs, ys, [](double x, double y) {
        return 20e-6 * std::sin(x / 1.3e-3) * std::cos(y / 0.9e-3) + 0.05 * x;
    }));
}

TEST(HeightMap, BothLoopsAgreeToTheBit) {
    Scene s = on_map(wavy_map(), 50.0);
    s.impact.aim = {0.7e-3, -0.4e-3};
    s.run.surface_snapshot = true;
    const auto ref = run(s, wearsim::StepLoop::reference);
    const auto fast = run(s, wearsim::StepLoop::neighbour_list);
    ASSERT_GT(ref.wear_volume, 0.0);
    ASSERT_TRUE(ref.shape_impact.has_value());
    EXPECT_GT(std::abs(ref.shape_impact->normal[0]), 1e-3);  // a slope under the touch
    wearsim_test::expect_loops_agree_on_stored_sites(s, ref, fast);
}

// ---- what is refused ------------------------------------------------------------------------------
std::string message_of_parse(const std::string& text) {
    try {
        (void)wearsim::parse_height_map(text, "map.csv", 1.0);
    } catch (const wearsim::InputError& e) {
        return e.key() + ": " + e.what();
    }
    return "(accepted)";
}
void expect_refused(const std::string& text, const std::string& part) {
    const std::string m = message_of_parse(text);
    EXPECT_EQ(m.rfind("surface.height_map: surface.height_map = \"map.csv\": expected a CSV height map", 0), 0u) << m;
    EXPECT_NE(m.find(part), std::string::npos) << m;
}

TEST(HeightMapFile, FormatAndRefusals) {
    // the format: comments and blank lines anywhere, CRLF, spaces about the fields, a leading +,
    // any node order, irregular spacing; +0 and -0 one coordinate
    const auto g = wearsim::parse_height_map(
        "# a comment\r\n\r\n x , y , z \r\n1,+2,0.5\n  # another\n-0,2,1\n1,3.5,-2e-3\n0,3.5,7\n", "map.csv", 1e-3);
    ASSERT_EQ(g.x.size(), 2u);
    ASSERT_EQ(g.y.size(), 2u);
    EXPECT_EQ(g.x[0], 0.0);
    EXPECT_EQ(g.x[1], 1e-3);
    EXPECT_EQ(g.y[1], 3.5e-3);
    EXPECT_EQ(g.height(0, 0), 1e-3);
    EXPECT_EQ(g.height(1, 0), 0.5e-3);
    EXPECT_EQ(g.height(0, 1), 7e-3);
    EXPECT_EQ(g.height(1, 1), -2e-6);
    const std::string head = "x,y,z\n";
    const std::string four = "0,0,0\n1,0,0\n0,1,0\n1,1,0\n";
    EXPECT_EQ(message_of_parse(head + four), "(accepted)");
    expect_refused("", "the file is empty");
    expect_refused("# only\n", "no header x,y,z");
    expect_refused("x,z,y\n" + four, "line 1: the header x,y,z");
    expect_refused(head + "0,0,0\n1,0,0\n0,1,nan\n1,1,0\n", "line 4: z = \"nan\" is not finite");
    expect_refused(head + "0,0,0\n1,0,inf\n0,1,0\n1,1,0\n", "line 3: z = \"inf\" is not finite");
    expect_refused(head + "0,0,0\n1,0,1e999\n0,1,0\n1,1,0\n", "line 3: z = \"1e999\" is not finite");
    expect_refused(head + "0,0,0\n1,0,0\n0,1e51,0\n1,1,0\n", "line 4: y = \"1e51\" is beyond 1e50");
    expect_refused(head + "0,0,0\n1,0,0\n0,1,0x1\n1,1,0\n", "line 4: z = \"0x1\" is not a number");
    expect_refused(head + "0,0,0\n1,0\n", "line 3: three numbers x,y,z separated by commas, not 2 fields");
    expect_refused(head + "0,0,0,0\n", "line 2: three numbers x,y,z separated by commas, not 4 fields");
    expect_refused(head + "0,0,0\n1,,0\n", "line 3: y = \"\" is not a number");
    expect_refused(head + four + "1,0,2\n", "line 6: one line per node, but the node (1, 0) is also at line 3");
    expect_refused(head + four + "-0,0,5\n", "line 6: one line per node, but the node (-0, 0) is also at line 2");
    expect_refused(head + "0,0,0\n1,0,0\n0,1,0\n", "a full grid: the 2 distinct x and 2 distinct y need 4 nodes, "
                                                 "there are 3; no node at (1, 1) (its x at line 3, its y at line 4)");
    expect_refused(head + "0,0,0\n0,1,0\n0,2,0\n", "at least 2 x 2 nodes (2 distinct x and 2 distinct y), not 1 x 3");
    expect_refused(head, "at least 2 x 2 nodes");
    // the file itself, and its scale
    const std::string none = wearsim_test::temp_path("no_such_map.csv").string();
    try {
        (void)wearsim::read_height_map(none);
        ADD_FAILURE() << "read a missing file";
    } catch (const wearsim::InputError& e) {
        EXPECT_EQ(e.key(), "surface.height_map");
        EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
    }
    EXPECT_THROW((void)wearsim::parse_height_map(head + four, "map.csv", 0.0), wearsim::InputError);
}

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

TEST(HeightMap, BadKeysAndFilesAreRefusedNamingTheKey) {
    const auto plate = write("plate.csv", map_csv(uniform(-6e-3, 6e-3, 4), uniform(-6e-3, 6e-3, 3),
                                                  [](double, double) { return 0.0; }));
    Scene s = on_map(plate);
    EXPECT_EQ(key_of_validate(s), "(accepted)");
    Scene none = s;
    none.surface.height_map.reset();
    EXPECT_EQ(key_of_validate(none), "surface.height_map");
    Scene radius = s;
    radius.surface.radius = 1.0;
    EXPECT_EQ(key_of_validate(radius), "surface.radius");
    Scene scale = s;
    scale.surface.height_map_scale = 0.0;
    EXPECT_EQ(key_of_validate(scale), "surface.height_map_scale");
    Scene cylinder = fig4();
    cylinder.surface.shape = SurfaceShape::cylinder;
    cylinder.surface.radius = 1.0;
    cylinder.surface.height_map = plate.string();
    EXPECT_EQ(key_of_validate(cylinder), "surface.height_map");
    Scene flat = fig4();
    flat.surface.height_map = plate.string();
    EXPECT_EQ(key_of_validate(flat), "surface.height_map");
    Scene mesh = s;
    mesh.surface.shape = SurfaceShape::mesh;
    mesh.surface.mesh = plate.string();
    EXPECT_EQ(key_of_validate(mesh), "surface.height_map");
    Scene both = s;
    both.surface.mesh = plate.string();
    EXPECT_EQ(key_of_validate(both), "surface.mesh");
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
    Scene patch = s;
    patch.surface.rows = 21;
    patch.surface.columns = 21;
    EXPECT_EQ(key_of_validate(patch), "surface.shape");
    // at run time: the file's problems name surface.height_map and the line; the aim's impact.aim
    const std::string missing = message_of_run(on_map(wearsim_test::temp_path("none.csv")));
    EXPECT_EQ(missing.rfind("surface.height_map: ", 0), 0u) << missing;
    const std::string nan = message_of_run(on_map(write("nan.csv", "x,y,z\n0,0,0\n1,0,0\n0,1,nan\n1,1,0\n")));
    EXPECT_EQ(nan.rfind("surface.height_map: ", 0), 0u) << nan;
    EXPECT_NE(nan.find("line 4"), std::string::npos) << nan;
    // a map smaller than the lattice's spacing holds no site
    const std::string tiny = message_of_run(on_map(write("tiny.csv", "x,y,z\n0.1e-3,0.1e-3,0\n0.2e-3,0.1e-3,0\n"
                                                                     "0.1e-3,0.2e-3,0\n0.2e-3,0.2e-3,0\n")));
    EXPECT_NE(tiny.find("holds none"), std::string::npos) << tiny;
    Scene off = s;
    off.impact.aim = {6.5e-3, 0.0};  // off the 12 mm map, though its line reaches the map's edge
    const std::string o = message_of_run(off);
    EXPECT_EQ(o.rfind("impact.aim: impact.aim = [0.0065 m, 0 m]: expected an aim on the height map", 0), 0u) << o;
    Scene edge = s;
    edge.impact.aim = {6e-3, -6e-3};  // its corner: on the map
    EXPECT_EQ(message_of_run(edge), "(ran)");
}

}  // namespace
