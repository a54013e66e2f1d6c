#include "TestSurveys.h"

namespace seisview::test {

std::vector<TraceKey> gridKeys(std::int32_t firstInline, std::int32_t inlineStep, int inlines,
                               std::int32_t firstCrossline, std::int32_t crosslineStep,
                               int crosslines) {
    std::vector<TraceKey> keys;
    for (int i = 0; i < inlines; ++i) {
        for (int j = 0; j < crosslines; ++j) {
            keys.push_back({firstInline + i * inlineStep, firstCrossline + j * crosslineStep, 0});
        }
    }
    return keys;
}

float expectedSample(const TraceKey& key, std::int64_t sample) {
    return static_cast<float>(key.inlineNumber + key.crosslineNumber / 1000.0 +
                              static_cast<double>(sample) / 1e5);
}

void writeSurvey(const std::filesystem::path& path, const std::vector<TraceKey>& keys,
                 segy::WriterOptions options) {
    segy::SegyWriter writer(path.string(), options);
    std::vector<float> samples(static_cast<std::size_t>(options.samples));
    for (const TraceKey& key : keys) {
        for (std::int64_t s = 0; s < options.samples; ++s) {
            samples[static_cast<std::size_t>(s)] = expectedSample(key, s);
        }
        segy::TraceHeaderBytes header = writer.makeTraceHeader();
        header.set(37, 4, key.offset);
        header.set(189, 4, key.inlineNumber);
        header.set(193, 4, key.crosslineNumber);
        writer.writeTrace(header, samples.data());
    }
    writer.finish();
}

void writeSurvey(const std::filesystem::path& path, const std::vector<TraceKey>& keys,
                 std::int64_t samples) {
    segy::WriterOptions options;
    options.samples = samples;
    writeSurvey(path, keys, options);
}

}  // namespace seisview::test
