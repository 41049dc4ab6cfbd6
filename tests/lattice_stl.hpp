#pragma once
// ASCII STL meshes of the model's own lattices, for the tests of mesh targets (the C++ twin of
// tools/mesh_stl.py: the engine's site arithmetic in double precision, written with the
// shortest round-trip digits, so the same bits): a plate whose vertices are the flat lattice's
// sites, a patch of a cylinder whose vertices are the analytic cylinder's sites, and the
// lattice's rows through any site function, triangulated as the triangular lattice.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <utility>

#include "temp_path.hpp"

namespace wearsim_test {

using P = std::array<double, 3>;

inline std::string num(double v) {
    char b[32];
    const auto r = std::to_chars(b, b + sizeof b, v);
    return std::string(b, r.ptr);
}

// The triangular lattice's rows i0 .. i0 + rows - 1 and sites -(columns/2) .. of each, at
// site(I, J), as an ASCII STL, each facet wound counter-clockwise seen from outward(x).
inline std::string lattice_stl(const std::function<P(long, long)>& site,
                        const std::function<P(const P&)>& outward, long i0, long rows, long columns) {
    const long j0 = -(columns / 2), j1 = j0 + columns - 1, i1 = i0 + rows - 1;
    std::string s = "solid lattice\n";
    const auto facet = [&](std::array<std::array<long, 2>, 3> t) {
        std::array<P, 3> x;
        for (int k = 0; k < 3; ++k) x[k] = site(t[k][0], t[k][1]);
        P u, v;
        for (int k = 0; k < 3; ++k) u[k] = x[1][k] - x[0][k], v[k] = x[2][k] - x[0][k];
        const P n = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        const P o = outward(x[0]);
        if (n[0] * o[0] + n[1] * o[1] + n[2] * o[2] < 0.0) std::swap(x[1], x[2]);
        s += "facet normal 0 0 0\nouter loop\n";
        for (const P& p : x) s += "vertex " + num(p[0]) + " " + num(p[1]) + " " + num(p[2]) + "\n";
        s += "endloop\nendfacet\n";
    };
    for (long I = i0; I < i1; ++I)
        for (long J = j0; J < j1; ++J) {
            if (I % 2 == 0) {
                facet({{{I, J}, {I + 1, J}, {I, J + 1}}});
                facet({{{I, J + 1}, {I + 1, J}, {I + 1, J + 1}}});
            } else {
                facet({{{I, J}, {I + 1, J + 1}, {I, J + 1}}});
                facet({{{I, J}, {I + 1, J}, {I + 1, J + 1}}});
            }
        }
    return s + "endsolid lattice\n";
}

inline double site_y(long I, long J, double d) {
    return static_cast<double>(J) * d + (I % 2 != 0 ? d / 2.0 : 0.0);
}

// The flat lattice's sites (LatticeGeometry: x = I d sqrt(3)/2, y = J d + d/2 on odd rows).
inline std::string plate_stl(double d, long rows, long columns) {
    const double pitch = d * std::sqrt(3.0) / 2.0;
    return lattice_stl([&](long I, long J) { return P{static_cast<double>(I) * pitch, site_y(I, J, d), 0.0}; },
                       [](const P&) { return P{0.0, 0.0, 1.0}; }, -(rows / 2), rows, columns);
}

// The analytic cylinder's sites (CylinderLattice: N rows, row I at theta = 2 pi I / N; the axis
// along y at depth R), and an open patch of them, rows i0 .. i0 + rows - 1 about the crest.
struct Tube {
    double R, d;
    long N;
    double step;
    Tube(double radius, double spacing) : R(radius), d(spacing) {
        const double around = 2.0 * std::numbers::pi * R / (d * std::sqrt(3.0) / 2.0);
        N = std::max<long>(2, 2 * std::llround(around / 2.0));
        step = 2.0 * std::numbers::pi / static_cast<double>(N);
    }
    P site(long I, long J) const {
        const double t = static_cast<double>(I) * step, s = std::sin(t), c = std::cos(t);
        return {R * s, site_y(I, J, d), R * c - R};
    }
    std::string stl(long i0, long rows, long columns) const {
        return lattice_stl([&](long I, long J) { return site(I, J); },
                           [&](const P& x) { return P{x[0], 0.0, x[2] + R}; }, i0, rows, columns);
    }
};

// The text in a file of the test's own (temp_path.hpp).
inline std::filesystem::path write(const std::string& stem, const std::string& text) {
    const std::filesystem::path f = temp_path(stem);
    std::ofstream(f, std::ios::binary) << text;
    return f;
}

}  // namespace wearsim_test
