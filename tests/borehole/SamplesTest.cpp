// Reading borehole samples: the Kimberlina formation tops against the gstat reference samples,
// sample CSVs, bad rows, and coincident samples.
#include "seisview/borehole/Samples.h"
#include "seisview/borehole/Tops.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/TestSupport.h"

namespace sb = seisview::borehole;
using seisview::test::sharedData;
using seisview::test::TempDir;

namespace {

std::string write(const TempDir& dir, const std::string& name, const std::string& text) {
    const auto path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

// The message of the BoreholeError that reading throws (empty, and a failure, if none).
template <typename Read>
sb::BoreholeError errorOf(Read read) {
    try {
        read();
    } catch (const sb::BoreholeError& e) {
        return e;
    }
    ADD_FAILURE() << "no BoreholeError";
    return sb::BoreholeError("", 0, "");
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

std::vector<std::string> splitCsvLine(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream in(line);
    std::string field;
    while (std::getline(in, field, ',')) {
        if (field.size() >= 2 && field.front() == '"' && field.back() == '"') {
            field = field.substr(1, field.size() - 2);
        }
        fields.push_back(field);
    }
    return fields;
}

// A simple reading of the reference CSVs (no quoted commas in them).
std::vector<std::vector<std::string>> readReference(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);  // header
    std::vector<std::vector<std::string>> rows;
    while (std::getline(in, line)) {
        if (!line.empty()) {
            rows.push_back(splitCsvLine(line));
        }
    }
    return rows;
}

}  // namespace

TEST(Samples, KimberlinaTopsAt50mMatchTheReference) {
    const auto tops = sharedData() / "borehole" / "subsurface_kim_ready.csv";
    const auto reference = sharedData() / "borehole" / "gstat-reference" / "kim_samples_50m.csv";
    const auto codes = sharedData() / "borehole" / "gstat-reference" / "kim_formation_codes.csv";
    SEISVIEW_REQUIRE_SHARED(tops);
    SEISVIEW_REQUIRE_SHARED(reference);
    SEISVIEW_REQUIRE_SHARED(codes);

    sb::ReadOptions options;
    options.spacing = 50.0;
    options.coincident = sb::CoincidentPolicy::Fail;  // the recipe's duplicates are gone already
    const sb::SampleSet set = sb::readFormationTops(tops.string(), options);

    const auto expectedCodes = readReference(codes.string());
    ASSERT_EQ(set.formations.size(), expectedCodes.size());
    for (std::size_t i = 0; i < expectedCodes.size(); ++i) {
        EXPECT_EQ(set.formations[i].code, std::stoi(expectedCodes[i][0])) << i;
        EXPECT_EQ(set.formations[i].name, expectedCodes[i][1]) << i;
    }

    const auto expected = readReference(reference.string());
    ASSERT_EQ(set.samples.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
        const sb::Sample& s = set.samples[i];
        ASSERT_GE(s.well, 0);
        EXPECT_EQ(set.wells[static_cast<std::size_t>(s.well)], expected[i][0]) << "row " << i;
        EXPECT_NEAR(s.x, std::stod(expected[i][1]), 1e-7) << "row " << i;
        EXPECT_NEAR(s.y, std::stod(expected[i][2]), 1e-7) << "row " << i;
        EXPECT_NEAR(s.z, std::stod(expected[i][3]), 1e-7) << "row " << i;
        EXPECT_EQ(s.value, std::stod(expected[i][4])) << "row " << i;
    }
    EXPECT_EQ(set.rows, 721u);
    EXPECT_EQ(set.wells.size(), 69u);
    EXPECT_TRUE(set.categorical());
    EXPECT_EQ(set.valueName, "formation");

    // readSamples tells the table by its header.
    const sb::SampleSet again = sb::readSamples(tops.string(), options);
    ASSERT_EQ(again.samples.size(), set.samples.size());
    EXPECT_EQ(again.samples.back().z, set.samples.back().z);
}

TEST(Samples, ReferenceSamplesReadAsAValuesCsv) {
    const auto reference = sharedData() / "borehole" / "gstat-reference" / "kim_samples_50m.csv";
    SEISVIEW_REQUIRE_SHARED(reference);
    // well, x, y, z, code: the one other column is the value, whatever its name.
    const sb::SampleSet set = sb::readSampleCsv(reference.string());
    EXPECT_EQ(set.samples.size(), 4355u);
    EXPECT_EQ(set.valueName, "code");
    EXPECT_EQ(set.wells.size(), 69u);
    EXPECT_EQ(set.wells.front(), "KCL12");
    EXPECT_EQ(set.samples.front().value, 1.0);
    EXPECT_EQ(set.samples.front().line, 2);
    EXPECT_FALSE(set.categorical());
}

TEST(Samples, ValuesCsv) {
    TempDir dir;
    const auto path = write(dir, "v.csv",
                            "\xEF\xBB\xBF X , \"Y\",'z', Porosity ,Well\r\n"
                            "1,2,3,0.25,\"A, north\"\r\n"
                            "+4,5.5,-6e1,.5,B\r\n"
                            "\r\n"
                            "7,8,9,1e-3,\"A, north\"");
    const sb::SampleSet set = sb::readSampleCsv(path);
    ASSERT_EQ(set.samples.size(), 3u);
    EXPECT_EQ(set.valueName, "Porosity");
    EXPECT_EQ(set.rows, 3u);
    ASSERT_EQ(set.wells, (std::vector<std::string>{"A, north", "B"}));
    EXPECT_EQ(set.samples[1].x, 4.0);
    EXPECT_EQ(set.samples[1].z, -60.0);
    EXPECT_EQ(set.samples[1].value, 0.5);
    EXPECT_EQ(set.samples[2].well, 0);
    EXPECT_EQ(set.samples[2].line, 5);
    EXPECT_TRUE(set.notes.empty());
    EXPECT_FALSE(set.categorical());

    const auto named = write(dir, "n.csv", "x,y,z,value\n0,0,0,1\n");
    EXPECT_EQ(sb::readSamples(named).valueName, "value");
    EXPECT_EQ(sb::readSamples(named).samples.at(0).well, -1);
}

TEST(Samples, FormationsCsvCodedByMedianZ) {
    TempDir dir;
    // Median z: sand 50, clay 50 (tie: by name), shale -10, top 100.
    const auto path = write(dir, "f.csv",
                            "x,y,z,formation,name\n"
                            "0,0,-10,shale,w1\n"
                            "0,0,40,sand,w1\n"
                            "0,0,60,sand,w1\n"
                            "0,0,50,clay,w1\n"
                            "0,0,100,top,w1\n"
                            "1,0,-500,shale,w2\n"
                            "1,0,300,shale,w2\n");
    const sb::SampleSet set = sb::readSampleCsv(path);
    ASSERT_TRUE(set.categorical());
    EXPECT_EQ(set.valueName, "formation");
    ASSERT_EQ(set.formations.size(), 4u);
    const std::vector<std::string> order = {"top", "clay", "sand", "shale"};
    for (std::size_t i = 0; i < order.size(); ++i) {
        EXPECT_EQ(set.formations[i].name, order[i]);
        EXPECT_EQ(set.formations[i].code, static_cast<int>(i) + 1);
    }
    const std::vector<double> codes = {4, 3, 3, 2, 1, 4, 4};
    ASSERT_EQ(set.samples.size(), codes.size());
    for (std::size_t i = 0; i < codes.size(); ++i) {
        EXPECT_EQ(set.samples[i].value, codes[i]) << i;
    }
    EXPECT_EQ(set.wells, (std::vector<std::string>{"w1", "w2"}));
}

TEST(Samples, BadRowsNameFileLineAndColumn) {
    struct Case {
        std::string row;
        std::string column;  // named in the message
        std::string why;
    };
    const std::vector<Case> cases = {
        {"1,2,3", "fields", "has 3 fields"},  {"1,2,3,4,5", "fields", "has 5 fields"},
        {"1,abc,3,4", "y", "not a number"},   {"1,2,3x,4", "z", "not a number"},
        {"1,2,3,nan", "grade", "NaN"},        {"1,2,3,NaN", "grade", "NaN"},
        {"inf,2,3,4", "x", "infinite"},       {"1,-Infinity,3,4", "y", "infinite"},
        {"1,2,1e999,4", "z", "out of range"}, {"1,2,,4", "z", "empty"},
        {"1,2,3,\"\"", "grade", "empty"},
    };
    TempDir dir;
    for (const auto& c : cases) {
        // The bad row on line 4, after a quoted field spanning lines 2 and 3.
        const auto path = write(dir, "bad.csv", "x,y,z,grade\n1,2,3,\"4\n\"\n" + c.row + "\n");
        const auto e = errorOf([&] { sb::readSampleCsv(path); });
        EXPECT_EQ(e.path(), path) << c.row;
        EXPECT_EQ(e.line(), 4) << c.row;
        const std::string what = e.what();
        EXPECT_TRUE(contains(what, path + ":4: ")) << what;
        EXPECT_TRUE(contains(what, c.column)) << what;
        EXPECT_TRUE(contains(what, c.why)) << what;
    }
    // An empty formation or well name is a missing field too.
    const auto formation = write(dir, "f.csv", "x,y,z,formation,well\n1,2,3,,w\n");
    EXPECT_TRUE(
        contains(errorOf([&] { sb::readSampleCsv(formation); }).what(), ":2: formation is empty"));
    const auto well = write(dir, "w.csv", "x,y,z,formation,well\n1,2,3,a,\n");
    EXPECT_TRUE(contains(errorOf([&] { sb::readSampleCsv(well); }).what(), ":2: well is empty"));
    // A stray quote is malformed CSV, named by its line.
    const auto quote = write(dir, "q.csv", "x,y,z,v\n1,2,3,4\n1,2\"x,3,4\n");
    EXPECT_EQ(errorOf([&] { sb::readSampleCsv(quote); }).line(), 3);
}

// Names go into well stores and JSON: text that is not UTF-8 (a Latin-1 export) is refused at
// its line, the byte named, in every form of file.
TEST(Samples, TextThatIsNotUtf8IsRefusedAtItsLine) {
    TempDir dir;
    const std::string latin1 =
        write(dir, "latin1.csv", "x,y,z,formation\n1,2,3,sand\n4,5,6,M\xFCller\n");
    const auto e = errorOf([&] { sb::readSampleCsv(latin1); });
    EXPECT_EQ(e.line(), 3);
    EXPECT_TRUE(contains(e.what(), "not UTF-8")) << e.what();
    EXPECT_TRUE(contains(e.what(), "0xFC")) << e.what();
    const std::string tops =
        write(dir, "tops.csv", "name,x,y,altitude,top,base,formation\nB\xE9,1,2,0,0,5,sand\n");
    EXPECT_EQ(errorOf([&] { sb::readTopsTable(tops); }).line(), 2);
    // Real UTF-8, a byte-order mark and all, reads.
    const std::string utf8 =
        write(dir, "utf8.csv", "\xEF\xBB\xBFx,y,z,formation\n1,2,3,M\xC3\xBCller\n");
    EXPECT_EQ(sb::readSampleCsv(utf8).formations.at(0).name, "M\xC3\xBCller");
    // Overlong forms and surrogates are not UTF-8 either.
    for (const char* bad : {"\xC0\xAF", "\xED\xA0\x80", "\xF5\x80\x80\x80", "\xE2\x82"}) {
        const std::string path =
            write(dir, "bad.csv", std::string("x,y,z,formation\n1,2,3,a") + bad + "\n");
        EXPECT_EQ(errorOf([&] { sb::readSampleCsv(path); }).line(), 2) << bad;
    }
}

TEST(Samples, SkipBadRowsCountsThemInANote) {
    TempDir dir;
    const auto path = write(dir, "s.csv",
                            "x,y,z,v\n"
                            "1,2,3,4\n"
                            "1,2,zz,4\n"
                            "5,6,7,8\n"
                            "1,2\n"
                            "1,2,3,inf\n");
    sb::ReadOptions options;
    options.skipBadRows = true;
    const sb::SampleSet set = sb::readSampleCsv(path, options);
    EXPECT_EQ(set.samples.size(), 2u);
    EXPECT_EQ(set.rows, 5u);
    EXPECT_EQ(set.skippedRows, 3u);
    ASSERT_EQ(set.notes.size(), 1u);
    EXPECT_EQ(set.notes[0], "3 rows skipped: first at line 3: z is not a number ('zz')");

    // Nothing good left is still an error.
    const auto allBad = write(dir, "b.csv", "x,y,z,v\n1,2,zz,4\n");
    const auto e = errorOf([&] { sb::readSampleCsv(allBad, options); });
    EXPECT_TRUE(contains(e.what(), "no good data rows")) << e.what();
}

TEST(Samples, CoincidentMeanAveragesIntoTheFirst) {
    TempDir dir;
    const auto path = write(dir, "m.csv",
                            "x,y,z,v\n"
                            "0,0,0,1\n"
                            "5,5,5,10\n"
                            "0,0,-0,2\n"
                            "0,0,0,6\n");
    const sb::SampleSet set = sb::readSampleCsv(path);
    ASSERT_EQ(set.samples.size(), 2u);
    EXPECT_EQ(set.samples[0].value, 3.0);
    EXPECT_EQ(set.samples[0].line, 2);
    EXPECT_EQ(set.samples[1].value, 10.0);
    EXPECT_EQ(set.mergedSamples, 2u);
    ASSERT_EQ(set.notes.size(), 1u);
    EXPECT_TRUE(contains(set.notes[0], "2 coincident samples merged")) << set.notes[0];
}

TEST(Samples, CoincidentWithinTheTolerance) {
    TempDir dir;
    const auto path = write(dir, "t.csv",
                            "x,y,z,v\n"
                            "0,0,0,1\n"
                            "0.05,-0.05,0.05,3\n"
                            "0.2,0,0,7\n");
    sb::ReadOptions options;
    options.coincidentTolerance = 0.1;
    const sb::SampleSet set = sb::readSampleCsv(path, options);
    ASSERT_EQ(set.samples.size(), 2u);
    EXPECT_EQ(set.samples[0].value, 2.0);
    EXPECT_EQ(set.samples[0].x, 0.0);
    EXPECT_EQ(set.samples[1].value, 7.0);
    // Exact comparison by default.
    EXPECT_EQ(sb::readSampleCsv(path).samples.size(), 3u);
}

TEST(Samples, CoincidentFirstKeepsTheFirst) {
    TempDir dir;
    const auto path = write(dir, "f.csv", "x,y,z,v\n0,0,0,1\n0,0,0,2\n1,0,0,3\n");
    sb::ReadOptions options;
    options.coincident = sb::CoincidentPolicy::First;
    const sb::SampleSet set = sb::readSampleCsv(path, options);
    ASSERT_EQ(set.samples.size(), 2u);
    EXPECT_EQ(set.samples[0].value, 1.0);
    EXPECT_EQ(set.mergedSamples, 1u);
    EXPECT_EQ(set.notes.size(), 1u);
}

TEST(Samples, CoincidentFailNamesBothLines) {
    TempDir dir;
    const auto path = write(dir, "f.csv", "x,y,z,v\n0,0,0,1\n1,0,0,3\n0,0,0,2\n");
    sb::ReadOptions options;
    options.coincident = sb::CoincidentPolicy::Fail;
    const auto e = errorOf([&] { sb::readSampleCsv(path, options); });
    EXPECT_EQ(e.line(), 4);
    EXPECT_TRUE(contains(e.what(), "line 2")) << e.what();
}

TEST(Samples, ConflictingFormationsAtOnePointAreAnError) {
    TempDir dir;
    const auto same = write(dir, "s.csv", "x,y,z,formation\n0,0,0,sand\n0,0,0,sand\n1,0,0,clay\n");
    const sb::SampleSet set = sb::readSampleCsv(same);
    EXPECT_EQ(set.samples.size(), 2u);
    EXPECT_EQ(set.mergedSamples, 1u);

    const auto conflict =
        write(dir, "c.csv", "x,y,z,formation\n0,0,0,sand\n1,0,0,clay\n0,0,0,clay\n");
    const auto e = errorOf([&] { sb::readSampleCsv(conflict); });
    EXPECT_EQ(e.line(), 4);
    const std::string what = e.what();
    EXPECT_TRUE(contains(what, "line 2")) << what;
    EXPECT_TRUE(contains(what, "'sand'")) << what;
    EXPECT_TRUE(contains(what, "'clay'")) << what;
}

TEST(Samples, MergeCoincidentOnSamplesNotFromAFile) {
    sb::SampleSet set;
    set.samples = {{0, 0, 0, 1.0, -1, 0}, {0, 0, 0, 2.0, -1, 0}};
    const auto e = errorOf([&] { sb::mergeCoincident(set, sb::CoincidentPolicy::Fail); });
    EXPECT_TRUE(contains(e.what(), "sample 1")) << e.what();
    sb::mergeCoincident(set, sb::CoincidentPolicy::Mean);
    ASSERT_EQ(set.samples.size(), 1u);
    EXPECT_EQ(set.samples[0].value, 1.5);
}

TEST(Samples, EmptyFileIsAnError) {
    TempDir dir;
    const auto empty = write(dir, "e.csv", "");
    EXPECT_TRUE(contains(errorOf([&] { sb::readSamples(empty); }).what(), "empty"));
    const auto headerOnly = write(dir, "h.csv", "x,y,z,v\n\n");
    const auto e = errorOf([&] { sb::readSampleCsv(headerOnly); });
    EXPECT_EQ(e.line(), 0);
    EXPECT_TRUE(contains(e.what(), "no data rows")) << e.what();
}

TEST(Samples, MissingFileIsAnError) {
    TempDir dir;
    const auto path = (dir / "nothing.csv").string();
    const auto e = errorOf([&] { sb::readSamples(path); });
    EXPECT_EQ(e.path(), path);
    EXPECT_TRUE(contains(e.what(), "no such file")) << e.what();
    EXPECT_THROW(sb::readFormationTops(path), sb::BoreholeError);
}

TEST(Samples, UnknownColumnIsNamed) {
    TempDir dir;
    const auto path = write(dir, "u.csv", "x,y,z,value,Colour\n1,2,3,4,red\n");
    const auto e = errorOf([&] { sb::readSampleCsv(path); });
    EXPECT_EQ(e.line(), 1);
    EXPECT_TRUE(contains(e.what(), path)) << e.what();
    EXPECT_TRUE(contains(e.what(), "'Colour'")) << e.what();

    const auto noZ = write(dir, "z.csv", "x,y,value\n1,2,3\n");
    EXPECT_TRUE(contains(errorOf([&] { sb::readSampleCsv(noZ); }).what(), "no z column"));
    const auto both = write(dir, "b.csv", "x,y,z,value,formation\n1,2,3,4,a\n");
    EXPECT_THROW(sb::readSampleCsv(both), sb::BoreholeError);
    const auto twice = write(dir, "t.csv", "x,y,z,X\n1,2,3,4\n");
    EXPECT_TRUE(contains(errorOf([&] { sb::readSampleCsv(twice); }).what(), "two columns"));
}

TEST(Samples, FormationTopsSampledAsTheRecipe) {
    TempDir dir;
    // Depths top + 25 every 50 to the base; an interval shorter than half a spacing gives none;
    // base not below top is skipped; an empty formation is below the last top.
    const auto path = write(dir, "tops.csv",
                            "name,x,y,altitude,top,base,formation,comment\n"
                            "w1,0,0,100,0,125,sand,a\n"
                            "w1,0,0,100,125,140,clay,b\n"
                            "w1,0,0,100,140,140,clay,c\n"
                            "w1,0,0,100,140,165,,d\n"
                            "w2,9,9,0,0,25,sand,e\n");
    sb::ReadOptions options;
    options.spacing = 50.0;
    const sb::SampleSet set = sb::readSamples(path, options);
    ASSERT_EQ(set.formations.size(), 3u);
    EXPECT_EQ(set.formations[0].name, "sand");
    EXPECT_EQ(set.formations[1].name, "clay");
    EXPECT_EQ(set.formations[2].name, "below_last_top");
    const std::vector<double> z = {75, 25, -25, -65, -25};
    ASSERT_EQ(set.samples.size(), z.size());
    for (std::size_t i = 0; i < z.size(); ++i) {
        EXPECT_EQ(set.samples[i].z, z[i]) << i;
    }
    EXPECT_EQ(set.samples[3].value, 3.0);
    EXPECT_EQ(set.samples[3].line, 5);
    EXPECT_EQ(set.wells, (std::vector<std::string>{"w1", "w2"}));
    ASSERT_EQ(set.notes.size(), 1u);
    EXPECT_TRUE(contains(set.notes[0], "1 interval skipped")) << set.notes[0];
    EXPECT_TRUE(contains(set.notes[0], "line 4")) << set.notes[0];

    const auto bad = write(dir, "bad.csv", "name,x,y,altitude,top,base,formation\nw,0,0,x,0,1,a\n");
    EXPECT_TRUE(
        contains(errorOf([&] { sb::readFormationTops(bad); }).what(), ":2: altitude is not"));
}
