#include "seisview/volume/Volume.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <numeric>

#include "TestSupport.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkAreaError.h"
#include "seisview/workarea/WorkAreaWriter.h"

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

// A kriged work area of 4 x 3 x 2 nodes as the kriging writes one: the estimate at (x, y, z) is
// x + 10 y + 100 z, its variance beside it the negative of that.
constexpr std::int64_t kNx = 4, kNy = 3, kNz = 2;

float estimateAt(std::int64_t x, std::int64_t y, std::int64_t z) {
    return static_cast<float>(x + 10 * y + 100 * z);
}

void writeKrigedWorkArea(const std::string& folder) {
    const std::array<double, 3> first = {500.0, 1000.0, -50.0};
    const std::array<double, 3> step = {25.0, 25.0, 5.0};
    const workarea::VtiLayout estimateLayout =
        workarea::vtiLayout({kNx, kNy, kNz}, first, step, "estimate");
    const workarea::VtiLayout varianceLayout =
        workarea::vtiLayout({kNx, kNy, kNz}, first, step, "variance");
    std::vector<float> estimate;
    for (std::int64_t z = 0; z < kNz; ++z) {
        for (std::int64_t y = 0; y < kNy; ++y) {
            for (std::int64_t x = 0; x < kNx; ++x) {
                estimate.push_back(estimateAt(x, y, z));
            }
        }
    }
    std::vector<float> variance(estimate.size());
    std::transform(estimate.begin(), estimate.end(), variance.begin(), [](float v) { return -v; });

    workarea::WorkAreaWriter writer(folder, false, 0);
    writer.addVolume(workarea::kVolumeName, estimateLayout)
        .write(0, estimate.data(), estimate.size());
    writer.addVolume("variance.vti", varianceLayout).write(0, variance.data(), variance.size());
    workarea::Manifest m;
    m.kind = workarea::WorkAreaKind::Kriged;
    m.source.path = "/data/wells.csv";
    m.volume.array = "estimate";
    m.volume.offset = estimateLayout.dataOffset;
    m.volume.axes = {"x", "y", "z"};
    m.grid = {workarea::GridAxis{"x", first[0], step[0], kNx, "m"},
              workarea::GridAxis{"y", first[1], step[1], kNy, "m"},
              workarea::GridAxis{"z", first[2], step[2], kNz, "m"}};
    m.arrays = {{"variance", "variance.vti", varianceLayout.dataOffset, "kriging variance"}};
    m.krigingJson = R"({"method":"ordinary"})";
    writer.addFile(workarea::kManifestName, workarea::toJson(m));
    writer.commit();
}

TEST(WorkAreaVolume, AKrigedWorkAreaOpensWithItsArrays) {
    test::TempDir dir;
    const std::string folder = (dir / "kriged").string();
    writeKrigedWorkArea(folder);
    const OpenWorkArea area = openWorkArea(folder);
    EXPECT_EQ(area.manifest.kind, workarea::WorkAreaKind::Kriged);
    EXPECT_TRUE(area.volume.isMapped());
    EXPECT_EQ(area.volume.dims().samples, kNx);  // fastest first, whatever the field's name
    EXPECT_EQ(area.volume.dims().crosslines, kNy);
    EXPECT_EQ(area.volume.dims().inlines, kNz);
    ASSERT_EQ(area.arrays.size(), 1u);
    EXPECT_EQ(area.arrays[0].first, "variance");
    const Volume& variance = area.arrays[0].second;
    EXPECT_EQ(variance.dims().count(), area.volume.dims().count());
    for (std::int64_t z = 0; z < kNz; ++z) {
        for (std::int64_t y = 0; y < kNy; ++y) {
            for (std::int64_t x = 0; x < kNx; ++x) {
                EXPECT_EQ(area.volume.at(x, y, z), estimateAt(x, y, z))
                    << x << " " << y << " " << z;
                EXPECT_EQ(variance.at(x, y, z), -estimateAt(x, y, z));
            }
        }
    }
    EXPECT_EQ(area.traceMask, std::vector<std::uint8_t>(kNy * kNz, 1)) << "every node is there";
    EXPECT_FALSE(std::filesystem::exists(dir / "kriged" / workarea::kTraceMaskName));
}

TEST(WorkAreaVolume, ATruncatedArrayIsRefusedNamingItsFile) {
    test::TempDir dir;
    const std::string folder = (dir / "kriged").string();
    writeKrigedWorkArea(folder);
    const auto variance = dir / "kriged" / "variance.vti";
    const auto whole = test::readFile(variance);
    for (const std::size_t size : {whole.size() - 40, std::size_t{100}}) {
        SCOPED_TRACE(size);
        test::writeFile(variance, std::vector<std::uint8_t>(whole.begin(), whole.begin() + size));
        try {
            openWorkArea(folder);
            ADD_FAILURE() << "opened with a truncated variance";
        } catch (const workarea::WorkAreaError& e) {  // naming the work area and the file
            EXPECT_EQ(std::string(e.what()).rfind(folder + ": damaged: variance.vti: is ", 0), 0)
                << e.what();
        }
    }
    // Whole again, but its VTK byte count says fewer samples than the manifest.
    std::vector<std::uint8_t> lying = whole;
    const auto manifest = workarea::readManifest(folder);
    lying[manifest.arrays[0].offset - 8] -= 4;
    test::writeFile(variance, lying);
    try {
        openWorkArea(folder);
        ADD_FAILURE() << "opened with a variance whose byte count disagrees";
    } catch (const workarea::WorkAreaError& e) {
        EXPECT_NE(std::string(e.what()).find("variance.vti: its appended data says"),
                  std::string::npos)
            << e.what();
    }
    test::writeFile(variance, whole);
    EXPECT_NO_THROW(openWorkArea(folder));
}

}  // namespace
}  // namespace seisview::volume
