// Embedding check: a program built against an installed wearsim (find_package(wearsim CONFIG))
// builds a scene in code, runs one impact and checks the result is sane. Also uses an installed
// kernel header directly. Exit status 0 on success, 1 on a bad result, 2 on an exception.
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>

#include <wearsim/error.hpp>
#include <wearsim/impact.hpp>
#include <wearsim/kernels/contact.hpp>
#include <wearsim/kernels/wear.hpp>
#include <wearsim/results.hpp>
#include <wearsim/scene.hpp>

namespace {

int failures = 0;

void check(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "FAIL: %s\n", what);
        ++failures;
    }
}

}  // namespace

int main() {
    try {
        wearsim::Scene scene;
        scene.surface.rows = 25;
        scene.surface.columns = 25;
        scene.surface.hardness = 0.5e9;                  // soft enough to wear at 10 m/s
        scene.projectile.radius = 1e-3;                  // R_p = 1 mm
        scene.impact.speed = 10.0;                       // V = 10 m/s
        scene.impact.angle = std::numbers::pi / 2.0;     // normal impact
        scene.run.dt = 1e-9;                             // [s]
        scene.run.history_every = 1000;

        wearsim::validate(scene);

        // Installed kernel header: the effective radius must agree with the library's.
        const wearsim::ContactMaterial m = wearsim::contact_material(scene);
        const double r_star = wearsim::kernels::effective_radius(scene.projectile.radius,
                                                                 scene.surface.sphere_radius);
        check(std::abs(r_star - m.effective_radius) <= 1e-12 * r_star,
              "kernels::effective_radius == contact_material().effective_radius");
        const auto hertz = wearsim::kernels::HertzNormal::from(m.effective_modulus, r_star);
        check(std::isfinite(hertz.force(1e-6)) && hertz.force(1e-6) > 0.0,
              "kernels::HertzNormal::force(1 um) finite and positive");
        check(wearsim::kernels::lattice_area_per_sphere(scene.surface.spacing) > 0.0,
              "kernels::lattice_area_per_sphere > 0");

        const wearsim::ImpactResult r = wearsim::run_impact(scene);

        std::printf("wearsim consumer: %lld steps, dt = %.3g s\n",
                    static_cast<long long>(r.steps), r.dt);
        std::printf("wear volume = %.6e m^3 (normal %.6e, scratch %.6e)\n", r.wear_volume,
                    r.wear_volume_normal, r.wear_volume_scratch);
        std::printf("COR = %.6f, max depth = %.6e m, contact time = %.6e s\n", r.cor,
                    r.max_depth, r.contact_time);

        check(std::isfinite(r.wear_volume) && r.wear_volume > 0.0,
              "wear volume finite and > 0 (H = 0.5 GPa wears at 10 m/s)");
        // The run dissipates energy by wear (and slip), so COR < 1; 1e-9 allows for round-off
        // of a nearly elastic rebound.
        check(std::isfinite(r.cor) && r.cor > 0.0 && r.cor <= 1.0 + 1e-9, "COR in (0, 1]");
        check(std::isfinite(r.max_depth) && r.max_depth > 0.0, "max depth finite and > 0");
        check(r.steps > 0, "steps > 0");
        check(r.surface.z.size() == 25u * 25u, "surface snapshot has 25 x 25 spheres");
    } catch (const wearsim::InputError& e) {
        std::fprintf(stderr, "InputError: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    }
    if (failures != 0) {
        std::fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    std::puts("wearsim consumer: OK");
    return 0;
}
