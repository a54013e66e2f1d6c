// ImprovedVolumeMapper's correction of its interactive-frame estimate, with the frames' seconds
// said by the test (SetFrameSecondsForTesting) instead of measured: frames slower than planned
// make the next ones cheaper, frames as planned keep their settings, a new volume (a new ray
// caster) starts afresh; and what a frame spends besides the ray caster (SetClockForTesting)
// comes off the ray caster's budget.

#include <gtest/gtest.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <cstdint>
#include <vector>

#include "seisview/render/TransferFunction.h"
#include "seisview/scene/ImprovedVolumeMapper.h"
#include "seisview/scene/OffscreenWindow.h"
#include "seisview/scene/VtkBridge.h"

namespace seisview::scene {
namespace {

// 32^3 samples: the ray caster has no coarser levels (RayCaster::levelCount), so interactive
// frames trade only rays and steps, which come in any fraction: whenever the still frame takes
// 1 to 13.1 times the budget (3^0.45 x 4^1.5, RayCaster::interactiveOptions), the settings are
// planned to take the budget exactly.
constexpr int kSize = 32;
constexpr double kStillSeconds = 0.2;
constexpr double kInteractiveRate = 10.0;  // frames a second: a budget of about 0.1 s

vtkSmartPointer<vtkImageData> rampImage() {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(kSize, kSize, kSize);
    image->AllocateScalars(VTK_FLOAT, 1);
    auto* values = vtkFloatArray::SafeDownCast(image->GetPointData()->GetScalars());
    for (vtkIdType i = 0; i < values->GetNumberOfTuples(); ++i) {
        values->SetValue(i, static_cast<float>(i % kSize) / (kSize - 1));
    }
    return image;
}

// One volume in an offscreen window. Still frames take kStillSeconds; interactive frames take
// `overPlan` times their plan (see kSize).
struct Frames {
    Frames() : window(96, 72) {
        mapper->SetInputData(rampImage());
        mapper->SetNumberOfThreads(2);
        render::TransferFunction transfer;
        transfer.color.addPoint(0.0, 1.0, 1.0, 1.0);
        transfer.opacity.addPoint(0.0, 0.02);  // faint everywhere: no ray ends early or leaps
        transfer.opacity.addPoint(1.0, 0.02);
        transfer.unitDistance = 1.0;
        applyTransfer(transfer, volume->GetProperty());
        volume->SetMapper(mapper);
        renderer->AddVolume(volume);
        renderer->ResetCamera();
        window.addRenderer(renderer);
        mapper->SetFrameSecondsForTesting([this] {
            return interactive ? overPlan * mapper->GetLastPlannedSeconds() : kStillSeconds;
        });
        // A clock that stands still: the window's frames spend nothing besides the ray caster.
        mapper->SetClockForTesting([this] { return clock; });
    }
    ~Frames() { window.removeRenderer(renderer); }

    // Renders a frame; its samples (the work the settings gave it) and rays.
    render::RenderReport frame(bool interactiveFrame) {
        interactive = interactiveFrame;
        window.window()->SetDesiredUpdateRate(interactiveFrame ? kInteractiveRate : 0.0001);
        window.render();
        EXPECT_EQ(mapper->GetLastFrameInteractive(), interactiveFrame);
        EXPECT_TRUE(mapper->GetLastError().empty()) << mapper->GetLastError();
        return mapper->GetLastReport();
    }

    OffscreenWindow window;
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkVolume> volume;
    vtkNew<ImprovedVolumeMapper> mapper;
    bool interactive = false;
    double overPlan = 1.0;
    double clock = 100.0;
};

TEST(InteractiveCorrection, FramesSlowerThanPlannedMakeTheNextOnesCheaper) {
    Frames f;
    const render::RenderReport still = f.frame(false);
    f.overPlan = 2.0;
    std::vector<render::RenderReport> frames;
    for (int i = 0; i < 4; ++i) {
        frames.push_back(f.frame(true));
    }
    // The first plans with the still frame's time alone: longer steps, and fewer rays.
    EXPECT_LT(frames[0].rays, still.rays);
    // Each frame that took twice its plan raises the estimate by sqrt(2): fewer rays still (the
    // steps are at their longest already).
    EXPECT_LT(frames[1].rays, frames[0].rays);
    EXPECT_LT(frames[2].rays, frames[1].rays);
    for (std::size_t i = 1; i < frames.size(); ++i) {
        EXPECT_LE(frames[i].rays, frames[i - 1].rays) << "frame " << i;
        EXPECT_LT(frames[i].samples, frames[i - 1].samples) << "frame " << i;
    }
}

TEST(InteractiveCorrection, FramesAsPlannedKeepTheirSettings) {
    Frames f;
    const render::RenderReport still = f.frame(false);
    const render::RenderReport first = f.frame(true);
    EXPECT_LT(first.samples, still.samples);
    for (int i = 1; i < 4; ++i) {
        const render::RenderReport next = f.frame(true);
        EXPECT_EQ(next.rays, first.rays) << "frame " << i;
        EXPECT_EQ(next.samples, first.samples) << "frame " << i;
    }
}

TEST(InteractiveCorrection, ANewVolumeStartsAfresh) {
    Frames f;
    f.frame(false);
    f.overPlan = 2.0;
    const render::RenderReport first = f.frame(true);
    render::RenderReport corrected;
    for (int i = 0; i < 3; ++i) {
        corrected = f.frame(true);
    }
    ASSERT_LT(corrected.samples, first.samples)
        << "the correction did not act: the test tells nothing";
    // The same samples in a new array: a new ray caster, planned from the still frame's time.
    f.mapper->SetInputData(rampImage());
    const render::RenderReport afresh = f.frame(true);
    EXPECT_EQ(afresh.rays, first.rays);
    EXPECT_EQ(afresh.samples, first.samples);
}

// Frames whose ray casting takes what was planned, and `other` seconds more of the window's own
// work within the window's frame: the ray caster is given the budget less that, once seen; idle
// time between frames (the user's pauses, waiting for the mouse) is not counted.
TEST(InteractiveCorrection, WhatAFrameSpendsBesidesTheVolumeComesOffItsBudget) {
    Frames f;
    double other = 0.0;
    // The ray caster's time, and the rest of the window's frame, pass on the test's clock.
    f.mapper->SetFrameSecondsForTesting([&] {
        const double cast = f.interactive ? f.mapper->GetLastPlannedSeconds() : kStillSeconds;
        f.clock += cast + other;
        return cast;
    });
    // What the frames are planned for: the time allocated, less a little headroom.
    const double budget = ImprovedVolumeMapper::kInteractiveHeadroom / kInteractiveRate;
    f.frame(false);
    EXPECT_EQ(f.mapper->GetInteractiveOtherSeconds(), 0.0);
    other = 0.4 * budget;
    f.clock += 5.0;  // the user starts turning a while after the still frame
    const render::RenderReport first = f.frame(true);
    // Nothing seen of the window's work yet: the whole budget.
    EXPECT_NEAR(f.mapper->GetLastPlannedSeconds(), budget, 1e-6);
    EXPECT_NEAR(f.mapper->GetInteractiveOtherSeconds(), 0.4 * budget, 1e-9);
    const render::RenderReport second = f.frame(true);
    EXPECT_NEAR(f.mapper->GetLastPlannedSeconds(), 0.6 * budget, 1e-6);
    EXPECT_LT(second.samples, first.samples);
    // Time between frames is not the window's work.
    f.clock += 0.8 * budget;
    const render::RenderReport afterWaiting = f.frame(true);
    EXPECT_NEAR(f.mapper->GetInteractiveOtherSeconds(), 0.4 * budget, 1e-9);
    EXPECT_EQ(afterWaiting.samples, second.samples);
    // However slow the rest of the frame, the ray caster keeps half the budget.
    other = 0.9 * budget;
    f.frame(true);
    f.frame(true);
    EXPECT_NEAR(f.mapper->GetInteractiveOtherSeconds(), 0.9 * budget, 1e-9);
    EXPECT_NEAR(f.mapper->GetLastPlannedSeconds(), 0.5 * budget, 1e-6);
}

}  // namespace
}  // namespace seisview::scene
