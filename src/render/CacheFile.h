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
#include "seisview/workarea/CacheChecksum.h"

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

/// The caches' checksum (docs/formats.md), the one the volume layer's slice copy uses too.
using Checksum = workarea::CacheChecksum;

/// The checksum of `bytes` (all of a small cache file but its last 8 bytes).
inline std::uint64_t checksumOf(const char* bytes, std::size_t size) {
    Checksum sum;
    sum.add(bytes, size);
    return sum.value();
}

/// A large cache file's contents: `header`, then the `size` bytes at `bytes` in chunks of 16 MiB
/// (each added to the checksum as it goes out; `afterChunk`, where given, told the bytes done
/// after each, may throw to cancel), then the checksum of all of it.
inline void writeSummed(std::ostream& out, const std::string& header, const char* bytes,
                        std::uint64_t size,
                        const std::function<void(std::uint64_t)>& afterChunk = {}) {
    constexpr std::uint64_t kChunkBytes = std::uint64_t{1} << 24;
    Checksum sum;
    sum.add(header);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    for (std::uint64_t done = 0; out && done < size;) {
        const std::uint64_t chunk = std::min(kChunkBytes, size - done);
        sum.add(bytes + done, chunk);
        out.write(bytes + done, static_cast<std::streamsize>(chunk));
        done += chunk;
        if (afterChunk) {
            afterChunk(done);
        }
    }
    writeValue(out, sum.value());
}

/// The caches' files are written whole or not at all, their folder made where missing.
inline void writeFileAtomically(const std::string& file, const std::string& what,
                                const std::function<void(std::ostream&)>& write) {
    workarea::writeFileAtomically(file, what, write, /*makeFolder=*/true);
}

}  // namespace seisview::render::detail
