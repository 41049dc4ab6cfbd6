// Wear law (MODEL.md section 3; paper Sec. 2, Sec. 3, App. A, App. B).
//
// A surface sphere in contact flows down when the force on it exceeds what its share of the
// surface can carry: a_i H vertically, a_i mu_a H laterally. Pure, stateless functions; the
// engine evaluates them for each contact after the step's forces are known, and applies the
// displacement during the next position update (the paper's explicit scheme, Eqs. 3-4).
#pragma once

#include <cmath>

namespace wearsim::kernels {

// Area per sphere of the flat triangular lattice, a_s = (sqrt(3)/2) d^2.
inline double lattice_area_per_sphere(double spacing) {
    return std::sqrt(3.0) / 2.0 * spacing * spacing;
}

// Indentation depth h_i = r - (z_p - z_i) with r = R_p + r_s, clamped at 0.
// `gap` is z_p - z_i = r - h_i.
inline double indentation_depth(double r, double gap) {
    const double h = r - gap;
    return h > 0.0 ? h : 0.0;
}

// Eq. A.1: effective area a_i = a_s r / (r - h_i). As a sphere sinks under the curved particle
// it carries more of the projected contact area than a_s.
inline double effective_area(double area_per_sphere, double r, double gap) {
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
inline double lateral_increment(double r, double h, double gap, double dx) {
    const double s = 2.0 * std::sqrt(h * (2.0 * r - h)) * dx;
    return s / (std::sqrt(gap * gap + s) + gap);
}

// Both flow decisions and the total downward displacement of one sphere (Eq. 9).
struct WearIncrement {
    double dz_normal;   // dz iV [m]
    double dz_scratch;  // dz_x iL [m]
    bool vertical;      // iV
    bool lateral;       // iL
};

// The paper's flow rule for one contact. `Lateral` = false leaves out Eqs. 5 and 8 (a scene
// without horizontal motion), at compile time.
template <bool Lateral>
inline WearIncrement paper_wear(double fz_down, double fx_along, double gap, double r,
                                double area_per_sphere, double hardness, double shear_hardness,
                                double dz_vertical, double dx) {
    const double area = effective_area(area_per_sphere, r, gap);
    const bool iv = flows_vertically(fz_down, area, hardness);
    WearIncrement w{iv ? dz_vertical : 0.0, 0.0, iv, false};
    if constexpr (Lateral) {
        const bool il = flows_laterally(fx_along, area, shear_hardness);
        const double h = indentation_depth(r, gap);
        w.lateral = il;
        w.dz_scratch = il ? lateral_increment(r, h, gap, dx) : 0.0;
    }
    return w;
}

}  // namespace wearsim::kernels
