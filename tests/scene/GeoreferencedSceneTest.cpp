// A survey with coordinates in the scene: the world is the map (metres east and north of the
// first trace), at the survey's true bin sizes and rotation, time down.

#include <gtest/gtest.h>
#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>

#include <cmath>

#include "SceneTestSupport.h"
#include "ShownScene.h"
#include "TestSupport.h"
#include "seisview/scene/Scene.h"
#include "seisview/scene/TransferPresets.h"
#include "seisview/segy/Synthetic.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/Converter.h"
#include "seisview/workarea/SurveyMap.h"

namespace seisview::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;

Scene::Options options(double verticalScale) {
    Scene::Options o;
    o.verticalScale = verticalScale;
    o.threads = 2;
    return o;
}

double length(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

TEST(GeoreferencedScene, EveryTraceLiesAtItsMapPositionAndTimePointsDown) {
    const volume::OpenWorkArea area = test::rotatedWorkArea();
    const workarea::SurveyMap map = *workarea::SurveyMap::of(area.manifest);
    Scene scene(test::rotatedWorkArea(), options(2.0));
    const SurveyFrame& f = scene.frame();
    ASSERT_TRUE(f.georeferenced());
    for (std::int64_t i = 0; i < test::kInlines; ++i) {
        for (std::int64_t j = 0; j < test::kCrosslines; ++j) {
            const auto world = f.worldOf(5.0, static_cast<double>(j), static_cast<double>(i));
            const workarea::MapPoint expected =
                map.at(static_cast<double>(i), static_cast<double>(j));
            const auto mapped = f.mapOf(world);
            ASSERT_TRUE(mapped.has_value());
            EXPECT_NEAR(mapped->x, expected.x, 1e-6);
            EXPECT_NEAR(mapped->y, expected.y, 1e-6);
            EXPECT_DOUBLE_EQ(world[2], -2.0 * 20.0);  // sample 5 at 4 ms: 20 ms, down
        }
    }
    // The world's origin is the first trace: coordinates stay small for the renderers' floats.
    const auto first = f.worldOf(0.0, 0.0, 0.0);
    EXPECT_NEAR(first[0], 0.0, 1e-9);
    EXPECT_NEAR(first[1], 0.0, 1e-9);
    // Bins at their true sizes, whatever the line numbers' steps (inlines go by 2).
    EXPECT_NEAR(length(f.worldOf(0, 0, 1), first), test::kRotatedInlineBin, 1e-9);
    EXPECT_NEAR(length(f.worldOf(0, 1, 0), first), test::kRotatedCrosslineBin, 1e-9);
    // The inline direction along the azimuth (clockwise from north).
    const auto inlineDirection = f.inlineDirection();
    EXPECT_NEAR(inlineDirection[0], std::sin(test::kRotatedAzimuthDeg * kPi / 180.0), 1e-9);
    EXPECT_NEAR(inlineDirection[1], std::cos(test::kRotatedAzimuthDeg * kPi / 180.0), 1e-9);
    EXPECT_TRUE(f.mirrored());  // crosslines clockwise from the inlines
    // Index coordinates back from the world, fractions too.
    const auto index = f.indexOf(f.worldOf(3.25, 7.5, 11.75));
    EXPECT_NEAR(index[0], 3.25, 1e-9);
    EXPECT_NEAR(index[1], 7.5, 1e-9);
    EXPECT_NEAR(index[2], 11.75, 1e-9);
}

TEST(GeoreferencedScene, TheVolumeAndItsMatricesAreWhereTheFrameSays) {
    Scene scene(test::rotatedWorkArea(), options(2.0));
    const SurveyFrame& f = scene.frame();
    // dataToWorld is a rotation (or a mirror): the image data's distances are the world's.
    const std::array<double, 16> r = f.dataToWorld();
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
            double dot = 0.0;
            for (int k = 0; k < 3; ++k) {
                dot +=
                    r[static_cast<std::size_t>(4 * k + a)] * r[static_cast<std::size_t>(4 * k + b)];
            }
            EXPECT_NEAR(dot, a == b ? 1.0 : 0.0, 1e-9);
        }
    }
    // The prop places every corner of the image data at the frame's world point.
    vtkMatrix4x4* placed = scene.volumeProp()->GetMatrix();
    vtkImageData* image = scene.imageData();
    const double last[3] = {test::kSamples - 1.0, test::kCrosslines - 1.0, test::kInlines - 1.0};
    for (int corner = 0; corner < 8; ++corner) {
        const double index[3] = {(corner & 1) ? last[0] : 0.0, (corner & 2) ? last[1] : 0.0,
                                 (corner & 4) ? last[2] : 0.0};
        double point[4] = {0.0, 0.0, 0.0, 1.0};
        for (int a = 0; a < 3; ++a) {
            point[a] = image->GetOrigin()[a] + index[a] * image->GetSpacing()[a];
        }
        double world[4];
        placed->MultiplyPoint(point, world);
        const auto expected = f.worldOf(index[0], index[1], index[2]);
        for (int a = 0; a < 3; ++a) {
            EXPECT_NEAR(world[a], expected[static_cast<std::size_t>(a)], 1e-6) << corner;
        }
    }
}

TEST(GeoreferencedScene, APickedPointKnowsItsMapPositionAndLines) {
    const volume::OpenWorkArea area = test::rotatedWorkArea();
    const workarea::SurveyMap map = *workarea::SurveyMap::of(area.manifest);
    Scene scene(test::rotatedWorkArea(), options(1.0));
    const auto point = scene.surveyPointAt(scene.frame().worldOf(30.2, 7.9, 5.1));
    ASSERT_TRUE(point.has_value());
    EXPECT_DOUBLE_EQ(point->inlineNumber, 110.0);
    EXPECT_DOUBLE_EQ(point->crosslineNumber, 308.0);
    EXPECT_DOUBLE_EQ(point->timeMs, 120.0);
    ASSERT_TRUE(point->map.has_value());
    EXPECT_NEAR(point->map->x, map.at(5.0, 8.0).x, 1e-6);
    EXPECT_NEAR(point->map->y, map.at(5.0, 8.0).y, 1e-6);
    // Without coordinates the world is line numbers and nothing is on the map.
    Scene plain(test::syntheticWorkArea(), options(1.0));
    EXPECT_FALSE(plain.frame().georeferenced());
    EXPECT_FALSE(plain.surveyPointAt(plain.frame().worldOf(3, 3, 3))->map.has_value());
}

TEST(GeoreferencedScene, BoreholesAreShownInTimeAtTheirMapPosition) {
    const volume::OpenWorkArea area = test::rotatedWorkArea();
    const workarea::MapPoint trace = workarea::SurveyMap::of(area.manifest)->at(5.0, 8.0);
    Scene scene(test::rotatedWorkArea(), options(1.5));
    const SurveyFrame& f = scene.frame();
    // 120 m below elevation 0 at 2000 m/s two-way: 120 ms, sample 30 of trace (5, 8).
    const auto world = f.worldOfMap(trace.x, trace.y, -120.0);
    const auto expected = f.worldOf(30.0, 8.0, 5.0);
    for (std::size_t a = 0; a < 3; ++a) {
        EXPECT_NEAR(world[a], expected[a], 1e-6);
    }
    WellDisplay well;
    well.name = "W-1";
    well.x = trace.x;
    well.y = trace.y;
    well.collarZ = 0.0;
    well.intervals.push_back({-20.0, -140.0, {250, 200, 0}, "sand"});
    scene.setWells({well});
    ASSERT_EQ(scene.wells().size(), 1u);
}

TEST(GeoreferencedScene, SlicesAreNormalToTheirLinesAndMoveAlongThem) {
    Scene scene(test::rotatedWorkArea(), options(1.0));
    const SurveyFrame& f = scene.frame();
    const SliceId il = *scene.primarySlice(SliceAxis::InLine);
    const SliceId xl = *scene.primarySlice(SliceAxis::CrossLine);
    const auto along = [&](const std::array<double, 3>& a, const std::array<double, 3>& b,
                           const std::array<double, 3>& n) {
        return (b[0] - a[0]) * n[0] + (b[1] - a[1]) * n[1] + (b[2] - a[2]) * n[2];
    };
    // An inline's own traces lie in its plane; the next inline lies one bin along its normal.
    const auto n = scene.sliceNormal(il);
    EXPECT_NEAR(along(f.worldOf(0, 0, 4), f.worldOf(9, 20, 4), n), 0.0, 1e-9);
    EXPECT_NEAR(std::fabs(along(f.worldOf(0, 0, 4), f.worldOf(0, 0, 5), n)),
                test::kRotatedInlineBin, 1e-9);
    EXPECT_NEAR(along(f.worldOf(0, 3, 0), f.worldOf(9, 3, 20), scene.sliceNormal(xl)), 0.0, 1e-9);
    // Moved to a world point: the nearest line, wherever on it the point lies.
    scene.moveSliceToWorldPoint(il, f.worldOf(12.0, 27.0, 9.2));
    EXPECT_EQ(scene.sliceIndex(il), 9);
    scene.moveSliceToWorldPoint(xl, f.worldOf(3.0, 5.4, 20.0));
    EXPECT_EQ(scene.sliceIndex(xl), 5);
}

TEST(GeoreferencedScene, TheCameraLooksAlongTheSurveysOwnAxes) {
    Shown shown(test::rotatedWorkArea(), options(1.0));
    Scene& scene = shown.scene;
    const SurveyFrame& f = scene.frame();
    vtkCamera* camera = scene.renderer()->GetActiveCamera();
    const auto offset = [&] {
        const double* p = camera->GetPosition();
        const double* c = camera->GetFocalPoint();
        return std::array<double, 3>{p[0] - c[0], p[1] - c[1], p[2] - c[2]};
    };
    const auto dot = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    };
    // Azimuth 0: on the first inline's side; 90: on the last crossline's.
    scene.setViewAngles(0.0, 0.0);
    EXPECT_LT(dot(offset(), f.inlineDirection()), -0.99 * length(offset(), {0, 0, 0}));
    scene.setViewAngles(90.0, 0.0);
    EXPECT_GT(dot(offset(), f.crosslineDirection()), 0.99 * length(offset(), {0, 0, 0}));
    // Along an inline: crosslines increase to the right; along a crossline, inlines do.
    scene.viewAlong(SliceAxis::InLine);
    EXPECT_LT(test::displayed(scene.renderer(), f.worldOf(20, 0, 12))[0],
              test::displayed(scene.renderer(), f.worldOf(20, test::kCrosslines - 1, 12))[0]);
    scene.viewAlong(SliceAxis::CrossLine);
    EXPECT_LT(test::displayed(scene.renderer(), f.worldOf(20, 16, 0))[0],
              test::displayed(scene.renderer(), f.worldOf(20, 16, test::kInlines - 1))[0]);
    // From above: a map, north up.
    scene.viewAlong(SliceAxis::TimeSlice);
    const auto centre = f.worldOf(20, 16, 12);
    EXPECT_LT(test::displayed(scene.renderer(), centre)[1],
              test::displayed(scene.renderer(), {centre[0], centre[1] + 100.0, centre[2]})[1]);
}

// The rotated, mirrored survey in every renderer: VTK's mappers agree with seisview's, as they do
// on the survey in line numbers.
TEST(GeoreferencedSceneRender, EveryRendererDrawsTheRotatedSurveyAlike) {
    Scene::Options o = sceneOptions(false);
    o.verticalScale = 3.0;  // 156 ms as deep as the survey is wide
    Shown s(test::rotatedWorkArea(), o);
    s.scene.setViewAngles(35.0, 25.0);
    s.scene.setRendererKind(RendererKind::Improved);
    const render::Image ours = s.frame();
    EXPECT_GT(test::meanRgb(ours), 0.01);
    for (RendererKind kind : {RendererKind::VtkFixed, RendererKind::VtkGpu}) {
        SCOPED_TRACE(rendererName(kind));
        s.scene.setRendererKind(kind);
        expectClose(s.frame(), ours, kind, "rotated-survey");
    }
}

// The first picture a new user sees: the default survey (seis synth's defaults, converted) as
// the window opens it: time 0.6 times as deep as the survey is wide, an inline, a crossline and a
// time slice through the middle, the volume in the seismic-strong preset, the oblique view, the
// colour bar and the north arrow.
TEST(GeoreferencedSceneGolden, TheDefaultSurveysDefaultView) {
    test::TempDir dir;
    segy::writeSyntheticSurvey((dir / "default.sgy").string(), segy::SyntheticSpec{});
    workarea::convertToWorkArea((dir / "default.sgy").string(), (dir / "wa").string());
    volume::OpenWorkArea area = volume::openWorkArea((dir / "wa").string());
    Scene::Options o;
    o.verticalScale = 0.6 * SurveyFrame::automaticVerticalScale(area.manifest);
    o.threads = 2;
    Shown s(std::move(area), o, 320, 240);
    s.scene.setTransferPreset(*builtInPreset("seismic-strong"));
    s.scene.setColorBarVisible(true);
    s.scene.setNorthArrowVisible(true);
    s.scene.resetCamera();
    EXPECT_TRUE(test::matchesGolden(s.frame(), "default-view"));
}

}  // namespace
}  // namespace seisview::scene
