#include "seisview/volume/Volume.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <numeric>

#include "TestSupport.h"

namespace seisview::volume {
namespace {

Volume ramp(const Dims& dims) {
    std::vector<float> samples(dims.count());
    std::iota(samples.begin(), samples.end(), 0.0f);
    return Volume::fromSamples(dims, std::move(samples));
}

TEST(Volume, IndexingIsSamplesFastestThenCrosslinesThenInlines) {
    const Volume v = ramp({5, 4, 3});
    EXPECT_EQ(v.at(0, 0, 0), 0.0f);
    EXPECT_EQ(v.at(1, 0, 0), 1.0f);
    EXPECT_EQ(v.at(0, 1, 0), 5.0f);
    EXPECT_EQ(v.at(0, 0, 1), 20.0f);
    EXPECT_EQ(v.at(4, 3, 2), 59.0f);
    EXPECT_FALSE(v.isMapped());
}

TEST(Volume, SlicesHoldTheirSamples) {
    const Dims dims{6, 5, 4};
    const Volume v = ramp(dims);
    for (std::int64_t il = 0; il < dims.inlines; ++il) {
        const float* slice = v.inlineSlice(il);
        for (std::int64_t xl = 0; xl < dims.crosslines; ++xl) {
            for (std::int64_t s = 0; s < dims.samples; ++s) {
                EXPECT_EQ(slice[xl * dims.samples + s], v.at(s, xl, il));
            }
        }
    }
    for (std::int64_t xl = 0; xl < dims.crosslines; ++xl) {
        const auto slice = v.crosslineSlice(xl);
        ASSERT_EQ(slice.size(), 24u);
        for (std::int64_t il = 0; il < dims.inlines; ++il) {
            for (std::int64_t s = 0; s < dims.samples; ++s) {
                EXPECT_EQ(slice[il * dims.samples + s], v.at(s, xl, il));
            }
        }
    }
    for (std::int64_t s = 0; s < dims.samples; ++s) {
        const auto slice = v.timeSlice(s);
        ASSERT_EQ(slice.size(), 20u);
        for (std::int64_t il = 0; il < dims.inlines; ++il) {
            for (std::int64_t xl = 0; xl < dims.crosslines; ++xl) {
                EXPECT_EQ(slice[il * dims.crosslines + xl], v.at(s, xl, il));
            }
        }
    }
    EXPECT_THROW(v.inlineSlice(4), VolumeError);
    EXPECT_THROW(v.crosslineSlice(-1), VolumeError);
    EXPECT_THROW(v.timeSlice(6), VolumeError);
}

TEST(Volume, OneSampleThickVolumes) {
    for (const Dims& dims : {Dims{1, 1, 1}, Dims{1, 7, 3}, Dims{9, 1, 1}, Dims{4, 1, 6}}) {
        const Volume v = ramp(dims);
        EXPECT_EQ(v.timeSlice(dims.samples - 1).size(),
                  static_cast<std::size_t>(dims.crosslines * dims.inlines));
        EXPECT_EQ(v.at(dims.samples - 1, dims.crosslines - 1, dims.inlines - 1),
                  static_cast<float>(dims.count() - 1));
    }
}

TEST(Volume, WrongSizesAreRefused) {
    EXPECT_THROW(Volume::fromSamples({2, 2, 2}, std::vector<float>(7)), VolumeError);
    EXPECT_THROW(Volume::fromSamples({0, 2, 2}, {}), VolumeError);
    test::TempDir dir;
    test::writeFile(dir / "short.raw", std::vector<std::uint8_t>(100, 0));
    EXPECT_THROW(Volume::mapFile((dir / "short.raw").string(), 0, {5, 5, 5}), VolumeError);
    EXPECT_THROW(Volume::mapFile((dir / "missing.raw").string(), 0, {1, 1, 1}), VolumeError);
}

// More than 2^31 samples: the file is sparse (holes read as zero), so nothing of that size is
// allocated or written; the values placed past the 2^31st sample are found where they belong.
TEST(Volume, MoreThan2To31SamplesAreIndexedIn64Bits) {
    test::TempDir dir;
    const Dims dims{1024, 1024, 2049};  // 2^31 + 2^20 samples, 8 GiB
    ASSERT_GT(dims.count(), std::uint64_t{1} << 31);
    const std::uint64_t offset = 64;
    const auto path = (dir / "big.raw").string();
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, static_cast<off_t>(offset + dims.count() * 4)), 0);
    const auto put = [&](std::int64_t s, std::int64_t xl, std::int64_t il, float value) {
        const std::uint64_t index = (static_cast<std::uint64_t>(il) * 1024 + xl) * 1024 + s;
        ASSERT_EQ(::pwrite(fd, &value, 4, static_cast<off_t>(offset + index * 4)), 4);
    };
    put(1023, 1023, 2048, 42.0f);  // the last sample
    put(0, 0, 2048, 7.0f);         // past index 2^31
    put(5, 3, 2047, -1.5f);
    ::close(fd);
    const Volume v = Volume::mapFile(path, offset, dims);
    EXPECT_TRUE(v.isMapped());
    EXPECT_EQ(v.index(1023, 1023, 2048), dims.count() - 1);
    EXPECT_EQ(v.at(1023, 1023, 2048), 42.0f);
    EXPECT_EQ(v.at(0, 0, 2048), 7.0f);
    EXPECT_EQ(v.inlineSlice(2048)[0], 7.0f);
    EXPECT_EQ(v.inlineSlice(2047)[3 * 1024 + 5], -1.5f);
    const auto crossline = v.crosslineSlice(1023);
    EXPECT_EQ(crossline[2048 * 1024 + 1023], 42.0f);
}

}  // namespace
}  // namespace seisview::volume
