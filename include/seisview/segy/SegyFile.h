#pragma once
// A SEG-Y file (rev 0, 1, 2) opened read-only through a memory map. Opening reads the textual and
// binary headers and the first trace header, works out the byte order, sample format, sample count
// and trace layout, and checks them against the file size before anything is allocated. Samples
// are decoded on request, a trace at a time.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "seisview/segy/ByteOrder.h"
#include "seisview/segy/HeaderFields.h"
#include "seisview/segy/MappedFile.h"
#include "seisview/segy/SampleFormat.h"
#include "seisview/segy/TextHeader.h"

namespace seisview::segy {

constexpr std::uint64_t kBinaryHeaderOffset = 3200;
constexpr std::uint64_t kBinaryHeaderBytes = 400;
constexpr std::uint64_t kTraceHeaderBytes = 240;
constexpr std::uint32_t kByteOrderMarker = 0x01020304u;

/// How the byte order was settled.
enum class EndianSource { Override, Marker, Detected, Default };
/// Where the sample interval came from.
enum class IntervalSource { BinaryHeader, TraceHeader, ExtendedBinaryHeader, Default };

struct OpenOptions {
    std::optional<Endian> endian;        // nothing: the marker, else detected
    std::optional<SampleFormat> format;  // nothing: the binary header's code
    /// Read only the textual and binary headers, without checking the format, sample count or
    /// trace layout: for looking at the headers of a file that does not open as a whole. Such a
    /// file has no traces.
    bool headersOnly = false;
};

struct Sampling {
    std::int64_t count = 0;
    double intervalUs = 0.0;  // microseconds (or millimetres in depth)
    double firstMs = 0.0;     // delay recording time with its scalar applied
    IntervalSource intervalSource = IntervalSource::Default;
};

class SegyFile {
  public:
    /// Opens and checks `path`. Throws SegyError naming the file and byte offset on bad input.
    explicit SegyFile(const std::string& path, const OpenOptions& options = {});

    const std::string& path() const { return map_.path(); }
    const MappedFile& map() const { return map_; }
    std::uint64_t fileSize() const { return map_.size(); }

    Endian endian() const { return endian_; }
    EndianSource endianSource() const { return endianSource_; }
    TextEncoding textEncoding() const { return textEncoding_; }
    /// The 3200-byte textual header decoded to ASCII.
    std::string textHeader() const;
    /// Extended textual headers, decoded, in file order (the end stanza included).
    const std::vector<std::string>& extendedTextHeaders() const { return extendedText_; }
    /// The count at byte 3505 as written (-1 for "variable, ends with an end stanza").
    int declaredExtendedTextHeaders() const { return declaredExtendedText_; }

    /// A binary-header field by its 1-based file byte position (3201..3600).
    FieldValue binaryField(const HeaderField& field) const;
    int revisionMajor() const { return revisionMajor_; }
    int revisionMinor() const { return revisionMinor_; }
    /// The format code written in the binary header (which may be overridden or invalid).
    int declaredFormatCode() const { return declaredFormatCode_; }

    SampleFormat format() const { return format_; }
    const Sampling& sampling() const { return sampling_; }
    std::int64_t samplesPerTrace() const { return sampling_.count; }
    /// Additional 240-byte trace headers per trace (rev 2 byte 3507).
    int extraTraceHeaders() const { return extraTraceHeaders_; }
    std::uint64_t firstTraceOffset() const { return firstTraceOffset_; }
    std::uint64_t traceStride() const { return traceStride_; }
    std::int64_t traceCount() const { return traceCount_; }

    /// Byte offset of a trace's header in the file.
    std::uint64_t traceOffset(std::int64_t trace) const {
        return firstTraceOffset_ + static_cast<std::uint64_t>(trace) * traceStride_;
    }
    /// The 240-byte standard header of a trace, in the map.
    const std::uint8_t* traceHeader(std::int64_t trace) const {
        return map_.data() + traceOffset(trace);
    }
    /// The raw sample bytes of a trace, in the map.
    const std::uint8_t* traceSamples(std::int64_t trace) const {
        return traceHeader(trace) + kTraceHeaderBytes * (1 + extraTraceHeaders_);
    }
    /// A trace-header integer at 1-based byte `byte` of `width` bytes (1, 2, 4 or 8).
    std::int64_t traceField(std::int64_t trace, int byte, int width = 4) const;
    FieldValue traceField(std::int64_t trace, const HeaderField& field) const;

    /// Decodes one trace into `out` (samplesPerTrace() floats). Throws SegyError for a trace
    /// out of range.
    DecodeStats readTrace(std::int64_t trace, float* out) const;

    /// Things a user should know that do not stop reading (header disagreements, fallbacks).
    const std::vector<std::string>& warnings() const { return warnings_; }

  private:
    void settleEndian(const OpenOptions& options);
    void readTextHeaders();
    void settleFormat(const OpenOptions& options);
    void settleLayout();
    void settleSampling();

    MappedFile map_;
    Endian endian_ = Endian::Big;
    EndianSource endianSource_ = EndianSource::Default;
    TextEncoding textEncoding_ = TextEncoding::Ascii;
    std::vector<std::string> extendedText_;
    int declaredExtendedText_ = 0;
    int revisionMajor_ = 0;
    int revisionMinor_ = 0;
    int declaredFormatCode_ = 0;
    SampleFormat format_ = SampleFormat::Ibm32;
    Sampling sampling_;
    int extraTraceHeaders_ = 0;
    std::uint64_t firstTraceOffset_ = 0;
    std::uint64_t traceStride_ = 0;
    std::int64_t traceCount_ = 0;
    std::vector<std::string> warnings_;
};

const char* endianSourceName(EndianSource source);
const char* intervalSourceName(IntervalSource source);

}  // namespace seisview::segy
