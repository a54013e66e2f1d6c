// The quantised copy kept in a volume's derived cache (a work area's cache folder): read back
// whole and the same, refused when stale, broken or damaged (and then made and written again),
// and never in the way of a render.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "CacheFile.h"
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
    const std::size_t blocks = 4 * 3 * 3;  // ceil(29/8) x ceil(23/8) x ceil(19/8)
    // Lows and highs, then the flags, then the checksum (made right again below).
    const std::size_t ranges = bytes.size() - 8 - 9 * blocks;
    for (std::size_t b = 0; b < 2 * blocks; ++b) {
        const auto code = static_cast<float>(transparentCode);
        std::memcpy(bytes.data() + ranges + 4 * b, &code, 4);
    }
    const std::uint64_t sum = detail::checksumOf(bytes.data(), bytes.size() - 8);
    std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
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

// How a cache file is damaged on disk after it was written whole: in place (a bit flip, the
// file keeping its size and inode), cut short or extended.
enum class Damage { PayloadByte, HeaderByte, CutShort, Extended };
constexpr Damage kDamages[] = {Damage::PayloadByte, Damage::HeaderByte, Damage::CutShort,
                               Damage::Extended};

const char* nameOf(Damage d) {
    switch (d) {
        case Damage::PayloadByte:
            return "a byte in the middle of the payload";
        case Damage::HeaderByte:
            return "a byte of the header";
        case Damage::CutShort:
            return "cut short by a byte";
        case Damage::Extended:
            return "one byte longer";
    }
    return "";
}

std::string readBytes(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Rewritten where it is (truncated, then written: the same inode).
void writeBytes(const std::filesystem::path& file, const std::string& bytes) {
    std::ofstream(file, std::ios::binary | std::ios::trunc)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// `headerByte`: one that nothing but the checksum checks. The payload lies between
// `headerSize` and the 8-byte checksum at the end.
void damage(const std::filesystem::path& file, Damage d, std::size_t headerByte,
            std::size_t headerSize) {
    std::string bytes = readBytes(file);
    ASSERT_GT(bytes.size(), headerSize + 8);
    switch (d) {
        case Damage::PayloadByte:
            bytes[headerSize + (bytes.size() - 8 - headerSize) / 2] ^= 0x10;
            break;
        case Damage::HeaderByte:
            bytes[headerByte] ^= 0x01;
            break;
        case Damage::CutShort:
            bytes.pop_back();
            break;
        case Damage::Extended:
            bytes.push_back('\0');
            break;
    }
    writeBytes(file, bytes);
}

// A file rewritten through a temporary file renamed into place gets another inode (the
// temporary is made while the old file still exists): how a test tells a cache was rewritten.
ino_t inodeOf(const std::filesystem::path& file) {
    struct stat st {};
    EXPECT_EQ(stat(file.c_str(), &st), 0) << file;
    return st.st_ino;
}

// Of the quantised copy's header (docs/formats.md): the fixed fields, then the key.
constexpr std::size_t kCodesHeader = 72;
constexpr std::size_t kNonFiniteCountByte = 52;
// Of the grid's: the fixed fields, then the key; the mapping's offset at byte 40.
constexpr std::size_t kGridHeader = 68;
constexpr std::size_t kGridOffsetByte = 40;

TEST(CacheChecksum, PiecesOfAnySizeSumAsTheWhole) {
    std::string bytes(1000, '\0');
    for (std::size_t i = 0; i < bytes.size(); ++i) {
        bytes[i] = static_cast<char>(i * 37 + i / 7);
    }
    const std::uint64_t whole = detail::checksumOf(bytes.data(), bytes.size());
    for (std::size_t piece : {1, 3, 8, 31, 32, 33, 100, 999}) {
        detail::Checksum sum;
        for (std::size_t done = 0; done < bytes.size(); done += piece) {
            sum.add(bytes.data() + done, std::min(piece, bytes.size() - done));
        }
        EXPECT_EQ(sum.value(), whole) << piece;
    }
    // Every single bit flipped, and every length, gives another sum.
    for (std::size_t bit = 0; bit < 8 * bytes.size(); bit += 7) {
        std::string flipped = bytes;
        flipped[bit / 8] = static_cast<char>(flipped[bit / 8] ^ (1 << (bit % 8)));
        EXPECT_NE(detail::checksumOf(flipped.data(), flipped.size()), whole) << bit;
    }
    for (std::size_t size = 0; size < bytes.size(); ++size) {
        EXPECT_NE(detail::checksumOf(bytes.data(), size), whole) << size;
    }
    const std::string zeros(64, '\0');
    EXPECT_NE(detail::checksumOf(zeros.data(), 63), detail::checksumOf(zeros.data(), 64));
}

TEST(QuantizedCache, ADamagedCopyIsNotRead) {
    TempDir dir;
    const volume::Dims dims{12, 7, 5};
    const QuantizedVolume made(sampleVolume(dims), 16);
    const std::string file = (dir / "q.bin").string();
    made.writeCache(file, "k");
    const std::string good = readBytes(file);
    for (const Damage d : kDamages) {
        writeBytes(file, good);
        ASSERT_NE(QuantizedVolume::readCache(file, "k", dims, 16), nullptr);
        damage(file, d, kNonFiniteCountByte, kCodesHeader + 1);
        EXPECT_EQ(QuantizedVolume::readCache(file, "k", dims, 16), nullptr) << nameOf(d);
    }
    // A cache of the format before checksums (SVQCODE1, no sum) is not read either.
    std::string old = good.substr(0, good.size() - 8);
    old[7] = '1';
    writeBytes(file, old);
    EXPECT_EQ(QuantizedVolume::readCache(file, "k", dims, 16), nullptr);
}

TEST(QuantizedCache, ADamagedCopyIsMadeAgainAndRewrittenWhole) {
    const volume::Dims dims{30, 24, 20};
    const volume::Volume plain = sampleVolume(dims);
    for (const int bits : {8, 16}) {
        const QuantizedVolume fresh(plain, bits);
        for (const Damage d : kDamages) {
            SCOPED_TRACE(std::to_string(bits) + " bits, " + nameOf(d));
            TempDir dir;
            const volume::Volume cached =
                plain.withDerivedCache({(dir / "cache").string(), "survey"});
            const auto file = dir / "cache" / ("quantized-" + std::to_string(bits) + ".bin");
            {
                RayCaster first(cached, {});
                (void)first.quantized(bits);
                first.finishCacheWrites();
            }
            const std::string good = readBytes(file);
            damage(file, d, kNonFiniteCountByte, kCodesHeader + std::string("survey").size());
            const ino_t damaged = inodeOf(file);

            RayCaster second(cached, {});
            std::vector<double> heard;
            const QuantizedVolume& copy = second.quantized(bits, [&heard](double f) {
                heard.push_back(f);
                return true;
            });
            // The copy made after a check that failed at its end goes on from there.
            EXPECT_TRUE(std::is_sorted(heard.begin(), heard.end())) << "the bar never moves back";
            ASSERT_FALSE(heard.empty());
            EXPECT_NEAR(heard.back(), 1.0, 1e-9);
            // And it moves while the copy is made, after the check's share of the step.
            EXPECT_TRUE(std::any_of(heard.begin(), heard.end(),
                                    [](double f) { return f > 0.3 && f < 1.0; }));
            EXPECT_FALSE(copy.fromCache());
            EXPECT_TRUE(sameCodes(copy, fresh));
            EXPECT_EQ(copy.mapping().offset, fresh.mapping().offset);
            EXPECT_EQ(copy.mapping().scale, fresh.mapping().scale);
            EXPECT_EQ(copy.nonFiniteCount(), fresh.nonFiniteCount());
            second.finishCacheWrites();
            EXPECT_EQ(second.cacheProblem(), "");
            EXPECT_NE(inodeOf(file), damaged);  // replaced, not patched
            EXPECT_EQ(readBytes(file), good);

            RayCaster third(cached, {});
            EXPECT_TRUE(third.quantized(bits).fromCache());
        }
    }
}

TEST(QuantizedCache, ADamagedMinMaxGridIsMadeAgainAndRewrittenWhole) {
    const volume::Dims dims{30, 24, 20};
    const volume::Volume plain = sampleVolume(dims);
    const Camera camera = cameraFor(dims);
    const TransferFunction transfer = visibleTransfer();
    for (const Quantization q : {Quantization::Bits16, Quantization::Float}) {
        RenderOptions options;
        options.blockSize = 8;
        options.quantization = q;
        const Image fresh = RayCaster(plain, {}).render(camera, transfer, 40, 40, options);
        for (const Damage d : kDamages) {
            SCOPED_TRACE(std::string(quantizationName(q)) + ", " + nameOf(d));
            TempDir dir;
            const volume::Volume cached =
                plain.withDerivedCache({(dir / "cache").string(), "survey"});
            const auto file =
                dir / "cache" / ("grid-" + std::string(quantizationName(q)) + "-8.bin");
            {
                RayCaster first(cached, {});
                first.prepare(q, 8);
                first.finishCacheWrites();
            }
            const std::string good = readBytes(file);
            damage(file, d, kGridOffsetByte, kGridHeader + std::string("survey").size());
            const ino_t damaged = inodeOf(file);

            // Not read: made again from the volume, the same image as without any cache.
            RayCaster second(cached, {});
            EXPECT_EQ(second.render(camera, transfer, 40, 40, options).rgba, fresh.rgba);
            second.finishCacheWrites();
            EXPECT_EQ(second.cacheProblem(), "");
            EXPECT_NE(inodeOf(file), damaged);
            EXPECT_EQ(readBytes(file), good);

            // Read back as it is now: not written again.
            const ino_t rewritten = inodeOf(file);
            RayCaster third(cached, {});
            EXPECT_EQ(third.render(camera, transfer, 40, 40, options).rgba, fresh.rgba);
            third.finishCacheWrites();
            EXPECT_EQ(inodeOf(file), rewritten);
        }
    }
}

}  // namespace
}  // namespace seisview::render
