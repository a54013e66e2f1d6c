// The bricked copy: level 0 of a volume whose quantised copy does not fit the memory budget,
// rendered from the bricks its rays reach through a bounded cache. A frame from bricks is the
// frame from the whole copy to the bit, whatever the cache holds; the bricks are kept in the
// derived cache, checked as they are read, and made from the samples where one is damaged.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "Bricks.h"
#include "Levels.h"
#include "MinMaxGrid.h"
#include "TestSupport.h"
#include "seisview/render/RayCaster.h"
#include "seisview/render/ThreadPool.h"

namespace seisview::render {
namespace {

using test::TempDir;

// Three bricks along the samples and the crosslines, two along the inlines (the last ones
// partial), with NaN and infinity in places.
const volume::Dims kDims{150, 140, 70};
const Placement kPlacement{{10.0, -5.0, 2.0}, {0.5, 1.0, 1.5}};

volume::Volume fieldVolume(const volume::Dims& dims = kDims) {
    std::vector<float> samples(dims.count());
    std::mt19937 random(11);
    std::normal_distribution<float> noise(0.0f, 0.05f);
    for (std::int64_t k = 0; k < dims.inlines; ++k) {
        for (std::int64_t j = 0; j < dims.crosslines; ++j) {
            for (std::int64_t i = 0; i < dims.samples; ++i) {
                samples[(k * dims.crosslines + j) * dims.samples + i] =
                    static_cast<float>(std::sin((i + 0.2 * j + 0.1 * k) * 0.21) *
                                       std::cos(0.05 * j - 0.03 * k)) +
                    noise(random);
            }
        }
    }
    if (dims.count() > 300000) {
        samples[(40 * dims.crosslines + 70) * dims.samples + 64] =
            std::numeric_limits<float>::quiet_NaN();
        samples[(65 * dims.crosslines + 10) * dims.samples + 120] =
            std::numeric_limits<float>::infinity();
    }
    return volume::Volume::fromSamples(dims, std::move(samples));
}

TransferFunction transfer() {
    TransferFunction t;
    t.color.addPoint(-1.0, 0.0, 0.0, 1.0);
    t.color.addPoint(1.0, 1.0, 0.0, 0.0);
    t.opacity.addPoint(-1.0, 0.3);
    t.opacity.addPoint(-0.5, 0.0);
    t.opacity.addPoint(0.5, 0.0);
    t.opacity.addPoint(1.0, 0.3);
    return t;
}

Camera cameraFrom(const volume::Dims& dims, const Vec3& direction) {
    const Vec3 centre{kPlacement.origin.x + 0.5 * (dims.samples - 1) * kPlacement.spacing.x,
                      kPlacement.origin.y + 0.5 * (dims.crosslines - 1) * kPlacement.spacing.y,
                      kPlacement.origin.z + 0.5 * (dims.inlines - 1) * kPlacement.spacing.z};
    Camera c;
    c.focalPoint = centre;
    c.position = centre + normalized(direction) * 400.0;
    c.viewUp = std::fabs(normalized(direction).z) > 0.9 ? Vec3{0.0, 1.0, 0.0} : Vec3{0.0, 0.0, 1.0};
    return c;
}

std::uint64_t codesOf(const volume::Dims& d) {
    return (d.count() + 8) * 2;  // 16-bit codes and their padding
}

// The copies of the levels 1, 2, ...: a budget of these and `bricks` bricks' worth leaves the
// volume's own copy out and the bricks room.
std::uint64_t budgetFor(const RayCaster& caster, double bricks) {
    std::uint64_t coarser = 0;
    volume::Dims d = caster.volume().dims();
    for (int l = 1; l <= caster.levelCount(); ++l) {
        d = detail::coarserDims(d);
        coarser += codesOf(d);
    }
    const detail::BrickLayout layout(caster.volume().dims());
    return coarser +
           static_cast<std::uint64_t>(bricks * static_cast<double>(layout.codesPerBrick() * 2));
}

bool samePixels(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba == b.rgba;
}

const std::vector<Vec3> kDirections = {{-0.6, -1.0, 0.7}, {1.0, 0.4, -0.3}, {0.2, 0.3, 1.0},
                                       {-1.0, 0.05, 0.0}, {0.0, 0.0, -1.0}, {0.7, -0.7, 0.1}};

TEST(Bricks, LayoutCoversTheVolumeWithAnApron) {
    const detail::BrickLayout layout(volume::Dims{130, 65, 1});
    EXPECT_EQ(layout.bricks[0], 3);  // cells 0..63, 64..127, 128
    EXPECT_EQ(layout.bricks[1], 1);  // 64 cells: one brick, its far voxel the apron
    EXPECT_EQ(layout.bricks[2], 1);
    EXPECT_EQ(layout.stored[0], 65);
    EXPECT_EQ(layout.stored[1], 65);
    EXPECT_EQ(layout.stored[2], 1);
    EXPECT_EQ(layout.brickOf(0, 63), 0);
    EXPECT_EQ(layout.brickOf(0, 64), 1);
    EXPECT_EQ(layout.brickOf(0, 128), 2);
    EXPECT_EQ(layout.brickOf(1, 63), 0);
    EXPECT_EQ(layout.codesPerBrick(), 65u * 65u + 8u);
}

// The 8-voxel grid reduced from the whole copy, as the ray caster makes it.
std::unique_ptr<detail::MinMaxGrid> copysGrid(const QuantizedVolume& copy) {
    auto grid = std::make_unique<detail::MinMaxGrid>(8, copy.dims(), copy.mapping());
    for (std::int64_t bz = 0; bz < grid->blocks[2]; ++bz) {
        detail::reduceCodes(copy, bz, *grid);
    }
    return grid;
}

void expectSameRanges(const detail::MinMaxGrid& a, const detail::MinMaxGrid& b) {
    EXPECT_EQ(a.low, b.low);
    EXPECT_EQ(a.high, b.high);
    EXPECT_EQ(a.nonFinite, b.nonFinite);
}

TEST(Bricks, HoldTheCopysCodesAndGiveItsGridWhateverTheShape) {
    for (const volume::Dims dims : {volume::Dims{1, 70, 130}, volume::Dims{129, 1, 2},
                                    volume::Dims{65, 66, 1}, volume::Dims{1, 1, 1}}) {
        SCOPED_TRACE(testing::Message()
                     << dims.samples << "x" << dims.crosslines << "x" << dims.inlines);
        const volume::Volume volume = fieldVolume(dims);
        const QuantizedVolume copy(volume, 16);
        const detail::BrickLayout layout(dims);
        detail::MinMaxGrid fromBricks(8, dims, copy.mapping());
        std::vector<std::uint16_t> codes(layout.codesPerBrick());
        for (std::int64_t index = 0; index < layout.count(); ++index) {
            detail::makeBrick(volume, copy.mapping(), layout, index, codes.data());
            detail::reduceBrick(codes.data(), layout, index, fromBricks);
        }
        expectSameRanges(fromBricks, *copysGrid(copy));
    }
}

TEST(Bricks, HoldTheCopysCodesAndGiveItsGrid) {
    const volume::Volume volume = fieldVolume();
    ThreadPool pool(2);
    const QuantizedVolume copy(volume, 16, &pool);
    const detail::BrickLayout layout(kDims);
    ASSERT_EQ(layout.count(), 3 * 3 * 2);

    detail::MinMaxGrid fromBricks(8, kDims, copy.mapping());
    std::vector<std::uint16_t> codes(layout.codesPerBrick());
    for (std::int64_t index = 0; index < layout.count(); ++index) {
        detail::makeBrick(volume, copy.mapping(), layout, index, codes.data());
        detail::reduceBrick(codes.data(), layout, index, fromBricks);
        const std::int64_t b[3] = {index % 3, (index / 3) % 3, index / 9};
        // Every voxel of the brick inside the volume, its apron too, is the copy's code.
        for (std::int64_t z = 0; z < layout.stored[2]; ++z) {
            for (std::int64_t y = 0; y < layout.stored[1]; ++y) {
                for (std::int64_t x = 0; x < layout.stored[0]; ++x) {
                    const std::int64_t at[3] = {b[0] * 64 + x, b[1] * 64 + y, b[2] * 64 + z};
                    if (at[0] >= kDims.samples || at[1] >= kDims.crosslines ||
                        at[2] >= kDims.inlines) {
                        continue;
                    }
                    ASSERT_EQ(codes[(z * layout.stored[1] + y) * layout.stored[0] + x],
                              copy.codes16()[volume.index(at[0], at[1], at[2])]);
                }
            }
        }
    }
    const std::unique_ptr<detail::MinMaxGrid> fromCopy = copysGrid(copy);
    expectSameRanges(fromBricks, *fromCopy);
    // (64, 70, 40) lies on block borders along two axes, (120, 10, 65) along one.
    EXPECT_EQ(std::count(fromCopy->nonFinite.begin(), fromCopy->nonFinite.end(), 1), 4 + 2)
        << "each non-finite sample in the blocks that share it";
}

TEST(Bricks, FramesFromBricksAreTheCopysFramesToTheBit) {
    RayCaster whole(fieldVolume(), kPlacement, 2);
    RayCaster bricked(fieldVolume(), kPlacement, 2);
    // Room for four of the 18 bricks: most frames let bricks go and read them again.
    bricked.setMemoryBudget(budgetFor(bricked, 4.0));
    ASSERT_GT(bricked.finestLevelInBudget(Quantization::Bits16), 0) << "the copy does not fit";
    ASSERT_GT(codesOf(kDims), budgetFor(bricked, 4.0));
    bricked.prepareBricks();
    ASSERT_EQ(bricked.finestLevelInBudget(Quantization::Bits16), 0);
    for (const TransferFunction& t : {transfer(), [] {
                                          TransferFunction faint =
                                              transfer();  // rays that cross the whole volume
                                          faint.opacity = {};
                                          faint.opacity.addPoint(-1.0, 0.02);
                                          faint.opacity.addPoint(1.0, 0.02);
                                          return faint;
                                      }()}) {
        for (const Vec3& direction : kDirections) {
            SCOPED_TRACE(testing::Message()
                         << direction.x << " " << direction.y << " " << direction.z);
            const Camera camera = cameraFrom(kDims, direction);
            RenderReport fromBricks;
            RenderReport fromCopy;
            const Image a = bricked.render(camera, t, 96, 80, {}, nullptr, &fromBricks);
            const Image b = whole.render(camera, t, 96, 80, {}, nullptr, &fromCopy);
            EXPECT_EQ(fromBricks.level, 0);
            EXPECT_GT(fromBricks.samples, 0u);
            EXPECT_EQ(fromBricks.samples, fromCopy.samples);
            EXPECT_EQ(fromBricks.nonFiniteSamples, fromCopy.nonFiniteSamples);
            EXPECT_TRUE(samePixels(a, b));
        }
    }
    // Longer steps and a fixed block size too (an interactive frame's settings).
    RenderOptions longer;
    longer.sampleDistance = 1.2;
    longer.blockSize = 16;
    const Camera camera = cameraFrom(kDims, kDirections[0]);
    EXPECT_TRUE(samePixels(bricked.render(camera, transfer(), 64, 48, longer),
                           whole.render(camera, transfer(), 64, 48, longer)));
    // A size that is not a multiple of 8 takes the fine grid, whose blocks that touch NaN are
    // others: the samples there take the general loop, which weighs the table's entries to a
    // finer fraction. The same image within a level of 8 bits.
    longer.blockSize = 12;
    RenderReport report;
    const ImageError error =
        compareImages(bricked.render(camera, transfer(), 64, 48, longer, nullptr, &report),
                      whole.render(camera, transfer(), 64, 48, longer));
    EXPECT_EQ(report.level, 0);
    EXPECT_LE(error.maxDifference, 1.0);

    const RayCaster::BrickCounts counts = bricked.brickCounts();
    EXPECT_EQ(counts.bricks, 18u);
    EXPECT_GT(counts.evictions, 0u);
    EXPECT_GE(counts.loads, counts.bricks);
    EXPECT_EQ(counts.fromFile, 0u);  // no derived cache: made from the samples
    EXPECT_LE(bricked.quantizedBytes() + counts.capacityBytes, bricked.memoryBudget())
        << "the levels' copies and the bricks share the budget";
    EXPECT_LT(bricked.quantizedBytes(), codesOf(kDims)) << "the volume's own copy never made";
}

// Two samples thick (one sample thick renders nothing, as in VTK: the box has no depth), one
// brick along that axis.
TEST(Bricks, ThinVolumesRenderFromBricksAsFromTheCopy) {
    for (const volume::Dims dims :
         {volume::Dims{2, 260, 200}, volume::Dims{280, 2, 140}, volume::Dims{300, 150, 2}}) {
        SCOPED_TRACE(testing::Message()
                     << dims.samples << "x" << dims.crosslines << "x" << dims.inlines);
        RayCaster whole(fieldVolume(dims), kPlacement, 2);
        RayCaster bricked(fieldVolume(dims), kPlacement, 2);
        bricked.setMemoryBudget(budgetFor(bricked, 2.0));
        ASSERT_GT(codesOf(dims), bricked.memoryBudget());
        bricked.prepareBricks();
        ASSERT_EQ(bricked.finestLevelInBudget(Quantization::Bits16), 0);
        std::uint64_t samples = 0;
        for (const Vec3& direction : kDirections) {
            const Camera camera = cameraFrom(dims, direction);
            RenderReport report;
            const Image a = bricked.render(camera, transfer(), 64, 48, {}, nullptr, &report);
            EXPECT_EQ(report.level, 0);
            samples += report.samples;
            EXPECT_TRUE(samePixels(a, whole.render(camera, transfer(), 64, 48)));
        }
        EXPECT_GT(samples, 0u);
        EXPECT_GT(bricked.brickCounts().evictions, 0u);
    }
}

TEST(Bricks, WithoutRoomForThemNoneAreMadeAndFramesTakeTheLevels) {
    RayCaster caster(fieldVolume(), kPlacement, 2);
    EXPECT_NE(caster.whyNoBricks().find("fits the memory budget"), std::string::npos);
    caster.setMemoryBudget(budgetFor(caster, 1.5));  // less than two bricks
    EXPECT_NE(caster.whyNoBricks().find("no room for two bricks"), std::string::npos);
    caster.prepareBricks();
    EXPECT_EQ(caster.brickCounts().bricks, 0u) << "none made that no frame would read";
    EXPECT_GT(caster.finestLevelInBudget(Quantization::Bits16), 0);
    RenderReport report;
    (void)caster.render(cameraFrom(kDims, kDirections[0]), transfer(), 48, 40, {}, nullptr,
                        &report);
    EXPECT_EQ(report.level, 1);
    caster.setMemoryBudget(budgetFor(caster, 3.0));
    EXPECT_EQ(caster.whyNoBricks(), "");
    caster.prepareBricks();
    EXPECT_EQ(caster.finestLevelInBudget(Quantization::Bits16), 0);
    (void)caster.render(cameraFrom(kDims, kDirections[0]), transfer(), 48, 40, {}, nullptr,
                        &report);
    EXPECT_EQ(report.level, 0);
    // Less room: the bricks let go are given back; less than a brick a worker: the levels.
    EXPECT_GT(caster.brickCounts().heldBytes, 0u);
    caster.setMemoryBudget(budgetFor(caster, 2.0));
    EXPECT_LE(caster.brickCounts().heldBytes, caster.brickCounts().capacityBytes);
    caster.setMemoryBudget(budgetFor(caster, 1.0));
    (void)caster.render(cameraFrom(kDims, kDirections[0]), transfer(), 48, 40, {}, nullptr,
                        &report);
    EXPECT_EQ(report.level, 1);
    // Room for the volume's own copy: frames read it, and every brick is let go.
    caster.setMemoryBudget(std::uint64_t{1} << 30);
    (void)caster.render(cameraFrom(kDims, kDirections[0]), transfer(), 48, 40, {}, nullptr,
                        &report);
    EXPECT_EQ(report.level, 0);
    EXPECT_EQ(caster.brickCounts().heldBytes, 0u);
}

TEST(Bricks, TheCacheHandsOutTheSameCodesToManyThreadsWithinItsCapacity) {
    const volume::Volume volume = fieldVolume();
    ThreadPool pool(2);
    const CodeMapping mapping = codeMapping(volume, 16, &pool);
    const detail::BrickLayout layout(kDims);
    std::vector<std::vector<std::uint16_t>> expected(static_cast<std::size_t>(layout.count()));
    for (std::int64_t i = 0; i < layout.count(); ++i) {
        expected[static_cast<std::size_t>(i)].resize(layout.codesPerBrick());
        detail::makeBrick(volume, mapping, layout, i, expected[static_cast<std::size_t>(i)].data());
    }
    const std::uint64_t brickBytes = layout.codesPerBrick() * 2;
    detail::BrickCache cache(volume, mapping, nullptr, 3 * brickBytes);
    std::atomic<int> wrong{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
        threads.emplace_back([&, t] {
            std::mt19937 random(static_cast<unsigned>(t));
            std::uniform_int_distribution<std::int64_t> pick(0, layout.count() - 1);
            for (int n = 0; n < 300; ++n) {
                const std::int64_t a = pick(random);
                const std::int64_t b = pick(random);
                const std::uint16_t* first = cache.acquire(a);
                const std::uint16_t* second = cache.acquire(b);  // two held at once
                const auto& ea = expected[static_cast<std::size_t>(a)];
                const auto& eb = expected[static_cast<std::size_t>(b)];
                if (!std::equal(ea.begin(), ea.end(), first) ||
                    !std::equal(eb.begin(), eb.end(), second)) {
                    ++wrong;
                }
                cache.release(a);
                cache.release(b);
            }
        });
    }
    for (auto& thread : threads) {
        thread.join();
    }
    EXPECT_EQ(wrong.load(), 0);
    const detail::BrickCache::Counts counts = cache.counts();
    EXPECT_LE(counts.heldBytes, 3 * brickBytes) << "nothing in use: within the capacity";
    EXPECT_GT(counts.evictions, 0u);
    EXPECT_EQ(counts.loads - counts.evictions, counts.heldBytes / brickBytes);
}

// Flips a byte in the middle of each brick of a bricked copy's file.
void damageEveryBrick(const std::string& file, const detail::BrickLayout& layout) {
    const std::uint64_t slot =
        (static_cast<std::uint64_t>(layout.stored[0] * layout.stored[1] * layout.stored[2]) * 2 +
         4095) /
        4096 * 4096;
    const std::uint64_t size = std::filesystem::file_size(file);
    const std::uint64_t data = size - slot * static_cast<std::uint64_t>(layout.count());
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    for (std::int64_t i = 0; i < layout.count(); ++i) {
        const std::uint64_t at = data + static_cast<std::uint64_t>(i) * slot + 1000;
        f.seekg(static_cast<std::streamoff>(at));
        char c = 0;
        f.read(&c, 1);
        c = static_cast<char>(c ^ 0x5a);
        f.seekp(static_cast<std::streamoff>(at));
        f.write(&c, 1);
    }
}

TEST(Bricks, AreKeptInTheDerivedCacheAndCheckedAsRead) {
    TempDir dir;
    const std::filesystem::path cache = dir / "cache";
    const auto cached = [&](const std::string& key) {
        return fieldVolume().withDerivedCache({cache.string(), key});
    };
    const Camera camera = cameraFrom(kDims, kDirections[0]);
    RayCaster whole(fieldVolume(), kPlacement, 2);
    const Image expected = whole.render(camera, transfer(), 80, 64);
    std::string file;
    {
        RayCaster caster(cached("key"), kPlacement, 2);
        caster.setMemoryBudget(budgetFor(caster, 4.0));
        std::vector<double> heard;
        caster.prepareAll(Quantization::Bits16, 0, [&heard](double f) {
            heard.push_back(f);
            return true;
        });
        EXPECT_TRUE(std::is_sorted(heard.begin(), heard.end()));
        ASSERT_FALSE(heard.empty());
        EXPECT_NEAR(heard.back(), 1.0, 1e-9);
        caster.finishCacheWrites();
        EXPECT_EQ(caster.cacheProblem(), "");
        file = caster.brickCacheFile();
        EXPECT_EQ(file, (cache / "bricks-16.bin").string());
        EXPECT_TRUE(std::filesystem::exists(file));
        EXPECT_TRUE(samePixels(caster.render(camera, transfer(), 80, 64), expected));
        EXPECT_GT(caster.brickCounts().fromFile, 0u);
    }
    {
        // A caster of a later run finds them at its first frame: no preparation, no pass.
        RayCaster again(cached("key"), kPlacement, 2);
        again.setMemoryBudget(budgetFor(again, 4.0));
        RenderReport report;
        EXPECT_TRUE(
            samePixels(again.render(camera, transfer(), 80, 64, {}, nullptr, &report), expected));
        EXPECT_EQ(report.level, 0);
        const RayCaster::BrickCounts counts = again.brickCounts();
        EXPECT_GT(counts.loads, 0u);
        EXPECT_EQ(counts.fromFile, counts.loads);
        EXPECT_EQ(counts.damaged, 0u);
    }
    damageEveryBrick(file, detail::BrickLayout(kDims));
    const auto damagedAt = std::filesystem::last_write_time(file);
    {
        // Each damaged brick fails its checksum and is made from the samples: the same frame.
        RayCaster damaged(cached("key"), kPlacement, 2);
        damaged.setMemoryBudget(budgetFor(damaged, 4.0));
        EXPECT_TRUE(samePixels(damaged.render(camera, transfer(), 80, 64), expected));
        const RayCaster::BrickCounts counts = damaged.brickCounts();
        EXPECT_GT(counts.loads, 0u);
        EXPECT_EQ(counts.damaged, counts.loads);
        EXPECT_EQ(counts.fromFile, 0u);
    }
    EXPECT_EQ(std::filesystem::last_write_time(file), damagedAt) << "a frame never mends them";
    {
        // Another key (the volume file changed): not opened by a frame, made again when prepared.
        RayCaster stale(cached("other"), kPlacement, 2);
        stale.setMemoryBudget(budgetFor(stale, 4.0));
        RenderReport report;
        (void)stale.render(camera, transfer(), 40, 32, {}, nullptr, &report);
        EXPECT_EQ(report.level, 1);
        stale.prepareBricks();
        EXPECT_TRUE(
            samePixels(stale.render(camera, transfer(), 80, 64, {}, nullptr, &report), expected));
        EXPECT_EQ(report.level, 0);
        EXPECT_EQ(stale.brickCounts().damaged, 0u);
    }
    // A cut-short file is not opened.
    std::filesystem::resize_file(file, std::filesystem::file_size(file) - 4096);
    RayCaster shortened(cached("other"), kPlacement, 2);
    shortened.setMemoryBudget(budgetFor(shortened, 4.0));
    RenderReport report;
    (void)shortened.render(camera, transfer(), 40, 32, {}, nullptr, &report);
    EXPECT_EQ(report.level, 1);
}

TEST(Bricks, ACancelledMakingLeavesNothing) {
    TempDir dir;
    const std::filesystem::path cache = dir / "cache";
    RayCaster caster(fieldVolume().withDerivedCache({cache.string(), "key"}), kPlacement, 2);
    caster.setMemoryBudget(budgetFor(caster, 4.0));
    EXPECT_THROW(caster.prepareBricks([](double f) { return f < 0.6; }), QuantizationCancelled);
    if (std::filesystem::exists(cache)) {
        for (const auto& entry : std::filesystem::directory_iterator(cache)) {
            EXPECT_EQ(entry.path().filename().string().find("bricks"), std::string::npos)
                << entry.path();
        }
    }
    RenderReport report;
    (void)caster.render(cameraFrom(kDims, kDirections[0]), transfer(), 40, 32, {}, nullptr,
                        &report);
    EXPECT_EQ(report.level, 1);
    caster.prepareBricks();
    (void)caster.render(cameraFrom(kDims, kDirections[0]), transfer(), 40, 32, {}, nullptr,
                        &report);
    EXPECT_EQ(report.level, 0);
}

}  // namespace
}  // namespace seisview::render
