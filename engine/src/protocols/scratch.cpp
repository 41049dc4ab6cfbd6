// Indentation and scratch protocols (docs/model.md sections 4 and 5; paper Secs. 3, 3.1, 4.3):
// their runs are engine/src/protocols/scratch_run.hpp, on the library's registry of laws.
#include "wearsim/scratch.hpp"

#include "protocols/scratch_run.hpp"

namespace wearsim {

IndentationResult run_indentation(const Scene& scene, const std::vector<double>& loads,
                                  const SavedState* from) {
    return detail::run_indentation_in(scene, loads, from);
}

std::size_t steady_window(const std::vector<double>& distance, const std::vector<double>& wear) {
    const std::size_t n = distance.size(), windows = 10;
    if (n < 2 * windows) return 0;
    std::vector<double> slope(windows);
    for (std::size_t w = 0; w < windows; ++w) {
        const std::size_t b = w * n / windows, e = (w + 1) * n / windows;
        slope[w] = detail::scratch_run::fit_line(distance.data() + b, wear.data() + b, e - b).slope;
    }
    const double reference =
        std::accumulate(slope.begin() + windows / 2, slope.end(), 0.0) / (windows - windows / 2);
    const double tolerance = 0.1 * std::abs(reference);
    std::size_t first = windows - windows / 2;  // the last half is steady by definition
    while (first > 0 && std::abs(slope[first - 1] - reference) <= tolerance) --first;
    return first * n / windows;
}

ScratchResult run_scratch(const Scene& scene, const SavedState& start) {
    return detail::run_scratch_in(scene, start);
}

ScratchStudy run_scratch_study(const Scene& scene, int threads) {
    return detail::run_scratch_study_in(scene, threads);
}

// (The scene is part of the public signature, as for an impact's warning; a scratch's says what
// its result's resolution says.)
std::string scratch_resolution_warning(const Scene& /*scene*/, const ScratchResult& result) {
    const Resolution& r = result.resolution;
    if (!r.under_resolved) return {};
    // N - 1 = 2 rho / d: the spacing that puts 60 spheres across this run's groove (which
    // itself changes a little with the lattice: the coarsest lattice worth trying)
    const double scale = (r.spheres_across_contact - 1.0) / (detail::kScratchSpheresAcross - 1.0);
    return "the surface lattice under-resolves the scratch at " + detail::scratch_run::newtons(result.load) + ": " +
           detail::format_g(r.spheres_across_contact, 2) + " spheres across the groove, fewer " +
           "than 60 (such grooves' WV/x was 1.2-66 % from its resolution limit on the " +
           "calibration ladders); refine surface.sphere_radius and surface.spacing together, to " +
           detail::format_g(r.sphere_radius * scale * 1e6, 2) + " um and " +
           detail::format_g(r.spacing * scale * 1e6, 2) + " um or finer, and check with " +
           "wearsim converge (docs/accuracy.md, Resolution of a scratch)";
}

}  // namespace wearsim
