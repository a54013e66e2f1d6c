// The scene without rendering: survey coordinates, slices, the volume box, image data over the
// samples without a copy, picking points.

#include <gtest/gtest.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkProp3D.h>
#include <vtkSmartPointer.h>

#include "SceneTestSupport.h"
#include "seisview/scene/Scene.h"
#include "seisview/scene/VtkBridge.h"

namespace seisview::scene {
namespace {

using test::kCrosslines;
using test::kInlines;
using test::kSamples;

Scene::Options options() {
    Scene::Options o;
    o.verticalScale = 0.5;
    return o;
}

TEST(SurveyFrame, IndicesAndWorldAgree) {
    const Scene scene(test::syntheticWorkArea(), options());
    const SurveyFrame& f = scene.frame();
    EXPECT_DOUBLE_EQ(f.inlineNumber(3), 106.0);
    EXPECT_DOUBLE_EQ(f.crosslineNumber(3), 303.0);
    EXPECT_DOUBLE_EQ(f.timeMs(3), 12.0);
    EXPECT_DOUBLE_EQ(f.indexOf(SliceAxis::InLine, 110.0), 5.0);
    EXPECT_DOUBLE_EQ(f.indexOf(SliceAxis::TimeSlice, 40.0), 10.0);
    const auto w = f.worldOf(10, 4, 5);
    EXPECT_DOUBLE_EQ(w[0], 110.0);
    EXPECT_DOUBLE_EQ(w[1], 304.0);
    EXPECT_DOUBLE_EQ(w[2], -20.0);
    const auto back = f.indexOf(w);
    EXPECT_DOUBLE_EQ(back[0], 10.0);
    EXPECT_DOUBLE_EQ(back[1], 4.0);
    EXPECT_DOUBLE_EQ(back[2], 5.0);
    // The prop matrix times the data point (index times spacing) is the world point.
    const auto m = f.dataToWorld();
    const auto h = f.dataSpacing();
    const double p[3] = {10 * h[0], 4 * h[1], 5 * h[2]};
    for (int r = 0; r < 3; ++r) {
        EXPECT_DOUBLE_EQ(m[r * 4] * p[0] + m[r * 4 + 1] * p[1] + m[r * 4 + 2] * p[2] + m[r * 4 + 3],
                         w[r]);
    }
    const auto index = f.indexToWorld();
    for (int r = 0; r < 3; ++r) {
        EXPECT_DOUBLE_EQ(
            index[r * 4] * 10 + index[r * 4 + 1] * 4 + index[r * 4 + 2] * 5 + index[r * 4 + 3],
            w[r]);
    }
}

TEST(SurveyFrame, AutomaticVerticalScale) {
    const volume::OpenWorkArea w = test::syntheticWorkArea();
    // Inlines span 46 (23 steps of 2), crosslines 31, time 156 ms (39 samples of 4 ms).
    EXPECT_DOUBLE_EQ(SurveyFrame::automaticVerticalScale(w.manifest), 46.0 / 156.0);
    Scene::Options o;
    o.verticalScale = 0.0;
    o.threeSlices = false;
    const Scene scene(test::syntheticWorkArea(), o);
    EXPECT_DOUBLE_EQ(scene.frame().verticalScale, 46.0 / 156.0);
    EXPECT_NEAR(scene.frame().worldOf(39, 0, 0)[2], -46.0, 1e-9);
}

TEST(Scene, ImageDataIsTheVolumesMemory) {
    volume::OpenWorkArea w = test::syntheticWorkArea();
    const float* samples = w.volume.data();
    vtkSmartPointer<vtkImageData> kept;
    {
        const Scene scene(std::move(w), options());
        vtkImageData* image = scene.imageData();
        auto* array = vtkFloatArray::SafeDownCast(image->GetPointData()->GetScalars());
        ASSERT_NE(array, nullptr);
        EXPECT_EQ(array->GetPointer(0), samples) << "the samples were copied";
        int dims[3];
        image->GetDimensions(dims);
        EXPECT_EQ(dims[0], kSamples);
        EXPECT_EQ(dims[1], kCrosslines);
        EXPECT_EQ(dims[2], kInlines);
        EXPECT_EQ(volumeOverArray(samples)->data(), samples);
        kept = image;
    }
    // The scene and its work area are gone; the image data still holds the samples.
    auto* array = vtkFloatArray::SafeDownCast(kept->GetPointData()->GetScalars());
    const volume::OpenWorkArea again = test::syntheticWorkArea();
    EXPECT_EQ(array->GetValue(17), again.volume.data()[17]);
    kept = nullptr;
    EXPECT_FALSE(volumeOverArray(samples)) << "the samples outlive their last array";
}

TEST(Scene, ThreeSlicesThroughTheMiddle) {
    Scene scene(test::syntheticWorkArea(), options());
    ASSERT_EQ(scene.slices().size(), 3u);
    const SliceId il = *scene.primarySlice(SliceAxis::InLine);
    const SliceId xl = *scene.primarySlice(SliceAxis::CrossLine);
    const SliceId t = *scene.primarySlice(SliceAxis::TimeSlice);
    EXPECT_EQ(scene.sliceAxis(il), SliceAxis::InLine);
    EXPECT_EQ(scene.sliceIndex(il), kInlines / 2);
    EXPECT_EQ(scene.sliceIndex(xl), kCrosslines / 2);
    EXPECT_EQ(scene.sliceIndex(t), kSamples / 2);
    EXPECT_DOUBLE_EQ(scene.slicePosition(il), 100.0 + 2 * (kInlines / 2));
    EXPECT_DOUBLE_EQ(scene.slicePosition(t), 4.0 * (kSamples / 2));
    EXPECT_TRUE(scene.sliceVisible(il));
    EXPECT_EQ(scene.sliceOpacity(il), 1.0);
    EXPECT_EQ(namedColorMap(scene.sliceColorMap(il).stops), ColorMapName::Seismic);
    EXPECT_DOUBLE_EQ(scene.sliceColorMap(il).range.high, scene.amplitudeRange().high);
    EXPECT_DOUBLE_EQ(scene.sliceColorMap(il).range.low, -scene.amplitudeRange().high);
}

TEST(Scene, SlicesMoveInSurveyUnitsAndClamp) {
    Scene scene(test::syntheticWorkArea(), options());
    const SliceId il = *scene.primarySlice(SliceAxis::InLine);
    scene.setSlicePosition(il, 121.0);  // between 120 and 122: the nearest
    EXPECT_TRUE(scene.sliceIndex(il) == 10 || scene.sliceIndex(il) == 11);
    scene.setSlicePosition(il, 130.0);
    EXPECT_EQ(scene.sliceIndex(il), 15);
    scene.setSliceIndex(il, 1000);
    EXPECT_EQ(scene.sliceIndex(il), kInlines - 1);
    scene.setSliceIndex(il, -5);
    EXPECT_EQ(scene.sliceIndex(il), 0);
    const SliceId t = *scene.primarySlice(SliceAxis::TimeSlice);
    scene.moveSliceToWorldPoint(t, scene.frame().worldOf(7, 3, 2));
    EXPECT_EQ(scene.sliceIndex(t), 7);
    EXPECT_EQ(scene.sliceNormal(t), (std::array<double, 3>{0.0, 0.0, 1.0}));
    EXPECT_EQ(scene.sliceNormal(il), (std::array<double, 3>{1.0, 0.0, 0.0}));
}

TEST(Scene, FurtherSlicesComeAndGo) {
    Scene scene(test::syntheticWorkArea(), options());
    const SliceId a = scene.addSliceAt(SliceAxis::CrossLine, 305.0);
    const SliceId b = scene.addSlice(SliceAxis::CrossLine, 20);
    EXPECT_EQ(scene.sliceIndex(a), 5);
    EXPECT_EQ(scene.slices(SliceAxis::CrossLine).size(), 3u);
    EXPECT_EQ(scene.sliceOfProp(scene.sliceProp(b)), b);
    scene.removeSlice(a);
    EXPECT_FALSE(scene.hasSlice(a));
    EXPECT_EQ(scene.slices(SliceAxis::CrossLine).size(), 2u);
    EXPECT_THROW(scene.sliceIndex(a), std::invalid_argument);
    const SliceId primary = *scene.primarySlice(SliceAxis::InLine);
    scene.removeSlice(primary);
    EXPECT_FALSE(scene.primarySlice(SliceAxis::InLine));
    const SliceId c = scene.addSlice(SliceAxis::InLine, 1);
    EXPECT_NE(c, primary) << "ids are not reused";
    EXPECT_NE(c, a);
}

TEST(Scene, VolumeBoxFollowsItsSlices) {
    Scene scene(test::syntheticWorkArea(), options());
    EXPECT_FALSE(scene.volumeBox());
    const SliceId il = *scene.primarySlice(SliceAxis::InLine);
    const SliceId other = scene.addSlice(SliceAxis::InLine, 3);
    const SliceId t = *scene.primarySlice(SliceAxis::TimeSlice);
    scene.setVolumeBoxBetweenSlices({il, other, t});
    IndexBox box = *scene.volumeBox();
    EXPECT_EQ(box.inlines, (std::array<std::int64_t, 2>{3, kInlines / 2}));
    EXPECT_EQ(box.samples, (std::array<std::int64_t, 2>{0, kSamples - 1}));  // one slice: whole
    scene.setSliceIndex(other, 20);
    box = *scene.volumeBox();
    EXPECT_EQ(box.inlines, (std::array<std::int64_t, 2>{kInlines / 2, 20}));
    scene.removeSlice(other);
    box = *scene.volumeBox();
    EXPECT_EQ(box.inlines, (std::array<std::int64_t, 2>{0, kInlines - 1}));
    scene.setVolumeBox(IndexBox{{30, 5}, {0, 100}, {2, 2}});
    box = *scene.volumeBox();
    EXPECT_EQ(box.samples, (std::array<std::int64_t, 2>{5, 30}));
    EXPECT_EQ(box.crosslines, (std::array<std::int64_t, 2>{0, kCrosslines - 1}));
    scene.setVolumeBox(std::nullopt);
    EXPECT_FALSE(scene.volumeBox());
}

TEST(Scene, SurveyPointAtAWorldPoint) {
    const Scene scene(test::syntheticWorkArea(), options());
    const auto p = scene.surveyPointAt(scene.frame().worldOf(30.2, 7.9, 5.1));
    ASSERT_TRUE(p);
    EXPECT_EQ(p->sampleIndex, 30);
    EXPECT_EQ(p->crosslineIndex, 8);
    EXPECT_EQ(p->inlineIndex, 5);
    EXPECT_DOUBLE_EQ(p->inlineNumber, 110.0);
    EXPECT_DOUBLE_EQ(p->crosslineNumber, 308.0);
    EXPECT_DOUBLE_EQ(p->timeMs, 120.0);
    EXPECT_EQ(p->value, scene.workArea().volume.at(30, 8, 5));
    EXPECT_FALSE(p->traceMissing);
    const auto missing = scene.surveyPointAt(scene.frame().worldOf(0, 7, 5));
    ASSERT_TRUE(missing);
    EXPECT_TRUE(missing->traceMissing);
    EXPECT_FALSE(scene.surveyPointAt(scene.frame().worldOf(-1, 0, 0)));
    EXPECT_FALSE(scene.surveyPointAt(scene.frame().worldOf(0, 0, kInlines)));
}

TEST(Scene, RendererNames) {
    for (RendererKind k : {RendererKind::Improved, RendererKind::VtkFixed, RendererKind::VtkGpu}) {
        EXPECT_EQ(rendererFromName(rendererName(k)), k);
    }
    EXPECT_FALSE(rendererFromName("reference"));
}

TEST(Scene, RefusesAVolumeThatDoesNotFitItsManifest) {
    volume::OpenWorkArea w = test::syntheticWorkArea();
    w.manifest.inlines.count += 1;
    EXPECT_THROW(Scene(std::move(w)), std::invalid_argument);
    volume::OpenWorkArea empty;
    EXPECT_THROW(Scene(std::move(empty)), std::invalid_argument);
}

}  // namespace
}  // namespace seisview::scene
