// Scratching (docs/model.md sections 4 and 5; paper Secs. 3, 3.1, 4.3, 4.4): a quasi-static
// indentation at prescribed speed, the full state saved at each requested load, then a scratch
// at constant load from each saved state. SI units.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "wearsim/results.hpp"
#include "wearsim/saved_state.hpp"
#include "wearsim/scene.hpp"

namespace wearsim {

struct IndentationSample {
    std::int64_t step = 0;
    double depth = 0;          // R_p + r_s - z_p: below the undeformed sphere-top plane [m]
    double force_z = 0;        // total normal force on the indenter [N]
    double area_indented = 0;  // A_ind = sum a_i iV [m^2] (Fig. 8b)
    double contact_area = 0;   // sum a_i over the contacts [m^2]
    double wear_volume = 0;    // [m^3]
    int contacts = 0, flowing_vertical = 0;
};

struct IndentationResult {
    std::vector<IndentationSample> curve;  // every indentation.record_every steps, and the last
    double flow_onset_load = std::numeric_limits<double>::quiet_NaN();   // F_z at first iV = 1
    double flow_onset_depth = std::numeric_limits<double>::quiet_NaN();
    double final_load = 0, final_depth = 0;
    double wear_volume = 0, area_indented = 0;
    std::int64_t steps = 0;
    double dt = 0;
    double energy_balance_error = 0;  // external work of the prescribed motion included
    double wall_time = 0;
    // One per requested load reached in this run (a resumed run: past its start), in the
    // order given.
    std::vector<SavedState> states;
};

struct ScratchSample {
    std::int64_t step = 0;
    double distance = 0;       // x travelled since the start of the scratch [m]
    double depth = 0;          // R_p + r_s - z_p [m] (Fig. 9a)
    double force_x = 0, force_z = 0;  // contact force on the indenter [N]
    double area_vertical = 0;  // A_V,LB = sum a_i iV (Eq. 19) [m^2]
    double area_lateral = 0;   // A_L,LB = sum a_i iL (Eq. 20) [m^2]
    double area_contact = 0;   // sum a_i over the contacts [m^2]
    double wear_volume = 0;    // total, indentation included [m^3]
    int contacts = 0, flowing_vertical = 0, flowing_lateral = 0;
    EnergyTerms energy;
};

struct ScratchResult {
    double load = 0;                      // F_z* [N]
    std::vector<ScratchSample> samples;   // every scratch.record_every steps
    double wear_rate = 0;                 // steady wear volume per distance [m^3/m]
    double wear_rate_r_squared = 0;       // of the linear fit of WV(x) over the window
    double fit_from = 0, fit_to = 0;      // window of travelled distance [m]
    bool fit_window_detected = false;     // true: found by steady_window, false: given
    double steady_depth = 0;              // mean depth over the window [m]
    double mean_lateral_force = 0;        // mean resisting -F_x over the window [N]
    double area_vertical = 0, area_lateral = 0;  // means of A_V,LB and A_L,LB [m^2]
    double contact_area = 0;              // A_z: mean contacts x a_s (Sec. 3.1) [m^2]
    double wear_volume_added = 0;         // during the scratch [m^3]
    // With wear.build_up (docs/model.md, Build-up and removal): the surface's volumes at the
    // end of the scratch (the indentation's included), and the removed volume per distance over
    // the fit window, the net loss rate (wear_rate is then the rate of the flow's displaced
    // volume, of which the pile holds what was not removed) [m^3/m].
    std::optional<BuildUpVolumes> build_up;
    double removed_rate = 0;
    double energy_balance_error = 0;      // |imbalance| / max(E_0, W_ext), worst step
    // How well the lattice resolves the groove over the fit window (engine/src/model/resolution.hpp
    // scratch_resolution_of; docs/accuracy.md, "Resolution of a scratch"); the error is of WV/x
    Resolution resolution;
    std::int64_t steps = 0;
    double dt = 0, wall_time = 0;
};

// One sentence for a scratch flagged under-resolved (result.resolution.under_resolved): its
// estimated error of WV/x and the remedy, the lattice that would meet
// scene.run.resolution_tolerance; empty otherwise.
std::string scratch_resolution_warning(const Scene& scene, const ScratchResult& result);

// H_l = dF_x/dA_z (Sec. 3.1, Fig. 3b): least squares over the loads at and above the wear
// threshold.
struct ShearHardnessFit {
    double value = std::numeric_limits<double>::quiet_NaN();  // [Pa]
    double intercept = 0;                                      // [N]
    double r_squared = std::numeric_limits<double>::quiet_NaN();
    int points = 0;
    double threshold_load = std::numeric_limits<double>::quiet_NaN();  // smallest wearing load
};

struct ScratchStudy {
    IndentationResult indentation;
    std::vector<ScratchResult> scratches;  // one per load, in the order given
    ShearHardnessFit shear_hardness;
};

// Indents to the largest of `loads` (or scene.indentation->max_load), saving the state when F_z
// first reaches each load. `from`: continue from a saved state instead of starting over.
IndentationResult run_indentation(const Scene& scene, const std::vector<double>& loads,
                                  const SavedState* from = nullptr);

// Scratches at the saved state's load (scene.scratch: speed, distance or duration, window).
ScratchResult run_scratch(const Scene& scene, const SavedState& start);

// The whole study of a scratch scene: one indentation, every load's scratch concurrently
// (TBB, at most `threads` at once; 0: all cores), the H_l fit. Results do not depend on the
// thread count.
ScratchStudy run_scratch_study(const Scene& scene, int threads = 0);

// The steady part of a WV(x) record: the first of ten equal windows from which on every
// window's slope is within 10 % of the mean slope of the last half (docs/model.md section 4).
// Returns the index of the first steady sample.
std::size_t steady_window(const std::vector<double>& distance, const std::vector<double>& wear);

}  // namespace wearsim
