// A run's saved state (SI units): what an indentation leaves at each load for the scratches to
// go on from (wearsim/scratch.hpp), and the surface inside a stream's checkpoint.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace wearsim {

// The complete state of a run at one step (surface, springs, indenter, pending wear, energy
// bookkeeping), serialised. Continuing from it is bit-identical to not having stopped.
struct SavedState {
    double load = 0;                  // F_z at the step it was taken [N]
    std::vector<std::uint8_t> bytes;  // versioned binary image (engine/src/state/state.cpp)
};
void write_state(const std::filesystem::path& file, const SavedState& state);
SavedState read_state(const std::filesystem::path& file);  // RunError on a bad file

}  // namespace wearsim
