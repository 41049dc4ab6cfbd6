// validate(): the ranges the model accepts (docs/model.md sections 1-4). Every check names the dotted
// scene key, the value (SI, with its unit) and what would have been accepted; the first bad
// value in file order (surface, projectile, impact, run) is reported.
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wearsim/error.hpp"
#include "wearsim/scene.hpp"
#include "model/clump.hpp"
#include "util/text.hpp"
#include "wearsim/kernels/curved_site.hpp"

namespace wearsim {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = std::numbers::pi / 2;  // the default normal-impact angle, exactly

std::string number(double v) { return detail::shortest_number(v); }

std::string with_unit(double v, std::string_view unit) {
    std::string s = number(v);
    if (!unit.empty()) (s += ' ') += unit;
    return s;
}

// Angles are shown in degrees, rounded to 12 digits: the value as the user wrote it
// ("100 deg"), not the rounding noise of the conversion to radians.
std::string degrees(double radians) {
    return detail::format_g(radians * (180.0 / kPi), 12) + " deg";
}


void require(bool ok, std::string_view key, const std::string& value, std::string_view expected) {
    if (!ok) throw InputError(std::string(key), value, std::string(expected));
}
// The same with the texts made only when the check fails: validate() runs before every impact
// of a sweep, where formatting numbers would cost more than a small impact's set-up.
template <class Value, class Expected>
    requires std::invocable<Value> && std::invocable<Expected>
void require(bool ok, std::string_view key, Value&& value, Expected&& expected) {
    if (!ok) throw InputError(std::string(key), std::string(value()), std::string(expected()));
}

void finite(std::string_view key, double v, std::string_view unit) {
    require(std::isfinite(v), key, [&] { return with_unit(v, unit); }, [] { return "a finite value"; });
}

void positive(std::string_view key, double v, std::string_view unit) {
    finite(key, v, unit);
    require(v > 0.0, key, [&] { return with_unit(v, unit); }, [] { return "a value > 0"; });
}

void non_negative(std::string_view key, double v, std::string_view unit) {
    finite(key, v, unit);
    require(v >= 0.0, key, [&] { return with_unit(v, unit); }, [] { return "a value >= 0"; });
}

// Open interval (-1, 0.5): the range of an isotropic elastic material's Poisson ratio.
void poisson(std::string_view key, double v) {
    finite(key, v, "");
    require(v > -1.0 && v < 0.5, key, [&] { return number(v); },
            [] { return "a Poisson ratio in (-1, 0.5)"; });
}

template <class Int>
void at_least(std::string_view key, Int v, Int lo) {
    require(v >= lo, key, [&] { return std::to_string(v); },
            [&] { return "an integer >= " + std::to_string(lo); });
}

// An aim point must be finite and on the patch (docs/model.md section 1 lattice), or the particle
// misses the surface.
void check_aim(std::string_view key, const std::array<double, 2>& aim, const SurfaceSpec& sf) {
    const auto text = [&] {
        return "[" + with_unit(aim[0], "m") + ", " + with_unit(aim[1], "m") + "]";
    };
    require(std::isfinite(aim[0]) && std::isfinite(aim[1]), key, text,
            [] { return "finite coordinates"; });
    if (sf.unbounded()) return;  // every point is on the unbounded lattice
    const int rows = *sf.rows, columns = *sf.columns;
    const double pitch = sf.spacing * std::sqrt(3.0) / 2.0;
    const double x0 = -(rows / 2) * pitch, x1 = (rows - 1 - rows / 2) * pitch;
    const double y0 = -(columns / 2) * sf.spacing;
    const double y1 = (columns - 1 - columns / 2) * sf.spacing + 0.5 * sf.spacing;
    const bool inside = aim[0] >= x0 && aim[0] <= x1 && aim[1] >= y0 && aim[1] <= y1;
    require(inside, key, text, [&] {
        return "a point on the surface patch, x in [" + with_unit(x0, "m") + ", " +
               with_unit(x1, "m") + "], y in [" + with_unit(y0, "m") + ", " +
               with_unit(y1, "m") + "]";
    });
}

// The [stream] table of a stream scene (docs/streams.md). On a finite patch the aims' region
// plus a particle radius must lie on the patch (the crater of an impact at the region's edge
// reaches about a contact radius, less than R_p, beyond its aim; the edge guard stops a run
// whose crater still reaches the edge).
void validate_stream(const Scene& scene) {
    const StreamSpec& st = *scene.stream;
    at_least<std::int64_t>("stream.impacts", st.impacts, 1);
    require(st.impacts <= 100'000'000, "stream.impacts", [&] { return std::to_string(st.impacts); },
            [] { return "at most 1e8 impacts"; });
    const auto area_text = [&] {
        return "[" + with_unit((*st.area)[0], "m") + ", " + with_unit((*st.area)[1], "m") + "]";
    };
    require(st.area.has_value() != st.jet_diameter.has_value(), st.area ? "stream.jet_diameter" : "stream.area",
            [&] { return st.area ? with_unit(*st.jet_diameter, "m") : std::string(); },
            [] { return std::string("exactly one of stream.area (a rectangle [\"4 mm\", \"4 mm\"]) "
                                    "and stream.jet_diameter (a Gaussian jet)"); });
    double half_x = 0, half_y = 0;
    if (st.area) {
        for (const double side : *st.area)
            require(std::isfinite(side) && side >= 0.0, "stream.area", area_text,
                    [] { return "two finite side lengths >= 0 (along x and y)"; });
        half_x = (*st.area)[0] / 2;
        half_y = (*st.area)[1] / 2;
    } else {
        positive("stream.jet_diameter", *st.jet_diameter, "m");
        half_x = half_y = *st.jet_diameter;  // aims are redrawn beyond 4 sigma = D (stream.cpp)
    }
    positive("stream.speed", st.speed, "m/s");
    const auto angle = [&] { return degrees(st.angle); };
    require(std::isfinite(st.angle) && st.angle > 0.0 && st.angle <= kHalfPi * (1.0 + 1e-12),
            "stream.angle", angle, [] {
                return "an angle in (0, 90] deg from the surface plane (90 deg is normal impact)";
            });
    non_negative("stream.speed_sd", st.speed_sd, "m/s");
    finite("stream.angle_sd", st.angle_sd, "rad");
    require(st.angle_sd >= 0.0, "stream.angle_sd", [&] { return degrees(st.angle_sd); },
            [] { return "a value >= 0"; });
    non_negative("stream.radius_sd", st.radius_sd, "m");
    at_least<std::int64_t>("stream.seed", st.seed, 0);
    require(!scene.surface.sphere_radius_limit, "surface.sphere_radius",
            [] { return std::string("limit"); }, [] {
                return std::string("a length in a stream scene (its impacts differ; extrapolate "
                                   "the mean impact with a single-impact scene)");
            });
    require(!scene.surface.sphere_radius_auto, "surface.sphere_radius",
            [] { return std::string("auto"); }, [] {
                return std::string("a length in a stream scene (its impacts differ; resolve the "
                                   "lattice of the mean impact with a single-impact scene first)");
            });
    if (!scene.surface.unbounded()) {
        const SurfaceSpec& sf = scene.surface;
        // (a clump's: its bounding radius R_b about the centre of mass)
        const double reach = detail::is_clump(scene) ? detail::make_clump(scene).bounding : scene.projectile.radius;
        const double margin = reach + 3.0 * st.radius_sd;
        const int rows = *sf.rows, columns = *sf.columns;
        const double pitch = sf.spacing * std::sqrt(3.0) / 2.0;
        const double x0 = -(rows / 2) * pitch, x1 = (rows - 1 - rows / 2) * pitch;
        const double y0 = -(columns / 2) * sf.spacing, y1 = (columns - 1 - columns / 2) * sf.spacing;
        const bool fits = -half_x - margin >= x0 && half_x + margin <= x1 &&
                          -half_y - margin >= y0 && half_y + margin <= y1;
        require(fits, st.area ? "stream.area" : "stream.jet_diameter",
                [&] { return st.area ? area_text() : with_unit(*st.jet_diameter, "m"); }, [&] {
                    return std::string("a region that lies, with a margin of ") +
                           (detail::is_clump(scene) ? "the clump's R_b" : "R_p") + " + 3 stream.radius_sd = " +
                           with_unit(margin, "m") + ", on the surface patch (x in [" +
                           with_unit(x0, "m") + ", " + with_unit(x1, "m") + "], y in [" +
                           with_unit(y0, "m") + ", " + with_unit(y1, "m") + "]; a jet's aims lie within one "
                           "jet diameter of the origin); or leave out surface.rows and surface.columns for "
                           "the unbounded lattice";
                });
    }
}

// The [indentation] and [scratch] tables of a scratch scene.
void validate_scratch(const Scene& scene) {
    const IndentationSpec& in = *scene.indentation;
    positive("indentation.speed", in.speed, "m/s");
    if (in.max_load) positive("indentation.max_load", *in.max_load, "N");
    if (in.dt) positive("indentation.dt", *in.dt, "s");
    non_negative("indentation.start_gap", in.start_gap, "m");
    check_aim("indentation.aim", in.aim, scene.surface);
    at_least("indentation.record_every", in.record_every, 1);

    const ScratchSpec& sc = *scene.scratch;
    require(!sc.loads.empty(), "scratch.loads", "[]", "at least one load");
    for (double l : sc.loads) positive("scratch.loads", l, "N");
    // Each load is one scratch and its files, scratch_<load>N (the load to 12 digits): a load
    // given twice overwrote its files and was fitted twice (H_l = 0 from one point, r^2 = 1).
    for (std::size_t i = 1; i < sc.loads.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            require(detail::format_g(sc.loads[i], 12) != detail::format_g(sc.loads[j], 12),
                    "scratch.loads", [&] { return with_unit(sc.loads[i], "N"); },
                    [&] { return "distinct loads (" + with_unit(sc.loads[j], "N") + " is given twice)"; });
    positive("scratch.speed", sc.speed, "m/s");
    require(sc.distance.has_value() != sc.duration.has_value(), "scratch.distance", "",
            "exactly one of scratch.distance and scratch.duration");
    if (sc.duration) positive("scratch.duration", *sc.duration, "s");
    if (sc.distance) positive("scratch.distance", *sc.distance, "m");
    if (sc.distance && !scene.surface.unbounded()) {
        // the indenter's centre must stay on the patch (the edge guard stops a run whose
        // contacts reach the edge)
        const double pitch = scene.surface.spacing * std::sqrt(3.0) / 2.0;
        const int rows = *scene.surface.rows;
        const double room = (rows - 1 - rows / 2) * pitch - in.aim[0];
        require(*sc.distance <= room, "scratch.distance", with_unit(*sc.distance, "m"),
                "a scratch that stays on the patch: at most " + with_unit(room, "m") +
                    " from the aim point (more surface.rows for a longer one)");
    }
    if (sc.fit_window) {
        // (not a structured binding: clang 14 cannot capture one in the lambda below)
        const double a = (*sc.fit_window)[0], b = (*sc.fit_window)[1];
        const auto window = [&] { return "[" + with_unit(a, "m") + ", " + with_unit(b, "m") + "]"; };
        require(std::isfinite(a) && std::isfinite(b) && a >= 0 && b > a, "scratch.fit_window",
                window, [] { return "[from, to] with 0 <= from < to (travelled distance)"; });
        // (a window past the end held no samples: the scratch ran, then the fit refused it)
        const double travel = sc.distance ? *sc.distance : sc.speed * *sc.duration;
        require(a < travel, "scratch.fit_window", window, [&] {
            return "a window that starts before the scratch ends, at " + with_unit(travel, "m") +
                   (sc.distance ? " (scratch.distance)" : " (scratch.speed * scratch.duration)");
        });
    }
    at_least("scratch.record_every", sc.record_every, 1);
    // Under a constant load the return map's large first moves kick the indenter: its energy
    // balance does not close and WV/x does not converge in dt (docs/accuracy.md, "Flow rules").
    require(scene.model.flow_rule == FlowRule::paper, "wear.flow_rule",
            detail::quote(model_name(kFlowRules, scene.model.flow_rule)),
            "\"paper\" in a scratch scene (\"return_map\" does not converge in the "
            "constant-load scratch: see docs/accuracy.md, Flow rules)");
    require(scene.execution.energy_balance, "run.energy_balance", "false",
            "true in a scratch scene (its stability guard is the energy balance)");
    require(!scene.run.vtk, "output.vtk", "true",
            "false in a scratch scene (VTK output is written for impacts so far)");
    require(scene.run.vtk_every == 0, "run.vtk_every", std::to_string(scene.run.vtk_every),
            "0 in a scratch scene (VTK output is written for impacts so far)");
}

}  // namespace

// wear.build_up, wear.removal, wear.critical_strain (docs/model.md, Build-up and removal).
static void validate_build_up(const Scene& scene) {
    const ModelSpec& m = scene.model;
    const auto quoted = [](auto table, auto model) {
        return [=] { return detail::quote(model_name(table, model)); };
    };
    if (m.removal != Removal::none)
        require(m.build_up == BuildUp::pile_up, "wear.removal", quoted(kRemovals, m.removal),
                [] { return std::string("\"none\" unless wear.build_up = \"pile_up\" (removal "
                                        "takes material that has piled up)"); });
    require(std::isfinite(m.critical_strain) && m.critical_strain > 0.0, "wear.critical_strain",
            [&] { return number(m.critical_strain); },
            [] { return std::string("a finite plastic strain > 0 (dimensionless)"); });
    if (m.removal_reference != RemovalReference::start_plane) {
        const auto ref = quoted(kRemovalReferences, m.removal_reference);
        require(m.removal == Removal::critical_strain ||
                    m.removal == Removal::cutting_and_critical_strain,
                "wear.removal_reference", ref, [] {
                    return std::string("\"start_plane\" unless wear.removal = \"critical_strain\" "
                                       "or \"cutting+critical_strain\" (it is the strain "
                                       "removal's reference)");
                });
        require(scene.surface.shape == SurfaceShape::flat, "wear.removal_reference", ref, [] {
            return std::string("\"start_plane\" on a curved or mesh target (the mean surface is "
                               "the flat lattice's)");
        });
    }
}

// surface.shape and surface.radius (docs/shapes.md): a radius for a curved target only, large
// enough against the lattice and the particle, and the protocols the curved step loops run so
// far (impacts of a sphere on the paper's local contacts), each refusal naming surface.shape.
static void validate_shape(const Scene& scene) {
    const SurfaceSpec& s = scene.surface;
    const std::string shape = detail::quote(model_name(kSurfaceShapes, s.shape));
    const bool mesh = s.shape == SurfaceShape::mesh;
    if (!mesh)
        require(!s.mesh, "surface.mesh", [&] { return detail::quote(*s.mesh); }, [&] {
            return "no value with surface.shape = " + shape +
                   " (the file is a mesh target's: surface.shape = \"mesh\")";
        });
    const bool height_map = s.shape == SurfaceShape::height_map;
    if (!height_map)
        require(!s.height_map, "surface.height_map", [&] { return detail::quote(*s.height_map); }, [&] {
            return "no value with surface.shape = " + shape +
                   " (the file is a height map target's: surface.shape = \"height_map\")";
        });
    if (!s.curved()) {
        require(!s.radius, "surface.radius", [&] { return with_unit(*s.radius, "m"); }, [] {
            return std::string("no value with surface.shape = \"flat\" (the default): the radius "
                               "is a cylinder's or a sphere's");
        });
        return;
    }
    if (mesh) {
        require(s.mesh.has_value(), "surface.mesh", [] { return std::string(); }, [] {
            return std::string("the name of an STL file with surface.shape = \"mesh\" (required "
                               "key is missing)");
        });
        require(!s.radius, "surface.radius", [&] { return with_unit(*s.radius, "m"); }, [] {
            return std::string("no value with surface.shape = \"mesh\" (the radius is a "
                               "cylinder's or a sphere's; a mesh's geometry is its file's)");
        });
        require(std::isfinite(s.mesh_scale) && s.mesh_scale >= 1e-50 && s.mesh_scale <= 1e50,
                "surface.mesh_scale", [&] { return with_unit(s.mesh_scale, "m"); }, [] {
                    return std::string("a length > 0, the file's unit (\"1 mm\" for a part drawn "
                                       "in millimetres; 1e-50 to 1e50 m)");
                });
    } else if (height_map) {
        require(s.height_map.has_value(), "surface.height_map", [] { return std::string(); }, [] {
            return std::string("the name of a CSV height map (x,y,z) with surface.shape = "
                               "\"height_map\" (required key is missing)");
        });
        require(!s.radius, "surface.radius", [&] { return with_unit(*s.radius, "m"); }, [] {
            return std::string("no value with surface.shape = \"height_map\" (the radius is a "
                               "cylinder's or a sphere's; a height map's geometry is its file's)");
        });
        require(std::isfinite(s.height_map_scale) && s.height_map_scale >= 1e-50 &&
                    s.height_map_scale <= 1e50,
                "surface.height_map_scale", [&] { return with_unit(s.height_map_scale, "m"); }, [] {
                    return std::string("a length > 0, the file's unit (\"1 um\" for a map measured "
                                       "in micrometres; 1e-50 to 1e50 m)");
                });
    } else {
        require(s.radius.has_value(), "surface.radius", [] { return std::string(); }, [&] {
            return "a length with surface.shape = " + shape + " (required key is missing)";
        });
    }
    const auto unsupported = [&](const std::string& what) {
        throw InputError("surface.shape", shape,
                         "\"flat\" " + what + " (docs/shapes.md, \"What a shape refuses, and "
                         "why\")");
    };
    switch (scene.kind()) {
    case SceneKind::impact: break;
    case SceneKind::scratch: unsupported("in a scratch scene"); break;
    case SceneKind::stream:
        // streams onto every shape: docs/shapes.md, "Streams onto a tube" and "Streams onto a
        // sphere, a mesh or a height map"
        break;
    }
    // A clump runs on every shape (docs/shapes.md, "Clumps on a shape"), without build-up.
    const bool clump = detail::is_clump(scene);
    require(!clump || scene.model.build_up == BuildUp::none, "wear.build_up",
            [&] { return detail::quote(std::string(model_name(kBuildUps, scene.model.build_up))); },
            [&] {
                return "\"none\" with a clump projectile (projectile.shape = " +
                       detail::quote(scene.projectile.shape) + ") on surface.shape = " + shape +
                       " (build-up on a shape is a sphere's)";
            });
    // A clump's adaptive step bounds each member's free flight by its clearance above the flat's
    // sphere tops (kernels::adaptive_clump_time_step); a sphere's takes the shape's frame.
    require(!clump || scene.run.dt || !scene.run.dt_adaptive, "run.dt",
            [] { return std::string("adaptive"); }, [&] {
                return "a time or \"auto\" with a clump projectile (projectile.shape = " +
                       detail::quote(scene.projectile.shape) + ") on surface.shape = " + shape +
                       " (the clump's adaptive step bounds its members' flight above the flat's "
                       "sphere tops; a sphere's runs on every shape)";
            });
    // The lattice rules (surface.sphere_radius = "auto" / "limit") choose r_s and d from the
    // contact, which on a shape of radius R much larger than the contact radius is the flat's:
    // on every shape that lays its sites at d; a mesh's vertices are its sites at the file's
    // spacing (check_vertex_spacing).
    if ((s.sphere_radius_auto || s.sphere_radius_limit) && mesh &&
        s.mesh_sites == MeshSiteRule::vertices)
        throw InputError("surface.sphere_radius",
                         s.sphere_radius_auto ? "auto" : "limit",
                         "a length with surface.mesh_sites = \"vertices\" (the mesh's vertices are "
                         "its sites, at the file's spacing: give their radius and spacing, or "
                         "surface.mesh_sites = \"lattice\" to lay the lattice the rule chooses)");
    if (s.rows || s.columns)
        unsupported("with surface.rows and surface.columns (a curved target is implicit and "
                    "unbounded like the flat without them)");
    if (scene.model.elasticity != SurfaceElasticity::none)
        unsupported("with surface.elasticity = \"half_space\"");
    // (run.dt = "adaptive" on a shape: the sphere's rule in the nominal contact's frame,
    // impact_run.hpp integrate)
    // A mesh's or height map's geometry is its file's: the aim is checked when the scene is read
    // and when the run has read the file (mesh_target.hpp aimed_first_touch: an aim off a height
    // map, or whose line misses every site, is refused naming impact.aim; a stream's drawn aims,
    // every one before its first impact, naming stream.area or stream.jet_diameter: stream.cpp).
    if (mesh || height_map) return;
    // The wear law takes the surface under a contact as each site's tangent plane; a contact
    // reaches sites up to r = R_p + r_s from the particle's centre, whose normals differ by
    // about r / R, so below R = r one contact would span normals a radian apart, where that law
    // means nothing. The lattice needs a few rows around the shape: 2 d
    // (shape_lattice.hpp check_shape_radius).
    // (a clump's contacts reach R_k + r_s from its spheres' centres: its largest sphere's)
    const std::optional<detail::ClumpBody> body =
        clump ? std::optional<detail::ClumpBody>(detail::make_clump(scene)) : std::nullopt;
    const double r = (body ? *std::max_element(body->radius.begin(), body->radius.end())
                           : scene.projectile.radius) + s.sphere_radius;
    const double least = std::max(2.0 * s.spacing, r);
    require(std::isfinite(*s.radius) && *s.radius >= least, "surface.radius",
            [&] { return with_unit(*s.radius, "m"); }, [&] {
                return "a length >= " + with_unit(least, "m") +
                       " = max(2 surface.spacing, R_p + r_s) (the wear law takes the surface under "
                       "a contact of reach R_p + r_s as each site's tangent plane, and the lattice "
                       "needs a few rows around the shape)";
            });
    if (scene.kind() == SceneKind::stream) {
        // A tube in cross flow, or a ball of a wear test under a jet or a band: the particles
        // come straight down (-z; across the tube's axis y), and every aim's line reaches the
        // shape: on a tube |aim_x| <= R, on a ball |aim| <= R, both < R + R_p + r_s for any
        // drawn R_p.
        const StreamSpec& st = *scene.stream;
        const bool tube = s.shape == SurfaceShape::cylinder;
        const std::string on = tube ? "the tube" : "the ball", flow = tube ? "the cross flow" : "the stream";
        require(std::abs(st.angle - kHalfPi) < 1e-12, "stream.angle",
                [&] { return degrees(st.angle); }, [&] {
                    return "90 deg with surface.shape = " + shape + " (" + flow + " comes along -z "
                           "onto " + on + "; each impact's local angle follows from where it "
                           "lands: docs/shapes.md)";
                });
        require(st.angle_sd == 0.0, "stream.angle_sd", [&] { return degrees(st.angle_sd); }, [&] {
            return "0 with surface.shape = " + shape + " (" + flow + " comes along -z)";
        });
        const double R = *s.radius;
        const auto area_text = [&] {
            return "[" + with_unit((*st.area)[0], "m") + ", " + with_unit((*st.area)[1], "m") + "]";
        };
        if (st.area && tube)
            require((*st.area)[0] <= 2.0 * R, "stream.area", area_text, [&] {
                return "an x side of at most the tube's diameter 2 surface.radius = " +
                       with_unit(2.0 * R, "m") + " (every aim on the tube: aims that "
                       "would miss it are refused, not redrawn)";
            });
        else if (st.area)  // (the rectangle's corner the farthest aim from the pole)
            require(std::hypot(0.5 * (*st.area)[0], 0.5 * (*st.area)[1]) <= R, "stream.area",
                    area_text, [&] {
                        return "a rectangle within the ball's disc of radius surface.radius = " +
                               with_unit(R, "m") + ", its half diagonal at most that (every aim "
                               "on the ball: aims that would miss it are refused, not redrawn)";
                    });
        else
            require(*st.jet_diameter <= R, "stream.jet_diameter",
                    [&] { return with_unit(*st.jet_diameter, "m"); }, [&] {
                        return "at most surface.radius = " + with_unit(R, "m") + " on " +
                               (tube ? "a tube" : "a ball") + " (a jet's aims lie within one jet diameter of the origin: every "
                               "aim on " + on + ")";
                    });
        return;
    }
    // the particle's line must reach the shape (impact_run.hpp: its start before the first touch;
    // a clump's centre on the line through (aim_x, aim_y, z*), one of its spheres reaching it)
    const double th = scene.impact.angle;
    const double a[3] = {scene.impact.aim[0], scene.impact.aim[1], r};
    const double u[3] = {std::cos(th), 0.0, -std::sin(th)};
    const auto kind = s.shape == SurfaceShape::sphere ? kernels::CurvedShape::sphere
                                                      : kernels::CurvedShape::cylinder;
    const auto on_shape = [&](const Eigen::Vector3d& ak, const Eigen::Vector3d& uk, double rk) {
        const double pa[3] = {ak.x(), ak.y(), ak.z()}, pu[3] = {uk.x(), uk.y(), uk.z()};
        return kernels::first_touch(kind, *s.radius, *s.radius + rk, pa, pu);
    };
    const double t = body ? detail::clump_first_touch(
                                *body, s.sphere_radius,
                                Eigen::Vector3d(a[0], a[1], detail::touch_height(scene)),
                                Eigen::Vector3d(u[0], u[1], u[2]), on_shape)
                                .t
                          : kernels::first_touch(kind, *s.radius, *s.radius + r, a, u);
    require(std::isfinite(t), "impact.aim",
            [&] { return "[" + with_unit(a[0], "m") + ", " + with_unit(a[1], "m") + "]"; }, [&] {
                return "an aim whose line of flight reaches the " +
                       std::string(model_name(kSurfaceShapes, s.shape)) + " of radius " +
                       with_unit(*s.radius, "m") + " (surface.radius)";
            });
}

std::vector<std::string> scene_warnings(const Scene& scene) {
    std::vector<std::string> w;
    if (scene.kind() == SceneKind::scratch &&
        scene.surface.shear_hardness_ratio >= scene.surface.friction) {
        w.push_back("surface.shear_hardness_ratio = " + number(scene.surface.shear_hardness_ratio) +
                    " is not below surface.friction = " + number(scene.surface.friction) +
                    ": scratching without indentation is then impossible (paper Sec. 3.1), "
                    "wear needs F_z above the indentation threshold");
    }
    // Where delta_f exceeds r_s the particle overruns the spheres before any carries its flow
    // force, and the wear volume converges slowly in dt: the stability matrix's V_1000_E_1GPa
    // case (docs/accuracy.md, "The stability matrix at dt = auto").
    const double delta_f = flow_overlap(scene);
    // (the half-space's contacts have no overlap of their own: surface.elasticity)
    if (delta_f > scene.surface.sphere_radius &&
        scene.model.elasticity == SurfaceElasticity::none) {
        w.push_back("the overlap at which a contact carries its flow force a_s H, delta_f = " +
                    with_unit(delta_f, "m") + ", exceeds surface.sphere_radius = " +
                    with_unit(scene.surface.sphere_radius, "m") +
                    " (surface.hardness is high for the contact's stiffness): the particle "
                    "overruns the spheres before they flow, the wear volume converges slowly in "
                    "dt, and dt = \"auto\" may miss run.tolerance there (measured: 5 % at 1e-3)");
    }
    return w;
}

// What the lattice rules ("auto", "limit") share: a spacing ratio d / r_s ...
static void validate_spacing_ratio(const SurfaceSpec& s) {
    finite("surface.spacing_ratio", s.spacing_ratio, "");
    require(s.spacing_ratio >= 2.0, "surface.spacing_ratio", [&] { return number(s.spacing_ratio); },
            [] { return "a ratio d / r_s >= 2 (closer spheres would overlap); the paper's is 2.4"; });
}

// ... the unbounded lattice (why: the message's parenthesis), and a finest lattice (the one
// resolve_lattice gives) that a run can afford, in contacts per step: the plastic contact's
// area 2 pi R_p h over a_s, refused above 2e6, where an impact would take hours
// (docs/accuracy.md, "Automatic resolution"). `asks`: how the message names that lattice;
// `remedy`: what else the user can do.
static void validate_rule_lattice_size(const Scene& scene, const std::string& word,
                                       const char* unbounded_why,
                                       const char* asks, const char* remedy) {
    const SurfaceSpec& s = scene.surface;
    require(s.unbounded(), s.rows ? "surface.rows" : "surface.columns",
            [&] { return std::to_string(s.rows.value_or(*s.columns)); }, [&] {
                return "no surface.rows or surface.columns with sphere_radius = \"" + word +
                       "\" (" + unbounded_why + ")";
            });
    const Scene r = resolve_lattice(scene);
    const double contacts = 2.0 * std::numbers::pi * scene.projectile.radius *
                            plastic_penetration(scene) /
                            (std::sqrt(3.0) / 2.0 * r.surface.spacing * r.surface.spacing);
    require(contacts <= 2e6, "surface.sphere_radius", [&] { return word; }, [&] {
        return "a lattice a run can afford: run.resolution_tolerance = " +
               number(scene.run.resolution_tolerance) + " " + asks + " r_s = " +
               with_unit(r.surface.sphere_radius, "m") + ", about " + detail::format_g(contacts, 2) +
               " contacts per step (more than 2e6); raise run.resolution_tolerance" + remedy;
    });
}

// surface.sphere_radius = "auto": where the rule applies, and what it asks for.
void validate_auto_lattice(const Scene& scene) {
    validate_spacing_ratio(scene.surface);
    switch (scene.kind()) {
    case SceneKind::impact: break;
    case SceneKind::scratch:
        throw InputError("surface.sphere_radius", "auto",
                         "a length in a scratch scene (the automatic lattice is calibrated on "
                         "impacts: docs/accuracy.md, Automatic resolution)");
    case SceneKind::stream: break;  // refused by validate_stream, before this
    }
    validate_rule_lattice_size(scene, "auto", "the automatic lattice is the unbounded one",
                               "asks for", " or give surface.sphere_radius and surface.spacing");
}

// surface.sphere_radius = "limit": an impact of a sphere on the unbounded lattice of the paper's
// local contacts, where the rungs' rule (auto_sphere_radius) and the Richardson calibration
// hold (docs/accuracy.md, "sphere_radius = limit"), and a finest rung a run can afford.
static void validate_limit_lattice(const Scene& scene) {
    const auto limit = [] { return std::string("limit"); };
    require(!scene.surface.sphere_radius_auto, "surface.sphere_radius", limit,
            [] { return std::string("one of \"auto\" and \"limit\""); });
    validate_spacing_ratio(scene.surface);
    switch (scene.kind()) {
    case SceneKind::impact: break;
    case SceneKind::scratch:
        throw InputError("surface.sphere_radius", "limit",
                         "a length in a scratch scene (the extrapolation is calibrated on impacts, "
                         "and a scratch's WV/x converges at orders from 0.3 to 2.3: "
                         "docs/accuracy.md, Resolution of a scratch)");
    case SceneKind::stream: break;  // refused by validate_stream, before this
    }
    require(scene.model.elasticity == SurfaceElasticity::none, "surface.elasticity",
            [] { return std::string("\"half_space\""); }, [] {
                return std::string("\"none\" with surface.sphere_radius = \"limit\" (the rungs "
                                   "and the order are calibrated on the local contacts)");
            });
    require(scene.projectile.shape == "sphere", "projectile.shape",
            [&] { return detail::quote(scene.projectile.shape); }, [] {
                return std::string("\"sphere\" with surface.sphere_radius = \"limit\" (the "
                                   "rungs follow the rule of \"auto\", calibrated on spheres)");
            });
    validate_rule_lattice_size(scene, "limit", "its rungs are on the unbounded lattice",
                               "puts the finest rung at", "");
}

// A clump's explicit mass properties (docs/model.md section 8): mass and principal moments
// both or neither, the moments those of a rigid body, the axes a rotation.
static void validate_mass_properties(const ProjectileSpec& p) {
    require(p.mass.has_value() == p.principal_moments.has_value(),
            p.mass ? "projectile.principal_moments" : "projectile.mass", [] { return std::string(); },
            [&] {
                return std::string("a value with ") +
                       (p.mass ? "projectile.mass" : "projectile.principal_moments") +
                       " (both for explicit mass properties, neither for the union's of "
                       "projectile.density; for a uniform body of another mass, change "
                       "projectile.density)";
            });
    require(!p.principal_axes || p.principal_moments, "projectile.principal_axes",
            [] { return std::string("[...]"); },
            [] { return std::string("no value without projectile.principal_moments (the axes "
                                    "are those of the given moments)"); });
    if (!p.mass) return;
    positive("projectile.mass", *p.mass, "kg");
    const std::array<double, 3>& I = *p.principal_moments;
    const auto moments = [&] {
        return "[" + with_unit(I[0], "kg m^2") + ", " + with_unit(I[1], "kg m^2") + ", " +
               with_unit(I[2], "kg m^2") + "]";
    };
    for (const double i : I)
        require(std::isfinite(i) && i > 0.0, "projectile.principal_moments", moments,
                [] { return std::string("three finite moments > 0"); });
    const double lo = std::min({I[0], I[1], I[2]}), hi = std::max({I[0], I[1], I[2]});
    // (the union's own check, engine/src/model/clump.cpp: a body this thin spins without bound)
    require(lo > 1e-9 * hi, "projectile.principal_moments", moments, [] {
        return std::string("a non-degenerate body: the smallest moment above 1e-9 of the largest");
    });
    // I_a + I_b >= I_c for every ordering: I_a + I_b - I_c = 2 int rho r_c^2 dV >= 0 (r_c the
    // coordinate along axis c); equality is a lamina, allowed to a relative 1e-12 of rounding.
    for (int c = 0; c < 3; ++c)
        require(I[(c + 1) % 3] + I[(c + 2) % 3] >= I[c] * (1.0 - 1e-12),
                "projectile.principal_moments", moments, [&] {
                    return "the moments of a rigid body: each at most the sum of the other two "
                           "(I_" + std::to_string((c + 1) % 3 + 1) + " + I_" +
                           std::to_string((c + 2) % 3 + 1) + " < I_" + std::to_string(c + 1) + ")";
                });
    if (!p.principal_axes) return;
    const auto& A = *p.principal_axes;
    // Orthonormal to 1e-6 (six digits as written; make_clump orthonormalises them exactly),
    // and right-handed (axis 3 = axis 1 x axis 2, det = +1).
    double worst = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const double dot = A[i][0] * A[j][0] + A[i][1] * A[j][1] + A[i][2] * A[j][2];
            worst = std::max(worst, std::abs(dot - (i == j ? 1.0 : 0.0)));
        }
    const auto axes = [&] {
        std::string t = "[";
        for (int i = 0; i < 3; ++i)
            t += std::string(i ? ", " : "") + "[" + number(A[i][0]) + ", " + number(A[i][1]) +
                 ", " + number(A[i][2]) + "]";
        return t + "]";
    };
    require(worst <= 1e-6, "projectile.principal_axes", axes, [&] {
        return "three orthonormal vectors (unit length, mutually perpendicular, to 1e-6; off by " +
               detail::format_g(worst, 2) + ")";
    });
    const double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                       A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                       A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    require(det > 0.0, "projectile.principal_axes", axes, [] {
        return std::string("a right-handed set (axis 3 = axis 1 x axis 2): reverse one axis");
    });
}

// A clump projectile (engine/src/model/clump.hpp): its shape, orientation and spin; only the impact
// protocol on the sphere lattice moves one.
static void validate_clump(const Scene& scene) {
    const ProjectileSpec& p = scene.projectile;
    const bool clump = detail::is_clump(scene);
    const bool spin = p.spin[0] != 0.0 || p.spin[1] != 0.0 || p.spin[2] != 0.0;
    require(clump || !spin, "projectile.spin", "[...]",
            "no spin for projectile.shape = \"sphere\" (spin is a clump's)");
    if (!clump) {
        const auto refuse = [&](bool given, std::string_view key) {
            require(!given, key, [&] {
                return key == "projectile.mass" ? with_unit(*p.mass, "kg") : std::string("[...]");
            }, [] {
                return std::string("no value for projectile.shape = \"sphere\" (explicit mass "
                                   "properties are a clump's; a sphere's mass is 4/3 pi R_p^3 "
                                   "projectile.density)");
            });
        };
        refuse(p.mass.has_value(), "projectile.mass");
        refuse(p.principal_moments.has_value(), "projectile.principal_moments");
        refuse(p.principal_axes.has_value(), "projectile.principal_axes");
        return;
    }
    const bool builtin = p.shape == "dimer" || p.shape == "tetrahedron";
    require(builtin || !p.spheres.empty(), "projectile.shape", detail::quote(p.shape),
            "\"sphere\", \"dimer\", \"tetrahedron\" or a CSV file of at least one sphere");
    switch (scene.kind()) {
    case SceneKind::impact: break;
    case SceneKind::scratch:
        throw InputError("projectile.shape", detail::quote(p.shape),
                         "\"sphere\" in a scratch scene (clumps are impact projectiles)");
    case SceneKind::stream: {
        // Every impact of a stream of clumps is the scene's clump (docs/streams.md, "Clumps"):
        // stream.radius_sd scales a dimer or tetrahedron of projectile.radius; a CSV shape's
        // spheres have the file's sizes.
        const StreamSpec& st = *scene.stream;
        require(builtin || st.radius_sd == 0.0, "stream.radius_sd", with_unit(st.radius_sd, "m"),
                "0 for a clump of a CSV file (its spheres' sizes are the file's; a dimer's or a "
                "tetrahedron's scale with projectile.radius)");
        break;
    }
    }
    require(scene.model.elasticity != SurfaceElasticity::half_space, "projectile.shape",
            detail::quote(p.shape), "\"sphere\" with surface.elasticity = \"half_space\"");
    for (double w : p.spin) finite("projectile.spin", w, "rad/s");
    if (!p.orientation_random) {
        const auto& a = p.orientation_axis;
        require(std::isfinite(p.orientation_angle), "projectile.orientation",
                "{angle = " + number(p.orientation_angle) + "}", "a finite angle");
        const double n2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
        require(n2 > 0.0 && std::isfinite(n2), "projectile.orientation", "{axis = [...]}",
                "a finite, non-zero axis");
    }
    validate_mass_properties(p);
    (void)detail::make_clump(scene);  // radii, mass and inertia (InputError naming the shape)
}

// The [impact] table of an impact scene.
static void validate_impact(const Scene& scene) {
    const ImpactSpec& im = scene.impact;
    positive("impact.speed", im.speed, "m/s");
    const auto angle = [&] { return degrees(im.angle); };
    require(std::isfinite(im.angle), "impact.angle", angle, [] { return "a finite value"; });
    // pi/2 computed another way (90 * pi / 180, ...) may be an ulp above kHalfPi: accept it.
    require(im.angle > 0.0 && im.angle <= kHalfPi * (1.0 + 1e-12), "impact.angle", angle, [] {
        return "an angle in (0, 90] deg from the surface plane (90 deg is normal impact)";
    });
    check_aim("impact.aim", im.aim, scene.surface);
}

// The [run] table.
static void validate_run(const RunSpec& r) {
    if (r.dt) positive("run.dt", *r.dt, "s");
    non_negative("run.start_gap", r.start_gap, "m");
    at_least<std::int64_t>("run.max_steps", r.max_steps, 1);
    at_least("run.history_every", r.history_every, 1);
    at_least("run.vtk_every", r.vtk_every, 0);
    finite("run.tolerance", r.tolerance, "");
    require(r.tolerance >= 1e-6 && r.tolerance <= 0.1, "run.tolerance",
            [&] { return number(r.tolerance); },
            [] { return "a relative error from 1e-6 to 0.1 (the target of dt = \"auto\")"; });
    finite("run.resolution_tolerance", r.resolution_tolerance, "");
    require(r.resolution_tolerance > 0 && r.resolution_tolerance <= 1, "run.resolution_tolerance",
            [&] { return number(r.resolution_tolerance); },
            [] { return "a relative error in (0, 1] (results estimated above it are flagged "
                        "under-resolved)"; });
}

// run.dt = "adaptive" (kernels/adaptive_step.hpp): where it is built. Its rule is derived for an
// impact on the local-contact lattice, of a sphere or, member by member, of a clump; a scratch
// drives the indenter at a set speed (dt = "auto" is already its flow term at that speed); the
// half-space would need bounds of its own (it has no flow overlap). A
// sweep of an impact scene runs each case as an impact, so it takes "adaptive" as it is; a
// stream's impacts each take it from their own draws (docs/streams.md: its steps keep every
// impact inside the footprint that lets impacts run at once, and its only read of the shared
// surface.top is of a value no concurrent impact writes).
static void validate_adaptive_dt(const Scene& scene) {
    const auto adaptive = [] { return std::string("\"adaptive\""); };
    switch (scene.kind()) {
    case SceneKind::impact: break;
    case SceneKind::scratch:
        throw InputError("run.dt", adaptive(),
                         "a time or \"auto\" in a scratch scene (\"adaptive\" steps impacts only)");
    case SceneKind::stream: break;
    }
    require(scene.model.elasticity == SurfaceElasticity::none, "run.dt", adaptive, [] {
        return std::string("a time or \"auto\" with surface.elasticity = \"half_space\" "
                           "(\"adaptive\" steps the local contacts only so far)");
    });
}

const char* scene_kind_name(SceneKind kind) {
    switch (kind) {
    case SceneKind::impact: return "impact";
    case SceneKind::scratch: return "scratch";
    case SceneKind::stream: return "stream";
    }
    return "?";  // (not a SceneKind)
}

void validate(const Scene& scene) {
    // The tables of one kind, as a scene file has them (scene_file.cpp refuses the others); a
    // scene built in code may hold any of the optionals.
    if (scene.stream && (scene.scratch || scene.indentation))
        throw InputError(scene.scratch ? "scratch" : "indentation", "",
                         "no [indentation] or [scratch] table in a stream scene (one with "
                         "[stream]): a scene is one kind");
    if (scene.scratch && !scene.indentation)
        throw InputError("indentation", "", "an [indentation] table in a scratch scene "
                                            "(Scene::indentation: each scratch starts from its states)");
    if (scene.indentation && !scene.scratch)
        throw InputError("scratch", "", "a [scratch] table with loads: the indentation runs "
                                        "to the scratch loads");
    const SurfaceSpec& s = scene.surface;
    positive("surface.sphere_radius", s.sphere_radius, "m");
    positive("surface.spacing", s.spacing, "m");
    require(s.spacing >= 2.0 * s.sphere_radius, "surface.spacing",
            [&] { return with_unit(s.spacing, "m"); }, [&] {
                return "a spacing >= 2 * surface.sphere_radius = " +
                       with_unit(2.0 * s.sphere_radius, "m") + " (closer spheres would overlap)";
            });
    // a finite patch has both, the unbounded lattice neither
    require(s.rows.has_value() == s.columns.has_value(), s.rows ? "surface.columns" : "surface.rows",
            [] { return std::string(); }, [&] {
                return std::string("a value with ") + (s.rows ? "surface.rows" : "surface.columns") +
                       " (both for a finite patch, neither for the unbounded lattice)";
            });
    if (s.rows) {
        at_least("surface.rows", *s.rows, 3);
        at_least("surface.columns", *s.columns, 3);
        // Sphere indices are 32-bit (surface.hpp); a larger lattice would overflow them.
        require(static_cast<std::int64_t>(*s.rows) * *s.columns <= std::numeric_limits<std::int32_t>::max(),
                "surface.columns", [&] { return std::to_string(*s.columns); },
                [&] { return "rows * columns <= 2147483647 (surface.rows = " + std::to_string(*s.rows) + ")"; });
    }
    positive("surface.hardness", s.hardness, "Pa");
    positive("surface.youngs_modulus", s.youngs_modulus, "Pa");
    poisson("surface.poisson_ratio", s.poisson_ratio);
    non_negative("surface.friction", s.friction, "");
    finite("surface.shear_hardness_ratio", s.shear_hardness_ratio, "");
    require(s.shear_hardness_ratio > 0.0 && s.shear_hardness_ratio < 1.0,
            "surface.shear_hardness_ratio", [&] { return number(s.shear_hardness_ratio); }, [] {
                return "a value in (0, 1) (mu_a = H_l / H: the lateral flow stress is positive "
                       "and below the hardness)";
            });
    if (s.density) {
        positive("surface.density", *s.density, "kg/m^3");
        // (the only use of the target's density; a key that changes nothing is refused)
        require(scene.stream && scene.stream->erosion_laws, "surface.density",
                [&] { return with_unit(*s.density, "kg/m^3"); }, [] {
                    return std::string("no value without stream.erosion_laws = true (the target's "
                                       "density turns the closed-form laws' mass loss into volume; "
                                       "nothing else uses it)");
                });
    }

    const ProjectileSpec& p = scene.projectile;
    positive("projectile.radius", p.radius, "m");
    positive("projectile.density", p.density, "kg/m^3");
    if (p.youngs_modulus) {
        require(!p.rigid, "projectile.youngs_modulus", with_unit(*p.youngs_modulus, "Pa"),
                "no Young's modulus for a rigid projectile (rigid means E_p = infinity)");
        positive("projectile.youngs_modulus", *p.youngs_modulus, "Pa");
    }
    if (p.poisson_ratio) poisson("projectile.poisson_ratio", *p.poisson_ratio);
    validate_clump(scene);

    // The kind's own tables, each in file order after [projectile]: [impact] or [stream], then
    // [run]; [run], then [indentation] and [scratch].
    switch (scene.kind()) {
    case SceneKind::impact: validate_impact(scene); validate_run(scene.run); break;
    case SceneKind::scratch: validate_run(scene.run); validate_scratch(scene); break;
    case SceneKind::stream: validate_stream(scene); validate_run(scene.run); break;
    }
    if (s.sphere_radius_limit) validate_limit_lattice(scene);  // (needs the rest valid)
    else if (s.sphere_radius_auto) validate_auto_lattice(scene);
    if (!scene.run.dt && scene.run.dt_adaptive) validate_adaptive_dt(scene);
    if (scene.model.elasticity == SurfaceElasticity::half_space) {
        const auto name = [] { return std::string("\"half_space\""); };
        switch (scene.kind()) {
        case SceneKind::impact: break;
        case SceneKind::scratch:
            throw InputError("surface.elasticity", name(),
                             "\"none\" in a scratch scene (the half-space runs impacts so far)");
        case SceneKind::stream: break;  // (its impacts one at a time: stream.cpp)
        }
        require(scene.model.flow_rule == FlowRule::paper, "wear.flow_rule",
                [&] { return detail::quote(model_name(kFlowRules, scene.model.flow_rule)); },
                [] { return std::string("\"paper\" with surface.elasticity = \"half_space\" (its "
                                        "vertical flow is the half-space's own)"); });
    }
    validate_build_up(scene);
    validate_shape(scene);
}

}  // namespace wearsim
