// The reference step driver (run.step_loop = "reference"): the step sequence of docs/model.md
// section 4, written once for every body and surface response, in its plainest form (a grid
// search, a gather, the batched kernels, a scatter, sums in contact order). It is the oracle
// that the fast driver (engine/src/step/step_driver.hpp) is checked against (tests/test_step_loops,
// test_clump, test_scratch), and the driver of the elastic half-space, whose contact problem is
// solved on the gathered contact set (engine/src/step/half_space_response.hpp). Internal.
//
// Time stepping is LAMMPS's velocity Verlet with the wear update of the paper's `fix move`.
// Step n -> n+1:
//   1. each sphere that the wear evaluation of step n made flow moves down by its dz_i(t_n)
//      and has the velocity -dz_i/dt, which the contact law sees;
//   2. the body's first half step (bodies.hpp: the sphere's Motion, or the rigid clump's);
//   3. contact forces at t_{n+1} (the Response); the springs of contacts that opened are
//      cleared;
//   4. the body's second half step, and the external work of the step;
//   5. wear evaluation (Eqs. 4-9) from the forces, positions and full-step velocity at t_{n+1}
//      (the Response); its displacements are applied in step 1 of the next step.
//
// ReferenceDriver<Laws, Body, Response>: Laws the scene's ContactLaws (stepper.hpp), Body a
// policy of bodies.hpp (SphereBody, RigidClump), Response<Laws, Body> the surface's answer to
// the body: LocalContacts here (each contact its own Hertz-Mindlin spring), or HalfSpace
// (half_space_response.hpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "step/bodies.hpp"
#include "step/build_up.hpp"
#include "step/stepper.hpp"
#include "lattice/surface.hpp"

namespace wearsim::detail {

// The contact history of one clump sphere's pairs (or of the sphere's: the surface's own), as
// views indexed by surface sphere (taken after a search: the stores may grow in one), one per
// row of the tangential law's declaration (kernels/contact.hpp WEARSIM_CONTACT_HISTORY).
struct HistoryViews {
#define WEARSIM_HISTORY_VIEW(name, A) double* name;
    WEARSIM_CONTACT_HISTORY(WEARSIM_HISTORY_VIEW, _)
#undef WEARSIM_HISTORY_VIEW
};
// A clump sphere's history columns, per surface sphere, row by row.
using HistoryColumns = std::array<std::vector<double>, kernels::kContactHistory>;
#define WEARSIM_SURFACE_VIEW(name, from) from.name.data(),
#define WEARSIM_COLUMN_VIEW(name, from) from[kernels::history_##name].data(),
inline HistoryViews surface_history(SurfaceArrays& sp) {
    return {WEARSIM_CONTACT_HISTORY(WEARSIM_SURFACE_VIEW, sp)};
}
inline HistoryViews column_history(HistoryColumns& h) {
    return {WEARSIM_CONTACT_HISTORY(WEARSIM_COLUMN_VIEW, h)};
}
#undef WEARSIM_SURFACE_VIEW
#undef WEARSIM_COLUMN_VIEW

// The surface's local response: each (body sphere k, surface sphere i) pair closer than r_k is a
// contact of the scene's laws with its own spring; the wear of surface sphere i comes from the
// total force of the body on it and the geometry and velocity of its k* (the body sphere of
// largest overlap, ties the lowest k; docs/model.md section 8). A single body (the sphere) has
// no fold: its contacts are their own wear inputs. Sites: FlatSite (the paper's lattice) or
// CurvedSite (a cylinder's, a sphere's or a mesh's, stepper.hpp; a clump folds there as on the
// flat, each k*'s flow rule in the site's local frame: docs/shapes.md, "Clumps on a shape").
template <class Laws, class Body, class Sites = FlatSite>
class LocalContacts {
    static constexpr bool kSingle = Body::single;

public:
    static constexpr bool kCurvedSites = Sites::curved;

    // `buffers`: the thread's buffers for a single body (kept from run to run); a clump's are
    // its own, per clump sphere.
    LocalContacts(const Scene& scene, Surface& surface, const Laws& laws, RunState& state,
                  const Body& body, ContactBuffers* buffers)
        : k_(scene), laws_(laws), surface_(surface), state_(state), body_(body) {
        if constexpr (kSingle) {
            force_.push_back(buffers);
            wear_.push_back(buffers);
            if constexpr (Sites::curved) gap_.resize(buffers->capacity());
        } else {
            const std::size_t K = body.spheres();
            const std::size_t n = surface.spheres.size();
            own_.reserve(2 * K);  // (no reallocation: force_ and wear_ point into it)
            for (std::size_t k = 0; k < K; ++k) {
                const auto cap = static_cast<std::size_t>(surface.max_within(body.reach(k)));
                force_.push_back(&own_.emplace_back(cap, n));
                wear_.push_back(&own_.emplace_back(cap, n));
                history_.emplace_back();
                for (auto& column : history_.back()) column.assign(n, 0.0);
                pending_.push_back(0);
                flowing_.push_back(0);
                if constexpr (Sites::curved) gap_.resize(std::max(gap_.size(), cap));
            }
        }
    }

    // Step 1: the wear displacements decided at the end of the last step (Eq. 9), body sphere
    // by body sphere (k* of each surface sphere) in contact order.
    WEARSIM_INLINE_LOOP void apply_pending_wear(double dt) {
        for (std::size_t k = 0; k < body_.spheres(); ++k)
            if constexpr (Sites::curved)
                apply_pending_curved_wear(surface_, *wear_[k],
                                          kSingle ? state_.pending : pending_[k], state_, dt);
            else
                detail::apply_pending_wear(surface_.spheres, *wear_[k],
                                           kSingle ? state_.pending : pending_[k], state_, dt);
    }

    // Step 3: contacts, forces and springs at t_{n+1}, body sphere by body sphere: the force
    // and torque on the body, the step's contact sums, and (a clump) each surface sphere's
    // total force and k*.
    WEARSIM_INLINE_LOOP void contacts(StepSums& out, double dt) {
        // The step's sums in a local copy, stored once at the end: the caller's escapes, so
        // the compiler would store each add to memory before the next (the same adds in the
        // same order: the same bits).
        StepSums sums = out;
        SurfaceArrays& sp = surface_.spheres;
        Particle& p = state_.particle;
        const std::size_t K = body_.spheres();
        Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
        bool clear = false;
        if constexpr (!kSingle) {
            if (any_touch_.size() < sp.size()) grow(sp.size());
            std::swap(touched_, touched_before_);
            touched_.clear();
            // Above the sphere tops with its bounding sphere, no clump sphere can touch (z_k -
            // z_i >= z_c - |b_k| > r_s + R_k): the search is left out, as it would find nothing
            // (the free flight until the run ends).
            clear = body_.clear_of_surface();
        }
        for (std::size_t k = 0; k < K; ++k) {
            ContactBuffers& cb = *force_[k];
            const Vec3& xk = body_.centre(k);
            const double reach = body_.reach(k);
            std::swap(cb.sphere, cb.previous);
            cb.sphere.clear();
            if constexpr (Sites::curved)
                for_each_curved_sphere_within(surface_, xk.x(), xk.y(), xk.z(), reach,
                                              [&](std::int32_t i) { cb.sphere.push_back(i); });
            else if (!clear)
                find_contacts(surface_, xk.x(), xk.y(), xk.z(), reach, cb.sphere);
            if (cb.last_touch.size() < sp.size()) grow(sp.size());  // unbounded lattice
            const HistoryViews h = history(k);
            const auto nc = static_cast<std::int32_t>(cb.sphere.size());
            sums.candidates += nc;  // (the grid search's tests are not counted)
            sums.contacts += nc;
            for (std::int32_t c = 0; c < nc; ++c) {  // gather
                const std::int32_t i = cb.sphere[c];
                cb.dx[c] = xk.x() - sp.x[i];
                cb.dy[c] = xk.y() - sp.y[i];
                cb.dz[c] = xk.z() - sp.z[i];
                cb.sphere_vz[c] = sp.vz[i];
#define WEARSIM_GATHER(name, A) cb.name[c] = h.name[i];
                WEARSIM_CONTACT_HISTORY(WEARSIM_GATHER, _)
#undef WEARSIM_GATHER
                cb.last_touch[i] = state_.step;
                if (sp.on_edge[i]) throw_edge_contact(sp.x[i], sp.y[i]);
                if constexpr (Sites::curved) {  // the distance in the site's tangent plane
                    const CurvedSites& cs = surface_.curved;
                    sums.patch_radius2 = std::max(
                        sums.patch_radius2, kernels::tangential_distance2(
                                                cb.dx[c], cb.dy[c], cb.dz[c], cs.nx[i], cs.ny[i], cs.nz[i]));
                }
                else
                    sums.patch_radius2 = kernels::vmax(sums.patch_radius2,
                                                       cb.dx[c] * cb.dx[c] + cb.dy[c] * cb.dy[c]);
            }
            const Vec3& vk = body_.velocity(k);
            const kernels::ParticleKinematics kin{body_.radius(k), reach,
                                                  {vk.x(), vk.y(), vk.z()},
                                                  {p.w.x(), p.w.y(), p.w.z()}};
            if constexpr (Sites::curved) {
                // each site moves along its own normal (kernels/curved_site.hpp)
                const CurvedSites& cs = surface_.curved;
                for (std::int32_t c = 0; c < nc; ++c) {
                    const std::int32_t i = cb.sphere[c];
                    const double n[3] = {cs.nx[i], cs.ny[i], cs.nz[i]};
                    store_contact_terms(cb, c,
                                        kernels::moving_site_contact_terms(
                                            cb.dx[c], cb.dy[c], cb.dz[c], cb.sphere_vz[c], n,
                                            cb.xi_x[c], cb.xi_y[c], cb.xi_z[c], cb.kt[c],
                                            laws_.normal, laws_.tangential, kin, dt));
                }
            } else {
                kernels::contact_forces(cb.contact_batch(), nc, laws_.normal, laws_.tangential,
                                        kin, dt);
            }
            // (a clump on curved sites: k's torques summed first, as the fast loop's curved
            // pass sums them, so that both loops' runs agree to the bit there)
            Vec3 fk = Vec3::Zero(), tk = Vec3::Zero();
            for (std::int32_t c = 0; c < nc; ++c) {  // scatter the history, sum in contact order
                const std::int32_t i = cb.sphere[c];
#define WEARSIM_SCATTER(name, A) h.name[i] = cb.name[c];
                WEARSIM_CONTACT_HISTORY(WEARSIM_SCATTER, _)
#undef WEARSIM_SCATTER
                const Vec3 f(cb.fx[c], cb.fy[c], cb.fz[c]);
                if constexpr (kSingle)
                    force += f;
                else
                    fk += f;
                if constexpr (!kSingle && Sites::curved)
                    tk += Vec3(cb.tx[c], cb.ty[c], cb.tz[c]);
                else
                    torque += Vec3(cb.tx[c], cb.ty[c], cb.tz[c]);
                add_contact_sums(sums, cb, c);
                if constexpr (!kSingle) fold(cb, c, k, reach);
            }
            if constexpr (!kSingle) {
                force += fk;
                if constexpr (Sites::curved) torque += tk;
                // (x_k - x_c) x F_k: the arm of the normal and tangential force at the centre
                torque += (xk - p.x).cross(fk);
            }
            // the history of pairs (k, i) that opened
#define WEARSIM_CLEAR(name, A) h.name[j] = 0.0;
            for (const std::int32_t j : cb.previous)
                if (cb.last_touch[j] != state_.step) {
                    WEARSIM_CONTACT_HISTORY(WEARSIM_CLEAR, _)
                }
#undef WEARSIM_CLEAR
        }
        // the spheres that the body no longer touches no longer move
        if constexpr (kSingle) {
            const ContactBuffers& cb = *force_[0];
            for (const std::int32_t j : cb.previous)
                if (cb.last_touch[j] != state_.step) sp.vz[j] = 0.0;
        } else {
            for (const std::int32_t j : touched_before_)
                if (any_touch_[j] != state_.step) sp.vz[j] = 0.0;
        }
        p.f = force;
        p.torque = torque;
        out = sums;
    }

    // Step 5: the flow rule at t_{n+1} (Eqs. 4-9), one pass per body sphere k over the surface
    // spheres whose k* it is, with k's gap, reach and full-step velocity; its bookkeeping.
    WEARSIM_INLINE_LOOP void wear(StepSums& sums, double dt) {
        SurfaceArrays& sp = surface_.spheres;
        const double a_s = surface_.area_per_sphere;
        const std::size_t K = body_.spheres();
        if constexpr (!kSingle) {  // each touched surface sphere i with the total force on it
            for (std::size_t k = 0; k < K; ++k) wear_[k]->sphere.clear();
            for (const std::int32_t i : touched_) {
                const auto k = static_cast<std::size_t>(best_k_[i]);
                ContactBuffers& w = *wear_[k];
                const Vec3& xk = body_.centre(k);
                const auto c = w.sphere.size();
                w.sphere.push_back(i);
                w.fx[c] = total_[3 * i];
                w.fy[c] = total_[3 * i + 1];
                w.fz[c] = total_[3 * i + 2];
                w.dx[c] = xk.x() - sp.x[i];
                w.dy[c] = xk.y() - sp.y[i];
                w.dz[c] = xk.z() - sp.z[i];
            }
        }
        if constexpr (Sites::curved) {  // the law in each site's frame
            curved_wear(sums, dt);
            return;
        }
        std::int64_t pending = 0;
        for (std::size_t k = 0; k < K; ++k) {
            ContactBuffers& w = *wear_[k];
            const auto nw = static_cast<std::int32_t>(w.sphere.size());
            const double reach = body_.reach(k);
            const kernels::WearStep ws = wear_step(body_.full_step_velocity(k), dt, reach, a_s,
                                                   k_.hardness, k_.shear_hardness);
            // the flow rule reads x_k - x_i from dx, dy, dz: the positions of the force pass
            kernels::flow_increments<true>(w.wear_batch(), nw, ws, laws_.flow, laws_.normal);
            WearBook book(sp, state_, sums, a_s, reach);
            for (std::int32_t c = 0; c < nw; ++c) book.record(w, c);
            book.close();
            if constexpr (!kSingle) record_member_wear(k, w, nw);
            pending += nw;
        }
        state_.pending = pending;
    }

    // f(sphere, dz iV, dz_x iL) for each move of the last wear evaluation, body sphere by body
    // sphere in contact order (build-up, build_up.hpp).
    template <class F>
    void for_each_pending_move(F&& f) const {
        for (std::size_t k = 0; k < body_.spheres(); ++k) {
            const ContactBuffers& cb = *wear_[k];
            const std::int64_t n = kSingle ? state_.pending : pending_[k];
            for (std::int64_t c = 0; c < n; ++c) f(cb.sphere[c], cb.dz_normal[c], cb.dz_scratch[c]);
        }
    }
    // Body sphere k's contacts in the last contact pass (build-up's clump ring).
    std::size_t contacts_of(std::size_t k) const { return force_[k]->sphere.size(); }
    // (a clump) whether body sphere k made a surface sphere flow in the last wear evaluation
    // (run.dt = "adaptive", engine/src/protocols/impact_run.hpp)
    bool member_flows(std::size_t k) const
        requires(!kSingle)
    {
        return flowing_[k] != 0;
    }

    // The wear still to apply (PendingWear) of a single body: the last step's contacts in
    // contact order.
    PendingWear pending_wear() const
        requires kSingle
    {
        const ContactBuffers& cb = *wear_[0];
        PendingWear w;
        const auto n = static_cast<std::ptrdiff_t>(state_.pending);
        w.sphere.assign(cb.sphere.begin(), cb.sphere.begin() + n);
        w.dz_normal.assign(cb.dz_normal.begin(), cb.dz_normal.begin() + n);
        w.dz_scratch.assign(cb.dz_scratch.begin(), cb.dz_scratch.begin() + n);
        w.work.assign(cb.dz_work.begin(), cb.dz_work.begin() + n);
        for (std::ptrdiff_t c = 0; c < n; ++c) {
            w.normal += w.dz_normal[c];
            w.scratch += w.dz_scratch[c];
            w.work_sum += w.work[c];
        }
        return w;
    }
    // Goes on from a saved state's pending wear (either driver's): step 1 applies it. From the
    // fast driver there is no work per contact: the first contact carries the sum.
    void resume(const PendingWear& w)
        requires kSingle
    {
        ContactBuffers& cb = *wear_[0];
        const std::size_t n = w.sphere.size();
        if (n > cb.capacity())
            throw RunError("saved state: it holds more contacts than the indenter can have");
        cb.sphere.assign(w.sphere.begin(), w.sphere.end());
        for (std::size_t c = 0; c < n; ++c) {
            cb.dz_normal[c] = w.dz_normal[c];
            cb.dz_scratch[c] = w.dz_scratch[c];
            cb.dz_work[c] = !w.work.empty() ? w.work[c] : c == 0 ? w.work_sum : 0.0;
        }
        state_.pending = static_cast<std::int64_t>(n);
    }

private:
    // Step 5 on curved sites: per contact the flow rule in its site's local frame
    // (kernels/curved_site.hpp: F_n,i = f . n_i, g_i = d . n_i, e_i in the tangent plane), body
    // sphere by body sphere (a clump's k* of each site, with k's centre, full-step velocity and
    // reach), in contact order; its move is along -n_i.
    void curved_wear(StepSums& sums, double dt)
        requires(Sites::curved)
    {
        SurfaceArrays& sp = surface_.spheres;
        const CurvedSites& cs = surface_.curved;
        std::int64_t pending = 0;
        for (std::size_t k = 0; k < body_.spheres(); ++k) {
            ContactBuffers& w = *wear_[k];
            const auto nw = static_cast<std::int32_t>(w.sphere.size());
            const double reach = body_.reach(k);
            const Vec3 v = body_.full_step_velocity(k);
            const double vel[3] = {v.x(), v.y(), v.z()};
            for (std::int32_t c = 0; c < nw; ++c) {
                const std::int32_t i = w.sphere[c];
                const double d[3] = {w.dx[c], w.dy[c], w.dz[c]}, f[3] = {w.fx[c], w.fy[c], w.fz[c]};
                const double n[3] = {cs.nx[i], cs.ny[i], cs.nz[i]};
                const kernels::LocalSiteFlow local = kernels::local_site_flow(
                    d, f, n, cs.area[i], vel, dt, reach, k_.hardness, k_.shear_hardness);
                const kernels::BasicFlowIncrement<double> m =
                    kernels::curved_site_increment(local, laws_.flow, laws_.normal);
                w.dz_normal[c] = m.dz_normal;
                w.dz_scratch[c] = m.dz_scratch;
                w.vertical[c] = m.vertical;
                w.lateral[c] = m.lateral;
                w.dz_work[c] = m.work;
                gap_[c] = local.input.gap;
            }
            // (WearBook::record_site: the site's own area, Eq. A.1 over its tangent plane)
            WearBook book(sp, state_, sums, surface_.area_per_sphere, reach);
            for (std::int32_t c = 0; c < nw; ++c)
                book.record_site(w, c, cs.area[w.sphere[c]], gap_[c]);
            book.close();
            if constexpr (!kSingle) record_member_wear(k, w, nw);
            pending += nw;
        }
        state_.pending = pending;
    }

    // (a clump) clump sphere k's wear entries still to apply and whether one flowed (run.dt =
    // "adaptive": member_flows)
    void record_member_wear(std::size_t k, const ContactBuffers& w, std::int32_t nw)
        requires(!kSingle)
    {
        pending_[k] = nw;
        std::uint8_t flowed = 0;
        for (std::int32_t c = 0; c < nw; ++c) flowed |= w.vertical[c] | w.lateral[c];
        flowing_[k] = flowed;
    }

    HistoryViews history(std::size_t k) {
        if constexpr (kSingle) {
            (void)k;
            return surface_history(surface_.spheres);
        } else {
            return column_history(history_[k]);
        }
    }

    // Contact c of clump sphere k into its surface sphere's total force and k* (largest
    // overlap; ties: lowest k).
    void fold(const ContactBuffers& cb, std::int32_t c, std::size_t k, double reach)
        requires(!kSingle)
    {
        const std::int32_t i = cb.sphere[c];
        const double delta =
            reach - std::sqrt(cb.dx[c] * cb.dx[c] + cb.dy[c] * cb.dy[c] + cb.dz[c] * cb.dz[c]);
        if (any_touch_[i] != state_.step) {
            any_touch_[i] = state_.step;
            touched_.push_back(i);
            total_[3 * i] = total_[3 * i + 1] = total_[3 * i + 2] = 0.0;
            best_k_[i] = static_cast<std::int32_t>(k);
            best_delta_[i] = delta;
        } else if (delta > best_delta_[i]) {
            best_k_[i] = static_cast<std::int32_t>(k);
            best_delta_[i] = delta;
        }
        total_[3 * i] += cb.fx[c];
        total_[3 * i + 1] += cb.fy[c];
        total_[3 * i + 2] += cb.fz[c];
    }

    // The per-surface-sphere stores, for `n` spheres (an unbounded lattice stores more).
    void grow(std::size_t n) {
        for (ContactBuffers* cb : force_) cb->last_touch.resize(n, -1);
        if constexpr (!kSingle) {
            any_touch_.resize(n, -1);
            best_k_.resize(n, 0);
            best_delta_.resize(n, 0.0);
            total_.resize(3 * n, 0.0);
            for (auto& h : history_)
                for (auto& column : h) column.resize(n, 0.0);
        }
    }

    const StepConstants k_;
    const Laws laws_;
    Surface& surface_;
    RunState& state_;
    const Body& body_;
    // per body sphere: its contacts and (a clump) the surface spheres whose k* it is (for a
    // single body, one buffer: the thread's)
    std::vector<ContactBuffers*> force_, wear_;
    std::vector<ContactBuffers> own_;
    // a clump's: per clump sphere the contact history of each surface sphere, the count of its
    // wear entries still to apply; per surface sphere the fold
    std::vector<HistoryColumns> history_;
    std::vector<std::int64_t> pending_;
    // per clump sphere: made a sphere flow in the last step (a single body has none)
    struct NoFlags {};
    [[no_unique_address]] std::conditional_t<kSingle, NoFlags, std::vector<std::uint8_t>> flowing_;
    std::vector<std::int64_t> any_touch_;  // per surface sphere: last step touched
    std::vector<std::int32_t> best_k_, touched_, touched_before_;
    std::vector<double> best_delta_, total_;
    // curved sites: each contact's normal gap g_i = d . n_i (nothing on the flat)
    struct NoGaps {};
    [[no_unique_address]] std::conditional_t<Sites::curved, std::vector<double>, NoGaps> gap_;
};

// The local response on the flat's sites and on a curved target's (surface.shape,
// docs/shapes.md), as templates of (Laws, Body): LocalContacts itself has three parameters, and
// clang does not bind a template with a defaulted third to a template <class, class> parameter.
template <class Laws, class Body>
using FlatLocalContacts = LocalContacts<Laws, Body, FlatSite>;
template <class Laws, class Body>
using CurvedLocalContacts = LocalContacts<Laws, Body, CurvedSite>;

template <class Laws, class Body, template <class, class> class Response = FlatLocalContacts>
class ReferenceDriver : public Body {
public:
    static constexpr bool kCurvedSites = on_curved_sites<Response<Laws, Body>>();

    template <class... BodyArgs>
    ReferenceDriver(const Scene& scene, Surface& surface, const Laws& laws, RunState& state,
                    ContactBuffers* buffers, const BodyArgs&... body)
        : Body(scene, state, body...),
          response_(scene, surface, laws, state, static_cast<const Body&>(*this), buffers),
          state_(state), surface_(surface), build_up_(scene), k_(scene) {
        if constexpr (!Body::single) Body::watch_top(surface_.top);
    }

    // One step, n -> n+1 (the sequence of the header).
    template <class Motion>
    StepSums step(Motion& motion, double dt) {
        Particle& p = state_.particle;
        ++state_.step;
        state_.time += dt;
        response_.apply_pending_wear(dt);  // 1. (Eq. 9)
        if (build_up_.pile_up) pile_step();
        Body::first_half(motion, dt);      // 2.
        if (build_up_.pile_up) settle_pile_before_contacts();
        StepSums sums;
        response_.contacts(sums, dt);      // 3. contacts and forces at t_{n+1}
        // The body on its contacts is a spring-mass system of angular frequency
        // omega = sqrt(sum k_n / m); velocity Verlet is stable for omega dt < 2 and accurate
        // only well below it.
        sums.omega_dt = checked_omega_dt<Motion>(sums, p.mass, dt, state_.step);
        Body::second_half(motion, dt);     // 4. (and the external work of the step)
        response_.wear(sums, dt);          // 5. wear evaluation at t_{n+1} (Eqs. 4-9)
        if (build_up_.pile_up) record_step_pile(sums, dt);
        end_of_step<true>(state_, sums, dt);
        Body::end_step();
        return sums;
    }

    void finish() {}  // the surface arrays are always complete
    // Build-up's ledger applied (the end of a run: the surface complete with its pile).
    void settle_pile() {
        if (build_up_.pile_up)
            apply_ledger(ring_sites_, surface_, state_, build_up_, ring_view());
    }
    std::int64_t list_builds() const { return 0; }
    double balance_error() const { return detail::balance_error(state_); }

    PendingWear pending_wear() const
        requires requires(const Response<Laws, Body>& r) { r.pending_wear(); }
    {
        return response_.pending_wear();
    }
    void resume(const PendingWear& w)
        requires requires(Response<Laws, Body>& r) { r.resume(w); }
    {
        response_.resume(w);
    }
    // (a clump) whether body sphere k made a surface sphere flow in the last step
    bool member_flows(std::size_t k) const
        requires requires(const Response<Laws, Body>& r) { r.member_flows(k); }
    {
        return response_.member_flows(k);
    }
    // The half-space's deflections at maximum load (surface.csv), where the response has them.
    std::vector<double> elastic_depth_at_max_load(const SurfaceArrays& sp,
                                                  const std::vector<std::int32_t>& spheres)
        requires requires(Response<Laws, Body>& r) { r.elastic_depth_at_max_load(sp, spheres); }
    {
        return response_.elastic_depth_at_max_load(sp, spheres);
    }

private:
    // Step 5 with build-up (build_up.hpp): the step's ring and displaced volumes, in contact
    // order, and each flowing site's strain.
    WEARSIM_OUT_OF_LINE void record_step_pile(const StepSums& sums, double dt)
        requires requires(const Response<Laws, Body>& r) {
            r.for_each_pending_move([](std::int32_t, double, double) {});
        }
    {
        SurfaceArrays& sp = surface_.spheres;
        double normal = 0.0, scratch = 0.0;
        const double inv_a = 1.0 / std::sqrt(sums.patch_radius2);
        response_.for_each_pending_move([&](std::int32_t i, double dzn, double dzs) {
            normal += dzn;
            scratch += dzs;
            if (build_up_.removal)
                sp.plastic_strain[i] += kernels::strain_increment(dzn + dzs, inv_a);
        });
        if constexpr (kCurvedSites) {  // (a sphere) the volumes sum a_i^0 dz, in contact order
            const CurvedSites& cs = surface_.curved;
            double all = 0.0, ahead = 0.0;
            response_.for_each_pending_move([&](std::int32_t i, double dzn, double dzs) {
                all += cs.area[i] * dzn;
                ahead += cs.area[i] * dzs;
            });
            record_curved_pile(
                state_, build_up_, surface_, curved_ring_, Body::centre(0),
                Body::full_step_velocity(0),
                [&](auto&& f) {
                    response_.for_each_pending_move(
                        [&](std::int32_t i, double, double) { f(i); });
                },
                all, ahead);
        } else if constexpr (Body::single) {
            const Vec3& x = Body::centre(0);
            const kernels::WearStep ws = wear_step(Body::full_step_velocity(0), dt, Body::reach(0),
                                                   surface_.area_per_sphere, k_.hardness,
                                                   k_.shear_hardness);
            record_pile(state_, build_up_, x.x(), x.y(), sums.patch_radius2, ws, normal, scratch);
        } else {
            record_clump_pile(state_, build_up_, static_cast<const Body&>(*this),
                              [&](std::size_t k) { return response_.contacts_of(k); },
                              sums.patch_radius2, normal, scratch);
        }
    }
    // Build-up, step 1: the last step's pile into the ledger; before the contact test: the
    // ledger onto the ring's sites if one could be within reach (build_up.hpp).
    WEARSIM_OUT_OF_LINE void pile_step() {
        if constexpr (kCurvedSites)
            pile_onto_curved_ring(curved_ring_, surface_, state_, build_up_,
                                  CurvedSurfaceSites{curved_ring_, surface_.spheres});
        else
            pile_into_ledger(ring_sites_, surface_, state_, build_up_, ring_view());
    }
    // (the body's reach about its centre: R_p + r_s, a clump's bounding R_b + r_s)
    WEARSIM_OUT_OF_LINE void settle_pile_before_contacts() {
        if (ledger_within_reach(ring_sites_, state_.ledger, state_.particle.x,
                                Body::bounding_reach()))
            apply_ledger(ring_sites_, surface_, state_, build_up_, ring_view());
    }
    SurfaceSites ring_view() { return {ring_sites_, surface_.spheres}; }
    [[gnu::cold, gnu::noinline]] void record_step_pile(const StepSums&, double) {
        throw RunError("wear.build_up: not available with this body and surface response");
    }

    Response<Laws, Body> response_;
    RunState& state_;
    Surface& surface_;
    const BuildUpRule build_up_;
    const StepConstants k_;
    RingSites ring_sites_;  // build-up's (build_up.hpp)
    struct NoCurvedRing {};
    [[no_unique_address]] std::conditional_t<kCurvedSites, CurvedRingSites, NoCurvedRing> curved_ring_;
};

}  // namespace wearsim::detail
