// Clump shape files (projectile.shape = a CSV file; engine/src/model/clump.cpp read_clump_csv). The
// input is the file's text. It is either refused with InputError naming projectile.shape, or
// gives spheres of finite centres and positive finite radii whose clump (mass properties,
// principal frame, initial orientation) is finite, with the centre of mass at the origin.
#include "fuzz_common.hpp"

#include <cmath>
#include <cstdint>
#include <string>

#include "model/clump.hpp"
#include "model/clump_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    (void)fuzz::refused_or_ran([&] {
        const auto spheres = wearsim::detail::read_clump_csv(text, "projectile.shape", "fuzz.csv");
        fuzz::check(!spheres.empty(), "a CSV shape that is read has a sphere");
        for (const auto& s : spheres) {
            for (double v : s) fuzz::check(std::isfinite(v), "finite centres and radii");
            fuzz::check(s[3] > 0.0, "positive radii");
        }
        if (spheres.size() > 8) return;  // (overlapping unions are integrated: keep inputs fast)
        wearsim::Scene scene;
        scene.projectile.shape = "fuzz.csv";
        scene.projectile.spheres = spheres;
        const wearsim::detail::ClumpBody body = wearsim::detail::make_clump(scene);
        fuzz::check(std::isfinite(body.mass) && body.mass > 0.0, "a finite positive mass");
        fuzz::check(body.moments.allFinite() && body.moments.minCoeff() > 0.0, "positive moments");
        fuzz::check(std::isfinite(body.lowest) && std::isfinite(body.bounding), "a finite extent");
        double scale = 0;
        Eigen::Vector3d com = Eigen::Vector3d::Zero();
        for (std::size_t k = 0; k < body.centre.size(); ++k) {
            const double r = body.radius[k];
            com += r * r * r * body.centre[k];
            scale = std::max(scale, body.centre[k].norm() + r);
        }
        fuzz::check(spheres.size() > 1 || com.norm() <= 1e-9 * scale * scale * scale * scale,
                    "one sphere: its centre is the centre of mass");
    });
    return 0;
}
