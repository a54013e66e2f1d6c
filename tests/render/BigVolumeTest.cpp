// A volume past 2^31 samples: every index is 64-bit. The volume is a sparse file (zeros but for
// one bright box in the last inlines, all of whose samples lie past index 2^31), mapped, not
// allocated; only the 8-bit copy the ray caster makes is (2.2 GB).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "TestSupport.h"
#include "seisview/render/RayCaster.h"

namespace seisview::render {
namespace {

constexpr std::int64_t kSamples = 2048;
constexpr std::int64_t kCrosslines = 1024;
constexpr std::int64_t kInlines = 1030;
// The box, in voxels (first, count): its first sample's index is 1025 * 2^21 > 2^31.
constexpr std::int64_t kBoxSample = 1900;
constexpr std::int64_t kBoxCrossline = 900;
constexpr std::int64_t kBoxInline = 1025;
constexpr std::int64_t kBoxSize = 48;
constexpr std::int64_t kBoxThickness = 4;

void writeSparseVolume(const std::string& path) {
    const int fd = ::open(path.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0644);
    ASSERT_GE(fd, 0);
    const volume::Dims dims{kSamples, kCrosslines, kInlines};
    ASSERT_EQ(::ftruncate(fd, static_cast<off_t>(dims.count() * sizeof(float))), 0);
    const std::vector<float> row(kBoxSize, 1.0f);
    for (std::int64_t k = kBoxInline; k < kBoxInline + kBoxThickness; ++k) {
        for (std::int64_t j = kBoxCrossline; j < kBoxCrossline + kBoxSize; ++j) {
            const std::uint64_t index =
                (static_cast<std::uint64_t>(k) * kCrosslines + static_cast<std::uint64_t>(j)) *
                    kSamples +
                kBoxSample;
            ASSERT_GT(index, std::uint64_t{1} << 31);
            const auto bytes = static_cast<ssize_t>(row.size() * sizeof(float));
            ASSERT_EQ(::pwrite(fd, row.data(), row.size() * sizeof(float),
                               static_cast<off_t>(index * sizeof(float))),
                      bytes);
        }
    }
    ASSERT_EQ(::close(fd), 0);
}

TEST(RayCaster, VolumesPastTwoToTheThirtyOneSamples) {
    test::TempDir dir;
    const std::string path = (dir / "big.f32").string();
    writeSparseVolume(path);
    if (HasFatalFailure()) {
        return;
    }
    const volume::Dims dims{kSamples, kCrosslines, kInlines};
    ASSERT_GT(dims.count(), std::uint64_t{1} << 31);
    const auto big = volume::Volume::mapFile(path, 0, dims);

    // The same box in a small volume of its own, placed where it lies in the big one.
    const volume::Dims smallDims{96, 96, 6};
    const Vec3 smallOrigin{kBoxSample - 24.0, kBoxCrossline - 24.0, kBoxInline - 1.0};
    std::vector<float> samples(smallDims.count(), 0.0f);
    for (std::int64_t k = 1; k < 1 + kBoxThickness; ++k) {
        for (std::int64_t j = 24; j < 24 + kBoxSize; ++j) {
            for (std::int64_t i = 24; i < 24 + kBoxSize; ++i) {
                samples[static_cast<std::size_t>((k * 96 + j) * 96 + i)] = 1.0f;
            }
        }
    }
    const auto small = volume::Volume::fromSamples(smallDims, std::move(samples));

    TransferFunction transfer;
    transfer.color.addPoint(0.0, 1.0, 0.5, 0.2);
    transfer.opacity.addPoint(0.0, 0.0);
    transfer.opacity.addPoint(1.0, 0.6);
    // Looking down the inline axis at the box, a little oblique.
    Camera camera;
    camera.focalPoint = {kBoxSample + 24.0, kBoxCrossline + 24.0, kBoxInline + 2.0};
    camera.position = camera.focalPoint + Vec3{40.0, 30.0, -400.0};
    camera.viewUp = {0.0, 1.0, 0.0};
    camera.parallel = true;
    camera.parallelScale = 40.0;

    RenderOptions options;
    options.quantization = Quantization::Bits8;
    RayCaster bigCaster(big, {});
    // The volume itself, whatever this machine's memory (a small one's default budget would
    // take level 1, under 2^31 samples).
    bigCaster.setMemoryBudget(std::numeric_limits<std::uint64_t>::max());
    RayCaster smallCaster(small, {smallOrigin, {1.0, 1.0, 1.0}});
    RenderReport report;
    const Image image = bigCaster.render(camera, transfer, 40, 40, options, nullptr, &report);
    const Image expected = smallCaster.render(camera, transfer, 40, 40, options);
    EXPECT_GT(report.blocksLeapt, 0u);
    EXPECT_EQ(report.level, 0);
    // The box shows, where it should: the centre is covered, the corners are not.
    EXPECT_GT(image.pixel(20, 20)[3], 0.5f);
    EXPECT_EQ(image.pixel(1, 1)[3], 0.0f);
    EXPECT_EQ(image.pixel(38, 38)[3], 0.0f);
    // And as in the small volume: the rays enter the two boxes at other depths, so the sample
    // positions differ by a fraction of a step; nothing else may differ.
    const ImageError error = compareImages(image, expected);
    EXPECT_LT(error.rmse, 1.5);
    EXPECT_LT(error.maxDifference, 16.0);
}

}  // namespace
}  // namespace seisview::render
