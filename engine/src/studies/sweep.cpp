// Sweeps (wearsim/sweep.hpp): the case plan, parallel execution with TBB, the
// results and points tables, and resuming an interrupted sweep.
//
// results.csv is appended to as cases finish (one fwrite + fflush per row, so a kill loses at
// most the row being written) and rewritten in case order once every case has a row; that
// makes it independent of the thread count. Only a few bytes per case are held in memory (the
// finished flags, and at the end an index of the rows for the sort), never the rows themselves.
#include "wearsim/sweep.hpp"
#include "wearsim/stream.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <system_error>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/output.hpp"
#include "model/clump.hpp"
#include "util/files.hpp"
#include "studies/sweep_table.hpp"
#include "util/text.hpp"

namespace wearsim {

namespace fs = std::filesystem;

namespace {

using detail::csv_field;
using detail::csv_join;
using detail::File;
using detail::for_each_line;
using detail::fnv1a64;
using detail::format_g;
using detail::open_file;
using detail::quote;
using detail::read_text_file;
using detail::replace_file;
using detail::split_csv_line;
using detail::write_all;

// A sweep larger than this is almost certainly a mistake in a SPEC (and its finished flags
// alone would take this many bytes).
constexpr std::size_t kMaxCases = 10'000'000;

// The result columns of an impact sweep (visit_scalar_results) or of a sweep of streams
// (visit_stream_summary), and with build_up the build-up's after them, "build_up." and the
// names of visit_build_up_volumes (impacts) or visit_stream_build_up (streams).
const std::vector<std::string>& result_names(bool stream, bool build_up) {
    const auto make = [](bool streams, bool volumes) {
        std::vector<std::string> names;
        const auto add = [&](std::string_view name, auto) { names.emplace_back(name); };
        const auto add_build_up = [&](std::string_view name, auto) {
            names.push_back("build_up." + std::string(name));
        };
        if (streams) {
            visit_stream_summary(StreamSummary{}, add);
            if (volumes) visit_stream_build_up(StreamBuildUp{}, add_build_up);
        } else {
            visit_scalar_results(ImpactResult{}, add);
            if (volumes) visit_build_up_volumes(BuildUpVolumes{}, add_build_up);
        }
        return names;
    };
    static const std::array<std::vector<std::string>, 4> names{make(false, false), make(false, true),
                                                               make(true, false), make(true, true)};
    return names[(stream ? 2 : 0) + (build_up ? 1 : 0)];
}

// The build-up columns of a row (results_row): the case's volumes, NaN for a case without
// build-up (a sweep that varies wear.build_up), nothing for a failed case (its row's fields
// stay empty).
void append_build_up(std::string& line, const std::optional<BuildUpVolumes>& b) {
    visit_build_up_volumes(b.value_or(BuildUpVolumes{}), [&](std::string_view, double v) {
        detail::append_csv(line, b ? v : std::nan(""));
    });
}
void append_build_up(std::string& line, const std::optional<StreamBuildUp>& b) {
    visit_stream_build_up(b.value_or(StreamBuildUp{}), [&](std::string_view, auto v) {
        if (b)
            detail::append_csv(line, v);
        else
            detail::append_csv(line, std::nan(""));
    });
}

std::optional<std::size_t> parse_case_id(std::string_view field) {
    std::size_t id = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), id);
    if (ec != std::errc() || end != field.data() + field.size()) return std::nullopt;
    return id;
}

// ---- results.csv -------------------------------------------------------------------------------

// The opening lines of a table: '#' lines and the column names.
std::vector<std::string> table_head(const SweepPlan& plan, const std::vector<std::string>& columns) {
    std::vector<std::string> head;
    for (const std::string& h : plan.header()) head.push_back("# " + h);
    head.push_back(csv_join(columns));
    return head;
}

std::string joined(const std::vector<std::string>& lines) {
    std::string text;
    for (const std::string& l : lines) (text += l) += '\n';
    return text;
}

// The scene path may be written differently (another working directory); its text hash is
// what identifies the scene.
bool same_head_line(const std::string& a, const std::string& b) {
    constexpr std::string_view scene = "# scene: ";
    return a == b || (a.starts_with(scene) && b.starts_with(scene));
}

struct Resumed {
    std::size_t done = 0, failed = 0;
};

// A results field as results_row writes it: a number, whole ("nan" and "inf" included).
bool is_number(std::string_view field) {
    double v = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
    return ec == std::errc() && end == field.data() + field.size() && !field.empty();
}

// Reads the rows of an earlier run of the same sweep: marks their cases done, drops a torn or
// duplicated row, or an "ok" row whose results (columns first_result to the status) are not all
// numbers (an edited or damaged file: found by fuzzing, points.csv took them as 0), rewriting
// the file without it, so that those cases run again. A missing file is created with the head.
Resumed resume_results(const fs::path& file, const std::vector<std::string>& head,
                       std::size_t columns, std::size_t first_result,
                       std::vector<std::uint8_t>& done) {
    Resumed r;
    std::error_code ec;
    if (!fs::exists(file, ec)) {
        File f = open_file(file, "wb");
        write_all(f.get(), joined(head), file);
        return r;
    }
    // The valid rows are copied to a temporary, which replaces the file if a row was dropped.
    std::size_t line_no = 0, dropped = 0;
    const fs::path tmp = fs::path(file).concat(".tmp");
    File copy = open_file(tmp, "wb");
    write_all(copy.get(), joined(head), tmp);
    for_each_line(file, [&](std::string_view line, bool complete, off_t) {
        const std::size_t i = line_no++;
        if (i < head.size()) {
            if (!same_head_line(std::string(line), head[i]) && !(!complete && head[i].starts_with(line)))
                throw InputError("--out", file.parent_path().string(),
                                 "a new directory, or the directory of this same sweep to resume "
                                 "it: line " + std::to_string(i + 1) + " of " + file.string() +
                                     " is " + quote(line) + ", this sweep writes " + quote(head[i]));
            return;
        }
        const auto fields = complete ? split_csv_line(line) : std::nullopt;
        const auto id = fields && fields->size() == columns ? parse_case_id(fields->front())
                                                            : std::nullopt;
        const auto numbers = [&] {
            for (std::size_t k = first_result; k + 1 < fields->size(); ++k)
                if (!is_number((*fields)[k])) return false;
            return true;
        };
        if (!id || *id >= done.size() || done[*id] || (fields->back() == "ok" && !numbers())) {
            ++dropped;
            return;
        }
        done[*id] = 1;
        ++r.done;
        if (fields->back() != "ok") ++r.failed;
        std::string row(line);
        row += '\n';
        write_all(copy.get(), row, tmp, /*flush=*/false);
    });
    copy.reset();
    // <=: a head whose last line is torn (no '\n') is rewritten too, or the first row would be
    // appended to it (found by fuzz_resume: that case was lost and the head damaged)
    if (dropped > 0 || line_no <= head.size())
        fs::rename(tmp, file);
    else
        fs::remove(tmp, ec);
    return r;
}

// Rewrites results.csv in case order. Reads an index (id, offset, length) of the rows, not the
// rows themselves, and copies each row from its offset.
void sort_results(const fs::path& file, const std::vector<std::string>& head) {
    struct Row {
        std::size_t id;
        off_t offset;
        std::size_t length;
    };
    std::vector<Row> rows;
    std::size_t line_no = 0;
    bool sorted = true;
    for_each_line(file, [&](std::string_view line, bool, off_t offset) {
        if (line_no++ < head.size()) return;
        const auto id = parse_case_id(line.substr(0, line.find(',')));
        if (!id)
            throw InputError(file.string(), std::string(line),
                             "a row that starts with its case id (was the file edited?)");
        if (!rows.empty() && *id < rows.back().id) sorted = false;
        rows.push_back({*id, offset, line.size() + 1});
    });
    if (sorted) return;
    std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
    File in = open_file(file, "rb");
    replace_file(file, [&](std::FILE* out, const fs::path& tmp) {
        write_all(out, joined(head), tmp);
        std::string buf;
        for (const Row& r : rows) {
            buf.resize(r.length);
            if (fseeko(in.get(), r.offset, SEEK_SET) != 0 ||
                std::fread(buf.data(), 1, r.length, in.get()) != r.length)
                throw IoError("reading " + file.string() + " failed: " + detail::system_reason());
            if (buf.back() != '\n') buf += '\n';
            write_all(out, buf, tmp, /*flush=*/false);
        }
        write_all(out, "", tmp);
    });
}

// Running mean and sum of squared deviations (Welford): one pass, fixed order.
struct Stats {
    std::size_t n = 0;
    double mean = 0, m2 = 0;
    void add(double x) {
        ++n;
        const double d = x - mean;
        mean += d / static_cast<double>(n);
        m2 += d * (x - mean);
    }
    double sd() const { return n > 1 ? std::sqrt(m2 / static_cast<double>(n - 1)) : std::nan(""); }
    double se() const { return sd() / std::sqrt(static_cast<double>(n)); }
};

// The columns between the varied keys and the results: aim, aim_x, aim_y (--aims); orientation
// and its axis and angle (--orientations).
std::size_t sample_columns(const SweepPlan& plan) {
    return (plan.aims() > 0 ? 3 : 0) + (plan.orientations() > 0 ? 5 : 0);
}

// points.csv from a sorted results.csv whose head is `header` ('#' lines, without "# ") and the
// columns: a point's cases are consecutive rows, its values those of its first row. `keys`
// varied keys, `samples` cases per point (aims x orientations), `sample_columns` columns between
// the keys and the results (sample_columns above); the result columns of a sweep of streams when
// `stream`.
void write_points(const std::vector<std::string>& header, const std::vector<std::string>& keys,
                  std::size_t samples, std::size_t sample_columns, bool stream, bool build_up,
                  const fs::path& results, const fs::path& points) {
    const std::size_t first_result = 1 + keys.size() + sample_columns;
    const std::vector<std::string>& names = result_names(stream, build_up);
    std::vector<std::string> columns{"point"};
    columns.insert(columns.end(), keys.begin(), keys.end());
    columns.insert(columns.end(), {"cases", "ok"});
    for (const std::string& n : names)
        for (const char* s : {".mean", ".sd", ".se"}) columns.push_back(n + s);
    std::vector<std::string> head;
    for (const std::string& h : header) head.push_back("# " + h);
    head.push_back(csv_join(columns));
    const std::size_t result_head = header.size() + 1;

    replace_file(points, [&](std::FILE* out, const fs::path& tmp) {
        write_all(out, joined(head), tmp);
        std::vector<Stats> stats(names.size());
        std::size_t point = 0, cases = 0, ok = 0, line_no = 0;
        std::string values;  // ",<value>" of each varied key at `point`
        const auto flush = [&] {
            std::string line = std::to_string(point) + values;
            line += "," + std::to_string(cases) + "," + std::to_string(ok);
            for (const Stats& s : stats) {
                detail::append_csv(line, s.n ? s.mean : std::nan(""));
                detail::append_csv(line, s.sd());
                detail::append_csv(line, s.se());
            }
            write_all(out, line + '\n', tmp, /*flush=*/false);
            stats.assign(names.size(), Stats{});
            cases = ok = 0;
        };
        for_each_line(results, [&](std::string_view line, bool, off_t) {
            if (line_no++ < result_head) return;
            const auto fields = split_csv_line(line);
            if (!fields || fields->size() != first_result + names.size() + 2)
                throw InputError(results.string(), std::string(line),
                                 "a row of every results column (was the file edited?)");
            const std::size_t p = *parse_case_id(fields->front()) / samples;
            if (p != point || cases == 0) {
                if (cases > 0) flush();
                point = p;
                values.clear();
                for (std::size_t k = 1; k <= keys.size(); ++k) (values += ',') += csv_field((*fields)[k]);
            }
            ++cases;
            if (fields->back() != "ok") return;
            ++ok;
            for (std::size_t k = 0; k < names.size(); ++k)
                stats[k].add(std::strtod((*fields)[first_result + k].c_str(), nullptr));
        });
        if (cases > 0) flush();
        write_all(out, "", tmp);
    });
}

// ---- cases -------------------------------------------------------------------------------------

// The outcome of one case: its results, or why it has none.
struct CaseOutcome {
    std::optional<std::array<double, 2>> aim;  // with aims > 0, once the scene could be read
    std::optional<ImpactResult> result;        // empty when the case failed
    std::optional<StreamSummary> stream;       // (a sweep of streams)
    std::string status;                        // "ok", "error: <message>", "run stopped: <message>"
    double wall_time = 0;                      // reading the scene and running it [s]
};

// Runs case `id` in `workspace`. InputError and RunError become the status; anything else
// (out of memory, a bug) is thrown.
CaseOutcome run_case(const SweepPlan& plan, std::size_t id, Workspace& workspace) {
    const auto start = std::chrono::steady_clock::now();
    CaseOutcome out;
    try {
        Scene scene = plan.case_scene(id);
        scene.run.surface_snapshot = false;  // not part of any table
        if (plan.aims() > 0) out.aim = scene.impact.aim;
        if (plan.stream()) {
            StreamOptions one;
            one.threads = 1;  // (the sweep runs its cases at once)
            out.stream = run_stream(scene, one).summary;
        } else {
            out.result = run_impact(scene, workspace);
        }
        out.status = "ok";
    } catch (const InputError& e) {
        out.status = std::string("error: ") + e.what();
    } catch (const RunError& e) {
        out.status = std::string("run stopped: ") + e.what();
    }
    out.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

// Its results.csv row, '\n'-terminated. Numbers are written so that they read back to the same
// doubles (%.17g); only wall_time differs between two runs of the same case.
std::string results_row(const SweepPlan& plan, std::size_t id, const CaseOutcome& outcome) {
    std::string line = std::to_string(id);
    for (const SweepValue* v : plan.point_values(id / plan.samples_per_point()))
        (line += ',') += csv_field(v->si);
    if (plan.aims() > 0) {
        line += "," + std::to_string(id % plan.samples_per_point() / plan.orientations_per_aim());
        if (outcome.aim)
            for (double c : *outcome.aim) detail::append_csv(line, c);
        else
            line += ",,";
    }
    if (plan.orientations() > 0) {  // its index in the point, axis and angle
        line += "," + std::to_string(id % plan.samples_per_point());
        for (double c : plan.orientation_of(id)) detail::append_csv(line, c);
    }
    if (outcome.result) {
        visit_scalar_results(*outcome.result, [&](const std::string&, auto v) { detail::append_csv(line, v); });
        if (plan.build_up_columns()) append_build_up(line, outcome.result->build_up);
    } else if (outcome.stream) {
        visit_stream_summary(*outcome.stream, [&](std::string_view, auto v) { detail::append_csv(line, v); });
        if (plan.build_up_columns()) append_build_up(line, outcome.stream->build_up);
    } else {
        line.append(result_names(plan.stream(), plan.build_up_columns()).size(), ',');
    }
    line += "," + format_g(outcome.wall_time, 6);
    (line += ',') += csv_field(outcome.status);
    return line + '\n';
}

}  // namespace

// ---- the plan ----------------------------------------------------------------------------------

SweepPlan::SweepPlan(fs::path scene, std::vector<Override> base, std::vector<SweepAxis> axes,
                     int aims, std::uint64_t seed, int orientations)
    : scene_path_(std::move(scene)), base_(std::move(base)), axes_(std::move(axes)), aims_(aims),
      seed_(seed), orientations_(orientations) {
    if (aims_ < 0) throw InputError("--aims", std::to_string(aims_), "a number of aim points >= 0");
    if (orientations_ < 0)
        throw InputError("--orientations", std::to_string(orientations_), "a number of orientations >= 0");
    const Scene base_scene = load_scene(scene_path_, base_);  // the file's own errors first
    if (orientations_ > 0 && !detail::is_clump(base_scene))
        throw InputError("--orientations", std::to_string(orientations_),
                         "a clump scene (projectile.shape other than \"sphere\") to orient");
    base_spacing_ = base_scene.surface.spacing;
    scene_text_ = read_text_file(scene_path_);
    scene_template_ = std::make_shared<const SceneTemplate>(scene_text_, scene_path_.string());
    switch (base_scene.kind()) {
    case SceneKind::impact: stream_ = false; break;
    case SceneKind::scratch:
        throw InputError(scene_path_.string(), "",
                         "an impact scene: a sweep runs impacts, and this scene has a [scratch] table");
    case SceneKind::stream: stream_ = true; break;
    }
    build_up_ = base_scene.model.build_up != BuildUp::none;  // (or a varied wear.build_up, below)
    if (stream_ && aims_ > 0)
        throw InputError("--aims", std::to_string(aims_),
                         "0 for a stream scene (a stream draws its own aims: stream.area, stream.seed)");

    const auto in_base = [&](const std::string& key) {
        return std::any_of(base_.begin(), base_.end(), [&](const Override& o) { return o.key == key; });
    };
    if (aims_ > 0 && in_base("impact.aim"))
        throw InputError("--set", "impact.aim", "no impact.aim together with --aims (the aims set it)");
    if (orientations_ > 0 && in_base("projectile.orientation"))
        throw InputError("--set", "projectile.orientation",
                         "no projectile.orientation together with --orientations (they set it)");
    for (const SweepAxis& axis : axes_) {
        if (axis.points.empty()) throw InputError(axis.option, axis.source, "at least one value");
        for (std::size_t k = 0; k < axis.keys.size(); ++k) {
            const std::string& key = axis.keys[k];
            if (std::find(varied_keys_.begin(), varied_keys_.end(), key) != varied_keys_.end())
                throw InputError(axis.option, key, "each key varied once (" + key + " is varied twice)");
            if (in_base(key))
                throw InputError(axis.option, key, "a key not also given with --set");
            if (aims_ > 0 && key == "impact.aim")
                throw InputError(axis.option, key, "no impact.aim together with --aims (the aims set it)");
            if (orientations_ > 0 && key == "projectile.orientation")
                throw InputError(axis.option, key,
                                 "no projectile.orientation together with --orientations (they set it)");
            varied_keys_.push_back(key);
            if (key == "wear.build_up") build_up_ = true;
            // An unknown key would fail every case: report it now. Its InputError names the
            // key with no value ("did you mean ..."); other errors of this one value are left
            // to the cases, since another combination may be valid.
            std::vector<Override> probe = base_;
            probe.push_back({key, axis.points.front()[k].text});
            try {
                parse(probe);
            } catch (const InputError& e) {
                if (e.key() == key && e.value().empty()) throw;
            }
        }
        if (points_ > kMaxCases / axis.points.size())
            throw InputError(axis.option, axis.source, "at most " + std::to_string(kMaxCases) + " cases in all");
        points_ *= axis.points.size();
    }
    if (points_ > kMaxCases / aims_per_point())
        throw InputError("--aims", std::to_string(aims_), "at most " + std::to_string(kMaxCases) + " cases in all");
    if (points_ * aims_per_point() > kMaxCases / orientations_per_aim())
        throw InputError("--orientations", std::to_string(orientations_),
                         "at most " + std::to_string(kMaxCases) + " cases in all");
}

Scene SweepPlan::parse(const std::vector<Override>& overrides) const {
    return scene_template_->instantiate(overrides);
}

std::vector<const SweepValue*> SweepPlan::point_values(std::size_t point) const {
    std::vector<const SweepValue*> values(varied_keys_.size());
    std::size_t key = values.size();
    for (std::size_t a = axes_.size(); a-- > 0;) {  // the last axis varies fastest
        const SweepAxis& axis = axes_[a];
        const std::vector<SweepValue>& p = axis.points[point % axis.points.size()];
        point /= axis.points.size();
        for (std::size_t k = axis.keys.size(); k-- > 0;) values[--key] = &p[k];
    }
    return values;
}

std::vector<Override> SweepPlan::case_overrides(std::size_t id) const {
    if (id >= cases()) throw std::out_of_range("case " + std::to_string(id) + " of a sweep of " + std::to_string(cases()));
    std::vector<Override> overrides = base_;
    const std::vector<const SweepValue*> values = point_values(id / samples_per_point());
    for (std::size_t k = 0; k < values.size(); ++k) overrides.push_back({varied_keys_[k], values[k]->text});
    if (aims_ > 0) {
        // Only surface.spacing sets the spacing: unless it is varied, it is the base scene's.
        const bool varied_spacing = std::find(varied_keys_.begin(), varied_keys_.end(), "surface.spacing") != varied_keys_.end();
        const double spacing = varied_spacing ? parse(overrides).surface.spacing : base_spacing_;
        const std::size_t aim_index = id % samples_per_point() / orientations_per_aim();
        const std::array<double, 2> aim = aim_point(seed_, aim_index, spacing);
        overrides.push_back({"impact.aim", "[" + format_g(aim[0], 17) + ", " + format_g(aim[1], 17) + "]"});
    }
    if (orientations_ > 0) {
        const std::array<double, 4> o = orientation_of(id);
        overrides.push_back({"projectile.orientation",
                             "{axis = [" + format_g(o[0], 17) + ", " + format_g(o[1], 17) + ", " +
                                 format_g(o[2], 17) + "], angle = \"" + format_g(o[3], 17) + " rad\"}"});
    }
    return overrides;
}

std::array<double, 4> SweepPlan::orientation_of(std::size_t id) const {
    ProjectileSpec p;  // the draw of engine/src/model/clump.cpp scene_orientation
    p.orientation_random = true;
    p.orientation_seed = seed_;
    p.orientation_index = id % samples_per_point();
    const Eigen::AngleAxisd a(detail::scene_orientation(p));
    return {a.axis().x(), a.axis().y(), a.axis().z(), a.angle()};
}

Scene SweepPlan::case_scene(std::size_t id) const { return parse(case_overrides(id)); }

std::vector<std::string> SweepPlan::header() const {
    std::vector<std::string> h{"engine: wearsim " WEARSIM_VERSION,
                               "scene: " + scene_path_.string(),
                               "scene text: fnv1a64 " + fnv1a64(scene_text_)};
    for (const Override& o : base_) h.push_back("set: " + o.key + "=" + o.value);
    for (const SweepAxis& a : axes_) h.push_back("vary: " + a.source);
    if (aims_ > 0)
        h.push_back("aims: " + std::to_string(aims_) + " per point, seed " + std::to_string(seed_) +
                    ", uniform over the lattice cell spanned by (0, d) and (d sqrt(3)/2, d/2)");
    if (orientations_ > 0)
        h.push_back("orientations: " + std::to_string(orientations_) + " per aim, seed " +
                    std::to_string(seed_) + ", uniform on SO(3)");
    h.push_back("cases: " + std::to_string(cases()) + " (" + std::to_string(points_) + " points x " +
                std::to_string(aims_per_point()) + " aims" +
                (orientations_ > 0 ? " x " + std::to_string(orientations_) + " orientations" : "") + ")");
    return h;
}

std::vector<std::string> SweepPlan::results_columns() const {
    std::vector<std::string> c{"case"};
    c.insert(c.end(), varied_keys_.begin(), varied_keys_.end());
    if (aims_ > 0) c.insert(c.end(), {"aim", "aim_x", "aim_y"});
    if (orientations_ > 0)
        c.insert(c.end(), {"orientation", "orientation_axis_x", "orientation_axis_y",
                           "orientation_axis_z", "orientation_angle"});
    const std::vector<std::string>& results = result_names(stream_, build_up_);
    c.insert(c.end(), results.begin(), results.end());
    c.insert(c.end(), {"wall_time", "status"});
    return c;
}

// ---- the sweep ---------------------------------------------------------------------------------

SweepSummary run_sweep(const SweepPlan& plan, const SweepOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    detail::prepare_output_directory(options.out);
    std::error_code ec;
    const fs::path results = options.out / "results.csv", points = options.out / "points.csv";
    const std::vector<std::string> columns = plan.results_columns();
    std::vector<std::string> head = table_head(plan, columns);
    if (options.shards == 0 || options.shard >= options.shards)
        throw std::invalid_argument("run_sweep: shard " + std::to_string(options.shard) + " of " +
                                    std::to_string(options.shards));
    if (options.shards > 1)
        head.insert(head.end() - 1, "# " + shard_header_line(options.shard, options.shards));

    // The cases of other shards are marked done: they are neither run nor resumed.
    std::vector<std::uint8_t> done(plan.cases(), 0);
    for (std::size_t id = 0; id < done.size(); ++id)
        done[id] = id % options.shards != options.shard ||
                   (options.done_elsewhere && (*options.done_elsewhere)[id]);
    const std::size_t total = static_cast<std::size_t>(std::count(done.begin(), done.end(), 0));
    const std::size_t first_result = 1 + plan.varied_keys().size() + sample_columns(plan);
    const Resumed resumed = resume_results(results, head, columns.size(), first_result, done);
    SweepSummary summary;
    summary.resumed = resumed.done;
    SweepProgress& progress = summary.progress;
    progress.total = total;
    progress.done = resumed.done;
    progress.failed = resumed.failed;

    if (progress.done < total) {
        fs::remove(points, ec);  // of no use until every case has a row
        File out = open_file(results, "ab");
        std::mutex mutex;
        const auto stopped = [&] { return options.stop && options.stop->load(std::memory_order_relaxed); };
        tbb::enumerable_thread_specific<Workspace> workspaces;  // one per worker thread
        tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
        arena.execute([&] {
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, done.size()),
                              [&](const tbb::blocked_range<std::size_t>& range) {
                Workspace& workspace = workspaces.local();
                for (std::size_t id = range.begin(); id != range.end(); ++id) {
                    if (stopped()) return;
                    if (done[id]) continue;
                    const CaseOutcome outcome = run_case(plan, id, workspace);
                    const std::string row = results_row(plan, id, outcome);
                    const std::lock_guard lock(mutex);
                    write_all(out.get(), row, results);
                    ++progress.done;
                    ++progress.ran;
                    if (outcome.status != "ok") ++progress.failed;
                    progress.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                    if (options.on_progress) options.on_progress(progress);
                }
            });
        });
    }
    progress.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    summary.complete = progress.done == total;
    if (summary.complete) {
        sort_results(results, head);
        if (options.shards == 1)
            write_points(plan.header(), plan.varied_keys(), plan.samples_per_point(),
                         sample_columns(plan), plan.stream(), plan.build_up_columns(), results,
                         points);
    }
    return summary;
}

// ---- shards ------------------------------------------------------------------------------------

std::string shard_header_line(std::size_t shard, std::size_t shards) {
    return "shard: " + std::to_string(shard + 1) + "/" + std::to_string(shards) +
           " (the cases with case % " + std::to_string(shards) + " = " + std::to_string(shard) + ")";
}

std::vector<std::uint8_t> collect_shard_tables(const SweepPlan& plan, const fs::path& dir,
                                               const fs::path& shard_root) {
    detail::prepare_output_directory(dir);
    const fs::path results = dir / "results.csv";
    const std::vector<std::string> columns = plan.results_columns();
    const std::vector<std::string> head = table_head(plan, columns);
    const std::size_t first_result = 1 + plan.varied_keys().size() + sample_columns(plan);
    std::vector<std::uint8_t> done(plan.cases(), 0);
    resume_results(results, head, columns.size(), first_result, done);
    std::error_code ec;
    if (!fs::is_directory(shard_root, ec)) return done;
    std::vector<fs::path> tables;
    for (fs::directory_iterator it(shard_root, ec), end; !ec && it != end; it.increment(ec))
        if (fs::is_regular_file(it->path() / "results.csv")) tables.push_back(it->path() / "results.csv");
    std::sort(tables.begin(), tables.end());
    File out = open_file(results, "ab");
    for (const fs::path& table : tables) {
        // its own copy of resume_results's checks: the head (plus its shard line), whole rows
        std::vector<std::string> own_head;
        bool in_head = true;
        for_each_line(table, [&](std::string_view line, bool complete, off_t) {
            if (in_head) {
                if (!line.starts_with("# shard: ")) own_head.emplace_back(line);
                in_head = line.starts_with("#");
                if (!in_head) {
                    for (std::size_t i = 0; i < std::max(own_head.size(), head.size()); ++i)
                        if (i >= own_head.size() || i >= head.size() || !same_head_line(own_head[i], head[i]))
                            throw InputError("--out", dir.string(),
                                             "the directory of this same sweep to resume it: " + table.string() +
                                                 " is a table of another sweep");
                }
                return;
            }
            const auto fields = complete ? split_csv_line(line) : std::nullopt;
            const auto id = fields && fields->size() == columns.size() ? parse_case_id(fields->front())
                                                                      : std::nullopt;
            if (!id || *id >= done.size() || done[*id]) return;  // torn, damaged, or already there
            if (fields->back() == "ok")
                for (std::size_t k = first_result; k + 1 < fields->size(); ++k)
                    if (!is_number((*fields)[k])) return;
            done[*id] = 1;
            write_all(out.get(), std::string(line) + '\n', results);
        });
    }
    out.reset();
    for (const fs::path& table : tables) fs::remove_all(table.parent_path(), ec);
    fs::remove(shard_root, ec);
    return done;
}

MergeSummary merge_sweeps(const std::vector<fs::path>& dirs, const fs::path& out) {
    if (dirs.empty()) throw InputError("merge", "", "at least one directory of a sweep's shard");
    std::error_code ec;
    for (const fs::path& d : dirs)
        if (fs::equivalent(d, out, ec))
            throw InputError("--out", out.string(), "a directory that is not one of the shards");
    // Each table's head without its shard line: '#' lines, then the columns.
    std::vector<std::string> head;  // of the first table: the merged table's
    struct Row {
        std::size_t id, table;
        off_t offset;
        std::size_t length;
    };
    std::vector<Row> rows;
    std::size_t cases = 0, columns = 0;
    for (std::size_t t = 0; t < dirs.size(); ++t) {
        const fs::path file = dirs[t] / "results.csv";
        if (!fs::is_regular_file(file, ec))
            throw InputError(dirs[t].string(), "", "the directory of a sweep or a shard of one (it has no results.csv)");
        std::vector<std::string> own;
        bool in_head = true;
        for_each_line(file, [&](std::string_view line, bool complete, off_t offset) {
            if (in_head) {
                if (!complete) return;  // a torn head: no rows
                if (line.starts_with("# shard: ")) return;
                own.emplace_back(line);
                in_head = line.starts_with("#");
                if (in_head) return;
                if (t == 0) {
                    head = own;
                    const auto fields = split_csv_line(line);
                    columns = fields ? fields->size() : 0;
                    for (const std::string& h : head)
                        if (h.starts_with("# cases: ")) cases = std::strtoull(h.c_str() + 9, nullptr, 10);
                    if (cases == 0 || columns == 0)
                        throw InputError(file.string(), "", "a results.csv written by wearsim sweep (no cases line)");
                } else {
                    for (std::size_t i = 0; i < std::max(own.size(), head.size()); ++i)
                        if (i >= own.size() || i >= head.size() || !same_head_line(own[i], head[i]))
                            throw InputError(dirs[t].string(), i < own.size() ? own[i] : "",
                                             "a shard of the same sweep as " + dirs[0].string() + " (its line " +
                                                 quote(i < head.size() ? head[i] : "") + ")");
                }
                return;
            }
            if (!complete) return;  // torn by a kill: that case is missing
            const auto fields = split_csv_line(line);
            const auto id = fields && fields->size() == columns ? parse_case_id(fields->front()) : std::nullopt;
            if (!id || *id >= cases)
                throw InputError(file.string(), std::string(line), "a row of the sweep's results (was the file edited?)");
            rows.push_back({*id, t, offset, line.size() + 1});
        });
        if (in_head) throw InputError(file.string(), "", "a results.csv with a line of column names");
    }
    std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
    for (std::size_t k = 1; k < rows.size(); ++k)
        if (rows[k].id == rows[k - 1].id)
            throw InputError("merge", dirs[rows[k - 1].table].string() + " " + dirs[rows[k].table].string(),
                             "each case in one table (case " + std::to_string(rows[k].id) + " is in both)");
    if (rows.size() != cases) {
        std::size_t missing = 0;
        while (missing < rows.size() && rows[missing].id == missing) ++missing;
        throw InputError("merge", std::to_string(rows.size()) + " of " + std::to_string(cases) + " cases",
                         "every case of the sweep (case " + std::to_string(missing) +
                             " and others are missing: a shard not given or not finished; run its "
                             "`wearsim sweep ... --shard K/N` again to finish it)");
    }

    detail::prepare_output_directory(out);
    MergeSummary summary;
    summary.tables = dirs.size();
    summary.cases = cases;
    const fs::path results = out / "results.csv";
    fs::remove(out / "points.csv", ec);
    {
        std::vector<File> in;
        for (const fs::path& d : dirs) in.push_back(open_file(d / "results.csv", "rb"));
        replace_file(results, [&](std::FILE* o, const fs::path& tmp) {
            write_all(o, joined(head), tmp);
            std::string buf;
            for (const Row& r : rows) {
                buf.resize(r.length);
                if (fseeko(in[r.table].get(), r.offset, SEEK_SET) != 0 ||
                    std::fread(buf.data(), 1, r.length, in[r.table].get()) != r.length)
                    throw IoError("reading " + (dirs[r.table] / "results.csv").string() + " failed: " +
                                  detail::system_reason());
                if (buf.back() != '\n') buf += '\n';
                if (!buf.ends_with(",ok\n")) ++summary.failed;
                write_all(o, buf, tmp, /*flush=*/false);
            }
            write_all(o, "", tmp);
        });
    }
    // points.csv from the merged table's own head and columns
    std::vector<std::string> header;  // without "# "
    std::size_t aims = 1, orientations = 1;  // per point, per aim
    for (std::size_t i = 0; i + 1 < head.size(); ++i) {
        header.push_back(head[i].substr(2));
        if (header.back().starts_with("aims: ")) aims = std::strtoull(header.back().c_str() + 6, nullptr, 10);
        if (header.back().starts_with("orientations: "))
            orientations = std::strtoull(header.back().c_str() + 14, nullptr, 10);
    }
    const std::vector<std::string> names = *split_csv_line(head.back());
    // an impact sweep's first result column, or a sweep of streams'
    auto first = std::find(names.begin(), names.end(), result_names(false, false).front());
    const bool stream = first == names.end();
    if (stream) first = std::find(names.begin(), names.end(), result_names(true, false).front());
    const bool build_up =
        std::find(names.begin(), names.end(), result_names(stream, true).back()) != names.end();
    // the sample columns before the results: orientation (5) after aim (3), as sample_columns
    const bool orientation_columns = first - names.begin() >= 6 && *(first - 5) == "orientation";
    const auto before_orientation = first - (orientation_columns ? 5 : 0);
    const bool aim_columns = before_orientation - names.begin() >= 4 && *(before_orientation - 3) == "aim";
    if (first == names.end() || aims == 0 || orientations == 0)
        throw InputError((dirs[0] / "results.csv").string(), head.back(), "the columns of a sweep's results.csv");
    const std::vector<std::string> keys(names.begin() + 1, before_orientation - (aim_columns ? 3 : 0));
    write_points(header, keys, aims * orientations, (aim_columns ? 3 : 0) + (orientation_columns ? 5 : 0),
                 stream, build_up, results, out / "points.csv");
    return summary;
}

}  // namespace wearsim
