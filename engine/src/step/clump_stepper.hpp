// The motion of a clump projectile and its reference-style step loop (docs/model.md section 8;
// the shape is engine/src/model/clump.hpp). RigidClump is the rigid body's motion
// (kernels/rigid_body.hpp), which both of a clump's step loops share; ClumpStepper the
// reference-style loop (run.step_loop = "reference"), the reference loop's sequence
// (engine/src/step/stepper.hpp) over every (clump sphere, surface sphere) pair with the one
// per-contact function (kernels/batch.hpp contact_forces) and flow rule (flow_increments). The
// fast loop is engine/src/step/clump_list_stepper.hpp. Internal.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "model/clump.hpp"
#include "step/stepper.hpp"
#include "wearsim/kernels/rigid_body.hpp"
#include "wearsim/scene.hpp"

namespace wearsim::detail {

// The rigid-body motion of a clump, which both of its step loops (ClumpStepper here, the fast
// ClumpListStepper of engine/src/step/clump_list_stepper.hpp) share: the state q, L besides the
// particle's x, v, w; velocity Verlet on (x, v) and L with the NO_SQUISH free rotation of q
// (kernels/rigid_body.hpp); the clump spheres' centres x_k = x_c + R(q) b_k and velocities; and
// the hooks integrate() (engine/src/protocols/impact_run.hpp) asks a clump's loop for.
class RigidClump {
public:
    // The clump replaces the sphere that integrate() set up: its mass, its bounding radius (the
    // pass-through guard), the initial spin; L = R I R^T w, E_0 with 1/2 w . L.
    RigidClump(const Scene& scene, RunState& state, const ClumpBody& body)
        : state_(state), body_(body), rs_(scene.surface.sphere_radius) {
        q_ = body.orientation;
        Particle& p = state.particle;
        p.mass = body.mass;
        p.radius = body.bounding;
        p.inertia = body.moments.mean();  // (unused: the rotation is the full tensor's)
        const auto& w0 = scene.projectile.spin;
        L_ = q_ * body.moments.cwiseProduct(q_.conjugate() * Vec3(w0[0], w0[1], w0[2]));
        p.w = kernels::angular_velocity(q_, body.moments, L_);
        state.energy.kinetic_translational =
            kernels::kinetic_energy(p.mass, p.v.x(), p.v.y(), p.v.z());
        state.energy.kinetic_rotational = kernels::rotational_energy(q_, body.moments, L_);
        state.initial_energy = state.energy.total();
        update_positions();
    }

    std::size_t spheres() const { return body_.radius.size(); }

    // The clump's hooks in integrate() (engine/src/protocols/impact_run.hpp):
    // the depth of its lowest point below the sphere tops now [m]
    double depth() const { return rs_ - lowest_; }
    // no contact is possible any more once the bounding sphere is above every sphere top (no
    // sphere is ever above r_s: wear only lowers them); with v_z > 0 it only rises
    bool clear_of_surface() const {
        return state_.particle.x.z() - body_.bounding > rs_;
    }
    const Eigen::Quaterniond& orientation() const { return q_; }
    const Eigen::Vector3d& angular_momentum() const { return L_; }

protected:
    // Step 2, the first half of FreeMotion's velocity Verlet as the rigid body's: kicks on v and
    // L, drift of x, NO_SQUISH free rotation of q; then the clump spheres' centres.
    void first_half(double dt) {
        Particle& p = state_.particle;
        p.v += (0.5 * dt / p.mass) * p.f;
        L_ += 0.5 * dt * p.torque;
        p.x += dt * p.v;
        kernels::free_rotation(q_, body_.moments, L_, dt);
        p.w = kernels::angular_velocity(q_, body_.moments, L_);
        update_positions();
    }
    // Step 4: the second half kicks.
    void second_half(double dt) {
        Particle& p = state_.particle;
        p.v += (0.5 * dt / p.mass) * p.f;
        L_ += 0.5 * dt * p.torque;
        p.w = kernels::angular_velocity(q_, body_.moments, L_);
    }
    // The full-step velocity of clump sphere k's centre (after second_half).
    Vec3 centre_velocity(std::size_t k) const {
        const Particle& p = state_.particle;
        return p.v + p.w.cross(xk_[k] - p.x);
    }
    // The end of a step: the rotational energy of the full tensor (end_of_step's is a sphere's)
    // and the lowest clump point.
    void end_step() {
        state_.energy.kinetic_rotational = kernels::rotational_energy(q_, body_.moments, L_);
        lowest_ = INFINITY;
        for (std::size_t k = 0; k < spheres(); ++k)
            lowest_ = std::min(lowest_, xk_[k].z() - body_.radius[k]);
    }

    RunState& state_;
    const ClumpBody body_;
    const double rs_;
    Eigen::Quaterniond q_;
    Eigen::Vector3d L_;
    std::vector<Eigen::Vector3d> xk_, vk_;  // clump spheres' centres and velocities (half step)
    double lowest_ = INFINITY;

private:
    void update_positions() {
        const Particle& p = state_.particle;
        const std::size_t K = spheres();
        xk_.resize(K);
        vk_.resize(K);
        for (std::size_t k = 0; k < K; ++k) {
            const Vec3 arm = q_ * body_.centre[k];
            xk_[k] = p.x + arm;
            vk_[k] = p.v + p.w.cross(arm);
        }
    }
};

// The reference-style loop of a clump (run.step_loop = "reference").
template <class Laws>
class ClumpStepper : public RigidClump {
public:
    ClumpStepper(const Scene& scene, Surface& surface, const Laws& laws, RunState& state,
                 const ClumpBody& body)
        : RigidClump(scene, state, body), laws_(laws), surface_(surface),
          hardness_(scene.surface.hardness),
          shear_hardness_(scene.surface.shear_hardness_ratio * scene.surface.hardness) {
        const std::size_t K = body.radius.size();
        const std::size_t n = surface.spheres.size();
        for (std::size_t k = 0; k < K; ++k) {
            reach_.push_back(body.radius[k] + rs_);
            const auto cap = static_cast<std::size_t>(surface.max_within(reach_[k]));
            force_.emplace_back(cap, n);
            wear_.emplace_back(cap, n);
            spring_.emplace_back(4 * n, 0.0);
            pending_.push_back(0);
        }
    }

    double reach() const { return reach_.front(); }

    // One step (engine/src/step/stepper.hpp's sequence; FreeMotion's velocity Verlet becomes the
    // rigid body's: kicks on v and L, drift of x, NO_SQUISH free rotation of q).
    template <class Motion>
    StepSums step(Motion&, double dt) {
        static_assert(Motion::dynamic, "a clump moves freely (impact protocol only)");
        SurfaceArrays& sp = surface_.spheres;
        Particle& p = state_.particle;
        const double a_s = surface_.area_per_sphere;
        const std::size_t K = body_.radius.size();
        ++state_.step;
        state_.time += dt;
        // 1. the last step's wear (Eq. 9), per clump sphere k* in contact order
        for (std::size_t k = 0; k < K; ++k) {
            state_.pending = pending_[k];
            apply_pending_wear(sp, wear_[k], state_, dt);
        }
        // 2. first half: kicks, drift, free rotation
        first_half(dt);
        // 3. contacts and forces at t_{n+1}, clump sphere by clump sphere
        if (any_touch_.size() < sp.size()) grow(sp.size());
        StepSums sums;
        Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
        std::swap(touched_, touched_before_);
        touched_.clear();
        // Above the sphere tops with its bounding sphere, no clump sphere can touch (z_k - z_i >=
        // z_c - |b_k| > r_s + R_k): the search is left out, as it would find nothing (the free
        // flight until the run ends).
        const bool clear = clear_of_surface();
        for (std::size_t k = 0; k < K; ++k) {
            ContactBuffers& cb = force_[k];
            std::swap(cb.sphere, cb.previous);
            cb.sphere.clear();
            if (!clear)
                find_contacts(surface_, xk_[k].x(), xk_[k].y(), xk_[k].z(), reach_[k], cb.sphere);
            if (spring_[k].size() < 4 * sp.size()) grow(sp.size());
            const auto nc = static_cast<std::int32_t>(cb.sphere.size());
            sums.candidates += nc;
            sums.contacts += nc;
            double* xi = spring_[k].data();
            for (std::int32_t c = 0; c < nc; ++c) {  // gather
                const std::int32_t i = cb.sphere[c];
                cb.dx[c] = xk_[k].x() - sp.x[i];
                cb.dy[c] = xk_[k].y() - sp.y[i];
                cb.dz[c] = xk_[k].z() - sp.z[i];
                cb.sphere_vz[c] = sp.vz[i];
                cb.xi_x[c] = xi[4 * i];
                cb.xi_y[c] = xi[4 * i + 1];
                cb.xi_z[c] = xi[4 * i + 2];
                cb.kt[c] = xi[4 * i + 3];
                cb.last_touch[i] = state_.step;
                if (sp.on_edge[i]) throw_edge_contact(sp.x[i], sp.y[i]);
                sums.patch_radius2 = kernels::vmax(sums.patch_radius2,
                                                   cb.dx[c] * cb.dx[c] + cb.dy[c] * cb.dy[c]);
            }
            const kernels::ParticleKinematics kin{body_.radius[k], reach_[k],
                                                  {vk_[k].x(), vk_[k].y(), vk_[k].z()},
                                                  {p.w.x(), p.w.y(), p.w.z()}};
            kernels::contact_forces(cb.contact_batch(), nc, laws_.normal, laws_.tangential, kin, dt);
            Vec3 fk = Vec3::Zero();
            for (std::int32_t c = 0; c < nc; ++c) {  // scatter, sums in contact order
                const std::int32_t i = cb.sphere[c];
                xi[4 * i] = cb.xi_x[c];
                xi[4 * i + 1] = cb.xi_y[c];
                xi[4 * i + 2] = cb.xi_z[c];
                xi[4 * i + 3] = cb.kt[c];
                const Vec3 f(cb.fx[c], cb.fy[c], cb.fz[c]);
                fk += f;
                torque += Vec3(cb.tx[c], cb.ty[c], cb.tz[c]);
                add_contact_sums(sums, cb, c);
                // the surface sphere's total and its k* (largest overlap; ties: lowest k)
                const double delta = reach_[k] - std::sqrt(cb.dx[c] * cb.dx[c] +
                                                           cb.dy[c] * cb.dy[c] + cb.dz[c] * cb.dz[c]);
                if (any_touch_[i] != state_.step) {
                    any_touch_[i] = state_.step;
                    touched_.push_back(i);
                    total_[3 * i] = total_[3 * i + 1] = total_[3 * i + 2] = 0.0;
                    best_k_[i] = static_cast<std::int32_t>(k);
                    best_delta_[i] = delta;
                } else if (delta > best_delta_[i]) {
                    best_k_[i] = static_cast<std::int32_t>(k);
                    best_delta_[i] = delta;
                }
                total_[3 * i] += cb.fx[c];
                total_[3 * i + 1] += cb.fy[c];
                total_[3 * i + 2] += cb.fz[c];
            }
            force += fk;
            // (x_k - x_c) x F_k: the arm of the normal and tangential force at the centre of k
            torque += (xk_[k] - p.x).cross(fk);
            // springs of pairs (k, i) that opened
            for (const std::int32_t j : cb.previous)
                if (cb.last_touch[j] != state_.step)
                    xi[4 * j] = xi[4 * j + 1] = xi[4 * j + 2] = xi[4 * j + 3] = 0.0;
        }
        for (const std::int32_t j : touched_before_)  // spheres that no clump sphere touches
            if (any_touch_[j] != state_.step) sp.vz[j] = 0.0;
        p.f = force;
        p.torque = torque;
        sums.omega_dt = checked_omega_dt<Motion>(sums, p.mass, dt, state_.step);
        // 4. second half
        second_half(dt);
        // 5. wear at t_{n+1}: each touched surface sphere i with the total force on it and the
        // geometry and velocity of its k* (docs/model.md section 8)
        for (std::size_t k = 0; k < K; ++k) wear_[k].sphere.clear();
        for (const std::int32_t i : touched_) {
            const auto k = static_cast<std::size_t>(best_k_[i]);
            ContactBuffers& w = wear_[k];
            const auto c = w.sphere.size();
            w.sphere.push_back(i);
            w.fx[c] = total_[3 * i];
            w.fy[c] = total_[3 * i + 1];
            w.fz[c] = total_[3 * i + 2];
            w.dx[c] = xk_[k].x() - sp.x[i];
            w.dy[c] = xk_[k].y() - sp.y[i];
            w.dz[c] = xk_[k].z() - sp.z[i];
        }
        std::int64_t pending = 0;
        for (std::size_t k = 0; k < K; ++k) {
            ContactBuffers& w = wear_[k];
            const auto nw = static_cast<std::int32_t>(w.sphere.size());
            const kernels::WearStep ws =  // the full-step velocity of k's centre
                wear_step(centre_velocity(k), dt, reach_[k], a_s, hardness_, shear_hardness_);
            kernels::flow_increments<true>(w.wear_batch(), nw, ws, laws_.flow, laws_.normal);
            for (std::int32_t c = 0; c < nw; ++c)
                record_wear(sp, w, c, state_, sums, a_s, reach_[k]);
            pending_[k] = nw;
            pending += nw;
        }
        state_.pending = pending;
        end_of_step<true>(state_, sums, dt);
        end_step();
        return sums;
    }

    void finish() {}
    std::int64_t list_builds() const { return 0; }
    double balance_error() const { return detail::balance_error(state_); }

private:
    void grow(std::size_t n) {
        any_touch_.resize(n, -1);
        best_k_.resize(n, 0);
        best_delta_.resize(n, 0.0);
        total_.resize(3 * n, 0.0);
        for (auto& s : spring_) s.resize(4 * n, 0.0);
        for (auto& cb : force_) cb.last_touch.resize(n, -1);
    }

    const Laws laws_;
    Surface& surface_;
    const double hardness_, shear_hardness_;
    std::vector<double> reach_;
    std::vector<ContactBuffers> force_, wear_;  // per clump sphere: its contacts; its k* spheres
    std::vector<std::vector<double>> spring_;   // per clump sphere: xi_x, xi_y, xi_z, kt of i
    std::vector<std::int64_t> pending_;
    std::vector<std::int64_t> any_touch_;       // per surface sphere: last step touched
    std::vector<std::int32_t> best_k_, touched_, touched_before_;
    std::vector<double> best_delta_, total_;
};

}  // namespace wearsim::detail
