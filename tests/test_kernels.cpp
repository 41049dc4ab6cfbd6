// Kernel values against hand-computed cases (Eq. 5, Eq. A.1, Hertz, Mindlin) and the LAMMPS
// two-atom contact check (the LAMMPS anchor's variants/tests/contact_check_E12fac.txt; docs/validation.md).
#include <gtest/gtest.h>

#include <cmath>

#include "wearsim/kernels/contact.hpp"
#include "wearsim/kernels/energy.hpp"
#include "wearsim/kernels/wear.hpp"

namespace k = wearsim::kernels;

namespace {
constexpr double kE = 200e9, kNu = 0.3, kRs = 0.25e-3;

TEST(Kernels, EffectiveConstantsSameMaterialAndRigid) {
    // Same material: E* = E/(2(1-nu^2)), G* = G/(2(2-nu)) (docs/model.md section 2).
    EXPECT_DOUBLE_EQ(k::effective_modulus(kE, kNu, kE, kNu), kE / (2 * (1 - kNu * kNu)));
    const double g = kE / (2 * (1 + kNu));
    EXPECT_DOUBLE_EQ(k::effective_shear_modulus(kE, kNu, kE, kNu), g / (2 * (2 - kNu)));
    // Rigid particle: E* = E/(1-nu^2), G* = G/(2-nu).
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_DOUBLE_EQ(k::effective_modulus(kE, kNu, inf, kNu), kE / (1 - kNu * kNu));
    EXPECT_DOUBLE_EQ(k::effective_shear_modulus(kE, kNu, inf, kNu), g / (2 - kNu));
    EXPECT_DOUBLE_EQ(k::effective_radius(3e-3, kRs), 3e-3 * kRs / 3.25e-3);
}

// LAMMPS pair granular, hertz/material + tangential mindlin, same material, R_p = 3 mm,
// delta = 10 um, tangential velocity 1 m/s for one step of 1e-8 s:
// F_n = 70.38600167 N, F_t = -0.08694741383 N (10 printed digits).
TEST(Kernels, HertzMindlinMatchLammpsTwoAtomCheck) {
    const double rstar = k::effective_radius(3e-3, kRs);
    const double estar = k::effective_modulus(kE, kNu, kE, kNu);
    const double gstar = k::effective_shear_modulus(kE, kNu, kE, kNu);
    const auto hertz = k::HertzNormal::from(estar, rstar);
    const double delta = 10e-6;
    const double fn = hertz.force(delta);
    EXPECT_NEAR(fn, 70.38600167, 70.38600167 * 2e-9);
    const auto mindlin = k::MindlinTangential::from(gstar, rstar, 0.5);
    double xi[3] = {0, 0, 0}, kt_prev = 0;
    const auto ft = mindlin.update(xi[0], xi[1], xi[2], kt_prev, 0, 0, 1, 1.0, 1e-8, 0, 0, delta, fn);  // v_t dt = 1 m/s x 10 ns
    EXPECT_NEAR(ft.fx, -0.08694741383, 0.08694741383 * 2e-9);
    EXPECT_EQ(ft.fy, 0.0);
    EXPECT_EQ(ft.fz, 0.0);
    EXPECT_DOUBLE_EQ(xi[0], 1e-8);
    EXPECT_EQ(ft.slip_work, 0.0);
    // k_t = 8 G* sqrt(R* delta)
    EXPECT_DOUBLE_EQ(ft.kt, 8 * gstar * std::sqrt(rstar * delta));
    EXPECT_DOUBLE_EQ(kt_prev, ft.kt);
}

TEST(Kernels, HertzStrainEnergyIsTheIntegralOfTheForce) {
    const auto hertz = k::HertzNormal::from(1.1e11, 2.3e-4);
    const double d = 3e-5, h = 1e-9;
    const double dEdd = (hertz.strain_energy(d + h) - hertz.strain_energy(d - h)) / (2 * h);
    EXPECT_NEAR(dEdd, hertz.force(d), 1e-6 * hertz.force(d));
    // 8/15 E* sqrt(R*) delta^(5/2)
    EXPECT_NEAR(hertz.strain_energy(d), 8.0 / 15.0 * 1.1e11 * std::sqrt(2.3e-4) * std::pow(d, 2.5),
                1e-12 * hertz.strain_energy(d));
}

// What the engine asks a normal law once per run (dt = "auto", the resolution rule, the
// half-space): the overlap at a force, the contact time of a head-on impact on one sphere, and
// the tangent stiffness over the secant F / delta.
TEST(Kernels, HertzAnswersTheOncePerRunQuestions) {
    const double estar = 1.1e11, rstar = 2.3e-4;
    const auto hertz = k::HertzNormal::from(estar, rstar);
    const double d = 3e-5;
    EXPECT_NEAR(hertz.overlap_at(hertz.force(d)), d, 1e-14 * d);
    EXPECT_NEAR(hertz.stiffness_over_secant(d), hertz.stiffness(d) * d / hertz.force(d), 1e-14);
    // delta_max: the strain energy takes the whole kinetic energy m V^2 / 2
    const double m = 1e-3, v = 10;
    const double dmax = hertz.max_overlap(m, v);
    EXPECT_NEAR(hertz.strain_energy(dmax), 0.5 * m * v * v, 1e-13 * m * v * v);
    // t_c = 2 int_0^dmax d(delta) / v(delta), v^2 = V^2 - 2 U(delta) / m: with delta = dmax
    // (1 - u^2), (dmax / V) 2 int_0^1 2u du / sqrt(1 - (1 - u^2)^(5/2)), a smooth integrand
    // (Simpson's rule, 2000 intervals)
    const auto g = [](double u) {
        return u > 0 ? 2 * u / std::sqrt(1 - std::pow(1 - u * u, 2.5)) : 2 / std::sqrt(2.5);
    };
    const int n = 2000;
    double sum = g(0) + g(1);
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * g(static_cast<double>(i) / n);
    const double t_c = dmax / v * 2 * sum / (3.0 * n);
    EXPECT_NEAR(hertz.contact_time(m, v), t_c, 1e-4 * t_c);  // 2.9432 to its 5 digits
}

TEST(Kernels, MindlinCoulombCapAndSlipWork) {
    const k::MindlinTangential m{1e9, 0.5};  // k_t = 1e9 sqrt(delta)
    const double delta = 1e-4, fn = 100.0, kt = 1e9 * std::sqrt(delta);  // kt = 1e7 N/m
    double xi[3] = {2e-5, 0, 0}, kt_prev = kt;  // |F| = 200 N > mu F_n = 50 N
    const auto f = m.update(xi[0], xi[1], xi[2], kt_prev, 0, 0, 1, 1.0, 0, 0, 0, delta, fn);
    EXPECT_NEAR(f.fx, -50.0, 1e-12);
    EXPECT_NEAR(xi[0], 5e-6, 1e-18);  // xi = -F_t/k_t
    // dissipated: mean force (|F_old| + mu F_n)/2 = (200 + 50)/2 N times the slip
    // (|F_trial| - mu F_n)/k_t = 150 N / 1e7 N/m
    EXPECT_NEAR(f.slip_work, 125.0 * 1.5e-5, 1e-15);
    EXPECT_NEAR(f.strain_energy, 50.0 * 50.0 / 2e7, 1e-15);  // |F_t|^2 / (2 k_t)
    EXPECT_EQ(f.stiffness_work, 0.0);
}

// Steady sliding: the spring holds mu F_n = 50 N and the contact moves 1 um in a step. The
// slip work is mu F_n times the slip, 50 N x 1 um, which is the work the step's forces do.
TEST(Kernels, MindlinSteadySlidingDissipatesTheWorkDone) {
    const k::MindlinTangential m{1e9, 0.5};
    const double delta = 1e-4, fn = 100.0, kt = 1e7;
    double xi[3] = {5e-6, 0, 0}, kt_prev = kt;
    const auto f = m.update(xi[0], xi[1], xi[2], kt_prev, 0, 0, 1, 1.0, 1e-6, 0, 0, delta, fn);  // 100 m/s x 10 ns
    EXPECT_NEAR(f.fx, -50.0, 1e-12);
    EXPECT_NEAR(xi[0], 5e-6, 1e-18);
    EXPECT_NEAR(f.slip_work, 50.0 * 1e-6, 1e-15);
}

TEST(Kernels, MindlinSpringTurnsIntoTangentPlaneKeepingItsLength) {
    const k::MindlinTangential m{1e9, 0.5};
    // spring (3, 0, 4) um against the normal z: turned to (5, 0, 0) um.
    double xi[3] = {3e-6, 0, 4e-6}, kt_prev = 0;
    const double delta = 1e-4;
    const auto f = m.update(xi[0], xi[1], xi[2], kt_prev, 0, 0, 1, 1.0, 0, 0, 0, delta, 1e6);
    EXPECT_NEAR(xi[0], 5e-6, 1e-20);
    EXPECT_EQ(xi[2], 0.0);
    // the stiffness rose from 0 to k_t with |xi| = 5 um: work k_t |xi|^2 / 2
    EXPECT_NEAR(f.stiffness_work, 0.5 * 1e7 * 25e-12, 1e-18);
}

// Eq. A.1 with the paper's lattice: a_s = sqrt(3)/2 (0.6 mm)^2, r = 10.25 mm, h = 50 um:
// a_i = a_s r/(r - h) = 3.1329742548672339e-7 m^2 (50-digit hand computation).
TEST(Kernels, EffectiveAreaEqA1) {
    const double a_s = k::lattice_area_per_sphere(0.6e-3);
    EXPECT_NEAR(a_s, 3.1176914536239791e-7, 1e-22);
    const double r = 10.25e-3, h = 50e-6;
    EXPECT_NEAR(k::effective_area(a_s, r, r - h), 3.1329742548672339e-7, 1e-21);
    EXPECT_DOUBLE_EQ(k::effective_area(a_s, r, r), a_s);  // flat: h = 0
}

// Eq. 5: r = 10.25 mm, h = 50 um, dx = 0.35 um (35 m/s over 10 ns):
// dz_x = h - r + sqrt((r-h)^2 + 2 sqrt(2rh - h^2) dx) = 3.4697548561059206e-8 m (hand, 50 digits).
TEST(Kernels, LateralIncrementEq5) {
    const double r = 10.25e-3, h = 50e-6, dx = 0.35e-6;
    const double dz = k::lateral_increment(r, h, r - h, dx);
    EXPECT_NEAR(dz, 3.4697548561059206e-8, 3.4697548561059206e-8 * 1e-13);
    // small dx: the sphere follows the particle's slope, dz -> dx sqrt(2rh - h^2)/(r - h)
    const double tiny = 1e-15;
    EXPECT_NEAR(k::lateral_increment(r, h, r - h, tiny) / tiny,
                std::sqrt(2 * r * h - h * h) / (r - h), 1e-9);
    EXPECT_EQ(k::lateral_increment(r, 0.0, r, dx), 0.0);  // h = 0: no slope, no increment
}

TEST(Kernels, VerticalIncrementEq4) {
    EXPECT_DOUBLE_EQ(k::vertical_increment(-35.0, 1e-8), 3.5e-7);
    EXPECT_EQ(k::vertical_increment(2.0, 1e-8), 0.0);  // moving up: no vertical flow
}

TEST(Kernels, FlowIndicesAndPaperWear) {
    const double a_s = k::lattice_area_per_sphere(0.6e-3), r = 3.25e-3, h = 20e-6, gap = r - h;
    const double area = k::effective_area(a_s, r, gap), H = 6.6e9, Hl = 0.25 * H;
    EXPECT_TRUE(k::flows_vertically(area * H * (1 + 1e-12), area, H));
    EXPECT_FALSE(k::flows_vertically(area * H, area, H));  // strictly greater (Eq. 7)
    EXPECT_TRUE(k::flows_laterally(area * Hl * (1 + 1e-12), area, Hl));
    EXPECT_FALSE(k::flows_laterally(-area * H, area, Hl));  // force against the motion

    // vertical only
    auto w = k::paper_wear<true>(area * H * 1.01, 0.0, gap, r, a_s, H, Hl, 3.5e-7, 2e-7);
    EXPECT_TRUE(w.vertical);
    EXPECT_FALSE(w.lateral);
    EXPECT_DOUBLE_EQ(w.dz_normal, 3.5e-7);
    EXPECT_EQ(w.dz_scratch, 0.0);
    // both (Eq. 9: the displacements add)
    w = k::paper_wear<true>(area * H * 1.01, area * Hl * 1.01, gap, r, a_s, H, Hl, 3.5e-7, 2e-7);
    EXPECT_TRUE(w.lateral);
    EXPECT_DOUBLE_EQ(w.dz_scratch, k::lateral_increment(r, k::indentation_depth(r, gap), gap, 2e-7));
    // without the lateral rule compiled in
    w = k::paper_wear<false>(0.0, area * H, gap, r, a_s, H, Hl, 3.5e-7, 2e-7);
    EXPECT_FALSE(w.lateral);
    EXPECT_EQ(w.dz_scratch, 0.0);
}

TEST(Kernels, BalanceError) {
    EXPECT_DOUBLE_EQ(k::balance_error(99.0, 100.0, 0.0), 0.01);
    EXPECT_DOUBLE_EQ(k::balance_error(101.0, 100.0, 0.0, 1.0), 0.0);
    EXPECT_DOUBLE_EQ(k::balance_error(190.0, 0.0, 200.0), 0.05);
}

}  // namespace

namespace {

// The return map moves a flowing sphere exactly as far as brings its force back to the cap:
// recompute the force at the new position and compare (Newton to 1e-15 in s).
TEST(Kernels, ReturnMapBringsTheForceBackToTheCap) {
    const double r = 3.25e-3, a_s = k::lattice_area_per_sphere(0.6e-3), H = 6.6e9, Hl = 0.25 * H;
    const auto hertz = k::HertzNormal::from(k::effective_modulus(kE, kNu, kE, kNu),
                                            k::effective_radius(3e-3, kRs));
    // a sphere under and slightly behind the particle, overlap 120 um
    const double dx = 0.4e-3, dy = 0.1e-3;
    const double dz = std::sqrt((r - 120e-6) * (r - 120e-6) - dx * dx - dy * dy);
    const double dist = std::sqrt(dx * dx + dy * dy + dz * dz), delta = r - dist;
    const double fn = hertz.force(delta);
    const double tx = -30.0, ty = 0.0, tz = 5.0;  // a tangential force, held during the move
    const double fx = fn * dx / dist + tx, fy = fn * dy / dist + ty, fz = fn * dz / dist + tz;
    ASSERT_GT(fz, k::effective_area(a_s, r, dz) * H);  // it flows vertically
    const auto w = k::return_map_wear(dx, dy, dz, fx, fy, fz, r, hertz, a_s, H, Hl, 0, 0);
    ASSERT_TRUE(w.vertical);
    const double z = dz + w.dz_normal;
    const double d2 = std::sqrt(dx * dx + dy * dy + z * z);
    const double fz_after = hertz.force(r - d2) * z / d2 + tz;
    EXPECT_NEAR(fz_after, k::effective_area(a_s, r, z) * H, 1e-9 * fz_after);
    // its work is the strain energy released plus the held tangential part times the move
    EXPECT_NEAR(w.work, hertz.strain_energy(delta) - hertz.strain_energy(r - d2) + tz * w.dz_normal,
                1e-12 * w.work);
    EXPECT_EQ(w.dz_scratch, 0.0);  // no horizontal motion: no lateral flow
    // a sphere below its cap does not move
    const auto none = k::return_map_wear(dx, dy, dz, 0.1 * fx, 0.1 * fy, 0.1 * fz, r, hertz,
                                         a_s, H, Hl, 0, 0);
    EXPECT_FALSE(none.vertical);
    EXPECT_EQ(none.dz_normal + none.dz_scratch, 0.0);
}

}  // namespace
