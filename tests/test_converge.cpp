// Error against run time (wearsim/converge.hpp): the dt ladder of the paper's flow rule shows
// its first order, errors fall along the ladder, and the study does not depend on threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "paper_scenes.hpp"
#include "wearsim/converge.hpp"

namespace {

TEST(Converge, TimeStepLadderOfTheFig4SceneIsFirstOrder) {
    wearsim::Scene s = wearsim::test::fig4_normal();
    s.run.dt.reset();
    s.run.tolerance = 1e-2;  // dt0 = 9.3 ns: a coarse, fast ladder
    wearsim::ConvergeOptions o;
    o.dt_levels = 4;
    o.resolution_levels = 0;
    const wearsim::ConvergeStudy c = wearsim::run_convergence(s, o);
    ASSERT_EQ(c.dt.rungs.size(), 4u);
    for (const auto& r : c.dt.rungs)
        std::printf("dt %.3g s: WV %.6e, error %.2e\n", r.dt, r.wear_volume, r.error_wear_volume);
    std::printf("observed order %.3f, Richardson %d\n", c.dt.observed_order, c.dt.richardson);
    EXPECT_TRUE(c.dt.richardson);
    // the explicit flow rule is first order in dt; this coarse ladder is not yet asymptotic
    // (measured 1.47), hence the wide band
    EXPECT_GT(c.dt.observed_order, 0.6);
    EXPECT_LT(c.dt.observed_order, 1.6);
    for (std::size_t k = 1; k < c.dt.rungs.size(); ++k)
        EXPECT_LT(c.dt.rungs[k].error_wear_volume, c.dt.rungs[k - 1].error_wear_volume);
    EXPECT_LT(c.dt.rungs.front().error_wear_volume, 1e-2);  // the tolerance asked for
    EXPECT_DOUBLE_EQ(c.dt.rungs[1].dt, 0.5 * c.dt.rungs[0].dt);
}

TEST(Converge, AimAveragedLaddersDoNotDependOnTheThreadCount) {
    wearsim::Scene s = wearsim::test::fig5_oblique(45);
    s.run.dt.reset();
    wearsim::ConvergeOptions o;
    o.dt_levels = 2;
    o.resolution_levels = 2;
    o.aims = 4;
    o.threads = 1;
    const wearsim::ConvergeStudy one = wearsim::run_convergence(s, o);
    o.threads = 2;
    const wearsim::ConvergeStudy two = wearsim::run_convergence(s, o);
    for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(std::memcmp(&one.dt.rungs[k].wear_volume, &two.dt.rungs[k].wear_volume, 8), 0);
        EXPECT_EQ(std::memcmp(&one.resolution.rungs[k].wear_volume,
                              &two.resolution.rungs[k].wear_volume, 8), 0);
    }
    // the finer lattice keeps the patch: rows and columns grow by sqrt(2)
    EXPECT_EQ(one.resolution.rungs[1].rows, 253);
    EXPECT_EQ(one.resolution.rungs[1].columns, 40);
    EXPECT_NEAR(one.resolution.rungs[1].sphere_radius, 0.25e-3 / std::sqrt(2.0), 1e-15);
}

}  // namespace
