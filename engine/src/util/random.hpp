// Counter-based random numbers (internal): a draw is a pure function of a seed and an index,
// so that any thread, any order of evaluation and any resumed run gives the same numbers. The
// sweep's aims (sweep_spec.cpp aim_point), a stream's impacts (stream.cpp) and the clumps'
// random orientations draw from it.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace wearsim::detail {

// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijection of 64-bit words that mixes
// every input bit into every output bit.
inline std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

// Uniform in [0, 1) from the top 53 bits.
inline double unit_interval(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

// A stream of draws keyed by (seed, index): draw k is splitmix64(splitmix64(seed) + k), i.e.
// the k-th word of a counter from the seed's key.
class CounterRandom {
public:
    explicit CounterRandom(std::uint64_t key) : key_(key) {}
    std::uint64_t next() { return splitmix64(key_ + counter_++); }
    double uniform() { return unit_interval(next()); }  // [0, 1)
    // A standard normal value (Box-Muller, one of the pair): std::log, std::sqrt, std::cos of
    // IEEE doubles, the same numbers from run to run on one build.
    double normal() {
        const double u = 1.0 - uniform();  // (0, 1]
        const double v = uniform();
        return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
    }

private:
    std::uint64_t key_, counter_ = 0;
};

}  // namespace wearsim::detail
