// Value types of the kernels: a scalar double, or eight doubles as one value (a GCC vector
// type, lowered to one AVX-512 register, two AVX or four SSE registers). The per-contact laws
// (contact.hpp, wear.hpp, batch.hpp) are templates on the value type, so the scalar reference
// loop and the vector loop of the fast path run the same source; every operation used here is
// IEEE-exact (+, -, *, /, sqrt, selects), so a vector lane gives the scalar result bit for bit
// on every instruction set.
//
// Precision policies (the ops a law routes its square roots and divisions through):
//  - ExactChain: double throughout (the default, run.precision = "double");
//  - MixedChain: the square roots and divisions of the distance and of the flow rule in float,
//    the rest in double (run.precision = "mixed"): on this core a float square root or division
//    costs a third of a double one, and these bound the throughput of the contact loop. Only
//    quantities bounded away from 0 and overflow by the geometry go through float (|d|^2 near
//    (R_p + r_s)^2, the overlap, the flow rule's lengths); the spring, whose length can be any
//    size, stays in double. Error per contact about 3e-7 relative (tests/test_precision.cpp).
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
typedef float F8 __attribute__((vector_size(kWidth * sizeof(float))));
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
inline float vsqrt(float x) { return std::sqrt(x); }
inline D8 vsqrt(D8 x) {
#if defined(__AVX512F__)
    return (D8)_mm512_sqrt_pd((__m512d)x);
#else
    D8 r;
    for (int j = 0; j < kWidth; ++j) r[j] = std::sqrt(x[j]);
    return r;
#endif
}
inline F8 vsqrt(F8 x) {
#if defined(__AVX__)
    return (F8)_mm256_sqrt_ps((__m256)x);
#else
    F8 r;
    for (int j = 0; j < kWidth; ++j) r[j] = std::sqrt(x[j]);
    return r;
#endif
}

// ---- float <-> double (IEEE round to nearest) ----------------------------------------------
inline float to_float(double x) { return static_cast<float>(x); }
inline F8 to_float(D8 x) { return __builtin_convertvector(x, F8); }
inline double to_double(float x) { return x; }
inline D8 to_double(F8 x) { return __builtin_convertvector(x, D8); }

// ---- precision policies ------------------------------------------------------------------------
struct ExactChain {
    static constexpr const char* name = "double";
    template <class V>
    static V sqrt(V x) { return vsqrt(x); }
    template <class V>
    static V div(V a, V b) { return a / b; }
    // delta = r - |d| (the literal form; exact enough in double, and LAMMPS's)
    template <class V>
    static V overlap(double reach, double, V, V dist) { return reach - dist; }
};

struct MixedChain {
    static constexpr const char* name = "mixed";
    template <class V>
    static V sqrt(V x) { return to_double(vsqrt(to_float(x))); }
    template <class V>
    static V div(V a, V b) { return to_double(to_float(a) / to_float(b)); }
    // delta = (r^2 - |d|^2)/(r + |d|): the cancelling difference in double, then float. The
    // literal r - |d| with a float |d| would lose r/delta (10^2 - 10^3) times its 6e-8.
    template <class V>
    static V overlap(double reach, double reach2, V d2, V dist) {
        return div(reach2 - d2, reach + dist);
    }
};

}  // namespace wearsim::kernels
