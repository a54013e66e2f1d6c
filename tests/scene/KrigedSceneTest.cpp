// A kriged work area as a scene: written to disk as the kriging writes one (WorkAreaWriter, the
// .vti layout, the manifest), opened by openWorkArea, placed in its grid's coordinates with z up,
// its arrays switched, NaN nodes transparent, formation codes in their colours; rendered offscreen
// in every renderer.

#include <gtest/gtest.h>
#include <vtkCamera.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "SceneTestSupport.h"
#include "TestSupport.h"
#include "seisview/scene/ImprovedVolumeMapper.h"
#include "seisview/scene/OffscreenWindow.h"
#include "seisview/scene/Scene.h"
#include "seisview/volume/Section.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/AmplitudeTally.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkAreaWriter.h"

namespace seisview::scene {
namespace {

// 20 x 16 x 12 nodes: x from 1000 every 100, y from 5000 every 50, z (elevation) from -900 every
// 30 up to -570.
constexpr std::int64_t kNx = 20, kNy = 16, kNz = 12;
constexpr std::array<double, 3> kFirst = {1000.0, 5000.0, -900.0};
constexpr std::array<double, 3> kStep = {100.0, 50.0, 30.0};
constexpr int kWidth = 96;
constexpr int kHeight = 72;
constexpr RendererKind kAllRenderers[] = {RendererKind::Improved, RendererKind::VtkFixed,
                                          RendererKind::VtkGpu};
const float kNaN = std::numeric_limits<float>::quiet_NaN();

using Field = std::function<float(std::int64_t, std::int64_t, std::int64_t)>;
using test::brightCentre;
using test::displayed;

// The layered estimate: no sample within the search for x index < 3 (NaN), else rising with z
// and a little with y: 1 at the bottom front, 3.95 at the top back.
float layered(std::int64_t i, std::int64_t j, std::int64_t k) {
    return i < 3 ? kNaN : static_cast<float>(1.0 + 0.2 * k + 0.05 * j);
}
float varianceAt(std::int64_t i, std::int64_t, std::int64_t) {
    return i < 3 ? kNaN : static_cast<float>(10 + i);
}
float codeAt(std::int64_t i, std::int64_t j, std::int64_t k) {
    const float e = layered(i, j, k);
    return std::isfinite(e) ? std::clamp(std::round(e), 1.0f, 3.0f) : kNaN;
}

// A 3x3x3 cube of ones around one node, zero elsewhere.
constexpr std::int64_t kCi = 13, kCj = 5, kCk = 8;
float cube(std::int64_t i, std::int64_t j, std::int64_t k) {
    return std::abs(i - kCi) <= 1 && std::abs(j - kCj) <= 1 && std::abs(k - kCk) <= 1 ? 1.0f : 0.0f;
}

std::vector<float> samplesOf(const Field& f) {
    std::vector<float> v;
    v.reserve(static_cast<std::size_t>(kNx * kNy * kNz));
    for (std::int64_t k = 0; k < kNz; ++k) {
        for (std::int64_t j = 0; j < kNy; ++j) {
            for (std::int64_t i = 0; i < kNx; ++i) {
                v.push_back(f(i, j, k));
            }
        }
    }
    return v;
}

// Writes a kriged work area as `seis krige` does: the estimate (`volumeArray`: "estimate", or
// "formation" for indicator kriging) and, with `arrays`, variance and rounded_code beside it;
// formations 1 sand, 2 shale, 3 basement.
void writeKriged(const std::string& folder, const Field& estimate, bool arrays,
                 const std::string& volumeArray = "estimate",
                 const std::vector<std::string>& colours = {}) {
    const std::array<std::int64_t, 3> dims = {kNx, kNy, kNz};
    workarea::WorkAreaWriter writer(folder, false, 0);
    workarea::Manifest m;
    m.kind = workarea::WorkAreaKind::Kriged;
    m.source.path = "/data/wells.csv";
    m.volume.array = volumeArray;
    m.volume.axes = {"x", "y", "z"};
    m.grid = {workarea::GridAxis{"x", kFirst[0], kStep[0], kNx, "m"},
              workarea::GridAxis{"y", kFirst[1], kStep[1], kNy, "m"},
              workarea::GridAxis{"z", kFirst[2], kStep[2], kNz, "m"}};
    m.formations = {{1, "sand", ""}, {2, "shale", ""}, {3, "basement", ""}};
    for (std::size_t i = 0; i < colours.size(); ++i) {
        m.formations[i].colour = colours[i];
    }
    m.krigingJson =
        volumeArray == "formation" ? R"({"method":"indicator"})" : R"({"method":"ordinary"})";
    const std::vector<float> values = samplesOf(estimate);
    const workarea::VtiLayout layout = workarea::vtiLayout(dims, kFirst, kStep, volumeArray);
    writer.addVolume(workarea::kVolumeName, layout).write(0, values.data(), values.size());
    m.volume.offset = layout.dataOffset;
    workarea::AmplitudeTally tally;
    tally.add(values.data(), values.size());
    m.statistics = tally.statistics();
    if (arrays) {
        for (const auto& [name, field] :
             {std::pair<std::string, Field>{"variance", varianceAt}, {"rounded_code", codeAt}}) {
            const std::vector<float> v = samplesOf(field);
            const workarea::VtiLayout l = workarea::vtiLayout(dims, kFirst, kStep, name);
            writer.addVolume(name + ".vti", l).write(0, v.data(), v.size());
            m.arrays.push_back({name, name + ".vti", l.dataOffset, name});
        }
    }
    writer.addFile(workarea::kManifestName, workarea::toJson(m));
    writer.commit();
}

volume::OpenWorkArea openKriged(const Field& estimate, bool arrays = true,
                                const std::string& volumeArray = "estimate",
                                const std::vector<std::string>& colours = {}) {
    // Kept until the tests end: the ray caster may cache derived copies in the work area.
    static test::TempDir dir;
    static int made = 0;
    const std::string folder = (dir / ("kriged" + std::to_string(++made))).string();
    writeKriged(folder, estimate, arrays, volumeArray, colours);
    return volume::openWorkArea(folder);
}

Scene::Options options(bool threeSlices = true) {
    Scene::Options o;
    o.verticalScale = 1.0;  // true scale: the 330 m of z against 1900 m of x
    o.threads = 2;
    o.threeSlices = threeSlices;
    return o;
}

struct Shown {
    explicit Shown(volume::OpenWorkArea area, const Scene::Options& o = options())
        : window(kWidth, kHeight), scene(std::move(area), o) {
        window.addRenderer(scene.renderer());
    }
    ~Shown() { window.removeRenderer(scene.renderer()); }
    render::Image frame() {
        scene.renderer()->ResetCameraClippingRange();
        window.render();
        return window.image();
    }
    OffscreenWindow window;
    Scene scene;
};

const float* pixelAt(const render::Image& image, const std::array<double, 2>& at) {
    return image.pixel(static_cast<int>(std::lround(at[0])), static_cast<int>(std::lround(at[1])));
}

// Looks along an axis with a parallel camera that fits the grid's 1900 m of x in the window.
void lookAlong(Shown& s, SliceAxis axis) {
    s.scene.viewAlong(axis);
    vtkCamera* camera = s.scene.renderer()->GetActiveCamera();
    camera->ParallelProjectionOn();
    camera->SetParallelScale(axis == SliceAxis::TimeSlice ? 800.0 : 450.0);
}

bool isColor(const float* p, const render::Rgb& c, double tolerance = 2.5 / 255.0) {
    return std::fabs(p[0] - c.r) <= tolerance && std::fabs(p[1] - c.g) <= tolerance &&
           std::fabs(p[2] - c.b) <= tolerance;
}

TEST(KrigedScene, TheGridPlacesNodesInItsCoordinatesZUp) {
    const Scene scene(openKriged(layered), options());
    const SurveyFrame& f = scene.frame();
    ASSERT_TRUE(f.kriged);
    const auto w = f.worldOf(3, 4, 5);  // index (x, y, z), x fastest
    EXPECT_DOUBLE_EQ(w[0], 1300.0);
    EXPECT_DOUBLE_EQ(w[1], 5200.0);
    EXPECT_DOUBLE_EQ(w[2], -750.0);
    EXPECT_GT(f.worldOf(0, 0, 1)[2], f.worldOf(0, 0, 0)[2]) << "z points up";
    const auto back = f.indexOf(w);
    EXPECT_DOUBLE_EQ(back[0], 3.0);
    EXPECT_DOUBLE_EQ(back[1], 4.0);
    EXPECT_DOUBLE_EQ(back[2], 5.0);
    // The prop matrix times the data point (index times spacing), and the index matrix, agree.
    const auto m = f.dataToWorld();
    const auto h = f.dataSpacing();
    const auto index = f.indexToWorld();
    const double p[3] = {3 * h[0], 4 * h[1], 5 * h[2]};
    for (int r = 0; r < 3; ++r) {
        EXPECT_DOUBLE_EQ(m[r * 4] * p[0] + m[r * 4 + 1] * p[1] + m[r * 4 + 2] * p[2] + m[r * 4 + 3],
                         w[r]);
        EXPECT_DOUBLE_EQ(
            index[r * 4] * 3 + index[r * 4 + 1] * 4 + index[r * 4 + 2] * 5 + index[r * 4 + 3],
            w[r]);
    }
    // The slice axes: sections of constant x and y, horizontal slices of constant z.
    EXPECT_STREQ(f.axisName(SliceAxis::InLine), "x");
    EXPECT_STREQ(f.axisName(SliceAxis::CrossLine), "y");
    EXPECT_STREQ(f.axisName(SliceAxis::TimeSlice), "z");
    EXPECT_STREQ(f.axisTitle(SliceAxis::TimeSlice), "Z");
    EXPECT_EQ(f.axisUnit(SliceAxis::InLine), "m");
    EXPECT_EQ(f.count(SliceAxis::InLine), kNx);
    EXPECT_EQ(f.count(SliceAxis::TimeSlice), kNz);
    const SliceId x = *scene.primarySlice(SliceAxis::InLine);
    const SliceId z = *scene.primarySlice(SliceAxis::TimeSlice);
    EXPECT_EQ(scene.sliceIndex(x), kNx / 2);
    EXPECT_DOUBLE_EQ(scene.slicePosition(x), 2000.0);
    EXPECT_DOUBLE_EQ(scene.slicePosition(z), -720.0);
    const auto normal = scene.sliceNormal(z);
    EXPECT_EQ(normal[2], 1.0);
    // What lies at a point: its x, y, z and the estimate there.
    const auto point = scene.surveyPointAt(f.worldOf(5, 6, 7));
    ASSERT_TRUE(point);
    EXPECT_EQ(point->index, (std::array<std::int64_t, 3>{5, 6, 7}));
    EXPECT_DOUBLE_EQ(point->position[0], 1500.0);
    EXPECT_DOUBLE_EQ(point->position[1], 5300.0);
    EXPECT_DOUBLE_EQ(point->position[2], -690.0);
    EXPECT_EQ(point->value, layered(5, 6, 7));
    EXPECT_FALSE(point->traceMissing);
    const auto nan = scene.surveyPointAt(f.worldOf(1, 6, 7));
    ASSERT_TRUE(nan);
    EXPECT_TRUE(std::isnan(nan->value));
    EXPECT_FALSE(scene.surveyPointAt(f.worldOf(0, 0, kNz + 1)));
}

TEST(KrigedScene, AutomaticVerticalScaleShowsTheDepth) {
    const volume::OpenWorkArea area = openKriged(layered, false);
    // 1900 m of x against 330 m of z.
    EXPECT_DOUBLE_EQ(SurveyFrame::automaticVerticalScale(area.manifest), 1900.0 / 330.0);
    Scene::Options o = options(false);
    o.verticalScale = 0.0;
    const Scene scene(area, o);
    EXPECT_NEAR(scene.frame().worldOf(0, 0, kNz - 1)[2] - scene.frame().worldOf(0, 0, 0)[2], 1900.0,
                1e-9);
}

TEST(KrigedScene, SlicesMoveAndBoundTheVolumeInGridCoordinates) {
    Scene scene(openKriged(layered), options(false));
    const SliceId low = scene.addSliceAt(SliceAxis::TimeSlice, -840.0);
    const SliceId high = scene.addSliceAt(SliceAxis::TimeSlice, -600.0);
    EXPECT_EQ(scene.sliceIndex(low), 2);
    EXPECT_EQ(scene.sliceIndex(high), 10);
    scene.setVolumeBoxBetweenSlices({low, high});
    ASSERT_TRUE(scene.volumeBox());
    EXPECT_EQ(scene.volumeBox()->inlines, (std::array<std::int64_t, 2>{2, 10}))
        << "the box's slowest axis is z";
    EXPECT_EQ(scene.volumeBox()->samples, (std::array<std::int64_t, 2>{0, kNx - 1}));
    scene.moveSliceToWorldPoint(low, scene.frame().worldOf(0, 0, 4));
    EXPECT_EQ(scene.sliceIndex(low), 4);
    EXPECT_EQ(scene.volumeBox()->inlines, (std::array<std::int64_t, 2>{4, 10}));
}

TEST(KrigedScene, ShowingAnotherArrayChangesTheRangeAndTheColours) {
    Scene scene(openKriged(layered), options());
    EXPECT_EQ(scene.arrayNames(),
              (std::vector<std::string>{"estimate", "variance", "rounded_code"}));
    EXPECT_EQ(scene.shownArray(), "estimate");
    // The estimate's range is the manifest's, NaN left out.
    const AmplitudeRange estimate = scene.amplitudeRange();
    EXPECT_NEAR(estimate.low, 1.0, 1e-6);
    EXPECT_NEAR(estimate.high, 3.95, 1e-6);
    EXPECT_EQ(scene.valueStats().nonFinite, static_cast<std::uint64_t>(3 * kNy * kNz));
    EXPECT_FALSE(scene.categorical());
    EXPECT_FALSE(scene.legendVisible());
    scene.setTransferPreset(*builtInPreset("seismic-strong"));
    const SliceId x = *scene.primarySlice(SliceAxis::InLine);

    scene.showArray("variance");
    EXPECT_EQ(scene.shownArray(), "variance");
    const AmplitudeRange variance = scene.amplitudeRange();
    EXPECT_DOUBLE_EQ(variance.low, 13.0);  // worked out from the samples, NaN left out
    EXPECT_DOUBLE_EQ(variance.high, 29.0);
    EXPECT_DOUBLE_EQ(scene.sliceColorMap(x).range.low, 13.0);
    EXPECT_DOUBLE_EQ(scene.sliceColorMap(x).range.high, 29.0);
    EXPECT_EQ(scene.sliceColorMap(x).stops, colorStops(ColorMapName::Seismic));
    const auto& colors = scene.transferFunction().color.points();
    ASSERT_FALSE(colors.empty());
    EXPECT_DOUBLE_EQ(colors.front().x, 13.0) << "the preset spans the array, unclipped";
    EXPECT_DOUBLE_EQ(colors.back().x, 29.0);
    auto* scalars = vtkFloatArray::SafeDownCast(scene.imageData()->GetPointData()->GetScalars());
    ASSERT_NE(scalars, nullptr);
    EXPECT_EQ(scalars->GetPointer(0), scene.shownVolume().data()) << "no copy";
    EXPECT_EQ(scene.surveyPointAt(scene.frame().worldOf(7, 2, 3))->value, 17.0f);

    scene.showArray("rounded_code");
    EXPECT_TRUE(scene.categorical());
    EXPECT_TRUE(scene.legendVisible());
    EXPECT_DOUBLE_EQ(scene.amplitudeRange().low, 0.5);
    EXPECT_DOUBLE_EQ(scene.amplitudeRange().high, 3.5);
    EXPECT_EQ(scene.sliceColorMap(x).stops, categoricalColorMap({1, 2, 3}).stops);
    scene.setLegendVisible(false);
    EXPECT_FALSE(scene.legendVisible());
    scene.setLegendVisible(true);

    scene.showArray("estimate");
    EXPECT_FALSE(scene.categorical());
    EXPECT_FALSE(scene.legendVisible());
    EXPECT_DOUBLE_EQ(scene.amplitudeRange().low, estimate.low);
    EXPECT_EQ(scene.sliceColorMap(x).stops, colorStops(ColorMapName::Seismic));
    EXPECT_THROW(scene.showArray("porosity"), std::invalid_argument);
}

TEST(KrigedScene, IndicatorKrigingsFormationsAreCategorical) {
    const Scene scene(openKriged(codeAt, false, "formation"), options());
    EXPECT_EQ(scene.arrayNames(), std::vector<std::string>{"formation"});
    EXPECT_TRUE(scene.categorical());
    EXPECT_TRUE(scene.legendVisible());
    EXPECT_DOUBLE_EQ(scene.amplitudeRange().low, 0.5);
    EXPECT_EQ(scene.defaultColorMap().stops, categoricalColorMap({1, 2, 3}).stops);
    // One flat colour per code.
    const ColorMap map = categoricalColorMap({1, 2, 3});
    const render::ColorFunction f = colorFunction(map);
    for (int code = 1; code <= 3; ++code) {
        for (const double at : {code - 0.45, code + 0.0, code + 0.45}) {
            const render::Rgb c = f.evaluate(at);
            const render::Rgb expected = categoricalColor(static_cast<std::size_t>(code - 1));
            EXPECT_NEAR(c.r, expected.r, 1e-12) << at;
            EXPECT_NEAR(c.g, expected.g, 1e-12) << at;
        }
    }
}

// --- Rendered ---------------------------------------------------------------------------------

TEST(KrigedSceneRender, ANodeLandsAtItsWorldPointInEveryRenderer) {
    Shown s(openKriged(cube, false), options(false));
    render::TransferFunction t;
    t.color.addPoint(0.0, 1.0, 1.0, 1.0);
    t.opacity.addPoint(0.45, 0.0);
    t.opacity.addPoint(0.55, 1.0);
    t.unitDistance = 30.0;
    s.scene.setTransferFunction(t);
    const std::array<double, 3> world = s.scene.frame().worldOf(kCi, kCj, kCk);
    EXPECT_DOUBLE_EQ(world[2], -660.0);
    for (SliceAxis view : {SliceAxis::InLine, SliceAxis::CrossLine, SliceAxis::TimeSlice}) {
        lookAlong(s, view);
        for (RendererKind kind : kAllRenderers) {
            SCOPED_TRACE(std::string(rendererName(kind)) + " looking along " +
                         s.scene.frame().axisName(view));
            s.scene.setRendererKind(kind);
            const render::Image image = s.frame();
            const auto centre = brightCentre(image);
            const auto expected = displayed(s.scene.renderer(), world);
            const double tolerance = kind == RendererKind::VtkFixed ? 0.6 : 0.4;
            EXPECT_NEAR(centre[0], expected[0], tolerance);
            EXPECT_NEAR(centre[1], expected[1], tolerance);
            // Independently of the frame's arithmetic: the node lies above the grid's middle
            // (z index 8 of 12), so it shows in the upper half when seen from the side (rows
            // count from the bottom); seen from above, x runs to the right and y up.
            if (view != SliceAxis::TimeSlice) {
                EXPECT_GT(centre[1], kHeight / 2.0 + 2.0) << "z points up the screen";
            } else {
                EXPECT_GT(centre[0], kWidth / 2.0 + 2.0) << "x index 13 of 20: right";
                EXPECT_LT(centre[1], kHeight / 2.0 - 2.0) << "y index 5 of 16: down";
            }
            if (kind == RendererKind::Improved) {
                auto* m = ImprovedVolumeMapper::SafeDownCast(s.scene.volumeProp()->GetMapper());
                EXPECT_TRUE(m->GetLastError().empty()) << m->GetLastError();
            }
            if (std::fabs(centre[0] - expected[0]) > tolerance ||
                std::fabs(centre[1] - expected[1]) > tolerance) {
                test::writeFailure(std::string("kriged-node-") + rendererName(kind), image,
                                   nullptr);
            }
        }
    }
}

TEST(KrigedSceneRender, SlicesShowTheirNodesWhereTheyAre) {
    Shown s(openKriged(cube, false), options(false));
    s.scene.setVolumeVisible(false);
    const struct {
        SliceAxis axis;
        double at;
    } cases[] = {{SliceAxis::TimeSlice, kFirst[2] + kCk * kStep[2]},
                 {SliceAxis::InLine, kFirst[0] + kCi * kStep[0]},
                 {SliceAxis::CrossLine, kFirst[1] + kCj * kStep[1]}};
    for (const auto& c : cases) {
        SCOPED_TRACE(s.scene.frame().axisName(c.axis));
        const SliceId id = s.scene.addSliceAt(c.axis, c.at);
        s.scene.setSliceColorMap(id, {ColorMapName::Grey, {0.0, 1.0}});
        lookAlong(s, c.axis);
        const render::Image image = s.frame();
        const auto centre = brightCentre(image);
        const auto expected = displayed(s.scene.renderer(), s.scene.frame().worldOf(kCi, kCj, kCk));
        EXPECT_NEAR(centre[0], expected[0], 0.4);
        EXPECT_NEAR(centre[1], expected[1], 0.4);
        if (c.axis != SliceAxis::TimeSlice) {
            EXPECT_GT(centre[1], kHeight / 2.0 + 2.0) << "z points up the screen";
        }
        s.scene.removeSlice(id);
    }
}

// A random line of a kriged grid is given in its x and y, and shows the nodes it passes where
// they are, z up.
TEST(KrigedSceneRender, ARandomLineShowsItsNodesWhereTheyAre) {
    Shown s(openKriged(cube, false), options(false));
    s.scene.setVolumeVisible(false);
    const double y = kFirst[1] + kCj * kStep[1];
    const SliceId line = s.scene.addRandomLine(
        {{kFirst[0], y}, {kFirst[0] + kCi * kStep[0], y}, {kFirst[0] + (kNx - 1) * kStep[0], y}});
    const volume::Section& section = s.scene.sliceSection(line);
    ASSERT_EQ(section.nodeColumns.size(), 3u);
    EXPECT_EQ(section.columnCount(), kNx);  // along x: every node of it
    EXPECT_EQ(section.rows, kNz);
    s.scene.setSliceColorMap(line, {ColorMapName::Grey, {0.0, 1.0}});
    lookAlong(s, SliceAxis::CrossLine);
    const render::Image image = s.frame();
    const auto centre = brightCentre(image);
    const auto expected = displayed(s.scene.renderer(), s.scene.frame().worldOf(kCi, kCj, kCk));
    EXPECT_NEAR(centre[0], expected[0], 0.4);
    EXPECT_NEAR(centre[1], expected[1], 0.4);
    EXPECT_GT(centre[1], kHeight / 2.0 + 2.0) << "z points up the screen";
}

TEST(KrigedSceneRender, NaNNodesAreTransparent) {
    Shown s(openKriged(layered), options(false));
    const double green[3] = {0.0, 0.5, 0.0};
    s.scene.renderer()->SetBackground(green[0], green[1], green[2]);
    const render::Rgb background{green[0], green[1], green[2]};
    const auto& f = s.scene.frame();
    // A horizontal slice seen from above: through it where there is no estimate.
    s.scene.setVolumeVisible(false);
    const SliceId z = s.scene.addSlice(SliceAxis::TimeSlice, 6);
    lookAlong(s, SliceAxis::TimeSlice);
    render::Image image = s.frame();
    EXPECT_TRUE(
        isColor(pixelAt(image, displayed(s.scene.renderer(), f.worldOf(1, 8, 6))), background))
        << "NaN node on a slice";
    EXPECT_FALSE(
        isColor(pixelAt(image, displayed(s.scene.renderer(), f.worldOf(10, 8, 6))), background));
    // The colour range is the finite samples'.
    EXPECT_TRUE(std::isfinite(s.scene.amplitudeRange().low));
    EXPECT_NEAR(s.scene.sliceColorMap(z).range.high, 3.95, 1e-6);
    // The volume, opaque everywhere it has a value, in every renderer.
    s.scene.setSliceVisible(z, false);
    s.scene.setVolumeVisible(true);
    s.scene.setTransferPreset(*builtInPreset("opaque"));
    for (RendererKind kind : kAllRenderers) {
        SCOPED_TRACE(rendererName(kind));
        s.scene.setRendererKind(kind);
        image = s.frame();
        for (std::int64_t j : {3, 8, 12}) {
            EXPECT_TRUE(isColor(pixelAt(image, displayed(s.scene.renderer(), f.worldOf(1, j, 6))),
                                background))
                << "NaN nodes in the volume, y index " << j;
            EXPECT_FALSE(isColor(pixelAt(image, displayed(s.scene.renderer(), f.worldOf(10, j, 6))),
                                 background));
        }
    }
    // Another array with NaN at the same nodes, its range worked out without them.
    s.scene.showArray("variance");
    EXPECT_DOUBLE_EQ(s.scene.amplitudeRange().low, 13.0);
    s.scene.setRendererKind(RendererKind::VtkGpu);
    image = s.frame();
    EXPECT_TRUE(
        isColor(pixelAt(image, displayed(s.scene.renderer(), f.worldOf(1, 8, 6))), background));
}

TEST(KrigedSceneRender, TheDefaultSceneShowsSomething) {
    Scene::Options o;
    o.verticalScale = 0.0;  // automatic, as `seis render` has it
    Shown s(openKriged(layered), o);
    const render::Image image = s.frame();
    EXPECT_GT(test::meanRgb(image), 0.05);
    s.scene.setAxesVisible(true);
    EXPECT_GT(test::meanRgb(s.frame()), test::meanRgb(image)) << "axes labelled in x, y, z";
}

TEST(KrigedSceneRender, FormationCodesShowInTheirColoursWithALegend) {
    Shown s(openKriged(layered), options(false));
    s.scene.setVolumeVisible(false);
    s.scene.showArray("rounded_code");
    const SliceId x = s.scene.addSlice(SliceAxis::InLine, 10);
    lookAlong(s, SliceAxis::InLine);
    s.scene.setLegendVisible(false);
    const render::Image image = s.frame();
    const auto& f = s.scene.frame();
    // Nodes of codes 1, 2 and 3, inside the slice (its edges run through the outer nodes).
    for (const auto& [j, k] : {std::pair<std::int64_t, std::int64_t>{2, 1}, {8, 5}, {8, 10}}) {
        const float code = codeAt(10, j, k);
        const render::Rgb expected = categoricalColor(static_cast<std::size_t>(code) - 1);
        EXPECT_TRUE(
            isColor(pixelAt(image, displayed(s.scene.renderer(), f.worldOf(10, j, k))), expected))
            << "y index " << j << ", z index " << k << ", code " << code;
    }
    EXPECT_EQ(s.scene.sliceIndex(x), 10);
    // The legend names the formations on the right of the view.
    s.scene.setLegendVisible(true);
    const render::Image legend = s.frame();
    int changed = 0;
    for (int y = 0; y < kHeight; ++y) {
        for (int px = kWidth * 3 / 4; px < kWidth; ++px) {
            changed += !isColor(
                image.pixel(px, y),
                {legend.pixel(px, y)[0], legend.pixel(px, y)[1], legend.pixel(px, y)[2]}, 0.0);
        }
    }
    EXPECT_GT(changed, 50);
}

// Formations kriged from a well store keep the store's colours (in the manifest): the slices
// show them; a formation without one takes the default of its place.
TEST(KrigedSceneRender, FormationsShowInTheColoursTheManifestGives) {
    Shown s(openKriged(layered, true, "estimate", {"#ff00ff", "", "#00c0ff"}), options(false));
    s.scene.setVolumeVisible(false);
    s.scene.showArray("rounded_code");
    s.scene.addSlice(SliceAxis::InLine, 10);
    lookAlong(s, SliceAxis::InLine);
    s.scene.setLegendVisible(false);
    const render::Image image = s.frame();
    const auto& f = s.scene.frame();
    const render::Rgb expected[3] = {{1.0, 0.0, 1.0}, categoricalColor(1), {0.0, 192 / 255.0, 1.0}};
    for (const auto& [j, k] : {std::pair<std::int64_t, std::int64_t>{2, 1}, {8, 5}, {8, 10}}) {
        const float code = codeAt(10, j, k);
        EXPECT_TRUE(isColor(pixelAt(image, displayed(s.scene.renderer(), f.worldOf(10, j, k))),
                            expected[static_cast<int>(code) - 1]))
            << "y index " << j << ", z index " << k << ", code " << code;
    }
}

}  // namespace
}  // namespace seisview::scene
