// What every step driver shares (engine/src/step/reference_driver.hpp, step_driver.hpp): the
// particle, a run's state and a step's sums, the per-contact buffers of the reference driver,
// the protocols' Motion policies, the scene's laws (ContactLaws), and the pieces of the step
// (the wear step's inputs, the bookkeeping, the guards) that both drivers compute alike.
// Internal to the engine. The step sequence itself is in the drivers.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "util/text.hpp"
#include "wearsim/error.hpp"
#include "wearsim/kernels/batch.hpp"
#include "wearsim/kernels/curved_site.hpp"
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
    std::vector<double> dx, dy, dz, sphere_vz;    // gathered inputs
#define WEARSIM_BUFFER_HISTORY(name, A) std::vector<double> name;
    WEARSIM_CONTACT_HISTORY(WEARSIM_BUFFER_HISTORY, _)  // gathered, updated, scattered
#undef WEARSIM_BUFFER_HISTORY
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
        for (auto* v : {&dx, &dy, &dz, &sphere_vz, &fx, &fy, &fz, &tx, &ty, &tz, &strain_normal,
                        &strain_tangential, &slip_work, &stiffness_work, &normal_stiffness,
                        &lever_work, &dz_normal, &dz_scratch, &dz_work})
            v->resize(capacity);
#define WEARSIM_RESIZE_HISTORY(name, A) name.resize(capacity);
        WEARSIM_CONTACT_HISTORY(WEARSIM_RESIZE_HISTORY, _)
#undef WEARSIM_RESIZE_HISTORY
        vertical.resize(capacity);
        lateral.resize(capacity);
        last_touch.assign(spheres, -1);
    }
    std::size_t capacity() const { return dx.size(); }
    kernels::ContactBatch contact_batch() {
#define WEARSIM_BUFFER_DATA(name, A) name.data(),
        return {dx.data(), dy.data(), dz.data(), sphere_vz.data(),
                WEARSIM_CONTACT_HISTORY(WEARSIM_BUFFER_DATA, _) fx.data(), fy.data(), fz.data(), tx.data(), ty.data(),
                tz.data(), strain_normal.data(), strain_tangential.data(), slip_work.data(),
                stiffness_work.data(), normal_stiffness.data(), lever_work.data()};
#undef WEARSIM_BUFFER_DATA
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

// Largest omega dt a run may take (checked_omega_dt): about 10 steps per oscillation period,
// where velocity Verlet's energy error is still at the percent level.
constexpr double kMaxOmegaDt = 0.6;

// The pile-up still to apply in step 1 of the next step (wear.build_up = "pile_up",
// engine/src/step/build_up.hpp): the ring of the last step's contact and the volumes its flow
// displaced.
struct PendingPile {
    double cx = 0, cy = 0;          // centre of the ring: the particle, horizontally [m]
    double contact_radius2 = 0;     // a^2: the largest (x_p - x_i)^2 + (y_p - y_i)^2 of a contact
    double ex = 0, ey = 0;          // unit horizontal direction of the particle's motion
    double volume_all = 0;          // a_s sum dz iV [m^3]: onto the whole ring
    double volume_ahead = 0;        // a_s sum dz_x iL [m^3]: onto its half ahead
    // a curved target's (build_up.hpp record_curved_pile; unused on the flat): the ring's centre
    // c = (cx, cy, cz), the undisturbed centre of the contact site nearest the particle, its
    // normal n_c, and e = (ex, ey, ez) the particle's unit velocity in the tangent plane of n_c
    // (0 without tangential motion); the volumes are then sum a_i^0 dz
    double cz = 0, nx = 0, ny = 0, nz = 0, ez = 0;
    bool any() const { return volume_all + volume_ahead > 0.0; }
};

// Build-up's rises decided but not yet applied (engine/src/step/build_up.hpp): while the ring
// stays the same, its steps' rises add up here and are applied to its sites at once, before a
// contact could reach one of them or when the ring changes.
struct PileLedger {
    bool open = false;
    double cx = 0, cy = 0, inner2 = 0, outer2 = 0, ex = 0, ey = 0;  // the ring (kernels::PileRing)
    double rise_all = 0, rise_ahead = 0;      // per site of the ring; ahead: in addition [m]
    double strain_all = 0, strain_ahead = 0;  // the strain those rises give
};

// Everything besides the surface arrays that a run needs to go on exactly where it was: the
// particle, the step counter, the energy bookkeeping and (the reference driver's) how many
// contacts' wear is still to be applied: the first `pending` entries of the contact buffers.
// Saved and loaded by engine/src/state/state.cpp, with the driver's PendingWear.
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
    PendingPile pile;                 // build-up still to apply (none without build-up)
    PileLedger ledger;                // and its rises summed but not yet applied
    double removed_volume = 0;        // removed from the surface so far (wear.removal) [m^3]
    // of it, from sites inside a stream's aimed area (Surface::aimed_half; a stream's impact
    // never stops mid-run, so no saved state holds it) [m^3]
    double removed_in_area = 0;
};

// The wear a run still has to apply in step 1 of its next step, as either driver gives it
// for a saved state (engine/src/state/state.cpp) and continues from it (resume): the spheres of the
// last step's contacts, in the driver's order (reference: contact order; fast: lattice-site
// order), with their moves; the work of each move, which the reference driver adds one by one
// (empty from the fast driver, which keeps only the sum); and the sums of the moves and their
// work, which the fast driver adds at once (its lane sums; the reference driver's are in contact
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

// The end of a step in both drivers: the energy terms at t_{n+1} (the contact sums only where
// the driver kept them) and the non-finite guard.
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

// The guards' messages, shared by both drivers.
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
// (both drivers): a step with dynamic motion stops above kMaxOmegaDt.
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

// Contact c's energies and stiffness into the step's sums (the reference driver).
inline void add_contact_sums(StepSums& sums, const ContactBuffers& cb, std::int32_t c) {
    sums.strain_normal += cb.strain_normal[c];
    sums.strain_tangential += cb.strain_tangential[c];
    sums.slip_work += cb.slip_work[c];
    sums.stiffness_work += cb.stiffness_work[c];
    sums.stiffness += cb.normal_stiffness[c];
    sums.lever_work += cb.lever_work[c];
}

// Step 1 of the reference driver: the wear displacements decided at the end of the last step,
// the first `pending` entries of the buffers, applied in contact order (Eq. 9), with the flow
// rule's work of each move (Eqs. 21, 22). The two run sums are added in locals and stored once:
// added in the RunState, each add waits for the last one's store, since the compiler must assume
// that the stores to the surface arrays may alias them (that chain was 14 % of a Fig. 4 step in
// the reference driver). The same additions in the same order: the same bits.
inline void apply_pending_wear(SurfaceArrays& sp, const ContactBuffers& cb, std::int64_t pending,
                               RunState& state, double dt) {
    double* const z = sp.z.data();
    double* const vz = sp.vz.data();
    double applied = state.applied_sum, work = state.energy.wear;
    for (std::int64_t c = 0; c < pending; ++c) {
        const std::int32_t i = cb.sphere[c];
        const double dz = cb.dz_normal[c] + cb.dz_scratch[c];
        z[i] -= dz;
        vz[i] = -dz / dt;
        applied += dz;
        work += cb.dz_work[c];
    }
    state.applied_sum = applied;
    state.energy.wear = work;
}

// The springs of the last step's contacts that did not touch in this one are cleared, and those
// spheres no longer move (the half-space response).
inline void clear_opened_contacts(SurfaceArrays& sp, ContactBuffers& cb, std::int64_t step) {
    for (const std::int32_t j : cb.previous) {
        if (cb.last_touch[j] != step) {
            sp.for_each_history_array([&](std::vector<double>& v) { v[j] = 0.0; });
            sp.vz[j] = 0.0;
        }
    }
}

// Step 5's bookkeeping of the reference driver's responses, contact by contact over one loop:
// each contact's wear into its sphere's columns and the run's sums, the flow counts and the
// load-bearing areas (Eqs. 19, 20, A.1). The sums are kept in this local book and stored by
// close() after the loop, and the columns' data pointers are taken once: in the RunState and
// StepSums every add would wait for the last one's store, and the flow flags' byte stores (which
// may alias anything) would reload every pointer per contact (18 % of a Fig. 4 step in the
// reference driver). The same additions in the same order: the same bits.
class WearBook {
public:
    WearBook(SurfaceArrays& sp, RunState& state, StepSums& sums, double area_per_sphere,
             double reach)
        : state_(state), sums_(sums), wear_normal_(sp.wear_normal.data()),
          wear_scratch_(sp.wear_scratch.data()), flow_vertical_(sp.flow_vertical.data()),
          flow_lateral_(sp.flow_lateral.data()), area_per_sphere_(area_per_sphere), reach_(reach),
          normal_(state.wear_normal_sum), scratch_(state.wear_scratch_sum),
          vertical_(sums.flowing_vertical), lateral_(sums.flowing_lateral),
          area_contact_(sums.area_contact), area_vertical_(sums.area_vertical),
          area_lateral_(sums.area_lateral) {}

    // Contact c of `cb` on the flat: the site's area a_s, its gap z_p - z_i in cb.dz.
    void record(const ContactBuffers& cb, std::int32_t c) {
        record_site(cb, c, area_per_sphere_, cb.dz[c]);
    }
    // Contact c of `cb` on a site of area `site_area` (a_i^0 on a curved site) at the normal gap
    // `gap` (g_i = (x_p - x_i) . n_i there).
    [[gnu::always_inline]] void record_site(const ContactBuffers& cb, std::int32_t c,
                                            double site_area, double gap) {
        const std::int32_t i = cb.sphere[c];
        const double dzn = cb.dz_normal[c], dzs = cb.dz_scratch[c];
        const std::uint8_t v = cb.vertical[c], l = cb.lateral[c];
        wear_normal_[i] += dzn;
        wear_scratch_[i] += dzs;
        flow_vertical_[i] = v;
        flow_lateral_[i] = l;
        normal_ += dzn;
        scratch_ += dzs;
        vertical_ += v;
        lateral_ += l;
        const double area = kernels::effective_area(site_area, reach_, gap);  // Eq. A.1
        area_contact_ += area;
        area_vertical_ += v ? area : 0.0;
        area_lateral_ += l ? area : 0.0;
    }
    // The sums into the RunState and StepSums (after the loop).
    void close() {
        state_.wear_normal_sum = normal_;
        state_.wear_scratch_sum = scratch_;
        sums_.flowing_vertical = vertical_;
        sums_.flowing_lateral = lateral_;
        sums_.area_contact = area_contact_;
        sums_.area_vertical = area_vertical_;
        sums_.area_lateral = area_lateral_;
    }

private:
    RunState& state_;
    StepSums& sums_;
    double* const wear_normal_;
    double* const wear_scratch_;
    std::uint8_t* const flow_vertical_;
    std::uint8_t* const flow_lateral_;
    const double area_per_sphere_, reach_;
    double normal_, scratch_;
    int vertical_, lateral_;
    double area_contact_, area_vertical_, area_lateral_;
};

// ---- the sites' evaluators -------------------------------------------------------------------
// The step loops are templated on the kind of site they run on (docs/shapes.md), in the manner of
// HOOMD's PotentialPair<Evaluator>: FlatSite, the paper's lattice, every site with the normal +z
// (each loop as it was: no branch, no column for a curved site), or CurvedSite, a cylinder's or
// a sphere's (Surface::curved), each site with its own normal n_i and area a_i^0, searched on
// the shape's lattice, worn along -n_i by the law in its local frame (kernels/curved_site.hpp).
struct FlatSite {
    static constexpr bool curved = false;
};
struct CurvedSite {
    static constexpr bool curved = true;
};
// Whether a driver (or a response) runs on curved sites.
template <class T>
constexpr bool on_curved_sites() {
    if constexpr (requires { T::kCurvedSites; })
        return T::kCurvedSites;
    else
        return false;
}

// Contact c's terms into the reference buffers (as kernels::contact_forces stores them).
inline void store_contact_terms(ContactBuffers& cb, std::int32_t c, const kernels::ContactTerms& t) {
    cb.fx[c] = t.fx;
    cb.fy[c] = t.fy;
    cb.fz[c] = t.fz;
    cb.tx[c] = t.tx;
    cb.ty[c] = t.ty;
    cb.tz[c] = t.tz;
    cb.lever_work[c] = t.lever_work;
    cb.strain_normal[c] = t.strain_normal;
    cb.strain_tangential[c] = t.strain_tangential;
    cb.slip_work[c] = t.slip_work;
    cb.stiffness_work[c] = t.stiffness_work;
    cb.normal_stiffness[c] = t.normal_stiffness;
}

// Step 1 on curved sites (the reference driver): each move of the last step along -n_i, the
// site's wear velocity along n_i, the applied volume a_i^0 ds (CurvedSites::applied_volume), and
// the searches' bound `sink`.
inline void apply_pending_curved_wear(Surface& surface, const ContactBuffers& cb,
                                      std::int64_t pending, RunState& state, double dt) {
    SurfaceArrays& sp = surface.spheres;
    CurvedSites& cs = surface.curved;
    for (std::int64_t c = 0; c < pending; ++c) {
        const std::int32_t i = cb.sphere[c];
        const double dz = cb.dz_normal[c] + cb.dz_scratch[c];
        sp.x[i] -= dz * cs.nx[i];
        sp.y[i] -= dz * cs.ny[i];
        sp.z[i] -= dz * cs.nz[i];
        sp.vz[i] = -dz / dt;  // (the velocity along n_i)
        state.applied_sum += dz;
        cs.applied_volume += cs.area[i] * dz;
        state.energy.wear += cb.dz_work[c];
        cs.sink = std::max(cs.sink, sp.wear_normal[i] + sp.wear_scratch[i]);
    }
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

// The scene's constants of the wear law, as both drivers use them.
struct StepConstants {
    double reach;           // r = R_p + r_s: contact distance
    double hardness;        // H
    double shear_hardness;  // mu_a H
    explicit StepConstants(const Scene& scene)
        : reach(scene.projectile.radius + scene.surface.sphere_radius),
          hardness(scene.surface.hardness),
          shear_hardness(scene.surface.shear_hardness_ratio * scene.surface.hardness) {}
};

}  // namespace wearsim::detail
