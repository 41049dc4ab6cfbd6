// Sweeps (wearsim/sweep.hpp): SPEC parsing, aim points, the case plan, results equal to single
// runs and independent of the thread count, resuming, impossible cases, and the paper's
// oblique-impact claims from a cell-averaged sweep of the Fig. 5 scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/output.hpp"
#include "wearsim/scene_file.hpp"
#include "wearsim/stream.hpp"
#include "wearsim/sweep.hpp"
#include "studies/sweep_table.hpp"
#include "temp_path.hpp"

namespace {

namespace fs = std::filesystem;
using wearsim::InputError;
using wearsim::SweepAxis;
using wearsim::SweepPlan;
using wearsim::SweepTable;
using wearsim::SweepValue;

constexpr double kDeg = std::numbers::pi / 180;
const fs::path kFig5 = fs::path(WEARSIM_SOURCE_DIR) / "scenes" / "paper_fig5_oblique.toml";

std::vector<std::string> texts(const std::vector<SweepValue>& values) {
    std::vector<std::string> t;
    for (const SweepValue& v : values) t.push_back(v.text);
    return t;
}

double si(const SweepValue& v) { return std::strtod(v.si.c_str(), nullptr); }

// The message of the InputError that `f` throws ("" if it throws none).
template <class F>
std::string input_error(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

// A fresh directory for one test.
fs::path scratch_dir() {
    const fs::path dir = wearsim_test::temp_path("sweep");
    fs::remove_all(dir);
    return dir;
}

std::string read_file(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The table with the wall_time column removed: what must not depend on the thread count.
std::string without_wall_time(const fs::path& file) {
    const SweepTable t = wearsim::read_sweep_table(file);
    const std::size_t wall = t.column("wall_time");
    std::string out;
    for (const std::string& h : t.header) out += h + "\n";
    const auto add = [&](const std::vector<std::string>& row) {
        EXPECT_EQ(row.size(), t.columns.size());
        for (std::size_t k = 0; k < row.size(); ++k) out += k == wall ? "" : row[k] + ",";
        out += "\n";
    };
    add(t.columns);
    for (const auto& row : t.rows) add(row);
    return out;
}

wearsim::SweepSummary sweep(const SweepPlan& plan, const fs::path& out, int threads,
                            const std::atomic<bool>* stop = nullptr) {
    wearsim::SweepOptions options;
    options.out = out;
    options.threads = threads;
    options.stop = stop;
    return wearsim::run_sweep(plan, options);
}

std::vector<SweepAxis> axes(std::initializer_list<const char*> varies) {
    std::vector<SweepAxis> a;
    for (const char* v : varies) a.push_back(wearsim::parse_vary(v));
    return a;
}

// ---- SPEC --------------------------------------------------------------------------------------

TEST(sweep_spec, ListsWithAndWithoutUnits) {
    EXPECT_EQ(texts(wearsim::parse_sweep_spec("impact.speed", "30,35,40")),
              (std::vector<std::string>{"30", "35", "40"}));
    const auto gpa = wearsim::parse_sweep_spec("surface.hardness", "1, 2,4 GPa");
    EXPECT_EQ(texts(gpa), (std::vector<std::string>{"1 GPa", "2 GPa", "4 GPa"}));
    EXPECT_EQ(si(gpa[2]), 4e9);
    // An element's own unit wins; a word is passed as written.
    const auto mixed = wearsim::parse_sweep_spec("surface.hardness", "500 MPa,2 GPa");
    EXPECT_EQ(si(mixed[0]), 500e6);
    EXPECT_EQ(texts(wearsim::parse_sweep_spec("projectile.youngs_modulus", "rigid,200 GPa")),
              (std::vector<std::string>{"rigid", "200 GPa"}));
    EXPECT_EQ(wearsim::parse_sweep_spec("projectile.youngs_modulus", "rigid")[0].si, "rigid");
    // The SI value is the double the scene will hold.
    const auto deg = wearsim::parse_sweep_spec("impact.angle", "22.5 deg");
    EXPECT_EQ(si(deg[0]), wearsim::parse_quantity("22.5 deg", wearsim::Dimension::angle, "k"));
}

TEST(sweep_spec, InclusiveRanges) {
    const auto angles = wearsim::parse_sweep_spec("impact.angle", "15:90:7.5 deg");
    ASSERT_EQ(angles.size(), 11u);
    EXPECT_EQ(angles.front().text, "15 deg");
    EXPECT_EQ(angles[1].text, "22.5 deg");
    EXPECT_EQ(angles.back().text, "90 deg");
    EXPECT_EQ(si(angles.back()), std::numbers::pi / 2);  // "90 deg" is pi/2 exactly
    EXPECT_EQ(texts(wearsim::parse_sweep_spec("impact.angle", "5:90:5deg")).size(), 18u);
    // start + k step, written to 15 digits: no 0.30000000000000004.
    EXPECT_EQ(texts(wearsim::parse_sweep_spec("surface.shear_hardness_ratio", "0.1:0.3:0.1")),
              (std::vector<std::string>{"0.1", "0.2", "0.3"}));
    EXPECT_EQ(texts(wearsim::parse_sweep_spec("x.y", "0:1:0.3")),
              (std::vector<std::string>{"0", "0.3", "0.6", "0.9"}));
    EXPECT_EQ(texts(wearsim::parse_sweep_spec("x.y", "90:30:-30")),
              (std::vector<std::string>{"90", "60", "30"}));
    EXPECT_EQ(texts(wearsim::parse_sweep_spec("x.y", "2:2:1")), (std::vector<std::string>{"2"}));
    // stop within 1e-9 steps of a value is included.
    EXPECT_EQ(wearsim::parse_sweep_spec("x.y", "0:0.99999999999:0.1").size(), 11u);
    EXPECT_EQ(wearsim::parse_sweep_spec("x.y", "0:0.99:0.1").size(), 10u);
}

TEST(sweep_spec, BadSpecsNameTheArgumentAndTheProblem) {
    const auto bad = [](const char* spec) {
        return input_error([&] { wearsim::parse_vary(spec); });
    };
    EXPECT_EQ(bad("impact.angle"), "--vary = impact.angle: expected KEY=SPEC, e.g. --vary impact.angle=\"15:90:5 deg\"");
    EXPECT_NE(bad("=1,2").find("expected KEY=SPEC"), std::string::npos);
    EXPECT_NE(bad("impact.speed=").find("the SPEC is empty"), std::string::npos);
    EXPECT_NE(bad("impact.speed=30,,40").find("value 2 of the list is empty"), std::string::npos);
    EXPECT_NE(bad("impact.speed=30,35 mph").find("\"mph\" is not a unit of any scene quantity"), std::string::npos);
    EXPECT_NE(bad("impact.speed=3x,4").find("\"x\" is not a unit"), std::string::npos);
    EXPECT_NE(bad("impact.speed=30,30").find("\"30\" is given twice"), std::string::npos);
    EXPECT_NE(bad("impact.speed=#,4").find("neither a number"), std::string::npos);
    EXPECT_NE(bad("impact.angle=15:90").find("it has 2 parts separated by ':', not 3"), std::string::npos);
    EXPECT_NE(bad("impact.angle=1:2:3:4").find("it has 4 parts"), std::string::npos);
    EXPECT_NE(bad("impact.angle=15:90:0 deg").find("the step is 0"), std::string::npos);
    EXPECT_NE(bad("impact.angle=90:15:5").find("the step goes away from stop"), std::string::npos);
    EXPECT_NE(bad("impact.angle=15 deg:90:5").find("a unit goes once, after the step"), std::string::npos);
    EXPECT_NE(bad("impact.angle=a:90:5").find("must be numbers"), std::string::npos);
    EXPECT_NE(bad("impact.angle=0:inf:1").find("must be finite"), std::string::npos);
    EXPECT_NE(bad("impact.angle=0:1e9:1e-3").find("more than 1000000 values"), std::string::npos);
    EXPECT_NE(bad("impact.angle=15:90:5 parsec").find("\"parsec\" is not a unit"), std::string::npos);
    EXPECT_EQ(bad("impact.angle=15:90:5 deg"), "");
}

TEST(sweep_spec, CasesFile) {
    const fs::path dir = scratch_dir();
    fs::create_directories(dir);
    const fs::path file = dir / "cases.csv";
    std::ofstream(file) << "# comment\nimpact.angle, impact.speed,projectile.youngs_modulus\n"
                           "30 deg,35 m/s,rigid\n\n45 deg,\"40 m/s\",200 GPa\n";
    const SweepAxis a = wearsim::read_cases_csv(file);
    EXPECT_EQ(a.keys, (std::vector<std::string>{"impact.angle", "impact.speed", "projectile.youngs_modulus"}));
    ASSERT_EQ(a.points.size(), 2u);
    EXPECT_EQ(a.points[1][1].text, "40 m/s");
    EXPECT_EQ(a.points[0][2].si, "rigid");
    EXPECT_EQ(si(a.points[1][2]), 200e9);
    EXPECT_NE(a.source.find("cases.csv (fnv1a64 "), std::string::npos);

    std::ofstream(file) << "impact.angle,impact.speed\n30 deg\n";
    EXPECT_NE(input_error([&] { wearsim::read_cases_csv(file); }).find("cases.csv:2 = 30 deg: expected 2 values"),
              std::string::npos);
    std::ofstream(file) << "impact.angle\n30 dgr\n";
    EXPECT_NE(input_error([&] { wearsim::read_cases_csv(file); }).find("\"dgr\" is not a unit"), std::string::npos);
    EXPECT_NE(input_error([&] { wearsim::read_cases_csv(dir / "none.csv"); }).find("no such file"), std::string::npos);
    // A spreadsheet's byte-order mark is not part of the first key (it made "\xEF\xBB\xBFimpact.angle:
    // expected a known scene key (did you mean "impact.angle"?)").
    std::ofstream(file) << "\xEF\xBB\xBFimpact.angle\n30 deg\n";
    EXPECT_EQ(wearsim::read_cases_csv(file).keys, std::vector<std::string>{"impact.angle"});
    fs::remove_all(dir);
}

// A cases file's errors in the plan name --cases, not --vary (tests/cli/bad/cases_key_also_set.csv).
TEST(sweep_plan, CasesErrorsNameTheCasesOption) {
    const fs::path dir = scratch_dir();
    fs::create_directories(dir);
    const fs::path file = dir / "cases.csv";
    std::ofstream(file) << "impact.speed\n30\n40\n";
    EXPECT_EQ(input_error([&] { SweepPlan(kFig5, {{"impact.speed", "30"}}, {wearsim::read_cases_csv(file)}); }),
              "--cases = impact.speed: expected a key not also given with --set");
    fs::remove_all(dir);
}

// ---- aims and the plan -------------------------------------------------------------------------

TEST(sweep_aims, UniformOverThePrimitiveCellAndReproducible) {
    const double d = 0.6e-3;
    double mean_x = 0, mean_y = 0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
        const auto a = wearsim::aim_point(1, static_cast<std::uint64_t>(k), d);
        // a = u (0, d) + v (d sqrt3/2, d/2), u and v in [0, 1)
        const double v = a[0] / (d * std::numbers::sqrt3 / 2), u = (a[1] - v * d / 2) / d;
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        ASSERT_GE(v, 0.0);
        ASSERT_LT(v, 1.0);
        mean_x += a[0] / n;
        mean_y += a[1] / n;
    }
    // The centroid of the cell, (d sqrt3/4, 3d/4), within 4 standard errors.
    EXPECT_NEAR(mean_x, d * std::numbers::sqrt3 / 4, 4 * 0.26 * d / std::sqrt(n));
    EXPECT_NEAR(mean_y, 0.75 * d, 4 * 0.35 * d / std::sqrt(n));
    EXPECT_EQ(wearsim::aim_point(7, 3, d), wearsim::aim_point(7, 3, d));
    EXPECT_NE(wearsim::aim_point(7, 3, d), wearsim::aim_point(8, 3, d));
    EXPECT_NE(wearsim::aim_point(7, 3, d), wearsim::aim_point(7, 4, d));
}

TEST(sweep_plan, CasesAreTheProductTimesTheAims) {
    const SweepPlan plan(kFig5, {{"run.dt", "auto"}},
                         axes({"impact.angle=30,60,90 deg", "surface.shear_hardness_ratio=0.25,0.1"}), 4);
    EXPECT_EQ(plan.points(), 6u);
    EXPECT_EQ(plan.cases(), 24u);
    EXPECT_EQ(plan.varied_keys(), (std::vector<std::string>{"impact.angle", "surface.shear_hardness_ratio"}));
    // Case 13 = point 3 (angle 60 deg, the second mu_a), aim 1; the last axis varies fastest.
    const auto o = plan.case_overrides(13);
    ASSERT_EQ(o.size(), 4u);
    EXPECT_EQ(o[0].key, "run.dt");
    EXPECT_EQ(o[1].key + "=" + o[1].value, "impact.angle=60 deg");
    EXPECT_EQ(o[2].key + "=" + o[2].value, "surface.shear_hardness_ratio=0.1");
    EXPECT_EQ(o[3].key, "impact.aim");
    const wearsim::Scene s = plan.case_scene(13);
    EXPECT_EQ(s.impact.aim, wearsim::aim_point(wearsim::kDefaultAimSeed, 1, 0.6e-3));
    EXPECT_EQ(s.impact.angle, 60 * kDeg);
    EXPECT_EQ(plan.results_columns().front(), "case");
    EXPECT_EQ(plan.results_columns()[3], "aim");
    EXPECT_EQ(plan.results_columns().back(), "status");

    // The aim is a fraction of the case's own lattice cell.
    const SweepPlan spacing(kFig5, {}, axes({"surface.spacing=0.6,0.9 mm"}), 3);
    EXPECT_EQ(spacing.case_scene(5).impact.aim, wearsim::aim_point(wearsim::kDefaultAimSeed, 2, 0.9e-3));
    EXPECT_EQ(spacing.case_scene(2).impact.aim, wearsim::aim_point(wearsim::kDefaultAimSeed, 2, 0.6e-3));
}

// --orientations: every aim of a clump scene over N orientations uniform on SO(3), innermost;
// the same orientations at every point; projectile.orientation is what the case runs.
TEST(sweep_plan, OrientationsCombineWithAims) {
    const SweepPlan plan(kFig5, {{"projectile.shape", "dimer"}}, axes({"impact.angle=30,60,90 deg"}),
                         2, wearsim::kDefaultAimSeed, 3);
    EXPECT_EQ(plan.samples_per_point(), 6u);
    EXPECT_EQ(plan.cases(), 18u);
    // case 13 = point 2 (90 deg), sample 1: aim 0, orientation draw 1
    const auto o = plan.case_overrides(13);
    ASSERT_EQ(o.size(), 4u);
    EXPECT_EQ(o[2].key, "impact.aim");
    EXPECT_EQ(o[3].key, "projectile.orientation");
    const wearsim::Scene s = plan.case_scene(13);
    EXPECT_EQ(s.impact.aim, wearsim::aim_point(wearsim::kDefaultAimSeed, 0, 0.6e-3));
    EXPECT_EQ(s.impact.angle, 90 * kDeg);
    const std::array<double, 4> q = plan.orientation_of(13);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(s.projectile.orientation_axis[k], q[k]);
    EXPECT_EQ(s.projectile.orientation_angle, q[3]);
    EXPECT_EQ(plan.orientation_of(1), q);   // the same draw at point 0
    EXPECT_NE(plan.orientation_of(14), q);  // another draw
    const auto columns = plan.results_columns();
    EXPECT_EQ(columns[5], "orientation");
    EXPECT_EQ(columns[9], "orientation_angle");
    EXPECT_NE(input_error([] { SweepPlan(kFig5, {}, {}, 0, wearsim::kDefaultAimSeed, 2); }).find("a clump scene"),
              std::string::npos);
    EXPECT_NE(input_error([] {
                  SweepPlan(kFig5, {{"projectile.shape", "dimer"}, {"projectile.orientation", "\"random\""}},
                            {}, 0, wearsim::kDefaultAimSeed, 2);
              }).find("together with --orientations"),
              std::string::npos);
}

// A sweep over orientations: points.csv averages each point's orientations.
TEST(sweep_run, OrientationsAreAveragedPerPoint) {
    const fs::path dir = scratch_dir();
    const SweepPlan plan(kFig5, {{"projectile.shape", "dimer"}, {"projectile.radius", "\"1 mm\""}},
                         axes({"impact.angle=45,90 deg"}), 0, wearsim::kDefaultAimSeed, 2);
    const auto summary = sweep(plan, dir, 2);
    EXPECT_EQ(summary.progress.failed, 0u);
    const SweepTable p = wearsim::read_sweep_table(dir / "points.csv");
    ASSERT_EQ(p.rows.size(), 2u);
    for (const auto& row : p.rows) EXPECT_EQ(row[p.column("cases")], "2");
    const SweepTable r = wearsim::read_sweep_table(dir / "results.csv");
    ASSERT_EQ(r.rows.size(), 4u);
    EXPECT_NE(r.rows[0][r.column("orientation_angle")], r.rows[1][r.column("orientation_angle")]);
    EXPECT_EQ(r.rows[0][r.column("orientation_angle")], r.rows[2][r.column("orientation_angle")]);
    fs::remove_all(dir);
}

// Clumps run the fast loop (engine/src/step/step_driver.hpp): a sweep's results do not depend
// on the thread count (each thread's list and workspace, sums in a fixed order).
TEST(sweep_run, ClumpResultsDoNotDependOnTheThreads) {
    const SweepPlan plan(kFig5, {{"projectile.shape", "tetrahedron"}, {"projectile.radius", "\"1 mm\""}},
                         axes({"impact.angle=30,60,90 deg"}), 2, wearsim::kDefaultAimSeed, 2);
    const fs::path dir = scratch_dir(), one = dir / "one", two = dir / "two";
    EXPECT_EQ(sweep(plan, one, 1).progress.failed, 0u);
    EXPECT_EQ(sweep(plan, two, 2).progress.failed, 0u);
    EXPECT_EQ(without_wall_time(one / "results.csv"), without_wall_time(two / "results.csv"));
    fs::remove_all(dir);
}

TEST(sweep_plan, RejectsWhatWouldFailEveryCase) {
    EXPECT_EQ(input_error([] { SweepPlan(kFig5, {}, axes({"impact.angel=30,60 deg"})); }),
              "impact.angel: expected a known scene key (did you mean \"impact.angle\"?)");
    EXPECT_NE(input_error([] { SweepPlan(kFig5, {}, axes({"impact.angle=30 deg", "impact.angle=40 deg"})); })
                  .find("varied twice"),
              std::string::npos);
    EXPECT_NE(input_error([] { SweepPlan(kFig5, {{"impact.angle", "30 deg"}}, axes({"impact.angle=40 deg"})); })
                  .find("a key not also given with --set"),
              std::string::npos);
    EXPECT_NE(input_error([] { SweepPlan(kFig5, {{"impact.aim", "[0, 0]"}}, {}, 4); }).find("together with --aims"),
              std::string::npos);
    EXPECT_NE(input_error([] { SweepPlan("no_such_scene.toml", {}, {}); }).find("no such file"), std::string::npos);
    EXPECT_NE(input_error([] { SweepPlan(kFig5, {}, axes({"impact.speed=1:4000:1", "impact.angle=1:90:0.03 deg"})); })
                  .find("at most 10000000 cases"),
              std::string::npos);
    // A bad value of one key is a case's error, not the plan's: another combination may be fine.
    EXPECT_EQ(input_error([] { SweepPlan(kFig5, {}, axes({"impact.speed=0,35"})); }), "");
}

// ---- running -----------------------------------------------------------------------------------

// Every row is the run of its case on its own (as `wearsim run` does it), and the table does
// not depend on the thread count.
TEST(sweep_run, RowsEqualSingleRunsForAnyThreadCount) {
    const fs::path dir = scratch_dir();
    const SweepPlan plan(kFig5, {}, axes({"impact.angle=30,60,90 deg", "impact.speed=30,40"}), 2);
    const auto one = sweep(plan, dir / "one", 1);
    const auto two = sweep(plan, dir / "two", 2);
    ASSERT_TRUE(one.complete && two.complete);
    EXPECT_EQ(one.progress.failed, 0u);
    EXPECT_EQ(without_wall_time(dir / "one" / "results.csv"), without_wall_time(dir / "two" / "results.csv"));
    EXPECT_EQ(read_file(dir / "one" / "points.csv"), read_file(dir / "two" / "points.csv"));

    const SweepTable t = wearsim::read_sweep_table(dir / "two" / "results.csv");
    ASSERT_EQ(t.rows.size(), plan.cases());
    for (std::size_t id = 0; id < plan.cases(); ++id) {
        const auto& row = t.rows[id];
        EXPECT_EQ(row[0], std::to_string(id));
        const wearsim::Scene scene = wearsim::load_scene(kFig5, plan.case_overrides(id));
        const wearsim::ImpactResult r = wearsim::run_impact(scene);
        EXPECT_EQ(std::strtod(row[t.column("aim_x")].c_str(), nullptr), scene.impact.aim[0]);
        wearsim::visit_scalar_results(r, [&](const std::string& name, auto v) {
            EXPECT_EQ(std::strtod(row[t.column(name)].c_str(), nullptr), static_cast<double>(v))
                << "case " << id << ", " << name;
        });
        EXPECT_EQ(row.back(), "ok");
    }
    fs::remove_all(dir);
}

// With wear.build_up the tables have the build-up's columns (build_up.*), the numbers of the
// case's own run; a sweep that varies wear.build_up has NaN there for the cases without it,
// and a sweep without build-up has none of these columns.
TEST(sweep_run, BuildUpColumnsAreTheCasesVolumes) {
    const fs::path dir = scratch_dir();
    const std::vector<wearsim::Override> base{{"wear.removal", "\"cutting\""}};
    const SweepPlan plan(kFig5, {{"wear.build_up", "\"pile_up\""}, base[0]},
                         axes({"impact.angle=30,90 deg"}), 2);
    ASSERT_TRUE(plan.build_up_columns());
    ASSERT_TRUE(sweep(plan, dir / "on", 2).complete);
    const SweepTable t = wearsim::read_sweep_table(dir / "on" / "results.csv");
    ASSERT_EQ(t.rows.size(), plan.cases());
    double cut = 0;  // removed by the 30 deg cases
    for (std::size_t id = 0; id < plan.cases(); ++id) {
        const auto& row = t.rows[id];
        ASSERT_EQ(row.back(), "ok");
        const wearsim::ImpactResult r =
            wearsim::run_impact(wearsim::load_scene(kFig5, plan.case_overrides(id)));
        ASSERT_TRUE(r.build_up);
        const auto value = [&](const std::string& name) {
            return std::strtod(row[t.column("build_up." + name)].c_str(), nullptr);
        };
        wearsim::visit_build_up_volumes(*r.build_up, [&](const std::string& name, double v) {
            EXPECT_EQ(value(name), v) << "case " << id << ", " << name;
        });
        // displaced - piled = removed to rounding (the pile conserves volume); the oblique
        // cases cut something, so the check is not 0 = 0
        EXPECT_NEAR(value("displaced_volume") - value("piled_volume"), value("removed_volume"),
                    1e-12 * value("displaced_volume"));
        if (id < plan.samples_per_point()) cut += value("removed_volume");
    }
    EXPECT_GT(cut, 0.0);
    const SweepTable points = wearsim::read_sweep_table(dir / "on" / "points.csv");
    EXPECT_NO_THROW(points.column("build_up.removed_volume.mean"));

    // varied: the cases without build-up have NaN in its columns
    const SweepPlan varied(kFig5, {}, axes({"wear.build_up=none,pile_up"}), 1);
    ASSERT_TRUE(varied.build_up_columns());
    const auto varied_run = sweep(varied, dir / "varied", 1);
    ASSERT_TRUE(varied_run.complete);
    ASSERT_EQ(varied_run.progress.failed, 0u);
    const SweepTable v = wearsim::read_sweep_table(dir / "varied" / "results.csv");
    ASSERT_EQ(v.rows.size(), 2u);
    EXPECT_TRUE(std::isnan(std::strtod(v.rows[0][v.column("build_up.displaced_volume")].c_str(), nullptr)));
    EXPECT_GT(std::strtod(v.rows[1][v.column("build_up.displaced_volume")].c_str(), nullptr), 0.0);

    // a sweep of streams: its summary's build-up
    const fs::path stream_scene = fs::path(WEARSIM_SOURCE_DIR) / "scenes" / "stream_fig5.toml";
    const SweepPlan streams(stream_scene, {{"wear.build_up", "\"pile_up\""}, base[0], {"stream.impacts", "10"}},
                            axes({"stream.angle=30 deg"}), 0);
    ASSERT_TRUE(sweep(streams, dir / "streams", 1).complete);
    const SweepTable st = wearsim::read_sweep_table(dir / "streams" / "results.csv");
    ASSERT_EQ(st.rows.size(), 1u);
    wearsim::StreamOptions one;
    one.threads = 1;
    const wearsim::StreamSummary ss =
        wearsim::run_stream(wearsim::load_scene(stream_scene, streams.case_overrides(0)), one).summary;
    ASSERT_TRUE(ss.build_up);
    EXPECT_GT(ss.build_up->removed_volume, 0.0);
    wearsim::visit_stream_build_up(*ss.build_up, [&](const std::string& name, auto x) {
        EXPECT_EQ(std::strtod(st.rows[0][st.column("build_up." + name)].c_str(), nullptr),
                  static_cast<double>(x)) << name;
    });

    // without build-up: no such column
    const SweepPlan off(kFig5, {}, axes({"impact.angle=30 deg"}), 0);
    EXPECT_FALSE(off.build_up_columns());
    for (const std::string& c : off.results_columns()) EXPECT_FALSE(c.starts_with("build_up")) << c;
    fs::remove_all(dir);
}

TEST(sweep_run, ImpossibleCasesAreMarkedAndTheRestKept) {
    const fs::path dir = scratch_dir();
    const SweepPlan plan(kFig5, {},
                         axes({"impact.speed=0,35 m/s", "run.max_steps=10,1000000",
                               "surface.spacing=0.4,0.6 mm"}));
    const auto s = sweep(plan, dir, 2);
    ASSERT_TRUE(s.complete);
    const SweepTable t = wearsim::read_sweep_table(dir / "results.csv");
    ASSERT_EQ(t.rows.size(), 8u);
    std::size_t ok = 0;
    for (const auto& row : t.rows) {
        const std::string& status = row.back();
        // validate() reports the first bad key in file order: surface, ..., impact, run.
        const bool zero_speed = row[1] == "0", step_cap = row[2] == "10", overlap = row[3] == "0.0004";
        if (overlap)
            EXPECT_NE(status.find("error: surface.spacing = 0.0004 m: expected a spacing >= 2"), std::string::npos)
                << status;
        else if (zero_speed)
            EXPECT_EQ(status, "error: impact.speed = 0 m/s: expected a value > 0");
        else if (step_cap)
            EXPECT_TRUE(status.starts_with("run stopped: ")) << status;
        else
            EXPECT_EQ(status, "ok");
        if (status == "ok") {
            ++ok;
            EXPECT_GT(std::strtod(row[t.column("wear_volume")].c_str(), nullptr), 0.0);
        } else {
            EXPECT_EQ(row[t.column("wear_volume")], "");
        }
    }
    EXPECT_EQ(ok, 1u);
    EXPECT_EQ(s.progress.failed, 7u);
    const SweepTable p = wearsim::read_sweep_table(dir / "points.csv");
    EXPECT_EQ(p.rows.back()[p.column("ok")], "1");
    EXPECT_EQ(p.rows.front()[p.column("ok")], "0");
    EXPECT_EQ(p.rows.front()[p.column("wear_volume.mean")], "nan");
    fs::remove_all(dir);
}

// An "ok" row whose results are not numbers (an edited or damaged results.csv; found by
// tests/fuzz/fuzz_resume) is not taken as done: its case runs again, and points.csv is the
// uninterrupted run's, not one that read the text as 0.
TEST(sweep_run, AResumedRowWithoutNumbersRunsAgain) {
    const fs::path dir = scratch_dir();
    const SweepPlan plan(kFig5, {}, axes({"impact.angle=30,60 deg"}));
    ASSERT_TRUE(sweep(plan, dir / "whole", 1).complete);
    std::string text = read_file(dir / "whole" / "results.csv");
    const std::size_t row = text.find("\n1,") + 1;          // case 1
    const std::size_t field = text.find(',', text.find(',', row) + 1) + 1;  // its wear_volume
    text.replace(field, text.find(',', field) - field, "garbage");
    fs::create_directories(dir / "edited");
    std::ofstream(dir / "edited" / "results.csv", std::ios::binary) << text;
    const auto resumed = sweep(plan, dir / "edited", 1);
    EXPECT_TRUE(resumed.complete);
    EXPECT_EQ(resumed.resumed, 1u);
    EXPECT_EQ(resumed.progress.ran, 1u);
    EXPECT_EQ(without_wall_time(dir / "edited" / "results.csv"), without_wall_time(dir / "whole" / "results.csv"));
    EXPECT_EQ(read_file(dir / "edited" / "points.csv"), read_file(dir / "whole" / "points.csv"));
    fs::remove_all(dir);
}

// A results.csv killed in the middle of its column names (the head's last line torn, no row):
// the head is rewritten and every case runs (found by tests/fuzz/fuzz_resume: the first row was
// appended to the torn line, its case lost).
TEST(sweep_run, AHeadTornInItsLastLineIsRewritten) {
    const fs::path dir = scratch_dir();
    const SweepPlan plan(kFig5, {}, axes({"impact.angle=30,60 deg"}));
    ASSERT_TRUE(sweep(plan, dir / "whole", 1).complete);
    const std::string text = read_file(dir / "whole" / "results.csv");
    const std::size_t head_end = text.find("\n0,");  // the end of the column names
    fs::create_directories(dir / "torn");
    std::ofstream(dir / "torn" / "results.csv", std::ios::binary) << text.substr(0, head_end - 5);
    const auto resumed = sweep(plan, dir / "torn", 1);
    EXPECT_TRUE(resumed.complete);
    EXPECT_EQ(resumed.progress.ran, 2u);
    EXPECT_EQ(without_wall_time(dir / "torn" / "results.csv"), without_wall_time(dir / "whole" / "results.csv"));
    fs::remove_all(dir);
}

// Stopped after a few cases, then resumed: every case exactly once, as an uninterrupted run. A
// torn last row (a kill in the middle of a write) and a duplicated row are dropped.
TEST(sweep_run, ResumesAfterAStopAndATornRow) {
    const fs::path dir = scratch_dir();
    const SweepPlan plan(kFig5, {}, axes({"impact.angle=20:90:10 deg"}), 3);
    ASSERT_TRUE(sweep(plan, dir / "whole", 2).complete);

    std::atomic<bool> stop{false};
    wearsim::SweepOptions options;
    options.out = dir / "resumed";
    options.threads = 2;
    options.stop = &stop;
    options.on_progress = [&](const wearsim::SweepProgress& p) { if (p.done >= 5) stop = true; };
    const auto first = wearsim::run_sweep(plan, options);
    EXPECT_FALSE(first.complete);
    EXPECT_GE(first.progress.done, 5u);
    EXPECT_LT(first.progress.done, plan.cases());
    EXPECT_FALSE(fs::exists(dir / "resumed" / "points.csv"));

    // A kill can leave half a row; a duplicate must not count twice.
    std::string text = read_file(dir / "resumed" / "results.csv");
    const std::size_t last_row = text.rfind('\n', text.size() - 2) + 1;
    const std::string row = text.substr(last_row);
    text += row + row.substr(0, row.size() / 2);
    std::ofstream(dir / "resumed" / "results.csv", std::ios::binary) << text;

    const auto second = sweep(plan, dir / "resumed", 1);
    EXPECT_TRUE(second.complete);
    EXPECT_EQ(second.resumed, first.progress.done);
    EXPECT_EQ(second.progress.ran, plan.cases() - first.progress.done);
    EXPECT_EQ(without_wall_time(dir / "resumed" / "results.csv"), without_wall_time(dir / "whole" / "results.csv"));
    EXPECT_EQ(read_file(dir / "resumed" / "points.csv"), read_file(dir / "whole" / "points.csv"));

    // Once complete, running again runs nothing.
    EXPECT_EQ(sweep(plan, dir / "resumed", 2).progress.ran, 0u);
    fs::remove_all(dir);
}

TEST(sweep_run, RefusesTheDirectoryOfAnotherSweep) {
    const fs::path dir = scratch_dir();
    ASSERT_TRUE(sweep(SweepPlan(kFig5, {}, axes({"impact.angle=30,60 deg"})), dir, 1).complete);
    const std::string e = input_error([&] { sweep(SweepPlan(kFig5, {}, axes({"impact.angle=30,70 deg"})), dir, 1); });
    EXPECT_NE(e.find("expected a new directory, or the directory of this same sweep to resume it: line 4 of "),
              std::string::npos) << e;
    EXPECT_NE(e.find("is \"# vary: impact.angle=30,60 deg\", this sweep writes \"# vary: impact.angle=30,70 deg\""),
              std::string::npos) << e;
    fs::remove_all(dir);
}

// ---- the paper's oblique-impact claims (Sec. 4.2; REPORT.md criteria C1-C5) --------------------

struct PointMeans {
    double angle_deg, wv, wv_se, normal, scratch, cor, deviation;
};

// Per angle, for one mu_a, from points.csv.
std::vector<PointMeans> means_for(const SweepTable& t, const std::string& mu_a) {
    std::vector<PointMeans> m;
    const auto num = [&](const std::vector<std::string>& row, const char* col) {
        return std::strtod(row[t.column(col)].c_str(), nullptr);
    };
    for (const auto& row : t.rows) {
        if (row[t.column("surface.shear_hardness_ratio")] != mu_a) continue;
        EXPECT_EQ(row[t.column("ok")], "16");
        m.push_back({num(row, "impact.angle") / kDeg, num(row, "wear_volume.mean"), num(row, "wear_volume.se"),
                     num(row, "wear_volume_normal.mean"), num(row, "wear_volume_scratch.mean"),
                     num(row, "cor.mean"), num(row, "deviation_angle_deg.mean")});
    }
    return m;
}

const PointMeans& at(const std::vector<PointMeans>& m, double angle) {
    const auto it = std::find_if(m.begin(), m.end(), [&](const PointMeans& p) { return std::abs(p.angle_deg - angle) < 1e-9; });
    if (it == m.end()) throw std::out_of_range("no angle " + std::to_string(angle));
    return *it;
}

template <class Key>
const PointMeans& best(const std::vector<PointMeans>& m, Key key) {
    return *std::max_element(m.begin(), m.end(), [&](const PointMeans& a, const PointMeans& b) { return key(a) < key(b); });
}

// Fig. 5 scene, V = 35 m/s, 16 aims uniform over the cell, angles 15-90 deg step 7.5, mu_a 0.25
// and 0.10: 352 impacts.
TEST(sweep_paper_claims, ObliqueImpactFromTheCellAveragedFig5Sweep) {
    const fs::path dir = scratch_dir();
    const SweepPlan plan(kFig5, {}, axes({"surface.shear_hardness_ratio=0.25,0.10", "impact.angle=15:90:7.5 deg"}), 16);
    ASSERT_EQ(plan.cases(), 352u);
    const auto s = sweep(plan, dir, 0);
    ASSERT_TRUE(s.complete);
    ASSERT_EQ(s.progress.failed, 0u);
    const SweepTable t = wearsim::read_sweep_table(dir / "points.csv");
    const auto m25 = means_for(t, "0.25"), m10 = means_for(t, "0.1");
    ASSERT_EQ(m25.size(), 11u);
    ASSERT_EQ(m10.size(), 11u);
    for (const auto* m : {&m25, &m10})
        for (const PointMeans& p : *m)
            std::printf("  mu_a %s  %5.1f deg  WV %7.3f +- %5.3f  normal %6.3f  scratch %6.3f  (1e-3 mm^3)"
                        "  COR %.3f  dtheta %6.2f deg\n", m == &m25 ? "0.25" : "0.10", p.angle_deg,
                        p.wv * 1e12, p.wv_se * 1e12, p.normal * 1e12, p.scratch * 1e12, p.cor, p.deviation);

    // C1: the mean wear volume peaks at 37.5-52.5 deg, above WV(90) by more than 2 combined SE.
    const PointMeans& peak = best(m25, [](const PointMeans& p) { return p.wv; });
    const PointMeans& normal_impact = at(m25, 90);
    EXPECT_GE(peak.angle_deg, 37.5);
    EXPECT_LE(peak.angle_deg, 52.5);
    EXPECT_GT(peak.wv - normal_impact.wv, 2 * std::hypot(peak.wv_se, normal_impact.wv_se));
    // C2: scratch takes over below about 75 deg: scratch >= normal at 67.5, below at 82.5 and 90.
    EXPECT_GE(at(m25, 67.5).scratch, at(m25, 67.5).normal);
    EXPECT_GT(at(m25, 67.5).wv, 0.0);
    EXPECT_LT(at(m25, 82.5).scratch, at(m25, 82.5).normal);
    EXPECT_LT(at(m25, 90).scratch, at(m25, 90).normal);
    // C4: nearly elastic at normal incidence.
    EXPECT_GE(normal_impact.cor, 0.95);
    // C5: COR minimum at 15-30 deg, deviation maximum at 22.5-37.5 deg.
    const PointMeans& cor_min = best(m25, [](const PointMeans& p) { return -p.cor; });
    EXPECT_GE(cor_min.angle_deg, 15.0);
    EXPECT_LE(cor_min.angle_deg, 30.0);
    const PointMeans& dev_max = best(m25, [](const PointMeans& p) { return p.deviation; });
    EXPECT_GE(dev_max.angle_deg, 22.5);
    EXPECT_LE(dev_max.angle_deg, 37.5);
    // C3: lower mu_a gives more wear in total.
    double total25 = 0, total10 = 0;
    for (const PointMeans& p : m25) total25 += p.wv;
    for (const PointMeans& p : m10) total10 += p.wv;
    std::printf("  summed WV: mu_a 0.10 / mu_a 0.25 = %.2f\n", total10 / total25);
    EXPECT_GT(total10, total25);
    fs::remove_all(dir);
}

}  // namespace
