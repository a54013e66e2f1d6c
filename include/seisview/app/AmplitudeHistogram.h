#pragma once
// The amplitude histogram the transfer function editor draws: equal bins over a range, from at
// most `maxSamples` samples taken evenly through the volume (a big volume is not read whole just
// to draw a histogram). Runs on any thread.

#include <cstdint>
#include <vector>

#include "seisview/volume/Volume.h"

namespace seisview::app {

struct AmplitudeHistogram {
    double low = 0.0;
    double high = 0.0;
    std::vector<std::uint64_t> counts;
};

AmplitudeHistogram amplitudeHistogram(const volume::Volume& volume, double low, double high,
                                      int bins, std::uint64_t maxSamples = 1u << 22);

}  // namespace seisview::app
