// Error types of the public API. Every failure the user can cause or must act on is one of
// these, carrying enough to say what went wrong and what to do; nothing fails silently.
#pragma once

#include <stdexcept>
#include <string>

namespace wearsim {

// Bad input: a scene key with a value outside what the model accepts. The command line maps
// it to exit status 2. `key` is the dotted scene key ("surface.hardness"), `value` the value as
// given, `expected` what would have been accepted.
class InputError : public std::runtime_error {
public:
    InputError(std::string key, std::string value, std::string expected)
        : std::runtime_error(format(key, value, expected)),
          key_(std::move(key)), value_(std::move(value)), expected_(std::move(expected)) {}

    const std::string& key() const noexcept { return key_; }
    const std::string& value() const noexcept { return value_; }
    const std::string& expected() const noexcept { return expected_; }

private:
    static std::string format(const std::string& k, const std::string& v, const std::string& e) {
        std::string msg = k.empty() ? std::string("input") : k;
        if (!v.empty()) msg += " = " + v;
        msg += ": expected " + e;
        return msg;
    }
    std::string key_, value_, expected_;
};

// A run that had to stop because its result would be wrong (the crater reached the patch edge,
// the step cap was hit, a value became non-finite). The message names the cause and the remedy.
class RunError : public std::runtime_error {
public:
    explicit RunError(const std::string& what) : std::runtime_error(what) {}
};

// A file could not be written (or a file the engine wrote, such as a saved state, could not be
// read back): no permission, disk full, a directory in the way. The message names the file and
// the system's reason. The command line maps it to exit status 3, as a run that stopped: the
// output files are written so that none is left half written (engine/src/util/files.hpp), and the
// same command run again (with room on the disk) redoes the run or resumes the sweep. (A scene
// or cases file that cannot be read is bad input: InputError.)
class IoError : public std::runtime_error {
public:
    explicit IoError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace wearsim
