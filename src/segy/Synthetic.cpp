#include "seisview/segy/Synthetic.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "seisview/segy/Writer.h"

namespace seisview::segy {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kWaveletOversampling = 16;

// splitmix64: a small, fast generator with the same output on every platform (std's
// distributions are not specified bit for bit).
std::uint64_t splitmix(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

double uniform(std::uint64_t& state) {
    return static_cast<double>(splitmix(state) >> 11) * (1.0 / 9007199254740992.0);
}

double gaussian(std::uint64_t& state) {
    const double u1 = std::max(uniform(state), 1e-300);
    const double u2 = uniform(state);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

float formatScale(SampleFormat format) {
    switch (format) {
        case SampleFormat::Int8:
        case SampleFormat::UInt8:
            return 60.0f;
        case SampleFormat::Int16:
        case SampleFormat::UInt16:
            return 12000.0f;
        case SampleFormat::Int24:
        case SampleFormat::UInt24:
            return 3.0e6f;
        case SampleFormat::Int32:
        case SampleFormat::UInt32:
            return 5.0e8f;
        case SampleFormat::Int64:
        case SampleFormat::UInt64:
            return 5.0e8f;
        default:
            return 1000.0f;
    }
}

float formatOffset(SampleFormat format) {
    switch (format) {
        case SampleFormat::UInt8:
            return 128.0f;
        case SampleFormat::UInt16:
            return 32768.0f;
        case SampleFormat::UInt24:
            return 8388608.0f;
        case SampleFormat::UInt32:
            return 2147483648.0f;
        case SampleFormat::UInt64:
            return 2147483648.0f;
        default:
            return 0.0f;
    }
}

}  // namespace

SyntheticModel::SyntheticModel(const SyntheticSpec& spec) : spec_(spec) {
    if (spec.inlines <= 0 || spec.crosslines <= 0 || spec.samples <= 0 || spec.intervalUs <= 0) {
        throw std::invalid_argument("a synthetic survey needs positive sizes and interval");
    }
    std::uint64_t state = spec.seed * 0x632be59bd9b4e019ull + 1;
    const double lengthMs = static_cast<double>(spec.samples) * spec.intervalUs / 1000.0;
    // Layers thin out with depth a little, like compacting sediments; a few strong contrasts.
    for (double t = 40.0 + 30.0 * uniform(state); t < lengthMs + 200.0;) {
        double r = (uniform(state) - 0.5) * 0.2;
        if (uniform(state) < 0.12) {
            r *= 4.0;
        }
        interfaces_.push_back({t, r});
        t += 12.0 + 45.0 * uniform(state);
    }
    const double dtMs = spec.intervalUs / 1000.0;
    const double supportMs = 1.5 * 1000.0 / spec.peakFrequencyHz;
    waveletHalfSamples_ = static_cast<int>(std::ceil(supportMs / dtMs));
    const int taps = 2 * waveletHalfSamples_ * kWaveletOversampling + 1;
    wavelet_.resize(static_cast<std::size_t>(taps) + 1);
    for (int k = 0; k < taps; ++k) {
        const double tSeconds =
            (static_cast<double>(k) / kWaveletOversampling - waveletHalfSamples_) * dtMs / 1000.0;
        const double a = kPi * spec.peakFrequencyHz * tSeconds;
        wavelet_[k] = static_cast<float>((1.0 - 2.0 * a * a) * std::exp(-a * a));
    }
    wavelet_.back() = 0.0f;
    scale_ = formatScale(spec.format);
    offset_ = formatOffset(spec.format);
}

void SyntheticModel::trace(std::int64_t i, std::int64_t j, float* out) const {
    const std::int64_t n = spec_.samples;
    const double dtMs = spec_.intervalUs / 1000.0;
    const double lengthMs = n * dtMs;
    const double u = spec_.inlines > 1 ? static_cast<double>(i) / (spec_.inlines - 1) : 0.5;
    const double v = spec_.crosslines > 1 ? static_cast<double>(j) / (spec_.crosslines - 1) : 0.5;

    // Structure: regional dip plus a dome, in milliseconds of two-way time.
    const double dome =
        0.12 * lengthMs * std::exp(-((u - 0.45) * (u - 0.45) + (v - 0.55) * (v - 0.55)) / 0.06);
    const double dip = 0.08 * lengthMs * (0.3 * u + 0.7 * v);
    // A normal fault whose plane dips: its map position moves with time.
    const double throwMs = 0.05 * lengthMs;
    // A sinuous channel at about 45% of the trace, following the structure.
    const double channelCentre = 0.35 + 0.12 * std::sin(2.0 * kPi * 1.7 * u);
    const double channelDistance = std::fabs(v - channelCentre) / 0.05;
    const double channelThickness =
        channelDistance < 1.0 ? 0.03 * lengthMs * (1.0 - channelDistance * channelDistance) : 0.0;
    const double channelTop = 0.45 * lengthMs - dome + dip;

    std::fill(out, out + n, 0.0f);
    const auto addWavelet = [&](double timeMs, double amplitude) {
        const double centre = timeMs / dtMs;
        const auto lo = static_cast<std::int64_t>(std::ceil(centre - waveletHalfSamples_));
        const auto hi = static_cast<std::int64_t>(std::floor(centre + waveletHalfSamples_));
        for (std::int64_t s = std::max<std::int64_t>(lo, 0); s <= std::min(hi, n - 1); ++s) {
            const double position = (s - centre + waveletHalfSamples_) * kWaveletOversampling;
            const auto k = static_cast<std::size_t>(position);
            const double w = position - static_cast<double>(k);
            const double value = wavelet_[k] * (1.0 - w) + wavelet_[k + 1] * w;
            out[s] += static_cast<float>(amplitude * value);
        }
    };
    for (const Interface& layer : interfaces_) {
        double t = layer.timeMs - dome + dip;
        const double faultPosition = 0.62 + 0.25 * (t / lengthMs);
        if (u > faultPosition) {
            t += throwMs;
        }
        if (t > -100.0 && t < lengthMs + 100.0) {
            addWavelet(t, layer.reflectivity);
        }
    }
    if (channelThickness > 0.0) {
        addWavelet(channelTop, -0.35);
        addWavelet(channelTop + channelThickness, 0.25);
    }

    std::uint64_t state = (spec_.seed + 0x51ed27) * 0x9e3779b97f4a7c15ull ^
                          (static_cast<std::uint64_t>(i) << 32 | static_cast<std::uint64_t>(j));
    const double noise = spec_.noiseLevel * 0.4;
    for (std::int64_t s = 0; s < n; ++s) {
        out[s] = (out[s] + static_cast<float>(noise * gaussian(state))) * scale_ + offset_;
    }
}

void writeSyntheticSurvey(const std::string& path, const SyntheticSpec& spec,
                          const Progress& progress) {
    const SyntheticModel model(spec);
    WriterOptions options;
    options.format = spec.format;
    options.endian = spec.endian;
    options.samples = spec.samples;
    options.intervalUs = spec.intervalUs;
    const auto line = [](int number, const std::string& text) {
        std::string l =
            "C" + std::string(number < 10 ? " " : "") + std::to_string(number) + " " + text;
        l.resize(80, ' ');
        return l;
    };
    options.textHeader =
        line(1, "SEISVIEW SYNTHETIC SURVEY (seis synth), SEED " + std::to_string(spec.seed)) +
        line(2, "LAYERED REFLECTIVITY * RICKER " +
                    std::to_string(static_cast<int>(spec.peakFrequencyHz)) +
                    " HZ, DOME, DIPPING FAULT, CHANNEL, NOISE") +
        line(3, "INLINES " + std::to_string(spec.firstInline) + " STEP " +
                    std::to_string(spec.inlineStep) + " COUNT " + std::to_string(spec.inlines)) +
        line(4, "CROSSLINES " + std::to_string(spec.firstCrossline) + " STEP " +
                    std::to_string(spec.crosslineStep) + " COUNT " +
                    std::to_string(spec.crosslines)) +
        line(5, "SAMPLES " + std::to_string(spec.samples) + " INTERVAL " +
                    std::to_string(spec.intervalUs) + " US, FORMAT " +
                    std::to_string(static_cast<int>(spec.format)) + " (" +
                    sampleFormatName(spec.format) + ")") +
        line(6, "INLINE BYTE 189, CROSSLINE BYTE 193, CDP X 181, CDP Y 185, SCALAR 71 = -100") +
        line(7, "COORDINATES: SYNTHETIC UTM, ORIGIN 600000 E 6000000 N, AZIMUTH 30 DEG") +
        line(8, "BIN 25 M ALONG CROSSLINE, 12.5 M ALONG INLINE");
    for (int k = 9; k <= 39; ++k) {
        options.textHeader += line(k, "");
    }
    options.textHeader += line(40, "END TEXTUAL HEADER");

    SegyWriter writer(path, options);
    std::vector<float> samples(static_cast<std::size_t>(spec.samples));
    const double azimuth = 30.0 * kPi / 180.0;
    std::int64_t sequence = 0;
    for (std::int64_t i = 0; i < spec.inlines; ++i) {
        for (std::int64_t j = 0; j < spec.crosslines; ++j) {
            model.trace(i, j, samples.data());
            // Inline direction along the azimuth, crossline direction perpendicular to it.
            const double x = 600000.0 + i * 25.0 * std::sin(azimuth) + j * 12.5 * std::cos(azimuth);
            const double y =
                6000000.0 + i * 25.0 * std::cos(azimuth) - j * 12.5 * std::sin(azimuth);
            TraceHeaderBytes header = writer.makeTraceHeader();
            const std::int64_t il = spec.firstInline + i * spec.inlineStep;
            const std::int64_t xl = spec.firstCrossline + j * spec.crosslineStep;
            header.set(1, 4, j + 1);
            header.set(5, 4, ++sequence);
            header.set(9, 4, il);
            header.set(13, 4, xl);
            header.set(21, 4, sequence);
            header.set(71, 2, -100);
            header.set(73, 4, std::llround(x * 100.0));
            header.set(77, 4, std::llround(y * 100.0));
            header.set(89, 2, 1);
            header.set(181, 4, std::llround(x * 100.0));
            header.set(185, 4, std::llround(y * 100.0));
            header.set(189, 4, il);
            header.set(193, 4, xl);
            header.set(215, 2, 1);
            writer.writeTrace(header, samples.data());
        }
        if (progress && !progress(static_cast<double>(i + 1) / spec.inlines)) {
            throw std::runtime_error(path + ": cancelled");
        }
    }
    writer.finish();
}

}  // namespace seisview::segy
