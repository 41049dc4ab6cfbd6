// Height-map files (surface.height_map; docs/shapes.md, "Impacts on a height map"): a plain text
// grid of heights read into a HeightGrid (lattice/height_map.hpp), checked. Internal.
//
// Format (CSV, as a profilometer or a script exports a measured surface):
//   - lines end in LF or CRLF; a blank line, or one whose first non-blank character is '#', is
//     a comment and skipped, anywhere in the file;
//   - the first other line is the header, the three names x, y, z in that order, separated by
//     commas (spaces or tabs around each name allowed);
//   - every further line is one node: three numbers x, y, z separated by commas (spaces or tabs
//     around each allowed), read as doubles (std::from_chars, a leading '+' allowed); z is the
//     height at (x, y), the particles' side being +z;
//   - the nodes are in any order; their distinct x values and distinct y values (compared
//     exactly, as written: +0 and -0 alike) make the grid, which must be full: one node at every
//     (x, y) pair, nx ny lines, at least 2 x 2. The spacing need not be regular.
// Units: every number is multiplied by `scale`, metres per file unit (surface.height_map_scale).
//
// Checks (each an InputError naming the key surface.height_map, the file, and the line, counted
// from 1 with the comments, where there is one): a missing, unreadable or empty file; no header,
// or a header that is not x,y,z; a line that is not three comma-separated numbers (a word, a
// missing or fourth field); a number that is NaN, infinite or out of range, or beyond 1e50 in
// magnitude (file units); two lines at the same (x, y) (naming both); a grid that is not full
// (naming a missing node and the lines where its x and its y first appear); fewer than two
// distinct x or y values; a scale outside 1e-50 to 1e50 m per unit.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "lattice/height_map.hpp"

namespace wearsim {

// The height map in `file` (InputError as above).
HeightGrid read_height_map(const std::filesystem::path& file, double scale = 1.0);

// The same from the file's text; `file` names it in messages.
HeightGrid parse_height_map(std::string_view text, const std::string& file, double scale = 1.0);

}  // namespace wearsim
