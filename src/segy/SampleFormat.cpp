#include "seisview/segy/SampleFormat.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace seisview::segy {
namespace {

float bitsToFloat(std::uint32_t bits) {
    float v;
    std::memcpy(&v, &bits, 4);
    return v;
}

std::uint32_t floatToBits(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    return bits;
}

// IBM decoding in blocks: a branch-free pass that the compiler vectorises handles every value
// whose result is a normal float; a block that holds any other value is redone exactly, value by
// value. The fraction (24 bits) converts to float without rounding, and the IBM exponent then
// scales it by adding to the float's exponent field.
// Baseline x86-64 has no byte shuffle, so the byte swap would stay scalar: an AVX2 clone,
// chosen at run time, vectorises it.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SEISVIEW_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SEISVIEW_VECTOR_CLONES
#endif

SEISVIEW_VECTOR_CLONES
DecodeStats decodeIbm(const std::uint8_t* src, std::size_t count, Endian endian, float* dst) {
    constexpr std::size_t kBlock = 256;
    DecodeStats stats;
    std::uint32_t words[kBlock];
    std::uint32_t out[kBlock];
    for (std::size_t start = 0; start < count; start += kBlock) {
        const std::size_t n = std::min(kBlock, count - start);
        std::memcpy(words, src + start * 4, n * 4);
        if (endian == Endian::Big) {
            for (std::size_t i = 0; i < n; ++i) {
                words[i] = __builtin_bswap32(words[i]);
            }
        }
        std::uint32_t outOfRange = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint32_t word = words[i];
            const std::uint32_t fraction = word & 0x00ffffffu;
            const std::int32_t exponent = static_cast<std::int32_t>((word >> 24) & 0x7fu);
            const std::uint32_t fractionBits =
                floatToBits(static_cast<float>(static_cast<std::int32_t>(fraction)));
            const std::int32_t scale = 4 * exponent - 280;  // 16^(E-64) / 2^24 as a power of two
            const std::int32_t biased = static_cast<std::int32_t>(fractionBits >> 23) + scale;
            const std::uint32_t isZero = fraction == 0;
            const std::uint32_t inRange = (biased > 0) & (biased < 255);
            outOfRange |= (isZero | inRange) ^ 1u;
            const std::uint32_t scaled = fractionBits + (static_cast<std::uint32_t>(scale) << 23);
            out[i] = (isZero ? 0u : scaled) | (word & 0x80000000u);
        }
        if (outOfRange != 0) {
            for (std::size_t i = 0; i < n; ++i) {
                out[i] = floatToBits(ibmToFloat(words[i], &stats));
            }
        }
        std::memcpy(dst + start, out, n * 4);
    }
    return stats;
}

template <typename Load>
void decodeWith(const std::uint8_t* src, std::size_t count, int width, float* dst, Load load) {
    for (std::size_t i = 0; i < count; ++i) {
        dst[i] = load(src + i * static_cast<std::size_t>(width));
    }
}

float clampDouble(double v, DecodeStats& stats) {
    if (std::isnan(v) || std::isinf(v)) {
        return static_cast<float>(v);
    }
    if (v > FLT_MAX) {
        ++stats.overflowed;
        return FLT_MAX;
    }
    if (v < -FLT_MAX) {
        ++stats.overflowed;
        return -FLT_MAX;
    }
    const float f = static_cast<float>(v);
    if (f == 0.0f && v != 0.0) {
        ++stats.underflowed;
    }
    return f;
}

template <typename Int>
Int roundSaturate(float v) {
    if (std::isnan(v)) {
        return 0;
    }
    const double r = std::nearbyint(static_cast<double>(v));
    constexpr double lo = static_cast<double>(std::numeric_limits<Int>::min());
    constexpr double hi = static_cast<double>(std::numeric_limits<Int>::max());
    if (r <= lo) {
        return std::numeric_limits<Int>::min();
    }
    if (r >= hi) {
        return std::numeric_limits<Int>::max();
    }
    return static_cast<Int>(r);
}

std::int32_t roundSaturate24(float v, bool isSigned) {
    const std::int32_t lo = isSigned ? -(1 << 23) : 0;
    const std::int32_t hi = isSigned ? (1 << 23) - 1 : (1 << 24) - 1;
    if (std::isnan(v)) {
        return 0;
    }
    const double r = std::nearbyint(static_cast<double>(v));
    return static_cast<std::int32_t>(
        std::clamp(r, static_cast<double>(lo), static_cast<double>(hi)));
}

}  // namespace

std::optional<SampleFormat> sampleFormatFromCode(int code) {
    switch (code) {
        case 1:
        case 2:
        case 3:
        case 4:
        case 5:
        case 6:
        case 7:
        case 8:
        case 9:
        case 10:
        case 11:
        case 12:
        case 15:
        case 16:
            return static_cast<SampleFormat>(code);
        default:
            return std::nullopt;
    }
}

int bytesPerSample(SampleFormat format) {
    switch (format) {
        case SampleFormat::Int8:
        case SampleFormat::UInt8:
            return 1;
        case SampleFormat::Int16:
        case SampleFormat::UInt16:
            return 2;
        case SampleFormat::Int24:
        case SampleFormat::UInt24:
            return 3;
        case SampleFormat::Ieee64:
        case SampleFormat::Int64:
        case SampleFormat::UInt64:
            return 8;
        default:
            return 4;
    }
}

const char* sampleFormatName(SampleFormat format) {
    switch (format) {
        case SampleFormat::Ibm32:
            return "ibm";
        case SampleFormat::Int32:
            return "int32";
        case SampleFormat::Int16:
            return "int16";
        case SampleFormat::FixedPointWithGain:
            return "fixed-gain";
        case SampleFormat::Ieee32:
            return "ieee";
        case SampleFormat::Ieee64:
            return "ieee64";
        case SampleFormat::Int24:
            return "int24";
        case SampleFormat::Int8:
            return "int8";
        case SampleFormat::Int64:
            return "int64";
        case SampleFormat::UInt32:
            return "uint32";
        case SampleFormat::UInt16:
            return "uint16";
        case SampleFormat::UInt64:
            return "uint64";
        case SampleFormat::UInt24:
            return "uint24";
        case SampleFormat::UInt8:
            return "uint8";
    }
    return "unknown";
}

std::optional<SampleFormat> sampleFormatFromName(const std::string& name) {
    for (int code = 1; code <= 16; ++code) {
        if (auto format = sampleFormatFromCode(code); format && name == sampleFormatName(*format)) {
            return format;
        }
    }
    if (name == "ieee32" || name == "float") {
        return SampleFormat::Ieee32;
    }
    if (name == "ibm32") {
        return SampleFormat::Ibm32;
    }
    return std::nullopt;
}

bool isDecodable(SampleFormat format) {
    return format != SampleFormat::FixedPointWithGain;
}

float ibmToFloat(std::uint32_t ibm, DecodeStats* stats) {
    const bool negative = (ibm & 0x80000000u) != 0;
    const std::uint32_t fraction = ibm & 0x00ffffffu;
    const int exponent = static_cast<int>((ibm >> 24) & 0x7fu);
    if (fraction == 0) {
        return negative ? -0.0f : 0.0f;
    }
    // Exact in double: 24 significant bits, binary exponent within [-280, 228].
    const double magnitude = std::ldexp(static_cast<double>(fraction), 4 * (exponent - 64) - 24);
    float result;
    if (magnitude > FLT_MAX) {
        result = FLT_MAX;
        if (stats != nullptr) {
            ++stats->overflowed;
        }
    } else {
        result = static_cast<float>(magnitude);  // rounds to nearest, subnormals included
        if (result == 0.0f && stats != nullptr) {
            ++stats->underflowed;
        }
    }
    return negative ? -result : result;
}

std::uint32_t floatToIbm(float value) {
    if (std::isnan(value)) {
        return 0;
    }
    const std::uint32_t sign = std::signbit(value) ? 0x80000000u : 0u;
    const double magnitude = std::fabs(static_cast<double>(value));
    if (magnitude == 0.0) {
        return sign;
    }
    if (std::isinf(magnitude)) {
        return sign | 0x7fffffffu;
    }
    int binaryExponent = 0;
    std::frexp(magnitude, &binaryExponent);  // magnitude = m * 2^binaryExponent, m in [0.5, 1)
    // Hexadecimal exponent so that the fraction lies in [1/16, 1).
    int hexExponent = binaryExponent >= 0 ? (binaryExponent + 3) / 4 : -((-binaryExponent) / 4);
    std::uint64_t fraction =
        static_cast<std::uint64_t>(std::nearbyint(std::ldexp(magnitude, 24 - 4 * hexExponent)));
    if (fraction >= (1u << 24)) {  // rounding carried into a new hex digit
        fraction >>= 4;
        ++hexExponent;
    }
    const int biased = hexExponent + 64;  // float's range always fits IBM's
    return sign | static_cast<std::uint32_t>(biased) << 24 | static_cast<std::uint32_t>(fraction);
}

DecodeStats decodeSamples(const std::uint8_t* src, std::size_t count, SampleFormat format, Endian e,
                          float* dst) {
    DecodeStats stats;
    switch (format) {
        case SampleFormat::Ibm32:
            return decodeIbm(src, count, e, dst);
        case SampleFormat::Ieee32:
            decodeWith(src, count, 4, dst,
                       [e](const std::uint8_t* p) { return bitsToFloat(loadU32(p, e)); });
            break;
        case SampleFormat::Ieee64:
            for (std::size_t i = 0; i < count; ++i) {
                dst[i] = clampDouble(loadF64(src + i * 8, e), stats);
            }
            break;
        case SampleFormat::Int32:
            decodeWith(src, count, 4, dst, [e](const std::uint8_t* p) {
                return static_cast<float>(static_cast<std::int32_t>(loadU32(p, e)));
            });
            break;
        case SampleFormat::UInt32:
            decodeWith(src, count, 4, dst,
                       [e](const std::uint8_t* p) { return static_cast<float>(loadU32(p, e)); });
            break;
        case SampleFormat::Int16:
            decodeWith(src, count, 2, dst, [e](const std::uint8_t* p) {
                return static_cast<float>(static_cast<std::int16_t>(loadU16(p, e)));
            });
            break;
        case SampleFormat::UInt16:
            decodeWith(src, count, 2, dst,
                       [e](const std::uint8_t* p) { return static_cast<float>(loadU16(p, e)); });
            break;
        case SampleFormat::Int24:
            decodeWith(src, count, 3, dst, [e](const std::uint8_t* p) {
                const std::uint32_t v = loadU24(p, e);
                return static_cast<float>(static_cast<std::int32_t>(v << 8) >> 8);
            });
            break;
        case SampleFormat::UInt24:
            decodeWith(src, count, 3, dst,
                       [e](const std::uint8_t* p) { return static_cast<float>(loadU24(p, e)); });
            break;
        case SampleFormat::Int8:
            decodeWith(src, count, 1, dst, [](const std::uint8_t* p) {
                return static_cast<float>(static_cast<std::int8_t>(*p));
            });
            break;
        case SampleFormat::UInt8:
            decodeWith(src, count, 1, dst,
                       [](const std::uint8_t* p) { return static_cast<float>(*p); });
            break;
        case SampleFormat::Int64:
            decodeWith(src, count, 8, dst, [e](const std::uint8_t* p) {
                return static_cast<float>(static_cast<std::int64_t>(loadU64(p, e)));
            });
            break;
        case SampleFormat::UInt64:
            decodeWith(src, count, 8, dst,
                       [e](const std::uint8_t* p) { return static_cast<float>(loadU64(p, e)); });
            break;
        case SampleFormat::FixedPointWithGain:
            throw std::invalid_argument("format 4 (fixed point with gain) is not decoded");
    }
    return stats;
}

void encodeSamples(const float* src, std::size_t count, SampleFormat format, Endian e,
                   std::uint8_t* dst) {
    const int width = bytesPerSample(format);
    for (std::size_t i = 0; i < count; ++i) {
        std::uint8_t* p = dst + i * static_cast<std::size_t>(width);
        const float v = src[i];
        switch (format) {
            case SampleFormat::Ibm32:
                storeU32(p, floatToIbm(v), e);
                break;
            case SampleFormat::Ieee32:
                storeU32(p, floatToBits(v), e);
                break;
            case SampleFormat::Ieee64: {
                const double d = v;
                std::uint64_t bits;
                std::memcpy(&bits, &d, 8);
                storeU64(p, bits, e);
                break;
            }
            case SampleFormat::Int32:
                storeU32(p, static_cast<std::uint32_t>(roundSaturate<std::int32_t>(v)), e);
                break;
            case SampleFormat::UInt32:
                storeU32(p, roundSaturate<std::uint32_t>(v), e);
                break;
            case SampleFormat::Int16:
                storeU16(p, static_cast<std::uint16_t>(roundSaturate<std::int16_t>(v)), e);
                break;
            case SampleFormat::UInt16:
                storeU16(p, roundSaturate<std::uint16_t>(v), e);
                break;
            case SampleFormat::Int24:
                storeU24(p, static_cast<std::uint32_t>(roundSaturate24(v, true)) & 0xffffffu, e);
                break;
            case SampleFormat::UInt24:
                storeU24(p, static_cast<std::uint32_t>(roundSaturate24(v, false)), e);
                break;
            case SampleFormat::Int8:
                *p = static_cast<std::uint8_t>(roundSaturate<std::int8_t>(v));
                break;
            case SampleFormat::UInt8:
                *p = roundSaturate<std::uint8_t>(v);
                break;
            case SampleFormat::Int64:
                storeU64(p, static_cast<std::uint64_t>(roundSaturate<std::int64_t>(v)), e);
                break;
            case SampleFormat::UInt64:
                storeU64(p, roundSaturate<std::uint64_t>(v), e);
                break;
            case SampleFormat::FixedPointWithGain:
                throw std::invalid_argument("format 4 (fixed point with gain) cannot be written");
        }
    }
}

}  // namespace seisview::segy
