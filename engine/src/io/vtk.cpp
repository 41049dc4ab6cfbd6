// VTK XML writers (wearsim/vtk.hpp): ASCII UnstructuredGrid, PolyData and a ParaView
// collection, written through OutputFile. No VTK library: the format is a few XML elements
// (https://docs.vtk.org/en/latest/design_documents/VTKFileFormats.html, "XML File Formats");
// the tests read the files back with VTK's own reader (tests/vtk/check_vtk.py).
#include "wearsim/vtk.hpp"

#include <cstdio>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "model/clump.hpp"
#include "util/files.hpp"
#include "util/text.hpp"

namespace wearsim {

namespace fs = std::filesystem;

namespace {

using detail::shortest_number;

// Values per line in a DataArray (any number is valid XML; this keeps lines short).
constexpr std::size_t kPerLine = 6;

void open_array(std::string& x, std::string_view type, std::string_view name, int components) {
    x += "        <DataArray type=\"";
    x += type;
    x += '"';
    if (!name.empty()) (x += " Name=\"") += name, x += '"';
    if (components > 1) x += " NumberOfComponents=\"" + std::to_string(components) + '"';
    x += " format=\"ascii\">\n";
}

template <class Get>
void data_array(std::string& x, std::string_view type, std::string_view name, int components,
                std::size_t n, Get&& get) {
    open_array(x, type, name, components);
    for (std::size_t i = 0; i < n; ++i) {
        x += (i % kPerLine == 0) ? "          " : " ";
        x += get(i);
        if (i % kPerLine == kPerLine - 1 || i + 1 == n) x += '\n';
    }
    x += "        </DataArray>\n";
}

void float_array(std::string& x, std::string_view name, const std::vector<double>& v) {
    data_array(x, "Float64", name, 1, v.size(), [&](std::size_t i) { return shortest_number(v[i]); });
}

std::string head(std::string_view type) {
    return "<?xml version=\"1.0\"?>\n<VTKFile type=\"" + std::string(type) +
           "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
}

void field_value(std::string& x, std::string_view type, std::string_view name, const std::string& v) {
    x += "      <DataArray type=\"";
    x += type;
    x += "\" Name=\"";
    x += name;
    x += "\" NumberOfTuples=\"1\" format=\"ascii\">" + v + "</DataArray>\n";
}

void write(const fs::path& file, const std::string& text) { detail::write_text_file(file, text); }

// A curved target's surface.vtu (docs/vtk.md, "Curved targets"): the sites, then the border of
// unstored corners, as points; the triangles, and a VTK_VERTEX for each point in none.
void write_curved_surface_vtu(const fs::path& file, const SurfaceSnapshot& s, double sphere_radius,
                              double time, std::int64_t step) {
    const std::size_t n = s.x.size();
    const SurfaceSnapshot::Border& g = s.border;
    const std::size_t m = g.x.size(), np = n + m;
    if (s.y.size() != n || s.z.size() != n || s.z0.size() != n || s.depth_normal.size() != n ||
        s.depth_scratch.size() != n || s.nx.size() != n || s.ny.size() != n || s.nz.size() != n ||
        s.area.size() != n || s.displacement.size() != n || !s.elastic_depth_at_max_load.empty() ||
        g.y.size() != m || g.z.size() != m || g.nx.size() != m || g.ny.size() != m ||
        g.nz.size() != m || g.area.size() != m || s.triangles.size() % 3 != 0)
        throw std::invalid_argument("write_surface_vtu: the snapshot's arrays differ in length");
    const std::size_t triangles = s.triangles.size() / 3;
    std::vector<std::uint8_t> used(np, 0);
    for (const std::int64_t k : s.triangles) {
        if (k < 0 || static_cast<std::size_t>(k) >= np)
            throw std::invalid_argument("write_surface_vtu: a triangle's corner is not a point");
        used[static_cast<std::size_t>(k)] = 1;
    }
    std::vector<std::int64_t> lone;  // points in no triangle
    for (std::size_t i = 0; i < np; ++i)
        if (!used[i]) lone.push_back(static_cast<std::int64_t>(i));
    const std::size_t cells = triangles + lone.size();
    // point i: site i (i < n), else border site i - n (undisturbed: no displacement)
    const auto site = [&](const std::vector<double>& a, const std::vector<double>& b) {
        return [&a, &b, n](std::size_t i) { return i < n ? a[i] : b[i - n]; };
    };
    const auto x = site(s.x, g.x), y = site(s.y, g.y), z = site(s.z, g.z);
    const auto z0 = site(s.z0, g.z), nx = site(s.nx, g.nx), ny = site(s.ny, g.ny), nz = site(s.nz, g.nz);
    const auto area = site(s.area, g.area);
    const auto or_zero = [n](const std::vector<double>& a) {
        return [&a, n](std::size_t i) { return i < n ? a[i] : 0.0; };
    };
    const auto displacement = or_zero(s.displacement);
    const auto scalar = [&](std::string& out, std::string_view name, const auto& get) {
        data_array(out, "Float64", name, 1, np, [&](std::size_t i) { return shortest_number(get(i)); });
    };
    const auto vector = [&](std::string& out, std::string_view name, const auto& get) {
        data_array(out, "Float64", name, 3, 3 * np, [&](std::size_t k) { return shortest_number(get(k / 3, k % 3)); });
    };
    std::string o = head("UnstructuredGrid");
    o += "  <UnstructuredGrid>\n    <FieldData>\n";
    field_value(o, "Float64", "TimeValue", shortest_number(time));
    field_value(o, "Int64", "step", std::to_string(step));
    o += "    </FieldData>\n";
    o += "    <Piece NumberOfPoints=\"" + std::to_string(np) + "\" NumberOfCells=\"" +
         std::to_string(cells) + "\">\n";
    o += "      <PointData Scalars=\"displacement_m\" Vectors=\"displacement_vector_m\" "
         "Normals=\"normal\">\n";
    scalar(o, "displacement_m", displacement);
    // the site's move along -n_i: -s_i n_i (its centre now minus its start, to rounding)
    vector(o, "displacement_vector_m", [&](std::size_t i, std::size_t c) {
        return -(displacement(i) * (c == 0 ? nx(i) : c == 1 ? ny(i) : nz(i)));
    });
    vector(o, "normal", [&](std::size_t i, std::size_t c) { return c == 0 ? nx(i) : c == 1 ? ny(i) : nz(i); });
    scalar(o, "area_m2", area);
    data_array(o, "UInt8", "stored", 1, np, [n](std::size_t i) { return std::string(i < n ? "1" : "0"); });
    scalar(o, "depth_m", [&](std::size_t i) { return z0(i) - z(i); });  // surface.csv's depth
    scalar(o, "z0_m", z0);
    const std::string r = shortest_number(sphere_radius);
    data_array(o, "Float64", "radius_m", 1, np, [&](std::size_t) { return r; });
    scalar(o, "depth_normal_m", or_zero(s.depth_normal));
    scalar(o, "depth_scratch_m", or_zero(s.depth_scratch));
    o += "      </PointData>\n      <Points>\n";
    vector(o, "", [&](std::size_t i, std::size_t c) { return c == 0 ? x(i) : c == 1 ? y(i) : z(i); });
    o += "      </Points>\n      <Cells>\n";
    data_array(o, "Int64", "connectivity", 1, 3 * triangles + lone.size(), [&](std::size_t i) {
        return std::to_string(i < 3 * triangles ? s.triangles[i] : lone[i - 3 * triangles]);
    });
    data_array(o, "Int64", "offsets", 1, cells, [&](std::size_t i) {
        return std::to_string(i < triangles ? 3 * (i + 1) : 3 * triangles + (i - triangles) + 1);
    });
    data_array(o, "UInt8", "types", 1, cells, [&](std::size_t i) {  // VTK_TRIANGLE, VTK_VERTEX
        return std::string(i < triangles ? "5" : "1");
    });
    o += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    write(file, o);
}

}  // namespace

void write_surface_vtu(const fs::path& file, const SurfaceSnapshot& s, double sphere_radius,
                       double time, std::int64_t step) {
    if (s.curved) return write_curved_surface_vtu(file, s, sphere_radius, time, step);
    const std::size_t n = s.x.size();
    const bool split = !s.depth_normal.empty(), elastic = !s.elastic_depth_at_max_load.empty();
    if (s.y.size() != n || s.z.size() != n || s.z0.size() != n ||
        (split && (s.depth_normal.size() != n || s.depth_scratch.size() != n)) ||
        (elastic && s.elastic_depth_at_max_load.size() != n))
        throw std::invalid_argument("write_surface_vtu: the snapshot's arrays differ in length");
    std::string x = head("UnstructuredGrid");
    x += "  <UnstructuredGrid>\n    <FieldData>\n";
    field_value(x, "Float64", "TimeValue", shortest_number(time));
    field_value(x, "Int64", "step", std::to_string(step));
    x += "    </FieldData>\n";
    x += "    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfCells=\"" +
         std::to_string(n) + "\">\n";
    x += "      <PointData Scalars=\"depth_m\">\n";
    std::vector<double> depth(n);
    for (std::size_t i = 0; i < n; ++i) depth[i] = s.z0[i] - s.z[i];  // surface.csv's depth
    float_array(x, "depth_m", depth);
    float_array(x, "z0_m", s.z0);
    const std::string r = shortest_number(sphere_radius);
    data_array(x, "Float64", "radius_m", 1, n, [&](std::size_t) { return r; });
    if (split) {
        float_array(x, "depth_normal_m", s.depth_normal);
        float_array(x, "depth_scratch_m", s.depth_scratch);
    }
    if (elastic) float_array(x, "elastic_depth_at_max_load_m", s.elastic_depth_at_max_load);
    x += "      </PointData>\n      <Points>\n";
    data_array(x, "Float64", "", 3, 3 * n, [&](std::size_t k) {
        const std::vector<double>& c = k % 3 == 0 ? s.x : k % 3 == 1 ? s.y : s.z;
        return shortest_number(c[k / 3]);
    });
    x += "      </Points>\n      <Cells>\n";
    data_array(x, "Int64", "connectivity", 1, n, [](std::size_t i) { return std::to_string(i); });
    data_array(x, "Int64", "offsets", 1, n, [](std::size_t i) { return std::to_string(i + 1); });
    data_array(x, "UInt8", "types", 1, n, [](std::size_t) { return std::string("1"); });  // VTK_VERTEX
    x += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    write(file, x);
}

void write_trajectory_vtp(const fs::path& file, const std::vector<HistorySample>& h,
                          double projectile_radius) {
    const std::size_t n = h.size();
    std::string x = head("PolyData");
    x += "  <PolyData>\n    <FieldData>\n";
    field_value(x, "Float64", "projectile_radius_m", shortest_number(projectile_radius));
    x += "    </FieldData>\n";
    x += "    <Piece NumberOfPoints=\"" + std::to_string(n) +
         "\" NumberOfVerts=\"0\" NumberOfLines=\"" + (n > 0 ? "1" : "0") +
         "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    x += "      <PointData Scalars=\"time_s\" Vectors=\"velocity_m_per_s\">\n";
    data_array(x, "Float64", "time_s", 1, n, [&](std::size_t i) { return shortest_number(h[i].time); });
    data_array(x, "Int64", "step", 1, n, [&](std::size_t i) { return std::to_string(h[i].step); });
    const auto vector = [&](std::string_view name, std::array<double, 3> HistorySample::*v) {
        data_array(x, "Float64", name, 3, 3 * n,
                   [&](std::size_t k) { return shortest_number((h[k / 3].*v)[k % 3]); });
    };
    vector("velocity_m_per_s", &HistorySample::velocity);
    vector("angular_velocity_rad_per_s", &HistorySample::angular_velocity);
    vector("force_N", &HistorySample::force);
    data_array(x, "Int32", "contacts", 1, n, [&](std::size_t i) { return std::to_string(h[i].contacts); });
    data_array(x, "Float64", "wear_volume_m3", 1, n,
               [&](std::size_t i) { return shortest_number(h[i].wear_volume); });
    x += "      </PointData>\n      <Points>\n";
    vector("", &HistorySample::position);
    x += "      </Points>\n      <Lines>\n";
    data_array(x, "Int64", "connectivity", 1, n, [](std::size_t i) { return std::to_string(i); });
    data_array(x, "Int64", "offsets", 1, n > 0 ? 1 : 0, [&](std::size_t) { return std::to_string(n); });
    x += "      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
    write(file, x);
}

void write_clump_vtp(const fs::path& file, const std::vector<HistorySample>& h,
                     const std::vector<std::array<double, 3>>& body, const std::vector<double>& radii) {
    if (radii.size() != body.size())
        throw std::invalid_argument("write_clump_vtp: centres and radii differ in length");
    const std::size_t n = h.size(), spheres = body.size(), points = n * spheres;
    // point p = k n + i: sphere k at sample i (a line per sphere is a run of points)
    std::vector<std::array<double, 3>> at(points);
    for (std::size_t i = 0; i < n; ++i) {
        const auto& [w, qx, qy, qz] = h[i].orientation;
        // R(q) of the unit quaternion (w, x, y, z)
        const double r[3][3] = {{1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - w * qz), 2 * (qx * qz + w * qy)},
                                {2 * (qx * qy + w * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - w * qx)},
                                {2 * (qx * qz - w * qy), 2 * (qy * qz + w * qx), 1 - 2 * (qx * qx + qy * qy)}};
        for (std::size_t k = 0; k < spheres; ++k)
            for (int c = 0; c < 3; ++c)
                at[k * n + i][c] = h[i].position[c] + r[c][0] * body[k][0] + r[c][1] * body[k][1] +
                                   r[c][2] * body[k][2];
    }
    std::string x = head("PolyData");
    x += "  <PolyData>\n";
    x += "    <Piece NumberOfPoints=\"" + std::to_string(points) +
         "\" NumberOfVerts=\"0\" NumberOfLines=\"" + std::to_string(n > 0 ? spheres : 0) +
         "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    x += "      <PointData Scalars=\"radius_m\">\n";
    data_array(x, "Float64", "time_s", 1, points, [&](std::size_t p) { return shortest_number(h[p % n].time); });
    data_array(x, "Int64", "step", 1, points, [&](std::size_t p) { return std::to_string(h[p % n].step); });
    data_array(x, "Int32", "sphere", 1, points, [&](std::size_t p) { return std::to_string(p / n); });
    data_array(x, "Float64", "radius_m", 1, points, [&](std::size_t p) { return shortest_number(radii[p / n]); });
    x += "      </PointData>\n      <Points>\n";
    data_array(x, "Float64", "", 3, 3 * points, [&](std::size_t c) { return shortest_number(at[c / 3][c % 3]); });
    x += "      </Points>\n      <Lines>\n";
    data_array(x, "Int64", "connectivity", 1, n > 0 ? points : 0, [](std::size_t p) { return std::to_string(p); });
    data_array(x, "Int64", "offsets", 1, n > 0 ? spheres : 0,
               [&](std::size_t k) { return std::to_string((k + 1) * n); });
    x += "      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
    write(file, x);
}

void write_pvd(const fs::path& file, const std::vector<VtkSeriesEntry>& entries) {
    std::string x = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
                    "byte_order=\"LittleEndian\">\n  <Collection>\n";
    for (const VtkSeriesEntry& e : entries)
        x += "    <DataSet timestep=\"" + shortest_number(e.time) + "\" group=\"\" part=\"0\" file=\"" +
             e.file + "\"/>\n";
    x += "  </Collection>\n</VTKFile>\n";
    write(file, x);
}

VtkRecorder::VtkRecorder(fs::path dir, const Scene& scene, HistoryObserver* next)
    : dir_(std::move(dir)), next_(next),
      // (the lattice "auto" chose, or the finest rung of "limit", whose history this records)
      sphere_radius_(resolve_lattice(scene).surface.sphere_radius),
      projectile_radius_(scene.projectile.radius), every_(scene.run.vtk_every) {
    if (detail::is_clump(scene)) {
        const detail::ClumpBody body = detail::make_clump(scene);
        for (std::size_t k = 0; k < body.centre.size(); ++k) {
            clump_centres_.push_back({body.centre[k].x(), body.centre[k].y(), body.centre[k].z()});
            clump_radii_.push_back(body.radius[k]);
        }
    }
}

void VtkRecorder::on_sample(const HistorySample& sample) {
    samples_.push_back(sample);
    if (next_) next_->on_sample(sample);
}

void VtkRecorder::on_surface(std::int64_t step, double time, const SurfaceSnapshot& surface) {
    char name[40];
    std::snprintf(name, sizeof name, "surface_%06zu.vtu", series_.size());
    write_surface_vtu(dir_ / name, surface, sphere_radius_, time, step);
    series_.push_back({time, name});
    write_pvd(dir_ / "surface.pvd", series_);  // after the file it names: always readable
}

void VtkRecorder::finish(const ImpactResult& result) {
    const double time = result.end_time;
    write_surface_vtu(dir_ / "surface.vtu", result.surface, result.resolution.sphere_radius, time,
                      result.steps);
    write_trajectory_vtp(dir_ / "trajectory.vtp", samples_, projectile_radius_);
    if (!clump_radii_.empty()) write_clump_vtp(dir_ / "clump.vtp", samples_, clump_centres_, clump_radii_);
}

std::vector<std::string> VtkRecorder::files() const {
    std::vector<std::string> f{"surface.vtu", "trajectory.vtp"};
    if (!clump_radii_.empty()) f.push_back("clump.vtp");
    if (!series_.empty()) f.push_back("surface.pvd + " + std::to_string(series_.size()) + " surface_*.vtu");
    return f;
}

void remove_vtk_files(const fs::path& dir) {
    std::error_code ec;
    for (const char* name : {"surface.vtu", "trajectory.vtp", "surface.pvd", "clump.vtp"}) fs::remove(dir / name, ec);
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.starts_with("surface_") && name.ends_with(".vtu")) fs::remove(it->path(), ec);
    }
}

}  // namespace wearsim
