// Saved state files (wearsim::read_state), scratched from on the small scene they belong to
// (state_scenes.hpp: 250 steps). The first input byte picks: bit 0 set, the target rewrites the
// checksum trailer to match the rest, so that the parser behind the checksum is fuzzed too
// (a well-formed file with odd contents); bit 1 set, the unbounded lattice's scene. The rest is
// the file. Properties: refused with RunError/IoError, or scratched to finite numbers; a file
// whose trailer is not the FNV-1a of its bytes (bit 0 clear) is never accepted.
#include "state_scenes.hpp"

#include <wearsim/scratch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>

namespace {
std::uint64_t fnv1a(const std::uint8_t* p, std::size_t n) {  // independent of state.cpp's
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (std::size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 0x100000001b3ULL;
    return h;
}
bool trailer_matches(const std::vector<std::uint8_t>& b) {
    if (b.size() < 8) return false;
    std::uint64_t stored;
    std::memcpy(&stored, b.data() + b.size() - 8, 8);
    return stored == fnv1a(b.data(), b.size() - 8);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const wearsim::Scene scenes[2] = {fuzz::state_scene(false), fuzz::state_scene(true)};
    if (size < 1) return 0;
    const bool fix = data[0] & 1;
    const wearsim::Scene& scene = scenes[(data[0] >> 1) & 1];
    std::vector<std::uint8_t> bytes(data + 1, data + size);
    if (fix && bytes.size() >= 8) {
        const std::uint64_t sum = fnv1a(bytes.data(), bytes.size() - 8);
        std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
    }
    const auto file = fuzz::work_dir() / "fuzz.state";
    fuzz::write_bytes(file, bytes.data(), bytes.size());
    fuzz::refused_or_ran([&] {
        const wearsim::SavedState state = wearsim::read_state(file);
        fuzz::check(trailer_matches(bytes), "a state whose checksum does not match is refused");
        fuzz::check(state.bytes == bytes, "read_state gives the file's bytes");
        const wearsim::ScratchResult r = wearsim::run_scratch(scene, state);
        bool finite = std::isfinite(r.wear_volume_added) && std::isfinite(r.energy_balance_error);
        for (const wearsim::ScratchSample& s : r.samples)
            finite = finite && std::isfinite(s.depth) && std::isfinite(s.force_x) &&
                     std::isfinite(s.force_z) && std::isfinite(s.wear_volume) &&
                     std::isfinite(s.distance);
        fuzz::check(finite, "a scratch from an accepted state has finite results");
    });
    return 0;
}
