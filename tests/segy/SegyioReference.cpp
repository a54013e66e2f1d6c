#include "SegyioReference.h"

#include "TestSupport.h"

namespace seisview::test {

std::vector<float> decodeAll(const segy::SegyFile& file) {
    const auto samples = static_cast<std::size_t>(file.samplesPerTrace());
    std::vector<float> all(samples * static_cast<std::size_t>(file.traceCount()));
    for (std::int64_t t = 0; t < file.traceCount(); ++t) {
        file.readTrace(t, all.data() + static_cast<std::size_t>(t) * samples);
    }
    return all;
}

DecodedSummary summarise(const segy::SegyFile& file) {
    const std::vector<float> all = decodeAll(file);
    DecodedSummary summary;
    summary.sha256 = sha256Hex(all.data(), all.size() * sizeof(float));
    for (float v : all) {
        summary.sum += v;
        summary.sumOfSquares += static_cast<double>(v) * v;
    }
    return summary;
}

}  // namespace seisview::test
