// A work area's volume file truncated by another program while seisview has it mapped: reads go
// on (zeros), the volume says it is damaged, and exports refuse to put their output in place.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "TestSupport.h"
#include "seisview/segy/Synthetic.h"
#include "seisview/volume/Extract.h"
#include "seisview/volume/Volume.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/Converter.h"

namespace seisview::volume {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

TEST(TruncatedVolume, SlicesOfACutFileReadZerosAndTheVolumeSaysWhichFile) {
    TempDir dir;
    const Dims dims{256, 32, 16};  // 512 KiB of samples, after a 64-byte header
    std::vector<std::uint8_t> bytes(64 + dims.count() * sizeof(float));
    std::vector<float> samples(dims.count(), 1.5f);
    std::memcpy(bytes.data() + 64, samples.data(), samples.size() * sizeof(float));
    const fs::path path = dir / "volume.vti";
    test::writeFile(path, bytes);

    const Volume volume = Volume::mapFile(path.string(), 64, dims);
    EXPECT_EQ(volume.mappedPath(), path.string());
    EXPECT_FLOAT_EQ(volume.at(0, 0, 15), 1.5f);
    EXPECT_FALSE(volume.damaged());
    fs::resize_file(path, 8192);

    const std::vector<float> line = volume.crosslineSlice(31);  // no SIGBUS
    EXPECT_FLOAT_EQ(line.back(), 0.0f);
    const std::vector<float> slice = volume.timeSlice(100);
    EXPECT_FLOAT_EQ(slice.back(), 0.0f);
    EXPECT_FLOAT_EQ(volume.at(0, 0, 0), 1.5f);  // the first page is still the file's
    EXPECT_TRUE(volume.damaged());
    try {
        volume.throwIfDamaged();
        ADD_FAILURE() << "no error";
    } catch (const VolumeError& e) {
        const std::string text = e.what();
        EXPECT_NE(text.find(path.string()), std::string::npos) << text;
        EXPECT_NE(text.find("was truncated while seisview read it (now 8192 bytes, was " +
                            std::to_string(bytes.size()) + ")"),
                  std::string::npos)
            << text;
    }
    // A copy shares the mapping, and so its damage.
    const Volume copy = volume;  // NOLINT(performance-unnecessary-copy-initialization)
    EXPECT_TRUE(copy.damaged());
    EXPECT_FALSE(Volume::fromSamples({1, 1, 1}, {0.0f}).damaged());
}

class TruncatedExport : public ::testing::Test {
  protected:
    void SetUp() override {
        segy::SyntheticSpec spec;
        spec.inlines = 20;
        spec.crosslines = 20;
        spec.samples = 200;
        segy::writeSyntheticSurvey((dir / "s.sgy").string(), spec);
        workarea::convertToWorkArea((dir / "s.sgy").string(), (dir / "wa").string());
        fs::create_directory(dir / "out");
    }

    // Opens the work area, then cuts its volume file to a quarter, as another program might.
    OpenWorkArea openThenTruncate() {
        OpenWorkArea source = openWorkArea((dir / "wa").string());
        volumePath = source.volume.mappedPath();
        fs::resize_file(volumePath, fs::file_size(volumePath) / 4);
        return source;
    }

    void expectTruncationError(const std::exception& e) const {
        const std::string text = e.what();
        EXPECT_NE(text.find(volumePath), std::string::npos) << text;
        EXPECT_NE(text.find("was truncated while seisview read it"), std::string::npos) << text;
    }

    TempDir dir;
    std::string volumePath;
};

TEST_F(TruncatedExport, AVtiExportFailsAndLeavesNothing) {
    const OpenWorkArea source = openThenTruncate();
    const ExtractBox box = extractBox(source.manifest, {});
    try {
        extractToVti(source, box, (dir / "out" / "part.vti").string());
        ADD_FAILURE() << "exported a truncated volume";
    } catch (const std::exception& e) {
        expectTruncationError(e);
    }
    EXPECT_TRUE(source.volume.damaged());
    EXPECT_EQ(test::namesIn(dir / "out"), std::vector<std::string>{});
}

TEST_F(TruncatedExport, AWorkAreaExportFailsAndLeavesNothing) {
    const OpenWorkArea source = openThenTruncate();
    const ExtractBox box = extractBox(source.manifest, {});
    try {
        extractToWorkArea(source, box, (dir / "out" / "part").string());
        ADD_FAILURE() << "exported a truncated volume";
    } catch (const std::exception& e) {
        expectTruncationError(e);
    }
    EXPECT_EQ(test::namesIn(dir / "out"), std::vector<std::string>{});
}

TEST_F(TruncatedExport, ASegyExportSeesTheDamage) {
    const OpenWorkArea source = openThenTruncate();
    const ExtractBox box = extractBox(source.manifest, {});
    // The SEG-Y writer puts its file in place itself: seis export checks and removes it.
    extractToSegy(source, box, (dir / "out" / "part.sgy").string());
    EXPECT_TRUE(source.volume.damaged());
    EXPECT_THROW(source.volume.throwIfDamaged(), VolumeError);
}

}  // namespace
}  // namespace seisview::volume
