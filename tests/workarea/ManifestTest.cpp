#include "seisview/workarea/Manifest.h"

#include <gtest/gtest.h>

#include "TestSupport.h"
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
    m.statistics = {-10.0, 12.0, 0.5, 3.25, {{0.5, -9.0}, {99.5, 11.0}}, 2, 1, 1000};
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
    EXPECT_EQ(back.sampleCount(), 75u * 18 * 23);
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
    future.replace(future.find("\"format_version\": 1"), 19, "\"format_version\": 99");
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
