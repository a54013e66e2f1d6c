// The well store as a geologist relies on it, the same on an SQLite file and on a PostgreSQL
// server: the schema created and migrated, the shared data imported exactly as its rows say,
// re-imports that update, failed imports that change nothing, and the samples kriging reads.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "Connection.h"
#include "PostgresServer.h"
#include "Schema.h"
#include "TestSupport.h"
#include "seisview/borehole/Tops.h"
#include "seisview/wells/WellStore.h"

namespace seisview::wells {
namespace {

namespace fs = std::filesystem;
using test::sharedData;
using test::TempDir;

fs::path borehole(const std::string& name) {
    return sharedData() / "borehole" / name;
}

bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, ',')) {
        fields.push_back(field);
    }
    if (!line.empty() && line.back() == ',') {
        fields.emplace_back();
    }
    return fields;
}

// The Kimberlina table read plainly (it has no quoted fields), to check the store against.
struct KimRow {
    std::string well, formation;
    double x, y, altitude, top, base;
};
std::vector<KimRow> kimRows() {
    std::ifstream in(borehole("subsurface_kim_ready.csv"));
    std::string line;
    std::getline(in, line);
    const auto header = split(line);
    auto column = [&](const std::string& name) {
        return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) -
                                        header.begin());
    };
    const std::size_t cx = column("x"), cy = column("y"), cname = column("name"),
                      calt = column("altitude"), ctop = column("top"), cbase = column("base"),
                      cform = column("formation");
    std::vector<KimRow> rows;
    while (std::getline(in, line)) {
        const auto f = split(line);
        rows.push_back({f[cname], f[cform].empty() ? "below_last_top" : f[cform], std::stod(f[cx]),
                        std::stod(f[cy]), std::stod(f[calt]), std::stod(f[ctop]),
                        std::stod(f[cbase])});
    }
    return rows;
}

void writeText(const fs::path& path, const std::string& text) {
    std::ofstream(path) << text;
}

// The GemPy striplog wells' heads, as the shared data's README gives them.
const char* kGempyHeads =
    "name,x,y,elevation\nalpha,0,0,0\nbeta,10,10,0\ngamma,12,0,0\nepsilon,20,0,0\n";

class WellStoreTest : public ::testing::TestWithParam<std::string> {
  protected:
    void SetUp() override {
        if (GetParam() == "postgres") {
            std::string why;
            ASSERT_TRUE(test::postgresAvailable(&why)) << why;
            location_ = test::freshDatabaseUri();
        } else {
            location_ = (dir_ / "wells.sqlite").string();
        }
    }
    std::unique_ptr<WellStore> open() { return WellStore::open(location_); }
    std::unique_ptr<detail::Connection> rawConnection() {
        return GetParam() == "postgres" ? detail::openPostgres(location_)
                                        : detail::openSqlite(location_, true);
    }
    void importGempy(WellStore& store) {
        writeText(dir_ / "heads.csv", kGempyHeads);
        store.import(readImportSource((dir_ / "heads.csv").string()));
        for (const char* name : {"alpha", "beta", "gamma", "epsilon"}) {
            SourceOptions options;
            options.striplogName = name;
            store.import(readImportSource(
                borehole(std::string("gempy_striplog/") + name + "_strip.tops").string(), options));
        }
    }

    TempDir dir_;
    std::string location_;
};

INSTANTIATE_TEST_SUITE_P(Backends, WellStoreTest, ::testing::Values("sqlite", "postgres"),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                             return param.param;
                         });

TEST_P(WellStoreTest, NewStoreHasTheCurrentSchema) {
    const auto store = open();
    EXPECT_EQ(store->schemaVersion(), kSchemaVersion);
    EXPECT_EQ(store->postgres(), GetParam() == "postgres");
    auto& c = store->connection();
    for (const char* table :
         {"seisview_schema", "wells", "formations", "tops", "well_values", "imports"}) {
        EXPECT_TRUE(c.tableExists(table)) << table;
    }
    EXPECT_TRUE(store->wells().empty());
    // Opening again finds it as it is.
    EXPECT_EQ(open()->schemaVersion(), kSchemaVersion);
}

TEST_P(WellStoreTest, VersionOneStoreIsMigratedAndKeepsItsWells) {
    {
        auto c = rawConnection();
        detail::createSchemaAt(*c, 1);
        c->beginWrite();
        c->query("INSERT INTO wells (name, x, y, elevation) VALUES ($1, $2, $3, $4)",
                 {std::string("old-1"), 10.5, 20.25, 100.0});
        c->query("INSERT INTO formations (name, code, strat_order, colour) VALUES ($1, 1, 1, $2)",
                 {std::string("sand"), std::string("#1f77b4")});
        c->query(
            "INSERT INTO tops (well_id, seq, formation_id, top_depth, base_depth)"
            " SELECT w.id, 1, f.id, 5, 15 FROM wells w, formations f");
        c->execute("COMMIT");
        EXPECT_FALSE(c->tableExists("imports"));
    }
    const auto store = open();
    EXPECT_EQ(store->schemaVersion(), 2);
    EXPECT_TRUE(store->connection().tableExists("imports"));
    const auto well = store->well("old-1");
    ASSERT_TRUE(well);
    EXPECT_EQ(well->header.x, 10.5);
    EXPECT_EQ(well->header.elevation, 100.0);
    ASSERT_EQ(well->tops.size(), 1u);
    EXPECT_EQ(well->tops[0].formation, "sand");
    EXPECT_EQ(well->tops[0].base, 15.0);
    EXPECT_TRUE(well->source.empty());  // imported before the store recorded imports
    // A migrated store imports as a new one does.
    importGempy(*store);
    EXPECT_EQ(store->wells().size(), 5u);
}

TEST_P(WellStoreTest, NewerSchemaIsRefusedAndLeftAlone) {
    open();
    {
        auto c = rawConnection();
        c->query("UPDATE seisview_schema SET value = '99' WHERE key = 'version'");
    }
    try {
        open();
        FAIL() << "a store of a newer schema opened";
    } catch (const WellStoreError& e) {
        EXPECT_TRUE(contains(e.what(), "newer seisview")) << e.what();
        EXPECT_TRUE(contains(e.what(), "99")) << e.what();
    }
    auto c = rawConnection();
    EXPECT_EQ(detail::storedSchemaVersion(*c), 99);
}

TEST_P(WellStoreTest, ForeignDatabaseIsRefused) {
    {
        auto c = rawConnection();
        c->execute("CREATE TABLE customers (id INTEGER)");
    }
    try {
        open();
        FAIL() << "a database of other tables opened as a store";
    } catch (const WellStoreError& e) {
        EXPECT_TRUE(contains(e.what(), "not a seisview well store")) << e.what();
    }
    auto c = rawConnection();
    EXPECT_FALSE(c->tableExists("wells"));
}

TEST_P(WellStoreTest, KimberlinaTopsAreStoredAsTheirRowsSay) {
    SEISVIEW_REQUIRE_SHARED(borehole("subsurface_kim_ready.csv"));
    const auto store = open();
    const auto report =
        store->import(readImportSource(borehole("subsurface_kim_ready.csv").string()));
    EXPECT_EQ(report.wellsAdded, 69u);
    EXPECT_EQ(report.tops, 721u);
    const auto rows = kimRows();
    ASSERT_EQ(rows.size(), 721u);
    std::map<std::string, std::vector<const KimRow*>> byWell;
    for (const auto& r : rows) {
        byWell[r.well].push_back(&r);
    }
    const auto wells = store->wells();
    ASSERT_EQ(wells.size(), byWell.size());
    for (const auto& summary : wells) {
        const auto& source = byWell.at(summary.header.name);
        EXPECT_EQ(summary.tops, static_cast<std::int64_t>(source.size())) << summary.header.name;
        const auto well = store->well(summary.header.name);
        ASSERT_TRUE(well);
        EXPECT_EQ(well->header.x, source[0]->x);
        EXPECT_EQ(well->header.y, source[0]->y);
        EXPECT_EQ(well->header.elevation, source[0]->altitude);
        ASSERT_EQ(well->tops.size(), source.size());
        for (std::size_t i = 0; i < source.size(); ++i) {
            EXPECT_EQ(well->tops[i].formation, source[i]->formation);
            EXPECT_EQ(well->tops[i].top, source[i]->top);  // bit for bit: the same doubles
            EXPECT_EQ(well->tops[i].base, source[i]->base);
        }
    }
    // Formations: stable codes 1..15, coloured, in stratigraphic order, topo first.
    const auto formations = store->formations();
    ASSERT_EQ(formations.size(), 15u);
    EXPECT_EQ(formations.front().name, "topo");
    for (std::size_t i = 0; i < formations.size(); ++i) {
        EXPECT_EQ(formations[i].order, static_cast<int>(i) + 1);
        EXPECT_EQ(formations[i].colour.size(), 7u);
        EXPECT_EQ(formations[i].colour[0], '#');
    }
}

TEST_P(WellStoreTest, ReimportUpdatesWellsInsteadOfDuplicating) {
    SEISVIEW_REQUIRE_SHARED(borehole("subsurface_kim_ready.csv"));
    const auto store = open();
    const auto data = readImportSource(borehole("subsurface_kim_ready.csv").string());
    store->import(data);
    const auto codes = store->formations();
    // One well's tops changed and re-imported: that well alone changes.
    ImportData changed;
    changed.source = "corrected.csv";
    changed.wells.push_back(data.wells.front());
    changed.wells.front().tops.resize(2);
    changed.wells.front().tops[1].top += 1.5;
    const auto report = store->import(changed);
    EXPECT_EQ(report.wellsAdded, 0u);
    EXPECT_EQ(report.wellsUpdated, 1u);
    const auto wells = store->wells();
    EXPECT_EQ(wells.size(), 69u);
    const auto well = store->well(data.wells.front().header.name);
    ASSERT_EQ(well->tops.size(), 2u);
    EXPECT_EQ(well->tops[1].top, data.wells.front().tops[1].top + 1.5);
    EXPECT_EQ(well->source, "corrected.csv");
    std::int64_t tops = 0;
    for (const auto& w : wells) {
        tops += w.tops;
    }
    EXPECT_EQ(tops, 721 - static_cast<std::int64_t>(data.wells.front().tops.size()) + 2);
    // The whole file again: as at first; formation codes never change.
    store->import(data);
    EXPECT_EQ(store->well(data.wells.front().header.name)->tops.size(),
              data.wells.front().tops.size());
    const auto again = store->formations();
    ASSERT_EQ(again.size(), codes.size());
    for (std::size_t i = 0; i < codes.size(); ++i) {
        EXPECT_EQ(again[i].name, codes[i].name);
        EXPECT_EQ(again[i].code, codes[i].code);
    }
}

TEST_P(WellStoreTest, StriplogsTakeTheirHeadsFromTheStore) {
    SEISVIEW_REQUIRE_SHARED(borehole("gempy_striplog/alpha_strip.tops"));
    const auto store = open();
    importGempy(*store);
    const auto wells = store->wells();
    ASSERT_EQ(wells.size(), 4u);
    const auto epsilon = store->well("epsilon");
    ASSERT_TRUE(epsilon);
    EXPECT_EQ(epsilon->header.x, 20.0);
    EXPECT_EQ(epsilon->header.elevation, 0.0);
    // epsilon lacks evan (a pinch-out); its last top has no base (no total depth known).
    ASSERT_EQ(epsilon->tops.size(), 4u);
    EXPECT_EQ(epsilon->tops[1].formation, "miguel");
    EXPECT_EQ(epsilon->tops[1].base, 75.0);
    EXPECT_EQ(epsilon->tops[2].formation, "brian");
    EXPECT_FALSE(epsilon->tops[3].base);
    std::vector<std::string> order;
    for (const auto& f : store->formations()) {
        order.push_back(f.name);
    }
    EXPECT_EQ(order, (std::vector<std::string>{"overburden", "miguel", "evan", "brian", "dieter"}));
    // A striplog of a well the store does not know, with no position, changes nothing.
    SourceOptions options;
    options.striplogName = "delta";
    const auto before = store->wells().size();
    EXPECT_THROW(store->import(readImportSource(borehole("gempy_striplog/beta_strip.tops").string(),
                                                options)),
                 WellStoreError);
    EXPECT_EQ(store->wells().size(), before);
}

TEST_P(WellStoreTest, FailedImportLeavesTheStoreAsItWas) {
    SEISVIEW_REQUIRE_SHARED(borehole("subsurface_kim_ready.csv"));
    const auto store = open();
    importGempy(*store);
    const auto wellsBefore = store->wells();
    const auto formationsBefore = store->formations();
    // The database refuses the import part way through: a trigger on deep tops.
    auto& c = store->connection();
    if (GetParam() == "postgres") {
        c.execute(
            "CREATE FUNCTION refuse_deep() RETURNS trigger AS $$ BEGIN IF NEW.top_depth > 2000 "
            "THEN RAISE EXCEPTION 'refused by the test'; END IF; RETURN NEW; END $$ LANGUAGE "
            "plpgsql; CREATE TRIGGER refuse_deep BEFORE INSERT ON tops FOR EACH ROW EXECUTE "
            "FUNCTION refuse_deep();");
    } else {
        c.execute(
            "CREATE TRIGGER refuse_deep BEFORE INSERT ON tops WHEN NEW.top_depth > 2000 BEGIN "
            "SELECT RAISE(ABORT, 'refused by the test'); END;");
    }
    try {
        store->import(readImportSource(borehole("subsurface_kim_ready.csv").string()));
        FAIL() << "the import went through";
    } catch (const WellStoreError& e) {
        EXPECT_TRUE(contains(e.what(), "refused by the test")) << e.what();
    }
    const auto wellsAfter = store->wells();
    ASSERT_EQ(wellsAfter.size(), wellsBefore.size());
    for (std::size_t i = 0; i < wellsAfter.size(); ++i) {
        EXPECT_EQ(wellsAfter[i].header.name, wellsBefore[i].header.name);
        EXPECT_EQ(wellsAfter[i].tops, wellsBefore[i].tops);
    }
    EXPECT_EQ(store->formations().size(), formationsBefore.size());
    EXPECT_EQ(detail::asInteger(c.query("SELECT count(*) FROM imports")[0][0]), 5);
}

TEST_P(WellStoreTest, StoredTopsKrigeAsTheFileDoes) {
    SEISVIEW_REQUIRE_SHARED(borehole("subsurface_kim_ready.csv"));
    const auto store = open();
    const std::string path = borehole("subsurface_kim_ready.csv").string();
    store->import(readImportSource(path));
    borehole::ReadOptions read;
    read.spacing = 50.0;
    const auto fromStore = borehole::sampleTops(store->topsTable(), read);
    const auto fromFile = borehole::readFormationTops(path, read);
    ASSERT_EQ(fromStore.samples.size(), fromFile.samples.size());
    for (std::size_t i = 0; i < fromFile.samples.size(); ++i) {
        const auto& a = fromStore.samples[i];
        const auto& b = fromFile.samples[i];
        ASSERT_TRUE(a.x == b.x && a.y == b.y && a.z == b.z && a.value == b.value) << i;
    }
    ASSERT_EQ(fromStore.formations.size(), fromFile.formations.size());
    for (std::size_t i = 0; i < fromFile.formations.size(); ++i) {
        EXPECT_EQ(fromStore.formations[i].name, fromFile.formations[i].name);
        EXPECT_EQ(fromStore.formations[i].code, fromFile.formations[i].code);
    }
    EXPECT_EQ(fromStore.wells, fromFile.wells);
    // The store's colours go with the formations into the kriging (and so to the work area).
    std::map<std::string, std::string> colours;
    for (const auto& f : store->formations()) {
        colours[f.name] = f.colour;
    }
    for (const auto& f : fromStore.formations) {
        EXPECT_EQ(f.colour, colours.at(f.name)) << f.name;
    }
    // Some wells only.
    const auto two = store->topsTable({"KCL12", "11"});
    for (const auto& in : two.intervals) {
        EXPECT_TRUE(in.well == "KCL12" || in.well == "11") << in.well;
    }
    EXPECT_THROW(store->topsTable({"no-such-well"}), WellStoreError);
}

TEST_P(WellStoreTest, ValuesAreStoredDownWellsAndReadAsSamples) {
    const fs::path csv = dir_ / "porosity.csv";
    writeText(csv,
              "well,x,y,z,porosity\nA,100,200,-10,0.25\nA,100,200,-20,0.21\nB,300,200,-15,"
              "0.3\nA,100,200,-30,0.18\n");
    const auto store = open();
    store->import(readImportSource(csv.string()));
    const auto a = store->well("A");
    ASSERT_TRUE(a);
    ASSERT_EQ(a->values.size(), 3u);
    EXPECT_EQ(a->values[2].z, -30.0);
    EXPECT_EQ(a->values[2].value, 0.18);
    EXPECT_EQ(store->properties(), std::vector<std::string>{"porosity"});
    const auto samples = store->samples("porosity");
    EXPECT_EQ(samples.samples.size(), 4u);
    EXPECT_FALSE(samples.categorical());
    EXPECT_THROW(store->samples("permeability"), WellStoreError);

    // Formation samples without a well column: wells by exact x, y, coded as a CSV codes them.
    SEISVIEW_REQUIRE_SHARED(borehole("gempy_tutorial_model_surface_points.csv"));
    const std::string points = borehole("gempy_tutorial_model_surface_points.csv").string();
    store->import(readImportSource(points));
    // The file has points of two formations at one place: both backends keep them all, and
    // read them as samples as the file reads.
    borehole::ReadOptions first;
    first.coincident = borehole::CoincidentPolicy::First;
    const auto fromFile = borehole::readSampleCsv(points, first);
    borehole::ReadOptions keep;
    keep.coincident = borehole::CoincidentPolicy::Keep;
    EXPECT_GT(store->samples("formation", {}, keep).samples.size(), fromFile.samples.size());
    const auto fromStore = store->samples("formation", {}, first);
    ASSERT_TRUE(fromStore.categorical());
    ASSERT_EQ(fromStore.samples.size(), fromFile.samples.size());
    auto key = [](const borehole::SampleSet& set) {
        std::vector<std::tuple<double, double, double, double>> out;
        for (const auto& s : set.samples) {
            out.emplace_back(s.x, s.y, s.z, s.value);
        }
        std::sort(out.begin(), out.end());
        return out;
    };
    EXPECT_EQ(key(fromStore), key(fromFile));
    EXPECT_EQ(fromStore.formations.size(), fromFile.formations.size());
}

// A log down a stored well (its samples a little off the collar) adds values; the collar, from
// the well's head, stays where it is. A new well of the log is placed at its first sample.
TEST_P(WellStoreTest, ALogNeverMovesAStoredCollar) {
    SEISVIEW_REQUIRE_SHARED(borehole("gempy_striplog/alpha_strip.tops"));
    const auto store = open();
    importGempy(*store);
    const fs::path log = dir_ / "gamma-ray.csv";
    writeText(log,
              "well,x,y,z,gr\nalpha,0.4,-0.3,-10,55\nalpha,0.5,-0.2,-20,61\n"
              "zeta,30,5,-10,40\n");
    const auto report = store->import(readImportSource(log.string()));
    EXPECT_EQ(report.wellsUpdated, 1u);
    EXPECT_EQ(report.wellsAdded, 1u);
    const auto alpha = store->well("alpha");
    EXPECT_EQ(alpha->header.x, 0.0);
    EXPECT_EQ(alpha->header.y, 0.0);
    ASSERT_EQ(alpha->values.size(), 2u);
    EXPECT_EQ(alpha->values[0].x, 0.4);
    EXPECT_EQ(alpha->tops.size(), 5u);  // the log leaves the tops alone
    EXPECT_EQ(store->well("zeta")->header.x, 30.0);
}

// A well-head table's bad rows are refused, or skipped and reported when asked.
TEST_P(WellStoreTest, WellHeadsWithBadRows) {
    const fs::path heads = dir_ / "heads.csv";
    writeText(heads, "name,x,y,elevation\nW1,10,20,5\nW2,east,20,5\nW3,30,40,\n");
    EXPECT_THROW(readImportSource(heads.string()), borehole::BoreholeError);
    SourceOptions options;
    options.read.skipBadRows = true;
    const auto data = readImportSource(heads.string(), options);
    EXPECT_EQ(data.rows, 3u);
    EXPECT_EQ(data.skippedRows, 1u);
    ASSERT_EQ(data.notes.size(), 1u);
    EXPECT_TRUE(contains(data.notes[0], "line 3")) << data.notes[0];
    const auto store = open();
    store->import(data);
    EXPECT_EQ(store->wells().size(), 2u);
    EXPECT_FALSE(store->well("W3")->header.elevation);  // empty: unknown
}

TEST_P(WellStoreTest, RemovingAWellRemovesItsTopsAndValues) {
    SEISVIEW_REQUIRE_SHARED(borehole("gempy_striplog/alpha_strip.tops"));
    const auto store = open();
    importGempy(*store);
    EXPECT_TRUE(store->removeWell("beta"));
    EXPECT_FALSE(store->removeWell("beta"));
    EXPECT_FALSE(store->well("beta"));
    EXPECT_EQ(store->wells().size(), 3u);
    EXPECT_EQ(detail::asInteger(store->connection().query("SELECT count(*) FROM tops")[0][0]),
              5 + 5 + 4);
}

// The same store on both backends answers every query the same.
TEST(WellStoreBackends, SqliteAndPostgresAnswerAlike) {
    SEISVIEW_REQUIRE_SHARED(borehole("subsurface_kim_ready.csv"));
    std::string why;
    ASSERT_TRUE(test::postgresAvailable(&why)) << why;
    TempDir dir;
    const auto sqlite = WellStore::open((dir / "w.sqlite").string());
    const auto postgres = WellStore::open(test::freshDatabaseUri());
    const auto data = readImportSource(borehole("subsurface_kim_ready.csv").string());
    sqlite->import(data);
    postgres->import(data);
    const auto a = sqlite->wells();
    const auto b = postgres->wells();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].header.name, b[i].header.name);
        EXPECT_EQ(a[i].header.x, b[i].header.x);
        EXPECT_EQ(a[i].header.elevation, b[i].header.elevation);
        EXPECT_EQ(a[i].tops, b[i].tops);
        EXPECT_EQ(a[i].formations, b[i].formations);
        const auto wa = sqlite->well(a[i].header.name);
        const auto wb = postgres->well(a[i].header.name);
        ASSERT_EQ(wa->tops.size(), wb->tops.size());
        for (std::size_t t = 0; t < wa->tops.size(); ++t) {
            EXPECT_EQ(wa->tops[t].formation, wb->tops[t].formation);
            EXPECT_EQ(wa->tops[t].top, wb->tops[t].top);
            EXPECT_EQ(wa->tops[t].base, wb->tops[t].base);
        }
    }
    const auto fa = sqlite->formations();
    const auto fb = postgres->formations();
    ASSERT_EQ(fa.size(), fb.size());
    for (std::size_t i = 0; i < fa.size(); ++i) {
        EXPECT_EQ(fa[i].name, fb[i].name);
        EXPECT_EQ(fa[i].code, fb[i].code);
        EXPECT_EQ(fa[i].order, fb[i].order);
        EXPECT_EQ(fa[i].colour, fb[i].colour);
    }
}

}  // namespace
}  // namespace seisview::wells
