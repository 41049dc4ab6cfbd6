// Scene files with --set overrides. The input is a scene's TOML text, then optionally a line
// "#--set" (a TOML comment, so a plain scene file is a valid input) and one override per line,
// as `wearsim run SCENE --set KEY=VALUE` takes them. Parsed and validated only (running is the
// job of the other targets and of the stability matrix: a valid scene may ask for any number of
// steps). A valid scene must survive the round trip through scene_to_toml unchanged.
#include "fuzz_common.hpp"

#include <wearsim/scene_file.hpp>

#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    const auto [text, lines] = fuzz::split_at_marker(input, "#--set");
    std::vector<wearsim::Override> overrides;
    const bool parsed = fuzz::refused_or_ran([&, &text = text, &lines = lines] {
        for (const std::string_view line : lines) overrides.push_back(wearsim::parse_override(line));
        const wearsim::Scene scene = wearsim::parse_scene(text, overrides);
        const std::string again = wearsim::scene_to_toml(scene);
        wearsim::Scene back;
        try {
            back = wearsim::parse_scene(again);
        } catch (const wearsim::InputError& e) {
            std::fprintf(stderr, "scene_to_toml gave a scene that is refused: %s\n%s\n", e.what(),
                         again.c_str());
            fuzz::check(false, "parse_scene(scene_to_toml(s)) works for a valid s");
        }
        fuzz::check(back == scene, "parse_scene(scene_to_toml(s)) == s");
        // the same through SceneTemplate, which sweeps use
        const wearsim::SceneTemplate once(text);
        fuzz::check(once.instantiate(overrides) == scene, "SceneTemplate gives parse_scene's scene");
    });
    (void)parsed;
    return 0;
}
