// validate(): the ranges the model accepts (MODEL.md sections 1-4). Every check names the dotted
// scene key, the value (SI, with its unit) and what would have been accepted; the first bad
// value in file order (surface, projectile, impact, run) is reported.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>

#include "wearsim/error.hpp"
#include "wearsim/scene.hpp"
#include "text.hpp"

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
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.12g deg", radians * (180.0 / kPi));
    return buf;
}

void require(bool ok, std::string_view key, const std::string& value, std::string_view expected) {
    if (!ok) throw InputError(std::string(key), value, std::string(expected));
}

void finite(std::string_view key, double v, std::string_view unit) {
    require(std::isfinite(v), key, with_unit(v, unit), "a finite value");
}

void positive(std::string_view key, double v, std::string_view unit) {
    finite(key, v, unit);
    require(v > 0.0, key, with_unit(v, unit), "a value > 0");
}

void non_negative(std::string_view key, double v, std::string_view unit) {
    finite(key, v, unit);
    require(v >= 0.0, key, with_unit(v, unit), "a value >= 0");
}

// Open interval (-1, 0.5): the range of an isotropic elastic material's Poisson ratio.
void poisson(std::string_view key, double v) {
    finite(key, v, "");
    require(v > -1.0 && v < 0.5, key, number(v), "a Poisson ratio in (-1, 0.5)");
}

template <class Int>
void at_least(std::string_view key, Int v, Int lo) {
    require(v >= lo, key, std::to_string(v), "an integer >= " + std::to_string(lo));
}

}  // namespace

void validate(const Scene& scene) {
    const SurfaceSpec& s = scene.surface;
    positive("surface.sphere_radius", s.sphere_radius, "m");
    positive("surface.spacing", s.spacing, "m");
    require(s.spacing >= 2.0 * s.sphere_radius, "surface.spacing", with_unit(s.spacing, "m"),
            "a spacing >= 2 * surface.sphere_radius = " + with_unit(2.0 * s.sphere_radius, "m") +
                " (closer spheres would overlap)");
    at_least("surface.rows", s.rows, 3);
    at_least("surface.columns", s.columns, 3);
    // Sphere indices are 32-bit (surface.hpp); a larger lattice would overflow them.
    require(static_cast<std::int64_t>(s.rows) * s.columns <= std::numeric_limits<std::int32_t>::max(),
            "surface.columns", std::to_string(s.columns),
            "rows * columns <= 2147483647 (surface.rows = " + std::to_string(s.rows) + ")");
    positive("surface.hardness", s.hardness, "Pa");
    positive("surface.youngs_modulus", s.youngs_modulus, "Pa");
    poisson("surface.poisson_ratio", s.poisson_ratio);
    non_negative("surface.friction", s.friction, "");
    finite("surface.shear_hardness_ratio", s.shear_hardness_ratio, "");
    require(s.shear_hardness_ratio > 0.0 && s.shear_hardness_ratio < 1.0,
            "surface.shear_hardness_ratio", number(s.shear_hardness_ratio),
            "a value in (0, 1) (mu_a = H_l / H: the lateral flow stress is positive and below "
            "the hardness)");

    const ProjectileSpec& p = scene.projectile;
    positive("projectile.radius", p.radius, "m");
    positive("projectile.density", p.density, "kg/m^3");
    if (p.youngs_modulus) {
        require(!p.rigid, "projectile.youngs_modulus", with_unit(*p.youngs_modulus, "Pa"),
                "no Young's modulus for a rigid projectile (rigid means E_p = infinity)");
        positive("projectile.youngs_modulus", *p.youngs_modulus, "Pa");
    }
    if (p.poisson_ratio) poisson("projectile.poisson_ratio", *p.poisson_ratio);

    const ImpactSpec& im = scene.impact;
    positive("impact.speed", im.speed, "m/s");
    const std::string angle = degrees(im.angle);
    require(std::isfinite(im.angle), "impact.angle", angle, "a finite value");
    // pi/2 computed another way (90 * pi / 180, ...) may be an ulp above kHalfPi: accept it.
    require(im.angle > 0.0 && im.angle <= kHalfPi * (1.0 + 1e-12), "impact.angle", angle,
            "an angle in (0, 90] deg from the surface plane (90 deg is normal impact)");
    if (!std::isfinite(im.aim[0]) || !std::isfinite(im.aim[1])) {
        std::string aim = "[";
        ((aim += with_unit(im.aim[0], "m")) += ", ") += with_unit(im.aim[1], "m");
        throw InputError("impact.aim", aim + "]", "finite coordinates");
    }
    {
        // The aim must lie on the patch (MODEL.md section 1 lattice), or the particle misses it.
        const SurfaceSpec& sf = scene.surface;
        const double pitch = sf.spacing * std::sqrt(3.0) / 2.0;
        const double x0 = -(sf.rows / 2) * pitch, x1 = (sf.rows - 1 - sf.rows / 2) * pitch;
        const double y0 = -(sf.columns / 2) * sf.spacing;
        const double y1 = (sf.columns - 1 - sf.columns / 2) * sf.spacing + 0.5 * sf.spacing;
        const bool inside = im.aim[0] >= x0 && im.aim[0] <= x1 && im.aim[1] >= y0 && im.aim[1] <= y1;
        if (!inside) {
            std::string aim = "[";
            ((aim += with_unit(im.aim[0], "m")) += ", ") += with_unit(im.aim[1], "m");
            throw InputError("impact.aim", aim + "]",
                             "a point on the surface patch, x in [" + with_unit(x0, "m") + ", " +
                                 with_unit(x1, "m") + "], y in [" + with_unit(y0, "m") + ", " +
                                 with_unit(y1, "m") + "]");
        }
    }

    const RunSpec& r = scene.run;
    if (r.dt) positive("run.dt", *r.dt, "s");
    non_negative("run.start_gap", r.start_gap, "m");
    at_least<std::int64_t>("run.max_steps", r.max_steps, 1);
    at_least("run.history_every", r.history_every, 1);
}

}  // namespace wearsim
