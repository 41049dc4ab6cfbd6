// Result files of a scratch scene (wearsim/scratch_output.hpp).
#include "wearsim/scratch_output.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "util/files.hpp"
#include "io/summary_json.hpp"
#include "util/text.hpp"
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
        Json one = {{"load", r.load},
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
                        {"resolution", resolution_json(r.resolution)},
                        {"steps", r.steps},
                        {"dt", r.dt},
                        {"wall_time", r.wall_time}};
        if (r.build_up) {  // wear.build_up (docs/model.md, Build-up and removal)
            Json b = Json::object();
            visit_build_up_volumes(*r.build_up, [&](const char* name, double v) { b[name] = v; });
            b["removed_rate"] = r.removed_rate;
            one["build_up"] = std::move(b);
        }
        list.push_back(std::move(one));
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

namespace {
// A CSV file of samples: the header and one row per sample from the sample's visitor.
template <class Sample, class Visit>
void write_samples_csv(const std::filesystem::path& file, const std::vector<Sample>& samples,
                       Visit&& visit) {
    detail::OutputFile file_out(file);
    std::ofstream& out = file_out.stream();
    std::string line;
    visit(Sample{}, [&](std::string_view name, auto) { (line += ',') += name; });
    out.write(line.data() + 1, static_cast<std::streamsize>(line.size() - 1)) << '\n';
    for (const Sample& s : samples) {
        line.clear();
        visit(s, [&](std::string_view, auto v) { detail::append_csv(line, v); });
        out.write(line.data() + 1, static_cast<std::streamsize>(line.size() - 1)) << '\n';
    }
    file_out.commit();
}
}  // namespace

void write_indentation_csv(const std::filesystem::path& file, const IndentationResult& r) {
    write_samples_csv(file, r.curve, [](const IndentationSample& s, auto&& f) { visit_indentation_sample(s, f); });
}

void write_scratch_csv(const std::filesystem::path& file, const ScratchResult& r) {
    write_samples_csv(file, r.samples, [](const ScratchSample& s, auto&& f) { visit_scratch_sample(s, f); });
}

}  // namespace wearsim
