// Result files of a run (SI units): summary.json, surface.csv, history.csv. Numbers are written
// so that they read back to the same doubles (JSON: shortest round-trip form; CSV: %.17g).
#include "wearsim/output.hpp"

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "wearsim/models.hpp"

namespace wearsim {

namespace {

using Json = nlohmann::ordered_json;  // keys in the order written, not sorted

Json vector_json(const std::array<double, 3>& v) { return Json::array({v[0], v[1], v[2]}); }

Json energy_json(const EnergyTerms& e) {
    Json j;
    j["kinetic_translational"] = e.kinetic_translational;
    j["kinetic_rotational"] = e.kinetic_rotational;
    j["strain_normal"] = e.strain_normal;
    j["strain_tangential"] = e.strain_tangential;
    j["friction"] = e.friction;
    j["wear"] = e.wear;
    j["external_work"] = e.external_work;
    j["stiffness_work"] = e.stiffness_work;
    j["total"] = e.total();
    return j;
}

// The scene in SI, with the key names of the scene file; dt is the time step actually used.
Json scene_json(const Scene& scene) {
    const SurfaceSpec& s = scene.surface;
    const ProjectileSpec& p = scene.projectile;
    Json surface;
    surface["sphere_radius"] = s.sphere_radius;
    surface["spacing"] = s.spacing;
    surface["rows"] = s.rows;
    surface["columns"] = s.columns;
    surface["hardness"] = s.hardness;
    surface["youngs_modulus"] = s.youngs_modulus;
    surface["poisson_ratio"] = s.poisson_ratio;
    surface["friction"] = s.friction;
    surface["shear_hardness_ratio"] = s.shear_hardness_ratio;

    // The particle's elastic constants as used: the surface's unless given (MODEL.md section 2).
    Json projectile;
    projectile["radius"] = p.radius;
    projectile["density"] = p.density;
    if (p.rigid)
        projectile["youngs_modulus"] = "rigid";
    else
        projectile["youngs_modulus"] = p.youngs_modulus.value_or(s.youngs_modulus);
    projectile["poisson_ratio"] = p.poisson_ratio.value_or(s.poisson_ratio);

    Json impact;
    impact["speed"] = scene.impact.speed;
    impact["angle"] = scene.impact.angle;
    impact["aim"] = Json::array({scene.impact.aim[0], scene.impact.aim[1]});

    Json run;
    run["dt"] = time_step(scene);
    run["dt_auto"] = !scene.run.dt.has_value();
    run["start_gap"] = scene.run.start_gap;
    run["max_steps"] = scene.run.max_steps;
    run["history_every"] = scene.run.history_every;

    Json j;
    j["contact"]["tangential"] = std::string(model_name(kTangentialLaws, scene.model.tangential));
    j["wear"]["flow_rule"] = std::string(model_name(kFlowRules, scene.model.flow_rule));
    j["surface"] = std::move(surface);
    j["projectile"] = std::move(projectile);
    j["impact"] = std::move(impact);
    j["run"] = std::move(run);
    return j;
}

std::ofstream open_for_writing(const std::filesystem::path& file) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    if (!out)
        throw std::runtime_error("cannot write " + file.string() + ": " + std::strerror(errno));
    return out;
}

void check_written(std::ofstream& out, const std::filesystem::path& file) {
    out.flush();
    if (!out) throw std::runtime_error("writing " + file.string() + " failed");
}

// Appends one CSV field: ",%.17g" (17 significant digits read back to the same double).
void append(std::string& line, double v) {
    char buf[40];
    const int n = std::snprintf(buf, sizeof buf, ",%.17g", v);
    line.append(buf, static_cast<std::size_t>(n));
}

void append(std::string& line, std::int64_t v) {
    char buf[32];
    const int n = std::snprintf(buf, sizeof buf, ",%" PRId64, v);
    line.append(buf, static_cast<std::size_t>(n));
}

}  // namespace

std::string summary_json(const Scene& scene, const ImpactResult& r) {
    Json j;
    j["wearsim_version"] = WEARSIM_VERSION;
    j["wear_volume"] = r.wear_volume;
    j["wear_volume_normal"] = r.wear_volume_normal;
    j["wear_volume_scratch"] = r.wear_volume_scratch;
    j["cor"] = r.cor;
    j["rebound_angle_deg"] = r.rebound_angle_deg;
    j["deviation_angle_deg"] = r.deviation_angle_deg;
    j["max_depth"] = r.max_depth;
    j["crater_depth"] = r.crater_depth;
    j["contact_time"] = r.contact_time;
    j["steps"] = r.steps;
    j["dt"] = r.dt;
    j["max_contacts"] = r.max_contacts;
    j["max_flowing_vertical"] = r.max_flowing_vertical;
    j["max_flowing_lateral"] = r.max_flowing_lateral;
    j["max_normal_force"] = r.max_normal_force;
    j["rebound_velocity"] = vector_json(r.rebound_velocity);
    j["rebound_angular_velocity"] = vector_json(r.rebound_angular_velocity);
    j["energy_initial"] = energy_json(r.energy_initial);
    j["energy_final"] = energy_json(r.energy_final);
    j["energy_balance_error"] = r.energy_balance_error;
    j["energy_balance_error_max"] = r.energy_balance_error_max;
    j["wall_time"] = r.wall_time;
    j["scene"] = scene_json(scene);
    return j.dump(2) + "\n";
}

void write_summary_json(const std::filesystem::path& file, const Scene& scene,
                        const ImpactResult& result) {
    std::ofstream out = open_for_writing(file);
    out << summary_json(scene, result);
    check_written(out, file);
}

void write_surface_csv(const std::filesystem::path& file, const SurfaceSnapshot& surface) {
    const std::size_t n = surface.x.size();
    if (surface.y.size() != n || surface.z.size() != n || surface.z0.size() != n)
        throw std::invalid_argument("write_surface_csv: x, y, z, z0 differ in length");
    std::ofstream out = open_for_writing(file);
    out << "index,x,y,z,z0,depth\n";
    std::string line;
    for (std::size_t i = 0; i < n; ++i) {
        line = std::to_string(i);
        append(line, surface.x[i]);
        append(line, surface.y[i]);
        append(line, surface.z[i]);
        append(line, surface.z0[i]);
        append(line, surface.z0[i] - surface.z[i]);
        line += '\n';
        out << line;
    }
    check_written(out, file);
}

HistoryCsvWriter::HistoryCsvWriter(const std::filesystem::path& file)
    : out_(open_for_writing(file)) {
    out_ << "step,time,x,y,z,vx,vy,vz,wx,wy,wz,fx,fy,fz,contacts,flowing_vertical,"
            "flowing_lateral,wear_volume,kinetic_translational,kinetic_rotational,"
            "strain_normal,strain_tangential,friction,wear,external_work,stiffness_work,"
            "energy_total\n";
}

void HistoryCsvWriter::on_sample(const HistorySample& s) {
    std::string line = std::to_string(s.step);
    append(line, s.time);
    for (const auto* v : {&s.position, &s.velocity, &s.angular_velocity, &s.force})
        for (double c : *v) append(line, c);
    append(line, std::int64_t{s.contacts});
    append(line, std::int64_t{s.flowing_vertical});
    append(line, std::int64_t{s.flowing_lateral});
    append(line, s.wear_volume);
    const EnergyTerms& e = s.energy;
    for (double v : {e.kinetic_translational, e.kinetic_rotational, e.strain_normal,
                     e.strain_tangential, e.friction, e.wear, e.external_work, e.stiffness_work,
                     e.total()})
        append(line, v);
    line += '\n';
    out_ << line;
    if (!out_) throw std::runtime_error("writing history.csv failed");
}

}  // namespace wearsim
