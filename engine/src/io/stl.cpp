// STL meshes: the reader and its checks (the rules are in stl.hpp and docs/shapes.md).
#include "io/stl.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>
#include <unordered_map>

#include <Eigen/Geometry>

#include "util/text.hpp"
#include "wearsim/error.hpp"
#include "util/files.hpp"

namespace wearsim {
namespace {

using detail::quote;
using detail::shortest_number;
using Point = std::array<double, 3>;  // a vertex in file units

constexpr const char* kKey = "surface.mesh";
constexpr const char* kWhat = "an ASCII or binary STL file of an oriented triangle mesh";
// A facet is degenerate when its area is below this fraction of its longest edge squared.
constexpr double kDegenerate = 1e-12;
// Bounds that keep every product of the mesh's geometry (areas, volumes, cotangents) within
// the range of doubles, far beyond any physical part: coordinates at most 1e50 in magnitude and
// edges at least 1e-50 long (file units), a scale from 1e-50 to 1e50 metres per file unit.
constexpr double kLargest = 1e50, kShortest = 1e-50;

InputError mesh_error(const std::string& file, const std::string& why) {
    return InputError(kKey, quote(file), std::string(kWhat) + ": " + why);
}

std::string point_text(const Point& p) {
    std::string s = "(";  // appended, not "(" + ...: GCC 12 warns (-Wrestrict) falsely on that
    for (std::size_t i = 0; i < 3; ++i) (s += i ? ", " : "") += shortest_number(p[i]);
    return s += ")";
}

Eigen::Vector3d vec(const Point& p) { return {p[0], p[1], p[2]}; }

struct PointHash {
    std::size_t operator()(const Point& p) const noexcept {
        std::uint64_t h = 0x9e3779b97f4a7c15ULL;
        for (double c : p) h = (h ^ std::bit_cast<std::uint64_t>(c)) * 0x100000001b3ULL;
        return static_cast<std::size_t>(h ^ (h >> 29));
    }
};

struct TripleHash {
    std::size_t operator()(const std::array<std::uint32_t, 3>& t) const noexcept {
        const std::uint64_t h = (std::uint64_t{t[0]} * 0x9e3779b97f4a7c15ULL) ^
                                (std::uint64_t{t[1]} * 0xc2b2ae3d27d4eb4fULL) ^
                                (std::uint64_t{t[2]} * 0x165667b19e3779f9ULL);
        return static_cast<std::size_t>(h ^ (h >> 31));
    }
};

// The two facets (at most, in a valid mesh) on an undirected edge, and the direction of the first.
struct EdgeUse {
    std::uint32_t first = 0, second = 0;
    bool first_forward = false;  // the first facet traverses it from the lower to the higher index
    std::uint8_t count = 0;
};

// Welds the vertices and checks each facet as it comes, and the edges between facets; describe()
// names a facet in messages ("facet 3 (line 17)").
class MeshBuilder {
public:
    MeshBuilder(std::string file, bool binary) : file_(std::move(file)), binary_(binary) {}

    // Room for about `facets` facets (a closed mesh has half as many vertices and 1.5 x as many
    // edges): the maps do not rehash as they grow.
    void reserve(std::size_t facets) {
        facets_.reserve(facets);
        lines_.reserve(facets);
        points_.reserve(facets / 2 + 3);
        index_.reserve(facets / 2 + 3);
        corners_.reserve(facets);
        edges_.reserve(facets + facets / 2 + 3);
    }

    // Facet number `facets_.size() + 1`, at line `line` of an ASCII file (unused for binary).
    void add(const std::array<Point, 3>& v, const Point& stated, std::size_t line) {
        lines_.push_back(line);
        const std::size_t k = facets_.size();
        const auto where = [&] { return describe(k); };
        for (int i = 0; i < 3; ++i)
            for (double c : v[static_cast<std::size_t>(i)])
                if (!(std::abs(c) <= kLargest))
                    throw fail(where() + ": vertex " + std::to_string(i + 1) + " " +
                               point_text(v[static_cast<std::size_t>(i)]) + " has a coordinate " +
                               (std::isfinite(c) ? "beyond 1e50 in magnitude" : "that is not finite"));
        for (double c : stated)
            if (!std::isfinite(c))
                throw fail(where() + ": its normal " + point_text(stated) +
                           " is not finite (write 0 0 0 for none)");

        std::array<std::uint32_t, 3> f{};
        for (std::size_t i = 0; i < 3; ++i) f[i] = weld(v[i]);
        if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2])
            throw fail(where() + ": it has a repeated vertex " +
                       point_text(f[0] == f[1] || f[0] == f[2] ? v[0] : v[1]) +
                       " (a facet has three distinct corners)");

        const Eigen::Vector3d a = vec(v[0]), b = vec(v[1]), c = vec(v[2]);
        const Eigen::Vector3d n = (b - a).cross(c - a);
        const double longest2 =
            std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
        if (longest2 < kShortest * kShortest)
            throw fail(where() + ": its edges are shorter than 1e-50 (its corners " + point_text(v[0]) +
                       ", " + point_text(v[1]) + ", " + point_text(v[2]) + ")");
        if (!(0.5 * n.norm() > kDegenerate * longest2))
            throw fail(where() + ": its area is zero (its corners " + point_text(v[0]) + ", " +
                       point_text(v[1]) + ", " + point_text(v[2]) + " lie on one line)");
        const Eigen::Vector3d s = vec(stated);
        if (s != Eigen::Vector3d::Zero() && !(s.dot(n) > 0.0))
            throw fail(where() + ": its stated normal " + point_text(stated) +
                       " points against the normal of its winding (" +
                       "counter-clockwise seen from outside: " +
                       point_text({n.x(), n.y(), n.z()}) +
                       "), so its outside is not defined (fix the winding or the normal, or "
                       "write 0 0 0)");

        std::array<std::uint32_t, 3> sorted = f;
        std::sort(sorted.begin(), sorted.end());
        const auto [same, fresh] = corners_.try_emplace(sorted, static_cast<std::uint32_t>(k));
        if (!fresh)
            throw fail(where() + ": it has the same three corners as " + describe(same->second) +
                       " (a surface of no thickness)");

        for (std::size_t i = 0; i < 3; ++i) add_edge(f[i], f[(i + 1) % 3], k);
        facets_.push_back(f);
    }

    TriangleMesh finish(double scale, const std::string& empty_where) {
        if (facets_.empty()) throw fail(empty_where + "it holds no facet (an empty mesh)");
        TriangleMesh m;
        m.vertices.reserve(points_.size());
        for (const Point& p : points_) m.vertices.push_back(vec(p) * scale);
        m.facets = std::move(facets_);
        for (const auto& [key, use] : edges_)
            if (use.count == 1) ++m.boundary_edges;
        m.closed = m.boundary_edges == 0;
        return m;
    }

    InputError fail(const std::string& why) const { return mesh_error(file_, why); }

private:
    std::string describe(std::size_t k) const {
        std::string s = "facet " + std::to_string(k + 1);
        if (binary_) return s + " (at byte " + std::to_string(84 + 50 * k) + ")";
        return s + " (line " + std::to_string(lines_[k]) + ")";
    }

    std::uint32_t weld(const Point& p_in) {
        const Point p{p_in[0] + 0.0, p_in[1] + 0.0, p_in[2] + 0.0};  // -0 as +0
        const auto [it, fresh] = index_.try_emplace(p, static_cast<std::uint32_t>(points_.size()));
        if (fresh) {
            if (points_.size() >= std::numeric_limits<std::uint32_t>::max())
                throw fail("it has more vertices than 2^32 - 1");
            points_.push_back(p);
        }
        return it->second;
    }

    void add_edge(std::uint32_t from, std::uint32_t to, std::size_t k) {
        const std::uint32_t lo = std::min(from, to), hi = std::max(from, to);
        EdgeUse& e = edges_[(std::uint64_t{lo} << 32) | hi];
        const bool forward = from < to;
        const auto facet = static_cast<std::uint32_t>(k);
        const auto edge = [&] { return point_text(points_[from]) + " - " + point_text(points_[to]); };
        if (e.count == 0) {
            e.first = facet;
            e.first_forward = forward;
        } else if (e.count == 1) {
            if (e.first_forward == forward)
                throw fail(describe(k) + " traverses its edge " + edge() + " in the same direction as " +
                           describe(e.first) +
                           ": their windings disagree (the orientation flips between them; "
                           "every facet's corners go counter-clockwise seen from outside)");
            e.second = facet;
        } else {
            throw fail(describe(k) + " is the third facet on the edge " + edge() + " (with " +
                       describe(e.first) + " and " + describe(e.second) +
                       "): an edge bounds at most two facets (the mesh is not a manifold)");
        }
        ++e.count;
    }

    std::string file_;
    bool binary_;
    std::vector<Point> points_;
    std::unordered_map<Point, std::uint32_t, PointHash> index_;
    std::vector<std::array<std::uint32_t, 3>> facets_;
    std::vector<std::size_t> lines_;
    std::unordered_map<std::array<std::uint32_t, 3>, std::uint32_t, TripleHash> corners_;
    std::unordered_map<std::uint64_t, EdgeUse> edges_;
};

bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

bool same_word(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) ==
                      std::tolower(static_cast<unsigned char>(y));
           });
}

// The words of an ASCII file, with their lines.
class Words {
public:
    explicit Words(std::string_view text) : text_(text) {}

    // The next word, empty at the end of the file.
    std::string_view next() {
        while (pos_ < text_.size() && is_space(text_[pos_])) {
            if (text_[pos_] == '\n') ++line_;
            ++pos_;
        }
        const std::size_t start = pos_;
        while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
        word_line_ = line_;
        return text_.substr(start, pos_ - start);
    }
    // The rest of the current line (a solid's name), trimmed.
    std::string_view rest_of_line() {
        const std::size_t start = pos_;
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
        return detail::trim(text_.substr(start, pos_ - start));
    }
    std::size_t line() const { return word_line_; }  // the last word's (the last line at the end)

private:
    std::string_view text_;
    std::size_t pos_ = 0, line_ = 1, word_line_ = 1;
};

StlFile parse_ascii(std::string_view text, const std::string& file, double scale) {
    MeshBuilder mesh(file, false);
    mesh.reserve(text.size() / 256);  // a facet's seven lines are some 250 bytes
    Words words(text);
    const auto at = [&](std::size_t line) { return "line " + std::to_string(line) + ": "; };
    std::size_t facet_line = 0;
    const auto truncated = [&](std::string_view expected) {
        return mesh.fail(at(words.line()) + "the file ends inside the facet of line " +
                         std::to_string(facet_line) + ", before " + quote(expected) +
                         " (truncated)");
    };
    const auto expect = [&](std::string_view keyword) {
        const std::string_view w = words.next();
        if (w.empty()) throw truncated(keyword);
        if (!same_word(w, keyword)) {
            std::string why = at(words.line()) + "expected " + quote(keyword) + ", found " + quote(w);
            if (same_word(keyword, "endloop") && same_word(w, "vertex"))
                why += " (a facet has three vertices)";
            throw mesh.fail(why);
        }
    };
    const auto number = [&](const char* of) {
        const std::string_view w = words.next();
        if (w.empty()) throw truncated(std::string("a number (") + of + ")");
        std::string_view digits = w;
        if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-') digits.remove_prefix(1);
        double v = 0;
        const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
        if (ec == std::errc::result_out_of_range && end == digits.data() + digits.size())
            throw mesh.fail(at(words.line()) + quote(w) + " (" + of + ") is not finite");
        if (ec != std::errc() || end != digits.data() + digits.size())
            throw mesh.fail(at(words.line()) + quote(w) + " is not a number (" + of + ")");
        if (!std::isfinite(v))
            throw mesh.fail(at(words.line()) + quote(w) + " (" + of + ") is not finite");
        return v;
    };

    StlFile out;
    words.next();  // "solid": parse_stl checked it
    out.name = std::string(words.rest_of_line());
    for (;;) {
        std::string_view w = words.next();
        if (w.empty())
            throw mesh.fail(at(words.line()) + "the file ends before \"endsolid\" (truncated)");
        if (same_word(w, "endsolid")) {
            words.rest_of_line();
            w = words.next();
            if (w.empty()) break;
            if (!same_word(w, "solid"))
                throw mesh.fail(at(words.line()) + "expected \"solid\" or the end of the file after "
                                "\"endsolid\", found " + quote(w));
            words.rest_of_line();
            continue;
        }
        if (!same_word(w, "facet"))
            throw mesh.fail(at(words.line()) + "expected \"facet\" or \"endsolid\", found " + quote(w));
        facet_line = words.line();
        expect("normal");
        Point normal{};
        for (double& c : normal) c = number("a normal component");
        expect("outer");
        expect("loop");
        std::array<Point, 3> v{};
        for (Point& p : v) {
            expect("vertex");
            for (double& c : p) c = number("a vertex coordinate");
        }
        expect("endloop");
        expect("endfacet");
        mesh.add(v, normal, facet_line);
    }
    out.mesh = mesh.finish(scale, "");
    return out;
}

std::uint32_t little_u32(const char* p) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
    return v;
}

double little_float(const char* p) { return static_cast<double>(std::bit_cast<float>(little_u32(p))); }

StlFile parse_binary(std::string_view bytes, const std::string& file, double scale) {
    MeshBuilder mesh(file, true);
    StlFile out;
    out.binary = true;
    std::string_view header = bytes.substr(0, 80);
    header = header.substr(0, header.find('\0'));
    out.name = std::string(detail::trim(header));
    const std::uint32_t n = little_u32(bytes.data() + 80);
    mesh.reserve(n);  // the file's size matched it
    for (std::uint32_t k = 0; k < n; ++k) {
        const char* p = bytes.data() + 84 + 50 * std::size_t{k};
        Point normal{};
        for (std::size_t c = 0; c < 3; ++c) normal[c] = little_float(p + 4 * c);
        std::array<Point, 3> v{};
        for (std::size_t i = 0; i < 3; ++i)
            for (std::size_t c = 0; c < 3; ++c) v[i][c] = little_float(p + 12 + 12 * i + 4 * c);
        mesh.add(v, normal, 0);
    }
    out.mesh = mesh.finish(scale, "its facet count (bytes 80 to 83) is 0: ");
    return out;
}

// Begins, after white space, with the word "solid", and its first bytes are text (a binary
// file's facet count and floats hold control bytes).
bool looks_ascii(std::string_view bytes) {
    const std::string_view head = bytes.substr(0, 512);
    for (char c : head) {
        const auto u = static_cast<unsigned char>(c);
        if ((u < 0x20 && !is_space(c)) || u == 0x7f) return false;
    }
    const std::string_view t = detail::trim(bytes.substr(0, 4096));
    return t.size() >= 5 && same_word(t.substr(0, 5), "solid") && (t.size() == 5 || is_space(t[5]));
}

}  // namespace

StlFile parse_stl(std::string_view bytes, const std::string& file, double scale) {
    if (!(scale >= 1e-50 && scale <= 1e50))
        throw mesh_error(file, "the scale (metres per file unit) must be from 1e-50 to 1e50, not " +
                                   shortest_number(scale));
    if (bytes.empty()) throw mesh_error(file, "the file is empty");
    if (bytes.size() >= 84) {
        const std::uint64_t n = little_u32(bytes.data() + 80);
        if (bytes.size() == 84 + 50 * n) return parse_binary(bytes, file, scale);
        if (!looks_ascii(bytes))
            throw mesh_error(file, "neither ASCII STL (text beginning with \"solid\") nor binary "
                                   "STL: its facet count " + std::to_string(n) + " (bytes 80 to 83) "
                                   "needs 84 + 50 x " + std::to_string(n) + " = " +
                                   std::to_string(84 + 50 * n) + " bytes, but it has " +
                                   std::to_string(bytes.size()) + " (truncated, or not STL)");
    } else if (!looks_ascii(bytes)) {
        throw mesh_error(file, "neither ASCII STL (text beginning with \"solid\") nor binary "
                               "STL: " + std::to_string(bytes.size()) +
                                   " bytes are too few for binary STL (84 at least)");
    }
    return parse_ascii(bytes, file, scale);
}

StlFile read_stl(const std::filesystem::path& file, double scale) {
    const std::string name = file.string();
    const std::string bytes = detail::read_input_bytes(file, [&](const std::string& why) {
        return mesh_error(name, why);
    });
    return parse_stl(bytes, name, scale);
}

}  // namespace wearsim
