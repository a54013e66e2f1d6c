// Tests of `seis prepare` and `seis convert --prepare`: the real binary builds the whole derived
// cache, finds it current the second time, rebuilds a damaged part, refuses bad input without
// writing anything, and `seis export` of one slice is the same bytes from the slice copy.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "SeisProcess.h"
#include "TestSupport.h"
#include "seisview/volume/SliceCopy.h"
#include "seisview/volume/WorkAreaVolume.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using seisview::test::exitedWith;
using seisview::test::parseJson;
using seisview::test::readFile;
using seisview::test::run;
using seisview::test::RunResult;
using seisview::test::synth;
using seisview::test::TempDir;

// An odd-sized survey converted into `dir`/wa.
fs::path convertedSurvey(const TempDir& dir) {
    synth(dir / "s.sgy", {"--inlines", "31", "--crosslines", "23", "--samples", "57"});
    const RunResult r = run({"convert", (dir / "s.sgy").string(), (dir / "wa").string()});
    EXPECT_TRUE(exitedWith(r, 0)) << r;
    return dir / "wa";
}

json prepareJson(const fs::path& workArea) {
    const RunResult r = run({"prepare", workArea.string(), "--json"});
    EXPECT_TRUE(exitedWith(r, 0)) << r;
    json report;
    EXPECT_TRUE(parseJson(r.out, report)) << r.out;
    return report;
}

// The caches of a report by name: {name: {built, reason, file}}.
std::map<std::string, json> byName(const json& report) {
    std::map<std::string, json> caches;
    for (const json& c : report.at("caches")) {
        caches[c.at("name").get<std::string>()] = c;
    }
    return caches;
}

// One inline, one crossline and one time slice out as .vti and SEG-Y.
std::vector<std::vector<std::uint8_t>> exportedSlices(const fs::path& workArea,
                                                      const fs::path& dir) {
    const std::vector<std::vector<std::string>> picks = {
        {"--inlines", "1013"}, {"--crosslines", "2011"}, {"--times", "84"}};
    std::vector<std::vector<std::uint8_t>> bytes;
    int n = 0;
    for (const auto& pick : picks) {
        for (const char* extension : {".vti", ".sgy"}) {
            const fs::path out = dir / ("slice" + std::to_string(n++) + extension);
            const RunResult r =
                run({"export", workArea.string(), "-o", out.string(), pick[0], pick[1], "--force"});
            EXPECT_TRUE(exitedWith(r, 0)) << r;
            bytes.push_back(readFile(out));
            if (std::string(extension) == ".sgy" && bytes.back().size() > 320) {
                // Textual header line 4 says when the file was written: all else must match.
                std::fill(bytes.back().begin() + 240, bytes.back().begin() + 320, 0);
            }
        }
    }
    return bytes;
}

TEST(PrepareCli, BuildsTheWholeCacheOnceAndSlicesExportTheSameFromIt) {
    const TempDir dir;
    const fs::path wa = convertedSurvey(dir);
    const auto fromVolume = exportedSlices(wa, dir.path());
    EXPECT_FALSE(seisview::volume::openWorkArea(wa.string()).volume.hasSliceCopy());

    const json first = prepareJson(wa);
    EXPECT_EQ(fs::path(first.at("path").get<std::string>()), fs::absolute(wa));
    const auto made = byName(first);
    ASSERT_EQ(made.size(), 4u) << first;  // 57 x 23 x 31 samples: one level, 29 x 12 x 16
    EXPECT_FALSE(fs::exists(wa / "cache" / "bricks-16.bin")) << "the copy fits: no bricks";
    for (const char* name : {"quantized_copy", "min_max_grid", "level_1", "slice_copy"}) {
        ASSERT_EQ(made.count(name), 1u) << name;
        EXPECT_TRUE(made.at(name).at("built").get<bool>()) << name;
        EXPECT_FALSE(made.at(name).at("skipped").get<bool>()) << name;
        EXPECT_EQ(made.at(name).at("reason"), "missing") << name;
    }
    for (const char* name : {"quantized_copy", "min_max_grid", "slice_copy"}) {
        EXPECT_TRUE(fs::is_regular_file(made.at(name).at("file").get<std::string>())) << name;
    }
    // A level's folder: its samples, and its own quantised copy and grid.
    const fs::path level = made.at("level_1").at("file").get<std::string>();
    EXPECT_EQ(level.parent_path(),
              fs::path(made.at("slice_copy").at("file").get<std::string>()).parent_path());
    for (const char* file : {"samples-float32.bin", "quantized-16.bin"}) {
        EXPECT_TRUE(fs::is_regular_file(level / file)) << file;
    }
    EXPECT_EQ(fs::path(made.at("slice_copy").at("file").get<std::string>()).filename(),
              seisview::volume::kSliceCopyName);

    const auto again = byName(prepareJson(wa));
    for (const auto& [name, cache] : again) {
        EXPECT_FALSE(cache.at("built").get<bool>()) << name;
        EXPECT_EQ(cache.at("reason"), "") << name;
    }
    // The plain report says what it found.
    const RunResult text = run({"prepare", wa.string()});
    EXPECT_TRUE(exitedWith(text, 0)) << text;
    EXPECT_NE(text.out.find("slice copy"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("current"), std::string::npos) << text.out;

    ASSERT_TRUE(seisview::volume::openWorkArea(wa.string()).volume.hasSliceCopy());
    EXPECT_EQ(exportedSlices(wa, dir.path()), fromVolume);  // bit for bit, headers and all
}

TEST(PrepareCli, RebuildsWhatIsDamagedAndKeepsWhatIsCurrent) {
    const TempDir dir;
    const fs::path wa = convertedSurvey(dir);
    const auto made = byName(prepareJson(wa));
    {  // a bit of the slice copy's first run
        std::fstream f(made.at("slice_copy").at("file").get<std::string>(),
                       std::ios::in | std::ios::out | std::ios::binary);
        f.seekg(4096 + 5);
        const char c = static_cast<char>(f.get());
        f.seekp(4096 + 5);
        f.put(static_cast<char>(c ^ 1));
    }
    const auto repaired = byName(prepareJson(wa));
    EXPECT_TRUE(repaired.at("slice_copy").at("built").get<bool>());
    EXPECT_EQ(repaired.at("slice_copy").at("reason"), "damaged");
    EXPECT_FALSE(repaired.at("quantized_copy").at("built").get<bool>());
    EXPECT_FALSE(repaired.at("min_max_grid").at("built").get<bool>());

    fs::resize_file(made.at("quantized_copy").at("file").get<std::string>(), 100);
    const auto requantized = byName(prepareJson(wa));
    EXPECT_TRUE(requantized.at("quantized_copy").at("built").get<bool>());
    EXPECT_EQ(requantized.at("quantized_copy").at("reason"), "stale or damaged");
    EXPECT_FALSE(requantized.at("slice_copy").at("built").get<bool>());
    for (const auto& [name, cache] : byName(prepareJson(wa))) {
        EXPECT_FALSE(cache.at("built").get<bool>()) << name;
    }
}

TEST(PrepareCli, ACopyLargerThanTheMemoryBudgetIsLeftToTheLevelsAndTheBricks) {
    const TempDir dir;
    // 200 x 60 x 50 samples: a 16-bit copy of 1.1 MiB, level 1's (100 x 30 x 25) 0.14 MiB.
    synth(dir / "s.sgy", {"--inlines", "50", "--crosslines", "60", "--samples", "200"});
    ASSERT_TRUE(exitedWith(run({"convert", (dir / "s.sgy").string(), (dir / "wa").string()}), 0));
    const RunResult r = run({"prepare", (dir / "wa").string(), "--memory", "1", "--json"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json report;
    ASSERT_TRUE(parseJson(r.out, report)) << r.out;
    const auto caches = byName(report);
    const auto& copy = caches.at("quantized_copy");
    EXPECT_TRUE(copy.at("skipped").get<bool>());
    EXPECT_FALSE(copy.at("built").get<bool>());
    EXPECT_NE(copy.at("reason").get<std::string>().find("memory budget (1 MiB)"), std::string::npos)
        << report;
    EXPECT_FALSE(fs::exists(copy.at("file").get<std::string>()));
    // Level 0's frames read the bricked copy instead; the grid is reduced from its bricks.
    for (const char* name :
         {"bricked_copy", "min_max_grid", "level_1", "level_2", "level_3", "slice_copy"}) {
        EXPECT_TRUE(caches.at(name).at("built").get<bool>()) << name;
        EXPECT_FALSE(caches.at(name).at("skipped").get<bool>()) << name;
    }
    EXPECT_EQ(fs::path(caches.at("bricked_copy").at("file").get<std::string>()).filename(),
              "bricks-16.bin");
    EXPECT_TRUE(fs::is_regular_file(caches.at("bricked_copy").at("file").get<std::string>()));
    const RunResult again = run({"prepare", (dir / "wa").string(), "--memory", "1", "--json"});
    json second;
    ASSERT_TRUE(parseJson(again.out, second)) << again;
    for (const auto& [name, cache] : byName(second)) {
        EXPECT_FALSE(cache.at("built").get<bool>()) << name;
    }
    // A render under the same budget reads the bricks at level 0, the same image as the whole
    // copy's under a budget that takes it.
    const RunResult bricked =
        run({"render", (dir / "wa").string(), "-o", (dir / "bricked.png").string(), "--size",
             "160x120", "--memory", "1", "--json"});
    const RunResult whole = run({"render", (dir / "wa").string(), "-o",
                                 (dir / "whole.png").string(), "--size", "160x120", "--json"});
    json fromBricks;
    json fromCopy;
    ASSERT_TRUE(parseJson(bricked.out, fromBricks)) << bricked;
    ASSERT_TRUE(parseJson(whole.out, fromCopy)) << whole;
    EXPECT_EQ(fromBricks.at("level"), 0);
    EXPECT_GT(fromBricks.at("samples_per_frame").get<double>(), 0.0) << "the volume in view";
    EXPECT_EQ(fromCopy.at("level"), 0);
    EXPECT_EQ(readFile(dir / "bricked.png"), readFile(dir / "whole.png"));
    EXPECT_TRUE(fs::is_regular_file(fs::path(caches.at("level_1").at("file").get<std::string>()) /
                                    "quantized-16.bin"));
    const RunResult text = run({"prepare", (dir / "wa").string(), "--memory", "1"});
    EXPECT_TRUE(exitedWith(text, 0)) << text;
    EXPECT_NE(text.out.find("skipped"), std::string::npos) << text.out;

    const RunResult zero = run({"prepare", (dir / "wa").string(), "--memory", "0"});
    EXPECT_TRUE(exitedWith(zero, 2)) << zero;
}

TEST(PrepareCli, BadInputIsRefusedNamingTheFileAndNothingIsWritten) {
    const TempDir dir;
    const RunResult missing = run({"prepare", (dir / "nothere").string()});
    EXPECT_TRUE(exitedWith(missing, 1)) << missing;
    EXPECT_NE(missing.err.find((dir / "nothere").string()), std::string::npos) << missing;
    EXPECT_FALSE(fs::exists(dir / "nothere"));

    const fs::path wa = convertedSurvey(dir);
    fs::resize_file(wa / "volume.vti", fs::file_size(wa / "volume.vti") - 1000);
    const RunResult cut = run({"prepare", wa.string(), "--json"});
    EXPECT_TRUE(exitedWith(cut, 1)) << cut;
    EXPECT_NE(cut.err.find("volume.vti"), std::string::npos) << cut;
    EXPECT_TRUE(cut.out.empty()) << cut;
    EXPECT_FALSE(fs::exists(wa / "cache"));

    const RunResult usage = run({"prepare"});
    EXPECT_TRUE(exitedWith(usage, 2)) << usage;
}

TEST(PrepareCli, ConvertPrepareBuildsTheCacheRightAfter) {
    const TempDir dir;
    synth(dir / "s.sgy", {"--inlines", "12", "--crosslines", "9", "--samples", "33"});
    const RunResult r =
        run({"convert", (dir / "s.sgy").string(), (dir / "wa").string(), "--prepare", "--json"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json report;
    ASSERT_TRUE(parseJson(r.out, report)) << r.out;
    ASSERT_TRUE(report.contains("prepared")) << report;
    const auto caches = byName(report.at("prepared"));
    ASSERT_EQ(caches.size(), 4u);
    for (const auto& [name, cache] : caches) {
        EXPECT_TRUE(cache.at("built").get<bool>()) << name;
        EXPECT_TRUE(fs::exists(cache.at("file").get<std::string>())) << name;
    }
    EXPECT_TRUE(seisview::volume::openWorkArea((dir / "wa").string()).volume.hasSliceCopy());

    const RunResult text =
        run({"convert", (dir / "s.sgy").string(), (dir / "wb").string(), "--prepare"});
    ASSERT_TRUE(exitedWith(text, 0)) << text;
    EXPECT_NE(text.out.find("derived cache prepared"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("slice copy"), std::string::npos) << text.out;
    // Without --prepare, no cache.
    const RunResult plain =
        run({"convert", (dir / "s.sgy").string(), (dir / "wc").string(), "--json"});
    ASSERT_TRUE(exitedWith(plain, 0)) << plain;
    EXPECT_FALSE(fs::exists(dir / "wc" / "cache"));
}

// A preparation that fails after the conversion: the slice copy (the samples again, behind a
// larger header) is the one file larger than the volume file, so a file size limit between the
// two lets the conversion and the ray caster's caches be written and stops the slice copy.
TEST(PrepareCli, ConvertPrepareThatFailsStillReportsTheConversion) {
    const TempDir dir;
    synth(dir / "s.sgy", {"--inlines", "20", "--crosslines", "20", "--samples", "50"});
    const RunResult probe =
        run({"convert", (dir / "s.sgy").string(), (dir / "probe").string(), "--prepare"});
    ASSERT_TRUE(exitedWith(probe, 0)) << probe;
    const auto volumeSize = fs::file_size(dir / "probe" / "volume.vti");
    const auto sliceCopySize =
        fs::file_size(dir / "probe" / "cache" / seisview::volume::kSliceCopyName);
    ASSERT_GT(sliceCopySize, volumeSize) << "no file size limit stops the slice copy alone";

    // The limit and the ignored SIGXFSZ (write fails with EFBIG instead) pass to the child; this
    // process has them only while it starts the child.
    rlimit before{};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &before), 0);
    rlimit limited = before;
    limited.rlim_cur = (volumeSize + sliceCopySize) / 2;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
    const auto previousHandler = std::signal(SIGXFSZ, SIG_IGN);
    seisview::test::Child child = seisview::test::spawn(
        {"convert", (dir / "s.sgy").string(), (dir / "wa").string(), "--prepare", "--json"});
    std::signal(SIGXFSZ, previousHandler);
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &before), 0);
    const RunResult r = seisview::test::finish(child);

    // Exit status 1, as without --json, and the message says the conversion is done.
    EXPECT_TRUE(exitedWith(r, 1)) << r;
    EXPECT_NE(r.err.find("converted, but not prepared"), std::string::npos) << r;
    EXPECT_NE(r.err.find(seisview::volume::kSliceCopyName), std::string::npos) << r;
    // The conversion's report all the same, with the preparation's failure in it.
    json report;
    ASSERT_TRUE(parseJson(r.out, report)) << r;
    EXPECT_EQ(fs::path(report.at("path").get<std::string>()), fs::absolute(dir / "wa"));
    EXPECT_EQ(report.at("inline").at("count"), 20);
    EXPECT_EQ(report.at("missing_traces"), 0);
    EXPECT_FALSE(report.contains("prepared")) << report;
    ASSERT_TRUE(report.contains("prepare_error")) << report;
    const std::string error = report.at("prepare_error").get<std::string>();
    EXPECT_NE(error.find(seisview::volume::kSliceCopyName), std::string::npos) << error;
    EXPECT_NE(r.err.find("converted, but not prepared: " + error), std::string::npos)
        << "standard error and the report name different failures: " << r;
    // The work area is whole: it opens, without a slice copy.
    EXPECT_FALSE(seisview::volume::openWorkArea((dir / "wa").string()).volume.hasSliceCopy());
}

TEST(PrepareCli, HelpListsPrepare) {
    const RunResult r = run({"--help"});
    EXPECT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_NE(r.out.find("prepare"), std::string::npos) << r.out;
}

}  // namespace
