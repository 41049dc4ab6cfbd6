// Binary images (internal): the byte writer and the bounds-checked reader of saved states
// (state.cpp) and stream checkpoints (stream_state.cpp), and their FNV-1a checksum. Values are
// stored as their bytes (doubles read back bit for bit; the byte order is checked by the
// formats).
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "wearsim/error.hpp"

namespace wearsim::detail {

class Writer {
public:
    explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
    template <class T>
    void put(const T& v) {
        const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
        out_.insert(out_.end(), p, p + sizeof(T));
    }
    template <class T>
    void put_array(const std::vector<T>& v, std::size_t n) {
        put(static_cast<std::uint64_t>(n));
        const auto* p = reinterpret_cast<const std::uint8_t*>(v.data());
        out_.insert(out_.end(), p, p + n * sizeof(T));
    }

private:
    std::vector<std::uint8_t>& out_;
};

class Reader {
public:
    // Reads in[0, size): the image without its checksum trailer.
    Reader(const std::vector<std::uint8_t>& in, std::size_t size) : in_(in), size_(size) {}
    explicit Reader(const std::vector<std::uint8_t>& in) : Reader(in, in.size()) {}
    template <class T>
    T get() {
        T v;
        take(&v, sizeof(T));
        return v;
    }
    template <class T>
    void get_array(std::vector<T>& v, std::size_t expected) {
        const auto n = get<std::uint64_t>();
        if (n != expected) fail("an array has " + std::to_string(n) + " entries, expected " +
                                std::to_string(expected));
        take(v.data(), n * sizeof(T));
    }
    // The length of the array that comes next, without reading past it.
    std::size_t peek_length() const {
        Reader probe = *this;
        return static_cast<std::size_t>(probe.get<std::uint64_t>());
    }
    bool at_end() const { return pos_ == size_; }
    std::size_t remaining() const { return size_ - pos_; }
    [[noreturn]] static void fail(const std::string& why) {
        throw RunError("saved state: " + why + "; the file is damaged or was written by another "
                       "version or scene");
    }

private:
    void take(void* dst, std::size_t n) {
        if (n > size_ - pos_) fail("it ends early");
        if (n == 0) return;  // dst may be an empty vector's null data(): no memcpy (UB)
        std::memcpy(dst, in_.data() + pos_, n);
        pos_ += n;
    }
    const std::vector<std::uint8_t>& in_;
    std::size_t size_;
    std::size_t pos_ = 0;
};


// FNV-1a, 64 bits.
inline std::uint64_t checksum(const std::uint8_t* p, std::size_t n) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (std::size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 0x100000001b3ULL;
    return h;
}

}  // namespace wearsim::detail
