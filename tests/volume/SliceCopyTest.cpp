// The slice copy: exact slices (bit for bit, NaN and infinities included, odd and one-thick
// shapes), stale and damaged copies refused and rebuilt, a cancel that leaves nothing, and the
// disk bytes a cold slice reads (block input, and pages brought into the page cache).

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "TestSupport.h"
#include "seisview/volume/Section.h"
#include "seisview/volume/SliceCopy.h"
#include "seisview/volume/Volume.h"
#include "seisview/workarea/CacheChecksum.h"

namespace seisview::volume {
namespace {

namespace fs = std::filesystem;

// Random bits, with NaNs (two payloads), infinities, -0, denormals and the extremes among them.
std::vector<float> awkwardSamples(std::uint64_t count, std::uint32_t seed) {
    std::mt19937 random(seed);
    std::vector<float> samples(count);
    const float special[] = {std::numeric_limits<float>::quiet_NaN(),
                             -std::numeric_limits<float>::quiet_NaN(),
                             std::numeric_limits<float>::infinity(),
                             -std::numeric_limits<float>::infinity(),
                             -0.0f,
                             std::numeric_limits<float>::denorm_min(),
                             std::numeric_limits<float>::max(),
                             -std::numeric_limits<float>::max()};
    for (std::uint64_t i = 0; i < count; ++i) {
        const std::uint32_t r = random();
        if (r % 7 == 0) {
            samples[i] = special[(r >> 8) % 8];
        } else {
            samples[i] = static_cast<float>(static_cast<std::int32_t>(r)) * 1e-6f;
        }
    }
    return samples;
}

// A volume file of raw floats after a header of 64 bytes, mapped, with a derived cache.
Volume mappedVolume(const fs::path& dir, const Dims& dims, const std::vector<float>& samples,
                    const std::string& key = "key 1") {
    const fs::path file = dir / "volume.raw";
    if (!fs::exists(file)) {
        std::ofstream out(file, std::ios::binary);
        const std::string header(64, 'h');
        out.write(header.data(), 64);
        out.write(reinterpret_cast<const char*>(samples.data()),
                  static_cast<std::streamsize>(samples.size() * sizeof(float)));
    }
    return Volume::mapFile(file.string(), 64, dims)
        .withDerivedCache({(dir / "cache").string(), key});
}

std::string cacheFile(const Volume& volume) {
    return (fs::path(volume.derivedCache()->folder) / kSliceCopyName).string();
}

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

class SliceCopyShapes : public testing::TestWithParam<Dims> {};

TEST_P(SliceCopyShapes, SlicesAndSectionsAreTheMappedOnesBitForBit) {
    const test::TempDir dir;
    const Dims dims = GetParam();
    const Volume plain = mappedVolume(dir.path(), dims, awkwardSamples(dims.count(), 17));
    const SliceCopyStatus made = prepareSliceCopy(plain);
    EXPECT_TRUE(made.built);
    EXPECT_EQ(made.reason, "missing");
    const Volume copied = withCurrentSliceCopy(plain);
    ASSERT_TRUE(copied.hasSliceCopy());
    ASSERT_FALSE(plain.hasSliceCopy());
    std::vector<float> fromCopy(static_cast<std::size_t>(dims.inlines * dims.samples));
    for (std::int64_t j = 0; j < dims.crosslines; ++j) {
        // The copy itself, whichever of the two the volume picks for a crossline.
        ASSERT_TRUE(copied.sliceCopy()->crosslineSlice(j, fromCopy.data()));
        EXPECT_TRUE(sameBits(fromCopy, plain.crosslineSlice(j))) << "crossline " << j;
        EXPECT_TRUE(sameBits(copied.crosslineSlice(j), plain.crosslineSlice(j)));
    }
    for (std::int64_t t = 0; t < dims.samples; ++t) {
        EXPECT_TRUE(sameBits(copied.timeSlice(t), plain.timeSlice(t))) << "sample " << t;
    }
    // The window's axis slices (and planes on them), sampled through the copy.
    const IndexMetric metric{4.0, 12.5, 12.5};
    for (int fixed = 0; fixed < 3; ++fixed) {
        const int across = fixed == 2 ? 1 : 2;
        const int down = fixed == 0 ? 1 : 0;
        const std::int64_t n[3] = {dims.samples, dims.crosslines, dims.inlines};
        for (const std::int64_t index : {std::int64_t{0}, n[fixed] / 2, n[fixed] - 1}) {
            for (const bool reversed : {false, true}) {
                const Section section =
                    axisSection(dims, metric, fixed, index, across, down, reversed);
                EXPECT_TRUE(sameBits(sampleSection(copied, section), sampleSection(plain, section)))
                    << "axis " << fixed << " index " << index;
            }
        }
    }
    EXPECT_FALSE(copied.sliceCopy()->damaged());
    // Made once: current and whole now.
    const SliceCopyStatus again = prepareSliceCopy(plain);
    EXPECT_FALSE(again.built);
    EXPECT_EQ(again.reason, "");
}

INSTANTIATE_TEST_SUITE_P(OddAndThin, SliceCopyShapes,
                         testing::Values(Dims{37, 23, 19}, Dims{1, 5, 7}, Dims{9, 1, 4},
                                         Dims{6, 3, 1}, Dims{1, 1, 1}, Dims{1030, 3, 2}));

TEST(SliceCopy, AStaleCopyIsNotOpenedAndIsRebuilt) {
    const test::TempDir dir;
    const Dims dims{11, 7, 5};
    const auto samples = awkwardSamples(dims.count(), 3);
    const Volume first = mappedVolume(dir.path(), dims, samples, "key 1");
    prepareSliceCopy(first);
    ASSERT_NE(SliceCopy::open(cacheFile(first), "key 1", dims), nullptr);
    EXPECT_EQ(SliceCopy::open(cacheFile(first), "key 2", dims), nullptr);
    EXPECT_EQ(SliceCopy::open(cacheFile(first), "key 1", Dims{11, 5, 7}), nullptr);
    const Volume changed = mappedVolume(dir.path(), dims, samples, "key 2");
    EXPECT_FALSE(withCurrentSliceCopy(changed).hasSliceCopy());
    const SliceCopyStatus status = prepareSliceCopy(changed);
    EXPECT_TRUE(status.built);
    EXPECT_EQ(status.reason, "stale");
    EXPECT_TRUE(withCurrentSliceCopy(changed).hasSliceCopy());

    // Cut short: not a copy of this volume either.
    fs::resize_file(cacheFile(changed), fs::file_size(cacheFile(changed)) - 4);
    EXPECT_FALSE(withCurrentSliceCopy(changed).hasSliceCopy());
    EXPECT_EQ(prepareSliceCopy(changed).reason, "stale");
    // A header damaged (here: in its zero padding, which the header's checksum covers).
    {
        std::fstream f(cacheFile(changed), std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(1000);
        f.put('x');
    }
    EXPECT_FALSE(withCurrentSliceCopy(changed).hasSliceCopy());
    EXPECT_EQ(prepareSliceCopy(changed).reason, "stale");
    EXPECT_TRUE(withCurrentSliceCopy(changed).hasSliceCopy());
}

TEST(SliceCopy, ADamagedRunIsNeverServedAndTheCopyIsRebuilt) {
    const test::TempDir dir;
    const Dims dims{13, 9, 6};
    const Volume plain = mappedVolume(dir.path(), dims, awkwardSamples(dims.count(), 5));
    prepareSliceCopy(plain);
    const Volume copied = withCurrentSliceCopy(plain);
    ASSERT_TRUE(copied.hasSliceCopy());
    // One bit of one float of the run of sample 4, crossline 2 (the header is 4096 bytes).
    const std::uint64_t runBytes = copied.sliceCopy()->runBytes();
    {
        std::fstream f(cacheFile(plain), std::ios::in | std::ios::out | std::ios::binary);
        const auto at = static_cast<std::streamoff>(4096 + (4 * 9 + 2) * runBytes + 8);
        f.seekg(at);
        const char c = static_cast<char>(f.get());
        f.seekp(at);
        f.put(static_cast<char>(c ^ 0x10));
    }
    // Other slices are served; the damaged one falls back to the volume, with its true values.
    std::vector<float> slice(static_cast<std::size_t>(dims.inlines * dims.crosslines));
    EXPECT_TRUE(copied.sliceCopy()->timeSlice(3, slice.data()));
    EXPECT_TRUE(sameBits(copied.timeSlice(4), plain.timeSlice(4)));
    EXPECT_TRUE(copied.sliceCopy()->damaged());
    EXPECT_FALSE(copied.hasSliceCopy());
    EXPECT_TRUE(sameBits(copied.crosslineSlice(2), plain.crosslineSlice(2)));

    // A fresh open cannot see the damage from the header; verify can, and prepare rebuilds.
    const auto reopened = SliceCopy::open(cacheFile(plain), "key 1", dims);
    ASSERT_NE(reopened, nullptr);
    EXPECT_FALSE(reopened->verify());
    const SliceCopyStatus status = prepareSliceCopy(plain);
    EXPECT_TRUE(status.built);
    EXPECT_EQ(status.reason, "damaged");
    const Volume rebuilt = withCurrentSliceCopy(plain);
    ASSERT_TRUE(rebuilt.hasSliceCopy());
    EXPECT_TRUE(rebuilt.sliceCopy()->verify());
    EXPECT_TRUE(sameBits(rebuilt.timeSlice(4), plain.timeSlice(4)));
    EXPECT_TRUE(rebuilt.hasSliceCopy());
}

TEST(SliceCopy, ACancelLeavesNothing) {
    const test::TempDir dir;
    const Dims dims{40, 30, 50};
    const Volume plain = mappedVolume(dir.path(), dims, awkwardSamples(dims.count(), 9));
    int calls = 0;
    EXPECT_THROW(prepareSliceCopy(plain, [&](double) { return ++calls < 2; }), SliceCopyCancelled);
    EXPECT_GE(calls, 2);
    EXPECT_TRUE(test::namesIn(dir / "cache").empty());
    // A volume without a derived cache has nowhere to keep one.
    EXPECT_THROW(prepareSliceCopy(Volume::fromSamples({1, 1, 1}, {1.0f})), VolumeError);
}

TEST(SliceCopy, TheChecksumIsTheCachesOne) {
    // Caches written before must still verify: the values are pinned (computed once).
    std::vector<unsigned char> bytes(1000);
    for (std::size_t i = 0; i < bytes.size(); ++i) {
        bytes[i] = static_cast<unsigned char>(i * 131 + 7);
    }
    const std::pair<std::size_t, std::uint64_t> expected[] = {
        {0, 0xb3af940ee525b99cull},   {1, 0xcd208c3a4567c122ull},  {7, 0x70d805d8e27f33bfull},
        {31, 0x795fdd3c2633a7e5ull},  {32, 0x07f9ef8e7c929a8eull}, {33, 0x82ebf55af0efd97eull},
        {1000, 0x5bea83968b0803c1ull}};
    for (const auto& [size, value] : expected) {
        workarea::CacheChecksum sum;
        sum.add(bytes.data(), size / 3);
        sum.add(bytes.data() + size / 3, size - size / 3);
        EXPECT_EQ(sum.value(), value) << size << " bytes";
    }
}

// ---------------------------------------------------------------------------------------------
// What a cold slice reads from disk.

const std::uint64_t kPage = static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));

// Written back and dropped from the page cache (this file only).
void dropFromPageCache(const std::string& file) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    ASSERT_GE(fd, 0) << file;
    ::fsync(fd);
    EXPECT_EQ(::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED), 0);
    ::close(fd);
}

// Pages of the file in the page cache, by mincore over a map of its own.
std::uint64_t cachedPages(const std::string& file) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    const auto size = static_cast<std::size_t>(fs::file_size(file));
    void* map = ::mmap(nullptr, size, PROT_READ, MAP_SHARED, fd, 0);
    ::close(fd);
    if (map == MAP_FAILED) {
        ADD_FAILURE() << "cannot map " << file;
        return 0;
    }
    std::vector<unsigned char> resident((size + kPage - 1) / kPage);
    ::mincore(map, size, resident.data());
    ::munmap(map, size);
    std::uint64_t pages = 0;
    for (const unsigned char r : resident) {
        pages += r & 1u;
    }
    return pages;
}

std::uint64_t blockInputBytes() {
    rusage usage{};
    ::getrusage(RUSAGE_SELF, &usage);
    return static_cast<std::uint64_t>(usage.ru_inblock) * 512;
}

struct ColdRead {
    std::uint64_t sliceBytes = 0;
    std::uint64_t blockInput = 0;    // ru_inblock, in bytes
    std::uint64_t pagesBrought = 0;  // into the page cache, in bytes
};

class ColdSlices : public testing::Test {
  protected:
    // About 34 MB: far more than any slice, and a time slice of the volume itself touches it all.
    const Dims dims_{256, 255, 129};
    test::TempDir dir_;
    std::string volumeFile_;
    std::string copyFile_;

    void SetUp() override {
        const Volume plain = mappedVolume(dir_.path(), dims_, awkwardSamples(dims_.count(), 23));
        prepareSliceCopy(plain);
        volumeFile_ = plain.mappedPath();
        copyFile_ = cacheFile(plain);
    }

    // One slice of a freshly opened volume (with or without its copy), its files cold.
    ColdRead read(char axis, bool withCopy) {
        dropFromPageCache(volumeFile_);
        dropFromPageCache(copyFile_);
        Volume volume = mappedVolume(dir_.path(), dims_, {});
        if (withCopy) {
            volume = withCurrentSliceCopy(volume);
            EXPECT_TRUE(volume.hasSliceCopy());
        }
        const std::uint64_t cachedBefore = cachedPages(volumeFile_) + cachedPages(copyFile_);
        const std::uint64_t inputBefore = blockInputBytes();
        ColdRead r;
        double sum = 0.0;  // every value read
        if (axis == 'i') {
            const float* slice = volume.inlineSlice(dims_.inlines / 2);
            r.sliceBytes = static_cast<std::uint64_t>(dims_.crosslines * dims_.samples) * 4;
            for (std::int64_t i = 0; i < dims_.crosslines * dims_.samples; ++i) {
                sum += std::isfinite(slice[i]) ? slice[i] : 0.0;
            }
        } else {
            const std::vector<float> slice = axis == 'x'
                                                 ? volume.crosslineSlice(dims_.crosslines / 2)
                                                 : volume.timeSlice(dims_.samples / 2);
            r.sliceBytes = slice.size() * 4;
            for (const float v : slice) {
                sum += std::isfinite(v) ? v : 0.0;
            }
        }
        r.blockInput = blockInputBytes() - inputBefore;
        const std::uint64_t cachedAfter = cachedPages(volumeFile_) + cachedPages(copyFile_);
        r.pagesBrought = (cachedAfter - std::min(cachedAfter, cachedBefore)) * kPage;
        EXPECT_TRUE(std::isfinite(sum));
        return r;
    }
};

TEST_F(ColdSlices, PagesBroughtInAreAtMost16TimesTheSlice) {
    for (const char axis : {'i', 'x', 't'}) {
        const ColdRead r = read(axis, true);
        EXPECT_GT(r.pagesBrought, 0u) << axis << ": the files were not dropped from the cache";
        EXPECT_LE(r.pagesBrought, 16 * r.sliceBytes) << axis;
    }
    // The measure can tell: a time slice of the volume itself touches every page of it.
    const ColdRead mapped = read('t', false);
    EXPECT_GT(mapped.pagesBrought, 16 * mapped.sliceBytes);
}

TEST_F(ColdSlices, BlockInputIsAtMost16TimesTheSlice) {
    const ColdRead probe = read('t', false);
    if (probe.blockInput == 0) {
        GTEST_SKIP() << "this filesystem counts no block input (ru_inblock stays 0 reading "
                     << probe.pagesBrought << " bytes from disk); the page-cache test stands";
    }
    EXPECT_GT(probe.blockInput, 16 * probe.sliceBytes);
    for (const char axis : {'i', 'x', 't'}) {
        const ColdRead r = read(axis, true);
        std::printf("cold %c slice: %llu bytes, block input %llu, pages brought in %llu\n", axis,
                    static_cast<unsigned long long>(r.sliceBytes),
                    static_cast<unsigned long long>(r.blockInput),
                    static_cast<unsigned long long>(r.pagesBrought));
        EXPECT_GT(r.blockInput, 0u) << axis;
        EXPECT_LE(r.blockInput, 16 * r.sliceBytes) << axis;
    }
}

// The build reads the volume once, whatever its block size: the volume's pages are dropped from
// the page cache after each block, and those brought in again are counted. A pass over all of
// it per block (or reading ahead past each inline's part of a block) reads it several times.
TEST_F(ColdSlices, TheBuildReadsTheVolumeOnceInBlocks) {
    const Volume plain = mappedVolume(dir_.path(), dims_, {});
    std::vector<char> whole(fs::file_size(copyFile_));
    std::ifstream(copyFile_, std::ios::binary)
        .read(whole.data(), static_cast<std::streamsize>(whole.size()));
    const std::uint64_t runBytes = 4 * static_cast<std::uint64_t>(dims_.inlines) + 8;
    const std::uint64_t blockBytes = std::uint64_t{4} << 20;  // 31 crosslines: 9 blocks
    const std::uint64_t perBlock =
        blockBytes / (static_cast<std::uint64_t>(dims_.samples) * runBytes);
    const auto blocks = static_cast<double>(
        (static_cast<std::uint64_t>(dims_.crosslines) + perBlock - 1) / perBlock);
    ASSERT_GT(blocks, 4.0);
    dropFromPageCache(volumeFile_);
    if (cachedPages(volumeFile_) != 0) {
        GTEST_SKIP() << "this filesystem keeps its pages (tmpfs?): nothing to count";
    }
    const std::string rebuilt = (dir_ / "rebuilt.bin").string();
    std::uint64_t pages = 0;
    int drops = 0;
    double last = 0.0;
    SliceCopy::build(
        plain, rebuilt, "key 1",
        [&](double f) {
            EXPECT_GE(f, last);
            EXPECT_LE(f, 1.0);
            last = f;
            if (std::abs(f * blocks - std::round(f * blocks)) < 1e-9) {  // a block's end
                pages += cachedPages(volumeFile_);
                dropFromPageCache(volumeFile_);
                ++drops;
            }
            return true;
        },
        blockBytes);
    EXPECT_EQ(last, 1.0);
    EXPECT_EQ(drops, static_cast<int>(blocks));
    const std::uint64_t volumePages = (fs::file_size(volumeFile_) + kPage - 1) / kPage;
    // Each inline's part of a block may share a page with the next block's.
    EXPECT_GE(pages, volumePages * 9 / 10);
    EXPECT_LE(pages, volumePages * 6 / 5) << volumePages << " pages in the volume";
    // The same file, bit for bit, at any block size: whole crosslines, and parts of one.
    for (const std::uint64_t bytes : {blockBytes, std::uint64_t{64} << 10}) {
        fs::remove(rebuilt);
        SliceCopy::build(plain, rebuilt, "key 1", {}, bytes);
        std::vector<char> again(fs::file_size(rebuilt));
        ASSERT_EQ(again.size(), whole.size()) << bytes;
        std::ifstream(rebuilt, std::ios::binary)
            .read(again.data(), static_cast<std::streamsize>(again.size()));
        EXPECT_TRUE(again == whole) << bytes << " bytes a block";
    }
}

}  // namespace
}  // namespace seisview::volume
