// Height-map files: the reader and its checks (the format: height_map.hpp, docs/shapes.md).
#include "io/height_map.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>
#include <unordered_map>
#include <vector>

#include "util/text.hpp"
#include "wearsim/error.hpp"
#include "util/files.hpp"

namespace wearsim {
namespace {

using detail::quote;
using detail::shortest_number;

constexpr const char* kKey = "surface.height_map";
constexpr const char* kWhat =
    "a CSV height map (a header x,y,z, then one line x,y,z per node of a full rectangular grid)";
// As the STL reader's: coordinates at most 1e50 in magnitude (file units) keep every product of
// the geometry within the range of doubles.
constexpr double kLargest = 1e50;

InputError map_error(const std::string& file, const std::string& why) {
    return InputError(kKey, quote(file), std::string(kWhat) + ": " + why);
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
}

// The line's fields between commas, trimmed.
std::vector<std::string_view> fields(std::string_view line) {
    std::vector<std::string_view> f;
    for (;;) {
        const std::size_t c = line.find(',');
        f.push_back(trim(line.substr(0, c)));
        if (c == std::string_view::npos) return f;
        line.remove_prefix(c + 1);
    }
}

// +0 and -0 are one coordinate, as the STL reader's welding has it
std::uint64_t key_bits(double v) { return std::bit_cast<std::uint64_t>(v == 0.0 ? 0.0 : v); }

}  // namespace

HeightGrid parse_height_map(std::string_view text, const std::string& file, double scale) {
    if (!(std::isfinite(scale) && scale >= 1e-50 && scale <= 1e50))
        throw map_error(file, "a scale of 1e-50 to 1e50 m per file unit, not " + shortest_number(scale));
    const auto fail = [&](std::size_t line, const std::string& why) {
        return map_error(file, "line " + std::to_string(line) + ": " + why);
    };
    struct Node {
        double x, y, z;
        std::size_t line;
    };
    std::vector<Node> nodes;
    bool header = false;
    std::size_t line_no = 0;
    while (!text.empty()) {
        const std::size_t eol = text.find('\n');
        const std::string_view raw = text.substr(0, eol);
        text.remove_prefix(eol == std::string_view::npos ? text.size() : eol + 1);
        ++line_no;
        const std::string_view line = trim(raw);
        if (line.empty() || line.front() == '#') continue;
        const std::vector<std::string_view> f = fields(line);
        if (!header) {
            if (f.size() != 3 || f[0] != "x" || f[1] != "y" || f[2] != "z")
                throw fail(line_no, "the header x,y,z, not " + quote(std::string(line)));
            header = true;
            continue;
        }
        if (f.size() != 3)
            throw fail(line_no, "three numbers x,y,z separated by commas, not " +
                                    std::to_string(f.size()) + " fields in " + quote(std::string(line)));
        double v[3];
        static const char* const names[3] = {"x", "y", "z"};
        for (int k = 0; k < 3; ++k) {
            std::string_view digits = f[static_cast<std::size_t>(k)];
            const std::string word(digits);
            if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-') digits.remove_prefix(1);
            const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v[k]);
            const bool whole = end == digits.data() + digits.size();
            if (ec == std::errc::result_out_of_range && whole)
                throw fail(line_no, std::string(names[k]) + " = " + quote(word) + " is not finite");
            if (ec != std::errc() || !whole || digits.empty())
                throw fail(line_no, std::string(names[k]) + " = " + quote(word) + " is not a number");
            if (!std::isfinite(v[k]))
                throw fail(line_no, std::string(names[k]) + " = " + quote(word) + " is not finite");
            if (std::abs(v[k]) > kLargest)
                throw fail(line_no, std::string(names[k]) + " = " + quote(word) +
                                        " is beyond 1e50 in magnitude");
        }
        nodes.push_back({v[0], v[1], v[2], line_no});
    }
    if (!header) throw map_error(file, nodes.empty() && line_no == 0 ? "the file is empty"
                                                                    : "no header x,y,z (only comments)");
    // the grid's lines: each distinct x and y, with the line where it first appears
    std::map<double, std::size_t> xs, ys;
    for (const Node& n : nodes) {
        xs.emplace(n.x == 0.0 ? 0.0 : n.x, n.line);
        ys.emplace(n.y == 0.0 ? 0.0 : n.y, n.line);
    }
    if (xs.size() < 2 || ys.size() < 2)
        throw map_error(file, "at least 2 x 2 nodes (2 distinct x and 2 distinct y), not " +
                                  std::to_string(xs.size()) + " x " + std::to_string(ys.size()) +
                                  " (" + std::to_string(nodes.size()) + " nodes)");
    HeightGrid g;
    std::unordered_map<std::uint64_t, std::size_t> ix, iy;
    for (const auto& [x, line] : xs) ix.emplace(key_bits(x), g.x.size()), g.x.push_back(x);
    for (const auto& [y, line] : ys) iy.emplace(key_bits(y), g.y.size()), g.y.push_back(y);
    const std::size_t nx = g.x.size(), ny = g.y.size();
    constexpr std::size_t kNone = static_cast<std::size_t>(-1);
    std::vector<std::size_t> line_of(nx * ny, kNone);
    g.z.assign(nx * ny, 0.0);
    for (const Node& n : nodes) {
        const std::size_t c = ix.at(key_bits(n.x)) * ny + iy.at(key_bits(n.y));
        if (line_of[c] != kNone)
            throw fail(n.line, "one line per node, but the node (" + shortest_number(n.x) + ", " +
                                   shortest_number(n.y) + ") is also at line " +
                                   std::to_string(line_of[c]));
        line_of[c] = n.line;
        g.z[c] = n.z;
    }
    for (std::size_t i = 0; i < nx; ++i)
        for (std::size_t j = 0; j < ny; ++j)
            if (line_of[i * ny + j] == kNone)
                throw map_error(
                    file, "a full grid: the " + std::to_string(nx) + " distinct x and " +
                              std::to_string(ny) + " distinct y need " + std::to_string(nx * ny) +
                              " nodes, there are " + std::to_string(nodes.size()) + "; no node at (" +
                              shortest_number(g.x[i]) + ", " + shortest_number(g.y[j]) + ") (its x at line " +
                              std::to_string(xs.at(g.x[i])) + ", its y at line " +
                              std::to_string(ys.at(g.y[j])) + ")");
    for (double& v : g.x) v *= scale;
    for (double& v : g.y) v *= scale;
    for (double& v : g.z) v *= scale;
    return g;
}

HeightGrid read_height_map(const std::filesystem::path& file, double scale) {
    const std::string name = file.string();
    const std::string bytes = detail::read_input_bytes(file, [&](const std::string& why) {
        return map_error(name, why);
    });
    return parse_height_map(bytes, name, scale);
}

}  // namespace wearsim
