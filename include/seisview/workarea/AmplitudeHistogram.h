#pragma once
// The amplitude histogram kept with a work area: AmplitudeTally's bins of the floats' bit
// patterns (128 per power of two, by the top 16 bits of an order-preserving key), only the
// non-empty ones. It answers any percentile of the amplitudes, or of their magnitudes (for
// clips symmetric about zero), within 1/128 of the value: a spike of 1e30 costs no resolution
// near zero. Stored beside the manifest as amplitude-histogram.json (docs/formats.md).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "seisview/workarea/Manifest.h"

namespace seisview::workarea {

class WorkAreaWriter;

/// The histogram's file in a work area, named by the manifest's statistics.
constexpr const char* kHistogramName = "amplitude-histogram.json";

class AmplitudeHistogram {
  public:
    /// The floats whose order key's top 16 bits are `key`, and how many samples fell there.
    struct Bin {
        std::uint32_t key = 0;
        std::uint64_t count = 0;
    };
    static constexpr int kBinsPerOctave = 128;
    /// A percentile lies within this fraction of its value (plus 1e-40 near zero: the bins
    /// at zero, of zeros and subnormal floats, are 1e-40 wide and read as 0).
    static constexpr double kResolution = 1.0 / kBinsPerOctave;

    /// No samples: every percentile is 0.
    AmplitudeHistogram() = default;
    /// Bins in increasing key order, none empty, each of finite floats, and the samples' finite
    /// minimum and maximum (inside the first and last bins). Throws std::invalid_argument.
    AmplitudeHistogram(std::vector<Bin> bins, double min, double max);

    /// The bin a finite float falls in.
    static std::uint32_t binOf(float value);
    /// The smallest and largest float of a bin.
    static float binLow(std::uint32_t key);
    static float binHigh(std::uint32_t key);

    bool empty() const { return bins_.empty(); }
    std::uint64_t count() const { return cumulative_.empty() ? 0 : cumulative_.back(); }
    double min() const { return min_; }
    double max() const { return max_; }
    const std::vector<Bin>& bins() const { return bins_; }

    /// The value below which `percent` (0..100, clamped) of the samples lie, interpolated in its
    /// bin: the minimum at 0, the maximum at 100; 0 without samples.
    double percentile(double percent) const;
    /// The magnitude below which `percent` of the samples' |amplitude| lie: a clip at +-this
    /// saturates the (100 - percent)% of the samples farthest from zero, as OpendTect's
    /// symmetric clip rate does.
    double absolutePercentile(double percent) const;

    /// The file's content: one JSON object, the non-empty bins as runs of consecutive keys.
    std::string toJson() const;
    /// Throws WorkAreaError naming `origin` when the text is not a histogram this seisview wrote.
    static AmplitudeHistogram fromJson(const std::string& text, const std::string& origin);

  private:
    std::vector<Bin> bins_;
    std::vector<std::uint64_t> cumulative_;  // samples in bins_[0..i]
    // The magnitudes' bins (the two signs' bins of a magnitude merged), for absolutePercentile.
    std::vector<Bin> magnitudeBins_;
    std::vector<std::uint64_t> magnitudeCumulative_;
    double min_ = 0.0;
    double max_ = 0.0;
};

/// The histogram a work area's manifest names (`statistics.histogramPath`, relative to
/// `folder`); nullopt when it names none (a work area made before histograms were kept). Throws
/// WorkAreaError naming the file when it is missing or damaged, or disagrees with the manifest's
/// sample count.
std::optional<AmplitudeHistogram> readAmplitudeHistogram(const std::string& folder,
                                                         const Statistics& statistics);

/// Writes `histogram` into the work area being written and names it in `statistics`, which the
/// manifest written after it then carries.
void addAmplitudeHistogram(WorkAreaWriter& writer, const AmplitudeHistogram& histogram,
                           Statistics& statistics);

}  // namespace seisview::workarea
