// Scratching: indentation, saved states, constant-load scratch, shear hardness (docs/model.md
// sections 4, 5; paper Secs. 3.1, 4.3; LAMMPS anchor scene C).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "model/resolution.hpp"
#include "paper_scenes.hpp"
#include "wearsim/error.hpp"
#include "wearsim/scene_file.hpp"
#include "wearsim/scratch.hpp"
#include "temp_path.hpp"

namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Scene C of the LAMMPS anchor: the paper's indenter and surface, scratch at 0.2 m/s.
wearsim::Scene scene_c(double distance) { return wearsim::test::fig10_scratch(distance); }

std::map<std::string, double> anchor() {
    std::ifstream in(std::string(WEARSIM_TEST_DATA) + "/lammps_anchor_scratch.csv");
    std::map<std::string, double> v;
    std::string line;
    bool header = true;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        if (header) {
            header = false;
            continue;
        }
        std::stringstream ss(line);
        std::string name, value;
        std::getline(ss, name, ',');
        std::getline(ss, value, ',');
        v[name] = std::stod(value);
    }
    return v;
}

// The anchor's run: 40 mm, fit over 10-40 mm. Tolerance 3 % (the issue's); the flow onset
// differs most, since the anchor samples it every 50 steps (100 nm of indentation). In both
// step loops (the fast one is the default).
class ScratchAnchor : public ::testing::TestWithParam<wearsim::StepLoop> {};

TEST_P(ScratchAnchor, SceneCAgreesWithLammps) {
    const auto a = anchor();
    ASSERT_EQ(a.size(), 8u);
    wearsim::Scene s = scene_c(40e-3);
    s.execution.step_loop = GetParam();
    s.scratch->fit_window = std::array<double, 2>{10e-3, 40e-3};
    const wearsim::IndentationResult in = wearsim::run_indentation(s, s.scratch->loads);
    const wearsim::ScratchResult r = wearsim::run_scratch(s, in.states.at(0));
    std::printf("scene C: onset %.2f N (LAMMPS %.2f), steps %lld (%g), WV/x %.6e (%.6e), "
                "F_x %.2f (%.2f), depth %.3f um (%.3f), %.2f s\n",
                in.flow_onset_load, a.at("flow_onset_load"), static_cast<long long>(in.steps),
                a.at("indentation_steps"), r.wear_rate, a.at("wear_rate"), r.mean_lateral_force,
                a.at("mean_lateral_force"), r.steady_depth * 1e6, a.at("steady_depth") * 1e6,
                r.wall_time + in.wall_time);
    EXPECT_NEAR(in.flow_onset_load, a.at("flow_onset_load"), 0.03 * a.at("flow_onset_load"));
    EXPECT_NEAR(r.wear_rate, a.at("wear_rate"), 0.03 * a.at("wear_rate"));
    EXPECT_NEAR(r.mean_lateral_force, a.at("mean_lateral_force"), 0.03 * a.at("mean_lateral_force"));
    EXPECT_NEAR(r.steady_depth, a.at("steady_depth"), 0.03 * a.at("steady_depth"));
    // The same model and steps: the indentation agrees step for step.
    EXPECT_EQ(in.steps, static_cast<std::int64_t>(a.at("indentation_steps")));
    EXPECT_NEAR(in.final_load, a.at("held_load"), 1e-6 * a.at("held_load"));
    EXPECT_NEAR(in.wear_volume, a.at("wear_volume_after_indentation"),
                1e-6 * a.at("wear_volume_after_indentation"));
    EXPECT_NEAR(r.wear_volume_added, a.at("wear_volume_added"), 1e-4 * a.at("wear_volume_added"));
    EXPECT_LT(r.energy_balance_error, 0.01);
    EXPECT_LT(in.energy_balance_error, 0.01);
}

std::string loop_name(const ::testing::TestParamInfo<wearsim::StepLoop>& info) {
    return info.param == wearsim::StepLoop::reference ? "reference" : "neighbour_list";
}
INSTANTIATE_TEST_SUITE_P(BothLoops, ScratchAnchor,
                         ::testing::Values(wearsim::StepLoop::neighbour_list,
                                           wearsim::StepLoop::reference),
                         loop_name);

// Below the flow onset the indentation is elastic: no sphere has moved, so unloading (Eq. 4
// gives dz = 0 for an indenter moving up) leaves no wear.
TEST(Indentation, ElasticBelowTheFlowThreshold) {
    const wearsim::Scene s = scene_c(1e-3);
    const wearsim::IndentationResult in = wearsim::run_indentation(s, {1000.0});
    EXPECT_TRUE(std::isnan(in.flow_onset_load));
    EXPECT_EQ(in.wear_volume, 0.0);
    EXPECT_EQ(in.area_indented, 0.0);
    EXPECT_GE(in.final_load, 1000.0);
}

// 21 kN, H = 1.7 GPa (Figs. 8b, 9): the indented area is close to F_z/H (a flowing sphere
// carries a_i H, and nearly all the load is carried by flowing spheres), and once sliding
// starts the vertical load-bearing area collapses while the indenter sinks.
TEST(Indentation, At21kNTheIndentedAreaIsFzOverH) {
    wearsim::Scene s = scene_c(6e-3);
    s.scratch->loads = {21000};
    s.indentation->aim = {-20e-3, 0.0};
    s.scratch->record_every = 500;
    const wearsim::IndentationResult in = wearsim::run_indentation(s, s.scratch->loads);
    const double expected = 21000.0 / 1.7e9;
    std::printf("21 kN: A_ind %.4f mm^2, F/H %.4f mm^2, depth %.2f um\n", in.area_indented * 1e6,
                expected * 1e6, in.final_depth * 1e6);
    EXPECT_NEAR(in.area_indented, expected, 0.15 * expected);
    const wearsim::ScratchResult r = wearsim::run_scratch(s, in.states.at(0));
    const wearsim::ScratchSample& late = r.samples.back();
    std::printf("21 kN after %.1f mm: A_V,LB %.4f mm^2, A_L,LB %.4f mm^2, depth %.2f um\n",
                late.distance * 1e3, late.area_vertical * 1e6, late.area_lateral * 1e6,
                late.depth * 1e6);
    EXPECT_LT(late.area_vertical, 0.5 * in.area_indented);
    EXPECT_GT(late.area_lateral, 0.0);
    EXPECT_GT(late.depth, in.final_depth + 50e-6);
}

// Figs. 3a, 10, 11 and Sec. 3.1 on the Fig. 3 scene's loads (shorter scratches).
class ScratchLoads : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        auto make = [](double mu_a) {
            wearsim::Scene s = scene_c(12e-3);
            s.surface.shear_hardness_ratio = mu_a;
            s.scratch->loads = {250, 500, 750, 1000, 1250, 1500, 2000, 2500, 3000};
            s.scratch->fit_window = std::array<double, 2>{4e-3, 12e-3};
            s.indentation->aim = {-20e-3, 0.0};
            return s;
        };
        soft_ = new wearsim::ScratchStudy(wearsim::run_scratch_study(make(0.25)));
        hard_ = new wearsim::ScratchStudy(wearsim::run_scratch_study(make(0.4)));
    }
    static void TearDownTestSuite() {
        delete soft_;
        delete hard_;
    }
    static wearsim::ScratchStudy* soft_;
    static wearsim::ScratchStudy* hard_;
};
wearsim::ScratchStudy* ScratchLoads::soft_ = nullptr;
wearsim::ScratchStudy* ScratchLoads::hard_ = nullptr;

TEST_F(ScratchLoads, WearStartsAboveAThreshold) {
    bool worn = false;
    for (const auto& r : soft_->scratches) {
        std::printf("mu_a 0.25, %6.0f N: WV/x %.4e m^3/m, depth %.2f um, F_x %.1f N\n", r.load,
                    r.wear_rate, r.steady_depth * 1e6, r.mean_lateral_force);
        if (r.wear_rate > 0) worn = true;
        if (worn) EXPECT_GT(r.wear_rate, 0.0) << "wear stopped again at " << r.load << " N";
    }
    EXPECT_EQ(soft_->scratches.front().wear_rate, 0.0);  // 250 N: no wear
    EXPECT_GT(soft_->scratches.back().wear_rate, 0.0);
}

// Archard: just above the threshold the wear per distance grows linearly with the load. The
// fit over the four smallest wearing loads is reported; r^2 >= 0.9 and a positive slope.
TEST_F(ScratchLoads, NearlyLinearJustAboveTheThreshold) {
    std::vector<double> f, w;
    for (const auto& r : soft_->scratches)
        if (r.wear_rate > 0 && f.size() < 4) f.push_back(r.load), w.push_back(r.wear_rate);
    ASSERT_EQ(f.size(), 4u);
    double mf = 0, mw = 0;
    for (int k = 0; k < 4; ++k) mf += f[k] / 4, mw += w[k] / 4;
    double sff = 0, sfw = 0, sww = 0;
    for (int k = 0; k < 4; ++k) {
        sff += (f[k] - mf) * (f[k] - mf);
        sfw += (f[k] - mf) * (w[k] - mw);
        sww += (w[k] - mw) * (w[k] - mw);
    }
    const double slope = sfw / sff, r2 = sfw * sfw / (sff * sww);
    std::printf("Archard fit over %.0f-%.0f N: dWV/dx/dF = %.4e m^3/(m N), r^2 = %.4f\n", f[0],
                f[3], slope, r2);
    EXPECT_GT(slope, 0.0);
    EXPECT_GE(r2, 0.9);
}

TEST_F(ScratchLoads, HigherShearHardnessRatioScratchesShallower) {
    for (std::size_t k = 0; k < soft_->scratches.size(); ++k) {
        const auto& soft = soft_->scratches[k];
        const auto& hard = hard_->scratches[k];
        if (soft.wear_rate > 0) {
            EXPECT_LT(hard.steady_depth, soft.steady_depth) << soft.load << " N";
            EXPECT_LT(hard.wear_rate, soft.wear_rate) << soft.load << " N";
        }
    }
}

// Sec. 3.1: H_l = dF_x/dA_z is close to mu_a H (the paper: 0.37 GPa for 0.425 GPa; A_z counts
// every contact, also those at the rim and the trailing edge that carry no F_x, so H_l comes
// out low). Within 30 %.
TEST_F(ScratchLoads, ShearHardnessNearMuATimesH) {
    for (const auto* study : {soft_, hard_}) {
        const double mu_a = study == soft_ ? 0.25 : 0.4;
        const auto& h = study->shear_hardness;
        std::printf("mu_a %.2f: H_l = %.4g GPa (mu_a H = %.4g GPa), r^2 %.4f over %d loads\n",
                    mu_a, h.value / 1e9, mu_a * 1.7, h.r_squared, h.points);
        EXPECT_NEAR(h.value, mu_a * 1.7e9, 0.3 * mu_a * 1.7e9);
        EXPECT_GE(h.points, 3);
    }
}

TEST_F(ScratchLoads, EnergyBalanceWithExternalWork) {
    EXPECT_LT(soft_->indentation.energy_balance_error, 0.01);
    for (const auto& r : soft_->scratches) EXPECT_LT(r.energy_balance_error, 0.01) << r.load;
}

// The study's result does not depend on the thread count.
// The resolution object of a scratch (engine/src/model/resolution.hpp scratch_resolution_of): the
// groove's width in spacings, its depth in r_s, no estimated error (no rule holds for
// scratches yet) and the flag below 60 spheres across; wider grooves at higher loads.
TEST_F(ScratchLoads, ResolutionIsReportedAndFlagged) {
    double previous = 0;
    for (const auto& r : soft_->scratches) {
        const wearsim::Resolution& q = r.resolution;
        EXPECT_GT(q.spheres_across_contact, 1.0) << r.load;
        // the groove is a few spacings wide at the paper's lattice: well under 60
        EXPECT_LT(q.spheres_across_contact, 20.0) << r.load;
        EXPECT_GE(q.spheres_across_contact, previous) << r.load;
        previous = q.spheres_across_contact;
        EXPECT_DOUBLE_EQ(q.crater_depth_over_rs, r.steady_depth / 0.25e-3);
        EXPECT_TRUE(std::isnan(q.estimated_error));
        EXPECT_TRUE(q.under_resolved);
        EXPECT_EQ(q.sphere_radius, 0.25e-3);
        const std::string w = wearsim::scratch_resolution_warning(scene_c(12e-3), r);
        EXPECT_NE(w.find("surface.sphere_radius"), std::string::npos) << w;
    }
    // the threshold itself, on the rule
    const wearsim::Scene s = scene_c(12e-3);
    const double d = s.surface.spacing;
    const double rho_59 = 29.0 * d, rho_61 = 30.0 * d;  // N = 2 rho / d + 1 = 59, 61
    EXPECT_TRUE(wearsim::detail::scratch_resolution_of(s, rho_59 * rho_59, 1e-4).under_resolved);
    EXPECT_FALSE(wearsim::detail::scratch_resolution_of(s, rho_61 * rho_61, 1e-4).under_resolved);
}

TEST(ScratchStudy, OneThreadEqualsTwo) {
    wearsim::Scene s = scene_c(2e-3);
    s.scratch->loads = {2000, 5000};
    const auto one = wearsim::run_scratch_study(s, 1), two = wearsim::run_scratch_study(s, 2);
    for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(std::memcmp(&one.scratches[k].wear_rate, &two.scratches[k].wear_rate, 8), 0);
        EXPECT_EQ(std::memcmp(&one.scratches[k].steady_depth, &two.scratches[k].steady_depth, 8), 0);
    }
}

// Save, load and continue is bit-identical to not stopping, in either step loop: the fast
// loop's list is built anew around the loaded state, so this also checks that its sums do not
// depend on the list (slots by lattice site, engine/src/lattice/neighbour_list.hpp).
class SavedState : public ::testing::TestWithParam<wearsim::StepLoop> {};

TEST_P(SavedState, ContinuingAnIndentationIsBitIdentical) {
    wearsim::Scene s = scene_c(1e-3);
    s.execution.step_loop = GetParam();
    const auto straight = wearsim::run_indentation(s, {2000, 4000});
    ASSERT_EQ(straight.states.size(), 2u);
    const auto file = wearsim_test::temp_path("2kN.state");
    wearsim::write_state(file, straight.states[0]);
    const wearsim::SavedState at2 = wearsim::read_state(file);
    std::filesystem::remove(file);
    EXPECT_EQ(at2.load, 2000.0);
    EXPECT_EQ(at2.bytes, straight.states[0].bytes);
    const auto resumed = wearsim::run_indentation(s, {2000, 4000}, &at2);
    ASSERT_EQ(resumed.states.size(), 1u);  // 2 kN was reached before the resume point
    EXPECT_EQ(resumed.states[0].load, 4000.0);
    EXPECT_EQ(resumed.states[0].bytes, straight.states[1].bytes);
    EXPECT_EQ(resumed.steps, straight.steps);
    EXPECT_EQ(bits(resumed.final_load), bits(straight.final_load));
    EXPECT_EQ(bits(resumed.final_depth), bits(straight.final_depth));
    EXPECT_EQ(bits(resumed.wear_volume), bits(straight.wear_volume));
    // the last sample of the curves (the others are recorded every record_every steps of
    // each run, so at other steps), with the load-bearing areas
    ASSERT_FALSE(resumed.curve.empty());
    const auto &a = resumed.curve.back(), &b = straight.curve.back();
    ASSERT_EQ(a.step, b.step);
    EXPECT_EQ(bits(a.force_z), bits(b.force_z));
    EXPECT_EQ(bits(a.area_indented), bits(b.area_indented));
    EXPECT_EQ(bits(a.contact_area), bits(b.contact_area));
    EXPECT_EQ(bits(a.wear_volume), bits(b.wear_volume));
    EXPECT_EQ(bits(resumed.area_indented), bits(straight.area_indented));
    EXPECT_GT(resumed.area_indented, 0.0);
}

TEST_P(SavedState, ScratchFromAReadBackStateIsBitIdentical) {
    wearsim::Scene s = scene_c(1e-3);
    s.execution.step_loop = GetParam();
    const auto in = wearsim::run_indentation(s, {3000});
    const auto file = wearsim_test::temp_path("3kN.state");
    wearsim::write_state(file, in.states[0]);
    const auto a = wearsim::run_scratch(s, in.states[0]);
    const auto b = wearsim::run_scratch(s, wearsim::read_state(file));
    std::filesystem::remove(file);
    ASSERT_EQ(a.samples.size(), b.samples.size());
    for (std::size_t k = 0; k < a.samples.size(); ++k) {
        EXPECT_EQ(std::memcmp(&a.samples[k].depth, &b.samples[k].depth, 8), 0);
        EXPECT_EQ(std::memcmp(&a.samples[k].wear_volume, &b.samples[k].wear_volume, 8), 0);
    }
}

// A scratch on the unbounded lattice gives the paper patch's numbers bit for bit (its path
// stays inside the patch), and its states (which then list the stored spheres' sites) continue
// as the patch's do.
TEST_P(SavedState, UnboundedLatticeScratchesAsThePatch) {
    wearsim::Scene patch = scene_c(2e-3);
    patch.execution.step_loop = GetParam();
    wearsim::Scene open = patch;
    open.surface.rows.reset();
    open.surface.columns.reset();
    const auto in_patch = wearsim::run_indentation(patch, {5000});
    const auto in_open = wearsim::run_indentation(open, {5000});
    EXPECT_EQ(in_open.steps, in_patch.steps);
    EXPECT_EQ(std::memcmp(&in_open.final_depth, &in_patch.final_depth, 8), 0);
    EXPECT_LT(in_open.states[0].bytes.size(), in_patch.states[0].bytes.size() / 4);
    const auto a = wearsim::run_scratch(patch, in_patch.states[0]);
    const auto b = wearsim::run_scratch(open, in_open.states[0]);
    ASSERT_EQ(a.samples.size(), b.samples.size());
    for (std::size_t k = 0; k < a.samples.size(); ++k) {
        EXPECT_EQ(std::memcmp(&a.samples[k].depth, &b.samples[k].depth, 8), 0) << k;
        EXPECT_EQ(std::memcmp(&a.samples[k].force_x, &b.samples[k].force_x, 8), 0) << k;
        EXPECT_EQ(std::memcmp(&a.samples[k].wear_volume, &b.samples[k].wear_volume, 8), 0) << k;
        EXPECT_EQ(std::memcmp(&a.samples[k].area_lateral, &b.samples[k].area_lateral, 8), 0) << k;
    }
    EXPECT_EQ(std::memcmp(&a.wear_volume_added, &b.wear_volume_added, 8), 0);
    EXPECT_GT(a.wear_volume_added, 0.0);
    // a state of the unbounded lattice is not one of the patch
    EXPECT_THROW(wearsim::run_scratch(patch, in_open.states[0]), wearsim::RunError);
}

TEST_P(SavedState, ADamagedOrForeignStateIsRefused) {
    wearsim::Scene s = scene_c(1e-3);
    s.execution.step_loop = GetParam();
    auto in = wearsim::run_indentation(s, {1500});
    wearsim::SavedState cut = in.states[0];
    cut.bytes.resize(cut.bytes.size() / 2);
    EXPECT_THROW(wearsim::run_scratch(s, cut), wearsim::RunError);
    wearsim::Scene other = s;
    other.surface.rows = 181;  // another lattice
    other.surface.columns = 28;
    try {
        wearsim::run_scratch(other, in.states[0]);
        FAIL() << "expected RunError";
    } catch (const wearsim::RunError& e) {
        EXPECT_NE(std::string(e.what()).find("another lattice"), std::string::npos);
    }
    // a state of format version 2 (before both loops could continue one): a clear refusal
    wearsim::SavedState old = in.states[0];
    const std::size_t at = std::strlen("WEARSIM-STATE");
    const std::uint32_t v2 = 2;
    std::memcpy(old.bytes.data() + at, &v2, sizeof v2);
    try {
        wearsim::run_scratch(s, old);
        FAIL() << "expected RunError";
    } catch (const wearsim::RunError& e) {
        EXPECT_NE(std::string(e.what()).find("format version 2, written by an older wearsim"),
                  std::string::npos)
            << e.what();
    }
}

INSTANTIATE_TEST_SUITE_P(BothLoops, SavedState,
                         ::testing::Values(wearsim::StepLoop::neighbour_list,
                                           wearsim::StepLoop::reference),
                         loop_name);

// ---- the two step loops -------------------------------------------------------------------
//
// Indentation and scratch in the fast loop (run.step_loop = "neighbour_list", the default)
// against the reference loop ("reference"), as tests/test_step_loops.cpp does for impacts. Per
// contact both compute the same numbers (the same functions, kernels/batch.hpp and wear.hpp);
// the sums over the contacts (force, energies, the load-bearing areas) are formed in 8 lanes in
// the fast loop and in contact order in the reference, and the fast loop leaves out the spin
// terms, which are zeros for the indenter that never rotates. So the runs differ by rounding,
// which the indenter's free vertical motion carries along over 10^4-10^5 steps. Measured on the
// four cases below, the largest relative difference of any quantity checked (with the scales
// below) is 3.2e-12 at 5 kN and 4.7e-12 off axis (the normal force), 2.5e-11 at 21 kN (the
// wear volume) and 9.9e-11 without friction (the wear rate, a slope fitted to a small WV(x));
// every count of contacts and of flowing contacts at every sample is equal, and the
// indentation reaches its load at the same step. A flow decision that flipped would move one
// sphere by |V_z| dt or dz_x and WV by a_s dz, 2e-8 of WV or more in these runs, and a missed
// contact changes the force at the 1e-2 level: the bound 1e-9, the impacts', lies between.
constexpr double kLoopAgreement = 1e-9;

// The largest relative difference seen, and where.
struct Worst {
    double value = 0;
    std::string where;
    void check(const std::string& name, double fast, double ref, double scale) {
        const double r = std::abs(fast - ref) / (std::abs(ref) + scale);
        if (r > value) value = r, where = name;
        EXPECT_LE(r, kLoopAgreement) << name << ": fast " << fast << ", reference " << ref;
    }
};

void expect_loops_agree(const std::string& label, wearsim::Scene s) {
    s.execution.step_loop = wearsim::StepLoop::reference;
    const auto ref_in = wearsim::run_indentation(s, s.scratch->loads);
    const auto ref = wearsim::run_scratch(s, ref_in.states.at(0));
    s.execution.step_loop = wearsim::StepLoop::neighbour_list;
    const auto fast_in = wearsim::run_indentation(s, s.scratch->loads);
    const auto fast = wearsim::run_scratch(s, fast_in.states.at(0));
    ASSERT_GT(ref.wear_volume_added, 0.0) << "a scratch without wear would test little";

    // Scales for terms that can be ~0: the load for forces, the area a_s of one sphere, the
    // run's energy (total and external work), the wear volume so far.
    const double load = s.scratch->loads.at(0);
    const double a_s = std::sqrt(3.0) / 2.0 * s.surface.spacing * s.surface.spacing;
    Worst w;
    EXPECT_EQ(fast_in.steps, ref_in.steps);
    w.check("flow_onset_load", fast_in.flow_onset_load, ref_in.flow_onset_load, load);
    w.check("final_load", fast_in.final_load, ref_in.final_load, load);
    w.check("final_depth", fast_in.final_depth, ref_in.final_depth, 0.0);
    w.check("indentation wear_volume", fast_in.wear_volume, ref_in.wear_volume, 0.0);
    w.check("area_indented", fast_in.area_indented, ref_in.area_indented, a_s);
    ASSERT_EQ(fast_in.curve.size(), ref_in.curve.size());
    for (std::size_t k = 0; k < ref_in.curve.size(); ++k) {
        const auto &a = fast_in.curve[k], &b = ref_in.curve[k];
        ASSERT_EQ(a.step, b.step);
        w.check("indentation depth", a.depth, b.depth, s.surface.sphere_radius);
        w.check("indentation force_z", a.force_z, b.force_z, load);
        w.check("indentation area_indented", a.area_indented, b.area_indented, a_s);
        w.check("indentation contact_area", a.contact_area, b.contact_area, a_s);
        w.check("indentation wear_volume", a.wear_volume, b.wear_volume, ref_in.wear_volume);
        EXPECT_EQ(a.contacts, b.contacts) << "step " << a.step;
        EXPECT_EQ(a.flowing_vertical, b.flowing_vertical) << "step " << a.step;
    }
    ASSERT_EQ(fast.samples.size(), ref.samples.size());
    for (std::size_t k = 0; k < ref.samples.size(); ++k) {
        const auto &a = fast.samples[k], &b = ref.samples[k];
        ASSERT_EQ(a.step, b.step);
        const double energy = b.energy.total() + std::abs(b.energy.external_work);
        w.check("distance", a.distance, b.distance, 0.0);
        w.check("depth", a.depth, b.depth, 0.0);
        w.check("force_x", a.force_x, b.force_x, load);
        w.check("force_z", a.force_z, b.force_z, load);
        w.check("area_vertical", a.area_vertical, b.area_vertical, a_s);
        w.check("area_lateral", a.area_lateral, b.area_lateral, a_s);
        w.check("area_contact", a.area_contact, b.area_contact, a_s);
        w.check("wear_volume", a.wear_volume, b.wear_volume, 0.0);
        w.check("energy.kinetic", a.energy.kinetic_translational,
                b.energy.kinetic_translational, energy);
        w.check("energy.strain_normal", a.energy.strain_normal, b.energy.strain_normal, energy);
        w.check("energy.strain_tangential", a.energy.strain_tangential,
                b.energy.strain_tangential, energy);
        w.check("energy.friction", a.energy.friction, b.energy.friction, energy);
        w.check("energy.wear", a.energy.wear, b.energy.wear, energy);
        w.check("energy.external_work", a.energy.external_work, b.energy.external_work, energy);
        w.check("energy.stiffness_work", a.energy.stiffness_work, b.energy.stiffness_work,
                energy);
        EXPECT_EQ(a.contacts, b.contacts) << "step " << a.step;
        EXPECT_EQ(a.flowing_vertical, b.flowing_vertical) << "step " << a.step;
        EXPECT_EQ(a.flowing_lateral, b.flowing_lateral) << "step " << a.step;
    }
    w.check("wear_rate", fast.wear_rate, ref.wear_rate, 0.0);
    w.check("wear_volume_added", fast.wear_volume_added, ref.wear_volume_added, 0.0);
    w.check("steady_depth", fast.steady_depth, ref.steady_depth, 0.0);
    w.check("mean_lateral_force", fast.mean_lateral_force, ref.mean_lateral_force, load);
    w.check("scratch area_vertical", fast.area_vertical, ref.area_vertical, a_s);
    w.check("scratch area_lateral", fast.area_lateral, ref.area_lateral, a_s);
    w.check("contact_area", fast.contact_area, ref.contact_area, a_s);
    w.check("energy_balance_error", fast.energy_balance_error, ref.energy_balance_error, 1e-3);
    std::printf("%-24s WV/x fast %.17g reference %.17g; worst %.1e (%s); %.3f s against %.3f s\n",
                label.c_str(), fast.wear_rate, ref.wear_rate, w.value, w.where.c_str(),
                fast_in.wall_time + fast.wall_time, ref_in.wall_time + ref.wall_time);
}

TEST(ScratchStepLoops, FastLoopAgreesWithTheReferenceAt5kN) {
    expect_loops_agree("5 kN, 10 mm", scene_c(10e-3));
}

// No friction: the loops without a tangential law (kernels/contact.hpp NoTangential); the
// scratch then wears little (F_x comes from the normal forces only).
TEST(ScratchStepLoops, FastLoopAgreesWithTheReferenceWithoutFriction) {
    wearsim::Scene s = scene_c(10e-3);
    s.surface.friction = 0.0;
    expect_loops_agree("5 kN frictionless, 10 mm", s);
}

// 21 kN (Fig. 9): most contacts flow laterally (A_L,LB ~ 15 mm^2), the indenter sinks 400 um.
TEST(ScratchStepLoops, FastLoopAgreesWithTheReferenceAt21kN) {
    wearsim::Scene s = scene_c(6e-3);
    s.scratch->loads = {21000};
    s.indentation->aim = {-20e-3, 0.0};
    s.scratch->record_every = 200;
    expect_loops_agree("21 kN, 6 mm", s);
}

// Off the lattice's symmetry lines: the contacts are not mirror pairs.
TEST(ScratchStepLoops, FastLoopAgreesWithTheReferenceOffAxis) {
    wearsim::Scene s = scene_c(10e-3);
    s.scratch->loads = {2000};
    s.indentation->aim = {0.17e-3, -0.09e-3};
    expect_loops_agree("2 kN off axis, 10 mm", s);
}

// A state saved by one loop goes on in the other (format 3 holds what both need: the pending
// moves per sphere and their sums), agreeing with the other loop's own run as the loops agree.
TEST(ScratchStepLoops, EitherLoopGoesOnFromTheOthersState) {
    using wearsim::StepLoop;
    wearsim::Scene s = scene_c(2e-3);
    for (const StepLoop saver : {StepLoop::reference, StepLoop::neighbour_list}) {
        const StepLoop other =
            saver == StepLoop::reference ? StepLoop::neighbour_list : StepLoop::reference;
        s.execution.step_loop = saver;
        const auto saved = wearsim::run_indentation(s, {2000, 4000});
        s.execution.step_loop = other;
        const auto own = wearsim::run_indentation(s, {2000, 4000});
        const auto resumed = wearsim::run_indentation(s, {2000, 4000}, &saved.states[0]);
        EXPECT_EQ(resumed.steps, own.steps);
        EXPECT_NEAR(resumed.final_load, own.final_load, kLoopAgreement * own.final_load);
        EXPECT_NEAR(resumed.final_depth, own.final_depth, kLoopAgreement * own.final_depth);
        EXPECT_NEAR(resumed.wear_volume, own.wear_volume, kLoopAgreement * own.wear_volume);
        const auto a = wearsim::run_scratch(s, saved.states[1]);
        const auto b = wearsim::run_scratch(s, own.states[1]);
        ASSERT_GT(b.wear_volume_added, 0.0);
        EXPECT_NEAR(a.wear_volume_added, b.wear_volume_added, kLoopAgreement * b.wear_volume_added);
        EXPECT_NEAR(a.steady_depth, b.steady_depth, kLoopAgreement * b.steady_depth);
        EXPECT_NEAR(a.mean_lateral_force, b.mean_lateral_force,
                    kLoopAgreement * b.mean_lateral_force);
        EXPECT_NEAR(a.samples.back().energy.wear, b.samples.back().energy.wear,
                    kLoopAgreement * b.samples.back().energy.total());
    }
}

// A state file carries a checksum (FNV-1a over every byte before it): one flipped bit
// anywhere, even in a number that would still parse (a sphere's height), is refused, by
// read_state and by run_scratch, with a message naming the damage.
TEST(SavedState, AFlippedBitIsRefusedByTheChecksum) {
    const wearsim::Scene s = scene_c(1e-3);
    const auto in = wearsim::run_indentation(s, {1500});
    const wearsim::SavedState& good = in.states.at(0);
    const auto file = wearsim_test::temp_path("flip.state");
    for (const std::size_t at : {good.bytes.size() / 2, good.bytes.size() - 1, std::size_t{40}}) {
        wearsim::SavedState bad = good;
        bad.bytes[at] ^= 0x10;
        try {
            wearsim::run_scratch(s, bad);
            FAIL() << "a state with byte " << at << " changed was accepted";
        } catch (const wearsim::RunError& e) {
            EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
        }
        wearsim::write_state(file, bad);
        EXPECT_THROW(wearsim::read_state(file), wearsim::RunError) << at;
    }
    std::filesystem::remove(file);
    wearsim::SavedState cut = good;  // the trailer alone missing
    cut.bytes.resize(cut.bytes.size() - 8);
    EXPECT_THROW(wearsim::run_scratch(s, cut), wearsim::RunError);
}

// A well-formed state (its checksum matching) that holds a NaN is refused, not scratched to NaN
// results (found by tests/fuzz/fuzz_state with a NaN sphere height; here the time, at a fixed
// offset: magic 13, version, byte order, rows, columns 4 each, 4 + 2 doubles, 5 vectors, step).
TEST(SavedState, ANonFiniteNumberIsRefused) {
    const wearsim::Scene s = scene_c(1e-3);
    const auto in = wearsim::run_indentation(s, {1500});
    wearsim::SavedState bad = in.states.at(0);
    const double nan = std::nan("");
    std::memcpy(bad.bytes.data() + 13 + 4 * 4 + 6 * 8 + 15 * 8 + 8, &nan, 8);
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (std::size_t k = 0; k < bad.bytes.size() - 8; ++k) h = (h ^ bad.bytes[k]) * 0x100000001b3ULL;
    std::memcpy(bad.bytes.data() + bad.bytes.size() - 8, &h, 8);
    try {
        wearsim::run_scratch(s, bad);
        FAIL() << "a state holding a NaN was accepted";
    } catch (const wearsim::RunError& e) {
        EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
    }
}

// The inputs that found bugs in the state reader when fuzzed (tests/fuzz/corpus/state/
// regression_*: a mode byte, bit 0 = rewrite the checksum, bit 1 = the unbounded lattice, then
// the file; tests/fuzz/fuzz_state.cpp): a state of an unbounded lattice listing no spheres (a
// memcpy to a null pointer) and one listing 2e9 (a 15 GB allocation). Each is refused or runs,
// under the sanitizer build too.
// A fuzz input of tests/fuzz/corpus/state (fuzz_state's format: a mode byte, bit 0 rewrite the
// checksum trailer, bit 1 the unbounded lattice; then the file) scratched from on its scene.
wearsim::ScratchResult scratch_from_fuzz_input(const std::filesystem::path& input) {
    std::ifstream scene_file(WEARSIM_SOURCE_DIR "/tests/cli/tiny_scratch.toml");
    const std::string patch_text{std::istreambuf_iterator<char>(scene_file), {}};
    std::ifstream in(input, std::ios::binary);
    std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), {}};
    if (bytes.empty()) throw std::runtime_error("empty fuzz input " + input.string());
    const std::uint8_t mode = bytes.front();
    bytes.erase(bytes.begin());
    if ((mode & 1) && bytes.size() >= 8) {
        std::uint64_t h = 0xcbf29ce484222325ULL;
        for (std::size_t k = 0; k < bytes.size() - 8; ++k) h = (h ^ bytes[k]) * 0x100000001b3ULL;
        std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
    }
    std::string text = patch_text;
    if (mode & 2)
        for (const std::string line : {"rows = 41\n", "columns = 21\n"})
            text.erase(text.find(line), line.size());
    const wearsim::Scene s = wearsim::parse_scene(
        text, {{"scratch.distance", "\"0.05 mm\""}, {"scratch.loads", "[\"20 N\", \"300 N\"]"}});
    const auto file = wearsim_test::temp_path("fuzz.state");
    std::ofstream(file, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    struct Remove {
        std::filesystem::path f;
        ~Remove() { std::filesystem::remove(f); }
    } remove{file};
    return wearsim::run_scratch(s, wearsim::read_state(file));
}

TEST(SavedState, FuzzRegressionsAreRefusedOrRun) {
    const std::filesystem::path dir = WEARSIM_SOURCE_DIR "/tests/fuzz/corpus/state";
    int seen = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (!entry.path().filename().string().starts_with("regression_")) continue;
        ++seen;
        try {
            const wearsim::ScratchResult r = scratch_from_fuzz_input(entry.path());
            EXPECT_TRUE(std::isfinite(r.wear_volume_added)) << entry.path();
            for (const wearsim::ScratchSample& x : r.samples)
                EXPECT_TRUE(std::isfinite(x.wear_volume) && std::isfinite(x.depth)) << entry.path();
        } catch (const wearsim::RunError&) {
        }
    }
    EXPECT_GE(seen, 2);
}

// A well-formed state (its checksum rewritten) whose wear sums are huge, finite numbers: the
// scratch from it overflowed them to NaN and returned NaN wear volumes without a word (found by
// fuzz_state in CI). The step's non-finite guard now covers the applied wear.
TEST(SavedState, HugeWearSumsStopWithTheNonFiniteGuard) {
    try {
        scratch_from_fuzz_input(WEARSIM_SOURCE_DIR "/tests/fuzz/corpus/state/regression_huge_wear_sums");
        FAIL() << "expected RunError";
    } catch (const wearsim::RunError& e) {
        EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
    }
}

// ---- bad input of a scratch scene --------------------------------------------------------

const char* kScratchScene = R"(
[surface]
sphere_radius = "0.25 mm"
spacing = "0.6 mm"
rows = 179
columns = 28
hardness = "1.7 GPa"
youngs_modulus = "200 GPa"
poisson_ratio = 0.3
friction = 0.5
shear_hardness_ratio = 0.25
[projectile]
radius = "1 cm"
density = "8 g/cm^3"
[indentation]
speed = "1 mm/s"
dt = "2 us"
[scratch]
loads = ["2 kN", "5 kN"]
speed = "0.2 m/s"
distance = "10 mm"
[run]
dt = "1 us"
)";

std::string error_of(const std::vector<wearsim::Override>& o, std::string* key = nullptr) {
    try {
        wearsim::parse_scene(kScratchScene, o);
    } catch (const wearsim::InputError& e) {
        if (key) *key = e.key();
        return e.what();
    }
    return "";
}

TEST(ScratchScene, ParsesWithUnits) {
    const wearsim::Scene s = wearsim::parse_scene(kScratchScene);
    ASSERT_EQ(s.kind(), wearsim::SceneKind::scratch);
    EXPECT_EQ(s.scratch->loads, (std::vector<double>{2000, 5000}));
    EXPECT_DOUBLE_EQ(*s.scratch->distance, 0.01);
    EXPECT_DOUBLE_EQ(*s.indentation->dt, 2e-6);
    EXPECT_DOUBLE_EQ(s.indentation->speed, 1e-3);
}

TEST(ScratchScene, BadInputNamesTheKey) {
    std::string key;
    EXPECT_NE(error_of({{"scratch.speed", "\"0 m/s\""}}, &key).find("> 0"), std::string::npos);
    EXPECT_EQ(key, "scratch.speed");
    EXPECT_NE(error_of({{"indentation.speed", "\"-1 mm/s\""}}, &key).find("> 0"), std::string::npos);
    EXPECT_EQ(key, "indentation.speed");
    EXPECT_NE(error_of({{"scratch.distance", "\"60 mm\""}}, &key).find("stays on the patch"),
              std::string::npos);
    EXPECT_EQ(key, "scratch.distance");
    EXPECT_NE(error_of({{"scratch.duration", "\"0.1 s\""}}, &key).find("exactly one of"),
              std::string::npos);
    EXPECT_NE(error_of({{"impact.speed", "\"35 m/s\""}}, &key).find("no [impact] table"),
              std::string::npos);
    EXPECT_NE(error_of({{"scratch.loads", "[\"2 mm\"]"}}, &key).find("force"), std::string::npos);
    EXPECT_EQ(key, "scratch.loads");
    EXPECT_EQ(error_of({{"scratch.fit_window", "[\"10 mm\", \"12 mm\"]"}}, &key),
              "scratch.fit_window = [0.01 m, 0.012 m]: expected a window that starts before the "
              "scratch ends, at 0.01 m (scratch.distance)");
    EXPECT_EQ(error_of({{"scratch.loads", "[\"2 kN\", \"5 kN\", \"2000 N\"]"}}, &key),
              "scratch.loads = 2000 N: expected distinct loads (2000 N is given twice)");
    EXPECT_NE(error_of({{"wear.flow_rule", "\"return_map\""}}, &key).find("does not converge"),
              std::string::npos);
    EXPECT_EQ(key, "wear.flow_rule");
}

TEST(ScratchScene, ALoadTheIndentationNeverReachesIsBadInput) {
    wearsim::Scene s = wearsim::parse_scene(kScratchScene, {{"run.max_steps", "2000"}});
    try {
        wearsim::run_indentation(s, {5000});
        FAIL() << "expected InputError";
    } catch (const wearsim::InputError& e) {
        EXPECT_EQ(e.key(), "scratch.loads");
        EXPECT_NE(std::string(e.what()).find("a load the indentation reaches"), std::string::npos);
    }
}

TEST(ScratchScene, ShearHardnessRatioAboveFrictionIsWarned) {
    const wearsim::Scene s =
        wearsim::parse_scene(kScratchScene, {{"surface.shear_hardness_ratio", "0.6"}});
    const auto w = wearsim::scene_warnings(s);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("Sec. 3.1"), std::string::npos);
    EXPECT_TRUE(wearsim::scene_warnings(wearsim::parse_scene(kScratchScene)).empty());
}

}  // namespace
