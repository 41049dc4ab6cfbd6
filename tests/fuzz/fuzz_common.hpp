// Shared by the fuzz targets (tests/fuzz/, docs/validation.md "Fuzzing"). The property every
// target checks: an input either works or is refused with the engine's InputError, RunError or
// IoError (the command line's status 2, 3, 3). Any other exception escapes the target, so
// libFuzzer reports it as a crash, as it does a sanitizer finding; check() aborts on a broken
// property (a NaN in an output, a damaged file accepted).
#pragma once

#include <wearsim/error.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unistd.h>
#include <vector>

namespace fuzz {

inline void check(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "fuzz property broken: %s\n", what);
        std::abort();
    }
}

// Runs f; the engine's own refusals are a pass.
template <class F>
bool refused_or_ran(F&& f) {
    try {
        f();
        return true;
    } catch (const wearsim::InputError&) {
    } catch (const wearsim::RunError&) {
    } catch (const wearsim::IoError&) {
    }
    return false;
}

// The text before the first line that is exactly `marker`, and the lines after it.
inline std::pair<std::string_view, std::vector<std::string_view>> split_at_marker(
    std::string_view text, std::string_view marker) {
    std::size_t at = std::string_view::npos;
    for (std::size_t pos = 0; pos <= text.size();) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        if (text.substr(pos, end - pos) == marker) {
            at = pos;
            break;
        }
        pos = end + 1;
    }
    if (at == std::string_view::npos) return {text, {}};
    std::vector<std::string_view> lines;
    for (std::size_t pos = at + marker.size() + 1; pos < text.size();) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        lines.push_back(text.substr(pos, end - pos));
        pos = end + 1;
    }
    return {text.substr(0, at), lines};
}

inline std::string read_text(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::filesystem::path& file, const void* data, std::size_t size) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// A scratch directory of this process (several fuzz jobs may run at once).
inline const std::filesystem::path& work_dir() {
    static const std::filesystem::path dir = [] {
        auto d = std::filesystem::temp_directory_path() /
                 ("wearsim_fuzz_" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

}  // namespace fuzz
