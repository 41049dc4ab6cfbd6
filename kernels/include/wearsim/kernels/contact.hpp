// Contact law particle - surface sphere (docs/model.md section 2; paper Sec. 2 and Sec. 3).
//
// Pure, stateless and branch-free, and templates on the value type V (a double, or a register
// of doubles as one vector value, simd.hpp), so that the scalar reference loop and the vector
// loop of the fast path run this one source. Laid out as LAMMPS's pair granular: a normal
// sub-model (Hertz) and a tangential sub-model (Mindlin with history, or none), each a small evaluator type that the
// engine's templated step loop instantiates. No damping (the paper's choice).
#pragma once

#include <cmath>
#include <limits>

#include "wearsim/kernels/simd.hpp"

namespace wearsim::kernels {

// R* = R_p r_s / (R_p + r_s).
constexpr double effective_radius(double particle_radius, double sphere_radius) {
    return particle_radius * sphere_radius / (particle_radius + sphere_radius);
}

// E* = 1 / ((1 - nu_s^2)/E_s + (1 - nu_p^2)/E_p); E_p = +inf is a rigid particle.
// Same material on both sides gives E/(2(1 - nu^2)) (docs/model.md section 2 default).
inline double effective_modulus(double e_s, double nu_s, double e_p, double nu_p) {
    const double particle_term = std::isinf(e_p) ? 0.0 : (1.0 - nu_p * nu_p) / e_p;
    return 1.0 / ((1.0 - nu_s * nu_s) / e_s + particle_term);
}

// G = E / (2 (1 + nu)).
constexpr double shear_modulus(double e, double nu) { return e / (2.0 * (1.0 + nu)); }

// G* = 1 / ((2 - nu_s)/G_s + (2 - nu_p)/G_p); rigid particle: G_s/(2 - nu_s).
// Same material: G/(2 (2 - nu)), LAMMPS's mix_stiffnessG for one material on both types.
inline double effective_shear_modulus(double e_s, double nu_s, double e_p, double nu_p) {
    const double particle_term = std::isinf(e_p) ? 0.0 : (2.0 - nu_p) / shear_modulus(e_p, nu_p);
    return 1.0 / ((2.0 - nu_s) / shear_modulus(e_s, nu_s) + particle_term);
}

// Hertz normal force F_n = 4/3 E* sqrt(R*) delta^(3/2), no damping.
//
// A normal law provides, beside the force and its derivatives the step loops call, what the
// engine asks of it once per run (engine/src/model/material.cpp: dt = "auto", the resolution rule,
// the automatic lattice; the elastic half-space's contacts): overlap_at(F), the overlap at
// which one contact carries F; contact_time(m, V), its duration for a particle of mass m that
// hits one fixed sphere head on at V; stiffness_over_secant(delta), the tangent stiffness over
// F/delta, by which a load carried by contacts at delta stiffens them.
struct HertzNormal {
    double coeff;        // 4/3 E* sqrt(R*) [N m^-3/2]
    double e_sqrt_r;     // E* sqrt(R*), for contact_time (its rounding, not coeff's 4/3 of it)

    static HertzNormal from(double e_star, double r_star) {
        return {4.0 / 3.0 * e_star * std::sqrt(r_star), e_star * std::sqrt(r_star)};
    }
    template <class V>
    V force(V delta) const { return coeff * delta * vsqrt(delta); }
    // dF_n/d(delta) = 3/2 coeff sqrt(delta): the contact's spring constant now, which sets the
    // stable time step (engine/src/step/stepper.hpp).
    template <class V>
    V stiffness(V delta) const { return 1.5 * coeff * vsqrt(delta); }
    // integral of F_n d(delta) = 2/5 coeff delta^(5/2) = 8/15 E* sqrt(R*) delta^(5/2) (Sec. 4.4).
    template <class V>
    V strain_energy(V delta) const {
        return 0.4 * coeff * delta * delta * vsqrt(delta);
    }

    // delta(F) = (F / (4/3 E* sqrt(R*)))^(2/3).
    double overlap_at(double force) const { return std::pow(force / coeff, 2.0 / 3.0); }
    // A head-on elastic impact on one fixed sphere (docs/model.md section 6): delta_max =
    // (15 m V^2 / (16 E* sqrt(R*)))^(2/5), t_c = 2.9432 delta_max / V.
    double max_overlap(double mass, double speed) const {
        return std::pow(15.0 * mass * speed * speed / (16.0 * e_sqrt_r), 0.4);
    }
    double contact_time(double mass, double speed) const {
        return 2.9432 * max_overlap(mass, speed) / speed;
    }
    // k delta / F = 3/2 at every overlap (F ~ delta^(3/2)).
    double stiffness_over_secant(double) const { return 1.5; }
};

// Tangential force of one contact after a step, and the energy the step's slip dissipated.
template <class V>
struct BasicTangentialForce {
    V fx, fy, fz;  // F_t on the particle [N]
    V kt;          // k_t used this step [N/m] (0 where there is no spring)
    V slip_work;   // energy dissipated by Coulomb slip this step [J]
    V stiffness_work;  // energy the change of k_t put into the spring this step [J]
    V strain_energy;   // |F_t|^2 / (2 k_t) = k_t |xi|^2 / 2, held by the spring [J]
};
using TangentialForce = BasicTangentialForce<double>;

// What MindlinTangential keeps per contact from one step to the next, one X(name, A) row each
// (A: whatever the user of the list passes along): the spring xi [m] and the k_t of its last
// step [N/m]. The law's update reads and writes them, in this order.
#define WEARSIM_MINDLIN_HISTORY(X, A) X(xi_x, A) X(xi_y, A) X(xi_z, A) X(kt, A)

// The history a contact keeps: that of the registered tangential laws that keep one (Mindlin;
// NoTangential keeps none and leaves it at zero). Every store of it is generated from this
// list: the surface arrays (engine/src/lattice/surface.hpp), the reference driver's contact buffers
// and a clump's per-(k, sphere) columns (engine/src/step/stepper.hpp, reference_driver.hpp), the
// fast driver's working set and a clump's per-(k, slot) columns (neighbour_list.hpp,
// step_driver.hpp), the saved state (state.cpp) and the contact batches below (batch.hpp,
// masked.hpp). A law that keeps more adds its rows to its list and uses them in its update.
#define WEARSIM_CONTACT_HISTORY(X, A) WEARSIM_MINDLIN_HISTORY(X, A)
// The rows' indices (history_xi_x, ...) and their number, kContactHistory.
#define WEARSIM_HISTORY_ROW_INDEX(name, A) history_##name,
enum HistoryRow : int { WEARSIM_CONTACT_HISTORY(WEARSIM_HISTORY_ROW_INDEX, _) kContactHistory };
#undef WEARSIM_HISTORY_ROW_INDEX

// Mindlin tangential spring with history and Coulomb cap: LAMMPS pair granular
// `tangential mindlin NULL 0 mu` (2021 release), no damping.
//  k_t = 8 G* a with a = sqrt(R* delta) the contact radius;
//  1. the spring xi is turned into the current tangent plane, keeping its length;
//  2. xi += v_t dt (v_t: tangential relative velocity of the contact point);
//  3. F_t = -k_t xi; if |F_t| > mu F_n then F_t is scaled to mu F_n and xi = -F_t/k_t (slip).
// Slip dissipates the mean tangential force over the step, (|F_t,old| + mu F_n)/2 with
// |F_t,old| = k_t |xi_old|, times the slip distance (|F_trial| - mu F_n)/k_t (docs/model.md
// section 5). With the trapezoidal work of the step's forces this closes the energy balance
// exactly for collinear slip: input (F_old + F_new)/2 v_t dt = slip work + spring change.
// (The spring energy lost in the reset, (|F_trial|^2 - (mu F_n)^2)/(2 k_t), would count
// k_t (v_t dt)^2/2 too much per sliding step, a first-order error in dt of the balance:
// docs/validation.md, "Energy balance".)
// Because F_t = -k_t(delta) xi with the stiffness of the current overlap, a change of k_t at
// fixed xi changes the spring energy k_t |xi|^2 / 2 with no tangential motion: the step's
// (k_t,new - k_t,old) |xi|^2 / 2 is returned as stiffness_work, so that the energy balance can
// close (docs/model.md section 5 does not list it; it is a property of this contact law, not of the
// integration, and is 0.1-1 % of the impact energy in oblique impacts).
// LAMMPS skips step 1 when |xi.n| k_t < 1e-10 mu F_n; turning such a spring changes it by
// less than a part in 1e10, so it is always turned here (keeps the loop branch-free).
struct MindlinTangential {
    static constexpr bool has_force = true;
    double stiffness_coeff;  // 8 G* sqrt(R*): k_t = stiffness_coeff sqrt(delta) [N m^-3/2]
    double friction;         // mu

    static MindlinTangential from(double g_star, double r_star, double mu) {
        return {8.0 * g_star * std::sqrt(r_star), mu};
    }

    // (nx, ny, nz) is the normal's direction, of any length, and inv_n2 = 1/|n|^2: the contact
    // loop passes x_p - x_i and 1/|x_p - x_i|^2, which are known before the square root of the
    // distance, so the rotation does not wait for it (the step's dependent chain is its cost).
    // (utx, uty, utz) = v_t dt is the step's tangential displacement of the contact point.
    // Written for few multiplications (the fast loop's throughput is bound by them, two 512-bit
    // multiplies per cycle at most): the cap scales the spring, F_t = -k_t xi after it, and
    // |F_trial|^2 = k_t^2 |xi_trial|^2. In a vector loop the slip branch is skipped when no lane
    // slips (a scalar loop computes it always, so that it stays branch-free).
    template <class V>
    BasicTangentialForce<V> update(V& xi_x, V& xi_y, V& xi_z,  // spring [m], in/out
                                   V& kt_prev,                 // k_t of last step, in/out
                                   Same<V> nx, Same<V> ny, Same<V> nz,  // normal direction
                                   Same<V> inv_n2,                      // 1 / |n|^2
                                   Same<V> utx, Same<V> uty, Same<V> utz,  // v_t dt [m]
                                   Same<V> delta, Same<V> normal_force) const {
        const V kt = stiffness_coeff * vsqrt(delta);
        // 1. rotate into the tangent plane, length preserved: xi - (xi.n) n / |n|^2
        const V xn = (xi_x * nx + xi_y * ny + xi_z * nz) * inv_n2;
        const V len2 = xi_x * xi_x + xi_y * xi_y + xi_z * xi_z;
        V px = xi_x - xn * nx, py = xi_y - xn * ny, pz = xi_z - xn * nz;
        const V plen2 = px * px + py * py + pz * pz;
        const V scale = select(plen2 > 0.0, vsqrt(len2 / plen2), splat<V>(0.0));
        // 2. accumulate the tangential displacement of the step
        px = px * scale + utx;
        py = py * scale + uty;
        pz = pz * scale + utz;
        // 3. Coulomb cap: |F_trial|^2 = k_t^2 |xi|^2 against (mu F_n)^2
        const V p2 = px * px + py * py + pz * pz;
        const V f2 = (kt * kt) * p2;
        const V fcrit = friction * normal_force;
        const auto slip = f2 > fcrit * fcrit;
        // Energy held by the spring (Sec. 4.4), |F_t|^2 / (2 k_t) = k_t |xi|^2 / 2 (F_t = -k_t
        // xi), no division; times cap^2 below if the spring is capped.
        V strain = (0.5 * kt) * p2;
        V slip_work = splat<V>(0.0);
        if (!is_vector<V> || any(slip)) {
            const V f = vsqrt(f2);
            const V cap = select(slip, fcrit / f, splat<V>(1.0));
            slip_work = select(slip, 0.5 * (vsqrt(len2) + fcrit / kt) * (f - fcrit), splat<V>(0.0));
            px *= cap;
            py *= cap;
            pz *= cap;
            strain *= cap * cap;
        }
        xi_x = px;
        xi_y = py;
        xi_z = pz;
        const V stiffness_work = 0.5 * (kt - kt_prev) * len2;
        kt_prev = kt;
        return {-kt * px, -kt * py, -kt * pz, kt, slip_work, stiffness_work, strain};
    }
};

// mu = 0: no tangential force and no spring. Selected at compile time for frictionless scenes.
struct NoTangential {
    // No tangential force, hence no torque: loops skip the particle's spin at compile time.
    static constexpr bool has_force = false;
    template <class V>
    BasicTangentialForce<V> update(V&, V&, V&, V&, V, V, V, V, V, V, V, V, V) const {
        const V z = splat<V>(0.0);
        return {z, z, z, z, z, z, z};
    }
};

}  // namespace wearsim::kernels
