// Sweeps: many independent impacts of one scene, each case with its own overrides, run in
// parallel and streamed to DIR/results.csv (one row per case, written as cases finish), then
// summarised per parameter point in DIR/points.csv (mean, standard deviation and standard error
// over the point's aim points). A case is exactly `wearsim run SCENE --set ...` with its
// overrides: the scene text parsed with base + case overrides (what load_scene does), then
// run_impact. An interrupted sweep resumes from results.csv, skipping the finished cases.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "wearsim/scene.hpp"
#include "wearsim/scene_file.hpp"

namespace wearsim {

// One value of a swept key.
struct SweepValue {
    std::string text;  // given to the scene as the override's value: "22.5 deg", "0.1", "rigid"
    std::string si;    // written to the tables: the value in SI, shortest exact form ("0.1"), or the word
};

// Keys varied together: the one key of a --vary KEY=SPEC, or the columns of a --cases file.
struct SweepAxis {
    std::string source;                           // as given: "impact.angle=15:90:7.5 deg", a file
    std::vector<std::string> keys;
    std::vector<std::vector<SweepValue>> points;  // points[p][k] is the value of keys[k]
    std::string option = "--vary";                // the option that gave it, for messages: "--cases"
};

// SPEC is a list "30,35,40" or an inclusive range "start:stop:step" ("15:90:5", a negative step
// counts down), optionally followed by a unit that applies to every number written without one
// ("1,2,4 GPa", "15:90:7.5 deg"). A list element may also be a word ("rigid", "auto"). Range
// values are start + k step (no accumulated rounding); stop is included when it lies within
// 1e-9 steps of one. Throws InputError("--vary", KEY=SPEC, what was expected).
std::vector<SweepValue> parse_sweep_spec(std::string_view key, std::string_view spec);
SweepAxis parse_vary(std::string_view key_equals_spec);

// A CSV file of cases: the header names scene keys, each row is one parameter point. A value is
// a number with an optional unit (30 deg) or else given to the scene as written (rigid; quote
// one that holds a comma: "[""1 mm"", ""0 mm""]"). Lines starting with '#' and blank lines are
// skipped, and so is a UTF-8 byte-order mark. Throws InputError naming the file and line.
SweepAxis read_cases_csv(const std::filesystem::path& file);

inline constexpr std::uint64_t kDefaultAimSeed = 1;

// Aim point `index` for `seed`: uniform over the lattice's primitive cell, spanned by (0, d) and
// (d sqrt(3)/2, d/2) from the origin sphere (d = surface.spacing). Counter-based (splitmix64 of
// seed and index), so it depends on nothing else: not on the thread or order of the cases.
std::array<double, 2> aim_point(std::uint64_t seed, std::uint64_t index, double spacing);

// The cases of a sweep: the Cartesian product of the axes (the first axis varies slowest),
// times `aims` aim points per parameter point, times `orientations` random orientations of a
// clump per aim (innermost). Case id = (point id * aims + aim) * orientations + orientation.
class SweepPlan {
public:
    // Reads the scene file (InputError as load_scene: missing, unreadable, invalid with the base
    // overrides). Throws InputError for an unknown varied key, a key varied twice or also given
    // with --set, impact.aim together with aims > 0, a scratch scene, or too many cases.
    // aims = 0: the scene's own aim, no aim columns.
    // orientations = 0: the scene's own projectile.orientation, no orientation columns; > 0
    // (a clump scene only): projectile.orientation uniform on SO(3), from seed and the case's
    // sample index within its point (the same orientations at every point).
    SweepPlan(std::filesystem::path scene, std::vector<Override> base, std::vector<SweepAxis> axes,
              int aims = 0, std::uint64_t seed = kDefaultAimSeed, int orientations = 0);

    const std::filesystem::path& scene_path() const { return scene_path_; }
    const std::vector<Override>& base() const { return base_; }
    const std::vector<SweepAxis>& axes() const { return axes_; }
    const std::vector<std::string>& varied_keys() const { return varied_keys_; }
    int aims() const { return aims_; }
    // A sweep of a stream scene: one row per case with the stream's summary
    // (visit_stream_summary), each stream on one thread (docs/streams.md).
    bool stream() const { return stream_; }
    // The tables have the build-up's columns (build_up.*, after the results): the scene has
    // wear.build_up, or the sweep varies it (a case without it then has NaN there).
    bool build_up_columns() const { return build_up_; }
    std::uint64_t seed() const { return seed_; }

    std::size_t points() const { return points_; }
    std::size_t aims_per_point() const { return aims_ > 0 ? static_cast<std::size_t>(aims_) : 1; }
    int orientations() const { return orientations_; }
    std::size_t orientations_per_aim() const {
        return orientations_ > 0 ? static_cast<std::size_t>(orientations_) : 1;
    }
    // the cases of one parameter point: aims x orientations
    std::size_t samples_per_point() const { return aims_per_point() * orientations_per_aim(); }
    std::size_t cases() const { return points_ * samples_per_point(); }
    // With orientations > 0: case `id`'s orientation as axis (unit) and angle [rad].
    std::array<double, 4> orientation_of(std::size_t id) const;

    // Values of varied_keys() at parameter point `point`.
    std::vector<const SweepValue*> point_values(std::size_t point) const;

    // Case `id` as `wearsim run` would take it: the overrides in order (base, the point's
    // values, then impact.aim with aims > 0) and the scene they give. The aim needs the case's
    // lattice spacing, so when surface.spacing is varied case_overrides parses the scene too.
    // Both throw InputError for an impossible case.
    std::vector<Override> case_overrides(std::size_t id) const;
    Scene case_scene(std::size_t id) const;

    // The '#' lines that open both tables: engine version, scene (path and a hash of its text),
    // overrides, axes, aims, number of cases. A resumed sweep must have the same lines.
    std::vector<std::string> header() const;
    // Columns of results.csv: case, the varied keys, [aim, aim_x, aim_y], the scalar results
    // (visit_scalar_results, or visit_stream_summary), [the build-up's], wall_time, status.
    std::vector<std::string> results_columns() const;

private:
    Scene parse(const std::vector<Override>& overrides) const;

    std::filesystem::path scene_path_;
    std::string scene_text_;
    std::shared_ptr<const SceneTemplate> scene_template_;  // scene_text_ parsed once
    std::vector<Override> base_;
    std::vector<SweepAxis> axes_;
    std::vector<std::string> varied_keys_;
    int aims_ = 0;
    std::uint64_t seed_ = kDefaultAimSeed;
    int orientations_ = 0;
    std::size_t points_ = 1;
    double base_spacing_ = 0;  // surface.spacing with the base overrides
    bool stream_ = false;      // the scene has a [stream] table
    bool build_up_ = false;    // build_up_columns()
};

struct SweepProgress {
    std::size_t total = 0;    // cases of the sweep
    std::size_t done = 0;     // finished, this call and earlier ones
    std::size_t failed = 0;   // of those, with a status other than "ok"
    std::size_t ran = 0;      // finished in this call
    double elapsed = 0;       // seconds since this call started
};

struct SweepOptions {
    std::filesystem::path out;                // DIR: results.csv, points.csv
    int threads = 0;                          // worker threads; 0: all cores
    const std::atomic<bool>* stop = nullptr;  // once true (a signal handler), no new case starts
    // Called after each finished case, one call at a time (under the results writer's lock).
    std::function<void(const SweepProgress&)> on_progress;
    // Shard `shard` of `shards` (0-based; `--shard K/N` is shard K-1 of N): only the cases
    // with case % shards == shard. Its results.csv has one more header line ("# shard: K/N")
    // and no points.csv is written: merge_sweeps joins the shards.
    std::size_t shard = 0, shards = 1;
    // Cases that have a row in another table (MPI: the sweep's own results.csv, while this
    // process writes a rank's table): neither run nor expected here. Size plan.cases().
    const std::vector<std::uint8_t>* done_elsewhere = nullptr;
};

struct SweepSummary {
    SweepProgress progress;
    std::size_t resumed = 0;  // cases found finished in DIR/results.csv at the start
    bool complete = false;    // every case has a row; results.csv is sorted, points.csv written
};

// Runs the sweep into options.out. Resumes from an existing DIR/results.csv of the same sweep
// (same header; a torn last row, as a kill can leave, is dropped and run again); a results.csv
// of another sweep is an InputError. When every case has a row, results.csv is rewritten in
// case order (so it is byte-identical for any thread count apart from wall_time) and points.csv
// is written. Memory does not grow with the number of cases beyond a few bytes per case.
SweepSummary run_sweep(const SweepPlan& plan, const SweepOptions& options);

// The header line that marks the results.csv of shard `shard` (0-based) of `shards`.
std::string shard_header_line(std::size_t shard, std::size_t shards);

// For a sweep split over MPI ranks (tools/sweep_mpi.cpp), each rank writing the table of its
// shard into a directory of `shard_root`: moves every complete row of those tables (of any
// earlier split, any N) whose case has no row yet into dir/results.csv (created with the head,
// resumed as run_sweep resumes it), then removes the tables. Returns each case's flag: 1 if it
// has a row in dir/results.csv. InputError if a table there is of another sweep.
std::vector<std::uint8_t> collect_shard_tables(const SweepPlan& plan, const std::filesystem::path& dir,
                                               const std::filesystem::path& shard_root);

struct MergeSummary {
    std::size_t tables = 0, cases = 0, failed = 0;
};

// `wearsim merge`: joins the results.csv of the shards of one sweep (the directories `dirs`,
// any number of them, each case in exactly one) into out/results.csv in case order, without
// the shard lines, and writes out/points.csv: the same bytes as the sweep run in one process
// apart from wall_time. InputError naming the directory if a table is of another sweep, a case
// is in two tables, or a case is missing (a shard not finished: rerun it to resume).
MergeSummary merge_sweeps(const std::vector<std::filesystem::path>& dirs,
                          const std::filesystem::path& out);

}  // namespace wearsim
