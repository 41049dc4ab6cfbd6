// Richardson extrapolation along a ladder of rungs refined by a constant ratio: the one
// implementation behind wearsim converge's limits (engine/src/studies/converge.cpp) and
// surface.sphere_radius = "limit" (engine/src/protocols/impact_limit.cpp). Internal.
#pragma once

#include <cmath>
#include <limits>

namespace wearsim::detail {

// The observed order and limit of three rungs x1, x2, x3 (coarse to fine), each refined by
// `ratio`: p = log(|x1 - x2| / |x2 - x3|) / log(ratio), X = x3 + (x3 - x2) / (ratio^p - 1).
// ok only for a monotone sequence with 0.3 < p < 4; otherwise value is x3 and order NaN.
struct Richardson {
    double value = 0, order = std::numeric_limits<double>::quiet_NaN();
    bool ok = false;
};

// The limit of the finest two rungs x2, x3 at a given order p: x3 + (x3 - x2) / (ratio^p - 1).
inline double richardson_at_order(double x2, double x3, double ratio, double p) {
    return x3 + (x3 - x2) / (std::pow(ratio, p) - 1.0);
}

inline Richardson richardson3(double x1, double x2, double x3, double ratio) {
    Richardson r;
    r.value = x3;
    const double d12 = x1 - x2, d23 = x2 - x3;
    if (d12 != 0 && d23 != 0 && (d12 > 0) == (d23 > 0)) {
        const double p = std::log(std::abs(d12 / d23)) / std::log(ratio);
        if (p > 0.3 && p < 4) {
            r.order = p;
            r.value = richardson_at_order(x2, x3, ratio, p);
            r.ok = true;
        }
    }
    return r;
}

}  // namespace wearsim::detail
