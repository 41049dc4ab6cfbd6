// Value types of the kernels: a scalar double, or eight doubles as one value (a GCC vector
// type, lowered to one AVX-512 register, two AVX or four SSE registers). The per-contact laws
// (contact.hpp, wear.hpp, batch.hpp) are templates on the value type, so the scalar reference
// loop and the vector loop of the fast path run the same source; every operation used here is
// IEEE-exact (+, -, *, /, sqrt, selects), so a vector lane gives the scalar result bit for bit
// on every instruction set.

#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace wearsim::kernels {

inline constexpr int kWidth = 8;  // lanes of a vector value (an AVX-512 register of doubles)

typedef double D8 __attribute__((vector_size(kWidth * sizeof(double))));
typedef std::int64_t M8 __attribute__((vector_size(kWidth * sizeof(double))));  // -1 / 0 lanes

// A parameter of the type of an earlier one (not deduced from it, so that 0 passes as 0.0).
template <class V>
using Same = std::type_identity_t<V>;

template <class V>
inline constexpr bool is_vector = false;
template <>
inline constexpr bool is_vector<D8> = true;

// ---- loads, stores, constants ----------------------------------------------------------------
inline D8 load(const double* p) {
    D8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline void store(double* p, D8 v) { std::memcpy(p, &v, sizeof v); }

template <class V>
inline V splat(double x) {
    if constexpr (is_vector<V>)
        return D8{} + x;
    else
        return x;
}

// ---- masks --------------------------------------------------------------------------------------
// select(m, a, b) = m ? a : b lane by lane; for a scalar, the plain conditional.
inline double select(bool m, double a, double b) { return m ? a : b; }
inline D8 select(M8 m, D8 a, D8 b) { return m ? a : b; }
inline bool mask_and(bool a, bool b) { return a && b; }
inline M8 mask_and(M8 a, M8 b) { return a & b; }

// True if any lane of the mask is set.
inline bool any(bool m) { return m; }
inline bool any(M8 m) {
#if defined(__AVX512F__)
    return _mm512_test_epi64_mask((__m512i)m, (__m512i)m) != 0;
#else
    std::int64_t r = 0;
    for (int j = 0; j < kWidth; ++j) r |= m[j];
    return r != 0;
#endif
}
// Number of set lanes.
inline std::int64_t count(bool m) { return m ? 1 : 0; }
inline std::int64_t count(M8 m) {
#if defined(__AVX512F__)
    return __builtin_popcount(
        _mm512_test_epi64_mask((__m512i)m, (__m512i)m));
#else
    std::int64_t r = 0;
    for (int j = 0; j < kWidth; ++j) r -= m[j];
    return r;
#endif
}

// ---- square roots (correctly rounded on every instruction set) ------------------------------
inline double vsqrt(double x) { return std::sqrt(x); }
inline D8 vsqrt(D8 x) {
#if defined(__AVX512F__)
    // _mm512_sqrt_pd's undefined pass-through makes GCC 12 warn (-Wmaybe-uninitialized); the
    // masked form with every lane set is the same instruction
    return (D8)_mm512_mask_sqrt_pd((__m512d)x, (__mmask8)0xFF, (__m512d)x);
#else
    D8 r;
    for (int j = 0; j < kWidth; ++j) r[j] = std::sqrt(x[j]);
    return r;
#endif
}

}  // namespace wearsim::kernels
