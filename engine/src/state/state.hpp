// Saving and loading the full state of a run (internal; the public side is SavedState).
#pragma once

#include "step/stepper.hpp"
#include "wearsim/saved_state.hpp"

namespace wearsim::detail {

// Serialises everything needed to continue: the surface arrays (complete: a fast loop's
// finish() first), the particle, the step counter, the energy bookkeeping and the wear still to
// be applied (the step loop's pending_wear()).
SavedState save_state(const Scene& scene, const Surface& surface, const RunState& state,
                      const PendingWear& pending, double load);

// The load a state image was saved at (RunError if the image's header is not readable).
double saved_load(const std::vector<std::uint8_t>& bytes);

// Restores into a surface built from `scene` (same lattice and particle radius, else
// RunError) and gives the wear still to apply, which either step loop's resume() takes.
void load_state(const SavedState& saved, const Scene& scene, Surface& surface, RunState& state,
                PendingWear& pending);

}  // namespace wearsim::detail
