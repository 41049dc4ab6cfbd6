// A mesh target's sites and their cell grid (lattice/mesh_target.hpp).
#include "lattice/mesh_target.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "util/text.hpp"
#include "wearsim/error.hpp"

namespace wearsim::detail {

std::int32_t MeshTarget::max_within(double distance) const {
    if (!(std::isfinite(distance) && distance > 0.0)) return size();
    // a ball of radius r meets at most floor(2 r / cell) + 2 cells along each axis
    const double per_axis = std::floor(2.0 * distance / cell) + 2.0;
    const double bound = per_axis * per_axis * per_axis * static_cast<double>(max_per_cell);
    return bound < static_cast<double>(size()) ? static_cast<std::int32_t>(bound) : size();
}

MeshTarget make_mesh_target(MeshSites sites, double cell_hint) {
    MeshTarget t;
    t.sites = std::move(sites);
    const std::vector<Eigen::Vector3d>& x = t.sites.position;
    if (x.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw RunError("the mesh has more than 2^31 sites");
    Eigen::Vector3d lo = x.empty() ? Eigen::Vector3d::Zero() : x.front(), hi = lo;
    for (const Eigen::Vector3d& p : x) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d extent = hi - lo;
    // cells of about the hint, but no more than 8 per site (+ 64): widened until they fit
    double cell = std::isfinite(cell_hint) && cell_hint > 0.0 ? cell_hint : extent.maxCoeff();
    if (!(cell > 0.0)) cell = 1.0;  // (a single point)
    const double most = 8.0 * static_cast<double>(x.size()) + 64.0;
    const auto count = [&](double c) {
        double n = 1.0;
        for (int a = 0; a < 3; ++a) n *= std::floor(extent[a] / c) + 1.0;
        return n;
    };
    while (count(cell) > most) cell *= 1.25;
    t.cell = cell;
    t.origin = lo;
    for (int a = 0; a < 3; ++a) t.dims[a] = static_cast<std::int64_t>(std::floor(extent[a] / cell)) + 1;
    const auto cells = static_cast<std::size_t>(t.dims[0] * t.dims[1] * t.dims[2]);
    const auto cell_of = [&](const Eigen::Vector3d& p) {
        std::int64_t ijk[3];
        for (int a = 0; a < 3; ++a)
            ijk[a] = std::clamp(static_cast<std::int64_t>(std::floor((p[a] - lo[a]) / cell)),
                                std::int64_t{0}, t.dims[a] - 1);
        return static_cast<std::size_t>((ijk[0] * t.dims[1] + ijk[1]) * t.dims[2] + ijk[2]);
    };
    // counting sort by cell: each cell's sites stay in site order
    t.cell_start.assign(cells + 1, 0);
    for (const Eigen::Vector3d& p : x) ++t.cell_start[cell_of(p) + 1];
    for (std::size_t c = 0; c < cells; ++c) {
        t.max_per_cell = std::max(t.max_per_cell, t.cell_start[c + 1]);
        t.cell_start[c + 1] += t.cell_start[c];
    }
    t.cell_sites.resize(x.size());
    std::vector<std::int32_t> fill(t.cell_start.begin(), t.cell_start.end() - 1);
    for (std::size_t i = 0; i < x.size(); ++i)
        t.cell_sites[static_cast<std::size_t>(fill[cell_of(x[i])]++)] = static_cast<std::int32_t>(i);
    return t;
}

MeshTarget make_mesh_target(TriangleMesh mesh, MeshSites sites, std::string file, std::string key,
                            double cell_hint) {
    MeshTarget t = make_mesh_target(std::move(sites), cell_hint);
    t.facets = mesh.facets.size();
    t.boundary_edges = mesh.boundary_edges;
    t.closed = mesh.closed;
    t.area = mesh_area(mesh);
    t.mesh = std::move(mesh);
    t.file = std::move(file);
    t.key = std::move(key);
    return t;
}

MeshTouch mesh_first_touch(const MeshTarget& target, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& u, double reach) {
    MeshTouch m;
    const auto take = [&](double t, const Eigen::Vector3d& n) {
        if (std::isfinite(t) && (!m.found() || t < m.t)) {
            m.t = t;
            m.normal = n;
        }
    };
    const std::vector<Eigen::Vector3d>& x = target.mesh.vertices;
    const double r2 = reach * reach;
    for (const auto& f : target.mesh.facets) {
        const Eigen::Vector3d &p0 = x[f[0]], &p1 = x[f[1]], &p2 = x[f[2]];
        const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0).normalized();
        // the facet: where the line enters the slab |(y - p0) . n| <= reach over the triangle
        const double dn = u.dot(n), h0 = (a - p0).dot(n);
        if (dn != 0.0) {
            const double t = dn < 0.0 ? (reach - h0) / dn : (-reach - h0) / dn;
            const Eigen::Vector3d y = a + t * u;
            const Eigen::Vector3d q = y - (y - p0).dot(n) * n;
            const auto side = [&](const Eigen::Vector3d& s, const Eigen::Vector3d& e) {
                return (e - s).cross(q - s).dot(n) >= 0.0;
            };
            if (side(p0, p1) && side(p1, p2) && side(p2, p0)) take(t, dn < 0.0 ? n : Eigen::Vector3d(-n));
        }
        // its edges: the line against the cylinder of radius reach about each, within the edge
        for (int k = 0; k < 3; ++k) {
            const Eigen::Vector3d& s = x[f[k]];
            const Eigen::Vector3d e = x[f[(k + 1) % 3]] - s;
            const double L2 = e.dot(e);
            const Eigen::Vector3d w0 = a - s;
            const Eigen::Vector3d P = w0 - (w0.dot(e) / L2) * e, Q = u - (u.dot(e) / L2) * e;
            const double A = Q.dot(Q), B = P.dot(Q), C = P.dot(P) - r2;
            const double disc = B * B - A * C;
            if (!(A > 0.0) || !(disc >= 0.0)) continue;
            const double t = (-B - std::sqrt(disc)) / A;
            const double along = (w0 + t * u).dot(e) / L2;
            if (along >= 0.0 && along <= 1.0) take(t, (P + t * Q).normalized());
        }
    }
    // the vertices: the line against the ball of radius reach about each
    const double A = u.dot(u);
    for (const Eigen::Vector3d& v : x) {
        const Eigen::Vector3d d = a - v;
        const double B = d.dot(u), C = d.dot(d) - r2;
        const double disc = B * B - A * C;
        if (!(disc >= 0.0)) continue;
        const double t = (-B - std::sqrt(disc)) / A;
        take(t, (d + t * u).normalized());
    }
    return m;
}

namespace {
// (appended, not "[" + ...: GCC 12 warns (-Wrestrict) falsely on that, as io/stl.cpp notes)
std::string aim_text(const Eigen::Vector3d& a) {
    const auto m = [](double v) { return shortest_number(v) += " m"; };
    std::string aim = "[";
    ((aim += m(a.x())) += ", ") += m(a.y()) += "]";
    return aim;
}
// An aim off a height map's rectangle: an InputError naming impact.aim.
void check_aim_on_map(const MeshTarget& target, const Eigen::Vector3d& a) {
    if (!target.rectangle) return;
    const auto& r = *target.rectangle;
    if (!(a.x() >= r[0] && a.x() <= r[1] && a.y() >= r[2] && a.y() <= r[3])) {
        const auto m = [](double v) { return shortest_number(v) += " m"; };
        std::string on = "an aim on the height map (";
        ((((on += target.key) += "), x in [") += m(r[0])) += ", ") += m(r[1]);
        ((((on += "], y in [") += m(r[2])) += ", ") += m(r[3])) += "]";
        throw InputError("impact.aim", aim_text(a), on);
    }
}
}  // namespace

MeshTouch aimed_first_touch(const MeshTarget& target, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& u, double reach) {
    check_aim_on_map(target, a);
    const MeshTouch touch = mesh_first_touch(target, a, u, reach);
    if (!touch.found())
        throw InputError("impact.aim", aim_text(a), "an aim whose line of flight reaches the mesh's sites (" + target.key + ")");
    return touch;
}

ClumpMeshTouch aimed_clump_first_touch(const MeshTarget& target, const ClumpBody& body, double rs,
                                       const Eigen::Vector3d& a, const Eigen::Vector3d& u) {
    check_aim_on_map(target, a);
    const auto on_mesh = [&](const Eigen::Vector3d& ak, const Eigen::Vector3d& uk, double rk) {
        return mesh_first_touch(target, ak, uk, rk).t;
    };
    const auto on_plane = [](const Eigen::Vector3d& ak, const Eigen::Vector3d& uk, double rk) {
        return (rk - ak.z()) / uk.z();  // (the facet test's (reach - h0) / dn with n = +z)
    };
    const ClumpTouch first = clump_first_touch(body, rs, a, u, on_mesh);
    if (!std::isfinite(first.t))
        throw InputError("impact.aim", aim_text(a), "an aim whose line of flight brings the clump "
                         "within reach of the mesh's sites (" + target.key + ")");
    ClumpMeshTouch c;
    c.k = first.k;
    c.touch = mesh_first_touch(target, a + body.orientation * body.centre[first.k], u,
                               body.radius[first.k] + rs);
    c.touch.t = first.t;
    c.t0 = clump_first_touch(body, rs, a, u, on_plane).t;
    return c;
}

}  // namespace wearsim::detail
