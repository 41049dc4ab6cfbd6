// Build-up and removal in the step (wear.build_up = "pile_up", wear.removal; docs/model.md
// section 3, "Build-up and removal"). Both drivers call these, at the same points of the step:
//  - step 5, after the flow rule: record_pile() keeps the step's ring (the particle's position,
//    the contact radius a^2 = the step's patch_radius2, the direction of motion) and the
//    volumes the flow displaced, and (removal) each flowing site's strain grows by
//    kernels::strain_increment;
//  - step 1 of the next step, after the flow moves: the step's rise per site of its ring
//    (kernels/build_up.hpp) joins the ledger (stepper.hpp PileLedger) while the ring stays the
//    same; the ledger is applied to the ring's sites (they rise, gather their strain, and lose
//    what stands above their start height once it reaches eps_c: removal) when the ring changes,
//    before the step's contact test whenever a site of the ring could be within the particle's
//    reach, and at the end of a run (settle_pile). The ring's centre is the particle's position
//    on a grid of d/4 and its direction of motion one of 64, so that the ring stays the same
//    for many steps and its sites are touched once for all of them.
// The reference driver applies it to the surface arrays, the fast one to its working set (and
// the surface arrays for ring sites outside it). Every per-site number is the same in both (the
// ring, the counts and the rises do not depend on an order); the volumes are the drivers' sums
// of the moves, equal to rounding.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "lattice/neighbour_list.hpp"
#include "lattice/surface.hpp"
#include "step/stepper.hpp"
#include "wearsim/kernels/build_up.hpp"
#include "wearsim/scene.hpp"

// Build-up's calls in a driver's step are functions of their own: inlined, they made the step
// of every scene (build-up or not) larger and its hot loops' code worse.
#define WEARSIM_OUT_OF_LINE [[gnu::noinline]]

namespace wearsim::detail {

// The scene's build-up and removal, as the step needs them.
struct BuildUpRule {
    bool pile_up = false;
    bool removal = false;  // by critical strain (Removal::critical_strain and the combination)
    bool cutting = false;  // the lateral flow's volume leaves (Removal::cutting and the combination)
    double critical_strain = 0;  // eps_c
    double spacing = 0;          // d
    double area_per_sphere = 0;  // a_s

    explicit BuildUpRule(const Scene& scene)
        : pile_up(scene.model.build_up == BuildUp::pile_up),
          removal(scene.model.removal == Removal::critical_strain ||
                  scene.model.removal == Removal::cutting_and_critical_strain),
          cutting(scene.model.removal == Removal::cutting ||
                  scene.model.removal == Removal::cutting_and_critical_strain),
          critical_strain(scene.model.critical_strain),
          spacing(scene.surface.spacing),
          area_per_sphere(kernels::lattice_area_per_sphere(scene.surface.spacing)) {}

    kernels::PileRing ring(const PendingPile& p) const {
        return kernels::pile_ring(p.cx, p.cy, p.contact_radius2, spacing, p.ex, p.ey);
    }
    // The ring's centre: the particle's horizontal position on a grid of d/4.
    double snap(double x) const { return std::nearbyint(x / (0.25 * spacing)) * (0.25 * spacing); }
};

// The ring's direction of motion: the unit horizontal velocity, turned to the nearest of 64
// directions (0, 0 without horizontal motion).
inline std::array<double, 2> pile_direction(double ex, double ey) {
    if (ex == 0.0 && ey == 0.0) return {0.0, 0.0};
    constexpr double kStep = 2.0 * std::numbers::pi / 64.0;
    const double turn = std::nearbyint(std::atan2(ey, ex) / kStep) * kStep;
    return {std::cos(turn), std::sin(turn)};
}

// Step 5: the step's ring and the volumes of its flow's moves. The centre c is the particle's
// position on the d/4 grid; the inner radius a bounds every contact's distance from c: the
// largest from the particle, sqrt(patch_radius2), plus |p_h - c|, rounded up to a multiple of
// d/8, so that it changes only as the contact grows.
inline void record_pile(RunState& st, const BuildUpRule& rule, double px, double py,
                        double patch_radius2, const kernels::WearStep& ws, double sum_normal,
                        double sum_scratch) {
    const double cx = rule.snap(px), cy = rule.snap(py);
    const double shift = std::sqrt((px - cx) * (px - cx) + (py - cy) * (py - cy));
    const double step = 0.125 * rule.spacing;
    const double a = std::ceil((std::sqrt(patch_radius2) + shift) / step) * step;
    const auto e = pile_direction(ws.ex, ws.ey);
    st.pile = PendingPile{cx, cy, a * a, e[0], e[1], rule.area_per_sphere * sum_normal,
                          rule.area_per_sphere * sum_scratch};
}

// Step 5 of a clump (RigidClump): its spheres in contact as one contact region. The centre c is
// the midpoint of the box of their horizontal centres, on the d/4 grid; the inner radius a
// bounds every contact's distance from c: the farthest of those centres from c plus the step's
// largest distance of a contact from its clump sphere (patch_radius2), rounded up to d/8; the
// direction is the horizontal full-step velocity of the clump sphere with the most contacts (the
// lowest k of a tie). Every input is the same in both drivers (no sum in contact order).
// contacts(k): clump sphere k's contacts in the step. (Right for one contact region, the
// usual case; two regions far apart share one wide ring.)
template <class Body, class Contacts>
void record_clump_pile(RunState& st, const BuildUpRule& rule, const Body& body,
                       Contacts&& contacts, double patch_radius2, double sum_normal,
                       double sum_scratch) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
    std::size_t lead = 0;
    std::int64_t most = 0;
    for (std::size_t k = 0; k < body.spheres(); ++k) {
        const auto n = static_cast<std::int64_t>(contacts(k));
        if (n == 0) continue;
        const Vec3& xk = body.centre(k);
        x0 = std::min(x0, xk.x()), x1 = std::max(x1, xk.x());
        y0 = std::min(y0, xk.y()), y1 = std::max(y1, xk.y());
        if (n > most) most = n, lead = k;
    }
    if (most == 0) return;  // (no contact, no flow)
    const double cx = rule.snap(0.5 * (x0 + x1)), cy = rule.snap(0.5 * (y0 + y1));
    double far = 0.0;
    for (std::size_t k = 0; k < body.spheres(); ++k) {
        if (contacts(k) == 0) continue;
        const double dx = body.centre(k).x() - cx, dy = body.centre(k).y() - cy;
        far = std::max(far, std::sqrt(dx * dx + dy * dy));
    }
    const double step = 0.125 * rule.spacing;
    const double a = std::ceil((std::sqrt(patch_radius2) + far) / step) * step;
    const Vec3 v = body.full_step_velocity(lead);
    const double vh = std::sqrt(v.x() * v.x() + v.y() * v.y());
    const auto e = pile_direction(vh > 0.0 ? v.x() / vh : 0.0, vh > 0.0 ? v.y() / vh : 0.0);
    st.pile = PendingPile{cx, cy, a * a, e[0], e[1], rule.area_per_sphere * sum_normal,
                          rule.area_per_sphere * sum_scratch};
}

[[noreturn]] inline void throw_pile_off_patch(double x, double y) {
    throw RunError("the pile-up ring around the contact at " + format_position(x, y) +
                   " reached the edge of the surface patch: the build-up would be wrong; enlarge "
                   "surface.rows / surface.columns or leave them out (the unbounded lattice)");
}

// Removal at a ring site after its rise: what stands above z0 once its strain has reached
// eps_c leaves, and its strain goes back to 0 (the material now at the surface is the one below
// the detached platelet). Returns the height removed [m].
inline double remove_above_start(double& z, double z0, double& strain, const BuildUpRule& rule) {
    const double h = kernels::removed_height(z, z0, strain, rule.critical_strain);
    if (h > 0.0) {
        z = z0;
        strain = 0.0;
    }
    return h;
}

inline kernels::PileRing ring_of(const PileLedger& l) {
    return {l.cx, l.cy, l.inner2, l.outer2, l.ex, l.ey};
}
inline bool same_ring(const PileLedger& l, const kernels::PileRing& r) {
    return l.cx == r.cx && l.cy == r.cy && l.inner2 == r.inner2 && l.outer2 == r.outer2 &&
           l.ex == r.ex && l.ey == r.ey;
}

// The working-set slots of a ring's sites `sphere` (surface indices; -1 outside the list), and
// the list's build count they are of (both drivers' ring sites, flat and curved).
inline void map_ring_slots(const std::vector<std::int32_t>& sphere, std::vector<std::int32_t>& slot,
                           std::int64_t& mapped_at, const NeighbourList& L) {
    for (std::size_t e = 0; e < sphere.size(); ++e) {
        const auto i = static_cast<std::size_t>(sphere[e]);
        slot[e] = i < L.slot_of_sphere.size() ? L.slot_of_sphere[i] : -1;
    }
    mapped_at = L.builds;
}

// The sites of the ledger's ring: the sites a run's rings can reach (every site within `radius`
// of a centre, in site order, stored now on the unbounded lattice; made 1.25 times as wide as
// the ring when it outgrows them), with their positions and (the fast driver) their slots in the
// working set; and of those the ring's own (index e, or ~e ahead), with the highest of them.
struct RingSites {
    double cx = 0, cy = 0, radius = 0;
    std::vector<std::int32_t> sphere;  // surface index
    std::vector<double> x, y, z0;      // position, removal's reference (the start height z0 or
                                       // the mean surface: wear.removal_reference)
    std::vector<std::int32_t> slot;    // working-set slot, -1 if not in the list
    std::int64_t mapped_at = -1;       // the list's build count when `slot` was made
    kernels::PileRing ring{};          // whose sites `inner` and `outer` list
    bool listed = false;
    // The ring's sites (index e, or ~e for a site ahead): those of its innermost shell (within d
    // of the nearest) rise step by step, the others through the ledger; of those, per shell of
    // width d outwards, the least distance from the centre and the greatest height as they
    // stand (the ledger's rises not yet applied), which bound how close they can be to the
    // particle (ledger_within_reach).
    std::vector<std::int32_t> inner, outer;
    std::vector<std::int32_t> outer_shell;  // each outer site's shell
    std::vector<double> shell_rho, shell_top;
    long members = 0, ahead = 0;
    void make(Surface& surface, double px, double py, double r) {
        cx = px, cy = py, radius = r;
        shell = surface.lattice.spacing;
        sphere.clear(), x.clear(), y.clear(), z0.clear();
        const LatticeGeometry& g = surface.lattice;
        for_each_site_within(g, px, py, r, [&](std::int64_t I, std::int64_t J) {
            const std::int32_t i = slot_of(surface, I, J);
            sphere.push_back(i);
            x.push_back(g.x(I));
            y.push_back(g.y(I, J));
            // (wear.removal_reference: z0, or the mean surface before the impact)
            z0.push_back(surface.removal_reference.at(I, J, surface.spheres.z0[i]));
        });
        slot.assign(sphere.size(), -1);
        mapped_at = -1;
        listed = false;
    }
    // The slots of the sites in a working set (after each of its builds).
    void map(const NeighbourList& L) { map_ring_slots(sphere, slot, mapped_at, L); }
    // The sites of ring r (made wider first if they do not hold it); `sites` the driver's view
    // of them (below), for the ring's highest site.
    template <class Sites>
    void list_ring(Surface& surface, const kernels::PileRing& r, Sites&& sites) {
        const double outer_radius = std::sqrt(r.outer2);
        const double dx = r.cx - cx, dy = r.cy - cy;
        if (sphere.empty() || !(std::sqrt(dx * dx + dy * dy) + outer_radius < radius))
            make(surface, r.cx, r.cy, 1.25 * outer_radius + 2.0 * std::sqrt(r.outer2 - r.inner2));
        if (listed && r.cx == ring.cx && r.cy == ring.cy && r.inner2 == ring.inner2 &&
            r.outer2 == ring.outer2 && r.ex == ring.ex && r.ey == ring.ey)
            return;
        inner.clear(), outer.clear(), outer_shell.clear();
        members = ahead = 0;
        double nearest = std::numeric_limits<double>::infinity();
        const auto rho_of = [&](std::size_t e) {
            const double dx = x[e] - r.cx, dy = y[e] - r.cy;
            return std::sqrt(dx * dx + dy * dy);
        };
        for (std::size_t e = 0; e < sphere.size(); ++e)
            if (kernels::in_pile_ring(r, x[e], y[e])) nearest = std::min(nearest, rho_of(e));
        shell_rho.clear();
        for (std::size_t e = 0; e < sphere.size(); ++e) {
            if (!kernels::in_pile_ring(r, x[e], y[e])) continue;
            const bool is_ahead = kernels::ahead_in_pile_ring(r, x[e], y[e]);
            const auto code = static_cast<std::int32_t>(is_ahead ? ~e : e);
            ++members;
            ahead += is_ahead ? 1 : 0;
            const double rho = rho_of(e);
            const auto k = static_cast<std::size_t>(std::floor((rho - nearest) / shell));
            if (k == 0) {
                inner.push_back(code);
                continue;
            }
            outer.push_back(code);
            outer_shell.push_back(static_cast<std::int32_t>(k - 1));
            if (shell_rho.size() < k) shell_rho.resize(k, std::numeric_limits<double>::infinity());
            shell_rho[k - 1] = std::min(shell_rho[k - 1], rho);
        }
        ring = r;
        listed = true;
        bound(sites);
    }
    // The outer shells' greatest heights now.
    template <class Sites>
    void bound(Sites&& sites) {
        shell_top.assign(shell_rho.size(), -std::numeric_limits<double>::infinity());
        for (std::size_t m = 0; m < outer.size(); ++m) {
            const std::int32_t code = outer[m];
            const double z = sites.z(static_cast<std::size_t>(code < 0 ? ~code : code));
            shell_top[outer_shell[m]] = std::max(shell_top[outer_shell[m]], z);
        }
    }
    double shell = 0;  // d
};

// Rises the sites `codes` of the ring by `rise` (`rise_ahead` ahead), with their strains and
// (removal) the loss of what stands above the reference; adds the volume removed [m^3] to
// st.removed_volume (and of it, what left the aimed area, to st.removed_in_area). `view`: the
// driver's view of the ring's sites (SurfaceSites, ListSites below).
template <class Sites>
void raise_sites(const std::vector<std::int32_t>& codes, const RingSites& sites,
                 Surface& surface, RunState& st, const BuildUpRule& rule, double rise,
                 double rise_ahead, double strain, double strain_ahead, Sites&& view) {
    double removed = 0.0, in_area = 0.0, top = surface.top;
    for (const std::int32_t code : codes) {
        const bool ahead = code < 0;
        const auto e = static_cast<std::size_t>(ahead ? ~code : code);
        double& z = view.z(e);
        z += ahead ? rise_ahead : rise;
        if (rule.removal) {  // (without removal nothing reads the strain)
            double& s = view.strain(e);
            s += ahead ? strain_ahead : strain;
            const double h = remove_above_start(z, sites.z0[e], s, rule);
            removed += h;
            if (h > 0.0 && surface.in_aimed_area(sites.x[e], sites.y[e])) in_area += h;
        }
        top = std::max(top, z);
        view.raised(e, z);
    }
    surface.top = top;
    st.removed_volume += rule.area_per_sphere * removed;
    st.removed_in_area += rule.area_per_sphere * in_area;
}

// Applies the ledger to its ring's outer sites and closes it (`view` as in raise_sites).
template <class Sites>
void apply_ledger(RingSites& sites, Surface& surface, RunState& st, const BuildUpRule& rule,
                  Sites&& view) {
    PileLedger& l = st.ledger;
    if (!l.open) return;
    sites.list_ring(surface, ring_of(l), view);
    raise_sites(sites.outer, sites, surface, st, rule, l.rise_all, l.rise_all + l.rise_ahead,
                l.strain_all, l.strain_all + l.strain_ahead, view);
    l = PileLedger{};
    sites.bound(view);
}

// Step 1: the last step's pile into the ledger (the ledger applied first if its ring is
// another). The rises: the displaced volume over the ring's sites, a_s times the rises times the
// counts giving it back to rounding.
template <class Sites>
void pile_into_ledger(RingSites& sites, Surface& surface, RunState& st, const BuildUpRule& rule,
                      Sites&& view) {
    const PendingPile& pile = st.pile;
    if (!pile.any()) return;
    const kernels::PileRing ring = rule.ring(pile);
    const double outer = std::sqrt(ring.outer2);
    if (surface.lattice.bounded &&
        (ring.cx - outer < surface.x_extent[0] || ring.cx + outer > surface.x_extent[1] ||
         ring.cy - outer < surface.y_extent[0] || ring.cy + outer > surface.y_extent[1]))
        throw_pile_off_patch(ring.cx, ring.cy);
    PileLedger& l = st.ledger;
    if (l.open && !same_ring(l, ring)) apply_ledger(sites, surface, st, rule, view);
    sites.list_ring(surface, ring, view);
    const long n_all = sites.members;
    if (n_all == 0) throw_pile_off_patch(ring.cx, ring.cy);
    // (cutting: the lateral flow's volume leaves as the step's chip)
    const double chip = rule.cutting ? pile.volume_ahead : 0.0;
    st.removed_volume += chip;
    const kernels::PileRise rise = kernels::pile_rise(
        pile.volume_all, pile.volume_ahead - chip, n_all, sites.ahead, rule.area_per_sphere);
    const double inv_a = 1.0 / std::sqrt(ring.inner2);
    const double strain_all = kernels::strain_increment(rise.all, inv_a);
    const double strain_ahead = kernels::strain_increment(rise.ahead, inv_a);
    raise_sites(sites.inner, sites, surface, st, rule, rise.all, rise.all + rise.ahead,
                strain_all, strain_all + strain_ahead, view);
    if (!l.open) {
        l = PileLedger{true, ring.cx, ring.cy, ring.inner2, ring.outer2, ring.ex, ring.ey,
                       0.0, 0.0, 0.0, 0.0};
    }
    l.rise_all += rise.all;
    l.rise_ahead += rise.ahead;
    l.strain_all += strain_all;
    l.strain_ahead += strain_ahead;
    st.pile = PendingPile{};
}

// Before the contact test of a step: whether an outer site of the ledger's ring could be within
// the reach r of the particle at p, with the rises still to apply (the inner shell's are up to
// date). A ring site at distance rho from
// the ring's centre c is farther than rho - |p_h - c| from p horizontally, and no higher than its
// height now plus the larger rise.
inline bool ledger_within_reach(const RingSites& sites, const PileLedger& l, const Vec3& p,
                                double reach) {
    if (!l.open) return false;
    const double dx = p.x() - l.cx, dy = p.y() - l.cy;
    const double shift = std::sqrt(dx * dx + dy * dy);
    const double rise = l.rise_all + l.rise_ahead;
    const double limit = reach * reach * (1.0 + 1e-9);  // (a margin for the rounding of this bound)
    const auto close = [&](double rho, double z) {
        const double h = rho - shift, v = p.z() - (z + rise);
        return !(h > 0.0) || !(v > 0.0) || h * h + v * v <= limit;
    };
    for (std::size_t k = 0; k < sites.shell_rho.size(); ++k)
        if (sites.shell_top[k] > -std::numeric_limits<double>::infinity() &&
            close(sites.shell_rho[k], sites.shell_top[k]))
            return true;
    return false;
}

// The drivers' views of the ring's sites: z(e) and strain(e), site e's height and plastic
// strain as the driver holds them, and raised(e, z) after each rise.
// The reference driver's: the surface arrays.
struct SurfaceSites {
    RingSites& sites;
    SurfaceArrays& sp;
    double& z(std::size_t e) const { return sp.z[sites.sphere[e]]; }
    double& strain(std::size_t e) const { return sp.plastic_strain[sites.sphere[e]]; }
    static void raised(std::size_t, double) {}
};

// The fast driver's: a ring site in the working set rises there, one outside it on the surface
// arrays, which marks the list stale (rebuilt in step 2, before any contact test) if the site has
// come within the list's radius of its centre, where the list's promise (every sphere outside it
// is farther than R + r_s + skin) would no longer hold.
struct ListSites {
    RingSites& sites;
    NeighbourList& L;
    SurfaceArrays& sp;
    double& z(std::size_t e) const {
        if (sites.mapped_at != L.builds) sites.map(L);
        const std::int32_t k = sites.slot[e];
        return k >= 0 ? L.z[k] : sp.z[sites.sphere[e]];
    }
    // (after z(e), which maps the slots)
    double& strain(std::size_t e) const {
        const std::int32_t k = sites.slot[e];
        return k >= 0 ? L.plastic_strain[k] : sp.plastic_strain[sites.sphere[e]];
    }
    void raised(std::size_t e, double z) const {
        if (sites.slot[e] >= 0) return;
        L.touch(sites.sphere[e]);
        const double dx = sites.x[e] - L.centre.x(), dy = sites.y[e] - L.centre.y(),
                     dz = z - L.centre.z();
        if (dx * dx + dy * dy + dz * dz < L.radius * L.radius) L.built = false;
    }
};


// ---- a curved target (surface.shape != "flat"; docs/shapes.md, "Build-up and removal on a
// shape") ----
// The flat's rule in the tangent plane of the contact: the ring a < rho < max(2 a, a + 2 d)
// about c, rho a site's undisturbed centre's distance from c in the tangent plane of n_c (sites
// on the far side, n_i . n_c <= 0, left out); the rise h = V / sum a_i^0 over the ring's sites
// (theirs differ in area), ahead by the tangential velocity; a site rises along its own +n_i
// (its depth s_i = wear_normal + wear_scratch falls by h, the rise counted in wear_normal);
// removal takes what stands above the start, s_i < 0, back to s_i = 0. There is no ledger:
// every step's rises go to every ring site at once (a few hundred to a thousand sites a step);
// c and e are snapped, as on the flat, so that the ring's sites are listed again only when it
// changes.

// Stored curved site i's undisturbed frame: its centre x0_i on the shape, normal, area.
inline SiteFrame undisturbed_site(const Surface& surface, std::int32_t i) {
    const CurvedSites& c = surface.curved;
    if (c.mesh) {
        const auto k = static_cast<std::size_t>(i);  // (a mesh's slot i is its site i)
        return {c.mesh->sites.position[k], c.mesh->sites.normal[k], c.area[k]};
    }
    const std::int64_t key = surface.spheres.site[static_cast<std::size_t>(i)];
    return c.cylinder ? c.cylinder->site(site_row(key), site_column(key))
                      : c.sphere->site(site_row(key), site_column(key));
}

// A unit tangent t1 of the plane of normal n (t2 = n x t1): a fixed function of n, so that the
// snapped ring is the same in both drivers.
inline Vec3 tangent_of(const Vec3& n) {
    const Vec3 axis = std::abs(n.y()) < 0.9 ? Vec3(0.0, 1.0, 0.0) : Vec3(1.0, 0.0, 0.0);
    return axis.cross(n).normalized();
}

// The sites a curved run's rings can reach (every site whose undisturbed centre is within
// `radius` of a centre, in site order, stored now; made again about a ring's centre when a ring
// outgrows them), with their undisturbed frames and (the fast driver) their slots in the working
// set; of those the ring's own (index e, or ~e ahead) with their areas' sums; and the
// undisturbed frames of the contacts by slot (made once per site).
struct CurvedRingSites {
    Vec3 centre = Vec3::Zero();
    double radius = 0;
    std::vector<std::int32_t> sphere;  // surface index
    std::vector<Vec3> x0, n;           // undisturbed centre, normal
    std::vector<double> area;          // a_i^0
    std::vector<std::int32_t> slot;    // working-set slot, -1 if not in the list
    std::int64_t mapped_at = -1;
    PendingPile ring{};  // whose sites `members` lists (its centre, normal, radii, direction)
    bool listed = false;
    std::vector<std::int32_t> members;
    double area_all = 0, area_ahead = 0;
    // by surface slot: the site it was made for (-1: none yet) and its undisturbed frame
    std::vector<std::int64_t> frame_site;
    std::vector<SiteFrame> frame;

    // (the frames of every stored slot have their place: frame_of moves none of them)
    void hold_frames(const Surface& surface) {
        if (frame_site.size() < surface.spheres.size()) {
            frame_site.resize(surface.spheres.size(), -1);
            frame.resize(frame_site.size());
        }
    }
    // (after hold_frames)
    const SiteFrame& frame_of(const Surface& surface, std::int32_t i) {
        const auto k = static_cast<std::size_t>(i);
        const std::int64_t key = surface.spheres.site[k];
        if (frame_site[k] != key) frame_site[k] = key, frame[k] = undisturbed_site(surface, i);
        return frame[k];
    }

    void make(Surface& surface, const Vec3& c, double r) {
        centre = c, radius = r;
        sphere.clear(), x0.clear(), n.clear(), area.clear();
        const CurvedSites& cs = surface.curved;
        const auto add = [&](std::int32_t i, const SiteFrame& f) {
            sphere.push_back(i), x0.push_back(f.centre), n.push_back(f.normal);
            area.push_back(f.area);
        };
        if (cs.mesh) {
            std::vector<std::int32_t> near;
            cs.mesh->for_each_candidate(c, r, [&](std::int32_t i) {
                if ((cs.mesh->sites.position[static_cast<std::size_t>(i)] - c).squaredNorm() < r * r)
                    near.push_back(i);
            });
            std::sort(near.begin(), near.end());  // (slot i is site i: site order)
            for (const std::int32_t i : near) add(i, undisturbed_site(surface, i));
        } else {
            const auto visit = [&](std::int64_t I, std::int64_t J, const SiteFrame& f) {
                add(curved_slot_of(surface, I, J, f), f);
            };
            if (cs.cylinder)
                cs.cylinder->for_each_site_within(c, r, visit);
            else
                cs.sphere->for_each_site_within(c, r, visit);
        }
        slot.assign(sphere.size(), -1);
        mapped_at = -1;
        listed = false;
    }
    void map(const NeighbourList& L) { map_ring_slots(sphere, slot, mapped_at, L); }
    static bool same(const PendingPile& a, const PendingPile& b) {
        return a.cx == b.cx && a.cy == b.cy && a.cz == b.cz && a.nx == b.nx && a.ny == b.ny &&
               a.nz == b.nz && a.contact_radius2 == b.contact_radius2 && a.ex == b.ex &&
               a.ey == b.ey && a.ez == b.ez;
    }
    // The sites of the ring of pile p (its outer radius^2 outer2), made wider first if they do
    // not hold it.
    void list_ring(Surface& surface, const PendingPile& p, double outer2, double spacing) {
        if (listed && same(p, ring)) return;
        const Vec3 c(p.cx, p.cy, p.cz), nc(p.nx, p.ny, p.nz), e(p.ex, p.ey, p.ez);
        const double outer = std::sqrt(outer2);
        // (a site within `outer` of c in the tangent plane, on the near side of a convex shape
        // of radius >= outer, is within sqrt(2) outer of c in space: 1.5 outer holds it)
        if (sphere.empty() || !((c - centre).norm() + 1.5 * outer < radius))
            make(surface, c, 1.5 * outer + 4.0 * spacing);
        members.clear();
        double all = 0.0, ahead = 0.0;
        for (std::size_t k = 0; k < sphere.size(); ++k) {
            if (!(n[k].dot(nc) > 0.0)) continue;  // (the shape's far side)
            const Vec3 d = x0[k] - c;
            const double dn = d.dot(nc), rho2 = d.squaredNorm() - dn * dn;
            if (!(rho2 > p.contact_radius2 && rho2 < outer2)) continue;
            const bool is_ahead = d.dot(e) > 0.0;
            members.push_back(static_cast<std::int32_t>(is_ahead ? ~k : k));
            all += area[k];
            if (is_ahead) ahead += area[k];
        }
        area_all = all, area_ahead = ahead;
        ring = p;
        listed = true;
    }
};

// Step 5 on a curved target: the ring's plane, the tangent plane of the contact site k whose
// undisturbed centre x0_k is nearest the particle's centre p in its own tangent plane (the site
// under the particle; ties: the lowest site), its normal n_c = n_k; its centre c, the foot of p
// on that plane, snapped to a grid of d/4 in the plane's tangents (tangent_of) about x0_k (on the
// flat: the flat's centre, the particle's horizontal position on the d/4 grid); the inner radius
// a, the largest distance of a contact's undisturbed centre from c in that plane, rounded up to
// d/8 (at least d/8); e the tangential velocity turned to the nearest of 64 directions in the
// plane. contacts(f): f(slot) for each contact of the step, in any order (the same set in both
// drivers); volume_all = sum a_i^0 dz iV, volume_ahead = sum a_i^0 dz_x iL. (The site nearest p
// in space is no centre: in a plastic crater every contact is about R_p + r_s - delta from p.)
template <class Contacts>
void record_curved_pile(RunState& st, const BuildUpRule& rule, const Surface& surface,
                        CurvedRingSites& sites, const Vec3& p, const Vec3& v,
                        Contacts&& contacts, double volume_all, double volume_ahead) {
    thread_local std::vector<const SiteFrame*> frames;
    thread_local std::vector<std::int32_t> slots;
    frames.clear(), slots.clear();
    contacts([&](std::int32_t i) { slots.push_back(i); });
    sites.hold_frames(surface);
    for (const std::int32_t i : slots) frames.push_back(&sites.frame_of(surface, i));
    const std::vector<std::int64_t>& key = surface.spheres.site;
    std::size_t best = frames.size();
    double best2 = std::numeric_limits<double>::infinity();
    for (std::size_t m = 0; m < frames.size(); ++m) {
        const Vec3 d = p - frames[m]->centre;
        const double dn = d.dot(frames[m]->normal), t2 = d.squaredNorm() - dn * dn;
        if (t2 < best2 || (t2 == best2 && key[slots[m]] < key[slots[best]])) best2 = t2, best = m;
    }
    if (best == frames.size()) return;
    const Vec3 n = frames[best]->normal, x0 = frames[best]->centre;
    const Vec3 t1 = tangent_of(n), t2 = n.cross(t1);
    const Vec3 o = p - x0;
    const double u = o.dot(t1), w = o.dot(t2), cu = rule.snap(u), cw = rule.snap(w);
    const Vec3 c = x0 + cu * t1 + cw * t2;
    // (as the flat's: the contacts' largest distance from the foot f of p plus |f - c|)
    const Vec3 f = x0 + u * t1 + w * t2;
    double far2 = 0.0;
    for (const SiteFrame* s : frames) {
        const Vec3 d = s->centre - f;
        const double dn = d.dot(n);
        far2 = std::max(far2, d.squaredNorm() - dn * dn);
    }
    const double shift = std::sqrt((u - cu) * (u - cu) + (w - cw) * (w - cw));
    const double step = 0.125 * rule.spacing;
    const double a = std::max(step, std::ceil((std::sqrt(far2) + shift) / step) * step);
    const auto dir = pile_direction(v.dot(t1), v.dot(t2));  // (0, 0 without tangential motion)
    const Vec3 e = dir[0] * t1 + dir[1] * t2;
    st.pile = PendingPile{c.x(), c.y(), a * a, e.x(), e.y(), volume_all,
                          volume_ahead, c.z(), n.x(), n.y(), n.z(), e.z()};
}

// Step 1 on a curved target: the last step's pile onto its ring's sites at once, with their
// strains and (removal) the loss of what stands above the start; (cutting) the lateral flow's
// volume leaves. `view`: the driver's view of the ring's sites (CurvedSurfaceSites,
// CurvedListSites below).
template <class Sites>
void pile_onto_curved_ring(CurvedRingSites& sites, Surface& surface, RunState& st,
                           const BuildUpRule& rule, Sites&& view) {
    const PendingPile& pile = st.pile;
    if (!pile.any()) return;
    const kernels::PileRing r =
        kernels::pile_ring(0.0, 0.0, pile.contact_radius2, rule.spacing, 0.0, 0.0);
    sites.list_ring(surface, pile, r.outer2, rule.spacing);
    if (sites.members.empty())
        throw RunError("the pile-up ring around the contact at " +
                       format_position(pile.cx, pile.cy) +
                       " holds no site of the shape (the mesh's edge): the build-up would be "
                       "wrong");
    const double chip = rule.cutting ? pile.volume_ahead : 0.0;
    st.removed_volume += chip;
    const kernels::PileRise rise = kernels::curved_pile_rise(
        pile.volume_all, pile.volume_ahead - chip, sites.area_all, sites.area_ahead);
    const double inv_a = 1.0 / std::sqrt(pile.contact_radius2);
    const double strain_all = kernels::strain_increment(rise.all, inv_a);
    const double strain_ahead = strain_all + kernels::strain_increment(rise.ahead, inv_a);
    const double rise_ahead = rise.all + rise.ahead;
    CurvedSites& cs = surface.curved;
    double removed = 0.0, in_area = 0.0;
    for (const std::int32_t code : sites.members) {
        const bool ahead = code < 0;
        const auto e = static_cast<std::size_t>(ahead ? ~code : code);
        const double h = ahead ? rise_ahead : rise.all;
        const Vec3& n = sites.n[e];
        double &x = view.x(e), &y = view.y(e), &z = view.z(e), &wn = view.wear_normal(e);
        x += h * n.x(), y += h * n.y(), z += h * n.z();
        wn -= h;  // (s_i = wear_normal + wear_scratch falls by h)
        if (rule.removal) {
            double& strain = view.strain(e);
            strain += ahead ? strain_ahead : strain_all;
            // (the height above the start is -s_i)
            const double above = kernels::removed_height(-(wn + view.wear_scratch(e)), 0.0,
                                                         strain, rule.critical_strain);
            if (above > 0.0) {  // back to the start, s_i = 0
                const double v = sites.area[e] * above;
                removed += v;
                const Vec3& x0 = sites.x0[e];
                if (surface.in_aimed_area(x0.x(), x0.y())) in_area += v;
                x = x0.x(), y = x0.y(), z = x0.z();
                wn = -view.wear_scratch(e);
                strain = 0.0;
            }
        }
        // the searches' bound: no site farther than sink from its undisturbed centre
        cs.sink = std::max(cs.sink, -(wn + view.wear_scratch(e)));
        view.raised(e, x, y, z);
    }
    st.removed_volume += removed;
    st.removed_in_area += in_area;
    st.pile = PendingPile{};
}

// The drivers' views of a curved ring's sites: position, wear_normal, wear_scratch and strain
// of site e as the driver holds them, and raised(e, x, y, z) after each rise.
struct CurvedSurfaceSites {
    CurvedRingSites& sites;
    SurfaceArrays& sp;
    double& x(std::size_t e) const { return sp.x[sites.sphere[e]]; }
    double& y(std::size_t e) const { return sp.y[sites.sphere[e]]; }
    double& z(std::size_t e) const { return sp.z[sites.sphere[e]]; }
    double& wear_normal(std::size_t e) const { return sp.wear_normal[sites.sphere[e]]; }
    double& wear_scratch(std::size_t e) const { return sp.wear_scratch[sites.sphere[e]]; }
    double& strain(std::size_t e) const { return sp.plastic_strain[sites.sphere[e]]; }
    static void raised(std::size_t, double, double, double) {}
};
// The fast driver's: as ListSites (a site in the working set there, one outside it on the
// surface arrays, the list marked stale if it has come within the list's radius).
struct CurvedListSites {
    CurvedRingSites& sites;
    NeighbourList& L;
    SurfaceArrays& sp;
    std::int32_t k(std::size_t e) const {
        if (sites.mapped_at != L.builds) sites.map(L);
        return sites.slot[e];
    }
    double& x(std::size_t e) const { const auto s = k(e); return s >= 0 ? L.x[s] : sp.x[sites.sphere[e]]; }
    double& y(std::size_t e) const { const auto s = k(e); return s >= 0 ? L.y[s] : sp.y[sites.sphere[e]]; }
    double& z(std::size_t e) const { const auto s = k(e); return s >= 0 ? L.z[s] : sp.z[sites.sphere[e]]; }
    double& wear_normal(std::size_t e) const {
        const auto s = k(e);
        return s >= 0 ? L.wear_normal[s] : sp.wear_normal[sites.sphere[e]];
    }
    double& wear_scratch(std::size_t e) const {
        const auto s = k(e);
        return s >= 0 ? L.wear_scratch[s] : sp.wear_scratch[sites.sphere[e]];
    }
    double& strain(std::size_t e) const {
        const auto s = k(e);
        return s >= 0 ? L.plastic_strain[s] : sp.plastic_strain[sites.sphere[e]];
    }
    void raised(std::size_t e, double x, double y, double z) const {
        if (sites.slot[e] >= 0) return;
        L.touch(sites.sphere[e]);
        const double dx = x - L.centre.x(), dy = y - L.centre.y(), dz = z - L.centre.z();
        if (dx * dx + dy * dy + dz * dz < L.radius * L.radius) L.built = false;
    }
};

}  // namespace wearsim::detail
