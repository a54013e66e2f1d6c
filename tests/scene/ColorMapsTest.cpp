// Colour maps, the default amplitude range, and transfer presets as JSON.

#include <gtest/gtest.h>
#include <vtkLookupTable.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "TestSupport.h"
#include "seisview/scene/ColorMaps.h"
#include "seisview/scene/TransferPresets.h"
#include "seisview/workarea/AmplitudeTally.h"

namespace seisview::scene {
namespace {

void expectColor(const render::Rgb& c, double r, double g, double b) {
    EXPECT_NEAR(c.r, r, 1e-6);
    EXPECT_NEAR(c.g, g, 1e-6);
    EXPECT_NEAR(c.b, b, 1e-6);
}

TEST(ColorMaps, SeismicIsRedWhiteBlue) {
    const render::ColorFunction f = colorFunction({ColorMapName::Seismic, {-2.0, 2.0}});
    expectColor(f.evaluate(-2.0), 1.0, 0.0, 0.0);
    expectColor(f.evaluate(0.0), 1.0, 1.0, 1.0);
    expectColor(f.evaluate(2.0), 0.0, 0.0, 1.0);
    expectColor(f.evaluate(-1.0), 1.0, 0.5, 0.5);
    expectColor(f.evaluate(-50.0), 1.0, 0.0, 0.0);  // clamped outside the range
    expectColor(f.evaluate(50.0), 0.0, 0.0, 1.0);
}

TEST(ColorMaps, GreyAndViridisEnds) {
    expectColor(colorAt(ColorMapName::Grey, 0.0), 0.0, 0.0, 0.0);
    expectColor(colorAt(ColorMapName::Grey, 1.0), 1.0, 1.0, 1.0);
    expectColor(colorAt(ColorMapName::Grey, 0.25), 0.25, 0.25, 0.25);
    expectColor(colorAt(ColorMapName::Viridis, 0.0), 0.267004, 0.004874, 0.329415);
    expectColor(colorAt(ColorMapName::Viridis, 1.0), 0.993248, 0.906157, 0.143936);
    expectColor(colorAt(ColorMapName::Viridis, 0.5), 0.127568, 0.566949, 0.550556);
    // Perceptual: lightness (here, green) rises monotonically.
    double previous = -1.0;
    for (int i = 0; i <= 20; ++i) {
        const double g = colorAt(ColorMapName::Viridis, i / 20.0).g;
        EXPECT_GT(g, previous);
        previous = g;
    }
}

TEST(ColorMaps, LookupTableSpansTheRange) {
    auto table = vtkSmartPointer<vtkLookupTable>::Take(
        newLookupTable({ColorMapName::Seismic, {-10.0, 10.0}}));
    double rgb[3];
    table->GetColor(-10.0, rgb);
    EXPECT_NEAR(rgb[0], 1.0, 0.01);
    EXPECT_NEAR(rgb[1], 0.0, 0.01);
    table->GetColor(10.0, rgb);
    EXPECT_NEAR(rgb[2], 1.0, 0.01);
    EXPECT_NEAR(rgb[0], 0.0, 0.01);
    table->GetColor(-1000.0, rgb);  // clamped, not a special colour
    EXPECT_NEAR(rgb[0], 1.0, 0.01);
    table->GetColor(0.0, rgb);
    EXPECT_GT(rgb[1], 0.98);
    EXPECT_EQ(table->GetOpacity(3.0), 1.0);
}

TEST(ColorMaps, Names) {
    for (ColorMapName name : allColorMaps()) {
        EXPECT_EQ(colorMapFromName(colorMapName(name)), name);
    }
    EXPECT_EQ(colorMapFromName("gray"), ColorMapName::Grey);
    EXPECT_FALSE(colorMapFromName("jet"));
}

workarea::AmplitudeHistogram histogramOf(const std::vector<float>& values) {
    workarea::AmplitudeTally tally;
    tally.add(values.data(), values.size());
    return tally.histogram();
}

// The magnitude below which `percent` of the values' magnitudes lie, from the sorted values.
double exactClip(const std::vector<float>& values, double percent) {
    std::vector<double> magnitudes;
    for (float v : values) {
        magnitudes.push_back(std::fabs(v));
    }
    std::sort(magnitudes.begin(), magnitudes.end());
    const double rank = percent / 100.0 * static_cast<double>(magnitudes.size());
    return magnitudes[static_cast<std::size_t>(std::max(std::ceil(rank), 1.0)) - 1];
}

TEST(AmplitudeRange, SymmetricAtAnyPercentileOfTheMagnitudes) {
    // -1000 .. 999 and one spike: the clip follows the percentile, not the spike.
    std::vector<float> values;
    for (int i = -1000; i < 1000; ++i) {
        values.push_back(static_cast<float>(i) + 0.25f);
    }
    values.push_back(-1e6f);
    const workarea::AmplitudeHistogram h = histogramOf(values);
    for (double p : {50.0, 90.0, 97.3, 98.0, 99.0, 99.9}) {
        const AmplitudeRange r = defaultAmplitudeRange(h, p);
        const double exact = exactClip(values, p);
        EXPECT_NEAR(r.high, exact, exact * workarea::AmplitudeHistogram::kResolution) << p;
        EXPECT_EQ(r.low, -r.high) << p;
    }
    EXPECT_EQ(defaultAmplitudeRange(h).high, defaultAmplitudeRange(h, kDefaultClipPercentile).high);
    EXPECT_EQ(defaultAmplitudeRange(h, 100.0).high, 1e6);
    // All negative: still symmetric about zero.
    const AmplitudeRange negative = defaultAmplitudeRange(histogramOf({-5.0f, -4.0f, -3.0f}), 50);
    EXPECT_NEAR(negative.high, 4.0, 4.0 * workarea::AmplitudeHistogram::kResolution);
    EXPECT_EQ(negative.low, -negative.high);
}

TEST(AmplitudeRange, ZerosAndDeadTraces) {
    EXPECT_EQ(defaultAmplitudeRange(workarea::AmplitudeHistogram()).high, 1.0);
    EXPECT_EQ(defaultAmplitudeRange(histogramOf(std::vector<float>(100, 0.0f))).high, 1.0);
    // Mostly dead: the few live samples set the range rather than a clip at zero.
    std::vector<float> mostlyDead(1000, 0.0f);
    mostlyDead[3] = 40.0f;
    mostlyDead[7] = -60.0f;
    EXPECT_EQ(defaultAmplitudeRange(histogramOf(mostlyDead)).high, 60.0);
}

TEST(TransferPresets, BuiltInsMapOntoTheRange) {
    const auto strong = builtInPreset("seismic-strong");
    ASSERT_TRUE(strong);
    const render::TransferFunction t = makeTransferFunction(*strong, {-4.0, 4.0}, 2.0);
    EXPECT_NEAR(t.opacity.evaluate(-4.0), 0.8, 1e-12);
    EXPECT_NEAR(t.opacity.evaluate(4.0), 0.8, 1e-12);
    EXPECT_NEAR(t.opacity.evaluate(0.0), 0.0, 1e-12);
    EXPECT_NEAR(t.opacity.evaluate(1.8), 0.0, 1e-12);  // below 0.45 of the clip
    EXPECT_NEAR(t.unitDistance, 2.0, 1e-12);
    expectColor(t.color.evaluate(-4.0), 1.0, 0.0, 0.0);
    EXPECT_FALSE(builtInPreset("no-such-preset"));
    for (const TransferPreset& p : builtInPresets()) {
        EXPECT_FALSE(p.opacity.empty()) << p.name;
    }
}

TEST(TransferPresets, JsonRoundTrip) {
    TransferPreset p;
    p.name = "mine";
    p.colorMap = colorStops(ColorMapName::Viridis);
    p.clipPercentile = 99.5;
    p.opacity = {{-1.0, 0.5}, {0.25, 0.0}, {1.0, 0.75}};
    p.unitDistanceVoxels = 3.0;
    test::TempDir dir;
    const std::string path = (dir / "mine.json").string();
    saveTransferPreset(p, path);
    const TransferPreset q = loadTransferPreset(path);
    EXPECT_EQ(q.name, "mine");
    EXPECT_EQ(namedColorMap(q.colorMap), ColorMapName::Viridis);
    EXPECT_DOUBLE_EQ(q.clipPercentile, 99.5);
    EXPECT_EQ(q.opacity, p.opacity);
    EXPECT_DOUBLE_EQ(q.unitDistanceVoxels, 3.0);
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                            std::filesystem::directory_iterator()),
              1)
        << "the temporary file was left behind";
}

void expectRefused(const std::string& text, const std::string& part) {
    try {
        (void)transferPresetFromJson(text, "preset.json");
        ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("preset.json"), std::string::npos) << message;
        EXPECT_NE(message.find(part), std::string::npos) << message;
    }
}

TEST(TransferPresets, MalformedJsonIsRefusedWithTheKey) {
    expectRefused("{", "not JSON");
    expectRefused("[1, 2]", "object");
    expectRefused(R"({"name": "x"})", "opacity");
    expectRefused(R"({"opacity": []})", "opacity");
    expectRefused(R"({"opacity": [[0, 2]]})", "opacity[0]");
    expectRefused(R"({"opacity": [[0, 0.5], [1]]})", "opacity[1]");
    expectRefused(R"({"opacity": [[0, 0.5]], "color_map": "jet"})", "color_map");
    expectRefused(R"({"opacity": [[0, 0.5]], "clip_percentile": 20})", "clip_percentile");
    // 50, the editor's lowest clip, is kept: a session saved there comes back.
    EXPECT_EQ(transferPresetFromJson(R"({"opacity": [[0, 0.5]], "clip_percentile": 50})", "test")
                  .clipPercentile,
              50.0);
    expectRefused(R"({"opacity": [[0, 0.5]], "color_stops": 3})", "color_stops");
    expectRefused(R"({"opacity": [[0, 0.5]], "color_stops": [[0, 1, 1, 1], [1, 0, 0]]})",
                  "color_stops[1]");
    expectRefused(R"({"opacity": [[0, 0.5]], "color_stops": [[0, 1, 1, 1], [0.5, 0, 0, 0]]})",
                  "color_stops");
    expectRefused(R"({"opacity": [[0, 0.5]], "unit_distance_voxels": 0})", "unit_distance_voxels");
}

TEST(ColorMaps, NamedMapsAreTheirStops) {
    for (const ColorMapName name : allColorMaps()) {
        const ColorStops stops = colorStops(name);
        EXPECT_EQ(colorStopsProblem(stops), "") << colorMapName(name);
        EXPECT_EQ(namedColorMap(stops), name);
    }
    ColorStops edited = colorStops(ColorMapName::Grey);
    edited.back().color.g = 0.5;
    EXPECT_FALSE(namedColorMap(edited));
}

TEST(ColorMaps, EditedStopsChangeTheColoursBetweenThem) {
    // Grey with a red stop inserted at 0.25: red there, linear to black and to white around it.
    ColorStops stops = colorStops(ColorMapName::Grey);
    stops.insert(stops.begin() + 1, {0.25, {1.0, 0.0, 0.0}});
    ASSERT_EQ(colorStopsProblem(stops), "");
    expectColor(colorAt(stops, 0.25), 1.0, 0.0, 0.0);
    expectColor(colorAt(stops, 0.125), 0.5, 0.0, 0.0);
    expectColor(colorAt(stops, 0.625), 1.0, 0.5, 0.5);
    const ColorMap map(stops, {-4.0, 4.0});
    const render::ColorFunction f = colorFunction(map);
    ASSERT_EQ(f.points().size(), 3u);
    expectColor(f.evaluate(-2.0), 1.0, 0.0, 0.0);  // fraction 0.25 of [-4, 4]
    auto table = vtkSmartPointer<vtkLookupTable>::Take(newLookupTable(map));
    double rgb[3];
    table->GetColor(-2.0, rgb);
    EXPECT_NEAR(rgb[0], 1.0, 0.02);
    EXPECT_NEAR(rgb[1], 0.0, 0.02);
}

TEST(ColorMaps, StopsThatAreNoMapAreNamed) {
    EXPECT_NE(colorStopsProblem({{0.0, {}}}), "");
    EXPECT_NE(colorStopsProblem({{0.0, {}}, {0.9, {}}}).find("first stop"), std::string::npos);
    EXPECT_NE(colorStopsProblem({{0.0, {}}, {0.5, {}}, {0.5, {}}, {1.0, {}}}).find("stop 2"),
              std::string::npos);
    EXPECT_NE(colorStopsProblem({{0.0, {1.5, 0.0, 0.0}}, {1.0, {}}}).find("stop 0"),
              std::string::npos);
}

TEST(TransferPresets, EditedColourStopsRoundTripThroughJson) {
    TransferPreset p = *builtInPreset("seismic-strong");
    p.colorMap.insert(p.colorMap.begin() + 1, {0.3, {0.2, 0.7, 0.1}});
    p.colorMap.back().color = {0.0, 0.25, 0.5};
    const std::string text = toJson(p);
    EXPECT_NE(text.find("\"custom\""), std::string::npos) << text;
    const TransferPreset q = transferPresetFromJson(text, "edited.json");
    EXPECT_EQ(q.colorMap, p.colorMap);
    EXPECT_FALSE(namedColorMap(q.colorMap));
    // A file from before the stops (a named map only) still loads, as that map.
    const TransferPreset old =
        transferPresetFromJson(R"({"color_map": "grey", "opacity": [[0, 0.5]]})", "old.json");
    EXPECT_EQ(old.colorMap, colorStops(ColorMapName::Grey));
}

TEST(TransferPresets, MissingFileNamesIt) {
    try {
        (void)loadTransferPreset("/nonexistent/preset.json");
        ADD_FAILURE();
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/preset.json"), std::string::npos);
    }
}

TEST(ColorMaps, FormationsTakeTheirOwnColoursOrTheirPlacesDefault) {
    EXPECT_FALSE(colorFromHex("red"));
    EXPECT_FALSE(colorFromHex("#12345"));
    EXPECT_FALSE(colorFromHex("#12345g"));
    const auto c = colorFromHex("#FF8000");
    ASSERT_TRUE(c);
    EXPECT_EQ(c->r, 1.0);
    EXPECT_DOUBLE_EQ(c->g, 128 / 255.0);
    EXPECT_EQ(c->b, 0.0);
    const auto colours = formationColors(
        {{1, "sand", "#000000"}, {2, "shale", ""}, {3, "basement", "not a colour"}});
    ASSERT_EQ(colours.size(), 3u);
    EXPECT_EQ(colours[0].r, 0.0);
    EXPECT_EQ(colours[1].r, categoricalColor(1).r);
    EXPECT_EQ(colours[2].g, categoricalColor(2).g);
    // The map colours each code's interval in its formation's colour.
    const ColorMap map = categoricalColorMap({1, 2, 3}, colours);
    EXPECT_EQ(colorAt(map.stops, 0.1).r, 0.0);
    EXPECT_EQ(colorAt(map.stops, 0.5).g, categoricalColor(1).g);
}

}  // namespace
}  // namespace seisview::scene
