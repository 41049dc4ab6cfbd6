// Result files of a stream (SI units): stream.csv and summary.json (wearsim/stream.hpp).
#include <cerrno>
#include <cmath>
#include <numbers>
#include <string_view>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "util/files.hpp"
#include "io/summary_json.hpp"
#include "util/text.hpp"
#include "wearsim/error.hpp"
#include "wearsim/stream.hpp"

namespace wearsim {

std::string stream_csv_header(bool erosion_laws, bool build_up, bool tube, bool in_area,
                              bool ball) {
    std::string h = "impact,aim_x,aim_y,speed,angle_deg,radius,mass,wear_volume,wear_volume_normal,"
                    "wear_volume_scratch,cumulative_wear_volume,cumulative_mass,erosion_value,cor,"
                    "rebound_angle_deg,max_depth,ra,rq,steps,under_resolved";
    if (tube) h += ball ? ",local_angle_deg,polar_deg,azimuth_deg" : ",local_angle_deg,phi_deg";
    if (tube) h += ",contact_x,contact_y,contact_z";
    if (erosion_laws) h += ",finnie_volume,oka_volume,dnv_volume";
    if (build_up) h += ",displaced_volume,piled_volume,removed_volume";
    if (build_up && in_area) h += ",removed_in_area";
    return h;
}

std::string stream_csv_row(const StreamImpact& r, bool erosion_laws, bool build_up, bool tube,
                           bool in_area, bool ball) {
    using detail::append_csv;
    std::string line = std::to_string(r.impact);
    for (const double v : {r.aim_x, r.aim_y, r.speed, r.angle * 180.0 / std::numbers::pi,
                           r.radius, r.mass, r.wear_volume, r.wear_volume_normal,
                           r.wear_volume_scratch, r.cumulative_wear_volume, r.cumulative_mass,
                           r.cumulative_wear_volume / r.cumulative_mass, r.cor,
                           r.rebound_angle_deg, r.max_depth, r.ra, r.rq})
        append_csv(line, v);
    append_csv(line, r.steps);
    append_csv(line, std::int64_t{r.under_resolved});
    if (tube)
        for (const double v : {r.local_angle_deg, r.phi_deg}) append_csv(line, v);
    if (tube && ball) append_csv(line, r.azimuth_deg);
    if (tube)
        for (const double v : r.contact_point) append_csv(line, v);
    if (erosion_laws)
        for (const double v : {r.finnie_volume, r.oka_volume, r.dnv_volume}) append_csv(line, v);
    if (build_up)
        for (const double v : {r.displaced_volume, r.piled_volume, r.removed_volume})
            append_csv(line, v);
    if (build_up && in_area) append_csv(line, r.removed_in_area);
    return line + '\n';
}

StreamCsvWriter::StreamCsvWriter(const std::filesystem::path& file, bool erosion_laws,
                                 bool build_up, bool tube, bool in_area, bool ball)
    : file_(file), erosion_laws_(erosion_laws), build_up_(build_up), tube_(tube), in_area_(in_area),
      ball_(ball) {
    errno = 0;
    out_.open(file, std::ios::binary | std::ios::trunc);
    if (!out_) throw IoError("cannot write " + file.string() + ": " + detail::system_reason());
    out_ << stream_csv_header(erosion_laws_, build_up_, tube_, in_area_, ball_) << '\n';
}

void StreamCsvWriter::on_impact(const StreamImpact& row) {
    out_ << stream_csv_row(row, erosion_laws_, build_up_, tube_, in_area_, ball_);
    if (!out_) throw IoError("writing " + file_.string() + " failed: " + detail::system_reason());
}

void StreamCsvWriter::finish() {
    errno = 0;
    out_.flush();
    if (!out_) throw IoError("writing " + file_.string() + " failed: " + detail::system_reason());
}

std::string tube_wear_csv(const std::vector<TubeWearBin>& bins, bool erosion_laws, bool ball) {
    using detail::append_csv;
    std::string text = ball ? "polar_lo,polar_hi" : "phi_lo,phi_hi";
    text += ",displaced_volume,impacts,impact_wear_volume";
    if (erosion_laws) text += ",finnie_volume,oka_volume,dnv_volume";
    text += '\n';
    for (const TubeWearBin& b : bins) {
        std::string line;
        append_csv(line, b.phi_lo);
        line.erase(0, line.front() == ',' ? 1 : 0);
        append_csv(line, b.phi_hi);
        append_csv(line, b.displaced_volume);
        append_csv(line, b.impacts);
        append_csv(line, b.impact_wear_volume);
        if (erosion_laws)
            for (const double v : {b.finnie_volume, b.oka_volume, b.dnv_volume}) append_csv(line, v);
        text += line + '\n';
    }
    return text;
}

void write_tube_wear_csv(const std::filesystem::path& file, const std::vector<TubeWearBin>& bins,
                         bool erosion_laws, bool ball) {
    detail::write_text_file(file, tube_wear_csv(bins, erosion_laws, ball));
}

std::string stream_summary_json(const Scene& scene, const StreamSummary& s) {
    using Json = nlohmann::ordered_json;
    const auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
    Json j;
    j["wearsim_version"] = WEARSIM_VERSION;
    Json t;
    visit_stream_summary(s, [&](std::string_view name, auto v) {
        if constexpr (std::is_same_v<decltype(v), double>)
            t[std::string(name)] = number(v);
        else if (name == "incubation_impacts" && v < 0)
            t[std::string(name)] = nullptr;  // (not detected)
        else
            t[std::string(name)] = v;
        if (name == "erosion_value")  // the closed-form laws' beside it (stream.erosion_laws)
            visit_erosion_law_summary(s, [&](std::string_view law, double x) {
                t[std::string(law)] = number(x);
            });
    });
    if (s.build_up) {  // wear.build_up (docs/model.md, Build-up and removal)
        Json b = Json::object();
        visit_stream_build_up(*s.build_up, [&](const char* name, auto v) {
            if constexpr (std::is_same_v<decltype(v), double>)
                b[name] = number(v);
            else
                b[name] = v;
        });
        t["build_up"] = std::move(b);
    }
    if (s.tube) {  // a stream onto a tube or a ball (docs/shapes.md, "Streams onto a tube")
        const bool ball = scene.surface.shape == SurfaceShape::sphere;
        Json b = Json::object();
        b["radius"] = s.tube->radius;
        b[ball ? "polar_bin_deg" : "phi_bin_deg"] = s.tube->phi_bin_deg;
        b["wear_volume"] = number(s.tube->wear_volume);
        b["erosion_value"] = number(s.tube->erosion_value);
        b[ball ? "peak_polar_deg" : "peak_phi_deg"] = number(s.tube->peak_phi_deg);
        t[ball ? "sphere" : "tube"] = std::move(b);
    }
    t["wall_time"] = s.wall_time;
    j["stream"] = t;
    j["scene"] = scene_json(scene);
    return j.dump(2) + "\n";
}

}  // namespace wearsim
