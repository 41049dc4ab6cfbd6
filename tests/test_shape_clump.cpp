// Clumps on curved targets (issue 27 item 3; docs/shapes.md, "Clumps on a shape"): a clump
// projectile (docs/model.md section 8) on a cylinder, a sphere and a mesh, single impacts and
// streams, in both step loops: the flat limit, a one-sphere clump, the loops' agreement, the
// energy balance.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include "lattice_stl.hpp"
#include "paper_scenes.hpp"
#include "stored_sites_checks.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/stream.hpp"

namespace {

using wearsim::Scene;
using wearsim::SurfaceShape;
using wearsim::test::kDeg;
using Loop = wearsim::StepLoop;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// The LAMMPS anchor's clump scenes (tests/test_clump.cpp, docs/model.md section 8: Fig. 5's
// surface, R_k = 2 mm, 35 m/s at 45 deg, dt 10 ns) on the unbounded flat: S4 (a tetrahedron,
// vertex down), or S1 (a dimer along x), turned by `tilt` rad about (1, 2, 3).
Scene clump_flat(const std::string& shape = "tetrahedron", double tilt = 0.0) {
    Scene s = wearsim::test::fig5_oblique(45.0);
    s.surface.rows.reset();
    s.surface.columns.reset();
    s.projectile.shape = shape;
    s.projectile.radius = 2e-3;
    s.projectile.orientation_axis = {1, 2, 3};
    s.projectile.orientation_angle = tilt;
    return s;
}
Scene on(Scene s, SurfaceShape shape, double radius, double aim_x = 0.0) {
    s.surface.shape = shape;
    s.surface.radius = radius;
    s.impact.aim = {aim_x, 0.0};
    return s;
}
wearsim::ImpactResult run(Scene s, Loop loop = Loop::neighbour_list) {
    s.execution.step_loop = loop;
    return wearsim::run_impact(s);
}
const char* name(SurfaceShape s) { return s == SurfaceShape::cylinder ? "cylinder" : "sphere"; }

// The rectangle [x0, x1] x [y0, y1] at z = 0 as two triangles, an ASCII STL in a file.
std::filesystem::path plate_of_two(const std::string& stem, double x0, double x1, double y0,
                                   double y1) {
    using wearsim_test::num;
    const auto v = [](double x, double y) { return "vertex " + num(x) + " " + num(y) + " 0\n"; };
    const auto facet = [](const std::string& a, const std::string& b, const std::string& c) {
        return "facet normal 0 0 1\nouter loop\n" + a + b + c + "endloop\nendfacet\n";
    };
    return wearsim_test::write(stem, "solid plate\n" +
                                         facet(v(x0, y0), v(x1, y0), v(x1, y1)) +
                                         facet(v(x0, y0), v(x1, y1), v(x0, y1)) + "endsolid plate\n");
}

// ---- the flat limit -------------------------------------------------------------------------------
// At the crest of a cylinder or a sphere of radius R the clump's impact tends to the flat's as R
// grows. Measured (docs/shapes.md, "Clumps on a shape"; WV, COR relative to the flat's):
//   S4 cylinder  R = 1000 R_k +7.8e-4, -7.5e-5;  100 R_k +8.1e-3, -7.7e-4;  20 R_k +3.6e-2, -3.5e-3
//   S4 sphere                +1.4e-3, -9.4e-5;            +1.3e-2, -8.3e-4;           +5.9e-2, -3.9e-3
//   S1 cylinder              +2.2e-3, +1.3e-4;            -3.8e-3, +8.6e-3;           -0.30,   +8.9e-2
//   S1 sphere                +2.3e-3, +1.3e-4;            -1.7e-3, +7.7e-3;           -0.28,   +8.9e-2
// The curvature's own part falls as R_k / R (S4's WV 0.8 R_k / R on the cylinder, 1.4 R_k / R on
// the sphere); on top of it is the lattice's noise, the rounding of the shape's row pitch, which
// moves a sphere's WV by up to 0.2 % at any R (docs/shapes.md, "Flat limit") and a clump's, whose
// few contacts (at most 4 or 5 here, one or two sites flowing) weigh each site more, by up to
// 0.25 %. Bounds at 1000 R_k: WV 0.5 %, COR 0.05 %; at 20 R_k the WV error is larger. (S1
// slides and rolls for 8,000 steps: at 20 R_k its path runs off the crest of the small shape.)
TEST(ShapeClump, FlatLimit) {
    for (const std::string shape : {"tetrahedron", "dimer"}) {
        const Scene f = clump_flat(shape);
        const auto flat = run(f);
        ASSERT_GT(flat.wear_volume, 0.0);
        for (const SurfaceShape sh : {SurfaceShape::cylinder, SurfaceShape::sphere}) {
            SCOPED_TRACE(shape + " on a " + name(sh));
            const auto far = run(on(f, sh, 1000 * 2e-3));
            const auto mid = run(on(f, sh, 100 * 2e-3));
            const auto near = run(on(f, sh, 20 * 2e-3));
            const double wv = far.wear_volume / flat.wear_volume - 1.0;
            std::printf("%s on a %s: R = 1000 R_k WV %+.2e COR %+.2e; 100 R_k WV %+.2e COR %+.2e; "
                        "20 R_k WV %+.2e COR %+.2e\n",
                        shape.c_str(), name(sh), wv, far.cor / flat.cor - 1.0,
                        mid.wear_volume / flat.wear_volume - 1.0, mid.cor / flat.cor - 1.0,
                        near.wear_volume / flat.wear_volume - 1.0, near.cor / flat.cor - 1.0);
            EXPECT_LT(std::abs(wv), 5e-3);
            EXPECT_LT(std::abs(far.cor / flat.cor - 1.0), 5e-4);
            EXPECT_GT(std::abs(near.wear_volume / flat.wear_volume - 1.0), std::abs(wv));
            EXPECT_EQ(far.contact_intervals, flat.contact_intervals);
            // the run ends once the bounding sphere is out of every site's reach (a dimer that
            // has left the surface may still come down, spinning), as the flat's does once it
            // clears the sphere tops: the same steps to the curvature's 1 %
            EXPECT_NEAR(static_cast<double>(far.steps), static_cast<double>(flat.steps),
                        0.01 * static_cast<double>(flat.steps));
            ASSERT_TRUE(far.shape_impact.has_value());
            EXPECT_NEAR(far.shape_impact->local_angle_deg, 45.0, 0.1);
        }
    }
}

// A plate of two triangles with the lattice's sites (surface.mesh_sites = "lattice") holds the
// flat's sites, normals and areas (docs/shapes.md, "Sites laid over the facets"), and the clump
// starts where the flat's does (its first touch on the mesh less its touch on the plane z = 0,
// 0 exactly on it): the flat's impact but for the order of the sums (the curved loops' site
// order against the flat's lane sums; tests/stored_sites_checks.hpp expect_flat_impact's 1e-11),
// in each loop; a tilted tetrahedron and the dimer S1. The mesh's run ends sooner: once no site
// is within R_b + r_s of the clump's line ahead, where the flat's waits for the bounding sphere
// to clear the plane of the sphere tops (no contact is possible after either).
TEST(ShapeClump, PlateOfTwoTrianglesGivesTheFlatsImpact) {
    const auto file = plate_of_two("clump_plate2.stl", -0.03, 0.06, -0.025, 0.025);
    for (const Scene& f : {clump_flat("tetrahedron", 0.1), clump_flat("dimer")}) {
        SCOPED_TRACE(f.projectile.shape);
        Scene m = f;
        m.surface.shape = SurfaceShape::mesh;
        m.surface.mesh = file.string();
        m.surface.mesh_sites = wearsim::MeshSiteRule::lattice;
        for (const Loop loop : {Loop::reference, Loop::neighbour_list}) {
            const auto flat = run(f, loop), mesh = run(m, loop);
            ASSERT_GT(flat.wear_volume, 0.0);
            constexpr double kOrder = 1e-11;
            EXPECT_NEAR(mesh.wear_volume / flat.wear_volume, 1.0, kOrder);
            EXPECT_NEAR(mesh.wear_volume_scratch / flat.wear_volume_scratch, 1.0, kOrder);
            EXPECT_NEAR(mesh.wear_volume_normal, flat.wear_volume_normal, kOrder * flat.wear_volume);
            EXPECT_NEAR(mesh.cor / flat.cor, 1.0, kOrder);
            EXPECT_NEAR(mesh.crater_depth / flat.crater_depth, 1.0, kOrder);
            EXPECT_NEAR(mesh.max_depth / flat.max_depth, 1.0, kOrder);
            EXPECT_EQ(mesh.max_contacts, flat.max_contacts);
            EXPECT_EQ(mesh.counters.contacts, flat.counters.contacts);
            EXPECT_EQ(mesh.contact_intervals, flat.contact_intervals);
            EXPECT_LE(mesh.steps, flat.steps);
            for (int k = 0; k < 3; ++k) {
                EXPECT_NEAR(mesh.rebound_velocity[k], flat.rebound_velocity[k], kOrder * f.impact.speed);
                EXPECT_NEAR(mesh.rebound_angular_momentum[k], flat.rebound_angular_momentum[k],
                            kOrder * std::abs(flat.rebound_angular_momentum[1]));
            }
            ASSERT_TRUE(mesh.shape_impact.has_value());
            EXPECT_EQ(mesh.shape_impact->normal[2], 1.0);
            EXPECT_NEAR(mesh.shape_impact->local_angle_deg, 45.0, 1e-12);
        }
    }
}

// ---- one sphere -------------------------------------------------------------------------------
// A CSV clump of one sphere at its centre of mass runs the clump loops and gives the sphere's
// impact, as on the flat (tests/test_clump.cpp OneSphereClumpIsTheSphere: 1e-12), on a cylinder
// at its crest and off it, in each loop: the same contact and flow functions in the same order;
// only the spin goes through L = I w (its rounding is what the bound allows).
TEST(ShapeClump, OneSphereClumpIsTheSphere) {
    for (const Loop loop : {Loop::reference, Loop::neighbour_list})
        for (const double aim : {0.0, -0.03}) {
            SCOPED_TRACE(std::string(loop == Loop::reference ? "reference" : "neighbour_list") +
                         " aim " + std::to_string(aim));
            Scene sphere = on(wearsim::test::fig5_oblique(45.0), SurfaceShape::cylinder, 0.2, aim);
            sphere.surface.rows.reset();
            sphere.surface.columns.reset();
            Scene one = sphere;
            one.projectile.shape = "one_sphere.csv";
            one.projectile.spheres = {{0.0, 0.0, 0.0, sphere.projectile.radius}};
            const auto a = run(sphere, loop), b = run(one, loop);
            ASSERT_GT(a.wear_volume, 0.0);
            EXPECT_NEAR(b.wear_volume / a.wear_volume, 1.0, 1e-12);
            EXPECT_NEAR(b.cor / a.cor, 1.0, 1e-12);
            EXPECT_NEAR(b.rebound_angle_deg, a.rebound_angle_deg, 1e-12 * 90);
            EXPECT_NEAR(b.crater_depth / a.crater_depth, 1.0, 1e-12);
            EXPECT_NEAR(b.max_depth / a.max_depth, 1.0, 1e-12);
            EXPECT_NEAR(b.rebound_angular_velocity[1], a.rebound_angular_velocity[1],
                        1e-12 * std::abs(a.rebound_angular_velocity[1]) + 1e-9);
            EXPECT_EQ(b.max_contacts, a.max_contacts);
            EXPECT_EQ(b.contact_intervals, 1);
            EXPECT_NEAR(b.shape_impact->local_angle_deg, a.shape_impact->local_angle_deg, 1e-12);
            // (the clump runs on until its bounding sphere is out of every site's reach)
            EXPECT_GE(b.steps, a.steps);
        }
}

// ---- both loops ---------------------------------------------------------------------------------
// On curved sites both loops run each (clump sphere, site) pair through the same functions and
// fold them per site the same way (F_i summed in k order, k* the largest overlap), and sum each
// clump sphere's forces and torques in site order, then over k in k order: the trajectory, the
// spin and every site are the same to the bit (tests/stored_sites_checks.hpp; the energy sums to
// 1e-12 of the impact energy). Off the crest and off every symmetry: a tilted tetrahedron and a
// tilted, spinning dimer and a tilted cube of 8 spheres, on a cylinder and a sphere of R = 0.2 m,
// 40 mm before the crest.
TEST(ShapeClump, BothLoopsAgree) {
    Scene tetra = clump_flat("tetrahedron", 0.1);
    tetra.impact.aim = {0.0, 0.3e-3};
    Scene dimer = clump_flat("dimer", 0.6);
    dimer.projectile.spin = {300, -500, 200};
    // and a CSV cube of 8 spheres, several of them touching at once
    Scene cube = tetra;
    cube.projectile.shape = "cube.csv";
    const double h = 1e-3;
    for (int i = 0; i < 8; ++i)
        cube.projectile.spheres.push_back({(i & 1 ? h : -h), (i & 2 ? h : -h), (i & 4 ? h : -h), h});
    cube.surface.hardness = 1e9;
    for (const Scene& f : {tetra, dimer, cube})
        for (const SurfaceShape sh : {SurfaceShape::cylinder, SurfaceShape::sphere}) {
            SCOPED_TRACE(f.projectile.shape + " on a " + name(sh));
            Scene s = on(f, sh, 0.2, -0.04);
            s.impact.aim[1] = f.impact.aim[1];
            const auto ref = run(s, Loop::reference), fast = run(s, Loop::neighbour_list);
            ASSERT_GT(ref.wear_volume, 0.0);
            wearsim_test::expect_loops_agree_on_results(ref, fast);
            for (int k = 0; k < 3; ++k)
                EXPECT_EQ(bits(fast.rebound_angular_momentum[k]), bits(ref.rebound_angular_momentum[k]));
            EXPECT_EQ(fast.contact_intervals, ref.contact_intervals);
            EXPECT_EQ(fast.counters.contacts, ref.counters.contacts);
            EXPECT_GT(fast.counters.list_builds, 0);  // (which loop ran)
        }
}

// ... and on a mesh: vertex sites of the lattice's rows rolled around the axis y at depth R =
// 0.2 m (half the flat's spacing and a softer surface, for a crater of more than 20 sites), every
// site compared.
TEST(ShapeClump, BothLoopsAgreeOnAMesh) {
    Scene tetra = clump_flat("tetrahedron", 0.1);
    tetra.impact.aim = {0.0, 0.3e-3};
    Scene dimer = clump_flat("dimer", 0.6);
    dimer.projectile.spin = {300, -500, 200};
    const double R = 0.2, d = 0.3e-3, pitch = d * std::sqrt(3.0) / 2.0;  // (half the flat's)
    const auto site = [&](long I, long J) {
        const double t = static_cast<double>(I) * pitch / R;
        return wearsim_test::P{R * std::sin(t), wearsim_test::site_y(I, J, d), R * std::cos(t) - R};
    };
    const auto outward = [&](const wearsim_test::P& x) {
        return wearsim_test::P{x[0], 0.0, x[2] + R};
    };
    const auto file = wearsim_test::write(
        "clump_tube.stl", wearsim_test::lattice_stl(site, outward, -180, 140, 100));
    for (const Scene& f : {tetra, dimer}) {
        SCOPED_TRACE(f.projectile.shape + " on a mesh");
        Scene s = f;
        s.surface.shape = SurfaceShape::mesh;
        s.surface.mesh = file.string();
        s.impact.aim = {-0.04, f.impact.aim[1]};
        s.run.surface_snapshot = true;
        s.surface.hardness = 0.5e9;
        s.surface.spacing = d;
        s.surface.sphere_radius = 0.125e-3;
        const auto ref = run(s, Loop::reference), fast = run(s, Loop::neighbour_list);
        wearsim_test::expect_loops_agree_on_stored_sites(s, ref, fast);
        for (int k = 0; k < 3; ++k)
            EXPECT_EQ(bits(fast.rebound_angular_momentum[k]), bits(ref.rebound_angular_momentum[k]));
    }
}

// ---- energy ---------------------------------------------------------------------------------------
// The balance closes on a shape as for the clump on the flat: the wear term is each move's work
// along -n_i, and the rotational energy 1/2 w . L of the full tensor. Off the crest of a
// cylinder and a sphere (R = 0.2 m, 40 mm before it: a local angle of about 57 deg) each loop's
// error is within 1.5 times the flat's at the same clump and local angle, and within the flat's
// clump test's 2e-3
// (tests/test_clump.cpp SpinningClumpBalancesEnergyWithTheFullTensor).
TEST(ShapeClump, EnergyBalanceClosesAsOnTheFlat) {
    Scene dimer = clump_flat("dimer", 0.6);
    dimer.projectile.spin = {300, -500, 200};
    for (const Scene& f : {clump_flat("tetrahedron"), dimer})
        for (const SurfaceShape sh : {SurfaceShape::cylinder, SurfaceShape::sphere}) {
            SCOPED_TRACE(f.projectile.shape + " on a " + name(sh));
            const Scene s = on(f, sh, 0.2, -0.04);
            const auto first = run(s, Loop::reference);
            ASSERT_TRUE(first.shape_impact.has_value());
            Scene local = f;  // the flat at the impact's local angle
            local.impact.angle = first.shape_impact->local_angle_deg * kDeg;
            const auto flat = run(local);
            for (const Loop loop : {Loop::reference, Loop::neighbour_list}) {
                const auto r = run(s, loop);
                ASSERT_GT(r.max_contacts, 0);
                std::printf("%s on a %s, local angle %.2f deg: balance %.2e (max %.2e), flat %.2e "
                            "(max %.2e)\n",
                            f.projectile.shape.c_str(), name(sh), r.shape_impact->local_angle_deg,
                            r.energy_balance_error, r.energy_balance_error_max,
                            flat.energy_balance_error, flat.energy_balance_error_max);
                EXPECT_LT(r.energy_balance_error, 2e-3);
                EXPECT_LT(r.energy_balance_error_max, std::max(1.5 * flat.energy_balance_error_max, 2e-4));
            }
        }
}

// ---- streams ------------------------------------------------------------------------------------
// Streams of clumps (docs/streams.md, "Clumps") onto a tube and a ball: each impact in the curved
// loops, which agree to the bit (tests/stored_sites_checks.hpp expect_loops_agree_on_stream),
// and impact 1 is the single impact of its scene.
TEST(ShapeClump, StreamsOntoATubeAndABallAgreeInBothLoops) {
    for (const SurfaceShape sh : {SurfaceShape::cylinder, SurfaceShape::sphere}) {
        SCOPED_TRACE(name(sh));
        Scene s;
        s.surface.sphere_radius = 0.25e-3;
        s.surface.spacing = 0.6e-3;
        s.surface.hardness = 1.7e9;
        s.surface.shape = sh;
        s.surface.radius = 20e-3;
        s.projectile.radius = 1e-3;
        s.projectile.density = 8000;
        s.projectile.shape = "dimer";
        s.projectile.orientation_random = true;
        s.run.dt.reset();  // "auto"
        wearsim::StreamSpec st;
        st.impacts = 5;
        st.area = std::array<double, 2>{sh == SurfaceShape::cylinder ? 30e-3 : 20e-3, 6e-3};
        st.speed = 30;
        st.angle = std::numbers::pi / 2;
        st.seed = 5;
        s.stream = st;
        wearsim::StreamOptions o;
        o.threads = 1;
        s.execution.step_loop = Loop::reference;
        const wearsim::StreamResult ref = wearsim::run_stream(s, o);
        s.execution.step_loop = Loop::neighbour_list;
        const wearsim::StreamResult fast = wearsim::run_stream(s, o);
        ASSERT_GT(ref.summary.wear_volume, 0.0);
        wearsim_test::expect_loops_agree_on_stream(ref, fast, sh == SurfaceShape::sphere, false);
        const auto single = wearsim::run_impact(wearsim::stream_impact_scene(s, 1));
        EXPECT_EQ(bits(fast.impacts[0].wear_volume), bits(single.wear_volume));
        EXPECT_EQ(bits(fast.impacts[0].cor), bits(single.cor));
    }
}

// A stream of randomly oriented dimers at 60 +- 5 deg onto a plate of 41 x 41 vertices on the
// flat lattice's sites (tests/test_shape_stream.cpp plate_stream: the flat's sites, normals,
// areas and, the plate at z = 0, starts) gives the flat stream of the same dimers impact by
// impact to the plate test's 1e-11 (the curved loops' sums in site order), in each loop; each
// impact's aim checked with the clump's own first touch (aimed_clump_first_touch). Its runs end
// no later than the flat's (the mesh's end rule).
TEST(ShapeClump, StreamOntoAPlateIsTheFlatStream) {
    const auto plate =
        wearsim_test::write("clump_stream_plate.stl", wearsim_test::plate_stl(0.6e-3, 41, 41));
    for (const Loop loop : {Loop::neighbour_list, Loop::reference}) {
        SCOPED_TRACE(loop == Loop::reference ? "reference" : "neighbour_list");
        Scene flat;
        flat.surface.sphere_radius = 0.25e-3;
        flat.surface.spacing = 0.6e-3;
        flat.surface.hardness = 1.7e9;
        flat.projectile.radius = 1e-3;
        flat.projectile.density = 8000;
        flat.projectile.shape = "dimer";
        flat.projectile.orientation_random = true;
        flat.run.dt.reset();  // "auto"
        flat.execution.step_loop = loop;
        wearsim::StreamSpec st;
        st.impacts = 8;
        st.area = std::array<double, 2>{2e-3, 2e-3};
        st.speed = 30;
        st.angle = 60 * kDeg;
        st.angle_sd = 5 * kDeg;
        st.seed = 5;
        flat.stream = st;
        Scene mesh = flat;
        mesh.surface.shape = SurfaceShape::mesh;
        mesh.surface.mesh = plate.string();
        wearsim::StreamOptions o;
        o.threads = 1;
        const wearsim::StreamResult a = wearsim::run_stream(flat, o), b = wearsim::run_stream(mesh, o);
        ASSERT_EQ(a.impacts.size(), b.impacts.size());
        std::size_t worn = 0;
        for (std::size_t k = 0; k < a.impacts.size(); ++k) {
            const wearsim::StreamImpact &f = a.impacts[k], &m = b.impacts[k];
            SCOPED_TRACE("impact " + std::to_string(k + 1));
            EXPECT_LE(m.steps, f.steps);
            EXPECT_NEAR(m.wear_volume, f.wear_volume, 1e-11 * a.summary.wear_volume);
            EXPECT_NEAR(m.cor, f.cor, 1e-11);
            EXPECT_NEAR(m.max_depth, f.max_depth, 1e-11 * f.max_depth);
            EXPECT_NEAR(m.local_angle_deg, f.angle / kDeg, 1e-9);
            worn += f.wear_volume > 0.0;
        }
        EXPECT_GT(worn, 4u);
        EXPECT_NEAR(b.summary.wear_volume, a.summary.wear_volume, 1e-11 * a.summary.wear_volume);
    }
}

}  // namespace
