// Masked kernels: the per-contact laws of batch.hpp evaluated over all candidate spheres near
// the particle (a neighbour list's working set, engine/src/neighbour_list.hpp), with the
// contact test in the same loop. Lanes that are not in contact compute a throw-away value that
// a select replaces with zero, so the loop has no branches and no gathers: every array is read
// and written at the loop index. The per-contact arithmetic is the one function of batch.hpp
// (contact_terms, paper_wear), so per contact a masked loop gives the batched loop's numbers
// bit for bit; only the sums over contacts (lane_sums, below) are ordered differently.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "wearsim/kernels/batch.hpp"

namespace wearsim::kernels {

// Sums over the candidates are formed as kLanes partial sums (candidate k goes to lane
// k mod kLanes), which are then added in a fixed tree: a few vector adds instead of a chain of
// dependent scalar adds, which would cost about 4 cycles per candidate and sum. The order is
// fixed by this code, not by the instruction set (an SSE build does the same additions two
// lanes at a time), so the results are the same on every machine; they differ from the
// in-order sums of the reference loop by rounding only (tests/test_step_loops). Measured per
// step (Fig. 5 / Fig. 4, bench_impact): 8 lanes as a vector type 140-155 ns / 1.0-1.1 us; as
// arrays the compiler vectorises, 8 lanes 170 ns / 1.3 us, 4 lanes 153-165 ns / 1.2-1.4 us,
// 2 lanes 160 ns / 1.23 us; 4 lanes as a vector type 180 ns / 1.17 us.
inline constexpr std::int32_t kLanes = 8;
// Working sets are padded to a multiple of kPad (an AVX-512 vector of doubles, and of kLanes)
// with candidates that are never in contact.
inline constexpr std::int32_t kPad = 8;
static_assert(kPad % kLanes == 0);
constexpr std::int32_t padded_size(std::int32_t n) { return (n + kPad - 1) / kPad * kPad; }

namespace detail {
// kLanes doubles as one value: GCC's vector extension, lowered to whatever the instruction set
// has (one AVX add, or two SSE adds), with the same lane-wise arithmetic either way.
typedef double Lanes __attribute__((vector_size(kLanes * sizeof(double))));
inline Lanes load_lanes(const double* p) {
    Lanes v;
    __builtin_memcpy(&v, p, sizeof v);  // unaligned load
    return v;
}
inline double tree_sum(Lanes v) {
    static_assert(kLanes == 8);
    return ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]));
}
template <std::size_t... J, class... P>
[[gnu::always_inline]] inline std::array<double, sizeof...(P)> lane_sums(
    std::index_sequence<J...>, std::int32_t np, const P* WEARSIM_RESTRICT... arrays) {
    Lanes acc[sizeof...(P)] = {};
    for (std::int32_t b = 0; b < np; b += kLanes) ((acc[J] += load_lanes(arrays + b)), ...);
    return {tree_sum(acc[J])...};
}
}  // namespace detail

// {sum_k a[k] for each array a} over the np = padded_size(n) entries, in lanes as above.
template <class... P>
[[gnu::always_inline]] inline std::array<double, sizeof...(P)> lane_sums(std::int32_t np,
                                                                         const P*... arrays) {
    return detail::lane_sums(std::index_sequence_for<P...>{}, np, arrays...);
}

// Candidate spheres of one step and what the step computes for them (views, length n). The
// spring (xi, kt) is updated where there is a contact and cleared where there is none (a
// contact that opened loses its spring, MODEL.md section 2); the outputs are 0 off contact.
struct CandidateBatch {
    const double *x, *y, *z;  // in: sphere centres [m]
    double* vz;  // in/out: sphere wear velocity of this step [m/s], cleared off contact
    double *xi_x, *xi_y, *xi_z, *kt;  // in/out: tangential spring
    const double* on_edge;            // in: 1.0 for a sphere on the patch boundary
    // out: 1.0 if |x_p - x_i| < R_p + r_s, else 0.0. Flags are doubles so that every array of
    // the loop has the same width: with a byte array GCC vectorises 64 candidates at a time and
    // runs the few candidates of an impact in the scalar remainder.
    double* contact;
    double* gap;                      // out: z_p - z_i [m]
    double *fx, *fy, *fz, *tx, *ty, *tz;  // out: force and torque on the particle
    double *strain_normal, *strain_tangential, *slip_work, *stiffness_work;  // out [J]
    double *normal_stiffness, *lever_work;  // out [N/m], [J]
};

// Which outputs a loop computes (chosen at compile time, once per run): the energy terms are
// left out when the run keeps no energy bookkeeping; dF_n/d(delta), which the stability guard
// needs, always is.
struct KeepEnergy {
    static constexpr bool value = true;
};
struct DropEnergy {
    static constexpr bool value = false;
};

// What a contact loop counts: contacts, and contacts with a sphere on the patch edge (integer
// reductions, vectorised in any order; 64-bit so that every lane of the loop has one width).
struct ContactCounts {
    std::int64_t contacts = 0, on_edge = 0;
};

namespace detail {
// Eight candidates at a time as one vector value (simd.hpp), so that a branch can skip work no
// lane of the vector needs (the Coulomb cap, the lateral flow rule); n is a multiple of kPad.
static_assert(kPad % kWidth == 0);
template <class Energy, class Normal, class Tangential>
inline ContactCounts masked_contact_loop(
    std::int32_t n, const double* WEARSIM_RESTRICT x, const double* WEARSIM_RESTRICT y,
    const double* WEARSIM_RESTRICT z, double* WEARSIM_RESTRICT svz,
    double* WEARSIM_RESTRICT xi_x, double* WEARSIM_RESTRICT xi_y, double* WEARSIM_RESTRICT xi_z,
    double* WEARSIM_RESTRICT kt, const double* WEARSIM_RESTRICT on_edge,
    double* WEARSIM_RESTRICT contact, double* WEARSIM_RESTRICT gap, double* WEARSIM_RESTRICT fx, double* WEARSIM_RESTRICT fy,
    double* WEARSIM_RESTRICT fz, double* WEARSIM_RESTRICT tx, double* WEARSIM_RESTRICT ty,
    double* WEARSIM_RESTRICT tz, double* WEARSIM_RESTRICT e_n, double* WEARSIM_RESTRICT e_t,
    double* WEARSIM_RESTRICT slip, double* WEARSIM_RESTRICT stiff,
    double* WEARSIM_RESTRICT kn, double* WEARSIM_RESTRICT lever, const Normal normal,
    const Tangential tangential, const ParticleKinematics p, const double px, const double py,
    const double pz, const double dt) {
    const double reach2 = p.reach * p.reach;
    const D8 zero = splat<D8>(0.0), one = splat<D8>(1.0);
    std::int64_t contacts = 0, edge = 0;
    for (std::int32_t k = 0; k < n; k += kWidth) {
        // the contact test of find_contacts (surface.hpp), in the same arithmetic
        const D8 dx = px - load(x + k), dy = py - load(y + k), dz = pz - load(z + k);
        const M8 in = dx * dx + dy * dy + dz * dz < reach2;
        const D8 vz = load(svz + k);
        D8 sx = load(xi_x + k), sy = load(xi_y + k), sz = load(xi_z + k), sk = load(kt + k);
        const BasicContactTerms<D8> t =
            contact_terms(dx, dy, dz, vz, sx, sy, sz, sk, normal, tangential, p, dt);
        store(contact + k, select(in, one, zero));
        contacts += count(in);
        edge += count(mask_and(in, load(on_edge + k) != 0.0));
        store(svz + k, select(in, vz, zero));  // a sphere out of contact does not flow
        store(gap + k, dz);
        store(fx + k, select(in, t.fx, zero));
        store(fy + k, select(in, t.fy, zero));
        store(fz + k, select(in, t.fz, zero));
        store(kn + k, select(in, t.normal_stiffness, zero));
        if constexpr (Tangential::has_force) {
            store(xi_x + k, select(in, sx, zero));
            store(xi_y + k, select(in, sy, zero));
            store(xi_z + k, select(in, sz, zero));
            store(kt + k, select(in, sk, zero));
            store(tx + k, select(in, t.tx, zero));
            store(ty + k, select(in, t.ty, zero));
            store(tz + k, select(in, t.tz, zero));
        }
        if constexpr (Energy::value) {
            store(e_n + k, select(in, t.strain_normal, zero));
            if constexpr (Tangential::has_force) {
                store(e_t + k, select(in, t.strain_tangential, zero));
                store(slip + k, select(in, t.slip_work, zero));
                store(stiff + k, select(in, t.stiffness_work, zero));
                store(lever + k, select(in, t.lever_work, zero));
            }
        }
    }
    return {contacts, edge};
}
}  // namespace detail

// Contact test and contact law (batch.hpp contact_terms) for the n candidates of `b`, with the
// particle centre at (px, py, pz). Outputs that the template leaves out (torques and spring
// without a tangential force, energies with DropEnergy) are not written.
template <class Energy, class Normal, class Tangential>
inline ContactCounts masked_contact_forces(const CandidateBatch& b, std::int32_t n,
                                           const Normal& normal, const Tangential& tangential,
                                           const ParticleKinematics& p, double px, double py,
                                           double pz, double dt) {
    return detail::masked_contact_loop<Energy>(
        n, b.x, b.y, b.z, b.vz, b.xi_x, b.xi_y, b.xi_z, b.kt, b.on_edge, b.contact, b.gap, b.fx,
        b.fy, b.fz,
        b.tx, b.ty, b.tz, b.strain_normal, b.strain_tangential, b.slip_work, b.stiffness_work,
        b.normal_stiffness, b.lever_work, normal, tangential, p, px, py, pz, dt);
}

// The paper's flow rule (Eqs. 4-9) for the candidates of a step: as paper_wear_increments
// (batch.hpp) where contact[k] = 1, and dz = 0, flags unchanged off contact; the spheres'
// accumulated wear is updated and the flowing contacts counted in the same loop.
struct FlowCounts {
    std::int64_t vertical = 0, lateral = 0;  // contacts with iV, iL
};
namespace detail {
template <bool Lateral>
inline FlowCounts masked_paper_wear_loop(std::int32_t n, const double* WEARSIM_RESTRICT contact,
                                   const double* WEARSIM_RESTRICT fx,
                                   const double* WEARSIM_RESTRICT fy,
                                   const double* WEARSIM_RESTRICT fz,
                                   const double* WEARSIM_RESTRICT gap,
                                   double* WEARSIM_RESTRICT dzn, double* WEARSIM_RESTRICT dzs,
                                   double* WEARSIM_RESTRICT iv,
                                   double* WEARSIM_RESTRICT il,
                                   double* WEARSIM_RESTRICT work,
                                   double* WEARSIM_RESTRICT wear_n,
                                   double* WEARSIM_RESTRICT wear_s, const WearStep s) {
    const D8 zero = splat<D8>(0.0), one = splat<D8>(1.0);
    std::int64_t vertical = 0, lateral = 0;
    for (std::int32_t k = 0; k < n; k += kWidth) {
        const M8 in = load(contact + k) != 0.0;
        const D8 fz_down = load(fz + k);
        const D8 fx_along = -(load(fx + k) * s.ex + load(fy + k) * s.ey);
        const BasicWearIncrement<D8> w =
            paper_wear<Lateral>(fz_down, fx_along, load(gap + k), s.reach, s.area_per_sphere,
                                s.hardness, s.shear_hardness, s.dz_vertical, s.dx);
        const D8 dn = select(in, w.dz_normal, zero), ds = select(in, w.dz_scratch, zero);
        store(dzn + k, dn);
        store(dzs + k, ds);
        store(iv + k, select(in, select(w.vertical, one, zero), load(iv + k)));
        store(il + k, select(in, select(w.lateral, one, zero), load(il + k)));
        store(work + k, select(in, fz_down * (w.dz_normal + w.dz_scratch), zero));  // F_z,i dz (Eqs. 21, 22)
        store(wear_n + k, load(wear_n + k) + dn);
        store(wear_s + k, load(wear_s + k) + ds);
        vertical += count(mask_and(in, w.vertical));
        lateral += count(mask_and(in, w.lateral));
    }
    return {vertical, lateral};
}
}  // namespace detail

// Per-candidate wear outputs (views, length n); fx, fy, fz, gap and contact as the contact
// loop left them.
struct CandidateWear {
    const double* contact;
    const double *fx, *fy, *fz, *gap;
    double *dz_normal, *dz_scratch;  // out: dz iV, dz_x iL [m], 0 off contact
    double *vertical, *lateral;      // out where in contact: iV, iL (1.0 or 0.0)
    double* dz_work;                 // out: F_z,i (dz iV + dz_x iL) [J]
    double *wear_normal, *wear_scratch;  // in/out: the spheres' accumulated dz iV, dz_x iL
};

template <bool Lateral>
inline FlowCounts masked_paper_wear(const CandidateWear& b, std::int32_t n, const WearStep& s) {
    return detail::masked_paper_wear_loop<Lateral>(n, b.contact, b.fx, b.fy, b.fz, b.gap,
                                                   b.dz_normal, b.dz_scratch, b.vertical,
                                                   b.lateral, b.dz_work, b.wear_normal,
                                                   b.wear_scratch, s);
}

}  // namespace wearsim::kernels
