// `wearsim converge SCENE.toml [--set k=v]... [--out DIR] [--dt-levels N]
//                  [--resolution-levels N] [--aims N] [--threads N] [--no-plot]`:
// error against run time (wearsim/converge.hpp): DIR/converge.csv, DIR/converge.png.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "sweep_commands.hpp"
#include "wearsim/converge.hpp"
#include "wearsim/error.hpp"
#include "wearsim/scene_file.hpp"

namespace wearsim::cli {
namespace {

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

void write_csv(const std::filesystem::path& file, const ConvergeStudy& study) {
    std::ofstream out(file);
    out << "ladder,level,dt,sphere_radius,spacing,rows,columns,aims,steps,wall_time,"
           "wear_volume,wear_volume_se,cor,rebound_angle_deg,energy_balance_error,"
           "error_wear_volume,error_cor,error_rebound_angle,status\n";
    for (const ConvergeLadder* l : {&study.dt, &study.resolution})
        for (const ConvergeRung& r : l->rungs)
            out << r.ladder << ',' << r.level << ',' << num(r.dt) << ',' << num(r.sphere_radius)
                << ',' << num(r.spacing) << ',' << r.rows << ',' << r.columns << ',' << r.aims
                << ',' << r.steps << ',' << num(r.wall_time) << ',' << num(r.wear_volume) << ','
                << num(r.wear_volume_se) << ',' << num(r.cor) << ',' << num(r.rebound_angle_deg)
                << ',' << num(r.energy_balance_error) << ',' << num(r.error_wear_volume) << ','
                << num(r.error_cor) << ',' << num(r.error_rebound_angle) << ",\""
                << r.status << "\"\n";
    if (!out) throw RunError("cannot write " + file.string());
}

// Relative wear-volume error against wall time, log-log, one line per ladder.
void write_plot(const std::filesystem::path& dir, const ConvergeStudy& study,
                const std::string& title) {
    const auto script = dir / "converge.gp";
    std::ofstream gp(script);
    gp << "set terminal pngcairo size 800,540 font 'DejaVu Sans,11'\n"
       << "set output '" << (dir / "converge.png").string() << "'\n"
       << "set title \"" << title << "\" noenhanced\nset logscale xy\nset grid\n"
       << "set xlabel 'wall time per rung [s] (all aims)'\n"
       << "set ylabel 'relative error of the wear volume'\nset key top right\n";
    std::string plots;
    int n = 0;
    for (const ConvergeLadder* l : {&study.dt, &study.resolution}) {
        std::string data;
        for (const ConvergeRung& r : l->rungs)
            if (r.status == "ok" && std::isfinite(r.error_wear_volume) && r.error_wear_volume > 0)
                data += num(r.wall_time) + " " + num(r.error_wear_volume) + "\n";
        if (data.empty()) continue;
        const std::string name = l == &study.dt ? "dt" : "res";
        gp << "$" << name << " << EOD\n" << data << "EOD\n";
        const std::string label = l == &study.dt ? "time step halved" : "r_s and d / sqrt(2)";
        const std::string order = std::isfinite(l->observed_order)
                                      ? " (order " + num(std::round(l->observed_order * 100) / 100) + ")"
                                      : "";
        plots += (n++ ? ", " : "") + std::string("$") + name + " using 1:2 with linespoints lw 2 pt 7 title '" +
                 label + order + "'";
    }
    if (n == 0) return;  // nothing to draw (a single rung per ladder, or exact agreement)
    gp << "plot " << plots << "\n";
    gp.close();
    run_gnuplot(script);
}

void print_table(const ConvergeStudy& study) {
    std::printf("  %-10s %5s %10s %9s %8s %9s %14s %10s %9s %9s\n", "ladder", "level", "dt [ns]",
                "r_s [mm]", "steps", "wall [s]", "WV [mm^3]", "WV error", "COR", "balance");
    for (const ConvergeLadder* l : {&study.dt, &study.resolution}) {
        for (const ConvergeRung& r : l->rungs) {
            if (r.status != "ok") {
                std::printf("  %-10s %5d  stopped: %s\n", r.ladder.c_str(), r.level, r.status.c_str());
                continue;
            }
            std::printf("  %-10s %5d %10.4g %9.4g %8lld %9.3g %14.6g %10.2e %9.6f %9.2e\n",
                        r.ladder.c_str(), r.level, r.dt * 1e9, r.sphere_radius * 1e3,
                        static_cast<long long>(r.steps), r.wall_time, r.wear_volume * 1e9,
                        r.error_wear_volume, r.cor, r.energy_balance_error);
        }
        if (!l->rungs.empty())
            std::printf("  %-10s reference WV %.8g mm^3 (%s), observed order %s\n",
                        l->rungs.front().ladder.c_str(), l->reference_wear_volume * 1e9,
                        l->richardson ? "Richardson" : "finest rung",
                        std::isfinite(l->observed_order) ? num(l->observed_order).c_str() : "-");
    }
}

}  // namespace

CLI::App* add_converge_command(CLI::App& app, ConvergeCommandOptions& o) {
    CLI::App* cmd = app.add_subcommand(
        "converge", "error against run time: ladders of time steps and surface resolutions");
    cmd->add_option("scene", o.scene, "scene file (TOML), an impact")->required();
    cmd->add_option("--set", o.sets, "override a scene key (repeatable)")->type_name("KEY=VALUE");
    cmd->add_option("--out,-o", o.out, "output directory (default: wearsim_out/<stem>_converge)");
    cmd->add_option("--dt-levels", o.dt_levels, "time-step rungs, halving (default 5)");
    cmd->add_option("--resolution-levels", o.resolution_levels,
                    "resolution rungs, r_s and d / sqrt(2) each (default 3)");
    cmd->add_option("--aims", o.aims, "aim points averaged per rung (default 0: the scene's aim)");
    cmd->add_option("--threads", o.threads, "threads (default: all cores)");
    cmd->add_flag("!--no-plot", o.plot, "do not draw converge.png");
    return cmd;
}

int run_converge_command(const ConvergeCommandOptions& o) {
    std::vector<Override> overrides;
    for (const std::string& s : o.sets) overrides.push_back(parse_override(s));
    const Scene scene = load_scene(o.scene, overrides);
    const std::filesystem::path out =
        o.out.empty() ? std::filesystem::path("wearsim_out") / (o.scene.stem().string() + "_converge")
                      : o.out;
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) throw InputError("--out", out.string(), "a directory that can be created");
    ConvergeOptions options;
    options.dt_levels = o.dt_levels;
    options.resolution_levels = o.resolution_levels;
    options.aims = o.aims;
    options.threads = o.threads;
    const ConvergeStudy study = run_convergence(scene, options);
    write_csv(out / "converge.csv", study);
    std::printf("wearsim converge: %s (%d aims per rung)\n", o.scene.string().c_str(),
                o.aims > 0 ? o.aims : 1);
    print_table(study);
    if (o.plot) write_plot(out, study, o.scene.stem().string() + ": error against run time");
    std::printf("  results in %s (converge.csv%s)\n", out.string().c_str(),
                o.plot ? ", converge.png" : "");
    return 0;
}

}  // namespace wearsim::cli
