// STL meshes and their vertex sites (issue 27, step 1; docs/shapes.md, "Meshes (STL)"):
// io/stl.hpp reads and checks the files, lattice/mesh_sites.hpp turns a mesh into sites.
// The meshes are written here (a tetrahedron, a cube, an n-gon prism, open or capped), as
// ASCII and as binary STL, into the test's temporary directory; every malformed case the
// reader refuses has a test that the message names the key, the file and the line or facet.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "io/stl.hpp"
#include "lattice/mesh_sites.hpp"
#include "temp_path.hpp"
#include "wearsim/error.hpp"

namespace {

using wearsim::TriangleMesh;
using P = std::array<double, 3>;
using Tri = std::array<P, 3>;
using Soup = std::vector<Tri>;  // facets as the file lists them
constexpr double pi = std::numbers::pi;

// ---- meshes ---------------------------------------------------------------------------------

// Two facets of the quad p0 p1 p2 p3 (counter-clockwise seen from outside), split along p0-p2.
void quad(Soup& s, const P& p0, const P& p1, const P& p2, const P& p3) {
    s.push_back({p0, p1, p2});
    s.push_back({p0, p2, p3});
}

// The tetrahedron of corners o, o + a e_x, o + a e_y, o + a e_z: volume a^3 / 6.
Soup tetrahedron(double a, const P& o) {
    const P p0 = o, px{o[0] + a, o[1], o[2]}, py{o[0], o[1] + a, o[2]}, pz{o[0], o[1], o[2] + a};
    return {{p0, py, px}, {p0, px, pz}, {p0, pz, py}, {px, py, pz}};
}

// The cube [o, o + a]^3, two facets per face: volume a^3, area 6 a^2.
Soup cube(double a, const P& o) {
    const auto c = [&](int i, int j, int k) { return P{o[0] + a * i, o[1] + a * j, o[2] + a * k}; };
    Soup s;
    quad(s, c(0, 0, 0), c(0, 1, 0), c(1, 1, 0), c(1, 0, 0));  // z = 0, normal -z
    quad(s, c(0, 0, 1), c(1, 0, 1), c(1, 1, 1), c(0, 1, 1));  // z = a
    quad(s, c(0, 0, 0), c(1, 0, 0), c(1, 0, 1), c(0, 0, 1));  // y = 0
    quad(s, c(0, 1, 0), c(0, 1, 1), c(1, 1, 1), c(1, 1, 0));  // y = a
    quad(s, c(0, 0, 0), c(0, 0, 1), c(0, 1, 1), c(0, 1, 0));  // x = 0
    quad(s, c(1, 0, 0), c(1, 1, 0), c(1, 1, 1), c(1, 0, 1));  // x = a
    return s;
}

// The n-gon prism inscribed in the cylinder of radius R about the z axis, 0 <= z <= L: vertex
// (i, j) at angle 2 pi j / n on ring z = L i / m (m >= 1 segments), each side quad split along
// the same diagonal; with caps, each a fan from the axis.
Soup prism(double R, double L, int n, int m, bool caps) {
    const auto v = [&](int i, int j) {
        const double t = 2.0 * pi * (j % n) / n;
        return P{R * std::cos(t), R * std::sin(t), i == m ? L : L * i / m};
    };
    Soup s;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < n; ++j) quad(s, v(i, j), v(i, j + 1), v(i + 1, j + 1), v(i + 1, j));
    if (caps)
        for (int j = 0; j < n; ++j) {
            s.push_back({P{0, 0, 0}, v(0, j + 1), v(0, j)});
            s.push_back({P{0, 0, L}, v(m, j), v(m, j + 1)});
        }
    return s;
}

Soup to_float(Soup s) {
    for (Tri& t : s)
        for (P& p : t)
            for (double& c : p) c = static_cast<double>(static_cast<float>(c));
    return s;
}

P winding_normal(const Tri& t) {
    const Eigen::Vector3d a(t[0].data()), b(t[1].data()), c(t[2].data());
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    return {n.x(), n.y(), n.z()};
}

// ---- files ----------------------------------------------------------------------------------

enum class Normals { winding, zero, reversed };

P stated(const Tri& t, Normals normals) {
    P n = normals == Normals::zero ? P{0, 0, 0} : winding_normal(t);
    if (normals == Normals::reversed)
        for (double& c : n) c = -c + 0.0;  // -0 written as 0
    return n;
}

// ASCII STL with 17 digits (a double reads back exactly): facet k (from 0) begins at line
// 2 + 7 k, its vertices on lines 4 + 7 k to 6 + 7 k, endloop at 7 + 7 k, endfacet at 8 + 7 k.
std::string ascii_stl(const Soup& s, Normals normals = Normals::winding) {
    const auto num = [](double x) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", x);
        return std::string(buf);
    };
    const auto triple = [&](const P& p) { return num(p[0]) + " " + num(p[1]) + " " + num(p[2]); };
    std::string out = "solid part\n";
    for (const Tri& t : s) {
        out += "  facet normal " + triple(stated(t, normals)) + "\n    outer loop\n";
        for (const P& p : t) out += "      vertex " + triple(p) + "\n";
        out += "    endloop\n  endfacet\n";
    }
    return out + "endsolid part\n";
}

void put_u32(std::string& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}
void put_float(std::string& out, double v) { put_u32(out, std::bit_cast<std::uint32_t>(static_cast<float>(v))); }

// Binary STL: `header` padded to 80 bytes, facet k at byte 84 + 50 k.
std::string binary_stl(const Soup& s, Normals normals = Normals::winding,
                       const std::string& header = "binary part") {
    std::string out = header;
    out.resize(80, ' ');
    put_u32(out, static_cast<std::uint32_t>(s.size()));
    for (const Tri& t : s) {
        for (double c : stated(t, normals)) put_float(out, c);
        for (const P& p : t)
            for (double c : p) put_float(out, c);
        out += std::string(2, '\0');
    }
    return out;
}

std::filesystem::path write(const std::string& stem, const std::string& bytes) {
    const std::filesystem::path file = wearsim_test::temp_path(stem);
    std::ofstream(file, std::ios::binary) << bytes;
    return file;
}

wearsim::StlFile read(const std::string& stem, const std::string& bytes, double scale = 1.0) {
    const std::filesystem::path file = write(stem, bytes);
    wearsim::StlFile m = wearsim::read_stl(file, scale);
    std::filesystem::remove(file);
    return m;
}

// The message of the InputError that reading `bytes` as a file throws; it must name the key
// surface.mesh and the file.
std::string error_of(const std::string& bytes, double scale = 1.0) {
    const std::filesystem::path file = write("bad.stl", bytes);
    std::string what;
    try {
        wearsim::read_stl(file, scale);
        ADD_FAILURE() << "no InputError";
    } catch (const wearsim::InputError& e) {
        EXPECT_EQ(e.key(), "surface.mesh");
        what = e.what();
        EXPECT_NE(what.find("surface.mesh = \"" + file.string() + "\""), std::string::npos) << what;
    }
    std::filesystem::remove(file);
    return what;
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

// ---- reading --------------------------------------------------------------------------------

// A closed mesh of so many vertices and facets, its volume and area exact to 1e-12.
void expect_closed(const TriangleMesh& m, std::size_t vertices, std::size_t facets, double volume,
                   double area) {
    EXPECT_EQ(m.vertices.size(), vertices);
    EXPECT_EQ(m.facets.size(), facets);
    EXPECT_TRUE(m.closed);
    EXPECT_EQ(m.boundary_edges, 0u);
    EXPECT_NEAR(wearsim::enclosed_volume(m), volume, 1e-12 * volume);
    EXPECT_NEAR(wearsim::mesh_area(m), area, 1e-12 * area);
}

TEST(Stl, ClosedMeshesAreWeldedAndTheirVolumesExact) {
    const wearsim::StlFile t = read("tetra.stl", ascii_stl(tetrahedron(3.0, {1.5, -2.0, 0.25})));
    EXPECT_FALSE(t.binary);
    EXPECT_EQ(t.name, "part");
    expect_closed(t.mesh, 4, 4, 4.5, 9.0 * (1.5 + std::sqrt(3.0) / 2.0));

    const wearsim::StlFile c = read("cube.stl", binary_stl(cube(2.0, {3.0, -1.0, 0.5})));
    EXPECT_TRUE(c.binary);
    EXPECT_EQ(c.name, "binary part");
    expect_closed(c.mesh, 8, 12, 8.0, 24.0);
    // The first facet's corners are vertices 0, 1, 2 (numbered in order of first appearance).
    EXPECT_EQ(c.mesh.facets[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
    EXPECT_EQ(c.mesh.vertices[1], Eigen::Vector3d(3.0, 1.0, 0.5));
}

TEST(Stl, ScaleIsMetresPerFileUnit) {
    const wearsim::StlFile c = read("cube_mm.stl", ascii_stl(cube(2.0, {0, 0, 0})), 1e-3);
    EXPECT_NEAR(wearsim::enclosed_volume(c.mesh), 8e-9, 8e-9 * 1e-12);
    EXPECT_EQ(c.mesh.vertices[1], Eigen::Vector3d(0.0, 2e-3, 0.0));
}

TEST(Stl, AnInsideOutMeshHasANegativeVolume) {
    Soup s = cube(2.0, {0, 0, 0});
    for (Tri& t : s) std::swap(t[1], t[2]);
    EXPECT_NEAR(wearsim::enclosed_volume(read("inverted.stl", ascii_stl(s)).mesh), -8.0, 8e-12);
}

TEST(Stl, AsciiAndBinaryGiveTheSameMesh) {
    // Float coordinates, so that the binary file holds them exactly; 17 digits in the ASCII one.
    const Soup s = to_float(prism(0.7, 1.3, 24, 3, true));
    const TriangleMesh a = read("a.stl", ascii_stl(s)).mesh;
    const TriangleMesh b = read("b.stl", binary_stl(s)).mesh;
    EXPECT_EQ(a.vertices, b.vertices);
    EXPECT_EQ(a.facets, b.facets);
    EXPECT_EQ(a.closed, b.closed);
    EXPECT_TRUE(a.closed);
    EXPECT_EQ(a.vertices.size(), 24u * 4u + 2u);
    // A binary file whose header begins with "solid" (as many exporters write) is binary still.
    const wearsim::StlFile c = read("c.stl", binary_stl(s, Normals::zero, "solid exported"));
    EXPECT_TRUE(c.binary);
    EXPECT_EQ(c.mesh.vertices, a.vertices);
}

TEST(Stl, OnlyExactlyEqualCoordinatesAreWelded) {
    Soup s = cube(1.0, {0, 0, 0});
    // -0 is +0 (written as -0 in every other facet); a coordinate one ulp off is another vertex,
    // which opens a crack of 4 edges.
    for (std::size_t k = 0; k < s.size(); k += 2)
        for (P& p : s[k])
            if (p[0] == 0.0) p[0] = -0.0;
    const std::string signed_zero = ascii_stl(s);
    ASSERT_NE(signed_zero.find("vertex -0 "), std::string::npos);
    const TriangleMesh welded = read("signed_zero.stl", signed_zero).mesh;
    EXPECT_EQ(welded.vertices.size(), 8u);
    EXPECT_TRUE(welded.closed);
    ASSERT_EQ(s[0][2], (P{1, 1, 0}));
    s[0][2][0] = std::nextafter(1.0, 2.0);
    const TriangleMesh m = read("crack.stl", ascii_stl(s)).mesh;
    EXPECT_EQ(m.vertices.size(), 9u);
    EXPECT_FALSE(m.closed);
    EXPECT_EQ(m.boundary_edges, 4u);
}

TEST(Stl, AnOpenPatchIsAllowed) {
    const TriangleMesh m = read("tube.stl", ascii_stl(prism(1.0, 1.0, 8, 2, false), Normals::zero)).mesh;
    EXPECT_FALSE(m.closed);
    EXPECT_EQ(m.boundary_edges, 16u);  // the two rims
    EXPECT_EQ(m.facets.size(), 32u);
}

TEST(Stl, KeywordsInAnyCaseAndSeveralSolids) {
    const Soup s = tetrahedron(1.0, {0, 0, 0});
    std::string text = ascii_stl({s[0], s[1]}) + ascii_stl({s[2], s[3]});
    for (const char* word : {"facet normal", "outer loop", "endloop"})
        for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + 1))
            for (std::size_t i = at; i < at + 4; ++i) text[i] = static_cast<char>(std::toupper(text[i]));
    const TriangleMesh m = read("two_solids.stl", text).mesh;
    EXPECT_TRUE(m.closed);
    EXPECT_NEAR(wearsim::enclosed_volume(m), 1.0 / 6.0, 1e-15);
}

// ---- malformed files ------------------------------------------------------------------------

TEST(Stl, MissingFilesAndWrongFormats) {
    const std::filesystem::path none = wearsim_test::temp_path("none.stl");
    try {
        wearsim::read_stl(none);
        ADD_FAILURE() << "no InputError";
    } catch (const wearsim::InputError& e) {
        EXPECT_EQ(e.key(), "surface.mesh");
        EXPECT_HAS(std::string(e.what()), none.string());
        EXPECT_HAS(std::string(e.what()), "no such file");
    }
    EXPECT_HAS(error_of(""), "empty");
    EXPECT_HAS(error_of("hello, world\n"), "neither ASCII STL (text beginning with \"solid\") nor binary");
    EXPECT_HAS(error_of(std::string("solid\0 binary", 13)), "neither ASCII STL");
    EXPECT_HAS(error_of(std::string(200, 'x')), "its facet count 2021161080 (bytes 80 to 83)");
    const std::filesystem::path dir = wearsim_test::temp_path("dir.stl");
    std::filesystem::create_directory(dir);
    try {
        wearsim::read_stl(dir);
        ADD_FAILURE() << "no InputError";
    } catch (const wearsim::InputError& e) {
        EXPECT_HAS(std::string(e.what()), "it is a directory");
    }
    std::filesystem::remove(dir);
    EXPECT_HAS(error_of(ascii_stl(cube(1, {0, 0, 0})), 0.0), "scale");
    EXPECT_HAS(error_of(ascii_stl(cube(1, {0, 0, 0})), std::nan("")), "scale");
    EXPECT_HAS(error_of(ascii_stl(cube(1, {0, 0, 0})), 1e51), "must be from 1e-50 to 1e50, not 1e+51");
    EXPECT_NO_THROW(read("scaled.stl", ascii_stl(cube(1, {0, 0, 0})), 1e-50));
}

TEST(Stl, TruncatedFiles) {
    const Soup s = cube(1.0, {0, 0, 0});
    const std::string bin = binary_stl(s);
    const std::string cut = error_of(bin.substr(0, bin.size() - 10));
    EXPECT_HAS(cut, "truncated");
    EXPECT_HAS(cut, "84 + 50 x 12 = 684 bytes, but it has 674");
    // A header "solid ..." does not make a cut binary file ASCII.
    const std::string solid = binary_stl(s, Normals::winding, "solid cube");
    EXPECT_HAS(error_of(solid.substr(0, solid.size() - 50)), "truncated");
    EXPECT_HAS(error_of(bin.substr(0, 60)), "too few for binary STL");

    const std::string text = ascii_stl(s);
    // Cut before the first endloop (line 7), the first endfacet (line 8), the endsolid (line 86).
    const auto before = [&](const std::string& word) { return text.substr(0, text.find(word)); };
    const std::string no_endloop = error_of(before("endloop"));
    EXPECT_HAS(no_endloop, "line 7: the file ends inside the facet of line 2, before \"endloop\"");
    EXPECT_HAS(no_endloop, "truncated");
    EXPECT_HAS(error_of(before("endfacet")), "line 8: the file ends inside the facet of line 2, before \"endfacet\"");
    EXPECT_HAS(error_of(before("endsolid")), "line 86: the file ends before \"endsolid\"");
    EXPECT_HAS(error_of(before("endsolid") + "endsolid part\n" + "facet"),
               "line 87: expected \"solid\" or the end of the file after \"endsolid\", found \"facet\"");
}

// `text` with the `nth` (from 0) occurrence of `word` replaced by `by`.
std::string replace(std::string text, const std::string& word, const std::string& by, int nth = 0) {
    std::size_t at = text.find(word);
    for (int k = 0; k < nth; ++k) at = text.find(word, at + 1);
    EXPECT_NE(at, std::string::npos);
    return text.replace(at, word.size(), by);
}

TEST(Stl, WordsThatAreNotNumbersOrKeywords) {
    const Soup s = cube(1.0, {0, 0, 0});
    const std::string text = ascii_stl(s);
    // Facet 2 (from 1) begins at line 9; its first vertex is on line 11.
    EXPECT_HAS(error_of(replace(text, "vertex 0 0 0", "vertex 0 0x1 0", 1)),
               "line 11: \"0x1\" is not a number (a vertex coordinate)");
    EXPECT_HAS(error_of(replace(text, "vertex 0 0 0", "vertex 0 zero 0")),
               "line 4: \"zero\" is not a number");
    EXPECT_HAS(error_of(replace(text, "facet normal 0 0 -1", "facet normal 0 0 -1.0.0")),
               "line 2: \"-1.0.0\" is not a number (a normal component)");
    EXPECT_HAS(error_of(replace(text, "outer loop", "outer lop", 2)), "line 17: expected \"loop\", found \"lop\"");
    EXPECT_HAS(error_of(replace(text, "endloop", "vertex 1 1 1\n    endloop")),
               "line 7: expected \"endloop\", found \"vertex\" (a facet has three vertices)");
    EXPECT_HAS(error_of(replace(text, "endfacet", "facet")), "line 8: expected \"endfacet\", found \"facet\"");
    EXPECT_HAS(error_of(replace(text, "  facet normal", "  facet", 1)), "line 9: expected \"normal\"");
    EXPECT_HAS(error_of(replace(text, "endsolid", "endsolids")),
               "line 86: expected \"facet\" or \"endsolid\", found \"endsolids\"");
    // A leading + is a number.
    EXPECT_TRUE(read("plus.stl", replace(text, "vertex 0 0 0", "vertex +0 +0e0 0")).mesh.closed);
}

TEST(Stl, CoordinatesMustBeFinite) {
    const std::string text = ascii_stl(cube(1.0, {0, 0, 0}));
    EXPECT_HAS(error_of(replace(text, "vertex 0 0 0", "vertex 0 nan 0", 1)),
               "line 11: \"nan\" (a vertex coordinate) is not finite");
    EXPECT_HAS(error_of(replace(text, "vertex 0 0 0", "vertex -inf 0 0")), "line 4: \"-inf\" (a vertex");
    EXPECT_HAS(error_of(replace(text, "vertex 0 0 0", "vertex 1e999 0 0")), "line 4: \"1e999\" (a vertex coordinate) is not finite");
    EXPECT_HAS(error_of(replace(text, "facet normal 0 0 -1", "facet normal 0 0 inf")),
               "line 2: \"inf\" (a normal component) is not finite");

    Soup s = cube(1.0, {0, 0, 0});
    s[4][1][2] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_HAS(error_of(binary_stl(s)), "facet 5 (at byte 284): vertex 2 (1, 0, nan) has a coordinate that is not finite");
    s = cube(1.0, {0, 0, 0});
    s[2][0][0] = std::numeric_limits<double>::infinity();
    EXPECT_HAS(error_of(binary_stl(s)), "facet 3 (at byte 184): vertex 1 (inf, 0, 1)");
    // Finite but so large that areas and volumes would overflow.
    EXPECT_HAS(error_of(replace(text, "vertex 0 0 0", "vertex 0 0 -2e50")),
               "facet 1 (line 2): vertex 1 (0, 0, -2e+50) has a coordinate beyond 1e50 in magnitude");
    EXPECT_TRUE(read("large.stl", ascii_stl(cube(1e49, {0, 0, 0}))).mesh.closed);
    EXPECT_TRUE(read("small.stl", ascii_stl(cube(1e-49, {0, 0, 0}))).mesh.closed);
    EXPECT_HAS(error_of(ascii_stl(cube(1e-51, {0, 0, 0}))),
               "facet 1 (line 2): its edges are shorter than 1e-50");
}

TEST(Stl, DegenerateFacets) {
    Soup s = tetrahedron(1.0, {0, 0, 0});
    s.push_back({P{0, 0, 0}, P{0.5, 0, 0}, P{1, 0, 0}});
    const std::string zero = error_of(ascii_stl(s, Normals::zero));
    EXPECT_HAS(zero, "facet 5 (line 30): its area is zero");
    EXPECT_HAS(zero, "lie on one line");
    EXPECT_HAS(error_of(binary_stl(s, Normals::zero)), "facet 5 (at byte 284): its area is zero");

    s = tetrahedron(1.0, {0, 0, 0});
    s[1][2] = s[1][0];
    EXPECT_HAS(error_of(ascii_stl(s, Normals::zero)), "facet 2 (line 9): it has a repeated vertex (0, 0, 0)");
    EXPECT_HAS(error_of(binary_stl(s, Normals::zero)), "facet 2 (at byte 134): it has a repeated vertex");

    // The same corners twice: a sheet of no thickness, whose two sides cancel.
    const Tri t{P{0, 0, 0}, P{1, 0, 0}, P{0, 1, 0}};
    EXPECT_HAS(error_of(ascii_stl({t, {t[0], t[2], t[1]}})),
               "facet 2 (line 9): it has the same three corners as facet 1 (line 2)");
}

TEST(Stl, EdgesOfMoreThanTwoFacets) {
    // A fin: three facets on the edge (0,0,0) - (1,0,0).
    const P a{0, 0, 0}, b{1, 0, 0};
    const Soup s{{a, b, P{0, 1, 0}}, {b, a, P{0, -1, 0}}, {a, b, P{0, 0, 1}}};
    const std::string fin = error_of(ascii_stl(s));
    EXPECT_HAS(fin, "facet 3 (line 16) is the third facet on the edge (0, 0, 0) - (1, 0, 0)");
    EXPECT_HAS(fin, "with facet 1 (line 2) and facet 2 (line 9)");
    EXPECT_HAS(fin, "not a manifold");
    EXPECT_HAS(error_of(binary_stl(s)), "facet 3 (at byte 184) is the third facet");
}

TEST(Stl, InconsistentWinding) {
    Soup s = cube(1.0, {0, 0, 0});
    // Facet 8 turned over: its first edge, (0, 1, 0) to (1, 1, 0), now runs as facet 1's does.
    std::swap(s[7][1], s[7][2]);
    const std::string flip = error_of(ascii_stl(s, Normals::zero));
    EXPECT_HAS(flip, "facet 8 (line 51) traverses its edge (0, 1, 0) - (1, 1, 0) in the same "
                     "direction as facet 1 (line 2): their windings disagree");
    EXPECT_HAS(error_of(binary_stl(s, Normals::zero)), "facet 8 (at byte 434) traverses its edge");
    // The stated normal, where not zero, must be on the winding's side.
    const std::string against = error_of(ascii_stl(cube(1.0, {0, 0, 0}), Normals::reversed));
    EXPECT_HAS(against, "facet 1 (line 2): its stated normal (0, 0, 1) points against the normal of its winding");
    EXPECT_HAS(error_of(binary_stl(cube(1.0, {0, 0, 0}), Normals::reversed)),
               "facet 1 (at byte 84): its stated normal (0, 0, 1) points against");
}

TEST(Stl, EmptyMeshes) {
    EXPECT_HAS(error_of("solid nothing\nendsolid nothing\n"), "it holds no facet");
    EXPECT_HAS(error_of(binary_stl({})), "its facet count (bytes 80 to 83) is 0: it holds no facet");
}

// ---- sites ----------------------------------------------------------------------------------

// The angle of v's projection on the xy plane from the radial direction of its vertex p.
double azimuth_error(const Eigen::Vector3d& v, const Eigen::Vector3d& p) {
    const Eigen::Vector2d r = p.head<2>().normalized(), w = v.head<2>().normalized();
    return std::atan2(r.x() * w.y() - r.y() * w.x(), r.dot(w));
}

TEST(MeshSites, AreasSumToTheMeshArea) {
    for (const Soup& s : {tetrahedron(3.0, {1, 2, 3}), cube(2.0, {-1, 0, 1}), prism(0.7, 1.3, 24, 3, true),
                          prism(0.7, 1.3, 17, 2, false)}) {
        const TriangleMesh m = read("mesh.stl", ascii_stl(s)).mesh;
        const double area = wearsim::mesh_area(m);
        double bary = 0, voronoi = 0;
        for (double a : wearsim::vertex_areas_barycentric(m)) bary += a;
        for (double a : wearsim::vertex_areas_mixed_voronoi(m)) voronoi += a;
        EXPECT_NEAR(bary, area, 1e-12 * area);
        EXPECT_NEAR(voronoi, area, 1e-12 * area);
    }
}

TEST(MeshSites, PrismNormalsAreadialWithinTheFacetError) {
    // Side facets of the n-gon have normals at the mid-angles, pi/n either side of a vertex, so
    // every vertex normal's azimuth is within pi/n of radial. Inside the rings each side weighs
    // 1.5 quads (the diagonals alternate around a vertex): exactly radial. On a rim the vertex
    // is a corner of both triangles of one quad and one of the other's: weights 1 and 1/2, off
    // by atan(tan(pi/n) / 3), towards the heavier quad. Angle weights are 90 deg either side
    // everywhere: radial on the rims too. The caps add only an axial part.
    const double R = 0.7, L = 1.3;
    const int n = 24, m = 3;
    for (const bool caps : {false, true}) {
        const TriangleMesh mesh = read("prism.stl", ascii_stl(prism(R, L, n, m, caps))).mesh;
        const wearsim::MeshSites sites = wearsim::vertex_sites(mesh);
        const auto angle = wearsim::vertex_normals_angle_weighted(mesh);
        const double rim = std::atan(std::tan(pi / n) / 3.0);
        const auto voronoi = wearsim::vertex_areas_mixed_voronoi(mesh);
        int interior = 0, rims = 0;
        for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
            const Eigen::Vector3d& p = mesh.vertices[v];
            const Eigen::Vector3d& nv = sites.normal[v];
            EXPECT_NEAR(nv.norm(), 1.0, 1e-15);
            if (p.head<2>().norm() < 0.5 * R) {  // a cap's centre
                EXPECT_NEAR(nv.z(), p.z() == 0.0 ? -1.0 : 1.0, 1e-15);
                continue;
            }
            const bool on_rim = p.z() == 0.0 || p.z() == L;
            const double err = azimuth_error(nv, p);
            EXPECT_LE(std::abs(err), pi / n);
            EXPECT_NEAR(azimuth_error(angle[v], p), 0.0, 1e-12);
            if (on_rim) {
                ++rims;
                EXPECT_NEAR(err, p.z() == 0.0 ? rim : -rim, 1e-12) << v;
                if (!caps) EXPECT_NEAR(nv.z(), 0.0, 1e-15);
            } else {
                ++interior;
                EXPECT_NEAR(err, 0.0, 1e-12) << v;
                EXPECT_NEAR(nv.z(), 0.0, 1e-15);
                // The barycentric and the mixed-Voronoi area are the quad's, chord x height.
                const double quad = 2.0 * R * std::sin(pi / n) * L / m;
                EXPECT_NEAR(sites.area[v], quad, 1e-12 * quad);
                EXPECT_NEAR(voronoi[v], quad, 1e-12 * quad);
            }
        }
        EXPECT_EQ(interior, n * (m - 1));
        EXPECT_EQ(rims, 2 * n);
    }
}

TEST(MeshSites, PrismVolumeHasThePolygonError) {
    const double R = 0.7, L = 1.3;
    for (const int n : {6, 24, 96}) {
        const TriangleMesh m = read("prism.stl", binary_stl(prism(R, L, n, 2, true))).mesh;
        // Float coordinates of the binary file: relative to the exact polygon's 1e-6.
        const double polygon = 0.5 * n * R * R * std::sin(2.0 * pi / n) * L;
        EXPECT_NEAR(wearsim::enclosed_volume(m), polygon, 1e-6 * polygon);
        const TriangleMesh exact = read("prism.stl", ascii_stl(prism(R, L, n, 2, true))).mesh;
        EXPECT_NEAR(wearsim::enclosed_volume(exact) / (pi * R * R * L), std::sin(2.0 * pi / n) * n / (2.0 * pi),
                    1e-12);
        const double area = 2.0 * n * R * std::sin(pi / n) * L + n * R * R * std::sin(2.0 * pi / n);
        EXPECT_NEAR(wearsim::mesh_area(exact), area, 1e-12 * area);
    }
}

TEST(MeshSites, AreaWeightedNormalIsTheVolumeGradient) {
    // Moving vertex v by delta along its area-weighted normal changes the enclosed volume by
    // delta |sum_f A_f| / 3 (exactly: the volume is linear in each vertex), which is the
    // barycentric area times cos(pi/n) inside an n-gon prism's rings.
    const double R = 0.7, L = 1.3;
    const int n = 24;
    TriangleMesh m = read("prism.stl", ascii_stl(prism(R, L, n, 3, true))).mesh;
    // Jitter the radii so that no symmetry helps (the mesh stays closed and consistent).
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
        if (m.vertices[v].head<2>().norm() > 0.5 * R)
            m.vertices[v].head<2>() *= 1.0 + 0.1 * std::sin(7.3 * static_cast<double>(v) + 1.1);
    const auto normals = wearsim::vertex_normals_area_weighted(m);
    const auto areas = wearsim::facet_area_vectors(m);
    const double v0 = wearsim::enclosed_volume(m);
    const double delta = 1e-3 * R;
    for (std::size_t v = 0; v < m.vertices.size(); v += 7) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (std::size_t k = 0; k < m.facets.size(); ++k)
            for (const std::uint32_t c : m.facets[k])
                if (c == v) sum += areas[k];
        TriangleMesh moved = m;
        moved.vertices[v] += delta * normals[v];
        const double dv = wearsim::enclosed_volume(moved) - v0;
        EXPECT_NEAR(dv / delta, sum.norm() / 3.0, 1e-9 * sum.norm()) << v;
    }
    const TriangleMesh regular = read("prism.stl", ascii_stl(prism(R, L, n, 3, true))).mesh;
    const auto bary = wearsim::vertex_areas_barycentric(regular);
    const auto reg_areas = wearsim::facet_area_vectors(regular);
    // Vertices are numbered as the facets reach them: rings 0 and 1 first, so this is on ring 2.
    const std::uint32_t inside = 2 * n + 5;
    ASSERT_GT(regular.vertices[inside].z(), 0.0);
    ASSERT_LT(regular.vertices[inside].z(), L);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < regular.facets.size(); ++k)
        for (const std::uint32_t c : regular.facets[k])
            if (c == inside) sum += reg_areas[k];
    EXPECT_NEAR(sum.norm() / 3.0, bary[inside] * std::cos(pi / n), 1e-12 * bary[inside]);
}

TEST(MeshSites, MixedVoronoiAreasOfOneTriangle) {
    TriangleMesh m;
    // Acute, scalene: the Voronoi regions, quadrilaterals of a corner, the midpoints of its
    // edges and the circumcentre.
    m.vertices = {{0, 0, 0}, {4, 0, 0}, {1.5, 3, 0}};
    m.facets = {{0, 1, 2}};
    const auto voronoi = wearsim::vertex_areas_mixed_voronoi(m);
    const Eigen::Vector3d a = m.vertices[0], b = m.vertices[1], c = m.vertices[2];
    // Circumcentre: x = 2 (the perpendicular bisector of a b), equidistant from a and c.
    const double y = (1.5 * 1.5 + 9.0 - 4.0 * 1.5) / 6.0;
    const Eigen::Vector3d o(2, y, 0);
    const auto quad_area = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
        const Eigen::Vector3d mq = 0.5 * (p + q), mr = 0.5 * (p + r);
        return 0.5 * ((mq - p).cross(o - p).norm() + (o - p).cross(mr - p).norm());
    };
    EXPECT_NEAR(voronoi[0], quad_area(a, b, c), 1e-14);
    EXPECT_NEAR(voronoi[1], quad_area(b, c, a), 1e-14);
    EXPECT_NEAR(voronoi[2], quad_area(c, a, b), 1e-14);
    // Obtuse at vertex 2: half there, a quarter at the others.
    m.vertices = {{0, 0, 0}, {4, 0, 0}, {1.5, 0.5, 0}};
    const auto obtuse = wearsim::vertex_areas_mixed_voronoi(m);
    EXPECT_DOUBLE_EQ(obtuse[2], 0.5);
    EXPECT_DOUBLE_EQ(obtuse[0], 0.25);
    EXPECT_DOUBLE_EQ(obtuse[1], 0.25);
}

TEST(MeshSites, NormalsThatCancelAreRefused) {
    // Two facets back to back on the same corners (the reader refuses such a file; a mesh built
    // otherwise is checked here).
    TriangleMesh m;
    m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.facets = {{0, 1, 2}, {0, 2, 1}};
    for (const auto& rule : {wearsim::vertex_normals_area_weighted, wearsim::vertex_normals_angle_weighted}) {
        try {
            rule(m);
            ADD_FAILURE() << "no InputError";
        } catch (const wearsim::InputError& e) {
            EXPECT_EQ(e.key(), "surface.mesh_sites");
            EXPECT_HAS(std::string(e.what()), "vertex 1 (0, 0, 0)");
        }
    }
}

TEST(MeshSites, VertexSitesMustBeAboutTheSpacingApart) {
    // A cube of side a, two facets per face: 12 edges of a and 6 diagonals of a sqrt(2), so the
    // median edge is a; surface.spacing within a factor 2 of it passes, beyond it is refused.
    const TriangleMesh m = read("cube_edges", ascii_stl(cube(1e-3, {0, 0, 0}))).mesh;
    EXPECT_DOUBLE_EQ(wearsim::median_edge_length(m), 1e-3);
    for (const double d : {0.5e-3, 1e-3, 2e-3})
        EXPECT_NO_THROW(wearsim::check_vertex_spacing(m, d, "cube.stl")) << d;
    for (const double d : {0.49e-3, 2.05e-3}) {
        try {
            wearsim::check_vertex_spacing(m, d, "cube.stl");
            ADD_FAILURE() << "no InputError at " << d;
        } catch (const wearsim::InputError& e) {
            EXPECT_EQ(e.key(), "surface.spacing");
            EXPECT_HAS(std::string(e.what()), "the median edge of \"cube.stl\" is 0.001 m");
        }
    }
}

}  // namespace
