#pragma once
// The sample formats of SEG-Y rev 2 (binary header bytes 3225-3226) and their decoding to float32.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "seisview/segy/ByteOrder.h"

namespace seisview::segy {

enum class SampleFormat : int {
    Ibm32 = 1,
    Int32 = 2,
    Int16 = 3,
    FixedPointWithGain = 4,  // obsolete; recognised and refused
    Ieee32 = 5,
    Ieee64 = 6,
    Int24 = 7,
    Int8 = 8,
    Int64 = 9,
    UInt32 = 10,
    UInt16 = 11,
    UInt64 = 12,
    UInt24 = 15,
    UInt8 = 16,
};

/// The format for a binary-header code, or nothing when SEG-Y defines no such code.
std::optional<SampleFormat> sampleFormatFromCode(int code);
/// Bytes per sample of a format.
int bytesPerSample(SampleFormat format);
/// A short name: "ibm", "int32", "int16", "fixed-gain", "ieee", "ieee64", "int24", "int8", ...
const char* sampleFormatName(SampleFormat format);
/// The format for a name that `seis synth --format` accepts ("ibm", "ieee", "int16", ...).
std::optional<SampleFormat> sampleFormatFromName(const std::string& name);
/// Whether the decoder handles this format (everything but the obsolete format 4).
bool isDecodable(SampleFormat format);

/// What decoding found that a user should hear about.
struct DecodeStats {
    /// IBM values beyond float's range, stored as +-FLT_MAX; also doubles and 64-bit integers
    /// beyond float's range.
    std::uint64_t overflowed = 0;
    /// Non-zero values below float's smallest subnormal, stored as a signed zero.
    std::uint64_t underflowed = 0;

    DecodeStats& operator+=(const DecodeStats& other) {
        overflowed += other.overflowed;
        underflowed += other.underflowed;
        return *this;
    }
};

/// Decodes `count` samples starting at `src` into `dst`. `format` must be decodable.
DecodeStats decodeSamples(const std::uint8_t* src, std::size_t count, SampleFormat format,
                          Endian endian, float* dst);

/// Encodes `count` floats into `format` (rounded to nearest, saturated to the format's range).
/// Used by the synthetic survey writer and the tests.
void encodeSamples(const float* src, std::size_t count, SampleFormat format, Endian endian,
                   std::uint8_t* dst);

/// One IBM System/360 single-precision value (already in host order) to float, exactly where float
/// can hold it, rounded to nearest in float's subnormal range, +-FLT_MAX beyond its range.
float ibmToFloat(std::uint32_t ibm, DecodeStats* stats = nullptr);
/// Float to IBM, rounded to nearest; NaN becomes 0, infinities the largest IBM value.
std::uint32_t floatToIbm(float value);

}  // namespace seisview::segy
