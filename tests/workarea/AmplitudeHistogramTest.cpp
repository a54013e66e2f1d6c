#include "seisview/workarea/AmplitudeHistogram.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "seisview/workarea/AmplitudeTally.h"
#include "seisview/workarea/WorkAreaError.h"

namespace seisview::workarea {
namespace {

const std::vector<double> kPercents = {0.0, 0.1, 1.0, 2.5, 37.0, 50.0, 97.3, 99.0, 99.9, 100.0};

// The sample of rank ceil(p% of n) among the finite values, sorted: the value below which p% of
// them lie. `magnitudes` takes |value|.
double exactPercentile(const std::vector<float>& values, double percent, bool magnitudes = false) {
    std::vector<double> finite;
    for (float v : values) {
        if (std::isfinite(v)) {
            finite.push_back(magnitudes ? std::fabs(v) : v);
        }
    }
    std::sort(finite.begin(), finite.end());
    const double rank = percent / 100.0 * static_cast<double>(finite.size());
    const auto k = static_cast<std::size_t>(std::max(std::ceil(rank), 1.0)) - 1;
    return finite[std::min(k, finite.size() - 1)];
}

AmplitudeHistogram histogramOf(const std::vector<float>& values) {
    AmplitudeTally tally;
    tally.add(values.data(), values.size());
    return tally.histogram();
}

// Every percentile of `values`, signed and of magnitudes, within the documented resolution.
void expectPercentilesMatch(const std::vector<float>& values) {
    const AmplitudeHistogram h = histogramOf(values);
    for (double p : kPercents) {
        const double exact = exactPercentile(values, p);
        EXPECT_NEAR(h.percentile(p), exact,
                    std::fabs(exact) * AmplitudeHistogram::kResolution + 1e-40)
            << "percentile " << p;
        const double exactAbs = exactPercentile(values, p, true);
        EXPECT_NEAR(h.absolutePercentile(p), exactAbs,
                    exactAbs * AmplitudeHistogram::kResolution + 1e-40)
            << "absolute percentile " << p;
    }
}

std::vector<float> gaussian(std::size_t n, float mean, float sigma, unsigned seed) {
    std::mt19937 random(seed);
    std::normal_distribution<float> normal(mean, sigma);
    std::vector<float> values(n);
    for (float& v : values) {
        v = normal(random);
    }
    return values;
}

TEST(AmplitudeHistogram, PercentilesAtAnyValueMatchTheSortedSamples) {
    expectPercentilesMatch(gaussian(100000, 3.0f, 50.0f, 1));
}

TEST(AmplitudeHistogram, SpikesCostNoResolution) {
    std::vector<float> values = gaussian(50000, 0.0f, 1.0f, 2);
    values[10] = 1e30f;
    values[20] = -3e25f;
    values[30] = 7e20f;
    expectPercentilesMatch(values);
    const AmplitudeHistogram h = histogramOf(values);
    EXPECT_EQ(h.max(), 1e30f);
    EXPECT_EQ(h.min(), -3e25f);
    EXPECT_EQ(h.absolutePercentile(100.0), 1e30f);
    // The 2% clip is where the Gaussian puts it (2.33 sigma), whatever the spikes.
    EXPECT_NEAR(h.absolutePercentile(98.0), 2.33, 0.05);
}

TEST(AmplitudeHistogram, NaNAndInfinitiesAreLeftOut) {
    std::vector<float> values = gaussian(20000, 0.0f, 10.0f, 3);
    for (std::size_t i = 0; i < values.size(); i += 97) {
        values[i] = i % 2 ? std::numeric_limits<float>::quiet_NaN()
                          : (i % 3 ? std::numeric_limits<float>::infinity()
                                   : -std::numeric_limits<float>::infinity());
    }
    expectPercentilesMatch(values);
    const AmplitudeHistogram h = histogramOf(values);
    const auto finite =
        std::count_if(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
    EXPECT_EQ(h.count(), static_cast<std::uint64_t>(finite));
    EXPECT_TRUE(std::isfinite(h.percentile(100.0)));
}

TEST(AmplitudeHistogram, ConstantVolumesGiveTheirValue) {
    for (float c : {0.0f, 4.25f, -17.5f, 1e-30f}) {
        const std::vector<float> values(1000, c);
        const AmplitudeHistogram h = histogramOf(values);
        for (double p : kPercents) {
            EXPECT_EQ(h.percentile(p), c) << c << " at " << p;
            EXPECT_EQ(h.absolutePercentile(p), std::fabs(c)) << c << " at " << p;
        }
    }
}

TEST(AmplitudeHistogram, AllNegativeData) {
    std::vector<float> values = gaussian(30000, -500.0f, 40.0f, 4);
    for (float& v : values) {
        v = -std::fabs(v);
    }
    expectPercentilesMatch(values);
    const AmplitudeHistogram h = histogramOf(values);
    EXPECT_LT(h.percentile(100.0), 0.0);
    EXPECT_GT(h.absolutePercentile(0.0), 0.0);  // the smallest magnitude, not zero
}

TEST(AmplitudeHistogram, ValuesNearZeroAndBothZeros) {
    std::vector<float> values = gaussian(10000, 0.0f, 1e-20f, 5);
    values.insert(values.end(), 500, 0.0f);
    values.insert(values.end(), 500, -0.0f);
    values.push_back(1e-42f);  // subnormal
    expectPercentilesMatch(values);
}

TEST(AmplitudeHistogram, NoSamplesGiveZero) {
    const AmplitudeHistogram none;
    EXPECT_TRUE(none.empty());
    EXPECT_EQ(none.percentile(50.0), 0.0);
    EXPECT_EQ(none.absolutePercentile(99.0), 0.0);
    const std::vector<float> nan(10, std::numeric_limits<float>::quiet_NaN());
    EXPECT_TRUE(histogramOf(nan).empty());
}

TEST(AmplitudeHistogram, OutOfRangePercentsAreClamped) {
    const std::vector<float> values = gaussian(1000, 0.0f, 1.0f, 6);
    const AmplitudeHistogram h = histogramOf(values);
    EXPECT_EQ(h.percentile(-5.0), h.min());
    EXPECT_EQ(h.percentile(150.0), h.max());
}

TEST(AmplitudeHistogram, TheTallysPercentilesAreTheHistograms) {
    const std::vector<float> values = gaussian(5000, 1.0f, 2.0f, 7);
    AmplitudeTally tally;
    tally.add(values.data(), values.size());
    const AmplitudeHistogram h = tally.histogram();
    for (const auto& [p, v] : tally.statistics().percentiles) {
        EXPECT_EQ(v, h.percentile(p));
    }
}

TEST(AmplitudeHistogram, JsonRoundTripsOnlyTheNonEmptyBins) {
    std::vector<float> values = gaussian(20000, 0.0f, 100.0f, 8);
    values.push_back(1e30f);
    const AmplitudeHistogram h = histogramOf(values);
    const std::string text = h.toJson();
    const AmplitudeHistogram back = AmplitudeHistogram::fromJson(text, "test");
    ASSERT_EQ(back.bins().size(), h.bins().size());
    for (std::size_t i = 0; i < h.bins().size(); ++i) {
        EXPECT_EQ(back.bins()[i].key, h.bins()[i].key);
        EXPECT_EQ(back.bins()[i].count, h.bins()[i].count);
    }
    EXPECT_EQ(back.min(), h.min());
    EXPECT_EQ(back.max(), h.max());
    for (double p : kPercents) {
        EXPECT_EQ(back.percentile(p), h.percentile(p));
    }
    // Compact: a few thousand bins of 65536, a few bytes each.
    EXPECT_LT(h.bins().size(), 4000u);
    EXPECT_LT(text.size(), 12 * h.bins().size() + 400);
}

TEST(AmplitudeHistogram, JsonBridgesShortGapsWithZerosAndReadsThemAsEmpty) {
    // Integers (an int16 survey's samples) leave gaps of empty bins between theirs.
    std::vector<float> values;
    for (int i = -3000; i <= 3000; i += 7) {
        values.push_back(static_cast<float>(i));
    }
    const AmplitudeHistogram h = histogramOf(values);
    const std::string text = h.toJson();
    EXPECT_NE(text.find(",0,"), std::string::npos) << "no gap bridged";
    const AmplitudeHistogram back = AmplitudeHistogram::fromJson(text, "test");
    ASSERT_EQ(back.bins().size(), h.bins().size());
    for (std::size_t i = 0; i < h.bins().size(); ++i) {
        EXPECT_EQ(back.bins()[i].key, h.bins()[i].key);
        EXPECT_EQ(back.bins()[i].count, h.bins()[i].count);
    }
    expectPercentilesMatch(values);
}

TEST(AmplitudeHistogram, DamagedJsonIsRefusedNamingTheFile) {
    const std::string good = histogramOf(gaussian(100, 0.0f, 1.0f, 9)).toJson();
    std::string moreSamples = good;
    const auto at = moreSamples.find("\"samples\":100");
    ASSERT_NE(at, std::string::npos);
    moreSamples.replace(at, 13, "\"samples\":101");
    for (const std::string& bad : {std::string("not json"), std::string("{}"),
                                   good.substr(0, good.size() / 2), moreSamples}) {
        try {
            (void)AmplitudeHistogram::fromJson(bad, "/wa/amplitude-histogram.json");
            ADD_FAILURE() << "accepted: " << bad;
        } catch (const WorkAreaError& e) {
            EXPECT_EQ(e.path(), "/wa/amplitude-histogram.json");
        }
    }
}

TEST(AmplitudeHistogram, BinsOfNoFiniteFloatAreRefused) {
    EXPECT_THROW(AmplitudeHistogram({{0xff80, 1}}, 0.0, 0.0), std::invalid_argument);
    EXPECT_THROW(AmplitudeHistogram({{0x8100, 0}}, 0.0, 0.0), std::invalid_argument);
    const std::uint32_t one = AmplitudeHistogram::binOf(1.0f);
    EXPECT_THROW(AmplitudeHistogram({{one, 1}}, 5.0, 5.0), std::invalid_argument);
    EXPECT_NO_THROW(AmplitudeHistogram({{one, 1}}, 1.0, 1.0));
}

}  // namespace
}  // namespace seisview::workarea
