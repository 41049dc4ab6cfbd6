// A height map's facets and lattice sites (the rules: lattice/height_map.hpp, docs/shapes.md).
#include "lattice/height_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Geometry>

#include "lattice/surface.hpp"
#include "util/text.hpp"
#include "wearsim/error.hpp"
#include "wearsim/kernels/wear.hpp"

namespace wearsim {

namespace {

// The rows I whose x = I pitch is in [x0, x1], and in row I the sites J whose y is in [y0, y1]:
// first guesses by division, then moved until the lattice's own arithmetic (g.x, g.y) says the
// site is inside and its neighbour outside, so the test is the one the sites are made with.
struct Range {
    std::int64_t lo = 0, hi = -1;
    std::int64_t size() const { return hi >= lo ? hi - lo + 1 : 0; }
};
template <class At>
Range range_in(double lo, double hi, double step, double offset, At at) {
    // beyond 2^40 steps from the origin (far beyond any map a run could store) nothing is made
    constexpr double kFar = 1099511627776.0;
    const double l = std::ceil((lo - offset) / step), h = std::floor((hi - offset) / step);
    if (!(std::abs(l) < kFar && std::abs(h) < kFar)) return {};
    Range r{static_cast<std::int64_t>(l), static_cast<std::int64_t>(h)};
    while (at(r.lo) < lo) ++r.lo;
    while (at(r.lo - 1) >= lo) --r.lo;
    while (at(r.hi) > hi) --r.hi;
    while (at(r.hi + 1) <= hi) ++r.hi;
    return r;
}
Range rows_in(const HeightGrid& g, const LatticeGeometry& L) {
    return range_in(g.x.front(), g.x.back(), L.row_pitch, 0.0,
                    [&](std::int64_t I) { return L.x(I); });
}
Range sites_in(const HeightGrid& g, const LatticeGeometry& L, std::int64_t I) {
    return range_in(g.y.front(), g.y.back(), L.spacing, L.shift(I),
                    [&](std::int64_t J) { return L.y(I, J); });
}

// The cell of a coordinate: k with v[k] <= c < v[k + 1], the last cell closed.
std::size_t cell_of(const std::vector<double>& v, double c) {
    const auto k = static_cast<std::size_t>(std::upper_bound(v.begin(), v.end(), c) - v.begin());
    return std::clamp<std::size_t>(k, 1, v.size() - 1) - 1;
}

}  // namespace

TriangleMesh height_map_mesh(const HeightGrid& grid) {
    TriangleMesh m;
    const std::size_t nx = grid.x.size(), ny = grid.y.size();
    m.vertices.reserve(nx * ny);
    for (std::size_t i = 0; i < nx; ++i)
        for (std::size_t j = 0; j < ny; ++j)
            m.vertices.emplace_back(grid.x[i], grid.y[j], grid.height(i, j));
    m.facets.reserve(2 * (nx - 1) * (ny - 1));
    const auto node = [&](std::size_t i, std::size_t j) { return static_cast<std::uint32_t>(i * ny + j); };
    for (std::size_t i = 0; i + 1 < nx; ++i)
        for (std::size_t j = 0; j + 1 < ny; ++j) {
            m.facets.push_back({node(i, j), node(i + 1, j), node(i + 1, j + 1)});
            m.facets.push_back({node(i, j), node(i + 1, j + 1), node(i, j + 1)});
        }
    m.boundary_edges = 2 * (nx - 1) + 2 * (ny - 1);
    m.closed = false;
    return m;
}

std::size_t height_map_site_count(const HeightGrid& grid, const LatticeGeometry& lattice) {
    const Range rows = rows_in(grid, lattice);
    // rows alternate between two shifts: two rows give every row's count
    double n = 0;
    for (std::int64_t I = rows.lo; I <= rows.hi && I <= rows.lo + 1; ++I) {
        const std::int64_t same = (rows.hi - I) / 2 + 1;  // rows I, I + 2, ... up to hi
        n += static_cast<double>(same) * static_cast<double>(sites_in(grid, lattice, I).size());
    }
    return n < 1e18 ? static_cast<std::size_t>(n) : std::numeric_limits<std::size_t>::max();
}

void check_height_map_sites(const HeightGrid& grid, const LatticeGeometry& lattice,
                            const std::string& file) {
    const std::size_t n = height_map_site_count(grid, lattice);
    if (n >= 1 && n <= kMaxLatticeSites) return;
    const auto m = [](double v) { return detail::shortest_number(v) + " m"; };
    const std::string rectangle = "x in [" + m(grid.x.front()) + ", " + m(grid.x.back()) +
                                  "], y in [" + m(grid.y.front()) + ", " + m(grid.y.back()) + "]";
    throw InputError("surface.height_map", detail::quote(file),
                     n == 0 ? "a map whose rectangle (" + rectangle + ") holds a site of the "
                                  "lattice of spacing surface.spacing = " + m(lattice.spacing) +
                                  " (it holds none: the map is smaller than the spacing)"
                            : "a map whose rectangle (" + rectangle + ") holds at most 1e7 sites of "
                                  "the lattice of spacing surface.spacing = " + m(lattice.spacing) +
                                  " (it holds " + std::to_string(n) +
                                  ": a smaller map or a larger spacing)");
}

detail::MeshTarget::LatticeRows height_map_rows(const HeightGrid& grid, const LatticeGeometry& lattice) {
    detail::MeshTarget::LatticeRows out;
    const Range rows = rows_in(grid, lattice);
    out.row_lo = rows.lo;
    out.first.push_back(0);
    for (std::int64_t I = rows.lo; I <= rows.hi; ++I) {  // as height_map_sites makes them
        const Range js = sites_in(grid, lattice, I);
        out.column_lo.push_back(js.lo);
        out.first.push_back(out.first.back() + static_cast<std::int32_t>(js.size()));
    }
    return out;
}

MeshSites height_map_sites(const HeightGrid& grid, const LatticeGeometry& lattice,
                           const std::string& file) {
    check_height_map_sites(grid, lattice, file);
    MeshSites s;
    const double a_s = kernels::lattice_area_per_sphere(lattice.spacing);
    const Range rows = rows_in(grid, lattice);
    const std::size_t n = height_map_site_count(grid, lattice);
    s.position.reserve(n);
    s.normal.reserve(n);
    s.area.reserve(n);
    for (std::int64_t I = rows.lo; I <= rows.hi; ++I) {
        const double x = lattice.x(I);
        const std::size_t i = cell_of(grid.x, x);
        const double x0 = grid.x[i], x1 = grid.x[i + 1];
        const double u = (x - x0) / (x1 - x0);
        const Range js = sites_in(grid, lattice, I);
        for (std::int64_t J = js.lo; J <= js.hi; ++J) {
            const double y = lattice.y(I, J);
            const std::size_t j = cell_of(grid.y, y);
            const double y0 = grid.y[j], y1 = grid.y[j + 1];
            const double v = (y - y0) / (y1 - y0);
            const double z00 = grid.height(i, j), z10 = grid.height(i + 1, j),
                         z11 = grid.height(i + 1, j + 1), z01 = grid.height(i, j + 1);
            const Eigen::Vector3d p00(x0, y0, z00), p11(x1, y1, z11);
            const bool lower = u >= v;
            // the facet's corners in its winding (height_map_mesh), its normal as the first
            // touch computes it (mesh_first_touch: the cross product, normalised)
            const Eigen::Vector3d pb = lower ? Eigen::Vector3d(x1, y0, z10) : p11;
            const Eigen::Vector3d pc = lower ? p11 : Eigen::Vector3d(x0, y1, z01);
            const Eigen::Vector3d normal = (pb - p00).cross(pc - p00).normalized();
            const double z = lower ? z00 + u * (z10 - z00) + v * (z11 - z10)
                                   : z00 + u * (z11 - z01) + v * (z01 - z00);
            s.position.emplace_back(x, y, z);
            s.normal.push_back(normal);
            s.area.push_back(a_s / normal.z());
        }
    }
    return s;
}

detail::MeshTarget make_height_map_target(const HeightGrid& grid, const LatticeGeometry& lattice,
                                          const std::string& file, double cell_hint) {
    detail::MeshTarget t = detail::make_mesh_target(height_map_mesh(grid),
                                                    height_map_sites(grid, lattice, file), file,
                                                    "surface.height_map", cell_hint);
    t.rectangle = {grid.x.front(), grid.x.back(), grid.y.front(), grid.y.back()};
    t.lattice_rows = height_map_rows(grid, lattice);
    return t;
}

}  // namespace wearsim
