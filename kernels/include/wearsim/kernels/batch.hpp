// Batched kernels: the per-contact laws of contact.hpp and wear.hpp applied over the contacts
// of one step, stored as structure-of-arrays views: the reference driver's (engine/src/
// reference_driver.hpp). Each loop body reads and writes only its own index and reduces nothing (sums
// are left to the caller), so the compiler can vectorise it where the law is branch-free (the
// contact law, the paper's flow rule; not the return map's Newton iterations); no reordering
// of floating-point operations is needed, so the results are bit-identical to a scalar loop.
#pragma once

#include <cstdint>

#include "wearsim/kernels/contact.hpp"
#include "wearsim/kernels/wear.hpp"

// The views of a batch never overlap; saying so lets the compiler vectorise without run-time
// alias checks (GCC and Clang spelling).
#define WEARSIM_RESTRICT __restrict__
// A loop over a working set inlined into its step, whatever the compiler's inlining budget:
// once several step loops instantiate the masked loops, GCC may make them out-of-line calls in
// the sphere's step, which slows the step measurably (docs/performance.md, "Inlining of the
// masked loops"). The arithmetic is the same either way (-ffp-contract=off): results unchanged
// to the bit.
#define WEARSIM_INLINE_LOOP [[gnu::always_inline]] inline
// ... and that no iteration depends on another (restrict alone is lost when GCC inlines).
#if defined(__clang__)
#define WEARSIM_INDEPENDENT_ITERATIONS _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define WEARSIM_INDEPENDENT_ITERATIONS _Pragma("GCC ivdep")
#else
#define WEARSIM_INDEPENDENT_ITERATIONS
#endif

namespace wearsim::kernels {

// Per-contact data of one step, gathered from the surface arrays (views, length n).
struct ContactBatch {
    // in: particle centre minus sphere centre [m], sphere wear velocity [m/s]
    const double *dx, *dy, *dz, *sphere_vz;
    // in/out: tangential spring and its last stiffness (scattered back by the caller)
    double *xi_x, *xi_y, *xi_z, *kt;
    // out: contact force and torque on the particle [N, N m]
    double *fx, *fy, *fz, *tx, *ty, *tz;
    // out: strain energies and the step's slip and stiffness work [J]
    double *strain_normal, *strain_tangential, *slip_work, *stiffness_work;
    // out: normal spring constant dF_n/d(delta) [N/m]
    double* normal_stiffness;
    // out: energy the torque's lever arm R_p - delta/2 puts in this step [J] (below)
    double* lever_work;
};

// The particle's state during the force computation (half-step velocities, as LAMMPS).
struct ParticleKinematics {
    double radius;      // R_p
    double reach;       // R_p + r_s: contact distance
    double v[3], w[3];  // velocity, angular velocity
};

// Everything one contact contributes in a step: force and torque on the particle, energies.
template <class V>
struct BasicContactTerms {
    V fx, fy, fz;          // F_n n + F_t on the particle [N]
    V tx, ty, tz;          // torque on the particle [N m]
    V strain_normal, strain_tangential, slip_work, stiffness_work;  // [J]
    V normal_stiffness;    // dF_n/d(delta) [N/m]
    V lever_work;          // [J] (below)
};
using ContactTerms = BasicContactTerms<double>;

// Whether the particle's spin is computed (chosen once per run: spin_stays_zero, engine/src/
// step/dispatch.hpp): NoSpin leaves out the torque, the lever work and the spin's part of the
// contact-point velocity, for a particle whose spin stays zero (a normal impact on a lattice
// sphere, where the lattice's mirror symmetry cancels every torque).
struct WithSpin {
    static constexpr bool value = true;
};
struct NoSpin {
    static constexpr bool value = false;
};

// One contact (docs/model.md section 2): n = (x_p - x_i)/|x_p - x_i|, delta = r - |x_p - x_i|,
// contact-point velocity v_p + w_p x (-R_p n) - v_i, force F_n n + F_t on the particle, torque
// (-(R_p - delta/2) n) x F_t. (dx, dy, dz) = x_p - x_i; the spring (xi, kt) is updated in
// place. Every loop of contacts (batched, scalar, or masked, a register at a time) calls this
// one function, so they agree bit for bit per contact. V: double or a vector value (simd.hpp).
// Normal: a normal law (force, stiffness, strain_energy of the overlap: HertzNormal);
// Tangential: a tangential law (update, has_force: MindlinTangential, NoTangential).
template <class Normal, class Tangential, class V, class Spin = WithSpin>
inline BasicContactTerms<V> contact_terms(V dx, V dy, V dz, V sphere_vz, V& xi_x, V& xi_y,
                                          V& xi_z, V& kt, const Normal& normal,
                                          const Tangential& tangential,
                                          const ParticleKinematics& p, double dt, Spin = {}) {
    const V d2 = dx * dx + dy * dy + dz * dz;
    const V dist = vsqrt(d2);
    // one division, as LAMMPS's pair granular (rinv = 1/r): divisions and square roots, not
    // multiplications, bound the throughput of this loop
    const V inv_dist = 1.0 / dist;
    const V nx = dx * inv_dist, ny = dy * inv_dist, nz = dz * inv_dist;
    const V delta = p.reach - dist;
    const V fn = normal.force(delta);
    BasicContactTerms<V> t;
    if constexpr (Tangential::has_force) {
        // The contact point's velocity relative to the sphere is u + w x (-R_p n) with
        // u = v_p - v_i; w x (-R_p n) = n x (R_p w) is tangential already, so the tangential
        // part is v_t = u - (u.d) d / |d|^2 + n x (R_p w), taken times dt at once (the spring
        // needs v_t dt). The particle's terms (v dt, R_p w dt) are per step, not per contact.
        const double vx_dt = p.v[0] * dt, vy_dt = p.v[1] * dt, vz_dt = p.v[2] * dt;
        const double rw_x = p.radius * p.w[0] * dt, rw_y = p.radius * p.w[1] * dt,
                     rw_z = p.radius * p.w[2] * dt;
        const V uz_dt = vz_dt - sphere_vz * dt;
        // 1/|d|^2 in parallel with the square root of the distance: the spring's rotation and
        // v_t from d do not wait for it.
        const V inv_d2 = 1.0 / d2;
        const V ud = (vx_dt * dx + vy_dt * dy + uz_dt * dz) * inv_d2;
        V utx = vx_dt - ud * dx, uty = vy_dt - ud * dy, utz = uz_dt - ud * dz;
        if constexpr (Spin::value) {
            utx += ny * rw_z - nz * rw_y;
            uty += nz * rw_x - nx * rw_z;
            utz += nx * rw_y - ny * rw_x;
        }
        const BasicTangentialForce<V> ft =
            tangential.update(xi_x, xi_y, xi_z, kt, dx, dy, dz, inv_d2, utx, uty, utz, delta, fn);
        t.fx = fn * nx + ft.fx;
        t.fy = fn * ny + ft.fy;
        t.fz = fn * nz + ft.fz;
        if constexpr (Spin::value) {
            // (-(R_p - delta/2) n) x F_t
            const V arm = -(p.radius - 0.5 * delta);
            const V cx = ny * ft.fz - nz * ft.fy, cy = nz * ft.fx - nx * ft.fz,
                    cz = nx * ft.fy - ny * ft.fx;  // n x F_t
            t.tx = arm * cx;
            t.ty = arm * cy;
            t.tz = arm * cz;
            // The contact point moves with w x (-R_p n) but the torque acts at R_p - delta/2,
            // so the spin gains (delta/2) w . (n x F_t) dt more than the contact gives up.
            const double hw_x = 0.5 * dt * p.w[0], hw_y = 0.5 * dt * p.w[1],
                         hw_z = 0.5 * dt * p.w[2];
            t.lever_work = delta * (hw_x * cx + hw_y * cy + hw_z * cz);
        } else {
            t.tx = t.ty = t.tz = t.lever_work = splat<V>(0.0);
        }
        t.strain_tangential = ft.strain_energy;
        t.slip_work = ft.slip_work;
        t.stiffness_work = ft.stiffness_work;
    } else {  // normal force only: no torque, the spin stays zero and is not needed
        (void)sphere_vz, (void)xi_x, (void)xi_y, (void)xi_z, (void)kt, (void)tangential, (void)dt;
        t.fx = fn * nx;
        t.fy = fn * ny;
        t.fz = fn * nz;
        t.tx = t.ty = t.tz = splat<V>(0.0);
        t.lever_work = t.strain_tangential = t.slip_work = t.stiffness_work = splat<V>(0.0);
    }
    t.strain_normal = normal.strain_energy(delta);
    t.normal_stiffness = normal.stiffness(delta);
    return t;
}

namespace detail {
// The loop itself, with the views as restrict-qualified parameters (GCC honours restrict only
// there) and the particle by value, so nothing in the loop can alias anything else.
template <class Normal, class Tangential>
inline void contact_forces_loop(
    std::int32_t n, const double* WEARSIM_RESTRICT dx, const double* WEARSIM_RESTRICT dy,
    const double* WEARSIM_RESTRICT dz, const double* WEARSIM_RESTRICT svz,
    double* WEARSIM_RESTRICT xi_x, double* WEARSIM_RESTRICT xi_y, double* WEARSIM_RESTRICT xi_z,
    double* WEARSIM_RESTRICT kt, double* WEARSIM_RESTRICT fx, double* WEARSIM_RESTRICT fy,
    double* WEARSIM_RESTRICT fz, double* WEARSIM_RESTRICT tx, double* WEARSIM_RESTRICT ty,
    double* WEARSIM_RESTRICT tz, double* WEARSIM_RESTRICT e_n, double* WEARSIM_RESTRICT e_t,
    double* WEARSIM_RESTRICT slip, double* WEARSIM_RESTRICT stiff,
    double* WEARSIM_RESTRICT kn, double* WEARSIM_RESTRICT lever, const Normal normal,
    const Tangential tangential, const ParticleKinematics p, const double dt) {
    WEARSIM_INDEPENDENT_ITERATIONS
    for (std::int32_t c = 0; c < n; ++c) {
        const ContactTerms t = contact_terms(dx[c], dy[c], dz[c], svz[c], xi_x[c], xi_y[c],
                                             xi_z[c], kt[c], normal, tangential, p, dt);
        fx[c] = t.fx;
        fy[c] = t.fy;
        fz[c] = t.fz;
        tx[c] = t.tx;
        ty[c] = t.ty;
        tz[c] = t.tz;
        lever[c] = t.lever_work;
        e_n[c] = t.strain_normal;
        e_t[c] = t.strain_tangential;
        slip[c] = t.slip_work;
        stiff[c] = t.stiffness_work;
        kn[c] = t.normal_stiffness;
    }
}

}  // namespace detail

// Hertz normal + tangential law for the n contacts of `b` (docs/model.md section 2):
// n_i = (x_p - x_i)/|x_p - x_i|, delta_i = r - |x_p - x_i|, contact-point velocity
// v_p + w_p x (-R_p n_i) - v_i, force F_n n_i + F_t on the particle, torque
// (-(R_p - delta_i/2) n_i) x F_t.
template <class Normal, class Tangential>
inline void contact_forces(const ContactBatch& b, std::int32_t n, const Normal& normal,
                           const Tangential& tangential, const ParticleKinematics& p, double dt) {
    detail::contact_forces_loop(n, b.dx, b.dy, b.dz, b.sphere_vz, b.xi_x, b.xi_y, b.xi_z, b.kt,
                                b.fx, b.fy, b.fz, b.tx, b.ty, b.tz, b.strain_normal,
                                b.strain_tangential, b.slip_work, b.stiffness_work,
                                b.normal_stiffness, b.lever_work, normal,
                                tangential, p, dt);
}

// Per-contact wear data of one step (views, length n).
struct WearBatch {
    const double *fx, *fy, *fz;  // in: contact force on the particle [N]
    const double *gap;           // in: z_p - z_i = r - h_i [m]
    double *dz_normal, *dz_scratch;          // out: dz iV, dz_x iL [m]
    std::uint8_t *vertical, *lateral;        // out: iV, iL
    double* dz_work;             // out: work of the force on the sphere over its move [J]
    const double *dx, *dy;       // in: x_p - x_i, y_p - y_i [m]
};

namespace detail {
template <bool Lateral, class Flow, class Normal>
inline void flow_loop(std::int32_t n, const double* WEARSIM_RESTRICT dx,
                      const double* WEARSIM_RESTRICT dy, const double* WEARSIM_RESTRICT gap,
                      const double* WEARSIM_RESTRICT fx, const double* WEARSIM_RESTRICT fy,
                      const double* WEARSIM_RESTRICT fz, double* WEARSIM_RESTRICT dzn,
                      double* WEARSIM_RESTRICT dzs, std::uint8_t* WEARSIM_RESTRICT iv,
                      std::uint8_t* WEARSIM_RESTRICT il, double* WEARSIM_RESTRICT work,
                      const WearStep s, const Flow flow, const Normal normal) {
    WEARSIM_INDEPENDENT_ITERATIONS
    for (std::int32_t c = 0; c < n; ++c) {
        const FlowInput<double> in{dx[c], dy[c], gap[c], fx[c], fy[c], fz[c]};
        const BasicFlowIncrement<double> w =
            flow.template increment<Lateral>(in, true, s, normal);
        dzn[c] = w.dz_normal;
        dzs[c] = w.dz_scratch;
        iv[c] = w.vertical;
        il[c] = w.lateral;
        work[c] = w.work;
    }
}
}  // namespace detail

// The flow rule `flow` (wear.hpp: PaperFlow, Eqs. 4-9, or ReturnMapFlow) for the n contacts of
// `b`, with the normal law `normal`.
template <bool Lateral, class Flow, class Normal>
inline void flow_increments(const WearBatch& b, std::int32_t n, const WearStep& s,
                            const Flow& flow, const Normal& normal) {
    detail::flow_loop<Lateral>(n, b.dx, b.dy, b.gap, b.fx, b.fy, b.fz, b.dz_normal,
                               b.dz_scratch, b.vertical, b.lateral, b.dz_work, s, flow, normal);
}

}  // namespace wearsim::kernels
