#pragma once
// Amplitude statistics gathered in one pass over the samples, in pieces that merge: min, max,
// mean, RMS, and percentiles from a histogram of the floats' bit patterns. That histogram has 128
// bins per power of two, whatever the range, so a spike of 1e30 in the data costs no resolution
// near zero; a percentile is within 1/128 of its value (relative), before interpolation in its bin.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "seisview/workarea/AmplitudeHistogram.h"
#include "seisview/workarea/Manifest.h"

namespace seisview::workarea {

class AmplitudeTally {
  public:
    AmplitudeTally();
    /// Adds samples; NaN and infinities are counted apart and left out of everything else.
    void add(const float* values, std::size_t count);
    void merge(const AmplitudeTally& other);

    std::uint64_t finiteCount() const { return finite_; }
    std::uint64_t nonFiniteCount() const { return nonFinite_; }
    /// min, max, mean, rms, the kPercentiles, samples and nonFinite of a Statistics.
    Statistics statistics() const;
    /// The value below which `percent` of the finite samples lie (0 with no samples).
    double percentile(double percent) const;
    /// The non-empty bins, kept with the work area (AmplitudeHistogram.h).
    AmplitudeHistogram histogram() const;

  private:
    float min_;
    float max_;
    double sum_ = 0.0;
    double sumOfSquares_ = 0.0;
    std::uint64_t finite_ = 0;
    std::uint64_t nonFinite_ = 0;
    std::vector<std::uint64_t> histogram_;  // by the top 16 bits of the order-preserving key
};

}  // namespace seisview::workarea
