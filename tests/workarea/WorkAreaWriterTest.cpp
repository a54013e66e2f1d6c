#include "seisview/workarea/WorkAreaWriter.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <numeric>
#include <thread>

#include "TestSupport.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/WorkAreaError.h"

namespace seisview::workarea {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

using test::namesIn;

std::string text(const fs::path& path) {
    const auto bytes = test::readFile(path);
    return std::string(bytes.begin(), bytes.end());
}

// The float32 sample `index` of a volume file written with `layout`.
float sampleAt(const std::vector<std::uint8_t>& file, const VtiLayout& layout,
               std::uint64_t index) {
    float value = 0.0f;
    std::memcpy(&value, file.data() + layout.dataOffset + index * sizeof(float), sizeof value);
    return value;
}

void expectRefused(const std::function<void()>& make, const std::string& mentions,
                   const std::string& names) {
    try {
        make();
        ADD_FAILURE() << "not refused";
    } catch (const WorkAreaError& e) {
        EXPECT_NE(std::string(e.what()).find(mentions), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
    }
}

TEST(WorkAreaWriter, CommitMakesTheFolderAppearWholeWithItsFiles) {
    TempDir dir;
    const VtiLayout layout = vtiLayout({4, 3, 2}, {0, 0, 0}, {1, 1, 1}, "estimate");
    WorkAreaWriter writer((dir / "wa").string(), false, 0);
    EXPECT_EQ(writer.targetPath(), (dir / "wa").string());
    EXPECT_FALSE(writer.replacing());
    WorkAreaWriter::VolumeFile& volume = writer.addVolume(kVolumeName, layout);
    std::vector<float> samples(24);
    std::iota(samples.begin(), samples.end(), 1.0f);
    volume.write(0, samples.data(), samples.size());
    writer.addFile(kManifestName, "{}\n");
    EXPECT_FALSE(fs::exists(dir / "wa")) << "visible before commit";
    EXPECT_EQ(fs::path(writer.temporaryPath()).parent_path(), dir.path());
    EXPECT_EQ(fs::path(writer.temporaryPath()).filename().string(),
              ".wa.seisview-partial-" + std::to_string(::getpid()));

    EXPECT_TRUE(writer.commit().empty());
    EXPECT_EQ(namesIn(dir.path()), std::vector<std::string>{"wa"});
    EXPECT_EQ(namesIn(dir / "wa"), (std::vector<std::string>{kVolumeName, kManifestName}));
    EXPECT_EQ(text(dir / "wa" / kManifestName), "{}\n");
    const auto file = test::readFile(dir / "wa" / kVolumeName);
    ASSERT_EQ(file.size(), layout.fileSize());
    EXPECT_EQ(std::string(file.begin(), file.begin() + layout.header.size()), layout.header);
    EXPECT_EQ(std::string(file.end() - layout.trailer.size(), file.end()), layout.trailer);
    for (std::uint64_t i = 0; i < 24; ++i) {
        EXPECT_EQ(sampleAt(file, layout, i), static_cast<float>(i + 1));
    }
    EXPECT_THROW(writer.commit(), WorkAreaError);
}

TEST(WorkAreaWriter, UnwrittenSamplesAreZeroAndWritesOutsideTheVolumeAreRefused) {
    TempDir dir;
    const VtiLayout layout = vtiLayout({5, 2, 2}, {0, 0, 0}, {1, 1, 1}, "a");
    WorkAreaWriter writer((dir / "wa").string(), false, 0);
    WorkAreaWriter::VolumeFile& volume = writer.addVolume(kVolumeName, layout);
    const float value = 3.0f;
    volume.write(19, &value, 1);
    EXPECT_THROW(volume.write(20, &value, 1), WorkAreaError);
    EXPECT_THROW(volume.write(std::numeric_limits<std::uint64_t>::max(), &value, 2), WorkAreaError);
    EXPECT_THROW(writer.addFile("../escape", "x"), WorkAreaError);
    EXPECT_THROW(writer.addFile(kVolumeName, "x"), WorkAreaError) << "a file written twice";
    writer.commit();
    const auto file = test::readFile(dir / "wa" / kVolumeName);
    EXPECT_EQ(sampleAt(file, layout, 0), 0.0f);
    EXPECT_EQ(sampleAt(file, layout, 19), 3.0f);
    EXPECT_FALSE(fs::exists(dir / "escape"));
}

TEST(WorkAreaWriter, DestructionWithoutCommitLeavesNothing) {
    TempDir dir;
    {
        WorkAreaWriter writer((dir / "wa").string(), false, 0);
        WorkAreaWriter::VolumeFile& volume =
            writer.addVolume(kVolumeName, vtiLayout({8, 8, 8}, {0, 0, 0}, {1, 1, 1}, "a"));
        const std::vector<float> samples(512, 1.0f);
        volume.write(0, samples.data(), samples.size());
        writer.addFile(kManifestName, "{}");
        EXPECT_TRUE(fs::is_directory(writer.temporaryPath()));
    }
    EXPECT_TRUE(fs::is_empty(dir.path())) << "left " << namesIn(dir.path()).front();
}

TEST(WorkAreaWriter, AnExistingPathThatIsNotAWorkAreaIsRefused) {
    TempDir dir;
    fs::create_directory(dir / "photos");
    test::writeFile(dir / "photos" / "keep.jpg", {1, 2, 3});
    test::writeFile(dir / "notes.txt", {'x'});
    for (const bool overwrite : {false, true}) {
        for (const char* name : {"photos", "notes.txt"}) {
            const std::string target = (dir / name).string();
            expectRefused([&] { WorkAreaWriter writer(target, overwrite, 0); }, "not a work area",
                          target);
        }
    }
    EXPECT_EQ(test::readFile(dir / "photos" / "keep.jpg"), (std::vector<std::uint8_t>{1, 2, 3}));
    EXPECT_EQ(namesIn(dir.path()), (std::vector<std::string>{"notes.txt", "photos"}));
    expectRefused([&] { WorkAreaWriter writer((dir / "no" / "wa").string(), false, 0); },
                  "no such folder", (dir / "no").string());
    expectRefused([&] { WorkAreaWriter writer("/", false, 0); }, "not a name", "/");
}

TEST(WorkAreaWriter, ReplacingNeedsOverwriteAndSwapsTheWorkArea) {
    TempDir dir;
    const std::string target = (dir / "wa").string();
    {
        WorkAreaWriter writer(target, false, 0);
        writer.addFile(kManifestName, "old");
        writer.addFile("old-only.txt", "gone after the swap");
        writer.commit();
    }
    expectRefused([&] { WorkAreaWriter writer(target, false, 0); }, "--force", target);
    WorkAreaWriter writer(target + "/", true, 0);  // the folder itself, as a shell completes it
    EXPECT_TRUE(writer.replacing());
    writer.addFile(kManifestName, "new");
    EXPECT_EQ(text(dir / "wa" / kManifestName), "old") << "replaced before commit";
    EXPECT_TRUE(writer.commit().empty());
    EXPECT_EQ(namesIn(dir / "wa"), std::vector<std::string>{kManifestName});
    EXPECT_EQ(text(dir / "wa" / kManifestName), "new");
    EXPECT_EQ(namesIn(dir.path()), std::vector<std::string>{"wa"})
        << "the old work area or the temporary folder was left";
}

TEST(WorkAreaWriter, StaleTemporaryOfADeadWriterIsRemoved) {
    TempDir dir;
    const pid_t child = ::fork();
    if (child == 0) {
        ::_exit(0);
    }
    ::waitpid(child, nullptr, 0);  // its pid now names no process
    const fs::path stale = dir / (".wa.seisview-partial-" + std::to_string(child));
    fs::create_directory(stale);
    test::writeFile(stale / kVolumeName, {0, 0, 0});
    // Process 1 lives: its writer may still be at work.
    const fs::path live = dir / ".wa.seisview-partial-1";
    fs::create_directory(live);
    // Another target's temporary is not this writer's business.
    const fs::path other = dir / (".other.seisview-partial-" + std::to_string(child));
    fs::create_directory(other);
    WorkAreaWriter writer((dir / "wa").string(), false, 0);
    EXPECT_FALSE(fs::exists(stale));
    EXPECT_TRUE(fs::exists(live));
    EXPECT_TRUE(fs::exists(other));
}

TEST(WorkAreaWriter, WritesFromTwoThreadsLandAtTheirIndices) {
    TempDir dir;
    const VtiLayout layout = vtiLayout({1000, 10, 2}, {0, 0, 0}, {1, 1, 1}, "a");
    constexpr std::uint64_t kSamples = 20000;
    constexpr std::uint64_t kChunk = 100;
    WorkAreaWriter writer((dir / "wa").string(), false, 0);
    WorkAreaWriter::VolumeFile& volume = writer.addVolume(kVolumeName, layout);
    const auto work = [&](std::uint64_t parity) {
        std::vector<float> chunk(kChunk);
        for (std::uint64_t first = parity * kChunk; first < kSamples; first += 2 * kChunk) {
            std::iota(chunk.begin(), chunk.end(), static_cast<float>(first));
            volume.write(first, chunk.data(), chunk.size());
        }
    };
    std::thread even(work, 0);
    std::thread odd(work, 1);
    even.join();
    odd.join();
    writer.commit();
    const auto file = test::readFile(dir / "wa" / kVolumeName);
    ASSERT_EQ(file.size(), layout.fileSize());
    for (std::uint64_t i = 0; i < kSamples; ++i) {
        ASSERT_EQ(sampleAt(file, layout, i), static_cast<float>(i)) << "sample " << i;
    }
}

TEST(WorkAreaWriter, NotEnoughSpaceIsRefusedAndLeavesNothing) {
    TempDir dir;
    expectRefused(
        [&] {
            WorkAreaWriter writer((dir / "wa").string(), false,
                                  std::numeric_limits<std::uint64_t>::max() / 2);
        },
        "not enough free space", dir.path().string());
    EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
}  // namespace seisview::workarea
