// ARCHITECTURE.md's recipe for a new contact or wear law, proved on a law that exists only in
// this file: a Hooke normal law F_n = k delta. It is not in the registry (wearsim/models.hpp)
// and no engine file knows it; it runs in both step loops through the engine's own impact run
// (engine/src/protocols/impact_run.hpp run_impact_with, which engine/src/step/dispatch.hpp with_laws calls
// for the registered laws).
//
// The check is the closed form of a linear spring: a particle that hits one sphere head on,
// below the flow cap and without friction, is a mass on a spring k while in contact, so it
// stays in contact for pi sqrt(m/k) (half a period), reaches delta_max = V sqrt(m/k), and
// leaves with its speed (COR 1): t_c = pi delta_max / V. A Hertz spring reaching the same
// depth would stay 2.9432 delta_max / V (docs/model.md section 6), 6 % less, far outside the
// tolerances below; the engine's own Hertz law on this scene is further off still (last test).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "protocols/impact_run.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/kernels/simd.hpp"
#include "wearsim/kernels/wear.hpp"

namespace {

namespace k = wearsim::kernels;

// Step 1 of the recipe: the evaluator, the three member templates of a normal law.
struct HookeNormal {
    double stiffness_constant;  // k [N/m]
    template <class V>
    V force(V delta) const { return stiffness_constant * delta; }
    template <class V>
    V stiffness(V) const { return k::splat<V>(stiffness_constant); }
    template <class V>
    V strain_energy(V delta) const { return 0.5 * stiffness_constant * delta * delta; }
};

// One particle of R_p = r_s on a lattice of spacing 2.4 r_s: its neighbours are 0.6 mm away
// horizontally and the reach is 0.5 mm, so only the sphere under it is ever touched.
wearsim::Scene one_sphere_scene() {
    wearsim::Scene s;
    s.surface.rows = 15;
    s.surface.columns = 15;
    s.surface.hardness = 1e15;  // the cap a_s H is ~1e8 N: never reached, nothing flows
    s.projectile.radius = 0.25e-3;
    s.impact.speed = 1.0;
    s.impact.angle = std::numbers::pi / 2;
    s.model.tangential = wearsim::TangentialLaw::none;
    s.run.dt = 10e-9;
    return s;
}

constexpr double kSpring = 5e5;  // k [N/m]: delta_max ~ 1 um, contact time ~ 3.2 us

wearsim::ImpactResult run_hooke(wearsim::Scene s, wearsim::StepLoop loop) {
    s.execution.step_loop = loop;
    wearsim::validate(s);
    using Laws = wearsim::detail::ContactLaws<HookeNormal, k::NoTangential, k::PaperFlow>;
    std::unique_ptr<wearsim::detail::ImpactStorage> storage;
    return wearsim::detail::run_impact_with(s, storage, Laws{{kSpring}, {}, {}}, nullptr);
}

TEST(NewLawRecipe, HookeNormalLawRunsInBothStepLoopsWithTheSpringsClosedForms) {
    const wearsim::Scene s = one_sphere_scene();
    const double m = wearsim::particle_mass(s);
    const double omega = std::sqrt(kSpring / m);
    const double dt = *s.run.dt;
    ASSERT_LT(omega * dt, 0.02);  // ~160 steps per half period

    for (const auto loop : {wearsim::StepLoop::neighbour_list, wearsim::StepLoop::reference}) {
        SCOPED_TRACE(loop == wearsim::StepLoop::reference ? "reference loop" : "fast loop");
        const wearsim::ImpactResult r = run_hooke(s, loop);
        EXPECT_EQ(r.max_contacts, 1);
        EXPECT_EQ(r.wear_volume, 0.0);
        // The contact time is counted in whole steps: the first and the last step in contact
        // each lie within a step of the true start and end, so |error| <= 2 dt.
        EXPECT_NEAR(r.contact_time, std::numbers::pi / omega, 2 * dt);
        // The deepest point is sampled once per step, within dt/2 of the turning point, where
        // delta = delta_max cos(omega t) is within (omega dt / 2)^2 / 2 = 5e-5 of delta_max;
        // Verlet's amplitude error is of the same order, (omega dt)^2 / 8: 2e-4 covers both
        // (measured: 1e-5).
        const double delta_max = s.impact.speed / omega;
        EXPECT_NEAR(r.max_depth, delta_max, 2e-4 * delta_max);
        // Velocity Verlet on a linear spring conserves a shadow energy that differs from the
        // true one by O((omega dt)^2) = 4e-4 relative, and the force switches on and off
        // between steps, an impulse error of the same order (measured: COR - 1 = 1.2e-5,
        // balance 2.4e-5).
        const double verlet = (omega * dt) * (omega * dt);
        EXPECT_NEAR(r.cor, 1.0, verlet);
        EXPECT_LT(r.energy_balance_error_max, verlet);  // the law's own strain energy closes it
    }
    // Both loops run the law's one source: with one contact there is no sum to reorder.
    const auto fast = run_hooke(s, wearsim::StepLoop::neighbour_list);
    const auto ref = run_hooke(s, wearsim::StepLoop::reference);
    EXPECT_EQ(fast.steps, ref.steps);
    EXPECT_EQ(fast.cor, ref.cor);
    EXPECT_EQ(fast.max_depth, ref.max_depth);
}

// The registered law (Hertz) on the same scene is not the spring: its contact time is
// 2.9432 delta_max / V with its own delta_max (docs/model.md section 6). This is what the
// test above would see if the engine ignored the evaluator it was given.
TEST(NewLawRecipe, TheRegisteredHertzLawDiffersOnTheSameScene) {
    const wearsim::Scene s = one_sphere_scene();
    const wearsim::ImpactResult hertz = wearsim::run_impact(s);
    const double omega = std::sqrt(kSpring / wearsim::particle_mass(s));
    EXPECT_GT(std::abs(hertz.contact_time - std::numbers::pi / omega), 20 * *s.run.dt);
}

}  // namespace
