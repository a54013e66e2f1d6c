#include "seisview/segy/SegyFile.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "seisview/segy/Error.h"

namespace seisview::segy {
namespace {

constexpr std::uint64_t kHeadersEnd = kBinaryHeaderOffset + kBinaryHeaderBytes;  // 3600
constexpr int kMaxExtraTraceHeaders = 1000;

// How plausible the binary header is when read in byte order `e`: a defined format code counts
// most, then a sample count that divides the file into whole traces.
int plausibility(const MappedFile& map, Endian e) {
    const std::uint8_t* bin = map.data() + kBinaryHeaderOffset;
    const auto format = sampleFormatFromCode(static_cast<std::int16_t>(loadU16(bin + 24, e)));
    int score = format ? 2 : 0;
    const std::int64_t ext = static_cast<std::int16_t>(loadU16(bin + 304, e));
    std::uint64_t samples = loadU16(bin + 20, e);
    const std::uint64_t first = kHeadersEnd + static_cast<std::uint64_t>(ext > 0 ? ext : 0) * 3200;
    if (samples == 0 && first + kTraceHeaderBytes <= map.size()) {
        samples = loadU16(map.data() + first + tracebyte::kSampleCount - 1, e);
    }
    const std::uint64_t stride =
        kTraceHeaderBytes + samples * (format ? bytesPerSample(*format) : 4);
    if (samples > 0 && first < map.size() && (map.size() - first) % stride == 0) {
        score += 1;
    }
    return score;
}

std::string formatList() {
    return "1-12, 15 or 16";
}

// Whether most bytes of a block read as printable characters in either encoding.
bool isMostlyText(const std::uint8_t* block, std::size_t size) {
    const std::string decoded = decodeText(block, size, detectTextEncoding(block, size));
    std::size_t printable = 0;
    for (std::size_t i = 0; i < size; ++i) {
        // decodeText turns what is not printable into spaces; raw spaces count as text too.
        printable += decoded[i] != ' ' || block[i] == 0x20 || block[i] == 0x40;
    }
    return printable * 4 >= size * 3;
}

// Seismic Unix files are SEG-Y traces (4-byte floats) without the file headers: the first trace
// header's sample count then divides the file into whole traces.
bool looksLikeSeismicUnix(const MappedFile& map) {
    for (Endian e : {Endian::Little, Endian::Big}) {
        const std::uint64_t samples = loadU16(map.data() + tracebyte::kSampleCount - 1, e);
        if (samples > 0 && map.size() % (kTraceHeaderBytes + 4 * samples) == 0) {
            return true;
        }
    }
    return false;
}

}  // namespace

const char* endianSourceName(EndianSource source) {
    switch (source) {
        case EndianSource::Override:
            return "override";
        case EndianSource::Marker:
            return "marker";
        case EndianSource::Detected:
            return "detected";
        case EndianSource::Default:
            return "default";
    }
    return "default";
}

const char* intervalSourceName(IntervalSource source) {
    switch (source) {
        case IntervalSource::BinaryHeader:
            return "binary header";
        case IntervalSource::TraceHeader:
            return "trace header";
        case IntervalSource::ExtendedBinaryHeader:
            return "extended binary header";
        case IntervalSource::Default:
            return "default";
    }
    return "default";
}

SegyFile::SegyFile(const std::string& path, const OpenOptions& options) : map_(path) {
    if (map_.size() < kHeadersEnd) {
        throw SegyError(path,
                        "is " + std::to_string(map_.size()) +
                            " bytes, shorter than the 3600 bytes of textual and binary header "
                            "that every SEG-Y file starts with",
                        map_.size());
    }
    settleEndian(options);
    const std::uint8_t* bin = map_.data() + kBinaryHeaderOffset;
    revisionMajor_ = bin[300];
    revisionMinor_ = bin[301];
    if (options.headersOnly) {
        declaredFormatCode_ = static_cast<std::int16_t>(loadU16(map_.data() + 3224, endian_));
        try {
            readTextHeaders();
        } catch (const SegyError& e) {
            warnings_.push_back(e.message());
        }
        return;
    }
    settleFormat(options);
    readTextHeaders();
    settleLayout();
    settleSampling();
}

void SegyFile::settleEndian(const OpenOptions& options) {
    if (options.endian) {
        endian_ = *options.endian;
        endianSource_ = EndianSource::Override;
        return;
    }
    const std::uint32_t marker = loadU32(map_.data() + 3296, Endian::Big);
    if (marker == kByteOrderMarker || marker == __builtin_bswap32(kByteOrderMarker)) {
        endian_ = marker == kByteOrderMarker ? Endian::Big : Endian::Little;
        endianSource_ = EndianSource::Marker;
        return;
    }
    if (plausibility(map_, Endian::Little) > plausibility(map_, Endian::Big)) {
        endian_ = Endian::Little;
        endianSource_ = EndianSource::Detected;
    } else {
        endian_ = Endian::Big;
        endianSource_ = EndianSource::Default;
    }
}

void SegyFile::readTextHeaders() {
    textEncoding_ = detectTextEncoding(map_.data(), kTextHeaderBytes);
    declaredExtendedText_ = static_cast<std::int16_t>(loadU16(map_.data() + 3504, endian_));
    if (declaredExtendedText_ < -1) {
        throw SegyError(path(),
                        "the number of extended textual headers is " +
                            std::to_string(declaredExtendedText_) +
                            "; SEG-Y allows 0 or more, or -1 for a variable number",
                        3504);
    }
    std::uint64_t offset = kHeadersEnd;
    const auto readBlock = [&](int index) {
        if (offset + kTextHeaderBytes > map_.size()) {
            throw SegyError(path(),
                            "extended textual header " + std::to_string(index + 1) +
                                " would end past the end of the file (" +
                                std::to_string(map_.size()) + " bytes); byte 3505 declares " +
                                std::to_string(declaredExtendedText_),
                            offset);
        }
        const std::uint8_t* block = map_.data() + offset;
        extendedText_.push_back(
            decodeText(block, kTextHeaderBytes, detectTextEncoding(block, kTextHeaderBytes)));
        offset += kTextHeaderBytes;
    };
    if (declaredExtendedText_ > 0) {
        for (int i = 0; i < declaredExtendedText_; ++i) {
            readBlock(i);
        }
    } else if (declaredExtendedText_ == -1) {
        // Read up to the end stanza, but stop at the first block that is not text: the traces
        // begin there, and a file without the stanza is not read whole into strings.
        for (int i = 0; extendedText_.empty() || !isEndTextStanza(extendedText_.back()); ++i) {
            const bool text = offset + kTextHeaderBytes <= map_.size() &&
                              isMostlyText(map_.data() + offset, kTextHeaderBytes);
            if (!text) {
                throw SegyError(path(),
                                "byte 3505 declares a variable number of extended textual "
                                "headers (-1), but no ((SEG: EndText)) stanza ends them: block " +
                                    std::to_string(i + 1) + " is not text",
                                offset);
            }
            readBlock(i);
        }
    }
    firstTraceOffset_ = offset;
}

void SegyFile::settleFormat(const OpenOptions& options) {
    declaredFormatCode_ = static_cast<std::int16_t>(loadU16(map_.data() + 3224, endian_));
    if (options.format) {
        format_ = *options.format;
        if (static_cast<int>(format_) != declaredFormatCode_) {
            warnings_.push_back("sample format " + std::to_string(static_cast<int>(format_)) +
                                " (" + sampleFormatName(format_) +
                                ") given by the user; the binary header says " +
                                std::to_string(declaredFormatCode_));
        }
        return;
    }
    const auto format = sampleFormatFromCode(declaredFormatCode_);
    if (!format) {
        throw SegyError(path(),
                        "unknown sample format code " + std::to_string(declaredFormatCode_) +
                            " in the binary header (read " + endianName(endian_) +
                            "-endian); SEG-Y defines " + formatList() +
                            (looksLikeSeismicUnix(map_)
                                 ? ". The file looks like Seismic Unix (traces without SEG-Y's "
                                   "3600 bytes of headers), which is not SEG-Y"
                                 : ". Give the format (--format) or byte order (--endian) if "
                                   "the header is wrong"),
                        3224);
    }
    format_ = *format;
}

void SegyFile::settleLayout() {
    const std::uint8_t* bin = map_.data() + kBinaryHeaderOffset;
    const bool rev2 = revisionMajor_ == 2;
    if (rev2) {
        const std::uint64_t declaredFirst = loadU64(bin + 320, endian_);
        if (declaredFirst != 0 && declaredFirst != firstTraceOffset_) {
            if (declaredFirst >= kHeadersEnd && declaredFirst <= map_.size()) {
                firstTraceOffset_ = declaredFirst;
            } else {
                warnings_.push_back("ignored the first-trace offset " +
                                    std::to_string(declaredFirst) +
                                    " at byte 3521: it lies outside the file");
            }
        }
    }

    // Sample count: rev 2's extended count overrides; 0 in the binary header falls back to the
    // first trace header.
    std::int64_t samples = loadU16(bin + 20, endian_);
    if (rev2) {
        const auto extended = static_cast<std::int32_t>(loadU32(bin + 68, endian_));
        if (extended > 0) {
            samples = extended;
        }
    }
    const bool haveTraceHeader = firstTraceOffset_ + kTraceHeaderBytes <= map_.size();
    const std::int64_t headerSampleCount =
        haveTraceHeader
            ? loadU16(map_.data() + firstTraceOffset_ + tracebyte::kSampleCount - 1, endian_)
            : 0;
    if (samples == 0 && headerSampleCount > 0) {
        samples = headerSampleCount;
        warnings_.push_back(
            "the binary header's sample count (byte 3221) is 0; used the first "
            "trace header's (" +
            std::to_string(headerSampleCount) + ")");
    } else if (samples > 0 && headerSampleCount > 0 && headerSampleCount != samples) {
        warnings_.push_back("the first trace header says " + std::to_string(headerSampleCount) +
                            " samples, the binary header " + std::to_string(samples) +
                            "; the binary header's count is used");
    }
    if (samples <= 0) {
        throw SegyError(path(),
                        "the number of samples per trace is 0 in the binary header (byte 3221)"
                        " and in the first trace header (byte " +
                            std::to_string(firstTraceOffset_ + tracebyte::kSampleCount) + ")",
                        3220);
    }
    sampling_.count = samples;

    if (firstTraceOffset_ > map_.size()) {
        throw SegyError(path(), "the headers end past the end of the file", map_.size());
    }
    const std::uint64_t available = map_.size() - firstTraceOffset_;
    const std::uint64_t sampleBytes = static_cast<std::uint64_t>(samples) * bytesPerSample(format_);
    const auto strideWith = [&](std::int64_t extra) {
        return kTraceHeaderBytes * static_cast<std::uint64_t>(1 + extra) + sampleBytes;
    };
    if (rev2) {
        // Additional trace headers (byte 3507). The standard gives the field 4 bytes; some
        // writers (segyio's test files among them) store 2. Take the reading under which the file
        // holds whole traces.
        const auto wide = static_cast<std::int32_t>(loadU32(bin + 306, endian_));
        const auto narrow = static_cast<std::int16_t>(loadU16(bin + 306, endian_));
        std::int64_t chosen = -1;
        for (const std::int64_t candidate : {std::int64_t{wide}, std::int64_t{narrow}}) {
            if (candidate >= 0 && candidate <= kMaxExtraTraceHeaders && chosen < 0 &&
                available % strideWith(candidate) == 0) {
                chosen = candidate;
            }
        }
        if (chosen < 0 && wide != 0) {
            warnings_.push_back("ignored the count of additional trace headers at byte 3507 (" +
                                std::to_string(wide) + "): no reading of it fits the file size");
        }
        extraTraceHeaders_ = static_cast<int>(std::max<std::int64_t>(chosen, 0));
    }
    traceStride_ = strideWith(extraTraceHeaders_);
    if (available % traceStride_ != 0) {
        const std::uint64_t whole = available / traceStride_;
        throw SegyError(
            path(),
            "the file does not hold a whole number of traces: after the headers (" +
                std::to_string(firstTraceOffset_) + " bytes) come " + std::to_string(available) +
                " bytes, not a multiple of the " + std::to_string(traceStride_) +
                "-byte trace (240-byte header + " + std::to_string(samples) + " samples of " +
                std::to_string(bytesPerSample(format_)) + " bytes, format " +
                std::to_string(static_cast<int>(format_)) + "); trace " + std::to_string(whole) +
                " is cut short. The file is truncated, or its sample count "
                "(byte 3221) or format (byte 3225) is wrong",
            firstTraceOffset_ + whole * traceStride_, static_cast<std::int64_t>(whole));
    }
    traceCount_ = static_cast<std::int64_t>(available / traceStride_);
    if (rev2) {
        const std::uint64_t declaredCount = loadU64(bin + 312, endian_);
        if (declaredCount != 0 && declaredCount != static_cast<std::uint64_t>(traceCount_)) {
            warnings_.push_back("byte 3513 declares " + std::to_string(declaredCount) +
                                " traces; the file size gives " + std::to_string(traceCount_));
        }
    }
    if (format_ == SampleFormat::FixedPointWithGain) {
        // Format 4 keeps a zero byte in front of the gain byte. Files that say 4 but hold floats
        // are common; say so instead of decoding garbage.
        bool leadingZero = true;
        const std::int64_t check = traceCount_ > 0 ? std::min<std::int64_t>(samples, 256) : 0;
        for (std::int64_t i = 0; i < check && leadingZero; ++i) {
            const std::uint8_t* sample = traceSamples(0) + i * 4;
            leadingZero = (endian_ == Endian::Big ? sample[0] : sample[3]) == 0;
        }
        throw SegyError(path(),
                        std::string("sample format 4 (fixed point with gain, obsolete) is not "
                                    "supported") +
                            (leadingZero ? ""
                                         : "; its samples do not have format 4's zero leading "
                                           "byte, so the file probably holds floats: try "
                                           "--format 5 (IEEE) or --format 1 (IBM)"),
                        3224);
    }
}

void SegyFile::settleSampling() {
    const std::uint8_t* bin = map_.data() + kBinaryHeaderOffset;
    const std::int64_t binaryInterval = static_cast<std::int16_t>(loadU16(bin + 16, endian_));
    const std::int64_t traceInterval =
        traceCount_ > 0 ? traceField(0, tracebyte::kSampleInterval, 2) : 0;
    const double extendedInterval = revisionMajor_ == 2 ? loadF64(bin + 72, endian_) : 0.0;
    if (std::isfinite(extendedInterval) && extendedInterval > 0.0) {
        sampling_.intervalUs = extendedInterval;
        sampling_.intervalSource = IntervalSource::ExtendedBinaryHeader;
    } else if (binaryInterval > 0) {
        sampling_.intervalUs = static_cast<double>(binaryInterval);
        sampling_.intervalSource = IntervalSource::BinaryHeader;
        if (traceInterval > 0 && traceInterval != binaryInterval) {
            warnings_.push_back("the first trace header's sample interval (" +
                                std::to_string(traceInterval) +
                                " us) differs from the binary header's (" +
                                std::to_string(binaryInterval) + " us), which is used");
        }
    } else if (traceInterval > 0) {
        sampling_.intervalUs = static_cast<double>(traceInterval);
        sampling_.intervalSource = IntervalSource::TraceHeader;
    } else {
        sampling_.intervalUs = 4000.0;
        sampling_.intervalSource = IntervalSource::Default;
        warnings_.push_back("no positive sample interval in the binary header (" +
                            std::to_string(binaryInterval) + ") or the first trace header (" +
                            std::to_string(traceInterval) + "); 4000 us assumed");
    }

    if (traceCount_ > 0) {
        const double delay = static_cast<double>(traceField(0, tracebyte::kDelay, 2));
        const std::int64_t scalar = traceField(0, tracebyte::kTimeScalar, 2);
        const std::int64_t magnitude = scalar < 0 ? -scalar : scalar;
        if (scalar == 0 || magnitude == 1) {
            sampling_.firstMs = delay;
        } else if (magnitude == 10 || magnitude == 100 || magnitude == 1000 || magnitude == 10000) {
            sampling_.firstMs = scalar > 0 ? delay * static_cast<double>(magnitude)
                                           : delay / static_cast<double>(magnitude);
        } else {
            sampling_.firstMs = delay;
            warnings_.push_back("ignored the time scalar " + std::to_string(scalar) +
                                " (trace header byte 215): not a power of ten");
        }
    }
}

std::string SegyFile::textHeader() const {
    return decodeText(map_.data(), kTextHeaderBytes, textEncoding_);
}

FieldValue SegyFile::binaryField(const HeaderField& field) const {
    return readField(map_.data() + field.byte - 1, field.type, endian_);
}

std::int64_t SegyFile::traceField(std::int64_t trace, int byte, int width) const {
    const int headerBytes = static_cast<int>(kTraceHeaderBytes) * (1 + extraTraceHeaders_);
    if (trace < 0 || trace >= traceCount_) {
        throw SegyError(path(), "no trace " + std::to_string(trace) + "; the file holds " +
                                    std::to_string(traceCount_));
    }
    if (byte < 1 || static_cast<std::int64_t>(byte) + width - 1 > headerBytes ||
        (width != 1 && width != 2 && width != 4 && width != 8)) {
        throw SegyError(path(), "trace header field at byte " + std::to_string(byte) +
                                    " of width " + std::to_string(width) + " lies outside the " +
                                    std::to_string(headerBytes) + "-byte trace header");
    }
    return readInteger(traceHeader(trace) + byte - 1, width, endian_);
}

FieldValue SegyFile::traceField(std::int64_t trace, const HeaderField& field) const {
    traceField(trace, field.byte, fieldWidth(field.type));  // range checks
    return readField(traceHeader(trace) + field.byte - 1, field.type, endian_);
}

DecodeStats SegyFile::readTrace(std::int64_t trace, float* out) const {
    if (trace < 0 || trace >= traceCount_) {
        throw SegyError(path(), "no trace " + std::to_string(trace) + "; the file holds " +
                                    std::to_string(traceCount_));
    }
    return decodeSamples(traceSamples(trace), static_cast<std::size_t>(sampling_.count), format_,
                         endian_, out);
}

}  // namespace seisview::segy
