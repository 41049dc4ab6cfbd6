// Sweeps (wearsim/sweep.hpp): SPEC parsing, the case plan, parallel execution with TBB, the
// results and points tables, and resuming an interrupted sweep.
//
// results.csv is appended to as cases finish (one fwrite + fflush per row, so a kill loses at
// most the row being written) and rewritten in case order once every case has a row; that
// makes it independent of the thread count. Only a few bytes per case are held in memory (the
// finished flags, and at the end an index of the rows for the sort), never the rows themselves.
#include "wearsim/sweep.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "wearsim/error.hpp"
#include "wearsim/output.hpp"
#include "text.hpp"

namespace wearsim {

namespace fs = std::filesystem;

namespace {

using detail::trim;

// A sweep larger than this is almost certainly a mistake in a SPEC (and its finished flags
// alone would take this many bytes).
constexpr std::size_t kMaxCases = 10'000'000;
constexpr std::size_t kMaxAxisValues = 1'000'000;

const char* const kSpecForm =
    "a list such as 30,35,40 or an inclusive range start:stop:step such as 15:90:5, "
    "optionally followed by a unit (\"1,2,4 GPa\", \"15:90:7.5 deg\")";

std::string quote(std::string_view s) { return "\"" + std::string(s) + "\""; }

std::string format_g(double v, int digits) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

// FNV-1a, 64 bit: a fingerprint of the scene text (and a cases file) for the header, so that a
// sweep is not resumed on a scene that has changed since.
std::string fnv1a64(std::string_view text) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
    char buf[20];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

std::string read_text_file(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in && !in.eof())
        throw InputError(file.string(), "", std::string("a readable file (") + std::strerror(errno) + ")");
    return text.str();
}

// ---- values ------------------------------------------------------------------------------------

// Every dimension a scene quantity can have (wearsim/scene_file.hpp); a unit names exactly one.
constexpr Dimension kDimensions[] = {Dimension::dimensionless, Dimension::length,
                                     Dimension::time,          Dimension::speed,
                                     Dimension::pressure,      Dimension::density,
                                     Dimension::angle,         Dimension::force};

// The dimension whose units include `unit` ("deg" -> angle), by the unit table of scene files;
// empty if there is none. Values converted with it are the doubles the scene will hold.
std::optional<Dimension> dimension_of(std::string_view unit) {
    if (unit.empty()) return Dimension::dimensionless;
    const std::string one = "1 " + std::string(unit);
    for (Dimension d : kDimensions) {
        try {
            parse_quantity(one, d, "");
            return d;
        } catch (const InputError&) {
        }
    }
    return std::nullopt;
}

// A value in SI for the tables, reading back to the same double: an integer as one ("30",
// "6600000000"), anything else in its shortest form ("0.1", "1e-08").
std::string si_text(double v) {
    if (v == std::trunc(v) && std::abs(v) < 1e15) return format_g(v, 16);
    return detail::shortest_number(v);
}

// One list element or cases-file value: a number with an optional unit, or a word.
struct Element {
    std::string number;  // the number as written; empty for a word
    std::string unit;    // may be empty
    std::string word;    // "rigid", "auto", "none"
};

std::optional<double> parse_number(std::string_view s) {
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
    return v;
}

bool is_word(std::string_view s) {
    if (s.empty() || !std::isalpha(static_cast<unsigned char>(s.front()))) return false;
    return std::all_of(s.begin(), s.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
    });
}

// Empty if `text` is neither "number [unit]" nor a word.
std::optional<Element> parse_element(std::string_view text) {
    text = trim(text);
    double v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc()) {
        if (!is_word(text)) return std::nullopt;
        return Element{{}, {}, std::string(text)};
    }
    const auto n = static_cast<std::size_t>(end - text.data());
    return Element{std::string(text.substr(0, n)), std::string(trim(text.substr(n))), {}};
}

SweepValue number_value(const std::string& number, const std::string& unit, Dimension dim) {
    const std::string text = unit.empty() ? number : number + " " + unit;
    return {text, si_text(parse_quantity(text, dim, ""))};
}

// The value of an element with its SI text for the tables; `fail` builds the error for a bad unit.
template <class Fail>
SweepValue sweep_value(const Element& e, Fail&& fail) {
    if (!e.word.empty()) return {e.word, e.word};
    const auto dim = dimension_of(e.unit);
    if (!dim) throw fail(quote(e.unit) + " is not a unit of any scene quantity");
    return number_value(e.number, e.unit, *dim);
}

// "start:stop:step [unit]" -> values start + k step, k = 0..n.
std::vector<SweepValue> parse_range(std::string_view spec, const std::string& arg) {
    const auto fail = [&](const std::string& why) {
        return InputError("--vary", arg,
                          "a range start:stop:step such as 15:90:5 or 15:90:7.5 deg; " + why);
    };
    std::vector<std::string_view> parts;
    for (std::size_t from = 0;;) {
        const std::size_t colon = spec.find(':', from);
        parts.push_back(trim(spec.substr(from, colon - from)));
        if (colon == std::string_view::npos) break;
        from = colon + 1;
    }
    if (parts.size() != 3)
        throw fail("it has " + std::to_string(parts.size()) + " parts separated by ':', not 3");
    const auto step_element = parse_element(parts[2]);
    const auto start = parse_number(parts[0]), stop = parse_number(parts[1]);
    if (!start || !stop || !step_element || step_element->number.empty())
        throw fail("start, stop and step must be numbers (a unit goes once, after the step)");
    const double step = *parse_number(step_element->number);
    const std::string& unit = step_element->unit;
    const auto dim = dimension_of(unit);
    if (!dim) throw fail(quote(unit) + " is not a unit of any scene quantity");
    if (!std::isfinite(*start) || !std::isfinite(*stop) || !std::isfinite(step))
        throw fail("start, stop and step must be finite");
    if (step == 0.0) throw fail("the step is 0");
    const double ratio = (*stop - *start) / step;
    if (ratio < -1e-9)
        throw fail("the step goes away from stop (count down with a negative step: 90:15:-5)");
    const double n = std::floor(ratio + 1e-9);
    if (n + 1 > static_cast<double>(kMaxAxisValues))
        throw fail("it has more than " + std::to_string(kMaxAxisValues) + " values");

    std::vector<SweepValue> values;
    const auto count = static_cast<std::size_t>(n) + 1;
    for (std::size_t k = 0; k < count; ++k) {
        // 15 digits: start + k step without the rounding noise of the product (0.1 + 2 * 0.1
        // is 0.30000000000000004, written 0.3).
        const std::string number = format_g(*start + static_cast<double>(k) * step, 15);
        values.push_back(number_value(number, unit, *dim));
        if (k > 0 && values[k].text == values[k - 1].text)
            throw fail("the step is too small for its values to differ in 15 digits");
    }
    return values;
}

// "30,35,40 [unit]": the unit after the last element applies to every number without one.
std::vector<SweepValue> parse_list(std::string_view spec, const std::string& arg) {
    const auto fail = [&](const std::string& why) {
        return InputError("--vary", arg, std::string(kSpecForm) + "; " + why);
    };
    std::vector<Element> elements;
    for (std::size_t from = 0;;) {
        const std::size_t comma = spec.find(',', from);
        const std::string_view text = trim(spec.substr(from, comma - from));
        if (text.empty())
            throw fail("value " + std::to_string(elements.size() + 1) + " of the list is empty");
        const auto e = parse_element(text);
        if (!e) throw fail(quote(text) + " is neither a number (with an optional unit) nor a word");
        elements.push_back(*e);
        if (comma == std::string_view::npos) break;
        from = comma + 1;
    }
    const std::string shared_unit = elements.back().unit;
    std::vector<SweepValue> values;
    for (Element& e : elements) {
        if (!e.number.empty() && e.unit.empty()) e.unit = shared_unit;
        values.push_back(sweep_value(e, fail));
        for (std::size_t k = 0; k + 1 < values.size(); ++k)
            if (values[k].text == values.back().text)
                throw fail(quote(values.back().text) + " is given twice");
    }
    return values;
}

// ---- CSV ---------------------------------------------------------------------------------------

// A field as CSV: quoted when it holds a separator, a quote or a line break.
std::string csv_field(std::string_view s) {
    if (s.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(s);
    std::string q = "\"";
    for (char c : s) {
        if (c == '"') q += '"';
        q += (c == '\n' || c == '\r') ? ' ' : c;
    }
    return q + '"';
}

std::vector<std::string> scalar_result_names() {
    std::vector<std::string> names;
    visit_scalar_results(ImpactResult{}, [&](const std::string& name, auto) { names.push_back(name); });
    return names;
}

const std::vector<std::string>& result_names() {
    static const std::vector<std::string> names = scalar_result_names();
    return names;
}

std::string csv_join(const std::vector<std::string>& fields) {
    std::string line;
    for (std::size_t k = 0; k < fields.size(); ++k) (line += k ? "," : "") += csv_field(fields[k]);
    return line;
}

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File open_file(const fs::path& file, const char* mode) {
    File f(std::fopen(file.c_str(), mode));
    if (!f) throw std::runtime_error("cannot open " + file.string() + ": " + std::strerror(errno));
    return f;
}

// Writes `text`; with `flush`, hands it to the system at once (a row survives a kill).
void write_all(std::FILE* f, std::string_view text, const fs::path& file, bool flush = true) {
    if (std::fwrite(text.data(), 1, text.size(), f) != text.size() || (flush && std::fflush(f) != 0))
        throw std::runtime_error("writing " + file.string() + " failed: " + std::strerror(errno));
}

// Writes `file` through a temporary beside it, renamed into place: a table is never half
// rewritten.
template <class Write>
void replace_file(const fs::path& file, Write&& write) {
    const fs::path tmp = fs::path(file).concat(".tmp");
    {
        File f = open_file(tmp, "wb");
        write(f.get(), tmp);
    }
    fs::rename(tmp, file);
}

// Reads `file` line by line (POSIX getline), calling f(line without '\n', complete, offset).
// A last line without '\n' is not complete: a kill can leave one.
template <class F>
void for_each_line(const fs::path& file, F&& f) {
    File in = open_file(file, "rb");
    char* buf = nullptr;  // grown by getline, freed here
    std::size_t cap = 0;
    const std::unique_ptr<char*, void (*)(char**)> release(&buf, [](char** b) { std::free(*b); });
    for (;;) {
        const off_t offset = ftello(in.get());
        const ssize_t n = ::getline(&buf, &cap, in.get());
        if (n < 0) break;
        const bool complete = n > 0 && buf[n - 1] == '\n';
        f(std::string_view(buf, static_cast<std::size_t>(complete ? n - 1 : n)), complete, offset);
    }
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

// Reads the rows of an earlier run of the same sweep: marks their cases done, drops a torn or
// duplicated row (rewriting the file without it). A missing file is created with the head.
Resumed resume_results(const fs::path& file, const std::vector<std::string>& head,
                       std::size_t columns, std::vector<std::uint8_t>& done) {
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
        if (!id || *id >= done.size() || done[*id]) {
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
    if (dropped > 0 || line_no < head.size())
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
        if (!id) throw std::runtime_error(file.string() + ": a row without a case id");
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
                throw std::runtime_error("reading " + file.string() + " failed");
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

// points.csv from the sorted results.csv: a point's cases are consecutive rows.
void write_points(const SweepPlan& plan, const fs::path& results, const fs::path& points) {
    const std::size_t keys = plan.varied_keys().size();
    const std::size_t first_result = 1 + keys + (plan.aims() > 0 ? 3 : 0);
    const std::vector<std::string>& names = result_names();
    std::vector<std::string> columns{"point"};
    columns.insert(columns.end(), plan.varied_keys().begin(), plan.varied_keys().end());
    columns.insert(columns.end(), {"cases", "ok"});
    for (const std::string& n : names)
        for (const char* s : {".mean", ".sd", ".se"}) columns.push_back(n + s);
    const std::vector<std::string> head = table_head(plan, columns);
    const std::size_t result_head = table_head(plan, plan.results_columns()).size();

    replace_file(points, [&](std::FILE* out, const fs::path& tmp) {
        write_all(out, joined(head), tmp);
        std::vector<Stats> stats(names.size());
        std::size_t point = 0, cases = 0, ok = 0, line_no = 0;
        const auto flush = [&] {
            std::string line = std::to_string(point);
            for (const SweepValue* v : plan.point_values(point)) (line += ',') += csv_field(v->si);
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
                throw std::runtime_error(results.string() + ": a malformed row");
            const std::size_t p = *parse_case_id(fields->front()) / plan.aims_per_point();
            if (p != point) {
                flush();
                point = p;
            }
            ++cases;
            if (fields->back() != "ok") return;
            ++ok;
            for (std::size_t k = 0; k < names.size(); ++k)
                stats[k].add(std::strtod((*fields)[first_result + k].c_str(), nullptr));
        });
        flush();
        write_all(out, "", tmp);
    });
}

std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

// Uniform in [0, 1) from the top 53 bits.
double unit_interval(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

}  // namespace

// ---- SPEC --------------------------------------------------------------------------------------

std::vector<SweepValue> parse_sweep_spec(std::string_view key, std::string_view spec) {
    const std::string arg = std::string(key) + "=" + std::string(spec);
    spec = trim(spec);
    if (spec.empty()) throw InputError("--vary", arg, std::string(kSpecForm) + "; the SPEC is empty");
    return spec.find(':') != std::string_view::npos ? parse_range(spec, arg) : parse_list(spec, arg);
}

SweepAxis parse_vary(std::string_view key_equals_spec) {
    const std::size_t eq = key_equals_spec.find('=');
    const std::string_view key = trim(key_equals_spec.substr(0, eq));
    if (eq == std::string_view::npos || key.empty())
        throw InputError("--vary", std::string(key_equals_spec),
                         "KEY=SPEC, e.g. --vary impact.angle=\"15:90:5 deg\"");
    std::vector<SweepValue> values = parse_sweep_spec(key, key_equals_spec.substr(eq + 1));
    SweepAxis axis{std::string(key_equals_spec), {std::string(key)}, {}};
    for (SweepValue& v : values) axis.points.push_back({std::move(v)});
    return axis;
}

SweepAxis read_cases_csv(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        throw InputError("--cases", file.string(), "a readable CSV file of cases (no such file)");
    const std::string text = read_text_file(file);
    SweepAxis axis{"cases " + file.string() + " (fnv1a64 " + fnv1a64(text) + ")", {}, {}};
    std::istringstream in(text);
    std::string line;
    for (std::size_t line_no = 1; std::getline(in, line); ++line_no) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (trim(line).empty() || trim(line).front() == '#') continue;
        const std::string where = file.string() + ":" + std::to_string(line_no);
        const auto fail = [&](const std::string& why) { return InputError(where, line, why); };
        const auto fields = split_csv_line(line);
        if (!fields) throw fail("a CSV row (a quote is not closed)");
        if (axis.keys.empty()) {
            for (const std::string& f : *fields) {
                const std::string key(trim(f));
                if (key.empty()) throw fail("a header of scene keys, none empty");
                if (std::find(axis.keys.begin(), axis.keys.end(), key) != axis.keys.end())
                    throw fail("a header of distinct scene keys (" + key + " is given twice)");
                axis.keys.push_back(key);
            }
            continue;
        }
        if (fields->size() != axis.keys.size())
            throw fail(std::to_string(axis.keys.size()) + " values, one per column of the header");
        std::vector<SweepValue> point;
        for (std::size_t k = 0; k < fields->size(); ++k) {
            const std::string value(trim((*fields)[k]));
            if (value.empty()) throw fail("a value in every column (" + axis.keys[k] + " is empty)");
            // Anything but a number is given to the scene as written (a word, an array).
            const auto e = parse_element(value);
            point.push_back(e ? sweep_value(*e, [&](const std::string& why) {
                return fail("a value for " + axis.keys[k] + "; " + why);
            }) : SweepValue{value, value});
        }
        axis.points.push_back(std::move(point));
    }
    if (axis.points.empty())
        throw InputError("--cases", file.string(), "a header of scene keys and at least one row");
    return axis;
}

std::array<double, 2> aim_point(std::uint64_t seed, std::uint64_t index, double spacing) {
    const std::uint64_t key = splitmix64(seed);
    const double u = unit_interval(splitmix64(key + 2 * index));
    const double v = unit_interval(splitmix64(key + 2 * index + 1));
    // u (0, d) + v (d sqrt(3)/2, d/2)
    return {v * spacing * std::numbers::sqrt3 / 2, u * spacing + v * spacing / 2};
}

// ---- the plan ----------------------------------------------------------------------------------

SweepPlan::SweepPlan(fs::path scene, std::vector<Override> base, std::vector<SweepAxis> axes,
                     int aims, std::uint64_t seed)
    : scene_path_(std::move(scene)), base_(std::move(base)), axes_(std::move(axes)), aims_(aims),
      seed_(seed) {
    if (aims_ < 0) throw InputError("--aims", std::to_string(aims_), "a number of aim points >= 0");
    const Scene base_scene = load_scene(scene_path_, base_);  // the file's own errors first
    base_spacing_ = base_scene.surface.spacing;
    scene_text_ = read_text_file(scene_path_);
    scene_template_ = std::make_shared<const SceneTemplate>(scene_text_, scene_path_.string());
    if (base_scene.is_scratch())
        throw InputError(scene_path_.string(), "",
                         "an impact scene: a sweep runs impacts, and this scene has a [scratch] table");

    const auto in_base = [&](const std::string& key) {
        return std::any_of(base_.begin(), base_.end(), [&](const Override& o) { return o.key == key; });
    };
    if (aims_ > 0 && in_base("impact.aim"))
        throw InputError("--set", "impact.aim", "no impact.aim together with --aims (the aims set it)");
    for (const SweepAxis& axis : axes_) {
        if (axis.points.empty()) throw InputError("--vary", axis.source, "at least one value");
        for (std::size_t k = 0; k < axis.keys.size(); ++k) {
            const std::string& key = axis.keys[k];
            if (std::find(varied_keys_.begin(), varied_keys_.end(), key) != varied_keys_.end())
                throw InputError("--vary", key, "each key varied once (" + key + " is varied twice)");
            if (in_base(key))
                throw InputError("--vary", key, "a key not also given with --set");
            if (aims_ > 0 && key == "impact.aim")
                throw InputError("--vary", key, "no impact.aim together with --aims (the aims set it)");
            varied_keys_.push_back(key);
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
            throw InputError("--vary", axis.source, "at most " + std::to_string(kMaxCases) + " cases in all");
        points_ *= axis.points.size();
    }
    if (points_ > kMaxCases / aims_per_point())
        throw InputError("--aims", std::to_string(aims_), "at most " + std::to_string(kMaxCases) + " cases in all");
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
    const std::vector<const SweepValue*> values = point_values(id / aims_per_point());
    for (std::size_t k = 0; k < values.size(); ++k) overrides.push_back({varied_keys_[k], values[k]->text});
    if (aims_ > 0) {
        // Only surface.spacing sets the spacing: unless it is varied, it is the base scene's.
        const bool varied_spacing = std::find(varied_keys_.begin(), varied_keys_.end(), "surface.spacing") != varied_keys_.end();
        const double spacing = varied_spacing ? parse(overrides).surface.spacing : base_spacing_;
        const std::array<double, 2> aim = aim_point(seed_, id % aims_per_point(), spacing);
        overrides.push_back({"impact.aim", "[" + format_g(aim[0], 17) + ", " + format_g(aim[1], 17) + "]"});
    }
    return overrides;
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
    h.push_back("cases: " + std::to_string(cases()) + " (" + std::to_string(points_) + " points x " +
                std::to_string(aims_per_point()) + " aims)");
    return h;
}

std::vector<std::string> SweepPlan::results_columns() const {
    std::vector<std::string> c{"case"};
    c.insert(c.end(), varied_keys_.begin(), varied_keys_.end());
    if (aims_ > 0) c.insert(c.end(), {"aim", "aim_x", "aim_y"});
    c.insert(c.end(), result_names().begin(), result_names().end());
    c.insert(c.end(), {"wall_time", "status"});
    return c;
}

// ---- cases -------------------------------------------------------------------------------------

CaseOutcome run_case(const SweepPlan& plan, std::size_t id, Workspace& workspace) {
    const auto start = std::chrono::steady_clock::now();
    CaseOutcome out;
    try {
        Scene scene = plan.case_scene(id);
        scene.run.surface_snapshot = false;  // not part of any table
        if (plan.aims() > 0) out.aim = scene.impact.aim;
        out.result = run_impact(scene, workspace);
        out.status = "ok";
    } catch (const InputError& e) {
        out.status = std::string("error: ") + e.what();
    } catch (const RunError& e) {
        out.status = std::string("run stopped: ") + e.what();
    }
    out.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

std::string results_row(const SweepPlan& plan, std::size_t id, const CaseOutcome& outcome) {
    std::string line = std::to_string(id);
    for (const SweepValue* v : plan.point_values(id / plan.aims_per_point()))
        (line += ',') += csv_field(v->si);
    if (plan.aims() > 0) {
        line += "," + std::to_string(id % plan.aims_per_point());
        if (outcome.aim)
            for (double c : *outcome.aim) detail::append_csv(line, c);
        else
            line += ",,";
    }
    if (outcome.result)
        visit_scalar_results(*outcome.result, [&](const std::string&, auto v) { detail::append_csv(line, v); });
    else
        line.append(result_names().size(), ',');
    line += "," + format_g(outcome.wall_time, 6);
    (line += ',') += csv_field(outcome.status);
    return line + '\n';
}

// ---- the sweep ---------------------------------------------------------------------------------

SweepSummary run_sweep(const SweepPlan& plan, const SweepOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    std::error_code ec;
    fs::create_directories(options.out, ec);
    if (ec || !fs::is_directory(options.out))
        throw InputError("--out", options.out.string(),
                         "a directory that can be created (" +
                             (ec ? ec.message() : std::string("not a directory")) + ")");
    const fs::path results = options.out / "results.csv", points = options.out / "points.csv";
    const std::vector<std::string> columns = plan.results_columns();
    const std::vector<std::string> head = table_head(plan, columns);

    const std::size_t total = plan.cases();
    std::vector<std::uint8_t> done(total, 0);
    const Resumed resumed = resume_results(results, head, columns.size(), done);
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
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, total),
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
        write_points(plan, results, points);
    }
    return summary;
}

// ---- tables ------------------------------------------------------------------------------------

std::optional<std::vector<std::string>> split_csv_line(std::string_view line) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c != '"')
                fields.back() += c;
            else if (i + 1 < line.size() && line[i + 1] == '"')
                fields.back() += '"', ++i;
            else
                quoted = false;
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            fields.emplace_back();
        } else if (c != '\r') {
            fields.back() += c;
        }
    }
    if (quoted) return std::nullopt;
    return fields;
}

std::size_t SweepTable::column(std::string_view name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw std::out_of_range("the table has no column " + std::string(name));
    return static_cast<std::size_t>(it - columns.begin());
}

std::vector<std::string> SweepTable::header_values(std::string_view label) const {
    std::vector<std::string> values;
    const std::string prefix = std::string(label) + ": ";
    for (const std::string& h : header)
        if (h.starts_with(prefix)) values.push_back(h.substr(prefix.size()));
    return values;
}

SweepTable read_sweep_table(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        throw InputError(file.string(), "", "a table written by wearsim sweep (no such file)");
    SweepTable table;
    for_each_line(file, [&](std::string_view line, bool, off_t) {
        if (table.columns.empty() && line.starts_with("#")) {
            table.header.emplace_back(trim(line.substr(1)));
            return;
        }
        auto fields = split_csv_line(line);
        if (!fields) throw InputError(file.string(), std::string(line), "a CSV row (a quote is not closed)");
        if (table.columns.empty())
            table.columns = std::move(*fields);
        else
            table.rows.push_back(std::move(*fields));
    });
    if (table.columns.empty()) throw InputError(file.string(), "", "a table with a line of column names");
    return table;
}

}  // namespace wearsim
