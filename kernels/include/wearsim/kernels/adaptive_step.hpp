// run.dt = "adaptive": the time step of an impact's next step from the state at the end of the
// last one (docs/accuracy.md, "dt = adaptive", with the derivation). Pure: the same state gives
// the same step in either step loop, on any thread, and after a resume.
#pragma once

#include <cmath>

namespace wearsim::kernels {

// What is fixed for a run (engine/src/model/material.cpp adaptive_step_bounds): the terms of
// dt = "auto" (docs/accuracy.md, "dt = auto") before they are divided by the impact speed.
struct AdaptiveStepBounds {
    double contact_time_step = 0;  // t_c / 1000 of dt = "auto" (the elastic contact's bound) [s]
    double flow_length = 0;        // (tol delta_f / (c V)) w_0: dt = "auto"'s flow term is this
                                   // over w_0, the flow speed (below) at the first contact [m]
    double first_flow_speed = 0;   // w_0 > 0 [m/s]
    double lateral_weight = 0;     // kappa = sqrt(2 h_p / R_p) of the flow speed (below)
    double travel = 0;             // 0.05 r_s: the most a step may move the particle [m]
    double omega_dt = 0;           // the largest omega dt on the current contacts, sqrt(tol)
};

// The state the step is chosen from: the particle's full-step velocity and this step's
// contacts (stepper.hpp StepSums), at t_n+1.
struct AdaptiveStepState {
    double vz = 0;                 // vertical velocity [m/s]
    double vh = 0;                 // horizontal speed sqrt(v_x^2 + v_y^2) [m/s]
    double omega = 0;              // sqrt(sum k_n / m) on this step's contacts [1/s]
    double gap = 0;                // before the first contact: the particle's lowest point above
                                   // the highest sphere top [m]; ignored otherwise
    bool before_first_contact = false;  // no contact yet in this impact
    int contacts = 0, flowing_vertical = 0, flowing_lateral = 0;
};

// The flow speed w: how fast a step's moves of the paper's flow rule grow, the overshoot of a
// flowing sphere over its cap being one step's move (docs/accuracy.md, "dt = auto"). A vertically
// flowing sphere moves by |V_z| dt when the particle moves down and not at all when it moves up
// (Eq. 4); a laterally flowing one at depth h by dz_x ~ sqrt(2 h / r) |V_h| dt for an advance
// |V_h| dt (Eq. 5 for small dx, r ~ R_p the particle's radius), h at most the plastic penetration
// h_p (scene.hpp plastic_penetration): kappa = sqrt(2 h_p / R_p). So
//   w^2 = max(-V_z, 0)^2 + kappa^2 |V_h|^2.
inline double adaptive_flow_speed(const AdaptiveStepState& s, double kappa) {
    const double down = s.vz < 0.0 ? -s.vz : 0.0;
    const double lateral = kappa * s.vh;
    return std::sqrt(down * down + lateral * lateral);
}

// The next step, from the state the last one left (docs/accuracy.md, "dt = adaptive"). Always at
// most t_c / 1000 (dt = "auto"'s contact-time bound), 0.05 r_s / |v| (its travel bound, at the
// current speed) and sqrt(tol) / omega (velocity Verlet's energy error per oscillation is of
// order (omega dt)^2: it stays at the tolerance; dt = "auto" keeps omega dt below ~1e-3 anyway).
// Then by the contact state:
//  - flow (a contact flows): (tol delta_f / (c V)) (w_0 / w) = flow_length / w, dt = "auto"'s
//    flow term made longer as the flow speed w falls from its value w_0 at the first contact:
//    each step's overshoot w dt over the caps, and so the error it adds, stays what it was at
//    the first contact. w is taken at least kappa w_0 (the step at most 1 / kappa times
//    "auto"'s): when a flow ends, as a normal impact's does when V_z reaches 0, its last
//    overshoot stays in the spheres and comes back in the rebound, so it is kept to kappa times
//    the first contact's (measured: the 90 deg Fig. 5 impact at r_s = 7.8 um, COR +2.9e-3
//    without the floor, +1.1e-3 with it, in 1 % more steps); an oblique impact's lateral flow
//    keeps w near kappa |V_h| anyway;
//  - approach (in contact, moving down, nothing flowing): flow_length / w_0, dt = "auto"'s flow
//    term. The next step may start a flow, and whether a contact near its cap flows at all
//    depends on how far the step overshoots it: one such decision is a sphere's share of WV where
//    few contacts flow (measured: the 30 deg Fig. 5 impact on the paper's lattice errs by 2.4 %
//    with flow_length / w here, by 2e-4 with this);
//  - unloading (in contact, moving up, nothing flowing): no flow term. No sphere can start to flow
//    vertically while V_z >= 0 (Eq. 4); one that starts to flow laterally has the flow term from
//    the next step on;
//  - no contact: the approach's step, or in free flight before the first contact half the time
//    to the highest sphere top, 0.5 gap / |V_z|, if longer: no step can end in or past a sphere
//    (the path is straight and descending), the gap halves each step, and the flight takes
//    ~log2(gap / (V dt)) steps instead of gap / (V dt).
// At the first contact this is dt = "auto" (w = w_0, |v| = V) unless sqrt(tol) / omega binds.
inline double adaptive_time_step(const AdaptiveStepBounds& b, const AdaptiveStepState& s) {
    const double speed = std::sqrt(s.vz * s.vz + s.vh * s.vh);
    double dt = b.contact_time_step;
    if (speed > 0.0) dt = std::fmin(dt, b.travel / speed);
    if (s.omega > 0.0) dt = std::fmin(dt, b.omega_dt / s.omega);
    const bool flowing = s.flowing_vertical > 0 || s.flowing_lateral > 0;
    if (flowing) {
        const double w =
            std::fmax(adaptive_flow_speed(s, b.lateral_weight), b.lateral_weight * b.first_flow_speed);
        if (w > 0.0) dt = std::fmin(dt, b.flow_length / w);
    } else if (s.contacts == 0 || s.vz < 0.0) {
        dt = std::fmin(dt, b.flow_length / b.first_flow_speed);
    }
    if (s.before_first_contact && s.contacts == 0 && s.vz < 0.0 && s.gap > 0.0)
        dt = std::fmax(dt, 0.5 * s.gap / -s.vz);
    return dt;
}

}  // namespace wearsim::kernels
