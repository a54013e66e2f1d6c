#pragma once
// Loads and stores of integers in a chosen byte order, from unaligned memory.

#include <cstdint>
#include <cstring>
#include <string>

namespace seisview::segy {

enum class Endian { Big, Little };

inline const char* endianName(Endian endian) {
    return endian == Endian::Big ? "big" : "little";
}

inline std::uint16_t loadU16(const std::uint8_t* p, Endian e) {
    return e == Endian::Big ? static_cast<std::uint16_t>(p[0] << 8 | p[1])
                            : static_cast<std::uint16_t>(p[1] << 8 | p[0]);
}

inline std::uint32_t loadU24(const std::uint8_t* p, Endian e) {
    return e == Endian::Big ? (std::uint32_t{p[0]} << 16 | std::uint32_t{p[1]} << 8 | p[2])
                            : (std::uint32_t{p[2]} << 16 | std::uint32_t{p[1]} << 8 | p[0]);
}

inline std::uint32_t loadU32(const std::uint8_t* p, Endian e) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return e == Endian::Big ? __builtin_bswap32(v) : v;
}

inline std::uint64_t loadU64(const std::uint8_t* p, Endian e) {
    std::uint64_t v;
    std::memcpy(&v, p, 8);
    return e == Endian::Big ? __builtin_bswap64(v) : v;
}

inline double loadF64(const std::uint8_t* p, Endian e) {
    const std::uint64_t bits = loadU64(p, e);
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
}

inline void storeU16(std::uint8_t* p, std::uint16_t v, Endian e) {
    if (e == Endian::Big) {
        p[0] = static_cast<std::uint8_t>(v >> 8);
        p[1] = static_cast<std::uint8_t>(v);
    } else {
        p[0] = static_cast<std::uint8_t>(v);
        p[1] = static_cast<std::uint8_t>(v >> 8);
    }
}

inline void storeU24(std::uint8_t* p, std::uint32_t v, Endian e) {
    const std::uint8_t b[3] = {static_cast<std::uint8_t>(v >> 16),
                               static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v)};
    for (int i = 0; i < 3; ++i) {
        p[i] = e == Endian::Big ? b[i] : b[2 - i];
    }
}

inline void storeU32(std::uint8_t* p, std::uint32_t v, Endian e) {
    if (e == Endian::Big) {
        v = __builtin_bswap32(v);
    }
    std::memcpy(p, &v, 4);
}

inline void storeU64(std::uint8_t* p, std::uint64_t v, Endian e) {
    if (e == Endian::Big) {
        v = __builtin_bswap64(v);
    }
    std::memcpy(p, &v, 8);
}

}  // namespace seisview::segy
