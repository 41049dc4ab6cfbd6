// `wearsim converge SCENE.toml [--set k=v]... [--out DIR] [--dt-levels N]
//                  [--resolution-levels N] [--aims N] [--threads N] [--no-plot]`:
// error against run time of an impact or a scratch scene (wearsim/converge.hpp):
// DIR/converge.csv (columns: docs/accuracy.md, "Error against run time"), DIR/converge.png.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "util/files.hpp"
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

// One row per rung. Columns that do not apply to the scene's kind are empty (NaN): cor,
// rebound_angle_deg for a scratch; wear_rate, lateral_force, depth for an impact.
void write_csv(const std::filesystem::path& file, const ConvergeStudy& study) {
    detail::OutputFile file_out(file);
    std::ofstream& out = file_out.stream();
    auto cell = [](double v) { return std::isfinite(v) ? num(v) : std::string(); };
    auto count = [](std::optional<int> v) { return v ? std::to_string(*v) : std::string(); };
    out << "ladder,level,load,dt,sphere_radius,spacing,rows,columns,aims,steps,wall_time,"
           "wear_volume,wear_volume_se,cor,rebound_angle_deg,wear_rate,lateral_force,depth,"
           "energy_balance_error,error_wear_volume,error_cor,error_rebound_angle,"
           "error_wear_rate,error_lateral_force,error_depth,wear_volume_normal,"
           "wear_volume_scratch,deviation_angle_deg,estimated_error,error_wear_volume_normal,"
           "error_wear_volume_scratch,error_deviation_angle,status\n";
    for (const ConvergeLadder& l : study.ladders)
        for (const ConvergeRung& r : l.rungs)
            out << r.ladder << ',' << r.level << ',' << num(r.load) << ',' << num(r.dt) << ','
                << num(r.sphere_radius) << ',' << num(r.spacing) << ',' << count(r.rows) << ','
                << count(r.columns) << ',' << r.aims << ',' << r.steps << ',' << num(r.wall_time) << ','
                << num(r.wear_volume) << ',' << num(r.wear_volume_se) << ',' << cell(r.cor) << ','
                << cell(r.rebound_angle_deg) << ',' << cell(r.wear_rate) << ','
                << cell(r.lateral_force) << ',' << cell(r.depth) << ','
                << num(r.energy_balance_error) << ',' << cell(r.error_wear_volume) << ','
                << cell(r.error_cor) << ',' << cell(r.error_rebound_angle) << ','
                << cell(r.error_wear_rate) << ',' << cell(r.error_lateral_force) << ','
                << cell(r.error_depth) << ',' << cell(r.wear_volume_normal) << ','
                << cell(r.wear_volume_scratch) << ',' << cell(r.deviation_angle_deg) << ','
                << cell(r.estimated_error) << ',' << cell(r.error_wear_volume_normal) << ','
                << cell(r.error_wear_volume_scratch) << ',' << cell(r.error_deviation_angle)
                << ",\"" << r.status << "\"\n";
    file_out.commit();
}

double main_error(const ConvergeLadder& l, const ConvergeRung& r) {
    return l.quantity == "wear_rate" ? r.error_wear_rate : r.error_wear_volume;
}

std::string ladder_label(const ConvergeLadder& l) {
    std::string label = l.name == "dt" ? "time step halved" : "r_s and d / sqrt(2)";
    if (l.load > 0) label += ", " + num(l.load / 1e3) + " kN";
    return label;
}

// Relative error of the main quantity (WV, or WV/x for a scratch) against wall time, log-log,
// one line per ladder.
void write_plot(const std::filesystem::path& dir, const ConvergeStudy& study,
                const std::string& title, bool scratch) {
    const auto script = dir / "converge.gp";
    std::ofstream gp(script);
    gp << "set terminal pngcairo size 800,540 font 'DejaVu Sans,11'\n"
       << "set output '" << (dir / "converge.png").string() << "'\n"
       << "set title \"" << title << "\" noenhanced\nset logscale xy\nset grid\n"
       << (scratch ? "set xlabel 'wall time per rung [s] (indentation + scratch)'\n"
                   : "set xlabel 'wall time per rung [s] (all aims)'\n")
       << (scratch ? "set ylabel 'relative error of the wear volume per distance'\n"
                   : "set ylabel 'relative error of the wear volume'\n")
       << "set key top right\n";
    std::string plots;
    int n = 0;
    for (const ConvergeLadder& l : study.ladders) {
        std::string data;
        for (const ConvergeRung& r : l.rungs)
            if (r.status == "ok" && std::isfinite(main_error(l, r)) && main_error(l, r) > 0)
                data += num(r.wall_time) + " " + num(main_error(l, r)) + "\n";
        if (data.empty()) continue;
        const std::string name = "l" + std::to_string(n);
        gp << "$" << name << " << EOD\n" << data << "EOD\n";
        const std::string order = std::isfinite(l.observed_order)
                                      ? " (order " + num(std::round(l.observed_order * 100) / 100) + ")"
                                      : "";
        plots += (n++ ? ", " : "") + std::string("$") + name +
                 " using 1:2 with linespoints lw 2 pt 7 title '" + ladder_label(l) + order + "'";
    }
    if (n == 0) return;  // nothing to draw (a single rung per ladder, or exact agreement)
    gp << "plot " << plots << "\n";
    gp.close();
    run_gnuplot(script);
}

void print_reference(const ConvergeLadder& l, double unit, const char* unit_name) {
    std::printf("  %-10s reference %s %.8g %s (%s), observed order %s\n", l.name.c_str(),
                l.quantity == "wear_rate" ? "WV/x" : "WV", l.reference * unit, unit_name,
                l.richardson ? "Richardson" : "finest rung",
                std::isfinite(l.observed_order) ? num(l.observed_order).c_str() : "-");
    // every other quantity's limit (SI)
    for (std::size_t k = 1; k < l.limits.size(); ++k) {
        const ConvergeLimit& q = l.limits[k];
        std::printf("  %-10s   limit of %-20s %.8g (%s%s)\n", "", q.quantity.c_str(), q.value,
                    q.richardson ? "Richardson, order " : "finest rung",
                    q.richardson ? num(q.observed_order).c_str() : "");
    }
}

// Each quantity of the resolution ladder against r_s, with its limit as a line: how far the
// paper's lattice is from the model's answer, one panel per quantity.
void write_quantity_plot(const std::filesystem::path& dir, const ConvergeStudy& study,
                         const std::string& title) {
    const ConvergeLadder* l = nullptr;
    for (const ConvergeLadder& x : study.ladders)
        if (x.name == "resolution" && x.rungs.size() >= 2) l = &x;
    if (!l) return;
    struct Panel {
        const char* quantity;
        double ConvergeRung::*value;
        double scale;
        const char* label;
    };
    const Panel panels[] = {{"wear_volume", &ConvergeRung::wear_volume, 1e9, "WV [mm^3]"},
                            {"wear_volume_normal", &ConvergeRung::wear_volume_normal, 1e9,
                             "WV, normal part [mm^3]"},
                            {"wear_volume_scratch", &ConvergeRung::wear_volume_scratch, 1e9,
                             "WV, scratch part [mm^3]"},
                            {"cor", &ConvergeRung::cor, 1.0, "COR"},
                            {"deviation_angle_deg", &ConvergeRung::deviation_angle_deg, 1.0,
                             "deviation angle [deg]"},
                            {"", &ConvergeRung::estimated_error, 1.0,
                             "estimated WV error (rule)"}};
    const auto script = dir / "converge_quantities.gp";
    std::ofstream gp(script);
    gp << "set terminal pngcairo size 1200,700 font 'DejaVu Sans,10'\n"
       << "set output '" << (dir / "converge_quantities.png").string() << "'\n"
       << "set multiplot layout 2,3 title \"" << title
       << ": the resolution ladder (points) and each limit (line)\" noenhanced\n"
       << "set logscale x\nset grid\nset xlabel 'r_s [um]'\nunset key\n";
    for (const Panel& p : panels) {
        std::string data;
        for (const ConvergeRung& r : l->rungs)
            if (r.status == "ok" && std::isfinite(r.*p.value))
                data += num(r.sphere_radius * 1e6) + " " + num(r.*p.value * p.scale) + "\n";
        gp << "set ylabel '" << p.label << "'\n";
        if (data.empty()) {
            gp << "plot NaN\n";
            continue;
        }
        gp << "$d << EOD\n" << data << "EOD\n";
        std::string limit;
        for (const ConvergeLimit& q : l->limits)
            if (q.quantity == p.quantity) limit = ", " + num(q.value * p.scale) + " with lines lw 2";
        gp << "plot $d using 1:2 with linespoints lw 2 pt 7" << limit << "\n";
    }
    gp << "unset multiplot\n";
    gp.close();
    run_gnuplot(script);
}

void print_impact_table(const ConvergeStudy& study) {
    std::printf("  %-10s %5s %10s %9s %8s %9s %14s %10s %9s %9s\n", "ladder", "level", "dt [ns]",
                "r_s [mm]", "steps", "wall [s]", "WV [mm^3]", "WV error", "COR", "balance");
    for (const ConvergeLadder& l : study.ladders) {
        for (const ConvergeRung& r : l.rungs) {
            if (r.status != "ok") {
                std::printf("  %-10s %5d  stopped: %s\n", r.ladder.c_str(), r.level, r.status.c_str());
                continue;
            }
            std::printf("  %-10s %5d %10.4g %9.4g %8lld %9.3g %14.6g %10.2e %9.6f %9.2e\n",
                        r.ladder.c_str(), r.level, r.dt * 1e9, r.sphere_radius * 1e3,
                        static_cast<long long>(r.steps), r.wall_time, r.wear_volume * 1e9,
                        r.error_wear_volume, r.cor, r.energy_balance_error);
        }
        if (!l.rungs.empty()) print_reference(l, 1e9, "mm^3");
    }
}

void print_scratch_table(const ConvergeStudy& study) {
    std::printf("  %-10s %8s %5s %8s %9s %8s %8s %12s %9s %10s %9s %9s %9s %9s\n", "ladder",
                "load [N]", "level", "dt [us]", "r_s [mm]", "steps", "wall [s]", "WV/x [mm^2]",
                "error", "F_x [N]", "error", "depth[um]", "error", "balance");
    for (const ConvergeLadder& l : study.ladders) {
        for (const ConvergeRung& r : l.rungs) {
            if (r.status != "ok") {
                std::printf("  %-10s %8.6g %5d  stopped: %s\n", r.ladder.c_str(), r.load, r.level,
                            r.status.c_str());
                continue;
            }
            std::printf("  %-10s %8.6g %5d %8.4g %9.4g %8lld %8.3g %12.6g %9.2e %10.6g %9.2e "
                        "%9.5g %9.2e %9.2e\n",
                        r.ladder.c_str(), r.load, r.level, r.dt * 1e6, r.sphere_radius * 1e3,
                        static_cast<long long>(r.steps), r.wall_time, r.wear_rate * 1e6,
                        r.error_wear_rate, r.lateral_force, r.error_lateral_force, r.depth * 1e6,
                        r.error_depth, r.energy_balance_error);
        }
        if (!l.rungs.empty()) print_reference(l, 1e6, "mm^3/mm");
    }
}

// With dt = "auto": does the auto step (rung 0 of the dt ladder) meet run.tolerance?
void print_auto_check(const Scene& scene, const ConvergeStudy& study) {
    if (scene.run.dt) return;
    for (const ConvergeLadder& l : study.ladders) {
        if (l.name != "dt" || l.rungs.size() < 3 || l.rungs.front().status != "ok") continue;
        const double e = main_error(l, l.rungs.front());
        std::printf("  dt = auto%s: %s error %.2e at dt %.4g s against tolerance %g: %s\n",
                    l.load > 0 ? (" at " + num(l.load) + " N").c_str() : "",
                    l.quantity == "wear_rate" ? "WV/x" : "WV", e, l.rungs.front().dt,
                    scene.run.tolerance, e <= scene.run.tolerance ? "meets it" : "misses it");
    }
}

}  // namespace

CLI::App* add_converge_command(CLI::App& app, ConvergeCommandOptions& o) {
    CLI::App* cmd = app.add_subcommand(
        "converge", "error against run time: ladders of time steps and surface resolutions");
    cmd->add_option("scene", o.scene, "scene file (TOML), an impact or a scratch")->required();
    cmd->add_option("--set", o.sets, "override a scene key; KEY= removes it (repeatable)")->type_name("KEY=VALUE");
    cmd->add_option("--out,-o", o.out, "output directory (default: wearsim_out/<stem>_converge)");
    cmd->add_option("--dt-levels", o.dt_levels, "time-step rungs, halving (default 5)");
    cmd->add_option("--resolution-levels", o.resolution_levels,
                    "resolution rungs, r_s and d / sqrt(2) each (default 3)");
    cmd->add_option("--aims", o.aims, "aim points averaged per rung (default 0: the scene's aim)");
    cmd->add_option("--threads", o.threads, "threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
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
    ConvergeOptions options;
    options.dt_levels = o.dt_levels;
    options.resolution_levels = o.resolution_levels;
    options.aims = o.aims;
    options.threads = o.threads;
    check_convergence_options(scene, options);  // before --out is made
    detail::prepare_output_directory(out);
    const ConvergeStudy study = run_convergence(scene, options);
    write_csv(out / "converge.csv", study);
    const std::string title = o.scene.stem().string() + ": error against run time";
    const char* plots = "";
    switch (scene.kind()) {
    case SceneKind::impact:
        std::printf("wearsim converge: %s (%d aims per rung)\n", o.scene.string().c_str(),
                    o.aims > 0 ? o.aims : 1);
        print_impact_table(study);
        print_auto_check(scene, study);
        if (o.plot) {
            write_plot(out, study, title, false);
            write_quantity_plot(out, study, o.scene.stem().string());
            plots = ", converge.png, converge_quantities.png";
        }
        break;
    case SceneKind::scratch:
        std::printf("wearsim converge: %s (scratch, %zu loads)\n", o.scene.string().c_str(),
                    scene.scratch->loads.size());
        print_scratch_table(study);
        print_auto_check(scene, study);
        if (o.plot) {
            write_plot(out, study, title, true);
            plots = ", converge.png";
        }
        break;
    case SceneKind::stream:  // refused by check_convergence_options
        throw std::logic_error("wearsim converge: a stream scene");
    }
    std::printf("  results in %s (converge.csv%s)\n", out.string().c_str(), plots);
    return 0;
}

}  // namespace wearsim::cli
