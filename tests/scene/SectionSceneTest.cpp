// Oblique planes, random lines and clipping in the scene: what each samples, where it is drawn,
// picking on it, and the clip in every renderer and on the slices (golden images).

#include <vtkCamera.h>
#include <vtkPropCollection.h>
#include <vtkRenderer.h>

#include <cmath>
#include <string>

#include "SceneTestSupport.h"
#include "ShownScene.h"
#include "seisview/scene/ImageFiles.h"
#include "seisview/volume/Section.h"

namespace seisview::scene {
namespace {

using test::displayed;
using test::kCrosslines;
using test::kInlines;
using test::kSamples;

// The synthetic survey: inlines 100, 102, ... (24), crosslines 300, 301, ... (32), 40 samples.
constexpr double kMiddleInline = 100 + 2 * (kInlines / 2);
constexpr double kMiddleCrossline = 300 + kCrosslines / 2;

void hideAll(Shown& s) {
    s.showSlices(false);
    s.scene.setVolumeVisible(false);
}

TEST(SectionScene, AnAxisSliceSamplesTheFramesAxisSection) {
    Shown s;
    const SliceId inl = *s.scene.primarySlice(SliceAxis::InLine);
    const volume::Section& section = s.scene.sliceSection(inl);
    const volume::Section expected = s.scene.frame().axisSection(
        s.scene.workArea().volume.dims(), SliceAxis::InLine, s.scene.sliceIndex(inl));
    ASSERT_EQ(section.columns, expected.columns);
    EXPECT_EQ(section.rows, kSamples);
    EXPECT_EQ(s.scene.sliceKind(inl), SliceKind::Axis);
    EXPECT_THROW(s.scene.randomLineNodes(inl), std::logic_error);
    // Moved, it keeps its prop (a picker's list stays right) and the renderer no more props.
    vtkProp3D* prop = s.scene.sliceProp(inl);
    const int props = s.scene.renderer()->GetViewProps()->GetNumberOfItems();
    s.scene.setSliceIndex(inl, 3);
    EXPECT_EQ(s.scene.sliceProp(inl), prop);
    EXPECT_EQ(s.scene.sliceSection(inl).columns[0][2], 3.0);
    const SliceId line = s.scene.addRandomLine({{100.0, 300.0}, {140.0, 306.0}, {146.0, 331.0}});
    EXPECT_EQ(s.scene.renderer()->GetViewProps()->GetNumberOfItems(), props + 2);  // two panels
    s.scene.setRandomLineNodes(line, {{100.0, 300.0}, {146.0, 331.0}});
    EXPECT_EQ(s.scene.renderer()->GetViewProps()->GetNumberOfItems(), props + 1);
    s.scene.removeSlice(line);
    EXPECT_EQ(s.scene.renderer()->GetViewProps()->GetNumberOfItems(), props);
}

TEST(SectionScene, AnObliquePlaneIsDrawnWhereItCutsTheVolumeAndPicked) {
    Shown s;
    hideAll(s);
    const std::array<double, 3> centre =
        s.scene.frame().worldOf(kSamples / 2.0, kCrosslines / 2.0, kInlines / 2.0);
    const SliceId plane = s.scene.addPlane({centre, {1.0, -1.0, 0.6}});
    EXPECT_EQ(s.scene.sliceKind(plane), SliceKind::Plane);
    EXPECT_THROW(s.scene.sliceAxis(plane), std::logic_error);
    const volume::Section& section = s.scene.sliceSection(plane);
    ASSERT_FALSE(section.empty());
    ASSERT_NE(s.scene.sliceProp(plane), nullptr);
    EXPECT_EQ(s.scene.sliceOfProp(s.scene.sliceProp(plane)), plane);
    // Unit normal, as given.
    const auto n = s.scene.sliceNormal(plane);
    EXPECT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-12);
    EXPECT_TRUE(test::matchesGolden(s.frame(), "oblique-plane"));

    // Looking at the centre, the pick lands on the plane at its sample.
    const auto at = displayed(s.scene.renderer(), centre);
    const auto pick = s.scene.pick(at[0] + 0.5, at[1] + 0.5);
    ASSERT_TRUE(pick);
    EXPECT_EQ(pick->slice, plane);
    const double side = n[0] * (pick->world[0] - centre[0]) + n[1] * (pick->world[1] - centre[1]) +
                        n[2] * (pick->world[2] - centre[2]);
    EXPECT_NEAR(side, 0.0, 1e-6);

    // Dragged along its normal to a point, the plane passes through it.
    const std::array<double, 3> target{centre[0] + 4.0, centre[1], centre[2]};
    s.scene.moveSliceToWorldPoint(plane, target);
    const SlicePlane moved = s.scene.slicePlane(plane);
    const double through = n[0] * (target[0] - moved.point[0]) +
                           n[1] * (target[1] - moved.point[1]) +
                           n[2] * (target[2] - moved.point[2]);
    EXPECT_NEAR(through, 0.0, 1e-9);
}

TEST(SectionScene, APlaneThatMissesTheVolumeDrawsNothing) {
    Shown s;
    hideAll(s);
    const SliceId plane = s.scene.addPlane({{0.0, 0.0, 1000.0}, {0.0, 0.0, 1.0}});
    EXPECT_TRUE(s.scene.sliceSection(plane).empty());
    EXPECT_EQ(s.scene.sliceProp(plane), nullptr);
    EXPECT_EQ(test::meanRgb(s.frame()), 0.0);
    EXPECT_THROW(s.scene.addPlane({{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}), std::invalid_argument);
}

TEST(SectionScene, ARandomLinePassesThroughItsNodesWithTheirTraces) {
    Shown s;
    hideAll(s);
    const std::vector<MapNode> nodes = {{100.0, 300.0}, {140.0, 306.0}, {146.0, 331.0}};
    const SliceId line = s.scene.addRandomLine(nodes);
    EXPECT_EQ(s.scene.randomLineNodes(line), nodes);
    const volume::Section& section = s.scene.sliceSection(line);
    ASSERT_EQ(section.nodeColumns.size(), 3u);
    EXPECT_EQ(section.rows, kSamples);
    const volume::Volume& v = s.scene.shownVolume();
    const std::vector<float> values = volume::sampleSection(v, section);
    // The last node is the last inline (index 23) and crossline (index 31).
    const auto last = static_cast<std::size_t>(section.nodeColumns.back());
    for (std::int64_t i = 0; i < kSamples; ++i) {
        ASSERT_EQ(values[last * kSamples + static_cast<std::size_t>(i)], v.at(i, 31, 23));
    }
    EXPECT_TRUE(test::matchesGolden(s.frame(), "random-line"));
    EXPECT_THROW(s.scene.addRandomLine({}), std::invalid_argument);
}

// The box in the middle of the survey, and a plane through its middle.
IndexBox middleBox() {
    return {{8, 31}, {6, 25}, {5, 18}};
}
ClipPlane obliqueClip(const Scene& scene) {
    return {scene.frame().worldOf(kSamples / 2.0, kCrosslines / 2.0, kInlines / 2.0),
            {0.6, -0.8, 0.3}};
}

// seisview's ray caster and VTK's GPU mapper against goldens, the fixed-point mapper within its
// usual distance of ours (see ShownScene.h).
void expectEveryRendererClipsAlike(Shown& s, const std::string& name) {
    s.scene.setRendererKind(RendererKind::Improved);
    const render::Image improved = s.frame();
    EXPECT_TRUE(test::matchesGolden(improved, name + "-improved"));
    EXPECT_TRUE(s.improved()->GetLastError().empty()) << s.improved()->GetLastError();
    s.scene.setRendererKind(RendererKind::VtkGpu);
    const render::Image gpu = s.frame();
    EXPECT_TRUE(test::matchesGolden(gpu, name + "-vtk-gpu"));
    expectClose(gpu, improved, RendererKind::VtkGpu, name, Tolerance{5.0, 0.15});
    s.scene.setRendererKind(RendererKind::VtkFixed);
    expectClose(s.frame(), improved, RendererKind::VtkFixed, name);
    s.scene.setRendererKind(RendererKind::Improved);
}

TEST(ClipGolden, AnInvertedBoxKeepsWhatLiesOutsideIt) {
    Shown s;
    s.showSlices(false);
    s.scene.setVolumeBox(middleBox());
    const render::Image inside = s.frame();
    s.scene.setVolumeBoxInverted(true);
    EXPECT_TRUE(s.scene.volumeBoxInverted());
    EXPECT_GT(render::compareImages(s.frame(), inside).rmse, 1.0);
    expectEveryRendererClipsAlike(s, "clip-box-inverted");
}

TEST(ClipGolden, APlaneClipsEveryRendererAlike) {
    Shown s;
    s.showSlices(false);
    const render::Image whole = s.frame();
    s.scene.setClipPlanes({obliqueClip(s.scene)});
    EXPECT_GT(render::compareImages(s.frame(), whole).rmse, 1.0);
    expectEveryRendererClipsAlike(s, "clip-plane");
    // Its opposite keeps the other side: together they are not the same image.
    ClipPlane flipped = obliqueClip(s.scene);
    for (double& c : flipped.normal) {
        c = -c;
    }
    s.scene.setClipPlanes({flipped});
    EXPECT_GT(
        render::compareImages(s.frame(), scene::readPng(test::goldenPath("clip-plane-improved")))
            .rmse,
        1.0);
    s.scene.setClipPlanes({});
    EXPECT_EQ(render::compareImages(s.frame(), whole).maxDifference, 0.0);
}

// With decreasing inlines the prop's matrix mirrors the data: the plane still clips the same
// world half in every renderer, and the half it keeps is the one its normal points to.
TEST(ClipGolden, APlaneClipsAMirroredSurveyAlike) {
    volume::OpenWorkArea mirrored = test::syntheticWorkArea();
    mirrored.manifest.inlines = {146, 100, -2, kInlines};
    Shown s(std::move(mirrored));
    s.showSlices(false);
    const render::Image whole = s.frame();
    ClipPlane plane = obliqueClip(s.scene);
    s.scene.setClipPlanes({plane});
    const render::Image ours = s.frame();
    EXPECT_GT(render::compareImages(ours, whole).rmse, 1.0);
    EXPECT_TRUE(s.improved()->GetLastError().empty()) << s.improved()->GetLastError();
    for (RendererKind kind : {RendererKind::VtkFixed, RendererKind::VtkGpu}) {
        SCOPED_TRACE(rendererName(kind));
        s.scene.setRendererKind(kind);
        expectClose(s.frame(), ours, kind, "clip-mirrored", Tolerance{5.0, 0.15});
    }
    // A plane that keeps the whole volume leaves the picture as it was.
    s.scene.setRendererKind(RendererKind::Improved);
    plane.point = s.scene.frame().worldOf(0, 0, 0);
    plane.normal = {0.0, 0.0, -1.0};  // time down: every sample lies below the first
    s.scene.setClipPlanes({{{plane.point[0], plane.point[1], plane.point[2] + 1.0}, plane.normal}});
    EXPECT_EQ(render::compareImages(s.frame(), whole).maxDifference, 0.0);
}

TEST(ClipGolden, SlicesAreClippedWithTheVolumeWhenAsked) {
    Shown s;
    s.scene.setVolumeVisible(false);
    s.scene.setClipPlanes({obliqueClip(s.scene)});
    // Not asked: the slices whole.
    EXPECT_TRUE(test::matchesGolden(s.frame(), "three-slices"));
    s.scene.setSlicesClipped(true);
    const render::Image clipped = s.frame();
    EXPECT_TRUE(test::matchesGolden(clipped, "slices-clipped"));
    EXPECT_LT(test::meanRgb(clipped),
              test::meanRgb(scene::readPng(test::goldenPath("three-slices"))));
    // The inverted box on the slices: only what lies outside the middle box.
    s.scene.setClipPlanes({});
    s.scene.setVolumeBox(middleBox());
    s.scene.setVolumeBoxInverted(true);
    EXPECT_TRUE(test::matchesGolden(s.frame(), "slices-clipped-box-inverted"));
}

}  // namespace
}  // namespace seisview::scene
