// Stream protocol (docs/streams.md): the impacts of a [stream] scene in sequence on one
// surface. Each impact is the impact protocol (engine/src/protocols/impact_run.hpp impact_on_surface)
// on the surface as the impacts before it left it; between impacts the contact state is
// cleared (surface.hpp clear_contact_state). Draws are counter-based (random.hpp): impact k's
// aim, speed, angle and radius depend on the seed and k only.
#include "wearsim/stream.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <atomic>
#include <functional>
#include <memory>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <type_traits>
#include <stdexcept>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "io/snapshot.hpp"
#include "io/stream_aims.hpp"
#include "protocols/impact_run.hpp"
#include "util/files.hpp"
#include "util/random.hpp"
#include "protocols/stream_state.hpp"
#include "util/text.hpp"
#include "wearsim/error.hpp"
#include "wearsim/kernels/erosion_laws.hpp"

namespace wearsim {

namespace {

// The closed-form laws of a stream (stream.erosion_laws; docs/streams.md), evaluated for a row
// from its speed, angle (from the surface plane), mass and particle diameter: 2 R_p for a sphere,
// a clump's equal-volume diameter D_v (model/clump.hpp; its shape scales with R_p, so D_v / R_p
// is one number per stream). Finnie's flow pressure and Oka's Vickers hardness are
// surface.hardness (Hv [GPa] = H / 1e9 Pa), Oka's and DNV's target density surface.density
// (default kSteelDensity). On a shape (docs/shapes.md, "Streams onto a tube") the angle is the
// impact's local one, at its nominal contact point.
class ErosionLaws {
public:
    explicit ErosionLaws(const Scene& scene)
        : hardness_(scene.surface.hardness),
          density_(scene.surface.density.value_or(kSteelDensity)),
          diameter_per_radius_(detail::is_clump(scene)
                                   ? detail::equal_volume_diameter(scene.projectile) /
                                         scene.projectile.radius
                                   : 2.0),
          local_angle_(scene.surface.curved()) {}
    // The row's three volumes.
    void add_to(StreamImpact& row) const {
        const double angle =
            local_angle_ ? row.local_angle_deg * (std::numbers::pi / 180.0) : row.angle;
        row.finnie_volume = kernels::finnie_volume(row.mass, row.speed, angle, hardness_);
        row.oka_volume = kernels::oka_volume(row.mass, row.speed, angle,
                                             diameter_per_radius_ * row.radius, hardness_ / 1e9,
                                             density_);
        row.dnv_volume = kernels::dnv_volume(row.mass, row.speed, angle, density_);
    }

private:
    double hardness_, density_, diameter_per_radius_;
    bool local_angle_;  // a shape's rows: the local angle
};

// The wear around a tube (tube_wear.csv) or down a ball from its pole (sphere_wear.csv): bins of
// 5 deg, of the tube's phi over the whole circumference (72 from -180 deg) or of the polar angle
// from the ball's pole (36 from 0), each with the displaced volume a_i^0 s_i of the sites whose
// undisturbed normal is in it (in site order) and the impacts whose nominal contact point is (in
// impact order).
constexpr int kTubeBins = 72, kSphereBins = 36;
constexpr double kTubeBinDeg = 360.0 / kTubeBins;

std::vector<TubeWearBin> shape_wear(const Surface& surface, const std::vector<std::int32_t>& slots,
                                    const std::vector<StreamImpact>& rows) {
    const CurvedSites& c = surface.curved;
    const bool ball = c.sphere.has_value();
    const int n = ball ? kSphereBins : kTubeBins;
    const double lo = ball ? 0.0 : -180.0;
    const auto bin_of = [&](double deg) {
        const auto b = static_cast<int>(std::floor((deg - lo) / kTubeBinDeg));
        return std::clamp(b, 0, n - 1);
    };
    std::vector<TubeWearBin> bins(n);
    for (int b = 0; b < n; ++b) {
        bins[b].phi_lo = lo + b * kTubeBinDeg;
        bins[b].phi_hi = lo + (b + 1) * kTubeBinDeg;
    }
    const SurfaceArrays& a = surface.spheres;
    for (const std::int32_t i : slots) {
        const double at = ball ? std::acos(std::clamp(c.nz[i], -1.0, 1.0))
                               : c.cylinder->theta(site_row(a.site[i]));
        bins[bin_of(at * (180.0 / std::numbers::pi))].displaced_volume +=
            c.area[i] * (a.wear_normal[i] + a.wear_scratch[i]);
    }
    for (const StreamImpact& r : rows) {
        TubeWearBin& b = bins[bin_of(r.phi_deg)];
        ++b.impacts;
        b.impact_wear_volume += r.wear_volume;
        b.finnie_volume += r.finnie_volume;
        b.oka_volume += r.oka_volume;
        b.dnv_volume += r.dnv_volume;
    }
    return bins;
}

// A normal draw about `mean` with standard deviation `sd`, redrawn until `allowed` (a
// truncated normal). sd = 0 gives `mean` exactly.
template <class Allowed>
double truncated_normal(detail::CounterRandom& rng, double mean, double sd, Allowed&& allowed,
                        const char* key) {
    for (int tries = 0; tries < 10000; ++tries) {
        const double v = mean + sd * rng.normal();
        if (allowed(v)) return v;
    }
    throw InputError(key, detail::shortest_number(sd),
                     "a spread that leaves some draws in range (10000 draws about the mean fell "
                     "outside it)");
}

// The roughness region: the rectangle `area`, or for a jet the square of side jet_diameter
// (+-2 standard deviations of the aims), centred on the origin [m, half sides].
std::array<double, 2> roughness_half_sides(const StreamSpec& st) {
    if (st.area) return {(*st.area)[0] / 2, (*st.area)[1] / 2};
    return {*st.jet_diameter / 2, *st.jet_diameter / 2};
}

bool in_region(double x, double y, const std::array<double, 2>& half) {
    return std::abs(x) <= half[0] && std::abs(y) <= half[1];
}

// The lattice sites in the region, counted by the same test as the stored spheres.
std::int64_t sites_in_region(const LatticeGeometry& g, const std::array<double, 2>& half) {
    std::int64_t n = 0;
    const auto i0 = static_cast<std::int64_t>(std::floor(-half[0] / g.row_pitch)) - 1;
    const auto i1 = static_cast<std::int64_t>(std::ceil(half[0] / g.row_pitch)) + 1;
    for (std::int64_t I = i0; I <= i1; ++I) {
        if (g.bounded && (I < g.row_lo || I > g.row_hi)) continue;
        const auto j0 = static_cast<std::int64_t>(std::floor(-half[1] / g.spacing)) - 1;
        const auto j1 = static_cast<std::int64_t>(std::ceil(half[1] / g.spacing)) + 1;
        for (std::int64_t J = j0; J <= j1; ++J) {
            if (g.bounded && (J < g.column_lo || J > g.column_hi)) continue;
            if (in_region(g.x(I), g.y(I, J), half)) ++n;
        }
    }
    return n;
}

// Ra and Rq of the heights z of the region's sites: the spheres the impacts reached in the
// region (`reached_in_region`, in site order; every other site of the region is at h = 0, z =
// z0, stored or not). The sums run in four lanes (a sphere's position in the list mod 4), which
// breaks the chain of dependent adds: the rows are the sequential part of a stream. The list
// depends on the impacts only, not on which spheres are stored, so neither do the numbers (a
// patch or the unbounded lattice, any thread count).
std::array<double, 2> roughness(const std::vector<double>& z, const Surface& surface,
                                const std::vector<std::int32_t>& reached_in_region,
                                std::int64_t sites) {
    if (sites <= 0) return {std::nan(""), std::nan("")};
    const SurfaceArrays& a = surface.spheres;
    const std::vector<std::int32_t>& list = reached_in_region;
    const std::size_t n_list = list.size();
    const double n = static_cast<double>(sites);
    constexpr std::size_t kLanes = 4;
    std::array<double, kLanes> sum{};
    for (std::size_t e = 0; e < n_list; ++e) sum[e % kLanes] += z[list[e]] - a.z0[list[e]];
    const double mean = ((sum[0] + sum[1]) + (sum[2] + sum[3])) / n;
    const double rest = static_cast<double>(sites - static_cast<std::int64_t>(n_list));
    std::array<double, kLanes> abs_sum{}, sq_sum{};
    for (std::size_t e = 0; e < n_list; ++e) {
        const double h = z[list[e]] - a.z0[list[e]] - mean;
        abs_sum[e % kLanes] += std::abs(h);
        sq_sum[e % kLanes] += h * h;
    }
    const double ra = rest * std::abs(mean) + ((abs_sum[0] + abs_sum[1]) + (abs_sum[2] + abs_sum[3]));
    const double rq2 = rest * mean * mean + ((sq_sum[0] + sq_sum[1]) + (sq_sum[2] + sq_sum[3]));
    return {ra / n, std::sqrt(rq2 / n)};
}

}  // namespace

Scene stream_impact_scene(const Scene& stream_scene, std::int64_t k) {
    if (stream_scene.kind() != SceneKind::stream)
        throw InputError("stream", "", "a [stream] table: this is not a stream scene");
    const StreamSpec& st = *stream_scene.stream;
    Scene s = stream_scene;
    s.stream.reset();
    s.surface.density.reset();  // (the stream's closed-form laws' only: not the impact's)
    // impact k's own counter stream: its draws do not depend on any other impact's
    detail::CounterRandom rng(detail::splitmix64(detail::splitmix64(static_cast<std::uint64_t>(st.seed)) +
                                                 static_cast<std::uint64_t>(k)));
    std::array<double, 2> aim{};
    if (st.area) {
        // (+ 0.0: a side of 0 gives the aim +0, not -0)
        aim[0] = (*st.area)[0] * (rng.uniform() - 0.5) + 0.0;
        aim[1] = (*st.area)[1] * (rng.uniform() - 0.5) + 0.0;
    } else {
        const double sigma = *st.jet_diameter / 4, limit = *st.jet_diameter;
        for (int tries = 0;; ++tries) {  // redrawn beyond 4 sigma (a chance of 3e-4 a draw)
            aim = {sigma * rng.normal() + 0.0, sigma * rng.normal() + 0.0};
            if (aim[0] * aim[0] + aim[1] * aim[1] <= limit * limit || tries > 1000) break;
        }
    }
    s.impact.aim = aim;
    s.impact.speed = truncated_normal(rng, st.speed, st.speed_sd, [](double v) { return v > 0.0; },
                                      "stream.speed_sd");
    s.impact.angle = truncated_normal(
        rng, st.angle, st.angle_sd,
        [](double v) { return v > 0.0 && v <= std::numbers::pi / 2; }, "stream.angle_sd");
    s.projectile.radius = truncated_normal(rng, stream_scene.projectile.radius, st.radius_sd,
                                           [](double v) { return v > 0.0; }, "stream.radius_sd");
    // A clump of projectile.orientation = "random": its own orientation, uniform on SO(3) from
    // the stream's seed and k (engine/src/model/clump.cpp scene_orientation), so it depends on
    // nothing else either.
    if (s.projectile.orientation_random) {
        s.projectile.orientation_seed = static_cast<std::uint64_t>(st.seed);
        s.projectile.orientation_index = static_cast<std::uint64_t>(k);
    }
    return s;
}

StreamSummary summarize_stream(const Scene& scene, const std::vector<StreamImpact>& rows) {
    StreamSummary s;
    s.impacts = static_cast<std::int64_t>(rows.size());
    const auto half = roughness_half_sides(*scene.stream);
    s.roughness_region = {2 * half[0], 2 * half[1]};
    // (on a shape the flat's roughness has no region: null, docs/shapes.md)
    s.roughness_sites = scene.surface.curved() ? 0 : sites_in_region(lattice_geometry(scene.surface), half);
    for (const StreamImpact& r : rows) {
        s.wear_volume_normal += r.wear_volume_normal;
        s.wear_volume_scratch += r.wear_volume_scratch;
        s.under_resolved_impacts += r.under_resolved ? 1 : 0;
        s.steps += r.steps;
    }
    if (scene.model.build_up != BuildUp::none) {
        StreamBuildUp b;
        for (const StreamImpact& r : rows) {
            b.displaced_volume += r.displaced_volume;
            b.piled_volume += r.piled_volume;
            b.removed_volume += r.removed_volume;
            if (b.first_removal_impact == 0 && r.removed_volume > 0.0) b.first_removal_impact = r.impact;
        }
        const double mass = rows.empty() ? 0.0 : rows.back().cumulative_mass;
        b.displaced_value = b.displaced_volume / mass;
        b.removed_share = b.removed_volume / b.displaced_volume;
        s.build_up = b;
    }
    s.erosion_laws = scene.stream->erosion_laws;
    if (s.erosion_laws)  // (in impact order)
        for (const StreamImpact& r : rows) {
            s.finnie_volume += r.finnie_volume;
            s.oka_volume += r.oka_volume;
            s.dnv_volume += r.dnv_volume;
        }
    if (rows.empty()) return s;
    s.wear_volume = rows.back().cumulative_wear_volume;
    s.erodent_mass = rows.back().cumulative_mass;
    s.erosion_value = s.wear_volume / s.erodent_mass;
    s.ra = rows.back().ra;
    s.rq = rows.back().rq;
    if (s.erosion_laws) {
        s.finnie_erosion_value = s.finnie_volume / s.erodent_mass;
        s.oka_erosion_value = s.oka_volume / s.erodent_mass;
        s.dnv_erosion_value = s.dnv_volume / s.erodent_mass;
    }
    // The steady part: 10 windows of n / 10 impacts (the last takes the remainder).
    constexpr int kWindows = 10;
    if (rows.size() < 2 * kWindows) return s;
    const std::size_t per = rows.size() / kWindows;
    std::array<double, kWindows> ev{}, wear{}, mass{};
    for (int w = 0; w < kWindows; ++w) {
        const std::size_t from = w * per, to = w + 1 == kWindows ? rows.size() : (w + 1) * per;
        for (std::size_t i = from; i < to; ++i) wear[w] += rows[i].wear_volume, mass[w] += rows[i].mass;
        ev[w] = wear[w] / mass[w];
    }
    double ref = 0;
    for (int w = kWindows - 5; w < kWindows; ++w) ref += ev[w] / 5;
    double var = 0;
    for (int w = kWindows - 5; w < kWindows; ++w) var += (ev[w] - ref) * (ev[w] - ref) / 4;
    const double tol = std::max(0.1 * std::abs(ref), 2.0 * std::sqrt(var));
    int first = kWindows - 1;
    for (int w = kWindows - 1; w >= 0 && std::abs(ev[w] - ref) <= tol; --w) first = w;
    // With a removal, the windows before the first removal's are incubation whatever their
    // scatter (a noisy steady rate's 2 sd admitted them, though nothing left the surface there).
    // Past the stream's first half that is an incubation the stream did not outlast: no steady
    // value.
    if (s.build_up && s.build_up->first_removal_impact > 0) {
        const auto w = static_cast<int>(std::min<std::int64_t>(
            (s.build_up->first_removal_impact - 1) / static_cast<std::int64_t>(per), kWindows - 1));
        if (w > kWindows / 2) {
            s.incubation_impacts = static_cast<std::int64_t>(w * per);
            return s;
        }
        first = std::max(first, w);
    }
    // (every one of the last five is within 2 sd of their mean: first <= 5)
    double sw = 0, sm = 0;
    for (int w = first; w < kWindows; ++w) sw += wear[w], sm += mass[w];
    s.steady_erosion_value = sw / sm;
    const int k = kWindows - first;
    double bvar = 0;
    for (int w = first; w < kWindows; ++w)
        bvar += (ev[w] - *s.steady_erosion_value) * (ev[w] - *s.steady_erosion_value);
    s.steady_erosion_value_se = std::sqrt(bvar / (k - 1) / k);
    s.incubation_impacts = static_cast<std::int64_t>(first * per);
    return s;
}

namespace {

// One impact of a window, run (possibly at the same time as others of its wave).
struct WindowImpact {
    Scene scene;
    // the particle's horizontal travel from the aim its footprint allows [m]; no travel has a
    // stop rule (a sphere that rebounds inside a pit as wide as itself can roll further than
    // R_p): run at the same time as others an impact stops at its footprint's bound
    // (soft_travel) and its window runs again one impact at a time, which needs none
    double travel = 0;
    double footprint = 0;  // the radius about the aim within which it reads and writes [m]
    // (threads > 1) the tight footprint: the radius within which it reads and writes while
    // its centre stays within soft_travel of the aim and above soft_floor [m]
    double tight = 0, soft_travel = 0, soft_floor = 0;
    bool outside = false;  // it left them (OutsideFootprint): the window runs again
    int wave = 0;          // its dependency depth in the window (largest_wave)
    ImpactResult result;
    std::vector<std::int32_t> changed;  // slots it can have changed, in site order
    std::vector<double> z_after;        // their heights after it
    // on a shape: their wear_normal and wear_scratch after it (the depth s_i is their sum)
    std::vector<double> normal_after, scratch_after;
    std::exception_ptr error;
};

// Impacts per window and thread: an impact of a window runs once the earlier impacts of the
// window it overlaps are done; the rows are made in impact order at the end of a window, and a stop or
// a checkpoint waits for it. One thread takes one impact at a time. (The results do not
// depend on the windows.)
constexpr std::int64_t kWindowPerThread = 64;

}  // namespace

StreamResult run_stream(const Scene& scene, const StreamOptions& options) {
    validate(scene);
    if (scene.kind() != SceneKind::stream)
        throw InputError("stream", "", "a [stream] table: this is not a stream scene");
    const auto t0 = std::chrono::steady_clock::now();
    const StreamSpec& st = *scene.stream;
    std::unique_ptr<detail::ImpactStorage> storage;
    detail::reset_surface(stream_impact_scene(scene, 1), storage);
    Surface& surface = storage->surface;
    surface.aimed_half[0] = st.area ? 0.5 * (*st.area)[0] : 0.0;
    surface.aimed_half[1] = st.area ? 0.5 * (*st.area)[1] : 0.0;
    const double skin_per_rs = storage->skin_per_sphere_radius;
    const auto half = roughness_half_sides(st);
    // A stream onto a shape (a tube, a ball, a mesh or a height map; docs/shapes.md, "Streams
    // onto a tube", "Streams onto a sphere, a mesh or a height map"): each impact in the curved
    // loops, its wear the change of sum a_i^0 s_i, no roughness region.
    const bool shaped = scene.surface.curved();
    const bool ball = scene.surface.shape == SurfaceShape::sphere;
    if (surface.curved.mesh) detail::check_stream_aims(scene, *surface.curved.mesh);
    const std::int64_t sites = shaped ? 0 : sites_in_region(surface.lattice, half);
    // The fast loop reports the spheres an impact can have changed, which lets impacts run at
    // once; the reference loop may change any (its streams run one impact at a time), and so
    // may the elastic half-space, whose impacts always run in the reference driver (dispatch.hpp)
    // whatever run.step_loop says.
    const bool listed = scene.execution.step_loop == StepLoop::neighbour_list &&
                        scene.model.elasticity == SurfaceElasticity::none;
    // A mesh's sites are all stored up front: its surface.csv lists them all, in either loop (as
    // a single impact's); the unbounded lattices' list the spheres the impacts reached.
    const bool reached_only = surface.unbounded() && listed && !surface.curved.mesh;
    // With build-up an impact raises the ring around its contact and the surface's top, which
    // bounds every search (surface.hpp): its impacts run one at a time (docs/streams.md).
    const bool build_up = scene.model.build_up != BuildUp::none;
    // On a shape its impacts run one at a time too: the curved loops' search bound (the deepest
    // s_i, CurvedSites::sink) and applied volume are the surface's, shared by every impact, and a
    // curved site's x and y move with it, which a window put back would not restore.
    const int threads = !listed || build_up || shaped ? 1
                        : options.threads > 0 ? options.threads
                                              : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    tbb::enumerable_thread_specific<std::unique_ptr<detail::StepLoopBuffers>> loops_of;

    StreamResult out;
    std::vector<double> z;                 // by slot: the height after the impacts so far
    std::vector<std::uint8_t> reached;     // by slot: in an impact's list (surface.csv)
    std::vector<std::int32_t> reached_slots;
    std::vector<std::int32_t> reached_in_region;  // reached spheres in the region, site order
    std::vector<std::int32_t> fresh, merged;
    double cumulative = 0, cumulative_mass = 0;
    std::optional<ErosionLaws> laws;  // stream.erosion_laws
    if (st.erosion_laws) laws.emplace(scene);
    const double rs = scene.surface.sphere_radius;
    std::vector<WindowImpact> window;
    std::vector<std::size_t> before;               // by impact of the window: how many it waits for
    std::vector<std::vector<std::size_t>> after;   // and which wait for it
    std::vector<std::uint64_t> ancestors;          // (below)
    std::vector<std::int32_t> kept_slots;          // (threads > 1, below)
    std::vector<double> kept;
    std::vector<std::uint8_t> kept_mark;
    double lowest = 0;  // the lowest sphere so far (z only falls without build-up) [m]
    std::vector<double> depth_normal, depth_scratch;  // by slot, on a tube: wear_normal, wear_scratch so far

    const auto run_one = [&](WindowImpact& w, detail::StepLoopBuffers& loops, bool tight) {
        try {
            constexpr double inf = std::numeric_limits<double>::infinity();
            w.result = detail::impact_on_surface_with_scene_laws(
                w.scene, surface, loops, skin_per_rs, nullptr, tight ? w.soft_travel : inf,
                tight ? w.soft_floor : -inf);
            if (listed) {
                w.changed = loops.list->touched;  // (in site order: integrate sorts it)
                clear_contact_state(surface, w.changed);
            } else {
                w.changed = site_order(surface);
                clear_contact_state(surface);
            }
            w.z_after.resize(w.changed.size());
            for (std::size_t e = 0; e < w.changed.size(); ++e) w.z_after[e] = surface.spheres.z[w.changed[e]];
            if (shaped) {
                w.normal_after.resize(w.changed.size());
                w.scratch_after.resize(w.changed.size());
                for (std::size_t e = 0; e < w.changed.size(); ++e) {
                    w.normal_after[e] = surface.spheres.wear_normal[w.changed[e]];
                    w.scratch_after[e] = surface.spheres.wear_scratch[w.changed[e]];
                }
            }
        } catch (const detail::OutsideFootprint&) {
            w.outside = true;
        } catch (...) {
            w.error = std::current_exception();
        }
    };

    // A checkpoint of this scene: its rows, its surface, the spheres reached.
    std::int64_t first = 1;
    if (!options.checkpoint.empty() && std::filesystem::exists(options.checkpoint)) {
        std::vector<std::uint8_t> image;
        {
            errno = 0;
            std::ifstream in(options.checkpoint, std::ios::binary);
            if (!in) throw IoError("cannot read the stream checkpoint " + options.checkpoint.string() +
                                   ": " + detail::system_reason());
            image.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        }
        detail::StreamCheckpoint c;
        try {
            c = detail::load_stream_checkpoint(image, scene, surface, options.checkpoint.string());
        } catch (const RunError& e) {
            throw RunError("stream checkpoint " + options.checkpoint.string() + ": " + e.what() +
                           " (delete it to start the stream over)");
        }
        reached = std::move(c.reached);
        for (std::size_t i = 0; i < reached.size(); ++i)
            if (reached[i]) reached_slots.push_back(static_cast<std::int32_t>(i));
        const SurfaceArrays& a = surface.spheres;
        for (const std::int32_t i : reached_slots)
            if (in_region(a.x[i], a.y[i], half)) reached_in_region.push_back(i);
        std::sort(reached_in_region.begin(), reached_in_region.end(),
                  [&](std::int32_t u, std::int32_t v) { return a.site[u] < a.site[v]; });
        z = surface.spheres.z;
        for (const double h : z) lowest = std::min(lowest, h);
        if (shaped) {
            depth_normal = surface.spheres.wear_normal;
            depth_scratch = surface.spheres.wear_scratch;
        }
        out.impacts = std::move(c.rows);
        out.resumed = static_cast<std::int64_t>(out.impacts.size());
        if (laws)  // (derived from each row's numbers: not in the checkpoint)
            for (StreamImpact& row : out.impacts) laws->add_to(row);
        if (!out.impacts.empty()) {
            cumulative = out.impacts.back().cumulative_wear_volume;
            cumulative_mass = out.impacts.back().cumulative_mass;
        }
        first = out.resumed + 1;
        if (options.on_impact)
            for (const StreamImpact& row : out.impacts) options.on_impact(row);
    }
    auto last_save = std::chrono::steady_clock::now();
    const auto save = [&] {
        detail::StreamCheckpoint c;
        c.rows = out.impacts;
        c.reached = reached;
        c.reached.resize(surface.spheres.size(), 0);
        detail::write_text_file(options.checkpoint, [&] {
            const auto image = detail::stream_checkpoint_image(scene, surface, c);
            return std::string(image.begin(), image.end());
        }());
        last_save = std::chrono::steady_clock::now();
    };

    const std::int64_t window_size = threads == 1 ? 1 : kWindowPerThread * threads;
    for (std::int64_t start = first; start <= st.impacts; start += window_size) {
        const std::int64_t n = std::min(window_size, st.impacts - start + 1);
        window.assign(static_cast<std::size_t>(n), WindowImpact{});
        std::vector<int> waves_size;         // impacts per dependency depth (largest_wave)
        before.assign(static_cast<std::size_t>(n), 0);
        after.assign(static_cast<std::size_t>(n), {});
        // (threads > 1) by impact of the window: the earlier ones it waits for, directly or
        // through others, as a bit set of `words` words
        const std::size_t words = (static_cast<std::size_t>(n) + 63) / 64;
        ancestors.assign(threads > 1 ? static_cast<std::size_t>(n) * words : 0, 0);
        for (std::int64_t j = 0; j < n; ++j) {
            WindowImpact& w = window[static_cast<std::size_t>(j)];
            w.scene = stream_impact_scene(scene, start + j);
            w.scene.run.surface_snapshot = false;
            validate(w.scene);
            // The footprint (docs/streams.md, Concurrency): the particle starts start_gap cot(theta)
            // before its aim and may move a further R_p along the surface (further, it runs
            // again alone: below); its list holds spheres within R_p + r_s + r_s/4 of it, and it moves at
            // most 0.1 r_s a step (the tunnelling guard) past the point where travel is checked.
            // A clump reaches R_b (its bounding radius) about its centre of mass. One that
            // rebounds low and spinning can touch again until it has risen R_b, and with no
            // gravity it may roll along the surface for millimetres first (docs/streams.md,
            // Clumps: past 2 R_b in three of 257 impacts): its travel has no stop rule. Impacts of
            // clumps run at once in footprints that allow 2 R_b of travel, as bounds: one that
            // goes further stops, and its window runs again one impact at a time, without them.
            const bool clump = detail::is_clump(w.scene);
            const double th = w.scene.impact.angle,
                         reach = clump ? detail::make_clump(w.scene).bounding : w.scene.projectile.radius,
                         along = clump ? 2.0 * reach : reach;
            const double cot = detail::is_normal_impact(w.scene.impact) ? 0.0 : std::cos(th) / std::sin(th);
            // (start_gap above the highest sphere: surface.top, 0 but with build-up, whose impacts
            // run one at a time, so it is the top this impact meets)
            const double approach = (w.scene.run.start_gap + surface.top) * cot;
            const double halo = reach + rs * (1.0 + skin_per_rs + 0.2);  // the list's, and a step
            w.travel = approach + along;
            w.footprint = w.travel + halo;
            if (clump) {
                // (the tight bounds below are a sphere's: a clump's footprint is its bound)
                w.soft_travel = approach + along * options.tight_footprint_scale;
                w.tight = w.soft_travel + halo;
                w.soft_floor = -std::numeric_limits<double>::infinity();
            } else if (threads > 1) {
                const double rp = reach;  // (a sphere's: R_p)
                // The tight footprint (docs/streams.md, Concurrency): while its centre stays
                // within soft_travel of the aim (the approach and 0.15 R_p) and above
                // soft_floor (3 h_p + 4 r_s below the lowest sphere so far), the particle's
                // list (a ball of R_l = R_p + r_s + skin about it, built at most 0.2 r_s a step
                // past a checked point) holds spheres within soft_travel + 0.2 r_s + sqrt(R_l^2
                // - above^2) of the aim horizontally, and a search visits sites up to two rows
                // and two sites further; the mean height under the aim reads sqrt(2 R_p h_p) (or
                // d) about it, as far again. Past either bound the impact stops, and the window
                // runs again one impact at a time: results never depend on the bounds.
                const double hp = plastic_penetration(w.scene);
                const double list = rp + rs * (1.0 + skin_per_rs), step = 0.2 * rs;
                const double margin = 2.0 * (surface.lattice.row_pitch + surface.lattice.spacing);
                w.soft_travel = std::min(w.travel, approach + 0.15 * rp * options.tight_footprint_scale);
                w.soft_floor = rp + rs + lowest - (3.0 * hp + 4.0 * rs) * options.tight_footprint_scale;
                const double above = std::max(w.soft_floor - step - surface.top, 0.0);
                const double list_reach = above < list ? std::sqrt(list * list - above * above) : 0.0;
                w.tight = std::max(w.soft_travel + step + list_reach,
                                   std::max(std::sqrt(2.0 * rp * hp), surface.lattice.spacing)) +
                          margin;
                // (where the sites are coarse against R_p the margin makes it no tighter: the
                // footprint, its travel the one bound)
                if (!(w.tight < w.footprint)) {
                    w.tight = w.footprint;
                    w.soft_travel = w.travel;  // (beyond it the window runs again, below)
                    w.soft_floor = -std::numeric_limits<double>::infinity();
                }
            }
            // it runs after every earlier impact of the window whose (tight) footprint it
            // meets; its depth is one more than theirs
            w.wave = 0;
            if (threads > 1)
                for (std::int64_t i = 0; i < j; ++i) {
                    const WindowImpact& v = window[static_cast<std::size_t>(i)];
                    const double dx = v.scene.impact.aim[0] - w.scene.impact.aim[0];
                    const double dy = v.scene.impact.aim[1] - w.scene.impact.aim[1];
                    const double r = v.tight + w.tight;
                    if (dx * dx + dy * dy < r * r) {
                        std::uint64_t* mine = &ancestors[static_cast<std::size_t>(j) * words];
                        const std::uint64_t* theirs = &ancestors[static_cast<std::size_t>(i) * words];
                        for (std::size_t u = 0; u < words; ++u) mine[u] |= theirs[u];
                        mine[static_cast<std::size_t>(i) / 64] |= std::uint64_t{1} << (i % 64);
                        w.wave = std::max(w.wave, v.wave + 1);
                        after[static_cast<std::size_t>(i)].push_back(static_cast<std::size_t>(j));
                        ++before[static_cast<std::size_t>(j)];
                    }
                }
            else
                w.wave = static_cast<int>(j);
            if (w.wave >= static_cast<int>(waves_size.size())) waves_size.resize(w.wave + 1, 0);
            out.largest_wave = std::max<std::int64_t>(out.largest_wave, ++waves_size[w.wave]);
        }
        // Each impact waits only for the earlier impacts of the window whose footprints it
        // meets (a dependency graph, not waves with a barrier between them): it starts as soon
        // as they are done, so a long impact holds up only the impacts that overlap it.
        // After a failed impact only the impacts before it still count (their rows are made,
        // then the stream stops at it, as if the impacts had run one by one).
        std::atomic<std::size_t> first_failed{window.size()};
        const auto one_at_a_time = [&] {
            for (std::size_t j = 0; j < window.size(); ++j) {
                run_one(window[j], storage->loops, false);
                if (window[j].error) {
                    first_failed = j;
                    break;
                }
            }
        };
        if (threads == 1) {
            one_at_a_time();
        } else {
            // Every sphere an impact that may run at the same time as another can reach is
            // stored first: those impacts store nothing. An impact that waits for every earlier
            // impact of the window and that every later one waits for (directly or through
            // others) runs alone, and stores the spheres it reaches as it goes, as on one thread:
            // where every footprint meets the one before it (a stream over a few mm, the craters
            // overlapping) nothing is stored ahead, which on a fine lattice is most of a
            // footprint's sites and of the run's time (docs/streams.md, Speed).
            const auto waits_for = [&](std::size_t k, std::size_t i) {
                return (ancestors[k * words + i / 64] >> (i % 64)) & 1u;
            };
            std::vector<std::size_t> ahead;  // the impacts whose footprints are stored
            for (std::size_t j = 0; j < window.size(); ++j) {
                bool alone = true;
                for (std::size_t i = 0; i < j && alone; ++i) alone = waits_for(j, i);
                for (std::size_t k = j + 1; k < window.size() && alone; ++k) alone = waits_for(k, j);
                if (!alone) ahead.push_back(j);
                else ++out.impacts_alone;
            }
            if (ahead.empty()) {  // (every impact alone: as on one thread)
                one_at_a_time();
            } else {
                const std::size_t stored_before = surface.spheres.size();
                // (room for them first: one allocation of each array instead of a doubling's
                // copies; the count is an upper bound where footprints overlap)
                if (surface.unbounded() && !ahead.empty()) {
                    std::size_t missing = 0;
                    for (const std::size_t j : ahead) {
                        const WindowImpact& w = window[j];
                        for_each_site_within(surface.lattice, w.scene.impact.aim[0], w.scene.impact.aim[1],
                                             w.tight, [&](std::int64_t I, std::int64_t J) {
                                                 missing += !surface.slot_of_site.contains(site_key(I, J));
                                             });
                    }
                    const std::size_t want = surface.spheres.size() + missing;
                    surface.spheres.for_each_array([&](auto& v) {
                        if (v.capacity() < want) v.reserve(std::max(want, v.capacity() + v.capacity() / 2));
                    });
                    surface.slot_of_site.reserve(want);
                }
                for (const std::size_t j : ahead) {
                    const WindowImpact& w = window[j];
                    store_sites_within(surface, w.scene.impact.aim[0], w.scene.impact.aim[1], w.tight);
                }
                // What the window can change, kept to put back if an impact leaves its tight
                // footprint: the state of the spheres stored before it within the tight footprints
                // (every impact of the window runs within its own); those stored since are
                // undisturbed.
                SurfaceArrays& a = surface.spheres;
                kept_slots.clear();
                kept.clear();
                kept_mark.assign(stored_before, 0);
                const auto keep = [&](std::int64_t I, std::int64_t J) {
                    std::int32_t i = -1;  // (-1: not stored)
                    if (surface.lattice.bounded) {
                        i = surface.lattice.patch_slot(I, J);
                    } else {
                        const auto it = surface.slot_of_site.find(site_key(I, J));
                        if (it != surface.slot_of_site.end()) i = it->second;
                    }
                    if (i < 0 || static_cast<std::size_t>(i) >= stored_before || kept_mark[i]) return;
                    kept_mark[i] = 1;
                    kept_slots.push_back(i);
                };
                for (const WindowImpact& w : window)
                    for_each_site_within(surface.lattice, w.scene.impact.aim[0], w.scene.impact.aim[1],
                                         w.tight, keep);
                for (const std::int32_t i : kept_slots)
                    a.for_each_dynamic_array(
                        [&](const auto& v) { kept.push_back(static_cast<double>(v[i])); });
                const auto waiting = std::make_unique<std::atomic<int>[]>(window.size());
                for (std::size_t j = 0; j < window.size(); ++j)
                    waiting[j].store(static_cast<int>(before[j]), std::memory_order_relaxed);
                tbb::task_group group;
                std::atomic<bool> left{false};  // an impact left its tight footprint
                std::function<void(std::size_t)> start_impact = [&](std::size_t j) {
                    if (j < first_failed.load() && !left.load()) {
                        auto& loops = loops_of.local();
                        if (!loops) loops = std::make_unique<detail::StepLoopBuffers>();
                        run_one(window[j], *loops, true);
                        if (window[j].outside) left = true;
                        if (window[j].error) {
                            std::size_t f = first_failed.load();
                            while (j < f && !first_failed.compare_exchange_weak(f, j)) {}
                        }
                    }
                    for (const std::size_t s : after[j])
                        if (waiting[s].fetch_sub(1) == 1) group.run([&start_impact, s] { start_impact(s); });
                };
                arena.execute([&] {
                    for (std::size_t j = 0; j < window.size(); ++j)
                        if (before[j] == 0) group.run([&start_impact, j] { start_impact(j); });
                    group.wait();
                });
                if (left) {
                    // The surface as it was before the window, then its impacts one at a time
                    // without the tight bounds (storing what they reach), as on one thread.
                    std::size_t e = 0;
                    for (const std::int32_t i : kept_slots)
                        a.for_each_dynamic_array([&](auto& v) {
                            v[i] = static_cast<std::remove_reference_t<decltype(v[i])>>(kept[e++]);
                        });
                    for (std::size_t i = stored_before; i < a.size(); ++i) {
                        a.for_each_dynamic_array([&](auto& v) { v[i] = 0; });
                        a.z[i] = a.z0[i];
                    }
                    ++out.windows_rerun;
                    first_failed = window.size();
                    for (WindowImpact& w : window) {
                        w.result = ImpactResult{};
                        w.changed.clear();
                        w.z_after.clear();
                        w.error = nullptr;
                        w.outside = false;
                    }
                    one_at_a_time();
                }
            }
        }

        // The rows, in impact order: each impact's wear from the heights the impacts before it
        // left (its footprint's spheres were changed by no impact between), the roughness of
        // the surface after it.
        const SurfaceArrays& a = surface.spheres;
        z.resize(a.size(), 0.0);  // new spheres were undisturbed (z = z0 = 0)
        if (shaped) {  // (and at s = 0)
            depth_normal.resize(a.size(), 0.0);
            depth_scratch.resize(a.size(), 0.0);
        }
        reached.resize(a.size(), 0);
        const auto by_site = [&](std::int32_t u, std::int32_t v) { return a.site[u] < a.site[v]; };
        for (std::size_t j = 0; j < window.size(); ++j) {
            WindowImpact& w = window[j];
            const std::int64_t k = start + static_cast<std::int64_t>(j);
            if (j == first_failed) {
                try {
                    std::rethrow_exception(w.error);
                } catch (const RunError& e) {
                    throw RunError("impact " + std::to_string(k) + " of the stream: " + e.what());
                }
            }
            double sum = 0;
            double tube_normal = 0, tube_scratch = 0;  // on a tube: sum a_i^0 ds of each part
            double below = 0, above = 0;  // build-up: the changes below and above the start
            if (shaped) {
                // sum a_i^0 (s_after - s_before): the first impact's is the single impact's
                // wear volume bit for bit (s_before = 0, the same sites in site order)
                const std::vector<double>& area = surface.curved.area;
                for (std::size_t e = 0; e < w.changed.size(); ++e) {
                    const std::int32_t i = w.changed[e];
                    sum += area[i] * ((w.normal_after[e] + w.scratch_after[e]) -
                                      (depth_normal[i] + depth_scratch[i]));
                    tube_normal += area[i] * (w.normal_after[e] - depth_normal[i]);
                    tube_scratch += area[i] * (w.scratch_after[e] - depth_scratch[i]);
                    if (build_up) {  // (s_i < 0: risen above the start, wear.build_up)
                        const double before = depth_normal[i] + depth_scratch[i],
                                     after = w.normal_after[e] + w.scratch_after[e];
                        below += area[i] * (std::max(after, 0.0) - std::max(before, 0.0));
                        above += area[i] * (std::max(-after, 0.0) - std::max(-before, 0.0));
                    }
                    depth_normal[i] = w.normal_after[e];
                    depth_scratch[i] = w.scratch_after[e];
                }
            } else {
                for (std::size_t e = 0; e < w.changed.size(); ++e) sum += z[w.changed[e]] - w.z_after[e];
            }
            if (build_up && !shaped)
                for (std::size_t e = 0; e < w.changed.size(); ++e) {
                    const std::int32_t i = w.changed[e];
                    const double before = a.z0[i] - z[i], after = a.z0[i] - w.z_after[e];
                    below += std::max(after, 0.0) - std::max(before, 0.0);
                    above += std::max(-after, 0.0) - std::max(-before, 0.0);
                }
            fresh.clear();  // (w.changed is in site order, and so is fresh)
            for (std::size_t e = 0; e < w.changed.size(); ++e) {
                const std::int32_t i = w.changed[e];
                z[i] = w.z_after[e];
                lowest = std::min(lowest, z[i]);
                if (!reached[i]) {
                    reached[i] = 1, reached_slots.push_back(i);
                    if (in_region(a.x[i], a.y[i], half)) fresh.push_back(i);
                }
            }
            if (!fresh.empty()) {
                merged.resize(reached_in_region.size() + fresh.size());
                std::merge(reached_in_region.begin(), reached_in_region.end(), fresh.begin(),
                           fresh.end(), merged.begin(), by_site);
                reached_in_region.swap(merged);
            }
            const ImpactResult& r = w.result;
            StreamImpact row;
            row.impact = k;
            row.aim_x = w.scene.impact.aim[0];
            row.aim_y = w.scene.impact.aim[1];
            row.speed = w.scene.impact.speed;
            row.angle = w.scene.impact.angle;
            row.radius = w.scene.projectile.radius;
            row.mass = particle_mass(w.scene);
            // (the first impact's is the single impact's wear volume, bit for bit: the same
            // spheres in the same order, z0 = 0; with build-up the volume removed, summed as it
            // left: a_s sum (z0 - z) is that to rounding, and its rounding made a stream that
            // removed nothing erode by -1e-25 mm^3/g)
            row.wear_volume = surface.area_per_sphere * sum;
            if (build_up) row.wear_volume = r.build_up ? r.build_up->removed : 0.0;
            row.wear_volume_normal = r.wear_volume_normal;
            row.wear_volume_scratch = r.wear_volume_scratch;
            if (shaped) {
                // (the curved run's own sums are over every site so far: this impact's are the
                // changes; with build-up the volume removed, as on the flat: the change of
                // sum a_i^0 s_i is that to rounding)
                row.wear_volume = build_up ? (r.build_up ? r.build_up->removed : 0.0) : sum;
                row.wear_volume_normal = tube_normal;
                row.wear_volume_scratch = tube_scratch;
                const ShapeImpact& si = *r.shape_impact;
                constexpr double deg = 180.0 / std::numbers::pi;
                row.local_angle_deg = si.local_angle_deg;
                row.contact_point = si.contact_point;
                if (ball) {  // the polar angle from the pole (+z) and the azimuth from +x
                    row.phi_deg = std::acos(std::clamp(si.normal[2], -1.0, 1.0)) * deg;
                    row.azimuth_deg = std::atan2(si.normal[1], si.normal[0]) * deg;
                } else {  // (a mesh's: the normal's tilt toward +x, as a tube's phi)
                    row.phi_deg = std::atan2(si.normal[0], si.normal[2]) * deg;
                }
            }
            cumulative += row.wear_volume;
            cumulative_mass += row.mass;
            row.cumulative_wear_volume = cumulative;
            row.cumulative_mass = cumulative_mass;
            row.cor = r.cor;
            row.rebound_angle_deg = r.rebound_angle_deg;
            row.max_depth = r.max_depth;
            const auto rough = roughness(z, surface, reached_in_region, sites);
            row.ra = rough[0];
            row.rq = rough[1];
            row.steps = r.steps;
            row.under_resolved = r.resolution.under_resolved;
            if (build_up) {
                row.displaced_volume = shaped ? below : surface.area_per_sphere * below;
                row.piled_volume = shaped ? above : surface.area_per_sphere * above;
                row.removed_volume = r.build_up ? r.build_up->removed : 0.0;
                row.removed_in_area = r.build_up ? r.build_up->removed_in_area : 0.0;
            }
            if (laws) laws->add_to(row);
            out.impacts.push_back(row);
            if (options.on_impact) options.on_impact(row);
            if (options.on_surface && options.surface_every > 0 && k % options.surface_every == 0) {
                // the heights after impact k (z), not the surface's, which later impacts of the
                // window may have changed already; the spheres of the final surface.csv so far
                // (on the unbounded lattice those impacts 1..k reached: the stored ones depend
                // on the thread count)
                std::vector<std::int32_t> order;
                if (reached_only) {
                    order = reached_slots;
                    std::sort(order.begin(), order.end(), [&](std::int32_t u, std::int32_t v) {
                        return a.site[u] < a.site[v];
                    });
                } else {
                    order = site_order(surface);
                }
                if (shaped) {
                    // its impacts run one at a time: the surface is impact k's, the sites' moves
                    // and their normal/scratch split too; its surface mesh (docs/vtk.md)
                    options.on_surface(k, snapshot(surface, std::move(order), SnapshotCells::triangles));
                } else {
                    SurfaceSnapshot frame = snapshot(surface, order);
                    for (std::size_t e = 0; e < order.size(); ++e) frame.z[e] = z[order[e]];
                    frame.depth_normal.clear();  // (per-sphere split: not kept per impact)
                    frame.depth_scratch.clear();
                    options.on_surface(k, frame);
                }
            }
        }
        if (!options.checkpoint.empty() && start + n <= st.impacts) {
            const bool stop = options.stop && options.stop->load();
            const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_save).count();
            if (stop || since >= options.checkpoint_interval) save();
            if (stop) {
                out.complete = false;
                out.summary = summarize_stream(scene, out.impacts);
                return out;
            }
        }
    }
    out.summary = summarize_stream(scene, out.impacts);
    // the spheres the impacts reached (a single impact's surface.csv: the same spheres); on a
    // tube with VTK their surface mesh (docs/vtk.md, "Curved targets")
    const SnapshotCells cells =
        scene.run.vtk || scene.run.vtk_every > 0 ? SnapshotCells::triangles : SnapshotCells::none;
    out.surface = reached_only ? snapshot(surface, reached_slots, cells) : snapshot(surface, cells);
    if (shaped && !surface.curved.mesh) {  // the wear around the tube or down the ball, its sum
        out.tube_wear = shape_wear(surface, site_order(surface), out.impacts);
        StreamTube t;
        t.radius = *scene.surface.radius;
        t.phi_bin_deg = kTubeBinDeg;
        double most = -1;
        for (const TubeWearBin& b : out.tube_wear) {
            t.wear_volume += b.displaced_volume;
            if (b.displaced_volume > most) most = b.displaced_volume, t.peak_phi_deg = (b.phi_lo + b.phi_hi) / 2;
        }
        t.erosion_value = t.wear_volume / out.summary.erodent_mass;
        out.summary.tube = t;
    }
    out.summary.wall_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

}  // namespace wearsim
