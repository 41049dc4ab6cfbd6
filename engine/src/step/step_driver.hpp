// The fast step driver (run.step_loop = "neighbour_list", the default of every protocol): the
// step sequence of the reference driver (engine/src/step/reference_driver.hpp), written once for
// every body, on the working set of a neighbour list (engine/src/lattice/neighbour_list.hpp) with the
// masked kernels of kernels/masked.hpp instead of a grid search, a gather and a scatter per
// step. Per contact it computes the reference driver's numbers (the same functions); its sums
// over the contacts are formed in kernels::kWidth = 8 lanes (kernels/masked.hpp), per body
// sphere, then added in k order, so whole runs agree with the reference to rounding
// (tests/test_step_loops.cpp, test_clump.cpp, test_scratch.cpp bound it), and are the same on
// every machine and instruction set, whatever list holds the spheres.
//
// StepDriver<Laws, Body, Energy, Spin, Areas>, in the manner of HOOMD's PotentialPair<Evaluator>:
//  - Laws: the scene's ContactLaws (stepper.hpp), the per-contact physics;
//  - Body: SphereBody or RigidClump (bodies.hpp), with its working set (below): the sphere's
//    one pass runs on the list's own columns; a clump's K passes run on columns of their own
//    (each clump sphere's springs, carried across rebuilds) and are folded into the list's:
//    F_i = sum_k F_ki and k* per surface sphere (docs/model.md section 8);
//  - the features a scene needs, left out at compile time (engine/src/step/dispatch.hpp chooses, once
//    per run): Energy = DropEnergy (no strain, slip, stiffness or lever energy: run.energy_balance
//    = false), Spin = NoSpin (no torque, lever work or spin velocity where the spin stays zero by
//    symmetry), Areas = NoAreas (no load-bearing area sums: impacts); and
//    Tangential = NoTangential, no spring at all (kernels/batch.hpp).
// The lateral part of the flow rule (Eqs. 5, 8) is skipped in a step where a body sphere has no
// horizontal velocity at all (it gives exactly zero there).
//
// A step:
//  1. the last step's wear (apply_list_wear);
//  2. the body's first half step; a new list when a body point may have moved a skin since the
//     build;
//  3. for each body sphere k with a pass to run: masked_contact_forces with x_k, v_k, R_k,
//     r_k = R_k + r_s and k's springs; (a clump) masked_clump_fold; the force and torque on the
//     body, sum_k [T_k + (x_k - x_c) x F_k], in k order;
//  4. the second half step;
//  5. for each k that is some sphere's k*: masked_flow over those spheres with F_i and k*'s gap,
//     reach and full-step velocity (wear_step), its sums added in k order.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "step/bodies.hpp"
#include "step/build_up.hpp"
#include "lattice/neighbour_list.hpp"
#include "step/stepper.hpp"
#include "wearsim/kernels/curved_site.hpp"
#include "wearsim/kernels/masked.hpp"

namespace wearsim::detail {

// Skin of the neighbour list: a quarter of a sphere radius. The tunnelling guard keeps a step
// below 0.1 r_s, so a list lasts at least 2.5 steps and, in the paper's impacts (a step moves
// 0.3-1 um), a few hundred; a larger skin only adds candidates that are never in contact.
constexpr double kSkinPerSphereRadius = 0.25;

// The sums of the wear still to apply in step 1 of the next step: of dz iV, dz_x iL and F_z dz.
struct PendingSums {
    double normal = 0, scratch = 0, work = 0;
};

// Step 1: the wear displacements decided at the end of the last step (Eq. 9), dz = 0 off the
// last step's contacts, and their sums (formed in step 5) with the flow rule's work of the
// moves (Eqs. 21, 22).
inline void apply_list_wear(NeighbourList& L, RunState& state, const PendingSums& pending,
                            double dt) {
    for (std::int32_t k = 0; k < L.np; ++k) {
        const double dz = L.dz_normal[k] + L.dz_scratch[k];
        L.z[k] -= dz;
        L.vz[k] = -dz / dt;
    }
    state.applied_sum += pending.normal + pending.scratch;
    state.energy.wear += pending.work;
}

// Step 5's flow rule over a working set (kernels/masked.hpp masked_flow): with no horizontal
// velocity F_x,i = 0 and Eq. 8 never fires, so the lateral part of the rule gives exactly zero
// and is left out.
template <class Areas, class Laws>
WEARSIM_INLINE_LOOP kernels::FlowSumsOf<Areas> list_flow(const kernels::CandidateWear& w,
                                                         std::int32_t np,
                                                         const kernels::WearStep& ws,
                                                         const Laws& laws, double px, double py) {
    return ws.ex != 0.0 || ws.ey != 0.0  // V_h > 0
               ? kernels::masked_flow<true, Areas>(w, np, ws, laws.flow, laws.normal, px, py)
               : kernels::masked_flow<false, Areas>(w, np, ws, laws.flow, laws.normal, px, py);
}

// Step 5's bookkeeping: the flow counts and areas of the step, the run's wear sums, and the
// sums step 1 of the next step adds.
template <class Areas>
PendingSums record_list_flow(StepSums& sums, RunState& state,
                             const kernels::FlowSumsOf<Areas>& flowing) {
    sums.flowing_vertical = static_cast<int>(flowing.vertical);
    sums.flowing_lateral = static_cast<int>(flowing.lateral);
    if constexpr (Areas::value) {  // (0 in StepSums with NoAreas)
        sums.area_vertical = flowing.area_vertical;
        sums.area_lateral = flowing.area_lateral;
        sums.area_contact = flowing.area_contact;
    }
    state.wear_normal_sum += flowing.dz_normal;
    state.wear_scratch_sum += flowing.dz_scratch;
    return {flowing.dz_normal, flowing.dz_scratch, flowing.work};  // applied in step 1
}

// The edge guard (stepper.hpp throw_edge_contact) at the first slot whose flag in `contact`
// (a contact loop's output) is set and whose sphere is on the patch edge.
// (over the slots [lo, hi), all by default)
[[noreturn]] inline void throw_list_edge_contact(const NeighbourList& L, const double* contact,
                                                 std::int32_t lo = 0, std::int32_t hi = -1) {
    for (std::int32_t k = lo; k < (hi < 0 ? L.np : hi); ++k)
        if (contact[k] * L.on_edge[k] != 0.0) throw_edge_contact(L.x[k], L.y[k]);
    throw_edge_contact(0, 0);
}

// ---- working sets, one per kind of body ----------------------------------------------------

// The sphere's: its one pass reads and writes the list's own columns; a list is rebuilt when
// the particle may have moved a skin since the build.
class SphereWorkingSet {
public:
    SphereWorkingSet(const SphereBody&, const RunState& state, NeighbourList& list)
        : state_(state), list_(list) {}

    // Before step 3: whether any pass runs (always), with the list up to date.
    bool prepare(Surface& surface) {
        if (list_.stale(state_.particle.x)) list_.build(surface, state_.particle.x);
        return true;
    }
    static constexpr bool active(std::size_t) { return true; }
    kernels::CandidateBatch pass(std::size_t) {
        NeighbourList& L = list_;
#define WEARSIM_LIST_HISTORY(name, A) L.name.data(),
        return {L.x.data(),       L.y.data(),   L.z.data(),  L.vz.data(),
                WEARSIM_CONTACT_HISTORY(WEARSIM_LIST_HISTORY, _) L.on_edge.data(),
                L.contact.data(), L.gap.data(), L.fx.data(), L.fy.data(), L.fz.data()};
#undef WEARSIM_LIST_HISTORY
    }
    kernels::CandidateWear flow_columns(std::size_t) {
        NeighbourList& L = list_;
        return {L.x.data(),          L.y.data(),           L.contact.data(), L.fx.data(),
                L.fy.data(),         L.fz.data(),          L.gap.data(),     L.dz_normal.data(),
                L.dz_scratch.data(), L.flow_vertical.data(), L.flow_lateral.data(),
                L.wear_normal.data(), L.wear_scratch.data()};
    }

private:
    const RunState& state_;
    NeighbourList& list_;
};

// A clump's: one list around the centre of mass, of radius R_b + r_s + skin (R_b = max_k |b_k|
// + R_k). A sphere in contact with clump sphere k is within R_k + r_s of x_k, so within R_b +
// r_s of the centre; the list stays exact while every clump centre has moved less than the skin
// since the build, which |x_c - x_c,build| + max_k |b_k| 2 sin(theta/2) bounds (theta the
// rotation since the build: |(R - R_build) b| = 2 sin(theta/2) |b|). Each pass has columns of
// its own (its springs per (k, slot), carried across rebuilds by surface sphere), folded into
// the list's: contact = any clump sphere touches, fx, fy, fz = F_i, gap = z_k* - z_i, dz = the
// step's moves.
class ClumpWorkingSet {
public:
    ClumpWorkingSet(const RigidClump& body, const RunState& state, NeighbourList& list)
        : body_(body), state_(state), list_(list) {
        contacts_.assign(body.spheres(), 0);
        active_.assign(body.spheres(), 1);
        flowing_.assign(body.spheres(), 0);
    }

    // Before step 3: which clump spheres' passes run, and whether any does. The pass of a clump
    // sphere that had no contact in the last step (no spring to clear) and has no candidate
    // within its reach would find nothing and change nothing: it is left out, and in flight
    // with it the search and the flow rule of the whole step. A centre higher than r_k above
    // the surface's top (no sphere centre is ever above it: 0 unless build-up raised one) has
    // none (the contact test's dz = z_k - z_i >= z_k - top > r_k), so that needs no list either
    // (nor its rebuilds); else the list says (masked_any_within: the contact test alone, a
    // fraction of the contact law's cost).
    bool prepare(Surface& surface) {
        const std::size_t K = body_.spheres();
        // (a curved target's sites have no top plane, nor fixed x, y: see cull())
        curved_ = surface.curved.curved();
        bool any_pass = false;
        for (std::size_t k = 0; k < K; ++k) {
            const bool above = !curved_ && body_.centre(k).z() > body_.reach(k) + surface.top;
            active_[k] = !(above && contacts_[k] == 0);
            any_pass = any_pass || active_[k];
        }
        if (!any_pass) return false;
        if (stale()) rebuild(surface);
        if (surface.top > culled_top_) cull(surface.top);  // (a pile rose above the last top)
        const NeighbourList& L = list_;
        any_pass = false;
        for (std::size_t k = 0; k < K; ++k) {
            if (active_[k] && contacts_[k] == 0) {
                const Vec3& xk = body_.centre(k);
                const Slots r = range_[k];
                active_[k] = kernels::masked_any_within(L.x.data() + r.lo, L.y.data() + r.lo,
                                                        L.z.data() + r.lo, r.hi - r.lo,
                                                        body_.reach(k), xk.x(), xk.y(), xk.z());
            }
            any_pass = any_pass || active_[k];
        }
        return any_pass;
    }
    bool active(std::size_t k) const { return active_[k]; }
    // Clump sphere k's contacts in the last contact pass (0 if it was left out).
    int contacts(std::size_t k) const { return contacts_[k]; }

    // The slots [lo, hi) that clump sphere k's passes run over (cull()), in whole blocks of
    // kWidth, so that each slot keeps its lane of the sums.
    struct Slots {
        std::int32_t lo = 0, hi = 0;
    };
    Slots slots(std::size_t k) const { return range_[k]; }

    // Before the step's passes: the fold's columns at 0 over the slots the last step's folds
    // wrote (the rest are 0 since the build), so that each fold, over its clump sphere's slots
    // only, leaves the columns as a fold over every slot would.
    void begin_passes() {
        NeighbourList& L = list_;
        const std::int32_t lo = folded_.lo, n = folded_.hi - folded_.lo;
        if (n > 0)
            for (double* c : {L.contact.data(), L.fx.data(), L.fy.data(), L.fz.data(),
                              L.gap.data(), column(kKStar), column(kOverlap)})
                std::fill_n(c + lo, n, 0.0);
        folded_ = {L.np, 0};
    }

    // Pass k's columns over its slots; each pass reads the spheres' wear velocities of step 1
    // (the contact loop clears them off its own contacts).
    kernels::CandidateBatch pass(std::size_t k) {
        NeighbourList& L = list_;
        const std::int32_t o = range_[k].lo;
        std::copy_n(L.vz.data() + o, range_[k].hi - o, column(kVz) + o);
#define WEARSIM_PAIR_HISTORY(name, A) history(k, kernels::history_##name) + o,
        return {L.x.data() + o,       L.y.data() + o,   L.z.data() + o,   column(kVz) + o,
                WEARSIM_CONTACT_HISTORY(WEARSIM_PAIR_HISTORY, _) L.on_edge.data() + o,
                column(kContact) + o, column(kGap) + o, column(kFx) + o,  column(kFy) + o,
                column(kFz) + o};
#undef WEARSIM_PAIR_HISTORY
    }
    // The contact flags of the last pass, by slot (the edge guard's).
    const double* pass_contacts() { return column(kContact); }
    // Folds pass k (with `contacts` contacts) into the list's columns over k's slots: F_i, k*,
    // its gap. Every other slot is out of k's reach, where its fold would change nothing.
    void fold(std::size_t k, bool first, std::int64_t contacts) {
        NeighbourList& L = list_;
        const std::int32_t o = range_[k].lo;
        const kernels::ClumpFold f{L.x.data() + o,       L.y.data() + o,   L.z.data() + o,
                                   column(kContact) + o, column(kGap) + o, column(kFx) + o,
                                   column(kFy) + o,      column(kFz) + o,  L.contact.data() + o,
                                   L.fx.data() + o,      L.fy.data() + o,  L.fz.data() + o,
                                   column(kKStar) + o,   column(kOverlap) + o,
                                   L.gap.data() + o};
        const Vec3& xk = body_.centre(k);
        kernels::masked_clump_fold(f, range_[k].hi - o, static_cast<int>(k), first,
                                   body_.reach(k), xk.x(), xk.y(), xk.z());
        folded_.lo = std::min(folded_.lo, o);
        folded_.hi = std::max(folded_.hi, range_[k].hi);
        contacts_[k] = static_cast<int>(contacts);
    }
    // After the passes: the spheres that no clump sphere touches do not flow.
    void end_passes() {
        NeighbourList& L = list_;
        for (std::int32_t j = 0; j < L.np; ++j)
            if (L.contact[j] == 0.0) L.vz[j] = 0.0;
    }

    // Step 5: the moves are summed over the flow passes.
    void begin_flow() {
        std::fill_n(list_.dz_normal.data(), list_.np, 0.0);
        std::fill_n(list_.dz_scratch.data(), list_.np, 0.0);
        std::fill(flowing_.begin(), flowing_.end(), 0);
    }
    // Whether a surface sphere whose k* is clump sphere k flowed in the last flow passes
    // (run.dt = "adaptive", kernels/adaptive_step.hpp; read only after a step with contacts).
    void set_flowing(std::size_t k, bool f) { flowing_[k] = f; }
    bool flowing(std::size_t k) const { return flowing_[k] != 0; }
    // Whether clump sphere k is some surface sphere's k* (else its pass would add zeros); a
    // sphere whose k* is k is in k's contact, so in k's slots.
    bool shares(std::size_t k) {
        const std::int32_t o = range_[k].lo;
        return kernels::masked_clump_share(range_[k].hi - o, list_.contact.data() + o,
                                           column(kKStar) + o, column(kShare) + o,
                                           static_cast<int>(k)) != 0;
    }
    // k's flow pass, over its slots.
    kernels::CandidateWear flow_columns(std::size_t k) {
        NeighbourList& L = list_;
        const std::int32_t o = range_[k].lo;
        return {L.x.data() + o,        L.y.data() + o,           column(kShare) + o,
                L.fx.data() + o,       L.fy.data() + o,          L.fz.data() + o,
                L.gap.data() + o,      column(kDzNormal) + o,    column(kDzScratch) + o,
                L.flow_vertical.data() + o, L.flow_lateral.data() + o, L.wear_normal.data() + o,
                L.wear_scratch.data() + o};
    }
    void add_moves(std::size_t k) {  // 0 off k's spheres: exact
        NeighbourList& L = list_;
        for (std::int32_t j = range_[k].lo; j < range_[k].hi; ++j) {
            L.dz_normal[j] += column(kDzNormal)[j];
            L.dz_scratch[j] += column(kDzScratch)[j];
        }
    }

private:
    // The per-step columns of a pass, besides the list's own.
    enum PassColumn {
        kVz, kContact, kGap, kFx, kFy, kFz, kKStar, kOverlap, kShare, kDzNormal, kDzScratch,
        kPassColumns
    };
    double* column(PassColumn c) { return columns_.data() + c * stride_; }
    // row r of the contact history (kernels/contact.hpp WEARSIM_CONTACT_HISTORY) of the pairs
    // (k, slot)
    static constexpr std::size_t kRows = kernels::kContactHistory;
    double* history(std::size_t k, std::size_t r) {
        return columns_.data() + (kPassColumns + kRows * k + r) * stride_;
    }

public:
    // Whether the next prepare() may build a new list (a curved target's sites' x and y are then
    // written back first: the driver's write_back_positions).
    bool may_rebuild() const { return stale(); }

private:
    // True if a clump point may have moved a skin since the build.
    bool stale() const {
        const NeighbourList& L = list_;
        if (!L.built || built_centre_.empty()) return true;  // (no cull yet: a build makes one)
        const double chord = 2.0 * (built_orientation_.conjugate() * body_.orientation()).vec().norm();
        return (state_.particle.x - L.centre).norm() + body_.arm() * chord >= L.skin;
    }

    // A new list around the centre of mass, with the springs of the last step's pairs carried
    // over by surface sphere (a pair has a spring only while in contact, and the last step's
    // contacts are all in the new list: a step moves less than a skin).
    void rebuild(Surface& surface) {
        NeighbourList& L = list_;
        const std::size_t K = body_.spheres();
        carried_.clear();
        carried_springs_.clear();
        // (from any working set there is: one that build-up's rises made stale, built = false,
        // still holds the last step's contacts)
        if (L.np > 0)
            for (std::int32_t j = 0; j < L.np; ++j) {
                if (L.contact[j] == 0.0) continue;
                carried_.emplace_back(L.index[j], static_cast<std::int32_t>(carried_.size()));
                for (std::size_t k = 0; k < K; ++k)
                    for (std::size_t r = 0; r < kRows; ++r) carried_springs_.push_back(history(k, r)[j]);
            }
        std::sort(carried_.begin(), carried_.end());
        L.build(surface, state_.particle.x);
        built_orientation_ = body_.orientation();
        if (stride_ < L.allocated()) {  // (whole cache lines: every column aligned as the list's)
            stride_ = (L.allocated() + NeighbourList::kLine - 1) / NeighbourList::kLine *
                      NeighbourList::kLine;
            columns_.assign((kPassColumns + kRows * K) * stride_, 0.0);
        }
        for (std::size_t k = 0; k < K; ++k)
            for (std::size_t r = 0; r < kRows; ++r) std::fill_n(history(k, r), stride_, 0.0);
        // the pass columns at 0 (a pass writes and reads only its own slots); the fold's list
        // columns are (per_step): nothing folded yet
        std::fill_n(columns_.data(), kPassColumns * stride_, 0.0);
        folded_ = {L.np, 0};
        built_centre_.resize(K);
        for (std::size_t k = 0; k < K; ++k) built_centre_[k] = body_.centre(k);
        cull(surface.top);
        // the fold's columns after a build: nothing touched, no k* (per_step columns are 0)
        for (std::int32_t j = 0; j < L.np; ++j) {
            const std::int32_t i = L.index[j];
            if (i < 0) continue;
            const auto at = std::lower_bound(carried_.begin(), carried_.end(),
                                             std::pair<std::int32_t, std::int32_t>(i, -1));
            if (at == carried_.end() || at->first != i) continue;
            const double* from =
                carried_springs_.data() + kRows * K * static_cast<std::size_t>(at->second);
            for (std::size_t k = 0; k < K; ++k)
                for (std::size_t r = 0; r < kRows; ++r) history(k, r)[j] = from[kRows * k + r];
        }
    }

    // Clump sphere k's slots until the next build: the blocks of the slots it can touch before
    // then. Until the next build x_k stays within a skin s of its place at the build, x_kb
    // (stale()); a surface sphere's x, y never change and its z never exceeds the surface's top
    // (wear lowers it, a pile raises it to at most the top, which only grows; a rise above
    // `top` calls this again). So sphere j, at horizontal distance rho from x_kb, can come
    // within R_k + r_s of x_k only if max(rho - s, 0)^2 + max(z_kb - s - top, 0)^2 < (R_k +
    // r_s)^2 (with a relative margin of 1e-9 against the rounding of the contact test). In
    // site order a clump sphere low over the surface reaches a band of rows a few contact radii
    // wide; one high above reaches none.
    // On a curved target every clump sphere's passes run over every slot (the curved loops go
    // through the slots in site order, and a site's x and y move with its wear).
    void cull(double top) {
        const NeighbourList& L = list_;
        const std::size_t K = body_.spheres();
        if (curved_) {
            range_.assign(K, Slots{0, L.np});
            culled_top_ = top;
            return;
        }
        range_.assign(K, Slots{});
        for (std::size_t k = 0; k < K; ++k) {
            const Vec3& xk = built_centre_[k];
            const double reach = body_.reach(k) * (1.0 + 1e-9), s = L.skin;
            const double v = std::max(xk.z() - s - top, 0.0);
            const double h2 = reach * reach - v * v;  // the horizontal reach^2, less the skin
            if (!(h2 > 0.0)) continue;
            const double h = std::sqrt(h2) + s, hh = h * h;
            std::int32_t lo = L.np, hi = 0;
            for (std::int32_t j = 0; j < L.np; ++j) {  // (padding: x = y = inf, never within)
                const double dx = L.x[j] - xk.x(), dy = L.y[j] - xk.y();
                if (dx * dx + dy * dy < hh) lo = std::min(lo, j), hi = j + 1;
            }
            constexpr std::int32_t W = kernels::kWidth;
            if (lo < hi) range_[k] = {lo / W * W, (hi + W - 1) / W * W};
        }
        culled_top_ = top;
    }

    const RigidClump& body_;
    const RunState& state_;
    NeighbourList& list_;
    Eigen::Quaterniond built_orientation_ = Eigen::Quaterniond::Identity();
    std::vector<double, CacheAligned<double>> columns_;  // pass and spring columns
    std::size_t stride_ = 0;
    std::vector<std::pair<std::int32_t, std::int32_t>> carried_;  // surface index, row
    std::vector<double> carried_springs_;
    std::vector<int> contacts_;         // per clump sphere: its contacts in the last step
    std::vector<std::uint8_t> active_;  // per clump sphere: its pass runs this step
    std::vector<std::uint8_t> flowing_; // per clump sphere: one of its k* spheres flowed
    std::vector<Vec3> built_centre_;    // per clump sphere: x_k at the list's build
    std::vector<Slots> range_;          // per clump sphere: its slots (cull())
    double culled_top_ = std::numeric_limits<double>::infinity();  // the top of the last cull
    Slots folded_;                      // the slots the last step's folds wrote
    bool curved_ = false;               // on a curved target's sites (prepare())
};

// ---- the driver ------------------------------------------------------------------------------

template <class Laws, class Body, class Energy, class Spin, class Areas = kernels::NoAreas,
          class Sites = FlatSite>
class StepDriver : public Body {
    static constexpr bool kSingle = Body::single;
    using WorkingSet = std::conditional_t<kSingle, SphereWorkingSet, ClumpWorkingSet>;

public:
    // Sites: FlatSite (the paper's lattice: the masked vector loops) or CurvedSite (a
    // cylinder's, a sphere's or a mesh's: the scalar loops of kernels/curved_site.hpp over the
    // working set in site order, each slot with its site's normal and area; docs/shapes.md; a
    // clump's K passes each over every slot, folded as on the flat, "Clumps on a shape").
    static constexpr bool kCurvedSites = Sites::curved;

    template <class... BodyArgs>
    StepDriver(const Scene& scene, Surface& surface, const Laws& laws, RunState& state,
               NeighbourList& list, const BodyArgs&... body)
        : Body(scene, state, body...), k_(scene), laws_(laws), surface_(surface), state_(state),
          list_(list), set_(static_cast<const Body&>(*this), state, list), build_up_(scene) {
        if (build_up_.pile_up) list_.track_slots = true;  // (the ring sites' slots)
        if constexpr (!kSingle) Body::watch_top(surface_.top);
    }

    // One step, n -> n+1 (the sequence of the header).
    template <class Motion>
    StepSums step(Motion& motion, double dt) {
        Particle& p = state_.particle;
        ++state_.step;
        state_.time += dt;
        // 1. the wear displacements decided at the end of the last step (Eq. 9). (A clump's
        // after a step without contacts would change nothing: every dz is 0 and the sums
        // +0.0, and the wear velocities stay 0, as the reference driver leaves them on spheres
        // that no clump sphere touched.)
        if constexpr (Sites::curved) {
            if (kSingle || touched_) apply_curved_list_wear(dt);
        } else if (kSingle || touched_)
            apply_list_wear(list_, state_, pending_, dt);
        if (build_up_.pile_up) pile_step(dt);
        // 2. first half step of the body; a new list if it may have left the old one
        Body::first_half(motion, dt);
        if (build_up_.pile_up) settle_pile_before_contacts();
        if constexpr (Sites::curved) {  // (x and y are fixed columns: the flat's never move)
            bool rebuild;
            if constexpr (kSingle)
                rebuild = list_.stale(state_.particle.x);
            else
                rebuild = set_.may_rebuild();
            if (rebuild) write_back_positions();
        }
        const bool any_pass = set_.prepare(surface_);
        if constexpr (Sites::curved)
            if (list_.builds != frames_.built) curved_frames();
        // 3. contact test and forces at t_{n+1} over the candidates
        StepSums sums;
        if (any_pass)
            contact_passes(sums, dt);
        else
            p.f = p.torque = Vec3::Zero();
        sums.omega_dt = checked_omega_dt<Motion>(sums, p.mass, dt, state_.step);
        // 4. second half step (and the external work of the step)
        Body::second_half(motion, dt);
        // 5. wear evaluation at t_{n+1} (Eqs. 4-9)
        pending_ = any_pass ? flow_passes(sums, dt) : PendingSums{};
        if (build_up_.pile_up && any_pass) record_step_pile(sums, dt);
        touched_ = sums.contacts > 0;
        end_of_step<Energy::value>(state_, sums, dt);
        Body::end_step();
        return sums;
    }

    // (a clump) whether clump sphere k made a surface sphere flow in the last step (read only
    // after a step with contacts: run.dt = "adaptive", engine/src/protocols/impact_run.hpp)
    bool member_flows(std::size_t k) const
        requires(!kSingle)
    {
        return set_.flowing(k);
    }

    // As the reference driver's (only meaningful with KeepEnergy).
    double balance_error() const { return detail::balance_error(state_); }

    // Writes the working set back: the surface arrays are then complete (call before reading
    // them, e.g. for the wear volume or a saved state; the run may go on). A clump's springs
    // per pair stay in its working set, as the reference driver keeps them.
    void finish() {
        if constexpr (Sites::curved) write_back_positions();
        list_.write_back(surface_);
    }
    std::int64_t list_builds() const { return list_.builds; }

    // The wear still to apply (stepper.hpp PendingWear) of a single body: the last step's
    // contacts in site order (a slot's rank in its lane depends on the list, its site does
    // not), their moves, and the sums step 1 adds.
    PendingWear pending_wear() const
        requires kSingle
    {
        const NeighbourList& L = list_;
        std::vector<std::int32_t> slots;
        for (std::int32_t k = 0; k < L.np; ++k)
            if (L.contact[k] != 0.0) slots.push_back(k);  // dz = 0 off contact
        const std::vector<std::int64_t>& site = surface_.spheres.site;
        std::sort(slots.begin(), slots.end(), [&](std::int32_t u, std::int32_t v) {
            return site[L.index[u]] < site[L.index[v]];
        });
        PendingWear w;
        for (const std::int32_t k : slots) {
            w.sphere.push_back(L.index[k]);
            w.dz_normal.push_back(L.dz_normal[k]);
            w.dz_scratch.push_back(L.dz_scratch[k]);
        }
        w.normal = pending_.normal;
        w.scratch = pending_.scratch;
        w.work_sum = pending_.work;
        return w;
    }
    // Goes on from a saved state's pending wear (either driver's): a list around the particle,
    // which holds every sphere of the last step's contacts, with their moves in its per-step
    // columns, as the step that saved it left them. The slots depend on the sites only, so the
    // run goes on bit for bit as if it had not stopped (tests/test_scratch.cpp).
    void resume(const PendingWear& w)
        requires kSingle
    {
        NeighbourList& L = list_;
        L.build(surface_, state_.particle.x);
        for (std::size_t e = 0; e < w.sphere.size(); ++e) {
            std::int32_t k = 0;
            while (k < L.np && L.index[k] != w.sphere[e]) ++k;
            if (k == L.np)
                throw RunError("saved state: a sphere with wear still to apply is not under the "
                               "indenter; the file is damaged or was written by another run");
            L.dz_normal[k] = w.dz_normal[e];
            L.dz_scratch[k] = w.dz_scratch[e];
            L.contact[k] = 1.0;  // as the step left it (so pending_wear() gives w back)
        }
        pending_ = {w.normal, w.scratch, w.work_sum};
    }

private:
    // Step 3, body sphere by body sphere: the force and torque on the body, the step's contact
    // sums, and (a clump) the fold's columns. A single body's sums are its pass's as they are.
    WEARSIM_INLINE_LOOP void contact_passes(StepSums& sums, double dt) {
        NeighbourList& L = list_;
        Particle& p = state_.particle;
        const std::int32_t np = L.np;
        Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
        bool first = true;
        if constexpr (!kSingle) set_.begin_passes();
        for (std::size_t k = 0; k < Body::spheres(); ++k) {
            if (!set_.active(k)) continue;  // (its fold would add +0.0: no sum changes)
            const kernels::CandidateBatch b = set_.pass(k);
            const Vec3& xk = Body::centre(k);
            const Vec3& vk = Body::velocity(k);
            const kernels::ParticleKinematics kin{Body::radius(k), Body::reach(k),
                                                  {vk.x(), vk.y(), vk.z()},
                                                  {p.w.x(), p.w.y(), p.w.z()}};
            // (a clump sphere's pass over its slots: the others are out of its reach)
            std::int32_t lo = 0, n = np;
            if constexpr (!kSingle) lo = set_.slots(k).lo, n = set_.slots(k).hi - lo;
            const kernels::ContactSums c = contact_pass(b, n, kin, xk, dt);
            if (c.on_edge) {
                if constexpr (kSingle)
                    throw_list_edge_contact(L, b.contact);
                else
                    throw_list_edge_contact(L, set_.pass_contacts(), lo, lo + n);
            }
            const Vec3 fk(c.fx, c.fy, c.fz);
            if constexpr (kSingle) {
                sums.contacts = static_cast<int>(c.contacts);
                sums.candidates = L.n;
                sums.stiffness = c.stiffness;
                sums.patch_radius2 = c.patch_radius2;
                sums.strain_normal = c.strain_normal;  // energies: 0 with DropEnergy
                sums.strain_tangential = c.strain_tangential;
                sums.slip_work = c.slip_work;
                sums.stiffness_work = c.stiffness_work;
                sums.lever_work = c.lever_work;
                force = fk;
                torque = Vec3(c.tx, c.ty, c.tz);  // 0 without a tangential force or with NoSpin
            } else {
                set_.fold(k, first, c.contacts);
                first = false;
                sums.contacts += static_cast<int>(c.contacts);
                sums.candidates += L.n;
                sums.stiffness += c.stiffness;
                sums.patch_radius2 = std::max(sums.patch_radius2, c.patch_radius2);
                sums.strain_normal += c.strain_normal;
                sums.strain_tangential += c.strain_tangential;
                sums.slip_work += c.slip_work;
                sums.stiffness_work += c.stiffness_work;
                sums.lever_work += c.lever_work;
                force += fk;
                torque += Vec3(c.tx, c.ty, c.tz);
                // (x_k - x_c) x F_k: the arm of the normal and tangential force at the centre
                torque += (xk - p.x).cross(fk);
            }
        }
        if constexpr (!kSingle) set_.end_passes();
        p.f = force;
        p.torque = torque;
    }

    // One body sphere's contact test and contact law over the working set: the masked vector
    // loop on flat sites, the scalar loop in site order on curved ones (kernels/curved_site.hpp).
    WEARSIM_INLINE_LOOP kernels::ContactSums contact_pass(const kernels::CandidateBatch& b,
                                                          std::int32_t np,
                                                          const kernels::ParticleKinematics& kin,
                                                          const Vec3& xk, double dt) {
        if constexpr (Sites::curved)
            return kernels::curved_contact_loop(
                b, frames_.order.data(), static_cast<std::int32_t>(frames_.order.size()),
                frames_.nx.data(), frames_.ny.data(), frames_.nz.data(), laws_.normal,
                laws_.tangential, kin, xk.x(), xk.y(), xk.z(), dt);
        else
            return kernels::masked_contact_forces<Energy, Spin>(
                b, np, laws_.normal, laws_.tangential, kin, xk.x(), xk.y(), xk.z(), dt);
    }

    // Step 5: the flow rule, one pass per body sphere k over the surface spheres whose k* it is
    // (a single body: its contacts), with k's reach and full-step velocity; the sums of the
    // wear to apply in the next step.
    WEARSIM_INLINE_LOOP PendingSums flow_passes(StepSums& sums, double dt) {
        if constexpr (Sites::curved) return curved_flow_pass(sums, dt);
        const double a_s = surface_.area_per_sphere;
        const std::int32_t np = list_.np;
        kernels::FlowSumsOf<Areas> flowing;
        if constexpr (!kSingle) set_.begin_flow();
        for (std::size_t k = 0; k < Body::spheres(); ++k) {
            if constexpr (!kSingle)
                if (!set_.shares(k)) continue;
            const kernels::WearStep ws = wear_step(Body::full_step_velocity(k), dt,
                                                   Body::reach(k), a_s, k_.hardness,
                                                   k_.shear_hardness);
            const Vec3& xk = Body::centre(k);
            std::int32_t n = np;  // (a clump sphere's flow pass over its slots)
            if constexpr (!kSingle) n = set_.slots(k).hi - set_.slots(k).lo;
            const kernels::FlowSumsOf<Areas> f =
                list_flow<Areas>(set_.flow_columns(k), n, ws, laws_, xk.x(), xk.y());
            if constexpr (kSingle) {
                flowing = f;
            } else {
                add_member_flow(flowing, f, k);
                if constexpr (Areas::value) {
                    flowing.area_vertical += f.area_vertical;
                    flowing.area_lateral += f.area_lateral;
                    flowing.area_contact += f.area_contact;
                }
            }
        }
        return record_list_flow<Areas>(sums, state_, flowing);
    }

    // (a clump) clump sphere k's flow pass f into the step's: its moves, whether one flowed, the
    // counts and sums, in k order
    template <class Flow>
    void add_member_flow(kernels::FlowSumsOf<Areas>& into, const Flow& f, std::size_t k)
        requires(!kSingle)
    {
        set_.add_moves(k);
        set_.set_flowing(k, f.vertical + f.lateral > 0);
        into.vertical += f.vertical;
        into.lateral += f.lateral;
        into.dz_normal += f.dz_normal;
        into.dz_scratch += f.dz_scratch;
        into.work += f.work;
    }

    // ---- curved sites (docs/shapes.md) ----
    // After a build: each slot's normal and area (0 for padding), and the slots of the list's
    // spheres in site order (the reference driver's contact order).
    void curved_frames()
        requires(Sites::curved)
    {
        const NeighbourList& L = list_;
        const CurvedSites& cs = surface_.curved;
        const std::vector<std::int64_t>& site = surface_.spheres.site;
        for (auto* v : {&frames_.nx, &frames_.ny, &frames_.nz, &frames_.area}) v->assign(L.np, 0.0);
        frames_.order.clear();
        for (std::int32_t k = 0; k < L.np; ++k) {
            const std::int32_t i = L.index[k];
            if (i < 0) continue;
            frames_.nx[k] = cs.nx[i];
            frames_.ny[k] = cs.ny[i];
            frames_.nz[k] = cs.nz[i];
            frames_.area[k] = cs.area[i];
            frames_.order.push_back(k);
        }
        std::sort(frames_.order.begin(), frames_.order.end(), [&](std::int32_t u, std::int32_t v) {
            return site[L.index[u]] < site[L.index[v]];
        });
        frames_.built = L.builds;
    }
    // The working set's x and y into the surface arrays (a curved site moves in them; the
    // list's write back takes z and the rest), before a build and at the end.
    void write_back_positions()
        requires(Sites::curved)
    {
        NeighbourList& L = list_;
        SurfaceArrays& sp = surface_.spheres;
        for (const std::int32_t k : frames_.order) {
            sp.x[L.index[k]] = L.x[k];
            sp.y[L.index[k]] = L.y[k];
        }
    }
    // Step 1: each move along -n_i, the site's wear velocity along n_i (0 off the last step's
    // contacts, whose moves are 0), and the sums step 5 formed.
    void apply_curved_list_wear(double dt)
        requires(Sites::curved)
    {
        NeighbourList& L = list_;
        for (const std::int32_t k : frames_.order) {
            const double dz = L.dz_normal[k] + L.dz_scratch[k];
            L.x[k] -= dz * frames_.nx[k];
            L.y[k] -= dz * frames_.ny[k];
            L.z[k] -= dz * frames_.nz[k];
            L.vz[k] = -dz / dt;
        }
        state_.applied_sum += pending_.normal + pending_.scratch;
        surface_.curved.applied_volume += frames_.volume;
        state_.energy.wear += pending_.work;
    }
    // Step 5: the flow rule in each contact's local frame (kernels/curved_site.hpp), one pass
    // per body sphere k over the sites whose k* it is (a single body: its contacts), with k's
    // centre, full-step velocity and reach; its sums added in k order.
    PendingSums curved_flow_pass(StepSums& sums, double dt)
        requires(Sites::curved)
    {
        kernels::FlowSumsOf<Areas> flowing;
        double volume = 0;
        if constexpr (!kSingle) set_.begin_flow();
        for (std::size_t k = 0; k < Body::spheres(); ++k) {
            if constexpr (!kSingle)
                if (!set_.shares(k)) continue;
            const Vec3& x = Body::centre(k);
            const Vec3 v = Body::full_step_velocity(k);
            const double px[3] = {x.x(), x.y(), x.z()}, vel[3] = {v.x(), v.y(), v.z()};
            const kernels::CurvedFlowSums f = kernels::curved_flow_loop(
                set_.flow_columns(k), frames_.order.data(),
                static_cast<std::int32_t>(frames_.order.size()), list_.z.data(),
                frames_.nx.data(), frames_.ny.data(), frames_.nz.data(), frames_.area.data(),
                laws_.flow, laws_.normal, px, vel, dt, Body::reach(k), k_.hardness,
                k_.shear_hardness);
            surface_.curved.sink = std::max(surface_.curved.sink, f.deepest);
            if constexpr (kSingle) {
                flowing.vertical = f.vertical;
                flowing.lateral = f.lateral;
                flowing.dz_normal = f.dz_normal;
                flowing.dz_scratch = f.dz_scratch;
                flowing.work = f.work;
                volume = f.volume;
            } else {
                add_member_flow(flowing, f, k);
                volume += f.volume;
            }
        }
        frames_.volume = volume;  // (sum a_i^0 dz, applied with the moves in step 1)
        return record_list_flow<Areas>(sums, state_, flowing);
    }

    // Build-up (build_up.hpp), step 1: the last step's pile into the ledger; before the contact
    // test: the ledger onto the ring's sites if one could be within reach.
    WEARSIM_OUT_OF_LINE void pile_step(double) {
        if constexpr (Sites::curved)
            pile_onto_curved_ring(curved_ring_, surface_, state_, build_up_,
                                  CurvedListSites{curved_ring_, list_, surface_.spheres});
        else
            pile_into_ledger(ring_sites_, surface_, state_, build_up_, ring_view());
    }
    // (the body's reach about its centre: R_p + r_s, a clump's bounding R_b + r_s)
    WEARSIM_OUT_OF_LINE void settle_pile_before_contacts() {
        if (ledger_within_reach(ring_sites_, state_.ledger, state_.particle.x,
                                Body::bounding_reach()))
            apply_ledger(ring_sites_, surface_, state_, build_up_, ring_view());
    }

public:
    // The ledger's rises applied (the end of a run: the surface complete with its pile).
    void settle_pile() {
        if (build_up_.pile_up) apply_ledger(ring_sites_, surface_, state_, build_up_, ring_view());
    }

private:
    ListSites ring_view() { return {ring_sites_, list_, surface_.spheres}; }

    // Step 5 with build-up: the step's ring and displaced volumes (the flow's lane sums) and
    // each flowing site's strain.
    WEARSIM_OUT_OF_LINE void record_step_pile(const StepSums& sums, double dt) {
        NeighbourList& L = list_;
        if (build_up_.removal)
            kernels::add_flow_strains(L.np, L.contact.data(), L.dz_normal.data(),
                                      L.dz_scratch.data(), 1.0 / std::sqrt(sums.patch_radius2),
                                      L.plastic_strain.data());
        if constexpr (Sites::curved) {  // the volumes sum a_i^0 dz, in site order
            double all = 0.0, ahead = 0.0;
            for (const std::int32_t k : frames_.order) {
                all += frames_.area[k] * L.dz_normal[k];
                ahead += frames_.area[k] * L.dz_scratch[k];
            }
            record_curved_pile(
                state_, build_up_, surface_, curved_ring_, Body::centre(0),
                Body::full_step_velocity(0),
                [&](auto&& f) {
                    for (const std::int32_t k : frames_.order)
                        if (L.contact[k] != 0.0) f(L.index[k]);
                },
                all, ahead);
        } else if constexpr (kSingle) {
            const Vec3& x = Body::centre(0);
            const kernels::WearStep ws = wear_step(Body::full_step_velocity(0), dt, Body::reach(0),
                                                   surface_.area_per_sphere, k_.hardness,
                                                   k_.shear_hardness);
            record_pile(state_, build_up_, x.x(), x.y(), sums.patch_radius2, ws, pending_.normal,
                        pending_.scratch);
        } else {
            record_clump_pile(state_, build_up_, static_cast<const Body&>(*this),
                              [&](std::size_t k) { return set_.contacts(k); }, sums.patch_radius2,
                              pending_.normal, pending_.scratch);
        }
    }

    const StepConstants k_;
    const Laws laws_;
    Surface& surface_;
    RunState& state_;
    NeighbourList& list_;
    WorkingSet set_;
    PendingSums pending_;   // sums of the wear still to apply
    bool touched_ = false;  // the last step had contacts (its dz are not all 0)
    // build-up's (build_up.hpp), last: the step's other members keep their places
    const BuildUpRule build_up_;
    RingSites ring_sites_;
    // curved sites' (last, and nothing on the flat): per slot the normal and area, the slots in
    // site order, and the build they are of
    struct CurvedFrames {
        std::vector<double> nx, ny, nz, area;
        std::vector<std::int32_t> order;
        std::int64_t built = -1;
        double volume = 0;  // of the wear still to apply: sum a_i^0 dz [m^3]
    };
    struct NoFrames {};
    [[no_unique_address]] std::conditional_t<Sites::curved, CurvedFrames, NoFrames> frames_;
    struct NoCurvedRing {};
    [[no_unique_address]] std::conditional_t<Sites::curved, CurvedRingSites, NoCurvedRing> curved_ring_;
};

}  // namespace wearsim::detail
