#pragma once
// Writes SEG-Y files: the synthetic surveys of `seis synth` and the edge cases the tests need.
// The file is written under a temporary name and renamed into place by finish(), so a failed or
// abandoned write never leaves a file that looks whole.

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "seisview/segy/ByteOrder.h"
#include "seisview/segy/SampleFormat.h"
#include "seisview/segy/TextHeader.h"

namespace seisview::segy {

/// A field to set in a header: 1-based byte, width 1, 2, 4 or 8, value (two's complement).
struct FieldSetting {
    int byte;
    int width;
    std::int64_t value;
};

struct WriterOptions {
    SampleFormat format = SampleFormat::Ibm32;
    Endian endian = Endian::Big;
    std::int64_t samples = 0;
    int intervalUs = 4000;
    TextEncoding textEncoding = TextEncoding::Ebcdic;
    std::string textHeader;                        // padded to 3200 characters
    std::vector<std::string> extendedTextHeaders;  // each padded to 3200 characters
    /// Revision 1 for big-endian files; little-endian files are rev 2 with the byte-order marker,
    /// unless this is false (a file that a reader must detect).
    bool byteOrderMarkerForLittleEndian = true;
    std::vector<FieldSetting> binaryFields;  // applied last: byte positions 3201..3600
};

/// The 240-byte standard trace header under construction.
class TraceHeaderBytes {
  public:
    explicit TraceHeaderBytes(Endian endian) : endian_(endian) { bytes_.fill(0); }
    void set(int byte, int width, std::int64_t value);
    const std::uint8_t* data() const { return bytes_.data(); }

  private:
    Endian endian_;
    std::array<std::uint8_t, 240> bytes_;
};

class SegyWriter {
  public:
    SegyWriter(std::string path, WriterOptions options);
    ~SegyWriter();
    SegyWriter(const SegyWriter&) = delete;
    SegyWriter& operator=(const SegyWriter&) = delete;

    /// A header with this writer's byte order, sample count and interval filled in.
    TraceHeaderBytes makeTraceHeader() const;
    /// Appends a trace, encoding `samples` (options.samples floats) in the file's format.
    void writeTrace(const TraceHeaderBytes& header, const float* samples);
    /// Appends a trace whose sample bytes are given as they are to be stored.
    void writeRawTrace(const TraceHeaderBytes& header, const std::uint8_t* sampleBytes);
    /// Flushes, closes and renames the file into place. Throws std::runtime_error on I/O errors.
    void finish();

    const WriterOptions& options() const { return options_; }

  private:
    void writeHeaders();
    void write(const void* bytes, std::size_t count);

    std::string path_;
    std::string temporaryPath_;
    WriterOptions options_;
    std::FILE* file_ = nullptr;
    std::vector<std::uint8_t> encoded_;
};

}  // namespace seisview::segy
