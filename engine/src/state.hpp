// Saving and loading the full state of a run (internal; the public side is SavedState).
#pragma once

#include "stepper.hpp"
#include "wearsim/scratch.hpp"

namespace wearsim::detail {

// Serialises everything needed to continue: the surface arrays, the particle, the step
// counter, the energy bookkeeping and the wear still to be applied.
SavedState save_state(const Scene& scene, const Surface& surface, const RunState& state,
                      const ContactBuffers& buffers, double load);

// The load a state image was saved at (RunError if the image's header is not readable).
double saved_load(const std::vector<std::uint8_t>& bytes);

// Restores into a surface built from `scene` (same lattice and particle radius, else
// InputError) and buffers sized for it.
void load_state(const SavedState& saved, const Scene& scene, Surface& surface, RunState& state,
                ContactBuffers& buffers);

}  // namespace wearsim::detail
