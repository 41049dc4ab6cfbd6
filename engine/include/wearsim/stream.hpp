// Erosion by a particle stream (docs/streams.md): the impacts of a [stream] scene, one after
// the other on one evolving surface. Impact k sees the surface that impacts 1..k-1 left; the
// tangential springs and flow flags are reset between impacts (each particle is a new
// contact), the heights are not. SI units throughout.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "wearsim/results.hpp"
#include "wearsim/scene.hpp"

namespace wearsim {

// One impact of a stream (a row of stream.csv).
struct StreamImpact {
    std::int64_t impact = 0;          // 1, 2, ...
    double aim_x = 0, aim_y = 0;      // [m]
    double speed = 0;                 // [m/s]
    double angle = 0;                 // [rad] from the surface plane
    double radius = 0;                // R_p [m]
    double mass = 0;                  // [kg]
    double wear_volume = 0;           // this impact's: a_s sum (z_before - z_after) [m^3]
    double wear_volume_normal = 0;    // its vertical-flow part [m^3]
    double wear_volume_scratch = 0;   // its lateral-flow part [m^3]
    double cumulative_wear_volume = 0;  // sum of wear_volume over impacts 1..k [m^3]
    double cumulative_mass = 0;       // erodent mass of impacts 1..k [kg]
    double cor = 0;
    double rebound_angle_deg = 0;
    double max_depth = 0;             // lowest point of the particle below z = 0 [m]
    // Roughness of the sphere heights z - z0 in the roughness region after this impact
    // (StreamSummary::roughness_region), about their mean: Ra = mean |h - mean h|,
    // Rq = sqrt(mean (h - mean h)^2) [m]; NaN if the region holds no site.
    double ra = 0, rq = 0;
    std::int64_t steps = 0;
    bool under_resolved = false;      // the impact's resolution flag (results.hpp Resolution)
    // With wear.build_up (docs/model.md, Build-up and removal; stream.csv columns only then):
    // this impact's change of the volume below and above the start heights, and what it removed
    // (displaced - piled = removed to rounding; wear_volume, the net loss, is the removed volume)
    double displaced_volume = 0, piled_volume = 0, removed_volume = 0;  // [m^3]
    // of removed_volume, what left sites inside stream.area (about the origin); stream.csv's
    // removed_in_area with a wear.removal_reference other than "start_plane" only [m^3]
    double removed_in_area = 0;
    // With stream.erosion_laws (else 0): the volume the closed-form laws of the CFD/DEM codes
    // give for this impact's speed, angle, mass and diameter 2 R_p (kernels/erosion_laws.hpp,
    // docs/streams.md): Finnie (1960), Oka et al. (2005), DNVGL-RP-O501 (2015) [m^3]. Derived
    // from the row's own numbers (a resumed stream recomputes them).
    double finnie_volume = 0, oka_volume = 0, dnv_volume = 0;
    // On a tube (surface.shape = "cylinder"; docs/shapes.md, "Streams onto a tube"; stream.csv
    // columns only there, else NaN): the local impact angle between the particle's velocity and
    // the tangent plane at the nominal contact point (its first touch), and that point's angular
    // position phi from the stagnation line (the crest, normal +z), positive toward +x [deg].
    // The closed-form laws above take the local angle there.
    // On the other shapes (docs/shapes.md, "Streams onto a sphere, a mesh or a height map") the
    // same local angle; on a ball phi_deg is the nominal contact point's polar angle from the
    // pole (+z, the crest), azimuth_deg its azimuth from +x toward +y (stream.csv's polar_deg,
    // azimuth_deg); on a mesh or a height map phi_deg is its normal's tilt toward +x,
    // atan2(n_x, n_z), as a tube's.
    double local_angle_deg = std::numeric_limits<double>::quiet_NaN();
    double phi_deg = std::numeric_limits<double>::quiet_NaN();
    double azimuth_deg = std::numeric_limits<double>::quiet_NaN();
    // On every shape the nominal contact point itself: on the undisturbed surface below the
    // first touch (ImpactResult::shape_impact, stream.csv's contact_x, contact_y, contact_z) [m].
    std::array<double, 3> contact_point{std::numeric_limits<double>::quiet_NaN(),
                                        std::numeric_limits<double>::quiet_NaN(),
                                        std::numeric_limits<double>::quiet_NaN()};
};

// The wear around a tube (tube_wear.csv; docs/shapes.md, "Streams onto a tube"): one bin of the
// angular position phi from the stagnation line [deg], phi_lo <= phi < phi_hi. On a ball
// (sphere_wear.csv) a ring of the polar angle from the pole, polar_lo <= polar < polar_hi.
struct TubeWearBin {
    double phi_lo = 0, phi_hi = 0;  // [deg]
    // sum a_i^0 s_i over the sites whose row angle (their undisturbed normal's) is in the bin:
    // the volume the stream displaced there [m^3]
    double displaced_volume = 0;
    std::int64_t impacts = 0;         // the impacts whose nominal contact point is in the bin
    double impact_wear_volume = 0;    // the sum of their wear_volume [m^3]
    double finnie_volume = 0, oka_volume = 0, dnv_volume = 0;  // of their rows (erosion_laws)
};

// A stream onto a tube, summed (summary.json "tube"); onto a ball the same, of its polar rings
// (summary.json "sphere": polar_bin_deg, peak_polar_deg).
struct StreamTube {
    double radius = 0;            // surface.radius [m]
    double phi_bin_deg = 0;       // the bins' width [deg]
    double wear_volume = 0;       // sum a_i^0 s_i over every site of the tube [m^3]
    double erosion_value = 0;     // wear_volume over the erodent mass [m^3/kg]
    double peak_phi_deg = 0;      // the centre of the bin of the largest displaced volume [deg]
};

// What a whole stream gives (summary.json of a stream), and the rule behind each number
// (docs/streams.md, "Results").
// A stream's build-up (wear.build_up), summed over its impacts: the volumes, the displaced volume
// per erodent mass (erosion_value is then the removed one, what ASTM G76 weighs), the removed
// share of the displaced volume, and the first impact that removed anything (incubation; 0: none).
struct StreamBuildUp {
    double displaced_volume = 0, piled_volume = 0, removed_volume = 0;  // [m^3]
    double displaced_value = 0;  // displaced_volume / erodent mass [m^3/kg]
    double removed_share = 0;    // removed_volume / displaced_volume
    std::int64_t first_removal_impact = 0;
};

struct StreamSummary {
    std::int64_t impacts = 0;
    double wear_volume = 0, wear_volume_normal = 0, wear_volume_scratch = 0;  // [m^3]
    double erodent_mass = 0;                           // [kg]
    double erosion_value = 0;                          // wear_volume / erodent_mass [m^3/kg]
    // The steady part (docs/streams.md): the stream in 10 windows of equal impact counts;
    // steady from the first window w after which every window's erosion value is within
    // max(10 %, 2 standard deviations of the last five windows) of the last five's mean.
    // Empty with fewer than 20 impacts.
    std::optional<double> steady_erosion_value;        // [m^3/kg] over windows w..10
    std::optional<double> steady_erosion_value_se;     // batch-means standard error [m^3/kg]
    std::optional<std::int64_t> incubation_impacts;    // impacts before window w (0: none)
    double ra = 0, rq = 0;                             // after the last impact [m]
    std::array<double, 2> roughness_region{};          // side lengths along x, y [m]
    std::int64_t roughness_sites = 0;                  // lattice sites in it
    std::int64_t under_resolved_impacts = 0;
    std::int64_t steps = 0;                            // summed over the impacts
    std::optional<StreamBuildUp> build_up;             // with wear.build_up only
    std::optional<StreamTube> tube;                    // on a tube only (run_stream sets it)
    double wall_time = 0;                              // [s]
    // With stream.erosion_laws (erosion_laws true; else all 0): the sums of the rows' closed-
    // form volumes, in impact order [m^3], and each over erodent_mass [m^3/kg], beside
    // erosion_value (summary.json writes them after it; visit_erosion_law_summary).
    bool erosion_laws = false;
    double finnie_volume = 0, oka_volume = 0, dnv_volume = 0;
    double finnie_erosion_value = 0, oka_erosion_value = 0, dnv_erosion_value = 0;
};

// The scalars of a StreamSummary in summary.json order, without wall_time (it differs from
// run to run): f(name, value), value a double (NaN for an empty optional) or std::int64_t
// (incubation_impacts: -1 when empty). The one list behind summary.json's "stream" and the
// rows of a sweep of streams (wearsim/sweep.hpp), so that they cannot differ.
template <class F>
void visit_stream_summary(const StreamSummary& s, F&& f) {
    const double none = std::numeric_limits<double>::quiet_NaN();
    f("impacts", s.impacts);
    f("wear_volume", s.wear_volume);
    f("wear_volume_normal", s.wear_volume_normal);
    f("wear_volume_scratch", s.wear_volume_scratch);
    f("erodent_mass", s.erodent_mass);
    f("erosion_value", s.erosion_value);
    f("steady_erosion_value", s.steady_erosion_value.value_or(none));
    f("steady_erosion_value_se", s.steady_erosion_value_se.value_or(none));
    f("incubation_impacts", s.incubation_impacts.value_or(-1));
    f("ra", s.ra);
    f("rq", s.rq);
    f("roughness_region_x", s.roughness_region[0]);
    f("roughness_region_y", s.roughness_region[1]);
    f("roughness_sites", s.roughness_sites);
    f("under_resolved_impacts", s.under_resolved_impacts);
    f("steps", s.steps);
}

// A stream's build-up in summary.json order: f(name, value), a double or std::int64_t
// (first_removal_impact). The one list behind summary.json's "build_up" and a sweep's build_up.*
// columns.
template <class F>
void visit_stream_build_up(const StreamBuildUp& b, F&& f) {
    f("displaced_volume", b.displaced_volume);
    f("piled_volume", b.piled_volume);
    f("removed_volume", b.removed_volume);
    f("displaced_value", b.displaced_value);
    f("removed_share", b.removed_share);
    f("first_removal_impact", b.first_removal_impact);
}

// The closed-form laws' scalars of a StreamSummary in summary.json order, f(name, value), none
// without erosion_laws. (Not in visit_stream_summary: a sweep's results.csv has the same columns
// for every case, and does not carry them.)
template <class F>
void visit_erosion_law_summary(const StreamSummary& s, F&& f) {
    if (!s.erosion_laws) return;
    f("finnie_volume", s.finnie_volume);
    f("oka_volume", s.oka_volume);
    f("dnv_volume", s.dnv_volume);
    f("finnie_erosion_value", s.finnie_erosion_value);
    f("oka_erosion_value", s.oka_erosion_value);
    f("dnv_erosion_value", s.dnv_erosion_value);
}

struct StreamResult {
    bool complete = true;               // false: stopped (StreamOptions::stop), checkpoint written
    std::int64_t resumed = 0;           // impacts restored from a checkpoint
    std::int64_t largest_wave = 0;      // the most impacts of one dependency depth: that could run at once (1: in sequence)
    std::int64_t impacts_alone = 0;     // (threads > 1) impacts that ran with none at the same time, storing no footprint ahead
    std::int64_t windows_rerun = 0;     // (threads > 1) windows run again one impact at a time: an impact left its tight footprint
    std::vector<StreamImpact> impacts;  // in order
    // on a tube (surface.shape = "cylinder") its bins of phi, on a ball ("sphere") its rings of
    // the polar angle; else empty
    std::vector<TubeWearBin> tube_wear;
    StreamSummary summary;
    SurfaceSnapshot surface;  // the final surface (results.hpp)
};

// The impact scene of impact k (1-based) of a stream scene: the stream's draws for k (aim,
// speed, angle, radius) as impact.aim, impact.speed, impact.angle, projectile.radius, and no
// [stream] (nor surface.density, the stream's erosion laws'). Impact 1 of the stream is
// run_impact of this scene, bit for bit.
Scene stream_impact_scene(const Scene& stream_scene, std::int64_t k);

// The summary of a stream's rows (rows 1..n of one stream, in order).
StreamSummary summarize_stream(const Scene& stream_scene, const std::vector<StreamImpact>& rows);

struct StreamOptions {
    // Threads (0: all cores). Impacts whose footprints do not overlap run at once; the results
    // are bit-identical for any number (docs/streams.md, Concurrency). The reference step
    // loop runs one impact at a time.
    int threads = 0;
    // Called after each impact with its row (for stream.csv and a progress line); after a
    // resume first with every restored row, in order.
    std::function<void(const StreamImpact&)> on_impact;
    // Checkpoint and resume (docs/streams.md): with a file, a checkpoint found there of the
    // same scene is resumed (another scene's is refused: InputError naming the file), and one
    // is written (NAME.tmp, renamed) between impacts every `checkpoint_interval` seconds and
    // when `stop` is set; then run_stream returns with complete = false. The caller removes the
    // file when the stream is complete.
    std::filesystem::path checkpoint;
    double checkpoint_interval = 30;  // [s]
    const std::atomic<bool>* stop = nullptr;
    // The surface after every `surface_every` impacts (0: never), as the impacts left it in
    // order (bit-identical for any thread count): x, y, z, z0 of the stored spheres in site
    // order, the first argument the impact's number; for VTK time series (run.vtk_every).
    std::int64_t surface_every = 0;
    std::function<void(std::int64_t, const SurfaceSnapshot&)> on_surface;
    // The allowances of the tight footprints impacts run in at the same time (docs/streams.md,
    // Concurrency), scaled: results never depend on it, only how often a window runs again one
    // impact at a time (0: every window with an impact that reaches the surface; for tests).
    double tight_footprint_scale = 1;
};

// Validates the scene (InputError; it must have a [stream] table), runs the stream and returns
// its rows, summary and final surface. RunError as run_impact for any impact that cannot give
// a right answer (naming the impact).
StreamResult run_stream(const Scene& scene, const StreamOptions& options = {});

// ---- result files (engine/src/io/stream_output.cpp) ---------------------------------------------

// stream.csv, one row per impact, streamed as the stream goes on (a log like history.csv):
// impact, aim_x, aim_y, speed, angle_deg, radius, mass, wear_volume, wear_volume_normal,
// wear_volume_scratch, cumulative_wear_volume, cumulative_mass, erosion_value (cumulative wear
// over cumulative mass), cor, rebound_angle_deg, max_depth, ra, rq, steps, under_resolved
// (SI, angles in degrees), on a shape then local_angle_deg, phi_deg (on a ball local_angle_deg,
// polar_deg, azimuth_deg) and contact_x, contact_y, contact_z, and with `erosion_laws`
// (the scene's stream.erosion_laws) then finnie_volume, oka_volume, dnv_volume. finish()
// flushes and throws IoError if a row was lost.
class StreamCsvWriter {
public:
    // erosion_laws: the closed-form laws' columns; build_up: displaced, piled and removed volumes
    // tube: a stream onto a shape (surface.curved()), the local angle and phi columns; ball:
    // onto a sphere, the local angle, polar and azimuth columns instead
    // in_area: removed_in_area after removed_volume (a wear.removal_reference not "start_plane")
    explicit StreamCsvWriter(const std::filesystem::path& file, bool erosion_laws = false,
                             bool build_up = false, bool tube = false, bool in_area = false,
                             bool ball = false);
    void on_impact(const StreamImpact& row);
    void finish();

private:
    std::filesystem::path file_;
    std::ofstream out_;
    bool erosion_laws_ = false;
    bool build_up_ = false;
    bool tube_ = false;
    bool in_area_ = false;
    bool ball_ = false;
};

// The header line of stream.csv (without its newline) and one row as text (with it); with
// tube (a stream onto a shape) local_angle_deg and phi_deg after under_resolved (with ball, a
// sphere's, local_angle_deg, polar_deg, azimuth_deg), then contact_x, contact_y, contact_z, with
// erosion_laws the closed-form laws' three columns, with build_up (wear.build_up) then
// displaced_volume, piled_volume, removed_volume, at the end.
// (in_area, with build_up: removed_in_area after them)
std::string stream_csv_header(bool erosion_laws = false, bool build_up = false, bool tube = false,
                              bool in_area = false, bool ball = false);
std::string stream_csv_row(const StreamImpact& row, bool erosion_laws = false, bool build_up = false,
                           bool tube = false, bool in_area = false, bool ball = false);

// tube_wear.csv of a stream onto a tube (with ball, sphere_wear.csv of a stream onto a sphere:
// polar_lo, polar_hi instead of the first two): phi_lo, phi_hi [deg], displaced_volume [m^3], impacts,
// impact_wear_volume [m^3], and with erosion_laws finnie_volume, oka_volume, dnv_volume [m^3];
// the file's text, and the file.
std::string tube_wear_csv(const std::vector<TubeWearBin>& bins, bool erosion_laws, bool ball = false);
void write_tube_wear_csv(const std::filesystem::path& file, const std::vector<TubeWearBin>& bins,
                         bool erosion_laws, bool ball = false);

// summary.json of a stream: wearsim_version, "stream" (the StreamSummary, SI; empty optionals
// and NaN as null) and the scene as run.
std::string stream_summary_json(const Scene& scene, const StreamSummary& summary);

}  // namespace wearsim
