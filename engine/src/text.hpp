// Text helpers shared by the engine's input and output code (not part of the public API).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace wearsim::detail {

// The shortest %g text that reads back to the same double ("0.0004", "2e+11", "nan").
inline std::string shortest_number(double v) {
    char buf[32];
    for (int digits = 1; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (!std::isfinite(v) || std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

}  // namespace wearsim::detail
