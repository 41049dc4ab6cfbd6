// A mesh target's sites (surface.shape = "mesh"; docs/shapes.md, "Impacts on a mesh"): the sites
// of surface.mesh_sites (the mesh's vertices, mesh_sites.hpp vertex_sites, or the flat's lattice
// laid over its facets, lattice_sites), stored up front since
// a mesh is not implicit, and a uniform cell grid over their undisturbed centres for the contact
// searches. Internal; a Surface's CurvedSites holds one (surface.hpp).
//
// Site order is the sites' index order: the vertices in the order the STL reader numbered them
// (first appearance in the file), or the lattice sites' (lattice_sites: panel by panel). Every search returns its sites in that order, whatever the
// grid's cells, so the results do not depend on the cell size; the reference loop (a search per
// step) and the fast loop (a search per list build, its slots sorted by site) add the same terms
// in the same order.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lattice/mesh_sites.hpp"
#include "model/clump.hpp"

namespace wearsim::detail {

struct MeshTarget {
    TriangleMesh mesh;  // the file's, checked (io/stl.hpp): its facets for the first touch
    MeshSites sites;    // in site order: the undisturbed centres (on the mesh), normals, areas
    std::string file;
    std::string key = "surface.mesh";  // the scene key that names the file (surface.height_map)
    // a height map's rectangle x0, x1, y0, y1 [m] (surface.shape = "height_map"): an aim must be
    // on it (aimed_first_touch)
    std::optional<std::array<double, 4>> rectangle;
    // A height map's sites by the flat lattice's rows (height_map.hpp height_map_rows): row
    // row_lo + r holds the sites (I, J), J = column_lo[r] .. column_lo[r] + (first[r + 1] -
    // first[r]) - 1, site first[r] the first. A mesh's sites are its vertices and have none: its
    // facets are their triangles, while a height map's triangles are the lattice's between its
    // sites (io/snapshot.cpp add_surface_mesh, for VTK). O(rows).
    struct LatticeRows {
        std::int64_t row_lo = 0;
        std::vector<std::int64_t> column_lo;
        std::vector<std::int32_t> first;  // one more than the rows
    };
    std::optional<LatticeRows> lattice_rows;
    std::size_t facets = 0, boundary_edges = 0;
    bool closed = false;
    double area = 0;  // the mesh's [m^2] (a mesh's vertex areas sum to it; a height map's lattice
                      // sites' to the lattice's discretisation)

    // The grid: cubes of side `cell` from `origin`, dims[0] x dims[1] x dims[2] of them, cell
    // (i, j, k) at index (i dims[1] + j) dims[2] + k; its sites are cell_sites[cell_start[c] ..
    // cell_start[c + 1]), in site order.
    double cell = 0;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    std::int64_t dims[3] = {1, 1, 1};
    std::vector<std::int32_t> cell_start, cell_sites;
    std::int32_t max_per_cell = 0;

    std::int32_t size() const { return static_cast<std::int32_t>(sites.position.size()); }

    // g(site) for every site in a cell that meets the cube of half side `distance` about q: a
    // superset of the sites whose undisturbed centre is within `distance` of q, cell by cell
    // (not in site order: the caller tests and sorts).
    template <class G>
    void for_each_candidate(const Eigen::Vector3d& q, double distance, G&& g) const {
        if (!(q.allFinite() && std::isfinite(distance) && distance > 0.0)) return;
        std::int64_t lo[3], hi[3];
        for (int a = 0; a < 3; ++a) {
            const double l = std::floor((q[a] - distance - origin[a]) / cell);
            const double h = std::floor((q[a] + distance - origin[a]) / cell);
            if (h < 0.0 || l > static_cast<double>(dims[a] - 1)) return;
            lo[a] = l < 0.0 ? 0 : static_cast<std::int64_t>(l);
            hi[a] = std::min(static_cast<std::int64_t>(h), dims[a] - 1);
        }
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
            for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
                const std::int64_t row = (i * dims[1] + j) * dims[2];
                for (std::int64_t k = lo[2]; k <= hi[2]; ++k) {
                    const auto c = static_cast<std::size_t>(row + k);
                    for (std::int32_t s = cell_start[c]; s < cell_start[c + 1]; ++s) g(cell_sites[s]);
                }
            }
    }

    // At most this many sites have an undisturbed centre within `distance` of any point: the
    // fullest cell's count times the cells a ball of that radius can meet (and at most all).
    std::int32_t max_within(double distance) const;
};

// The target of the sites `sites` (taken over) of a mesh, its grid's cells of side about
// `cell_hint` (the contact searches' radius is a good one; larger where the grid would hold more
// than 8 cells per site). Results do not depend on the cells.
MeshTarget make_mesh_target(MeshSites sites, double cell_hint);

// The same with the facets the sites lie on (taken over: the first touch's), the file they came
// from and the scene key that names it, the facet and boundary counts and the area the mesh's:
// what a mesh target (make_mesh_surface) and a height map (make_height_map_target) both make.
MeshTarget make_mesh_target(TriangleMesh mesh, MeshSites sites, std::string file, std::string key,
                            double cell_hint);

// The first touch of the particle's line a + t u (u unit) on the sites' surface offset by
// `reach` (R_p + r_s): the smallest t at which a point of the line is `reach` from the mesh (its
// facets, edges or vertices: the line against the mesh swept by a ball of radius reach), as the
// analytic shapes' first touch is on their surface of radius R + reach and the flat's on the plane
// z = reach; and the outward normal there (a facet's own normal, or the direction from the
// nearest point of an edge or vertex). t NaN when the line misses the mesh.
struct MeshTouch {
    double t = std::numeric_limits<double>::quiet_NaN();
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    bool found() const { return std::isfinite(t); }
};
MeshTouch mesh_first_touch(const MeshTarget& target, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& u, double reach);

// An impact's first touch, its line through a = (aim_x, aim_y, reach) along u: the aim checked
// (an InputError naming impact.aim when a height map's rectangle does not hold (aim_x, aim_y),
// or when the line misses the target, naming the target's file key), then mesh_first_touch.
// The run's start and the scene's check when it is read (io/scene_file.cpp) both call it.
MeshTouch aimed_first_touch(const MeshTarget& target, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& u, double reach);

// A clump's (docs/shapes.md, "Clumps on a shape"): its centre of mass on the line a + t u (a =
// (aim_x, aim_y, z*), z* the flat's start height), the aim checked as aimed_first_touch does,
// then the first touch of its spheres in the initial orientation (model/clump.hpp
// clump_first_touch with mesh_first_touch), the normal there of the sphere k that touches first,
// and t0, the same minimum on the plane z = 0 in the facet test's arithmetic (the start is the
// flat's moved by t - t0: on a plate at z = 0 exactly the flat's). An InputError naming
// impact.aim when no sphere's line comes within its reach of the mesh.
struct ClumpMeshTouch {
    MeshTouch touch;
    std::size_t k = 0;
    double t0 = 0;
};
ClumpMeshTouch aimed_clump_first_touch(const MeshTarget& target, const ClumpBody& body, double rs,
                                       const Eigen::Vector3d& a, const Eigen::Vector3d& u);

}  // namespace wearsim::detail
