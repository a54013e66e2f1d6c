// The 3-D view's annotations (Scene.h, "Annotations"): axes along a rotated survey's edges in
// survey units, a north arrow that points to map north on screen, a colour bar over the slices'
// colour map; rendered offscreen. Positions are checked through the scene's own frame, so the
// tests hold whether the world is line numbers or the map.

#include <gtest/gtest.h>
#include <vtkCamera.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkScalarsToColors.h>

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "SceneTestSupport.h"
#include "ShownScene.h"
#include "TestSupport.h"
#include "seisview/scene/Scene.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/AmplitudeTally.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkAreaWriter.h"

namespace seisview::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kBigWidth = 240;
constexpr int kBigHeight = 180;

// The synthetic survey at its place on a map: the first trace at (500000, 6000000), crosslines
// running 30 degrees east of north 12.5 m apart, inlines 25 m apart at right angles to them (the
// default synthetic survey's geometry).
volume::OpenWorkArea rotatedWorkArea() {
    volume::OpenWorkArea w = test::syntheticWorkArea();
    const double a = 30.0 * kPi / 180.0;
    const double crossline[2] = {12.5 * std::sin(a), 12.5 * std::cos(a)};
    const double inline_[2] = {25.0 * std::cos(a), -25.0 * std::sin(a)};
    const auto at = [&](std::int64_t i, std::int64_t j) {
        return workarea::Corner{w.manifest.inlines.first + i * w.manifest.inlines.step,
                                w.manifest.crosslines.first + j * w.manifest.crosslines.step,
                                500000.0 + i * inline_[0] + j * crossline[0],
                                6000000.0 + i * inline_[1] + j * crossline[1]};
    };
    const std::int64_t li = test::kInlines - 1;
    const std::int64_t lj = test::kCrosslines - 1;
    workarea::Coordinates c;
    c.corners = {at(0, 0), at(0, lj), at(li, lj), at(li, 0)};
    c.rotationDeg = 30.0;
    c.inlineSpacing = 25.0;
    c.crosslineSpacing = 12.5;
    w.manifest.coordinates = c;
    return w;
}

Scene::Options bigOptions() {
    Scene::Options o = sceneOptions();
    o.verticalScale = 0.0;  // automatic: time as long as the longer line axis
    return o;
}

// Index coordinates (fastest first) of a world point, each 0 or the last index, or -1.
std::array<int, 3> cornerOf(const Scene& scene, const std::array<double, 3>& world) {
    const std::array<double, 3> index = scene.frame().indexOf(world);
    const volume::Dims& d = scene.workArea().volume.dims();
    const double last[3] = {static_cast<double>(d.samples - 1),
                            static_cast<double>(d.crosslines - 1),
                            static_cast<double>(d.inlines - 1)};
    std::array<int, 3> corner{};
    for (int a = 0; a < 3; ++a) {
        if (std::fabs(index[a]) < 1e-6) {
            corner[a] = 0;
        } else if (std::fabs(index[a] - last[a]) < 1e-6) {
            corner[a] = 1;
        } else {
            corner[a] = -1;
        }
    }
    return corner;
}

// Each axis runs along a survey edge from corner to corner, across its own index axis only, in
// survey units increasing from point1 to point2.
void expectOnTheSurveysEdges(const Scene& scene) {
    const std::array<AxisAnnotation, 3> axes = scene.axisAnnotations();
    const SliceAxis order[3] = {SliceAxis::InLine, SliceAxis::CrossLine, SliceAxis::TimeSlice};
    for (int a = 0; a < 3; ++a) {
        const AxisAnnotation& axis = axes[static_cast<std::size_t>(a)];
        if (!axis.shown) {
            continue;
        }
        const int d = scene.frame().dataAxis(order[a]);
        const std::array<int, 3> c1 = cornerOf(scene, axis.point1);
        const std::array<int, 3> c2 = cornerOf(scene, axis.point2);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NE(c1[k], -1) << axis.title << ": point1 is not on a corner";
            EXPECT_NE(c2[k], -1) << axis.title << ": point2 is not on a corner";
            if (k == d) {
                EXPECT_NE(c1[k], c2[k]) << axis.title << " does not span its axis";
            } else {
                EXPECT_EQ(c1[k], c2[k]) << axis.title << " is not along its own axis";
            }
        }
        const double count = static_cast<double>(scene.frame().count(order[a]));
        const double v0 = scene.frame().surveyValueOf(order[a], 0.0);
        const double v1 = scene.frame().surveyValueOf(order[a], count - 1.0);
        EXPECT_DOUBLE_EQ(axis.range[0], std::min(v0, v1)) << axis.title;
        EXPECT_DOUBLE_EQ(axis.range[1], std::max(v0, v1)) << axis.title;
        const std::array<double, 3> index1 = scene.frame().indexOf(axis.point1);
        EXPECT_NEAR(scene.frame().surveyValueOf(order[a], index1[static_cast<std::size_t>(d)]),
                    axis.range[0], 1e-6)
            << axis.title << ": point1 is not where the range starts";
    }
}

TEST(SceneAnnotations, AxesLieOnTheSurveysEdgesInSurveyUnits) {
    Shown s(rotatedWorkArea(), bigOptions(), kBigWidth, kBigHeight);
    const render::Image plain = s.frame();
    EXPECT_FALSE(s.scene.axesVisible());
    for (const AxisAnnotation& axis : s.scene.axisAnnotations()) {
        EXPECT_FALSE(axis.shown);
    }
    s.scene.setAxesVisible(true);
    const render::Image annotated = s.frame();
    EXPECT_TRUE(s.scene.axesVisible());
    const std::array<AxisAnnotation, 3> axes = s.scene.axisAnnotations();
    EXPECT_EQ(axes[0].title, "Inline");
    EXPECT_EQ(axes[1].title, "Crossline");
    EXPECT_EQ(axes[2].title, "Time (ms)");
    EXPECT_EQ(axes[0].range, (std::array<double, 2>{100.0, 146.0}));
    EXPECT_EQ(axes[1].range, (std::array<double, 2>{300.0, 331.0}));
    EXPECT_EQ(axes[2].range, (std::array<double, 2>{0.0, 156.0}));
    for (const AxisAnnotation& axis : axes) {
        EXPECT_TRUE(axis.shown) << axis.title << " hidden in the default view";
    }
    expectOnTheSurveysEdges(s.scene);
    // The horizontal axes lie on the top (time 0), the time axis runs down.
    for (int a = 0; a < 2; ++a) {
        EXPECT_NEAR(s.scene.frame().indexOf(axes[static_cast<std::size_t>(a)].point1)[0], 0.0,
                    1e-6);
    }
    EXPECT_GT(axes[2].point1[2], axes[2].point2[2]) << "time increases downwards";
    // They are drawn.
    const render::ImageError e = render::compareImages(annotated, plain);
    EXPECT_GT(e.maxDifference, 100.0);
    if (e.maxDifference <= 100.0) {
        test::writeFailure("axes-drawn", annotated, &plain);
    }

    // Turned round, other edges; still the survey's.
    s.scene.setViewAngles(225.0, 40.0);
    s.frame();
    expectOnTheSurveysEdges(s.scene);
    s.scene.setAxesVisible(false);
    s.scene.resetCamera();
    EXPECT_EQ(render::compareImages(s.frame(), plain).maxDifference, 0.0) << "axes left behind";
}

TEST(SceneAnnotations, AnAxisSeenEndOnIsHidden) {
    Shown s(rotatedWorkArea(), bigOptions(), kBigWidth, kBigHeight);
    s.scene.setAxesVisible(true);
    s.scene.viewAlong(SliceAxis::TimeSlice);  // map view: time points at the camera
    s.frame();
    const std::array<AxisAnnotation, 3> axes = s.scene.axisAnnotations();
    EXPECT_TRUE(axes[0].shown);
    EXPECT_TRUE(axes[1].shown);
    EXPECT_FALSE(axes[2].shown);
    expectOnTheSurveysEdges(s.scene);
}

TEST(SceneAnnotations, ADepthSurveysVerticalAxisSaysDepth) {
    volume::OpenWorkArea area = rotatedWorkArea();
    area.manifest.samples.unit = "m";
    Shown s(std::move(area), bigOptions(), kBigWidth, kBigHeight);
    s.scene.setAxesVisible(true);
    s.frame();
    EXPECT_EQ(s.scene.axisAnnotations()[2].title, "Depth (m)");
}

// The compass's needle (red) against its ring (bluish), in the lower left quarter: the direction
// from the ring's centre to the needle's red half, in pixels (x right, y up).
std::optional<double> needleAngle(const render::Image& image) {
    double red[2] = {0.0, 0.0};
    double ring[2] = {0.0, 0.0};
    int reds = 0;
    int rings = 0;
    for (int y = 0; y < image.height / 2; ++y) {
        for (int x = 0; x < image.width / 2; ++x) {
            const float* p = image.pixel(x, y);
            if (p[0] > 0.6f && p[1] < 0.35f && p[2] < 0.35f) {
                red[0] += x;
                red[1] += y;
                ++reds;
            } else if (p[2] > 0.6f && p[2] > p[0] + 0.1f && p[1] > 0.5f) {
                ring[0] += x;
                ring[1] += y;
                ++rings;
            }
        }
    }
    if (reds < 10 || rings < 20) {
        return std::nullopt;
    }
    return std::atan2(red[1] / reds - ring[1] / rings, red[0] / reds - ring[0] / rings);
}

double angleBetween(double a, double b) {
    double d = std::fmod(a - b, 2.0 * kPi);
    if (d > kPi) {
        d -= 2.0 * kPi;
    } else if (d < -kPi) {
        d += 2.0 * kPi;
    }
    return std::fabs(d);
}

TEST(SceneAnnotations, TheNorthArrowPointsToMapNorthFromAbove) {
    Shown s(rotatedWorkArea(), bigOptions(), kBigWidth, kBigHeight);
    s.showSlices(false);
    s.scene.setVolumeVisible(false);
    EXPECT_FALSE(s.scene.northArrowVisible());
    EXPECT_FALSE(needleAngle(s.frame())) << "drawn before it was asked for";
    s.scene.setNorthArrowVisible(true);
    ASSERT_TRUE(s.scene.northArrowVisible());
    for (const double roll : {0.0, 30.0, 90.0, 200.0}) {
        s.scene.viewAlong(SliceAxis::TimeSlice);  // from above
        vtkCamera* camera = s.scene.renderer()->GetActiveCamera();
        camera->Roll(roll);
        const render::Image image = s.frame();
        // Where +Y goes on screen from the focal point.
        double focal[3];
        camera->GetFocalPoint(focal);
        const auto from = test::displayed(s.scene.renderer(), {focal[0], focal[1], focal[2]});
        const auto to = test::displayed(s.scene.renderer(), {focal[0], focal[1] + 100.0, focal[2]});
        const double expected = std::atan2(to[1] - from[1], to[0] - from[0]);
        const std::optional<double> shown = needleAngle(image);
        ASSERT_TRUE(shown) << "roll " << roll << ": no north arrow";
        EXPECT_LT(angleBetween(*shown, expected), 8.0 * kPi / 180.0)
            << "roll " << roll << ": the arrow points at " << *shown * 180.0 / kPi
            << " degrees, north is at " << expected * 180.0 / kPi;
        if (angleBetween(*shown, expected) >= 8.0 * kPi / 180.0) {
            test::writeFailure("north-arrow-roll-" + std::to_string(static_cast<int>(roll)), image,
                               nullptr);
        }
    }
    s.scene.setNorthArrowVisible(false);
    EXPECT_FALSE(needleAngle(s.frame()));
}

TEST(SceneAnnotations, NoNorthArrowWithoutMapCoordinates) {
    Shown s(test::syntheticWorkArea(), bigOptions(), kBigWidth, kBigHeight);
    s.showSlices(false);
    s.scene.setVolumeVisible(false);
    s.scene.setNorthArrowVisible(true);
    EXPECT_FALSE(s.scene.northArrowVisible()) << "north is unknown in line numbers";
    s.scene.viewAlong(SliceAxis::TimeSlice);
    EXPECT_FALSE(needleAngle(s.frame()));
}

double lookupLow(vtkScalarBarActor* bar) {
    return bar->GetLookupTable()->GetRange()[0];
}
double lookupHigh(vtkScalarBarActor* bar) {
    return bar->GetLookupTable()->GetRange()[1];
}

TEST(SceneAnnotations, TheColorBarShowsTheSlicesColorMap) {
    Shown s(rotatedWorkArea(), bigOptions(), kBigWidth, kBigHeight);
    EXPECT_EQ(s.scene.colorBar(), nullptr);
    const render::Image plain = s.frame();
    s.scene.setColorBarVisible(true);
    const render::Image withBar = s.frame();
    EXPECT_TRUE(s.scene.colorBarVisible());
    vtkScalarBarActor* bar = s.scene.colorBar();
    ASSERT_NE(bar, nullptr);
    const SliceId inline_ = *s.scene.primarySlice(SliceAxis::InLine);
    const ColorMap map = s.scene.sliceColorMap(inline_);
    EXPECT_DOUBLE_EQ(lookupLow(bar), map.range.low);
    EXPECT_DOUBLE_EQ(lookupHigh(bar), map.range.high);
    EXPECT_EQ(std::string(bar->GetTitle()), "Amplitude");
    EXPECT_GT(render::compareImages(withBar, plain).maxDifference, 100.0) << "no bar drawn";

    // It follows the primary slice's colour map.
    s.scene.setSliceColorMap(inline_, ColorMap(ColorMapName::Grey, {-0.5, 2.0}));
    s.frame();
    EXPECT_DOUBLE_EQ(lookupLow(s.scene.colorBar()), -0.5);
    EXPECT_DOUBLE_EQ(lookupHigh(s.scene.colorBar()), 2.0);
    // The next primary slice's once that one is hidden.
    s.scene.setSliceVisible(inline_, false);
    const ColorMap crossline = s.scene.sliceColorMap(*s.scene.primarySlice(SliceAxis::CrossLine));
    EXPECT_DOUBLE_EQ(lookupLow(s.scene.colorBar()), crossline.range.low);
    // The volume's with no slice shown.
    s.showSlices(false);
    const auto& points = s.scene.transferFunction().color.points();
    EXPECT_DOUBLE_EQ(lookupLow(s.scene.colorBar()), points.front().x);
    EXPECT_DOUBLE_EQ(lookupHigh(s.scene.colorBar()), points.back().x);

    s.scene.setColorBarVisible(false);
    EXPECT_FALSE(s.scene.colorBarVisible());
    s.showSlices(true);
    s.scene.setSliceColorMap(inline_, map);
    EXPECT_EQ(render::compareImages(s.frame(), plain).maxDifference, 0.0) << "bar left behind";
}

// A kriged grid of formation codes (indicator kriging): 8 x 6 x 5 nodes, x from 1000 every 100,
// y from 5000 every 100, z from -500 every 100, formation 1 above z = -300, 2 below.
volume::OpenWorkArea krigedFormations(const std::string& folder) {
    const std::array<std::int64_t, 3> dims = {8, 6, 5};
    const std::array<double, 3> first = {1000.0, 5000.0, -500.0};
    const std::array<double, 3> step = {100.0, 100.0, 100.0};
    workarea::WorkAreaWriter writer(folder, false, 0);
    workarea::Manifest m;
    m.kind = workarea::WorkAreaKind::Kriged;
    m.source.path = "/data/wells.csv";
    m.volume.array = "formation";
    m.volume.axes = {"x", "y", "z"};
    m.grid = {workarea::GridAxis{"x", first[0], step[0], dims[0], "m"},
              workarea::GridAxis{"y", first[1], step[1], dims[1], "m"},
              workarea::GridAxis{"z", first[2], step[2], dims[2], "m"}};
    m.formations = {{1, "sand", ""}, {2, "shale", ""}};
    m.krigingJson = R"({"method":"indicator"})";
    std::vector<float> values;
    for (std::int64_t k = 0; k < dims[2]; ++k) {
        for (std::int64_t n = 0; n < dims[0] * dims[1]; ++n) {
            values.push_back(first[2] + k * step[2] > -300.0 ? 1.0f : 2.0f);
        }
    }
    const workarea::VtiLayout layout = workarea::vtiLayout(dims, first, step, "formation");
    writer.addVolume(workarea::kVolumeName, layout).write(0, values.data(), values.size());
    m.volume.offset = layout.dataOffset;
    workarea::AmplitudeTally tally;
    tally.add(values.data(), values.size());
    m.statistics = tally.statistics();
    writer.addFile(workarea::kManifestName, workarea::toJson(m));
    writer.commit();
    return volume::openWorkArea(folder);
}

TEST(SceneAnnotations, AKrigedGridsAnnotations) {
    test::TempDir dir;
    Shown s(krigedFormations((dir / "kriged").string()), bigOptions(), kBigWidth, kBigHeight);
    // The formations' legend stands where the colour bar would: never both.
    s.scene.setColorBarVisible(true);
    s.frame();
    EXPECT_TRUE(s.scene.legendVisible());
    EXPECT_FALSE(s.scene.colorBarVisible());
    // Axes in the grid's coordinates, z increasing upwards.
    s.scene.setAxesVisible(true);
    s.frame();
    const std::array<AxisAnnotation, 3> axes = s.scene.axisAnnotations();
    EXPECT_EQ(axes[0].title, "X (m)");
    EXPECT_EQ(axes[1].title, "Y (m)");
    EXPECT_EQ(axes[2].title, "Z (m)");
    EXPECT_EQ(axes[2].range, (std::array<double, 2>{-500.0, -100.0}));
    EXPECT_LT(axes[2].point1[2], axes[2].point2[2]) << "z increases upwards";
    expectOnTheSurveysEdges(s.scene);
    // A grid is in map coordinates: it has a north.
    s.scene.setNorthArrowVisible(true);
    EXPECT_TRUE(s.scene.northArrowVisible());
}

}  // namespace
}  // namespace seisview::scene
