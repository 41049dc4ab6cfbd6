// The reference step loop of every protocol (impact, indentation, scratch; run.step_loop =
// "reference"), against which the fast loop (list_stepper.hpp) is checked: internal to the
// engine.
//
// Time stepping is LAMMPS's velocity Verlet with the wear update of the paper's `fix move`
// (docs/model.md section 4, "Time stepping"). Step n -> n+1:
//   1. each sphere that the wear evaluation of step n made flow moves down by its dz_i(t_n)
//      and has the velocity -dz_i/dt, which the contact law sees;
//   2. the particle's first half step (Motion: free velocity Verlet, prescribed velocity, or
//      prescribed x with z free under a load);
//   3. contact forces at t_{n+1}: find_contacts -> gather -> kernels -> scatter; the springs of
//      contacts that opened are cleared;
//   4. the particle's second half step, and the external work of the step;
//   5. wear evaluation (Eqs. 4-9) from the forces, positions and full-step velocity at t_{n+1};
//      its displacements are applied in step 1 of the next step.
// Stepper is a template on the scene's laws (ContactLaws: normal, tangential, flow rule), and
// its step on the protocol's Motion, so that each scene's loop carries only what it needs.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "util/text.hpp"
#include "wearsim/error.hpp"
#include "wearsim/kernels/batch.hpp"
#include "wearsim/kernels/energy.hpp"
#include "wearsim/results.hpp"
#include "wearsim/scene.hpp"
#include "lattice/surface.hpp"
#include "step/laws.hpp"

namespace wearsim::detail {

using Vec3 = Eigen::Vector3d;

struct Particle {
    double radius = 0, mass = 0, inertia = 0;
    Vec3 x = Vec3::Zero(), v = Vec3::Zero(), w = Vec3::Zero();  // position, velocity, spin
    Vec3 f = Vec3::Zero(), torque = Vec3::Zero();  // contact force and torque, current step
};

// The scene's particle at the origin, at rest: R_p, m = rho 4/3 pi R_p^3, I = 2/5 m R_p^2 (a
// solid sphere). Every protocol starts from it and sets its position and motion.
inline Particle particle_at_rest(const Scene& scene) {
    Particle p;
    p.radius = scene.projectile.radius;
    p.mass = particle_mass(scene);
    p.inertia = 0.4 * p.mass * p.radius * p.radius;
    return p;
}

// Per-contact buffers of one step, structure of arrays, allocated once per run (capacity: the
// most spheres the footprint box can hold). Index c runs over the contacts of the step.
struct ContactBuffers {
    std::vector<std::int32_t> sphere, previous;  // sphere indices: this step, last step
    std::vector<double> dx, dy, dz, sphere_vz, xi_x, xi_y, xi_z, kt;  // gathered inputs
    std::vector<double> fx, fy, fz, tx, ty, tz;                       // forces, torques
    std::vector<double> strain_normal, strain_tangential, slip_work, stiffness_work;
    std::vector<double> normal_stiffness;         // dF_n/d(delta) [N/m]
    std::vector<double> lever_work;               // [J]
    std::vector<double> dz_normal, dz_scratch;    // wear displacement to apply next step [m]
    std::vector<double> dz_work;                  // work of the force over that move [J]
    std::vector<std::uint8_t> vertical, lateral;  // flow flags iV, iL
    std::vector<std::int64_t> last_touch;         // per sphere: last step in contact

    ContactBuffers(std::size_t capacity, std::size_t spheres) {
        for (auto* v : {&sphere, &previous}) v->reserve(capacity);
        for (auto* v : {&dx, &dy, &dz, &sphere_vz, &xi_x, &xi_y, &xi_z, &kt, &fx, &fy, &fz, &tx,
                        &ty, &tz, &strain_normal, &strain_tangential, &slip_work,
                        &stiffness_work, &normal_stiffness, &lever_work, &dz_normal, &dz_scratch,
                        &dz_work})
            v->resize(capacity);
        vertical.resize(capacity);
        lateral.resize(capacity);
        last_touch.assign(spheres, -1);
    }
    std::size_t capacity() const { return dx.size(); }
    kernels::ContactBatch contact_batch() {
        return {dx.data(), dy.data(), dz.data(), sphere_vz.data(), xi_x.data(), xi_y.data(),
                xi_z.data(), kt.data(), fx.data(), fy.data(), fz.data(), tx.data(), ty.data(),
                tz.data(), strain_normal.data(), strain_tangential.data(), slip_work.data(),
                stiffness_work.data(), normal_stiffness.data(), lever_work.data()};
    }
    kernels::WearBatch wear_batch() {
        return {fx.data(),       fy.data(),         fz.data(),     dz.data(),
                dz_normal.data(), dz_scratch.data(), vertical.data(), lateral.data(),
                dz_work.data(),  dx.data(),         dy.data()};
    }
};

// What one step found: counts, energies of the current contacts, load-bearing areas.
struct StepSums {
    int contacts = 0, flowing_vertical = 0, flowing_lateral = 0;
    int candidates = 0;  // spheres the contact test looked at
    double strain_normal = 0, strain_tangential = 0, slip_work = 0, stiffness_work = 0;
    double lever_work = 0;
    double area_vertical = 0;  // A_V,LB = sum a_i iV (Eq. 19; A_ind in indentation)
    double area_lateral = 0;   // A_L,LB = sum a_i iL (Eq. 20)
    double area_contact = 0;   // sum a_i over the contacts (A_z)
    double stiffness = 0;      // sum of the contacts' normal spring constants [N/m]
    double omega_dt = 0;       // sqrt(stiffness / m) dt
    double patch_radius2 = 0;  // max over the contacts of (x_p - x_i)^2 + (y_p - y_i)^2 [m^2]
};

// Largest omega dt a run may take (see Stepper::step): about 10 steps per oscillation period,
// where velocity Verlet's energy error is still at the percent level.
constexpr double kMaxOmegaDt = 0.6;

// Everything besides the surface arrays that a run needs to go on exactly where it was: the
// particle, the step counter, the energy bookkeeping and (the reference loop's) how many
// contacts' wear is still to be applied: the first `pending` entries of the contact buffers.
// Saved and loaded by engine/src/state/state.cpp, with the loop's PendingWear.
struct RunState {
    Particle particle;
    std::int64_t step = 0;
    double time = 0;
    EnergyTerms energy;
    double initial_energy = 0;        // E_0 of the balance
    double wear_normal_sum = 0;       // sum of dz iV [m]
    double wear_scratch_sum = 0;      // sum of dz_x iL [m]
    double applied_sum = 0;           // sum of applied displacements [m]
    std::int64_t pending = 0;         // contacts of the last step whose dz is still to apply
};

// The wear a run still has to apply in step 1 of its next step, as either step loop gives it
// for a saved state (engine/src/state/state.cpp) and continues from it (resume): the spheres of the
// last step's contacts, in the loop's order (reference: contact order; fast: lattice-site
// order), with their moves; the work of each move, which the reference loop adds one by one
// (empty from the fast loop, which keeps only the sum); and the sums of the moves and their
// work, which the fast loop adds at once (its lane sums; the reference loop's are in contact
// order).
struct PendingWear {
    std::vector<std::int32_t> sphere;          // surface index
    std::vector<double> dz_normal, dz_scratch;  // dz iV, dz_x iL [m]
    std::vector<double> work;                   // F_z,i dz per contact [J], or empty
    double normal = 0, scratch = 0, work_sum = 0;  // sums of dz iV, dz_x iL [m], F_z dz [J]
};

[[noreturn]] inline void throw_non_finite(std::int64_t step, double dt) {
    throw RunError("the particle state became non-finite at step " + std::to_string(step) +
                   "; reduce the time step (now " + shortest_number(dt) + " s)");
}

// The end of a step in both loops: the energy terms at t_{n+1} (the contact sums only where
// the loop kept them) and the non-finite guard.
template <bool KeepEnergy>
inline void end_of_step(RunState& state, const StepSums& sums, double dt) {
    const Particle& p = state.particle;
    EnergyTerms& e = state.energy;
    e.kinetic_translational = kernels::kinetic_energy(p.mass, p.v.x(), p.v.y(), p.v.z());
    e.kinetic_rotational = kernels::rotational_energy(p.inertia, p.w.x(), p.w.y(), p.w.z());
    if constexpr (KeepEnergy) {
        e.strain_normal = sums.strain_normal;
        e.strain_tangential = sums.strain_tangential;
        e.friction += sums.slip_work;
        e.stiffness_work += sums.stiffness_work;
        e.lever_work += sums.lever_work;
    }
    // (applied_sum too: a state loaded with huge, finite wear sums can overflow it; found by
    // fuzz_state)
    if (!(p.x.allFinite() && p.v.allFinite() && p.w.allFinite() && std::isfinite(state.applied_sum)))
        throw_non_finite(state.step, dt);
}

// |E - E_0 - W_ext - W_model| / max(E_0, W_ext) now (docs/model.md section 5), W_model the
// contact law's own sources (stiffness and lever work).
inline double balance_error(const RunState& state) {
    const EnergyTerms& e = state.energy;
    return kernels::balance_error(e.total(), state.initial_energy, e.external_work,
                                  e.stiffness_work + e.lever_work);
}

inline std::string format_position(double x, double y) {
    std::ostringstream s;
    s.precision(4);
    s << "(" << x * 1e3 << " mm, " << y * 1e3 << " mm)";
    return s.str();
}

// The guards' messages, shared by both step loops (this one and list_stepper.hpp).
[[noreturn]] inline void throw_edge_contact(double x, double y) {
    throw RunError("the contact reached the edge of the surface patch at sphere " +
                   format_position(x, y) +
                   ": the result would be wrong; enlarge surface.rows / surface.columns or move "
                   "the aim away from the edge");
}
[[noreturn]] inline void throw_time_step_too_large(double dt, double omega_dt, int contacts,
                                                   std::int64_t step) {
    std::ostringstream m;
    m << "the time step " << dt << " s is too large for the contact stiffness at step " << step
      << " (" << contacts << " contacts, omega dt = " << omega_dt
      << "; velocity Verlet needs it well below 2): use a time step of at most "
      << 0.2 * dt / omega_dt << " s (omega dt = 0.2)";
    throw RunError(m.str());
}

// omega dt = sqrt(sum k_n / m) dt of the particle on its contacts, and the stability guard on it
// (both loops): a step with dynamic motion stops above kMaxOmegaDt.
template <class Motion>
inline double checked_omega_dt(const StepSums& sums, double mass, double dt, std::int64_t step) {
    const double omega_dt = std::sqrt(sums.stiffness / mass) * dt;
    if (Motion::dynamic && omega_dt > kMaxOmegaDt)
        throw_time_step_too_large(dt, omega_dt, sums.contacts, step);
    return omega_dt;
}

// The step's inputs of the flow rule shared by all contacts (Eqs. 4, 5): |V_z| dt when moving
// down, the horizontal advance |V_h| dt and the unit vector e of V_h, from the full-step
// velocity v. |V_h| is sqrt(v_x^2 + v_y^2), not std::hypot, a libm call that guards against an
// overflow no velocity here comes near and cost 10 % of a Fig. 5 step.
inline kernels::WearStep wear_step(const Vec3& v, double dt, double reach, double area_per_sphere,
                                   double hardness, double shear_hardness) {
    const double vh = std::sqrt(v.x() * v.x() + v.y() * v.y());
    const double ex = vh > 0.0 ? v.x() / vh : 0.0, ey = vh > 0.0 ? v.y() / vh : 0.0;
    return {reach, area_per_sphere, hardness, shear_hardness,
            kernels::vertical_increment(v.z(), dt), vh * dt, ex, ey};
}

// Contact c's energies and stiffness into the step's sums (reference and clump loops).
inline void add_contact_sums(StepSums& sums, const ContactBuffers& cb, std::int32_t c) {
    sums.strain_normal += cb.strain_normal[c];
    sums.strain_tangential += cb.strain_tangential[c];
    sums.slip_work += cb.slip_work[c];
    sums.stiffness_work += cb.stiffness_work[c];
    sums.stiffness += cb.normal_stiffness[c];
    sums.lever_work += cb.lever_work[c];
}

// Step 1 of the reference and half-space loops: the wear displacements decided at the end of
// the last step, the first `state.pending` entries of the buffers, applied in contact order
// (Eq. 9), with the flow rule's work of each move (Eqs. 21, 22).
inline void apply_pending_wear(SurfaceArrays& sp, const ContactBuffers& cb, RunState& state,
                               double dt) {
    for (std::int64_t c = 0; c < state.pending; ++c) {
        const std::int32_t i = cb.sphere[c];
        const double dz = cb.dz_normal[c] + cb.dz_scratch[c];
        sp.z[i] -= dz;
        sp.vz[i] = -dz / dt;
        state.applied_sum += dz;
        state.energy.wear += cb.dz_work[c];
    }
}

// The springs of the last step's contacts that did not touch in this one are cleared, and those
// spheres no longer move (reference and half-space loops).
inline void clear_opened_contacts(SurfaceArrays& sp, ContactBuffers& cb, std::int64_t step) {
    for (const std::int32_t j : cb.previous) {
        if (cb.last_touch[j] != step) {
            sp.xi_x[j] = sp.xi_y[j] = sp.xi_z[j] = sp.kt[j] = 0.0;
            sp.vz[j] = 0.0;
        }
    }
}

// Step 5's bookkeeping of contact c of the reference and half-space loops: its wear into the
// sphere's and the run's sums, the flow counts and the load-bearing areas (Eqs. 19, 20, A.1).
inline void record_wear(SurfaceArrays& sp, const ContactBuffers& cb, std::int32_t c,
                        RunState& state, StepSums& sums, double area_per_sphere, double reach) {
    const std::int32_t i = cb.sphere[c];
    sp.wear_normal[i] += cb.dz_normal[c];
    sp.wear_scratch[i] += cb.dz_scratch[c];
    sp.flow_vertical[i] = cb.vertical[c];
    sp.flow_lateral[i] = cb.lateral[c];
    state.wear_normal_sum += cb.dz_normal[c];
    state.wear_scratch_sum += cb.dz_scratch[c];
    sums.flowing_vertical += cb.vertical[c];
    sums.flowing_lateral += cb.lateral[c];
    const double area = kernels::effective_area(area_per_sphere, reach, cb.dz[c]);  // Eq. A.1
    sums.area_contact += area;
    sums.area_vertical += cb.vertical[c] ? area : 0.0;
    sums.area_lateral += cb.lateral[c] ? area : 0.0;
}

// ---- particle motion, one policy per protocol ------------------------------------------------

// Impact: free translation and rotation, velocity Verlet (LAMMPS fix nve/sphere).
struct FreeMotion {
    static constexpr bool dynamic = true;  // the contact forces move the particle
    void first_half(Particle& p, double dt) {
        p.v += (0.5 * dt / p.mass) * p.f;
        p.x += dt * p.v;
        p.w += (0.5 * dt / p.inertia) * p.torque;
    }
    double second_half(Particle& p, double dt) {
        p.v += (0.5 * dt / p.mass) * p.f;
        p.w += (0.5 * dt / p.inertia) * p.torque;
        return 0.0;  // no external work
    }
};

// Indentation: the whole velocity is prescribed (LAMMPS fix move linear), no rotation. What
// holds it supplies -F, so its work over the step is -(F_n + F_n+1)/2 . v dt (trapezoid).
struct PrescribedVelocity {
    static constexpr bool dynamic = false;
    Vec3 force_before = Vec3::Zero();
    void first_half(Particle& p, double dt) {
        force_before = p.f;
        p.x += dt * p.v;
    }
    double second_half(Particle& p, double dt) {
        return -0.5 * (force_before + p.f).dot(p.v) * dt;
    }
};

// Scratch: x at the prescribed speed, y fixed, no rotation, z free under the constant downward
// load (LAMMPS fix move variable with z NULL + fix addforce). External work: the x constraint's
// -(F_x,n + F_x,n+1)/2 V_x dt plus the load's -load (z_n+1 - z_n).
struct ScratchMotion {
    static constexpr bool dynamic = true;  // z
    double load = 0;  // downward force on the indenter [N]
    double force_x_before = 0, z_before = 0;
    void first_half(Particle& p, double dt) {
        force_x_before = p.f.x();
        z_before = p.x.z();
        p.v.z() += 0.5 * dt * (p.f.z() - load) / p.mass;
        p.x.x() += dt * p.v.x();
        p.x.z() += dt * p.v.z();
    }
    double second_half(Particle& p, double dt) {
        p.v.z() += 0.5 * dt * (p.f.z() - load) / p.mass;
        return -0.5 * (force_x_before + p.f.x()) * p.v.x() * dt - load * (p.x.z() - z_before);
    }
};

// ---- the step ----------------------------------------------------------------------------------

// Steps 1 to the contact search of step 3, shared by the reference and half-space loops: the
// step counter and time, the last step's wear applied, the particle's first half step, and the
// spheres within `reach` of it in cb.sphere (in site order; the last step's in cb.previous).
template <class Motion>
void begin_step(Surface& surface, ContactBuffers& cb, RunState& state, Motion& motion, double dt,
                double reach) {
    SurfaceArrays& sp = surface.spheres;
    Particle& p = state.particle;
    ++state.step;
    state.time += dt;
    apply_pending_wear(sp, cb, state, dt);  // 1. (Eq. 9)
    motion.first_half(p, dt);               // 2.
    std::swap(cb.sphere, cb.previous);      // 3. contacts at t_{n+1}
    cb.sphere.clear();
    find_contacts(surface, p.x.x(), p.x.y(), p.x.z(), reach, cb.sphere);
    if (cb.last_touch.size() < sp.size()) cb.last_touch.resize(sp.size(), -1);  // unbounded
}

// The scene's constants of the wear law, as both step loops use them.
struct StepConstants {
    double reach;           // r = R_p + r_s: contact distance
    double hardness;        // H
    double shear_hardness;  // mu_a H
    explicit StepConstants(const Scene& scene)
        : reach(scene.projectile.radius + scene.surface.sphere_radius),
          hardness(scene.surface.hardness),
          shear_hardness(scene.surface.shear_hardness_ratio * scene.surface.hardness) {}
};

template <class Laws>
class Stepper {
public:
    Stepper(const Scene& scene, Surface& surface, const Laws& laws, RunState& state,
            ContactBuffers& buffers)
        : k_(scene), laws_(laws), surface_(surface), state_(state), cb_(buffers) {}

    double reach() const { return k_.reach; }

    template <class Motion>
    StepSums step(Motion& motion, double dt) {
        SurfaceArrays& sp = surface_.spheres;
        Particle& p = state_.particle;
        const double a_s = surface_.area_per_sphere;
        // 1. apply the wear displacements decided at the end of the last step, 2. first half
        // step of the particle, 3. contacts and forces at t_{n+1}
        begin_step(surface_, cb_, state_, motion, dt, k_.reach);
        StepSums sums;
        const auto nc = static_cast<std::int32_t>(cb_.sphere.size());
        sums.candidates = nc;  // (the grid search's tests are not counted)
        sums.contacts = nc;
        for (std::int32_t c = 0; c < nc; ++c) {  // gather
            const std::int32_t i = cb_.sphere[c];
            cb_.dx[c] = p.x.x() - sp.x[i];
            cb_.dy[c] = p.x.y() - sp.y[i];
            cb_.dz[c] = p.x.z() - sp.z[i];
            cb_.sphere_vz[c] = sp.vz[i];
            cb_.xi_x[c] = sp.xi_x[i];
            cb_.xi_y[c] = sp.xi_y[i];
            cb_.xi_z[c] = sp.xi_z[i];
            cb_.kt[c] = sp.kt[i];
            cb_.last_touch[i] = state_.step;
            if (sp.on_edge[i]) throw_edge_contact(sp.x[i], sp.y[i]);
            sums.patch_radius2 = kernels::vmax(sums.patch_radius2,
                                               cb_.dx[c] * cb_.dx[c] + cb_.dy[c] * cb_.dy[c]);
        }
        const kernels::ParticleKinematics kin{
            p.radius, k_.reach, {p.v.x(), p.v.y(), p.v.z()}, {p.w.x(), p.w.y(), p.w.z()}};
        kernels::contact_forces(cb_.contact_batch(), nc, laws_.normal, laws_.tangential, kin, dt);
        Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
        for (std::int32_t c = 0; c < nc; ++c) {  // scatter the springs, sum in contact order
            const std::int32_t i = cb_.sphere[c];
            sp.xi_x[i] = cb_.xi_x[c];
            sp.xi_y[i] = cb_.xi_y[c];
            sp.xi_z[i] = cb_.xi_z[c];
            sp.kt[i] = cb_.kt[c];
            force += Vec3(cb_.fx[c], cb_.fy[c], cb_.fz[c]);
            torque += Vec3(cb_.tx[c], cb_.ty[c], cb_.tz[c]);
            add_contact_sums(sums, cb_, c);
        }
        clear_opened_contacts(sp, cb_, state_.step);
        p.f = force;
        p.torque = torque;

        // The particle on its contacts is a spring-mass system of angular frequency
        // omega = sqrt(sum k_n / m); velocity Verlet is stable for omega dt < 2 and accurate
        // only well below it.
        sums.omega_dt = checked_omega_dt<Motion>(sums, p.mass, dt, state_.step);

        // 4. second half step and the external work of the step
        state_.energy.external_work += motion.second_half(p, dt);

        // 5. wear evaluation at t_{n+1} (Eqs. 4-9)
        const kernels::WearStep ws =
            wear_step(p.v, dt, k_.reach, a_s, k_.hardness, k_.shear_hardness);
        // the flow rule reads x_p - x_i from dx, dy, dz: the positions of the force pass
        kernels::flow_increments<true>(cb_.wear_batch(), nc, ws, laws_.flow, laws_.normal);
        for (std::int32_t c = 0; c < nc; ++c) record_wear(sp, cb_, c, state_, sums, a_s, k_.reach);
        state_.pending = nc;

        end_of_step<true>(state_, sums, dt);
        return sums;
    }

    void finish() {}  // the surface arrays are always complete
    std::int64_t list_builds() const { return 0; }

    // The wear still to apply (PendingWear): the last step's contacts in contact order.
    PendingWear pending_wear() const {
        PendingWear w;
        const auto n = static_cast<std::ptrdiff_t>(state_.pending);
        w.sphere.assign(cb_.sphere.begin(), cb_.sphere.begin() + n);
        w.dz_normal.assign(cb_.dz_normal.begin(), cb_.dz_normal.begin() + n);
        w.dz_scratch.assign(cb_.dz_scratch.begin(), cb_.dz_scratch.begin() + n);
        w.work.assign(cb_.dz_work.begin(), cb_.dz_work.begin() + n);
        for (std::ptrdiff_t c = 0; c < n; ++c) {
            w.normal += w.dz_normal[c];
            w.scratch += w.dz_scratch[c];
            w.work_sum += w.work[c];
        }
        return w;
    }
    // Goes on from a saved state's pending wear (either loop's): step 1 applies it. From the
    // fast loop there is no work per contact: the first contact carries the sum.
    void resume(const PendingWear& w) {
        const std::size_t n = w.sphere.size();
        if (n > cb_.capacity())
            throw RunError("saved state: it holds more contacts than the indenter can have");
        cb_.sphere.assign(w.sphere.begin(), w.sphere.end());
        for (std::size_t c = 0; c < n; ++c) {
            cb_.dz_normal[c] = w.dz_normal[c];
            cb_.dz_scratch[c] = w.dz_scratch[c];
            cb_.dz_work[c] = !w.work.empty() ? w.work[c] : c == 0 ? w.work_sum : 0.0;
        }
        state_.pending = static_cast<std::int64_t>(n);
    }

    // |E - E_0 - W_ext - W_model| / max(E_0, W_ext) now (docs/model.md section 5), W_model the
    // contact law's own sources (stiffness and lever work).
    double balance_error() const { return detail::balance_error(state_); }

private:
    const StepConstants k_;
    const Laws laws_;
    Surface& surface_;
    RunState& state_;
    ContactBuffers& cb_;
};

}  // namespace wearsim::detail
