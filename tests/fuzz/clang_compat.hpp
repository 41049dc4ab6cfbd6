// Forced into every file of the fuzz build (-include, WEARSIM_FUZZ=ON; never the GCC build):
// what clang 14 lacks of GCC's vector built-ins. kernels/masked.hpp's pair_sums uses GCC's
// __builtin_shuffle(a, b, mask) with a mask held in a vector variable; clang has only
// __builtin_shufflevector with constant indices. This is the same permutation lane by lane
// (lane i of the result is lane mask[i] of the concatenation a:b), so results are unchanged;
// it is slower, which does not matter for fuzzing.
#pragma once
#if defined(__clang__)
template <class V, class M>
inline V wearsim_clang_shuffle(V a, V b, M mask) {
    constexpr int n = static_cast<int>(sizeof(V) / sizeof(a[0]));
    V r = a;
    for (int i = 0; i < n; ++i) {
        const int k = static_cast<int>(mask[i]) & (2 * n - 1);
        r[i] = k < n ? a[k] : b[k - n];
    }
    return r;
}
#define __builtin_shuffle(a, b, mask) wearsim_clang_shuffle(a, b, mask)
#endif
