// Data layout of the surface: structure-of-arrays storage of the spheres, and the lattice
// geometry that finds the spheres under the particle by arithmetic on their site indices.
//
// A finite patch (surface.rows x surface.columns) stores every sphere, in site order. The
// unbounded lattice (no rows and columns) stores only the spheres a search has reached: an
// undisturbed sphere's position follows from its site, so a search computes it and stores the
// sphere (at z = z0 = 0) the first time it comes within the search radius. A hash map finds
// the slot of a stored site. Either way a search visits the spheres in site order, with the
// same position arithmetic, so the two give the same numbers wherever the crater stays inside
// the patch (tests/test_grid.cpp, tests/test_step_loops.cpp).
#pragma once

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "lattice/mesh_target.hpp"
#include "lattice/shape_lattice.hpp"
#include "wearsim/kernels/contact.hpp"
#include "wearsim/kernels/curved_site.hpp"
#include "wearsim/scene.hpp"

namespace wearsim {

// The ordered key of lattice site (I, J): I major, J minor.
constexpr std::int64_t site_key(std::int64_t I, std::int64_t J) {
    return I * (std::int64_t{1} << 32) + (J + (std::int64_t{1} << 31));
}
constexpr std::int64_t site_row(std::int64_t key) { return key >> 32; }
constexpr std::int64_t site_column(std::int64_t key) {
    return (key & 0xFFFFFFFF) - (std::int64_t{1} << 31);
}
// The lane (0..7) of site (I, J): 3 I + J mod 8, so that the nearest neighbours of a site (J +-
// 1 in its row, and the rows I +- 1) never share its lane and the lanes fill evenly.
constexpr int site_lane(std::int64_t key) {
    return static_cast<int>(((3 * site_row(key) + site_column(key)) % 8 + 8) % 8);
}

// The triangular lattice of docs/model.md section 1 in site indices: row I at
// x = I d sqrt(3)/2, site J of it at y = J d + s, s = d/2 on odd I. A finite patch of nx rows of
// ny spheres holds I in [-floor(nx/2), nx - 1 - floor(nx/2)], J likewise with ny.
struct LatticeGeometry {
    double spacing = 0;    // d [m]
    double row_pitch = 0;  // d sqrt(3)/2 [m]
    bool bounded = false;  // a finite patch
    std::int64_t row_lo = 0, row_hi = -1, column_lo = 0, column_hi = -1;  // the patch's sites
    // Unbounded: sites with |I|, |J| below this (site_key packs J in 32 bits), i.e. some
    // 2^30 spacings from the origin, kilometres at any lattice the engine can run.
    static constexpr std::int64_t kSiteLimit = std::int64_t{1} << 30;

    // The unbounded lattice of spacing d.
    static LatticeGeometry of_spacing(double d) {
        LatticeGeometry g;
        g.spacing = d;
        g.row_pitch = d * std::sqrt(3.0) / 2.0;
        return g;
    }

    double x(std::int64_t I) const { return static_cast<double>(I) * row_pitch; }
    double shift(std::int64_t I) const { return I % 2 != 0 ? spacing / 2.0 : 0.0; }
    double y(std::int64_t I, std::int64_t J) const {
        return static_cast<double>(J) * spacing + shift(I);
    }
    std::int64_t columns() const { return column_hi - column_lo + 1; }
    // The slot of site (I, J) of a finite patch: sites are stored in site order.
    std::int32_t patch_slot(std::int64_t I, std::int64_t J) const {
        return static_cast<std::int32_t>((I - row_lo) * columns() + (J - column_lo));
    }
};

// Surface spheres, structure of arrays. Each sphere has at most one contact (the particle), so
// the per-contact tangential spring is stored per sphere.
struct SurfaceArrays {
    std::vector<double> x, y;           // centre, fixed [m]
    std::vector<double> z, z0;          // centre height now and at t = 0 [m]
    std::vector<double> vz;             // wear velocity of the last step, -dz/dt [m/s]
    // the contact's history, as the tangential law declares it (kernels/contact.hpp
    // WEARSIM_CONTACT_HISTORY: Mindlin's spring xi_x, xi_y, xi_z [m] and its k_t [N/m])
#define WEARSIM_SURFACE_HISTORY(name, A) std::vector<double> name;
    WEARSIM_CONTACT_HISTORY(WEARSIM_SURFACE_HISTORY, _)
#undef WEARSIM_SURFACE_HISTORY
    std::vector<double> wear_normal;    // accumulated dz iV [m]
    std::vector<double> wear_scratch;   // accumulated dz_x iL [m]
    std::vector<std::uint8_t> flow_vertical, flow_lateral;  // flags of the last evaluation
    // accumulated plastic strain of the site's moves (wear.build_up = "pile_up": kernels/
    // build_up.hpp strain_increment; 0 without build-up)
    std::vector<double> plastic_strain;
    std::vector<std::uint8_t> on_edge;  // sphere on the patch boundary (row or column 0 / last)
    // The sphere's site (I, J) as one ordered key (site_key), and through it the lane of the
    // fast loop's sums it always goes to (site_lane): both depend on the site only, not on the
    // patch, the storage order or the neighbour list, so the fast loop adds the same
    // contributions in the same order whatever list holds them.
    std::vector<std::int64_t> site;

    std::size_t size() const { return x.size(); }

    // The arrays by what happens to them, each list written once here (the history's rows
    // generated from its declaration). f(array) for each:
    //  - the contact's history;
    template <class F>
    void for_each_history_array(F&& f) {
#define WEARSIM_HISTORY_ARRAY(name, A) f(name);
        WEARSIM_CONTACT_HISTORY(WEARSIM_HISTORY_ARRAY, _)
#undef WEARSIM_HISTORY_ARRAY
    }
    template <class F>
    void for_each_history_array(F&& f) const {
        const_cast<SurfaceArrays&>(*this).for_each_history_array(
            [&](const std::vector<double>& v) { f(v); });
    }
    //  - the contact state, back to none between two impacts on one surface (a stream): the
    //    wear velocity, the history, the flow flags;
    template <class F>
    void for_each_contact_array(F&& f) {
        f(vz);
        for_each_history_array(f);
        f(flow_vertical);
        f(flow_lateral);
    }
    //  - what changes during a run (a saved state holds these, in this order): the height,
    //    the contact state and the accumulated wear;
    template <class F>
    void for_each_dynamic_array(F&& f) {
        f(z);
        f(vz);
        for_each_history_array(f);
        f(wear_normal);
        f(wear_scratch);
        f(flow_vertical);
        f(flow_lateral);
        f(plastic_strain);
    }
    template <class F>
    void for_each_dynamic_array(F&& f) const {
        const_cast<SurfaceArrays&>(*this).for_each_dynamic_array(
            [&](const auto& v) { f(v); });
    }
    //  - every array (to reserve or clear them all at once): the above and what never changes
    //    (x, y, z0, on_edge, site).
    template <class F>
    void for_each_array(F&& f) {
        f(x);
        f(y);
        f(z0);
        f(on_edge);
        f(site);
        for_each_dynamic_array(f);
    }
};

// A curved target's sites (surface.shape = "cylinder" or "sphere"; docs/shapes.md): the shape's
// lattice (shape_lattice.hpp) and, per stored sphere (the same slots as SurfaceArrays), its
// outward unit normal n_i and area a_i^0. Stored as the unbounded flat's spheres are, when a
// search first reaches them; a site moves along -n_i (x, y and z change), its depth s_i is
// wear_normal + wear_scratch. Empty on the flat, whose step loops never read it.
struct CurvedSites {
    SurfaceShape shape = SurfaceShape::flat;
    std::optional<detail::CylinderLattice> cylinder;
    std::optional<detail::SphereLattice> sphere;
    // a mesh's sites and grid (surface.shape = "mesh"): every site stored up front, slot i its
    // site i (site_key(0, i)); shared by the storages of one mesh, never changed
    std::shared_ptr<const detail::MeshTarget> mesh;
    std::vector<std::int32_t> near;  // a mesh search's sites, sorted into site order
    std::vector<double> nx, ny, nz, area;
    // The deepest s_i so far [m]: a site within a distance of a point is within that distance
    // plus `sink` of the point at its undisturbed centre (the searches' bound).
    double sink = 0;
    // The sum of a_i^0 times the displacements applied so far [m^3] (history.csv's wear
    // volume: the sites' areas differ; the flat's is a_s times RunState::applied_sum).
    double applied_volume = 0;
    bool curved() const { return shape != SurfaceShape::flat; }
    // (an analytic shape's: a cylinder's or a sphere's, not a mesh's)
    double radius() const { return cylinder ? cylinder->radius() : sphere->radius(); }
    kernels::CurvedShape kind() const {
        return cylinder ? kernels::CurvedShape::cylinder : kernels::CurvedShape::sphere;
    }
};

// wear.removal_reference = "mean_surface" (docs/model.md section 3, "Build-up and removal"): the
// removal reference of each site of a rectangle of sites about an impact's aim, made before the
// impact from the surface as it then was (make_removal_reference); a site outside it, or with
// the field off (every other run), takes its start height z0.
struct RemovalReferenceField {
    bool on = false;
    std::int64_t row0 = 0, column0 = 0, rows = 0, columns = 0;
    std::vector<double> height;  // by (I - row0) * columns + (J - column0) [m]
    double at(std::int64_t I, std::int64_t J, double z0) const {
        if (!on) return z0;
        const std::int64_t i = I - row0, j = J - column0;
        if (i < 0 || i >= rows || j < 0 || j >= columns) return z0;
        const double h = height[static_cast<std::size_t>(i * columns + j)];
        return std::isnan(h) ? z0 : h;  // (NaN: a site the field does not set)
    }
};

struct Surface {
    SurfaceArrays spheres;
    LatticeGeometry lattice;
    // Unbounded lattice: the slot of each stored site (site_key -> index into `spheres`).
    std::unordered_map<std::int64_t, std::int32_t> slot_of_site;
    double sphere_radius = 0;     // r_s [m]
    double area_per_sphere = 0;   // a_s [m^2]
    double x_extent[2]{}, y_extent[2]{};  // range of sphere centres of a finite patch [m]
    // No sphere is above this height [m]: 0 while wear only lowers them; with build-up the
    // highest a pile has risen (the searches' bound, for_each_sphere_within).
    double top = 0;
    // a curved target's sites (empty on the flat; last, so the flat's members keep their places)
    CurvedSites curved;
    // removal's reference for the impact under way (wear.removal_reference; off: z0)
    RemovalReferenceField removal_reference;
    // a stream's aimed area about the origin (stream.area), half sides [m]; 0 otherwise: the
    // removal inside it is counted apart (StreamImpact::removed_in_area)
    double aimed_half[2]{};
    // whether (x, y) is inside the stream's aimed area (false outside a stream)
    bool in_aimed_area(double x, double y) const {
        return std::abs(x) < aimed_half[0] && std::abs(y) < aimed_half[1];
    }

    bool unbounded() const { return !lattice.bounded; }
    // Upper bound of the number of spheres any search of radius `radius` can return.
    std::int32_t max_within(double radius) const;
    // Stores the undisturbed sphere of site (I, J) (unbounded lattice; not stored yet) and
    // returns its slot.
    std::int32_t add_site(std::int64_t I, std::int64_t J);
    // A curved target: stores the undisturbed sphere of its shape's site (I, J) (not stored
    // yet), with its normal and area, and returns its slot.
    std::int32_t add_curved_site(std::int64_t I, std::int64_t J, const detail::SiteFrame& site);
};

// A mesh target (surface.shape = "mesh"): the surface of make_lattice_surface(spec) with the
// mesh's sites, all stored now, undisturbed, in site order (slot i is site i).
void attach_mesh_target(Surface& surface, std::shared_ptr<const detail::MeshTarget> target);

// A mesh target's sites whose centre, where the surface arrays have it now, the ray p + t v,
// t > 0, comes within `reach` of (a particle in free flight that may touch again: the impact's
// end on a mesh, impact_run.hpp), in site order: of all the sites, or (`among`) of those listed.
// Sites move only in contact, so a later point of the same free flight sees a subset of them:
// a free flight tests all the sites once and then only those still ahead.
void mesh_sites_ahead(const Surface& surface, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                      double reach, const std::vector<std::int32_t>* among,
                      std::vector<std::int32_t>& out);

// The sites of the lattice of `spec` (a finite patch, or unbounded), without its spheres.
LatticeGeometry lattice_geometry(const SurfaceSpec& spec);

// The lattice of docs/model.md section 1: a finite patch of spec.rows x spec.columns spheres
// (all stored, in site order), or without rows and columns the unbounded lattice (none stored
// yet). z = z0 = 0.
Surface make_lattice_surface(const SurfaceSpec& spec);

// Calls f(slot) for every sphere whose centre is closer than `radius` to (px, py, pz), in site
// order. On the unbounded lattice a sphere not yet stored stands at its undisturbed position
// and is stored when it is found. No sphere is ever above surface.top (0 while wear only lowers
// them), which bounds the rows and sites a search visits; the distance test itself is exact, in the same
// arithmetic as the contact law's (dx^2 + dy^2 + dz^2 < radius^2).
template <class F>
void for_each_sphere_within(Surface& surface, double px, double py, double pz, double radius,
                            F&& f) {
    if (!(std::isfinite(px) && std::isfinite(py) && std::isfinite(pz))) return;
    const LatticeGeometry& g = surface.lattice;
    SurfaceArrays& a = surface.spheres;
    const double r2 = radius * radius;
    // the horizontal reach: a sphere at z <= top is at least max(pz - top, 0) below the
    // particle (top = 0 without build-up: pz - 0.0 is pz, bit for bit)
    const double above = pz - surface.top > 0.0 ? pz - surface.top : 0.0;
    const double h2 = r2 - above * above;
    if (!(h2 > 0.0)) return;
    const double h = std::sqrt(h2);
    // Rows and sites are widened by one on each side: the visit is a superset of the spheres
    // within the radius whatever the rounding of these bounds, and the test below decides.
    double i0 = std::floor((px - h) / g.row_pitch) - 1.0, i1 = std::ceil((px + h) / g.row_pitch) + 1.0;
    const double lo = g.bounded ? static_cast<double>(g.row_lo) : -double(LatticeGeometry::kSiteLimit);
    const double hi = g.bounded ? static_cast<double>(g.row_hi) : double(LatticeGeometry::kSiteLimit);
    const double clo = g.bounded ? static_cast<double>(g.column_lo) : -double(LatticeGeometry::kSiteLimit);
    const double chi = g.bounded ? static_cast<double>(g.column_hi) : double(LatticeGeometry::kSiteLimit);
    i0 = std::max(i0, lo);
    i1 = std::min(i1, hi);
    if (!(i0 <= i1)) return;  // (before the casts: far off the patch, i0 may be any size)
    for (auto I = static_cast<std::int64_t>(i0); I <= static_cast<std::int64_t>(i1); ++I) {
        const double dxr = px - g.x(I);
        const double rest = h2 - dxr * dxr;
        const double half = rest > 0.0 ? std::sqrt(rest) : 0.0;
        const double s = g.shift(I);
        double j0 = std::floor((py - s - half) / g.spacing) - 1.0;
        double j1 = std::ceil((py - s + half) / g.spacing) + 1.0;
        j0 = std::max(j0, clo);
        j1 = std::min(j1, chi);
        if (!(j0 <= j1)) continue;
        for (auto J = static_cast<std::int64_t>(j0); J <= static_cast<std::int64_t>(j1); ++J) {
            std::int32_t i;
            if (g.bounded) {
                i = g.patch_slot(I, J);
            } else {
                const auto it = surface.slot_of_site.find(site_key(I, J));
                if (it == surface.slot_of_site.end()) {
                    // undisturbed: x, y from the site, z = 0
                    const double dx = px - g.x(I), dy = py - g.y(I, J), dz = pz - 0.0;
                    if (dx * dx + dy * dy + dz * dz < r2) f(surface.add_site(I, J));
                    continue;
                }
                i = it->second;
            }
            const double dx = px - a.x[i], dy = py - a.y[i], dz = pz - a.z[i];
            if (dx * dx + dy * dy + dz * dz < r2) f(i);
        }
    }
}

// The slot of a curved target's site (I, J) of frame `site` (its analytic lattice's), stored
// undisturbed now if it was not (the shapes' slot_of).
inline std::int32_t curved_slot_of(Surface& surface, std::int64_t I, std::int64_t J,
                                   const detail::SiteFrame& site) {
    const auto it = surface.slot_of_site.find(site_key(I, J));
    return it != surface.slot_of_site.end() ? it->second : surface.add_curved_site(I, J, site);
}

// A curved target's for_each_sphere_within: f(slot) for every sphere whose centre is closer
// than `radius` to p, in site order (the shape lattice's, shape_lattice.hpp), a site not stored
// yet stored when it is found. The lattice's search visits the sites whose undisturbed centre
// is within radius + sink (no site is deeper than sink); the test itself is on the sphere's
// centre now, in the contact law's arithmetic.
template <class F>
void for_each_curved_sphere_within(Surface& surface, double px, double py, double pz,
                                   double radius, F&& f) {
    if (!(std::isfinite(px) && std::isfinite(py) && std::isfinite(pz))) return;
    const CurvedSites& c = surface.curved;
    const SurfaceArrays& a = surface.spheres;
    const double r2 = radius * radius;
    const auto visit = [&](std::int64_t I, std::int64_t J, const detail::SiteFrame& site) {
        const std::int32_t i = curved_slot_of(surface, I, J, site);
        const double dx = px - a.x[i], dy = py - a.y[i], dz = pz - a.z[i];
        if (dx * dx + dy * dy + dz * dz < r2) f(i);
    };
    const Eigen::Vector3d q(px, py, pz);
    if (c.mesh) {  // the grid's cells about p, its sites tested where they are, in site order
        std::vector<std::int32_t>& near = surface.curved.near;
        near.clear();
        c.mesh->for_each_candidate(q, radius + c.sink, [&](std::int32_t i) {
            const double dx = px - a.x[i], dy = py - a.y[i], dz = pz - a.z[i];
            if (dx * dx + dy * dy + dz * dz < r2) near.push_back(i);
        });
        std::sort(near.begin(), near.end());
        for (const std::int32_t i : near) f(i);
        return;
    }
    if (c.cylinder)
        c.cylinder->for_each_site_within(q, radius + c.sink, visit);
    else
        c.sphere->for_each_site_within(q, radius + c.sink, visit);
}

// Appends to `out` (push_back) the index of every sphere whose centre is closer than `reach`
// to the point (px, py, pz), in site order: the contacts of a particle there, with
// reach = R_p + r_s.
template <class Out>
void find_contacts(Surface& surface, double px, double py, double pz, double reach, Out& out) {
    for_each_sphere_within(surface, px, py, pz, reach, [&](std::int32_t i) { out.push_back(i); });
}

// Calls f(I, J) for every lattice site whose centre is within `radius` of (x, y) horizontally
// (distance^2 < radius^2), in site order; on a finite patch only its sites. Nothing for a
// non-finite point or radius, or one beyond the unbounded lattice's site range.
template <class F>
void for_each_site_within(const LatticeGeometry& g, double x, double y, double radius, F&& f) {
    if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(radius)) || !(radius > 0.0))
        return;
    const double lim = static_cast<double>(LatticeGeometry::kSiteLimit) - 2.0;
    const double r2 = radius * radius;
    // rows and sites widened by one on each side: a superset, which the distance test decides
    const double i0 = std::floor((x - radius) / g.row_pitch) - 1.0,
                 i1 = std::ceil((x + radius) / g.row_pitch) + 1.0;
    const double j0 = std::floor((y - radius) / g.spacing) - 1.0,
                 j1 = std::ceil((y + radius) / g.spacing) + 1.0;
    if (!(std::abs(i0) < lim && std::abs(i1) < lim && std::abs(j0) < lim && std::abs(j1) < lim))
        return;
    for (auto I = static_cast<std::int64_t>(i0); I <= static_cast<std::int64_t>(i1); ++I) {
        if (g.bounded && (I < g.row_lo || I > g.row_hi)) continue;
        for (auto J = static_cast<std::int64_t>(j0); J <= static_cast<std::int64_t>(j1); ++J) {
            if (g.bounded && (J < g.column_lo || J > g.column_hi)) continue;
            const double dx = x - g.x(I), dy = y - g.y(I, J);
            if (dx * dx + dy * dy < r2) f(I, J);
        }
    }
}

// The mean height z of the sites within `radius` of (x, y) horizontally, as stored now (a site
// of the unbounded lattice not stored yet is at the flat, 0), over a disc of at least one
// spacing in radius, which always holds a site. Reads only; 0 exactly on a fresh flat. (The
// surface an impact meets, where earlier impacts may have worn it: engine/src/protocols/impact_run.hpp.)
double mean_surface_height(const Surface& surface, double x, double y, double radius);

// wear.removal_reference = "mean_surface": sets surface.removal_reference, for every site within
// `region` of (x, y) (as a rectangle of rows and sites that holds that disc), to the mean
// height z of the sites within `window` of it horizontally, as stored now (a site of the
// unbounded lattice not stored yet at the flat, 0; on a finite patch its own sites only). Exact
// on a plane or a uniform slope; a lip narrower than the window stands above it. The sums are
// per row, in site order, so the field depends on the surface only (a run resumed from a
// checkpoint makes the same).
void make_removal_reference(Surface& surface, double x, double y, double region, double window);

// wear.removal_reference = "aimed_mean": sets surface.removal_reference, for every site inside
// the aimed area (|x| < aimed_half[0], |y| < aimed_half[1]), to the mean height z of those
// sites as stored now (not stored yet: 0), summed in site order; the field is off without an
// aimed area.
void make_aimed_reference(Surface& surface);

// Wear volume a_s sum_i (z0 - z_i) (Eq. 6), summed in site order (so the same on a patch and
// on the unbounded lattice, where the spheres not stored add exact zeros).
double wear_volume(const Surface& surface);
// The same over the spheres `changed`, summed in their order, when no other sphere has moved
// (the others add exact zeros), in time independent of the patch size. In site order (as the
// fast loop gives them) it does not depend on the patch either.
double wear_volume(const Surface& surface, std::span<const std::int32_t> changed);

// The volumes below and above the start heights, a_s sum_i max(z0 - z_i, 0) and
// a_s sum_i max(z_i - z0, 0) (wear.build_up: displaced and piled; displaced - piled is the
// volume removed), and the highest pile, over `changed` as wear_volume's, in their order. On a
// curved target the same of the depths s_i along -n_i, weighted by the areas a_i^0.
struct DisplacedVolumes {
    double displaced = 0, piled = 0;  // [m^3]
    double highest = 0;               // max_i (z_i - z0), 0 if nothing stands above [m]
};
DisplacedVolumes displaced_volumes(const Surface& surface, std::span<const std::int32_t> changed);

// Deepest point of the worn surface, max_i (z0 - z_i) [m]; and over `changed` as above.
double crater_depth(const Surface& surface);
double crater_depth(const Surface& surface, std::span<const std::int32_t> changed);

// Every per-sphere state back to t = 0 (x, y, z0 and the edge flags do not change; the
// unbounded lattice forgets its stored spheres); or only the spheres `changed`, when no other
// sphere has changed since the last reset (on the unbounded lattice: the same as reset()).
void reset(Surface& surface);
void reset(Surface& surface, std::span<const std::int32_t> changed);

// Between two impacts on one surface (a stream): the contact state of the spheres `changed`
// (or of all) back to none: tangential springs, their stiffness, the wear velocity and the
// flow flags. Heights and the accumulated wear stay.
void clear_contact_state(Surface& surface);
void clear_contact_state(Surface& surface, std::span<const std::int32_t> changed);

// The slot of site (I, J): a patch's, or on the unbounded lattice the stored sphere's, stored
// undisturbed now if it was not.
std::int32_t slot_of(Surface& surface, std::int64_t I, std::int64_t J);

// Unbounded lattice: stores every site not stored yet whose centre is within `radius` of
// (x, y) horizontally, in site order, undisturbed (a finite patch stores all: nothing to do).
// Searches that stay in that disc then store nothing, so that they may run at once.
void store_sites_within(Surface& surface, double x, double y, double radius);

// The stored spheres' slots in site order (the storage order of a finite patch).
std::vector<std::int32_t> site_order(const Surface& surface);

}  // namespace wearsim
