// The amplitude histogram kept with a work area: written by conversion and extraction, read
// back whole, and for a work area made before histograms were kept, worked out from the volume
// and cached without touching the work area's own files.

#include "seisview/volume/WorkAreaHistogram.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "TestSupport.h"
#include "seisview/segy/Writer.h"
#include "seisview/volume/Extract.h"
#include "seisview/workarea/Converter.h"
#include "seisview/workarea/Manifest.h"

namespace seisview::volume {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

constexpr std::int64_t kInlines = 12, kCrosslines = 9, kSamples = 150;

bool missing(std::int64_t i, std::int64_t j) {
    return (i == 3 && j == 4) || (i == 7 && j == 0);
}

// Seismic-like values with spikes, NaN and infinities (which conversion leaves out).
float value(std::int64_t i, std::int64_t j, std::int64_t s) {
    const std::int64_t n = (i * kCrosslines + j) * kSamples + s;
    if (n % 1009 == 5) {
        return std::numeric_limits<float>::quiet_NaN();
    }
    if (n % 2003 == 7) {
        return n % 2 ? std::numeric_limits<float>::infinity()
                     : -std::numeric_limits<float>::infinity();
    }
    if (n == 4321) {
        return 3e28f;
    }
    return static_cast<float>(80.0 * std::sin(0.21 * s + 0.3 * i) * std::cos(0.17 * s - j) +
                              5.0 * std::sin(0.011 * n));
}

void writeSource(const fs::path& path) {
    segy::WriterOptions options;
    options.format = segy::SampleFormat::Ieee32;
    options.samples = kSamples;
    segy::SegyWriter writer(path.string(), options);
    std::vector<float> trace(kSamples);
    for (std::int64_t i = 0; i < kInlines; ++i) {
        for (std::int64_t j = 0; j < kCrosslines; ++j) {
            if (missing(i, j)) {
                continue;
            }
            for (std::int64_t s = 0; s < kSamples; ++s) {
                trace[static_cast<std::size_t>(s)] = value(i, j, s);
            }
            segy::TraceHeaderBytes h = writer.makeTraceHeader();
            h.set(189, 4, 100 + i);
            h.set(193, 4, 200 + j);
            writer.writeTrace(h, trace.data());
        }
    }
    writer.finish();
}

// The finite samples of the traces present, sorted (|value| for `magnitudes`).
std::vector<double> sortedSamples(bool magnitudes) {
    std::vector<double> values;
    for (std::int64_t i = 0; i < kInlines; ++i) {
        for (std::int64_t j = 0; j < kCrosslines; ++j) {
            for (std::int64_t s = 0; !missing(i, j) && s < kSamples; ++s) {
                const float v = value(i, j, s);
                if (std::isfinite(v)) {
                    values.push_back(magnitudes ? std::fabs(v) : v);
                }
            }
        }
    }
    std::sort(values.begin(), values.end());
    return values;
}

double exactPercentile(const std::vector<double>& sorted, double percent) {
    const double rank = percent / 100.0 * static_cast<double>(sorted.size());
    const auto k = static_cast<std::size_t>(std::max(std::ceil(rank), 1.0)) - 1;
    return sorted[std::min(k, sorted.size() - 1)];
}

void expectClipsMatchTheSamples(const workarea::AmplitudeHistogram& h) {
    const std::vector<double> values = sortedSamples(false);
    const std::vector<double> magnitudes = sortedSamples(true);
    ASSERT_EQ(h.count(), values.size());
    for (double p : {0.1, 2.5, 37.0, 97.3, 99.9}) {
        const double exact = exactPercentile(values, p);
        EXPECT_NEAR(h.percentile(p), exact,
                    std::fabs(exact) * workarea::AmplitudeHistogram::kResolution)
            << p;
        const double exactAbs = exactPercentile(magnitudes, p);
        EXPECT_NEAR(h.absolutePercentile(p), exactAbs,
                    exactAbs * workarea::AmplitudeHistogram::kResolution)
            << p;
    }
}

void expectSameBins(const workarea::AmplitudeHistogram& a, const workarea::AmplitudeHistogram& b) {
    ASSERT_EQ(a.bins().size(), b.bins().size());
    for (std::size_t i = 0; i < a.bins().size(); ++i) {
        EXPECT_EQ(a.bins()[i].key, b.bins()[i].key) << i;
        EXPECT_EQ(a.bins()[i].count, b.bins()[i].count) << i;
    }
    EXPECT_EQ(a.min(), b.min());
    EXPECT_EQ(a.max(), b.max());
}

std::string readText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeText(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

class WorkAreaHistogram : public ::testing::Test {
  protected:
    void SetUp() override {
        writeSource(dir / "source.sgy");
        workarea::convertToWorkArea((dir / "source.sgy").string(), (dir / "wa").string());
    }

    // The work area as seisview wrote it before histograms were kept: no file, no name.
    void makeOld() {
        fs::remove(dir / "wa" / workarea::kHistogramName);
        auto manifest = nlohmann::ordered_json::parse(readText(dir / "wa" / "workarea.json"));
        manifest["statistics"].erase("histogram");
        writeText(dir / "wa" / "workarea.json", manifest.dump(2) + "\n");
    }

    TempDir dir;
};

TEST_F(WorkAreaHistogram, ConversionKeepsItBesideTheManifest) {
    const OpenWorkArea area = openWorkArea((dir / "wa").string());
    EXPECT_EQ(area.manifest.statistics.histogramPath, workarea::kHistogramName);
    const auto stored = workarea::readAmplitudeHistogram(area.path, area.manifest.statistics);
    ASSERT_TRUE(stored.has_value());
    // The same as a pass of its own over the volume, and as the sorted samples say.
    expectSameBins(*stored, computeAmplitudeHistogram(area.volume, area.traceMask));
    expectClipsMatchTheSamples(*stored);
    EXPECT_EQ(stored->count(), area.manifest.statistics.samples);
    EXPECT_EQ(stored->max(), 3e28f);
    // The manifest's six percentiles are the histogram's.
    for (const auto& [p, v] : area.manifest.statistics.percentiles) {
        EXPECT_EQ(v, stored->percentile(p)) << p;
    }
}

TEST_F(WorkAreaHistogram, AnOldWorkAreaStillClipsAtAnyPercentile) {
    makeOld();
    const std::string manifestBefore = readText(dir / "wa" / "workarea.json");
    const std::vector<std::string> namesBefore = test::namesIn(dir / "wa");
    OpenWorkArea area = openWorkArea((dir / "wa").string());
    ASSERT_TRUE(area.manifest.statistics.histogramPath.empty());
    EXPECT_FALSE(workarea::readAmplitudeHistogram(area.path, area.manifest.statistics));

    const workarea::AmplitudeHistogram& h = amplitudeHistogram(area);
    expectClipsMatchTheSamples(h);
    const double exact = exactPercentile(sortedSamples(true), 97.3);
    EXPECT_NEAR(h.absolutePercentile(97.3), exact,
                exact * workarea::AmplitudeHistogram::kResolution);
    // Kept: the same object again, and in copies of the area made after.
    EXPECT_EQ(&amplitudeHistogram(area), &h);
    OpenWorkArea copy = area;
    EXPECT_EQ(&amplitudeHistogram(copy), &h);

    // Cached in the cache folder only: the work area's own files are as they were.
    const fs::path cache = dir / "wa" / kDerivedCacheFolder / kHistogramCacheName;
    EXPECT_TRUE(fs::exists(cache));
    EXPECT_EQ(readText(dir / "wa" / "workarea.json"), manifestBefore);
    std::vector<std::string> namesAfter = test::namesIn(dir / "wa");
    namesAfter.erase(std::remove(namesAfter.begin(), namesAfter.end(), kDerivedCacheFolder),
                     namesAfter.end());
    EXPECT_EQ(namesAfter, namesBefore);
    // Opened again, the cache serves.
    expectSameBins(loadAmplitudeHistogram(openWorkArea((dir / "wa").string())), h);
}

TEST_F(WorkAreaHistogram, AStaleOrDamagedCacheIsWorkedOutAgain) {
    makeOld();
    const OpenWorkArea area = openWorkArea((dir / "wa").string());
    const workarea::AmplitudeHistogram right = loadAmplitudeHistogram(area);
    const fs::path cache = dir / "wa" / kDerivedCacheFolder / kHistogramCacheName;
    // A cache made from another volume: its key differs, its counts are wrong.
    auto cached = nlohmann::json::parse(readText(cache));
    cached["key"] = "another volume";
    cached["histogram"] = nlohmann::json::parse(
        workarea::AmplitudeHistogram({{workarea::AmplitudeHistogram::binOf(1.0f), 3}}, 1.0, 1.0)
            .toJson());
    writeText(cache, cached.dump());
    expectSameBins(loadAmplitudeHistogram(area), right);
    EXPECT_EQ(nlohmann::json::parse(readText(cache))["key"], area.volume.derivedCache()->key);
    writeText(cache, "{\"key\": 1");
    expectSameBins(loadAmplitudeHistogram(area), right);
}

// Rewritten through a temporary file renamed into place: another inode.
ino_t inodeOf(const fs::path& file) {
    struct stat st {};
    EXPECT_EQ(stat(file.c_str(), &st), 0) << file;
    return st.st_ino;
}

// The character `digit` places after the first digit after `from`, a digit, moved by one.
std::string nudged(std::string text, std::size_t from, std::size_t digit) {
    const std::size_t at = text.find_first_of("0123456789", from) + digit;
    EXPECT_TRUE(at < text.size() && std::isdigit(static_cast<unsigned char>(text[at])));
    text[at] = text[at] == '9' ? '8' : static_cast<char>(text[at] + 1);
    return text;
}

TEST_F(WorkAreaHistogram, ADamagedCacheIsWorkedOutAgainAndRewrittenWhole) {
    makeOld();
    const OpenWorkArea area = openWorkArea((dir / "wa").string());
    const workarea::AmplitudeHistogram fresh =
        computeAmplitudeHistogram(area.volume, area.traceMask);
    const fs::path cache = dir / "wa" / kDerivedCacheFolder / kHistogramCacheName;
    expectSameBins(loadAmplitudeHistogram(area), fresh);
    const std::string good = readText(cache);
    ASSERT_EQ(good.back(), '\n');
    // Damage that keeps the counts adding up to the manifest's: the key of the middle run of
    // bins (its last digit), the minimum (-84.797... to -84.798..., in the same bin), the
    // checksum; and the file one byte shorter or longer.
    const std::size_t middleRun = good.find("],[", good.size() / 2);
    ASSERT_NE(middleRun, std::string::npos);
    const std::vector<std::pair<std::string, std::string>> damaged = {
        {"a bin's key", nudged(good, middleRun + 3, 4)},
        {"the minimum", nudged(good, good.find("\"min\":"), 5)},
        {"the checksum", nudged(good, good.find("\"checksum\":"), 0)},
        {"cut short by a byte", good.substr(0, good.size() - 1)},
        {"one byte longer", good + "\n"},
    };
    for (const auto& [what, text] : damaged) {
        SCOPED_TRACE(what);
        ASSERT_NE(text, good);
        writeText(cache, text);
        const ino_t before = inodeOf(cache);
        expectSameBins(loadAmplitudeHistogram(area), fresh);
        EXPECT_NE(inodeOf(cache), before);
        EXPECT_EQ(readText(cache), good);
        // Whole again: read back, not written again.
        const ino_t rewritten = inodeOf(cache);
        expectSameBins(loadAmplitudeHistogram(area), fresh);
        EXPECT_EQ(inodeOf(cache), rewritten);
    }
}

TEST_F(WorkAreaHistogram, ADamagedStoredHistogramIsWorkedOutFromTheVolume) {
    writeText(dir / "wa" / workarea::kHistogramName, "{\"format\": \"something else\"}");
    const OpenWorkArea area = openWorkArea((dir / "wa").string());
    EXPECT_THROW(workarea::readAmplitudeHistogram(area.path, area.manifest.statistics),
                 workarea::WorkAreaError);
    expectClipsMatchTheSamples(loadAmplitudeHistogram(area));
    fs::remove(dir / "wa" / workarea::kHistogramName);
    expectClipsMatchTheSamples(loadAmplitudeHistogram(area));
}

TEST_F(WorkAreaHistogram, ExtractionKeepsThePartsOwn) {
    const OpenWorkArea area = openWorkArea((dir / "wa").string());
    ExtractBox box = ExtractBox::whole(area.volume.dims());
    box.axes[0] = {10, 80};
    box.axes[2] = {2, 9};
    const ExtractResult result = extractToWorkArea(area, box, (dir / "part").string());
    const OpenWorkArea part = openWorkArea(result.path);
    ASSERT_EQ(part.manifest.statistics.histogramPath, workarea::kHistogramName);
    const auto stored = workarea::readAmplitudeHistogram(part.path, part.manifest.statistics);
    ASSERT_TRUE(stored.has_value());
    expectSameBins(*stored, computeAmplitudeHistogram(part.volume, part.traceMask));
}

TEST(ComputeAmplitudeHistogram, LeavesOutMissingTracesAndNonFiniteSamples) {
    const Dims dims{4, 3, 2};
    std::vector<float> samples(dims.count(), 0.0f);
    for (std::size_t i = 0; i < samples.size(); ++i) {
        samples[i] = static_cast<float>(i) - 10.0f;
    }
    samples[1] = std::numeric_limits<float>::quiet_NaN();
    const Volume volume = Volume::fromSamples(dims, samples);
    std::vector<std::uint8_t> mask(6, 1);
    mask[2] = 0;  // samples 8..11
    const workarea::AmplitudeHistogram h = computeAmplitudeHistogram(volume, mask);
    EXPECT_EQ(h.count(), 24u - 4u - 1u);
    EXPECT_EQ(h.min(), -10.0);
    EXPECT_EQ(h.max(), 13.0);
    EXPECT_EQ(computeAmplitudeHistogram(volume, {}).count(), 23u);
    EXPECT_TRUE(computeAmplitudeHistogram(Volume(), {}).empty());
}

}  // namespace
}  // namespace seisview::volume
