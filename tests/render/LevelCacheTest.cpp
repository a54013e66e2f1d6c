// Levels of detail kept in a volume's derived cache (a work area's), and the memory budget that
// makes a survey too large for memory render from its levels: a level read back renders what the
// level made renders, a stale or damaged one is made again, a cache that cannot be written costs
// nothing but time, and no frame holds more quantised copies than the budget.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "LevelCache.h"
#include "Levels.h"
#include "TestSupport.h"
#include "seisview/render/RayCaster.h"

namespace seisview::render {
namespace {

using test::TempDir;

const volume::Dims kDims{70, 66, 40};  // 70 -> 35 -> 18: two levels
const Placement kPlacement{{10.0, -5.0, 2.0}, {0.5, 1.0, 1.5}};

volume::Volume layeredVolume() {
    std::vector<float> samples(kDims.count());
    std::mt19937 random(5);
    std::normal_distribution<float> noise(0.0f, 0.05f);
    for (std::int64_t k = 0; k < kDims.inlines; ++k) {
        for (std::int64_t j = 0; j < kDims.crosslines; ++j) {
            for (std::int64_t i = 0; i < kDims.samples; ++i) {
                samples[(k * kDims.crosslines + j) * kDims.samples + i] =
                    static_cast<float>(std::sin((i + 0.1 * j + 0.05 * k) * 0.3)) + noise(random);
            }
        }
    }
    samples[1234] = std::numeric_limits<float>::quiet_NaN();
    return volume::Volume::fromSamples(kDims, std::move(samples));
}

volume::Volume cachedVolume(const std::filesystem::path& folder, const std::string& key) {
    return layeredVolume().withDerivedCache({folder.string(), key});
}

TransferFunction transfer() {
    TransferFunction t;
    t.color.addPoint(-1.0, 0.0, 0.0, 1.0);
    t.color.addPoint(1.0, 1.0, 0.0, 0.0);
    t.opacity.addPoint(-1.0, 0.4);
    t.opacity.addPoint(-0.3, 0.0);
    t.opacity.addPoint(0.3, 0.0);
    t.opacity.addPoint(1.0, 0.4);
    return t;
}

Camera camera() {
    const Vec3 centre{kPlacement.origin.x + 0.25 * (kDims.samples - 1),
                      kPlacement.origin.y + 0.5 * (kDims.crosslines - 1),
                      kPlacement.origin.z + 0.75 * (kDims.inlines - 1)};
    Camera c;
    c.focalPoint = centre;
    c.position = centre + normalized(Vec3{-0.6, -1.0, 0.7}) * 150.0;
    c.viewUp = {0.0, 0.0, 1.0};
    return c;
}

Image renderAt(RayCaster& caster, int level, RenderReport* report = nullptr) {
    RenderOptions options;
    options.level = level;
    return caster.render(camera(), transfer(), 96, 80, options, nullptr, report);
}

bool samePixels(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba == b.rgba;
}

std::uint64_t codesOf(const volume::Dims& d) {
    return (d.count() + 8) * 2;  // 16-bit codes and their padding
}

TEST(LevelCache, LevelsAreWrittenOnceAndReadBackTheSame) {
    TempDir dir;
    const std::filesystem::path cache = dir / "cache";
    Image one;
    Image two;
    std::string levelFile;
    {
        RayCaster caster(cachedVolume(cache, "key"), kPlacement, 2);
        ASSERT_EQ(caster.levelCount(), 2);
        caster.prepareLevels(2, Quantization::Bits16, 0);
        caster.finishCacheWrites();
        EXPECT_EQ(caster.cacheProblem(), "");
        one = renderAt(caster, 1);
        two = renderAt(caster, 2);
        levelFile = caster.levelCacheFile(1);
    }
    EXPECT_EQ(levelFile, (cache / "level-1" / "samples-float32.bin").string());
    for (const char* file : {"level-1/samples-float32.bin", "level-2/samples-float32.bin",
                             "level-1/quantized-16.bin", "level-2/quantized-16.bin"}) {
        EXPECT_TRUE(std::filesystem::exists(cache / file)) << file;
    }
    // The samples start on a 64-byte boundary: the file is a padded header, the floats, a sum.
    const volume::Dims oneDims = detail::coarserDims(kDims);
    EXPECT_EQ((std::filesystem::file_size(levelFile) - 8 - oneDims.count() * 4) % 64, 0u);
    const auto written = std::filesystem::last_write_time(levelFile);

    // What the level is: the point-sampled level of the volume, in its world.
    ThreadPool pool(2);
    const detail::Level made = detail::sampledLevel(layeredVolume(), kPlacement, pool);
    RayCaster direct(made.volume, made.placement, 2);
    EXPECT_TRUE(samePixels(renderAt(direct, 0), one));

    RayCaster again(cachedVolume(cache, "key"), kPlacement, 2);
    std::vector<double> progress;
    again.prepareLevels(2, Quantization::Bits16, 0, [&](double f) {
        progress.push_back(f);
        return true;
    });
    ASSERT_FALSE(progress.empty());
    EXPECT_NEAR(progress.back(), 1.0, 1e-9);
    EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
    EXPECT_TRUE(samePixels(renderAt(again, 1), one));
    EXPECT_TRUE(samePixels(renderAt(again, 2), two));
    EXPECT_EQ(std::filesystem::last_write_time(levelFile), written);  // read, not made again
}

TEST(LevelCache, AStaleOrDamagedLevelIsMadeAgain) {
    TempDir dir;
    const std::filesystem::path cache = dir / "cache";
    Image expected;
    std::string levelFile;
    {
        RayCaster caster(cachedVolume(cache, "key"), kPlacement, 2);
        expected = renderAt(caster, 1);
        levelFile = caster.levelCacheFile(1);
    }
    ASSERT_TRUE(std::filesystem::exists(levelFile));
    const auto size = std::filesystem::file_size(levelFile);
    {
        // One sample's bits changed, in the middle of the samples.
        std::fstream f(levelFile, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(size / 2));
        f.put('\x7f');
    }
    const auto damaged = test::readFile(levelFile);
    {
        RayCaster caster(cachedVolume(cache, "key"), kPlacement, 2);
        std::vector<double> heard;
        caster.prepareLevels(1, Quantization::Bits16, 0, [&heard](double f) {
            heard.push_back(f);
            return true;
        });
        // The level made after a check that failed at its end goes on from there.
        EXPECT_TRUE(std::is_sorted(heard.begin(), heard.end())) << "the bar never moves back";
        ASSERT_FALSE(heard.empty());
        EXPECT_NEAR(heard.back(), 1.0, 1e-9);
        // And it moves while the copy is made, after the check's share of the step.
        EXPECT_TRUE(
            std::any_of(heard.begin(), heard.end(), [](double f) { return f > 0.3 && f < 1.0; }));
        EXPECT_TRUE(samePixels(renderAt(caster, 1), expected));
    }
    EXPECT_NE(test::readFile(levelFile), damaged);  // written whole again
    const auto repaired = test::readFile(levelFile);

    // Another key: the samples changed since; the level is the new samples' (here the same).
    {
        RayCaster caster(cachedVolume(cache, "another key"), kPlacement, 2);
        EXPECT_TRUE(samePixels(renderAt(caster, 1), expected));
        EXPECT_EQ(caster.levelCacheFile(1), levelFile);
    }
    EXPECT_NE(test::readFile(levelFile), repaired);  // the key is in the file

    // Cut short: refused, made again.
    std::filesystem::resize_file(levelFile, size - 100);
    {
        RayCaster caster(cachedVolume(cache, "another key"), kPlacement, 2);
        EXPECT_TRUE(samePixels(renderAt(caster, 1), expected));
    }
    EXPECT_GT(std::filesystem::file_size(levelFile), size - 100);  // written whole again
}

TEST(LevelCache, ACacheThatCannotBeWrittenStillRenders) {
    TempDir dir;
    const std::filesystem::path cache = dir / "cache";
    std::ofstream(cache.string()) << "a file where the cache folder would be";
    RayCaster caster(cachedVolume(cache, "key"), kPlacement, 2);
    RayCaster plain(layeredVolume(), kPlacement, 2);
    EXPECT_TRUE(samePixels(renderAt(caster, 1), renderAt(plain, 1)));
    caster.finishCacheWrites();
    EXPECT_NE(caster.cacheProblem().find((cache / "level-1").string()), std::string::npos)
        << caster.cacheProblem();
}

TEST(LevelCache, AWorkAreaDeletedMeanwhileIsNotBroughtBack) {
    TempDir dir;
    const std::filesystem::path gone = dir / "deleted-work-area";
    RayCaster caster(cachedVolume(gone / "cache", "key"), kPlacement, 2);
    RayCaster plain(layeredVolume(), kPlacement, 2);
    EXPECT_TRUE(samePixels(renderAt(caster, 1), renderAt(plain, 1)));
    caster.finishCacheWrites();
    EXPECT_FALSE(std::filesystem::exists(gone));
    EXPECT_NE(caster.cacheProblem(), "");
}

TEST(LevelCache, ACancelledWriteLeavesNothing) {
    TempDir dir;
    const std::string file = (dir / "cache" / "level-1" / "samples-float32.bin").string();
    EXPECT_THROW(
        detail::writeLevelSamples(file, "key", layeredVolume(), [](double) { return false; }),
        QuantizationCancelled);
    EXPECT_FALSE(std::filesystem::exists(file));
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir.path())) {
        EXPECT_TRUE(entry.is_directory()) << entry.path();  // no temporary file left
    }
    // And a whole write reads back.
    (void)detail::writeLevelSamples(file, "key", layeredVolume());
    const auto read = detail::readLevelSamples(file, "key", kDims);
    ASSERT_TRUE(read.has_value());
    EXPECT_TRUE(read->isMapped());
    EXPECT_EQ(read->at(5, 6, 7), layeredVolume().at(5, 6, 7));
}

TEST(MemoryBudget, FramesTakeTheFinestLevelWhoseCopiesFit) {
    RayCaster caster(layeredVolume(), kPlacement, 2);
    const volume::Dims one = detail::coarserDims(kDims);
    const volume::Dims two = detail::coarserDims(one);
    EXPECT_EQ(caster.memoryBudget(), RayCaster::defaultMemoryBudget());
    EXPECT_GT(RayCaster::defaultMemoryBudget(), std::uint64_t{64} << 20);
    EXPECT_EQ(caster.finestLevelInBudget(Quantization::Bits16), 0);

    // Room for levels 1 and 2 but not for the volume's own copy.
    caster.setMemoryBudget(codesOf(one) + codesOf(two));
    EXPECT_EQ(caster.finestLevelInBudget(Quantization::Bits16), 1);
    EXPECT_EQ(caster.finestLevelInBudget(Quantization::Bits8), 1);
    EXPECT_EQ(caster.finestLevelInBudget(Quantization::Float), 0);  // no copy at all
    // 8-bit copies take half the bytes.
    caster.setMemoryBudget((codesOf(kDims) + codesOf(one) + codesOf(two)) / 2);
    EXPECT_EQ(caster.finestLevelInBudget(Quantization::Bits8), 0);
    EXPECT_EQ(caster.finestLevelInBudget(Quantization::Bits16), 1);
    caster.setMemoryBudget(codesOf(one) + codesOf(two) - 1);
    EXPECT_EQ(caster.finestLevelInBudget(Quantization::Bits16), 2);
    caster.setMemoryBudget(1);
    EXPECT_EQ(caster.finestLevelInBudget(Quantization::Bits16), 2);  // the coarsest, whatever

    caster.setMemoryBudget(codesOf(one) + codesOf(two));
    caster.prepare(Quantization::Bits16, 0);
    EXPECT_GT(caster.quantizedBytes(), 0u);
    EXPECT_LE(caster.quantizedBytes(), caster.memoryBudget());
    RenderReport report;
    const Image frame = renderAt(caster, 0, &report);
    EXPECT_EQ(report.level, 1);
    EXPECT_LE(caster.quantizedBytes(), caster.memoryBudget());  // the volume's copy never made

    RayCaster unlimited(layeredVolume(), kPlacement, 2);
    EXPECT_TRUE(samePixels(frame, renderAt(unlimited, 1)));
    EXPECT_FALSE(samePixels(frame, renderAt(unlimited, 0)));
    EXPECT_EQ(unlimited.quantizedBytes(), codesOf(kDims) + codesOf(one));

    // A level asked for that is coarser than the budget needs is taken as asked.
    renderAt(caster, 2, &report);
    EXPECT_EQ(report.level, 2);
}

TEST(MemoryBudget, PreparingEverythingIsOneBarWithinTheBudgetOrOverIt) {
    const volume::Dims one = detail::coarserDims(kDims);
    const volume::Dims two = detail::coarserDims(one);
    for (const std::uint64_t budget : {std::uint64_t{0}, codesOf(one) + codesOf(two)}) {
        SCOPED_TRACE(budget);
        RayCaster caster(layeredVolume(), kPlacement, 2);
        if (budget > 0) {
            caster.setMemoryBudget(budget);
        }
        std::vector<double> heard;
        caster.prepareAll(Quantization::Bits16, 0, [&heard](double f) {
            heard.push_back(f);
            return true;
        });
        EXPECT_TRUE(std::is_sorted(heard.begin(), heard.end())) << "one bar, never back";
        ASSERT_FALSE(heard.empty());
        EXPECT_NEAR(heard.back(), 1.0, 1e-9);
        // The volume's copy where it fits, the levels' within the budget either way.
        const std::uint64_t expected =
            (budget == 0 ? codesOf(kDims) : 0) + codesOf(one) + codesOf(two);
        EXPECT_EQ(caster.quantizedBytes(), expected);
        EXPECT_LE(caster.quantizedBytes(), caster.memoryBudget());
    }
}

}  // namespace
}  // namespace seisview::render
