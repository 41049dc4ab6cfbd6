// STL meshes (issue 27, step 1; docs/shapes.md, "Meshes (STL)"): ASCII and binary STL files
// read into a TriangleMesh, checked to be an oriented triangulated surface. Internal; the file
// of a mesh target (surface.mesh, surface.shape = "mesh": docs/shapes.md, Impacts on a mesh).
//
// Format. Binary when the file's size is 84 + 50 n bytes with n the facet count at bytes 80..83
// (little-endian), whatever its first bytes say: exporters write "solid ..." into binary
// headers too. ASCII when it begins (after white space) with the word "solid" and its first
// bytes are text. Anything else is refused; a file that is neither (a binary file cut short, a
// text file without "solid") is named as such.
//   ASCII: solid [name] { facet normal nx ny nz / outer loop / vertex x y z (three times) /
//   endloop / endfacet } endsolid [name], tokens separated by any white space, keywords in any
//   case; a name runs to the end of its line; one solid after another is one mesh.
//   Binary: an 80-byte header, the facet count, and per facet 12 little-endian IEEE floats (the
//   normal, three vertices) and a 2-byte attribute (ignored).
//
// Geometry. STL has no unit: every coordinate is multiplied by `scale` (metres per file unit).
// Vertices are welded: vertices with exactly the same three coordinates in the file (+0 and -0
// alike) are one vertex, numbered in order of first appearance; facets keep the file's order.
// A facet's outward side, the side the particles come from, is given by its winding: its
// vertices counter-clockwise seen from outside, normal (v1 - v0) x (v2 - v0). The normal the
// file states is not used for geometry; where it is non-zero it must point to the same side as
// the winding's (a positive dot product; a file whose stated normals contradict its winding has
// no defined outside, and is refused; a zero normal, written by many exporters, is not checked).
//
// Checks (each an InputError naming the key surface.mesh, the file, and the line of an ASCII
// file or the facet, counted from 1, of a binary one; tests/test_stl.cpp has one case each):
// a missing or unreadable file; a truncated file (a binary size that does not match its facet
// count, an ASCII file ending before endloop, endfacet or endsolid); a word where a number or
// keyword belongs; a non-finite coordinate or normal, a coordinate beyond 1e50 in magnitude or
// a facet whose edges are all below 1e-50 (file units; bounds that keep areas and volumes within
// the range of doubles); a facet with a repeated vertex; a facet of zero area (less than 1e-12
// of its longest edge squared: its vertices on one line); two facets on the same three vertices; an edge of more than two facets (not a manifold); an edge that two
// facets traverse in the same direction (their windings disagree: the orientation flips); no
// facet at all. An open patch (edges of one facet, its boundary) is allowed; `closed` says
// whether the mesh has none.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "lattice/triangle_mesh.hpp"

namespace wearsim {

struct StlFile {
    TriangleMesh mesh;
    bool binary = false;
    std::string name;  // the ASCII solid's name (the first solid's) or the binary header, trimmed
};

// The STL file `file` (InputError as above). `scale`: metres per file unit, 1e-50 to 1e50.
StlFile read_stl(const std::filesystem::path& file, double scale = 1.0);

// The same from the file's bytes; `file` names it in messages.
StlFile parse_stl(std::string_view bytes, const std::string& file, double scale = 1.0);

}  // namespace wearsim
