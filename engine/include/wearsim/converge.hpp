// Error against run time (issue 6): a scene run over a ladder of time steps (halving) and a
// ladder of surface resolutions (r_s and the spacing scaled together, the patch kept the same
// size), each rung averaged over the same aim points, with the error of each rung against the
// finest (Richardson-extrapolated where the observed order allows).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "wearsim/scene.hpp"

namespace wearsim {

struct ConvergeOptions {
    int dt_levels = 5;          // dt, dt/2, ..., dt/2^(n-1) (dt: the scene's, or auto)
    int resolution_levels = 3;  // r_s and d times 1, 2^-1/2, 2^-1, ...
    int aims = 0;               // aim points per rung (0: the scene's own aim)
    std::uint64_t seed = 1;     // of the aim points (wearsim/sweep.hpp aim_point)
    int threads = 0;            // 0: all cores
};

struct ConvergeRung {
    std::string ladder;  // "dt" or "resolution"
    int level = 0;
    double dt = 0, sphere_radius = 0, spacing = 0;
    int rows = 0, columns = 0, aims = 1;
    double wall_time = 0;       // summed over the aims [s]
    std::int64_t steps = 0;     // per impact, mean
    double wear_volume = 0, wear_volume_se = 0;  // mean over the aims and its standard error
    double cor = 0, rebound_angle_deg = 0, energy_balance_error = 0;  // means
    // relative errors against the ladder's reference (NaN for the reference itself)
    double error_wear_volume = std::numeric_limits<double>::quiet_NaN();
    double error_cor = std::numeric_limits<double>::quiet_NaN();
    double error_rebound_angle = std::numeric_limits<double>::quiet_NaN();
    std::string status = "ok";  // or the run's error
};

struct ConvergeLadder {
    std::vector<ConvergeRung> rungs;
    // observed order of the wear volume from the three finest rungs (NaN if not monotone)
    double observed_order = std::numeric_limits<double>::quiet_NaN();
    double reference_wear_volume = 0;  // Richardson limit if the order allows, else the finest
    bool richardson = false;
};

struct ConvergeStudy {
    ConvergeLadder dt, resolution;
};

ConvergeStudy run_convergence(const Scene& scene, const ConvergeOptions& options);

}  // namespace wearsim
