// The impact protocol's run, as a template on the scene's laws (engine/src/step/laws.hpp
// ContactLaws), and its entry run_impact_in on the dispatch's registry, so that a law that
// is not in the library's registry (a test's, say) runs through the same code: run_impact
// (engine/src/protocols/impact.cpp) is run_impact_in<LawRegistry<>>. Internal to the engine.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <type_traits>
#include <vector>

#include "model/adaptive_step.hpp"
#include "model/clump.hpp"
#include "model/resolution.hpp"
#include "step/bodies.hpp"
#include "step/dispatch.hpp"
#include "step/half_space_response.hpp"
#include "step/reference_driver.hpp"
#include "step/step_driver.hpp"
#include "step/stepper.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "io/snapshot.hpp"
#include "io/stl.hpp"
#include "io/height_map.hpp"
#include "lattice/height_map.hpp"
#include "lattice/mesh_sites.hpp"
#include "lattice/mesh_target.hpp"
#include "lattice/surface.hpp"

namespace wearsim::detail {

// A run whose energy balance is off by more than this is not resolved (a resolved impact
// closes to a few 1e-3 or better): it stops rather than return its numbers.
inline constexpr double kImpactBalanceLimit = 0.02;

// Thrown by integrate when the particle leaves the tight footprint a stream ran the impact in
// at the same time as others (soft_travel, soft_floor below): not an error of the impact; the
// stream runs it again where it runs alone (engine/src/protocols/stream.cpp, docs/streams.md).
struct OutsideFootprint {};

// run.dt = "adaptive" for a clump (docs/accuracy.md, "dt = adaptive", Clumps): the next step
// from the state at the end of a step (or at t = 0), member by member: each member's full-step
// velocity, its clearance above the highest sphere top (with the rises build-up's ledger still
// holds: step/build_up.hpp) and how fast it can come down, whether it made a sphere flow; the
// fastest member centre and the body's stiffness bound (kernels::adaptive_clump_time_step). A
// pure function of the state, as the sphere's next_dt in integrate.
template <class Stepper>
kernels::AdaptiveClumpStep clump_next_dt(const Stepper& stepper, const RunState& st,
                                         const Surface& surface,
                                         const kernels::AdaptiveStepBounds& bounds,
                                         const StepSums& sums,
                                         std::vector<kernels::AdaptiveClumpMember>& members) {
    const Particle& p = st.particle;
    const ClumpBody& body = stepper.body();
    const double i_min = body.moments.minCoeff(), arm = stepper.arm();
    // omega^2 <= rho sum k_n / m (kernels/adaptive_step.hpp)
    const double rho = 1.0 + p.mass * arm * arm / i_min;
    const double top = st.ledger.open ? surface.top + (st.ledger.rise_all + st.ledger.rise_ahead)
                                      : surface.top;
    // |omega| in free flight, where L is fixed and 1/2 omega . L too: |omega| <= |L| / I_min and
    // |omega|^2 <= omega . L / I_min (the NO_SQUISH rotation keeps both)
    const Vec3& L = stepper.angular_momentum();
    const double omega_bound = std::sqrt(
        std::fmin(L.squaredNorm() / (i_min * i_min), std::fmax(p.w.dot(L), 0.0) / i_min));
    const bool flowing = sums.flowing_vertical + sums.flowing_lateral > 0;
    members.resize(stepper.spheres());
    for (std::size_t k = 0; k < members.size(); ++k) {
        const Vec3 v = stepper.full_step_velocity(k);
        const Vec3& x = stepper.centre(k);
        kernels::AdaptiveClumpMember& m = members[k];
        m.vz = v.z();
        m.vh = std::sqrt(v.x() * v.x() + v.y() * v.y());
        m.clearance = x.z() - stepper.reach(k) - top;  // (reach: R_k + r_s)
        m.descent = -p.v.z() + omega_bound * body.centre[k].norm();
        m.flowing = flowing && stepper.member_flows(k);
    }
    kernels::AdaptiveClumpState a;
    a.omega = std::sqrt(rho * sums.stiffness / p.mass);
    a.contacts = sums.contacts;
    return kernels::adaptive_clump_time_step(bounds, a, members.data(), members.size());
}

// One impact with the step driver that make_stepper(run_state) builds (reference_driver.hpp or
// step_driver.hpp); `touched`, when given, lists the only spheres that can have changed.
// `soft_travel` and `soft_floor` (a stream's footprint, engine/src/protocols/stream.cpp): it
// stops with OutsideFootprint when the centre gets further than soft_travel horizontally from
// the aim point, or lower than soft_floor.
template <class MakeStepper>
ImpactResult integrate(const Scene& scene, Surface& surface, MakeStepper&& make_stepper,
                       std::vector<std::int32_t>* touched, HistoryObserver* history,
                       double soft_travel = std::numeric_limits<double>::infinity(),
                       double soft_floor = -std::numeric_limits<double>::infinity()) {
    const auto t_start = std::chrono::steady_clock::now();
    // a clump's driver (bodies.hpp RigidClump): run.dt = "adaptive" has its member-by-member rule
    // (kernels::adaptive_clump_time_step; clump_next_dt below)
    using Stepper = std::invoke_result_t<MakeStepper&, RunState&>;
    constexpr bool kClumpBody = requires(const Stepper& s) { s.member_flows(std::size_t{0}); };
    // run.dt = "adaptive": each step's dt from the state the last one left (next_dt below); a
    // time or "auto": one dt for the whole impact.
    const bool adaptive = adaptive_time_step_on(scene);
    const kernels::AdaptiveStepBounds bounds =
        adaptive ? adaptive_step_bounds(scene) : kernels::AdaptiveStepBounds{};
    double dt = time_step(scene);
    const double rs = scene.surface.sphere_radius;
    // r = R_p + r_s: contact distance; a clump's lowest point touches at this COM height
    const double reach = touch_height(scene);
    const double a_s = surface.area_per_sphere;

    RunState st;
    Particle& p = st.particle;
    p = particle_at_rest(scene);
    std::optional<ShapeImpact> shape_impact;  // a curved target's first touch
    if (surface.curved.curved()) {
        // On a curved target the particle travels on the same line, and starts run.start_gap
        // (measured as on the flat: gap / sin theta along the line) before the first point where
        // its centre is r = R_p + r_s from the sites' surface (docs/shapes.md).
        const double th = scene.impact.angle, speed = scene.impact.speed;
        const bool normal_impact = is_normal_impact(scene.impact);
        const double u[3] = {normal_impact ? 0.0 : std::cos(th), 0.0, -std::sin(th)};
        const double a[3] = {scene.impact.aim[0], scene.impact.aim[1], reach};
        const CurvedSites& cs = surface.curved;
        ShapeImpact si;
        // With build-up a pile of earlier impacts can stand above the shape (as above the flat,
        // whose start is above surface.top): the first touch is then that of the surface offset
        // by the sites' largest displacement (CurvedSites::sink bounds the highest rise), so that
        // the particle starts clear of every pile; 0 without build-up.
        const double lift = scene.model.build_up != BuildUp::none ? cs.sink : 0.0;
        const double touch = reach + lift;
        // A clump (docs/shapes.md, "Clumps on a shape"): its centre of mass on the same line,
        // through (aim_x, aim_y, z*) (z* = reach, touch_height: the flat's), and the first touch
        // its spheres' (model/clump.hpp clump_first_touch); the nominal normal and contact point
        // are those of the sphere k* that touches first.
        std::optional<ClumpBody> clump;
        if (is_clump(scene)) clump = make_clump(scene);
        if (cs.mesh) {
            // A mesh or a height map (docs/shapes.md, "Impacts on a mesh"; the aim on the map,
            // aimed_first_touch): the first t at which the line comes
            // within r of the mesh (its facets swept by a ball of radius r, as the analytic shapes'
            // surface of radius R + r); the start is the flat's, moved by t along the line, so
            // that on a plate at z = 0 (t = 0 exactly) it starts where the flat's does, bit for
            // bit. The nominal normal is the touched facet's (or edge's, vertex's) there.
            const Vec3 av(a[0], a[1], a[2]), uv(u[0], u[1], u[2]);
            MeshTouch m;
            Vec3 x;  // the centre of the touching sphere at the touch
            double r = touch;
            if (clump) {  // (moved by t - t0: on a plate at z = 0 exactly the flat's start)
                const ClumpMeshTouch ct = aimed_clump_first_touch(*cs.mesh, *clump, rs, av, uv);
                r = clump->radius[ct.k] + rs;
                m = ct.touch;
                x = av + clump->orientation * clump->centre[ct.k] + m.t * uv;
                m.t -= ct.t0;
            } else {
                m = aimed_first_touch(*cs.mesh, av, uv, touch);
                x = av + m.t * uv;
            }
            const double cot = normal_impact ? 0.0 : std::cos(th) / std::sin(th);
            const double gap = scene.run.start_gap;
            p.x = Vec3(scene.impact.aim[0] - gap * cot, scene.impact.aim[1], reach + gap) + m.t * uv;
            p.v = Vec3(normal_impact ? 0.0 : speed * std::cos(th), 0.0, -speed * std::sin(th));
            const Vec3& n = m.normal;
            for (int k = 0; k < 3; ++k) {
                si.normal[k] = n[k];
                si.contact_point[k] = x[k] - r * n[k];
            }
        } else {
        const double R = cs.radius();
        double t, r = touch;
        double x[3];  // the centre of the touching sphere at the touch
        if (clump) {
            const auto on_shape = [&](const Vec3& ak, const Vec3& uk, double rk) {
                const double pa[3] = {ak.x(), ak.y(), ak.z()}, pu[3] = {uk.x(), uk.y(), uk.z()};
                return kernels::first_touch(cs.kind(), R, R + rk, pa, pu);
            };
            const Vec3 av(a[0], a[1], a[2]), uv(u[0], u[1], u[2]);
            const ClumpTouch ct = clump_first_touch(*clump, rs, av, uv, on_shape);
            t = ct.t;
            const Vec3 xk = av + clump->orientation * clump->centre[ct.k] + ct.t * uv;
            r = clump->radius[ct.k] + rs;
            for (int k = 0; k < 3; ++k) x[k] = xk[k];
        } else {
            t = kernels::first_touch(cs.kind(), R, R + touch, a, u);
            for (int k = 0; k < 3; ++k) x[k] = a[k] + t * u[k];
        }
        if (!std::isfinite(t))  // (validate() refuses it first)
            throw InputError("impact.aim", "", "an aim whose line of flight reaches the target");
        const double back = t - scene.run.start_gap / std::sin(th);
        p.x = Vec3(a[0] + back * u[0], a[1] + back * u[1], a[2] + back * u[2]);
        p.v = Vec3(speed * u[0], 0.0, speed * u[2]);
        double q[3];
        kernels::radial(cs.kind(), R, x, q);
        const double l = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        for (int k = 0; k < 3; ++k) {
            si.normal[k] = q[k] / l;
            si.contact_point[k] = x[k] - r * si.normal[k];
        }
        }
        const double un = u[0] * si.normal[0] + u[1] * si.normal[1] + u[2] * si.normal[2];
        si.local_angle_deg = std::asin(std::clamp(-un, -1.0, 1.0)) * 180.0 / std::numbers::pi;
        shape_impact = si;
    } else {
        // Start with the lowest point start_gap above the sphere tops, on the line through
        // (aim_x, aim_y, R_p + r_s). A normal impact gets exactly zero horizontal motion.
        const double th = scene.impact.angle, speed = scene.impact.speed;
        const bool normal_impact = is_normal_impact(scene.impact);
        // (the gap above the highest sphere: a pile of earlier impacts, wear.build_up, can stand
        // above the flat; on a surface nothing has raised, top = 0 and the gap is the scene's)
        const double gap = scene.run.start_gap + surface.top;
        const double cot = normal_impact ? 0.0 : std::cos(th) / std::sin(th);
        p.x = Vec3(scene.impact.aim[0] - gap * cot, scene.impact.aim[1], reach + gap);
        p.v = Vec3(normal_impact ? 0.0 : speed * std::cos(th), 0.0, -speed * std::sin(th));
    }
    st.energy.kinetic_translational = kernels::kinetic_energy(p.mass, p.v.x(), p.v.y(), p.v.z());
    st.initial_energy = st.energy.total();

    // The adaptive step from the state at the end of a step (or at t = 0: free flight): a pure
    // function of the particle, the step's contact counts and stiffness, and whether the impact
    // has touched yet, so both loops, any thread and a resumed run choose the same steps.
    // On a shape the kernel's vertical and horizontal are the nominal contact's normal n and its
    // tangent plane (the flow rule's frame at each site is within a / R of it: docs/shapes.md),
    // and the gap is the centre's height above its first-touch position along n, less the
    // largest displacement of a site (CurvedSites::sink): the time to that position along the
    // straight line of flight is gap / (-V . n), as the flat's to the sphere tops.
    const auto next_dt = [&](const StepSums& sums, bool touched_yet) {
        kernels::AdaptiveStepState a;
        if (shape_impact) {
            const std::array<double, 3>& n = shape_impact->normal;
            const std::array<double, 3>& c = shape_impact->contact_point;
            const double vn = p.v.x() * n[0] + p.v.y() * n[1] + p.v.z() * n[2];
            const Vec3 vt = p.v - vn * Vec3(n[0], n[1], n[2]);
            a.vz = vn;
            a.vh = vt.norm();
            a.gap = (p.x.x() - c[0]) * n[0] + (p.x.y() - c[1]) * n[1] + (p.x.z() - c[2]) * n[2] -
                    reach - surface.curved.sink;
        } else {
            a.vz = p.v.z();
            a.vh = std::sqrt(p.v.x() * p.v.x() + p.v.y() * p.v.y());
            a.gap = p.x.z() - reach - surface.top;
        }
        a.omega = std::sqrt(sums.stiffness / p.mass);
        a.before_first_contact = !touched_yet;
        a.contacts = sums.contacts;
        a.flowing_vertical = sums.flowing_vertical;
        a.flowing_lateral = sums.flowing_lateral;
        return kernels::adaptive_time_step(bounds, a);
    };
    if (adaptive) dt = next_dt(StepSums{}, false);  // (a clump's: clump_next_dt below)
    double dt_min = dt;  // the adaptive run's shortest step (ImpactResult::dt)
    double first_contact_time = 0, last_contact_time = 0;  // (adaptive) start, end of contact

    // A particle that moves more than a tenth of a sphere radius per step could pass between
    // contacts before the contact law sees them. (The adaptive step keeps the travel a step
    // makes in contact to 0.05 r_s, and in flight ends every step above the sphere tops.)
    if (!adaptive && scene.impact.speed * dt > 0.1 * rs) {
        std::ostringstream m;
        m << "the particle moves " << scene.impact.speed * dt * 1e6 << " um per step, more "
          << "than a tenth of surface.sphere_radius: it could pass through contacts; use a time "
          << "step of at most " << 0.1 * rs / scene.impact.speed << " s (or run.dt = \"auto\")";
        throw RunError(m.str());
    }
    auto stepper = make_stepper(st);
    // (an adaptive clump: clump_next_dt's buffer; a sphere's run has none of it)
    struct NoMembers {};
    [[maybe_unused]] std::conditional_t<kClumpBody, std::vector<kernels::AdaptiveClumpMember>,
                                        NoMembers>
        members;
    if constexpr (kClumpBody)
        if (adaptive)
            dt_min = dt = clump_next_dt(stepper, st, surface, bounds, StepSums{}, members).dt;
    // On a curved target the particle's height over the surface is its distance from the
    // shape's centre minus R (the flat's z_p), and its normal the radial direction there.
    constexpr bool kCurved = on_curved_sites<decltype(stepper)>();
    // (of any point: a clump's spheres' centres, for its depth)
    const auto height_of = [&](const Vec3& point, Vec3& radial_unit) {
        const CurvedSites& cs = surface.curved;
        if (cs.mesh) {  // a mesh: along the nominal normal, above the nominal contact point
            const ShapeImpact& si = *shape_impact;
            radial_unit = Vec3(si.normal[0], si.normal[1], si.normal[2]);
            return (point - Vec3(si.contact_point[0], si.contact_point[1], si.contact_point[2]))
                .dot(radial_unit);
        }
        double q[3];
        const double x[3] = {point.x(), point.y(), point.z()};
        kernels::radial(cs.kind(), cs.radius(), x, q);
        const double l = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        radial_unit = Vec3(q[0], q[1], q[2]) / l;
        return l - cs.radius();
    };
    const auto curved_height = [&](Vec3& radial_unit) { return height_of(p.x, radial_unit); };
    const bool keep_energy = scene.execution.energy_balance;
    FreeMotion motion;
    ImpactResult res;
    res.dt = dt;
    res.energy_initial = st.energy;
    std::int64_t first_contact = -1, last_contact = -1;
    bool in_contact = false;
    double max_patch_radius2 = 0;  // of the contact patch (resolution.hpp)
    // The surface under the aim before the impact, which the resolution's depth is measured
    // from: its mean height over the disc of the fully plastic contact radius sqrt(2 R_p h)
    // (h: plastic_penetration, scene.hpp) about the aim, so that one sphere's height on a rough
    // surface does not decide it.
    const double aim_surface_height = mean_surface_height(
        surface, scene.impact.aim[0], scene.impact.aim[1],
        std::sqrt(2.0 * scene.projectile.radius * plastic_penetration(scene)));
    const double z_floor = -2.0 * rs - 2.0 * p.radius;  // centre below this: passed through
    // a mesh's free flight: the sites its line still comes within reach of (see `done`)
    [[maybe_unused]] std::conditional_t<kCurved, std::vector<std::int32_t>, NoMembers> mesh_ahead,
        mesh_still_ahead;
    [[maybe_unused]] bool mesh_ahead_valid = false;
    const double travel_test2 = soft_travel * soft_travel;  // (infinite: no bound)
    const double floor_test = std::max(z_floor, soft_floor);

    auto sample = [&](const StepSums& sums) {
        HistorySample h;
        h.step = st.step;
        h.time = adaptive ? st.time : static_cast<double>(st.step) * dt;
        for (int k = 0; k < 3; ++k) {
            h.position[k] = p.x[k];
            h.velocity[k] = p.v[k];
            h.angular_velocity[k] = p.w[k];
            h.force[k] = p.f[k];
        }
        h.contacts = sums.contacts;
        h.flowing_vertical = sums.flowing_vertical;
        h.flowing_lateral = sums.flowing_lateral;
        h.wear_volume =
            surface.curved.curved() ? surface.curved.applied_volume : a_s * st.applied_sum;
        if constexpr (requires { stepper.orientation(); }) {
            const Eigen::Quaterniond& q = stepper.orientation();
            h.orientation = {q.w(), q.x(), q.y(), q.z()};
        }
        h.energy = st.energy;
        history->on_sample(h);
    };
    if (history) sample(StepSums{});
    // The VTK time series (HistoryObserver::on_surface): finish() copies the fast loop's working
    // set into the surface arrays and changes nothing the run goes on with.
    const std::int64_t surface_every = history ? history->surface_every() : 0;
    auto surface_sample = [&] {
        stepper.finish();
        history->on_surface(st.step, adaptive ? st.time : static_cast<double>(st.step) * dt,
                            snapshot(surface, SnapshotCells::triangles));
    };
    if (surface_every > 0) surface_sample();

    for (;;) {
        if (st.step >= scene.run.max_steps) {
            std::ostringstream m;
            m << "the run reached run.max_steps = " << scene.run.max_steps << " steps (t = "
              << static_cast<double>(scene.run.max_steps) * dt << " s) before the particle left "
              << "the surface; raise run.max_steps or check the scene";
            throw RunError(m.str());
        }
        const StepSums sums = stepper.step(motion, dt);
        const double balance = keep_energy ? stepper.balance_error() : 0.0;
        res.energy_balance_error_max = std::max(res.energy_balance_error_max, balance);
        if (balance > kImpactBalanceLimit) {
            std::ostringstream m;
            m << "the energy balance is off by " << balance * 100 << " % of the impact energy "
              << "at step " << st.step << ": the time step " << dt << " s does not resolve "
              << "this impact; reduce run.dt or use run.dt = \"auto\"";
            throw RunError(m.str());
        }
        [[maybe_unused]] double height = 0;  // a curved target's: above the sites' surface
        [[maybe_unused]] Vec3 radial_unit;
        if constexpr (kCurved) {
            height = curved_height(radial_unit);
            if constexpr (kClumpBody) {  // the deepest clump sphere's r_k - its height
                Vec3 n;
                for (std::size_t k = 0; k < stepper.spheres(); ++k)
                    res.max_depth = std::max(res.max_depth,
                                             stepper.reach(k) - height_of(stepper.centre(k), n));
            } else {
                res.max_depth = std::max(res.max_depth, reach - height);
            }
            res.max_normal_force = std::max(res.max_normal_force, p.f.dot(radial_unit));
        } else {
            if constexpr (requires { stepper.depth(); })  // a clump's lowest point
                res.max_depth = std::max(res.max_depth, stepper.depth());
            else
                res.max_depth = std::max(res.max_depth, reach - p.x.z());
            res.max_normal_force = std::max(res.max_normal_force, p.f.z());
        }
        res.max_contacts = std::max(res.max_contacts, sums.contacts);
        res.max_flowing_vertical = std::max(res.max_flowing_vertical, sums.flowing_vertical);
        res.max_flowing_lateral = std::max(res.max_flowing_lateral, sums.flowing_lateral);
        res.max_omega_dt = std::max(res.max_omega_dt, sums.omega_dt);
        max_patch_radius2 = std::max(max_patch_radius2, sums.patch_radius2);
        res.counters.contacts += sums.contacts;
        res.counters.candidates += sums.candidates;
        if (sums.contacts > 0) {
            if (first_contact < 0) {
                first_contact = st.step;
                first_contact_time = st.time - dt;
            }
            last_contact = st.step;
            last_contact_time = st.time;
        }
        if (sums.contacts > 0 && !in_contact) ++res.contact_intervals;  // a spinning clump can
        in_contact = sums.contacts > 0;                                // come down again
        if constexpr (kCurved) {  // (no stream footprint: single impacts)
            if (height < z_floor)
                throw RunError("the particle passed through the sphere layer at step " +
                               std::to_string(st.step) + "; reduce run.dt (now " +
                               shortest_number(dt) + " s)");
        } else if (p.x.z() < floor_test) {
            if (!(p.x.z() < z_floor)) throw OutsideFootprint{};
            throw RunError("the particle passed through the sphere layer at step " +
                           std::to_string(st.step) + "; reduce run.dt (now " +
                           shortest_number(dt) + " s)");
        }
        const double ax = p.x.x() - scene.impact.aim[0], ay = p.x.y() - scene.impact.aim[1];
        if (ax * ax + ay * ay > travel_test2) throw OutsideFootprint{};
        // (a curved target: moving away from its centre, which in free flight goes on: the
        // distance's second derivative 2 |v|^2 is positive; the shape is convex)
        bool done;
        if constexpr (kCurved) {
            done = sums.contacts == 0 && p.v.dot(radial_unit) > 0.0;
            // (a clump, which can come down again spinning: on a cylinder or a sphere also its
            // bounding sphere clear of the sites, every one within R of the shape's centre, so
            // that no clump sphere can reach one as the distance grows; a mesh's test below
            // takes the bounding reach R_b + r_s)
            if constexpr (kClumpBody)
                if (!surface.curved.mesh) done = done && height > stepper.bounding_reach();
            // a mesh need not be convex: done when the free flight's line comes within r of no
            // site where it is now (sites move only in contact: no later contact is possible);
            // all sites once per free flight, then those still ahead; the same in both loops
            if (sums.contacts > 0) mesh_ahead_valid = false;
            if (done && surface.curved.mesh) {
                stepper.finish();  // (the surface arrays complete: the sites where they are)
                mesh_sites_ahead(surface, p.x, p.v, kClumpBody ? stepper.bounding_reach() : reach,
                                 mesh_ahead_valid ? &mesh_ahead : nullptr, mesh_still_ahead);
                std::swap(mesh_ahead, mesh_still_ahead);
                mesh_ahead_valid = true;
                done = mesh_ahead.empty();
            }
        } else
            done = sums.contacts == 0 && p.v.z() > 0.0;
        if constexpr (!kCurved && requires { stepper.clear_of_surface(); })  // no later contact
            done = done && stepper.clear_of_surface();                          // possible
        [[maybe_unused]] std::conditional_t<kClumpBody, double, NoMembers> clump_dt{};
        if constexpr (kClumpBody) {  // (an adaptive clump's next step)
            if (adaptive) {
                const kernels::AdaptiveClumpStep a =
                    clump_next_dt(stepper, st, surface, bounds, sums, members);
                clump_dt = a.dt;
                // no member in the layer of the sphere tops and none that can come down: no
                // later contact is possible either
                done = done || (a.clear && sums.contacts == 0);
            }
        }
        if (history && (done || st.step % scene.run.history_every == 0)) sample(sums);
        if (surface_every > 0 && (done || st.step % surface_every == 0)) surface_sample();
        if (done) break;
        if (adaptive) {
            if constexpr (kClumpBody)
                dt = clump_dt;
            else
                dt = next_dt(sums, first_contact >= 0);
            dt_min = std::min(dt_min, dt);
        }
    }

    stepper.settle_pile();  // build-up's rises still in its ledger (step/build_up.hpp)
    stepper.finish();
    res.counters.list_builds = stepper.list_builds();
    // the sums below in site order, which no patch or list changes (surface.hpp site_key)
    if (touched)
        std::sort(touched->begin(), touched->end(), [&](std::int32_t u, std::int32_t v) {
            return surface.spheres.site[u] < surface.spheres.site[v];
        });
    res.steps = st.step;
    res.energy_final = st.energy;
    res.energy_balance_error = stepper.balance_error();
    if (!keep_energy) {  // not computed (run.energy_balance = false)
        res.energy_balance_error = res.energy_balance_error_max =
            std::numeric_limits<double>::quiet_NaN();
        res.energy_final = EnergyTerms{};
        res.energy_final.kinetic_translational = st.energy.kinetic_translational;
        res.energy_final.kinetic_rotational = st.energy.kinetic_rotational;
        res.energy_final.external_work = st.energy.external_work;
    }
    res.wear_volume = touched ? wear_volume(surface, *touched) : wear_volume(surface);
    if (surface.curved.curved()) {  // sum a_i^0 of each part, over the sites in site order
        const std::vector<std::int32_t> order = site_order(surface);
        double normal = 0.0, scratch = 0.0;
        for (const std::int32_t i : order) {
            normal += surface.curved.area[i] * surface.spheres.wear_normal[i];
            scratch += surface.curved.area[i] * surface.spheres.wear_scratch[i];
        }
        res.wear_volume_normal = normal;
        res.wear_volume_scratch = scratch;
        res.shape_impact = shape_impact;
    } else {
        res.wear_volume_normal = a_s * st.wear_normal_sum;
        res.wear_volume_scratch = a_s * st.wear_scratch_sum;
    }
    res.cor = p.v.norm() / scene.impact.speed;
    res.rebound_angle_deg = std::atan2(p.v.z(), std::hypot(p.v.x(), p.v.y())) * 180.0 / std::numbers::pi;
    res.deviation_angle_deg = res.rebound_angle_deg - scene.impact.angle * 180.0 / std::numbers::pi;
    res.rebound_azimuth_deg = std::atan2(p.v.y(), p.v.x()) * 180.0 / std::numbers::pi;
    if constexpr (requires { stepper.orientation(); }) {
        const Eigen::Quaterniond& q = stepper.orientation();
        res.final_orientation = {q.w(), q.x(), q.y(), q.z()};
        const Eigen::Vector3d& L = stepper.angular_momentum();
        res.rebound_angular_momentum = {L.x(), L.y(), L.z()};
    }
    res.contact_time =
        first_contact < 0 ? 0.0
        : adaptive        ? last_contact_time - first_contact_time
                          : static_cast<double>(last_contact - first_contact + 1) * dt;
    if (adaptive) res.dt = dt_min;
    res.end_time = adaptive ? st.time : static_cast<double>(res.steps) * dt;
    for (int k = 0; k < 3; ++k) {
        res.rebound_velocity[k] = p.v[k];
        res.rebound_angular_velocity[k] = p.w[k];
    }
    res.crater_depth = touched ? crater_depth(surface, *touched) : crater_depth(surface);
    if (scene.model.build_up != BuildUp::none) {
        const std::vector<std::int32_t> all = touched ? std::vector<std::int32_t>{} : site_order(surface);
        const std::span<const std::int32_t> sites = touched ? std::span<const std::int32_t>(*touched) : all;
        const DisplacedVolumes v = displaced_volumes(surface, sites);
        res.build_up = BuildUpVolumes{v.displaced, v.piled, st.removed_volume, v.highest,
                                      st.removed_in_area};
    }
    // The resolution estimate takes the penetration below the surface this impact met, not
    // below the original flat: on a worn surface (a stream's later impacts) max_depth includes
    // the earlier craters. Measured from the mean height, before the impact, of the surface
    // about the aim point (0 on a fresh flat, so the same bits there: x + 0.0 = x).
    res.resolution =
        resolution_of(scene, max_patch_radius2, first_contact >= 0, res.crater_depth,
                      res.max_depth + aim_surface_height);
    if (scene.run.surface_snapshot) {
        // (a curved target's triangles for the VTK file only: docs/vtk.md)
        res.surface = snapshot(surface, scene.run.vtk || scene.run.vtk_every > 0
                                            ? SnapshotCells::triangles
                                            : SnapshotCells::none);
        if constexpr (requires { stepper.elastic_depth_at_max_load(surface.spheres, {}); })
            res.surface.elastic_depth_at_max_load =
                stepper.elastic_depth_at_max_load(surface.spheres, site_order(surface));
    }
    res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return res;
}


// The buffers of the step loops that one thread keeps from run to run, sized for the largest
// particle so far: they never change a result.
struct StepLoopBuffers {
    std::optional<ContactBuffers> buffers;  // of the reference loop
    std::optional<NeighbourList> list;      // of the fast loop
    bool all_touched = false;  // a reference-loop run may have changed any sphere

    // The reference (and half-space) loop's buffers, ready for a particle of contact distance
    // `reach` on `surface`: grown if too small, else cleared.
    ContactBuffers& reference_buffers(const Surface& surface, double reach) {
        all_touched = true;
        const auto capacity = static_cast<std::size_t>(surface.max_within(reach));
        const std::size_t spheres = surface.spheres.size();
        if (!buffers || buffers->capacity() < capacity || buffers->last_touch.size() < spheres) {
            buffers.emplace(capacity, spheres);
        } else {
            buffers->sphere.clear();
            buffers->previous.clear();
            std::fill(buffers->last_touch.begin(), buffers->last_touch.end(), -1);
        }
        return *buffers;
    }
    // The fast loop's neighbour list for a particle of contact distance `r` (R_p + r_s, or a
    // clump's R_b + r_s) with a skin of `skin` (m); kept from run to run, so a run on a reused
    // workspace allocates nothing but its result. (The storage is per lattice, so spheres and
    // skin are the list's; a larger particle may need more room.)
    NeighbourList& neighbour_list(const Surface& surface, double r, double skin) {
        const auto capacity = static_cast<std::size_t>(surface.max_within(r + skin));
        if (!list || list->capacity() < capacity)
            list.emplace(capacity, surface.spheres.size(), r + skin, skin);
        list->radius = r + skin;  // this particle's
        return *list;
    }
};

// What one thread keeps from impact to impact (Workspace): the surface of the last lattice and
// the buffers of both step loops.
struct ImpactStorage {
    SurfaceSpec lattice;  // the lattice `surface` was built for
    bool surface_made = false;
    Surface surface;
    StepLoopBuffers loops;
    int impacts_since_reset = 0;  // more than one: `loops.list->touched` holds only the last's
    // The fast loop's skin in sphere radii (a test varies it: results do not depend on it);
    // kept when the storage is rebuilt for another lattice.
    double skin_per_sphere_radius = kSkinPerSphereRadius;
};

inline bool same_lattice(const SurfaceSpec& a, const SurfaceSpec& b) {
    return a.rows == b.rows && a.columns == b.columns && a.spacing == b.spacing &&
           a.sphere_radius == b.sphere_radius && a.shape == b.shape && a.radius == b.radius &&
           a.mesh == b.mesh && a.mesh_scale == b.mesh_scale && a.mesh_sites == b.mesh_sites &&
           a.height_map == b.height_map && a.height_map_scale == b.height_map_scale;
}

// A mesh target's or a height map's surface (surface.shape = "mesh", "height_map";
// docs/shapes.md, "Impacts on a mesh", "Impacts on a height map"): the file read and checked
// (io/stl.hpp, io/height_map.hpp: InputError naming surface.mesh or surface.height_map and the
// line or facet), its sites (mesh_sites.hpp vertex_sites or lattice_sites, by surface.mesh_sites;
// height_map.hpp height_map_sites: the
// flat's lattice laid over the grid's facets), stored up front with their cell grid, whose cells
// are half the contact distance (a choice of speed only: the searches' results and order do not
// depend on it), attached to the scene's lattice surface.
inline Surface make_mesh_surface(const Scene& scene) {
    const SurfaceSpec& spec = scene.surface;
    const double cell_hint = 0.5 * (scene.projectile.radius + spec.sphere_radius);
    std::shared_ptr<MeshTarget> target;
    if (spec.shape == SurfaceShape::height_map) {
        target = std::make_shared<MeshTarget>(make_height_map_target(
            read_height_map(*spec.height_map, spec.height_map_scale),
            LatticeGeometry::of_spacing(spec.spacing), *spec.height_map, cell_hint));
    } else {
        StlFile stl = read_stl(*spec.mesh, spec.mesh_scale);
        if (spec.mesh_sites == MeshSiteRule::vertices)
            check_vertex_spacing(stl.mesh, spec.spacing, *spec.mesh);
        MeshSites sites = spec.mesh_sites == MeshSiteRule::lattice
                              ? lattice_sites(stl.mesh, spec.spacing, *spec.mesh)
                              : vertex_sites(stl.mesh);
        target = std::make_shared<MeshTarget>(make_mesh_target(
            std::move(stl.mesh), std::move(sites), *spec.mesh, "surface.mesh", cell_hint));
    }
    Surface s = make_lattice_surface(spec);
    attach_mesh_target(s, std::move(target));
    return s;
}

// The two halves of a protocol's use of a thread's storage: reset_surface() makes it hold the
// scene's lattice at t = 0 (built, or reset: only the spheres the runs since the last reset can
// have changed); impact_on_surface() runs one impact on the surface as it is, fresh or as
// earlier impacts left it (a stream, engine/src/protocols/stream.cpp). run_impact_with is the two.
inline void reset_surface(const Scene& scene, std::unique_ptr<ImpactStorage>& storage) {
    if (!storage || !storage->surface_made || !same_lattice(storage->lattice, scene.surface)) {
        const double skin = storage ? storage->skin_per_sphere_radius : kSkinPerSphereRadius;
        storage = std::make_unique<ImpactStorage>();
        storage->skin_per_sphere_radius = skin;  // a new lattice keeps the chosen skin
        storage->lattice = scene.surface;
        const bool stored = scene.surface.shape == SurfaceShape::mesh ||
                            scene.surface.shape == SurfaceShape::height_map;
        storage->surface = stored ? make_mesh_surface(scene) : make_lattice_surface(scene.surface);
        storage->surface_made = true;
    } else if (storage->loops.all_touched || !storage->loops.list || storage->impacts_since_reset > 1) {
        reset(storage->surface);
    } else {
        reset(storage->surface, storage->loops.list->touched);  // only what the last run changed
    }
    if (storage->loops.list) storage->loops.list->clear();
    storage->loops.all_touched = false;
    storage->impacts_since_reset = 0;
}

// One impact of a sphere or a clump on a curved target (surface.shape, docs/shapes.md; validate()
// allows nothing else there), in the scene's step loop with the CurvedSite evaluator. A function of its
// own, out of line: the flat's impact_on_surface instantiates only the flat's loops, as before.
template <class Laws>
[[gnu::noinline]] ImpactResult curved_impact_on_surface(const Scene& scene, Surface& surface,
                                                        StepLoopBuffers& loops,
                                                        double skin_per_sphere_radius,
                                                        const Laws& laws,
                                                        HistoryObserver* history) {
    if (loops.list) loops.list->clear();
    const double skin = skin_per_sphere_radius * scene.surface.sphere_radius;
    if (is_clump(scene)) {  // (docs/shapes.md, "Clumps on a shape"; as the flat's, below)
        const ClumpBody body = make_clump(scene);
        if (scene.execution.step_loop == StepLoop::reference) {
            loops.all_touched = true;
            auto make = [&](RunState& st) {
                return ReferenceDriver<Laws, RigidClump, CurvedLocalContacts>(scene, surface, laws,
                                                                              st, nullptr, body);
            };
            return integrate(scene, surface, make, nullptr, history);
        }
        NeighbourList& list =
            loops.neighbour_list(surface, body.bounding + scene.surface.sphere_radius, skin);
        const auto run = [&](auto energy) {
            auto make = [&](RunState& st) {
                return StepDriver<Laws, RigidClump, decltype(energy), kernels::WithSpin,
                                  kernels::NoAreas, CurvedSite>(scene, surface, laws, st, list,
                                                                body);
            };
            return integrate(scene, surface, make, &list.touched, history);
        };
        if (scene.execution.energy_balance) return run(kernels::KeepEnergy{});
        return run(kernels::DropEnergy{});
    }
    const double reach = scene.projectile.radius + scene.surface.sphere_radius;
    if (scene.execution.step_loop == StepLoop::reference) {
        ContactBuffers& b = loops.reference_buffers(surface, reach);
        auto make = [&](RunState& st) {
            return ReferenceDriver<Laws, SphereBody, CurvedLocalContacts>(scene, surface, laws, st,
                                                                          &b);
        };
        return integrate(scene, surface, make, nullptr, history);
    }
    NeighbourList& list = loops.neighbour_list(surface, reach, skin);
    const auto run = [&](auto energy) {
        auto make = [&](RunState& st) {
            return StepDriver<Laws, SphereBody, decltype(energy), kernels::WithSpin,
                              kernels::NoAreas, CurvedSite>(scene, surface, laws, st, list);
        };
        return integrate(scene, surface, make, &list.touched, history);
    };
    if (scene.execution.energy_balance) return run(kernels::KeepEnergy{});
    return run(kernels::DropEnergy{});
}

// wear.removal_reference (docs/model.md section 3, "Build-up and removal"): "mean_surface" makes
// the field of the impact's removal references from the surface as the impact finds it (a
// stream's earlier impacts' craters and piles; on a fresh flat every reference is 0 = z0), over
// every site a ring can reach: those within the approach, the travel the impact may have (R_p)
// and three rigid-plastic contact radii a_p = sqrt(2 R_p h_p) (a ring reaches 2 a from its
// contact of radius a) of the aim; the window is 2 a_p (at least 2 d). "aimed_mean" sets the
// aimed area's mean (make_aimed_reference). Otherwise off (z0).
inline void set_removal_reference(const Scene& scene, Surface& surface) {
    if (scene.model.removal_reference == RemovalReference::aimed_mean)
        return make_aimed_reference(surface);  // (a stream's aimed area; off outside a stream)
    if (scene.model.removal_reference != RemovalReference::mean_surface) {
        surface.removal_reference.on = false;
        return;
    }
    const double rp = scene.projectile.radius, d = surface.lattice.spacing;
    const double ap = std::min(std::sqrt(2.0 * rp * plastic_penetration(scene)), rp);
    const double cot = is_normal_impact(scene.impact)
                           ? 0.0
                           : std::cos(scene.impact.angle) / std::sin(scene.impact.angle);
    const double approach = (scene.run.start_gap + surface.top) * std::abs(cot);
    make_removal_reference(surface, scene.impact.aim[0], scene.impact.aim[1],
                           approach + rp + 3.0 * ap + 2.0 * d, std::max(2.0 * ap, 2.0 * d));
}

// One impact of a validated scene with the given laws on `surface` as it is (made for the
// scene's lattice), with a thread's step-loop buffers. After it the surface holds the impact's
// crater; its springs and flags are as the last step left them. The run reads and writes only
// spheres within R_p + r_s + r_s/4 of the particle's path, and stores new spheres of the
// unbounded lattice only there (so impacts far apart may run at once on one surface when
// those spheres are stored before: engine/src/protocols/stream.cpp).
template <class Laws>
ImpactResult impact_on_surface(const Scene& scene, Surface& surface, StepLoopBuffers& loops,
                               double skin_per_sphere_radius, const Laws& laws,
                               HistoryObserver* history,
                                       double soft_travel = std::numeric_limits<double>::infinity(),
                               double soft_floor = -std::numeric_limits<double>::infinity()) {
    if (surface.curved.curved())  // a cylinder or a sphere (docs/shapes.md): its own loops
        return curved_impact_on_surface(scene, surface, loops, skin_per_sphere_radius, laws,
                                        history);
    if (loops.list) loops.list->clear();  // this impact's touched set, a new list
    set_removal_reference(scene, surface);
    const double reach = scene.projectile.radius + scene.surface.sphere_radius;
    const auto list_for = [&](double r) -> NeighbourList& {
        return loops.neighbour_list(surface, r, skin_per_sphere_radius * scene.surface.sphere_radius);
    };
    // The fast driver (engine/src/step/step_driver.hpp).
    const auto fast = [&](auto energy, auto spin) {
        NeighbourList& list = list_for(reach);
        auto make = [&](RunState& st) {
            return StepDriver<Laws, SphereBody, decltype(energy), decltype(spin)>(
                scene, surface, laws, st, list);
        };
        return integrate(scene, surface, make, &list.touched, history, soft_travel,
                         soft_floor);
    };
    const auto buffers = [&]() -> ContactBuffers& {
        return loops.reference_buffers(surface, reach);
    };
    // A clump (docs/model.md section 8): every (clump sphere, surface sphere) pair, in the fast
    // driver (engine/src/step/step_driver.hpp: one list around the centre of mass, of radius
    // R_b + r_s + skin) or the reference one (engine/src/step/reference_driver.hpp), with the
    // RigidClump body (step/bodies.hpp). The spin is always computed: a clump's torques need not
    // cancel by symmetry.
    if (is_clump(scene)) {
        const ClumpBody body = make_clump(scene);
        const auto fast_clump = [&](auto energy, auto /* spin */) {
            NeighbourList& list = list_for(body.bounding + scene.surface.sphere_radius);
            auto make = [&](RunState& st) {
                return StepDriver<Laws, RigidClump, decltype(energy), kernels::WithSpin>(
                    scene, surface, laws, st, list, body);
            };
            return integrate(scene, surface, make, &list.touched, history, soft_travel,
                         soft_floor);
        };
        const auto reference_clump = [&] {
            loops.all_touched = true;
            auto make = [&](RunState& st) {
                return ReferenceDriver<Laws, RigidClump>(scene, surface, laws, st, nullptr, body);
            };
            return integrate(scene, surface, make, nullptr, history, soft_travel,
                         soft_floor);
        };
        // (scene validation refuses a clump on the half-space surface)
        const auto no_half_space = [&]() -> ImpactResult {
            throw InputError("projectile.shape", quote(scene.projectile.shape),
                             "\"sphere\" with surface.elasticity = \"half_space\"");
        };
        return with_impact_loop(scene, laws, fast_clump, reference_clump, no_half_space);
    }
    // The reference driver (engine/src/step/reference_driver.hpp): grid search, gather, batched
    // kernels.
    const auto reference = [&]() {
        ContactBuffers& b = buffers();
        auto make = [&](RunState& st) {
            return ReferenceDriver<Laws, SphereBody>(scene, surface, laws, st, &b);
        };
        return integrate(scene, surface, make, nullptr, history, soft_travel,
                         soft_floor);
    };
    // surface.elasticity = "half_space": the reference driver with the half-space response
    // (engine/src/step/half_space_response.hpp).
    const auto half_space = [&]() -> ImpactResult {
        ContactBuffers& b = buffers();
        auto make = [&](RunState& st) {
            return ReferenceDriver<Laws, SphereBody, HalfSpace>(scene, surface, laws, st, &b);
        };
        return integrate(scene, surface, make, nullptr, history, soft_travel,
                         soft_floor);
    };
    return with_impact_loop(scene, laws, fast, reference, half_space);
}

// One impact of a validated scene with the given laws, on `storage` (created or reset here:
// results never depend on what ran before).
template <class Laws>
ImpactResult run_impact_with(const Scene& scene, std::unique_ptr<ImpactStorage>& storage,
                             const Laws& laws, HistoryObserver* history) {
    reset_surface(scene, storage);
    ++storage->impacts_since_reset;
    return impact_on_surface(scene, storage->surface, storage->loops,
                             storage->skin_per_sphere_radius, laws, history);
}

// impact_on_surface and run_impact_with with the laws of the library's dispatch (with_laws):
// every law combination's step loops, instantiated once, in impact.cpp. Every other file calls
// these, not with_laws(scene, ... impact_on_surface ...), which compiles all the step loops
// again in that file (minutes of compile per file, several times that under the sanitizers).
ImpactResult impact_on_surface_with_scene_laws(
    const Scene& scene, Surface& surface, StepLoopBuffers& loops, double skin_per_sphere_radius,
    HistoryObserver* history, double soft_travel = std::numeric_limits<double>::infinity(),
    double soft_floor = -std::numeric_limits<double>::infinity());
ImpactResult run_impact_with_scene_laws(const Scene& scene, std::unique_ptr<ImpactStorage>& storage,
                                        HistoryObserver* history);

// One impact of a validated impact scene (run_impact, engine/src/protocols/impact.cpp): its lattice
// made explicit and its laws chosen by the dispatch of Registry (dispatch.hpp LawRegistry: the
// library's LawRegistry<>, whose loops impact.cpp compiles, or a program's that lists its own
// normal laws, compiled where the program instantiates this).
template <class Registry = LawRegistry<>>
ImpactResult run_impact_in(const Scene& input, std::unique_ptr<ImpactStorage>& storage,
                           HistoryObserver* history) {
    const Scene scene = resolve_lattice(input);  // r_s and d of surface.sphere_radius = "auto"
    if constexpr (kProgramRegistry<Registry>) {
        if (is_library_normal_law(scene)) return run_impact_with_scene_laws(scene, storage, history);
        return with_laws<decltype(own_laws_of(Registry{}))>(scene, [&](const auto& laws) {
            return run_impact_with(scene, storage, laws, history);
        });
    } else {
        return run_impact_with_scene_laws(scene, storage, history);
    }
}

}  // namespace wearsim::detail
