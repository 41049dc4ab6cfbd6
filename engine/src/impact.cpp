// Impact protocol (MODEL.md sections 2-5; paper Secs. 2, 4.1, 4.2, 4.4).
//
// Time stepping is LAMMPS's velocity Verlet with the wear update of the paper's `fix move`
// (anchors/lammps/NOTES.md, "Time stepping"). Step n -> n+1:
//   1. each sphere that the wear evaluation of step n made flow moves down by its dz_i(t_n);
//   2. particle: v += dt/2 F/m, x += dt v, w += dt/2 T/I;
//   3. contact forces at t_{n+1} from the new positions (half-step velocities drive the
//      tangential springs, as in LAMMPS's pair granular);
//   4. v += dt/2 F/m, w += dt/2 T/I;
//   5. wear evaluation (Eqs. 4-9) from the forces, positions and full-step velocity at t_{n+1};
//      its displacements are applied in step 1 of the next step.
// The inner loop is one template instantiated per tangential law (Mindlin or none) and flow
// rule, so that a scene pays for no branch it does not need.
#include "wearsim/impact.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "wearsim/error.hpp"
#include "wearsim/kernels/batch.hpp"
#include "wearsim/kernels/contact.hpp"
#include "wearsim/kernels/energy.hpp"
#include "wearsim/kernels/wear.hpp"
#include "wearsim/surface.hpp"

namespace wearsim {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

struct Particle {
    double radius, mass, inertia;
    Vec3 x, v, w;    // position, velocity, angular velocity
    Vec3 f, torque;  // total contact force and torque at the current step
};

// Per-contact buffers of one step, structure of arrays, allocated once per run (capacity: the
// most spheres the footprint box can hold). Index c runs over the contacts of the step.
struct ContactBuffers {
    std::vector<std::int32_t> sphere, previous;  // sphere indices: this step, last step
    std::vector<double> dx, dy, dz, sphere_vz, xi_x, xi_y, xi_z, kt;        // gathered inputs
    std::vector<double> fx, fy, fz, tx, ty, tz;                             // forces, torques
    std::vector<double> strain_normal, strain_tangential, slip_work, stiffness_work;
    std::vector<double> dz_normal, dz_scratch;   // wear displacement to apply next step [m]
    std::vector<std::uint8_t> vertical, lateral; // flow flags iV, iL
    std::vector<std::int64_t> last_touch;        // per sphere: last step in contact

    ContactBuffers(std::size_t capacity, std::size_t spheres) {
        for (auto* v : {&sphere, &previous}) v->reserve(capacity);
        for (auto* v : {&dx, &dy, &dz, &sphere_vz, &xi_x, &xi_y, &xi_z, &kt, &fx, &fy, &fz, &tx,
                        &ty, &tz, &strain_normal, &strain_tangential, &slip_work,
                        &stiffness_work, &dz_normal, &dz_scratch})
            v->resize(capacity);
        vertical.resize(capacity);
        lateral.resize(capacity);
        last_touch.assign(spheres, -1);
    }
    kernels::ContactBatch contact_batch() {
        return {dx.data(), dy.data(), dz.data(), sphere_vz.data(), xi_x.data(), xi_y.data(),
                xi_z.data(), kt.data(), fx.data(), fy.data(), fz.data(), tx.data(), ty.data(),
                tz.data(), strain_normal.data(), strain_tangential.data(), slip_work.data(),
                stiffness_work.data()};
    }
    kernels::WearBatch wear_batch() {
        return {fx.data(), fy.data(), fz.data(), dz.data(), dz_normal.data(), dz_scratch.data(),
                vertical.data(), lateral.data()};
    }
};

struct StepSums {
    int contacts = 0, flowing_vertical = 0, flowing_lateral = 0;
    double strain_normal = 0, strain_tangential = 0, slip_work = 0, stiffness_work = 0;
};

std::string format_position(double x, double y) {
    std::ostringstream s;
    s.precision(4);
    s << "(" << x * 1e3 << " mm, " << y * 1e3 << " mm)";
    return s.str();
}

template <class Tangential, bool Lateral>
ImpactResult integrate(const Scene& scene, Surface& surface, const Tangential& tangential,
                       HistoryObserver* history) {
    const auto t_start = std::chrono::steady_clock::now();
    const SurfaceSpec& ss = scene.surface;
    const ContactMaterial cm = contact_material(scene);
    const auto normal = kernels::HertzNormal::from(cm.effective_modulus, cm.effective_radius);
    const double dt = time_step(scene);
    const double rs = ss.sphere_radius;
    const double reach = scene.projectile.radius + rs;  // r = R_p + r_s: contact distance
    const double a_s = surface.area_per_sphere;
    const double hardness = ss.hardness;
    const double shear_hardness = ss.shear_hardness_ratio * ss.hardness;
    SurfaceArrays& sp = surface.spheres;

    Particle p;
    p.radius = scene.projectile.radius;
    p.mass = particle_mass(scene);
    p.inertia = 0.4 * p.mass * p.radius * p.radius;
    {
        // Start with the lowest point start_gap above the sphere tops, on the line through
        // (aim_x, aim_y, R_p + r_s). A normal impact gets exactly zero horizontal motion.
        const double th = scene.impact.angle, speed = scene.impact.speed;
        const bool normal_impact = std::abs(th - kPi / 2) < 1e-12;
        const double gap = scene.run.start_gap;
        const double cot = normal_impact ? 0.0 : std::cos(th) / std::sin(th);
        p.x = Vec3(scene.impact.aim[0] - gap * cot, scene.impact.aim[1], reach + gap);
        p.v = Vec3(normal_impact ? 0.0 : speed * std::cos(th), 0.0, -speed * std::sin(th));
        p.w.setZero();
        p.f.setZero();
        p.torque.setZero();
    }

    ContactBuffers cb(static_cast<std::size_t>(surface.grid.max_in_box(reach)), sp.size());
    ImpactResult res;
    res.dt = dt;
    EnergyTerms energy;
    energy.kinetic_translational = kernels::kinetic_energy(p.mass, p.v.x(), p.v.y(), p.v.z());
    res.energy_initial = energy;
    const double e0 = energy.total();
    double wear_normal_sum = 0, wear_scratch_sum = 0, applied_sum = 0;
    std::int64_t first_contact = -1, last_contact = -1;
    std::size_t pending = 0;  // contacts of the last step whose dz is still to be applied
    const double z_floor = -2.0 * rs - 2.0 * p.radius;  // centre below this: passed through

    auto sample = [&](std::int64_t step, const StepSums& sums) {
        HistorySample h;
        h.step = step;
        h.time = static_cast<double>(step) * dt;
        for (int k = 0; k < 3; ++k) {
            h.position[k] = p.x[k];
            h.velocity[k] = p.v[k];
            h.angular_velocity[k] = p.w[k];
            h.force[k] = p.f[k];
        }
        h.contacts = sums.contacts;
        h.flowing_vertical = sums.flowing_vertical;
        h.flowing_lateral = sums.flowing_lateral;
        h.wear_volume = a_s * applied_sum;
        h.energy = energy;
        history->on_sample(h);
    };
    if (history) sample(0, StepSums{});

    std::int64_t step = 0;
    for (;;) {
        ++step;
        if (step > scene.run.max_steps) {
            std::ostringstream m;
            m << "the run reached run.max_steps = " << scene.run.max_steps << " steps (t = "
              << static_cast<double>(scene.run.max_steps) * dt << " s) before the particle left "
              << "the surface; raise run.max_steps or check the scene";
            throw RunError(m.str());
        }
        // 1. apply the wear displacements decided at the end of the last step
        for (std::size_t c = 0; c < pending; ++c) {
            const std::int32_t i = cb.sphere[c];
            const double dz = cb.dz_normal[c] + cb.dz_scratch[c];  // Eq. 9
            sp.z[i] -= dz;
            sp.vz[i] = -dz / dt;  // the sphere's velocity, seen by the contact law
            applied_sum += dz;
            energy.wear += cb.fz[c] * dz;  // F_z,i times the displacement (Eqs. 21, 22)
        }
        // 2. first half kick and drift
        p.v += (0.5 * dt / p.mass) * p.f;
        p.x += dt * p.v;
        p.w += (0.5 * dt / p.inertia) * p.torque;

        // 3. contacts and forces at t_{n+1}
        std::swap(cb.sphere, cb.previous);
        cb.sphere.clear();
        find_contacts(surface, p.x.x(), p.x.y(), p.x.z(), reach, cb.sphere);
        StepSums sums;
        const auto nc = static_cast<std::int32_t>(cb.sphere.size());
        sums.contacts = nc;
        for (std::int32_t c = 0; c < nc; ++c) {  // gather
            const std::int32_t i = cb.sphere[c];
            cb.dx[c] = p.x.x() - sp.x[i];
            cb.dy[c] = p.x.y() - sp.y[i];
            cb.dz[c] = p.x.z() - sp.z[i];
            cb.sphere_vz[c] = sp.vz[i];
            cb.xi_x[c] = sp.xi_x[i];
            cb.xi_y[c] = sp.xi_y[i];
            cb.xi_z[c] = sp.xi_z[i];
            cb.kt[c] = sp.kt[i];
            cb.last_touch[i] = step;
            if (sp.on_edge[i]) {
                throw RunError("the contact reached the edge of the surface patch at sphere " +
                               format_position(sp.x[i], sp.y[i]) +
                               ": the result would be wrong; enlarge surface.rows / "
                               "surface.columns or move impact.aim away from the edge");
            }
        }
        const kernels::ParticleKinematics kin{
            p.radius, reach, {p.v.x(), p.v.y(), p.v.z()}, {p.w.x(), p.w.y(), p.w.z()}};
        kernels::contact_forces(cb.contact_batch(), nc, normal, tangential, kin, dt);
        Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
        for (std::int32_t c = 0; c < nc; ++c) {  // scatter the springs, sum in contact order
            const std::int32_t i = cb.sphere[c];
            sp.xi_x[i] = cb.xi_x[c];
            sp.xi_y[i] = cb.xi_y[c];
            sp.xi_z[i] = cb.xi_z[c];
            sp.kt[i] = cb.kt[c];
            force += Vec3(cb.fx[c], cb.fy[c], cb.fz[c]);
            torque += Vec3(cb.tx[c], cb.ty[c], cb.tz[c]);
            sums.strain_normal += cb.strain_normal[c];
            sums.strain_tangential += cb.strain_tangential[c];
            sums.slip_work += cb.slip_work[c];
            sums.stiffness_work += cb.stiffness_work[c];
        }
        // springs of contacts that opened are cleared; their spheres no longer move
        for (const std::int32_t j : cb.previous) {
            if (cb.last_touch[j] != step) {
                sp.xi_x[j] = sp.xi_y[j] = sp.xi_z[j] = sp.kt[j] = 0.0;
                sp.vz[j] = 0.0;
            }
        }
        p.f = force;
        p.torque = torque;

        // 4. second half kick
        p.v += (0.5 * dt / p.mass) * p.f;
        p.w += (0.5 * dt / p.inertia) * p.torque;

        // 5. wear evaluation at t_{n+1} (Eqs. 4-9)
        const double vh = std::hypot(p.v.x(), p.v.y());
        const double ex = vh > 0.0 ? p.v.x() / vh : 0.0, ey = vh > 0.0 ? p.v.y() / vh : 0.0;
        const kernels::WearStep ws{reach, a_s, hardness, shear_hardness,
                                   kernels::vertical_increment(p.v.z(), dt), vh * dt, ex, ey};
        // the wear kernel reads z_p - z_i from dz: positions are those of the force pass
        kernels::paper_wear_increments<Lateral>(cb.wear_batch(), nc, ws);
        for (std::int32_t c = 0; c < nc; ++c) {
            const std::int32_t i = cb.sphere[c];
            sp.wear_normal[i] += cb.dz_normal[c];
            sp.wear_scratch[i] += cb.dz_scratch[c];
            sp.flow_vertical[i] = cb.vertical[c];
            sp.flow_lateral[i] = cb.lateral[c];
            wear_normal_sum += cb.dz_normal[c];
            wear_scratch_sum += cb.dz_scratch[c];
            sums.flowing_vertical += cb.vertical[c];
            sums.flowing_lateral += cb.lateral[c];
        }
        pending = static_cast<std::size_t>(sums.contacts);

        // diagnostics
        energy.kinetic_translational = kernels::kinetic_energy(p.mass, p.v.x(), p.v.y(), p.v.z());
        energy.kinetic_rotational = kernels::rotational_energy(p.inertia, p.w.x(), p.w.y(), p.w.z());
        energy.strain_normal = sums.strain_normal;
        energy.strain_tangential = sums.strain_tangential;
        energy.friction += sums.slip_work;
        energy.stiffness_work += sums.stiffness_work;
        const double err = kernels::balance_error(energy.total(), e0,
                                                  energy.external_work, energy.stiffness_work);
        res.energy_balance_error_max = std::max(res.energy_balance_error_max, err);
        res.max_depth = std::max(res.max_depth, reach - p.x.z());
        res.max_contacts = std::max(res.max_contacts, sums.contacts);
        res.max_flowing_vertical = std::max(res.max_flowing_vertical, sums.flowing_vertical);
        res.max_flowing_lateral = std::max(res.max_flowing_lateral, sums.flowing_lateral);
        res.max_normal_force = std::max(res.max_normal_force, p.f.z());
        if (sums.contacts > 0) {
            if (first_contact < 0) first_contact = step;
            last_contact = step;
        }
        if (!(p.x.allFinite() && p.v.allFinite() && p.w.allFinite())) {
            throw RunError("the particle state became non-finite at step " +
                           std::to_string(step) + "; reduce run.dt (now " +
                           std::to_string(dt) + " s)");
        }
        if (p.x.z() < z_floor) {
            throw RunError("the particle passed through the sphere layer at step " +
                           std::to_string(step) + "; reduce run.dt (now " +
                           std::to_string(dt) + " s)");
        }
        const bool done = sums.contacts == 0 && p.v.z() > 0.0;
        if (history && (done || step % scene.run.history_every == 0)) sample(step, sums);
        if (done) break;
    }

    res.steps = step;
    res.energy_final = energy;
    res.energy_balance_error = kernels::balance_error(energy.total(), e0,
                                                      energy.external_work, energy.stiffness_work);
    res.wear_volume = wear_volume(surface);
    res.wear_volume_normal = a_s * wear_normal_sum;
    res.wear_volume_scratch = a_s * wear_scratch_sum;
    const double speed_out = p.v.norm();
    res.cor = speed_out / scene.impact.speed;
    res.rebound_angle_deg = std::atan2(p.v.z(), std::hypot(p.v.x(), p.v.y())) * 180.0 / kPi;
    res.deviation_angle_deg = res.rebound_angle_deg - scene.impact.angle * 180.0 / kPi;
    res.contact_time = first_contact < 0 ? 0.0 : static_cast<double>(last_contact - first_contact + 1) * dt;
    for (int k = 0; k < 3; ++k) {
        res.rebound_velocity[k] = p.v[k];
        res.rebound_angular_velocity[k] = p.w[k];
    }
    double deepest = 0;
    for (std::size_t i = 0; i < sp.size(); ++i) deepest = std::max(deepest, sp.z0[i] - sp.z[i]);
    res.crater_depth = deepest;
    // final surface in lattice order
    const std::size_t n = sp.size();
    res.surface.x.resize(n);
    res.surface.y.resize(n);
    res.surface.z.resize(n);
    res.surface.z0.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(sp.lattice_index[i]);
        res.surface.x[k] = sp.x[i];
        res.surface.y[k] = sp.y[i];
        res.surface.z[k] = sp.z[i];
        res.surface.z0[k] = sp.z0[i];
    }
    res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return res;
}

}  // namespace

// Dispatch once per run on the registered models (wearsim/models.hpp): each combination is
// its own instantiation of the step loop. A Mindlin contact with mu = 0 is frictionless and
// takes the loop without a tangential law (the same forces: F_t is capped at 0).
struct Workspace::Storage {
    SurfaceSpec lattice;  // the lattice `surface` was built for
    Surface surface;
};

Workspace::Workspace() = default;
Workspace::~Workspace() = default;
Workspace::Workspace(Workspace&&) noexcept = default;
Workspace& Workspace::operator=(Workspace&&) noexcept = default;

namespace {

bool same_lattice(const SurfaceSpec& a, const SurfaceSpec& b) {
    return a.rows == b.rows && a.columns == b.columns && a.spacing == b.spacing &&
           a.sphere_radius == b.sphere_radius;
}

// Every per-sphere state back to t = 0 (x, y, z0, the grid and the edge flags do not change).
void reset(Surface& surface) {
    SurfaceArrays& a = surface.spheres;
    a.z = a.z0;
    for (auto* v : {&a.vz, &a.xi_x, &a.xi_y, &a.xi_z, &a.kt, &a.wear_normal, &a.wear_scratch})
        std::fill(v->begin(), v->end(), 0.0);
    std::fill(a.flow_vertical.begin(), a.flow_vertical.end(), 0);
    std::fill(a.flow_lateral.begin(), a.flow_lateral.end(), 0);
}

}  // namespace

ImpactResult run_impact(const Scene& scene, HistoryObserver* history) {
    Workspace workspace;
    return run_impact(scene, workspace, history);
}

// Dispatch once per run on the registered models (wearsim/models.hpp): each combination is
// its own instantiation of the step loop. A Mindlin contact with mu = 0 is frictionless and
// takes the loop without a tangential law (the same forces: F_t is capped at 0).
ImpactResult run_impact(const Scene& scene, Workspace& workspace, HistoryObserver* history) {
    validate(scene);
    auto& storage = workspace.storage_;
    if (!storage || !same_lattice(storage->lattice, scene.surface)) {
        storage = std::make_unique<Workspace::Storage>();
        storage->lattice = scene.surface;
        storage->surface = make_lattice_surface(scene.surface);
    } else {
        reset(storage->surface);
    }
    Surface& surface = storage->surface;
    // FlowRule::paper is the only registered flow rule: kernels::paper_wear_increments.
    if (scene.model.tangential == TangentialLaw::mindlin && scene.surface.friction > 0.0) {
        const ContactMaterial cm = contact_material(scene);
        const auto mindlin = kernels::MindlinTangential::from(cm.effective_shear_modulus,
                                                              cm.effective_radius,
                                                              scene.surface.friction);
        return integrate<kernels::MindlinTangential, true>(scene, surface, mindlin, history);
    }
    return integrate<kernels::NoTangential, true>(scene, surface, kernels::NoTangential{},
                                                  history);
}

}  // namespace wearsim
