#pragma once
// A stream onto a mesh or a height map (docs/shapes.md, "Streams onto a sphere, a mesh or a
// height map"): its drawn aims checked against the target (io/scene_file.cpp).
#include "lattice/mesh_target.hpp"
#include "wearsim/scene.hpp"

namespace wearsim::detail {

// Every impact's drawn aim, with its drawn angle and radius (stream_impact_scene), must reach the
// target offset by R_p + r_s (a clump's spheres: each offset by its R_k + r_s), by the single
// impact's own test (aimed_first_touch, aimed_clump_first_touch, which the impact's start calls
// again): an InputError naming stream.area or stream.jet_diameter, the
// impact and its aim, if one does not. All of them are checked before the first impact runs
// (when the scene is read, and again by run_stream), so a stream that would miss is refused
// before it writes or wears anything; an aim that misses is refused, not redrawn, as on a tube.
// (The region's corners would not do: a mesh may have holes and concave parts, and an oblique
// line over a height map's rectangle may leave it before it touches.) O(impacts x facets).
void check_stream_aims(const Scene& scene, const MeshTarget& target);

}  // namespace wearsim::detail
