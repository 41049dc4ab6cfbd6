// The fast step loop (run.step_loop = "neighbour_list", the default for impacts, indentation
// and scratch): the step of engine/src/step/stepper.hpp, same order of operations and same
// arithmetic, on the working set of a neighbour list (engine/src/lattice/neighbour_list.hpp) with the
// masked kernels of kernels/masked.hpp instead of a grid search, a gather and a scatter per
// step. Per contact it computes the same numbers as the reference loop (the same functions);
// its sums over the contacts are formed in kernels::kWidth = 8 lanes (kernels/masked.hpp), so
// whole runs agree with the reference to rounding (tests/test_step_loops.cpp and, for
// indentation and scratch, tests/test_scratch.cpp bound it), and are the same on every machine
// and instruction set.
//
// Templated, like Stepper, on the scene's laws (ContactLaws), and on what a scene does not
// need, left out at compile time (engine/src/step/dispatch.hpp chooses, once per run):
//  - Tangential = NoTangential: no spring, torque or spin terms (kernels/batch.hpp);
//  - Energy = DropEnergy: no strain, slip, stiffness or lever energy (run.energy_balance =
//    false);
//  - Spin = NoSpin: no torque, lever work or spin velocity where the spin stays zero by symmetry
//    (a normal impact on a lattice sphere, run.rotation = "auto");
//  - Areas = NoAreas: no load-bearing area sums (impacts; indentation and scratch report them:
//    WithAreas, kernels/masked.hpp);
//  - the lateral part of the flow rule (Eqs. 5, 8) is skipped in a step where the particle has
//    no horizontal velocity at all (it gives exactly zero there).
#pragma once

#include <algorithm>
#include <vector>

#include "lattice/neighbour_list.hpp"
#include "step/stepper.hpp"
#include "wearsim/kernels/masked.hpp"

namespace wearsim::detail {

// Skin of the neighbour list: a quarter of a sphere radius. The tunnelling guard keeps a step
// below 0.1 r_s, so a list lasts at least 2.5 steps and, in the paper's impacts (a step moves
// 0.3-1 um), a few hundred; a larger skin only adds candidates that are never in contact.
constexpr double kSkinPerSphereRadius = 0.25;

// What the fast loops (ListStepper, and ClumpListStepper of clump_list_stepper.hpp) share.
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
WEARSIM_INLINE_LOOP kernels::FlowSumsOf<Areas> list_flow(const kernels::CandidateWear& w, std::int32_t np,
                                     const kernels::WearStep& ws, const Laws& laws, double px,
                                     double py) {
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
[[noreturn]] inline void throw_list_edge_contact(const NeighbourList& L, const double* contact) {
    for (std::int32_t k = 0; k < L.np; ++k)
        if (contact[k] * L.on_edge[k] != 0.0) throw_edge_contact(L.x[k], L.y[k]);
    throw_edge_contact(0, 0);
}

template <class Laws, class Energy, class Spin, class Areas = kernels::NoAreas>
class ListStepper {
public:
    ListStepper(const Scene& scene, Surface& surface, const Laws& laws, RunState& state,
                NeighbourList& list)
        : k_(scene), laws_(laws), surface_(surface), state_(state), list_(list) {}

    template <class Motion>
    StepSums step(Motion& motion, double dt) {
        NeighbourList& L = list_;
        Particle& p = state_.particle;
        const double a_s = surface_.area_per_sphere;
        ++state_.step;
        state_.time += dt;

        // 1. apply the wear displacements decided at the end of the last step (Eq. 9)
        apply_list_wear(L, state_, pending_, dt);
        // 2. first half step of the particle; a new list if it may have left the old one
        motion.first_half(p, dt);
        if (L.stale(p.x)) L.build(surface_, p.x);

        // 3. contact test and forces at t_{n+1} over the candidates
        const std::int32_t np = L.np;
        const kernels::ParticleKinematics kin{
            p.radius, k_.reach, {p.v.x(), p.v.y(), p.v.z()}, {p.w.x(), p.w.y(), p.w.z()}};
        const kernels::ContactSums c = kernels::masked_contact_forces<Energy, Spin>(
            candidates(), np, laws_.normal, laws_.tangential, kin, p.x.x(), p.x.y(), p.x.z(), dt);
        StepSums sums;
        if (c.on_edge) throw_list_edge_contact(L, L.contact.data());
        sums.contacts = static_cast<int>(c.contacts);
        sums.candidates = L.n;
        sums.stiffness = c.stiffness;
        sums.patch_radius2 = c.patch_radius2;
        p.f = Vec3(c.fx, c.fy, c.fz);
        p.torque = Vec3(c.tx, c.ty, c.tz);  // 0 without a tangential force or with NoSpin
        sums.strain_normal = c.strain_normal;  // energies: 0 with DropEnergy
        sums.strain_tangential = c.strain_tangential;
        sums.slip_work = c.slip_work;
        sums.stiffness_work = c.stiffness_work;
        sums.lever_work = c.lever_work;

        sums.omega_dt = checked_omega_dt<Motion>(sums, p.mass, dt, state_.step);

        // 4. second half step and the external work of the step
        state_.energy.external_work += motion.second_half(p, dt);

        // 5. wear evaluation at t_{n+1} (Eqs. 4-9)
        const kernels::WearStep ws =
            wear_step(p.v, dt, k_.reach, a_s, k_.hardness, k_.shear_hardness);
        pending_ = record_list_flow<Areas>(
            sums, state_, list_flow<Areas>(candidate_wear(), np, ws, laws_, p.x.x(), p.x.y()));

        end_of_step<Energy::value>(state_, sums, dt);
        return sums;
    }

    // As Stepper::balance_error (only meaningful with KeepEnergy).
    double balance_error() const { return detail::balance_error(state_); }

    // Writes the working set back: the surface arrays are then complete (call before reading
    // them, e.g. for the wear volume or a saved state; the run may go on).
    void finish() { list_.write_back(surface_); }
    std::int64_t list_builds() const { return list_.builds; }

    // The wear still to apply (stepper.hpp PendingWear): the last step's contacts in site
    // order (a slot's rank in its lane depends on the list, its site does not), their moves,
    // and the sums step 1 adds.
    PendingWear pending_wear() const {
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
    // Goes on from a saved state's pending wear (either loop's): a list around the particle,
    // which holds every sphere of the last step's contacts, with their moves in its per-step
    // columns, as the step that saved it left them. The slots depend on the sites only, so the
    // run goes on bit for bit as if it had not stopped (tests/test_scratch.cpp).
    void resume(const PendingWear& w) {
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
    kernels::CandidateBatch candidates() {
        NeighbourList& L = list_;
        return {L.x.data(), L.y.data(), L.z.data(), L.vz.data(), L.xi_x.data(), L.xi_y.data(),
                L.xi_z.data(), L.kt.data(), L.on_edge.data(), L.contact.data(), L.gap.data(),
                L.fx.data(), L.fy.data(), L.fz.data()};
    }
    kernels::CandidateWear candidate_wear() {
        NeighbourList& L = list_;
        return {L.x.data(), L.y.data(), L.contact.data(), L.fx.data(), L.fy.data(),
                L.fz.data(), L.gap.data(),
                L.dz_normal.data(), L.dz_scratch.data(), L.flow_vertical.data(),
                L.flow_lateral.data(), L.wear_normal.data(), L.wear_scratch.data()};
    }

    const StepConstants k_;
    const Laws laws_;
    Surface& surface_;
    RunState& state_;
    NeighbourList& list_;
    PendingSums pending_;  // sums of the wear still to apply
};

}  // namespace wearsim::detail
