// Scene files, units, overrides, validate() and the result files: every bad input is an
// InputError naming the key, the value and what was expected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "paper_scenes.hpp"
#include "temp_path.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/output.hpp"
#include "wearsim/scene.hpp"
#include "wearsim/scene_file.hpp"
#include "wearsim/scratch.hpp"
#include "wearsim/stream.hpp"

namespace {

using wearsim::Dimension;
using wearsim::InputError;
using wearsim::Override;
using wearsim::Scene;

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A complete valid scene file; tests change one line of it.
const std::string kBase = R"(
[surface]
sphere_radius = "0.25 mm"
spacing = "0.6 mm"
rows = 21
columns = 21
hardness = "1.7 GPa"
youngs_modulus = "200 GPa"
poisson_ratio = 0.3
friction = 0.5
shear_hardness_ratio = 0.25

[projectile]
radius = "3 mm"
density = "2500 kg/m^3"

[impact]
speed = "35 m/s"
angle = "45 deg"

[run]
dt = "10 ns"
)";

// kBase with the line starting with `line_start` replaced by `replacement` ("" deletes it).
std::string with_line(const std::string& line_start, const std::string& replacement) {
    std::istringstream in(kBase);
    std::string out, line;
    bool found = false;
    while (std::getline(in, line)) {
        if (line.rfind(line_start, 0) == 0) {
            found = true;
            if (replacement.empty()) continue;
            line = replacement;
        }
        out += line + "\n";
    }
    EXPECT_TRUE(found) << "no line starts with " << line_start;
    return out;
}

// The InputError that `f` throws (fails the test if it throws none).
InputError error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no InputError thrown";
    return InputError("<none>", "", "<none>");
}

InputError parse_error(const std::string& text, const std::vector<Override>& overrides = {}) {
    return error_of([&] { wearsim::parse_scene(text, overrides, "test.toml"); });
}

InputError validate_error(const Scene& s) {
    return error_of([&] { wearsim::validate(s); });
}

std::string what(const InputError& e) { return e.what(); }

Scene with_overrides_of(const std::string& text, const std::vector<Override>& overrides) {
    return wearsim::parse_scene(text, overrides);
}

// ---- units ---------------------------------------------------------------------------------

double q(const char* text, Dimension d) { return wearsim::parse_quantity(text, d, "k"); }

TEST(scene_units, Length) {
    EXPECT_EQ(q("3 mm", Dimension::length), 0.003);
    EXPECT_EQ(q("0.25 mm", Dimension::length), 0.25e-3);
    EXPECT_EQ(q("1 cm", Dimension::length), 0.01);
    EXPECT_EQ(q("1.5 m", Dimension::length), 1.5);
    EXPECT_EQ(q("2 um", Dimension::length), 2e-6);
    EXPECT_EQ(q("2 µm", Dimension::length), 2e-6);
    EXPECT_EQ(q("5 nm", Dimension::length), 5e-9);
}

TEST(scene_units, Time) {
    EXPECT_EQ(q("10 ns", Dimension::time), 1e-8);
    EXPECT_EQ(q("1e-8 s", Dimension::time), 1e-8);
    EXPECT_EQ(q("3 us", Dimension::time), 3e-6);
    EXPECT_EQ(q("3 µs", Dimension::time), 3e-6);
    EXPECT_EQ(q("2 ms", Dimension::time), 2e-3);
}

TEST(scene_units, Speed) {
    EXPECT_EQ(q("35 m/s", Dimension::speed), 35.0);
    EXPECT_EQ(q("5 mm/s", Dimension::speed), 0.005);
    EXPECT_EQ(q("1.5 km/s", Dimension::speed), 1500.0);
    EXPECT_EQ(q("36 km/h", Dimension::speed), 10.0);
}

TEST(scene_units, Pressure) {
    EXPECT_EQ(q("6.6 GPa", Dimension::pressure), 6.6e9);
    EXPECT_EQ(q("200 GPa", Dimension::pressure), 200e9);
    EXPECT_EQ(q("3 MPa", Dimension::pressure), 3e6);
    EXPECT_EQ(q("4 kPa", Dimension::pressure), 4e3);
    EXPECT_EQ(q("1 TPa", Dimension::pressure), 1e12);
    EXPECT_EQ(q("5 Pa", Dimension::pressure), 5.0);
}

TEST(scene_units, DensityAngleForce) {
    EXPECT_EQ(q("2500 kg/m^3", Dimension::density), 2500.0);
    EXPECT_EQ(q("8 g/cm^3", Dimension::density), 8000.0);
    EXPECT_EQ(q("90 deg", Dimension::angle), 1.5707963267948966);  // exactly pi/2
    EXPECT_DOUBLE_EQ(q("45 deg", Dimension::angle), kPi / 4);
    EXPECT_EQ(q("0.5 rad", Dimension::angle), 0.5);
    EXPECT_EQ(q("2 kN", Dimension::force), 2000.0);
    EXPECT_EQ(q("3 mN", Dimension::force), 0.003);
    EXPECT_EQ(q("1 MN", Dimension::force), 1e6);
    EXPECT_EQ(q("4 N", Dimension::force), 4.0);
}

TEST(scene_units, SpacingAndBareNumbers) {
    EXPECT_EQ(q("  3   mm ", Dimension::length), 0.003);
    EXPECT_EQ(q("3mm", Dimension::length), 0.003);
    EXPECT_EQ(q("+3 mm", Dimension::length), 0.003);
    EXPECT_EQ(q("2e9", Dimension::pressure), 2e9);  // bare number: SI
    EXPECT_EQ(q("0.3", Dimension::dimensionless), 0.3);
}

TEST(scene_units, WrongDimensionNamesTheAcceptedUnits) {
    const auto e = error_of([] { wearsim::parse_quantity("3 mm", Dimension::pressure, "surface.hardness"); });
    EXPECT_EQ(e.key(), "surface.hardness");
    EXPECT_EQ(e.value(), "\"3 mm\"");
    EXPECT_EQ(what(e),
              "surface.hardness = \"3 mm\": expected a pressure with a unit such as \"1.7 GPa\" "
              "(units: Pa, kPa, MPa, GPa, TPa); \"mm\" is a unit of length");
}

TEST(scene_units, UnknownUnitNotANumberAndCase) {
    auto e = error_of([] { wearsim::parse_quantity("35 mph", Dimension::speed, "impact.speed"); });
    EXPECT_EQ(e.key(), "impact.speed");
    EXPECT_NE(what(e).find("\"mph\" is not a known unit"), std::string::npos) << what(e);
    EXPECT_NE(what(e).find("m/s, mm/s, km/s, km/h"), std::string::npos) << what(e);

    e = error_of([] { wearsim::parse_quantity("3 gpa", Dimension::pressure, "surface.hardness"); });
    EXPECT_NE(what(e).find("\"gpa\" is not a known unit (did you mean \"GPa\"?)"), std::string::npos)
        << what(e);

    e = error_of([] { wearsim::parse_quantity("hard", Dimension::pressure, "surface.hardness"); });
    EXPECT_NE(what(e).find("\"hard\" does not start with a number"), std::string::npos) << what(e);

    e = error_of([] { wearsim::parse_quantity("", Dimension::length, "surface.spacing"); });
    EXPECT_EQ(e.key(), "surface.spacing");

    e = error_of([] { wearsim::parse_quantity("0.5 mm", Dimension::dimensionless, "surface.friction"); });
    EXPECT_EQ(what(e), "surface.friction = \"0.5 mm\": expected a plain number (no unit); \"mm\" is a "
                       "unit, but this value has none");

    e = error_of([] { wearsim::parse_quantity("1e999 Pa", Dimension::pressure, "surface.hardness"); });
    EXPECT_NE(what(e).find("out of range"), std::string::npos) << what(e);
}

// ---- scene files ---------------------------------------------------------------------------

TEST(scene_file, ParsesEveryKey) {
    std::string full = with_line("density", "density = \"2500 kg/m^3\"\n"
                                            "youngs_modulus = \"100 GPa\"\npoisson_ratio = 0.2");
    full.replace(full.find("angle = \"45 deg\""), 16,
                 "angle = \"45 deg\"\naim = [\"0.1732 mm\", \"-0.3 mm\"]");
    full += "start_gap = \"5 um\"\nmax_steps = 5000000000\nhistory_every = 7\n";  // in [run]
    const Scene s = wearsim::parse_scene(full);
    EXPECT_EQ(s.surface.sphere_radius, 0.25e-3);
    EXPECT_DOUBLE_EQ(s.surface.spacing, 0.6e-3);
    EXPECT_EQ(s.surface.rows, 21);
    EXPECT_EQ(s.surface.columns, 21);
    EXPECT_EQ(s.surface.hardness, 1.7e9);
    EXPECT_EQ(s.surface.youngs_modulus, 200e9);
    EXPECT_EQ(s.surface.poisson_ratio, 0.3);
    EXPECT_EQ(s.surface.friction, 0.5);
    EXPECT_EQ(s.surface.shear_hardness_ratio, 0.25);
    EXPECT_EQ(s.projectile.radius, 3e-3);
    EXPECT_EQ(s.projectile.density, 2500.0);
    ASSERT_TRUE(s.projectile.youngs_modulus.has_value());
    EXPECT_EQ(*s.projectile.youngs_modulus, 100e9);
    ASSERT_TRUE(s.projectile.poisson_ratio.has_value());
    EXPECT_EQ(*s.projectile.poisson_ratio, 0.2);
    EXPECT_FALSE(s.projectile.rigid);
    EXPECT_EQ(s.impact.speed, 35.0);
    EXPECT_DOUBLE_EQ(s.impact.angle, kPi / 4);
    EXPECT_DOUBLE_EQ(s.impact.aim[0], 0.1732e-3);
    EXPECT_DOUBLE_EQ(s.impact.aim[1], -0.3e-3);
    ASSERT_TRUE(s.run.dt.has_value());
    EXPECT_EQ(*s.run.dt, 1e-8);
    EXPECT_EQ(s.run.start_gap, 5e-6);
    EXPECT_EQ(s.run.max_steps, 5'000'000'000);
    EXPECT_EQ(s.run.history_every, 7);
}

TEST(scene_file, OptionalKeysKeepTheDocumentedDefaults) {
    const Scene s = wearsim::parse_scene(kBase);
    const Scene d;
    EXPECT_FALSE(s.projectile.youngs_modulus.has_value());
    EXPECT_FALSE(s.projectile.poisson_ratio.has_value());
    EXPECT_FALSE(s.projectile.rigid);
    EXPECT_EQ(s.impact.aim, d.impact.aim);
    EXPECT_EQ(s.run.start_gap, d.run.start_gap);
    EXPECT_EQ(s.run.max_steps, d.run.max_steps);
    EXPECT_EQ(s.run.history_every, d.run.history_every);
}

TEST(scene_file, WordsRigidAndAuto) {
    Scene s = wearsim::parse_scene(with_line("density", "density = \"2500 kg/m^3\"\nyoungs_modulus = \"rigid\""));
    EXPECT_TRUE(s.projectile.rigid);
    EXPECT_FALSE(s.projectile.youngs_modulus.has_value());
    s = wearsim::parse_scene(with_line("dt", "dt = \"auto\""));
    EXPECT_FALSE(s.run.dt.has_value());

    auto e = parse_error(with_line("dt", "dt = \"automatic\""));
    EXPECT_EQ(e.key(), "run.dt");
    EXPECT_NE(what(e).find("\"auto\" or \"adaptive\""), std::string::npos) << what(e);
    s = wearsim::parse_scene(with_line("dt", "dt = \"adaptive\""));
    EXPECT_FALSE(s.run.dt.has_value());
    EXPECT_TRUE(s.run.dt_adaptive);
    s = wearsim::parse_scene(with_line("dt", "dt = \"10 ns\""));
    EXPECT_FALSE(s.run.dt_adaptive);
    e = parse_error(with_line("density", "density = \"2500 kg/m^3\"\nyoungs_modulus = \"stiff\""));
    EXPECT_EQ(e.key(), "projectile.youngs_modulus");
    EXPECT_NE(what(e).find("or \"rigid\""), std::string::npos) << what(e);
}

// The step loop, the energy bookkeeping and the rotation are [run] keys; overrides reach them.
TEST(scene_file, StepLoopEnergyBalanceAndRotation) {
    const Scene d = wearsim::parse_scene(kBase);
    EXPECT_EQ(d.execution.step_loop, wearsim::StepLoop::neighbour_list);
    EXPECT_TRUE(d.execution.energy_balance);
    EXPECT_EQ(d.execution.rotation, wearsim::Rotation::automatic);
    const Scene s = with_overrides_of(kBase, {{"run.step_loop", "\"reference\""},
                                              {"run.energy_balance", "false"},
                                              {"run.rotation", "\"always\""}});
    EXPECT_EQ(s.execution.step_loop, wearsim::StepLoop::reference);
    EXPECT_FALSE(s.execution.energy_balance);
    EXPECT_EQ(s.execution.rotation, wearsim::Rotation::always);
    auto r = error_of([] { with_overrides_of(kBase, {{"run.rotation", "\"off\""}}); });
    EXPECT_EQ(r.key(), "run.rotation");
    EXPECT_NE(what(r).find("\"always\" - "), std::string::npos) << what(r);
    auto e = error_of([] { with_overrides_of(kBase, {{"run.step_loop", "\"fast\""}}); });
    EXPECT_EQ(e.key(), "run.step_loop");
    EXPECT_NE(what(e).find("\"neighbour_list\" - "), std::string::npos) << what(e);
    e = error_of([] { with_overrides_of(kBase, {{"run.energy_balance", "\"no\""}}); });
    EXPECT_EQ(e.key(), "run.energy_balance");
    EXPECT_NE(what(e).find("true or false"), std::string::npos) << what(e);
}

TEST(scene_file, ModelsByName) {
    const Scene d = wearsim::parse_scene(kBase);
    EXPECT_EQ(d.model.tangential, wearsim::TangentialLaw::mindlin);  // the paper's
    EXPECT_EQ(d.model.flow_rule, wearsim::FlowRule::paper);
    const Scene s = wearsim::parse_scene(kBase + "[contact]\ntangential = \"none\"\n"
                                                 "[wear]\nflow_rule = \"paper\"\n");
    EXPECT_EQ(s.model.tangential, wearsim::TangentialLaw::none);
    EXPECT_EQ(s.model.flow_rule, wearsim::FlowRule::paper);
    EXPECT_EQ(with_overrides_of(kBase, {{"contact.tangential", "none"}}).model.tangential,
              wearsim::TangentialLaw::none);
    const auto e = parse_error(kBase + "[contact]\ntangential = \"hooke\"\n");
    EXPECT_EQ(e.key(), "contact.tangential");
    EXPECT_EQ(e.value(), "\"hooke\"");
    EXPECT_NE(what(e).find("expected one of: \"mindlin\" - "), std::string::npos) << what(e);
    EXPECT_NE(what(e).find("; \"none\" - "), std::string::npos) << what(e);
}

TEST(scene_file, BareNumbersAreSI) {
    const Scene s = wearsim::parse_scene(with_line("hardness", "hardness = 1.7e9"));
    EXPECT_EQ(s.surface.hardness, 1.7e9);
    const Scene t = wearsim::parse_scene(with_line("angle", "angle = 0.5"));
    EXPECT_EQ(t.impact.angle, 0.5);
    const Scene u = wearsim::parse_scene(with_line("speed", "speed = 35"));  // TOML integer
    EXPECT_EQ(u.impact.speed, 35.0);
}

TEST(scene_file, BareAngleInDegreesGetsAHint) {
    const auto e = parse_error(with_line("angle", "angle = 45"));
    EXPECT_EQ(e.key(), "impact.angle");
    EXPECT_EQ(e.value(), "45");
    EXPECT_NE(what(e).find("did you mean \"45 deg\"?"), std::string::npos) << what(e);
    const auto f = parse_error(with_line("angle", "angle = \"45\""));  // a string: missing unit
    EXPECT_NE(what(f).find("the unit is missing"), std::string::npos) << what(f);
    EXPECT_NE(what(f).find("did you mean \"45 deg\"?"), std::string::npos) << what(f);
}

TEST(scene_file, MissingUnit) {
    const auto e = parse_error(with_line("hardness", "hardness = \"1.7\""));
    EXPECT_EQ(e.key(), "surface.hardness");
    EXPECT_EQ(e.value(), "\"1.7\"");
    EXPECT_NE(what(e).find("the unit is missing"), std::string::npos) << what(e);
}

TEST(scene_file, WrongUnit) {
    const auto e = parse_error(with_line("speed", "speed = \"35 mm\""));
    EXPECT_EQ(e.key(), "impact.speed");
    EXPECT_NE(what(e).find("\"mm\" is a unit of length"), std::string::npos) << what(e);
    const auto f = parse_error(with_line("density", "density = \"2.5 g/cm^2\""));
    EXPECT_EQ(f.key(), "projectile.density");
    EXPECT_NE(what(f).find("kg/m^3, g/cm^3"), std::string::npos) << what(f);
}

TEST(scene_file, WrongTomlType) {
    auto e = parse_error(with_line("hardness", "hardness = true"));
    EXPECT_EQ(e.key(), "surface.hardness");
    EXPECT_EQ(e.value(), "true");
    e = parse_error(with_line("rows", "rows = 21.0"));
    EXPECT_EQ(e.key(), "surface.rows");
    EXPECT_EQ(e.value(), "21.0");
    EXPECT_NE(what(e).find("an integer"), std::string::npos) << what(e);
    e = parse_error(with_line("columns", "columns = \"21\""));
    EXPECT_EQ(e.key(), "surface.columns");
    e = parse_error(kBase + "history_every = 5000000000\n");
    EXPECT_EQ(e.key(), "run.history_every");
    EXPECT_NE(what(e).find("an integer from"), std::string::npos) << what(e);
    e = parse_error(with_line("angle", "angle = \"45 deg\"\naim = [\"1 mm\"]"));
    EXPECT_EQ(e.key(), "impact.aim");
    EXPECT_EQ(e.value(), "[\"1 mm\"]");
    e = parse_error(with_line("angle", "angle = \"45 deg\"\naim = [\"1 mm\", \"2 GPa\"]"));
    EXPECT_EQ(e.key(), "impact.aim");
    EXPECT_EQ(e.value(), "\"2 GPa\"");
}

TEST(scene_file, MisspelledKeyGetsASuggestion) {
    auto e = parse_error(with_line("hardness", "hardnes = \"1.7 GPa\""));
    EXPECT_EQ(e.key(), "surface.hardnes");
    EXPECT_EQ(what(e), "surface.hardnes: expected a known scene key (did you mean \"surface.hardness\"?)");
    e = parse_error(with_line("friction", "Friction = 0.5"));
    EXPECT_EQ(e.key(), "surface.Friction");
    EXPECT_NE(what(e).find("did you mean \"surface.friction\"?"), std::string::npos) << what(e);
    e = parse_error(with_line("friction", "friction = 0.5\nspin = [0, 0, 0]"));  // wrong table
    EXPECT_EQ(e.key(), "surface.spin");
    EXPECT_NE(what(e).find("did you mean \"projectile.spin\"?"), std::string::npos) << what(e);
    e = parse_error(with_line("friction", "friction = 0.5\nsphere = \"1 mm\""));
    EXPECT_NE(what(e).find("did you mean \"surface.sphere_radius\"?"), std::string::npos) << what(e);
    e = parse_error("dt = \"10 ns\"\n" + kBase);  // outside its table
    EXPECT_EQ(e.key(), "dt");
    EXPECT_NE(what(e).find("did you mean \"run.dt\"?"), std::string::npos) << what(e);
}

TEST(scene_file, UnknownKeyListsTheKnownOnes) {
    const auto e = parse_error(with_line("friction", "friction = 0.5\ncolour = \"red\""));
    EXPECT_EQ(e.key(), "surface.colour");
    EXPECT_EQ(what(e),
              "surface.colour: expected a known scene key (keys of [surface]: sphere_radius, "
              "spacing, spacing_ratio, rows, columns, hardness, youngs_modulus, poisson_ratio, friction, "
              "shear_hardness_ratio, elasticity, shape, radius, mesh, mesh_scale, mesh_sites, height_map, height_map_scale, density)");
}

// A quoted key with a dot is one name, not a key of a table: "did you mean" the same text would
// not help.
TEST(scene_file, QuotedDottedKeyIsOneName) {
    const auto e = parse_error("\"surface.friction\" = 0.5\n" + with_line("friction", ""));
    EXPECT_EQ(what(e), "surface.friction: expected a known scene key (in quotes, \"surface.friction\" "
                       "is one name with a dot in it, not a key of a table: leave out the quotes)");
}

TEST(scene_file, UnknownTable) {
    auto e = parse_error(with_line("[surface]", "[surfce]"));
    EXPECT_EQ(e.key(), "surfce");
    EXPECT_NE(what(e).find("did you mean \"surface\"?"), std::string::npos) << what(e);
    e = parse_error(kBase + "[plot]\ndir = \"x\"\n");
    EXPECT_EQ(e.key(), "plot");
    EXPECT_NE(what(e).find("the tables are [surface], [projectile], [impact], [run], [indentation], [scratch], [stream], [contact], [wear], [output]"),
              std::string::npos)
        << what(e);
    e = parse_error("surface = 3\n");
    EXPECT_EQ(e.key(), "surface");
    EXPECT_NE(what(e).find("a table [surface]"), std::string::npos) << what(e);
}

TEST(scene_file, EveryRequiredKeyIsRequired) {
    const std::vector<std::string> required = {
        "surface.sphere_radius", "surface.spacing",
        "surface.hardness", "surface.youngs_modulus", "surface.poisson_ratio", "surface.friction",
        "surface.shear_hardness_ratio", "projectile.radius", "projectile.density",
        "impact.speed", "impact.angle", "run.dt"};
    for (const std::string& key : required) {
        const std::string name = key.substr(key.find('.') + 1);
        const auto e = parse_error(with_line(name + " =", ""));
        EXPECT_EQ(e.key(), key);
        EXPECT_EQ(e.value(), "");
        EXPECT_NE(what(e).find(": expected a value (required key is missing)"), std::string::npos)
            << what(e);
    }
    const auto e = parse_error(with_line("hardness", ""));
    EXPECT_NE(what(e).find("a pressure with a unit such as \"1.7 GPa\""), std::string::npos) << what(e);
}

TEST(scene_file, TomlSyntaxErrorHasFileLineColumn) {
    const auto e = parse_error(with_line("rows", "rows = = 21"));
    EXPECT_EQ(e.key().rfind("test.toml:5:", 0), 0u) << e.key();
    EXPECT_NE(what(e).find("expected valid TOML ("), std::string::npos) << what(e);
    const auto f = parse_error(kBase + "[surface]\n");  // table defined twice
    EXPECT_EQ(f.key().rfind("test.toml:", 0), 0u) << f.key();
}

TEST(scene_file, ValuesAreValidated) {
    auto e = parse_error(with_line("shear_hardness_ratio", "shear_hardness_ratio = 1.5"));
    EXPECT_EQ(e.key(), "surface.shear_hardness_ratio");
    e = parse_error(with_line("hardness", "hardness = nan"));
    EXPECT_EQ(e.key(), "surface.hardness");
    EXPECT_EQ(what(e), "surface.hardness = nan Pa: expected a finite value");
    e = parse_error(with_line("dt", "dt = \"0 ns\""));
    EXPECT_EQ(what(e), "run.dt = 0 s: expected a value > 0");
    e = parse_error(with_line("sphere_radius", "sphere_radius = \"-1 mm\""));
    EXPECT_EQ(what(e), "surface.sphere_radius = -0.001 m: expected a value > 0");
}

TEST(scene_file, LoadsThePaperScenes) {
    const std::string dir = WEARSIM_SOURCE_DIR "/scenes/";
    const Scene a = wearsim::load_scene(dir + "paper_fig4_normal.toml");
    const Scene b = wearsim::test::fig4_normal();
    const Scene c = wearsim::load_scene(dir + "paper_fig5_oblique.toml");
    const Scene d = wearsim::test::fig5_oblique();
    for (const auto& [file, code] : {std::pair{&a, &b}, std::pair{&c, &d}}) {
        EXPECT_DOUBLE_EQ(file->surface.sphere_radius, code->surface.sphere_radius);
        EXPECT_DOUBLE_EQ(file->surface.spacing, code->surface.spacing);
        EXPECT_EQ(file->surface.rows, 179);
        EXPECT_EQ(file->surface.columns, 28);
        EXPECT_DOUBLE_EQ(file->surface.hardness, code->surface.hardness);
        EXPECT_DOUBLE_EQ(file->surface.youngs_modulus, code->surface.youngs_modulus);
        EXPECT_DOUBLE_EQ(file->surface.poisson_ratio, code->surface.poisson_ratio);
        EXPECT_DOUBLE_EQ(file->surface.friction, code->surface.friction);
        EXPECT_DOUBLE_EQ(file->surface.shear_hardness_ratio, code->surface.shear_hardness_ratio);
        EXPECT_DOUBLE_EQ(file->projectile.radius, code->projectile.radius);
        EXPECT_DOUBLE_EQ(file->projectile.density, code->projectile.density);
        EXPECT_FALSE(file->projectile.youngs_modulus.has_value());
        EXPECT_FALSE(file->projectile.poisson_ratio.has_value());
        EXPECT_FALSE(file->projectile.rigid);
        EXPECT_DOUBLE_EQ(file->impact.speed, code->impact.speed);
        EXPECT_DOUBLE_EQ(file->impact.angle, code->impact.angle);
        EXPECT_EQ(file->impact.aim, code->impact.aim);
        EXPECT_EQ(file->run.dt, code->run.dt);
    }
    EXPECT_EQ(a.impact.angle, 1.5707963267948966);
}

TEST(scene_file, UnreadableFile) {
    auto e = error_of([] { wearsim::load_scene("/nonexistent/dir/scene.toml"); });
    EXPECT_EQ(e.key(), "/nonexistent/dir/scene.toml");
    EXPECT_EQ(what(e), "/nonexistent/dir/scene.toml: expected a readable scene file (no such file)");
    e = error_of([] { wearsim::load_scene(WEARSIM_SOURCE_DIR); });
    EXPECT_NE(what(e).find("it is a directory"), std::string::npos) << what(e);
}

// ---- overrides -----------------------------------------------------------------------------

TEST(scene_overrides, ParseOverride) {
    const Override o = wearsim::parse_override(" surface.hardness = 3 GPa ");
    EXPECT_EQ(o.key, "surface.hardness");
    EXPECT_EQ(o.value, "3 GPa");
    const Override p = wearsim::parse_override("impact.aim=[\"1 mm\", \"0 mm\"]");
    EXPECT_EQ(p.key, "impact.aim");
    EXPECT_EQ(p.value, "[\"1 mm\", \"0 mm\"]");
    auto e = error_of([] { wearsim::parse_override("surface.hardness"); });
    EXPECT_EQ(e.key(), "--set");
    EXPECT_EQ(e.value(), "surface.hardness");
    e = error_of([] { wearsim::parse_override("=3"); });
    EXPECT_EQ(e.key(), "--set");
}

Scene with_overrides(const std::vector<Override>& overrides) {
    return with_overrides_of(kBase, overrides);
}

TEST(scene_overrides, ValuesAsTomlOrText) {
    EXPECT_EQ(with_overrides({{"surface.friction", "0.4"}}).surface.friction, 0.4);
    EXPECT_EQ(with_overrides({{"surface.hardness", "\"3 GPa\""}}).surface.hardness, 3e9);
    EXPECT_EQ(with_overrides({{"surface.hardness", "3 GPa"}}).surface.hardness, 3e9);
    EXPECT_EQ(with_overrides({{"surface.hardness", "3GPa"}}).surface.hardness, 3e9);
    EXPECT_EQ(with_overrides({{"surface.hardness", "3e9"}}).surface.hardness, 3e9);
    EXPECT_EQ(with_overrides({{"surface.rows", "31"}}).surface.rows, 31);
    EXPECT_FALSE(with_overrides({{"run.dt", "auto"}}).run.dt.has_value());
    EXPECT_TRUE(with_overrides({{"projectile.youngs_modulus", "rigid"}}).projectile.rigid);
    const Scene s = with_overrides({{"impact.aim", "[\"1 mm\", \"0 mm\"]"}});
    EXPECT_EQ(s.impact.aim[0], 1e-3);
    EXPECT_EQ(s.impact.aim[1], 0.0);
    // The last override of a key wins.
    EXPECT_EQ(with_overrides({{"impact.speed", "1"}, {"impact.speed", "2"}}).impact.speed, 2.0);
}

TEST(scene_overrides, SupplyAMissingKeyOrTable) {
    const Scene s = wearsim::parse_scene(with_line("hardness", ""), {{"surface.hardness", "2 GPa"}});
    EXPECT_EQ(s.surface.hardness, 2e9);
    const std::string no_run = kBase.substr(0, kBase.find("[run]"));
    const Scene t = wearsim::parse_scene(no_run, {{"run.dt", "5 ns"}});
    EXPECT_EQ(*t.run.dt, 5e-9);
}

// KEY= (an empty value) removes the key: the scene file's patch becomes the unbounded lattice;
// a required key removed is reported missing, by name; a key the file does not have is no
// error (impact.aim: its default); an unknown key is refused as with a value.
TEST(scene_overrides, EmptyValueRemovesTheKey) {
    const Scene s = with_overrides({{"surface.rows", ""}, {"surface.columns", ""}});
    EXPECT_FALSE(s.surface.rows.has_value());
    EXPECT_FALSE(s.surface.columns.has_value());
    EXPECT_TRUE(s.surface.unbounded());
    std::string no_patch = with_line("rows", "");
    no_patch.erase(no_patch.find("columns = 21\n"), 13);
    EXPECT_EQ(s, wearsim::parse_scene(no_patch));
    EXPECT_EQ(with_overrides({{"impact.aim", ""}}).impact.aim, (std::array<double, 2>{0, 0}));
    auto e = parse_error(kBase, {{"surface.hardness", ""}});
    EXPECT_EQ(e.key(), "surface.hardness");
    EXPECT_NE(what(e).find("required key is missing"), std::string::npos) << what(e);
    // removed, then given again: the last override wins
    EXPECT_EQ(with_overrides({{"surface.hardness", ""}, {"surface.hardness", "2 GPa"}}).surface.hardness, 2e9);
    e = parse_error(kBase, {{"run.dt", ""}});  // [run] had only dt: the table goes with it
    EXPECT_EQ(e.key(), "run.dt");
    e = parse_error(kBase, {{"surface.colour", ""}});
    EXPECT_EQ(e.key(), "surface.colour");  // an unknown key, even to remove
}

// A bare integer with no exact double (beyond 2^53) is a number like any other: an angle of
// 1111111111111111903 rad is refused by name, not by a crash (fuzz_sweep_spec found it,
// 2026-12-18); a length of that size is the nearest double.
TEST(scene_overrides, HugeIntegersAreNumbers) {
    auto e = parse_error(kBase, {{"impact.angle", "1111111111111111903"}});
    EXPECT_EQ(e.key(), "impact.angle");
    EXPECT_NE(what(e).find("radians"), std::string::npos) << what(e);
    EXPECT_EQ(with_overrides({{"projectile.density", "1111111111111111903"}}).projectile.density,
              1111111111111111903.0);
}

TEST(scene_overrides, ErrorsNameTheKey) {
    auto e = parse_error(kBase, {{"surface.colour", "red"}});
    EXPECT_EQ(e.key(), "surface.colour");
    EXPECT_NE(what(e).find("expected a known scene key"), std::string::npos) << what(e);
    e = parse_error(kBase, {{"surface.hardnes", "3 GPa"}});
    EXPECT_NE(what(e).find("did you mean \"surface.hardness\"?"), std::string::npos) << what(e);
    e = parse_error(kBase, {{"surface.shear_hardness_ratio", "1.5"}});
    EXPECT_EQ(e.key(), "surface.shear_hardness_ratio");
    e = parse_error(kBase, {{"surface.hardness", "3 mm"}});
    EXPECT_EQ(e.key(), "surface.hardness");
    EXPECT_EQ(e.value(), "\"3 mm\"");
    // A table where a key was meant: not "did you mean "surface"?", which is what was given.
    e = parse_error(kBase, {{"surface", "3"}});
    EXPECT_EQ(what(e), "surface: expected a scene key, not a table: surface.NAME (keys of [surface]: "
                       "sphere_radius, spacing, spacing_ratio, rows, columns, hardness, youngs_modulus, "
                       "poisson_ratio, friction, shear_hardness_ratio, elasticity, shape, radius, mesh, "
                       "mesh_scale, mesh_sites, height_map, height_map_scale, density)");
    // Text that is TOML of more than one value stays text: no way to inject other keys.
    e = parse_error(kBase, {{"surface.friction", "0.4\nhardness = 1"}});
    EXPECT_EQ(e.key(), "surface.friction");
}

// ---- validate ------------------------------------------------------------------------------

TEST(scene_validate, DefaultsAndPaperScenesAreValid) {
    EXPECT_NO_THROW(wearsim::validate(Scene{}));
    EXPECT_NO_THROW(wearsim::validate(wearsim::test::fig4_normal()));
    EXPECT_NO_THROW(wearsim::validate(wearsim::test::fig5_oblique()));
}

// Each case: a change to a valid scene, the key it must name, the exact message.
struct BadCase {
    const char* name;
    std::function<void(Scene&)> change;
    const char* key;
    const char* message;
};

TEST(scene_validate, EveryRule) {
    const std::vector<BadCase> cases = {
        {"r_s zero", [](Scene& s) { s.surface.sphere_radius = 0; }, "surface.sphere_radius",
         "surface.sphere_radius = 0 m: expected a value > 0"},
        {"r_s nan", [](Scene& s) { s.surface.sphere_radius = kNaN; }, "surface.sphere_radius",
         "surface.sphere_radius = nan m: expected a finite value"},
        {"d negative", [](Scene& s) { s.surface.spacing = -1e-3; }, "surface.spacing",
         "surface.spacing = -0.001 m: expected a value > 0"},
        {"d < 2 r_s", [](Scene& s) { s.surface.spacing = 0.4e-3; }, "surface.spacing",
         "surface.spacing = 0.0004 m: expected a spacing >= 2 * surface.sphere_radius = 0.0005 m "
         "(closer spheres would overlap)"},
        {"rows 2", [](Scene& s) { s.surface.rows = 2; }, "surface.rows",
         "surface.rows = 2: expected an integer >= 3"},
        {"columns 0", [](Scene& s) { s.surface.columns = 0; }, "surface.columns",
         "surface.columns = 0: expected an integer >= 3"},
        {"too many spheres", [](Scene& s) { s.surface.rows = 100000, s.surface.columns = 100000; },
         "surface.columns",
         "surface.columns = 100000: expected rows * columns <= 2147483647 (surface.rows = 100000)"},
        {"H zero", [](Scene& s) { s.surface.hardness = 0; }, "surface.hardness",
         "surface.hardness = 0 Pa: expected a value > 0"},
        {"H inf", [](Scene& s) { s.surface.hardness = kInf; }, "surface.hardness",
         "surface.hardness = inf Pa: expected a finite value"},
        {"E negative", [](Scene& s) { s.surface.youngs_modulus = -2e11; }, "surface.youngs_modulus",
         "surface.youngs_modulus = -2e+11 Pa: expected a value > 0"},
        {"nu 0.5", [](Scene& s) { s.surface.poisson_ratio = 0.5; }, "surface.poisson_ratio",
         "surface.poisson_ratio = 0.5: expected a Poisson ratio in (-1, 0.5)"},
        {"nu -1", [](Scene& s) { s.surface.poisson_ratio = -1; }, "surface.poisson_ratio",
         "surface.poisson_ratio = -1: expected a Poisson ratio in (-1, 0.5)"},
        {"mu negative", [](Scene& s) { s.surface.friction = -0.1; }, "surface.friction",
         "surface.friction = -0.1: expected a value >= 0"},
        {"mu nan", [](Scene& s) { s.surface.friction = kNaN; }, "surface.friction",
         "surface.friction = nan: expected a finite value"},
        {"mu_a 0", [](Scene& s) { s.surface.shear_hardness_ratio = 0; }, "surface.shear_hardness_ratio",
         "surface.shear_hardness_ratio = 0: expected a value in (0, 1) (mu_a = H_l / H: the lateral "
         "flow stress is positive and below the hardness)"},
        {"mu_a 1", [](Scene& s) { s.surface.shear_hardness_ratio = 1; }, "surface.shear_hardness_ratio",
         "surface.shear_hardness_ratio = 1: expected a value in (0, 1) (mu_a = H_l / H: the lateral "
         "flow stress is positive and below the hardness)"},
        {"mu_a 1.5", [](Scene& s) { s.surface.shear_hardness_ratio = 1.5; }, "surface.shear_hardness_ratio",
         "surface.shear_hardness_ratio = 1.5: expected a value in (0, 1) (mu_a = H_l / H: the "
         "lateral flow stress is positive and below the hardness)"},
        {"mu_a nan", [](Scene& s) { s.surface.shear_hardness_ratio = kNaN; }, "surface.shear_hardness_ratio",
         "surface.shear_hardness_ratio = nan: expected a finite value"},
        {"R_p zero", [](Scene& s) { s.projectile.radius = 0; }, "projectile.radius",
         "projectile.radius = 0 m: expected a value > 0"},
        {"rho negative", [](Scene& s) { s.projectile.density = -1; }, "projectile.density",
         "projectile.density = -1 kg/m^3: expected a value > 0"},
        {"E_p zero", [](Scene& s) { s.projectile.youngs_modulus = 0.0; }, "projectile.youngs_modulus",
         "projectile.youngs_modulus = 0 Pa: expected a value > 0"},
        {"E_p inf", [](Scene& s) { s.projectile.youngs_modulus = kInf; }, "projectile.youngs_modulus",
         "projectile.youngs_modulus = inf Pa: expected a finite value"},
        {"rigid with E_p", [](Scene& s) { s.projectile.rigid = true, s.projectile.youngs_modulus = 1e11; },
         "projectile.youngs_modulus",
         "projectile.youngs_modulus = 1e+11 Pa: expected no Young's modulus for a rigid "
         "projectile (rigid means E_p = infinity)"},
        {"nu_p 0.6", [](Scene& s) { s.projectile.poisson_ratio = 0.6; }, "projectile.poisson_ratio",
         "projectile.poisson_ratio = 0.6: expected a Poisson ratio in (-1, 0.5)"},
        {"V zero", [](Scene& s) { s.impact.speed = 0; }, "impact.speed",
         "impact.speed = 0 m/s: expected a value > 0"},
        {"V nan", [](Scene& s) { s.impact.speed = kNaN; }, "impact.speed",
         "impact.speed = nan m/s: expected a finite value"},
        {"theta zero", [](Scene& s) { s.impact.angle = 0; }, "impact.angle",
         "impact.angle = 0 deg: expected an angle in (0, 90] deg from the surface plane (90 deg is "
         "normal impact)"},
        {"theta 100 deg", [](Scene& s) { s.impact.angle = 100 * kPi / 180; }, "impact.angle",
         "impact.angle = 100 deg: expected an angle in (0, 90] deg from the surface plane (90 deg "
         "is normal impact)"},
        {"theta nan", [](Scene& s) { s.impact.angle = kNaN; }, "impact.angle",
         "impact.angle = nan deg: expected a finite value"},
        {"aim inf", [](Scene& s) { s.impact.aim = {0.0, kInf}; }, "impact.aim",
         "impact.aim = [0 m, inf m]: expected finite coordinates"},
        {"dt zero", [](Scene& s) { s.run.dt = 0.0; }, "run.dt", "run.dt = 0 s: expected a value > 0"},
        {"dt negative", [](Scene& s) { s.run.dt = -1e-9; }, "run.dt",
         "run.dt = -1e-09 s: expected a value > 0"},
        {"dt nan", [](Scene& s) { s.run.dt = kNaN; }, "run.dt", "run.dt = nan s: expected a finite value"},
        {"gap negative", [](Scene& s) { s.run.start_gap = -1e-6; }, "run.start_gap",
         "run.start_gap = -1e-06 m: expected a value >= 0"},
        {"max_steps 0", [](Scene& s) { s.run.max_steps = 0; }, "run.max_steps",
         "run.max_steps = 0: expected an integer >= 1"},
        {"history_every 0", [](Scene& s) { s.run.history_every = 0; }, "run.history_every",
         "run.history_every = 0: expected an integer >= 1"},
    };
    for (const BadCase& c : cases) {
        Scene s = wearsim::test::fig5_oblique();
        c.change(s);
        const auto e = validate_error(s);
        EXPECT_EQ(e.key(), c.key) << c.name;
        EXPECT_EQ(what(e), c.message) << c.name;
    }
}

TEST(scene_validate, BoundariesThatAreAccepted) {
    const std::vector<std::function<void(Scene&)>> ok = {
        [](Scene& s) { s.surface.spacing = 2 * s.surface.sphere_radius; },  // touching
        [](Scene& s) { s.surface.rows = 3, s.surface.columns = 3; },
        [](Scene& s) { s.surface.friction = 0; },
        [](Scene& s) { s.surface.shear_hardness_ratio = 0.999; },
        [](Scene& s) { s.surface.poisson_ratio = -0.99; },
        [](Scene& s) { s.impact.angle = 90 * kPi / 180; },
        [](Scene& s) { s.impact.angle = 1e-3; },
        [](Scene& s) { s.projectile.rigid = true; },
        [](Scene& s) { s.run.dt.reset(); },
        [](Scene& s) { s.run.start_gap = 0; },
        [](Scene& s) { s.run.max_steps = 1, s.run.history_every = 1; },
    };
    for (std::size_t k = 0; k < ok.size(); ++k) {
        Scene s = wearsim::test::fig5_oblique();
        ok[k](s);
        EXPECT_NO_THROW(wearsim::validate(s)) << "case " << k;
    }
}

TEST(scene_validate, ReportsTheFirstBadKey) {
    Scene s;
    s.run.dt = -1.0;
    s.surface.hardness = -1.0;
    s.impact.speed = 0.0;
    EXPECT_EQ(validate_error(s).key(), "surface.hardness");
}

// ---- result files --------------------------------------------------------------------------

std::string read_file(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

TEST(scene_output, SummaryJsonKeysAndRoundTrip) {
    const Scene scene = wearsim::test::fig5_oblique();
    wearsim::ImpactResult r;
    r.wear_volume = 0.1 + 0.2;  // 0.30000000000000004: needs 17 digits
    r.steps = 12345;
    r.dt = 1e-8;
    const std::string j = wearsim::summary_json(scene, r);
    for (const char* key :
         {"wearsim_version", "wear_volume", "wear_volume_normal", "wear_volume_scratch", "cor",
          "rebound_angle_deg", "deviation_angle_deg", "max_depth", "crater_depth", "contact_time",
          "steps", "dt", "max_contacts", "max_flowing_vertical", "max_flowing_lateral",
          "max_normal_force", "rebound_velocity", "rebound_angular_velocity", "energy_initial",
          "energy_final", "energy_balance_error", "energy_balance_error_max", "wall_time",
          "scene", "sphere_radius", "shear_hardness_ratio", "history_every", "tangential",
          "flow_rule"})
        EXPECT_NE(j.find("\"" + std::string(key) + "\":"), std::string::npos) << key;
    EXPECT_NE(j.find("\"wear_volume\": 0.30000000000000004"), std::string::npos) << j;
    EXPECT_NE(j.find("\"steps\": 12345"), std::string::npos) << j;
    EXPECT_NE(j.find("\"hardness\": 6600000000.0"), std::string::npos) << j;
    EXPECT_NE(j.find("\"angle\": 0.7853981633974483"), std::string::npos) << j;
    EXPECT_NE(j.find("\"dt\": 1e-08"), std::string::npos) << j;
    EXPECT_NE(j.find("\"youngs_modulus\": 200000000000.0"), std::string::npos) << j;

    Scene rigid = scene;
    rigid.projectile.rigid = true;
    EXPECT_NE(wearsim::summary_json(rigid, r).find("\"youngs_modulus\": \"rigid\""),
              std::string::npos);
}

TEST(scene_output, SurfaceAndHistoryCsv) {
    // A fresh directory: several build trees may run this test at the same time.
    const auto dir = wearsim_test::temp_path("scene_output");
    std::filesystem::create_directories(dir);
    wearsim::SurfaceSnapshot snap;
    snap.x = {0.0, 0.1};
    snap.y = {0.0, 0.2};
    snap.z = {-1e-6, 0.0};
    snap.z0 = {0.0, 0.0};
    wearsim::write_surface_csv(dir / "surface.csv", snap);
    EXPECT_EQ(read_file(dir / "surface.csv"),
              "index,x,y,z,z0,depth\n"
              "0,0,0,-9.9999999999999995e-07,0,9.9999999999999995e-07\n"
              "1,0.10000000000000001,0.20000000000000001,0,0,0\n");

    {
        wearsim::HistoryCsvWriter w(dir / "history.csv");
        wearsim::HistorySample s;
        s.step = 3;
        s.time = 3e-8;
        s.position = {1, 2, 3};
        s.contacts = 4;
        s.energy.kinetic_translational = 0.5;
        s.energy.wear = 0.25;
        w.on_sample(s);
    }
    const std::string h = read_file(dir / "history.csv");
    const std::string header = h.substr(0, h.find('\n'));
    const std::string row = h.substr(h.find('\n') + 1);
    EXPECT_EQ(header.rfind("step,time,x,y,z,vx,vy,vz,wx,wy,wz,fx,fy,fz,qw,qx,qy,qz,contacts,", 0), 0u)
        << header;
    EXPECT_NE(header.find("wear_volume,kinetic_translational"), std::string::npos) << header;
    EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ','));
    // (the orientation of a sample that does not set it: the identity, 1,0,0,0)
    EXPECT_EQ(row, "3,2.9999999999999997e-08,1,2,3,0,0,0,0,0,0,0,0,0,1,0,0,0,4,0,0,0,0.5,0,0,0,0,0.25,0,0,0,0.75\n");
    std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

// The keys of a TOML text's tables, dotted.
std::vector<std::string> keys_of(const std::string& toml_text) {
    std::vector<std::string> keys;
    std::string table;
    std::istringstream in(toml_text);
    for (std::string line; std::getline(in, line);) {
        if (line.size() > 2 && line.front() == '[') {
            table = line.substr(1, line.find(']') - 1);
        } else if (const auto eq = line.find(" = "); eq != std::string::npos) {
            keys.push_back(table + "." + line.substr(0, eq));
        }
    }
    return keys;
}

void expect_round_trip(const Scene& s) {
    const std::string text = wearsim::scene_to_toml(s);
    const Scene back = wearsim::parse_scene(text, {}, "echo");
    EXPECT_TRUE(back == s) << text;
    EXPECT_EQ(wearsim::scene_to_toml(back), text);
}

// Every optional key at a value other than its default.
const std::string kEveryImpactKey = kBase + R"(
[contact]
normal = "hertz"
tangential = "none"
[wear]
flow_rule = "return_map"
)";

}  // namespace

// The echo is generated from the key registry that parses scene files: every key the scene
// sets is in it, with its value in SI or its word, and it loads back to the same Scene.
TEST(scene_echo, EveryKeyIsEchoedAndLoadsBackToTheSameScene) {
    Scene s = wearsim::parse_scene(kEveryImpactKey, {{"projectile.youngs_modulus", "rigid"},
                                                     {"impact.aim", "[\"0.1 mm\", \"-0.2 mm\"]"},
                                                     {"run.dt", "auto"},
                                                     {"run.start_gap", "\"5 um\""},
                                                     {"run.max_steps", "123456"},
                                                     {"run.history_every", "7"},
                                                     {"run.tolerance", "0.02"},
                                                     {"run.step_loop", "reference"},
                                                     {"run.rotation", "always"},
                                                     {"run.energy_balance", "false"},
                                                     {"projectile.shape", "dimer"},
                                                     {"projectile.orientation", "{axis = [0, 1, 0], angle = \"30 deg\"}"},
                                                     {"projectile.spin", "[0, 500, 0]"},
                                                     {"projectile.mass", "\"1.2 g\""},
                                                     {"projectile.principal_moments", "[\"30 g mm^2\", \"100 g mm^2\", \"100 g mm^2\"]"},
                                                     {"projectile.principal_axes", "[[0, 1, 0], [0, 0, 1], [1, 0, 0]]"}});
    expect_round_trip(s);
    EXPECT_EQ(s.projectile.mass, 1.2e-3);  // "1.2 g", exactly (1.2 / 1e3)
    EXPECT_EQ((*s.projectile.principal_moments)[1], 100 / 1e9);
    const std::vector<std::string> echoed = keys_of(wearsim::scene_to_toml(s));
    for (const std::string& key : wearsim::scene_keys()) {
        const bool scratch_key = key.starts_with("indentation.") || key.starts_with("scratch.") ||
                                 key.starts_with("stream.");  // (the other protocols' tables)
        const bool unset = key == "projectile.poisson_ratio" ||  // the surface's (rigid particle)
                           key == "surface.spacing_ratio" ||  // only with sphere_radius = "auto"
                           // echoed only when not the default (the paper's model: no build-up)
                           key == "wear.build_up" || key == "wear.removal" ||
                           key == "wear.critical_strain" || key == "wear.removal_reference" ||
                           key == "surface.density" ||  // only with stream.erosion_laws
                           // the flat (default) is not echoed, and has no radius
                           key == "surface.shape" || key == "surface.radius" ||
                           // a mesh target's keys, echoed only on a mesh
                           key == "surface.mesh" || key == "surface.mesh_scale" ||
                           key == "surface.mesh_sites" ||
                           // a height map's keys, echoed only on a height map
                           key == "surface.height_map" || key == "surface.height_map_scale";
        EXPECT_EQ(std::find(echoed.begin(), echoed.end(), key) != echoed.end(),
                  !scratch_key && !unset)
            << key;
    }
    EXPECT_NE(wearsim::scene_to_toml(s).find("dt = \"auto\""), std::string::npos);
    EXPECT_NE(wearsim::scene_to_toml(s).find("youngs_modulus = \"rigid\""), std::string::npos);

    // build-up and removal, echoed when set (a sphere: clumps refuse build-up)
    {
        const Scene b = wearsim::parse_scene(kBase, {{"wear.build_up", "\"pile_up\""},
                                                     {"wear.removal", "\"critical_strain\""},
                                                     {"wear.critical_strain", "0.35"},
                                                     {"wear.removal_reference", "\"mean_surface\""}});
        EXPECT_EQ(b.model.removal_reference, wearsim::RemovalReference::mean_surface);
        expect_round_trip(b);
        const std::vector<std::string> keys = keys_of(wearsim::scene_to_toml(b));
        for (const char* key : {"wear.build_up", "wear.removal", "wear.critical_strain",
                                "wear.removal_reference"})
            EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key;
    }
    // a curved target, echoed with its radius
    {
        const Scene c = wearsim::parse_scene(kBase, {{"surface.rows", ""},
                                                     {"surface.columns", ""},
                                                     {"surface.shape", "\"cylinder\""},
                                                     {"surface.radius", "\"20 mm\""}});
        EXPECT_EQ(c.surface.shape, wearsim::SurfaceShape::cylinder);
        EXPECT_EQ(c.surface.radius, 20e-3);
        expect_round_trip(c);
        const std::vector<std::string> keys = keys_of(wearsim::scene_to_toml(c));
        for (const char* key : {"surface.shape", "surface.radius"})
            EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key;
    }
    // a mesh target, echoed with its file (absolute), unit and sites
    {
        const std::filesystem::path stl = wearsim_test::temp_path("echo.stl");
        std::ofstream(stl) << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                              "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
        const Scene m = wearsim::parse_scene(kBase, {{"surface.rows", ""},
                                                     {"surface.columns", ""},
                                                     {"surface.shape", "\"mesh\""},
                                                     {"surface.mesh", "\"" + stl.string() + "\""},
                                                     {"surface.mesh_scale", "\"1 mm\""},
                                                     {"surface.mesh_sites", "\"vertices\""}});
        EXPECT_EQ(m.surface.shape, wearsim::SurfaceShape::mesh);
        EXPECT_EQ(m.surface.mesh, stl.string());
        EXPECT_EQ(m.surface.mesh_scale, 1e-3);
        expect_round_trip(m);
        const std::vector<std::string> keys = keys_of(wearsim::scene_to_toml(m));
        for (const char* key : {"surface.shape", "surface.mesh", "surface.mesh_scale", "surface.mesh_sites"})
            EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key;
        std::filesystem::remove(stl);
    }
    // a height map, echoed with its file (absolute) and unit
    {
        const std::filesystem::path csv = wearsim_test::temp_path("echo_map.csv");
        std::ofstream(csv) << "x,y,z\n-20,-20,0\n20,-20,0\n-20,20,0\n20,20,0\n";
        const Scene h = wearsim::parse_scene(kBase, {{"surface.rows", ""},
                                                     {"surface.columns", ""},
                                                     {"surface.shape", "\"height_map\""},
                                                     {"surface.height_map", "\"" + csv.string() + "\""},
                                                     {"surface.height_map_scale", "\"1 mm\""}});
        EXPECT_EQ(h.surface.shape, wearsim::SurfaceShape::height_map);
        EXPECT_EQ(h.surface.height_map, csv.string());
        EXPECT_EQ(h.surface.height_map_scale, 1e-3);
        expect_round_trip(h);
        const std::vector<std::string> keys = keys_of(wearsim::scene_to_toml(h));
        for (const char* key : {"surface.shape", "surface.height_map", "surface.height_map_scale"})
            EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key;
        std::filesystem::remove(csv);
    }
    // an explicit particle material, an explicit dt
    expect_round_trip(wearsim::parse_scene(kBase, {{"projectile.youngs_modulus", "\"70 GPa\""},
                                                   {"projectile.poisson_ratio", "0.22"}}));
    // the shipped scenes, impact and scratch
    for (const char* name : {"paper_fig4_normal.toml", "paper_fig5_oblique.toml",
                             "paper_fig10_scratch.toml", "paper_fig3_shear_hardness.toml",
                             "fig5_oblique_auto.toml"}) {
        SCOPED_TRACE(name);
        expect_round_trip(
            wearsim::load_scene(std::filesystem::path(WEARSIM_SOURCE_DIR) / "scenes" / name));
    }
}

TEST(scene_echo, ScratchScenesEchoTheirTablesAndNoImpact) {
    std::string text = kBase;
    text = text.substr(0, text.find("[impact]")) + R"(
[run]
dt = "1 us"
[indentation]
speed = "2 mm/s"
max_load = "6 kN"
dt = "0.5 us"
start_gap = "2 um"
aim = ["0.1 mm", "0 mm"]
record_every = 10
[scratch]
loads = ["2 kN", "5 kN"]
speed = "0.1 m/s"
duration = "60 ms"  # 6 mm at 0.1 m/s: past the fit window
fit_window = ["1 mm", "5 mm"]
record_every = 20
)";
    const Scene scratch = wearsim::parse_scene(text);
    ASSERT_EQ(scratch.kind(), wearsim::SceneKind::scratch);
    expect_round_trip(scratch);
    const std::vector<std::string> echoed = keys_of(wearsim::scene_to_toml(scratch));
    for (const std::string& key : wearsim::scene_keys()) {
        const bool expected = !key.starts_with("impact.") && !key.starts_with("stream.") &&
                              key != "scratch.distance" &&
                              key != "projectile.youngs_modulus" &&
                              key != "projectile.poisson_ratio" &&
                              key != "surface.spacing_ratio" &&
                              key != "wear.build_up" && key != "wear.removal" &&
                              key != "wear.critical_strain" &&
                              key != "wear.removal_reference" &&
                              key != "surface.density" &&  // (only with stream.erosion_laws)
                              key != "surface.shape" && key != "surface.radius" &&  // (the flat)
                              key != "surface.mesh" && key != "surface.mesh_scale" &&
                              key != "surface.mesh_sites" && key != "surface.height_map" &&
                              key != "surface.height_map_scale" &&
                              // a sphere's clump keys keep their defaults, which are not echoed
                              key != "projectile.shape" && key != "projectile.orientation" &&
                              key != "projectile.spin" && key != "projectile.mass" &&
                              key != "projectile.principal_moments" &&
                              key != "projectile.principal_axes";
        EXPECT_EQ(std::find(echoed.begin(), echoed.end(), key) != echoed.end(), expected) << key;
    }
}

// Doubles of every magnitude read back exactly (the echo writes the shortest round-trip form).
TEST(scene_echo, RandomValuesRoundTripExactly) {
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Scene base = wearsim::parse_scene(kBase);
    for (int k = 0; k < 300; ++k) {
        Scene s = base;
        s.surface.hardness = std::pow(10.0, 7.0 + 4.0 * u(rng));
        s.surface.youngs_modulus = std::pow(10.0, 9.0 + 4.0 * u(rng));
        s.surface.poisson_ratio = 0.49 * u(rng);
        s.surface.friction = u(rng);
        s.surface.shear_hardness_ratio = 0.01 + 0.98 * u(rng);
        s.surface.sphere_radius = 1e-6 + 1e-3 * u(rng);
        s.surface.spacing = s.surface.sphere_radius * (2.0 + 2.0 * u(rng));
        s.projectile.radius = 1e-4 + 1e-2 * u(rng);
        s.projectile.density = 500.0 + 2e4 * u(rng);
        s.impact.speed = 0.1 + 1000.0 * u(rng);
        s.impact.angle = 0.01 + 1.56 * u(rng);
        s.run.dt = std::pow(10.0, -10.0 + 3.0 * u(rng));
        wearsim::validate(s);
        expect_round_trip(s);
    }
}

// Scene::kind() of every kind of scene, from its tables: the scene files of scenes/ and
// tests/cli/, a scene built in code, and each with overrides that make it another kind.
TEST(scene_kind, EachSceneFileHasItsKind) {
    using wearsim::SceneKind;
    const std::string dir = WEARSIM_SOURCE_DIR "/";
    const std::pair<const char*, SceneKind> files[] = {
        {"scenes/paper_fig4_normal.toml", SceneKind::impact},
        {"scenes/paper_fig5_oblique.toml", SceneKind::impact},
        {"scenes/fig5_oblique_auto.toml", SceneKind::impact},
        {"scenes/paper_fig10_scratch.toml", SceneKind::scratch},
        {"scenes/paper_fig3_shear_hardness.toml", SceneKind::scratch},
        {"scenes/stream_fig5.toml", SceneKind::stream},
        {"tests/cli/tiny_valid.toml", SceneKind::impact},
        {"tests/cli/tiny_scratch.toml", SceneKind::scratch},
        {"tests/cli/tiny_stream.toml", SceneKind::stream}};
    for (const auto& [file, kind] : files) {
        const Scene s = wearsim::load_scene(dir + file);
        EXPECT_EQ(s.kind(), kind) << file;
        EXPECT_EQ(wearsim::parse_scene(wearsim::scene_to_toml(s)).kind(), kind) << file;  // echo
    }
    EXPECT_EQ(Scene{}.kind(), SceneKind::impact);  // the paper's defaults: one impact
    // the other projectiles and surfaces of an impact are impacts
    EXPECT_EQ(wearsim::load_scene(dir + "tests/cli/tiny_valid.toml", {{"projectile.shape", "dimer"}}).kind(),
              SceneKind::impact);
    EXPECT_EQ(wearsim::load_scene(dir + "tests/cli/tiny_valid.toml",
                                  {{"surface.elasticity", "half_space"}}).kind(),
              SceneKind::impact);
    // a [scratch] table (its loads) makes an impact file a scratch, once its [impact] is removed
    EXPECT_EQ(with_overrides_of(kBase, {{"impact.speed", ""}, {"impact.angle", ""},
                                        {"scratch.loads", "[\"1 kN\"]"},
                                        {"scratch.distance", "\"1 mm\""}}).kind(),
              SceneKind::scratch);
    EXPECT_STREQ(wearsim::scene_kind_name(SceneKind::impact), "impact");
    EXPECT_STREQ(wearsim::scene_kind_name(SceneKind::scratch), "scratch");
    EXPECT_STREQ(wearsim::scene_kind_name(SceneKind::stream), "stream");
}

// A scene built in code holds what a file cannot: validate refuses tables of two kinds, and
// a scratch without its indentation (or an indentation without a scratch).
TEST(scene_kind, ValidateRefusesTheTablesOfTwoKinds) {
    using wearsim::SceneKind;
    const Scene stream = wearsim::load_scene(WEARSIM_SOURCE_DIR "/tests/cli/tiny_stream.toml");
    const Scene scratch = wearsim::load_scene(WEARSIM_SOURCE_DIR "/tests/cli/tiny_scratch.toml");
    ASSERT_NO_THROW(wearsim::validate(stream));
    ASSERT_NO_THROW(wearsim::validate(scratch));
    Scene both = stream;
    both.indentation = scratch.indentation;
    both.scratch = scratch.scratch;
    EXPECT_EQ(both.kind(), SceneKind::stream);  // the stream's tables decide; validate refuses it
    EXPECT_EQ(validate_error(both).key(), "scratch");
    EXPECT_NE(what(validate_error(both)).find("a scene is one kind"), std::string::npos);
    Scene no_indentation = scratch;
    no_indentation.indentation.reset();
    EXPECT_EQ(no_indentation.kind(), SceneKind::scratch);
    EXPECT_EQ(validate_error(no_indentation).key(), "indentation");
    Scene indentation_only = scratch;
    indentation_only.scratch.reset();
    EXPECT_EQ(indentation_only.kind(), SceneKind::impact);  // an indentation is not a kind
    EXPECT_EQ(validate_error(indentation_only).key(), "scratch");
}

// Each protocol's entry point takes its own kind and refuses the others by name.
TEST(scene_kind, EachRunTakesItsOwnKind) {
    using wearsim::SceneKind;
    const Scene impact = wearsim::load_scene(WEARSIM_SOURCE_DIR "/tests/cli/tiny_valid.toml");
    const Scene stream = wearsim::load_scene(WEARSIM_SOURCE_DIR "/tests/cli/tiny_stream.toml");
    const Scene scratch = wearsim::load_scene(WEARSIM_SOURCE_DIR "/tests/cli/tiny_scratch.toml");
    EXPECT_EQ(error_of([&] { wearsim::run_impact(scratch); }).key(), "scratch");
    EXPECT_EQ(error_of([&] { wearsim::run_impact(stream); }).key(), "stream");
    EXPECT_EQ(error_of([&] { wearsim::run_stream(impact); }).key(), "stream");
    EXPECT_EQ(error_of([&] { wearsim::run_stream(scratch); }).key(), "stream");
    EXPECT_EQ(error_of([&] { wearsim::run_scratch_study(impact); }).key(), "scratch");
    EXPECT_EQ(error_of([&] { wearsim::run_scratch_study(stream); }).key(), "scratch");
    // impact k of a stream is an impact scene
    const Scene first = wearsim::stream_impact_scene(stream, 1);
    EXPECT_EQ(first.kind(), SceneKind::impact);
    EXPECT_NO_THROW(wearsim::validate(first));
}

// surface.rows and surface.columns: both (a finite patch) or neither (the unbounded lattice,
// which the echo leaves without them and which loads back the same); one alone is an error
// that names the other.
TEST(scene_file, RowsAndColumnsBothOrNeither) {
    const Scene patch = with_overrides_of(kBase, {});
    ASSERT_TRUE(patch.surface.rows && patch.surface.columns);
    EXPECT_FALSE(patch.surface.unbounded());

    const std::string neither = [] {
        std::istringstream in(kBase);
        std::string out;
        for (std::string line; std::getline(in, line);)
            if (line.rfind("rows", 0) != 0 && line.rfind("columns", 0) != 0) out += line + "\n";
        return out;
    }();
    const Scene open = wearsim::parse_scene(neither);
    EXPECT_TRUE(open.surface.unbounded());
    EXPECT_NO_THROW(wearsim::validate(open));
    EXPECT_EQ(wearsim::scene_to_toml(open).find("rows"), std::string::npos);
    expect_round_trip(open);

    auto e = parse_error(with_line("rows", ""));
    EXPECT_EQ(e.key(), "surface.rows");
    EXPECT_NE(what(e).find("a value with surface.columns"), std::string::npos) << what(e);
    e = parse_error(with_line("columns", ""));
    EXPECT_EQ(e.key(), "surface.columns");
    EXPECT_NE(what(e).find("neither for the unbounded lattice"), std::string::npos) << what(e);
}

// surface.sphere_radius = "auto": no spacing (spacing_ratio instead), the unbounded lattice,
// impacts only, a lattice a run can afford; the echo keeps "auto" and the ratio.
TEST(scene_file, AutomaticSphereRadius) {
    const std::string open = [] {
        std::istringstream in(kBase);
        std::string out;
        for (std::string line; std::getline(in, line);)
            if (line.rfind("rows", 0) != 0 && line.rfind("columns", 0) != 0 &&
                line.rfind("spacing", 0) != 0 && line.rfind("sphere_radius", 0) != 0)
                out += line + "\n";
        return out;
    }();
    const auto with_surface = [&](const std::string& lines) {
        const std::size_t at = open.find("[surface]\n") + 10;
        return open.substr(0, at) + lines + open.substr(at);
    };
    const Scene a = wearsim::parse_scene(with_surface("sphere_radius = \"auto\"\nspacing_ratio = 3\n"),
                                         {{"run.resolution_tolerance", "0.1"}});
    EXPECT_TRUE(a.surface.sphere_radius_auto);
    EXPECT_EQ(a.surface.spacing_ratio, 3.0);
    EXPECT_NO_THROW(wearsim::validate(a));
    expect_round_trip(a);
    const std::string echo = wearsim::scene_to_toml(a);
    EXPECT_NE(echo.find("sphere_radius = \"auto\""), std::string::npos) << echo;
    EXPECT_EQ(echo.find("spacing ="), std::string::npos) << echo;
    // the rule's lattice: its flow overlap is the tolerance times the plastic penetration
    const Scene r = wearsim::resolve_lattice(a);
    EXPECT_FALSE(r.surface.sphere_radius_auto);
    EXPECT_EQ(r.surface.spacing, 3.0 * r.surface.sphere_radius);
    EXPECT_NEAR(wearsim::flow_overlap(r), 0.9 * 0.1 * wearsim::plastic_penetration(a),
                1e-12 * wearsim::plastic_penetration(a));

    auto e = parse_error(with_surface("sphere_radius = \"auto\"\nspacing = \"1 mm\"\n"));
    EXPECT_EQ(e.key(), "surface.spacing");
    EXPECT_NE(what(e).find("spacing_ratio"), std::string::npos) << what(e);
    e = parse_error(with_surface("sphere_radius = \"10 um\"\nspacing = \"24 um\"\nspacing_ratio = 2.4\n"));
    EXPECT_EQ(e.key(), "surface.spacing_ratio");
    e = parse_error(with_surface("sphere_radius = \"10 um\"\n"));
    EXPECT_EQ(e.key(), "surface.spacing");
    EXPECT_NE(what(e).find("required key is missing"), std::string::npos) << what(e);
    e = parse_error(with_surface("sphere_radius = \"auto\"\nspacing_ratio = 1.5\n"));
    EXPECT_EQ(e.key(), "surface.spacing_ratio");
    e = parse_error(with_surface("sphere_radius = \"auto\"\nrows = 30\ncolumns = 30\n"));
    EXPECT_EQ(e.key(), "surface.rows");
    EXPECT_NE(what(e).find("unbounded"), std::string::npos) << what(e);
    // 0.02 % asks for r_s ~ 0.1 um: ~3e7 contacts per step, more than a run can afford
    e = parse_error(with_surface("sphere_radius = \"auto\"\n"), {{"run.resolution_tolerance", "0.0002"}});
    EXPECT_EQ(e.key(), "surface.sphere_radius");
    EXPECT_NE(what(e).find("contacts per step"), std::string::npos) << what(e);
}
