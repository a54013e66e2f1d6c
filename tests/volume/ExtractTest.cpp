// Extraction (Extract.h): user ranges to index boxes and their refusals, and every output's
// samples and headers read back against the source work area: a small survey with decreasing
// inlines, a crossline step of 3, two missing traces, map coordinates and a 0.5 ms interval.

#include "seisview/volume/Extract.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "TestSupport.h"
#include "seisview/segy/ByteOrder.h"
#include "seisview/segy/SegyFile.h"
#include "seisview/segy/Writer.h"
#include "seisview/volume/Section.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/AmplitudeTally.h"
#include "seisview/workarea/Converter.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/SurveyMap.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkAreaWriter.h"

namespace seisview::volume {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

// Inlines 1100 down to 1090 (step -2), crosslines 2000 to 2012 (step 3), 40 samples every 500 us
// from 10 ms.
constexpr std::int64_t kInlines = 6, kCrosslines = 5, kSamples = 40;
constexpr std::int64_t kFirstInline = 1100, kInlineStep = -2;
constexpr std::int64_t kFirstCrossline = 2000, kCrosslineStep = 3;
constexpr int kIntervalUs = 500;
constexpr double kFirstMs = 10.0;

bool missing(std::int64_t i, std::int64_t j) {
    return (i == 2 && j == 2) || (i == 5 && j == 4);  // (1096, 2006) and (1090, 2012)
}

float value(std::int64_t i, std::int64_t j, std::int64_t s) {
    return static_cast<float>(100.0 * std::sin(0.3 * static_cast<double>(s) + i) + 7.0 * j +
                              0.001 * s);
}

// CDP X/Y of trace (i, j) in cm: an exact affine grid, so the fit reproduces it.
std::int64_t cdpX(std::int64_t i, std::int64_t j) {
    return 40000000 + i * 1750 + j * 825;
}
std::int64_t cdpY(std::int64_t i, std::int64_t j) {
    return 700000000 - i * 650 + j * 1475;
}

void writeSource(const fs::path& path) {
    segy::WriterOptions options;
    options.format = segy::SampleFormat::Ieee32;
    options.samples = kSamples;
    options.intervalUs = kIntervalUs;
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
            h.set(71, 2, -100);
            h.set(109, 2, static_cast<std::int64_t>(kFirstMs));
            h.set(181, 4, cdpX(i, j));
            h.set(185, 4, cdpY(i, j));
            h.set(189, 4, kFirstInline + i * kInlineStep);
            h.set(193, 4, kFirstCrossline + j * kCrosslineStep);
            writer.writeTrace(h, trace.data());
        }
    }
    writer.finish();
}

class Extract : public ::testing::Test {
  protected:
    void SetUp() override {
        writeSource(dir / "source.sgy");
        workarea::convertToWorkArea((dir / "source.sgy").string(), (dir / "wa").string());
        source = openWorkArea((dir / "wa").string());
    }

    TempDir dir;
    OpenWorkArea source;
};

ExtractRanges seismic(std::optional<Range> inlines, std::optional<Range> crosslines,
                      std::optional<Range> times) {
    ExtractRanges r;
    r.inlines = inlines;
    r.crosslines = crosslines;
    r.times = times;
    return r;
}

// The message of the ExtractError that `f` throws.
template <typename F>
std::string refusal(F f) {
    try {
        f();
    } catch (const ExtractCancelled& e) {
        return std::string("cancelled: ") + e.what();
    } catch (const ExtractError& e) {
        return e.what();
    }
    return "(nothing thrown)";
}

using test::namesIn;

// ---------------------------------------------------------------------------------------------
// Ranges

TEST(ExtractRanges, ParsesEitherOrderAndOneValue) {
    const Range r = parseRange("--inlines", "1010:1000");
    EXPECT_EQ(r.from, 1010.0);
    EXPECT_EQ(r.to, 1000.0);
    const Range one = parseRange("--times", " 12.5 ");
    EXPECT_EQ(one.from, 12.5);
    EXPECT_EQ(one.to, 12.5);
    const Range negative = parseRange("--z", "-30:-90.5");
    EXPECT_EQ(negative.from, -30.0);
    EXPECT_EQ(negative.to, -90.5);
    for (const char* bad : {"", ":", "a:b", "1:2:3", "1:", "10:x", "nan:1", "1e999:2"}) {
        SCOPED_TRACE(bad);
        try {
            parseRange("--crosslines", bad);
            ADD_FAILURE() << "accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("--crosslines"), std::string::npos) << e.what();
        }
    }
}

TEST_F(Extract, RangesSelectTheLinesAndSamplesInsideInEitherOrder) {
    const workarea::Manifest& m = source.manifest;
    ASSERT_EQ(m.inlines.first, 1100);
    ASSERT_EQ(m.inlines.step, -2);
    for (const auto& [from, to] : {std::pair{1096.0, 1092.0}, std::pair{1092.0, 1096.0}}) {
        const ExtractBox box =
            extractBox(m, seismic(Range{from, to}, Range{2009, 2003}, Range{10.5, 12.0}));
        EXPECT_EQ(box.axes[2].first, 2);  // inline 1096
        EXPECT_EQ(box.axes[2].last, 4);   // inline 1092
        EXPECT_EQ(box.axes[1].first, 1);  // crossline 2003
        EXPECT_EQ(box.axes[1].last, 3);   // crossline 2009
        EXPECT_EQ(box.axes[0].first, 1);  // 10.5 ms
        EXPECT_EQ(box.axes[0].last, 4);   // 12 ms
    }
    // Ends between lines or samples take the nodes inside.
    const ExtractBox between =
        extractBox(m, seismic(std::nullopt, Range{2001, 2011}, Range{10.2, 11.9}));
    EXPECT_EQ(between.axes[1].first, 1);
    EXPECT_EQ(between.axes[1].last, 3);
    EXPECT_EQ(between.axes[0].first, 1);
    EXPECT_EQ(between.axes[0].last, 3);
    const ExtractBox whole = extractBox(m, {});
    EXPECT_EQ(whole.axes[2].count(), kInlines);
    EXPECT_EQ(whole.axes[1].count(), kCrosslines);
    EXPECT_EQ(whole.axes[0].count(), kSamples);
    const ExtractBox last =
        extractBox(m, seismic(Range{1090, 1090}, Range{2012, 2012}, Range{29.5, 29.5}));
    EXPECT_EQ(last.axes[2].first, 5);
    EXPECT_EQ(last.axes[1].first, 4);
    EXPECT_EQ(last.axes[0].first, 39);
}

TEST_F(Extract, RangesOutsideTheSurveyAreRefusedNamingTheOptionAndTheSurveysRange) {
    const workarea::Manifest& m = source.manifest;
    const auto message = [&](const ExtractRanges& r) { return refusal([&] { extractBox(m, r); }); };
    const std::string inlines = message(seismic(Range{1102, 1094}, std::nullopt, std::nullopt));
    EXPECT_NE(inlines.find("--inlines 1102:1094"), std::string::npos) << inlines;
    EXPECT_NE(inlines.find("outside the survey's inlines, 1090 to 1100 every 2"), std::string::npos)
        << inlines;
    const std::string crosslines = message(seismic(std::nullopt, Range{1990, 2000}, std::nullopt));
    EXPECT_NE(crosslines.find("--crosslines 1990:2000"), std::string::npos) << crosslines;
    EXPECT_NE(crosslines.find("2000 to 2012 every 3"), std::string::npos) << crosslines;
    const std::string times = message(seismic(std::nullopt, std::nullopt, Range{0, 20}));
    EXPECT_NE(times.find("--times 0:20 ms is outside the survey's times, 10 to 29.5 every 0.5 ms"),
              std::string::npos)
        << times;
    const std::string fraction = message(seismic(Range{1095.5, 1092}, std::nullopt, std::nullopt));
    EXPECT_NE(fraction.find("whole numbers"), std::string::npos) << fraction;
    const std::string none = message(seismic(std::nullopt, Range{2001, 2002}, std::nullopt));
    EXPECT_NE(none.find("--crosslines 2001:2002 holds none of the survey's crosslines"),
              std::string::npos)
        << none;
    ExtractRanges kriged;
    kriged.x = Range{0, 1};
    EXPECT_NE(message(kriged).find("--x, --y and --z are for kriged work areas"),
              std::string::npos);
}

TEST(ExtractRanges, KrigedGridsTakeGridCoordinates) {
    workarea::Manifest m;
    m.kind = workarea::WorkAreaKind::Kriged;
    m.grid = {workarea::GridAxis{"x", 1000.0, 100.0, 20, "m"},
              workarea::GridAxis{"y", 5000.0, 50.0, 16, "m"},
              workarea::GridAxis{"z", -900.0, 30.0, 12, "m"}};
    ExtractRanges r;
    r.x = Range{1450, 1100};
    r.z = Range{-600, -870};
    const ExtractBox box = extractBox(m, r);
    EXPECT_EQ(box.axes[0].first, 1);
    EXPECT_EQ(box.axes[0].last, 4);
    EXPECT_EQ(box.axes[1].count(), 16);
    EXPECT_EQ(box.axes[2].first, 1);
    EXPECT_EQ(box.axes[2].last, 10);
    r.y = Range{4900, 5100};
    const std::string outside = refusal([&] { extractBox(m, r); });
    EXPECT_NE(outside.find("--y 4900:5100 m is outside the grid's y, 5000 to 5750 every 50 m"),
              std::string::npos)
        << outside;
    ExtractRanges seismicOnly;
    seismicOnly.times = Range{0, 100};
    EXPECT_NE(refusal([&] { extractBox(m, seismicOnly); }).find("are for seismic work areas"),
              std::string::npos);
}

TEST_F(Extract, RandomLineNodesParseAndNodesOutsideAreRefused) {
    const auto nodes = parseRandomLine("--random-line", "1100,2000:1090,2012:1095.5,2004");
    ASSERT_EQ(nodes.size(), 3u);
    EXPECT_EQ(nodes[2].inlineNumber, 1095.5);
    EXPECT_EQ(nodes[2].crosslineNumber, 2004.0);
    const auto points = randomLineNodes(source.manifest, nodes);
    EXPECT_EQ(points[0], (IndexPoint{0.0, 0.0, 0.0}));
    EXPECT_EQ(points[1], (IndexPoint{0.0, 4.0, 5.0}));
    EXPECT_DOUBLE_EQ(points[2][2], 2.25);
    EXPECT_DOUBLE_EQ(points[2][1], 4.0 / 3.0);
    for (const char* bad : {"1100,2000:", "1100;2000", "1100,2000,5", "x,2000"}) {
        EXPECT_THROW(parseRandomLine("--random-line", bad), std::invalid_argument) << bad;
    }
    const std::string outside = refusal(
        [&] { randomLineNodes(source.manifest, parseRandomLine("-r", "1100,2000:1102,2003")); });
    EXPECT_NE(outside.find("node 2 (1102,2003) is outside the survey: inlines 1090 to 1100, "
                           "crosslines 2000 to 2012"),
              std::string::npos)
        << outside;
}

// ---------------------------------------------------------------------------------------------
// Outputs

// A box in the middle: inlines 1098..1092, crosslines 2003..2012, samples 3..30 (11.5 ms on, a
// time that needs the time scalar).
ExtractBox middleBox() {
    return {{IndexRange{3, 30}, IndexRange{1, 4}, IndexRange{1, 4}}};
}

TEST_F(Extract, WorkAreaHoldsTheSourcesSamplesExactlyWithItsAxesMaskAndStatistics) {
    const ExtractBox box = middleBox();
    const ExtractResult result = extractToWorkArea(source, box, (dir / "part").string());
    EXPECT_EQ(result.traces, 16);
    EXPECT_EQ(result.deadTraces, 1);  // (1096, 2006); (1090, 2012) is outside the box
    const OpenWorkArea part = openWorkArea(result.path);
    const workarea::Manifest& m = part.manifest;
    EXPECT_EQ(m.inlines.first, 1098);
    EXPECT_EQ(m.inlines.last, 1092);
    EXPECT_EQ(m.inlines.step, -2);
    EXPECT_EQ(m.crosslines.first, 2003);
    EXPECT_EQ(m.crosslines.last, 2012);
    EXPECT_EQ(m.samples.count, 28);
    EXPECT_EQ(m.samples.firstMs, 11.5);
    EXPECT_EQ(m.samples.intervalUs, 500.0);
    ASSERT_EQ(part.volume.dims().samples, 28);
    workarea::AmplitudeTally tally;
    std::uint64_t missingTraces = 0;
    for (std::int64_t k = 0; k < 4; ++k) {
        for (std::int64_t j = 0; j < 4; ++j) {
            const std::int64_t i = k + 1;
            const std::int64_t jj = j + 1;
            const bool present = !missing(i, jj);
            EXPECT_EQ(part.traceMask[static_cast<std::size_t>(k * 4 + j)], present ? 1 : 0);
            missingTraces += present ? 0 : 1;
            for (std::int64_t s = 0; s < 28; ++s) {
                const float expected = present ? value(i, jj, s + 3) : 0.0f;
                ASSERT_EQ(part.volume.at(s, j, k), expected) << s << " " << j << " " << k;
                ASSERT_EQ(part.volume.at(s, j, k), source.volume.at(s + 3, jj, i));
            }
            if (present) {
                tally.add(source.volume.data() + source.volume.index(3, jj, i), 28);
            }
        }
    }
    EXPECT_EQ(m.missingTraces, missingTraces);
    EXPECT_EQ(m.statistics.samples, tally.statistics().samples);
    EXPECT_EQ(m.statistics.min, tally.statistics().min);
    EXPECT_EQ(m.statistics.max, tally.statistics().max);
    EXPECT_DOUBLE_EQ(m.statistics.rms, tally.statistics().rms);
    // The corners are the source's fit at the part's corners: trace (1, 1) is at its CDP X/Y.
    ASSERT_TRUE(m.coordinates.has_value());
    EXPECT_EQ(m.coordinates->corners[0].inlineNumber, 1098);
    EXPECT_EQ(m.coordinates->corners[2].crosslineNumber, 2012);
    EXPECT_NEAR(m.coordinates->corners[0].x, cdpX(1, 1) / 100.0, 1e-6);
    EXPECT_NEAR(m.coordinates->corners[0].y, cdpY(1, 1) / 100.0, 1e-6);
    EXPECT_NEAR(m.coordinates->corners[2].x, cdpX(4, 4) / 100.0, 1e-6);
    EXPECT_NEAR(m.coordinates->corners[3].y, cdpY(4, 1) / 100.0, 1e-6);
    EXPECT_EQ(m.source.path, source.manifest.source.path);
    const auto extraction = nlohmann::json::parse(m.extractionJson);
    EXPECT_EQ(extraction["work_area"], fs::absolute(dir / "wa").lexically_normal().string());
    EXPECT_EQ(extraction["inlines"], nlohmann::json({1098, 1092}));
    EXPECT_EQ(extraction["times"], nlohmann::json({11.5, 25.0}));
    // Exported again in one piece, the part is the same part.
    const ExtractResult again =
        extractToWorkArea(part, ExtractBox::whole(part.volume.dims()), (dir / "again").string());
    const OpenWorkArea copy = openWorkArea(again.path);
    EXPECT_EQ(std::memcmp(copy.volume.data(), part.volume.data(), 28 * 16 * sizeof(float)), 0);
    EXPECT_EQ(copy.traceMask, part.traceMask);
}

TEST_F(Extract, SegyHoldsTheSourcesSamplesWithStandardHeaders) {
    const ExtractBox box = middleBox();
    const fs::path target = dir / "part.sgy";
    const ExtractResult result = extractToSegy(source, box, target.string());
    EXPECT_EQ(result.traces, 16);
    EXPECT_EQ(result.deadTraces, 1);
    EXPECT_TRUE(result.warnings.empty());
    const segy::SegyFile file(target.string());
    EXPECT_EQ(file.format(), segy::SampleFormat::Ieee32);
    EXPECT_EQ(file.endian(), segy::Endian::Big);
    EXPECT_EQ(file.traceCount(), 16);
    EXPECT_EQ(file.samplesPerTrace(), 28);
    EXPECT_EQ(file.sampling().intervalUs, 500.0);
    EXPECT_EQ(file.sampling().firstMs, 11.5);  // delay 115 with the time scalar -10
    EXPECT_EQ(file.traceField(0, 109, 2), 115);
    EXPECT_EQ(file.traceField(0, 215, 2), -10);
    const std::string text = file.textHeader();
    EXPECT_EQ(text.substr(0, 35), "C 1 SEISVIEW EXPORT: A SUB-VOLUME O");
    EXPECT_NE(
        text.find("FROM THE WORK AREA " + fs::absolute(dir / "wa").lexically_normal().string()),
        std::string::npos);
    EXPECT_NE(text.find("INLINES 1098 TO 1092 STEP -2 (4)"), std::string::npos) << text;
    EXPECT_EQ(text.substr(39 * 80, 22), "C40 END TEXTUAL HEADER");
    const std::uint8_t* bytes = file.map().data();
    EXPECT_EQ(segy::readInteger(bytes + 3224, 2, segy::Endian::Big), 5);    // format
    EXPECT_EQ(segy::readInteger(bytes + 3216, 2, segy::Endian::Big), 500);  // interval
    EXPECT_EQ(segy::readInteger(bytes + 3220, 2, segy::Endian::Big), 28);   // samples
    EXPECT_EQ(bytes[3500], 1);                                              // revision 1
    EXPECT_EQ(segy::readInteger(bytes + 3502, 2, segy::Endian::Big), 1);    // fixed length
    std::vector<float> trace(28);
    std::int64_t t = 0;
    for (std::int64_t i = 1; i <= 4; ++i) {
        for (std::int64_t j = 1; j <= 4; ++j, ++t) {
            SCOPED_TRACE(t);
            EXPECT_EQ(file.traceField(t, 189, 4), kFirstInline + i * kInlineStep);
            EXPECT_EQ(file.traceField(t, 193, 4), kFirstCrossline + j * kCrosslineStep);
            EXPECT_EQ(file.traceField(t, 1, 4), t + 1);
            EXPECT_EQ(file.traceField(t, 71, 2), -100);
            EXPECT_EQ(file.traceField(t, 181, 4), cdpX(i, j));
            EXPECT_EQ(file.traceField(t, 185, 4), cdpY(i, j));
            EXPECT_EQ(file.traceField(t, 29, 2), missing(i, j) ? 2 : 1);
            file.readTrace(t, trace.data());
            for (std::int64_t s = 0; s < 28; ++s) {
                ASSERT_EQ(trace[static_cast<std::size_t>(s)],
                          missing(i, j) ? 0.0f : value(i, j, s + 3));
            }
        }
    }
    // Converted again, it is the box of the source, the missing trace missing.
    workarea::convertToWorkArea(target.string(), (dir / "back").string());
    const OpenWorkArea back = openWorkArea((dir / "back").string());
    EXPECT_EQ(back.manifest.missingTraces, 0u);  // a dead trace is a trace
    EXPECT_EQ(back.manifest.inlines.first, 1098);
    EXPECT_EQ(back.manifest.crosslines.step, 3);
    EXPECT_EQ(back.volume.at(27, 3, 3), value(4, 4, 30));
}

TEST_F(Extract, WholeMillisecondStartsNeedNoTimeScalar) {
    ExtractBox box = middleBox();
    box.axes[0] = {4, 10};  // from 12 ms
    const ExtractResult result = extractToSegy(source, box, (dir / "p.sgy").string());
    const segy::SegyFile file(result.path);
    EXPECT_EQ(file.traceField(0, 109, 2), 12);
    EXPECT_EQ(file.traceField(0, 215, 2), 1);
    EXPECT_EQ(file.sampling().firstMs, 12.0);
}

// The numbers of a .vti header's attribute (Origin, Spacing, Direction).
std::vector<double> vtiAttribute(const std::string& header, const std::string& name) {
    const auto at = header.find(" " + name + "=\"");
    if (at == std::string::npos) {
        return {};
    }
    const auto begin = at + name.size() + 3;
    std::istringstream text(header.substr(begin, header.find('"', begin) - begin));
    std::vector<double> values;
    for (double v; text >> v;) {
        values.push_back(v);
    }
    return values;
}

TEST_F(Extract, VtiHoldsTheSourcesSamplesPlacedAsTheWorkAreasVolume) {
    // Inlines 1098..1094, crosslines 2006..2012, from 11.5 ms.
    const ExtractBox box{{IndexRange{3, 30}, IndexRange{2, 4}, IndexRange{1, 3}}};
    const fs::path target = dir / "part.vti";
    const ExtractResult result = extractToVti(source, box, target.string());
    EXPECT_EQ(result.traces, 9);
    // The header's size does not depend on the placement.
    const workarea::VtiLayout layout =
        workarea::vtiLayout({28, 3, 3}, workarea::VolumePlacement{}, "amplitude");
    const std::vector<std::uint8_t> bytes = test::readFile(target);
    ASSERT_EQ(bytes.size(), layout.fileSize());
    const std::string header(bytes.begin(),
                             bytes.begin() + static_cast<std::ptrdiff_t>(layout.header.size()));
    // Placed as the work area's volume, from the box's first sample of its first trace (at its
    // own CDP X/Y: the grid is sheared, so not where the whole's rigid grid would put it), on
    // the map with time down. GeoreferenceTest reads the same through VTK.
    ASSERT_TRUE(source.manifest.placement);
    const workarea::VolumePlacement& whole = *source.manifest.placement;
    const std::vector<double> origin = vtiAttribute(header, "Origin");
    ASSERT_EQ(origin.size(), 3u) << header;
    EXPECT_NEAR(origin[0], static_cast<double>(cdpX(1, 2)) / 100.0, 1e-6);
    EXPECT_NEAR(origin[1], static_cast<double>(cdpY(1, 2)) / 100.0, 1e-6);
    EXPECT_DOUBLE_EQ(origin[2], -11.5);
    EXPECT_EQ(vtiAttribute(header, "Spacing"),
              std::vector<double>(whole.spacing.begin(), whole.spacing.end()));
    const std::vector<double> direction = vtiAttribute(header, "Direction");
    ASSERT_EQ(direction.size(), 9u);
    for (std::size_t i = 0; i < 9; ++i) {
        EXPECT_NEAR(direction[i], whole.direction[i], 1e-12) << i;
    }
    const float* samples = reinterpret_cast<const float*>(bytes.data() + layout.dataOffset);
    std::size_t n = 0;
    for (std::int64_t k = 1; k <= 3; ++k) {
        for (std::int64_t j = 2; j <= 4; ++j) {
            for (std::int64_t s = 3; s <= 30; ++s, ++n) {
                ASSERT_EQ(samples[n], source.volume.at(s, j, k));
            }
        }
    }
    EXPECT_EQ(
        std::string(bytes.end() - static_cast<std::ptrdiff_t>(layout.trailer.size()), bytes.end()),
        layout.trailer);
}

TEST_F(Extract, RandomLineTracesLieOnTheLineWithTheirOwnCoordinates) {
    // Along crossline index 0 from inline 1100 to 1094, then diagonally to (1090, 2012).
    const auto nodes = parseRandomLine("--random-line", "1100,2000:1094,2000:1090,2012");
    const fs::path target = dir / "line.sgy";
    const ExtractResult result =
        extractRandomLine(source, nodes, {0, kSamples - 1}, target.string());
    const segy::SegyFile file(target.string());
    ASSERT_EQ(file.traceCount(), result.traces);
    // 3 steps along the inlines, then 4 along the crosslines (the longer axis of the diagonal).
    ASSERT_EQ(result.traces, 1 + 3 + 4);
    EXPECT_EQ(file.sampling().firstMs, 10.0);
    std::vector<float> trace(kSamples);
    const workarea::SurveyMap map = *workarea::SurveyMap::of(source.manifest);
    for (std::int64_t t = 0; t < result.traces; ++t) {
        SCOPED_TRACE(t);
        const double i = t <= 3 ? static_cast<double>(t) : 3.0 + 2.0 * (t - 3) / 4.0;
        const double j = t <= 3 ? 0.0 : static_cast<double>(t - 3);
        EXPECT_EQ(file.traceField(t, 189, 4), kFirstInline + std::llround(i) * kInlineStep);
        EXPECT_EQ(file.traceField(t, 193, 4), kFirstCrossline + std::llround(j) * kCrosslineStep);
        const workarea::MapPoint p = map.at(i, j);
        EXPECT_EQ(file.traceField(t, 181, 4), std::llround(p.x * 100.0));
        EXPECT_EQ(file.traceField(t, 185, 4), std::llround(p.y * 100.0));
        EXPECT_EQ(file.traceField(t, 5, 4), t + 1);
        // The last trace is on the missing (5, 4); trace 6, between (4, 3) and (5, 3), is not.
        const bool dead = t == 7;
        EXPECT_EQ(file.traceField(t, 29, 2), dead ? 2 : 1);
        file.readTrace(t, trace.data());
        for (std::int64_t s = 0; s < kSamples; ++s) {
            if (dead) {
                ASSERT_EQ(trace[static_cast<std::size_t>(s)], 0.0f);
            } else if (std::floor(i) == i) {  // on a trace: the trace itself
                ASSERT_EQ(trace[static_cast<std::size_t>(s)],
                          value(static_cast<std::int64_t>(i), static_cast<std::int64_t>(j), s));
            } else {  // halfway between two traces of one crossline
                const auto below = static_cast<std::int64_t>(i);
                const double expected = 0.5 * value(below, static_cast<std::int64_t>(j), s) +
                                        0.5 * value(below + 1, static_cast<std::int64_t>(j), s);
                ASSERT_NEAR(trace[static_cast<std::size_t>(s)], expected, 1e-4);
            }
        }
    }
    // The times are cut as a sub-volume's are; one node is a one-trace line.
    const ExtractResult one = extractRandomLine(source, parseRandomLine("-r", "1096,2003"), {2, 5},
                                                (dir / "one.sgy").string());
    EXPECT_EQ(one.traces, 1);
    const segy::SegyFile oneFile(one.path);
    EXPECT_EQ(oneFile.sampling().firstMs, 11.0);
    oneFile.readTrace(0, trace.data());
    EXPECT_EQ(trace[0], value(2, 1, 2));
    EXPECT_EQ(trace[3], value(2, 1, 5));
}

TEST_F(Extract, RefusesTargetsInTheSourceExistingFilesAndKrigedSegy) {
    const ExtractBox box = middleBox();
    const std::string inside = refusal(
        [&] { extractToVti(source, box, (dir / "wa" / "volume.vti").string(), {true}, {}); });
    EXPECT_NE(inside.find("is in the source work area"), std::string::npos) << inside;
    EXPECT_NE(refusal([&] {
                  extractToWorkArea(source, box, (dir / "wa").string(), {true}, {});
              }).find("is in the source work area"),
              std::string::npos);
    EXPECT_NE(refusal([&] {
                  extractToSegy(source, box, (dir / "source.sgy").string(), {true}, {});
              }).find("is the source"),
              std::string::npos);
    test::writeFile(dir / "taken.sgy", {1, 2, 3});
    const std::string taken =
        refusal([&] { extractToSegy(source, box, (dir / "taken.sgy").string()); });
    EXPECT_NE(taken.find("exists: give --force"), std::string::npos) << taken;
    EXPECT_EQ(test::readFile(dir / "taken.sgy"), (std::vector<std::uint8_t>{1, 2, 3}));
    extractToSegy(source, box, (dir / "taken.sgy").string(), {true}, {});
    EXPECT_EQ(segy::SegyFile((dir / "taken.sgy").string()).traceCount(), 16);
    ExtractBox outside = box;
    outside.axes[0].last = kSamples;
    EXPECT_NE(refusal([&] {
                  extractToVti(source, outside, (dir / "x.vti").string());
              }).find("not inside the volume"),
              std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "x.vti"));

    // A kriged work area: .vti and work areas, every array; no SEG-Y, no random line.
    const std::array<std::int64_t, 3> dims = {5, 4, 3};
    {
        workarea::WorkAreaWriter writer((dir / "kriged").string(), false, 0);
        workarea::Manifest m;
        m.kind = workarea::WorkAreaKind::Kriged;
        m.source.path = "/data/wells.csv";
        m.volume.array = "estimate";
        m.volume.axes = {"x", "y", "z"};
        m.grid = {workarea::GridAxis{"x", 1000.0, 100.0, 5, "m"},
                  workarea::GridAxis{"y", 5000.0, 50.0, 4, "m"},
                  workarea::GridAxis{"z", -900.0, 30.0, 3, "m"}};
        m.krigingJson = R"({"method":"ordinary"})";
        std::vector<float> estimate(60);
        std::vector<float> variance(60);
        for (std::size_t n = 0; n < 60; ++n) {
            estimate[n] = static_cast<float>(n) * 0.25f;
            variance[n] = static_cast<float>(n) + 1000.0f;
        }
        const auto layout =
            workarea::vtiLayout(dims, {1000.0, 5000.0, -900.0}, {100.0, 50.0, 30.0}, "estimate");
        writer.addVolume(workarea::kVolumeName, layout).write(0, estimate.data(), 60);
        const auto varianceLayout =
            workarea::vtiLayout(dims, {1000.0, 5000.0, -900.0}, {100.0, 50.0, 30.0}, "variance");
        writer.addVolume("variance.vti", varianceLayout).write(0, variance.data(), 60);
        m.volume.offset = layout.dataOffset;
        m.arrays = {{"variance", "variance.vti", varianceLayout.dataOffset, "kriging variance"}};
        writer.addFile(workarea::kManifestName, workarea::toJson(m));
        writer.commit();
    }
    const OpenWorkArea kriged = openWorkArea((dir / "kriged").string());
    ExtractRanges r;
    r.x = Range{1100, 1300};
    r.z = Range{-870, -840};
    const ExtractBox part = extractBox(kriged.manifest, r);
    EXPECT_NE(refusal([&] {
                  extractToSegy(kriged, part, (dir / "k.sgy").string());
              }).find("is a kriged work area"),
              std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "k.sgy"));
    EXPECT_NE(refusal([&] {
                  extractRandomLine(kriged, std::vector<LineNode>{LineNode{1, 1}}, {0, 0},
                                    (dir / "k.sgy").string());
              }).find("kriged"),
              std::string::npos);
    const ExtractResult area = extractToWorkArea(kriged, part, (dir / "kpart").string());
    const OpenWorkArea kpart = openWorkArea(area.path);
    EXPECT_EQ(kpart.manifest.kind, workarea::WorkAreaKind::Kriged);
    EXPECT_EQ(kpart.manifest.grid[0].first, 1100.0);
    EXPECT_EQ(kpart.manifest.grid[0].count, 3);
    EXPECT_EQ(kpart.manifest.grid[2].first, -870.0);
    EXPECT_EQ(kpart.manifest.grid[2].count, 2);
    EXPECT_EQ(kpart.manifest.krigingJson, kriged.manifest.krigingJson);
    ASSERT_EQ(kpart.arrays.size(), 1u);
    for (std::int64_t k = 0; k < 2; ++k) {
        for (std::int64_t j = 0; j < 4; ++j) {
            for (std::int64_t i = 0; i < 3; ++i) {
                EXPECT_EQ(kpart.volume.at(i, j, k), kriged.volume.at(i + 1, j, k + 1));
                EXPECT_EQ(kpart.arrays[0].second.at(i, j, k),
                          kriged.arrays[0].second.at(i + 1, j, k + 1));
            }
        }
    }
    extractToVti(kriged, part, (dir / "k.vti").string());
    const auto vti = test::readFile(dir / "k.vti");
    const std::string head(vti.begin(), vti.begin() + 600);
    EXPECT_NE(head.find("Origin=\"1100 5000 -870\" Spacing=\"100 50 30\" Direction=\"1 0 0 0 1 0 "
                        "0 0 1\""),
              std::string::npos)
        << head;
    EXPECT_EQ(kpart.manifest.formatVersion, workarea::kManifestFormatVersion);
    ASSERT_TRUE(kpart.manifest.placement);
    EXPECT_EQ(kpart.manifest.placement->origin, (std::array<double, 3>{1100.0, 5000.0, -870.0}));
}

TEST_F(Extract, CancelledExportsLeaveNothing) {
    const ExtractBox box = middleBox();
    const auto before = namesIn(dir.path());
    int calls = 0;
    const ExtractProgress cancelLater = [&](double) { return ++calls < 2; };
    const auto cancelled = [&](auto f) {
        calls = 0;
        const std::string message = refusal(f);
        EXPECT_EQ(message.rfind("cancelled: ", 0), 0u) << message;
        EXPECT_EQ(namesIn(dir.path()), before);
    };
    cancelled([&] { extractToSegy(source, box, (dir / "c.sgy").string(), {}, cancelLater); });
    cancelled([&] { extractToVti(source, box, (dir / "c.vti").string(), {}, cancelLater); });
    cancelled([&] { extractToWorkArea(source, box, (dir / "c").string(), {}, cancelLater); });
    cancelled([&] {
        extractRandomLine(source, std::vector<LineNode>{{1100, 2000}, {1090, 2012}}, {0, 3},
                          (dir / "l.sgy").string(), {}, cancelLater);
    });
    // Reported from 0 to 1.
    std::vector<double> fractions;
    extractToWorkArea(source, box, (dir / "done").string(), {}, [&](double f) {
        fractions.push_back(f);
        return true;
    });
    ASSERT_FALSE(fractions.empty());
    EXPECT_EQ(fractions.front(), 0.0);
    EXPECT_EQ(fractions.back(), 1.0);
    EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
}

TEST(ExtractKinds, ByExtension) {
    TempDir dir;
    EXPECT_EQ(exportKindOf("a/b.sgy"), ExportKind::Segy);
    EXPECT_EQ(exportKindOf("B.SEGY"), ExportKind::Segy);
    EXPECT_EQ(exportKindOf("c.vti"), ExportKind::Vti);
    EXPECT_EQ(exportKindOf("area"), ExportKind::WorkArea);
    fs::create_directory(dir / "old.v1");
    EXPECT_EQ(exportKindOf((dir / "old.v1").string()), ExportKind::WorkArea);
    EXPECT_NE(refusal([] { exportKindOf("x.png"); }).find("not .png"), std::string::npos);
}

TEST(SurveyMapTest, CornersStepsAndTheInverse) {
    workarea::Coordinates c;
    // 11 inlines x 5 crosslines; inline step (3, 4), crossline step (-8, 6).
    c.corners = {workarea::Corner{100, 20, 1000.0, 2000.0},
                 workarea::Corner{100, 24, 968.0, 2024.0}, workarea::Corner{110, 24, 998.0, 2064.0},
                 workarea::Corner{110, 20, 1030.0, 2040.0}};
    const workarea::SurveyMap map(c, 11, 5);
    EXPECT_DOUBLE_EQ(map.inlineStep().x, 3.0);
    EXPECT_DOUBLE_EQ(map.crosslineStep().y, 6.0);
    const workarea::MapPoint p = map.at(2.5, 1.25);
    EXPECT_DOUBLE_EQ(p.x, 1000.0 + 7.5 - 10.0);
    EXPECT_DOUBLE_EQ(p.y, 2000.0 + 10.0 + 7.5);
    const auto back = map.indexAt(p);
    ASSERT_TRUE(back.has_value());
    EXPECT_NEAR((*back)[0], 2.5, 1e-12);
    EXPECT_NEAR((*back)[1], 1.25, 1e-12);
    const workarea::Coordinates part = map.part({100, 110, 1, 11}, {20, 24, 1, 5}, 2, 4, 1, 3);
    EXPECT_EQ(part.corners[1].inlineNumber, 102);
    EXPECT_EQ(part.corners[1].crosslineNumber, 23);
    EXPECT_DOUBLE_EQ(part.corners[2].x, 1000.0 + 12.0 - 24.0);
    EXPECT_FALSE(workarea::SurveyMap(c, 1, 5).indexAt(p).has_value());  // one inline
}

TEST(SurveyMapTest, TheBinGridIsRigidAndKeepsTheCrosslineDirection) {
    workarea::Coordinates c;
    c.corners = {workarea::Corner{100, 20, 1000.0, 2000.0},
                 workarea::Corner{100, 24, 968.0, 2024.0}, workarea::Corner{110, 24, 998.0, 2064.0},
                 workarea::Corner{110, 20, 1030.0, 2040.0}};
    const workarea::BinGrid grid = *workarea::SurveyMap(c, 11, 5).binGrid();
    EXPECT_DOUBLE_EQ(grid.inlineSpacing, 5.0);
    EXPECT_DOUBLE_EQ(grid.crosslineSpacing, 10.0);
    EXPECT_FALSE(grid.mirrored());
    const workarea::MapPoint p = grid.at(2.5, 1.25);  // a regular survey: the affine map
    EXPECT_NEAR(p.x, 1000.0 + 7.5 - 10.0, 1e-9);
    EXPECT_NEAR(p.y, 2000.0 + 10.0 + 7.5, 1e-9);
    EXPECT_NEAR(grid.indexAt(p)[0], 2.5, 1e-12);
    EXPECT_NEAR(grid.indexAt(p)[1], 1.25, 1e-12);

    // Sheared by 1 m over 10 inlines: the crossline direction stays, the inlines square up to it.
    c.corners[3].x += 1.0;
    c.corners[2].x += 1.0;
    const workarea::BinGrid sheared = *workarea::SurveyMap(c, 11, 5).binGrid();
    EXPECT_NEAR(sheared.crosslineDirection.x, -0.8, 1e-12);
    EXPECT_NEAR(sheared.inlineDirection.x * sheared.crosslineDirection.x +
                    sheared.inlineDirection.y * sheared.crosslineDirection.y,
                0.0, 1e-12);
    EXPECT_NEAR(sheared.inlineSpacing, 5.0 + 0.06, 1e-9);  // (3.1, 4) along (0.6, 0.8)

    // Crosslines numbered the other way round: a mirror image of the plan.
    std::swap(c.corners[0], c.corners[1]);
    std::swap(c.corners[2], c.corners[3]);
    EXPECT_TRUE(workarea::SurveyMap(c, 11, 5).binGrid()->mirrored());

    // One crossline: the inlines give the direction; one trace: no grid.
    const workarea::BinGrid line = *workarea::SurveyMap(c, 11, 1).binGrid();
    EXPECT_NEAR(std::hypot(line.inlineDirection.x, line.inlineDirection.y), 1.0, 1e-12);
    EXPECT_FALSE(workarea::SurveyMap(c, 1, 1).binGrid().has_value());
}

}  // namespace
}  // namespace seisview::volume
