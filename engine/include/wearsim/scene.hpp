// A scene: everything that defines one run, in SI units (lengths in m, angles in rad, pressures
// in Pa, densities in kg/m^3). Build one in code, or read it from a TOML file with
// wearsim/scene_file.hpp. Defaults are the paper's (Capozza et al. 2022, Sec. 3; docs/model.md).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "wearsim/models.hpp"

namespace wearsim {

// The target density of the closed-form erosion laws without surface.density: a steel's
// [kg/m^3] (docs/streams.md; pysand's DNV default for duplex steel is 7850).
inline constexpr double kSteelDensity = 7800.0;

// Triangular lattice of non-interacting surface spheres (docs/model.md section 1).
struct SurfaceSpec {
    double sphere_radius = 0.25e-3;      // r_s [m]
    double spacing = 0.6e-3;             // d, nearest-neighbour spacing [m]; must be >= 2 r_s
    // surface.sphere_radius = "auto": r_s from the scene (auto_sphere_radius) and
    // d = spacing_ratio r_s; sphere_radius and spacing above are then set per run
    // (resolve_lattice) and ignored here. Impacts on the unbounded lattice only.
    bool sphere_radius_auto = false;
    // surface.sphere_radius = "limit" (impacts, docs/accuracy.md, "sphere_radius = limit"):
    // the impact runs on a ladder of lattices at d = spacing_ratio r_s (limit_rung_scene) and
    // its wear volume is their Richardson extrapolation; sphere_radius and spacing above are
    // set per rung and ignored here. Impacts of a sphere on the unbounded lattice only.
    bool sphere_radius_limit = false;
    double spacing_ratio = 2.4;          // d / r_s of the automatic (and "limit") lattice
    // A finite patch of rows x columns spheres (the paper's is 179 x 28), or, with both empty,
    // the unbounded lattice (docs/model.md section 1): no edge, only the spheres the particle
    // reaches are stored.
    std::optional<int> rows;             // rows along x (nx)
    std::optional<int> columns;          // spheres per row, along y (ny)
    bool unbounded() const { return !rows && !columns; }
    double hardness = 1.7e9;             // H [Pa]
    double youngs_modulus = 200e9;       // E_s [Pa]
    double poisson_ratio = 0.3;          // nu_s
    double friction = 0.5;               // mu, Coulomb coefficient particle-sphere
    double shear_hardness_ratio = 0.25;  // mu_a = H_l / H, in (0, 1)
    // rho_t, the target's density [kg/m^3], used only by a stream's closed-form erosion laws
    // (StreamSpec::erosion_laws: Oka's and DNV's mass ratios to volumes); empty: kSteelDensity.
    std::optional<double> density;
    // The target's shape (docs/shapes.md): the flat (default) or a cylinder or sphere of
    // radius `radius` [m] (required for those, refused for the flat), worn along its normals.
    SurfaceShape shape = SurfaceShape::flat;
    std::optional<double> radius;
    // surface.shape = "mesh": the STL file (its absolute path; surface.mesh is relative to the
    // scene file), its unit (metres per file unit, surface.mesh_scale) and where the sites are.
    std::optional<std::string> mesh;
    double mesh_scale = 1.0;
    MeshSiteRule mesh_sites = MeshSiteRule::vertices;
    // surface.shape = "height_map": the CSV grid of heights (its absolute path; surface.height_map
    // is relative to the scene file) and its unit (metres per file unit, surface.height_map_scale).
    std::optional<std::string> height_map;
    double height_map_scale = 1.0;
    bool curved() const { return shape != SurfaceShape::flat; }
    bool operator==(const SurfaceSpec&) const = default;
};

// The hard particle (projectile or indenter). Its elastic constants default to the surface's
// (docs/model.md section 2: E* = E/(2(1-nu^2))); `rigid` makes E_p infinite.
struct ProjectileSpec {
    double radius = 0.01;                  // R_p [m]
    double density = 8000.0;               // rho [kg/m^3]
    std::optional<double> youngs_modulus;  // E_p [Pa]; empty: the surface's
    std::optional<double> poisson_ratio;   // nu_p; empty: the surface's
    bool rigid = false;                    // E_p = infinity (youngs_modulus must then be empty)
    // Clump projectiles (docs/model.md section 8): "sphere" (the particle above), "dimer" or
    // "tetrahedron" (2 or 4 touching spheres of `radius`), or the name of a CSV file of sphere
    // centres and radii, read into `spheres` (body frame, SI: {x, y, z, R}).
    std::string shape = "sphere";
    std::vector<std::array<double, 4>> spheres;  // of a CSV shape [m]
    // Orientation: the rotation from body to lab frame, axis (need not be unit) and angle [rad]
    // (right-handed), or uniform on SO(3) from orientation_seed and orientation_index.
    std::array<double, 3> orientation_axis{0.0, 0.0, 1.0};
    double orientation_angle = 0.0;
    bool orientation_random = false;
    std::uint64_t orientation_seed = 0, orientation_index = 0;
    std::array<double, 3> spin{0.0, 0.0, 0.0};  // initial angular velocity, lab frame [rad/s]
    // A clump's explicit mass properties (docs/model.md section 8), instead of the union's of
    // `density`: the mass, the principal moments I_1, I_2, I_3, and the principal axes 1, 2, 3
    // as unit vectors in the shape's frame (rows; empty: the shape's x, y, z). Mass and moments
    // come together; the centre of mass is then the shape frame's origin.
    std::optional<double> mass;                                        // [kg]
    std::optional<std::array<double, 3>> principal_moments;           // [kg m^2]
    std::optional<std::array<std::array<double, 3>, 3>> principal_axes;  // rows: axes 1, 2, 3
    bool operator==(const ProjectileSpec&) const = default;
};

// Impact protocol (docs/model.md section 4): speed V at angle theta from the surface plane,
// heading +x and down, through (aim_x, aim_y, R_p + r_s).
struct ImpactSpec {
    double speed = 45.0;                      // V [m/s]
    double angle = 1.5707963267948966;        // theta [rad], (0, pi/2]; pi/2 is normal impact
    std::array<double, 2> aim{0.0, 0.0};      // aim point offset from the origin sphere [m]
    bool operator==(const ImpactSpec&) const = default;
};

struct RunSpec {
    std::optional<double> dt;                 // time step [s]; empty: "auto" (see auto_time_step)
    // run.dt = "adaptive" (dt empty): an impact's step follows its state, step by step
    // (kernels/adaptive_step.hpp; docs/accuracy.md, "dt = adaptive"). Impacts only.
    bool dt_adaptive = false;
    double start_gap = 10e-6;                 // particle bottom above the sphere tops at t=0 [m]
    std::int64_t max_steps = 20'000'000;      // step cap: a run that has not ended stops with an error
    int history_every = 1;                    // record one history sample every N steps
    double tolerance = 1e-3;                  // target relative error of WV for dt = "auto"
    // Largest estimated relative error of WV against its resolution limit that a result may
    // have without being flagged under-resolved (ImpactResult::resolution).
    double resolution_tolerance = 0.02;
    // Library only: false leaves ImpactResult::surface empty (its copy of the whole surface
    // costs more than a small impact itself; sweeps do not need it).
    bool surface_snapshot = true;
    // VTK XML files for ParaView (docs/vtk.md), written by `wearsim run` (impacts only):
    // scene key output.vtk (or --vtk): surface.vtu and trajectory.vtp at the end; run.vtk_every
    // = N > 0: also the surface every N steps, surface_NNNNNN.vtu + surface.pvd (implies vtk).
    bool vtk = false;
    int vtk_every = 0;
    bool operator==(const RunSpec&) const = default;
};

// Scratching, first half (docs/model.md section 4, paper Sec. 4.3): the indenter ([projectile])
// starts `start_gap` above the sphere tops over the aim point and moves down at `speed`, no
// rotation, until F_z reaches max_load; the state is saved when F_z first reaches each load.
struct IndentationSpec {
    double speed = 1e-3;              // |V_z| [m/s]
    std::optional<double> max_load;   // [N]; empty: the largest scratch load
    std::optional<double> dt;         // [s]; empty: run.dt
    double start_gap = 1e-6;          // [m]
    std::array<double, 2> aim{0.0, 0.0};  // [m], offset from the origin sphere
    int record_every = 50;            // one indentation.csv row every N steps
    bool operator==(const IndentationSpec&) const = default;
};

// Scratching, second half (docs/model.md section 4, paper Secs. 3, 3.1, 4.3): from the state at each
// load, x moves at `speed`, y is fixed, no rotation, z is free under the constant load.
struct ScratchSpec {
    std::vector<double> loads;        // F_z* [N]
    double speed = 0.2;               // V_x [m/s]
    std::optional<double> distance;   // [m] (exactly one of distance and duration)
    std::optional<double> duration;   // [s]
    // Range of travelled distance [m] over which the steady wear rate is fitted; empty: the
    // steady part is detected (engine/src/protocols/scratch.cpp, steady_window).
    std::optional<std::array<double, 2>> fit_window;
    int record_every = 100;           // one scratch_<load>.csv row every N steps
    bool operator==(const ScratchSpec&) const = default;
};

// Erosion by a particle stream (docs/streams.md): `impacts` impacts in sequence on one evolving
// surface, each with its own aim, speed, angle and particle radius drawn from `seed`; the
// springs are reset between impacts, the surface's heights are not. Aims are uniform in the
// rectangle `area` (side lengths along x and y, centred on the origin sphere) or, with
// `jet_diameter`, normal about the origin with a standard deviation of jet_diameter / 4 per
// axis (95 % of a 2-D jet's aims fall inside a circle of about that diameter). The spreads are
// standard deviations of normal distributions truncated to the allowed range (redrawn).
struct StreamSpec {
    std::int64_t impacts = 0;                     // number of impacts
    std::optional<std::array<double, 2>> area;    // [m] side lengths along x, y
    std::optional<double> jet_diameter;           // [m]
    double speed = 0;                             // mean V [m/s]
    double angle = 0;                             // mean theta [rad], (0, pi/2]
    double speed_sd = 0;                          // [m/s]
    double angle_sd = 0;                          // [rad]
    double radius_sd = 0;                         // of R_p about projectile.radius [m]
    std::int64_t seed = 1;                        // of the counter-based draws
    // The erosion that the closed-form laws of the CFD/DEM codes (Finnie, Oka, DNV) give for
    // each impact's speed, angle and mass, beside the model's (docs/streams.md): stream.csv
    // columns and summary.json sums; false (the default) writes neither.
    bool erosion_laws = false;
    bool operator==(const StreamSpec&) const = default;
};

// What a scene runs: its protocol, given by its tables. A scene with a [scratch] table is a
// scratch (an indentation to the loads, then a scratch at constant load from each: the
// indentation is the scratch's first half, not a scene of its own, and [indentation] without
// [scratch] is refused); one with a [stream] table, a stream of impacts; any other, one impact.
// Code that runs or checks a scene by its kind switches over it with no default, so that a new
// kind is a compiler warning (-Wswitch) wherever it must be handled.
enum class SceneKind { impact, scratch, stream };

// "impact", "scratch", "stream": the kind as the scene file's table names it.
const char* scene_kind_name(SceneKind kind);

struct Scene {
    ModelSpec model;          // contact and wear laws (wearsim/models.hpp)
    ExecutionSpec execution;  // how they are computed (step loop, spin, energy bookkeeping)
    SurfaceSpec surface;
    ProjectileSpec projectile;
    ImpactSpec impact;
    RunSpec run;
    // A scratch scene has both of these (validate refuses one without the other), else neither.
    std::optional<IndentationSpec> indentation;
    std::optional<ScratchSpec> scratch;
    // A stream of impacts (no [impact] table; `impact` is set per impact from the stream).
    std::optional<StreamSpec> stream;

    // From the tables present (validate refuses a scene with both [scratch] and [stream]).
    SceneKind kind() const {
        if (stream) return SceneKind::stream;
        if (scratch) return SceneKind::scratch;
        return SceneKind::impact;
    }
    bool operator==(const Scene&) const = default;
};

// Throws InputError naming the first offending key (non-finite, non-positive, spacing < 2 r_s,
// mu_a outside (0,1), Poisson ratio outside (-1, 0.5), ...).
void validate(const Scene& scene);

// Valid but questionable choices, one sentence each (the command line prints them).
std::vector<std::string> scene_warnings(const Scene& scene);

// Derived contact constants of a scene (docs/model.md section 2).
struct ContactMaterial {
    double effective_radius;         // R* = R_p r_s/(R_p + r_s)
    double effective_modulus;        // E*
    double effective_shear_modulus;  // G*
};
ContactMaterial contact_material(const Scene& scene);

// Mass of the particle [kg]: rho 4/3 pi R_p^3 for a sphere; a clump's projectile.mass, or rho
// times the volume of its spheres' union (docs/model.md section 8).
double particle_mass(const Scene& scene);

// delta_f = (a_s H / (4/3 E* sqrt(R*)))^(2/3): the Hertz overlap at which one contact carries
// the flow force a_s H of a sphere of the flat surface (the scale of dt = "auto").
double flow_overlap(const Scene& scene);

// The plastic penetration of an impact in the resolution limit, h = V sin(theta)
// sqrt(m / (2 pi R_p H)): the depth at which the normal kinetic energy is spent on the flow
// force H pi a^2 = 2 pi R_p H z of a fully plastic contact (a^2 = 2 R_p z) [m].
double plastic_penetration(const Scene& scene);

// surface.sphere_radius = "auto" (docs/accuracy.md, "Automatic resolution"): the largest r_s,
// at d = spacing_ratio r_s, whose flow overlap delta_f is at most
// 0.9 run.resolution_tolerance * plastic_penetration (the resolution rule's estimate at that
// depth, with a margin), capped at R_p.
double auto_sphere_radius(const Scene& scene);

// The scene with its lattice made explicit: sphere_radius and spacing from auto_sphere_radius
// when sphere_radius_auto, the finest rung's (limit_rung_scene) when sphere_radius_limit,
// else the scene unchanged.
Scene resolve_lattice(const Scene& scene);

// surface.sphere_radius = "limit" (docs/accuracy.md, "sphere_radius = limit"): kLimitRungs
// lattices at d = spacing_ratio r_s, r_s = kLimitFinest r_auto sqrt(2)^(kLimitRungs - 1 - k)
// for rung k = 0 (coarsest) .. kLimitRungs - 1 (finest), with r_auto = auto_sphere_radius at
// the scene's run.resolution_tolerance. limit_rung_scene is the scene on rung k, its lattice
// explicit (sphere_radius_limit false).
inline constexpr int kLimitRungs = 3;
inline constexpr double kLimitFinest = 1.6;
Scene limit_rung_scene(const Scene& scene, int k);

// The constant c of the flow term tol delta_f / (c V) of an impact's automatic time step: 1
// on a lattice with at most 20 spheres across the plastic contact (every scene of the paper's
// lattice), max(0.8 sin^2(theta), 0.1) from 30 on (docs/accuracy.md, "dt = auto on fine
// lattices").
double impact_flow_error_constant(const Scene& scene);

// The time step used when scene.run.dt is empty ("auto"). See the definition for the rule.
double auto_time_step(const Scene& scene);

// The time step a run uses: scene.run.dt, or auto_time_step(scene).
double time_step(const Scene& scene);

}  // namespace wearsim
