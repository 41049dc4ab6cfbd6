// What a run returns. SI units throughout.
#pragma once

#include <array>
#include <optional>
#include <cstdint>
#include <string_view>
#include <vector>

namespace wearsim {

// Energy terms of docs/model.md section 5 (paper Sec. 4.4) at one instant [J].
struct EnergyTerms {
    double kinetic_translational = 0;  // 1/2 m v^2
    double kinetic_rotational = 0;     // 1/2 I w^2
    double strain_normal = 0;          // sum 8/15 E* sqrt(R*) delta^(5/2)
    double strain_tangential = 0;      // sum |F_t|^2 / (2 k_t)
    double friction = 0;               // dissipated by Coulomb slip so far
    double wear = 0;                   // dissipated by flow so far (Eqs. 21, 22)
    double external_work = 0;          // work of prescribed motion and applied loads so far
    // Two source terms of the contact law itself (LAMMPS's, docs/model.md section 2), like external
    // work: the balance is total() = initial + external_work + stiffness_work + lever_work.
    // stiffness_work: the Mindlin stiffness follows the overlap, so the spring energy changes by
    // sum (k_t,new - k_t,old)|xi|^2/2 with no tangential motion (kernels/contact.hpp).
    double stiffness_work = 0;
    // lever_work: the contact point moves with the particle's surface at R_p, the torque acts
    // at R_p - delta/2; the spin gains sum (delta/2) w . (n x F_t) dt (kernels/batch.hpp).
    double lever_work = 0;

    double total() const {
        return kinetic_translational + kinetic_rotational + strain_normal + strain_tangential +
               friction + wear;
    }
};

// One recorded instant of a run (history.csv row).
struct HistorySample {
    std::int64_t step = 0;
    double time = 0;
    std::array<double, 3> position{};         // particle centre [m]
    std::array<double, 3> velocity{};         // [m/s]
    std::array<double, 3> angular_velocity{}; // [rad/s]
    std::array<double, 3> force{};            // total contact force on the particle [N]
    int contacts = 0;
    int flowing_vertical = 0;                 // spheres with iV = 1
    int flowing_lateral = 0;                  // spheres with iL = 1
    double wear_volume = 0;                   // a_s sum(z0 - z) [m^3]
    EnergyTerms energy;
    std::array<double, 4> orientation{1.0, 0.0, 0.0, 0.0};  // clump: q (w, x, y, z), body -> lab
};

struct SurfaceSnapshot;

// Receives history samples while a run goes on (streams them: nothing is held in memory).
class HistoryObserver {
public:
    virtual ~HistoryObserver() = default;
    virtual void on_sample(const HistorySample& sample) = 0;
    // Snapshots of the surface while an impact goes on (the VTK time series, run.vtk_every):
    // at step 0, every surface_every() steps and at the last step; 0 (the default): none. A
    // snapshot is a copy: the run's numbers do not depend on it.
    virtual std::int64_t surface_every() const { return 0; }
    virtual void on_surface(std::int64_t /*step*/, double /*time*/, const SurfaceSnapshot&) {}
};

// Final state of the surface: a finite patch in lattice order (row-major: row i, sphere j at
// index i*ny + j); the unbounded lattice's stored spheres (those the particle came near) in
// site order (row I, then J).
struct SurfaceSnapshot {
    std::vector<double> x, y, z, z0;
    // Each sphere's flow so far split by the rule that moved it: sum of dz iV (normal) and of
    // dz_x iL (scratch) [m]; depth_normal + depth_scratch = z0 - z to rounding.
    std::vector<double> depth_normal, depth_scratch;
    // surface.elasticity = "half_space" only (else empty): each sphere's elastic depth, the
    // half-space's deflection under the loads of the step of largest total load [m]. At the end
    // it has recovered (the particle has left), so z0 - z is the plastic depth then.
    std::vector<double> elastic_depth_at_max_load;
    // A curved target only (surface.shape = "cylinder" or "sphere"; else empty): each site's
    // outward unit normal n_i at the start, its area a_i^0 [m^2], and its displacement s_i along
    // -n_i [m] (= depth_normal + depth_scratch; the wear volume is sum a_i^0 s_i).
    std::vector<double> nx, ny, nz, area, displacement;
    bool curved = false;  // a curved target's (also when it holds no site yet)
    // A curved target's surface mesh over these sites, for the VTK file (docs/vtk.md, "Curved
    // targets"), when asked for (else empty). On a cylinder or a sphere, whose sites exist only
    // where a search reached them, the lattice's triangles with at least one corner among the
    // sites above, and `border`: their other corners, sites no search reached (undisturbed: at
    // their start, displacement 0), in site order. `triangles` holds three indices per
    // triangle, counter-clockwise seen from outside: k < x.size() the site k above, else border
    // site k - x.size(). A mesh target's triangles are its facets (every site is above).
    struct Border {
        std::vector<double> x, y, z, nx, ny, nz, area;
    } border;
    std::vector<std::int64_t> triangles;
};

// How well the surface lattice resolves the contact (docs/accuracy.md, "Resolution"): the
// lattice is a discretisation, and a contact a few spheres across gives wear volumes, CORs and
// deviation angles that move by factors as r_s and d are refined (docs/model.md section 7).
// surface.sphere_radius = "limit" (docs/accuracy.md, "sphere_radius = limit"): one rung of
// the ladder the impact ran on, coarsest first.
struct LimitRung {
    double sphere_radius = 0, spacing = 0;  // r_s, d [m]
    double wear_volume = 0;                 // the rung's WV [m^3]
    std::int64_t steps = 0;
    std::int64_t contact_steps = 0;         // contacts summed over the steps (the cost)
    double wall_time = 0;                   // [s]
};

// What "limit" did and how sure it is. wear_volume is the limit, and so is the result's
// wear_volume; every other output of the result is the finest rung's.
struct ResolutionLimit {
    std::vector<LimitRung> rungs;
    double ratio = 0;            // r_s of one rung over the next finer one
    double order = 0;            // the order p in r_s the extrapolation used
    std::string_view order_method;  // "measured from 3 rungs" or the assumed order's origin
    double wear_volume = 0;      // the Richardson limit [m^3]
    double uncertainty = 0;      // its estimated uncertainty (absolute) [m^3]
    std::string_view uncertainty_method;
    std::string_view finest_rung_outputs;  // which outputs are the finest rung's
};

struct Resolution {
    // The largest contact patch of the run in sphere spacings: (2 rho_max + d) / d, with
    // rho_max the largest horizontal distance from the particle's centre of a sphere in
    // contact (each sphere stands for a cell about d wide); 1 for a single contact, 0 if none.
    double spheres_across_contact = 0;
    double crater_depth_over_rs = 0;  // crater_depth / r_s
    // Estimated relative error of the wear volume against its resolution limit (the limit of
    // r_s, d -> 0 at fixed d / r_s): delta_f / max_depth, capped at 1 (engine/src/
    // model/resolution.hpp); NaN (JSON null) without a contact.
    double estimated_error = 0;
    std::string_view estimated_error_method;  // how, in one line (or why there is no estimate)
    bool under_resolved = false;  // estimated_error > scene.run.resolution_tolerance
    // The lattice of the run: the scene's, or the one surface.sphere_radius = "auto" chose.
    double sphere_radius = 0, spacing = 0;  // r_s, d [m]
    // surface.sphere_radius = "limit": the ladder and its extrapolation (summary.json
    // "resolution.limit"); the lattice above is then the finest rung's, estimated_error the
    // limit's uncertainty over |limit|, under_resolved whether it exceeds
    // run.resolution_tolerance.
    std::optional<ResolutionLimit> limit;
};

// With wear.build_up = "pile_up" (docs/model.md, Build-up and removal): where the volume the
// flow pushed down went. displaced - piled = removed to rounding (the pile conserves volume);
// wear_volume (Eq. 6, the net a_s sum (z0 - z)) is then the removed volume too.
struct BuildUpVolumes {
    double displaced = 0;  // a_s sum_i max(z0 - z_i, 0): below the start heights [m^3]
    double piled = 0;      // a_s sum_i max(z_i - z0, 0): above them [m^3]
    double removed = 0;    // what wear.removal took off, summed as it was taken [m^3]
    double max_pile_height = 0;  // max_i (z_i - z0) [m]
    // of `removed`, what left sites inside a stream's aimed area (stream.area about the origin;
    // 0 outside a stream or with Gaussian aims) [m^3]
    double removed_in_area = 0;
};

// On a curved target (surface.shape = "cylinder" or "sphere"; docs/shapes.md): where the
// particle's line of flight first touches the target (its centre at R_p + r_s from the sites'
// surface), which the start is run.start_gap before, and the angle it meets the surface there.
struct ShapeImpact {
    std::array<double, 3> contact_point{};  // on the sites' surface (radius R), below the touch [m]
    std::array<double, 3> normal{};         // the outward unit normal there
    double local_angle_deg = 0;             // between the velocity and the tangent plane there
};

struct ImpactResult {
    double wear_volume = 0;          // WV = a_s sum_i (z0 - z_i) (Eq. 6) [m^3]
    double wear_volume_normal = 0;   // a_s sum over steps of dz iV [m^3]
    double wear_volume_scratch = 0;  // a_s sum over steps of dz_x iL [m^3]
    double cor = 0;                  // |v_rebound| / V (Eq. 17)
    double rebound_angle_deg = 0;    // atan2(v_z, |v_h|) of the rebound velocity
    double deviation_angle_deg = 0;  // theta_r - theta (Eq. 18)
    double max_depth = 0;            // max over time of (R_p + r_s) - z_p [m]
    double crater_depth = 0;         // max_i (z0 - z_i) at the end [m]
    double contact_time = 0;         // (last - first contact step + 1) dt [s]
    std::int64_t steps = 0;          // steps taken
    double dt = 0;                   // time step used [s] (run.dt = "adaptive": the shortest)
    double end_time = 0;             // t at the last step [s]: steps * dt, or the sum of the steps
    int max_contacts = 0;
    int max_flowing_vertical = 0;
    int max_flowing_lateral = 0;
    double max_normal_force = 0;     // max over time of the particle's total F_z [N]
    // Largest omega dt over the run, omega = sqrt(sum dF_n/d(delta) / m): how close the time
    // step came to velocity Verlet's stability limit of 2 (runs stop above 0.6).
    double max_omega_dt = 0;
    std::array<double, 3> rebound_velocity{};
    std::array<double, 3> rebound_angular_velocity{};
    double rebound_azimuth_deg = 0;  // atan2(v_y, v_x) of the rebound velocity
    // A clump's orientation at the end, q (w, x, y, z) body (principal frame) -> lab; a
    // sphere's stays the identity
    std::array<double, 4> final_orientation{1.0, 0.0, 0.0, 0.0};
    // A clump's angular momentum about its centre of mass at the end, lab frame [kg m^2/s]
    // (conserved after the last contact, while its angular velocity precesses)
    std::array<double, 3> rebound_angular_momentum{};
    int contact_intervals = 0;  // separate stretches of contact (a spinning clump: can be 2+)
    EnergyTerms energy_initial;
    EnergyTerms energy_final;
    double energy_balance_error = 0;      // |imbalance| / max(E_0, W_ext) at the end
    double energy_balance_error_max = 0;  // the same, largest over the run
    Resolution resolution;
    std::optional<BuildUpVolumes> build_up;  // with wear.build_up only (summary.json "build_up")
    std::optional<ShapeImpact> shape_impact;  // a curved target's only (summary.json "shape")
    double wall_time = 0;                 // [s]
    // What the step loop did, for benchmarks and profiles (not written by the front ends):
    // contacts and candidate spheres summed over the steps, neighbour-list builds.
    struct Counters {
        std::int64_t contacts = 0, candidates = 0, list_builds = 0;
    } counters;
    SurfaceSnapshot surface;  // empty if scene.run.surface_snapshot is false
};

}  // namespace wearsim
