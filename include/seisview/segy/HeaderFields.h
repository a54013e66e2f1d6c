#pragma once
// The fields of the binary file header and of the trace header (SEG-Y rev 2), with their byte
// positions (1-based, as the standard counts them), widths and signedness.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "seisview/segy/ByteOrder.h"

namespace seisview::segy {

enum class FieldType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float64 };

int fieldWidth(FieldType type);

struct HeaderField {
    const char* name;  // short, stable name used by `seis headers --json`
    int byte;          // 1-based: 3201..3600 in the binary header, 1..240 in a trace header
    FieldType type;
    const char* description;
};

/// A decoded field value; integers keep their full range.
struct FieldValue {
    FieldType type;
    std::int64_t i = 0;   // signed integer types
    std::uint64_t u = 0;  // unsigned integer types
    double d = 0.0;       // Float64
    bool isSigned() const;
    bool isFloat() const { return type == FieldType::Float64; }
    /// The value as a double (exact for integers up to 2^53).
    double asDouble() const;
};

/// Reads a field of `type` at `p` (already positioned at the field's first byte).
FieldValue readField(const std::uint8_t* p, FieldType type, Endian endian);

/// Reads a signed integer of 1, 2, 4 or 8 bytes: what user-chosen byte locations use.
std::int64_t readInteger(const std::uint8_t* p, int width, Endian endian);

/// Every binary-header field SEG-Y rev 2.1 defines.
const std::vector<HeaderField>& binaryHeaderFields();
/// Every trace-header field SEG-Y rev 2.1 defines (standard 240-byte header).
const std::vector<HeaderField>& traceHeaderFields();
/// A trace-header field by its short name ("iline", "cdp_x", ...), or nothing.
std::optional<HeaderField> traceHeaderField(const std::string& name);

/// Standard trace-header byte positions that the reader uses.
namespace tracebyte {
constexpr int kTraceSequenceLine = 1;
constexpr int kFieldRecord = 9;
constexpr int kCdp = 21;
constexpr int kTraceId = 29;
constexpr int kOffset = 37;
constexpr int kCoordinateScalar = 71;
constexpr int kDelay = 109;
constexpr int kSampleCount = 115;
constexpr int kSampleInterval = 117;
constexpr int kCdpX = 181;
constexpr int kCdpY = 185;
constexpr int kInline = 189;
constexpr int kCrossline = 193;
constexpr int kTimeScalar = 215;
}  // namespace tracebyte

}  // namespace seisview::segy
