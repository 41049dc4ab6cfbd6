// The tables of a sweep as text (sweep_table.hpp): CSV, file helpers, the table reader.
#include "studies/sweep_table.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "wearsim/error.hpp"
#include "util/text.hpp"

namespace wearsim {

namespace fs = std::filesystem;

namespace detail {

std::string fnv1a64(std::string_view text) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
    char buf[20];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

std::string read_text_file(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in && !in.eof())
        throw InputError(file.string(), "", std::string("a readable file (") + std::strerror(errno) + ")");
    return text.str();
}

std::string csv_field(std::string_view s) {
    if (s.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(s);
    std::string q = "\"";
    for (char c : s) {
        if (c == '"') q += '"';
        q += (c == '\n' || c == '\r') ? ' ' : c;
    }
    return q + '"';
}

std::string csv_join(const std::vector<std::string>& fields) {
    std::string line;
    for (std::size_t k = 0; k < fields.size(); ++k) (line += k ? "," : "") += csv_field(fields[k]);
    return line;
}

std::optional<std::vector<std::string>> split_csv_line(std::string_view line) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c != '"')
                fields.back() += c;
            else if (i + 1 < line.size() && line[i + 1] == '"')
                fields.back() += '"', ++i;
            else
                quoted = false;
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            fields.emplace_back();
        } else if (c != '\r') {
            fields.back() += c;
        }
    }
    if (quoted) return std::nullopt;
    return fields;
}

File open_file(const fs::path& file, const char* mode) {
    File f(std::fopen(file.c_str(), mode));
    if (!f) throw IoError("cannot open " + file.string() + ": " + std::strerror(errno));
    return f;
}

void write_all(std::FILE* f, std::string_view text, const fs::path& file, bool flush) {
    if (std::fwrite(text.data(), 1, text.size(), f) != text.size() || (flush && std::fflush(f) != 0))
        throw IoError("writing " + file.string() + " failed: " + std::strerror(errno));
}

}  // namespace detail

std::size_t SweepTable::column(std::string_view name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw std::out_of_range("the table has no column " + std::string(name));
    return static_cast<std::size_t>(it - columns.begin());
}

std::vector<std::string> SweepTable::header_values(std::string_view label) const {
    std::vector<std::string> values;
    const std::string prefix = std::string(label) + ": ";
    for (const std::string& h : header)
        if (h.starts_with(prefix)) values.push_back(h.substr(prefix.size()));
    return values;
}

SweepTable read_sweep_table(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        throw InputError(file.string(), "", "a table written by wearsim sweep (no such file)");
    SweepTable table;
    detail::for_each_line(file, [&](std::string_view line, bool, off_t) {
        if (table.columns.empty() && line.starts_with("#")) {
            table.header.emplace_back(detail::trim(line.substr(1)));
            return;
        }
        auto fields = detail::split_csv_line(line);
        if (!fields) throw InputError(file.string(), std::string(line), "a CSV row (a quote is not closed)");
        if (table.columns.empty())
            table.columns = std::move(*fields);
        else
            table.rows.push_back(std::move(*fields));
    });
    if (table.columns.empty()) throw InputError(file.string(), "", "a table with a line of column names");
    return table;
}

}  // namespace wearsim
