// Clump projectiles (docs/model.md section 8; issue 16): a rigid body of K spheres hitting the
// surface. ClumpBody is the shape (spheres in the principal frame, mass, principal moments,
// initial orientation), made from the scene by make_clump (model/clump.cpp, with the CSV
// shape format of model/clump_file.hpp); its motion is the RigidClump body of
// engine/src/step/bodies.hpp, which both step drivers run. Internal.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "wearsim/kernels/rigid_body.hpp"
#include "wearsim/scene.hpp"

namespace wearsim::detail {

// Whether the scene's projectile is a clump (any shape but "sphere").
inline bool is_clump(const Scene& s) { return s.projectile.shape != "sphere"; }

// The spheres of a shape {x, y, z, R} in its own frame [m] (built-in shapes of radius R_p; the
// CSV shape's spheres as read).
std::vector<kernels::BodySphere> shape_spheres(const ProjectileSpec& p);

struct ClumpBody {
    std::vector<Eigen::Vector3d> centre;  // b_k, principal frame, origin the centre of mass [m]
    std::vector<double> radius;           // R_k [m]
    double mass = 0;                      // [kg]
    Eigen::Vector3d moments;              // principal moments [kg m^2]
    Eigen::Quaterniond orientation;       // initial q: principal frame -> lab
    double lowest = 0;    // min_k (R(q) b_k)_z - R_k at t = 0 (< 0) [m]
    double bounding = 0;  // R_b = max_k |b_k| + R_k [m]
};

// The scene's clump (InputError naming the key on a bad shape).
ClumpBody make_clump(const Scene& s);

// The diameter of the sphere of the clump's volume, the union of its spheres (the shape's
// geometry, whatever projectile.mass says): D_v = (6 V / pi)^(1/3); 2 R_p for a sphere. The
// particle size of a clump in the closed-form erosion laws (docs/streams.md, "Clumps").
double equal_volume_diameter(const ProjectileSpec& p);

// The initial orientation of the scene (the given rotation or the seeded random one), shape
// frame -> lab.
Eigen::Quaterniond scene_orientation(const ProjectileSpec& p);

// The COM height at which the projectile's lowest point touches the sphere-top plane:
// R_p + r_s for a sphere (the contact distance), r_s - lowest for a clump.
inline double touch_height(const Scene& s) {
    return is_clump(s) ? s.surface.sphere_radius - make_clump(s).lowest
                       : s.projectile.radius + s.surface.sphere_radius;
}

// A clump's first touch on a curved target (docs/shapes.md, "Clumps on a shape"): its centre of
// mass on the line a + t u (u unit), in its initial orientation (the spin left out, as the
// flat's start leaves it out), the smallest t at which a clump sphere's centre x_k = a + R b_k +
// t u is R_k + r_s from the sites' surface, and that sphere k. `touch(x, u, reach)` is the
// shape's first touch of the line x + t u at the offset reach (NaN if it misses); t NaN if every
// sphere's line misses. On a plane the sphere touching first is the lowest, at the flat's start.
struct ClumpTouch {
    double t = std::numeric_limits<double>::quiet_NaN();
    std::size_t k = 0;
};
template <class Touch>
ClumpTouch clump_first_touch(const ClumpBody& body, double rs, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& u, Touch&& touch) {
    ClumpTouch best;
    for (std::size_t k = 0; k < body.radius.size(); ++k) {
        const double t = touch(Eigen::Vector3d(a + body.orientation * body.centre[k]), u,
                               body.radius[k] + rs);
        if (std::isfinite(t) && !(t >= best.t)) best = {t, k};  // (ties: the lowest k)
    }
    return best;
}

}  // namespace wearsim::detail
