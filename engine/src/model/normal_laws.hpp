// The normal laws a scene can choose (scene key contact.normal) as types: the registry's own
// (wearsim/models.hpp kNormalLaws) and those a program registers beyond them. Internal to the
// engine.
//
// A normal law is an evaluator (kernels/contact.hpp, like HertzNormal: force, stiffness,
// strain_energy for the step loops; overlap_at, contact_time, stiffness_over_secant for the
// engine's once-per-run questions) and an entry, its registry row as a type, which builds the
// evaluator from a scene. An entry of the registry's own laws (HertzLaw below, listed in
// LibraryNormalLaws) names its row of kNormalLaws by its enum value; a program's entry (a
// test's, tests/test_new_law.cpp) brings its name:
//
//   struct HookeLaw {
//       static constexpr std::string_view name = "hooke", description = "...";
//       static HookeNormal make(const Scene&, const ContactMaterial&);  // the evaluator
//   };
//
// and registers it, register_normal_law<Entry>(): from then on its name loads from scene text
// (engine/src/io/scene_file.cpp) and the once-per-run questions of dt = "auto", the resolution
// rule and the automatic lattice (engine/src/model/material.cpp, with_normal_evaluator below) reach
// its evaluator. Its step loops come from the entry points that the program instantiates with
// a dispatch that lists the entry (engine/src/step/dispatch.hpp LawRegistry); the library's own
// entry points keep the closed default, LawRegistry<>, and refuse the name.
#pragma once

#include <concepts>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "wearsim/error.hpp"
#include "wearsim/kernels/contact.hpp"
#include "wearsim/models.hpp"
#include "wearsim/scene.hpp"

namespace wearsim::detail {

// contact.normal = "hertz" (docs/model.md section 2). An entry of the registry's own laws
// names its row by the enum value (`model`); a program's entry by `name`.
struct HertzLaw {
    static constexpr NormalLaw model = NormalLaw::hertz;
    static kernels::HertzNormal make(const Scene&, const ContactMaterial& cm) {
        return kernels::HertzNormal::from(cm.effective_modulus, cm.effective_radius);
    }
};

// The registry's own normal laws (a row of kNormalLaws each): a new one is appended here.
template <class... Entry>
struct NormalLawList {};
using LibraryNormalLaws = NormalLawList<HertzLaw>;

// The evaluator type of an entry.
template <class Entry>
using EvaluatorOf = decltype(Entry::make(std::declval<const Scene&>(),
                                         std::declval<const ContactMaterial&>()));

// One address per entry type, which tells two entries of one name apart.
template <class Entry>
const void* entry_tag() {
    static char tag = 0;  // (not const: never merged with another)
    return &tag;
}

template <class Entry>
concept LibraryEntry = requires { Entry::model; };

// A law registered at run time: its row (the value of NormalLaw a scene holds for it, its
// name) and its evaluator's answers to the once-per-run questions, for the scene's constants.
struct RegisteredNormalLaw {
    NormalLaw model;
    std::string name, description;
    const void* entry;  // entry_tag<Entry>()
    double (*overlap_at)(const Scene&, const ContactMaterial&, double force);
    double (*contact_time)(const Scene&, const ContactMaterial&, double mass, double speed);
    double (*stiffness_over_secant)(const Scene&, const ContactMaterial&, double delta);
};

// Registration order; a deque keeps each row where it is, so a row found stays valid.
struct RegisteredNormalLaws {
    std::mutex mutex;
    std::deque<RegisteredNormalLaw> rows;
};
inline RegisteredNormalLaws& registered_normal_laws() {
    static RegisteredNormalLaws table;
    return table;
}

inline const RegisteredNormalLaw* registered_normal_law(NormalLaw law) {
    RegisteredNormalLaws& t = registered_normal_laws();
    std::lock_guard lock(t.mutex);
    for (const RegisteredNormalLaw& r : t.rows)
        if (r.model == law) return &r;
    return nullptr;
}
inline const RegisteredNormalLaw* registered_normal_law(std::string_view name) {
    RegisteredNormalLaws& t = registered_normal_laws();
    std::lock_guard lock(t.mutex);
    for (const RegisteredNormalLaw& r : t.rows)
        if (r.name == name) return &r;
    return nullptr;
}

template <class F>
void for_each_registered_normal_law(F&& f) {
    RegisteredNormalLaws& t = registered_normal_laws();
    std::lock_guard lock(t.mutex);
    for (const RegisteredNormalLaw& r : t.rows) f(r);
}

// contact.normal by name and back: the registry's table, then the registered laws.
inline std::optional<NormalLaw> find_normal_law(std::string_view name) {
    if (const auto m = find_model(kNormalLaws, name)) return m;
    if (const RegisteredNormalLaw* r = registered_normal_law(name)) return r->model;
    return std::nullopt;
}
inline std::string_view normal_law_name(NormalLaw law) {
    for (const auto& m : kNormalLaws)
        if (m.model == law) return m.name;
    if (const RegisteredNormalLaw* r = registered_normal_law(law)) return r->name;
    return "?";
}

// Adds an entry's law to the names a scene can choose and returns its value of NormalLaw (the
// same on a second call for the same entry). A name of the registry's table, or one registered
// already for another entry, is refused (std::logic_error: a program's error, not a scene's).
template <class Entry>
NormalLaw register_normal_law() {
    static_assert(!LibraryEntry<Entry>, "the registry's own laws are rows of kNormalLaws");
    using Law = EvaluatorOf<Entry>;
    static_assert(requires(const Law& n, double x) {
        { n.overlap_at(x) } -> std::convertible_to<double>;
        { n.contact_time(x, x) } -> std::convertible_to<double>;
        { n.stiffness_over_secant(x) } -> std::convertible_to<double>;
    }, "a normal law provides overlap_at, contact_time and stiffness_over_secant "
       "(kernels/contact.hpp HertzNormal)");
    if (find_model(kNormalLaws, Entry::name))
        throw std::logic_error("the normal law \"" + std::string(Entry::name) +
                               "\" is the registry's own (wearsim/models.hpp kNormalLaws)");
    RegisteredNormalLaws& t = registered_normal_laws();
    std::lock_guard lock(t.mutex);
    for (const RegisteredNormalLaw& r : t.rows) {
        if (r.name != Entry::name) continue;
        if (r.entry != entry_tag<Entry>())
            throw std::logic_error("the normal law \"" + r.name +
                                   "\" is registered already, with another evaluator");
        return r.model;
    }
    const auto model = static_cast<NormalLaw>(kNormalLaws.size() + t.rows.size());
    t.rows.push_back(RegisteredNormalLaw{
        model, std::string(Entry::name), std::string(Entry::description), entry_tag<Entry>(),
        [](const Scene& s, const ContactMaterial& cm, double force) {
            return static_cast<double>(Entry::make(s, cm).overlap_at(force));
        },
        [](const Scene& s, const ContactMaterial& cm, double mass, double speed) {
            return static_cast<double>(Entry::make(s, cm).contact_time(mass, speed));
        },
        [](const Scene& s, const ContactMaterial& cm, double delta) {
            return static_cast<double>(Entry::make(s, cm).stiffness_over_secant(delta));
        }});
    return model;
}

// A registered law's evaluator for a scene, as far as the once-per-run questions go.
struct RegisteredNormal {
    const RegisteredNormalLaw* law;
    const Scene* scene;
    ContactMaterial material;
    double overlap_at(double force) const { return law->overlap_at(*scene, material, force); }
    double contact_time(double mass, double speed) const {
        return law->contact_time(*scene, material, mass, speed);
    }
    double stiffness_over_secant(double delta) const {
        return law->stiffness_over_secant(*scene, material, delta);
    }
};

// Whether the entry is the law the scene chose. A program's entry must be the one registered
// under its name: else dt = "auto" would ask another evaluator than the step loops run.
template <class Entry>
bool is_law_of(const Scene& scene) {
    if constexpr (LibraryEntry<Entry>) {
        return scene.model.normal == Entry::model;
    } else {
        const RegisteredNormalLaw* row = registered_normal_law(Entry::name);
        if (!row || row->model != scene.model.normal) return false;
        if (row->entry != entry_tag<Entry>())
            throw std::logic_error("the normal law \"" + row->name +
                                   "\" is registered with another evaluator than this one");
        return true;
    }
}

// f(Entry::make(scene, cm)) for the entry of the list that is the scene's law, else
// otherwise(). R: what f returns.
template <class R, class F, class Otherwise>
R with_listed_normal_law(const Scene&, const ContactMaterial&, F&&, NormalLawList<>,
                         Otherwise&& otherwise) {
    return otherwise();
}
template <class R, class F, class Otherwise, class Entry, class... Rest>
R with_listed_normal_law(const Scene& scene, const ContactMaterial& cm, F&& f,
                         NormalLawList<Entry, Rest...>, Otherwise&& otherwise) {
    if (is_law_of<Entry>(scene)) return f(Entry::make(scene, cm));
    return with_listed_normal_law<R>(scene, cm, f, NormalLawList<Rest...>{}, otherwise);
}

// f(normal) with the scene's normal law for the questions asked once per run (dt = "auto",
// the resolution rule, the automatic lattice: engine/src/model/material.cpp): the evaluator of one
// of the registry's own laws, or a registered law's answers. The step loops take theirs from
// the dispatch (engine/src/step/dispatch.hpp).
template <class F>
decltype(auto) with_normal_evaluator(const Scene& scene, const ContactMaterial& cm, F&& f) {
    using R = decltype(f(HertzLaw::make(scene, cm)));
    return with_listed_normal_law<R>(scene, cm, f, LibraryNormalLaws{}, [&]() -> R {
        const RegisteredNormalLaw* law = registered_normal_law(scene.model.normal);
        if (!law)
            throw InputError("contact.normal",
                             std::to_string(static_cast<int>(scene.model.normal)),
                             "a registered normal law (wearsim/models.hpp kNormalLaws)");
        return f(RegisteredNormal{law, &scene, cm});
    });
}

}  // namespace wearsim::detail
