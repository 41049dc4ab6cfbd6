// wearsim: command-line front end.
//
//   wearsim run SCENE.toml [--set key=value]... [--out DIR]
//   wearsim --version
//
// Exit status: 0 ok; 2 bad input (scene, override, command line, unreadable scene file);
// 3 the run stopped (RunError); 1 anything else. Errors are one line on stderr.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>

#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/output.hpp"
#include "wearsim/scene.hpp"
#include "wearsim/scene_file.hpp"

#ifndef WEARSIM_VERSION
#error "WEARSIM_VERSION (the project version) must be defined: see tools/CMakeLists.txt"
#endif

namespace fs = std::filesystem;

namespace {

enum Exit { ok = 0, unexpected = 1, bad_input = 2, run_stopped = 3 };

struct RunOptions {
    fs::path scene;
    std::vector<std::string> sets;
    fs::path out;  // empty: wearsim_out/<scene file stem>
};

// The output directory is prepared before the run, so that an unwritable --out is reported at
// once (as bad input) and not after a long run. Results of an earlier run in the same directory
// are removed, so that a run that stops cannot leave them looking current.
void prepare_output(const fs::path& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        throw wearsim::InputError("--out", dir.string(),
                                  "a directory that can be created (" +
                                      (ec ? ec.message() : std::string("not a directory")) + ")");
    for (const char* name : {"summary.json", "surface.csv"}) fs::remove(dir / name, ec);
}

void print_summary(const fs::path& scene_file, const wearsim::Scene& scene, const fs::path& out,
                   const wearsim::ImpactResult& r) {
    std::printf("wearsim %s: %s\n", WEARSIM_VERSION, scene_file.string().c_str());
    std::printf("  wear volume           %.6g mm^3 (normal %.6g mm^3, scratch %.6g mm^3)\n",
                r.wear_volume * 1e9, r.wear_volume_normal * 1e9, r.wear_volume_scratch * 1e9);
    std::printf("  COR                   %.6g\n", r.cor);
    std::printf("  rebound angle         %.6g deg (deviation %.6g deg)\n", r.rebound_angle_deg,
                r.deviation_angle_deg);
    std::printf("  max depth             %.6g um (crater depth %.6g um)\n", r.max_depth * 1e6,
                r.crater_depth * 1e6);
    std::printf("  contact time          %.6g us\n", r.contact_time * 1e6);
    std::printf("  steps                 %lld (dt %.6g ns%s)\n", static_cast<long long>(r.steps),
                r.dt * 1e9, scene.run.dt ? "" : ", auto");
    std::printf("  energy balance error  %.3g (max over the run %.3g)\n", r.energy_balance_error,
                r.energy_balance_error_max);
    std::printf("  wall time             %.3g s\n", r.wall_time);
    std::printf("  results in %s (summary.json, history.csv, surface.csv)\n", out.string().c_str());
}

int run(const RunOptions& opt) {
    std::vector<wearsim::Override> overrides;
    for (const std::string& s : opt.sets) overrides.push_back(wearsim::parse_override(s));
    const wearsim::Scene scene = wearsim::load_scene(opt.scene, overrides);

    const fs::path out = opt.out.empty() ? fs::path("wearsim_out") / opt.scene.stem() : opt.out;
    prepare_output(out);
    wearsim::ImpactResult result;
    {
        wearsim::HistoryCsvWriter history(out / "history.csv");
        result = wearsim::run_impact(scene, &history);
    }  // history.csv is complete here
    wearsim::write_summary_json(out / "summary.json", scene, result);
    wearsim::write_surface_csv(out / "surface.csv", result.surface);
    print_summary(opt.scene, scene, out, result);
    return ok;
}

int fail(Exit status, const char* what, const std::string& message) {
    std::fflush(stdout);
    std::fprintf(stderr, "wearsim: %s: %s\n", what, message.c_str());
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"wearsim: DEM wear model for impact and scratching (Capozza et al. 2022)",
                 "wearsim"};
    app.set_version_flag("--version", std::string("wearsim ") + WEARSIM_VERSION);
    app.require_subcommand(1);

    RunOptions opt;
    CLI::App* run_cmd = app.add_subcommand("run", "run an impact scene; results go to --out");
    run_cmd->add_option("scene", opt.scene, "scene file (TOML)")->required();
    run_cmd->add_option("--set", opt.sets,
                        "override a scene key, e.g. --set surface.hardness=\"3 GPa\" (repeatable)")
        ->type_name("KEY=VALUE")
        ->allow_extra_args(false);
    run_cmd->add_option("--out,-o", opt.out,
                        "output directory (default: wearsim_out/<scene file stem>)");

    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {  // --help, --version
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        return fail(bad_input, "error", std::string(e.what()) + " (see wearsim --help)");
    }

    try {
        return run(opt);
    } catch (const wearsim::InputError& e) {
        return fail(bad_input, "error", e.what());
    } catch (const wearsim::RunError& e) {
        return fail(run_stopped, "run stopped", e.what());
    } catch (const std::exception& e) {
        return fail(unexpected, "unexpected error", e.what());
    } catch (...) {
        return fail(unexpected, "unexpected error", "unknown exception");
    }
}
