// Writes the key results of a few impacts and one small scratch study at full precision
// (%.17g: every double reads back to itself), one "case quantity value" line each, so that two
// builds of the library (say -march=native and -march=x86-64-v2, WEARSIM_ARCH) can be compared
// by tests/isa/compare_isa.py. Everything goes through the public API, scene files included.
// Usage: wearsim_isa_results OUT.txt   (runs in about a second)
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include <wearsim/impact.hpp>
#include <wearsim/output.hpp>
#include <wearsim/scene_file.hpp>
#include <wearsim/scratch.hpp>

namespace {

namespace fs = std::filesystem;

// FNV-1a over the bit patterns of a surface's z: any difference in any sphere changes it.
std::uint64_t hash_bits(const std::vector<double>& v) {
    std::uint64_t h = 1469598103934665603ull;
    for (const double d : v) {
        std::uint64_t bits = 0;
        std::memcpy(&bits, &d, sizeof bits);
        for (int k = 0; k < 8; ++k) {
            h ^= (bits >> (8 * k)) & 0xffu;
            h *= 1099511628211ull;
        }
    }
    return h;
}

struct Writer {
    std::FILE* f;
    void num(const std::string& c, std::string_view q, double v) {
        std::fprintf(f, "%s %.*s %.17g\n", c.c_str(), static_cast<int>(q.size()), q.data(), v);
    }
    void num(const std::string& c, std::string_view q, std::int64_t v) {
        std::fprintf(f, "%s %.*s %" PRId64 "\n", c.c_str(), static_cast<int>(q.size()), q.data(), v);
    }
    void hash(const std::string& c, std::string_view q, std::uint64_t h) {
        std::fprintf(f, "%s %.*s #%016" PRIx64 "\n", c.c_str(), static_cast<int>(q.size()), q.data(), h);
    }
};

struct ImpactCase {
    std::string name, scene;
    std::vector<std::string> sets;
};

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUT.txt\n", argv[0]);
        return 2;
    }
    const fs::path scenes = fs::path(WEARSIM_SOURCE_DIR) / "scenes";
    const std::vector<ImpactCase> impacts = {
        {"fig5_45deg", "paper_fig5_oblique.toml", {}},
        {"fig5_30deg", "paper_fig5_oblique.toml", {"impact.angle=30 deg"}},
        {"fig5_90deg", "paper_fig5_oblique.toml", {"impact.angle=90 deg"}},
        {"fig5_15deg_aim", "paper_fig5_oblique.toml",
         {"impact.angle=15 deg", "impact.aim=[\"0.17 mm\", \"0.23 mm\"]"}},
        {"fig5_60deg_aim_auto_dt", "paper_fig5_oblique.toml",
         {"impact.angle=60 deg", "impact.aim=[\"0.41 mm\", \"-0.05 mm\"]", "run.dt=auto"}},
        {"fig5_45deg_return_map", "paper_fig5_oblique.toml", {"wear.flow_rule=return_map"}},
        {"fig5_45deg_no_friction", "paper_fig5_oblique.toml", {"contact.tangential=none"}},
        {"fig4_normal", "paper_fig4_normal.toml", {}},
        // a clump in the fast loop (engine/src/step/step_driver.hpp) and in the reference one
        {"tetrahedron_45deg_tilted", "paper_fig5_oblique.toml",
         {"projectile.shape=tetrahedron",
          "projectile.orientation={axis = [1, 2, 3], angle = \"40 deg\"}"}},
        {"tetrahedron_45deg_tilted_reference", "paper_fig5_oblique.toml",
         {"projectile.shape=tetrahedron",
          "projectile.orientation={axis = [1, 2, 3], angle = \"40 deg\"}", "run.step_loop=reference"}},
    };
    std::FILE* f = std::fopen(argv[1], "w");
    if (!f) {
        std::perror(argv[1]);
        return 2;
    }
    Writer w{f};
    try {
        wearsim::Workspace workspace;
        for (const ImpactCase& c : impacts) {
            std::vector<wearsim::Override> overrides;
            for (const std::string& s : c.sets) overrides.push_back(wearsim::parse_override(s));
            const wearsim::Scene scene = wearsim::load_scene(scenes / c.scene, overrides);
            const wearsim::ImpactResult r = wearsim::run_impact(scene, workspace);
            wearsim::visit_scalar_results(r, [&](const std::string& q, auto v) {
                if constexpr (std::is_integral_v<decltype(v)>)
                    w.num(c.name, q, static_cast<std::int64_t>(v));
                else
                    w.num(c.name, q, static_cast<double>(v));
            });
            w.hash(c.name, "surface_z_bits", hash_bits(r.surface.z));
        }
        // A small scratch study (indentation, three loads): the other protocols' motions.
        const wearsim::Scene scratch_scene =
            wearsim::load_scene(fs::path(WEARSIM_SOURCE_DIR) / "tests" / "cli" / "tiny_scratch.toml");
        const wearsim::ScratchStudy s = wearsim::run_scratch_study(scratch_scene, 1);
        const std::string ind = "tiny_scratch_indentation";
        w.num(ind, "flow_onset_load", s.indentation.flow_onset_load);
        w.num(ind, "final_depth", s.indentation.final_depth);
        w.num(ind, "wear_volume", s.indentation.wear_volume);
        w.num(ind, "steps", s.indentation.steps);
        w.num(ind, "energy_balance_error", s.indentation.energy_balance_error);
        for (const wearsim::ScratchResult& r : s.scratches) {
            const std::string name = "tiny_scratch_" + std::to_string(static_cast<int>(r.load)) + "N";
            w.num(name, "wear_rate", r.wear_rate);
            w.num(name, "steady_depth", r.steady_depth);
            w.num(name, "mean_lateral_force", r.mean_lateral_force);
            w.num(name, "contact_area", r.contact_area);
            w.num(name, "energy_balance_error", r.energy_balance_error);
            w.num(name, "steps", r.steps);
        }
        w.num("tiny_scratch", "shear_hardness", s.shear_hardness.value);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "wearsim_isa_results: %s\n", e.what());
        std::fclose(f);
        return 1;
    }
    if (std::fclose(f) != 0) {
        std::perror(argv[1]);
        return 2;
    }
    return 0;
}
