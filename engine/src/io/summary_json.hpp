// JSON pieces shared by the summaries of impacts (engine/src/io/output.cpp) and scratch studies
// (engine/src/io/scratch_output.cpp). Internal.
#pragma once

#include <nlohmann/json.hpp>

#include "wearsim/results.hpp"
#include "wearsim/scene.hpp"

namespace wearsim {

// The "scene" object of summary.json: every scene key as run, in SI (engine/src/io/scene_echo.hpp).
nlohmann::ordered_json scene_json(const Scene& scene);

// The "resolution" object of an impact's summary and of each scratch of a scratch study.
nlohmann::ordered_json resolution_json(const Resolution& r);

}  // namespace wearsim
