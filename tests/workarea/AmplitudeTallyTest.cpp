#include "seisview/workarea/AmplitudeTally.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace seisview::workarea {
namespace {

double exactPercentile(std::vector<float> values, double percent) {
    std::sort(values.begin(), values.end());
    return values[static_cast<std::size_t>(percent / 100.0 * (values.size() - 1))];
}

TEST(AmplitudeTally, MomentsAndPercentilesOfGaussianAmplitudes) {
    std::mt19937 random(3);
    std::normal_distribution<float> gaussian(5.0f, 100.0f);
    std::vector<float> values(200000);
    for (float& v : values) {
        v = gaussian(random);
    }
    AmplitudeTally tally;
    tally.add(values.data(), values.size());
    double sum = 0.0;
    double squares = 0.0;
    for (float v : values) {
        sum += v;
        squares += static_cast<double>(v) * v;
    }
    const Statistics s = tally.statistics();
    EXPECT_EQ(s.samples, values.size());
    EXPECT_EQ(s.min, *std::min_element(values.begin(), values.end()));
    EXPECT_EQ(s.max, *std::max_element(values.begin(), values.end()));
    EXPECT_NEAR(s.mean, sum / values.size(), 1e-9 * 100.0);
    EXPECT_NEAR(s.rms, std::sqrt(squares / values.size()), 1e-9 * 100.0);
    ASSERT_EQ(s.percentiles.size(), 6u);
    for (const auto& [p, v] : s.percentiles) {
        const double exact = exactPercentile(values, p);
        EXPECT_NEAR(v, exact, std::fabs(exact) / 128.0) << "p" << p;
    }
}

TEST(AmplitudeTally, ASpikeCostsNoResolution) {
    std::vector<float> values(10000);
    for (std::size_t i = 0; i < values.size(); ++i) {
        values[i] = static_cast<float>(i % 200) - 100.0f;  // -100 .. 99
    }
    values[5] = 1e30f;  // one bad sample, as real data has
    AmplitudeTally tally;
    tally.add(values.data(), values.size());
    EXPECT_EQ(tally.statistics().max, 1e30f);
    EXPECT_NEAR(tally.percentile(99.0), exactPercentile(values, 99.0), 1.0);
    EXPECT_NEAR(tally.percentile(1.0), exactPercentile(values, 1.0), 1.0);
}

TEST(AmplitudeTally, NonFiniteSamplesAreCountedApart) {
    const float values[] = {1.0f,  std::numeric_limits<float>::quiet_NaN(),
                            -3.0f, std::numeric_limits<float>::infinity(),
                            2.0f,  -std::numeric_limits<float>::infinity()};
    AmplitudeTally tally;
    tally.add(values, 6);
    const Statistics s = tally.statistics();
    EXPECT_EQ(s.samples, 3u);
    EXPECT_EQ(s.nonFinite, 3u);
    EXPECT_EQ(s.min, -3.0);
    EXPECT_EQ(s.max, 2.0);
    EXPECT_DOUBLE_EQ(s.mean, 0.0);
    for (const auto& [p, v] : s.percentiles) {
        EXPECT_GE(v, -3.0);
        EXPECT_LE(v, 2.0);
    }
}

TEST(AmplitudeTally, ConstantAndEmptyData) {
    std::vector<float> constant(1000, -7.25f);
    AmplitudeTally tally;
    tally.add(constant.data(), constant.size());
    const Statistics s = tally.statistics();
    EXPECT_EQ(s.min, -7.25);
    EXPECT_EQ(s.max, -7.25);
    EXPECT_DOUBLE_EQ(s.rms, 7.25);
    for (const auto& [p, v] : s.percentiles) {
        EXPECT_EQ(v, -7.25) << p;
    }
    const Statistics none = AmplitudeTally().statistics();
    EXPECT_EQ(none.samples, 0u);
    EXPECT_TRUE(none.percentiles.empty());
}

TEST(AmplitudeTally, MergedPiecesEqualOneTally) {
    std::vector<float> values(5000);
    for (std::size_t i = 0; i < values.size(); ++i) {
        values[i] = std::sin(static_cast<float>(i)) * 1000.0f;
    }
    AmplitudeTally whole;
    whole.add(values.data(), values.size());
    AmplitudeTally first;
    AmplitudeTally second;
    first.add(values.data(), 1234);
    second.add(values.data() + 1234, values.size() - 1234);
    first.merge(second);
    const Statistics a = whole.statistics();
    const Statistics b = first.statistics();
    EXPECT_EQ(a.min, b.min);
    EXPECT_EQ(a.max, b.max);
    EXPECT_NEAR(a.mean, b.mean, 1e-9);
    for (std::size_t i = 0; i < a.percentiles.size(); ++i) {
        EXPECT_DOUBLE_EQ(a.percentiles[i].second, b.percentiles[i].second);
    }
}

}  // namespace
}  // namespace seisview::workarea
