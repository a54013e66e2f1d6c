// What a geoscientist checks of the synthetic survey (`seis synth`): that it is reproducible, that
// its amplitudes are distributed like real seismic, that its spectrum peaks at the wavelet's
// frequency, that it has many continuous reflectors, that the fault offsets them, and that the
// integer formats use their range without clipping.

#include "seisview/segy/Synthetic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <vector>

#include "TestSupport.h"
#include "seisview/segy/SegyFile.h"

namespace seisview::segy {
namespace {

using test::readFile;
using test::TempDir;

constexpr double kPi = 3.14159265358979323846;

// The whole survey, trace (i, j) at (i * crosslines + j) * samples.
std::vector<float> makeSurvey(const SyntheticSpec& spec) {
    const SyntheticModel model(spec);
    std::vector<float> samples(
        static_cast<std::size_t>(spec.inlines * spec.crosslines * spec.samples));
    for (std::int64_t i = 0; i < spec.inlines; ++i) {
        for (std::int64_t j = 0; j < spec.crosslines; ++j) {
            model.trace(i, j, samples.data() + (i * spec.crosslines + j) * spec.samples);
        }
    }
    return samples;
}

std::vector<float> makeTrace(const SyntheticModel& model, const SyntheticSpec& spec, std::int64_t i,
                             std::int64_t j) {
    std::vector<float> trace(static_cast<std::size_t>(spec.samples));
    model.trace(i, j, trace.data());
    return trace;
}

double rmsOf(const std::vector<float>& values) {
    double sum = 0.0;
    for (float v : values) {
        sum += static_cast<double>(v) * v;
    }
    return std::sqrt(sum / static_cast<double>(values.size()));
}

// The lag (in samples, within +-maxLag) at which `b` best matches `a` over samples [from, to).
int bestLag(const std::vector<float>& a, const std::vector<float>& b, int from, int to,
            int maxLag) {
    int best = 0;
    double bestValue = -std::numeric_limits<double>::infinity();
    for (int lag = -maxLag; lag <= maxLag; ++lag) {
        double ab = 0.0;
        double bb = 0.0;
        for (int s = from; s < to; ++s) {
            const double y = b[static_cast<std::size_t>(s + lag)];
            ab += a[static_cast<std::size_t>(s)] * y;
            bb += y * y;
        }
        const double value = ab / std::sqrt(bb);
        if (value > bestValue) {
            bestValue = value;
            best = lag;
        }
    }
    return best;
}

// The frequency (Hz) where the amplitude spectrum summed over a few traces peaks.
double dominantFrequency(const SyntheticSpec& spec) {
    const SyntheticModel model(spec);
    const auto n = static_cast<std::size_t>(spec.samples);
    const double dt = spec.intervalUs * 1e-6;
    std::vector<double> spectrum(n / 2 + 1, 0.0);
    for (std::int64_t i = 5; i < spec.inlines; i += 22) {
        for (std::int64_t j = 7; j < spec.crosslines; j += 22) {
            const std::vector<float> trace = makeTrace(model, spec, i, j);
            for (std::size_t k = 1; k < spectrum.size(); ++k) {
                std::complex<double> sum = 0.0;
                for (std::size_t s = 0; s < n; ++s) {
                    sum += static_cast<double>(trace[s]) *
                           std::polar(1.0, -2.0 * kPi * static_cast<double>(k * s) / n);
                }
                spectrum[k] += std::abs(sum);
            }
        }
    }
    const auto peak = std::max_element(spectrum.begin(), spectrum.end()) - spectrum.begin();
    return static_cast<double>(peak) / (static_cast<double>(n) * dt);
}

TEST(Synthetic, TheSameSeedGivesTheSameBytesAndAnotherSeedOthers) {
    TempDir dir;
    SyntheticSpec spec;
    spec.inlines = 12;
    spec.crosslines = 9;
    spec.format = SampleFormat::Int16;
    writeSyntheticSurvey((dir / "a.sgy").string(), spec);
    writeSyntheticSurvey((dir / "b.sgy").string(), spec);
    spec.seed = 2;
    writeSyntheticSurvey((dir / "c.sgy").string(), spec);
    const auto a = readFile(dir / "a.sgy");
    EXPECT_EQ(a, readFile(dir / "b.sgy"));
    EXPECT_NE(a, readFile(dir / "c.sgy"));
}

TEST(Synthetic, TracesDoNotDependOnTheOrderTheyAreMadeIn) {
    SyntheticSpec spec;
    spec.inlines = 7;
    spec.crosslines = 5;
    const std::vector<float> forward = makeSurvey(spec);
    const SyntheticModel model(spec);
    for (std::int64_t i = spec.inlines - 1; i >= 0; --i) {
        for (std::int64_t j = spec.crosslines - 1; j >= 0; --j) {
            const std::vector<float> trace = makeTrace(model, spec, i, j);
            ASSERT_TRUE(std::equal(trace.begin(), trace.end(),
                                   forward.begin() + (i * spec.crosslines + j) * spec.samples))
                << i << " " << j;
        }
    }
}

TEST(Synthetic, TheTextualHeaderDescribesTheModel) {
    TempDir dir;
    SyntheticSpec spec;
    spec.inlines = 2;
    spec.crosslines = 2;
    writeSyntheticSurvey((dir / "s.sgy").string(), spec);
    const std::string text = SegyFile((dir / "s.sgy").string()).textHeader();
    EXPECT_NE(text.find("C 2 THIN-BED REFLECTIVITY * RICKER 30 HZ"), std::string::npos) << text;
}

// Real post-stack amplitudes are distributed between a Gaussian (p99 of |a| at 2.58 rms) and a
// Laplacian (3.26 rms), symmetric about zero: no few sheets carry most of the energy.
TEST(Synthetic, AmplitudesAreDistributedLikeRealSeismic) {
    const SyntheticSpec spec;
    std::vector<float> samples = makeSurvey(spec);
    const double rms = rmsOf(samples);
    double sum = 0.0;
    double fourth = 0.0;
    for (float v : samples) {
        sum += v;
        fourth += std::pow(v / rms, 4.0);
    }
    const double kurtosis = fourth / static_cast<double>(samples.size());
    std::vector<float> magnitudes(samples.size());
    std::transform(samples.begin(), samples.end(), magnitudes.begin(),
                   [](float v) { return std::fabs(v); });
    const auto at = [&](std::vector<float>& values, double p) {
        const auto rank = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1));
        std::nth_element(values.begin(), values.begin() + rank, values.end());
        return static_cast<double>(values[rank]);
    };
    const double p99 = at(magnitudes, 0.99);
    const double peak = *std::max_element(magnitudes.begin(), magnitudes.end());
    const double low = at(samples, 0.01);
    const double high = at(samples, 0.99);
    std::printf("rms %.2f mean %.3f p1 %.2f p99 %.2f p99|a|/rms %.3f max/rms %.2f kurtosis %.2f\n",
                rms, sum / samples.size(), low, high, p99 / rms, peak / rms, kurtosis);
    EXPECT_GT(p99 / rms, 2.5);
    EXPECT_LT(p99 / rms, 3.3);
    EXPECT_GT(kurtosis, 2.7);
    EXPECT_LT(kurtosis, 6.0);
    EXPECT_LT(peak / rms, 7.0);
    EXPECT_LT(std::fabs(sum / static_cast<double>(samples.size())), 0.02 * rms);
    EXPECT_NEAR(-low / high, 1.0, 0.15);
}

TEST(Synthetic, TheSpectrumPeaksAtTheWaveletsFrequency) {
    for (double hz : {20.0, 30.0, 45.0}) {
        SyntheticSpec spec;
        spec.peakFrequencyHz = hz;
        const double dominant = dominantFrequency(spec);
        std::printf("peak %.0f Hz: dominant %.1f Hz\n", hz, dominant);
        EXPECT_NEAR(dominant, hz, 0.2 * hz) << hz << " Hz wavelet";
    }
}

// A 30 Hz wavelet on many thin beds: a reflector every few tens of ms, each trace like its
// neighbour away from the faults.
TEST(Synthetic, ManyContinuousReflectors) {
    const SyntheticSpec spec;
    const SyntheticModel model(spec);
    const double traceMs = spec.samples * spec.intervalUs / 1000.0;
    double fewest = std::numeric_limits<double>::infinity();
    std::vector<double> correlations;
    for (std::int64_t i = 3; i < spec.inlines; i += 9) {
        for (std::int64_t j = 2; j + 1 < spec.crosslines; j += 9) {
            const std::vector<float> trace = makeTrace(model, spec, i, j);
            int crossings = 0;
            for (std::size_t s = 1; s < trace.size(); ++s) {
                crossings += (trace[s - 1] < 0.0f) != (trace[s] < 0.0f);
            }
            fewest = std::min(fewest, crossings * 100.0 / traceMs);
            const std::vector<float> next = makeTrace(model, spec, i, j + 1);
            double ab = 0.0;
            for (std::size_t s = 0; s < trace.size(); ++s) {
                ab += static_cast<double>(trace[s]) * next[s];
            }
            correlations.push_back(ab / (rmsOf(trace) * rmsOf(next) * trace.size()));
        }
    }
    std::sort(correlations.begin(), correlations.end());
    std::printf("fewest crossings per 100 ms %.1f, median correlation %.3f, lowest %.3f\n", fewest,
                correlations[correlations.size() / 2], correlations.front());
    EXPECT_GE(fewest, 4.0);
    EXPECT_GT(correlations[correlations.size() / 2], 0.9);
}

// Along crossline 10 the main fault crosses 300-700 ms between inlines 69 and 79: a pair of
// traces 12 inlines apart straddling it is offset by the throw (about 40 ms there), more than any
// pair elsewhere, where only the gentle structure moves reflectors.
TEST(Synthetic, TheFaultOffsetsReflectorsAcrossIt) {
    SyntheticSpec spec;
    spec.noiseLevel = 0.0;
    const SyntheticModel model(spec);
    const std::int64_t j = 10;
    const int from = 75;
    const int to = 175;
    const int apart = 12;
    const int maxLag = 20;
    int largestElsewhere = 0;
    for (std::int64_t i = 0; i + apart < 60; ++i) {
        const int lag = bestLag(makeTrace(model, spec, i, j), makeTrace(model, spec, i + apart, j),
                                from, to, maxLag);
        largestElsewhere = std::max(largestElsewhere, std::abs(lag));
    }
    const int across = bestLag(makeTrace(model, spec, 68, j), makeTrace(model, spec, 68 + apart, j),
                               from, to, maxLag);
    std::printf("lag across the fault %d samples, elsewhere at most %d\n", across,
                largestElsewhere);
    EXPECT_GE(across, 7);
    EXPECT_LE(largestElsewhere, across / 2);
}

// Each integer format holds the survey within its range (nothing saturates) and uses a good
// part of it; the file then reads back as the model made it.
TEST(Synthetic, IntegerFormatsUseTheirRangeWithoutClipping) {
    struct Case {
        SampleFormat format;
        double lowest;  // the format's range
        double highest;
        double zero;  // the code of amplitude 0
        double half;  // the codes on either side of zero that amplitudes may use
    };
    // 64-bit formats keep 32-bit magnitudes (a float sample holds 24 bits of them anyway).
    const Case cases[] = {
        {SampleFormat::Int8, -128.0, 127.0, 0.0, 127.0},
        {SampleFormat::UInt8, 0.0, 255.0, 128.0, 127.0},
        {SampleFormat::Int16, -32768.0, 32767.0, 0.0, 32767.0},
        {SampleFormat::UInt16, 0.0, 65535.0, 32768.0, 32767.0},
        {SampleFormat::Int24, -8388608.0, 8388607.0, 0.0, 8388607.0},
        {SampleFormat::UInt24, 0.0, 16777215.0, 8388608.0, 8388607.0},
        {SampleFormat::Int32, -2147483648.0, 2147483647.0, 0.0, 2147483647.0},
        {SampleFormat::UInt32, 0.0, 4294967295.0, 2147483648.0, 2147483647.0},
        {SampleFormat::Int64, -9.2e18, 9.2e18, 0.0, 2147483647.0},
        {SampleFormat::UInt64, 0.0, 1.8e19, 2147483648.0, 2147483647.0},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(sampleFormatName(c.format));
        SyntheticSpec spec;
        spec.format = c.format;
        const std::vector<float> samples = makeSurvey(spec);
        const auto [lo, hi] = std::minmax_element(samples.begin(), samples.end());
        EXPECT_GT(*lo, c.lowest);
        EXPECT_LT(*hi, c.highest);
        const double used = std::max(c.zero - *lo, *hi - c.zero) / c.half;
        std::printf("%s: %.2f of the range\n", sampleFormatName(c.format), used);
        EXPECT_GT(used, 0.5);
        EXPECT_LT(used, 0.9);
    }
    // Through a file: what reads back is the model's values rounded.
    TempDir dir;
    SyntheticSpec spec;
    spec.inlines = 30;
    spec.crosslines = 20;
    spec.format = SampleFormat::Int8;
    writeSyntheticSurvey((dir / "s.sgy").string(), spec);
    const SegyFile file((dir / "s.sgy").string());
    const std::vector<float> expected = makeSurvey(spec);
    std::vector<float> trace(static_cast<std::size_t>(spec.samples));
    float worst = 0.0f;
    for (std::int64_t t = 0; t < file.traceCount(); ++t) {
        file.readTrace(t, trace.data());
        for (std::int64_t s = 0; s < spec.samples; ++s) {
            worst = std::max(worst, std::fabs(trace[s] - expected[t * spec.samples + s]));
        }
    }
    EXPECT_LE(worst, 0.5f);
}

TEST(Synthetic, TheDefaultSurveyIsQuickToMake) {
    const SyntheticSpec spec;
    const SyntheticModel model(spec);
    std::vector<float> trace(static_cast<std::size_t>(spec.samples));
    const auto start = std::chrono::steady_clock::now();
    for (std::int64_t i = 0; i < spec.inlines; ++i) {
        for (std::int64_t j = 0; j < spec.crosslines; ++j) {
            model.trace(i, j, trace.data());
        }
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("default survey made in %.3f s\n", seconds);
    // About 0.1 s alone on one core; the bound only catches a model grown much slower.
    EXPECT_LT(seconds, 3.0);
}

}  // namespace
}  // namespace seisview::segy
