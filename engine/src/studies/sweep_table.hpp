// The tables of a sweep as text (internal: engine/src, the wearsim_internal target, never
// installed): CSV fields and lines, the files results.csv and points.csv are written through,
// and SweepTable, the reader of a written table (`wearsim plot`, `wearsim sweep`'s messages,
// the tests). engine/src/studies/sweep.cpp writes the tables, sweep_spec.cpp reads a --cases file.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <sys/types.h>
#include <vector>

#include "util/files.hpp"
#include "util/text.hpp"

namespace wearsim {

namespace detail {

// FNV-1a, 64 bit: a fingerprint of the scene text (and a cases file) for the header, so that a
// sweep is not resumed on a scene that has changed since.
std::string fnv1a64(std::string_view text);

// The whole file; InputError(file) if it cannot be read.
std::string read_text_file(const std::filesystem::path& file);

// ---- CSV ---------------------------------------------------------------------------------------

// A field as CSV: quoted when it holds a separator, a quote or a line break.
std::string csv_field(std::string_view s);

// The fields as one CSV line (no '\n').
std::string csv_join(const std::vector<std::string>& fields);

// One CSV line split into fields (RFC 4180 quotes); empty if a quote is not closed.
std::optional<std::vector<std::string>> split_csv_line(std::string_view line);

// ---- files -------------------------------------------------------------------------------------

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// IoError naming the file if it cannot be opened.
File open_file(const std::filesystem::path& file, const char* mode);

// Writes `text`; with `flush`, hands it to the system at once (a row survives a kill).
void write_all(std::FILE* f, std::string_view text, const std::filesystem::path& file, bool flush = true);

// Writes `file` through a temporary beside it, renamed into place: a table is never half
// rewritten (as OutputFile in files.hpp, for the stdio writers of the tables). A failed write
// removes the temporary and leaves `file` as it was.
template <class Write>
void replace_file(const std::filesystem::path& file, Write&& write) {
    const std::filesystem::path tmp = std::filesystem::path(file).concat(".tmp");
    try {
        File f = open_file(tmp, "wb");
        write(f.get(), tmp);
        if (std::fclose(f.release()) != 0)
            throw IoError("writing " + tmp.string() + " failed: " + std::strerror(errno));
        rename_into_place(tmp, file);
    } catch (...) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw;
    }
}

// Reads `file` line by line (POSIX getline), calling f(line without '\n', complete, offset).
// A last line without '\n' is not complete: a kill can leave one.
template <class F>
void for_each_line(const std::filesystem::path& file, F&& f) {
    File in = open_file(file, "rb");
    char* buf = nullptr;  // grown by getline, freed here
    std::size_t cap = 0;
    const std::unique_ptr<char*, void (*)(char**)> release(&buf, [](char** b) { std::free(*b); });
    for (;;) {
        const off_t offset = ftello(in.get());
        const ssize_t n = ::getline(&buf, &cap, in.get());
        if (n < 0) break;
        const bool complete = n > 0 && buf[n - 1] == '\n';
        f(std::string_view(buf, static_cast<std::size_t>(complete ? n - 1 : n)), complete, offset);
    }
}

}  // namespace detail

// ---- reading the tables ------------------------------------------------------------------------

// A whole results.csv or points.csv: the '#' lines (without "# "), the columns, the rows.
struct SweepTable {
    std::vector<std::string> header;
    std::vector<std::string> columns;
    std::vector<std::vector<std::string>> rows;

    // Index of a column; std::out_of_range naming it if there is none.
    std::size_t column(std::string_view name) const;
    // header line "<label>: <value>" -> every value of that label, in order ("set" -> overrides).
    std::vector<std::string> header_values(std::string_view label) const;
};
// InputError(file) if it is missing, has no line of column names or a quote is not closed.
SweepTable read_sweep_table(const std::filesystem::path& file);

}  // namespace wearsim
