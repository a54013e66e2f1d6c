#pragma once
// A deterministic synthetic post-stack survey by the convolutional model: an impedance log of many
// thin blocky beds (a random walk with lithology contrasts over a compaction trend) whose
// thicknesses vary laterally, folded into a dome over a regional dip, cut by two dipping normal
// faults, eroded by a sinuous channel, turned into reflectivity and convolved with a Ricker
// wavelet, plus band-limited noise. The same seed gives the same bytes on every machine.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "seisview/segy/ByteOrder.h"
#include "seisview/segy/Progress.h"
#include "seisview/segy/SampleFormat.h"

namespace seisview::segy {

struct SyntheticSpec {
    std::int64_t inlines = 100;
    std::int64_t crosslines = 100;
    std::int64_t samples = 250;
    SampleFormat format = SampleFormat::Ibm32;
    Endian endian = Endian::Big;
    std::uint64_t seed = 1;
    std::int64_t firstInline = 1000;
    std::int64_t firstCrossline = 2000;
    std::int64_t inlineStep = 1;
    std::int64_t crosslineStep = 1;
    int intervalUs = 4000;
    double peakFrequencyHz = 30.0;
    double noiseLevel = 0.03;  // noise standard deviation relative to the strongest reflection
};

/// The reflectivity model behind a synthetic survey; traces can be made in any order.
class SyntheticModel {
  public:
    explicit SyntheticModel(const SyntheticSpec& spec);
    /// Trace at inline index `i`, crossline index `j` (0-based), spec.samples floats, in the
    /// amplitude units of the spec's format.
    void trace(std::int64_t i, std::int64_t j, float* out) const;
    /// Amplitude scale for the format: integers use a good part of their range.
    float amplitudeScale() const { return scale_; }

  private:
    // The top of a bed: its time at the datum trace and how that time moves laterally.
    struct Bed {
        double timeMs;      // two-way time where the lateral fields are 0, before folding
        double wedgeMs;     // shift per unit of the wedge field (sums of the beds' thinning)
        double moundMs;     // shift per unit of the mound field
        double domeFactor;  // share of the dome's uplift (growing with depth)
        double impedance;   // acoustic impedance from this top down to the next
    };
    void addWavelet(double timeMs, double amplitude, float* out, std::int64_t n) const;

    SyntheticSpec spec_;
    std::vector<Bed> beds_;
    std::size_t channelBed_ = 0;      // the bed whose top the channel cuts down from
    double channelImpedance_ = 0;     // the channel fill's impedance
    double amplitudeNorm_ = 1.0;      // reflectivity to model amplitude (sets the signal's rms)
    double noiseSigma_ = 0.0;         // noise standard deviation in model amplitude
    std::vector<float> wavelet_;      // Ricker sampled at kWaveletOversampling per trace sample
    std::vector<float> noiseFilter_;  // Ricker at the trace sampling, unit energy
    int waveletHalfSamples_ = 0;
    float scale_ = 1.0f;
    float offset_ = 0.0f;
};

/// Writes the survey to `path` (inline-sorted). Throws std::runtime_error on I/O failure or
/// cancel, leaving no file behind.
void writeSyntheticSurvey(const std::string& path, const SyntheticSpec& spec,
                          const Progress& progress = {});

}  // namespace seisview::segy
