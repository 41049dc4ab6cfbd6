// The values of a sweep (wearsim/sweep.hpp): a --vary KEY=SPEC, a --cases file, each value as
// the scene is given it and in SI for the tables; and the seeded aim points.
#include "wearsim/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>
#include <system_error>

#include "wearsim/error.hpp"
#include "util/random.hpp"
#include "studies/sweep_table.hpp"
#include "util/random.hpp"
#include "util/text.hpp"

namespace wearsim {

namespace fs = std::filesystem;

namespace {

using detail::format_g;
using detail::fnv1a64;
using detail::quote;
using detail::read_text_file;
using detail::split_csv_line;
using detail::trim;

// A sweep with more values than this in one axis is almost certainly a mistake in a SPEC.
constexpr std::size_t kMaxAxisValues = 1'000'000;

const char* const kSpecForm =
    "a list such as 30,35,40 or an inclusive range start:stop:step such as 15:90:5, "
    "optionally followed by a unit (\"1,2,4 GPa\", \"15:90:7.5 deg\")";

// ---- values ------------------------------------------------------------------------------------

// Every dimension a scene quantity can have (wearsim/scene_file.hpp); a unit names exactly one.
constexpr Dimension kDimensions[] = {Dimension::dimensionless, Dimension::length,
                                     Dimension::time,          Dimension::speed,
                                     Dimension::pressure,      Dimension::density,
                                     Dimension::angle,         Dimension::force,
                                     Dimension::mass,          Dimension::moment_of_inertia};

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

using detail::splitmix64;  // engine/src/util/random.hpp
using detail::unit_interval;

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
    SweepAxis axis{"cases " + file.string() + " (fnv1a64 " + fnv1a64(text) + ")", {}, {}, "--cases"};
    // A UTF-8 byte-order mark (spreadsheets write one) is not part of the first key.
    constexpr std::string_view kBom = "\xEF\xBB\xBF";
    std::istringstream in(text.starts_with(kBom) ? text.substr(kBom.size()) : text);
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

}  // namespace wearsim
