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

// Model amplitudes are scaled so that the signal's rms is this; floats then hold it times 1000.
constexpr double kSignalRms = 0.05;
// Integer formats map this many kSignalRms to the largest code. The largest amplitudes are about 6
// of them (6.5 on a 400 x 400 x 1000 survey, 8 with a 60 Hz wavelet at 4 ms), so most of the range
// is used and nothing saturates (the writer would saturate, not wrap).
constexpr double kHeadroomRms = 9.0;

// The largest code of the format's signed half range (unsigned formats add an offset to it).
double formatRange(SampleFormat format) {
    switch (format) {
        case SampleFormat::Int8:
        case SampleFormat::UInt8:
            return 127.0;
        case SampleFormat::Int16:
        case SampleFormat::UInt16:
            return 32767.0;
        case SampleFormat::Int24:
        case SampleFormat::UInt24:
            return 8388607.0;
        // 64-bit codes keep 32-bit magnitudes: a float sample holds 24 bits of them anyway.
        case SampleFormat::Int32:
        case SampleFormat::UInt32:
        case SampleFormat::Int64:
        case SampleFormat::UInt64:
            return 2147483647.0;
        default:
            return 0.0;
    }
}

// A cheap near-Gaussian for the noise (sum of four 16-bit uniforms, unit variance): no libm call,
// so it costs little per sample and is the same everywhere.
float noiseSample(std::uint64_t& state) {
    const std::uint64_t z = splitmix(state);
    // + 2: each 16-bit uniform at the middle of its cell, so that the mean is exactly 0.
    const auto sum =
        static_cast<double>((z & 0xffff) + (z >> 16 & 0xffff) + (z >> 32 & 0xffff) + (z >> 48) + 2);
    return static_cast<float>((sum / 65536.0 - 2.0) * 1.7320508075688772);
}

float formatScale(SampleFormat format) {
    const double range = formatRange(format);
    return range > 0.0 ? static_cast<float>(range / (kHeadroomRms * kSignalRms)) : 1000.0f;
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
        case SampleFormat::UInt64:
            return 2147483648.0f;
        default:
            return 0.0f;
    }
}

double reflectivity(double above, double below) {
    return (below - above) / (below + above);
}

double smoothstep(double x) {
    const double c = std::clamp(x, 0.0, 1.0);
    return c * c * (3.0 - 2.0 * c);
}

// The lateral fields that thin and thicken beds (u, v in 0..1 across the survey): a wedge rising
// toward the far corner, so that sequences onlap or thin across the survey, and gentle mounds.
double wedgeField(double u, double v) {
    return 0.6 * u + 0.4 * v - 0.5;
}
double moundField(double u, double v) {
    return std::sin(2.0 * kPi * (0.9 * u + 0.15)) * std::sin(2.0 * kPi * (0.7 * v + 0.1));
}

}  // namespace

SyntheticModel::SyntheticModel(const SyntheticSpec& spec) : spec_(spec) {
    if (spec.inlines <= 0 || spec.crosslines <= 0 || spec.samples <= 0 || spec.intervalUs <= 0) {
        throw std::invalid_argument("a synthetic survey needs positive sizes and interval");
    }
    std::uint64_t state = spec.seed * 0x632be59bd9b4e019ull + 1;
    const double dtMs = spec.intervalUs / 1000.0;
    const double lengthMs = static_cast<double>(spec.samples) * dtMs;

    // The beds reach well beyond the trace: structure and faults move them by up to about 40% of
    // its length, and the datum trace below needs a few hundred ms of them on its own.
    const double firstMs = -0.5 * lengthMs - 300.0;
    const double lastMs = 1.6 * lengthMs + 300.0;
    // ln(impedance) is a compaction trend (harder with depth) plus a lithology (soft sand, shale
    // twice as likely, hard sand or carbonate: the few strong contrasts) plus a mean-reverting
    // random walk (the many small ones).
    constexpr double kLithology[] = {-0.09, 0.0, 0.0, 0.11};
    int lithology = 1;
    double walk = 0.0;
    int sequenceLeft = 0;
    double sequenceWedge = 0.0;
    double sequenceMound = 0.0;
    double wedgeSum = 0.0;
    double moundSum = 0.0;
    for (double t = firstMs; t < lastMs;) {
        const double seconds = t / 1000.0;
        if (uniform(state) < 0.18) {
            lithology = static_cast<int>(splitmix(state) % 4);
        }
        walk = 0.75 * walk + 0.045 * gaussian(state);
        const double impedance =
            6.0e6 * std::exp(0.35 * std::clamp(seconds, -1.0, 4.0) + kLithology[lithology] + walk);
        // Beds of a sequence thin the same way; a new sequence every 6 to 20 beds.
        if (sequenceLeft-- <= 0) {
            sequenceLeft = 6 + static_cast<int>(splitmix(state) % 15);
            sequenceWedge = (uniform(state) - 0.5) * 2.0;
            sequenceMound = (uniform(state) - 0.5) * 0.3;
        }
        const double wedge = std::clamp(sequenceWedge + (uniform(state) - 0.5) * 0.3, -1.1, 1.1);
        const double mound = std::clamp(sequenceMound + (uniform(state) - 0.5) * 0.1, -0.2, 0.2);
        // Thicknesses of 2 ms to a few tens (exponential: mostly thin), thinner with depth.
        const double meanMs = std::clamp(12.0 * (1.1 - 0.12 * seconds), 6.0, 16.0);
        const double thickness = 2.0 - meanMs * std::log(std::max(uniform(state), 1e-12));
        const double domeFactor = std::clamp(0.5 + 0.7 * t / std::max(lengthMs, 1.0), 0.3, 1.5);
        beds_.push_back({t, wedgeSum, moundSum, domeFactor, impedance});
        // The bed's thickness varies as 1 + wedge * wedgeField + mound * moundField: at least a
        // quarter of it, more than the dome's growth takes away, so that beds never cross.
        wedgeSum += wedge * thickness;
        moundSum += mound * thickness;
        t += thickness;
    }
    // The lateral fields move beds relative to the middle of the trace, which stays put.
    const auto datum =
        std::min_element(beds_.begin(), beds_.end(), [&](const Bed& a, const Bed& b) {
            return std::fabs(a.timeMs - 0.5 * lengthMs) < std::fabs(b.timeMs - 0.5 * lengthMs);
        });
    const double wedgeDatum = datum->wedgeMs;
    const double moundDatum = datum->moundMs;
    for (Bed& bed : beds_) {
        bed.wedgeMs -= wedgeDatum;
        bed.moundMs -= moundDatum;
    }
    // The channel cuts down from the bed top nearest 45% of the trace; its sand fill is softer than
    // the bed above (a bright negative top).
    const auto channel =
        std::min_element(beds_.begin() + 1, beds_.end(), [&](const Bed& a, const Bed& b) {
            return std::fabs(a.timeMs - 0.45 * lengthMs) < std::fabs(b.timeMs - 0.45 * lengthMs);
        });
    channelBed_ = static_cast<std::size_t>(channel - beds_.begin());
    channelImpedance_ = (channel - 1)->impedance * std::exp(-0.15);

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
    // Noise shaped by the wavelet has the signal's band, as noise that survived processing has.
    double energy = 0.0;
    for (int k = 0; k < taps; k += kWaveletOversampling) {
        noiseFilter_.push_back(wavelet_[static_cast<std::size_t>(k)]);
        energy += static_cast<double>(wavelet_[k]) * wavelet_[k];
    }
    for (float& w : noiseFilter_) {
        w = static_cast<float>(w / std::sqrt(energy));
    }

    // The signal's rms on the unwarped log, away from its ends, sets the amplitude unit; the
    // strongest reflection sets the noise (noiseLevel is relative to it).
    std::vector<float> reference(
        static_cast<std::size_t>(std::max((lastMs - firstMs - 2.0 * supportMs) / dtMs, 1.0)));
    double strongest = 0.0;
    for (std::size_t k = 1; k < beds_.size(); ++k) {
        const double r = reflectivity(beds_[k - 1].impedance, beds_[k].impedance);
        strongest = std::max(strongest, std::fabs(r));
        addWavelet(beds_[k].timeMs - firstMs - supportMs, r, reference.data(),
                   static_cast<std::int64_t>(reference.size()));
    }
    double sumSquares = 0.0;
    for (float a : reference) {
        sumSquares += static_cast<double>(a) * a;
    }
    const double rms = std::sqrt(sumSquares / std::max<std::size_t>(reference.size(), 1));
    amplitudeNorm_ = rms > 0.0 ? kSignalRms / rms : 1.0;
    noiseSigma_ = spec.noiseLevel * strongest * amplitudeNorm_;
    scale_ = formatScale(spec.format);
    offset_ = formatOffset(spec.format);
}

void SyntheticModel::addWavelet(double timeMs, double amplitude, float* out, std::int64_t n) const {
    const double centre = timeMs / (spec_.intervalUs / 1000.0);
    const auto lo = static_cast<std::int64_t>(std::ceil(centre - waveletHalfSamples_));
    const auto hi = static_cast<std::int64_t>(std::floor(centre + waveletHalfSamples_));
    for (std::int64_t s = std::max<std::int64_t>(lo, 0); s <= std::min(hi, n - 1); ++s) {
        const double position = (s - centre + waveletHalfSamples_) * kWaveletOversampling;
        const auto k = static_cast<std::size_t>(position);
        const double w = position - static_cast<double>(k);
        const double value = wavelet_[k] * (1.0 - w) + wavelet_[k + 1] * w;
        out[s] += static_cast<float>(amplitude * value);
    }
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
    const double wedge = wedgeField(u, v);
    const double mound = moundField(u, v);
    // A sinuous channel, its base cut down into the beds below its top.
    const double channelCentre = 0.35 + 0.12 * std::sin(2.0 * kPi * 1.7 * u);
    const double channelDistance = std::fabs(v - channelCentre) / 0.05;
    const double channelThickness =
        channelDistance < 1.0 ? 0.03 * lengthMs * (1.0 - channelDistance * channelDistance) : 0.0;

    // The beds' tops at this trace before faulting, and the impedance below each.
    std::vector<double> tops;
    std::vector<double> impedances;
    tops.reserve(beds_.size() + 2);
    impedances.reserve(beds_.size() + 2);
    double channelBase = 0.0;
    double eroded = 0.0;  // impedance of the bed the channel base lies in
    bool inChannel = false;
    for (std::size_t k = 0; k < beds_.size(); ++k) {
        const Bed& bed = beds_[k];
        const double t =
            bed.timeMs + wedge * bed.wedgeMs + mound * bed.moundMs - dome * bed.domeFactor + dip;
        if (k == channelBed_ && channelThickness > 0.0) {
            tops.push_back(t);
            impedances.push_back(channelImpedance_);
            channelBase = t + channelThickness;
            eroded = bed.impedance;
            inChannel = true;
            continue;
        }
        if (inChannel) {
            if (t < channelBase) {
                eroded = bed.impedance;
                continue;
            }
            tops.push_back(channelBase);
            impedances.push_back(eroded);
            inChannel = false;
        }
        tops.push_back(t);
        impedances.push_back(bed.impedance);
    }
    // Two normal faults whose planes dip, so that where a trace crosses one moves with time: above
    // the crossing the trace is in the hanging wall, moved down by the throw. The main fault dips
    // toward increasing inline, its throw largest mid-survey; a smaller one dips the other way
    // across the crosslines and dies out toward the first inlines.
    struct Fault {
        double crossingMs;
        double throwMs;
    };
    Fault faults[] = {
        {(u - 0.62) * lengthMs / 0.25, 0.05 * lengthMs * (0.7 + 0.3 * std::sin(kPi * v))},
        {(0.82 - v) * lengthMs / 0.2, 0.03 * lengthMs * smoothstep((u - 0.1) / 0.5)},
    };
    if (faults[1].crossingMs < faults[0].crossingMs) {
        std::swap(faults[0], faults[1]);
    }
    // Pieces of the trace between crossings, each a copy of the beds moved by the throws of the
    // faults still below it. A steep fault plane reflects away from the vertical: stacked sections
    // show a fault by the offset of reflectors, not by a reflection of its own, so none is added.
    const double windowStart = -(waveletHalfSamples_ + 1) * dtMs;
    const double windowEnd = lengthMs + (waveletHalfSamples_ + 1) * dtMs;
    const double pieceEnds[] = {faults[0].crossingMs, faults[1].crossingMs, windowEnd};
    const double shifts[] = {faults[0].throwMs + faults[1].throwMs, faults[1].throwMs, 0.0};

    std::fill(out, out + n, 0.0f);
    double pieceStart = windowStart;
    for (int p = 0; p < 3; ++p) {
        const double end = std::min(pieceEnds[p], windowEnd);
        if (end <= pieceStart) {
            continue;
        }
        const double shift = shifts[p];
        auto top = std::lower_bound(tops.begin(), tops.end(), pieceStart - shift);
        for (; top != tops.end() && *top + shift < end; ++top) {
            const auto k = static_cast<std::size_t>(top - tops.begin());
            if (k > 0) {
                const double r = reflectivity(impedances[k - 1], impedances[k]);
                addWavelet(*top + shift, r * amplitudeNorm_, out, n);
            }
        }
        pieceStart = end;
    }

    std::uint64_t state = (spec_.seed + 0x51ed27) * 0x9e3779b97f4a7c15ull ^
                          (static_cast<std::uint64_t>(i) << 32 | static_cast<std::uint64_t>(j));
    const auto taps = static_cast<std::int64_t>(noiseFilter_.size());
    std::vector<float> white(static_cast<std::size_t>(n + taps - 1));
    for (float& w : white) {
        w = static_cast<float>(noiseSigma_) * noiseSample(state);
    }
    for (std::int64_t s = 0; s < n; ++s) {
        float noise = 0.0f;
        for (std::int64_t k = 0; k < taps; ++k) {
            noise +=
                noiseFilter_[static_cast<std::size_t>(k)] * white[static_cast<std::size_t>(s + k)];
        }
        out[s] = (out[s] + noise) * scale_ + offset_;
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
        line(2, "THIN-BED REFLECTIVITY * RICKER " +
                    std::to_string(static_cast<int>(spec.peakFrequencyHz)) +
                    " HZ, DOME, 2 NORMAL FAULTS, CHANNEL, NOISE") +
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
