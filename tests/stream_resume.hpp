#pragma once
// The set-up every stop-and-resume test of a stream shares (docs/streams.md, "Checkpoint and
// resume"): run the stream with a checkpoint, ask it to stop once impact `stop_after` is reported
// (with one thread it stops after that impact, with more after the window it is in), then run
// the same scene with the same options again, which continues from the checkpoint. The tests
// then compare `rest` with the uninterrupted stream. The checkpoint's file is the test's own
// (temp_path.hpp) and is removed when the StoppedStream goes out of scope, so a test may still
// use `options` (another scene against the checkpoint, for example) before that.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "temp_path.hpp"
#include "wearsim/stream.hpp"

namespace wearsim_test {

struct StoppedStream {
    std::filesystem::path file;      // the checkpoint
    wearsim::StreamOptions options;  // those of both runs (their stop flag is `stop`)
    std::unique_ptr<std::atomic<bool>> stop = std::make_unique<std::atomic<bool>>(false);
    wearsim::StreamResult first;            // the run that was stopped
    bool checkpoint_after_stop = false;     // the checkpoint existed once it had stopped
    wearsim::StreamResult rest;             // the run that continued from the checkpoint
    std::vector<wearsim::StreamImpact> seen;  // rest's on_impact rows: the restored ones first

    StoppedStream() = default;
    StoppedStream(StoppedStream&&) = default;
    StoppedStream& operator=(StoppedStream&&) = default;
    ~StoppedStream() {
        if (!file.empty()) std::filesystem::remove(file);
    }
};

// `options` gives the rest (threads, for example); its checkpoint, stop and on_impact are set
// here. `stem` tells apart the checkpoints of the several runs of one test.
inline StoppedStream stop_and_resume(const wearsim::Scene& scene, int threads,
                                     std::int64_t stop_after, const std::string& stem = "stream",
                                     wearsim::StreamOptions options = {}) {
    StoppedStream r;
    r.file = temp_path(stem + "_" + std::to_string(threads) + ".state");
    std::filesystem::remove(r.file);
    options.threads = threads;
    options.checkpoint = r.file;
    options.stop = r.stop.get();
    std::atomic<bool>& stop = *r.stop;
    options.on_impact = [&stop, stop_after](const wearsim::StreamImpact& row) {
        if (row.impact == stop_after) stop = true;
    };
    r.first = wearsim::run_stream(scene, options);
    r.checkpoint_after_stop = std::filesystem::exists(r.file);
    stop = false;
    std::vector<wearsim::StreamImpact>& seen = r.seen;
    options.on_impact = [&seen](const wearsim::StreamImpact& row) { seen.push_back(row); };
    r.rest = wearsim::run_stream(scene, options);
    options.on_impact = nullptr;
    r.options = options;
    return r;
}

}  // namespace wearsim_test
