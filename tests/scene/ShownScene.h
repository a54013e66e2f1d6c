#pragma once
// A scene in an offscreen window, and how closely VTK's mappers are expected to draw what
// seisview's does: shared by the scene's rendering tests.

#include <gtest/gtest.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>

#include <string>

#include "SceneTestSupport.h"
#include "seisview/render/Image.h"
#include "seisview/scene/ImprovedVolumeMapper.h"
#include "seisview/scene/OffscreenWindow.h"
#include "seisview/scene/Scene.h"

namespace seisview::scene {

constexpr int kWidth = 96;
constexpr int kHeight = 72;
constexpr RendererKind kAllRenderers[] = {RendererKind::Improved, RendererKind::VtkFixed,
                                          RendererKind::VtkGpu};

inline Scene::Options sceneOptions(bool threeSlices = true) {
    Scene::Options o;
    o.verticalScale = 0.5;  // 2 world units per 4 ms sample
    o.threads = 2;
    o.threeSlices = threeSlices;
    return o;
}

// A scene in an offscreen window.
struct Shown {
    explicit Shown(volume::OpenWorkArea workArea = test::syntheticWorkArea(),
                   const Scene::Options& options = sceneOptions(), int width = kWidth,
                   int height = kHeight)
        : window(width, height), scene(std::move(workArea), options) {
        window.addRenderer(scene.renderer());
    }
    ~Shown() { window.removeRenderer(scene.renderer()); }
    render::Image frame() {
        scene.renderer()->ResetCameraClippingRange();
        window.render();
        return window.image();
    }
    void showSlices(bool visible) {
        for (SliceId id : scene.slices()) {
            scene.setSliceVisible(id, visible);
        }
    }
    ImprovedVolumeMapper* improved() {
        return ImprovedVolumeMapper::SafeDownCast(scene.volumeProp()->GetMapper());
    }
    OffscreenWindow window;
    Scene scene;
};

// Renderers swapped in one scene, RGB over black in 1/255. (VTK's fixed-point mapper, after many
// frames of other windows in one process, sometimes draws its image stretched, always the same
// wrong image; ctest runs each test in a process of its own, where it never did in our runs.) the
// GPU mapper within RMSE 1.5 of ours (it quantises opacity per step to 8 bits and samples other
// positions); VTK's fixed-point mapper within RMSE 8: besides its 15-bit weights and table
// quantisation, its image reaches the screen through vtkRayCastImageDisplayHelper with one texel
// per pixel, stretched by (W - 1) / W (up to half a pixel at the borders), which on 96x72 images of
// sharp blobs is most of it.
constexpr double kGpuRmse = 1.5;
constexpr double kGpuShareOffBy2 = 0.12;
constexpr double kFixedRmse = 8.0;
constexpr double kFixedShareOffBy2 = 0.3;

struct Tolerance {
    double rmse;
    double shareOffBy2;
};
constexpr Tolerance kGpu{kGpuRmse, kGpuShareOffBy2};
constexpr Tolerance kFixed{kFixedRmse, kFixedShareOffBy2};

inline void expectClose(const render::Image& image, const render::Image& ours, RendererKind kind,
                        const std::string& name, const Tolerance& gpuTolerance = kGpu) {
    const render::ImageError e = render::compareImages(image, ours);
    const Tolerance t = kind == RendererKind::VtkGpu ? gpuTolerance : kFixed;
    EXPECT_LT(e.rmse, t.rmse);
    EXPECT_LT(e.shareOffBy2, t.shareOffBy2);
    EXPECT_GT(test::meanRgb(image), 0.01);
    if (e.rmse >= t.rmse || e.shareOffBy2 >= t.shareOffBy2) {
        test::writeFailure(name + "-" + rendererName(kind), image, &ours);
    }
}

}  // namespace seisview::scene
