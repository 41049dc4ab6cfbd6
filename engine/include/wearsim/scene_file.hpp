// Scene files: TOML with quantities as strings with units ("3 mm", "35 m/s", "6.6 GPa",
// "2500 kg/m^3", "45 deg"); a bare number is SI. Every key is known: an unknown, misspelled or
// missing key, a wrong unit or a value out of range is an InputError naming the key.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "wearsim/scene.hpp"

namespace wearsim {

// Physical dimension a scene key expects; decides which units are accepted.
enum class Dimension {
    dimensionless, length, time, speed, pressure, density, angle, force, mass, moment_of_inertia
};

// "3 mm" -> 0.003, "45 deg" -> 0.785..., "2e9" -> 2e9 (bare numbers are SI).
// Throws InputError(key, text, "<dimension> with a unit such as ...") on a bad unit.
double parse_quantity(std::string_view text, Dimension dimension, std::string_view key);

// One command-line override, `key=value` (e.g. surface.hardness="3 GPa").
struct Override {
    std::string key;    // dotted, e.g. "surface.hardness"
    std::string value;  // TOML value text ("\"3 GPa\"", "0.5", "[\"1 mm\", \"0 mm\"]") or bare text;
                        // empty: remove the key (--set surface.rows= for the unbounded lattice)
};
Override parse_override(std::string_view key_equals_value);

// Reads a scene from TOML text / a file, applies the overrides, validates it.
Scene parse_scene(std::string_view toml_text, const std::vector<Override>& overrides = {},
                  std::string_view source_name = "scene");
Scene load_scene(const std::filesystem::path& path, const std::vector<Override>& overrides = {});

// Every key a scene file can hold, dotted ("surface.hardness"), in file order.
std::vector<std::string> scene_keys();

// The scene as a scene file: every key with its value in SI (or its word: "auto", "rigid", a
// model's name), generated from the same key registry that reads scene files, so that
// parse_scene(scene_to_toml(s)) == s for every valid scene s (RunSpec::surface_snapshot, a
// library-only switch, is not a key and takes its default).
std::string scene_to_toml(const Scene& scene);

// A scene text parsed once and instantiated many times with different overrides, the same
// Scene as parse_scene(text, overrides) gives, without parsing the text again (sweeps: the
// parse was 40 % of a small impact's case). Safe to use from several threads at once.
class SceneTemplate {
public:
    explicit SceneTemplate(std::string_view toml_text, std::string_view source_name = "scene");
    ~SceneTemplate();
    SceneTemplate(SceneTemplate&&) noexcept;
    SceneTemplate& operator=(SceneTemplate&&) noexcept;
    Scene instantiate(const std::vector<Override>& overrides = {}) const;

private:
    struct Parsed;
    std::unique_ptr<const Parsed> parsed_;
};

}  // namespace wearsim
