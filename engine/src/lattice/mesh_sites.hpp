// Surface sites on a triangle mesh (issue 27, step 1; docs/shapes.md, "Meshes (STL)"): the
// sites of surface.mesh_sites = "vertices", one per vertex with a normal and an area, and the
// mesh's area and enclosed volume. Pure geometry (no I/O); a mesh target's sites (surface.shape = "mesh", mesh_target.hpp).
//
// The default rule is LAMMPS's fix rigid/abrade's (the paper's model on triangulated bodies):
// a vertex's normal is the normalised sum of its facets' unnormalised normals
// (v1 - v0) x (v2 - v0), i.e. the facets weighted by their areas; its area is a third of each
// facet's it is a corner of (barycentric). The area-weighted sum is the gradient of the
// enclosed volume with respect to the vertex (times 3): moving a vertex by delta along it
// changes the volume by delta |sum_f A_f| / 3 to first order, A_f the facets' area vectors
// (tests/test_stl.cpp checks it). The alternatives are here for comparison (docs/shapes.md):
// the angle-weighted normal (Thuermer & Wuethrich 1998), which does not depend on how a flat
// polygon is split into triangles, and the mixed-Voronoi area (Meyer et al. 2003).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lattice/triangle_mesh.hpp"

namespace wearsim {

struct MeshSites {
    std::vector<Eigen::Vector3d> position;  // [m], the vertices
    std::vector<Eigen::Vector3d> normal;    // unit, outward (the winding's side)
    std::vector<double> area;               // [m^2]; they sum to the mesh's area
    // surface.mesh_sites = "lattice" only (empty for the vertices): each site's panel (a set of
    // coplanar facets sharing one lattice, lattice_sites below) and its lattice site (I, J) in
    // that panel's frame, as site_key(I, J) (lattice/surface.hpp): the lattice's triangles for
    // VTK (io/snapshot.cpp).
    std::vector<std::int32_t> panel;
    std::vector<std::int64_t> cell;
};

// Each facet's area vector: half the cross product of its winding, |A_f| its area.
std::vector<Eigen::Vector3d> facet_area_vectors(const TriangleMesh& mesh);

// Unit vertex normals: the normalised sum of the adjacent facets' area vectors (fix
// rigid/abrade's), or of their unit normals weighted by the facets' angles at the vertex
// (Thuermer & Wuethrich 1998). InputError (surface.mesh_sites) naming the vertex where the sum
// vanishes (facets that cancel, such as a fin of zero thickness).
std::vector<Eigen::Vector3d> vertex_normals_area_weighted(const TriangleMesh& mesh);
std::vector<Eigen::Vector3d> vertex_normals_angle_weighted(const TriangleMesh& mesh);

// Vertex areas: a third of each adjacent facet's (barycentric, fix rigid/abrade's), or the
// mixed-Voronoi area of Meyer et al. (2003): a facet's Voronoi region of the vertex where the
// facet has no obtuse angle, else half the facet's area at its obtuse corner and a quarter at
// the others. Either partitions the mesh's area among the vertices.
std::vector<double> vertex_areas_barycentric(const TriangleMesh& mesh);
std::vector<double> vertex_areas_mixed_voronoi(const TriangleMesh& mesh);

// The sites of surface.mesh_sites = "vertices": area-weighted normals, barycentric areas.
MeshSites vertex_sites(const TriangleMesh& mesh);

// The median length of the mesh's edges (each edge once) [m].
double median_edge_length(const TriangleMesh& mesh);

// With surface.mesh_sites = "vertices" the vertices are the sites, and surface.spacing must be
// their spacing: a_s (the flow overlap, run.dt = "auto", the resolution estimate) comes from it.
// A mesh whose median edge is more than kVertexSpacingTolerance times surface.spacing, or less
// than its inverse, is an InputError naming surface.spacing (the mesh `file`): with vertices far
// apart against d the particle meets a sparse layer of sites (it can pass between them) and the
// wear law's areas are not the sites'; "lattice" lays sites at d over any facets.
inline constexpr double kVertexSpacingTolerance = 2.0;
void check_vertex_spacing(const TriangleMesh& mesh, double spacing, const std::string& file);

// The sites of surface.mesh_sites = "lattice" (docs/shapes.md, "Sites laid over the facets"): the
// flat's triangular lattice of spacing d laid over each panel, a set of edge-connected facets
// within 1e-4 d of one plane (the plane of its largest facet): a plate split into any triangles
// is one panel and gets one lattice. The panel's frame is the rotation of the flat's (x, y, z)
// that takes +z to the panel's normal n by the least angle (about z x n; for n_z < 0 the one
// from -z, its second axis turned), its origin the foot (n . p) n of the plane: a panel in the
// plane z = 0 gets the flat's own sites (I, J), bit for bit. A site is a lattice point inside a
// facet of the panel by a half-open rule (each edge's side test computed from its lower-numbered
// vertex, a point on an edge to the facet on its top-left side), so a point on an edge shared
// within the panel belongs to one facet. Normal: the panel's (the facet's own, exact for the
// surface the site lies on). Area: its lattice cell (the hexagon of circumradius d / sqrt(3),
// area a_s = d^2 sqrt(3)/2) clipped to the panel's facets, a_s to the bit where the cell lies
// inside one facet; the part of the panel in the cell of a lattice point that is not a site of
// the panel (beyond its border, or a panel too small to hold one) goes to the site nearest that
// part's centroid, of any panel; a facet's cut cells are scaled so that with its whole ones they
// sum to its area. Where two panels meet at a bend their lattices do not continue:
// a site closer than d/2 to a site of an earlier panel is merged into it (its area added). So the
// areas partition the mesh's area (to rounding). Site order: the panels by their first facet in
// the file, in each the lattice's order (I, then J). InputError naming surface.spacing when the
// mesh holds no site, more than kMaxLatticeSites (by its area first, before any is made), or its
// facets span more than kMaxLatticeRows rows or cut more than kMaxLatticeCells cells (slivers
// long against d: each cell they cut is clipped and kept until its panel is done).
inline constexpr std::size_t kMaxLatticeSites = 10'000'000;
inline constexpr std::size_t kMaxLatticeRows = 100'000'000;
inline constexpr std::size_t kMaxLatticeCells = 50'000'000;
// `file`: the mesh's, for the messages.
MeshSites lattice_sites(const TriangleMesh& mesh, double spacing, const std::string& file);

// The sum of the facets' areas [m^2].
double mesh_area(const TriangleMesh& mesh);

// The divergence theorem's volume, sum_f (a - o) . ((b - o) x (c - o)) / 6 over the facets
// (a, b, c), o the centre of the vertices' bounding box [m^3]: the enclosed volume of a closed
// mesh, positive when the windings are counter-clockwise seen from outside, negative for an
// inward-facing one (a cavity, whose particles come from inside). For an open patch the signed
// volume of the cones from o to its facets, which depends on o.
double enclosed_volume(const TriangleMesh& mesh);

}  // namespace wearsim
