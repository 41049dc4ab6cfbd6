// The site lattices of the analytic shapes (engine/src/lattice/shape_lattice.hpp, issue 27):
// areas, normals, the flat limit at the crest, and the searches against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "lattice/shape_lattice.hpp"
#include "wearsim/error.hpp"

namespace {

using wearsim::detail::CylinderLattice;
using wearsim::detail::SiteFrame;
using wearsim::detail::SphereLattice;
using Site = std::tuple<std::int64_t, std::int64_t>;
constexpr double kPi = std::numbers::pi;
constexpr double kD = 18.75e-6;  // the fine lattice's spacing [m]

// Sum with compensation, so that the area checks test the lattice and not the summation's
// rounding (~sqrt(n) eps for n terms otherwise).
struct KahanSum {
    double sum = 0, carry = 0;
    void add(double x) {
        const double y = x - carry, t = sum + y;
        carry = (t - sum) - y;
        sum = t;
    }
};

TEST(ShapeLattice, CylinderIsTheFlatLatticeRolledUpWithExactAreas) {
    const double R = 50 * kD;
    const CylinderLattice c(R, kD);
    EXPECT_EQ(c.rows() % 2, 0);
    const double pitch = kD * std::sqrt(3.0) / 2;
    // the arc pitch closes around the tube and is the nearest such to the flat's row pitch
    EXPECT_NEAR(c.row_arc() * static_cast<double>(c.rows()), 2 * kPi * R, 1e-12 * R);
    EXPECT_LE(std::abs(c.row_arc() - pitch), pitch / static_cast<double>(c.rows()));
    // N rows of M sites: the area of a tube of length M d, exactly (a cylinder is developable)
    const std::int64_t M = 40;
    KahanSum area;
    for (std::int64_t I = c.row_lo(); I <= c.row_hi(); ++I)
        for (std::int64_t J = -M / 2; J < M / 2; ++J) {
            const SiteFrame s = c.site(I, J);
            area.add(s.area);
            // the exact radial normal, unit, and the centre on the radius
            const Eigen::Vector3d radial(s.centre.x(), 0.0, s.centre.z() + R);
            EXPECT_NEAR(radial.norm(), R, 1e-12 * R);
            EXPECT_NEAR((s.normal - radial / R).norm(), 0.0, 1e-12);
            EXPECT_NEAR(s.normal.norm(), 1.0, 1e-15);
        }
    EXPECT_NEAR(area.sum / (2 * kPi * R * static_cast<double>(M) * kD), 1.0, 1e-12);
}

TEST(ShapeLattice, SphereRingsTileTheSphereWithExactAreas) {
    const double R = 30 * kD;
    const SphereLattice s(R, kD);
    EXPECT_EQ(s.rings() % 2, 1);
    const double a_s = kD * kD * std::sqrt(3.0) / 2;
    KahanSum area;
    std::int64_t sites = 0;
    for (std::int64_t I = s.ring_lo(); I <= s.ring_hi(); ++I) {
        for (std::int64_t J = s.site_lo(I); J <= s.site_hi(I); ++J) {
            const SiteFrame x = s.site(I, J);
            area.add(x.area);
            ++sites;
            const Eigen::Vector3d radial = x.centre + Eigen::Vector3d(0, 0, R);
            EXPECT_NEAR(radial.norm(), R, 1e-12 * R);
            EXPECT_NEAR((x.normal - radial / R).norm(), 0.0, 1e-12);
        }
        // away from the poles a site stands for the flat's a_s: within the rounding of the
        // ring count (d / 2 over the circumference, 0.6 % at 60 deg here) and of the meridian
        // pitch (1 / (2 M), 1 %)
        if (std::abs(s.latitude(I)) <= kPi / 3)
            EXPECT_NEAR(s.ring_site_area(I) / a_s, 1.0, 0.03) << "ring " << I;
    }
    EXPECT_NEAR(area.sum / (4 * kPi * R * R), 1.0, 1e-12);
    // as many sites as the flat would lay on that area, to the rounding above
    EXPECT_NEAR(static_cast<double>(sites) * a_s / (4 * kPi * R * R), 1.0, 0.03);
}

// Near the crest both lattices are the flat's: site (I, J) projected on the tangent plane z = 0
// within a small fraction of d of (I d sqrt(3)/2, J d + d/2 on odd I), normal +z at (0, 0), and
// below the plane by the shape's sag only; the in-plane error falls as the radius grows.
TEST(ShapeLattice, TheCrestIsTheFlatLatticeAsTheRadiusGrows) {
    const double pitch = kD * std::sqrt(3.0) / 2;
    double last_cylinder = 1e300, last_sphere = 1e300;
    for (const double R : {1e2 * kD, 1e3 * kD, 1e4 * kD}) {
        const CylinderLattice c(R, kD);
        const SphereLattice s(R, kD);
        double worst_c = 0, worst_s = 0;
        for (std::int64_t I = -4; I <= 4; ++I)
            for (std::int64_t J = -4; J <= 4; ++J) {
                const Eigen::Vector2d flat(static_cast<double>(I) * pitch,
                                           static_cast<double>(J) * kD + (I % 2 != 0 ? kD / 2 : 0.0));
                for (const SiteFrame& x : {c.site(I, J), s.site(I, J)}) {
                    const Eigen::Vector2d planar = x.centre.head<2>();
                    // the sag of a sphere or a cylinder of radius R at this distance, to first order
                    EXPECT_LE(-x.centre.z(), 1.01 * planar.squaredNorm() / (2 * R));
                    EXPECT_LE(x.centre.z(), 0.0);
                }
                worst_c = std::max(worst_c, (c.site(I, J).centre.head<2>() - flat).norm());
                worst_s = std::max(worst_s, (s.site(I, J).centre.head<2>() - flat).norm());
            }
        EXPECT_TRUE(c.site(0, 0).centre.isZero(0.0) && s.site(0, 0).centre.isZero(0.0));
        EXPECT_EQ(c.site(0, 0).normal, Eigen::Vector3d(0, 0, 1));
        EXPECT_EQ(s.site(0, 0).normal, Eigen::Vector3d(0, 0, 1));
        // in the plane: the rounding of the pitches, 4 rows x pitch / (number of rows), and
        // the arcs' (4 d)^3 / (6 R^2): 0.005 d at R = 100 d
        EXPECT_LT(worst_c, 0.01 * kD) << "R = " << R;
        EXPECT_LT(worst_s, 0.01 * kD) << "R = " << R;
        EXPECT_LT(worst_c, last_cylinder);
        EXPECT_LT(worst_s, last_sphere);
        last_cylinder = worst_c;
        last_sphere = worst_s;
    }
}

// The searches give exactly the sites a brute-force scan finds within the distance, in site
// order, for points on, inside and outside the surface, near the back of the tube (its rows
// wrap at +-pi), near the sphere's poles and on its axis.
template <class Lattice, class All>
void expect_search_is_brute_force(const Lattice& lattice, const All& all_sites,
                                  const std::vector<Eigen::Vector3d>& points,
                                  const std::vector<double>& distances) {
    for (const Eigen::Vector3d& q : points)
        for (const double r : distances) {
            std::vector<Site> found, expected;
            lattice.for_each_site_within(q, r, [&](std::int64_t I, std::int64_t J, const SiteFrame& x) {
                found.emplace_back(I, J);
                EXPECT_LT((q - x.centre).squaredNorm(), r * r);
            });
            all_sites([&](std::int64_t I, std::int64_t J) {
                if ((q - lattice.site(I, J).centre).squaredNorm() < r * r) expected.emplace_back(I, J);
            });
            EXPECT_EQ(found, expected) << "q = " << q.transpose() << ", r = " << r;
        }
}

std::vector<Eigen::Vector3d> probe_points(double R, bool sphere, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Eigen::Vector3d> points{{0, 0, 0}, {0, 0, 0.3 * R}, {0, 0, -R}, {0, 0, -2 * R},
                                        {0, 0, -2.1 * R}, {R * std::sin(3.13), 0.2 * R, -R + R * std::cos(3.13)}};
    if (sphere) points.insert(points.end(), {{0.999 * R, 0, -R}, {-R, 0.01 * R, -R}, {R, 0, -R}});
    for (int k = 0; k < 40; ++k) {  // on the surface and a little off it, all around
        const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
        const double off = 1.0 + 0.1 * u(rng);
        Eigen::Vector3d p = off * R * dir;
        if (!sphere) p.y() = 3 * R * u(rng);  // along the tube
        points.push_back(p - Eigen::Vector3d(0, 0, R));
    }
    return points;
}

TEST(ShapeLattice, CylinderSearchIsTheBruteForceScan) {
    const double R = 10 * kD;
    const CylinderLattice c(R, kD);
    const auto all = [&](auto&& f) {
        for (std::int64_t I = c.row_lo(); I <= c.row_hi(); ++I)
            for (std::int64_t J = -80; J <= 80; ++J) f(I, J);  // |y| up to 80 d: all within reach below
    };
    expect_search_is_brute_force(c, all, probe_points(R, false, 7), {0.5 * kD, 2 * kD, 0.7 * R, 3 * R});
}

TEST(ShapeLattice, SphereSearchIsTheBruteForceScan) {
    const double R = 8 * kD;
    const SphereLattice s(R, kD);
    const auto all = [&](auto&& f) {
        for (std::int64_t I = s.ring_lo(); I <= s.ring_hi(); ++I)
            for (std::int64_t J = s.site_lo(I); J <= s.site_hi(I); ++J) f(I, J);
    };
    expect_search_is_brute_force(s, all, probe_points(R, true, 11), {0.5 * kD, 2 * kD, 0.7 * R, 3 * R});
}

TEST(ShapeLattice, ARadiusBelowTwoSpacingsNamesTheKey) {
    for (const double R : {kD, 0.0, -kD, std::nan("")}) {
        try {
            CylinderLattice c(R, kD);
            ADD_FAILURE() << "no error for R = " << R;
        } catch (const wearsim::InputError& e) {
            EXPECT_EQ(e.key(), "surface.radius");
        }
        EXPECT_THROW(SphereLattice(R, kD), wearsim::InputError);
    }
}

}  // namespace
