// The chain of levels of detail: each level against a direct 3-D weighted mean computed here by
// numerical integration, constants, ramps, missing samples, placement, threads and the chain.

#include "Levels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "TestSupport.h"
#include "seisview/render/ThreadPool.h"

namespace seisview::render::detail {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

volume::Volume makeVolume(const volume::Dims& dims, std::vector<float> samples) {
    return volume::Volume::fromSamples(dims, std::move(samples));
}

volume::Volume randomVolume(const volume::Dims& dims, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> value(-100.0f, 100.0f);
    std::vector<float> samples(dims.count());
    for (float& v : samples) {
        v = value(rng);
    }
    return makeVolume(dims, std::move(samples));
}

// The contract, written independently of the implementation: along an axis of n samples, m =
// ceil(n / 2) (n when n <= 2, copied); coarse j at c = j (n - 1) / (m - 1), h = (n - 1) / (m - 1);
// the weight of fine i is the integral over [0, n - 1] of hat(x - i) tent((x - c) / h), here by
// the midpoint rule on a fine grid.
std::int64_t expectedSize(std::int64_t n) {
    return n <= 2 ? n : (n + 1) / 2;
}

std::vector<std::vector<double>> bruteWeights(std::int64_t n) {
    const std::int64_t m = expectedSize(n);
    std::vector<std::vector<double>> w(static_cast<std::size_t>(m),
                                       std::vector<double>(static_cast<std::size_t>(n), 0.0));
    if (m == n) {
        for (std::int64_t j = 0; j < m; ++j) {
            w[static_cast<std::size_t>(j)][static_cast<std::size_t>(j)] = 1.0;
        }
        return w;
    }
    const double h = static_cast<double>(n - 1) / static_cast<double>(m - 1);
    const int steps = 20000;  // per fine voxel
    const double dx = 1.0 / steps;
    for (std::int64_t j = 0; j < m; ++j) {
        const double c = h * static_cast<double>(j);
        for (std::int64_t i = 0; i < n; ++i) {
            double sum = 0.0;
            for (int k = -steps; k < steps; ++k) {
                const double x = static_cast<double>(i) + (k + 0.5) * dx;
                if (x < 0.0 || x > static_cast<double>(n - 1)) {
                    continue;
                }
                const double hat = 1.0 - std::abs(x - static_cast<double>(i));
                const double tent = std::max(0.0, 1.0 - std::abs(x - c) / h);
                sum += hat * tent * dx;
            }
            w[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)] = sum;
        }
    }
    return w;
}

// The direct 3-D weighted mean of the finite samples; NaN where none weighs in.
std::vector<double> bruteForce(const volume::Volume& volume) {
    const volume::Dims& d = volume.dims();
    const auto ws = bruteWeights(d.samples);
    const auto wc = bruteWeights(d.crosslines);
    const auto wi = bruteWeights(d.inlines);
    std::vector<double> out;
    for (std::size_t k = 0; k < wi.size(); ++k) {
        for (std::size_t j = 0; j < wc.size(); ++j) {
            for (std::size_t s = 0; s < ws.size(); ++s) {
                double sum = 0.0;
                double weight = 0.0;
                for (std::int64_t fi = 0; fi < d.inlines; ++fi) {
                    for (std::int64_t fc = 0; fc < d.crosslines; ++fc) {
                        for (std::int64_t fs = 0; fs < d.samples; ++fs) {
                            const double w = ws[s][static_cast<std::size_t>(fs)] *
                                             wc[j][static_cast<std::size_t>(fc)] *
                                             wi[k][static_cast<std::size_t>(fi)];
                            const float v = volume.at(fs, fc, fi);
                            if (w > 0.0 && std::isfinite(v)) {
                                sum += w * v;
                                weight += w;
                            }
                        }
                    }
                }
                out.push_back(weight > 0.0 ? sum / weight : std::nan(""));
            }
        }
    }
    return out;
}

void expectMatchesBruteForce(const volume::Volume& volume, ThreadPool& pool) {
    const Level level = coarserLevel(volume, Placement{}, pool);
    const volume::Dims& d = volume.dims();
    const volume::Dims& c = level.volume.dims();
    ASSERT_EQ(c.samples, expectedSize(d.samples));
    ASSERT_EQ(c.crosslines, expectedSize(d.crosslines));
    ASSERT_EQ(c.inlines, expectedSize(d.inlines));
    const std::vector<double> expected = bruteForce(volume);
    ASSERT_EQ(expected.size(), c.count());
    for (std::size_t p = 0; p < expected.size(); ++p) {
        const double got = level.volume.data()[p];
        if (std::isnan(expected[p])) {
            EXPECT_TRUE(std::isnan(got)) << "at " << p;
        } else {
            EXPECT_NEAR(got, expected[p], 1e-6 * std::max(1.0, std::abs(expected[p])))
                << "at " << p;
        }
    }
}

TEST(Levels, SizesHalveAndKeepAxesOfOneOrTwo) {
    EXPECT_EQ(coarserSize(1), 1);
    EXPECT_EQ(coarserSize(2), 2);
    EXPECT_EQ(coarserSize(3), 2);
    EXPECT_EQ(coarserSize(4), 2);
    EXPECT_EQ(coarserSize(5), 3);
    EXPECT_EQ(coarserSize(512), 256);
    EXPECT_EQ(coarserSize(513), 257);
}

TEST(Levels, MatchesADirectWeightedMean) {
    ThreadPool pool(2);
    const volume::Dims shapes[] = {{7, 5, 9}, {1, 6, 3}, {2, 2, 2},   {33, 1, 17},
                                   {4, 8, 3}, {6, 3, 1}, {10, 11, 12}};
    unsigned seed = 1;
    for (const volume::Dims& dims : shapes) {
        SCOPED_TRACE(testing::Message()
                     << dims.samples << "x" << dims.crosslines << "x" << dims.inlines);
        expectMatchesBruteForce(randomVolume(dims, seed++), pool);
    }
}

TEST(Levels, KeepsAConstantExactly) {
    ThreadPool pool(2);
    for (const volume::Dims& dims :
         {volume::Dims{7, 5, 9}, volume::Dims{64, 20, 33}, volume::Dims{1, 1, 1}}) {
        for (const float value : {0.1f, -3.7e5f, 1.0e-30f}) {
            const Level level = coarserLevel(
                makeVolume(dims, std::vector<float>(dims.count(), value)), Placement{}, pool);
            for (std::uint64_t p = 0; p < level.volume.dims().count(); ++p) {
                ASSERT_EQ(level.volume.data()[p], value) << "at " << p;
            }
        }
    }
}

TEST(Levels, ReproducesALinearRampInside) {
    ThreadPool pool(2);
    const volume::Dims dims{40, 24, 17};  // even sizes: h is not an integer
    const auto ramp = [](double s, double c, double i) {
        return 3.0 + 0.5 * s - 1.25 * c + 2.0 * i;
    };
    std::vector<float> samples;
    for (std::int64_t i = 0; i < dims.inlines; ++i) {
        for (std::int64_t c = 0; c < dims.crosslines; ++c) {
            for (std::int64_t s = 0; s < dims.samples; ++s) {
                samples.push_back(static_cast<float>(ramp(s, c, i)));
            }
        }
    }
    const Level level = coarserLevel(makeVolume(dims, samples), Placement{}, pool);
    const volume::Dims& cd = level.volume.dims();
    const double hs = 39.0 / (cd.samples - 1);
    const double hc = 23.0 / (cd.crosslines - 1);
    const double hi = 16.0 / (cd.inlines - 1);
    int checked = 0;
    for (std::int64_t k = 1; k + 1 < cd.inlines; ++k) {
        for (std::int64_t j = 1; j + 1 < cd.crosslines; ++j) {
            for (std::int64_t s = 1; s + 1 < cd.samples; ++s) {
                const double expected = ramp(s * hs, j * hc, k * hi);
                EXPECT_NEAR(level.volume.at(s, j, k), expected, 2e-5);
                ++checked;
            }
        }
    }
    EXPECT_GT(checked, 1000);
}

TEST(Levels, LeavesOutNaNAndGivesNaNWhereAllIsMissing) {
    ThreadPool pool(2);
    const volume::Dims dims{15, 13, 11};
    volume::Volume random = randomVolume(dims, 7);
    std::vector<float> samples(random.data(), random.data() + dims.count());
    samples[random.index(7, 6, 5)] = kNaN;  // isolated
    // A NaN block 9 x 9 x 9 at the far corner: coarse samples deep inside it see nothing else.
    for (std::int64_t i = 2; i < 11; ++i) {
        for (std::int64_t c = 4; c < 13; ++c) {
            for (std::int64_t s = 6; s < 15; ++s) {
                samples[random.index(s, c, i)] = kNaN;
            }
        }
    }
    const volume::Volume volume = makeVolume(dims, samples);
    expectMatchesBruteForce(volume, pool);
    const Level level = coarserLevel(volume, Placement{}, pool);
    // Coarse (5, 4, 4) sits at fine (10, 8, 8): its tent (|d| < 3) is all NaN.
    EXPECT_TRUE(std::isnan(level.volume.at(5, 4, 4)));
    // The coarse sample at the isolated NaN, fine (6, 6, 4), is finite.
    EXPECT_TRUE(std::isfinite(level.volume.at(3, 3, 2)));
    EXPECT_TRUE(std::isfinite(level.volume.at(0, 0, 0)));
}

TEST(Levels, TreatsInfinitiesAsMissing) {
    ThreadPool pool(2);
    const volume::Dims dims{9, 8, 7};
    const volume::Volume random = randomVolume(dims, 11);
    std::vector<float> withInf(random.data(), random.data() + dims.count());
    std::vector<float> withNaN = withInf;
    const std::uint64_t bad[] = {random.index(4, 4, 3), random.index(5, 4, 3),
                                 random.index(0, 0, 0), random.index(8, 7, 6)};
    for (std::size_t b = 0; b < 4; ++b) {
        withInf[bad[b]] = b % 2 == 0 ? kInf : -kInf;  // +inf next to -inf: no inf - inf
        withNaN[bad[b]] = kNaN;
    }
    const Level inf = coarserLevel(makeVolume(dims, withInf), Placement{}, pool);
    const Level nan = coarserLevel(makeVolume(dims, withNaN), Placement{}, pool);
    for (std::uint64_t p = 0; p < inf.volume.dims().count(); ++p) {
        EXPECT_TRUE(std::isfinite(inf.volume.data()[p])) << "at " << p;
        EXPECT_EQ(std::memcmp(&inf.volume.data()[p], &nan.volume.data()[p], sizeof(float)), 0)
            << "at " << p;
    }
    // All infinite: NaN, as all NaN.
    const Level allInf =
        coarserLevel(makeVolume({3, 3, 3}, std::vector<float>(27, kInf)), Placement{}, pool);
    EXPECT_TRUE(std::isnan(allInf.volume.data()[0]));
}

TEST(Levels, SpansTheSameBoxInTheWorld) {
    ThreadPool pool(2);
    const Placement fine{{10.0, -20.0, 300.0}, {4.0, 12.5, 25.0}};
    for (const volume::Dims& dims :
         {volume::Dims{8, 5, 1}, volume::Dims{512, 2, 7}, volume::Dims{3, 4, 100}}) {
        const Level level =
            coarserLevel(makeVolume(dims, std::vector<float>(dims.count(), 1.0f)), fine, pool);
        const volume::Dims& c = level.volume.dims();
        const std::int64_t fn[3] = {dims.samples, dims.crosslines, dims.inlines};
        const std::int64_t cn[3] = {c.samples, c.crosslines, c.inlines};
        for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(level.placement.origin[a], fine.origin[a]);
            const double fineEnd = fine.origin[a] + (fn[a] - 1) * fine.spacing[a];
            const double coarseEnd =
                level.placement.origin[a] + (cn[a] - 1) * level.placement.spacing[a];
            EXPECT_NEAR(coarseEnd, fineEnd, 1e-12 * std::abs(fineEnd)) << "axis " << a;
            EXPECT_GT(level.placement.spacing[a], 0.0);
        }
    }
}

TEST(Levels, ThreadCountsGiveIdenticalResults) {
    const volume::Dims dims{37, 29, 41};
    volume::Volume random = randomVolume(dims, 5);
    std::vector<float> samples(random.data(), random.data() + dims.count());
    samples[random.index(3, 3, 3)] = kNaN;
    samples[random.index(20, 10, 30)] = kInf;
    const volume::Volume volume = makeVolume(dims, samples);
    ThreadPool one(1);
    ThreadPool four(4);
    const Level a = coarserLevel(volume, Placement{}, one);
    const Level b = coarserLevel(volume, Placement{}, four);
    ASSERT_EQ(a.volume.dims().count(), b.volume.dims().count());
    EXPECT_EQ(
        std::memcmp(a.volume.data(), b.volume.data(), a.volume.dims().count() * sizeof(float)), 0);
}

TEST(Levels, AMappedVolumeGivesWhatItsSamplesInMemoryGive) {
    const volume::Dims dims{21, 14, 9};
    const volume::Volume memory = randomVolume(dims, 9);
    const test::TempDir dir;
    std::vector<std::uint8_t> bytes(16 + dims.count() * sizeof(float), 0);
    std::memcpy(bytes.data() + 16, memory.data(), dims.count() * sizeof(float));
    test::writeFile(dir / "volume.bin", bytes);
    const volume::Volume mapped = volume::Volume::mapFile((dir / "volume.bin").string(), 16, dims);
    ThreadPool pool(2);
    const Level a = coarserLevel(memory, Placement{}, pool);
    const Level b = coarserLevel(mapped, Placement{}, pool);
    EXPECT_EQ(
        std::memcmp(a.volume.data(), b.volume.data(), a.volume.dims().count() * sizeof(float)), 0);
}

TEST(Levels, ChainHalvesUntilTheStopSize) {
    ThreadPool pool(2);
    const volume::Dims dims{130, 40, 3};
    const volume::Volume volume = makeVolume(dims, std::vector<float>(dims.count(), 2.0f));
    const std::vector<Level> chain = levelChain(volume, Placement{}, pool);
    // 130 -> 65 -> 33 -> 17; 40 -> 20 -> 10 -> 5; 3 -> 2 -> 2 -> 2.
    ASSERT_EQ(chain.size(), 3u);
    EXPECT_EQ(chain[0].volume.dims().samples, 65);
    EXPECT_EQ(chain[1].volume.dims().samples, 33);
    EXPECT_EQ(chain[2].volume.dims().samples, 17);
    EXPECT_EQ(chain[2].volume.dims().crosslines, 5);
    EXPECT_EQ(chain[2].volume.dims().inlines, 2);
    EXPECT_EQ(chain[2].volume.at(16, 4, 1), 2.0f);
    // Each level's box is the input's.
    EXPECT_NEAR(chain[2].placement.spacing.x * 16, 129.0, 1e-9);

    LevelChainOptions two;
    two.maxLevels = 2;
    EXPECT_EQ(levelChain(volume, Placement{}, pool, two).size(), 2u);
    LevelChainOptions big;
    big.stopSize = 130;
    EXPECT_TRUE(levelChain(volume, Placement{}, pool, big).empty());
}

TEST(Levels, ReportsProgressAndCancels) {
    ThreadPool pool(2);
    const volume::Dims dims{20, 20, 64};
    const volume::Volume volume = randomVolume(dims, 3);
    std::vector<double> heard;
    const auto chain =
        levelChain(volume, Placement{}, pool, LevelChainOptions{4, 0}, [&heard](double f) {
            heard.push_back(f);
            return true;
        });
    ASSERT_FALSE(heard.empty());
    EXPECT_TRUE(std::is_sorted(heard.begin(), heard.end()));
    EXPECT_DOUBLE_EQ(heard.back(), 1.0);
    int calls = 0;
    EXPECT_THROW(coarserLevel(volume, Placement{}, pool, [&calls](double) { return ++calls < 3; }),
                 LevelsCancelled);
    EXPECT_LT(calls, 32);
}

// The point-sampled level: the trilinear interpolant at each coarse position, written here from
// the contract alone.
TEST(Levels, ASampledLevelIsTheInterpolantAtTheCoarsePositions) {
    for (const volume::Dims dims :
         {volume::Dims{7, 5, 9}, volume::Dims{8, 6, 4}, volume::Dims{1, 6, 3},
          volume::Dims{2, 2, 2}, volume::Dims{33, 1, 16}}) {
        const volume::Volume fine = randomVolume(dims, 11);
        ThreadPool pool(2);
        const Placement place{{1.0, 2.0, 3.0}, {0.5, 2.0, 4.0}};
        const Level level = sampledLevel(fine, place, pool);
        const volume::Dims& c = level.volume.dims();
        ASSERT_EQ(c.samples, expectedSize(dims.samples));
        ASSERT_EQ(c.crosslines, expectedSize(dims.crosslines));
        ASSERT_EQ(c.inlines, expectedSize(dims.inlines));
        const auto position = [](std::int64_t j, std::int64_t n, std::int64_t m) {
            return m == n ? static_cast<double>(j)
                          : static_cast<double>(j) * (n - 1) / static_cast<double>(m - 1);
        };
        const auto at = [&](std::int64_t s, std::int64_t x, std::int64_t i) {
            return static_cast<double>(fine.at(s, x, i));
        };
        for (std::int64_t k = 0; k < c.inlines; ++k) {
            for (std::int64_t y = 0; y < c.crosslines; ++y) {
                for (std::int64_t x = 0; x < c.samples; ++x) {
                    const double p[3] = {position(x, dims.samples, c.samples),
                                         position(y, dims.crosslines, c.crosslines),
                                         position(k, dims.inlines, c.inlines)};
                    const std::int64_t n[3] = {dims.samples, dims.crosslines, dims.inlines};
                    std::int64_t lo[3];
                    double f[3];
                    for (int a = 0; a < 3; ++a) {
                        lo[a] = std::min<std::int64_t>(static_cast<std::int64_t>(p[a]),
                                                       std::max<std::int64_t>(n[a] - 2, 0));
                        f[a] = n[a] == 1 ? 0.0 : p[a] - static_cast<double>(lo[a]);
                    }
                    double expected = 0.0;
                    for (int corner = 0; corner < 8; ++corner) {
                        double w = 1.0;
                        std::int64_t q[3];
                        for (int a = 0; a < 3; ++a) {
                            const int up = (corner >> a) & 1;
                            w *= up ? f[a] : 1.0 - f[a];
                            q[a] = lo[a] + up;
                        }
                        if (w > 0.0) {
                            expected += w * at(q[0], q[1], q[2]);
                        }
                    }
                    EXPECT_NEAR(level.volume.at(x, y, k), expected, 1e-4)
                        << x << " " << y << " " << k;
                }
            }
        }
        // An odd axis is exact decimation; the box is the volume's.
        if (dims.samples % 2 == 1 && dims.samples > 2) {
            EXPECT_EQ(level.volume.at(1, 0, 0), fine.at(2, 0, 0));
        }
        EXPECT_NEAR(level.placement.origin.x + level.placement.spacing.x * (c.samples - 1),
                    place.origin.x + place.spacing.x * (dims.samples - 1), 1e-9);
        EXPECT_NEAR(level.placement.origin.z + level.placement.spacing.z * (c.inlines - 1),
                    place.origin.z + place.spacing.z * (dims.inlines - 1), 1e-9);
    }
}

TEST(Levels, ASampledLevelKeepsTheAmplitudesAndLeavesOutWhatIsNotFinite) {
    // Noise at the voxel scale: a low-pass level loses most of its amplitude, samples keep it.
    const volume::Dims dims{33, 33, 33};
    const volume::Volume noise = randomVolume(dims, 5);
    ThreadPool pool(2);
    const auto largest = [](const volume::Volume& v) {
        double m = 0.0;
        for (std::uint64_t i = 0; i < v.dims().count(); ++i) {
            m = std::max(m, std::fabs(static_cast<double>(v.data()[i])));
        }
        return m;
    };
    EXPECT_GT(largest(sampledLevel(noise, {}, pool).volume), 0.9 * largest(noise));
    EXPECT_LT(largest(coarserLevel(noise, {}, pool).volume), 0.6 * largest(noise));
    // NaN and infinity: left out; NaN where no corner is finite.
    std::vector<float> samples(27, 1.0f);
    samples[2] = kNaN;  // sample 2 of the first trace: coarse sample 1 sits on it alone
    samples[1] = kInf;
    const Level level = sampledLevel(makeVolume({3, 3, 3}, std::move(samples)), {}, pool);
    EXPECT_TRUE(std::isnan(level.volume.at(1, 0, 0)));
    EXPECT_EQ(level.volume.at(0, 0, 0), 1.0f);
    int calls = 0;
    EXPECT_THROW(sampledLevel(noise, {}, pool, [&](double) { return ++calls < 3; }),
                 LevelsCancelled);
}

}  // namespace
}  // namespace seisview::render::detail
