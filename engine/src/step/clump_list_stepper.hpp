// The fast step loop of a clump (run.step_loop = "neighbour_list", the default; docs/model.md
// section 8): ClumpStepper's sequence (engine/src/step/clump_stepper.hpp) on the working set of one
// neighbour list around the centre of mass, with the masked kernels of kernels/masked.hpp, as
// ListStepper (list_stepper.hpp) runs a sphere. Per (clump sphere, surface sphere) pair it
// computes the reference loop's numbers (the same per-contact functions, and per surface sphere
// the same total force, k* and flow inputs, in the same order); only the sums over the contacts
// are formed in 8 lanes per clump sphere, then added in k order, so runs agree with
// ClumpStepper to rounding (tests/test_clump.cpp) and do not depend on where the list was
// built, the thread or the instruction set.
//
// A step:
//  1. the last step's wear (apply_list_wear);
//  2. the rigid body's first half step (RigidClump); a new list when a clump point may have
//     moved a skin since the build (below);
//  3. for k = 0 .. K - 1 (but a clump sphere above the surface, below): masked_contact_forces with x_k, v_k, R_k, r_k = R_k + r_s and the
//     springs xi_ki of the pair (k, i) (per-k columns here, carried across rebuilds), then
//     masked_clump_fold: F_i = sum_k F_ki and k* (largest overlap, ties the lowest k) per
//     surface sphere; force F = sum_k F_k and torque sum_k [T_k + (x_k - x_c) x F_k] in k order;
//  4. the second half step;
//  5. for each k that is some sphere's k*: masked_flow over those spheres (masked_clump_share)
//     with F_i and k*'s gap, reach and full-step velocity (wear_step), its sums added in k order.
//
// The list: every sphere within R_b + r_s + skin of the centre of mass at the build (R_b =
// max_k |b_k| + R_k). A sphere in contact with clump sphere k is within R_k + r_s of x_k, so
// within R_b + r_s of the centre; the list stays exact while every clump centre has moved less
// than the skin since the build, which |x_c - x_c,build| + max_k |b_k| 2 sin(theta/2) bounds
// (theta the rotation since the build: |(R - R_build) b| = 2 sin(theta/2) |b|).
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "step/clump_stepper.hpp"
#include "step/list_stepper.hpp"

namespace wearsim::detail {

template <class Laws, class Energy>
class ClumpListStepper : public RigidClump {
public:
    ClumpListStepper(const Scene& scene, Surface& surface, const Laws& laws, RunState& state,
                     const ClumpBody& body, NeighbourList& list)
        : RigidClump(scene, state, body), laws_(laws), surface_(surface), list_(list),
          hardness_(scene.surface.hardness),
          shear_hardness_(scene.surface.shear_hardness_ratio * scene.surface.hardness) {
        for (std::size_t k = 0; k < spheres(); ++k) {
            reach_.push_back(body.radius[k] + rs_);
            arm_ = std::max(arm_, body.centre[k].norm());
        }
        contacts_.assign(spheres(), 0);
        active_.assign(spheres(), 1);
    }

    template <class Motion>
    StepSums step(Motion&, double dt) {
        static_assert(Motion::dynamic, "a clump moves freely (impact protocol only)");
        Particle& p = state_.particle;
        ++state_.step;
        state_.time += dt;
        // 1. the last step's wear (Eq. 9); after a step without contacts every dz is 0 and the
        // sums are +0.0, which change nothing (the wear velocities stay 0, as the reference
        // loop leaves them on spheres that no clump sphere touched)
        if (touched_) apply_list_wear(list_, state_, pending_, dt);
        // 2. first half: kicks, drift, free rotation
        first_half(dt);
        StepSums sums;
        // The pass of a clump sphere that had no contact in the last step (no spring to clear)
        // and has no candidate within its reach would find nothing and change nothing: it is
        // left out, and in flight with it the search and the flow rule of the whole step. A
        // centre higher than r_k above the sphere centres' plane (no sphere is ever above it:
        // wear only lowers them) has none (the contact test's dz = z_k - z_i >= z_k > r_k), so
        // that needs no list either (nor its rebuilds); else the list says
        // (masked_any_within: the contact test alone, a fraction of the contact law's cost).
        bool any_pass = false;
        for (std::size_t k = 0; k < spheres(); ++k) {
            active_[k] = !(xk_[k].z() > reach_[k] && contacts_[k] == 0);
            any_pass = any_pass || active_[k];
        }
        if (any_pass) {
            if (stale()) rebuild();
            const NeighbourList& L = list_;
            any_pass = false;
            for (std::size_t k = 0; k < spheres(); ++k) {
                if (active_[k] && contacts_[k] == 0)
                    active_[k] = kernels::masked_any_within(L.x.data(), L.y.data(), L.z.data(),
                                                            L.np, reach_[k], xk_[k].x(),
                                                            xk_[k].y(), xk_[k].z());
                any_pass = any_pass || active_[k];
            }
        }
        // 3. contacts and forces at t_{n+1}
        if (any_pass) {
            contact_passes(sums, dt);
        } else {
            p.f = p.torque = Vec3::Zero();
        }
        sums.omega_dt = checked_omega_dt<Motion>(sums, p.mass, dt, state_.step);
        // 4. second half
        second_half(dt);
        // 5. wear at t_{n+1}
        pending_ = any_pass ? flow_passes(sums, dt) : PendingSums{};
        touched_ = sums.contacts > 0;
        end_of_step<Energy::value>(state_, sums, dt);
        end_step();
        return sums;
    }

    // Writes the working set back: the surface arrays are then complete (the springs per pair
    // stay here, as ClumpStepper keeps them).
    void finish() { list_.write_back(surface_); }
    std::int64_t list_builds() const { return list_.builds; }
    double balance_error() const { return detail::balance_error(state_); }

private:
    // Step 3, clump sphere by clump sphere: the force and torque on the clump, the fold's
    // columns (F_i, k*, its gap), the step's contact sums.
    void contact_passes(StepSums& sums, double dt) {
        NeighbourList& L = list_;
        Particle& p = state_.particle;
        const auto K = static_cast<int>(spheres());
        const std::int32_t np = L.np;
        Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
        const kernels::ClumpFold fold{L.x.data(),  L.y.data(),  L.z.data(),  pass(kContact),
                                      pass(kGap),  pass(kFx),   pass(kFy),   pass(kFz),
                                      L.contact.data(), L.fx.data(), L.fy.data(), L.fz.data(),
                                      pass(kKStar), pass(kOverlap), L.gap.data()};
        bool first = true;
        for (int k = 0; k < K; ++k) {
            const auto u = static_cast<std::size_t>(k);
            if (!active_[u]) continue;  // (its fold would add +0.0: no sum changes)
            // each pass reads the spheres' wear velocities of step 1 (the contact loop clears
            // them off its own contacts)
            std::copy_n(L.vz.data(), np, pass(kVz));
            const kernels::CandidateBatch b{
                L.x.data(),  L.y.data(),   L.z.data(),    pass(kVz),     spring(k, 0),
                spring(k, 1), spring(k, 2), spring(k, 3), L.on_edge.data(), pass(kContact),
                pass(kGap),  pass(kFx),    pass(kFy),     pass(kFz)};
            const kernels::ParticleKinematics kin{
                body_.radius[u], reach_[u], {vk_[u].x(), vk_[u].y(), vk_[u].z()},
                {p.w.x(), p.w.y(), p.w.z()}};
            const Vec3& xk = xk_[u];
            const kernels::ContactSums c = kernels::masked_contact_forces<Energy, kernels::WithSpin>(
                b, np, laws_.normal, laws_.tangential, kin, xk.x(), xk.y(), xk.z(), dt);
            if (c.on_edge) throw_list_edge_contact(L, pass(kContact));
            kernels::masked_clump_fold(fold, np, k, first, reach_[u], xk.x(), xk.y(), xk.z());
            first = false;
            contacts_[u] = static_cast<int>(c.contacts);
            sums.contacts += static_cast<int>(c.contacts);
            sums.candidates += L.n;
            sums.stiffness += c.stiffness;
            sums.patch_radius2 = std::max(sums.patch_radius2, c.patch_radius2);
            sums.strain_normal += c.strain_normal;  // energies: 0 with DropEnergy
            sums.strain_tangential += c.strain_tangential;
            sums.slip_work += c.slip_work;
            sums.stiffness_work += c.stiffness_work;
            sums.lever_work += c.lever_work;
            const Vec3 fk(c.fx, c.fy, c.fz);
            force += fk;
            torque += Vec3(c.tx, c.ty, c.tz);
            // (x_k - x_c) x F_k: the arm of the normal and tangential force at the centre of k
            torque += (xk - p.x).cross(fk);
        }
        for (std::int32_t j = 0; j < np; ++j)  // spheres that no clump sphere touches
            if (L.contact[j] == 0.0) L.vz[j] = 0.0;
        p.f = force;
        p.torque = torque;
    }

    // Step 5: each touched surface sphere i with the total force on it and the geometry and
    // velocity of its k* (docs/model.md section 8), one flow pass per k*; the sums of the wear
    // to apply in the next step.
    PendingSums flow_passes(StepSums& sums, double dt) {
        NeighbourList& L = list_;
        const double a_s = surface_.area_per_sphere;
        const auto K = static_cast<int>(spheres());
        const std::int32_t np = L.np;
        std::fill_n(L.dz_normal.data(), np, 0.0);
        std::fill_n(L.dz_scratch.data(), np, 0.0);
        kernels::FlowSums flowing;
        for (int k = 0; k < K; ++k) {
            const auto u = static_cast<std::size_t>(k);
            if (kernels::masked_clump_share(np, L.contact.data(), pass(kKStar), pass(kShare), k) == 0)
                continue;  // no sphere's k*: the pass would add zeros
            const kernels::WearStep ws =
                wear_step(centre_velocity(u), dt, reach_[u], a_s, hardness_, shear_hardness_);
            const kernels::CandidateWear w{
                L.x.data(), L.y.data(), pass(kShare), L.fx.data(), L.fy.data(), L.fz.data(),
                L.gap.data(), pass(kDzNormal), pass(kDzScratch), L.flow_vertical.data(),
                L.flow_lateral.data(), L.wear_normal.data(), L.wear_scratch.data()};
            const kernels::FlowSums f =
                list_flow<kernels::NoAreas>(w, np, ws, laws_, xk_[u].x(), xk_[u].y());
            for (std::int32_t j = 0; j < np; ++j) {  // 0 off k's spheres: exact
                L.dz_normal[j] += pass(kDzNormal)[j];
                L.dz_scratch[j] += pass(kDzScratch)[j];
            }
            flowing.vertical += f.vertical;
            flowing.lateral += f.lateral;
            flowing.dz_normal += f.dz_normal;
            flowing.dz_scratch += f.dz_scratch;
            flowing.work += f.work;
        }
        return record_list_flow<kernels::NoAreas>(sums, state_, flowing);
    }

    // The per-step columns of a pass, besides the list's own (which hold the fold: contact = any
    // clump sphere touches, fx, fy, fz = F_i, gap = z_k* - z_i, dz = the step's moves).
    enum PassColumn {
        kVz, kContact, kGap, kFx, kFy, kFz, kKStar, kOverlap, kShare, kDzNormal, kDzScratch,
        kPassColumns
    };
    double* pass(PassColumn c) { return columns_.data() + c * stride_; }
    // xi_x, xi_y, xi_z, kt (c = 0 .. 3) of the pairs (k, slot)
    double* spring(int k, int c) {
        return columns_.data() + (kPassColumns + 4 * k + c) * stride_;
    }

    // True if a clump point may have moved a skin since the build.
    bool stale() const {
        const NeighbourList& L = list_;
        if (!L.built) return true;
        const double chord = 2.0 * (built_orientation_.conjugate() * q_).vec().norm();
        return (state_.particle.x - L.centre).norm() + arm_ * chord >= L.skin;
    }

    // A new list around the centre of mass, with the springs of the last step's pairs carried
    // over by surface sphere (a pair has a spring only while in contact, and the last step's
    // contacts are all in the new list: a step moves less than a skin).
    void rebuild() {
        NeighbourList& L = list_;
        const auto K = static_cast<int>(spheres());
        carried_.clear();
        carried_springs_.clear();
        if (L.built)
            for (std::int32_t j = 0; j < L.np; ++j) {
                if (L.contact[j] == 0.0) continue;
                carried_.emplace_back(L.index[j], static_cast<std::int32_t>(carried_.size()));
                for (int k = 0; k < K; ++k)
                    for (int c = 0; c < 4; ++c) carried_springs_.push_back(spring(k, c)[j]);
            }
        std::sort(carried_.begin(), carried_.end());
        L.build(surface_, state_.particle.x);
        built_orientation_ = q_;
        if (stride_ < L.allocated()) {  // (whole cache lines: every column aligned as the list's)
            stride_ = (L.allocated() + NeighbourList::kLine - 1) / NeighbourList::kLine *
                      NeighbourList::kLine;
            columns_.assign((kPassColumns + 4 * static_cast<std::size_t>(K)) * stride_, 0.0);
        }
        for (int k = 0; k < K; ++k)
            for (int c = 0; c < 4; ++c) std::fill_n(spring(k, c), stride_, 0.0);
        // the fold's columns after a build: nothing touched, no k* (per_step columns are 0)
        for (std::int32_t j = 0; j < L.np; ++j) {
            const std::int32_t i = L.index[j];
            if (i < 0) continue;
            const auto at = std::lower_bound(carried_.begin(), carried_.end(),
                                             std::pair<std::int32_t, std::int32_t>(i, -1));
            if (at == carried_.end() || at->first != i) continue;
            const double* from = carried_springs_.data() + 4 * K * at->second;
            for (int k = 0; k < K; ++k)
                for (int c = 0; c < 4; ++c) spring(k, c)[j] = from[4 * k + c];
        }
    }

    const Laws laws_;
    Surface& surface_;
    NeighbourList& list_;
    const double hardness_, shear_hardness_;
    std::vector<double> reach_;  // r_k = R_k + r_s
    double arm_ = 0;             // max_k |b_k| [m]
    Eigen::Quaterniond built_orientation_ = Eigen::Quaterniond::Identity();
    std::vector<double, CacheAligned<double>> columns_;  // pass and spring columns
    std::size_t stride_ = 0;
    std::vector<std::pair<std::int32_t, std::int32_t>> carried_;  // surface index, row
    std::vector<double> carried_springs_;
    std::vector<int> contacts_;       // per clump sphere: its contacts in the last step
    std::vector<std::uint8_t> active_;  // per clump sphere: its pass runs this step
    PendingSums pending_;
    bool touched_ = false;  // the last step had contacts (its dz are not all 0)
};

}  // namespace wearsim::detail
