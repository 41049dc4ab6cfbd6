// ARCHITECTURE.md's recipe for a new contact or wear law, proved on a law that exists only in
// this file: a Hooke normal law F_n = k delta. No engine file knows it. The test registers its
// name and its evaluator (engine/src/model/normal_laws.hpp register_normal_law, engine/src/step/dispatch.hpp
// LawRegistry), and from then on a scene text with contact.normal = "hooke" loads, dt = "auto"
// and the resolution rule ask the law (its contact time, its overlap at a force, its stiffness),
// and the engine's own entry points, instantiated with a registry that lists the law, run an
// impact and a scratch study with it in both step loops.
//
// The checks are the closed forms of a linear spring. A particle that hits one sphere head on,
// below the flow cap and without friction, is a mass on a spring k while in contact, so it
// stays in contact for pi sqrt(m/k) (half a period), reaches delta_max = V sqrt(m/k), and
// leaves with its speed (COR 1). An indenter pressed on one sphere carries F = k delta, and
// under a constant load F rests at delta = F/k. A Hertz spring differs on every one of these
// (the last tests): if the dispatch or dt = "auto" used Hertz, they would fail.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "protocols/impact_run.hpp"
#include "protocols/scratch_run.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/kernels/simd.hpp"
#include "wearsim/kernels/wear.hpp"
#include "wearsim/scene_file.hpp"
#include "wearsim/scratch.hpp"

namespace {

namespace k = wearsim::kernels;

constexpr double kSpring = 5e5;  // k [N/m]: delta_max ~ 1 um, contact time ~ 3.2 us

// Step 1 of the recipe: the evaluator. The step loops call force, stiffness and strain_energy
// (templates on the value type: a double, or a vector of candidates); dt = "auto", the
// resolution rule and the half-space call overlap_at, contact_time and stiffness_over_secant.
struct HookeNormal {
    double stiffness_constant;  // k [N/m]
    template <class V>
    V force(V delta) const { return stiffness_constant * delta; }
    template <class V>
    V stiffness(V) const { return k::splat<V>(stiffness_constant); }
    template <class V>
    V strain_energy(V delta) const { return 0.5 * stiffness_constant * delta * delta; }

    double overlap_at(double force) const { return force / stiffness_constant; }
    // half a period of the mass on the spring, whatever the speed
    double contact_time(double mass, double) const {
        return std::numbers::pi * std::sqrt(mass / stiffness_constant);
    }
    double stiffness_over_secant(double) const { return 1.0; }
};

// Step 2: its registry row as a type, the name a scene gives it and how a scene builds it.
struct HookeLaw {
    static constexpr std::string_view name = "hooke";
    static constexpr std::string_view description = "a linear spring, F_n = k delta (a test's)";
    static HookeNormal make(const wearsim::Scene&, const wearsim::ContactMaterial&) {
        return {kSpring};
    }
};

// Step 3: the dispatch that knows it; the library's own entry points use LawRegistry<>.
using Registry = wearsim::detail::LawRegistry<HookeLaw>;

wearsim::NormalLaw hooke() {
    static const wearsim::NormalLaw law = wearsim::detail::register_normal_law<HookeLaw>();
    return law;
}

// One particle of R_p = r_s on a lattice of spacing 2.4 r_s: its neighbours are 0.6 mm away
// horizontally and the reach is 0.5 mm, so only the sphere under it is ever touched. The cap
// a_s H is ~1e8 N: never reached, nothing flows.
constexpr const char* kSurface = R"(
[surface]
sphere_radius = "0.25 mm"
spacing = "0.6 mm"
rows = 15
columns = 15
hardness = "1e15 Pa"
youngs_modulus = "200 GPa"
poisson_ratio = 0.3
friction = 0.5
shear_hardness_ratio = 0.25

[projectile]
radius = "0.25 mm"
density = "8 g/cm^3"

[contact]
normal = "hooke"
tangential = "none"

[run]
dt = "auto"
)";

wearsim::Scene impact_scene(const char* loop) {
    hooke();
    return wearsim::parse_scene(std::string(kSurface) + R"(
[impact]
speed = "1 m/s"
angle = "90 deg"
)", {{"run.step_loop", std::string("\"") + loop + "\""}});
}

// The indenter is the same particle, aimed at the origin sphere; the load 0.5 N presses it
// 1 um; the scratch goes 0.5 um, along which the geometry changes the depth by 2.5e-10 m.
wearsim::Scene scratch_scene(const char* loop) {
    hooke();
    return wearsim::parse_scene(std::string(kSurface) + R"(
[indentation]
speed = "1 mm/s"

[scratch]
loads = ["0.5 N"]
speed = "0.1 mm/s"
distance = "0.5 um"
)", {{"run.step_loop", std::string("\"") + loop + "\""}});
}

// Entries a registration refuses: another entry of the name, an entry of the registry's name.
struct Impostor : HookeLaw {};
struct NamedHertz : HookeLaw {
    static constexpr std::string_view name = "hertz";
};

wearsim::ImpactResult run_impact_in(const wearsim::Scene& s) {
    std::unique_ptr<wearsim::detail::ImpactStorage> storage;
    return wearsim::detail::run_impact_in<Registry>(s, storage, nullptr);
}

TEST(NewLawRecipe, TheRegisteredNameLoadsAndEchoes) {
    const wearsim::Scene s = impact_scene("neighbour_list");
    EXPECT_EQ(s.model.normal, hooke());
    EXPECT_NE(s.model.normal, wearsim::NormalLaw::hertz);
    const std::string echo = wearsim::scene_to_toml(s);
    EXPECT_NE(echo.find("normal = \"hooke\""), std::string::npos) << echo;
    EXPECT_EQ(wearsim::parse_scene(echo), s);
    // a second registration is the same law; the registry's own name is not a program's
    EXPECT_EQ(wearsim::detail::register_normal_law<HookeLaw>(), hooke());
    EXPECT_THROW(wearsim::detail::register_normal_law<Impostor>(), std::logic_error);
    EXPECT_THROW(wearsim::detail::register_normal_law<NamedHertz>(), std::logic_error);
    // a name nobody registered is refused, and the message lists the registered ones
    try {
        wearsim::parse_scene(std::string(kSurface) + "[impact]\nspeed = \"1 m/s\"\nangle = \"90 deg\"\n",
                             {{"contact.normal", "\"hookee\""}});
        ADD_FAILURE() << "no InputError";
    } catch (const wearsim::InputError& e) {
        EXPECT_EQ(e.key(), "contact.normal");
        EXPECT_NE(e.expected().find("\"hooke\""), std::string::npos) << e.what();
    }
}

// The library's entry points know Hertz alone (LawRegistry<>): they refuse the registered
// name rather than run it as Hertz.
TEST(NewLawRecipe, TheLibrarysOwnEntryPointsRefuseItRatherThanRunHertz) {
    const auto refuses = [](auto&& run) {
        try {
            run();
            ADD_FAILURE() << "no InputError";
        } catch (const wearsim::InputError& e) {
            EXPECT_EQ(e.key(), "contact.normal");
            EXPECT_EQ(e.value(), "\"hooke\"");
        }
    };
    refuses([] { wearsim::run_impact(impact_scene("neighbour_list")); });
    refuses([] { wearsim::run_impact(impact_scene("reference")); });
    refuses([] { wearsim::run_scratch_study(scratch_scene("neighbour_list")); });
}

// dt = "auto" and the resolution rule, through the law: the contact-time term is
// pi sqrt(m/k) / 1000 (the flow term, tol a_s H / k / V, is ~1e5 s), the flow overlap a_s H / k.
TEST(NewLawRecipe, DtAutoAndTheFlowOverlapAskTheLaw) {
    const wearsim::Scene s = impact_scene("neighbour_list");
    const double m = wearsim::particle_mass(s);
    EXPECT_DOUBLE_EQ(wearsim::auto_time_step(s), std::numbers::pi * std::sqrt(m / kSpring) / 1000);
    EXPECT_EQ(wearsim::flow_overlap(s),
              k::lattice_area_per_sphere(s.surface.spacing) * s.surface.hardness / kSpring);
    // a scratch's step is its stability term 0.25 / omega, omega = sqrt(k / m) on one contact
    const wearsim::Scene sc = scratch_scene("neighbour_list");
    EXPECT_NEAR(wearsim::auto_time_step(sc), 0.25 * std::sqrt(m / kSpring),
                1e-14 * std::sqrt(m / kSpring));
}

TEST(NewLawRecipe, AnImpactWithDtAutoMeetsTheSpringsClosedFormsInBothStepLoops) {
    for (const char* loop : {"neighbour_list", "reference"}) {
        SCOPED_TRACE(loop);
        const wearsim::Scene s = impact_scene(loop);
        const double m = wearsim::particle_mass(s);
        const double omega = std::sqrt(kSpring / m);
        const wearsim::ImpactResult r = run_impact_in(s);
        // dt = "auto": the contact-time term, the law's half period over 1000
        EXPECT_EQ(r.dt, wearsim::auto_time_step(s));
        EXPECT_DOUBLE_EQ(r.dt, std::numbers::pi / omega / 1000);
        const double dt = r.dt;
        ASSERT_LT(omega * dt, 0.004);  // 1000 steps per half period
        EXPECT_EQ(r.max_contacts, 1);
        EXPECT_EQ(r.wear_volume, 0.0);
        // The contact time is counted in whole steps: the first and the last step in contact
        // each lie within a step of the true start and end, so |error| <= 2 dt.
        EXPECT_NEAR(r.contact_time, std::numbers::pi / omega, 2 * dt);
        // The deepest point is sampled once per step, within dt/2 of the turning point, where
        // delta = delta_max cos(omega t) is within (omega dt / 2)^2 / 2 = 1.3e-6 of delta_max;
        // Verlet's amplitude error is of the same order, (omega dt)^2 / 8: 1e-5 covers both.
        const double delta_max = s.impact.speed / omega;
        EXPECT_NEAR(r.max_depth, delta_max, 1e-5 * delta_max);
        // Velocity Verlet on a linear spring conserves a shadow energy that differs from the
        // true one by O((omega dt)^2) relative, and the force switches on and off between
        // steps, an impulse error of the same order.
        const double verlet = (omega * dt) * (omega * dt);
        EXPECT_NEAR(r.cor, 1.0, verlet);
        EXPECT_LT(r.energy_balance_error_max, verlet);  // the law's own strain energy closes it
        // the resolution rule's estimate is capped: the flow overlap a_s H / k is ~600 m
        EXPECT_EQ(r.resolution.estimated_error, 1.0);
    }
    // Both loops run the law's one source: with one contact there is no sum to reorder.
    const auto fast = run_impact_in(impact_scene("neighbour_list"));
    const auto ref = run_impact_in(impact_scene("reference"));
    EXPECT_EQ(fast.steps, ref.steps);
    EXPECT_EQ(fast.cor, ref.cor);
    EXPECT_EQ(fast.max_depth, ref.max_depth);
}

TEST(NewLawRecipe, AScratchStudyWithDtAutoMeetsTheSpringsClosedFormsInBothStepLoops) {
    for (const char* loop : {"neighbour_list", "reference"}) {
        SCOPED_TRACE(loop);
        const wearsim::Scene s = scratch_scene(loop);
        const double m = wearsim::particle_mass(s);
        const double load = s.scratch->loads[0];
        const wearsim::ScratchStudy study =
            wearsim::detail::run_scratch_study_in<Registry>(s, 1);
        const wearsim::IndentationResult& ind = study.indentation;
        // dt = "auto": the stability term 0.25 sqrt(m / k) of the law's one contact
        EXPECT_EQ(ind.dt, wearsim::auto_time_step(s));
        EXPECT_NEAR(ind.dt, 0.25 * std::sqrt(m / kSpring), 1e-14 * std::sqrt(m / kSpring));
        // F_z = k depth on the one sphere under the indenter, at every sample in contact
        int in_contact = 0;
        for (const wearsim::IndentationSample& c : ind.curve) {
            if (c.contacts == 0) continue;
            ++in_contact;
            EXPECT_EQ(c.contacts, 1);
            EXPECT_NEAR(c.force_z, kSpring * c.depth, 1e-9 * load) << "step " << c.step;
        }
        EXPECT_GT(in_contact, 50);
        EXPECT_EQ(ind.wear_volume, 0.0);
        ASSERT_EQ(study.scratches.size(), 1u);
        const wearsim::ScratchResult& r = study.scratches[0];
        EXPECT_EQ(r.dt, ind.dt);
        // Under the constant load the indenter rests at F/k: it starts there to within the
        // indentation's last step (F_z first reached the load at most v dt deeper) and the
        // scratch's horizontal offset x deepens it by about x^2 / (2 (R_p + r_s)).
        const double reach = s.projectile.radius + s.surface.sphere_radius;
        const double bound = s.indentation->speed * ind.dt +
                             *s.scratch->distance * *s.scratch->distance / reach;
        ASSERT_GT(r.samples.size(), 20u);
        for (const wearsim::ScratchSample& x : r.samples) {
            EXPECT_EQ(x.contacts, 1);
            EXPECT_NEAR(x.depth, load / kSpring, bound) << "step " << x.step;
        }
        EXPECT_NEAR(r.steady_depth, load / kSpring, bound);
        EXPECT_LT(bound, 1e-3 * load / kSpring);
        EXPECT_EQ(r.wear_volume_added, 0.0);
        EXPECT_LT(r.energy_balance_error, 1e-3);
    }
}

// The registered law (Hertz) on the same scenes, through the same entry points: the dispatch
// chooses by the scene's name. Its contact time is 2.9432 delta_max / V with its own delta_max
// (docs/model.md section 6), its indenter sinks to (F / (4/3 E* sqrt(R*)))^(2/3), and its dt
// differs: what the tests above would see if the engine ignored the registered law.
TEST(NewLawRecipe, TheRegisteredHertzLawDiffersOnTheSameScenes) {
    wearsim::Scene s = impact_scene("neighbour_list");
    s.model.normal = wearsim::NormalLaw::hertz;
    const double m = wearsim::particle_mass(s);
    const double t_spring = std::numbers::pi * std::sqrt(m / kSpring);
    const wearsim::ImpactResult hertz = run_impact_in(s);
    EXPECT_GT(std::abs(hertz.contact_time - t_spring), 0.05 * t_spring);
    EXPECT_GT(std::abs(hertz.dt - t_spring / 1000), 0.05 * t_spring / 1000);

    wearsim::Scene sc = scratch_scene("neighbour_list");
    sc.model.normal = wearsim::NormalLaw::hertz;
    const double rest = sc.scratch->loads[0] / kSpring;
    const wearsim::ScratchStudy study = wearsim::detail::run_scratch_study_in<Registry>(sc, 1);
    EXPECT_GT(std::abs(study.scratches[0].steady_depth - rest), 0.1 * rest);
    EXPECT_GT(std::abs(study.indentation.dt - 0.25 * std::sqrt(m / kSpring)),
              0.05 * 0.25 * std::sqrt(m / kSpring));
}

}  // namespace

