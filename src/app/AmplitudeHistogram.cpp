#include "seisview/app/AmplitudeHistogram.h"

#include <algorithm>
#include <cmath>

namespace seisview::app {

AmplitudeHistogram amplitudeHistogram(const volume::Volume& volume, double low, double high,
                                      int bins, std::uint64_t maxSamples) {
    AmplitudeHistogram histogram{low, high, std::vector<std::uint64_t>(std::max(bins, 1), 0)};
    const std::uint64_t count = volume.empty() ? 0 : volume.dims().count();
    if (count == 0 || !(high > low)) {
        return histogram;
    }
    // An odd stride does not line up with the sample axis, so every time is represented.
    std::uint64_t stride =
        std::max<std::uint64_t>(1, count / std::max<std::uint64_t>(maxSamples, 1));
    stride |= 1;
    const double scale = histogram.counts.size() / (high - low);
    const float* samples = volume.data();
    for (std::uint64_t i = 0; i < count; i += stride) {
        const float value = samples[i];
        if (!std::isfinite(value) || value < low || value > high) {
            continue;
        }
        const auto bin = std::min<std::size_t>(static_cast<std::size_t>((value - low) * scale),
                                               histogram.counts.size() - 1);
        ++histogram.counts[bin];
    }
    return histogram;
}

}  // namespace seisview::app
