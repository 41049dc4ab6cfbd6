// Wear law (docs/model.md section 3; paper Sec. 2, Sec. 3, App. A, App. B).
//
// A surface sphere in contact flows down when the force on it exceeds what its share of the
// surface can carry: a_i H vertically, a_i mu_a H laterally. Pure, stateless functions; the
// engine evaluates them for each contact after the step's forces are known, and applies the
// displacement during the next position update (the paper's explicit scheme, Eqs. 3-4).
#pragma once

#include <cmath>

#include "wearsim/kernels/simd.hpp"

namespace wearsim::kernels {

// Area per sphere of the flat triangular lattice, a_s = (sqrt(3)/2) d^2.
inline double lattice_area_per_sphere(double spacing) {
    return std::sqrt(3.0) / 2.0 * spacing * spacing;
}

// Indentation depth h_i = r - (z_p - z_i) with r = R_p + r_s, clamped at 0.
// `gap` is z_p - z_i = r - h_i.
template <class V>
inline V indentation_depth(double r, V gap) {
    const V h = r - gap;
    return select(h > 0.0, h, splat<V>(0.0));
}

// Eq. A.1: effective area a_i = a_s r / (r - h_i). As a sphere sinks under the curved particle
// it carries more of the projected contact area than a_s. V: double or a vector value.
template <class V>
inline V effective_area(double area_per_sphere, double r, V gap) {
    return area_per_sphere * r / gap;
}

// Eq. 7: vertical flow index, 1 when the downward force F_z,i exceeds a_i H.
inline bool flows_vertically(double fz_down, double area, double hardness) {
    return fz_down > area * hardness;
}
// Eq. 8: lateral flow index, 1 when the force along the motion F_x,i exceeds a_i mu_a H.
inline bool flows_laterally(double fx_along, double area, double shear_hardness) {
    return fx_along > area * shear_hardness;
}

// Eq. 4: vertical increment dz = |V_z| dt when the particle moves down, else 0.
inline double vertical_increment(double particle_vz, double dt) {
    return particle_vz < 0.0 ? -particle_vz * dt : 0.0;
}

// Eq. 5 (App. B): lateral increment for a horizontal advance dx of the particle,
//   dz_x = h - r + sqrt((r - h)^2 + 2 sqrt(2 r h - h^2) dx),
// the depth by which a sphere at depth h must sink to stay on the particle's surface after
// the particle has moved dx. Evaluated in the algebraically identical form S/(sqrt(g^2 + S) + g)
// with g = r - h and S = 2 sqrt(h (2 r - h)) dx: the literal form subtracts two numbers of
// order r to get one of order dx h/r, losing about 9 digits at the paper's sizes.
template <class V>
inline V lateral_increment(double r, V h, V gap, double dx) {
    const V s = 2.0 * vsqrt(h * (2.0 * r - h)) * dx;
    return s / (vsqrt(gap * gap + s) + gap);
}

// Eqs. 7 and 8 as F > a_i cap with a_i = a_s r / gap (Eq. A.1), written without its division:
// F gap > a_s r cap (gap = r - h_i > 0 for every contact). Divisions bound the throughput of
// the wear loop; the decision is the same but for rounding at the threshold itself.
template <class V>
inline auto exceeds_cap(V force, V gap, double area_per_sphere, double r, double cap_pressure) {
    return force * gap > area_per_sphere * r * cap_pressure;
}

// The step's inputs of a flow rule shared by all contacts (Eqs. 4, 5).
struct WearStep {
    double reach;            // r = R_p + r_s
    double area_per_sphere;  // a_s
    double hardness;         // H
    double shear_hardness;   // mu_a H
    double dz_vertical;      // Eq. 4: |V_z| dt if the particle moves down, else 0
    double dx;               // |V_h| dt
    double ex, ey;           // unit vector of the horizontal velocity (0 if none)
};

// Both flow decisions and the total downward displacement of one sphere (Eq. 9), for a value
// type V (simd.hpp); the flags are bools, or lane masks of a vector value.
template <class V>
struct BasicWearIncrement {
    V dz_normal;   // dz iV [m]
    V dz_scratch;  // dz_x iL [m]
    MaskOf<V> vertical;  // iV
    MaskOf<V> lateral;   // iL
};
using WearIncrement = BasicWearIncrement<double>;

// The paper's flow rule for one contact. `Lateral` = false leaves out Eqs. 5 and 8 (a scene
// without horizontal motion), at compile time; a vector loop skips Eq. 5 when no lane flows
// laterally.
template <bool Lateral, class V>
inline BasicWearIncrement<V> paper_wear(V fz_down, V fx_along, V gap, double r,
                                        double area_per_sphere, double hardness,
                                        double shear_hardness, double dz_vertical, double dx) {
    const auto iv = exceeds_cap(fz_down, gap, area_per_sphere, r, hardness);  // Eq. 7
    BasicWearIncrement<V> w{select(iv, splat<V>(dz_vertical), splat<V>(0.0)), splat<V>(0.0), iv,
                            MaskOf<V>{}};
    if constexpr (Lateral) {
        const auto il = exceeds_cap(fx_along, gap, area_per_sphere, r, shear_hardness);  // Eq. 8
        w.lateral = il;
        if (!is_vector<V> || any(il)) {
            const V h = indentation_depth(r, gap);
            w.dz_scratch = select(il, lateral_increment(r, h, gap, dx), splat<V>(0.0));
        }
    }
    return w;
}

}  // namespace wearsim::kernels

namespace wearsim::kernels {

// ---- return mapping: the named option wear.flow_rule = "return_map" ----------------------------
//
// The paper's rule moves a flowing sphere by |V_z| dt (Eq. 4) or dz_x (Eq. 5) per step, so how
// far the force overshoots its cap depends on dt. The return map instead moves the sphere down
// by exactly the s that brings its force back to the cap, with the particle held where it is:
//   vertical:  F_n(s) n_z(s) + t_z           = a(s) H            if iV
//   lateral:  -F_n(s) n(s).e - t.e           = a(s) mu_a H       if iL
// where d(s) = (dx, dy, dz + s) is the particle-sphere vector after the move, delta(s) =
// r - |d(s)|, n(s) = d(s)/|d(s)|, F_n the Hertz force, t the contact's tangential force (held)
// and a(s) = a_s r/(dz + s) (Eq. A.1). Both caps are met by the larger of the two moves. Newton
// iterations from the linearised solution, kept inside [0, s_open] (s_open: the contact opens).
struct ReturnMapResult {
    double dz_normal, dz_scratch;  // the move, split as the flags say
    // Work of the downward force over the move [J], exactly: along the move d(delta)/ds = -n_z,
    // so the integral of F_n n_z ds is the Hertz strain energy released, plus t_z s.
    double work;
    bool vertical, lateral;
};

namespace detail {
// g(s) = force - cap of one direction and its derivative, for the Newton iteration. Normal: the
// normal law (force, stiffness = dF_n/d(delta)).
template <class Normal>
struct CapResidual {
    double dx, dy, dz, reach;
    const Normal& normal;
    double t_along, cap_times_area;  // cap_times_area = a_s r H_cap
    bool lateral;      // false: vertical (n_z), true: along e (-n.e)
    double ex, ey;
    void eval(double s, double& g, double& dg, double& force) const {
        const double z = dz + s;
        const double dist = std::sqrt(dx * dx + dy * dy + z * z);
        const double delta = reach - dist;
        const double dpos = delta > 0.0 ? delta : 0.0;
        const double fn = normal.force(dpos);
        const double dfn = -normal.stiffness(dpos) * (z / dist);  // dF_n/ds
        double h, dh;  // the direction factor and its derivative
        if (lateral) {
            const double p = -(dx * ex + dy * ey);
            h = p / dist;
            dh = -h * z / (dist * dist);
        } else {
            h = z / dist;
            dh = (1.0 - h * h) / dist;
        }
        force = fn * h + t_along;
        const double cap = cap_times_area / z;
        g = force - cap;
        dg = dfn * h + fn * dh + cap_times_area / (z * z);
    }
};

template <class Normal>
inline double solve_cap(const CapResidual<Normal>& r, double s_open) {
    double s = 0.0, lo = 0.0, hi = s_open;
    for (int it = 0; it < 30; ++it) {
        double g, dg, f;
        r.eval(s, g, dg, f);
        if (g > 0.0) lo = s; else hi = s;
        double next = dg < 0.0 ? s - g / dg : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // keep Newton inside the bracket
        if (std::abs(next - s) <= 1e-15 * (1.0 + s)) return next;
        s = next;
    }
    return s;
}
}  // namespace detail

// One contact: d = particle - sphere, f = contact force on the particle, `normal` the normal
// law (force, stiffness, strain_energy of the overlap), (ex, ey) the unit horizontal velocity
// (0 if none).
template <class Normal>
inline ReturnMapResult return_map_wear(double dx, double dy, double dz, double fx, double fy,
                                       double fz, double reach, const Normal& normal,
                                       double area_per_sphere, double hardness,
                                       double shear_hardness, double ex, double ey) {
    const double area = effective_area(area_per_sphere, reach, dz);
    const double fx_along = -(fx * ex + fy * ey);
    ReturnMapResult out{0.0, 0.0, 0.0, flows_vertically(fz, area, hardness),
                        flows_laterally(fx_along, area, shear_hardness)};
    if (!out.vertical && !out.lateral) return out;
    // the tangential part of the force, held during the move
    const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double delta = reach - dist;
    const double fn = normal.force(delta);
    const double nx = dx / dist, ny = dy / dist, nz = dz / dist;
    const double tx = fx - fn * nx, ty = fy - fn * ny, tz = fz - fn * nz;
    const double rho2 = dx * dx + dy * dy;
    const double s_open = std::sqrt(reach * reach - rho2) - dz;  // delta(s_open) = 0
    double s_v = 0.0, s_l = 0.0;
    if (out.vertical) {
        const detail::CapResidual<Normal> r{dx, dy, dz, reach, normal, tz,
                                            area_per_sphere * reach * hardness, false, ex, ey};
        s_v = detail::solve_cap(r, s_open);
    }
    if (out.lateral) {
        const detail::CapResidual<Normal> r{dx, dy, dz, reach, normal, -(tx * ex + ty * ey),
                                            area_per_sphere * reach * shear_hardness, true, ex,
                                            ey};
        s_l = detail::solve_cap(r, s_open);
    }
    const double s = s_v > s_l ? s_v : s_l;
    out.dz_normal = out.vertical ? s_v : 0.0;
    out.dz_scratch = s - out.dz_normal;
    const double z = dz + s;
    const double delta_after = reach - std::sqrt(rho2 + z * z);
    const double d_after = delta_after > 0.0 ? delta_after : 0.0;
    out.work = normal.strain_energy(delta) - normal.strain_energy(d_after) + tz * s;
    return out;
}

// ---- flow rules as evaluators -------------------------------------------------------------------
//
// A flow rule is a small type with one member template, increment<Lateral>(input, in, step,
// normal), evaluated per contact for a value type V (a double in the reference loop, a register
// of candidates in the fast loop, simd.hpp). Both step loops call it through one loop each
// (batch.hpp flow_increments, masked.hpp masked_flow), so a new rule is written once.
//  - input: the contact's particle-sphere vector and force (FlowInput);
//  - in: the lanes in contact (true for a scalar; a vector loop's other lanes are discarded);
//  - Lateral = false: the step has no horizontal velocity, so Eqs. 5 and 8 give zero and may
//    be left out at compile time (a rule may ignore it);
//  - normal: the normal law, for rules that need the force as a function of the overlap.

// Per-contact inputs: d = x_p - x_i (dx, dy, and gap = z_p - z_i = r - h_i) and the contact
// force on the particle (fx, fy, fz). The force of the particle on the sphere is minus it: its
// downward part F_z,i is +fz and its part along the motion F_x,i is -(fx e_x + fy e_y).
template <class V>
struct FlowInput {
    V dx, dy, gap;
    V fx, fy, fz;
};

// What a flow rule decides for one contact: the move split as the flags say (dz iV, dz_x iL),
// the flags, and the work of the downward force over the move (Eqs. 21, 22).
template <class V>
struct BasicFlowIncrement {
    V dz_normal, dz_scratch;
    MaskOf<V> vertical, lateral;
    V work;
};

// The paper's explicit rule, Eqs. 4-9 (wear.flow_rule = "paper", the default); the work of the
// move is F_z,i dz with the force of the step.
struct PaperFlow {
    template <bool Lateral, class V, class Normal>
    BasicFlowIncrement<V> increment(const FlowInput<V>& c, MaskOf<V>, const WearStep& s,
                                    const Normal&) const {
        const V fx_along = -(c.fx * s.ex + c.fy * s.ey);
        const BasicWearIncrement<V> w =
            paper_wear<Lateral>(c.fz, fx_along, c.gap, s.reach, s.area_per_sphere, s.hardness,
                                s.shear_hardness, s.dz_vertical, s.dx);
        return {w.dz_normal, w.dz_scratch, w.vertical, w.lateral,
                c.fz * (w.dz_normal + w.dz_scratch)};
    }
};

// The return map (wear.flow_rule = "return_map", above), with the exact work of each move. A
// few Newton iterations per flowing contact, so a vector value is evaluated lane by lane, only
// for the lanes in contact. Lateral is ignored: without horizontal velocity e = 0 and Eq. 8
// never fires.
struct ReturnMapFlow {
    template <bool Lateral, class V, class Normal>
    BasicFlowIncrement<V> increment(const FlowInput<V>& c, MaskOf<V> in, const WearStep& s,
                                    const Normal& normal) const {
        const auto one = [&](double dx, double dy, double gap, double fx, double fy, double fz) {
            return return_map_wear(dx, dy, gap, fx, fy, fz, s.reach, normal, s.area_per_sphere,
                                   s.hardness, s.shear_hardness, s.ex, s.ey);
        };
        if constexpr (!is_vector<V>) {
            (void)in;
            const ReturnMapResult w = one(c.dx, c.dy, c.gap, c.fx, c.fy, c.fz);
            return {w.dz_normal, w.dz_scratch, w.vertical, w.lateral, w.work};
        } else {
            const V zero = splat<V>(0.0);
            BasicFlowIncrement<V> out{zero, zero, MaskOf<V>{}, MaskOf<V>{}, zero};
            const unsigned bits = detail::lane_bits(in);
            for (int j = 0; j < lanes<V>; ++j) {
                if (!(bits >> j & 1u)) continue;
                const ReturnMapResult w = one(c.dx[j], c.dy[j], c.gap[j], c.fx[j], c.fy[j], c.fz[j]);
                out.dz_normal[j] = w.dz_normal;
                out.dz_scratch[j] = w.dz_scratch;
                out.vertical[j] = w.vertical ? -1 : 0;
                out.lateral[j] = w.lateral ? -1 : 0;
                out.work[j] = w.work;
            }
            return out;
        }
    }
};

}  // namespace wearsim::kernels
