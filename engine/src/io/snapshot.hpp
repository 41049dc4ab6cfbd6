// The surface as a result (wearsim/results.hpp SurfaceSnapshot): what the protocols hand to
// their results and to a HistoryObserver, from the data layout of engine/src/lattice/surface.hpp.
// Internal.
#pragma once

#include <cstdint>
#include <vector>

#include "lattice/surface.hpp"
#include "wearsim/results.hpp"

namespace wearsim {

// The snapshot of the spheres `slots` only (any order; written in site order).
SurfaceSnapshot snapshot(const Surface& surface, std::vector<std::int32_t> slots);

// The surface for output: a finite patch in lattice order (row-major), the unbounded lattice's
// stored spheres (those a search reached) in site order.
SurfaceSnapshot snapshot(const Surface& surface);

}  // namespace wearsim
