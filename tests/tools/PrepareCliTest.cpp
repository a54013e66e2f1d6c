// Tests of `seis prepare` and `seis convert --prepare`: the real binary builds the whole derived
// cache, finds it current the second time, rebuilds a damaged part, refuses bad input without
// writing anything, and `seis export` of one slice is the same bytes from the slice copy.

#include <gtest/gtest.h>

#include <algorithm>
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
    ASSERT_EQ(made.size(), 3u) << first;
    for (const char* name : {"quantized_copy", "min_max_grid", "slice_copy"}) {
        ASSERT_EQ(made.count(name), 1u) << name;
        EXPECT_TRUE(made.at(name).at("built").get<bool>()) << name;
        EXPECT_EQ(made.at(name).at("reason"), "missing") << name;
        EXPECT_TRUE(fs::is_regular_file(made.at(name).at("file").get<std::string>())) << name;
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
    ASSERT_EQ(caches.size(), 3u);
    for (const auto& [name, cache] : caches) {
        EXPECT_TRUE(cache.at("built").get<bool>()) << name;
        EXPECT_TRUE(fs::is_regular_file(cache.at("file").get<std::string>())) << name;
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

TEST(PrepareCli, HelpListsPrepare) {
    const RunResult r = run({"--help"});
    EXPECT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_NE(r.out.find("prepare"), std::string::npos) << r.out;
}

}  // namespace
