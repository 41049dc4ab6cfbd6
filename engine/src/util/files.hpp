// Output files, written in one way: through a temporary beside the file (NAME.tmp), renamed into
// place once everything was written and flushed. A file of the final name is therefore complete
// or absent, never half written: a full disk, a size limit or a kill in the middle of a write
// leaves at most the temporary, which the next write of the same file replaces. Every failure
// is an IoError naming the file and the system's reason (internal).
#pragma once

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "wearsim/error.hpp"

namespace wearsim::detail {

inline std::string system_reason() { return errno ? std::strerror(errno) : "unknown reason"; }

// The bytes of an input file, read whole (an STL mesh, a height map). `fail(why)` makes the
// exception thrown for a missing file, a directory or a failed read, so that each reader names
// its own scene key and file.
template <class Fail>
std::string read_input_bytes(const std::filesystem::path& file, Fail&& fail) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) throw fail("no such file");
    if (std::filesystem::is_directory(file, ec)) throw fail("it is a directory");
    errno = 0;
    std::ifstream in(file, std::ios::binary);
    if (!in) throw fail(std::string("cannot read it: ") + std::strerror(errno));
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (in.bad()) throw fail(std::string("cannot read it: ") + std::strerror(errno));
    return bytes.str();
}

// `tmp` renamed to `file` (atomic on one file system), or IoError.
inline void rename_into_place(const std::filesystem::path& tmp, const std::filesystem::path& file) {
    std::error_code ec;
    std::filesystem::rename(tmp, file, ec);
    if (ec) throw IoError("cannot rename " + tmp.string() + " to " + file.string() + ": " + ec.message());
}

// A file being written: stream() to write, commit() to put it in place. Destroyed without
// commit() (an exception on the way), it removes its temporary and leaves `file` as it was.
class OutputFile {
public:
    explicit OutputFile(std::filesystem::path file)
        : file_(std::move(file)), tmp_(std::filesystem::path(file_).concat(".tmp")) {
        errno = 0;
        out_.open(tmp_, std::ios::binary | std::ios::trunc);
        if (!out_) throw IoError("cannot write " + file_.string() + ": " + system_reason());
    }
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;
    ~OutputFile() {
        if (committed_) return;
        out_.close();
        std::error_code ec;
        std::filesystem::remove(tmp_, ec);
    }

    std::ofstream& stream() { return out_; }
    const std::filesystem::path& path() const { return file_; }

    // Throws IoError now if anything written so far was lost (a streamed file checks per line).
    void check() {
        if (!out_) throw IoError("writing " + file_.string() + " failed: " + system_reason());
    }

    // Flushes, closes and renames into place; IoError if any byte was lost.
    void commit() {
        errno = 0;
        out_.flush();
        check();
        out_.close();
        check();
        rename_into_place(tmp_, file_);
        committed_ = true;
    }

private:
    std::filesystem::path file_, tmp_;
    std::ofstream out_;
    bool committed_ = false;
};

// Writes `text` to `file` (replaced whole), or throws IoError.
inline void write_text_file(const std::filesystem::path& file, const std::string& text) {
    OutputFile out(file);
    out.stream() << text;
    out.commit();
}

// Creates the output directory `dir` (and its parents) and checks that a file can be written in
// it, before a run that may be long: an unwritable --out (a file in the way, a read-only file
// system, no permission, a full disk) stops at once. IoError naming `option` and the reason.
inline void prepare_output_directory(const std::filesystem::path& dir, const char* option = "--out") {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!ec && !std::filesystem::is_directory(dir, ec))
        ec = std::make_error_code(std::errc::not_a_directory);
    if (ec)
        throw IoError(std::string("cannot create the output directory ") + option + " = " +
                      dir.string() + ": " + ec.message());
    const std::filesystem::path probe = dir / ".wearsim_write_test";
    errno = 0;
    {
        std::ofstream out(probe, std::ios::binary | std::ios::trunc);
        out << "wearsim\n";
        out.flush();
        if (!out) {
            const std::string reason = system_reason();
            std::filesystem::remove(probe, ec);
            throw IoError(std::string("cannot write in the output directory ") + option + " = " +
                          dir.string() + ": " + reason);
        }
    }
    std::filesystem::remove(probe, ec);
}

}  // namespace wearsim::detail
