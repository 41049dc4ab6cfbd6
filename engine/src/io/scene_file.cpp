// Scene files: TOML -> Scene. One registry of keys (fields()) drives the reading of files, the
// command-line overrides and the "did you mean" suggestions, so a new key is one line there.
#include "wearsim/scene_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <system_error>

#include <toml++/toml.h>

#include "wearsim/error.hpp"
#include "wearsim/models.hpp"
#include "model/clump.hpp"
#include "model/clump_file.hpp"
#include "model/normal_laws.hpp"
#include "io/scene_echo.hpp"
#include "io/stl.hpp"
#include "io/height_map.hpp"
#include "io/stream_aims.hpp"
#include "lattice/height_map.hpp"
#include "lattice/mesh_sites.hpp"
#include "lattice/mesh_target.hpp"
#include "lattice/surface.hpp"
#include "util/text.hpp"
#include "wearsim/stream.hpp"

namespace wearsim {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = std::numbers::pi / 2;

// ---- small text helpers --------------------------------------------------------------------

using detail::trim;

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

using detail::quote;

std::string number(double v) { return detail::shortest_number(v); }

// A TOML value as the user would have written it, for messages.
std::string render(const toml::node& n) {
    if (const auto* s = n.as_string()) return quote(s->get());
    if (const auto* i = n.as_integer()) return std::to_string(i->get());
    if (const auto* f = n.as_floating_point()) {
        // Keep the decimal point, so that 21.0 does not read as the integer 21.
        std::string t = number(f->get());
        if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
        return t;
    }
    if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
    if (const auto* a = n.as_array()) {
        std::string out = "[";
        for (std::size_t k = 0; k < a->size(); ++k) out += (k ? ", " : "") + render((*a)[k]);
        return out + "]";
    }
    if (n.is_table()) return "{...}";
    std::ostringstream os;  // dates and times
    n.visit([&](const auto& v) { os << v; });
    return os.str();
}

// Case-insensitive edit distance, for "did you mean" suggestions.
std::size_t edit_distance(std::string_view a_in, std::string_view b_in) {
    const std::string a = lower(a_in), b = lower(b_in);
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}

// ---- units ---------------------------------------------------------------------------------

// value_SI = number / div * mul. Dividing by a power of ten (rather than multiplying by its
// inexact inverse) makes "3 mm" exactly 0.003, and "90 deg" is exactly pi/2.
struct Unit {
    std::string_view name;
    double div, mul;
    bool listed = true;  // shown in messages (aliases are not)
};

struct DimensionInfo {
    Dimension dimension;
    std::string_view noun;     // "a length"
    std::string_view example;  // "0.25 mm"
    std::vector<Unit> units;
};

const std::vector<DimensionInfo>& dimension_table() {
    static const std::vector<DimensionInfo> table = {
        {Dimension::dimensionless, "a plain number", "0.5", {}},
        {Dimension::length, "a length", "0.25 mm",
         {{"m", 1, 1}, {"cm", 1e2, 1}, {"mm", 1e3, 1}, {"um", 1e6, 1}, {"µm", 1e6, 1},
          {"μm", 1e6, 1, false}, {"nm", 1e9, 1}}},
        {Dimension::time, "a time", "10 ns",
         {{"s", 1, 1}, {"ms", 1e3, 1}, {"us", 1e6, 1}, {"µs", 1e6, 1}, {"μs", 1e6, 1, false},
          {"ns", 1e9, 1}}},
        {Dimension::speed, "a speed", "35 m/s",
         {{"m/s", 1, 1}, {"mm/s", 1e3, 1}, {"km/s", 1, 1e3}, {"km/h", 3600, 1e3}}},
        {Dimension::pressure, "a pressure", "1.7 GPa",
         {{"Pa", 1, 1}, {"kPa", 1, 1e3}, {"MPa", 1, 1e6}, {"GPa", 1, 1e9}, {"TPa", 1, 1e12}}},
        {Dimension::density, "a density", "8 g/cm^3",
         {{"kg/m^3", 1, 1}, {"kg/m3", 1, 1, false}, {"g/cm^3", 1, 1e3}, {"g/cm3", 1, 1e3, false}}},
        {Dimension::angle, "an angle", "45 deg",
         {{"deg", 180, kPi}, {"°", 180, kPi, false}, {"rad", 1, 1}}},
        {Dimension::force, "a force", "2 kN",
         {{"N", 1, 1}, {"mN", 1e3, 1}, {"kN", 1, 1e3}, {"MN", 1, 1e6}}},
        {Dimension::mass, "a mass", "1.2 g", {{"kg", 1, 1}, {"g", 1e3, 1}, {"mg", 1e6, 1}}},
        {Dimension::moment_of_inertia, "a moment of inertia", "1.5 g mm^2",
         {{"kg m^2", 1, 1}, {"kg*m^2", 1, 1, false}, {"g cm^2", 1e7, 1}, {"kg mm^2", 1e6, 1},
          {"g mm^2", 1e9, 1}, {"mg mm^2", 1e12, 1}}},
    };
    return table;
}

const DimensionInfo& info(Dimension d) {
    for (const DimensionInfo& i : dimension_table())
        if (i.dimension == d) return i;
    throw std::logic_error("wearsim: dimension missing from the unit table");
}

const Unit* find_unit(const DimensionInfo& d, std::string_view name) {
    for (const Unit& u : d.units)
        if (u.name == name) return &u;
    return nullptr;
}

// "a pressure with a unit such as "1.7 GPa" (units: Pa, kPa, MPa, GPa, TPa)"
std::string describe(Dimension dim) {
    const DimensionInfo& d = info(dim);
    if (d.units.empty()) return "a plain number (no unit)";
    std::string units;
    for (const Unit& u : d.units)
        if (u.listed) units += (units.empty() ? "" : ", ") + std::string(u.name);
    return std::string(d.noun) + " with a unit such as " + quote(d.example) + " (units: " + units +
           ")";
}

// Text "number [unit]" -> SI. `unit_required`: a number without a unit is an error (scene-file
// strings: "1.7" for a hardness is a forgotten unit, not 1.7 Pa) rather than SI.
double quantity_from_text(std::string_view text_in, Dimension dim, std::string_view key,
                          bool unit_required, const std::string& what) {
    const std::string_view text = trim(text_in);
    const auto fail = [&](const std::string& why) -> InputError {
        return InputError(std::string(key), quote(text_in), what + "; " + why);
    };
    std::string_view rest = text;
    if (rest.size() > 1 && rest.front() == '+' && rest[1] != '-') rest.remove_prefix(1);
    double value = 0;
    const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), value);
    if (ec == std::errc::result_out_of_range) throw fail("the number is out of range");
    if (ec != std::errc()) throw fail(quote(text) + " does not start with a number");
    const std::string_view unit = trim(rest.substr(static_cast<std::size_t>(end - rest.data())));

    const DimensionInfo& d = info(dim);
    if (unit.empty()) {
        if (d.units.empty() || !unit_required) return value;
        std::string why = "the unit is missing (a bare number without quotes is taken as SI)";
        if (dim == Dimension::angle) why += "; did you mean " + quote(std::string(text) + " deg") + "?";
        throw fail(why);
    }
    if (d.units.empty()) throw fail(quote(unit) + " is a unit, but this value has none");
    if (const Unit* u = find_unit(d, unit)) return value / u->div * u->mul;

    for (const DimensionInfo& other : dimension_table())
        if (find_unit(other, unit))
            throw fail(quote(unit) + " is a unit of " +
                       std::string(other.noun.substr(other.noun.find(' ') + 1)));
    for (const Unit& u : d.units)
        if (lower(u.name) == lower(unit))
            throw fail(quote(unit) + " is not a known unit (did you mean " + quote(u.name) + "?)");
    throw fail(quote(unit) + " is not a known unit");
}

// A TOML value -> SI: a string with a unit, or a bare number (SI). `word`, if given, is the one
// word the key also accepts ("rigid", "auto"); it is handled by the caller, named here (and
// `word2`, a second word: run.dt's "adaptive").
double quantity(const toml::node& n, Dimension dim, std::string_view key,
                std::string_view word = {}, std::string_view word2 = {}) {
    std::string what = describe(dim);
    if (!word2.empty())
        what += ", " + quote(word) + " or " + quote(word2);
    else if (!word.empty())
        what += ", or " + quote(word);
    if (const auto* s = n.as_string())
        return quantity_from_text(s->get(), dim, key, /*unit_required=*/true, what);
    if (n.is_number()) {
        // (toml++'s value<double>() is empty for an integer with no exact double, beyond 2^53:
        // such a number is taken as the nearest double, and the range checks judge it)
        const double v = n.is_integer() ? static_cast<double>(n.as_integer()->get())
                                        : n.as_floating_point()->get();
        // A bare angle is in radians; 45 almost certainly meant 45 deg.
        if (dim == Dimension::angle && v > kHalfPi) {
            std::string why = "a bare number is in radians, and must be at most pi/2";
            if (v <= 90.0) why += "; did you mean " + quote(render(n) + " deg") + "?";
            throw InputError(std::string(key), render(n), what + "; " + why);
        }
        return v;
    }
    throw InputError(std::string(key), render(n),
                     what + ", written as a string such as " + quote(info(dim).example) +
                         " or as a bare number in SI");
}

bool is_word(const toml::node& n, std::string_view word) {
    const auto* s = n.as_string();
    return s && trim(s->get()) == word;
}

template <class Int>
Int integer(const toml::node& n, std::string_view key) {
    const auto* i = n.as_integer();
    if (!i)
        throw InputError(std::string(key), render(n),
                         "an integer (a TOML integer such as 100: no quotes, no decimal point)");
    const std::int64_t v = i->get();
    if constexpr (sizeof(Int) < sizeof(std::int64_t)) {
        using limits = std::numeric_limits<Int>;
        if (v < limits::min() || v > limits::max())
            throw InputError(std::string(key), render(n),
                             "an integer from " + std::to_string(limits::min()) + " to " +
                                 std::to_string(limits::max()));
    }
    return static_cast<Int>(v);
}

// ---- the registry of scene keys ------------------------------------------------------------

using Setter = std::function<void(Scene&, const toml::node&, std::string_view key)>;
// Writes the key's value of a scene into its table as a scene file would give it (SI numbers,
// names, "auto", "rigid"), or nothing where the scene leaves the key unset: the scene echo.
using Getter = std::function<void(const Scene&, toml::table&, const std::string& name)>;

struct Conversion {
    std::string what;  // what the key expects, for "missing key" messages
    Setter set;
    Getter get;
};

// The echo of one value: numbers in SI, which read back exactly (toml++ writes the shortest
// round-trip form); an empty optional is no key at all.
void put(toml::table& t, const std::string& name, double v) { t.insert_or_assign(name, v); }
void put(toml::table& t, const std::string& name, std::int64_t v) { t.insert_or_assign(name, v); }
void put(toml::table& t, const std::string& name, int v) {
    t.insert_or_assign(name, static_cast<std::int64_t>(v));
}
void put(toml::table& t, const std::string& name, bool v) { t.insert_or_assign(name, v); }
void put(toml::table& t, const std::string& name, std::string_view v) {
    t.insert_or_assign(name, std::string(v));
}
void put(toml::table& t, const std::string& name, const std::array<double, 2>& v) {
    t.insert_or_assign(name, toml::array{v[0], v[1]});
}
void put(toml::table& t, const std::string& name, const std::vector<double>& v) {
    toml::array a;
    for (double x : v) a.push_back(x);
    t.insert_or_assign(name, std::move(a));
}
template <class T>
void put(toml::table& t, const std::string& name, const std::optional<T>& v) {
    if (v) put(t, name, *v);
}

// Whether a key must be given: always, only in an impact scene (no [scratch] or [stream]
// table), only in a stream scene, or never.
enum class Need { required, impact_only, stream_only, optional };

struct Field {
    std::string_view key;  // dotted: "table.name"
    Need need;
    Conversion conversion;

    std::string_view table() const { return key.substr(0, key.find('.')); }
    std::string_view name() const { return key.substr(key.find('.') + 1); }
};

constexpr Need required = Need::required, impact_only = Need::impact_only,
               stream_only = Need::stream_only, optional = Need::optional;

// The getter of a plain member of a part of the scene.
template <class Part, class T>
Getter member_getter(Part Scene::*part, T Part::*member) {
    return [=](const Scene& s, toml::table& t, const std::string& name) {
        put(t, name, (s.*part).*member);
    };
}

template <class Part, class T>
Conversion quantity_of(Part Scene::*part, T Part::*member, Dimension dim) {
    return {describe(dim),
            [=](Scene& s, const toml::node& n, std::string_view key) {
                (s.*part).*member = quantity(n, dim, key);
            },
            member_getter(part, member)};
}

template <class Part, class Int>
Conversion integer_of(Part Scene::*part, Int Part::*member) {
    return {"an integer",
            [=](Scene& s, const toml::node& n, std::string_view key) {
                (s.*part).*member = integer<Int>(n, key);
            },
            member_getter(part, member)};
}

// An optional integer (surface.rows, surface.columns): no key, no value.
template <class Part, class Int>
Conversion integer_of(Part Scene::*part, std::optional<Int> Part::*member) {
    return {"an integer",
            [=](Scene& s, const toml::node& n, std::string_view key) {
                (s.*part).*member = integer<Int>(n, key);
            },
            member_getter(part, member)};
}

template <class Part>
Conversion boolean_of(Part Scene::*part, bool Part::*member) {
    return {"true or false",
            [=](Scene& s, const toml::node& n, std::string_view key) {
                const auto* b = n.as_boolean();
                if (!b) throw InputError(std::string(key), render(n), "true or false");
                (s.*part).*member = b->get();
            },
            member_getter(part, member)};
}

// projectile.youngs_modulus: a pressure, or "rigid" (E_p = infinity).
Conversion modulus_or_rigid() {
    return {describe(Dimension::pressure) + ", or \"rigid\"",
            [](Scene& s, const toml::node& n, std::string_view key) {
                s.projectile.rigid = is_word(n, "rigid");
                if (s.projectile.rigid)
                    s.projectile.youngs_modulus.reset();
                else
                    s.projectile.youngs_modulus = quantity(n, Dimension::pressure, key, "rigid");
            },
            [](const Scene& s, toml::table& t, const std::string& name) {
                if (s.projectile.rigid)
                    put(t, name, std::string_view("rigid"));
                else
                    put(t, name, s.projectile.youngs_modulus);
            }};
}

// The directory of the scene file being read (thread-local: sweeps instantiate scenes on
// several threads): a relative projectile.shape file is found there; without a scene file (a
// scene from text) in the working directory.
thread_local std::filesystem::path scene_directory;
struct SceneDirectory {
    std::filesystem::path before;
    explicit SceneDirectory(const std::filesystem::path& d) : before(scene_directory) {
        scene_directory = d;
    }
    ~SceneDirectory() { scene_directory = before; }
    SceneDirectory(const SceneDirectory&) = delete;
    SceneDirectory& operator=(const SceneDirectory&) = delete;
};

// projectile.shape: "sphere", "dimer", "tetrahedron", or a CSV file of sphere centres and
// radii (engine/src/model/clump_file.hpp), read here into ProjectileSpec::spheres; the scene keeps
// the file's absolute path, so that its echo (summary.json) reads the same file anywhere.
Conversion projectile_shape() {
    static const std::string what =
        "\"sphere\", \"dimer\", \"tetrahedron\" or the name of a readable CSV file of sphere "
        "centres and radii";
    return {what,
            [](Scene& s, const toml::node& n, std::string_view key) {
                const auto* str = n.as_string();
                if (!str || trim(str->get()).empty()) throw InputError(std::string(key), render(n), what);
                const std::string name(trim(str->get()));
                s.projectile.shape = name;
                s.projectile.spheres.clear();
                if (name == "sphere" || name == "dimer" || name == "tetrahedron") return;
                std::error_code ec;
                std::filesystem::path file(name);
                if (file.is_relative() && !scene_directory.empty()) file = scene_directory / file;
                std::ifstream in(file, std::ios::binary);
                if (std::filesystem::is_directory(file, ec) || !in)
                    throw InputError(std::string(key), quote(name),
                                     what + " (no such file: " + file.string() + ")");
                std::ostringstream text;
                text << in.rdbuf();
                s.projectile.spheres = detail::read_clump_csv(text.str(), std::string(key), name);
                const std::filesystem::path absolute = std::filesystem::absolute(file, ec);
                s.projectile.shape = (ec ? file : absolute).lexically_normal().string();
            },
            [](const Scene& s, toml::table& t, const std::string& name) {
                if (s.projectile.shape != "sphere") put(t, name, std::string_view(s.projectile.shape));
            }};
}

// surface.mesh and surface.height_map: the STL file of a mesh target and the CSV grid of a height
// map (docs/shapes.md, "Impacts on a mesh", "Impacts on a height map"), relative to the scene
// file's directory (as a CSV projectile.shape). The scene keeps its absolute path, so that the
// echo reads the same file anywhere; the file is read and checked when the scene is read and
// again when the run makes its surface (io/stl.hpp read_stl, io/height_map.hpp read_height_map:
// every malformed case an InputError naming the key).
Conversion target_file(std::optional<std::string> SurfaceSpec::*field, const std::string& what) {
    return {what,
            [field, what](Scene& s, const toml::node& n, std::string_view key) {
                const auto* str = n.as_string();
                if (!str || trim(str->get()).empty()) throw InputError(std::string(key), render(n), what);
                const std::string name(trim(str->get()));
                std::error_code ec;
                std::filesystem::path file(name);
                if (file.is_relative() && !scene_directory.empty()) file = scene_directory / file;
                std::ifstream in(file, std::ios::binary);
                if (std::filesystem::is_directory(file, ec) || !in)
                    throw InputError(std::string(key), quote(name),
                                     what + " (no such file: " + file.string() + ")");
                const std::filesystem::path absolute = std::filesystem::absolute(file, ec);
                s.surface.*field = (ec ? file : absolute).lexically_normal().string();
            },
            [field](const Scene& s, toml::table& t, const std::string& name) {
                if (s.surface.*field) put(t, name, std::string_view(*(s.surface.*field)));
            }};
}

// projectile.orientation: {axis = [x, y, z], angle = an angle}, the rotation body -> lab, or
// "random" (uniform on SO(3), seeded).
Conversion projectile_orientation() {
    static const std::string what =
        "{axis = [x, y, z], angle = \"30 deg\"} (a non-zero axis and an angle) or \"random\"";
    return {what,
            [](Scene& s, const toml::node& n, std::string_view key) {
                ProjectileSpec& p = s.projectile;
                p.orientation_random = is_word(n, "random");
                if (p.orientation_random) return;
                const auto* t = n.as_table();
                const auto* axis = t ? t->get_as<toml::array>("axis") : nullptr;
                const toml::node* angle = t ? t->get("angle") : nullptr;
                if (!t || t->size() != 2 || !axis || axis->size() != 3 || !angle)
                    throw InputError(std::string(key), render(n), what);
                double norm2 = 0;
                for (std::size_t k = 0; k < 3; ++k) {
                    const auto v = (*axis)[k].value<double>();
                    if (!v || !std::isfinite(*v)) throw InputError(std::string(key), render(*axis), what);
                    p.orientation_axis[k] = *v;
                    norm2 += *v * *v;
                }
                if (!(norm2 > 0.0) || !std::isfinite(norm2)) throw InputError(std::string(key), render(*axis), what);
                p.orientation_angle = quantity(*angle, Dimension::angle, key);
            },
            [](const Scene& s, toml::table& t, const std::string& name) {
                const ProjectileSpec& p = s.projectile;
                if (p.orientation_random) {
                    put(t, name, std::string_view("random"));
                } else if (p.orientation_angle != 0.0) {
                    const auto& a = p.orientation_axis;
                    t.insert_or_assign(name, toml::table{{"axis", toml::array{a[0], a[1], a[2]}},
                                                         {"angle", p.orientation_angle}});
                }
            }};
}

// projectile.spin: the initial angular velocity [wx, wy, wz] in rad/s, lab frame.
Conversion projectile_spin() {
    static const std::string what = "an array of three angular velocities in rad/s such as [0, 500, 0]";
    return {what,
            [](Scene& s, const toml::node& n, std::string_view key) {
                const auto* a = n.as_array();
                if (!a || a->size() != 3) throw InputError(std::string(key), render(n), what);
                for (std::size_t k = 0; k < 3; ++k) {
                    const auto v = (*a)[k].value<double>();
                    if (!v || !std::isfinite(*v)) throw InputError(std::string(key), render(n), what);
                    s.projectile.spin[k] = *v;
                }
            },
            [](const Scene& s, toml::table& t, const std::string& name) {
                const auto& w = s.projectile.spin;
                if (w[0] != 0.0 || w[1] != 0.0 || w[2] != 0.0)
                    t.insert_or_assign(name, toml::array{w[0], w[1], w[2]});
            }};
}

// projectile.principal_moments: three moments of inertia [I_1, I_2, I_3].
Conversion principal_moments() {
    static const std::string what =
        "an array of three moments of inertia such as [\"1.2 g mm^2\", \"3.4 g mm^2\", \"3.4 g mm^2\"]";
    return {what,
            [](Scene& s, const toml::node& n, std::string_view key) {
                const auto* a = n.as_array();
                if (!a || a->size() != 3) throw InputError(std::string(key), render(n), what);
                std::array<double, 3> m{};
                for (std::size_t k = 0; k < 3; ++k)
                    m[k] = quantity((*a)[k], Dimension::moment_of_inertia, key);
                s.projectile.principal_moments = m;
            },
            [](const Scene& s, toml::table& t, const std::string& name) {
                if (const auto& m = s.projectile.principal_moments)
                    t.insert_or_assign(name, toml::array{(*m)[0], (*m)[1], (*m)[2]});
            }};
}

// projectile.principal_axes: the principal axes 1, 2, 3 as three unit vectors in the shape's
// frame, [[x, y, z], [x, y, z], [x, y, z]] (plain numbers; orthonormal and right-handed:
// validate()).
Conversion principal_axes() {
    static const std::string what =
        "three unit vectors in the shape's frame, the principal axes 1, 2, 3, such as "
        "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]";
    return {what,
            [](Scene& s, const toml::node& n, std::string_view key) {
                const auto* a = n.as_array();
                if (!a || a->size() != 3) throw InputError(std::string(key), render(n), what);
                std::array<std::array<double, 3>, 3> axes{};
                for (std::size_t i = 0; i < 3; ++i) {
                    const auto* row = (*a)[i].as_array();
                    if (!row || row->size() != 3) throw InputError(std::string(key), render(n), what);
                    for (std::size_t k = 0; k < 3; ++k) {
                        const auto v = (*row)[k].value<double>();
                        if (!v || !std::isfinite(*v)) throw InputError(std::string(key), render(n), what);
                        axes[i][k] = *v;
                    }
                }
                s.projectile.principal_axes = axes;
            },
            [](const Scene& s, toml::table& t, const std::string& name) {
                if (const auto& a = s.projectile.principal_axes) {
                    toml::array rows;
                    for (const auto& r : *a) rows.push_back(toml::array{r[0], r[1], r[2]});
                    t.insert_or_assign(name, std::move(rows));
                }
            }};
}

// surface.sphere_radius: a length, "auto" (auto_sphere_radius()) or "limit"
// (limit_rung_scene()); surface.spacing is then left out (surface.spacing_ratio sets it), and
// echoed only with a given radius.
Conversion radius_or_auto() {
    return {describe(Dimension::length) + ", \"auto\" or \"limit\"",
            [](Scene& s, const toml::node& n, std::string_view key) {
                s.surface.sphere_radius_auto = is_word(n, "auto");
                s.surface.sphere_radius_limit = is_word(n, "limit");
                if (!s.surface.sphere_radius_auto && !s.surface.sphere_radius_limit)
                    s.surface.sphere_radius = quantity(n, Dimension::length, key, "auto", "limit");
            },
            [](const Scene& s, toml::table& t, const std::string& name) {
                if (s.surface.sphere_radius_auto)
                    put(t, name, std::string_view("auto"));
                else if (s.surface.sphere_radius_limit)
                    put(t, name, std::string_view("limit"));
                else
                    put(t, name, s.surface.sphere_radius);
            }};
}
// surface.spacing (a given radius) and surface.spacing_ratio (an automatic one): the echo
// has the one that applies.
Conversion spacing_of(double SurfaceSpec::*member, bool with_auto) {
    return {describe(member == &SurfaceSpec::spacing ? Dimension::length : Dimension::dimensionless),
            [=](Scene& s, const toml::node& n, std::string_view key) {
                s.surface.*member = quantity(n, member == &SurfaceSpec::spacing
                                                    ? Dimension::length : Dimension::dimensionless, key);
            },
            [=](const Scene& s, toml::table& t, const std::string& name) {
                const bool lattice_rule = s.surface.sphere_radius_auto || s.surface.sphere_radius_limit;
                if (lattice_rule == with_auto) put(t, name, s.surface.*member);
            }};
}

// run.dt: a time, "auto" (auto_time_step()) or "adaptive" (RunSpec::dt_adaptive).
Conversion time_or_auto() {
    return {describe(Dimension::time) + ", \"auto\" or \"adaptive\"",
            [](Scene& s, const toml::node& n, std::string_view key) {
                s.run.dt_adaptive = false;
                if (is_word(n, "auto")) {
                    s.run.dt.reset();
                } else if (is_word(n, "adaptive")) {
                    s.run.dt.reset();
                    s.run.dt_adaptive = true;
                } else {
                    s.run.dt = quantity(n, Dimension::time, key, "auto", "adaptive");
                }
            },
            [](const Scene& s, toml::table& t, const std::string& name) {
                if (s.run.dt)
                    put(t, name, *s.run.dt);
                else
                    put(t, name, std::string_view(s.run.dt_adaptive ? "adaptive" : "auto"));
            }};
}

// Two lengths [x, y] (impact.aim, indentation.aim, scratch.fit_window).
std::array<double, 2> length_pair(const toml::node& n, std::string_view key) {
    const auto* a = n.as_array();
    if (!a || a->size() != 2)
        throw InputError(std::string(key), render(n),
                         "an array of two lengths such as [\"0.1732 mm\", \"0.3 mm\"]");
    return {quantity((*a)[0], Dimension::length, key), quantity((*a)[1], Dimension::length, key)};
}

// impact.aim: [x, y], two lengths.
Conversion impact_aim() {
    return {"an array of two lengths such as [\"0.1732 mm\", \"0.3 mm\"]",
            [](Scene& s, const toml::node& n, std::string_view key) {
                s.impact.aim = length_pair(n, key);
            },
            member_getter(&Scene::impact, &ImpactSpec::aim)};
}

// Keys of the optional [indentation] and [scratch] tables: the table's spec is created with
// its defaults (scene.hpp) when its first key is read, and echoed only if the scene has it.
template <class Spec>
Spec& spec_of(Scene& s, std::optional<Spec> Scene::*spec) {
    return s.*spec ? *(s.*spec) : (s.*spec).emplace();
}
ScratchSpec& scratch(Scene& s) { return spec_of(s, &Scene::scratch); }

template <class Spec, class T>
Getter spec_getter(std::optional<Spec> Scene::*spec, T Spec::*member) {
    return [=](const Scene& s, toml::table& t, const std::string& name) {
        if (s.*spec) put(t, name, *(s.*spec).*member);
    };
}
template <class Spec, class T>
Conversion spec_quantity(std::optional<Spec> Scene::*spec, T Spec::*member, Dimension dim) {
    return {describe(dim),
            [=](Scene& s, const toml::node& n, std::string_view key) {
                spec_of(s, spec).*member = quantity(n, dim, key);
            },
            spec_getter(spec, member)};
}
template <class Spec, class Int>
Conversion spec_integer(std::optional<Spec> Scene::*spec, Int Spec::*member) {
    return {"an integer",
            [=](Scene& s, const toml::node& n, std::string_view key) {
                spec_of(s, spec).*member = integer<Int>(n, key);
            },
            spec_getter(spec, member)};
}
// indentation.aim, scratch.fit_window: two lengths.
template <class Spec, class T>
Conversion spec_length_pair(std::optional<Spec> Scene::*spec, T Spec::*member,
                            std::string what) {
    return {std::move(what),
            [=](Scene& s, const toml::node& n, std::string_view key) {
                spec_of(s, spec).*member = length_pair(n, key);
            },
            spec_getter(spec, member)};
}

// stream.erosion_laws: true or false, echoed only when true (a stream scene without the key
// echoes as it did before the key existed).
Conversion stream_flag(bool StreamSpec::*member) {
    return {"true or false",
            [=](Scene& s, const toml::node& n, std::string_view key) {
                const auto* b = n.as_boolean();
                if (!b) throw InputError(std::string(key), render(n), "true or false");
                spec_of(s, &Scene::stream).*member = b->get();
            },
            [=](const Scene& s, toml::table& t, const std::string& name) {
                if (s.stream && (*s.stream).*member) put(t, name, true);
            }};
}

// scratch.loads: a list of forces, e.g. ["2 kN", "5 kN", "21 kN"].
Conversion force_list() {
    const std::string what = "a list of forces such as [\"2 kN\", \"5 kN\", \"21 kN\"]";
    return {what, [=](Scene& s, const toml::node& n, std::string_view key) {
                const auto* a = n.as_array();
                if (!a || a->empty()) throw InputError(std::string(key), render(n), what);
                std::vector<double>& loads = scratch(s).loads;
                loads.clear();
                for (const toml::node& f : *a) loads.push_back(quantity(f, Dimension::force, key));
            },
            spec_getter(&Scene::scratch, &ScratchSpec::loads)};
}

// A choice by name from its registry (models.hpp): contact.normal, contact.tangential,
// wear.flow_rule, surface.elasticity (ModelSpec), run.step_loop, run.rotation (ExecutionSpec).
template <class Part, class Model, std::size_t N>
Conversion model_of(Part Scene::*part, Model Part::*member,
                    const std::array<RegisteredModel<Model>, N>& table) {
    std::string what = "one of:";
    for (std::size_t k = 0; k < N; ++k) {
        what += k ? "; " : " ";
        what += quote(table[k].name);
        what += " - ";
        what += table[k].description;
    }
    return {what, [=, &table](Scene& s, const toml::node& n, std::string_view key) {
                const auto* name = n.as_string();
                const auto model = name ? find_model(table, trim(name->get())) : std::nullopt;
                if (!model) throw InputError(std::string(key), render(n), what);
                (s.*part).*member = *model;
            },
            [=, &table](const Scene& s, toml::table& t, const std::string& name) {
                put(t, name, model_name(table, (s.*part).*member));
            }};
}

// A key added after scene files were first written (wear.build_up, ...): echoed only when it is
// not its default, so that the echo of a scene that leaves it out (summary.json's "scene") stays
// as it was.
Conversion echoed_unless_default(Conversion c, bool (*is_default)(const Scene&)) {
    Getter get = std::move(c.get);
    c.get = [get, is_default](const Scene& s, toml::table& t, const std::string& name) {
        if (!is_default(s)) get(s, t, name);
    };
    return c;
}

// contact.normal: a name of the registry's table or of a law a program registered since
// (normal_laws.hpp register_normal_law), which the echo writes back.
Conversion normal_law_of() {
    const auto what = [] {
        std::string w = "one of:";
        bool first = true;
        const auto row = [&](std::string_view name, std::string_view description) {
            w += first ? " " : "; ";
            first = false;
            w += quote(name);
            w += " - ";
            w += description;
        };
        for (const auto& m : kNormalLaws) row(m.name, m.description);
        detail::for_each_registered_normal_law(
            [&](const detail::RegisteredNormalLaw& r) { row(r.name, r.description); });
        return w;
    };
    return {what(), [=](Scene& s, const toml::node& n, std::string_view key) {
                const auto* name = n.as_string();
                const auto law = name ? detail::find_normal_law(trim(name->get())) : std::nullopt;
                if (!law) throw InputError(std::string(key), render(n), what());
                s.model.normal = *law;
            },
            [](const Scene& s, toml::table& t, const std::string& name) {
                put(t, name, detail::normal_law_name(s.model.normal));
            }};
}

// Every key of a scene file, in file order. Defaults of the optional keys: scene.hpp and
// models.hpp (the paper's model).
const std::vector<Field>& fields() {
    using D = Dimension;
    using S = Scene;
    static const std::vector<Field> all = {
        {"surface.sphere_radius", required, radius_or_auto()},
        // required with a given radius, none with "auto" (to_scene checks)
        {"surface.spacing", optional, spacing_of(&SurfaceSpec::spacing, false)},
        {"surface.spacing_ratio", optional, spacing_of(&SurfaceSpec::spacing_ratio, true)},
        // both or neither: without them the lattice is unbounded
        {"surface.rows", optional, integer_of(&S::surface, &SurfaceSpec::rows)},
        {"surface.columns", optional, integer_of(&S::surface, &SurfaceSpec::columns)},
        {"surface.hardness", required, quantity_of(&S::surface, &SurfaceSpec::hardness, D::pressure)},
        {"surface.youngs_modulus", required, quantity_of(&S::surface, &SurfaceSpec::youngs_modulus, D::pressure)},
        {"surface.poisson_ratio", required, quantity_of(&S::surface, &SurfaceSpec::poisson_ratio, D::dimensionless)},
        {"surface.friction", required, quantity_of(&S::surface, &SurfaceSpec::friction, D::dimensionless)},
        {"surface.shear_hardness_ratio", required, quantity_of(&S::surface, &SurfaceSpec::shear_hardness_ratio, D::dimensionless)},
        {"surface.elasticity", optional, model_of(&S::model, &ModelSpec::elasticity, kElasticities)},
        // the target's shape and its radius (docs/shapes.md): echoed only off the flat
        {"surface.shape", optional,
         echoed_unless_default(model_of(&S::surface, &SurfaceSpec::shape, kSurfaceShapes),
                               [](const Scene& s) { return s.surface.shape == SurfaceShape::flat; })},
        {"surface.radius", optional, quantity_of(&S::surface, &SurfaceSpec::radius, D::length)},
        // a mesh target's file, unit and sites (docs/shapes.md): echoed only on a mesh
        {"surface.mesh", optional,
         target_file(&SurfaceSpec::mesh, "the name of a readable STL file (ASCII or binary)")},
        {"surface.mesh_scale", optional,
         echoed_unless_default(quantity_of(&S::surface, &SurfaceSpec::mesh_scale, D::length),
                               [](const Scene& s) { return s.surface.shape != SurfaceShape::mesh; })},
        {"surface.mesh_sites", optional,
         echoed_unless_default(model_of(&S::surface, &SurfaceSpec::mesh_sites, kMeshSiteRules),
                               [](const Scene& s) { return s.surface.shape != SurfaceShape::mesh; })},
        // a height map's file and unit (docs/shapes.md): echoed only on a height map
        {"surface.height_map", optional,
         target_file(&SurfaceSpec::height_map,
                     "the name of a readable CSV height map (a header x,y,z, one line per node)")},
        {"surface.height_map_scale", optional,
         echoed_unless_default(quantity_of(&S::surface, &SurfaceSpec::height_map_scale, D::length),
                               [](const Scene& s) { return s.surface.shape != SurfaceShape::height_map; })},
        {"projectile.radius", required, quantity_of(&S::projectile, &ProjectileSpec::radius, D::length)},
        {"projectile.density", required, quantity_of(&S::projectile, &ProjectileSpec::density, D::density)},
        {"projectile.youngs_modulus", optional, modulus_or_rigid()},
        {"projectile.poisson_ratio", optional, quantity_of(&S::projectile, &ProjectileSpec::poisson_ratio, D::dimensionless)},
        {"projectile.shape", optional, projectile_shape()},
        {"projectile.orientation", optional, projectile_orientation()},
        {"projectile.spin", optional, projectile_spin()},
        // a clump's explicit mass properties: mass and moments both or neither (validate())
        {"projectile.mass", optional, quantity_of(&S::projectile, &ProjectileSpec::mass, D::mass)},
        {"projectile.principal_moments", optional, principal_moments()},
        {"projectile.principal_axes", optional, principal_axes()},
        {"impact.speed", impact_only, quantity_of(&S::impact, &ImpactSpec::speed, D::speed)},
        {"impact.angle", impact_only, quantity_of(&S::impact, &ImpactSpec::angle, D::angle)},
        {"impact.aim", optional, impact_aim()},
        {"run.dt", required, time_or_auto()},
        {"run.start_gap", optional, quantity_of(&S::run, &RunSpec::start_gap, D::length)},
        {"run.max_steps", optional, integer_of(&S::run, &RunSpec::max_steps)},
        {"run.history_every", optional, integer_of(&S::run, &RunSpec::history_every)},
        {"run.tolerance", optional, quantity_of(&S::run, &RunSpec::tolerance, D::dimensionless)},
        {"run.resolution_tolerance", optional, quantity_of(&S::run, &RunSpec::resolution_tolerance, D::dimensionless)},
        {"indentation.speed", optional, spec_quantity(&S::indentation, &IndentationSpec::speed, D::speed)},
        {"indentation.max_load", optional, spec_quantity(&S::indentation, &IndentationSpec::max_load, D::force)},
        {"indentation.dt", optional, spec_quantity(&S::indentation, &IndentationSpec::dt, D::time)},
        {"indentation.start_gap", optional, spec_quantity(&S::indentation, &IndentationSpec::start_gap, D::length)},
        {"indentation.aim", optional, spec_length_pair(&S::indentation, &IndentationSpec::aim, "an array of two lengths")},
        {"indentation.record_every", optional, spec_integer(&S::indentation, &IndentationSpec::record_every)},
        {"scratch.loads", optional, force_list()},
        {"scratch.speed", optional, spec_quantity(&S::scratch, &ScratchSpec::speed, D::speed)},
        {"scratch.distance", optional, spec_quantity(&S::scratch, &ScratchSpec::distance, D::length)},
        {"scratch.duration", optional, spec_quantity(&S::scratch, &ScratchSpec::duration, D::time)},
        {"scratch.fit_window", optional, spec_length_pair(&S::scratch, &ScratchSpec::fit_window, "an array of two lengths (travelled distance)")},
        {"scratch.record_every", optional, spec_integer(&S::scratch, &ScratchSpec::record_every)},
        {"stream.impacts", stream_only, spec_integer(&S::stream, &StreamSpec::impacts)},
        {"stream.area", optional, spec_length_pair(&S::stream, &StreamSpec::area, "an array of two lengths such as [\"4 mm\", \"4 mm\"] (side lengths along x and y)")},
        {"stream.jet_diameter", optional, spec_quantity(&S::stream, &StreamSpec::jet_diameter, D::length)},
        {"stream.speed", stream_only, spec_quantity(&S::stream, &StreamSpec::speed, D::speed)},
        {"stream.angle", stream_only, spec_quantity(&S::stream, &StreamSpec::angle, D::angle)},
        {"stream.speed_sd", optional, spec_quantity(&S::stream, &StreamSpec::speed_sd, D::speed)},
        {"stream.angle_sd", optional, spec_quantity(&S::stream, &StreamSpec::angle_sd, D::angle)},
        {"stream.radius_sd", optional, spec_quantity(&S::stream, &StreamSpec::radius_sd, D::length)},
        {"stream.seed", optional, spec_integer(&S::stream, &StreamSpec::seed)},
        {"stream.erosion_laws", optional, stream_flag(&StreamSpec::erosion_laws)},
        // the target's density, only with stream.erosion_laws (echoed when given); after
        // projectile.density, so that a misplaced "density" suggests the particle's first
        {"surface.density", optional, quantity_of(&S::surface, &SurfaceSpec::density, D::density)},
        {"contact.normal", optional, normal_law_of()},
        {"contact.tangential", optional, model_of(&S::model, &ModelSpec::tangential, kTangentialLaws)},
        {"wear.flow_rule", optional, model_of(&S::model, &ModelSpec::flow_rule, kFlowRules)},
        {"wear.build_up", optional,
         echoed_unless_default(model_of(&S::model, &ModelSpec::build_up, kBuildUps),
                               [](const Scene& s) { return s.model.build_up == BuildUp::none; })},
        {"wear.removal", optional,
         echoed_unless_default(model_of(&S::model, &ModelSpec::removal, kRemovals),
                               [](const Scene& s) { return s.model.removal == Removal::none; })},
        {"wear.critical_strain", optional,
         echoed_unless_default(quantity_of(&S::model, &ModelSpec::critical_strain, D::dimensionless),
                               [](const Scene& s) {
                                   return s.model.removal != Removal::critical_strain &&
                                          s.model.removal != Removal::cutting_and_critical_strain;
                               })},
        {"wear.removal_reference", optional,
         echoed_unless_default(
             model_of(&S::model, &ModelSpec::removal_reference, kRemovalReferences),
             [](const Scene& s) { return s.model.removal_reference == RemovalReference::start_plane; })},
        {"run.step_loop", optional, model_of(&S::execution, &ExecutionSpec::step_loop, kStepLoops)},
        {"run.rotation", optional, model_of(&S::execution, &ExecutionSpec::rotation, kRotations)},
        {"run.energy_balance", optional, boolean_of(&S::execution, &ExecutionSpec::energy_balance)},
        {"run.vtk_every", optional, integer_of(&S::run, &RunSpec::vtk_every)},
        {"output.vtk", optional, boolean_of(&S::run, &RunSpec::vtk)},
    };
    return all;
}

const Field* find_field(std::string_view key) {
    for (const Field& f : fields())
        if (f.key == key) return &f;
    return nullptr;
}

std::vector<std::string_view> table_names() {
    std::vector<std::string_view> names;
    for (const Field& f : fields())
        if (std::find(names.begin(), names.end(), f.table()) == names.end())
            names.push_back(f.table());
    return names;
}

bool is_table_name(std::string_view name) {
    const auto names = table_names();
    return std::find(names.begin(), names.end(), name) != names.end();
}

// The known key (or table) closest to an unknown one, if it is close enough to be a typo:
// "surface.hardnes" -> "surface.hardness", "surface.shape" -> "projectile.shape",
// "surfce" -> "surface", "dt" -> "run.dt".
std::optional<std::string> suggestion(std::string_view key) {
    const auto dot = key.find('.');
    const std::string_view table = dot == std::string_view::npos ? std::string_view{} : key.substr(0, dot);
    const std::string_view name = dot == std::string_view::npos ? key : key.substr(dot + 1);
    const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);

    std::size_t best = limit + 1;
    std::string best_key;
    const auto consider = [&](std::size_t score, std::string_view candidate) {
        if (score < best) best = score, best_key = std::string(candidate);
    };
    for (const Field& f : fields()) {
        consider(edit_distance(key, f.key), f.key);
        // The same name in another table costs 2: "surface.shape" -> "projectile.shape".
        const std::size_t other_table = table == f.table() ? 0 : 2;
        consider(edit_distance(name, f.name()) + other_table, f.key);
        // A part of a name: "young" -> "youngs_modulus", "surface.radius" -> "sphere_radius".
        if (name.size() >= 4 && f.name().find(lower(name)) != std::string_view::npos)
            consider(1 + other_table, f.key);
    }
    if (dot == std::string_view::npos)
        for (std::string_view t : table_names()) consider(edit_distance(key, t), t);
    if (best > limit) return std::nullopt;
    return best_key;
}

InputError unknown_key(const std::string& key) {
    std::string expected = "a known scene key";
    if (is_table_name(key)) {  // --set surface=3: a table, where a key of it was meant
        std::string known;
        for (const Field& f : fields())
            if (f.table() == key) known += (known.empty() ? "" : ", ") + std::string(f.name());
        return InputError(key, "", "a scene key, not a table: " + key + ".NAME (keys of [" + key +
                                       "]: " + known + ")");
    }
    if (auto s = suggestion(key)) {
        if (*s == key)  // "run.dt" = ... at the top: in quotes, one name that holds a dot
            expected += " (in quotes, " + quote(key) + " is one name with a dot in it, not a "
                        "key of a table: leave out the quotes)";
        else
            expected += " (did you mean " + quote(*s) + "?)";
    } else {
        const auto dot = key.find('.');
        const std::string table = key.substr(0, dot);
        std::string known;
        if (dot != std::string::npos && is_table_name(table)) {
            for (const Field& f : fields())
                if (f.table() == table) known += (known.empty() ? "" : ", ") + std::string(f.name());
            expected += " (keys of [" + table + "]: " + known + ")";
        } else {
            for (std::string_view t : table_names()) known += (known.empty() ? "[" : ", [") + std::string(t) + "]";
            expected += " (the tables are " + known + ")";
        }
    }
    return InputError(key, "", expected);
}

// ---- TOML ----------------------------------------------------------------------------------

toml::table parse_toml(std::string_view text, std::string_view source_name) {
    try {
        return toml::parse(text, source_name);
    } catch (const toml::parse_error& e) {
        const auto& at = e.source().begin;
        throw InputError(std::string(source_name) + ":" + std::to_string(at.line) + ":" +
                             std::to_string(at.column),
                         "", "valid TOML (" + std::string(e.description()) + ")");
    }
}

// Every table and key must be known: a misspelled key would otherwise be silently ignored.
void check_known_keys(const toml::table& root) {
    for (const auto& [table_key, table_node] : root) {
        const std::string table(table_key.str());
        if (!is_table_name(table)) throw unknown_key(table);
        const auto* t = table_node.as_table();
        if (!t) throw InputError(table, render(table_node), "a table [" + table + "]");
        for (const auto& [name, node] : *t) {
            const std::string key = table + "." + std::string(name.str());
            if (!find_field(key)) throw unknown_key(key);
        }
    }
}

// An override's value: TOML if it parses as one TOML value, otherwise the text as a string
// (so that `surface.hardness=3 GPa` works once the shell has removed the quotes).
toml::table override_value(const std::string& text) {
    try {
        toml::table parsed = toml::parse("v = " + text);
        if (parsed.size() == 1 && parsed.contains("v")) return parsed;
    } catch (const toml::parse_error&) {
    }
    toml::table as_string;
    as_string.insert("v", text);
    return as_string;
}

void apply_override(toml::table& root, const Override& o) {
    const Field* f = find_field(o.key);
    if (!f) throw unknown_key(o.key);
    const std::string table(f->table()), name(f->name());
    if (o.value.empty()) {  // KEY= removes the key (a required one is then reported missing)
        if (toml::table* t = root.get_as<toml::table>(table)) {
            t->erase(name);
            if (t->empty()) root.erase(table);  // an empty [indentation] would make a scratch
        }
        return;
    }
    if (!root.contains(table)) root.insert(table, toml::table{});
    toml::table* t = root.get_as<toml::table>(table);
    if (!t) throw InputError(table, render(*root.get(table)), "a table [" + table + "]");
    const toml::table value = override_value(o.value);
    value.get("v")->visit([&](const auto& v) { t->insert_or_assign(name, v); });
}

Scene to_scene(const toml::table& root) {
    // A [scratch] table makes a scratch scene: indentation, then scratch; it has no [impact].
    const bool scratch_scene = root.contains("scratch") || root.contains("indentation");
    if (scratch_scene && root.contains("impact"))
        throw InputError("impact", "", "no [impact] table in a scratch scene (one with "
                                       "[indentation] or [scratch]): a scene is one or the other");
    const bool stream_scene = root.contains("stream");
    if (stream_scene && (scratch_scene || root.contains("impact")))
        throw InputError(scratch_scene ? "scratch" : "impact", "",
                         "no [impact], [indentation] or [scratch] table in a stream scene (one "
                         "with [stream]: its impacts are drawn from the stream's keys)");
    if (root.contains("indentation") && !root.contains("scratch"))
        throw InputError("scratch", "", "a [scratch] table with loads: the indentation runs "
                                        "to the scratch loads");
    Scene scene;
    if (scratch_scene) {
        scene.indentation.emplace();
        scene.scratch.emplace();
    }
    if (stream_scene) scene.stream.emplace();
    for (const Field& f : fields()) {
        const auto* t = root.get_as<toml::table>(f.table());
        const toml::node* n = t ? t->get(f.name()) : nullptr;
        const bool needed = f.need == Need::required ||
                            (f.need == Need::impact_only && !scratch_scene && !stream_scene) ||
                            (f.need == Need::stream_only && stream_scene);
        if (n)
            f.conversion.set(scene, *n, f.key);
        else if (needed)
            throw InputError(std::string(f.key), "",
                             "a value (required key is missing): " + f.conversion.what);
    }
    // surface.spacing with a given radius, surface.spacing_ratio (or its default) with "auto"
    const auto* surface = root.get_as<toml::table>("surface");
    const bool spacing = surface && surface->contains("spacing");
    const bool ratio = surface && surface->contains("spacing_ratio");
    const bool rule = scene.surface.sphere_radius_auto || scene.surface.sphere_radius_limit;
    const char* rule_word = scene.surface.sphere_radius_limit ? "limit" : "auto";
    if (rule && spacing)
        throw InputError("surface.spacing", render(*surface->get("spacing")),
                         std::string("no value with surface.sphere_radius = \"") + rule_word +
                             "\" (d is surface.spacing_ratio times the " +
                             (scene.surface.sphere_radius_limit ? "rungs'" : "automatic") +
                             " r_s; default 2.4)");
    if (!rule && !spacing)
        throw InputError("surface.spacing", "",
                         "a value (required key is missing): " + find_field("surface.spacing")->conversion.what);
    if (!rule && ratio)
        throw InputError("surface.spacing_ratio", render(*surface->get("spacing_ratio")),
                         "no value with a given surface.sphere_radius (give surface.spacing, or "
                         "sphere_radius = \"auto\" or \"limit\")");
    if (scratch_scene && scene.scratch->loads.empty())
        throw InputError("scratch.loads", "",
                         "a value (required key is missing): " + find_field("scratch.loads")->conversion.what);
    return scene;
}

}  // namespace

toml::table scene_table(const Scene& scene) {
    toml::table root;
    bool impact_table = false;  // (a scratch's and a stream's [impact] is unset)
    switch (scene.kind()) {
    case SceneKind::impact: impact_table = true; break;
    case SceneKind::scratch: case SceneKind::stream: break;
    }
    for (const Field& f : fields()) {
        if (!impact_table && f.table() == "impact") continue;
        const std::string table(f.table());
        if (!root.contains(table)) root.insert(table, toml::table{});
        f.conversion.get(scene, *root.get_as<toml::table>(table), std::string(f.name()));
    }
    std::vector<std::string> empty;  // [indentation], [scratch] of an impact scene
    for (const auto& [name, node] : root)
        if (node.as_table()->empty()) empty.emplace_back(name.str());
    for (const std::string& name : empty) root.erase(name);
    return root;
}

std::vector<std::string> scene_keys() {
    std::vector<std::string> keys;
    for (const Field& f : fields()) keys.emplace_back(f.key);
    return keys;
}

namespace {
// One value of the echo as scene-file text: numbers in their shortest round-trip form (a float
// keeps a decimal point or exponent, so that it stays a float), strings double-quoted.
std::string toml_value_text(const toml::node& n) {
    if (const auto* f = n.as_floating_point()) {
        std::string t = number(f->get());
        if (t.find_first_of(".en") == std::string::npos) t += ".0";
        return t;
    }
    if (const auto* a = n.as_array()) {
        std::string out = "[";
        for (std::size_t k = 0; k < a->size(); ++k)
            out += (k ? ", " : "") + toml_value_text((*a)[k]);
        return out + "]";
    }
    if (const auto* str = n.as_string()) return quote(str->get());  // names and words only
    if (const auto* t = n.as_table()) {  // an inline table (projectile.orientation)
        std::string out = "{";
        for (const auto& [key, value] : *t)
            out += (out.size() > 1 ? ", " : "") + std::string(key.str()) + " = " + toml_value_text(value);
        return out + "}";
    }
    return render(n);  // integers, booleans
}
}  // namespace

std::string scene_to_toml(const Scene& scene) {
    // tables and keys in the key registry's order, not the table's alphabetical one
    const toml::table root = scene_table(scene);
    std::string out;
    for (const std::string_view table : table_names()) {
        const auto* t = root.get_as<toml::table>(table);
        if (!t) continue;
        out += (out.empty() ? "[" : "\n[") + std::string(table) + "]\n";
        for (const Field& f : fields())
            if (const toml::node* n = f.table() == table ? t->get(f.name()) : nullptr)
                out += std::string(f.name()) + " = " + toml_value_text(*n) + "\n";
    }
    return out;
}

double parse_quantity(std::string_view text, Dimension dimension, std::string_view key) {
    return quantity_from_text(text, dimension, key, /*unit_required=*/false, describe(dimension));
}

Override parse_override(std::string_view key_equals_value) {
    const auto eq = key_equals_value.find('=');
    const std::string_view key = trim(key_equals_value.substr(0, eq));
    if (eq == std::string_view::npos || key.empty())
        throw InputError("--set", std::string(key_equals_value),
                         "key=value, e.g. --set surface.hardness=\"3 GPa\"");
    return {std::string(key), std::string(trim(key_equals_value.substr(eq + 1)))};
}

Scene parse_scene(std::string_view toml_text, const std::vector<Override>& overrides,
                  std::string_view source_name) {
    return SceneTemplate(toml_text, source_name).instantiate(overrides);
}

struct SceneTemplate::Parsed {
    toml::table root;  // checked for unknown keys
    std::filesystem::path directory;  // of the scene file (empty: not a file): CSV shapes
};

SceneTemplate::SceneTemplate(std::string_view toml_text, std::string_view source_name) {
    auto parsed = std::make_unique<Parsed>();
    parsed->root = parse_toml(toml_text, source_name);
    check_known_keys(parsed->root);
    std::error_code ec;
    if (std::filesystem::is_regular_file(std::filesystem::path(source_name), ec))
        parsed->directory = std::filesystem::path(source_name).parent_path();
    parsed_ = std::move(parsed);
}
SceneTemplate::~SceneTemplate() = default;
SceneTemplate::SceneTemplate(SceneTemplate&&) noexcept = default;
SceneTemplate& SceneTemplate::operator=(SceneTemplate&&) noexcept = default;

namespace {
// An impact's first touch on a mesh target, its line of flight the flat's (through (aim_x, aim_y,
// R_p + r_s) along (cos theta, 0, -sin theta), exactly vertical at 90 deg): aimed_first_touch,
// the run's own test.
// A clump's: its spheres' first touch (aimed_clump_first_touch), its centre of mass on the line
// through (aim_x, aim_y, z*), as the run starts it.
detail::MeshTouch first_touch_of(const detail::MeshTarget& target, const Scene& scene) {
    const double reach = detail::touch_height(scene);
    const double th = scene.impact.angle;
    const bool normal_impact = std::abs(th - std::numbers::pi / 2) < 1e-12;
    const Eigen::Vector3d a(scene.impact.aim[0], scene.impact.aim[1], reach);
    const Eigen::Vector3d u(normal_impact ? 0.0 : std::cos(th), 0.0, -std::sin(th));
    if (detail::is_clump(scene))
        return detail::aimed_clump_first_touch(target, detail::make_clump(scene),
                                               scene.surface.sphere_radius, a, u)
            .touch;
    return detail::aimed_first_touch(target, a, u, reach);
}

// A mesh target's or a height map's file and aim, checked when the scene is read, before any
// output is written (the run reads the file again when it makes its surface, impact_run.hpp
// make_mesh_surface): the STL as read_stl checks it (InputError naming surface.mesh and the line
// or facet) and its vertex sites (surface.spacing: their spacing; surface.mesh_sites: a vertex
// whose facets cancel) or its
// lattice sites (surface.spacing: none, or too many), or the
// height map as read_height_map checks it (surface.height_map and the line) and its sites (at
// least one, not too many); and the aim (mesh_target.hpp aimed_first_touch, the run's own test:
// impact.aim when it is off a height map's rectangle or its line of flight misses the sites; a
// stream's drawn aims, check_stream_aims).
void check_mesh_target(const Scene& input) {
    // (surface.sphere_radius = "auto" / "limit": the lattice the run lays, the finest rung's)
    const Scene scene = resolve_lattice(input);
    const SurfaceSpec& spec = scene.surface;
    const double reach = scene.projectile.radius + spec.sphere_radius;
    detail::MeshTarget target;
    if (spec.shape == SurfaceShape::mesh && spec.mesh) {
        target.mesh = read_stl(*spec.mesh, spec.mesh_scale).mesh;
        if (spec.mesh_sites == MeshSiteRule::lattice) {
            (void)lattice_sites(target.mesh, spec.spacing, *spec.mesh);  // (surface.spacing)
        } else {
            check_vertex_spacing(target.mesh, spec.spacing, *spec.mesh);
            (void)vertex_normals_area_weighted(target.mesh);
        }
    } else if (spec.shape == SurfaceShape::height_map && spec.height_map) {
        target = make_height_map_target(read_height_map(*spec.height_map, spec.height_map_scale),
                                        LatticeGeometry::of_spacing(spec.spacing),
                                        *spec.height_map, 0.5 * reach);
    } else {
        return;
    }
    if (scene.kind() == SceneKind::stream) return detail::check_stream_aims(scene, target);
    if (scene.kind() != SceneKind::impact) return;
    (void)first_touch_of(target, scene);
}
}  // namespace

namespace detail {
void check_stream_aims(const Scene& scene, const MeshTarget& target) {
    const StreamSpec& st = *scene.stream;
    for (std::int64_t k = 1; k <= st.impacts; ++k) {
        try {
            (void)first_touch_of(target, stream_impact_scene(scene, k));
        } catch (const InputError& e) {
            const std::string value =
                st.area ? "[" + number((*st.area)[0]) + " m, " + number((*st.area)[1]) + " m]"
                        : number(*st.jet_diameter) + " m";
            throw InputError(st.area ? "stream.area" : "stream.jet_diameter", value,
                             "a region whose every drawn aim reaches the target (aims that would "
                             "miss it are refused, not redrawn): impact " + std::to_string(k) +
                             "'s aim " + e.value() + " does not (" + e.expected() + ")");
        }
    }
}
}  // namespace detail

Scene SceneTemplate::instantiate(const std::vector<Override>& overrides) const {
    toml::table root = parsed_->root;  // a copy: the overrides change it
    for (const Override& o : overrides) apply_override(root, o);
    const SceneDirectory in_directory(parsed_->directory);  // relative CSV shapes
    Scene scene = to_scene(root);
    validate(scene);
    check_mesh_target(scene);
    return scene;
}

Scene load_scene(const std::filesystem::path& path, const std::vector<Override>& overrides) {
    std::error_code ec;
    const auto fail = [&](const std::string& why) {
        return InputError(path.string(), "", "a readable scene file (" + why + ")");
    };
    if (!std::filesystem::exists(path, ec)) throw fail("no such file");
    if (std::filesystem::is_directory(path, ec)) throw fail("it is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw fail(std::strerror(errno));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw fail(std::strerror(errno));
    return parse_scene(text.str(), overrides, path.string());
}

}  // namespace wearsim
