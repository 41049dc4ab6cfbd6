// Data layout: the lattice of docs/model.md section 1, and the search by site returns exactly
// the contacts that a brute-force loop over all spheres returns, on a patch and on the
// unbounded lattice.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "lattice/surface.hpp"

namespace {

TEST(Lattice, PaperPatchGeometry) {
    wearsim::SurfaceSpec spec;  // d = 0.6 mm
    spec.rows = 179;
    spec.columns = 28;
    const wearsim::Surface s = wearsim::make_lattice_surface(spec);
    ASSERT_EQ(s.spheres.size(), 5012u);
    // extents of the LAMMPS anchor's surface (its surface_meta.json)
    EXPECT_NEAR(s.x_extent[0], -0.04624575656208902, 1e-15);
    EXPECT_NEAR(s.x_extent[1], 0.04624575656208902, 1e-15);
    EXPECT_NEAR(s.y_extent[0], -0.0084, 1e-15);
    EXPECT_NEAR(s.y_extent[1], 0.0081, 1e-15);
    EXPECT_NEAR(s.area_per_sphere, 3.1176914536239787e-07, 1e-22);
    // one sphere exactly at the origin, at lattice index floor(nx/2)*ny + floor(ny/2) (the
    // storage order is the lattice's) and site (0, 0)
    int at_origin = 0;
    for (std::size_t i = 0; i < s.spheres.size(); ++i) {
        if (s.spheres.x[i] == 0.0 && s.spheres.y[i] == 0.0) {
            ++at_origin;
            EXPECT_EQ(i, 89u * 28 + 14);
            EXPECT_EQ(s.spheres.site[i], wearsim::site_key(0, 0));
        }
    }
    EXPECT_EQ(at_origin, 1);
    // row i = 90 (odd offset from the centre row) is shifted by d/2 in y
    const std::size_t k = 90 * 28 + 14;
    EXPECT_NEAR(s.spheres.x[k], 0.6e-3 * std::sqrt(3.0) / 2, 1e-18);
    EXPECT_NEAR(s.spheres.y[k], 0.3e-3, 1e-18);
    EXPECT_EQ(s.spheres.site[k], wearsim::site_key(1, 0));
    // stored in site order
    EXPECT_TRUE(std::is_sorted(s.spheres.site.begin(), s.spheres.site.end()));
}

TEST(Lattice, SiteKeysRoundTrip) {
    for (const std::int64_t I : {-1000000, -3, -1, 0, 1, 7, 1 << 29})
        for (const std::int64_t J : {-(1 << 29), -2, -1, 0, 1, 5, 999999}) {
            const std::int64_t key = wearsim::site_key(I, J);
            EXPECT_EQ(wearsim::site_row(key), I);
            EXPECT_EQ(wearsim::site_column(key), J);
            EXPECT_EQ(wearsim::site_lane(key), ((3 * I + J) % 8 + 8) % 8);
        }
    // the key orders sites I major, J minor
    EXPECT_LT(wearsim::site_key(-1, 5), wearsim::site_key(0, -5));
    EXPECT_LT(wearsim::site_key(0, -5), wearsim::site_key(0, 4));
}

TEST(Lattice, EdgeFlagsMarkTheBoundary) {
    wearsim::SurfaceSpec spec;
    spec.rows = 5;
    spec.columns = 4;
    const wearsim::Surface s = wearsim::make_lattice_surface(spec);
    int edge = 0;
    for (auto e : s.spheres.on_edge) edge += e;
    EXPECT_EQ(edge, 5 * 4 - 3 * 2);
}

class GridVsBruteForce : public ::testing::TestWithParam<double> {};

TEST_P(GridVsBruteForce, SameContactsAtRandomPositions) {
    const double particle_radius = GetParam();
    wearsim::SurfaceSpec spec;
    spec.rows = 61;
    spec.columns = 37;
    wearsim::Surface s = wearsim::make_lattice_surface(spec);
    std::mt19937_64 rng(12345);
    // worn surface: random depths, so that z matters too
    std::uniform_real_distribution<double> depth(0.0, 0.5 * particle_radius);
    for (auto& z : s.spheres.z) z = -depth(rng);
    const double reach = particle_radius + spec.sphere_radius;
    std::uniform_real_distribution<double> ux(s.x_extent[0] - reach, s.x_extent[1] + reach);
    std::uniform_real_distribution<double> uy(s.y_extent[0] - reach, s.y_extent[1] + reach);
    std::uniform_real_distribution<double> uz(-0.5 * particle_radius, reach);
    const std::size_t cap = static_cast<std::size_t>(s.max_within(reach));
    std::vector<std::int32_t> grid, brute;
    grid.reserve(cap);
    std::size_t total = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const double px = ux(rng), py = uy(rng), pz = uz(rng);
        grid.clear();
        brute.clear();
        wearsim::find_contacts(s, px, py, pz, reach, grid);
        ASSERT_LE(grid.size(), cap);  // the engine's buffers never grow
        for (std::size_t i = 0; i < s.spheres.size(); ++i) {
            const double dx = px - s.spheres.x[i], dy = py - s.spheres.y[i],
                         dz = pz - s.spheres.z[i];
            if (dx * dx + dy * dy + dz * dz < reach * reach)
                brute.push_back(static_cast<std::int32_t>(i));
        }
        ASSERT_TRUE(std::is_sorted(grid.begin(), grid.end()));  // site order = storage order
        ASSERT_EQ(grid, brute) << "particle at " << px << ", " << py << ", " << pz;
        total += brute.size();
    }
    EXPECT_GT(total, 2000u);  // the trials did find contacts
}

// The unbounded lattice finds the same spheres, at the same positions to the bit, as a patch
// that holds them (z = 0 everywhere; a worn sphere is stored, so its z is its own), and stores
// only the spheres that searches reached.
TEST_P(GridVsBruteForce, UnboundedLatticeFindsThePatchsSpheres) {
    const double particle_radius = GetParam();
    wearsim::SurfaceSpec spec;
    spec.rows = 61;
    spec.columns = 37;
    const wearsim::Surface patch = wearsim::make_lattice_surface(spec);
    spec.rows.reset();
    spec.columns.reset();
    wearsim::Surface open = wearsim::make_lattice_surface(spec);
    EXPECT_EQ(open.spheres.size(), 0u);  // set-up stores nothing
    const double reach = particle_radius + spec.sphere_radius;
    std::mt19937_64 rng(777);
    // well inside the patch, so that it holds every contact
    const double margin = reach + spec.spacing;
    std::uniform_real_distribution<double> ux(patch.x_extent[0] + margin, patch.x_extent[1] - margin);
    std::uniform_real_distribution<double> uy(patch.y_extent[0] + margin, patch.y_extent[1] - margin);
    std::uniform_real_distribution<double> uz(-0.5 * particle_radius, reach);
    if (!(patch.x_extent[1] - patch.x_extent[0] > 2 * margin &&
          patch.y_extent[1] - patch.y_extent[0] > 2 * margin))
        GTEST_SKIP() << "the patch is too small for this particle";
    std::vector<std::int32_t> found;
    const auto cap = static_cast<std::size_t>(open.max_within(reach));
    std::size_t total = 0;
    for (int trial = 0; trial < 500; ++trial) {
        const double px = ux(rng), py = uy(rng), pz = uz(rng);
        std::vector<std::int64_t> want, got;
        std::vector<double> want_xy, got_xy;
        found.clear();
        wearsim::Surface patch_copy = patch;
        wearsim::find_contacts(patch_copy, px, py, pz, reach, found);
        for (const auto i : found) {
            want.push_back(patch.spheres.site[i]);
            want_xy.insert(want_xy.end(), {patch.spheres.x[i], patch.spheres.y[i]});
        }
        found.clear();
        wearsim::find_contacts(open, px, py, pz, reach, found);
        ASSERT_LE(found.size(), cap);
        for (const auto i : found) {
            got.push_back(open.spheres.site[i]);
            got_xy.insert(got_xy.end(), {open.spheres.x[i], open.spheres.y[i]});
        }
        ASSERT_EQ(got, want) << "particle at " << px << ", " << py << ", " << pz;
        ASSERT_EQ(got_xy, want_xy);  // bit for bit
        total += got.size();
    }
    EXPECT_GT(total, 200u);
    // stored: exactly the spheres found at least once, each once
    EXPECT_EQ(open.slot_of_site.size(), open.spheres.size());
    EXPECT_LT(open.spheres.size(), patch.spheres.size());
    wearsim::reset(open);
    EXPECT_EQ(open.spheres.size(), 0u);
}

// mean_surface_height: the mean stored height over the sites within the radius (at least one
// spacing), against brute force over a patch whose every sphere is lowered by its own amount
// (sites off the patch do not count), and the same on the unbounded lattice with some of those
// spheres stored (the rest count as the flat, 0); 0 on a fresh flat.
TEST(Lattice, MeanSurfaceHeightIsTheMeanOverTheDisc) {
    wearsim::SurfaceSpec spec;
    spec.rows = 15;
    spec.columns = 12;
    wearsim::Surface patch = wearsim::make_lattice_surface(spec);
    for (std::size_t i = 0; i < patch.spheres.size(); ++i) patch.spheres.z[i] = -1e-6 * double(i + 1);
    wearsim::SurfaceSpec open = spec;
    open.rows.reset();
    open.columns.reset();
    wearsim::Surface unbounded = wearsim::make_lattice_surface(open);
    EXPECT_EQ(wearsim::mean_surface_height(unbounded, 0.3e-3, -0.2e-3, 1e-3), 0.0);
    for (std::size_t i = 0; i < patch.spheres.size(); i += 3) {  // a third of them stored
        const auto key = patch.spheres.site[i];
        const std::int32_t slot = unbounded.add_site(wearsim::site_row(key), wearsim::site_column(key));
        unbounded.spheres.z[static_cast<std::size_t>(slot)] = patch.spheres.z[i];
    }
    const double d = spec.spacing;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> ux(-3e-3, 3e-3), uy(-2.5e-3, 2.5e-3), ur(0.0, 2e-3);
    for (int t = 0; t < 500; ++t) {
        const double x = ux(rng), y = uy(rng), radius = ur(rng), r = std::max(radius, d);
        double sum_patch = 0, sum_open = 0;
        int n_patch = 0;
        for (std::size_t i = 0; i < patch.spheres.size(); ++i) {
            const double dx = x - patch.spheres.x[i], dy = y - patch.spheres.y[i];
            if (!(dx * dx + dy * dy < r * r)) continue;
            sum_patch += patch.spheres.z[i];
            ++n_patch;
            if (i % 3 == 0) sum_open += patch.spheres.z[i];
        }
        ASSERT_GT(n_patch, 0) << "a disc of one spacing holds a site";  // (inside the patch)
        ASSERT_DOUBLE_EQ(wearsim::mean_surface_height(patch, x, y, radius), sum_patch / n_patch);
        // the unbounded lattice counts the disc's sites off the patch too (at 0)
        int n_open = 0;
        for (std::int64_t I = -30; I <= 30; ++I)
            for (std::int64_t J = -30; J <= 30; ++J) {
                const double dx = x - patch.lattice.x(I), dy = y - patch.lattice.y(I, J);
                n_open += dx * dx + dy * dy < r * r;
            }
        ASSERT_DOUBLE_EQ(wearsim::mean_surface_height(unbounded, x, y, radius), sum_open / n_open);
    }
    EXPECT_EQ(wearsim::mean_surface_height(patch, NAN, 0.0, 1e-3), 0.0);
}

TEST(Lattice, UnboundedSearchFarAwayOrNonFiniteFindsNothing) {
    wearsim::SurfaceSpec spec;
    wearsim::Surface open = wearsim::make_lattice_surface(spec);
    std::vector<std::int32_t> found;
    const double nan = std::nan("");
    for (const double x : {1e300, -1e300, nan, 1e12})
        wearsim::find_contacts(open, x, 0.0, 0.0, 1e-3, found);
    wearsim::find_contacts(open, 0.0, nan, 0.0, 1e-3, found);
    wearsim::find_contacts(open, 0.0, 0.0, 2e-3, 1e-3, found);  // above the reach
    EXPECT_TRUE(found.empty());
    EXPECT_EQ(open.spheres.size(), 0u);
}

INSTANTIATE_TEST_SUITE_P(ParticleRadii, GridVsBruteForce,
                         ::testing::Values(0.2e-3, 1e-3, 3e-3, 10e-3), [](const auto& info) {
                             return "Rp" + std::to_string(static_cast<int>(info.param * 1e5)) + "e_5m";
                         });

}  // namespace
