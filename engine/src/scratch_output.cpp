// Result files of a scratch scene (wearsim/scratch_output.hpp).
#include "wearsim/scratch_output.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "files.hpp"
#include "summary_json.hpp"
#include "text.hpp"
#include "wearsim/error.hpp"
#include "wearsim/output.hpp"

namespace wearsim {
namespace {

using Json = nlohmann::ordered_json;

// NaN (no flow, no fit) is written as null: JSON has no NaN.
Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

}  // namespace

std::string scratch_file_name(double load, const std::string& extension) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "scratch_%.12gN", load);  // 5000 -> scratch_5000N
    return buf + extension;
}

std::string scratch_summary_json(const Scene& scene, const ScratchStudy& study) {
    Json j;
    j["wearsim_version"] = WEARSIM_VERSION;
    j["scene"] = scene_json(scene);
    const IndentationResult& in = study.indentation;
    j["indentation"] = {
        {"flow_onset_load", number_or_null(in.flow_onset_load)},
        {"flow_onset_depth", number_or_null(in.flow_onset_depth)},
        {"final_load", in.final_load},
        {"final_depth", in.final_depth},
        {"wear_volume", in.wear_volume},
        {"area_indented", in.area_indented},
        {"steps", in.steps},
        {"dt", in.dt},
        {"speed", scene.indentation->speed},
        {"energy_balance_error", in.energy_balance_error},
        {"wall_time", in.wall_time}};
    Json list = Json::array();
    for (const ScratchResult& r : study.scratches) {
        list.push_back({{"load", r.load},
                        {"wear_rate", r.wear_rate},
                        {"wear_rate_r_squared", r.wear_rate_r_squared},
                        {"fit_from", r.fit_from},
                        {"fit_to", r.fit_to},
                        {"fit_window_detected", r.fit_window_detected},
                        {"steady_depth", r.steady_depth},
                        {"mean_lateral_force", r.mean_lateral_force},
                        {"area_vertical", r.area_vertical},
                        {"area_lateral", r.area_lateral},
                        {"contact_area", r.contact_area},
                        {"wear_volume_added", r.wear_volume_added},
                        {"energy_balance_error", r.energy_balance_error},
                        {"steps", r.steps},
                        {"dt", r.dt},
                        {"wall_time", r.wall_time}});
    }
    j["scratch"] = list;
    const ShearHardnessFit& h = study.shear_hardness;
    j["shear_hardness"] = {{"value", number_or_null(h.value)},
                           {"r_squared", number_or_null(h.r_squared)},
                           {"intercept", h.intercept},
                           {"points", h.points},
                           {"threshold_load", number_or_null(h.threshold_load)},
                           {"mu_a_times_H", scene.surface.shear_hardness_ratio * scene.surface.hardness}};
    return j.dump(2) + "\n";
}

void write_indentation_csv(const std::filesystem::path& file, const IndentationResult& r) {
    detail::OutputFile file_out(file);
    std::ofstream& out = file_out.stream();
    out << "step,depth,force_z,area_indented,contact_area,wear_volume,contacts,flowing_vertical\n";
    for (const IndentationSample& s : r.curve) {
        std::string line = std::to_string(s.step);
        for (double v : {s.depth, s.force_z, s.area_indented, s.contact_area, s.wear_volume}) detail::append_csv(line, v);
        detail::append_csv(line, std::int64_t{s.contacts});
        detail::append_csv(line, std::int64_t{s.flowing_vertical});
        out << line << '\n';
    }
    file_out.commit();
}

void write_scratch_csv(const std::filesystem::path& file, const ScratchResult& r) {
    detail::OutputFile file_out(file);
    std::ofstream& out = file_out.stream();
    std::string header = "step,distance,depth,force_x,force_z,area_vertical,area_lateral,"
                         "area_contact,wear_volume,contacts,flowing_vertical,flowing_lateral";
    visit_energy_terms(EnergyTerms{}, [&](std::string_view name, double) {
        header += ',';
        header += name;
    });
    out << header << '\n';
    for (const ScratchSample& s : r.samples) {
        std::string line = std::to_string(s.step);
        for (double v : {s.distance, s.depth, s.force_x, s.force_z, s.area_vertical,
                         s.area_lateral, s.area_contact, s.wear_volume})
            detail::append_csv(line, v);
        for (int c : {s.contacts, s.flowing_vertical, s.flowing_lateral})
            detail::append_csv(line, std::int64_t{c});
        visit_energy_terms(s.energy, [&](std::string_view, double v) { detail::append_csv(line, v); });
        out << line << '\n';
    }
    file_out.commit();
}

}  // namespace wearsim
