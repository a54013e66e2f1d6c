#pragma once
// The derived caches' checksum (docs/formats.md): the render layer's quantised copy and min-max
// grid, the volume layer's slice copy. The independent lanes run at several GB/s, far above a
// disk's reading speed.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace seisview::workarea {

/// Four lanes, each taking every fourth little-endian 8-byte word as lane = xorshift(((lane ^
/// word) * K)), a tail zero-padded to whole words, then the lanes and the byte count folded and
/// finalised. Each step is a bijection of the lane and of the word, so any one changed word
/// always changes the sum. Fed in pieces of any size.
class CacheChecksum {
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

}  // namespace seisview::workarea
