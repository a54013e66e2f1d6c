// Where the volume lies: the placement of format 2's .vti headers and manifests (seismic on the
// map or in line numbers, kriged in grid coordinates), version 1's, and the format versions read.
// GeoreferenceTest checks the same through VTK's reader against real trace headers.

#include "seisview/workarea/VolumePlacement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "TestSupport.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/SurveyMap.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkAreaError.h"
#include "seisview/workarea/WorkAreaWriter.h"

namespace seisview::workarea {
namespace {

constexpr double kPi = 3.14159265358979323846;

// 23 inlines x 18 crosslines, 75 samples every 4 ms from 8 ms; crosslines along azimuth 40
// degrees with 12.5 m bins, inlines clockwise from them with 25 m bins, from (500000, 6000000).
Manifest seismic() {
    Manifest m;
    m.inlines = {111, 133, 1, 23};
    m.crosslines = {892, 875, -1, 18};
    m.samples = {75, 4000.0, 8.0, "ms"};
    const double a = 40.0 * kPi / 180.0;
    const MapPoint xl = {12.5 * std::sin(a), 12.5 * std::cos(a)};
    const MapPoint il = {25.0 * std::cos(a), -25.0 * std::sin(a)};
    const auto at = [&](int i, int j) {
        return MapPoint{500000.0 + i * il.x + j * xl.x, 6000000.0 + i * il.y + j * xl.y};
    };
    Coordinates c;
    const MapPoint p0 = at(0, 0), p1 = at(0, 17), p2 = at(22, 17), p3 = at(22, 0);
    c.corners = {Corner{111, 892, p0.x, p0.y}, Corner{111, 875, p1.x, p1.y},
                 Corner{133, 875, p2.x, p2.y}, Corner{133, 892, p3.x, p3.y}};
    c.rotationDeg = 40.0;
    c.inlineSpacing = 25.0;
    c.crosslineSpacing = 12.5;
    c.unit = "m";
    m.coordinates = c;
    return m;
}

double column(const VolumePlacement& p, int axis, int row) {
    return p.direction[static_cast<std::size_t>(3 * row + axis)];
}

TEST(VolumePlacement, ASeismicSurveyOnTheMapIsItsBinGridWithTimeDown) {
    const Manifest m = seismic();
    const VolumePlacement p = volumePlacement(m);
    EXPECT_EQ(p.frame, PlacementFrame::Map);
    EXPECT_DOUBLE_EQ(p.origin[0], 500000.0);
    EXPECT_DOUBLE_EQ(p.origin[1], 6000000.0);
    EXPECT_DOUBLE_EQ(p.origin[2], -8.0);
    EXPECT_DOUBLE_EQ(p.spacing[0], 4.0);
    EXPECT_NEAR(p.spacing[1], 12.5, 1e-9);
    EXPECT_NEAR(p.spacing[2], 25.0, 1e-9);
    EXPECT_EQ(p.units, (std::array<std::string, 3>{"m", "m", "ms"}));
    // The sample axis points down; the line axes lie flat, as the bin grid's directions.
    EXPECT_EQ(column(p, 0, 0), 0.0);
    EXPECT_EQ(column(p, 0, 1), 0.0);
    EXPECT_EQ(column(p, 0, 2), -1.0);
    const BinGrid grid = *SurveyMap::of(m)->binGrid();
    EXPECT_DOUBLE_EQ(column(p, 1, 0), grid.crosslineDirection.x);
    EXPECT_DOUBLE_EQ(column(p, 1, 1), grid.crosslineDirection.y);
    EXPECT_DOUBLE_EQ(column(p, 2, 0), grid.inlineDirection.x);
    EXPECT_DOUBLE_EQ(column(p, 2, 1), grid.inlineDirection.y);
    EXPECT_EQ(column(p, 1, 2), 0.0);
    EXPECT_EQ(column(p, 2, 2), 0.0);
    // Every corner where the manifest puts it, sample k at -(8 + 4k).
    const std::array<std::array<double, 2>, 4> index = {{{0, 0}, {17, 0}, {17, 22}, {0, 22}}};
    for (std::size_t c = 0; c < 4; ++c) {
        const auto w = p.at({10.0, index[c][0], index[c][1]});
        EXPECT_NEAR(w[0], m.coordinates->corners[c].x, 1e-6) << c;
        EXPECT_NEAR(w[1], m.coordinates->corners[c].y, 1e-6) << c;
        EXPECT_NEAR(w[2], -48.0, 1e-12);
    }
}

TEST(VolumePlacement, WithoutCoordinatesTheLineNumbersAreTheMap) {
    Manifest m = seismic();
    m.coordinates.reset();
    const VolumePlacement p = volumePlacement(m);
    EXPECT_EQ(p.frame, PlacementFrame::LineNumbers);
    EXPECT_EQ(p.origin, (std::array<double, 3>{111.0, 892.0, -8.0}));
    EXPECT_EQ(p.spacing, (std::array<double, 3>{4.0, 1.0, 1.0}));
    EXPECT_EQ(p.direction, (std::array<double, 9>{0, 0, 1, 0, -1, 0, -1, 0, 0}))
        << "x the inline, y the (decreasing) crossline, z down";
    EXPECT_EQ(p.units, (std::array<std::string, 3>{"line", "line", "ms"}));
    const auto w = p.at({2.0, 5.0, 3.0});
    EXPECT_DOUBLE_EQ(w[0], 114.0);
    EXPECT_DOUBLE_EQ(w[1], 887.0);
    EXPECT_DOUBLE_EQ(w[2], -16.0);
}

TEST(VolumePlacement, ASingleTraceLiesAtItsPosition) {
    Manifest m = seismic();
    m.inlines = {111, 111, 1, 1};
    m.crosslines = {892, 892, 1, 1};
    for (Corner& c : m.coordinates->corners) {
        c = {111, 892, 500000.0, 6000000.0};
    }
    m.coordinates->inlineSpacing = m.coordinates->crosslineSpacing = 0.0;
    const VolumePlacement p = volumePlacement(m);
    EXPECT_EQ(p.frame, PlacementFrame::Map);
    EXPECT_EQ(p.origin, (std::array<double, 3>{500000.0, 6000000.0, -8.0}));
    EXPECT_EQ(p.spacing[1], 1.0);
    EXPECT_EQ(column(p, 0, 2), -1.0);
}

TEST(VolumePlacement, AKrigedGridLiesInItsOwnCoordinatesWithZUp) {
    Manifest m;
    m.kind = WorkAreaKind::Kriged;
    m.grid = {GridAxis{"x", 1000.0, 50.0, 20, "m"}, GridAxis{"y", 2000.0, -25.0, 30, "m"},
              GridAxis{"z", -100.0, 10.0, 10, ""}};
    const VolumePlacement p = volumePlacement(m);
    EXPECT_EQ(p.frame, PlacementFrame::Grid);
    EXPECT_EQ(p.origin, (std::array<double, 3>{1000.0, 2000.0, -100.0}));
    EXPECT_EQ(p.spacing, (std::array<double, 3>{50.0, 25.0, 10.0}));
    EXPECT_EQ(p.direction, (std::array<double, 9>{1, 0, 0, 0, -1, 0, 0, 0, 1}));
    EXPECT_EQ(p.units, (std::array<std::string, 3>{"m", "m", ""}));
    EXPECT_EQ(p.at({1.0, 2.0, 3.0}), (std::array<double, 3>{1050.0, 1950.0, -70.0}));
}

TEST(VolumePlacement, Version1HeadersAreInTheSurveysUnits) {
    Manifest m = seismic();
    m.formatVersion = 1;
    const VolumePlacement p = headerPlacement(m);
    EXPECT_EQ(p.frame, PlacementFrame::Survey);
    EXPECT_EQ(p.origin, (std::array<double, 3>{8.0, 892.0, 111.0}));
    EXPECT_EQ(p.spacing, (std::array<double, 3>{4.0, -1.0, 1.0}));
    EXPECT_EQ(p.direction, VolumePlacement{}.direction);
    m.formatVersion = 2;
    EXPECT_EQ(headerPlacement(m).origin, volumePlacement(m).origin);
}

TEST(Manifest, Version2RecordsThePlacementOfItsHeader) {
    const Manifest m = seismic();
    const std::string text = toJson(m);
    const auto j = nlohmann::json::parse(text);
    EXPECT_EQ(j.at("format_version"), 2);
    const auto& placement = j.at("placement");
    EXPECT_EQ(placement.at("frame"), "map");
    EXPECT_EQ(placement.at("origin").size(), 3u);
    EXPECT_EQ(placement.at("spacing").size(), 3u);
    EXPECT_EQ(placement.at("direction").size(), 9u);
    EXPECT_EQ(placement.at("units"), nlohmann::json({"m", "m", "ms"}));
    EXPECT_EQ(j.at("coordinates").at("unit"), "m");

    const Manifest back = manifestFromJson(text, "test");
    ASSERT_TRUE(back.placement);
    const VolumePlacement expected = volumePlacement(m);
    EXPECT_EQ(back.placement->frame, expected.frame);
    EXPECT_EQ(back.placement->origin, expected.origin);
    EXPECT_EQ(back.placement->spacing, expected.spacing);
    EXPECT_EQ(back.placement->direction, expected.direction);
    EXPECT_EQ(back.placement->units, expected.units);
    EXPECT_EQ(back.coordinates->unit, "m");
    EXPECT_EQ(toJson(back), text) << "the recorded placement is written back as read";
}

TEST(Manifest, Version1ManifestsStillRead) {
    Manifest m = seismic();
    m.formatVersion = 1;
    auto j = nlohmann::json::parse(toJson(m));
    EXPECT_EQ(j.count("placement"), 0u) << "version 1 recorded none";
    j["coordinates"].erase("unit");
    const Manifest back = manifestFromJson(j.dump(), "test");
    EXPECT_EQ(back.formatVersion, 1);
    EXPECT_FALSE(back.placement);
    EXPECT_EQ(back.coordinates->unit, "");
    EXPECT_EQ(headerPlacement(back).frame, PlacementFrame::Survey);
    // Made before kriged work areas: no kind, seismic.
    j.erase("kind");
    EXPECT_EQ(manifestFromJson(j.dump(), "test").kind, WorkAreaKind::Seismic);
}

TEST(Manifest, ANewerFormatIsRefusedNamingTheFile) {
    auto j = nlohmann::json::parse(toJson(seismic()));
    for (const int version : {3, 99}) {
        j["format_version"] = version;
        try {
            manifestFromJson(j.dump(), "/areas/wa/workarea.json");
            ADD_FAILURE() << "read version " << version;
        } catch (const WorkAreaError& e) {
            const std::string message = e.what();
            EXPECT_NE(message.find("/areas/wa/workarea.json"), std::string::npos) << message;
            EXPECT_NE(message.find("made by a newer seisview"), std::string::npos) << message;
        }
    }
    j["format_version"] = 0;
    EXPECT_THROW(manifestFromJson(j.dump(), "x"), WorkAreaError);
}

TEST(Manifest, APlacementThatPlacesNothingIsRefused) {
    const auto good = nlohmann::json::parse(toJson(seismic()));
    const auto refused = [&](const std::function<void(nlohmann::json&)>& change) {
        auto j = good;
        change(j);
        try {
            manifestFromJson(j.dump(), "/wa/workarea.json");
            return std::string("read");
        } catch (const WorkAreaError& e) {
            return std::string(e.what());
        }
    };
    const std::vector<std::function<void(nlohmann::json&)>> changes = {
        [](nlohmann::json& j) { j.erase("placement"); },
        [](nlohmann::json& j) { j["placement"]["spacing"][1] = 0.0; },
        [](nlohmann::json& j) { j["placement"]["spacing"][0] = -4.0; },
        [](nlohmann::json& j) { j["placement"]["direction"] = {0, 0, 0, 0, 0, 0, 0, 0, 0}; },
        [](nlohmann::json& j) { j["placement"]["direction"] = {1, 0, 0, 0, 1, 0, 0, 0}; },
        [](nlohmann::json& j) { j["placement"]["origin"][0] = "east"; },
        [](nlohmann::json& j) { j["placement"]["frame"] = "utm"; },
    };
    for (std::size_t c = 0; c < changes.size(); ++c) {
        const std::string message = refused(changes[c]);
        EXPECT_NE(message.find("/wa/workarea.json"), std::string::npos) << c << ": " << message;
    }
}

// The attribute's numbers as VTK parses them.
std::vector<double> attribute(const std::string& header, const std::string& name) {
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

TEST(Vti, TheHeaderCarriesThePlacementAndItsSizeDoesNotDependOnIt) {
    const VolumePlacement placed = volumePlacement(seismic());
    const VtiLayout layout = vtiLayout({75, 18, 23}, placed, "amplitude");
    EXPECT_EQ(layout.dataOffset % kVolumeAlignment, 0u);
    const auto origin = attribute(layout.header, "Origin");
    const auto spacing = attribute(layout.header, "Spacing");
    const auto direction = attribute(layout.header, "Direction");
    ASSERT_EQ(origin.size(), 3u);
    ASSERT_EQ(spacing.size(), 3u);
    ASSERT_EQ(direction.size(), 9u);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(origin[i], placed.origin[i]) << "17 digits read back exactly";
        EXPECT_EQ(spacing[i], placed.spacing[i]);
    }
    for (std::size_t i = 0; i < 9; ++i) {
        EXPECT_EQ(direction[i], placed.direction[i]) << "row-major, as VTK writes it";
    }
    // The widest numbers a double prints take the same header: the converter writes the
    // placement once it has read the traces, over a header written before.
    VolumePlacement widest;
    widest.origin = {-1.2345678901234567e-308, -2.2250738585072014e-308, -1.7976931348623157e308};
    widest.spacing = {1.2345678901234567e-300, 2.2250738585072014e-308, 9.8765432109876543e-100};
    widest.direction.fill(-1.2345678901234567e-307);
    for (const VolumePlacement& p : {VolumePlacement{}, widest}) {
        const VtiLayout other = vtiLayout({75, 18, 23}, p, "amplitude");
        EXPECT_EQ(other.dataOffset, layout.dataOffset);
        EXPECT_EQ(other.header.size(), layout.header.size());
    }
    // Version 1's header: Origin and Spacing only.
    const VtiLayout old =
        vtiLayout({75, 18, 23}, {8.0, 892.0, 111.0}, {4.0, -1.0, 1.0}, "amplitude");
    EXPECT_EQ(attribute(old.header, "Direction").size(), 0u);
    EXPECT_EQ(attribute(old.header, "Spacing"), (std::vector<double>{4.0, -1.0, 1.0}));
}

TEST(WorkAreaWriter, AVolumesHeaderIsReplacedOnlyByOneOfTheSameSize) {
    test::TempDir dir;
    {
        WorkAreaWriter writer((dir / "wa").string(), false, 0);
        const VtiLayout first = vtiLayout({4, 3, 2}, VolumePlacement{}, "a");
        WorkAreaWriter::VolumeFile& volume = writer.addVolume(kVolumeName, first);
        const std::vector<float> samples(24, 2.5f);
        volume.write(0, samples.data(), samples.size());
        const VtiLayout placed = vtiLayout({4, 3, 2}, volumePlacement(seismic()), "a");
        volume.replaceHeader(placed);
        EXPECT_THROW(volume.replaceHeader(vtiLayout({4, 3, 3}, VolumePlacement{}, "a")),
                     WorkAreaError);
        writer.addFile(kManifestName, "{}\n");
        writer.commit();
        const std::vector<std::uint8_t> bytes = test::readFile(dir / "wa" / kVolumeName);
        ASSERT_EQ(bytes.size(), placed.fileSize());
        EXPECT_EQ(std::string(bytes.begin(),
                              bytes.begin() + static_cast<std::ptrdiff_t>(placed.header.size())),
                  placed.header);
        float back = 0.0f;
        std::memcpy(&back, bytes.data() + placed.dataOffset + 23 * 4, 4);
        EXPECT_EQ(back, 2.5f);
    }
}

}  // namespace
}  // namespace seisview::workarea
