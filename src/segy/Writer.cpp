#include "seisview/segy/Writer.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace seisview::segy {
namespace {

void setInteger(std::uint8_t* p, int width, std::int64_t value, Endian e) {
    switch (width) {
        case 1:
            *p = static_cast<std::uint8_t>(value);
            break;
        case 2:
            storeU16(p, static_cast<std::uint16_t>(value), e);
            break;
        case 4:
            storeU32(p, static_cast<std::uint32_t>(value), e);
            break;
        case 8:
            storeU64(p, static_cast<std::uint64_t>(value), e);
            break;
        default:
            throw std::invalid_argument("header fields are 1, 2, 4 or 8 bytes wide");
    }
}

std::runtime_error ioError(const std::string& what, const std::string& path) {
    return std::runtime_error(path + ": " + what + ": " + std::strerror(errno));
}

}  // namespace

void TraceHeaderBytes::set(int byte, int width, std::int64_t value) {
    if (byte < 1 || byte + width - 1 > 240) {
        throw std::out_of_range("trace header byte " + std::to_string(byte) + " out of range");
    }
    setInteger(bytes_.data() + byte - 1, width, value, endian_);
}

SegyWriter::SegyWriter(std::string path, WriterOptions options)
    : path_(std::move(path)), options_(std::move(options)) {
    if (options_.samples <= 0) {
        throw std::invalid_argument("a SEG-Y file needs at least one sample per trace");
    }
    temporaryPath_ = path_ + ".partial-" + std::to_string(::getpid());
    file_ = std::fopen(temporaryPath_.c_str(), "wb");
    if (file_ == nullptr) {
        throw ioError("cannot create", path_);
    }
    try {
        writeHeaders();
    } catch (...) {
        std::fclose(file_);
        file_ = nullptr;
        std::remove(temporaryPath_.c_str());
        throw;
    }
}

void SegyWriter::writeHeaders() {
    const Endian e = options_.endian;
    const auto text = encodeText(options_.textHeader, kTextHeaderBytes, options_.textEncoding);
    write(text.data(), text.size());

    std::array<std::uint8_t, 400> binary{};
    const auto field = [&](int byte, int width, std::int64_t value) {
        if (byte < 3201 || byte + width - 1 > 3600) {
            throw std::out_of_range("binary header byte " + std::to_string(byte) +
                                    " is outside bytes 3201-3600");
        }
        setInteger(binary.data() + byte - 3201, width, value, e);
    };
    field(3213, 2, 1);
    field(3217, 2, options_.intervalUs);
    field(3221, 2, options_.samples <= 65535 ? options_.samples : 0);
    field(3225, 2, static_cast<int>(options_.format));
    field(3227, 2, 1);
    field(3229, 2, 4);  // horizontally stacked
    field(3255, 2, 1);  // metres
    const bool rev2 = options_.samples > 65535 ||
                      (e == Endian::Little && options_.byteOrderMarkerForLittleEndian);
    if (rev2) {
        field(3269, 4, options_.samples);
        field(3297, 4, 0x01020304);
        field(3501, 1, 2);
    } else {
        field(3501, 1, 1);
    }
    field(3503, 2, 1);  // fixed-length traces
    field(3505, 2, static_cast<std::int64_t>(options_.extendedTextHeaders.size()));
    for (const FieldSetting& setting : options_.binaryFields) {
        field(setting.byte, setting.width, setting.value);
    }
    write(binary.data(), binary.size());
    for (const std::string& extended : options_.extendedTextHeaders) {
        const auto block = encodeText(extended, kTextHeaderBytes, options_.textEncoding);
        write(block.data(), block.size());
    }
    encoded_.resize(static_cast<std::size_t>(options_.samples) * bytesPerSample(options_.format));
}

SegyWriter::~SegyWriter() {
    if (file_ != nullptr) {
        std::fclose(file_);
        std::remove(temporaryPath_.c_str());
    }
}

TraceHeaderBytes SegyWriter::makeTraceHeader() const {
    TraceHeaderBytes header(options_.endian);
    header.set(29, 2, 1);  // seismic data
    header.set(115, 2, options_.samples <= 65535 ? options_.samples : 0);
    header.set(117, 2, options_.intervalUs);
    return header;
}

void SegyWriter::writeTrace(const TraceHeaderBytes& header, const float* samples) {
    encodeSamples(samples, static_cast<std::size_t>(options_.samples), options_.format,
                  options_.endian, encoded_.data());
    writeRawTrace(header, encoded_.data());
}

void SegyWriter::writeRawTrace(const TraceHeaderBytes& header, const std::uint8_t* sampleBytes) {
    write(header.data(), 240);
    write(sampleBytes,
          static_cast<std::size_t>(options_.samples) * bytesPerSample(options_.format));
}

void SegyWriter::finish() {
    if (file_ == nullptr) {
        throw std::logic_error("SegyWriter::finish called twice");
    }
    std::FILE* file = file_;
    file_ = nullptr;
    const bool flushed = std::fflush(file) == 0 && ::fsync(::fileno(file)) == 0;
    const bool closed = std::fclose(file) == 0;
    if (!flushed || !closed) {
        const auto error = ioError("cannot write", path_);
        std::remove(temporaryPath_.c_str());
        throw error;
    }
    if (std::rename(temporaryPath_.c_str(), path_.c_str()) != 0) {
        const auto error = ioError("cannot rename into place", path_);
        std::remove(temporaryPath_.c_str());
        throw error;
    }
}

void SegyWriter::write(const void* bytes, std::size_t count) {
    if (std::fwrite(bytes, 1, count, file_) != count) {
        throw ioError("cannot write", path_);
    }
}

}  // namespace seisview::segy
