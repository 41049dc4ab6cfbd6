// wearsim: the DEM wear model of Capozza et al. (2022) as a library. This umbrella header is
// the public API; everything an embedding program needs is declared by the headers below.
//
//   Scene (scene.hpp, models.hpp)      what one run is: surface, particle, protocol, laws (SI)
//   load_scene, parse_scene,           scene files (TOML with units) and their echo
//     scene_to_toml (scene_file.hpp)
//   run_impact, Workspace (impact.hpp) one impact -> ImpactResult (results.hpp)
//   run_scratch_study (scratch.hpp)    indentation, then scratches at constant loads
//   SavedState, read_state, write_state  a run's state at one step, to go on from
//     (saved_state.hpp)
//   run_stream (stream.hpp)            a stream of impacts on one evolving surface (erosion)
//   run_sweep (sweep.hpp)              many cases of one scene, on all cores, resumable
//   run_convergence (converge.hpp)     time-step and resolution ladders with Richardson limits
//   write_* (output.hpp, scratch_output.hpp)  the result files of the command line
//   InputError, RunError, IoError (error.hpp)  every failure, naming its cause
//
// Link with the CMake target wearsim::wearsim (find_package(wearsim CONFIG)).
#pragma once

#include "wearsim/converge.hpp"
#include "wearsim/error.hpp"
#include "wearsim/impact.hpp"
#include "wearsim/models.hpp"
#include "wearsim/output.hpp"
#include "wearsim/results.hpp"
#include "wearsim/saved_state.hpp"
#include "wearsim/scene.hpp"
#include "wearsim/scene_file.hpp"
#include "wearsim/scratch.hpp"
#include "wearsim/scratch_output.hpp"
#include "wearsim/stream.hpp"
#include "wearsim/sweep.hpp"
#include "wearsim/vtk.hpp"
