// Masked kernels: the per-contact laws of batch.hpp evaluated over all candidate spheres near
// the particle (a neighbour list's working set, engine/src/lattice/neighbour_list.hpp), with the
// contact test in the same loop. The loops take one register of candidates at a time as one
// vector value (simd.hpp DNative: 8 with AVX-512, 4 with AVX, 2 with SSE2); lanes that are not
// in contact compute a throw-away value that a select replaces with zero, so there are no
// gathers and every array is read and written at the loop index. The per-contact arithmetic
// is the one function of batch.hpp and wear.hpp (contact_terms, a flow rule's increment), so
// per contact a masked loop gives the batched loop's numbers bit for bit; only the sums over
// contacts (below) are ordered differently. The step's sums are formed in the same loops, so
// what is only summed (torques, energies, dF_n/d(delta), the work of the moves) is never stored.
#pragma once

#include <cstdint>
#include <type_traits>

#include "wearsim/kernels/batch.hpp"
#include "wearsim/kernels/simd.hpp"

namespace wearsim::kernels {

// Sums over the candidates are formed in kWidth lanes (candidate k goes to lane k mod 8: one
// vector accumulator per sum), which are then added in a fixed tree: a few vector adds instead
// of a chain of dependent scalar adds, which would cost about 4 cycles per candidate and sum.
// The order is fixed by this code, not by the instruction set (an SSE build does the same
// additions two lanes at a time), so the results are the same on every machine; they differ
// from the in-order sums of the reference loop by rounding only (tests/test_step_loops). Eight
// lanes as one vector type were faster than arrays the compiler vectorises and than 4 or 2
// lanes (docs/performance.md, "Alternatives measured and not adopted").
// Working sets are padded to a multiple of kPad (one block of kWidth lanes, a whole number of
// registers on every instruction set) with candidates that are never in contact.
inline constexpr std::int32_t kPad = kWidth;
static_assert(kWidth % lanes<DNative> == 0);
constexpr std::int32_t padded_size(std::int32_t n) { return (n + kPad - 1) / kPad * kPad; }

namespace detail {
static_assert(kWidth == 8);
// One level of the tree for two vectors at once: the even lanes of (a, b) plus the odd lanes,
// [a0+a1, a2+a3, a4+a5, a6+a7, b0+b1, b2+b3, b4+b5, b6+b7].
// (__builtin_shufflevector, constant lanes: GCC 12 and clang both have it.)
inline D8 pair_sums(D8 a, D8 b) {
    return __builtin_shufflevector(a, b, 0, 2, 4, 6, 8, 10, 12, 14) +
           __builtin_shufflevector(a, b, 1, 3, 5, 7, 9, 11, 13, 15);
}
// The trees of eight accumulators at once: lane j is ((v0 + v1) + (v2 + v3)) + ((v4 + v5) +
// (v6 + v7)) of accumulator v_j, the same additions in the same grouping as a scalar tree: three levels of pair_sums, 7 adds and 14 shuffles instead
// of 56 adds and the lane extractions of eight scalar trees (13 % of a Fig. 5 step).
inline D8 tree_sums(D8 v0, D8 v1, D8 v2, D8 v3, D8 v4, D8 v5, D8 v6, D8 v7) {
    return pair_sums(pair_sums(pair_sums(v0, v1), pair_sums(v2, v3)),
                     pair_sums(pair_sums(v4, v5), pair_sums(v6, v7)));
}
}  // namespace detail

// Candidate spheres of one step and what the step computes for them (views, length n). The
// spring (xi, kt) is updated where there is a contact and cleared where there is none (a
// contact that opened loses its spring, docs/model.md section 2); the outputs are 0 off contact.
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
    double *fx, *fy, *fz;             // out: contact force on the particle [N]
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

// What a contact loop counts and sums over its candidates: contacts, contacts with a sphere on
// the patch edge, and the sums of the contacts' terms (0 where the template leaves them out).
struct ContactSums {
    std::int64_t contacts = 0, on_edge = 0;
    double fx = 0, fy = 0, fz = 0;  // force on the particle [N]
    double tx = 0, ty = 0, tz = 0;  // torque on the particle [N m]
    double stiffness = 0;           // sum of dF_n/d(delta) [N/m]
    double strain_normal = 0, strain_tangential = 0, slip_work = 0, stiffness_work = 0,
           lever_work = 0;          // [J]
    // Largest (x_p - x_i)^2 + (y_p - y_i)^2 over the contacts [m^2]: the contact patch's
    // extent (the resolution measures, engine/src/protocols/impact_run.hpp); a max, so order-free.
    double patch_radius2 = 0;
};

namespace detail {
// Candidates in blocks of kWidth, each block as kWidth / lanes<V> vector values of the build's
// register width (V = DNative, simd.hpp), so that a branch can skip work no lane of a vector
// needs (the Coulomb cap, the lateral flow rule); n is a multiple of kPad.
template <class Energy, class Spin, class Normal, class Tangential>
WEARSIM_INLINE_LOOP ContactSums masked_contact_loop(
    std::int32_t n, const double* WEARSIM_RESTRICT x, const double* WEARSIM_RESTRICT y,
    const double* WEARSIM_RESTRICT z, double* WEARSIM_RESTRICT svz,
    double* WEARSIM_RESTRICT xi_x, double* WEARSIM_RESTRICT xi_y, double* WEARSIM_RESTRICT xi_z,
    double* WEARSIM_RESTRICT kt, const double* WEARSIM_RESTRICT on_edge,
    double* WEARSIM_RESTRICT contact, double* WEARSIM_RESTRICT gap, double* WEARSIM_RESTRICT fx,
    double* WEARSIM_RESTRICT fy, double* WEARSIM_RESTRICT fz, const Normal normal,
    const Tangential tangential, const ParticleKinematics p, const double px, const double py,
    const double pz, const double dt) {
    using V = DNative;
    using M = MaskOf<V>;
    constexpr int W = lanes<V>;
    const double reach2 = p.reach * p.reach;
    const V zero = splat<V>(0.0), one = splat<V>(1.0);
    std::int64_t contacts = 0, edge = 0;
    // the sums: force, torque, stiffness, energies
    LaneSum<V> s_fx, s_fy, s_fz, s_tx, s_ty, s_tz, s_kn, s_en, s_et, s_slip, s_stiff, s_lever;
    V patch2 = zero;  // the largest horizontal distance^2 of a contact
    for (std::int32_t b = 0; b < n; b += kWidth) {
        for (int h = 0; h < LaneSum<V>::kParts; ++h) {
            const std::int32_t k = b + h * W;
            // the contact test of find_contacts (surface.hpp), in the same arithmetic
            const V dx = px - load<V>(x + k), dy = py - load<V>(y + k), dz = pz - load<V>(z + k);
            const V rho2 = dx * dx + dy * dy;
            const M in = rho2 + dz * dz < reach2;
            patch2 = vmax(patch2, select(in, rho2, zero));
            const V vz = load<V>(svz + k);
            V sx = load<V>(xi_x + k), sy = load<V>(xi_y + k), sz = load<V>(xi_z + k),
              sk = load<V>(kt + k);
            const BasicContactTerms<V> t =
                contact_terms(dx, dy, dz, vz, sx, sy, sz, sk, normal, tangential, p, dt, Spin{});
            store(contact + k, select(in, one, zero));
            contacts += count(in);
            edge += count(mask_and(in, load<V>(on_edge + k) != 0.0));
            store(svz + k, select(in, vz, zero));  // a sphere out of contact does not flow
            store(gap + k, dz);
            const V f_x = select(in, t.fx, zero), f_y = select(in, t.fy, zero),
                    f_z = select(in, t.fz, zero);
            store(fx + k, f_x);
            store(fy + k, f_y);
            store(fz + k, f_z);
            s_fx.add(h, f_x);
            s_fy.add(h, f_y);
            s_fz.add(h, f_z);
            s_kn.add(h, select(in, t.normal_stiffness, zero));
            if constexpr (Tangential::has_force) {
                store(xi_x + k, select(in, sx, zero));
                store(xi_y + k, select(in, sy, zero));
                store(xi_z + k, select(in, sz, zero));
                store(kt + k, select(in, sk, zero));
                if constexpr (Spin::value) {
                    s_tx.add(h, select(in, t.tx, zero));
                    s_ty.add(h, select(in, t.ty, zero));
                    s_tz.add(h, select(in, t.tz, zero));
                }
            }
            if constexpr (Energy::value) {
                s_en.add(h, select(in, t.strain_normal, zero));
                if constexpr (Tangential::has_force) {
                    s_et.add(h, select(in, t.strain_tangential, zero));
                    s_slip.add(h, select(in, t.slip_work, zero));
                    s_stiff.add(h, select(in, t.stiffness_work, zero));
                    if constexpr (Spin::value) s_lever.add(h, select(in, t.lever_work, zero));
                }
            }
        }
    }
    const D8 none = splat<D8>(0.0);
    const D8 a = tree_sums(s_fx.whole(), s_fy.whole(), s_fz.whole(), s_tx.whole(), s_ty.whole(),
                           s_tz.whole(), s_kn.whole(), s_en.whole());
    const D8 c = tree_sums(s_et.whole(), s_slip.whole(), s_stiff.whole(), s_lever.whole(), none,
                           none, none, none);
    return {contacts, edge, a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], c[0], c[1], c[2], c[3],
            lane_max(patch2)};
}
}  // namespace detail

// Contact test and contact law (batch.hpp contact_terms) for the n candidates of `b`, with the
// particle centre at (px, py, pz). Without a tangential force the spring is not written; the
// sums the template leaves out (torques without a tangential force or with NoSpin, energies
// with DropEnergy) are 0.
template <class Energy, class Spin, class Normal, class Tangential>
WEARSIM_INLINE_LOOP ContactSums masked_contact_forces(const CandidateBatch& b, std::int32_t n,
                                         const Normal& normal, const Tangential& tangential,
                                         const ParticleKinematics& p, double px, double py,
                                         double pz, double dt) {
    return detail::masked_contact_loop<Energy, Spin>(
        n, b.x, b.y, b.z, b.vz, b.xi_x, b.xi_y, b.xi_z, b.kt, b.on_edge, b.contact, b.gap, b.fx,
        b.fy, b.fz, normal, tangential, p, px, py, pz, dt);
}

// Whether a flow loop also sums the load-bearing areas (chosen at compile time, once per run):
// indentation and scratch report them, impacts do not and leave them out (a division per
// candidate).
struct WithAreas {
    static constexpr bool value = true;
};
struct NoAreas {
    static constexpr bool value = false;
};

// A flow rule (wear.hpp: PaperFlow, Eqs. 4-9, or ReturnMapFlow) for the candidates of a step:
// as flow_increments (batch.hpp) where contact[k] = 1, and dz = 0, flags unchanged off contact;
// the spheres' accumulated wear is updated, the flowing contacts counted and the moves summed
// in the same loop, and with WithAreas the areas a_i (Eq. A.1) of the contacts too, as the
// reference driver sums them (engine/src/step/reference_driver.hpp, step 5).
struct FlowSums {
    std::int64_t vertical = 0, lateral = 0;  // contacts with iV, iL
    double dz_normal = 0, dz_scratch = 0;    // sums of dz iV, dz_x iL [m]
    double work = 0;                         // sum of F_z,i (dz iV + dz_x iL) [J]
};
// ... and with WithAreas [m^2]: A_V,LB = sum a_i iV (Eq. 19), A_L,LB = sum a_i iL (Eq. 20) and
// A_z = sum a_i over the contacts. (A type of its own, so that NoAreas is the loop it was.)
struct FlowAreaSums : FlowSums {
    double area_vertical = 0, area_lateral = 0, area_contact = 0;
};
template <class Areas>
using FlowSumsOf = std::conditional_t<Areas::value, FlowAreaSums, FlowSums>;
namespace detail {
// The area lane sums of a flow loop, nothing with NoAreas.
template <class V, bool>
struct AreaLaneSums {
    LaneSum<V> vertical, lateral, contact;
};
template <class V>
struct AreaLaneSums<V, false> {};

template <bool Lateral, class Areas, class Flow, class Normal>
WEARSIM_INLINE_LOOP FlowSumsOf<Areas> masked_flow_loop(std::int32_t n, const double* WEARSIM_RESTRICT x,
                                 const double* WEARSIM_RESTRICT y,
                                 const double* WEARSIM_RESTRICT contact,
                                 const double* WEARSIM_RESTRICT fx,
                                 const double* WEARSIM_RESTRICT fy,
                                 const double* WEARSIM_RESTRICT fz,
                                 const double* WEARSIM_RESTRICT gap,
                                 double* WEARSIM_RESTRICT dzn, double* WEARSIM_RESTRICT dzs,
                                 double* WEARSIM_RESTRICT iv, double* WEARSIM_RESTRICT il,
                                 double* WEARSIM_RESTRICT wear_n,
                                 double* WEARSIM_RESTRICT wear_s, const WearStep s,
                                 const Flow flow, const Normal normal, const double px,
                                 const double py) {
    using V = DNative;
    using M = MaskOf<V>;
    constexpr int W = lanes<V>;
    const V zero = splat<V>(0.0), one = splat<V>(1.0);
    std::int64_t vertical = 0, lateral = 0;
    LaneSum<V> s_n, s_s, s_work;
    [[maybe_unused]] AreaLaneSums<V, Areas::value> s_a;
    for (std::int32_t b = 0; b < n; b += kWidth) {
        for (int h = 0; h < LaneSum<V>::kParts; ++h) {
            const std::int32_t k = b + h * W;
            const M in = load<V>(contact + k) != 0.0;
            // x_p - x_i as the contact loop formed it (a rule that does not read it, like the
            // paper's, costs nothing: the loads are dead code)
            const FlowInput<V> c{px - load<V>(x + k), py - load<V>(y + k), load<V>(gap + k),
                                 load<V>(fx + k),     load<V>(fy + k),     load<V>(fz + k)};
            const BasicFlowIncrement<V> w = flow.template increment<Lateral>(c, in, s, normal);
            const V dn = select(in, w.dz_normal, zero), ds = select(in, w.dz_scratch, zero);
            store(dzn + k, dn);
            store(dzs + k, ds);
            store(iv + k, select(in, select(w.vertical, one, zero), load<V>(iv + k)));
            store(il + k, select(in, select(w.lateral, one, zero), load<V>(il + k)));
            store(wear_n + k, load<V>(wear_n + k) + dn);
            store(wear_s + k, load<V>(wear_s + k) + ds);
            s_n.add(h, dn);
            s_s.add(h, ds);
            s_work.add(h, select(in, w.work, zero));  // F_z,i dz (Eqs. 21, 22)
            vertical += count(mask_and(in, w.vertical));
            lateral += count(mask_and(in, w.lateral));
            if constexpr (Areas::value) {
                // a_i = a_s r / gap (Eq. A.1), the reference loop's arithmetic; a lane out of
                // contact divides by its throw-away gap and is replaced by 0
                const V area = select(in, effective_area(s.area_per_sphere, s.reach,
                                                         load<V>(gap + k)), zero);
                s_a.contact.add(h, area);
                s_a.vertical.add(h, select(mask_and(in, w.vertical), area, zero));
                s_a.lateral.add(h, select(mask_and(in, w.lateral), area, zero));
            }
        }
    }
    const D8 none = splat<D8>(0.0);
    if constexpr (Areas::value) {
        const D8 t = tree_sums(s_n.whole(), s_s.whole(), s_work.whole(), s_a.vertical.whole(),
                               s_a.lateral.whole(), s_a.contact.whole(), none, none);
        return {{vertical, lateral, t[0], t[1], t[2]}, t[3], t[4], t[5]};
    } else {
        const D8 t =
            tree_sums(s_n.whole(), s_s.whole(), s_work.whole(), none, none, none, none, none);
        return {vertical, lateral, t[0], t[1], t[2]};
    }
}
}  // namespace detail

// Per-candidate wear outputs (views, length n); x, y, fx, fy, fz, gap and contact as the
// contact loop left them.
struct CandidateWear {
    const double *x, *y;  // sphere centres [m]
    const double* contact;
    const double *fx, *fy, *fz, *gap;
    double *dz_normal, *dz_scratch;  // out: dz iV, dz_x iL [m], 0 off contact
    double *vertical, *lateral;      // out where in contact: iV, iL (1.0 or 0.0)
    double *wear_normal, *wear_scratch;  // in/out: the spheres' accumulated dz iV, dz_x iL
};

// The particle centre is at (px, py) (for rules that need x_p - x_i). Areas: WithAreas or
// NoAreas (the default).
template <bool Lateral, class Areas = NoAreas, class Flow, class Normal>
WEARSIM_INLINE_LOOP FlowSumsOf<Areas> masked_flow(const CandidateWear& b, std::int32_t n, const WearStep& s,
                            const Flow& flow, const Normal& normal, double px, double py) {
    return detail::masked_flow_loop<Lateral, Areas>(
        n, b.x, b.y, b.contact, b.fx, b.fy, b.fz, b.gap, b.dz_normal, b.dz_scratch, b.vertical,
        b.lateral, b.wear_normal, b.wear_scratch, s, flow, normal, px, py);
}

// ---- clumps (docs/model.md section 8) --------------------------------------------------------
// A clump of K spheres runs masked_contact_forces once per clump sphere k over one working set
// (its centre x_k, reach r_k = R_k + r_s, its own springs xi_ki), and the wear rule of section 8
// per surface sphere i: F_z,i and F_x,i from the total force of all clump spheres on i, the
// rest (r, h_i and a_i from the gap, V_z, e, dx) from k*, the clump sphere of largest overlap
// delta_ki on i, ties the lowest k. masked_clump_fold folds pass k into those, masked_clump_share
// marks the spheres whose k* is k, for the flow pass with k's WearStep (masked_flow).

// Pass k's outputs (CandidateBatch: contact, gap, force) and the fold over the passes so far.
struct ClumpFold {
    const double *x, *y, *z;                // in: sphere centres [m]
    const double *contact, *gap;            // in: pass k's contact flags and z_k - z_i [m]
    const double *fx, *fy, *fz;             // in: pass k's force on the clump [N], 0 off contact
    double* any;                            // in/out: 1.0 if a clump sphere so far touches i
    double *fx_sum, *fy_sum, *fz_sum;       // in/out: sum over those of F_ki [N]
    double *k_star, *overlap, *gap_star;    // in/out: k*, delta_k*i [m], z_k* - z_i [m]
};

namespace detail {
inline void masked_clump_fold_loop(
    std::int32_t n, const double* WEARSIM_RESTRICT x, const double* WEARSIM_RESTRICT y,
    const double* WEARSIM_RESTRICT z, const double* WEARSIM_RESTRICT contact,
    const double* WEARSIM_RESTRICT gap, const double* WEARSIM_RESTRICT fx,
    const double* WEARSIM_RESTRICT fy, const double* WEARSIM_RESTRICT fz,
    double* WEARSIM_RESTRICT any, double* WEARSIM_RESTRICT sx, double* WEARSIM_RESTRICT sy,
    double* WEARSIM_RESTRICT sz, double* WEARSIM_RESTRICT k_star,
    double* WEARSIM_RESTRICT overlap, double* WEARSIM_RESTRICT gap_star, const int k,
    const bool first, const double reach, const double px, const double py, const double pz) {
    using V = DNative;
    using M = MaskOf<V>;
    constexpr int W = lanes<V>;
    const V zero = splat<V>(0.0), one = splat<V>(1.0), kv = splat<V>(static_cast<double>(k));
    for (std::int32_t j = 0; j < n; j += W) {
        const M in = load<V>(contact + j) != 0.0;
        // delta_ki = r_k - |x_k - x_i|, in the contact law's arithmetic (batch.hpp contact_terms)
        const V dx = px - load<V>(x + j), dy = py - load<V>(y + j), dz = pz - load<V>(z + j);
        const V delta = reach - vsqrt(dx * dx + dy * dy + dz * dz);
        const V before = first ? zero : load<V>(any + j);
        // k* so far: replaced only by a strictly larger overlap (ties keep the lower k)
        const M better = mask_and(in, (before == 0.0) | (delta > load<V>(overlap + j)));
        store(k_star + j, select(better, kv, first ? zero : load<V>(k_star + j)));
        store(overlap + j, select(better, delta, first ? zero : load<V>(overlap + j)));
        store(gap_star + j, select(better, load<V>(gap + j), first ? zero : load<V>(gap_star + j)));
        store(any + j, select(in, one, before));
        // F_i = 0 + F_0i + F_1i + ... in k order, as the reference loop sums it (a pass out of
        // contact adds +0.0, which changes no sum: the sum is never -0.0)
        store(sx + j, (first ? zero : load<V>(sx + j)) + load<V>(fx + j));
        store(sy + j, (first ? zero : load<V>(sy + j)) + load<V>(fy + j));
        store(sz + j, (first ? zero : load<V>(sz + j)) + load<V>(fz + j));
    }
}

inline bool masked_any_within_loop(std::int32_t n, const double* WEARSIM_RESTRICT x,
                                   const double* WEARSIM_RESTRICT y,
                                   const double* WEARSIM_RESTRICT z, const double reach,
                                   const double px, const double py, const double pz) {
    using V = DNative;
    using M = MaskOf<V>;
    constexpr int W = lanes<V>;
    const double reach2 = reach * reach;
    for (std::int32_t j = 0; j < n; j += W) {
        const V dx = px - load<V>(x + j), dy = py - load<V>(y + j), dz = pz - load<V>(z + j);
        const M in = dx * dx + dy * dy + dz * dz < reach2;
        if (any(in)) return true;
    }
    return false;
}

inline std::int64_t masked_clump_share_loop(std::int32_t n, const double* WEARSIM_RESTRICT any,
                                            const double* WEARSIM_RESTRICT k_star,
                                            double* WEARSIM_RESTRICT share, const int k) {
    using V = DNative;
    using M = MaskOf<V>;
    constexpr int W = lanes<V>;
    const V zero = splat<V>(0.0), one = splat<V>(1.0), kv = splat<V>(static_cast<double>(k));
    std::int64_t spheres = 0;
    for (std::int32_t j = 0; j < n; j += W) {
        const M mine = mask_and(load<V>(any + j) != 0.0, load<V>(k_star + j) == kv);
        store(share + j, select(mine, one, zero));
        spheres += count(mine);
    }
    return spheres;
}
}  // namespace detail

// Folds clump sphere k's contact pass (masked_contact_forces with x_k = (px, py, pz) and reach
// r_k) into `f`; call in increasing k (a pass without contacts may be left out: its fold would
// change nothing), `first` for the first pass of the step (it starts the fold, whatever the
// columns held). n is a multiple of kPad.
inline void masked_clump_fold(const ClumpFold& f, std::int32_t n, int k, bool first, double reach,
                              double px, double py, double pz) {
    detail::masked_clump_fold_loop(n, f.x, f.y, f.z, f.contact, f.gap, f.fx, f.fy, f.fz, f.any,
                                   f.fx_sum, f.fy_sum, f.fz_sum, f.k_star, f.overlap, f.gap_star,
                                   k, first, reach, px, py, pz);
}

// True if some candidate is within `reach` of (px, py, pz): the contact test of
// masked_contact_forces in the same arithmetic, alone (a clump sphere's pass finds no contact,
// and changes nothing if it had none in the last step, where this is false).
inline bool masked_any_within(const double* x, const double* y, const double* z, std::int32_t n,
                              double reach, double px, double py, double pz) {
    return detail::masked_any_within_loop(n, x, y, z, reach, px, py, pz);
}

// share = 1.0 where a clump sphere touches i and k* = k, else 0.0 (after the last fold): the
// contact flags of clump sphere k's flow pass. Returns how many spheres that is.
inline std::int64_t masked_clump_share(std::int32_t n, const double* any, const double* k_star,
                                       double* share, int k) {
    return detail::masked_clump_share_loop(n, any, k_star, share, k);
}

}  // namespace wearsim::kernels
