// The sweep of fuzz_resume and of its seeds (make_fuzz_seeds): the small valid impact scene
// (tests/cli/tiny_valid.toml) at two speeds with two aim points each, four cases.
#pragma once

#include "fuzz_common.hpp"

#include <wearsim/sweep.hpp>

namespace fuzz {

inline wearsim::SweepPlan resume_plan() {
    return wearsim::SweepPlan(WEARSIM_SOURCE_DIR "/tests/cli/tiny_valid.toml", {},
                              {wearsim::parse_vary("impact.speed=10,20 m/s")}, /*aims=*/2);
}

}  // namespace fuzz
