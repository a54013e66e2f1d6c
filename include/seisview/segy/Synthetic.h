#pragma once
// A deterministic synthetic post-stack survey: layered reflectivity convolved with a Ricker
// wavelet, folded gently into a dome, cut by a dipping normal fault, with a sinuous channel and
// random noise. The same seed gives the same bytes on every machine.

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
    struct Interface {
        double timeMs;
        double reflectivity;
    };
    SyntheticSpec spec_;
    std::vector<Interface> interfaces_;
    std::vector<float> wavelet_;  // Ricker sampled at kWaveletOversampling per trace sample
    int waveletHalfSamples_ = 0;
    float scale_ = 1.0f;
    float offset_ = 0.0f;
};

/// Writes the survey to `path` (inline-sorted). Throws std::runtime_error on I/O failure or
/// cancel, leaving no file behind.
void writeSyntheticSurvey(const std::string& path, const SyntheticSpec& spec,
                          const Progress& progress = {});

}  // namespace seisview::segy
