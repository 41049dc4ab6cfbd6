// The scratch scenes of fuzz_state and of the seed it starts from (make_fuzz_seeds): the small
// command-line scratch scene (tests/cli/tiny_scratch.toml) on its 41 x 21 patch or, with the
// rows and columns left out, on the unbounded lattice, scratching only 0.05 mm (250 steps).
#pragma once

#include "fuzz_common.hpp"

#include <wearsim/scene_file.hpp>

namespace fuzz {

inline wearsim::Scene state_scene(bool unbounded) {
    std::string text = read_text(WEARSIM_SOURCE_DIR "/tests/cli/tiny_scratch.toml");
    if (unbounded)
        for (const char* line : {"rows = 41\n", "columns = 21\n"})
            text.erase(text.find(line), std::string_view(line).size());
    return wearsim::parse_scene(text, {{"scratch.distance", "\"0.05 mm\""},
                                       {"scratch.loads", "[\"20 N\", \"300 N\"]"}});
}

}  // namespace fuzz
