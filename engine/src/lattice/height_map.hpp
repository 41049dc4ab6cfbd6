// A height map's surface (surface.shape = "height_map"; docs/shapes.md, "Impacts on a height
// map"): a rectangular grid of heights z(x, y), triangulated, and the flat's triangular lattice
// laid over it. Pure geometry (no I/O: io/height_map.hpp reads the file); its facets and sites are
// a mesh target's (mesh_target.hpp), so the height map runs as a mesh does.
//
// The grid: nodes (x_i, y_j), x_0 < ... < x_{nx-1} and y_0 < ... < y_{ny-1} (any spacing), height
// z_ij. Cell (i, j) is split along its diagonal from (x_i, y_j) to (x_{i+1}, y_{j+1}) into the
// facets (i, j) (i+1, j) (i+1, j+1) (below the diagonal, u >= v in the cell's unit coordinates)
// and (i, j) (i+1, j+1) (i, j+1) (above it), both counter-clockwise seen from +z: the particles'
// side is +z.
//
// The sites: every site (I, J) of the flat's lattice of spacing d (LatticeGeometry: x = I d
// sqrt(3)/2, y = J d + d/2 on odd rows) whose (x, y) lies in the grid's rectangle (its edges
// included), in the flat's site order (I, then J), lifted onto the facet above it: the centre
// (x, y, z(x, y)), the facet's own unit normal n (the normal of the surface the site lies on:
// constant over a facet), and the area a_s / n_z, the site's lattice cell (projected area a_s =
// d^2 sqrt(3)/2) over the cosine of the facet's slope: the area of the facet over that cell. So
// the sites of a facet stand for its area to the lattice's counting error, and on a map of the
// plane z = 0 they are the flat's sites, normals +z and areas a_s, exactly. A site on a cell's
// edge or diagonal takes the facet of the half-open rule: cell i with x_i <= x < x_{i+1} (the
// last cell closed), likewise j, and the lower facet where u >= v.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "lattice/mesh_sites.hpp"
#include "lattice/mesh_target.hpp"
#include "lattice/triangle_mesh.hpp"

namespace wearsim {

struct LatticeGeometry;

struct HeightGrid {
    std::vector<double> x, y;  // [m], strictly increasing, at least 2 each
    std::vector<double> z;     // [m], z[i * y.size() + j] at (x[i], y[j])
    double height(std::size_t i, std::size_t j) const { return z[i * y.size() + j]; }
};

// The grid's triangulated surface: vertex i ny + j is node (i, j); the facets of cell (i, j)
// at 2 ((i (ny - 1) + j)) and + 1, the lower first. An open patch: its boundary is the
// rectangle's.
TriangleMesh height_map_mesh(const HeightGrid& grid);

// The lattice's sites over the grid (above), in site order. `lattice`: the flat's geometry of
// spacing d (its bounds ignored). Checked first (check_height_map_sites).
MeshSites height_map_sites(const HeightGrid& grid, const LatticeGeometry& lattice,
                           const std::string& file);

// How many sites height_map_sites gives (O(rows)).
std::size_t height_map_site_count(const HeightGrid& grid, const LatticeGeometry& lattice);

// Where height_map_sites puts the lattice's sites (I, J): its rows (MeshTarget::LatticeRows).
detail::MeshTarget::LatticeRows height_map_rows(const HeightGrid& grid, const LatticeGeometry& lattice);

// At least one site and at most kMaxLatticeSites (mesh_sites.hpp: the same cap as a mesh's laid
// lattice, about 2.5 GB of sites and surface arrays): else an InputError naming
// surface.height_map and the file.
void check_height_map_sites(const HeightGrid& grid, const LatticeGeometry& lattice,
                            const std::string& file);

// A height map's target: its sites (height_map_sites, their rows height_map_rows) on its facets
// (height_map_mesh), the rectangle an aim must be on, the file `file` named by surface.height_map; its cell grid's cells
// about `cell_hint` (make_mesh_target).
detail::MeshTarget make_height_map_target(const HeightGrid& grid, const LatticeGeometry& lattice,
                                          const std::string& file, double cell_hint);

}  // namespace wearsim
