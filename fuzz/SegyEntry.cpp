#include <stdexcept>
#include <vector>

#include "FuzzEntries.h"
#include "seisview/segy/Error.h"
#include "seisview/segy/Geometry.h"
#include "seisview/segy/HeaderFields.h"
#include "seisview/segy/SegyFile.h"

namespace seisview::fuzz {
namespace {

void scan(const segy::SegyFile& file) {
    volatile double sink = 0.0;  // keeps the reads from being optimised away
    sink = sink + static_cast<double>(file.textHeader().size());
    for (const std::string& text : file.extendedTextHeaders()) {
        sink = sink + static_cast<double>(text.size());
    }
    for (const segy::HeaderField& field : segy::binaryHeaderFields()) {
        sink = sink + file.binaryField(field).asDouble();
    }
    if (file.traceCount() == 0) {
        return;
    }
    for (const segy::HeaderField& field : segy::traceHeaderFields()) {
        sink = sink + file.traceField(file.traceCount() - 1, field).asDouble();
    }
    const segy::Geometry geometry = segy::inferGeometry(file);
    sink = sink + static_cast<double>(geometry.traceIndexGrid.size());
    // A few traces, as `seis scan` shows them: the first, the middle and the last.
    std::vector<float> samples(static_cast<std::size_t>(file.samplesPerTrace()));
    for (const std::int64_t trace :
         {std::int64_t{0}, file.traceCount() / 2, file.traceCount() - 1}) {
        const segy::DecodeStats stats = file.readTrace(trace, samples.data());
        sink = sink + static_cast<double>(stats.overflowed + stats.underflowed);
        for (const float value : samples) {
            sink = sink + static_cast<double>(value);
        }
    }
}

}  // namespace

std::string segyEntry(const std::uint8_t* data, std::size_t size) {
    std::string errors;
    const std::string path = writeScratchFile("input.sgy", data, size);
    try {
        scan(segy::SegyFile(path));
    } catch (const std::runtime_error& e) {  // SegyError, ScanCancelled: by design
        errors += std::string(e.what()) + "\n";
    }
    try {  // what `seis headers` opens when the file does not open as a whole
        segy::OpenOptions options;
        options.headersOnly = true;
        scan(segy::SegyFile(path, options));
    } catch (const std::runtime_error& e) {
        errors += std::string(e.what()) + "\n";
    }
    return errors;
}

}  // namespace seisview::fuzz
