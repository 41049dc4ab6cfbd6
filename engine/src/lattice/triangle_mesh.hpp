// A triangulated surface (issue 27): welded vertices and oriented facets, as the STL reader
// (io/stl.hpp) builds and checks it and as lattice/mesh_sites.hpp turns it into sites. Internal.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace wearsim {

struct TriangleMesh {
    std::vector<Eigen::Vector3d> vertices;             // [m], each point once
    std::vector<std::array<std::uint32_t, 3>> facets;  // vertex indices, counter-clockwise seen
                                                       // from outside (the particles' side)
    std::size_t boundary_edges = 0;                    // edges of one facet only
    bool closed = false;                               // no boundary edge: a closed body
};

}  // namespace wearsim
