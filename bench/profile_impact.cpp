// A driver for profilers (bench/profile_step.py): runs the impact of a scene file N times on
// one reused workspace, as a sweep does, so that a sampling profiler sees the step loop and
// little else. Prints the steps and the wear volume so the work cannot be optimised away.
//   wearsim_profile_impact SCENE.toml [N] [KEY=VALUE ...]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <wearsim/impact.hpp>
#include <wearsim/scene_file.hpp>

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s SCENE.toml [N] [KEY=VALUE ...]\n", argv[0]);
        return 2;
    }
    try {
        const int n = argc > 2 ? std::atoi(argv[2]) : 1000;
        std::vector<wearsim::Override> overrides;
        for (int k = 3; k < argc; ++k) overrides.push_back(wearsim::parse_override(argv[k]));
        wearsim::Scene scene = wearsim::load_scene(argv[1], overrides);
        scene.run.surface_snapshot = false;
        wearsim::Workspace workspace;
        long long steps = 0;
        double wear = 0;
        for (int k = 0; k < n; ++k) {
            const wearsim::ImpactResult r = wearsim::run_impact(scene, workspace);
            steps += r.steps;
            wear = r.wear_volume;
        }
        std::printf("%d impacts, %lld steps, WV %.6e m^3\n", n, steps, wear);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    }
    return 0;
}
