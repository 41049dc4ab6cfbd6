// The clump CSV shape format (engine/src/model/clump.cpp), for the scene reader. Internal.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace wearsim::detail {

// Reads a clump CSV file's text (InputError(key, file, expected) on anything else): lines
// "x, y, z, radius", '#' comments; an optional header line "x, y, z, radius" whose cells may
// carry one length unit for all, "x [mm], y [mm], z [mm], radius [mm]"; without it SI (m).
std::vector<std::array<double, 4>> read_clump_csv(const std::string& text, const std::string& key,
                                                  const std::string& file);

}  // namespace wearsim::detail
