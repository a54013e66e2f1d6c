#include "seisview/workarea/Manifest.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "TestSupport.h"
#include "seisview/workarea/AmplitudeHistogram.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkAreaError.h"

namespace seisview::workarea {
namespace {

Manifest sample() {
    Manifest m;
    m.created = "2026-12-14T12:00:00Z";
    m.source.path = "/data/f3.sgy";
    m.source.size = 165060;
    m.source.modificationTimeNs = 1234567890123456789;
    m.source.format = 3;
    m.source.endian = "little";
    m.source.inlineByte = 9;
    m.volume.offset = 512;
    m.inlines = {111, 133, 1, 23};
    m.crosslines = {892, 875, -1, 18};
    m.samples = {75, 4000.0, 4.0, "ms"};
    Coordinates c;
    c.corners = {Corner{111, 892, 1.5, 2.5}, {111, 875, 3, 4}, {133, 875, 5, 6}, {133, 892, 7, 8}};
    c.rotationDeg = 30.5;
    c.inlineSpacing = 25;
    c.crosslineSpacing = 12.5;
    m.coordinates = c;
    m.missingTraces = 7;
    m.statistics = {-10.0, 12.0, 0.5, 3.25, {{0.5, -9.0}, {99.5, 11.0}}, 2, 1, 1000, ""};
    m.statistics.histogramPath = kHistogramName;
    return m;
}

TEST(Manifest, RoundTripsThroughJson) {
    const Manifest m = sample();
    const Manifest back = manifestFromJson(toJson(m), "test");
    EXPECT_EQ(back.source.path, m.source.path);
    EXPECT_EQ(back.source.modificationTimeNs, m.source.modificationTimeNs);
    EXPECT_EQ(back.source.inlineByte, 9);
    EXPECT_EQ(back.volume.offset, 512u);
    EXPECT_EQ(back.volume.axes, m.volume.axes);
    EXPECT_EQ(back.crosslines.step, -1);
    EXPECT_EQ(back.crosslines.first, 892);
    EXPECT_DOUBLE_EQ(back.samples.firstMs, 4.0);
    ASSERT_TRUE(back.coordinates.has_value());
    EXPECT_DOUBLE_EQ(back.coordinates->corners[0].x, 1.5);
    EXPECT_DOUBLE_EQ(back.coordinates->rotationDeg, 30.5);
    EXPECT_EQ(back.missingTraces, 7u);
    ASSERT_EQ(back.statistics.percentiles.size(), 2u);
    EXPECT_DOUBLE_EQ(back.statistics.percentiles[1].first, 99.5);
    EXPECT_DOUBLE_EQ(back.statistics.percentiles[1].second, 11.0);
    EXPECT_EQ(back.statistics.nonFinite, 2u);
    EXPECT_EQ(back.statistics.histogramPath, kHistogramName);
    EXPECT_EQ(back.sampleCount(), 75u * 18 * 23);
}

TEST(Manifest, AnExtractedWorkAreaSaysWhatItWasTakenFrom) {
    Manifest m = sample();
    EXPECT_EQ(nlohmann::json::parse(toJson(m)).count("extracted_from"), 0u);
    m.extractionJson = R"({"work_area":"/areas/big","inlines":[111,120]})";
    const std::string text = toJson(m);
    EXPECT_EQ(nlohmann::json::parse(text)["extracted_from"]["work_area"], "/areas/big");
    const Manifest back = manifestFromJson(text, "test");
    EXPECT_EQ(nlohmann::json::parse(back.extractionJson), nlohmann::json::parse(m.extractionJson));
    auto j = nlohmann::json::parse(text);
    j["extracted_from"] = "/areas/big";
    EXPECT_THROW(manifestFromJson(j.dump(), "test"), WorkAreaError);
}

TEST(Manifest, MalformedManifestsNameTheFile) {
    for (const std::string text : {"", "{", "{\"format_version\": 1}", "[1, 2]"}) {
        try {
            manifestFromJson(text, "/wa/workarea.json");
            ADD_FAILURE() << "parsed: " << text;
        } catch (const WorkAreaError& e) {
            EXPECT_NE(std::string(e.what()).find("/wa/workarea.json"), std::string::npos);
        }
    }
    std::string future = toJson(sample());
    future.replace(future.find("\"format_version\": 2"), 19, "\"format_version\": 99");
    EXPECT_THROW(manifestFromJson(future, "x"), WorkAreaError);
}

TEST(Manifest, BadNumbersAndImpossibleSizesAreRefused) {
    std::string badKey = toJson(sample());
    badKey.replace(badKey.find("\"99.5\""), 6, "\"p99\"");
    EXPECT_THROW(manifestFromJson(badKey, "x"), WorkAreaError);
    std::string huge = toJson(sample());
    huge.replace(huge.find("\"count\": 75"), 11, "\"count\": 1152921504606846986");
    EXPECT_THROW(manifestFromJson(huge, "x"), WorkAreaError);
    std::string negative = toJson(sample());
    negative.replace(negative.find("\"count\": 75"), 11, "\"count\": -75");
    EXPECT_THROW(manifestFromJson(negative, "x"), WorkAreaError);
}

// A kriged grid of 20 x 30 x 10 nodes with its variance beside it.
Manifest krigedSample() {
    Manifest m;
    m.kind = WorkAreaKind::Kriged;
    m.created = "2026-12-14T12:00:00Z";
    m.source = {};
    m.source.path = "/data/wells.csv";
    m.source.size = 4096;
    m.source.modificationTimeNs = 1234567890123456789;
    m.volume.array = "estimate";
    m.volume.offset = 576;
    m.volume.axes = {"x", "y", "z"};
    m.grid = {GridAxis{"x", 1000.0, 50.0, 20, "m"}, GridAxis{"y", 2000.0, -25.0, 30, "m"},
              GridAxis{"z", -100.0, 10.0, 10, ""}};
    m.arrays = {{"variance", "variance.vti", 640, "kriging variance"}};
    m.formations = {{1, "Sand", "#c2b280"}, {2, "Shale", ""}};
    m.krigingJson =
        R"({"method":"ordinary","variogram":{"model":"spherical","range":250.5},"samples":42})";
    m.statistics = {-1.0, 3.0, 0.5, 1.25, {{1.0, -0.9}, {99.0, 2.9}}, 0, 0, 6000, ""};
    return m;
}

// A kriged manifest's text with `from` replaced by `to` (the first occurrence).
std::string krigedWith(const std::string& from, const std::string& to) {
    std::string text = toJson(krigedSample());
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from << " in " << text;
    if (at != std::string::npos) {
        text.replace(at, from.size(), to);
    }
    return text;
}

TEST(Manifest, KrigedWorkAreasRoundTripThroughJson) {
    const Manifest m = krigedSample();
    const std::string text = toJson(m);
    const Manifest back = manifestFromJson(text, "test");
    EXPECT_EQ(back.kind, WorkAreaKind::Kriged);
    EXPECT_EQ(back.formatVersion, kManifestFormatVersion);
    EXPECT_EQ(back.volume.array, "estimate");
    EXPECT_EQ(back.volume.offset, 576u);
    EXPECT_EQ(back.volume.axes, (std::array<std::string, 3>{"x", "y", "z"}));
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(back.grid[i].name, m.grid[i].name);
        EXPECT_DOUBLE_EQ(back.grid[i].first, m.grid[i].first);
        EXPECT_DOUBLE_EQ(back.grid[i].step, m.grid[i].step);
        EXPECT_EQ(back.grid[i].count, m.grid[i].count);
        EXPECT_EQ(back.grid[i].unit, m.grid[i].unit);
    }
    EXPECT_EQ(back.dims(), (std::array<std::int64_t, 3>{20, 30, 10}));
    EXPECT_EQ(back.sampleCount(), 6000u);
    ASSERT_EQ(back.arrays.size(), 1u);
    EXPECT_EQ(back.arrays[0].name, "variance");
    EXPECT_EQ(back.arrays[0].path, "variance.vti");
    EXPECT_EQ(back.arrays[0].offset, 640u);
    EXPECT_EQ(back.arrays[0].description, "kriging variance");
    ASSERT_EQ(back.formations.size(), 2u);
    EXPECT_EQ(back.formations[1].code, 2);
    EXPECT_EQ(back.formations[1].name, "Shale");
    EXPECT_EQ(back.formations[0].colour, "#c2b280");  // the store's colour kept
    EXPECT_EQ(back.formations[1].colour, "");
    EXPECT_EQ(nlohmann::json::parse(back.krigingJson), nlohmann::json::parse(m.krigingJson));
    EXPECT_EQ(back.source.path, "/data/wells.csv");
    EXPECT_EQ(back.source.size, 4096u);
    EXPECT_EQ(back.source.modificationTimeNs, m.source.modificationTimeNs);
    EXPECT_DOUBLE_EQ(back.statistics.max, 3.0);
    EXPECT_EQ(back.statistics.percentiles.size(), 2u);
    EXPECT_TRUE(back.statistics.histogramPath.empty());  // none named, none read
    EXPECT_EQ(toJson(back), text) << "a second round trip changes nothing";

    // As a reader meets it: the kind, the grid with its last nodes, the kriging as an object,
    // and none of the seismic keys.
    const auto j = nlohmann::json::parse(text);
    EXPECT_EQ(j.at("kind"), "kriged");
    EXPECT_EQ(j.at("format_version"), kManifestFormatVersion);
    EXPECT_EQ(j.at("volume").at("shape"), nlohmann::json({20, 30, 10}));
    EXPECT_EQ(j.at("volume").at("axes"), nlohmann::json({"x", "y", "z"}));
    EXPECT_DOUBLE_EQ(j.at("grid").at("x").at("last").get<double>(), 1950.0);
    EXPECT_DOUBLE_EQ(j.at("grid").at("y").at("last").get<double>(), 1275.0);
    EXPECT_EQ(j.at("kriging").at("method"), "ordinary");
    EXPECT_EQ(j.at("kriging").at("variogram").at("range"), 250.5);
    EXPECT_EQ(j.at("formations").size(), 2u);
    for (const char* key : {"inline", "crossline", "samples", "coordinates", "trace_mask",
                            "missing_traces", "duplicate_traces"}) {
        EXPECT_FALSE(j.contains(key)) << key;
    }
    EXPECT_FALSE(j.at("source").contains("scan_options"));
}

TEST(Manifest, KrigedWithoutFormationsOrKrigingDescription) {
    Manifest m = krigedSample();
    m.formations.clear();
    m.arrays.clear();
    m.krigingJson.clear();
    const auto j = nlohmann::json::parse(toJson(m));
    EXPECT_EQ(j.at("formations"), nlohmann::json::array());
    EXPECT_EQ(j.at("arrays"), nlohmann::json::array());
    EXPECT_EQ(j.at("kriging"), nlohmann::json::object());
    const Manifest back = manifestFromJson(toJson(m), "test");
    EXPECT_TRUE(back.formations.empty());
    EXPECT_TRUE(back.arrays.empty());
    EXPECT_EQ(back.krigingJson, "{}");
    m.krigingJson = "[1, 2]";
    EXPECT_THROW(toJson(m), WorkAreaError);
    m.krigingJson = "{\"method\":";
    EXPECT_THROW(toJson(m), WorkAreaError);
}

TEST(Manifest, AManifestWithoutAKindIsSeismic) {
    const std::string text = toJson(sample());
    auto j = nlohmann::ordered_json::parse(text);
    EXPECT_EQ(j.at("kind"), "seismic");
    j.erase("kind");
    const Manifest old = manifestFromJson(j.dump(2), "old");
    EXPECT_EQ(old.kind, WorkAreaKind::Seismic);
    EXPECT_EQ(old.dims(), (std::array<std::int64_t, 3>{75, 18, 23}));
    EXPECT_EQ(toJson(old), text);
}

TEST(Manifest, MalformedKrigedManifestsAreRefusedNamingTheFile) {
    const std::string origin = "/wa/workarea.json";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"\"kind\": \"kriged\"", "\"kind\": \"gravity\""},
        {"\"count\": 20", "\"count\": 0"},
        {"\"count\": 30", "\"count\": -30"},
        {"\"count\": 20", "\"count\": 4611686018427387904"},  // 2^62 x 30 x 10 wraps
        {"\"step\": 50.0", "\"step\": 0.0"},
        {"\"step\": 50.0", "\"step\": null"},   // NaN, as the library writes it
        {"\"step\": 50.0", "\"step\": 1e308"},  // the last node beyond double
        {"\"first\": 1000.0", "\"first\": \"east\""},
        {"\"z\": {", "\"w\": {"},
        {"\"path\": \"variance.vti\"", "\"file\": \"variance.vti\""},
        {"\"name\": \"variance\"", "\"name\": \"\""},
        {"\"offset\": 640", "\"offset\": \"640\""},
        {"\"code\": 1", "\"code\": \"one\""},
        {"\"kriging\": {", "\"kriging\": \"ordinary\", \"unused\": {"},
        {"\"arrays\": [", "\"arrays\": 3, \"x\": ["},
    };
    for (const auto& [from, to] : cases) {
        const std::string text = krigedWith(from, to);
        try {
            manifestFromJson(text, origin);
            ADD_FAILURE() << "parsed with " << to;
        } catch (const WorkAreaError& e) {
            EXPECT_NE(std::string(e.what()).find(origin), std::string::npos) << e.what();
        }
    }
    // One node along x, the volume's shape saying the same: read. The shape saying otherwise
    // (a manifest edited by hand, half of it) is refused.
    auto one = nlohmann::json::parse(krigedWith("\"count\": 20", "\"count\": 1"));
    EXPECT_THROW(manifestFromJson(one.dump(), origin), WorkAreaError);
    one["volume"]["shape"][0] = 1;
    EXPECT_EQ(manifestFromJson(one.dump(), origin).dims()[0], 1);
    one["volume"]["shape"][2] = 11;
    try {
        manifestFromJson(one.dump(), origin);
        ADD_FAILURE() << "parsed with a shape of 1 x 30 x 11";
    } catch (const WorkAreaError& e) {
        EXPECT_NE(std::string(e.what()).find("shape (1 x 30 x 11)"), std::string::npos) << e.what();
    }
}

TEST(Manifest, MissingWorkAreaIsAClearError) {
    test::TempDir dir;
    EXPECT_THROW(readManifest(dir.path().string()), WorkAreaError);
    EXPECT_THROW(readManifest((dir / "nothing").string()), WorkAreaError);
}

TEST(Vti, SamplesStartOnA64ByteBoundary) {
    for (std::int64_t n : {1, 3, 75, 1000, 100000}) {
        const VtiLayout layout =
            vtiLayout({n, 7, 3}, {0.0, 875.0, 111.0}, {4.0, 1.0, -1.0}, "amplitude");
        EXPECT_EQ(layout.dataOffset % kVolumeAlignment, 0u);
        EXPECT_EQ(layout.dataOffset, layout.header.size());
        EXPECT_EQ(layout.dataBytes, 4u * n * 7 * 3);
        std::uint64_t count = 0;
        for (int i = 0; i < 8; ++i) {
            count |= static_cast<std::uint64_t>(
                         static_cast<unsigned char>(layout.header[layout.header.size() - 8 + i]))
                     << (8 * i);
        }
        EXPECT_EQ(count, layout.dataBytes);
        EXPECT_EQ(layout.header[layout.header.size() - 9], '_');
        EXPECT_NE(layout.header.find("header_type=\"UInt64\""), std::string::npos);
        EXPECT_NE(layout.header.find("WholeExtent=\"0 " + std::to_string(n - 1) + " 0 6 0 2\""),
                  std::string::npos);
    }
}

}  // namespace
}  // namespace seisview::workarea
