// The scene echo (internal): a Scene as the TOML table a scene file would hold, generated from
// the key registry that also parses scene files (engine/src/io/scene_file.cpp), so every key is
// echoed and the echo loads back to the same Scene (tests/test_scene_file.cpp). summary.json's
// "scene" object is this table (engine/src/io/output.cpp).
#pragma once

#include <toml++/toml.h>

#include "wearsim/scene.hpp"

namespace wearsim {

// Every key of the scene with its value in SI (lengths in m, angles in rad, ...), or its word
// ("auto", "rigid", a model's name); keys the scene leaves unset are absent.
toml::table scene_table(const Scene& scene);

}  // namespace wearsim
