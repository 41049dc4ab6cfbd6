// A stream's checkpoint (internal; docs/streams.md, "Checkpoint and resume"): what a stream
// stopped between two impacts needs to go on bit for bit.
#pragma once

#include <filesystem>
#include <vector>

#include "lattice/surface.hpp"
#include "wearsim/stream.hpp"

namespace wearsim::detail {

struct StreamCheckpoint {
    std::vector<StreamImpact> rows;     // impacts 1..n, in order
    std::vector<std::uint8_t> reached;  // by slot: in an impact's list
};

// The image: magic "WEARSIM-STREAM", u32 version, u32 byte-order mark, the scene's echo
// (scene_to_toml: the same scene or refused), the rows, the reached flags, the surface as a
// saved state (state.cpp, version 5: the stored spheres in storage order, so the slots are
// the same after loading), and a u64 FNV-1a checksum of every byte before it.
std::vector<std::uint8_t> stream_checkpoint_image(const Scene& scene, const Surface& surface,
                                                  const StreamCheckpoint& checkpoint);
// Restores an image into `surface`, fresh from the scene's lattice. RunError for a damaged
// image; InputError naming `what` for an image of another scene.
StreamCheckpoint load_stream_checkpoint(const std::vector<std::uint8_t>& image, const Scene& scene,
                                        Surface& surface, const std::string& what);

}  // namespace wearsim::detail
