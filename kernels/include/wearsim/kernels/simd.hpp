// Value types of the kernels: a scalar double, or a vector of doubles as one value (GCC vector
// types: D8, D4, D2 of 8, 4, 2 lanes). The per-contact laws (contact.hpp, wear.hpp, batch.hpp)
// are templates on the value type, so the scalar reference loop and the vector loops of the
// fast path run the same source; every operation used here is IEEE-exact (+, -, *, /, sqrt,
// selects), so a vector lane gives the scalar result bit for bit on every instruction set.
//
// The vector loops use DNative, one register of the instruction set the code is built for:
// D8 with AVX-512, D4 with AVX, D2 with SSE2 (a wider type would be split into several
// registers by the compiler, and the contact law's live values would no longer fit: docs/
// performance.md, "Choosing the instruction set"). The sums over the candidates are always formed
// in 8 lanes (kWidth, kernels/masked.hpp), whatever the register width, so results do not
// depend on it.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace wearsim::kernels {

inline constexpr int kWidth = 8;  // lanes of the sums, and of a working-set block

typedef double D8 __attribute__((vector_size(8 * sizeof(double))));
typedef double D4 __attribute__((vector_size(4 * sizeof(double))));
typedef double D2 __attribute__((vector_size(2 * sizeof(double))));
typedef std::int64_t M8 __attribute__((vector_size(8 * sizeof(double))));  // -1 / 0 lanes
typedef std::int64_t M4 __attribute__((vector_size(4 * sizeof(double))));
typedef std::int64_t M2 __attribute__((vector_size(2 * sizeof(double))));

#if defined(__AVX512F__)
using DNative = D8;
#elif defined(__AVX__)
using DNative = D4;
#else
using DNative = D2;
#endif

// A parameter of the type of an earlier one (not deduced from it, so that 0 passes as 0.0).
template <class V>
using Same = std::type_identity_t<V>;

template <class V>
inline constexpr int lanes = 1;
template <>
inline constexpr int lanes<D8> = 8;
template <>
inline constexpr int lanes<D4> = 4;
template <>
inline constexpr int lanes<D2> = 2;
template <class V>
inline constexpr bool is_vector = lanes<V> > 1;
// The type of a comparison of V: bool, or a vector of lane masks.
template <class V>
using MaskOf = decltype(V{} > 0.0);

// ---- loads, stores, constants ----------------------------------------------------------------
template <class V>
inline V load(const double* p) {
    V v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
template <class V>
inline void store(double* p, V v) {
    std::memcpy(p, &v, sizeof v);
}

// x in every lane, bit for bit: x - 0.0 is x for every x (0.0 + x would turn -0.0 into +0.0).
template <class V>
inline V splat(double x) {
    if constexpr (is_vector<V>)
        return x - V{};
    else
        return x;
}

// ---- masks --------------------------------------------------------------------------------------
// select(m, a, b) = m ? a : b lane by lane; for a scalar, the plain conditional.
inline double select(bool m, double a, double b) { return m ? a : b; }
template <class M, class V>
inline V select(M m, V a, V b) requires is_vector<V> {
    return m ? a : b;
}
template <class M>
inline M mask_and(M a, M b) {
    return a & b;
}

// A sum over candidates in kWidth lanes, accumulated from vector values of V (kWidth / lanes<V>
// parts: part h holds lanes h lanes<V> ...), so that lane j receives candidates j mod kWidth in
// order whatever V is.
template <class V>
struct LaneSum {
    static constexpr int kParts = kWidth / lanes<V>;
    V part[kParts] = {};
    void add(int h, V v) { part[h] += v; }
    D8 whole() const;
};

namespace detail {
// Halves of a vector value, and the value from its halves (data movement only).
inline D4 low_half(D8 v) { return __builtin_shufflevector(v, v, 0, 1, 2, 3); }
inline D4 high_half(D8 v) { return __builtin_shufflevector(v, v, 4, 5, 6, 7); }
inline D2 low_half(D4 v) { return __builtin_shufflevector(v, v, 0, 1); }
inline D2 high_half(D4 v) { return __builtin_shufflevector(v, v, 2, 3); }
inline M4 low_half(M8 v) { return __builtin_shufflevector(v, v, 0, 1, 2, 3); }
inline M4 high_half(M8 v) { return __builtin_shufflevector(v, v, 4, 5, 6, 7); }
inline M2 low_half(M4 v) { return __builtin_shufflevector(v, v, 0, 1); }
inline M2 high_half(M4 v) { return __builtin_shufflevector(v, v, 2, 3); }
inline D8 join(D4 lo, D4 hi) { return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7); }
inline D4 join(D2 lo, D2 hi) { return __builtin_shufflevector(lo, hi, 0, 1, 2, 3); }

// The set lanes of a mask as bits (bit j: lane j), as AVX-512's mask registers hold them.
inline unsigned lane_bits(M2 m) {
#if defined(__SSE2__)
    return unsigned(_mm_movemask_pd((__m128d)m));
#else
    return unsigned(m[0] != 0) | unsigned(m[1] != 0) << 1;
#endif
}
inline unsigned lane_bits(M4 m) {
#if defined(__AVX__)
    return unsigned(_mm256_movemask_pd((__m256d)m));
#else
    return lane_bits(low_half(m)) | lane_bits(high_half(m)) << 2;
#endif
}
inline unsigned lane_bits(M8 m) {
#if defined(__AVX512F__)
    return _mm512_test_epi64_mask((__m512i)m, (__m512i)m);
#else
    return lane_bits(low_half(m)) | lane_bits(high_half(m)) << 4;
#endif
}
}  // namespace detail

template <class V>
D8 LaneSum<V>::whole() const {
    if constexpr (kParts == 1) {
        return part[0];
    } else if constexpr (kParts == 2) {
        return detail::join(part[0], part[1]);
    } else {
        static_assert(kParts == 4);
        return detail::join(detail::join(part[0], part[1]), detail::join(part[2], part[3]));
    }
}

// The larger of a and b lane by lane (no NaN reaches it: both are squares of distances).
inline double vmax(double a, double b) { return a > b ? a : b; }
template <class V>
inline V vmax(V a, V b) requires is_vector<V> {
    return a > b ? a : b;
}
// The largest lane of a vector value.
inline double lane_max(double v) { return v; }
template <class V>
inline double lane_max(V v) requires is_vector<V> {
    double m = v[0];
    for (int j = 1; j < lanes<V>; ++j) m = m > v[j] ? m : v[j];
    return m;
}

// True if any lane of the mask is set.
inline bool any(bool m) { return m; }
template <class M>
inline bool any(M m) {
    return detail::lane_bits(m) != 0;
}
// Number of set lanes.
template <class M>
inline std::int64_t count(M m) {
    return __builtin_popcount(detail::lane_bits(m));
}

// ---- square roots (correctly rounded on every instruction set) ------------------------------
inline double vsqrt(double x) { return std::sqrt(x); }
inline D2 vsqrt(D2 x) {
#if defined(__SSE2__)
    return (D2)_mm_sqrt_pd((__m128d)x);
#else
    return D2{std::sqrt(x[0]), std::sqrt(x[1])};
#endif
}
inline D4 vsqrt(D4 x) {
#if defined(__AVX__)
    return (D4)_mm256_sqrt_pd((__m256d)x);
#else
    return detail::join(vsqrt(detail::low_half(x)), vsqrt(detail::high_half(x)));
#endif
}
inline D8 vsqrt(D8 x) {
#if defined(__AVX512F__)
    // _mm512_sqrt_pd's undefined pass-through makes GCC 12 warn (-Wmaybe-uninitialized); the
    // masked form with every lane set is the same instruction
    return (D8)_mm512_mask_sqrt_pd((__m512d)x, (__mmask8)0xFF, (__m512d)x);
#else
    return detail::join(vsqrt(detail::low_half(x)), vsqrt(detail::high_half(x)));
#endif
}

}  // namespace wearsim::kernels
