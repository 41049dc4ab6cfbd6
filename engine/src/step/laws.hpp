// ContactLaws, the type the step loops are templated on (internal): a header of its own, so that
// dispatch (engine/src/step/dispatch.hpp) names it without compiling a step loop.
#pragma once

namespace wearsim::detail {

// The scene's contact and wear laws as evaluator types (kernels/contact.hpp, kernels/wear.hpp):
// the one thing the step loops are templated on besides the motion and the execution
// features. engine/src/step/dispatch.hpp builds them from the registry (wearsim/models.hpp).
template <class Normal, class Tangential, class Flow>
struct ContactLaws {
    Normal normal;          // force, stiffness, strain_energy of the overlap (HertzNormal)
    Tangential tangential;  // update, has_force (MindlinTangential, NoTangential)
    Flow flow;              // increment<Lateral> (PaperFlow, ReturnMapFlow)
};

}  // namespace wearsim::detail
