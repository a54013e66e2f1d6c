#include "seisview/segy/Geometry.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "TestSupport.h"
#include "TestSurveys.h"
#include "seisview/segy/Error.h"
#include "seisview/segy/SegyFile.h"

namespace seisview::segy {
namespace {

using test::gridKeys;
using test::TempDir;
using test::TraceKey;
using test::writeSurvey;

Geometry geometryOf(const std::vector<TraceKey>& keys) {
    std::vector<std::int32_t> il, xl, off;
    for (const TraceKey& k : keys) {
        il.push_back(k.inlineNumber);
        xl.push_back(k.crosslineNumber);
        off.push_back(k.offset);
    }
    return inferGeometry(il, xl, off);
}

void expectAxis(const std::optional<LineAxis>& axis, std::int64_t first, std::int64_t last,
                std::int64_t step, std::int64_t count) {
    ASSERT_TRUE(axis.has_value());
    EXPECT_EQ(axis->first, first);
    EXPECT_EQ(axis->last, last);
    EXPECT_EQ(axis->step, step);
    EXPECT_EQ(axis->count, count);
}

TEST(Geometry, FullGridInlineSorted) {
    const Geometry g = geometryOf(gridKeys(100, 1, 4, 300, 1, 6));
    EXPECT_EQ(g.sorting, Sorting::Inline);
    expectAxis(g.inlines, 100, 103, 1, 4);
    expectAxis(g.crosslines, 300, 305, 1, 6);
    EXPECT_TRUE(g.missing.empty());
    EXPECT_TRUE(g.duplicates.empty());
    EXPECT_EQ(g.offsets, 1);
    ASSERT_EQ(g.traceIndexGrid.size(), 24u);
    EXPECT_EQ(g.traceIndexGrid[7], 7);
}

TEST(Geometry, CrosslineSorted) {
    std::vector<TraceKey> keys;
    for (int xl = 10; xl <= 13; ++xl) {
        for (int il = 1; il <= 3; ++il) {
            keys.push_back({il, xl, 0});
        }
    }
    const Geometry g = geometryOf(keys);
    EXPECT_EQ(g.sorting, Sorting::Crossline);
    expectAxis(g.inlines, 1, 3, 1, 3);
    expectAxis(g.crosslines, 10, 13, 1, 4);
    // The grid is inline-major whatever the sorting: inline 2, crossline 11 is trace 4.
    EXPECT_EQ(g.traceIndexGrid[1 * 4 + 1], 4);
}

TEST(Geometry, OneByOneOneByNAndNByOne) {
    const Geometry single = geometryOf({{5, 7, 0}});
    EXPECT_EQ(single.sorting, Sorting::Crossline);  // segyio's name for one trace
    expectAxis(single.inlines, 5, 5, 1, 1);
    expectAxis(single.crosslines, 7, 7, 1, 1);

    const Geometry oneInline = geometryOf(gridKeys(5, 1, 1, 1, 1, 9));
    EXPECT_EQ(oneInline.sorting, Sorting::Inline);
    expectAxis(oneInline.crosslines, 1, 9, 1, 9);

    const Geometry oneCrossline = geometryOf(gridKeys(1, 1, 9, 5, 1, 1));
    EXPECT_EQ(oneCrossline.sorting, Sorting::Crossline);
    expectAxis(oneCrossline.inlines, 1, 9, 1, 9);
}

TEST(Geometry, DecreasingLinesAndStepFour) {
    const Geometry g = geometryOf(gridKeys(1020, -4, 5, 2000, 4, 3));
    EXPECT_EQ(g.sorting, Sorting::Inline);
    expectAxis(g.inlines, 1020, 1004, -4, 5);
    expectAxis(g.crosslines, 2000, 2008, 4, 3);
    EXPECT_TRUE(g.missing.empty());
    EXPECT_EQ(g.inlines->indexOf(1012), 2);
    EXPECT_EQ(g.inlines->indexOf(1013), -1);
}

TEST(Geometry, HolesAndRaggedOutlineAreLocated) {
    std::vector<TraceKey> keys = gridKeys(1, 1, 4, 1, 1, 4);
    keys.erase(keys.begin() + 5);            // inline 2, crossline 2: a hole inside
    keys.erase(keys.end() - 2, keys.end());  // inline 4 ends early: a ragged outline
    const Geometry g = geometryOf(keys);
    EXPECT_EQ(g.sorting, Sorting::Inline);
    expectAxis(g.inlines, 1, 4, 1, 4);
    expectAxis(g.crosslines, 1, 4, 1, 4);
    ASSERT_EQ(g.missing.size(), 3u);
    EXPECT_EQ(g.missing[0].inlineNumber, 2);
    EXPECT_EQ(g.missing[0].crosslineNumber, 2);
    EXPECT_EQ(g.missing[1].inlineNumber, 4);
    EXPECT_EQ(g.missing[1].crosslineNumber, 3);
    EXPECT_EQ(g.traceIndexGrid[5], -1);
}

TEST(Geometry, DuplicatesAreCountedAndLocated) {
    std::vector<TraceKey> keys = gridKeys(1, 1, 3, 1, 1, 3);
    keys.insert(keys.begin() + 5, {2, 3, 0});  // inline 2, crossline 3 twice
    const Geometry g = geometryOf(keys);
    EXPECT_EQ(g.sorting, Sorting::Inline);
    ASSERT_EQ(g.duplicates.size(), 1u);
    EXPECT_EQ(g.duplicates[0].trace, 6);
    EXPECT_EQ(g.duplicates[0].firstTrace, 5);
    EXPECT_EQ(g.duplicates[0].inlineNumber, 2);
    EXPECT_EQ(g.duplicates[0].crosslineNumber, 3);
    EXPECT_FALSE(g.prestack());
}

TEST(Geometry, PrestackGathersAreRecognised) {
    std::vector<TraceKey> keys;
    for (int il = 1; il <= 3; ++il) {
        for (int xl = 1; xl <= 2; ++xl) {
            for (int offset : {100, 200, 300}) {
                keys.push_back({il, xl, offset});
            }
        }
    }
    const Geometry g = geometryOf(keys);
    EXPECT_EQ(g.sorting, Sorting::Inline);
    EXPECT_TRUE(g.prestack());
    EXPECT_EQ(g.offsets, 3);
    EXPECT_EQ(g.offsetValues, (std::vector<std::int64_t>{100, 200, 300}));
    EXPECT_TRUE(g.duplicates.empty());
}

TEST(Geometry, UnstructuredFilesSayWhy) {
    // Every trace at one position: a 2-D line or gathers whose keys are elsewhere.
    std::vector<TraceKey> sameSpot(20, TraceKey{0, 0, 0});
    const Geometry spot = geometryOf(sameSpot);
    EXPECT_EQ(spot.sorting, Sorting::Unstructured);
    EXPECT_FALSE(spot.inlines.has_value());
    EXPECT_NE(spot.unstructuredReason.find("repeat"), std::string::npos);

    // Lines visited back and forth.
    const Geometry zigzag = geometryOf({{1, 1}, {2, 1}, {1, 2}, {2, 2}, {3, 1}});
    EXPECT_EQ(zigzag.sorting, Sorting::Unstructured);
    EXPECT_FALSE(zigzag.unstructuredReason.empty());

    // Wild key values: no grid is allocated for them.
    const Geometry wild = geometryOf({{1, 5}, {2, 7}, {2000000000, 2000000000}});
    EXPECT_EQ(wild.sorting, Sorting::Unstructured);
    EXPECT_NE(wild.unstructuredReason.find("grid positions"), std::string::npos);
}

TEST(Geometry, ReadFromFilesWithOtherKeyBytes) {
    TempDir dir;
    const auto path = dir / "keys.sgy";
    segy::WriterOptions options;
    options.samples = 4;
    segy::SegyWriter writer(path.string(), options);
    const float samples[4] = {1, 2, 3, 4};
    for (int il = 1; il <= 3; ++il) {
        for (int xl = 1; xl <= 2; ++xl) {
            TraceHeaderBytes header = writer.makeTraceHeader();
            header.set(9, 4, il);   // field record
            header.set(21, 4, xl);  // CDP
            writer.writeTrace(header, samples);
        }
    }
    writer.finish();
    const SegyFile file(path.string());
    EXPECT_EQ(inferGeometry(file).sorting, Sorting::Unstructured);
    const Geometry g = inferGeometry(file, {9, 21, 37});
    EXPECT_EQ(g.sorting, Sorting::Inline);
    expectAxis(g.inlines, 1, 3, 1, 3);
    expectAxis(g.crosslines, 1, 2, 1, 2);
    EXPECT_THROW(inferGeometry(file, {238, 193, 37}), SegyError);
}

TEST(Geometry, ScanReportsProgressAndStopsWhenCancelled) {
    TempDir dir;
    const auto path = dir / "progress.sgy";
    segy::WriterOptions options;
    options.samples = 2;
    segy::SegyWriter writer(path.string(), options);
    const float samples[2] = {1, 2};
    constexpr int kInlines = 100;
    constexpr int kCrosslines = 100;  // 10000 traces: reports at 0, 4096, 8192 and the end
    for (int il = 1; il <= kInlines; ++il) {
        for (int xl = 1; xl <= kCrosslines; ++xl) {
            TraceHeaderBytes header = writer.makeTraceHeader();
            header.set(tracebyte::kInline, 4, il);
            header.set(tracebyte::kCrossline, 4, xl);
            writer.writeTrace(header, samples);
        }
    }
    writer.finish();
    const SegyFile file(path.string());
    std::vector<double> heard;
    const Geometry g = inferGeometry(file, {}, [&heard](double fraction) {
        heard.push_back(fraction);
        return true;
    });
    EXPECT_EQ(g.sorting, Sorting::Inline);
    ASSERT_GE(heard.size(), 3u);
    EXPECT_DOUBLE_EQ(heard.front(), 0.0);
    EXPECT_DOUBLE_EQ(heard.back(), 1.0);
    EXPECT_TRUE(std::is_sorted(heard.begin(), heard.end()));
    // Cancelled at the second report: the scan stops there, naming the file.
    int calls = 0;
    try {
        (void)inferGeometry(file, {}, [&calls](double) { return ++calls < 2; });
        ADD_FAILURE() << "a cancelled scan returned";
    } catch (const ScanCancelled& e) {
        EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
    EXPECT_EQ(calls, 2);
}

TEST(Geometry, SharedFilesWithMissingTraces) {
    struct Case {
        const char* name;
        std::size_t missing;
        std::int64_t inlineStep;
    };
    for (const Case& c :
         {Case{"segysak/f3-withdead.sgy", 175, 1}, Case{"seismic-zfp/small_hole.sgy", 1, 1},
          Case{"seismic-zfp/small-irreg-dec.sgy", 1, 2},
          Case{"xtgeo-testdata/ex1_missing_traces_75x71x26.segy", 387, 2}}) {
        SCOPED_TRACE(c.name);
        const auto path = test::sharedData() / "segy" / c.name;
        SEISVIEW_REQUIRE_SHARED(path);
        const Geometry g = inferGeometry(SegyFile(path.string()));
        EXPECT_EQ(g.sorting, Sorting::Inline);
        EXPECT_EQ(g.missing.size(), c.missing);
        EXPECT_EQ(g.inlines->step, c.inlineStep);
        EXPECT_EQ(static_cast<std::int64_t>(g.missing.size()) + g.traceCount,
                  g.inlines->count * g.crosslines->count);
    }
}

}  // namespace
}  // namespace seisview::segy
