// `seis wells` and `seis krige DB` as a user meets them: the real binary importing the shared
// borehole data into an SQLite store and a PostgreSQL server, listing, showing and exporting it,
// refusing bad input with the file and line and leaving the store as it was.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "PostgresServer.h"
#include "SeisProcess.h"
#include "TestSupport.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using seisview::test::containsInsensitive;
using seisview::test::exitedWith;
using seisview::test::parseJson;
using seisview::test::run;
using seisview::test::sharedData;
using seisview::test::TempDir;

fs::path borehole(const std::string& name) {
    return sharedData() / "borehole" / name;
}

json listJson(const std::string& store) {
    const auto r = run({"wells", "list", store, "--json"});
    json out;
    EXPECT_TRUE(exitedWith(r, 0) && parseJson(r.out, out)) << r;
    return out;
}

void importsKimberlinaAndListsIt(const std::string& store) {
    const fs::path kim = borehole("subsurface_kim_ready.csv");
    const auto r = run({"wells", "import", kim.string(), store});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_NE(r.out.find("69 wells (69 added, 0 updated), 721 tops"), std::string::npos) << r.out;
    const json list = listJson(store);
    ASSERT_TRUE(list["wells"].is_array());
    ASSERT_EQ(list["wells"].size(), 69u);
    int tops = 0;
    bool kcl12 = false;
    for (const auto& w : list["wells"]) {
        for (const char* key : {"name", "x", "y", "tops"}) {
            EXPECT_TRUE(w.contains(key)) << key;
        }
        tops += w["tops"].get<int>();
        if (w["name"] == "KCL12") {
            kcl12 = true;
            EXPECT_EQ(w["x"], 303412.0);
            EXPECT_EQ(w["y"], 3913997.0);
            EXPECT_EQ(w["tops"], 9);
        }
    }
    EXPECT_TRUE(kcl12);
    EXPECT_EQ(tops, 721);
    // Again: updated, not duplicated.
    const auto again = run({"wells", "import", kim.string(), store});
    ASSERT_TRUE(exitedWith(again, 0)) << again;
    EXPECT_NE(again.out.find("(0 added, 69 updated)"), std::string::npos) << again.out;
    EXPECT_EQ(listJson(store)["wells"].size(), 69u);
}

TEST(WellsCli, ImportsListsAndShowsAnSqliteStore) {
    SEISVIEW_REQUIRE_SHARED(borehole("subsurface_kim_ready.csv"));
    TempDir dir;
    const std::string store = (dir / "project.sqlite").string();
    importsKimberlinaAndListsIt(store);
    const auto show = run({"wells", "show", store, "KCL12"});
    ASSERT_TRUE(exitedWith(show, 0)) << show;
    for (const char* formation : {"topo", "etchegoin", "macoma", "vedder", "below_last_top"}) {
        EXPECT_NE(show.out.find(formation), std::string::npos) << formation;
    }
    EXPECT_NE(show.out.find("108.71"), std::string::npos) << show.out;  // the collar elevation
    // The store and the file the wrong way round, or a striplog's options on a table: said so.
    const auto swapped = run({"wells", "import", store, (dir / "other.sqlite").string()});
    EXPECT_TRUE(exitedWith(swapped, 1)) << swapped;
    EXPECT_TRUE(containsInsensitive(swapped.err, "is a well store, not a file to import"))
        << swapped.err;
    EXPECT_FALSE(fs::exists(dir / "other.sqlite"));
    const auto misplaced = run({"wells", "import", borehole("subsurface_kim_ready.csv").string(),
                                store, "--well", "KCL12"});
    EXPECT_TRUE(exitedWith(misplaced, 1)) << misplaced;
    EXPECT_TRUE(containsInsensitive(misplaced.err, "for a striplog")) << misplaced.err;
    const auto missing = run({"wells", "show", store, "KCL99"});
    EXPECT_TRUE(exitedWith(missing, 1)) << missing;
    EXPECT_TRUE(containsInsensitive(missing.err, "no well 'KCL99'")) << missing.err;
}

TEST(WellsCli, ImportsIntoAPostgresServer) {
    SEISVIEW_REQUIRE_SHARED(borehole("subsurface_kim_ready.csv"));
    std::string why;
    ASSERT_TRUE(seisview::test::postgresAvailable(&why)) << why;
    const std::string store = seisview::test::freshDatabaseUri();
    importsKimberlinaAndListsIt(store);
    EXPECT_EQ(listJson(store)["backend"], "postgresql");
}

TEST(WellsCli, StriplogsWithTheirPositionsGiven) {
    SEISVIEW_REQUIRE_SHARED(borehole("gempy_striplog/alpha_strip.tops"));
    TempDir dir;
    const std::string store = (dir / "gempy.sqlite").string();
    const auto r = run({"wells", "import", borehole("gempy_striplog/beta_strip.tops").string(),
                        store, "--well", "beta", "--x", "10", "--y", "10", "--elevation", "0",
                        "--total-depth", "160"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    const auto show = run({"wells", "show", store, "beta", "--json"});
    json well;
    ASSERT_TRUE(exitedWith(show, 0) && parseJson(show.out, well)) << show;
    EXPECT_EQ(well["x"], 10.0);
    EXPECT_EQ(well["total_depth"], 160.0);
    ASSERT_EQ(well["tops"].size(), 5u);
    EXPECT_EQ(well["tops"][4]["formation"], "dieter");
    EXPECT_EQ(well["tops"][4]["top"], 130.0);
    EXPECT_EQ(well["tops"][4]["base"], 160.0);  // the total depth
    // The total depth alone, for a well the store places: the last base follows it.
    const auto deeper = run({"wells", "import", borehole("gempy_striplog/beta_strip.tops").string(),
                             store, "--well", "beta", "--total-depth", "175"});
    ASSERT_TRUE(exitedWith(deeper, 0)) << deeper;
    ASSERT_TRUE(parseJson(run({"wells", "show", store, "beta", "--json"}).out, well));
    EXPECT_EQ(well["x"], 10.0);
    EXPECT_EQ(well["total_depth"], 175.0);
    EXPECT_EQ(well["tops"][4]["base"], 175.0);
    // No position and no such well in the store: refused, and a store made for it removed.
    const std::string fresh = (dir / "fresh.sqlite").string();
    const auto refused =
        run({"wells", "import", borehole("gempy_striplog/alpha_strip.tops").string(), fresh});
    EXPECT_TRUE(exitedWith(refused, 1)) << refused;
    EXPECT_TRUE(containsInsensitive(refused.err, "gives no position")) << refused.err;
    EXPECT_FALSE(fs::exists(fresh));
}

TEST(WellsCli, BadRowsAreNamedAndSkippedOnlyWhenAsked) {
    SEISVIEW_REQUIRE_SHARED(borehole("subsurface_kim_ready.csv"));
    TempDir dir;
    const std::string store = (dir / "project.sqlite").string();
    ASSERT_TRUE(
        exitedWith(run({"wells", "import", borehole("gempy_striplog/alpha_strip.tops").string(),
                        store, "--well", "alpha", "--x", "0", "--y", "0", "--elevation", "0"}),
                   0));
    // The Kimberlina table with a top that is not a number on its fifth line.
    std::ifstream in(borehole("subsurface_kim_ready.csv"));
    const fs::path bad = dir / "kim_bad.csv";
    std::ofstream out(bad);
    std::string line;
    std::size_t topColumn = 0;
    for (int n = 1; std::getline(in, line); ++n) {
        std::vector<std::string> fields;
        std::stringstream row(line);
        for (std::string field; std::getline(row, field, ',');) {
            fields.push_back(field);
        }
        if (n == 1) {
            topColumn = static_cast<std::size_t>(std::find(fields.begin(), fields.end(), "top") -
                                                 fields.begin());
        } else if (n == 5) {
            fields.at(topColumn) = "deep";
            line.clear();
            for (const auto& field : fields) {
                line += (line.empty() ? "" : ",") + field;
            }
        }
        out << line << "\n";
    }
    out.close();
    const auto before = seisview::test::fileState(store);
    const auto refused = run({"wells", "import", bad.string(), store});
    EXPECT_TRUE(exitedWith(refused, 1)) << refused;
    EXPECT_NE(refused.err.find("kim_bad.csv:5:"), std::string::npos) << refused.err;
    seisview::test::expectSameState(before, seisview::test::fileState(store), store);
    EXPECT_EQ(listJson(store)["wells"].size(), 1u);

    const auto skipped = run({"wells", "import", bad.string(), store, "--skip-bad-rows"});
    ASSERT_TRUE(exitedWith(skipped, 0)) << skipped;
    EXPECT_NE(skipped.out.find("1 row skipped"), std::string::npos) << skipped.out;
    EXPECT_EQ(listJson(store)["wells"].size(), 70u);
}

TEST(WellsCli, ExportedTopsImportAndKrigeAsTheSource) {
    SEISVIEW_REQUIRE_SHARED(borehole("subsurface_kim_ready.csv"));
    TempDir dir;
    const fs::path kim = borehole("subsurface_kim_ready.csv");
    const std::string store = (dir / "a.sqlite").string();
    ASSERT_TRUE(exitedWith(run({"wells", "import", kim.string(), store}), 0));
    const fs::path csv = dir / "tops.csv";
    const auto exported = run({"wells", "export", store, "-o", csv.string()});
    ASSERT_TRUE(exitedWith(exported, 0)) << exported;
    EXPECT_NE(exported.out.find("721 rows of tops"), std::string::npos) << exported.out;
    // Round trip: the export imported into a second store lists the same.
    const std::string second = (dir / "b.sqlite").string();
    ASSERT_TRUE(exitedWith(run({"wells", "import", csv.string(), second}), 0));
    EXPECT_EQ(listJson(store)["wells"], listJson(second)["wells"]);
    // Kriging from the store, from the file and from the export give the same volume.
    const std::vector<std::string> grid = {"--grid",       "12,12,8", "--method",  "indicator",
                                           "--neighbours", "12",      "--spacing", "50"};
    std::vector<std::string> volumes;
    for (const std::string& source : {store, kim.string(), csv.string()}) {
        const fs::path area = dir / ("area" + std::to_string(volumes.size()));
        std::vector<std::string> args = {"krige", source, area.string()};
        args.insert(args.end(), grid.begin(), grid.end());
        const auto r = run(args);
        ASSERT_TRUE(exitedWith(r, 0)) << r;
        const auto bytes = seisview::test::readFile(area / "volume.vti");
        volumes.emplace_back(bytes.begin(), bytes.end());
    }
    EXPECT_TRUE(volumes[0] == volumes[1]) << "the store's kriging differs from the file's";
    EXPECT_TRUE(volumes[2] == volumes[1]) << "the export's kriging differs from the file's";
    // A well whose tops the store cannot place in z (its head has no elevation) is left out of
    // the whole store's export, and said so; asked for by name, it is an error.
    const fs::path heads = dir / "heads.csv";
    std::ofstream(heads) << "name,x,y,elevation\nNew-1,300000,3930000,\n";
    ASSERT_TRUE(exitedWith(run({"wells", "import", heads.string(), store}), 0));
    ASSERT_TRUE(
        exitedWith(run({"wells", "import", borehole("gempy_striplog/alpha_strip.tops").string(),
                        store, "--well", "New-1"}),
                   0));
    const auto partial = run({"wells", "export", store, "-o", (dir / "tops2.csv").string()});
    ASSERT_TRUE(exitedWith(partial, 0)) << partial;
    EXPECT_NE(partial.out.find("721 rows of tops"), std::string::npos) << partial.out;
    EXPECT_NE(partial.out.find("without a collar elevation left out: 'New-1'"), std::string::npos)
        << partial.out;
    const auto named =
        run({"wells", "export", store, "-o", (dir / "tops3.csv").string(), "--wells", "New-1"});
    EXPECT_TRUE(exitedWith(named, 1)) << named;
    EXPECT_FALSE(fs::exists(dir / "tops3.csv"));
    // Only some wells.
    const auto some = run({"krige", store, (dir / "some").string(), "--grid", "6,6,4", "--wells",
                           "KCL12,11,33XX", "--method", "indicator", "--json"});
    ASSERT_TRUE(exitedWith(some, 0)) << some;
    // --wells on a CSV is a wrong command line.
    const auto wrong = run(
        {"krige", kim.string(), (dir / "wrong").string(), "--grid", "6,6,4", "--wells", "KCL12"});
    EXPECT_TRUE(exitedWith(wrong, 2)) << wrong;
    EXPECT_FALSE(fs::exists(dir / "wrong"));
}

}  // namespace
