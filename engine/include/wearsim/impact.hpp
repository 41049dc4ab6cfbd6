// The impact protocol (MODEL.md section 4, paper Secs. 4.1, 4.2): a free particle hits the
// surface and the run goes on until it has left all contacts and moves away.
#pragma once

#include "wearsim/results.hpp"
#include "wearsim/scene.hpp"

namespace wearsim {

// Validates the scene (InputError), runs it, returns the results. Throws RunError if the run
// cannot give a right answer (crater at the patch edge, step cap reached, non-finite state).
// `history`, when given, receives one sample every scene.run.history_every steps.
ImpactResult run_impact(const Scene& scene, HistoryObserver* history = nullptr);

}  // namespace wearsim
