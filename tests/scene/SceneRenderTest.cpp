// The scene rendered offscreen through OSMesa: where voxels land in every renderer, our mapper
// against the render layer, intermixing with an opaque slice, renderers swapped in one scene,
// golden images and how strict their comparison is.

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPropAssembly.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "SceneTestSupport.h"
#include "ShownScene.h"
#include "seisview/render/RayCaster.h"
#include "seisview/scene/ImageFiles.h"
#include "seisview/scene/ImprovedVolumeMapper.h"
#include "seisview/scene/OffscreenWindow.h"
#include "seisview/scene/Scene.h"
#include "seisview/scene/VtkBridge.h"
#include "seisview/scene/VtkMappers.h"
#include "seisview/scene/WindowCapture.h"

namespace seisview::scene {
namespace {

using test::brightCentre;
using test::displayed;
using test::kCrosslines;
using test::kInlines;
using test::kSamples;

// Premultiplied `front` over opaque `back`.
render::Image over(const render::Image& front, const render::Image& back) {
    render::Image out(back.width, back.height);
    for (std::size_t i = 0; i < out.rgba.size(); i += 4) {
        const float a = front.rgba[i + 3];
        for (int c = 0; c < 3; ++c) {
            out.rgba[i + c] = front.rgba[i + c] + (1.0f - a) * back.rgba[i + c];
        }
        out.rgba[i + 3] = 1.0f;
    }
    return out;
}

render::Image overBlack(const render::Image& front) {
    render::Image black(front.width, front.height);
    for (std::size_t i = 3; i < black.rgba.size(); i += 4) {
        black.rgba[i] = 1.0f;
    }
    return over(front, black);
}

// The frame where the synthetic survey's volume is axis-aligned, worked out by hand from the
// survey (not by placedView): p = (sample * 2, crossline index, inline index * 2), world =
// (p.z + 100, p.y + 300, -p.x).
const render::Placement kPlacement{{0.0, 0.0, 0.0}, {2.0, 1.0, 2.0}};
render::Vec3 toPlacementFrame(const render::Vec3& w, bool point) {
    return point ? render::Vec3{-w.z, w.y - 300.0, w.x - 100.0} : render::Vec3{-w.z, w.y, w.x};
}
render::Camera placementCamera(vtkCamera* vtk) {
    render::Camera c = cameraOf(vtk);
    c.position = toPlacementFrame(c.position, true);
    c.focalPoint = toPlacementFrame(c.focalPoint, true);
    c.viewUp = toPlacementFrame(c.viewUp, false);
    return c;
}

// A 3x3x3 cube of ones around one voxel, zero elsewhere.
constexpr std::int64_t kCubeSample = 27;
constexpr std::int64_t kCubeCrossline = 9;
constexpr std::int64_t kCubeInline = 15;
volume::OpenWorkArea cubeWorkArea() {
    return test::workAreaOf([](std::int64_t i, std::int64_t j, std::int64_t k) {
        const bool inside = std::abs(i - kCubeSample) <= 1 && std::abs(j - kCubeCrossline) <= 1 &&
                            std::abs(k - kCubeInline) <= 1;
        return inside ? 1.0f : 0.0f;
    });
}

render::TransferFunction whiteAboveHalf() {
    render::TransferFunction t;
    t.color.addPoint(0.0, 1.0, 1.0, 1.0);
    t.opacity.addPoint(0.45, 0.0);
    t.opacity.addPoint(0.55, 1.0);
    t.unitDistance = 1.0;
    return t;
}

// Looks at the scene along an axis with a parallel camera, about 1.8 pixels per world unit.
void lookCloselyAlong(Shown& s, SliceAxis axis) {
    s.scene.viewAlong(axis);
    vtkCamera* camera = s.scene.renderer()->GetActiveCamera();
    camera->ParallelProjectionOn();
    camera->SetParallelScale(20.0);
}

// The volume's bright spot is where `world` shows. Half a crossline (the smallest spacing) is 0.9
// pixels here. VTK's fixed-point mapper's image is stretched by (W - 1) / W on its way to the
// screen (see kFixedRmse), up to half a pixel near the borders.
void expectBrightSpotAt(Shown& s, RendererKind kind, const std::array<double, 3>& world,
                        const std::string& name) {
    s.scene.setRendererKind(kind);
    const render::Image image = s.frame();
    const auto centre = brightCentre(image);
    const auto expected = displayed(s.scene.renderer(), world);
    const double tolerance = kind == RendererKind::VtkFixed ? 0.55 : 0.3;
    EXPECT_NEAR(centre[0], expected[0], tolerance);
    EXPECT_NEAR(centre[1], expected[1], tolerance);
    if (std::fabs(centre[0] - expected[0]) > tolerance ||
        std::fabs(centre[1] - expected[1]) > tolerance) {
        test::writeFailure(name + "-" + rendererName(kind), image, nullptr);
    }
    if (kind == RendererKind::Improved) {
        EXPECT_TRUE(s.improved()->GetLastError().empty()) << s.improved()->GetLastError();
    }
}

// Nearest-neighbour upscaling: what a scaled still of the view gives.
render::Image upscaled(const render::Image& image, int scale) {
    render::Image out(image.width * scale, image.height * scale);
    for (int y = 0; y < out.height; ++y) {
        for (int x = 0; x < out.width; ++x) {
            std::copy_n(image.pixel(x / scale, y / scale), 4, out.pixel(x, y));
        }
    }
    return out;
}

TEST(SceneRender, TwiceTheSizeByTilesIsADirectRenderOfThatSize) {
    volume::OpenWorkArea decreasing = test::syntheticWorkArea();
    decreasing.manifest.inlines = {146, 100, -2, kInlines};  // a mirroring matrix
    for (const bool mirrored : {false, true}) {
        SCOPED_TRACE(mirrored ? "decreasing inlines" : "increasing inlines");
        const auto workArea = [&] { return mirrored ? decreasing : test::syntheticWorkArea(); };
        Shown view(workArea());
        Shown twice(workArea(), sceneOptions(), 2 * kWidth, 2 * kHeight);
        // The view as the user sees it (an OSMesa window's first frame sets its buffer's size),
        // then the export at twice its size.
        const render::Image still = upscaled(view.frame(), 2);
        const render::Image tiled = captureWindow(view.window.window(), 2);
        const render::Image direct = twice.frame();
        ASSERT_EQ(tiled.width, direct.width);
        ASSERT_EQ(tiled.height, direct.height);
        ASSERT_GT(test::meanRgb(direct), 0.05);
        const render::ImageError error = render::compareImages(tiled, direct);
        // A still of the view, scaled up: how far a picture that is not rendered anew is.
        const render::ImageError scaled = render::compareImages(still, direct);
        if (error.rmse > 1.5) {
            test::writeFailure(mirrored ? "tiled-mirrored" : "tiled", tiled, &direct);
        }
        // A slice's edge may rasterise a pixel differently next to a tile's border; the
        // volume, everywhere else, is the same.
        EXPECT_LT(error.rmse, 1.5) << "max difference " << error.maxDifference;
        EXPECT_LT(error.shareOffBy2, 0.002);
        EXPECT_LT(error.rmse, 0.2 * scaled.rmse) << "the scaled still is off by " << scaled.rmse;
        EXPECT_TRUE(view.improved()->GetLastError().empty()) << view.improved()->GetLastError();
        // And the view draws its own size again afterwards.
        EXPECT_EQ(render::compareImages(upscaled(view.frame(), 2), still).rmse, 0.0);
    }
}

TEST(SceneRender, VolumePreparedOnAnotherThreadDrawsTheSameFrame) {
    Shown prepared;
    auto job = prepared.scene.volumePreparation();
    ASSERT_TRUE(job);
    std::vector<double> heard;
    std::thread worker([&job, &heard] {
        job([&heard](double fraction) {
            heard.push_back(fraction);
            return true;
        });
    });
    worker.join();
    ASSERT_FALSE(heard.empty());
    EXPECT_DOUBLE_EQ(heard.back(), 1.0);
    EXPECT_TRUE(std::is_sorted(heard.begin(), heard.end())) << "one bar: the copy, then levels";
    EXPECT_FALSE(prepared.scene.volumePreparation()) << "nothing is left to prepare";
    Shown direct;
    const render::Image expected = direct.frame();
    const render::Image actual = prepared.frame();
    ASSERT_GT(test::meanRgb(actual), 0.0);
    EXPECT_EQ(actual.rgba, expected.rgba);
    EXPECT_FALSE(direct.scene.volumePreparation()) << "a frame prepares as well";
}

TEST(SceneRender, CancelledPreparationLeavesTheWorkForTheFirstFrame) {
    Shown s;
    auto job = s.scene.volumePreparation();
    ASSERT_TRUE(job);
    EXPECT_THROW(job([](double) { return false; }), render::QuantizationCancelled);
    EXPECT_TRUE(s.scene.volumePreparation());
    EXPECT_GT(test::meanRgb(s.frame()), 0.0);
    EXPECT_FALSE(s.scene.volumePreparation());
    s.scene.setRendererKind(RendererKind::VtkFixed);
    EXPECT_FALSE(s.scene.volumePreparation()) << "VTK's mappers have nothing to prepare";
}

TEST(SceneRender, APreparationForAnEarlierBudgetLeavesTheFinerLevelToPrepare) {
    Scene::Options options = sceneOptions();
    options.memoryBudget = 1;  // no copy fits: the frames take the coarsest level
    Shown s(test::syntheticWorkArea(), options);
    auto job = s.scene.volumePreparation();
    ASSERT_TRUE(job);
    s.scene.setMemoryBudget(std::uint64_t{1} << 30);  // room for the volume's own copy now
    // The job handed out for the old budget ends after the change: it marks its own budget's
    // work done, not the new budget's (a job that was running would have made only the old
    // budget's level; this one, run now, happens to find the new budget and make its copy).
    job({});
    EXPECT_TRUE(s.scene.volumePreparation()) << "the new budget's preparation is still asked for";
}

TEST(SceneRender, AVoxelLandsAtItsWorldPointInEveryRenderer) {
    Shown s(cubeWorkArea(), sceneOptions(false));
    s.scene.setTransferFunction(whiteAboveHalf());
    const std::array<double, 3> world =
        s.scene.frame().worldOf(kCubeSample, kCubeCrossline, kCubeInline);
    EXPECT_DOUBLE_EQ(world[0], 130.0);  // inline 100 + 15 * 2
    EXPECT_DOUBLE_EQ(world[1], 309.0);  // crossline 300 + 9
    EXPECT_DOUBLE_EQ(world[2], -54.0);  // 27 * 4 ms, half a world unit per ms, downwards
    for (SliceAxis view : {SliceAxis::InLine, SliceAxis::TimeSlice}) {
        lookCloselyAlong(s, view);
        for (RendererKind kind : kAllRenderers) {
            SCOPED_TRACE(std::string(rendererName(kind)) + " looking along " + sliceAxisName(view));
            expectBrightSpotAt(s, kind, world, std::string("voxel-") + sliceAxisName(view));
        }
    }
}

// Inlines numbered downwards (146, 144, ...): the prop matrix mirrors, which our mapper renders
// in the mirrored world and draws with its columns reversed.
TEST(SceneRender, AVoxelLandsAtItsWorldPointWithDecreasingInlines) {
    volume::OpenWorkArea w = cubeWorkArea();
    w.manifest.inlines = {146, 100, -2, kInlines};
    Shown s(std::move(w), sceneOptions(false));
    s.scene.setTransferFunction(whiteAboveHalf());
    const std::array<double, 3> world =
        s.scene.frame().worldOf(kCubeSample, kCubeCrossline, kCubeInline);
    EXPECT_DOUBLE_EQ(world[0], 116.0);          // 146 - 15 * 2
    lookCloselyAlong(s, SliceAxis::TimeSlice);  // map view: inlines to the right
    for (RendererKind kind : kAllRenderers) {
        SCOPED_TRACE(rendererName(kind));
        expectBrightSpotAt(s, kind, world, "voxel-decreasing");
    }
    // An interactive frame's rays, fewer than the pixels, mirrored too.
    s.scene.setInteractiveOptions(1.7, 1.0);  // 57 x 43 rays: not a whole number a pixel
    s.scene.setInteractive(true);
    SCOPED_TRACE("interactive, one ray every 1.7 pixels");
    expectBrightSpotAt(s, RendererKind::Improved, world, "voxel-decreasing-interactive");
    EXPECT_TRUE(s.improved()->GetLastFrameInteractive());
    EXPECT_LT(s.improved()->GetLastImage().width, kWidth);
}

TEST(SceneRender, ASliceShowsAVoxelAtItsWorldPoint) {
    Shown s(cubeWorkArea(), sceneOptions(false));
    s.scene.setVolumeVisible(false);
    const SliceId slice = s.scene.addSliceAt(SliceAxis::TimeSlice, kCubeSample * 4.0);
    EXPECT_EQ(s.scene.sliceIndex(slice), kCubeSample);
    s.scene.setSliceColorMap(slice, {ColorMapName::Grey, {0.0, 1.0}});
    lookCloselyAlong(s, SliceAxis::TimeSlice);
    const render::Image image = s.frame();
    const auto centre = brightCentre(image);
    const auto expected = displayed(
        s.scene.renderer(), s.scene.frame().worldOf(kCubeSample, kCubeCrossline, kCubeInline));
    EXPECT_NEAR(centre[0], expected[0], 0.3);
    EXPECT_NEAR(centre[1], expected[1], 0.3);
}

TEST(SceneRender, OurMapperDrawsTheRenderLayersImage) {
    Shown s;
    s.showSlices(false);
    const render::Image window = s.frame();
    ImprovedVolumeMapper* mapper = s.improved();
    ASSERT_NE(mapper, nullptr);
    ASSERT_TRUE(mapper->GetLastError().empty()) << mapper->GetLastError();
    EXPECT_FALSE(mapper->GetLastFrameInteractive());

    render::RayCaster caster(s.scene.workArea().volume, kPlacement, 2);
    render::RenderOptions options;
    options.sampleDistance = s.scene.sampleDistance();
    const render::Camera camera = placementCamera(s.scene.renderer()->GetActiveCamera());
    const render::Image expected =
        caster.render(camera, s.scene.transferFunction(), kWidth, kHeight, options);
    const render::ImageError same = render::compareImages(mapper->GetLastImage(), expected);
    EXPECT_EQ(same.maxDifference, 0.0) << "the mapper renders another camera or placement";
    EXPECT_GT(test::meanRgb(overBlack(expected)), 0.02);

    // What the window shows is that image over the black background, to 8 bits.
    const render::ImageError shown = render::compareImages(window, overBlack(expected));
    EXPECT_LE(shown.maxDifference, 1.0);
    if (shown.maxDifference > 1.0) {
        const render::Image e = overBlack(expected);
        test::writeFailure("mapper-window", window, &e);
    }

    // And the ground truth agrees.
    const render::Image reference = render::renderReference(
        s.scene.workArea().volume, kPlacement, camera, s.scene.transferFunction(), kWidth, kHeight);
    const render::ImageError truth = render::compareImages(window, overBlack(reference));
    EXPECT_LT(truth.rmse, 1.5);
}

// An interactive frame with fewer rays than pixels: the mapper keeps the rays' own image, and the
// window shows it filled in between the rays as the ray caster fills it in (the texture unit's
// bilinear weights, to 8 bits), the rays where the ray caster places them.
TEST(SceneRender, InteractiveFramesShowTheRaysFilledInBetween) {
    Shown s;
    s.showSlices(false);
    // Not a divisor of the window's size either: the rays cover more than the window.
    constexpr double kRaySpacing = 1.7;
    s.scene.setInteractiveOptions(kRaySpacing, 1.0);
    s.scene.setInteractive(true);
    const render::Image window = s.frame();
    ImprovedVolumeMapper* mapper = s.improved();
    ASSERT_TRUE(mapper->GetLastFrameInteractive());
    ASSERT_TRUE(mapper->GetLastError().empty()) << mapper->GetLastError();
    EXPECT_EQ(mapper->GetLastImage().width, 57);   // ceil(96 / 1.7)
    EXPECT_EQ(mapper->GetLastImage().height, 43);  // ceil(72 / 1.7)

    render::RayCaster caster(s.scene.workArea().volume, kPlacement, 2);
    render::RenderOptions options;
    options.sampleDistance = s.scene.sampleDistance();
    options.imageSampleDistance = kRaySpacing;
    const render::Camera camera = placementCamera(s.scene.renderer()->GetActiveCamera());
    const render::Image filled =
        caster.render(camera, s.scene.transferFunction(), kWidth, kHeight, options);
    EXPECT_GT(test::meanRgb(overBlack(filled)), 0.02);
    const render::ImageError shown = render::compareImages(window, overBlack(filled));
    EXPECT_LE(shown.maxDifference, 2.0);
    EXPECT_LT(shown.rmse, 0.6);
    if (shown.maxDifference > 2.0) {
        const render::Image e = overBlack(filled);
        test::writeFailure("interactive-window", window, &e);
    }

    // Half a pixel off along either axis would show: the test tells.
    for (const bool across : {true, false}) {
        render::Image shifted = filled;
        for (int y = 0; y < kHeight; ++y) {
            for (int x = 0; x < kWidth; ++x) {
                const float* before = across ? filled.pixel(std::max(0, x - 1), y)
                                             : filled.pixel(x, std::max(0, y - 1));
                for (int c = 0; c < 4; ++c) {
                    shifted.pixel(x, y)[c] = 0.5f * (filled.pixel(x, y)[c] + before[c]);
                }
            }
        }
        EXPECT_GT(render::compareImages(window, overBlack(shifted)).rmse, 2.0 * shown.rmse)
            << (across ? "across" : "up");
    }
}

// Nothing but the volume in the renderer: no geometry can end a ray, the depth buffer is not read.
// A slice, or a prop that is not a vtkProp3D (a widget's representation, an assembly), can.
TEST(SceneRender, AFrameWithoutGeometryReadsNoDepth) {
    Shown s;
    s.showSlices(false);
    s.frame();
    EXPECT_TRUE(s.improved()->GetLastDepth().distance.empty());
    s.showSlices(true);
    s.frame();
    EXPECT_EQ(s.improved()->GetLastDepth().distance.size(),
              static_cast<std::size_t>(kWidth) * kHeight);

    s.showSlices(false);
    vtkNew<vtkPoints> points;
    points->InsertNextPoint(0.0, 0.0, 0.0);
    vtkNew<vtkCellArray> vertices;
    const vtkIdType first = 0;
    vertices->InsertNextCell(1, &first);
    vtkNew<vtkPolyData> dot;
    dot->SetPoints(points);
    dot->SetVerts(vertices);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(dot);
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    vtkNew<vtkPropAssembly> assembly;
    assembly->AddPart(actor);
    s.scene.renderer()->AddViewProp(assembly);
    s.frame();
    EXPECT_EQ(s.improved()->GetLastDepth().distance.size(),
              static_cast<std::size_t>(kWidth) * kHeight);
    s.scene.renderer()->RemoveViewProp(assembly);
}

// An opaque time slice through the middle: behind it the volume is hidden, in front of it the
// volume is composited over it.
TEST(SceneRender, RaysEndAtAnOpaqueSlice) {
    Shown s;
    const SliceAxis hidden[] = {SliceAxis::InLine, SliceAxis::CrossLine};
    for (SliceAxis axis : hidden) {
        s.scene.setSliceVisible(*s.scene.primarySlice(axis), false);
    }
    const SliceId plane = *s.scene.primarySlice(SliceAxis::TimeSlice);
    s.scene.renderer()->GetActiveCamera()->Zoom(1.6);
    s.scene.setSliceIndex(plane, kSamples / 2);
    const render::Image both = s.frame();
    s.scene.setVolumeVisible(false);
    const render::Image sliceOnly = s.frame();
    s.scene.setVolumeVisible(true);

    // The ray lengths to the plane, worked out from the camera.
    vtkCamera* vtk = s.scene.renderer()->GetActiveCamera();
    const render::Camera world = cameraOf(vtk);
    const render::RayGenerator rays(world, kWidth, kHeight);
    const double planeZ = -0.5 * 4.0 * (kSamples / 2);
    render::DepthImage depth;
    depth.width = kWidth;
    depth.height = kHeight;
    depth.distance.assign(static_cast<std::size_t>(kWidth) * kHeight,
                          std::numeric_limits<double>::infinity());
    int onPlane = 0;
    for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
            const render::Ray r = rays.ray(x, y);
            const double t = (planeZ - r.origin.z) / r.direction.z;
            const double hx = r.origin.x + t * r.direction.x;
            const double hy = r.origin.y + t * r.direction.y;
            if (t > 0.0 && hx >= 100.0 && hx <= 146.0 && hy >= 300.0 && hy <= 331.0) {
                depth.distance[static_cast<std::size_t>(y) * kWidth + x] = t;
                ++onPlane;
            }
        }
    }
    ASSERT_GT(onPlane, kWidth * kHeight / 10) << "the plane is hardly in view";
    render::RayCaster caster(s.scene.workArea().volume, kPlacement, 2);
    render::RenderOptions options;
    options.sampleDistance = s.scene.sampleDistance();
    const render::Camera camera = placementCamera(vtk);
    const render::Image cut =
        caster.render(camera, s.scene.transferFunction(), kWidth, kHeight, options, &depth);
    const render::Image uncut =
        caster.render(camera, s.scene.transferFunction(), kWidth, kHeight, options);
    const render::Image expected = over(cut, sliceOnly);
    const render::Image wrong = over(uncut, sliceOnly);

    const render::ImageError error = render::compareImages(both, expected);
    const render::ImageError wrongError = render::compareImages(both, wrong);
    // Pixels on the plane's rim may be covered by the rasteriser or not.
    EXPECT_LT(error.shareOffBy2, 0.02);
    EXPECT_LT(error.rmse, 1.5);
    EXPECT_GT(wrongError.rmse, 4.0 * std::max(error.rmse, 1.0))
        << "the volume behind the plane barely shows: the test does not tell";
    if (error.shareOffBy2 >= 0.02 || error.rmse >= 1.5) {
        test::writeFailure("intermix", both, &expected);
    }
}

TEST(SceneRender, InteractiveFramesAreCoarser) {
    Shown s;
    s.showSlices(false);
    s.scene.setInteractiveOptions(2.0, 2.0);  // fixed, not adaptive
    s.frame();
    const std::uint64_t stillSamples = s.improved()->GetLastReport().samples;
    EXPECT_FALSE(s.improved()->GetLastFrameInteractive());
    s.scene.setInteractive(true);
    s.frame();
    EXPECT_TRUE(s.improved()->GetLastFrameInteractive());
    const std::uint64_t interactiveSamples = s.improved()->GetLastReport().samples;
    // One ray per 2x2 pixels and twice the sample distance: about an eighth of the samples.
    EXPECT_LT(interactiveSamples * 4, stillSamples);
    s.scene.setInteractive(false);
    s.frame();
    EXPECT_FALSE(s.improved()->GetLastFrameInteractive());
    EXPECT_EQ(s.improved()->GetLastReport().samples, stillSamples);
}

// By default interactive frames are as coarse as the allocated time needs: still quality when
// the frame fits, the ray caster's coarsest level when the time allocated is tiny.
TEST(SceneRender, InteractiveFramesFitTheAllocatedTime) {
    Shown s;
    s.showSlices(false);
    s.frame();
    const std::uint64_t stillSamples = s.improved()->GetLastReport().samples;
    const double stillSeconds = s.improved()->GetLastRenderSeconds();
    ASSERT_GT(stillSeconds, 0.0);
    // 0.9 s: interactive, but far more than this small frame needs.
    s.window.window()->SetDesiredUpdateRate(1.0 / 0.9);
    s.frame();
    EXPECT_TRUE(s.improved()->GetLastFrameInteractive());
    EXPECT_EQ(s.improved()->GetLastReport().samples, stillSamples);
    // A millionth of the still frame's time: the coarsest level.
    s.window.window()->SetDesiredUpdateRate(1e6 / stillSeconds);
    s.frame();
    EXPECT_TRUE(s.improved()->GetLastFrameInteractive());
    EXPECT_LT(s.improved()->GetLastReport().samples * 8, stillSamples);
}

TEST(SceneRender, SwappingRenderersKeepsTheImage) {
    Shown s;
    s.showSlices(false);
    const render::Image improved = s.frame();
    for (RendererKind kind : {RendererKind::VtkFixed, RendererKind::VtkGpu}) {
        SCOPED_TRACE(rendererName(kind));
        s.scene.setRendererKind(kind);
        expectClose(s.frame(), improved, kind, "swap");
    }
    s.scene.setRendererKind(RendererKind::Improved);
    EXPECT_EQ(render::compareImages(s.frame(), improved).maxDifference, 0.0);
}

// With the slices cutting the volume: VTK's mappers end their rays at them as ours does.
TEST(SceneRender, SwappingRenderersKeepsTheImageWithSlices) {
    Shown s;
    const render::Image improved = s.frame();
    for (RendererKind kind : {RendererKind::VtkFixed, RendererKind::VtkGpu}) {
        SCOPED_TRACE(rendererName(kind));
        s.scene.setRendererKind(kind);
        expectClose(s.frame(), improved, kind, "swap-slices");
    }
}

// --- Golden images ----------------------------------------------------------------------------

TEST(SceneGolden, ThreeSlices) {
    Shown s;
    s.scene.setVolumeVisible(false);
    EXPECT_TRUE(test::matchesGolden(s.frame(), "three-slices"));
}

TEST(SceneGolden, InlineSectionSeenAlongTheInlines) {
    Shown s;
    s.scene.setVolumeVisible(false);
    s.scene.viewAlong(SliceAxis::InLine);
    EXPECT_TRUE(test::matchesGolden(s.frame(), "inline-section"));
}

TEST(SceneGolden, SlicesInOtherColourMapsAndOpacity) {
    Shown s;
    const AmplitudeRange range = s.scene.amplitudeRange();
    s.scene.setSliceColorMap(*s.scene.primarySlice(SliceAxis::InLine), {ColorMapName::Grey, range});
    s.scene.setSliceColorMap(*s.scene.primarySlice(SliceAxis::CrossLine),
                             {ColorMapName::Viridis, range});
    s.scene.setSliceOpacity(*s.scene.primarySlice(SliceAxis::TimeSlice), 0.5);
    EXPECT_TRUE(test::matchesGolden(s.frame(), "slices-grey-viridis-translucent"));
}

TEST(SceneGolden, VolumeAlone) {
    Shown s;
    s.showSlices(false);
    EXPECT_TRUE(test::matchesGolden(s.frame(), "volume-alone"));
}

// Goldens of our mapper and of VTK's GPU mapper (deterministic on llvmpipe). VTK's fixed-point
// mapper has none (see kFixedRmse); the placement and swap tests check it.
TEST(SceneGolden, VolumeCutBySlices) {
    Shown s;
    for (RendererKind kind : {RendererKind::Improved, RendererKind::VtkGpu}) {
        s.scene.setRendererKind(kind);
        EXPECT_TRUE(
            test::matchesGolden(s.frame(), std::string("volume-slices-") + rendererName(kind)));
    }
}

TEST(SceneGolden, VolumeCroppedBetweenSlices) {
    Shown s;
    const SliceId inlineA = *s.scene.primarySlice(SliceAxis::InLine);
    const SliceId inlineB = s.scene.addSlice(SliceAxis::InLine, 4);
    const SliceId timeA = s.scene.addSlice(SliceAxis::TimeSlice, 6);
    const SliceId timeB = s.scene.addSlice(SliceAxis::TimeSlice, 31);
    s.scene.setVolumeBoxBetweenSlices({inlineA, inlineB, timeA, timeB});
    const IndexBox box = *s.scene.volumeBox();
    EXPECT_EQ(box.inlines, (std::array<std::int64_t, 2>{4, kInlines / 2}));
    EXPECT_EQ(box.samples, (std::array<std::int64_t, 2>{6, 31}));
    EXPECT_EQ(box.crosslines, (std::array<std::int64_t, 2>{0, kCrosslines - 1}));
    s.showSlices(false);
    const render::Image improved = s.frame();
    EXPECT_TRUE(test::matchesGolden(improved, "volume-cropped"));
    // VTK's mappers crop the same box. On the cut faces the rays enter dense amplitudes and
    // where their first samples fall matters most: the GPU mapper within RMSE 5 there.
    for (RendererKind kind : {RendererKind::VtkFixed, RendererKind::VtkGpu}) {
        SCOPED_TRACE(rendererName(kind));
        s.scene.setRendererKind(kind);
        expectClose(s.frame(), improved, kind, "cropped", Tolerance{5.0, 0.15});
    }
}

TEST(SceneGolden, ExtremeTransferFunctions) {
    Shown s;
    s.showSlices(false);
    s.scene.setTransferPreset(*builtInPreset("opaque"));
    EXPECT_TRUE(test::matchesGolden(s.frame(), "transfer-opaque"));
    // Nothing visible: the slices alone, exactly.
    s.showSlices(true);
    s.scene.setTransferPreset(*builtInPreset("transparent"));
    EXPECT_TRUE(test::matchesGolden(s.frame(), "three-slices", 0.0));
}

// The comparison catches a slice one line off, a half-voxel shift and a wrong colour map.
TEST(SceneGolden, TheComparisonIsStrict) {
    {
        Shown s;
        s.scene.setVolumeVisible(false);
        const SliceId id = *s.scene.primarySlice(SliceAxis::InLine);
        s.scene.setSliceIndex(id, s.scene.sliceIndex(id) + 1);
        EXPECT_TRUE(test::differsFromGolden(s.frame(), "three-slices"));
    }
    {
        Shown s;
        s.scene.setVolumeVisible(false);
        // Half a sample down (1 world unit): the time slice moves, the others shift.
        for (SliceId id : s.scene.slices()) {
            s.scene.sliceProp(id)->SetPosition(0.0, 0.0, -1.0);
        }
        EXPECT_TRUE(test::differsFromGolden(s.frame(), "three-slices"));
    }
    {
        Shown s;
        s.scene.setVolumeVisible(false);
        s.scene.setSliceColorMap(*s.scene.primarySlice(SliceAxis::TimeSlice),
                                 {ColorMapName::Grey, s.scene.amplitudeRange()});
        EXPECT_TRUE(test::differsFromGolden(s.frame(), "three-slices"));
    }
    {
        Shown s;
        s.showSlices(false);
        render::TransferFunction t = s.scene.transferFunction();
        t.unitDistance *= 1.5;  // a little more transparent
        s.scene.setTransferFunction(t);
        EXPECT_TRUE(test::differsFromGolden(s.frame(), "volume-alone"));
    }
}

}  // namespace
}  // namespace seisview::scene

namespace seisview::scene {
namespace {

TEST(SceneRender, AxesInSurveyUnits) {
    Shown s(test::syntheticWorkArea(), sceneOptions(), 240, 180);
    const render::Image without = s.frame();
    EXPECT_FALSE(s.scene.axesVisible());
    s.scene.setAxesVisible(true);
    EXPECT_TRUE(s.scene.axesVisible());
    const render::Image with = s.frame();
    // Lines and labels are drawn where the background was.
    int lit = 0;
    for (std::size_t i = 0; i < with.rgba.size(); i += 4) {
        const bool wasBlack = without.rgba[i] + without.rgba[i + 1] + without.rgba[i + 2] == 0.0f;
        lit += wasBlack && with.rgba[i] + with.rgba[i + 1] + with.rgba[i + 2] > 0.0f;
    }
    EXPECT_GT(lit, 300);
    s.scene.setAxesVisible(false);
    EXPECT_EQ(render::compareImages(s.frame(), without).maxDifference, 0.0);
}

TEST(SceneRender, PickingFindsTheSliceAndItsSample) {
    Shown s;
    s.scene.viewAlong(SliceAxis::TimeSlice);  // map view: the time slice faces the camera
    s.frame();
    const SliceId t = *s.scene.primarySlice(SliceAxis::TimeSlice);
    const auto world = s.scene.frame().worldOf(static_cast<double>(s.scene.sliceIndex(t)), 5, 3);
    const auto at = displayed(s.scene.renderer(), world);
    const auto pick = s.scene.pick(at[0] + 0.5, at[1] + 0.5);
    ASSERT_TRUE(pick);
    EXPECT_EQ(pick->slice, t);
    EXPECT_EQ(pick->point.crosslineIndex, 5);
    EXPECT_EQ(pick->point.inlineIndex, 3);
    EXPECT_EQ(pick->point.sampleIndex, s.scene.sliceIndex(t));
    EXPECT_NEAR(pick->world[2], world[2], 1e-9);
    s.scene.setSliceVisible(t, false);  // then the ray goes on to a slice below, or nothing
    const auto below = s.scene.pick(at[0] + 0.5, at[1] + 0.5);
    EXPECT_TRUE(!below || below->slice != t);
    EXPECT_FALSE(s.scene.pick(0.5, 0.5)) << "a corner of the window shows no slice";
}

// A comparison through the scene is fair only if VTK's fixed-point mapper gets the threads
// seisview's ray caster gets.
TEST(SceneRender, FixedPointMapperRunsOnTheRayCastersThreads) {
    for (unsigned threads : {1u, 3u, 0u}) {
        Scene::Options o = sceneOptions();
        o.threads = threads;
        Shown s(test::syntheticWorkArea(), o);
        s.scene.setRendererKind(RendererKind::VtkFixed);
        auto* fixed =
            vtkFixedPointVolumeRayCastMapper::SafeDownCast(s.scene.volumeProp()->GetMapper());
        ASSERT_NE(fixed, nullptr);
        const unsigned expected = threads > 0 ? threads : std::thread::hardware_concurrency();
        EXPECT_EQ(fixed->GetNumberOfThreads(), static_cast<int>(expected)) << threads;
        EXPECT_EQ(rendererThreads(threads), expected);
        EXPECT_GT(test::meanRgb(s.frame()), 0.0);
    }
}

}  // namespace
}  // namespace seisview::scene
