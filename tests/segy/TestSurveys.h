#pragma once
// Small SEG-Y files for the tests, written with the project's own writer: each sample holds
// inline + crossline / 1000 + sample / 1e5, like segyio's test cubes, so values are predictable.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "seisview/segy/Writer.h"

namespace seisview::test {

struct TraceKey {
    std::int32_t inlineNumber;
    std::int32_t crosslineNumber;
    std::int32_t offset = 0;
};

/// Keys of a full grid, inline-sorted (crossline fastest), lines in the order given.
std::vector<TraceKey> gridKeys(std::int32_t firstInline, std::int32_t inlineStep, int inlines,
                               std::int32_t firstCrossline, std::int32_t crosslineStep,
                               int crosslines);

float expectedSample(const TraceKey& key, std::int64_t sample);

void writeSurvey(const std::filesystem::path& path, const std::vector<TraceKey>& keys,
                 segy::WriterOptions options);

/// A survey with the given keys, `samples` per trace, IBM big-endian.
void writeSurvey(const std::filesystem::path& path, const std::vector<TraceKey>& keys,
                 std::int64_t samples);

}  // namespace seisview::test
