#pragma once
// Writing the derived caches (the quantised copy, the min-max grid) so that no reader ever sees
// half of one, and checksumming them so that none damaged on disk is trusted. Internal to the
// render layer.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <istream>
#include <ostream>
#include <string>

#include "seisview/workarea/AtomicFile.h"

namespace seisview::render::detail {

/// A fixed-size field of a cache file, in this machine's (little-endian) byte order.
template <typename T>
void writeValue(std::ostream& out, const T& value) {
    out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <typename T>
bool readValue(std::istream& in, T& value) {
    return static_cast<bool>(in.read(reinterpret_cast<char*>(&value), sizeof(T)));
}

/// The caches' checksum (docs/formats.md): four lanes, each taking every fourth little-endian
/// 8-byte word as lane = xorshift(((lane ^ word) * K)), a tail zero-padded to whole words, then
/// the lanes and the byte count folded and finalised. Each step is a bijection of the lane and
/// of the word, so any one changed word always changes the sum; the independent lanes run at
/// several GB/s, far above a disk's reading speed. Fed in pieces of any size.
class Checksum {
  public:
    void add(const void* data, std::size_t bytes) {
        const auto* p = static_cast<const unsigned char*>(data);
        total_ += bytes;
        if (pending_ != 0) {  // fill the block a previous piece left part-done
            const std::size_t take = std::min(bytes, kBlock - pending_);
            std::memcpy(block_ + pending_, p, take);
            pending_ += take;
            p += take;
            bytes -= take;
            if (pending_ < kBlock) {
                return;
            }
            addBlocks(block_, 1);
            pending_ = 0;
        }
        const std::size_t whole = bytes / kBlock;
        addBlocks(p, whole);
        pending_ = bytes - whole * kBlock;
        std::memcpy(block_, p + whole * kBlock, pending_);
    }
    void add(const std::string& bytes) { add(bytes.data(), bytes.size()); }

    std::uint64_t value() const {
        std::uint64_t lanes[4] = {lanes_[0], lanes_[1], lanes_[2], lanes_[3]};
        unsigned char tail[kBlock] = {};
        std::memcpy(tail, block_, pending_);
        for (std::size_t w = 0; w * 8 < pending_; ++w) {
            lanes[w] = step(lanes[w], word(tail + 8 * w));
        }
        std::uint64_t h = total_;
        for (const std::uint64_t lane : lanes) {
            h = step(h, lane);
        }
        // splitmix64's finaliser: every bit of the lanes reaches every bit of the sum.
        h ^= h >> 30;
        h *= 0xbf58476d1ce4e5b9ull;
        h ^= h >> 27;
        h *= 0x94d049bb133111ebull;
        return h ^ (h >> 31);
    }

  private:
    static constexpr std::size_t kBlock = 32;

    static std::uint64_t word(const unsigned char* p) {
        std::uint64_t w;
        std::memcpy(&w, p, 8);  // little-endian, as the caches' other fields
        return w;
    }
    static std::uint64_t step(std::uint64_t lane, std::uint64_t w) {
        lane = (lane ^ w) * 0x9e3779b97f4a7c15ull;  // odd: a bijection
        return lane ^ (lane >> 29);
    }
    void addBlocks(const unsigned char* p, std::size_t blocks) {
        std::uint64_t a = lanes_[0], b = lanes_[1], c = lanes_[2], d = lanes_[3];
        for (std::size_t i = 0; i < blocks; ++i, p += kBlock) {
            a = step(a, word(p));
            b = step(b, word(p + 8));
            c = step(c, word(p + 16));
            d = step(d, word(p + 24));
        }
        lanes_[0] = a;
        lanes_[1] = b;
        lanes_[2] = c;
        lanes_[3] = d;
    }

    std::uint64_t lanes_[4] = {0x243f6a8885a308d3ull, 0x13198a2e03707344ull, 0xa4093822299f31d0ull,
                               0x082efa98ec4e6c89ull};
    unsigned char block_[kBlock] = {};
    std::size_t pending_ = 0;
    std::uint64_t total_ = 0;
};

/// The checksum of `bytes` (all of a small cache file but its last 8 bytes).
inline std::uint64_t checksumOf(const char* bytes, std::size_t size) {
    Checksum sum;
    sum.add(bytes, size);
    return sum.value();
}

/// The caches' files are written whole or not at all, their folder made where missing.
inline void writeFileAtomically(const std::string& file, const std::string& what,
                                const std::function<void(std::ostream&)>& write) {
    workarea::writeFileAtomically(file, what, write, /*makeFolder=*/true);
}

}  // namespace seisview::render::detail
