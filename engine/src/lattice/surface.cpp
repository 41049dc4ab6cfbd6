// Surface lattice and its storage (data layout: surface.hpp).
#include "lattice/surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <unistd.h>

#include "util/text.hpp"
#include "wearsim/error.hpp"

#include "wearsim/kernels/wear.hpp"

namespace wearsim {

std::int32_t Surface::max_within(double radius) const {
    // A disc of radius r crosses at most floor(2 r / pitch) + 1 rows, each with at most
    // floor(2 r / d) + 1 of its sites inside (one more each for a distance test that rounds a
    // sphere at r in); O(1), so runs on large patches can ask every time.
    const LatticeGeometry& g = lattice;
    std::int64_t rows = static_cast<std::int64_t>(std::floor(2.0 * radius / g.row_pitch)) + 2;
    std::int64_t per_row = static_cast<std::int64_t>(std::floor(2.0 * radius / g.spacing)) + 2;
    if (g.bounded) {
        rows = std::min(rows, g.row_hi - g.row_lo + 1);
        per_row = std::min(per_row, g.columns());
    }
    if (curved.mesh) return curved.mesh->max_within(radius + curved.sink);  // (its grid's bound)
    if (curved.curved()) {
        // A curved lattice (shape_lattice.hpp) in a ball of radius r: an arc is at most pi/2
        // times its chord, so at most pi r / pitch rows (its pitch within a few % of the
        // flat's), and in a row at most pi r over its site pitch, which rounding keeps above
        // 2 d / 3 on a sphere's ring (n_I = round(x) <= 1.5 x for x >= 1): 2 and 3 times the
        // flat's counts bound them, and `sink` widens the search.
        const double r = radius + curved.sink;
        rows = static_cast<std::int64_t>(std::floor(4.0 * r / g.row_pitch)) + 3;
        per_row = static_cast<std::int64_t>(std::floor(6.0 * r / g.spacing)) + 3;
    }
    return static_cast<std::int32_t>(
        std::min<std::int64_t>(rows * per_row, std::numeric_limits<std::int32_t>::max()));
}

namespace {
// Appends the undisturbed sphere of site (I, J) (z = z0 = 0) to the arrays.
void append_sphere(SurfaceArrays& a, const LatticeGeometry& g, std::int64_t I, std::int64_t J,
                   bool on_edge) {
    a.for_each_array([](auto& v) { v.push_back(0); });  // z = z0 = 0, no contact, no wear
    a.x.back() = g.x(I);
    a.y.back() = g.y(I, J);
    a.on_edge.back() = on_edge ? 1 : 0;
    a.site.back() = site_key(I, J);
}
}  // namespace

std::int32_t Surface::add_site(std::int64_t I, std::int64_t J) {
    const auto slot = static_cast<std::int32_t>(spheres.size());
    if (spheres.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw RunError("the unbounded surface would store more than 2^31 spheres");
    append_sphere(spheres, lattice, I, J, false);
    slot_of_site.emplace(site_key(I, J), slot);
    return slot;
}

std::int32_t Surface::add_curved_site(std::int64_t I, std::int64_t J,
                                      const detail::SiteFrame& site) {
    const std::int32_t slot = add_site(I, J);
    spheres.x.back() = site.centre.x();
    spheres.y.back() = site.centre.y();
    spheres.z.back() = spheres.z0.back() = site.centre.z();
    curved.nx.push_back(site.normal.x());
    curved.ny.push_back(site.normal.y());
    curved.nz.push_back(site.normal.z());
    curved.area.push_back(site.area);
    return slot;
}

namespace {
// A mesh's sites back where they started (all stored: slot i is site i).
void restore_mesh_sites(Surface& s) {
    const detail::MeshTarget& t = *s.curved.mesh;
    SurfaceArrays& a = s.spheres;
    for (std::int32_t i = 0; i < t.size(); ++i) {
        const Eigen::Vector3d& x = t.sites.position[static_cast<std::size_t>(i)];
        a.x[i] = x.x();
        a.y[i] = x.y();
        a.z[i] = a.z0[i] = x.z();
    }
    a.for_each_dynamic_array([](auto& v) { std::fill(v.begin(), v.end(), 0); });
    a.z = a.z0;
    s.top = 0;
    s.curved.sink = s.curved.applied_volume = 0;
}
}  // namespace

void attach_mesh_target(Surface& s, std::shared_ptr<const detail::MeshTarget> target) {
    SurfaceArrays& a = s.spheres;
    a.for_each_array([](auto& v) { v.clear(); });
    CurvedSites& c = s.curved;
    for (auto* v : {&c.nx, &c.ny, &c.nz, &c.area}) v->clear();
    const std::size_t n = target->sites.position.size();
    a.for_each_array([&](auto& v) { v.assign(n, 0); });
    for (std::size_t i = 0; i < n; ++i) {
        a.site[i] = site_key(0, static_cast<std::int64_t>(i));
        c.nx.push_back(target->sites.normal[i].x());
        c.ny.push_back(target->sites.normal[i].y());
        c.nz.push_back(target->sites.normal[i].z());
        c.area.push_back(target->sites.area[i]);
    }
    c.mesh = std::move(target);
    restore_mesh_sites(s);
}

void mesh_sites_ahead(const Surface& surface, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                      double reach, const std::vector<std::int32_t>* among,
                      std::vector<std::int32_t>& out) {
    out.clear();
    const SurfaceArrays& a = surface.spheres;
    const double A = v.dot(v), r2 = reach * reach;
    if (!(A > 0.0)) return;
    const auto test = [&](std::int32_t i) {
        const Eigen::Vector3d d(p.x() - a.x[i], p.y() - a.y[i], p.z() - a.z[i]);
        const double B = d.dot(v), C = d.dot(d) - r2;
        // within reach now, or moving toward it on a line that enters its ball
        if (C < 0.0 || (B < 0.0 && B * B - A * C > 0.0)) out.push_back(i);
    };
    if (among) {
        for (const std::int32_t i : *among) test(i);
    } else {
        for (std::int32_t i = 0; i < static_cast<std::int32_t>(a.size()); ++i) test(i);
    }
}

namespace {
// A patch is allocated whole, up front: one that cannot fit is refused before it is, rather than
// have the kernel kill the process halfway (Linux overcommits: no bad_alloc is thrown). About
// 135 bytes per sphere, measured: 537 MB of peak memory for a run on a 2000 x 2000 patch. Half
// of the machine's memory at most, for the other buffers and other processes.
void check_patch_fits_in_memory(std::size_t spheres) {
    constexpr double kBytesPerSphere = 135;
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page <= 0) return;  // unknown: let the allocation decide
    const double memory = static_cast<double>(pages) * static_cast<double>(page);
    const double needed = kBytesPerSphere * static_cast<double>(spheres);
    if (needed <= 0.5 * memory) return;
    throw RunError("the surface patch of " + std::to_string(spheres) +
                   " spheres (surface.rows x surface.columns) needs about " +
                   detail::format_g(needed / 1e9, 3) + " GB, more than half of this machine's " +
                   detail::format_g(memory / 1e9, 3) +
                   " GB; leave out surface.rows and surface.columns for the unbounded lattice, "
                   "which stores only the spheres the particle comes near");
}
}  // namespace

LatticeGeometry lattice_geometry(const SurfaceSpec& spec) {
    LatticeGeometry g = LatticeGeometry::of_spacing(spec.spacing);
    if (!spec.rows || !spec.columns) return g;
    const int nx = *spec.rows, ny = *spec.columns;
    g.bounded = true;
    g.row_lo = -(nx / 2);
    g.row_hi = nx - 1 - nx / 2;
    g.column_lo = -(ny / 2);
    g.column_hi = ny - 1 - ny / 2;
    return g;
}

Surface make_lattice_surface(const SurfaceSpec& spec) {
    Surface s;
    s.sphere_radius = spec.sphere_radius;
    s.area_per_sphere = kernels::lattice_area_per_sphere(spec.spacing);
    LatticeGeometry& g = s.lattice;
    g = lattice_geometry(spec);
    if (spec.curved()) {  // (validate: unbounded, with a radius) nothing stored yet
        s.curved.shape = spec.shape;
        if (spec.shape == SurfaceShape::mesh || spec.shape == SurfaceShape::height_map)
            return s;  // (its sites: attach_mesh_target)
        if (spec.shape == SurfaceShape::cylinder)
            s.curved.cylinder.emplace(*spec.radius, spec.spacing);
        else
            s.curved.sphere.emplace(*spec.radius, spec.spacing);
        return s;
    }
    if (!g.bounded) return s;  // unbounded: nothing stored yet

    const int nx = *spec.rows, ny = *spec.columns;
    SurfaceArrays& a = s.spheres;
    const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    check_patch_fits_in_memory(n);
    a.for_each_array([&](auto& v) { v.reserve(n); });
    // in site order, I major: slot (I - row_lo) ny + (J - column_lo), the lattice order
    for (std::int64_t I = g.row_lo; I <= g.row_hi; ++I)
        for (std::int64_t J = g.column_lo; J <= g.column_hi; ++J)
            append_sphere(a, g, I, J,
                          I == g.row_lo || I == g.row_hi || J == g.column_lo || J == g.column_hi);
    s.x_extent[0] = g.x(g.row_lo);
    s.x_extent[1] = g.x(g.row_hi);
    s.y_extent[0] = s.y_extent[1] = a.y[0];
    for (const double y : a.y) {
        s.y_extent[0] = std::min(s.y_extent[0], y);
        s.y_extent[1] = std::max(s.y_extent[1], y);
    }
    return s;
}

// The stored spheres in site order: the storage order of a finite patch; sorted for the
// unbounded lattice, whose spheres are stored in the order the searches reached them.
std::vector<std::int32_t> site_order(const Surface& surface) {
    std::vector<std::int32_t> order(surface.spheres.size());
    std::iota(order.begin(), order.end(), 0);
    if (surface.unbounded())
        std::sort(order.begin(), order.end(), [&](std::int32_t u, std::int32_t v) {
            return surface.spheres.site[u] < surface.spheres.site[v];
        });
    return order;
}

double wear_volume(const Surface& surface) {
    if (surface.unbounded()) return wear_volume(surface, site_order(surface));  // (and curved)
    const auto& a = surface.spheres;
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += a.z0[i] - a.z[i];
    return surface.area_per_sphere * sum;
}

}  // namespace wearsim

namespace wearsim {

double mean_surface_height(const Surface& surface, double x, double y, double radius) {
    if (surface.curved.curved()) return 0.0;  // (a curved target's crest; single impacts only)
    const LatticeGeometry& g = surface.lattice;
    double sum = 0;
    std::int64_t n = 0;
    for_each_site_within(g, x, y, std::max(radius, g.spacing), [&](std::int64_t I, std::int64_t J) {
        if (g.bounded) {
            sum += surface.spheres.z[static_cast<std::size_t>(g.patch_slot(I, J))];
        } else if (const auto it = surface.slot_of_site.find(site_key(I, J));
                   it != surface.slot_of_site.end()) {
            sum += surface.spheres.z[static_cast<std::size_t>(it->second)];
        }  // (else the flat: adds 0)
        ++n;
    });
    return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

void make_removal_reference(Surface& surface, double x, double y, double region, double window) {
    const LatticeGeometry& g = surface.lattice;
    RemovalReferenceField& f = surface.removal_reference;
    // the region's rows and sites (a rectangle that holds the disc), and the window's reach
    const auto lo = [](double v) { return static_cast<std::int64_t>(std::floor(v)) - 1; };
    const auto hi = [](double v) { return static_cast<std::int64_t>(std::ceil(v)) + 1; };
    const std::int64_t r0 = lo((x - region) / g.row_pitch), r1 = hi((x + region) / g.row_pitch);
    const std::int64_t c0 = lo((y - region) / g.spacing), c1 = hi((y + region) / g.spacing);
    const std::int64_t wr = hi(window / g.row_pitch), wc = hi(window / g.spacing);
    // the heights of the rectangle widened by the window, as prefix sums along each row
    const std::int64_t b0 = r0 - wr, bc0 = c0 - wc;
    const std::int64_t brows = (r1 + wr) - b0 + 1, bcols = (c1 + wc) - bc0 + 1;
    std::vector<double> sum(static_cast<std::size_t>(brows * (bcols + 1)), 0.0);
    std::vector<std::int32_t> count(sum.size(), 0);
    for (std::int64_t i = 0; i < brows; ++i) {
        const std::int64_t I = b0 + i;
        const std::size_t row = static_cast<std::size_t>(i * (bcols + 1));
        for (std::int64_t j = 0; j < bcols; ++j) {
            const std::int64_t J = bc0 + j;
            double z = 0.0;
            int n = 1;
            if (g.bounded) {
                if (I < g.row_lo || I > g.row_hi || J < g.column_lo || J > g.column_hi)
                    n = 0;
                else
                    z = surface.spheres.z[static_cast<std::size_t>(g.patch_slot(I, J))];
            } else if (const auto it = surface.slot_of_site.find(site_key(I, J));
                       it != surface.slot_of_site.end()) {
                z = surface.spheres.z[static_cast<std::size_t>(it->second)];
            }  // (else the flat: 0)
            sum[row + j + 1] = sum[row + j] + z;
            count[row + j + 1] = count[row + j] + n;
        }
    }
    f.on = true;
    f.row0 = r0, f.column0 = c0, f.rows = r1 - r0 + 1, f.columns = c1 - c0 + 1;
    f.height.assign(static_cast<std::size_t>(f.rows * f.columns), 0.0);
    const double w2 = window * window;
    for (std::int64_t I = r0; I <= r1; ++I)
        for (std::int64_t J = c0; J <= c1; ++J) {
            const double xs = g.x(I), ys = g.y(I, J);
            double s = 0.0;
            std::int64_t n = 0;
            for (std::int64_t K = I - wr; K <= I + wr; ++K) {
                const double dx = xs - g.x(K), rest = w2 - dx * dx;
                if (!(rest > 0.0)) continue;
                const double h = std::sqrt(rest), c = ys - g.shift(K);
                // the sites L of row K with |L d + shift - ys| < h
                const std::int64_t l0 = std::max<std::int64_t>(
                    static_cast<std::int64_t>(std::floor((c - h) / g.spacing)) + 1, bc0);
                const std::int64_t l1 = std::min<std::int64_t>(
                    static_cast<std::int64_t>(std::ceil((c + h) / g.spacing)) - 1, bc0 + bcols - 1);
                if (l1 < l0) continue;
                const std::size_t row = static_cast<std::size_t>((K - b0) * (bcols + 1));
                s += sum[row + (l1 - bc0) + 1] - sum[row + (l0 - bc0)];
                n += count[row + (l1 - bc0) + 1] - count[row + (l0 - bc0)];
            }
            f.height[static_cast<std::size_t>((I - r0) * f.columns + (J - c0))] =
                n > 0 ? s / static_cast<double>(n) : 0.0;
        }
}

void make_aimed_reference(Surface& surface) {
    const LatticeGeometry& g = surface.lattice;
    RemovalReferenceField& f = surface.removal_reference;
    const double hx = surface.aimed_half[0], hy = surface.aimed_half[1];
    f.on = hx > 0.0 && hy > 0.0;
    if (!f.on) return;
    const std::int64_t r0 = static_cast<std::int64_t>(std::floor(-hx / g.row_pitch)) - 1,
                       r1 = static_cast<std::int64_t>(std::ceil(hx / g.row_pitch)) + 1;
    const std::int64_t c0 = static_cast<std::int64_t>(std::floor(-hy / g.spacing)) - 2,
                       c1 = static_cast<std::int64_t>(std::ceil(hy / g.spacing)) + 2;
    f.row0 = r0, f.column0 = c0, f.rows = r1 - r0 + 1, f.columns = c1 - c0 + 1;
    f.height.assign(static_cast<std::size_t>(f.rows * f.columns), std::nan(""));
    double sum = 0.0;
    std::int64_t n = 0;
    for (std::int64_t I = r0; I <= r1; ++I)
        for (std::int64_t J = c0; J <= c1; ++J) {
            if (!(std::abs(g.x(I)) < hx && std::abs(g.y(I, J)) < hy)) continue;
            if (g.bounded && (I < g.row_lo || I > g.row_hi || J < g.column_lo || J > g.column_hi))
                continue;
            double z = 0.0;
            if (g.bounded) {
                z = surface.spheres.z[static_cast<std::size_t>(g.patch_slot(I, J))];
            } else if (const auto it = surface.slot_of_site.find(site_key(I, J));
                       it != surface.slot_of_site.end()) {
                z = surface.spheres.z[static_cast<std::size_t>(it->second)];
            }
            sum += z;
            ++n;
        }
    const double mean = n > 0 ? sum / static_cast<double>(n) : 0.0;
    for (std::int64_t I = r0; I <= r1; ++I)
        for (std::int64_t J = c0; J <= c1; ++J)
            if (std::abs(g.x(I)) < hx && std::abs(g.y(I, J)) < hy)
                f.height[static_cast<std::size_t>((I - r0) * f.columns + (J - c0))] = mean;
}

double crater_depth(const Surface& surface) {
    if (surface.curved.curved()) return crater_depth(surface, site_order(surface));
    const auto& a = surface.spheres;
    double deepest = 0;
    for (std::size_t i = 0; i < a.size(); ++i) deepest = std::max(deepest, a.z0[i] - a.z[i]);
    return deepest;
}

void reset(Surface& surface) {
    SurfaceArrays& a = surface.spheres;
    surface.removal_reference.on = false;  // (made again by the impact that wants it)
    if (surface.curved.mesh) return restore_mesh_sites(surface);  // (all stored, always)
    if (surface.unbounded()) {  // back to no sphere stored (the arrays keep their capacity)
        a.for_each_array([](auto& v) { v.clear(); });
        surface.slot_of_site.clear();
        surface.top = 0;
        CurvedSites& c = surface.curved;
        for (auto* v : {&c.nx, &c.ny, &c.nz, &c.area}) v->clear();
        c.sink = c.applied_volume = 0;
        return;
    }
    a.for_each_dynamic_array([](auto& v) { std::fill(v.begin(), v.end(), 0); });
    a.z = a.z0;
    surface.top = 0;
}

double wear_volume(const Surface& surface, std::span<const std::int32_t> changed) {
    const auto& a = surface.spheres;
    if (surface.curved.curved()) {  // sum a_i^0 s_i (docs/shapes.md), s_i = wear_normal + wear_scratch
        double v = 0.0;
        for (const std::int32_t i : changed)
            v += surface.curved.area[i] * (a.wear_normal[i] + a.wear_scratch[i]);
        return v;
    }
    double sum = 0.0;
    for (const std::int32_t i : changed) sum += a.z0[i] - a.z[i];
    return surface.area_per_sphere * sum;
}

DisplacedVolumes displaced_volumes(const Surface& surface, std::span<const std::int32_t> changed) {
    const auto& a = surface.spheres;
    double below = 0.0, above = 0.0, highest = 0.0;
    if (surface.curved.curved()) {  // a_i^0 s_i, s_i = wear_normal + wear_scratch (< 0: risen)
        for (const std::int32_t i : changed) {
            const double s = a.wear_normal[i] + a.wear_scratch[i];
            if (s > 0.0) below += surface.curved.area[i] * s;
            else above -= surface.curved.area[i] * s;
            highest = std::max(highest, -s);
        }
        return {below, above, highest};
    }
    for (const std::int32_t i : changed) {
        const double dz = a.z0[i] - a.z[i];
        if (dz > 0.0) below += dz;
        else above -= dz;
        highest = std::max(highest, -dz);
    }
    return {surface.area_per_sphere * below, surface.area_per_sphere * above, highest};
}

std::int32_t slot_of(Surface& surface, std::int64_t I, std::int64_t J) {
    if (surface.lattice.bounded) return surface.lattice.patch_slot(I, J);
    const auto it = surface.slot_of_site.find(site_key(I, J));
    return it != surface.slot_of_site.end() ? it->second : surface.add_site(I, J);
}

double crater_depth(const Surface& surface, std::span<const std::int32_t> changed) {
    const auto& a = surface.spheres;
    double deepest = 0;
    if (surface.curved.curved()) {  // the deepest s_i, along its normal
        for (const std::int32_t i : changed)
            deepest = std::max(deepest, a.wear_normal[i] + a.wear_scratch[i]);
        return deepest;
    }
    for (const std::int32_t i : changed) deepest = std::max(deepest, a.z0[i] - a.z[i]);
    return deepest;
}

void reset(Surface& surface, std::span<const std::int32_t> changed) {
    if (surface.unbounded()) return reset(surface);
    surface.removal_reference.on = false;
    SurfaceArrays& a = surface.spheres;
    for (const std::int32_t i : changed) {
        a.for_each_dynamic_array([&](auto& v) { v[i] = 0; });
        a.z[i] = a.z0[i];
    }
    surface.top = 0;  // (only `changed` can have risen)
}

namespace {
void clear_contact_of(SurfaceArrays& a, std::int32_t i) {
    a.for_each_contact_array([&](auto& v) { v[i] = 0; });
}
}  // namespace

void clear_contact_state(Surface& surface) {
    for (std::size_t i = 0; i < surface.spheres.size(); ++i)
        clear_contact_of(surface.spheres, static_cast<std::int32_t>(i));
}

void clear_contact_state(Surface& surface, std::span<const std::int32_t> changed) {
    for (const std::int32_t i : changed) clear_contact_of(surface.spheres, i);
}

void store_sites_within(Surface& surface, double x, double y, double radius) {
    if (!surface.unbounded()) return;
    for_each_site_within(surface.lattice, x, y, radius, [&](std::int64_t I, std::int64_t J) {
        if (!surface.slot_of_site.contains(site_key(I, J))) surface.add_site(I, J);
    });
}

}  // namespace wearsim
