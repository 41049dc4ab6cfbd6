// Sites, normals, areas and the volume of a triangle mesh (the rules are in mesh_sites.hpp).
#include "lattice/mesh_sites.hpp"

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "util/text.hpp"
#include "wearsim/error.hpp"

namespace wearsim {
namespace {

// The sum vanishes (relative to the weights' sum): no normal at vertex v.
Eigen::Vector3d unit_or_fail(const Eigen::Vector3d& sum, double weights, const TriangleMesh& mesh,
                             std::size_t v) {
    const double norm = sum.norm();
    if (!(norm > 1e-12 * weights)) {
        const Eigen::Vector3d& p = mesh.vertices[v];
        throw InputError("surface.mesh_sites", detail::quote("vertices"),
                         "a mesh whose every vertex has a normal: the normals of the facets at "
                         "vertex " + std::to_string(v + 1) + " (" + detail::shortest_number(p.x()) +
                             ", " + detail::shortest_number(p.y()) + ", " +
                             detail::shortest_number(p.z()) +
                             ") cancel (a fin or a sheet of no thickness)");
    }
    return sum / norm;
}

const Eigen::Vector3d& corner(const TriangleMesh& mesh, const std::array<std::uint32_t, 3>& f,
                              std::size_t i) {
    return mesh.vertices[f[i % 3]];
}

}  // namespace

std::vector<Eigen::Vector3d> facet_area_vectors(const TriangleMesh& mesh) {
    std::vector<Eigen::Vector3d> out;
    out.reserve(mesh.facets.size());
    for (const auto& f : mesh.facets) {
        const Eigen::Vector3d& a = corner(mesh, f, 0);
        out.push_back(0.5 * (corner(mesh, f, 1) - a).cross(corner(mesh, f, 2) - a));
    }
    return out;
}

std::vector<Eigen::Vector3d> vertex_normals_area_weighted(const TriangleMesh& mesh) {
    std::vector<Eigen::Vector3d> sum(mesh.vertices.size(), Eigen::Vector3d::Zero());
    std::vector<double> weights(mesh.vertices.size(), 0.0);
    const std::vector<Eigen::Vector3d> area = facet_area_vectors(mesh);
    for (std::size_t k = 0; k < mesh.facets.size(); ++k)
        for (const std::uint32_t v : mesh.facets[k]) {
            sum[v] += area[k];
            weights[v] += area[k].norm();
        }
    for (std::size_t v = 0; v < sum.size(); ++v) sum[v] = unit_or_fail(sum[v], weights[v], mesh, v);
    return sum;
}

std::vector<Eigen::Vector3d> vertex_normals_angle_weighted(const TriangleMesh& mesh) {
    std::vector<Eigen::Vector3d> sum(mesh.vertices.size(), Eigen::Vector3d::Zero());
    std::vector<double> weights(mesh.vertices.size(), 0.0);
    for (const auto& f : mesh.facets) {
        const Eigen::Vector3d& a = corner(mesh, f, 0);
        const Eigen::Vector3d n = (corner(mesh, f, 1) - a).cross(corner(mesh, f, 2) - a).normalized();
        for (std::size_t i = 0; i < 3; ++i) {
            const Eigen::Vector3d e1 = corner(mesh, f, i + 1) - corner(mesh, f, i);
            const Eigen::Vector3d e2 = corner(mesh, f, i + 2) - corner(mesh, f, i);
            const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
            sum[f[i]] += angle * n;
            weights[f[i]] += angle;
        }
    }
    for (std::size_t v = 0; v < sum.size(); ++v) sum[v] = unit_or_fail(sum[v], weights[v], mesh, v);
    return sum;
}

std::vector<double> vertex_areas_barycentric(const TriangleMesh& mesh) {
    std::vector<double> out(mesh.vertices.size(), 0.0);
    const std::vector<Eigen::Vector3d> area = facet_area_vectors(mesh);
    for (std::size_t k = 0; k < mesh.facets.size(); ++k)
        for (const std::uint32_t v : mesh.facets[k]) out[v] += area[k].norm() / 3.0;
    return out;
}

std::vector<double> vertex_areas_mixed_voronoi(const TriangleMesh& mesh) {
    std::vector<double> out(mesh.vertices.size(), 0.0);
    for (const auto& f : mesh.facets) {
        // Per corner i: the edges to the next corners, and the cotangent of its angle.
        std::array<Eigen::Vector3d, 3> to_next, to_prev;
        std::array<double, 3> cot{}, dot{};
        for (std::size_t i = 0; i < 3; ++i) {
            to_next[i] = corner(mesh, f, i + 1) - corner(mesh, f, i);
            to_prev[i] = corner(mesh, f, i + 2) - corner(mesh, f, i);
            dot[i] = to_next[i].dot(to_prev[i]);
            cot[i] = dot[i] / to_next[i].cross(to_prev[i]).norm();
        }
        const double area = 0.5 * to_next[0].cross(to_prev[0]).norm();
        const bool obtuse = dot[0] < 0.0 || dot[1] < 0.0 || dot[2] < 0.0;
        for (std::size_t i = 0; i < 3; ++i) {
            if (obtuse) {
                out[f[i]] += dot[i] < 0.0 ? area / 2.0 : area / 4.0;
            } else {
                // The edge to the next corner faces the corner after it, and the other way.
                out[f[i]] += (to_next[i].squaredNorm() * cot[(i + 2) % 3] +
                              to_prev[i].squaredNorm() * cot[(i + 1) % 3]) /
                             8.0;
            }
        }
    }
    return out;
}

MeshSites vertex_sites(const TriangleMesh& mesh) {
    MeshSites s;
    s.position = mesh.vertices;
    s.normal = vertex_normals_area_weighted(mesh);
    s.area = vertex_areas_barycentric(mesh);
    return s;
}

double mesh_area(const TriangleMesh& mesh) {
    double sum = 0;
    for (const Eigen::Vector3d& a : facet_area_vectors(mesh)) sum += a.norm();
    return sum;
}

double enclosed_volume(const TriangleMesh& mesh) {
    if (mesh.vertices.empty()) return 0.0;
    Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
    for (const Eigen::Vector3d& p : mesh.vertices) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d o = 0.5 * (lo + hi);
    double six = 0;
    for (const auto& f : mesh.facets)
        six += (corner(mesh, f, 0) - o).dot((corner(mesh, f, 1) - o).cross(corner(mesh, f, 2) - o));
    return six / 6.0;
}

}  // namespace wearsim
