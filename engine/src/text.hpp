// Text helpers shared by the engine's input and output code (not part of the public API).
#pragma once

#include <cctype>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace wearsim::detail {

// Without leading and trailing white space.
inline std::string_view trim(std::string_view s) {
    const auto space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
    while (!s.empty() && space(s.front())) s.remove_prefix(1);
    while (!s.empty() && space(s.back())) s.remove_suffix(1);
    return s;
}

// The shortest %g text that reads back to the same double ("0.0004", "2e+11", "nan").
inline std::string shortest_number(double v) {
    char buf[32];
    for (int digits = 1; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (!std::isfinite(v) || std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

// Appends one CSV field, ",<v>": doubles with 17 significant digits, which read back to the
// same double.
inline void append_csv(std::string& line, double v) {
    char buf[40];
    const int n = std::snprintf(buf, sizeof buf, ",%.17g", v);
    line.append(buf, static_cast<std::size_t>(n));
}

inline void append_csv(std::string& line, std::int64_t v) {
    char buf[32];
    const int n = std::snprintf(buf, sizeof buf, ",%" PRId64, v);
    line.append(buf, static_cast<std::size_t>(n));
}

}  // namespace wearsim::detail
