#include "seisview/workarea/Converter.h"

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "SegyioReference.h"
#include "TestSupport.h"
#include "TestSurveys.h"
#include "seisview/segy/Error.h"
#include "seisview/segy/Synthetic.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/WorkArea.h"

namespace seisview::workarea {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

// Hidden temporary folders of conversions left in `folder`.
std::vector<std::string> partialFolders(const fs::path& folder) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder)) {
        const std::string name = entry.path().filename().string();
        if (name.find(".seisview-partial-") != std::string::npos) {
            names.push_back(name);
        }
    }
    return names;
}

// The work area's volume equals the source decoded by the segy layer, trace by trace, with
// missing traces zero.
void expectVolumeHoldsSource(const std::string& workArea, const std::string& source,
                             const segy::KeyBytes& keys = {}) {
    const volume::OpenWorkArea area = volume::openWorkArea(workArea);
    const segy::SegyFile file(source);
    const segy::Geometry geometry = segy::inferGeometry(file, keys);
    const auto ns = static_cast<std::size_t>(file.samplesPerTrace());
    std::vector<float> trace(ns);
    for (std::int64_t cell = 0; cell < static_cast<std::int64_t>(geometry.traceIndexGrid.size());
         ++cell) {
        const std::int64_t t = geometry.traceIndexGrid[cell];
        const float* stored = area.volume.data() + cell * static_cast<std::int64_t>(ns);
        if (t < 0) {
            std::fill(trace.begin(), trace.end(), 0.0f);
            EXPECT_EQ(area.traceMask[cell], 0) << "cell " << cell;
        } else {
            file.readTrace(t, trace.data());
            EXPECT_EQ(area.traceMask[cell], 1) << "cell " << cell;
        }
        ASSERT_EQ(std::memcmp(stored, trace.data(), ns * sizeof(float)), 0) << "cell " << cell;
    }
}

segy::SyntheticSpec smallSpec() {
    segy::SyntheticSpec spec;
    spec.inlines = 9;
    spec.crosslines = 7;
    spec.samples = 60;
    return spec;
}

TEST(Convert, SyntheticSurveysRoundTripInEveryFormatAndByteOrder) {
    TempDir dir;
    for (int code : {1, 2, 3, 5, 6, 7, 8, 9, 10, 11, 12, 15, 16}) {
        for (segy::Endian endian : {segy::Endian::Big, segy::Endian::Little}) {
            const auto format = *segy::sampleFormatFromCode(code);
            SCOPED_TRACE(std::string(segy::sampleFormatName(format)) + " " +
                         segy::endianName(endian));
            segy::SyntheticSpec spec = smallSpec();
            spec.format = format;
            spec.endian = endian;
            const auto source = (dir / "s.sgy").string();
            segy::writeSyntheticSurvey(source, spec);
            ConvertOptions options;
            options.overwrite = true;
            const ConvertResult result = convertToWorkArea(source, (dir / "wa").string(), options);
            EXPECT_EQ(result.manifest.source.format, code);
            EXPECT_EQ(result.manifest.source.endian, segy::endianName(endian));
            EXPECT_EQ(result.manifest.inlines.count, 9);
            EXPECT_EQ(result.manifest.crosslines.count, 7);
            EXPECT_EQ(result.manifest.samples.count, 60);
            expectVolumeHoldsSource((dir / "wa").string(), source);
            EXPECT_TRUE(partialFolders(dir.path()).empty());
        }
    }
}

TEST(Convert, HolesAreFilledWithZeroAndRecorded) {
    TempDir dir;
    auto keys = test::gridKeys(10, 1, 4, 100, 2, 5);
    keys.erase(keys.begin() + 7);  // inline 11, crossline 104
    keys.pop_back();               // inline 13, crossline 108
    test::writeSurvey(dir / "holes.sgy", keys, 12);
    const ConvertResult result =
        convertToWorkArea((dir / "holes.sgy").string(), (dir / "wa").string());
    EXPECT_EQ(result.manifest.missingTraces, 2u);
    expectVolumeHoldsSource((dir / "wa").string(), (dir / "holes.sgy").string());
    const volume::OpenWorkArea area = volume::openWorkArea((dir / "wa").string());
    EXPECT_EQ(area.traceMask[1 * 5 + 2], 0);
    EXPECT_EQ(area.traceMask[3 * 5 + 4], 0);
    EXPECT_EQ(std::count(area.traceMask.begin(), area.traceMask.end(), 1), 18);
}

TEST(Convert, AnOpenedWorkAreaCachesDerivedCopiesInItsCacheFolder) {
    TempDir dir;
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), smallSpec());
    const std::string wa = (dir / "wa").string();
    const Manifest m = convertToWorkArea((dir / "s.sgy").string(), wa).manifest;
    const volume::OpenWorkArea area = volume::openWorkArea(wa);
    ASSERT_TRUE(area.volume.derivedCache().has_value());
    EXPECT_EQ(std::filesystem::path(area.volume.derivedCache()->folder),
              dir / "wa" / volume::kDerivedCacheFolder);
    const std::string key = area.volume.derivedCache()->key;
    EXPECT_NE(key.find(m.volume.path), std::string::npos) << key;
    // Opened again, the same key: the caches stay good.
    EXPECT_EQ(volume::openWorkArea(wa).volume.derivedCache()->key, key);
    // The volume file written again (here: its time changed), another key: caches built from
    // the old samples are not used.
    const auto volumeFile = dir / "wa" / m.volume.path;
    std::filesystem::last_write_time(
        volumeFile, std::filesystem::last_write_time(volumeFile) + std::chrono::seconds(5));
    EXPECT_NE(volume::openWorkArea(wa).volume.derivedCache()->key, key);
    // Nothing was written by opening: the cache folder appears with the first cache.
    EXPECT_FALSE(std::filesystem::exists(dir / "wa" / volume::kDerivedCacheFolder));
}

TEST(Convert, DecreasingLinesKeepTheirFileOrder) {
    TempDir dir;
    segy::SyntheticSpec spec = smallSpec();
    spec.inlineStep = -2;
    spec.crosslineStep = 4;
    segy::writeSyntheticSurvey((dir / "dec.sgy").string(), spec);
    const ConvertResult result =
        convertToWorkArea((dir / "dec.sgy").string(), (dir / "wa").string());
    EXPECT_EQ(result.manifest.inlines.first, 1000);
    EXPECT_EQ(result.manifest.inlines.last, 1000 - 2 * 8);
    EXPECT_EQ(result.manifest.inlines.step, -2);
    EXPECT_EQ(result.manifest.crosslines.step, 4);
    expectVolumeHoldsSource((dir / "wa").string(), (dir / "dec.sgy").string());
}

TEST(Convert, CoordinatesAndRotationComeFromTheTraceHeaders) {
    TempDir dir;
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), smallSpec());
    const Manifest m = convertToWorkArea((dir / "s.sgy").string(), (dir / "wa").string()).manifest;
    ASSERT_TRUE(m.coordinates.has_value());
    const Coordinates& c = *m.coordinates;
    // seis synth: origin (600000, 6000000), inlines 25 m apart along azimuth 30 degrees,
    // crosslines 12.5 m apart at right angles (azimuth 120).
    EXPECT_NEAR(c.corners[0].x, 600000.0, 0.01);
    EXPECT_NEAR(c.corners[0].y, 6000000.0, 0.01);
    EXPECT_EQ(c.corners[2].inlineNumber, 1008);
    EXPECT_EQ(c.corners[2].crosslineNumber, 2006);
    EXPECT_NEAR(c.corners[2].x, 600000.0 + 8 * 25.0 * 0.5 + 6 * 12.5 * std::sqrt(3.0) / 2, 0.01);
    EXPECT_NEAR(c.inlineSpacing, 25.0, 1e-3);
    EXPECT_NEAR(c.crosslineSpacing, 12.5, 1e-3);
    EXPECT_NEAR(c.rotationDeg, 120.0, 1e-3);
    EXPECT_LT(c.fitResidual, 0.01);  // coordinates are stored in centimetres
}

TEST(Convert, StatisticsDescribeTheSamples) {
    TempDir dir;
    segy::SyntheticSpec spec = smallSpec();
    spec.format = segy::SampleFormat::Ieee32;
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), spec);
    const Manifest m = convertToWorkArea((dir / "s.sgy").string(), (dir / "wa").string()).manifest;
    const volume::OpenWorkArea area = volume::openWorkArea((dir / "wa").string());
    std::vector<float> values(area.volume.data(), area.volume.data() + area.volume.dims().count());
    double sum = 0.0;
    double sumSq = 0.0;
    for (float v : values) {
        sum += v;
        sumSq += static_cast<double>(v) * v;
    }
    std::sort(values.begin(), values.end());
    const Statistics& s = m.statistics;
    EXPECT_EQ(s.samples, values.size());
    EXPECT_EQ(s.min, values.front());
    EXPECT_EQ(s.max, values.back());
    EXPECT_NEAR(s.mean, sum / values.size(), 1e-9 * std::fabs(s.rms));
    EXPECT_NEAR(s.rms, std::sqrt(sumSq / values.size()), 1e-9 * s.rms);
    ASSERT_EQ(s.percentiles.size(), 6u);
    double previous = s.min;
    for (const auto& [p, v] : s.percentiles) {
        // Within 1/128 of the value (AmplitudeTally's bins), or between neighbouring samples.
        const auto rank = static_cast<std::size_t>(p / 100.0 * (values.size() - 1));
        EXPECT_NEAR(v, values[rank],
                    std::fabs(values[rank]) / 128.0 + std::fabs(values[rank + 1] - values[rank]))
            << "p" << p;
        EXPECT_GE(v, previous);
        previous = v;
    }
    EXPECT_LT(s.percentiles[0].second, 0.0);
    EXPECT_GT(s.percentiles[5].second, 0.0);
}

TEST(Convert, NaNAndInfinityAreKeptAndLeftOutOfTheStatistics) {
    TempDir dir;
    segy::WriterOptions options;
    options.format = segy::SampleFormat::Ieee32;
    options.samples = 4;
    segy::SegyWriter writer((dir / "nan.sgy").string(), options);
    const float traces[2][4] = {{1.0f, NAN, 3.0f, INFINITY}, {-2.0f, 0.0f, -INFINITY, 4.0f}};
    for (int t = 0; t < 2; ++t) {
        segy::TraceHeaderBytes header = writer.makeTraceHeader();
        header.set(189, 4, 1);
        header.set(193, 4, t + 1);
        writer.writeTrace(header, traces[t]);
    }
    writer.finish();
    const Manifest m =
        convertToWorkArea((dir / "nan.sgy").string(), (dir / "wa").string()).manifest;
    EXPECT_EQ(m.statistics.nonFinite, 3u);
    EXPECT_EQ(m.statistics.samples, 5u);
    EXPECT_EQ(m.statistics.min, -2.0);
    EXPECT_EQ(m.statistics.max, 4.0);
    EXPECT_DOUBLE_EQ(m.statistics.mean, 6.0 / 5.0);
    const volume::OpenWorkArea area = volume::openWorkArea((dir / "wa").string());
    EXPECT_TRUE(std::isnan(area.volume.at(1, 0, 0)));
    EXPECT_TRUE(std::isinf(area.volume.at(2, 1, 0)));
}

TEST(Convert, ExistingWorkAreaIsKeptUnlessReplacing) {
    TempDir dir;
    const auto first = (dir / "a.sgy").string();
    const auto second = (dir / "b.sgy").string();
    segy::writeSyntheticSurvey(first, smallSpec());
    segy::SyntheticSpec other = smallSpec();
    other.inlines = 4;
    segy::writeSyntheticSurvey(second, other);
    const auto target = (dir / "wa").string();
    convertToWorkArea(first, target);
    const auto manifestBefore = test::readFile(dir / "wa" / kManifestName);
    EXPECT_THROW(convertToWorkArea(second, target), WorkAreaError);
    EXPECT_EQ(test::readFile(dir / "wa" / kManifestName), manifestBefore);
    ConvertOptions replace;
    replace.overwrite = true;
    EXPECT_EQ(convertToWorkArea(second, target, replace).manifest.inlines.count, 4);
    EXPECT_EQ(readManifest(target).inlines.count, 4);
    EXPECT_TRUE(partialFolders(dir.path()).empty());
}

TEST(Convert, RefusesATargetThatIsNotAWorkArea) {
    TempDir dir;
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), smallSpec());
    fs::create_directory(dir / "photos");
    test::writeFile(dir / "photos" / "keep.jpg", {1, 2, 3});
    ConvertOptions replace;
    replace.overwrite = true;
    EXPECT_THROW(convertToWorkArea((dir / "s.sgy").string(), (dir / "photos").string(), replace),
                 WorkAreaError);
    EXPECT_EQ(test::readFile(dir / "photos" / "keep.jpg"), (std::vector<std::uint8_t>{1, 2, 3}));
    EXPECT_THROW(convertToWorkArea((dir / "s.sgy").string(), (dir / "s.sgy").string(), replace),
                 WorkAreaError);
    EXPECT_THROW(convertToWorkArea((dir / "s.sgy").string(), (dir / "no/such/wa").string()),
                 WorkAreaError);
}

TEST(Convert, CancelLeavesNothingBehind) {
    TempDir dir;
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), smallSpec());
    int calls = 0;
    EXPECT_THROW(convertToWorkArea((dir / "s.sgy").string(), (dir / "wa").string(), {},
                                   [&](const ConvertProgress&) { return ++calls < 1; }),
                 ConversionCancelled);
    EXPECT_EQ(calls, 1);
    EXPECT_FALSE(fs::exists(dir / "wa"));
    EXPECT_TRUE(partialFolders(dir.path()).empty());
}

TEST(Convert, TheScanIsReportedFirstAndCanBeCancelled) {
    TempDir dir;
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), smallSpec());
    std::vector<bool> scanning;
    convertToWorkArea((dir / "s.sgy").string(), (dir / "wa").string(), {},
                      [&](const ConvertProgress& p) {
                          scanning.push_back(p.scanning);
                          EXPECT_TRUE(!p.scanning || p.fraction == 0.0);
                          return true;
                      });
    ASSERT_GE(scanning.size(), 2u);
    EXPECT_TRUE(scanning.front()) << "the first report comes while the headers are read";
    EXPECT_FALSE(scanning.back());
    EXPECT_TRUE(std::is_sorted(scanning.rbegin(), scanning.rend())) << "scan reports come first";
    // Cancelled there: nothing written, nothing left.
    bool cancelledWhileScanning = false;
    EXPECT_THROW(convertToWorkArea((dir / "s.sgy").string(), (dir / "wb").string(), {},
                                   [&](const ConvertProgress& p) {
                                       cancelledWhileScanning = p.scanning;
                                       return false;
                                   }),
                 ConversionCancelled);
    EXPECT_TRUE(cancelledWhileScanning);
    EXPECT_FALSE(fs::exists(dir / "wb"));
    EXPECT_TRUE(partialFolders(dir.path()).empty());
}

TEST(Convert, ProgressRisesToOne) {
    TempDir dir;
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), smallSpec());
    std::vector<double> fractions;
    convertToWorkArea((dir / "s.sgy").string(), (dir / "wa").string(), {},
                      [&](const ConvertProgress& p) {
                          fractions.push_back(p.fraction);
                          return true;
                      });
    ASSERT_GE(fractions.size(), 2u);
    EXPECT_EQ(fractions.front(), 0.0);
    EXPECT_EQ(fractions.back(), 1.0);
    EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
}

TEST(Convert, StaleTemporaryOfADeadConversionIsRemoved) {
    TempDir dir;
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), smallSpec());
    const pid_t child = ::fork();
    if (child == 0) {
        ::_exit(0);
    }
    ::waitpid(child, nullptr, 0);  // its pid now names no process
    const fs::path stale = dir / (".wa.seisview-partial-" + std::to_string(child));
    fs::create_directory(stale);
    test::writeFile(stale / "volume.vti", {0, 0, 0});
    convertToWorkArea((dir / "s.sgy").string(), (dir / "wa").string());
    EXPECT_FALSE(fs::exists(stale));
    EXPECT_TRUE(isWorkArea((dir / "wa").string()));
}

TEST(Convert, UnstructuredAndPrestackSourcesAreRefused) {
    TempDir dir;
    const auto viking = test::sharedData() / "segy/segyio/tutorials/viking_small.segy";
    const auto prestack = test::sharedData() / "segy/segyio/small-ps.sgy";
    SEISVIEW_REQUIRE_SHARED(viking);
    SEISVIEW_REQUIRE_SHARED(prestack);
    for (const auto& [source, word] :
         {std::pair{viking, "unstructured"}, std::pair{prestack, "pre-stack"}}) {
        try {
            convertToWorkArea(source.string(), (dir / "wa").string());
            ADD_FAILURE() << "converted " << source;
        } catch (const WorkAreaError& e) {
            EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(source.string()), std::string::npos);
        }
        EXPECT_FALSE(fs::exists(dir / "wa"));
        EXPECT_TRUE(partialFolders(dir.path()).empty());
    }
    test::writeFile(dir / "broken.sgy", std::vector<std::uint8_t>(5000, 0));
    EXPECT_THROW(convertToWorkArea((dir / "broken.sgy").string(), (dir / "wa").string()),
                 segy::SegyError);
    EXPECT_FALSE(fs::exists(dir / "wa"));
}

// A small tmpfs stands for a full disk: the free-space check refuses the conversion before
// anything is written, and nothing is left on the file system.
TEST(Convert, AFullDiskIsAClearErrorAndLeavesNothing) {
    TempDir dir;
    segy::SyntheticSpec spec = smallSpec();
    spec.inlines = 40;
    spec.crosslines = 40;
    spec.samples = 400;  // a 2.5 MB volume
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), spec);
    const fs::path small = dir / "small-disk";
    fs::create_directory(small);
    if (::mount("tmpfs", small.c_str(), "tmpfs", 0, "size=1m") != 0) {
        GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno)
                     << "); the full-disk case needs it";
    }
    struct Unmount {
        std::string path;
        ~Unmount() { ::umount(path.c_str()); }
    } unmount{small.string()};
    try {
        convertToWorkArea((dir / "s.sgy").string(), (small / "wa").string());
        ADD_FAILURE() << "converted onto a full disk";
    } catch (const WorkAreaError& e) {
        EXPECT_NE(std::string(e.what()).find("not enough free space"), std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find(small.string()), std::string::npos) << e.what();
    }
    EXPECT_TRUE(fs::is_empty(small));
}

TEST(Convert, DuplicateTracesAreLeftOutAndReported) {
    TempDir dir;
    auto keys = test::gridKeys(1, 1, 3, 1, 1, 3);
    keys.insert(keys.begin() + 4, keys[4]);
    test::writeSurvey(dir / "dup.sgy", keys, 8);
    const ConvertResult result =
        convertToWorkArea((dir / "dup.sgy").string(), (dir / "wa").string());
    EXPECT_EQ(result.manifest.duplicateTraces, 1u);
    ASSERT_FALSE(result.warnings.empty());
    EXPECT_NE(result.warnings.back().find("duplicate"), std::string::npos);
    EXPECT_EQ(readManifest((dir / "wa").string()).duplicateTraces, 1u);
}

TEST(Convert, AThrowingProgressCallbackLeavesNothingAndDoesNotTerminate) {
    TempDir dir;
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), smallSpec());
    int calls = 0;
    EXPECT_THROW(convertToWorkArea((dir / "s.sgy").string(), (dir / "wa").string(), {},
                                   [&](const ConvertProgress&) -> bool {
                                       if (++calls == 2) {
                                           throw std::runtime_error("window closed");
                                       }
                                       return true;
                                   }),
                 std::runtime_error);
    EXPECT_FALSE(fs::exists(dir / "wa"));
    EXPECT_TRUE(partialFolders(dir.path()).empty());
}

// A trace of millions of samples: the workers' buffers stay a few MiB, not 64 traces each.
TEST(Convert, LongTracesNeedLittleMemory) {
    TempDir dir;
    segy::WriterOptions options;
    options.format = segy::SampleFormat::Int8;
    options.samples = 6000000;  // a 6 MB file; 64 such traces as float would be 1.5 GB
    test::writeSurvey(dir / "long.sgy", test::gridKeys(1, 1, 1, 1, 1, 2), options);
    int pipeFds[2];
    ASSERT_EQ(::pipe(pipeFds), 0);
    const pid_t child = ::fork();
    if (child == 0) {
        long peak = -1;
        try {
            convertToWorkArea((dir / "long.sgy").string(), (dir / "wa").string());
            rusage usage{};
            ::getrusage(RUSAGE_SELF, &usage);
            peak = usage.ru_maxrss;  // KiB
        } catch (...) {
        }
        const ssize_t written = ::write(pipeFds[1], &peak, sizeof peak);
        ::_exit(written == sizeof peak ? 0 : 1);
    }
    long peak = 0;
    ASSERT_EQ(::read(pipeFds[0], &peak, sizeof peak), static_cast<ssize_t>(sizeof peak));
    ::waitpid(child, nullptr, 0);
    ::close(pipeFds[0]);
    ::close(pipeFds[1]);
    ASSERT_GT(peak, 0) << "the conversion failed";
    EXPECT_LT(peak, 400 * 1024) << "peak resident memory " << peak / 1024 << " MiB";
    expectVolumeHoldsSource((dir / "wa").string(), (dir / "long.sgy").string());
}

TEST(WorkArea, AManifestThatDisagreesWithItsVolumeIsRefused) {
    TempDir dir;
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), smallSpec());
    convertToWorkArea((dir / "s.sgy").string(), (dir / "wa").string());
    const auto path = dir / "wa" / kManifestName;
    const auto bytes = test::readFile(path);
    std::string text(bytes.begin(), bytes.end());
    text.replace(text.find("\"count\": 60"), 12, "\"count\": 59");  // fewer samples per trace
    test::writeFile(path, std::vector<std::uint8_t>(text.begin(), text.end()));
    EXPECT_THROW(volume::openWorkArea((dir / "wa").string()), WorkAreaError);
}

TEST(WorkArea, ChangedSourceIsNoticed) {
    TempDir dir;
    const auto source = dir / "s.sgy";
    segy::writeSyntheticSurvey(source.string(), smallSpec());
    const Manifest m = convertToWorkArea(source.string(), (dir / "wa").string()).manifest;
    EXPECT_FALSE(checkSource(m).changed);
    fs::last_write_time(source, fs::last_write_time(source) + std::chrono::seconds(5));
    EXPECT_TRUE(checkSource(m).changed);
    std::ofstream(source, std::ios::app) << "more";
    const SourceStatus grown = checkSource(m);
    EXPECT_TRUE(grown.changed);
    EXPECT_NE(grown.description.find("size"), std::string::npos);
    fs::remove(source);
    EXPECT_TRUE(checkSource(m).changed);
    EXPECT_FALSE(checkSource(m).exists);
}

TEST(WorkArea, ListAndDelete) {
    TempDir dir;
    segy::writeSyntheticSurvey((dir / "s.sgy").string(), smallSpec());
    convertToWorkArea((dir / "s.sgy").string(), (dir / "one").string());
    convertToWorkArea((dir / "s.sgy").string(), (dir / "two").string());
    fs::create_directory(dir / "other");
    const auto listed = listWorkAreas(dir.path().string());
    ASSERT_EQ(listed.size(), 2u);
    EXPECT_EQ(fs::path(listed[0].path).filename(), "one");
    EXPECT_EQ(listed[1].manifest.inlines.count, 9);
    EXPECT_THROW(deleteWorkArea((dir / "other").string()), WorkAreaError);
    EXPECT_TRUE(fs::exists(dir / "other"));
    deleteWorkArea((dir / "one").string());
    EXPECT_FALSE(fs::exists(dir / "one"));
    EXPECT_EQ(listWorkAreas(dir.path().string()).size(), 1u);
    EXPECT_THROW(listWorkAreas((dir / "missing").string()), WorkAreaError);
}

// A converted work area holds exactly segyio's cube (segyio.tools.cube) for every structured,
// post-stack file of the shared data that segyio reads with the format its header declares.
TEST(Convert, HoldsExactlySegyiosCube) {
    const auto data = test::sharedData() / "segy";
    SEISVIEW_REQUIRE_SHARED(data / "segyio-reference.json");
    if (::access(DEBIAN_PYTHON, X_OK) != 0) {
        FAIL() << DEBIAN_PYTHON << " with python3-segyio is needed (scripts/setup.sh installs it)";
    }
    std::ifstream in(data / "segyio-reference.json");
    const nlohmann::json reference = nlohmann::json::parse(in);
    TempDir dir;
    std::vector<std::string> sources;
    std::string command = std::string(DEBIAN_PYTHON) + " " + SEGYIO_CUBE_SCRIPT;
    for (const auto& [name, entry] : reference.items()) {
        if (!entry.value("strict", false) || entry.value("offsets", 1) != 1) {
            continue;
        }
        const auto path = data / name;
        if (name.find("multiformats/Format4") != std::string::npos) {
            continue;  // format 4, which seisview refuses: see SegyFileTest
        }
        const segy::SegyFile file(path.string());
        if (static_cast<int>(file.format()) != entry["format"].get<int>()) {
            continue;  // a format segyio 1.8 decodes as IBM: see SegyioReferenceTest
        }
        const std::string raw = (dir / (std::to_string(sources.size()) + ".raw")).string();
        command += " '" + path.string() + "' '" + raw + "' " + entry["endian"].get<std::string>();
        sources.push_back(path.string());
    }
    ASSERT_GT(sources.size(), 50u);
    FILE* pipe = ::popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string output;
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) {
        output.append(buffer, n);
    }
    ASSERT_EQ(::pclose(pipe), 0) << output;
    std::istringstream lines(output);
    std::size_t compared = 0;
    std::size_t index = 0;
    for (std::string line; std::getline(lines, line); ++index) {
        const nlohmann::json answer = nlohmann::json::parse(line);
        const std::string source = answer["source"].get<std::string>();
        SCOPED_TRACE(source);
        ASSERT_EQ(source, sources[index]);
        ASSERT_TRUE(answer.contains("shape")) << line;
        const auto target = dir / ("wa" + std::to_string(index));
        convertToWorkArea(source, target.string());
        const volume::OpenWorkArea area = volume::openWorkArea(target.string());
        const auto shape = answer["shape"].get<std::vector<std::int64_t>>();
        ASSERT_EQ(shape.size(), 3u);
        EXPECT_EQ(area.volume.dims().inlines, shape[0]);
        EXPECT_EQ(area.volume.dims().crosslines, shape[1]);
        EXPECT_EQ(area.volume.dims().samples, shape[2]);
        const auto cube = test::readFile(dir / (std::to_string(index) + ".raw"));
        ASSERT_EQ(cube.size(), area.volume.dims().count() * 4);
        const auto* theirs = reinterpret_cast<const float*>(cube.data());
        const float* ours = area.volume.data();
        std::size_t subnormal = 0;
        for (std::size_t i = 0; i < area.volume.dims().count(); ++i) {
            if (std::memcmp(&ours[i], &theirs[i], 4) != 0) {
                // segyio 1.8 decodes IBM values below FLT_MIN wrongly (SegyioReferenceTest).
                ASSERT_LT(std::fabs(ours[i]), FLT_MIN) << "sample " << i;
                ASSERT_LT(std::fabs(theirs[i]), FLT_MIN) << "sample " << i;
                ++subnormal;
            }
        }
        EXPECT_LT(subnormal, area.volume.dims().count() / 100 + 1);
        ++compared;
    }
    EXPECT_EQ(compared, sources.size());
}

}  // namespace
}  // namespace seisview::workarea
