// Result files of a scratch scene (SI units): indentation.csv, scratch_<load>.csv, summary.json.
#pragma once

#include <filesystem>
#include <string>

#include "wearsim/scene.hpp"
#include "wearsim/scratch.hpp"

namespace wearsim {

// summary.json of a scratch study: "indentation" (flow_onset_load, ...), "scratch" (one object
// per load: load, wear_rate, steady_depth, mean_lateral_force, area_vertical, area_lateral,
// contact_area, energy_balance_error, ...), "shear_hardness" (value, r_squared, ...).
std::string scratch_summary_json(const Scene& scene, const ScratchStudy& study);

// indentation.csv: step, depth, force_z, area_indented, contact_area, wear_volume, contacts,
// flowing_vertical.
void write_indentation_csv(const std::filesystem::path& file, const IndentationResult& r);

// scratch_<load>.csv: step, distance, depth, force_x, force_z, area_vertical, area_lateral,
// area_contact, wear_volume, contacts, flowing counts, the energy terms of summary.json.
void write_scratch_csv(const std::filesystem::path& file, const ScratchResult& r);

// "scratch_5000N.csv" for a load of 5 kN (the load in newtons, shortest exact text).
std::string scratch_file_name(double load, const std::string& extension = ".csv");

}  // namespace wearsim
