// The quantised copy kept in a volume's derived cache (a work area's cache folder): read back
// whole and the same, refused when stale or broken, and never in the way of a render.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "TestSupport.h"
#include "seisview/render/QuantizedVolume.h"
#include "seisview/render/RayCaster.h"

namespace seisview::render {
namespace {

using test::TempDir;

volume::Volume sampleVolume(const volume::Dims& dims) {
    std::vector<float> samples(dims.count());
    for (std::size_t i = 0; i < samples.size(); ++i) {
        samples[i] = static_cast<float>(std::sin(0.37 * static_cast<double>(i)) * 100.0);
    }
    samples[5] = std::numeric_limits<float>::quiet_NaN();
    samples[17] = std::numeric_limits<float>::infinity();
    return volume::Volume::fromSamples(dims, std::move(samples));
}

bool sameCodes(const QuantizedVolume& a, const QuantizedVolume& b) {
    const std::size_t bytes = a.dims().count() * static_cast<std::size_t>(a.bits() / 8);
    const void* left = a.bits() == 8 ? static_cast<const void*>(a.codes8()) : a.codes16();
    const void* right = b.bits() == 8 ? static_cast<const void*>(b.codes8()) : b.codes16();
    return std::memcmp(left, right, bytes) == 0;
}

TEST(QuantizedCache, ReadsBackTheCopyItWrote) {
    TempDir dir;
    const volume::Dims dims{12, 7, 5};
    const volume::Volume volume = sampleVolume(dims);
    for (int bits : {8, 16}) {
        const QuantizedVolume made(volume, bits);
        const std::string file = (dir / ("nested/q" + std::to_string(bits) + ".bin")).string();
        made.writeCache(file, "the key");
        const auto read = QuantizedVolume::readCache(file, "the key", dims, bits);
        ASSERT_NE(read, nullptr) << bits;
        EXPECT_TRUE(read->fromCache());
        EXPECT_FALSE(made.fromCache());
        EXPECT_EQ(read->bits(), bits);
        EXPECT_EQ(read->mapping().offset, made.mapping().offset);
        EXPECT_EQ(read->mapping().scale, made.mapping().scale);
        EXPECT_EQ(read->maxCode(), made.maxCode());
        EXPECT_EQ(read->nonFiniteCount(), 2u);
        EXPECT_TRUE(sameCodes(*read, made)) << bits;
    }
    // Nothing but the two caches is left behind: no temporary file.
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir / "nested")) {
        ++files;
    }
    EXPECT_EQ(files, 2u);
}

TEST(QuantizedCache, StaleOrBrokenCachesAreNotUsed) {
    TempDir dir;
    const volume::Dims dims{12, 7, 5};
    const QuantizedVolume made(sampleVolume(dims), 16);
    const std::string file = (dir / "q.bin").string();
    EXPECT_EQ(QuantizedVolume::readCache(file, "k", dims, 16), nullptr);  // none yet
    made.writeCache(file, "k");
    ASSERT_NE(QuantizedVolume::readCache(file, "k", dims, 16), nullptr);
    EXPECT_EQ(QuantizedVolume::readCache(file, "another volume", dims, 16), nullptr);
    EXPECT_EQ(QuantizedVolume::readCache(file, "k", {12, 7, 6}, 16), nullptr);
    EXPECT_EQ(QuantizedVolume::readCache(file, "k", dims, 8), nullptr);
    // Cut short by one byte, or one byte too long.
    const auto size = std::filesystem::file_size(file);
    std::filesystem::resize_file(file, size - 1);
    EXPECT_EQ(QuantizedVolume::readCache(file, "k", dims, 16), nullptr);
    std::filesystem::resize_file(file, size + 1);
    EXPECT_EQ(QuantizedVolume::readCache(file, "k", dims, 16), nullptr);
    // A file of something else entirely.
    std::ofstream(file, std::ios::trunc) << "not a quantised copy at all";
    EXPECT_EQ(QuantizedVolume::readCache(file, "k", dims, 16), nullptr);
}

TEST(QuantizedCache, WritingWhereNoFolderCanBeSaysWhere) {
    TempDir dir;
    std::ofstream(dir / "file") << "a file, not a folder";
    const QuantizedVolume made(sampleVolume({4, 3, 2}), 16);
    const std::string file = (dir / "file" / "cache" / "q.bin").string();
    try {
        made.writeCache(file, "k");
        FAIL() << "wrote below a file";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find((dir / "file").string()), std::string::npos)
            << e.what();
    }
}

TEST(QuantizedCache, ReadingCanBeCancelled) {
    TempDir dir;
    const volume::Dims dims{64, 64, 40};
    const QuantizedVolume made(sampleVolume(dims), 16);
    const std::string file = (dir / "q.bin").string();
    made.writeCache(file, "k");
    double last = 0.0;
    const auto kept = QuantizedVolume::readCache(file, "k", dims, 16, [&](double done) {
        EXPECT_GE(done, last);
        last = done;
        return true;
    });
    ASSERT_NE(kept, nullptr);
    EXPECT_DOUBLE_EQ(last, 1.0);
    EXPECT_THROW(QuantizedVolume::readCache(file, "k", dims, 16, [](double) { return false; }),
                 QuantizationCancelled);
}

Camera cameraFor(const volume::Dims& dims) {
    Camera camera;
    camera.focalPoint = {0.5 * (dims.samples - 1), 0.5 * (dims.crosslines - 1),
                         0.5 * (dims.inlines - 1)};
    camera.position = camera.focalPoint + Vec3{40.0, -55.0, 70.0};
    camera.viewUp = {0.0, 0.0, 1.0};
    return camera;
}

TransferFunction visibleTransfer() {
    TransferFunction t;
    t.color.addPoint(-100.0, 0.0, 0.0, 1.0);
    t.color.addPoint(100.0, 1.0, 0.0, 0.0);
    t.opacity.addPoint(-100.0, 0.3);
    t.opacity.addPoint(0.0, 0.0);
    t.opacity.addPoint(100.0, 0.3);
    return t;
}

TEST(QuantizedCache, TheRayCasterKeepsItsCopyInTheVolumesCache) {
    TempDir dir;
    const volume::Dims dims{30, 24, 20};
    const volume::Volume plain = sampleVolume(dims);
    const volume::Volume cached = plain.withDerivedCache({(dir / "cache").string(), "survey v1"});
    const Camera camera = cameraFor(dims);
    const TransferFunction transfer = visibleTransfer();

    RayCaster first(cached, {});
    EXPECT_FALSE(first.quantized(16).fromCache());  // made, and written for next time
    const Image made = first.render(camera, transfer, 40, 40);
    first.finishCacheWrites();
    EXPECT_TRUE(std::filesystem::exists(dir / "cache" / "quantized-16.bin"));
    EXPECT_EQ(first.cacheProblem(), "");

    RayCaster second(cached, {});
    EXPECT_TRUE(second.quantized(16).fromCache());
    EXPECT_EQ(second.render(camera, transfer, 40, 40).rgba, made.rgba);
    // Without a cache, the same image: the copy read is the copy made.
    RayCaster uncached(plain, {});
    EXPECT_EQ(uncached.render(camera, transfer, 40, 40).rgba, made.rgba);

    // The source changed (another key): made again and the cache replaced.
    const volume::Volume changed = plain.withDerivedCache({(dir / "cache").string(), "survey v2"});
    RayCaster third(changed, {});
    EXPECT_FALSE(third.quantized(16).fromCache());
    third.finishCacheWrites();
    RayCaster fourth(changed, {});
    EXPECT_TRUE(fourth.quantized(16).fromCache());
}

TEST(QuantizedCache, TheMinMaxGridIsKeptThereToo) {
    TempDir dir;
    const volume::Dims dims{30, 24, 20};
    const volume::Volume volume =
        sampleVolume(dims).withDerivedCache({(dir / "cache").string(), "survey"});
    const Camera camera = cameraFor(dims);
    // Transparent for |amplitude| < 50, so that a block holding only amplitude 0 is.
    TransferFunction transfer = visibleTransfer();
    transfer.opacity = {};
    transfer.opacity.addPoint(-100.0, 0.3);
    transfer.opacity.addPoint(-50.0, 0.0);
    transfer.opacity.addPoint(50.0, 0.0);
    transfer.opacity.addPoint(100.0, 0.3);
    RenderOptions fine;
    fine.blockSize = 8;
    Image made;
    double transparentCode = 0.0;
    {
        RayCaster first(volume, {});
        made = first.render(camera, transfer, 40, 40, fine);
        transparentCode = first.quantized(16).mapping().codeOf(0.0);
    }
    ASSERT_NE(made.rgba, std::vector<float>(made.rgba.size(), 0.0f));
    const auto gridFile = dir / "cache" / "grid-16-bit-8.bin";
    ASSERT_TRUE(std::filesystem::exists(gridFile));
    {
        RayCaster second(volume, {});
        EXPECT_EQ(second.render(camera, transfer, 40, 40, fine).rgba, made.rgba);
    }
    // The grid is read, not made: one whose blocks all hold only the transparent amplitude 0
    // hides the whole volume.
    std::ifstream gridIn(gridFile, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(gridIn)),
                            std::istreambuf_iterator<char>());
    gridIn.close();
    const std::size_t blocks = 4 * 3 * 3;                  // ceil(29/8) x ceil(23/8) x ceil(19/8)
    const std::size_t ranges = bytes.size() - 9 * blocks;  // lows and highs, then the flags
    for (std::size_t b = 0; b < 2 * blocks; ++b) {
        const auto code = static_cast<float>(transparentCode);
        std::memcpy(bytes.data() + ranges + 4 * b, &code, 4);
    }
    std::ofstream(gridFile, std::ios::binary | std::ios::trunc)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    {
        RayCaster tampered(volume, {});
        const Image hidden = tampered.render(camera, transfer, 40, 40, fine);
        EXPECT_EQ(hidden.rgba, std::vector<float>(hidden.rgba.size(), 0.0f));
    }
    // Cut short, it is not used: made again, the same image as at first.
    std::filesystem::resize_file(gridFile, bytes.size() - 1);
    RayCaster again(volume, {});
    EXPECT_EQ(again.render(camera, transfer, 40, 40, fine).rgba, made.rgba);
}

TEST(QuantizedCache, ACacheThatCannotBeWrittenDoesNotStopRendering) {
    TempDir dir;
    std::ofstream(dir / "taken") << "a file where the cache folder would go";
    const volume::Dims dims{30, 24, 20};
    const volume::Volume volume =
        sampleVolume(dims).withDerivedCache({(dir / "taken").string(), "k"});
    RayCaster caster(volume, {});
    const Image image = caster.render(cameraFor(dims), visibleTransfer(), 40, 40);
    caster.finishCacheWrites();
    EXPECT_NE(caster.cacheProblem().find((dir / "taken").string()), std::string::npos)
        << caster.cacheProblem();
    RayCaster uncached(sampleVolume(dims), {});
    EXPECT_EQ(uncached.render(cameraFor(dims), visibleTransfer(), 40, 40).rgba, image.rgba);
}

}  // namespace
}  // namespace seisview::render
