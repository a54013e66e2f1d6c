// The ray caster's levels of detail: a level renders what a ray caster over that level's samples
// renders, in the same world; interactive frames take coarser levels only when fewer rays and
// longer steps are not enough; still frames only where a level's voxels are far below a pixel.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "Levels.h"
#include "seisview/render/RayCaster.h"

namespace seisview::render {
namespace {

volume::Volume layeredVolume(const volume::Dims& dims) {
    std::vector<float> samples(dims.count());
    std::mt19937 random(3);
    std::normal_distribution<float> noise(0.0f, 0.05f);
    for (std::int64_t k = 0; k < dims.inlines; ++k) {
        for (std::int64_t j = 0; j < dims.crosslines; ++j) {
            for (std::int64_t i = 0; i < dims.samples; ++i) {
                const double t = i + 0.1 * j + 0.05 * k;
                samples[(k * dims.crosslines + j) * dims.samples + i] =
                    static_cast<float>(std::sin(t * 0.3)) + noise(random);
            }
        }
    }
    return volume::Volume::fromSamples(dims, std::move(samples));
}

TransferFunction transfer() {
    TransferFunction t;
    t.color.addPoint(-1.0, 0.0, 0.0, 1.0);
    t.color.addPoint(1.0, 1.0, 0.0, 0.0);
    t.opacity.addPoint(-1.0, 0.4);
    t.opacity.addPoint(-0.3, 0.0);
    t.opacity.addPoint(0.3, 0.0);
    t.opacity.addPoint(1.0, 0.4);
    return t;
}

Camera cameraAt(const Placement& p, const volume::Dims& d, double distance) {
    const Vec3 centre{p.origin.x + 0.5 * p.spacing.x * (d.samples - 1),
                      p.origin.y + 0.5 * p.spacing.y * (d.crosslines - 1),
                      p.origin.z + 0.5 * p.spacing.z * (d.inlines - 1)};
    Camera c;
    c.focalPoint = centre;
    c.position = centre + normalized(Vec3{-0.6, -1.0, 0.7}) * distance;
    c.viewUp = {0.0, 0.0, 1.0};
    return c;
}

const volume::Dims kDims{70, 66, 40};  // 70 -> 35 -> 18: two levels
const Placement kPlacement{{10.0, -5.0, 2.0}, {0.5, 1.0, 1.5}};

TEST(LevelOfDetail, ALevelRendersItsOwnSamplesInTheSameWorld) {
    RayCaster caster(layeredVolume(kDims), kPlacement, 2);
    ASSERT_EQ(caster.levelCount(), 2);
    ThreadPool pool(2);
    const detail::Level one = detail::sampledLevel(caster.volume(), kPlacement, pool);
    RayCaster direct(one.volume, one.placement, 2);
    const Camera camera = cameraAt(kPlacement, kDims, 150.0);
    const TransferFunction t = transfer();
    for (const bool cropped : {false, true}) {
        RenderOptions options;
        options.level = 1;
        options.sampleDistance = 0.25;  // of the volume: the level's is twice that
        RenderOptions expected = options;
        expected.level = 0;
        expected.sampleDistance = 0.25 * (one.placement.spacing.x / kPlacement.spacing.x);
        if (cropped) {
            options.crop = IndexBox{{10.0, 6.0, 4.0}, {50.0, 40.0, 30.0}};
            expected.crop = IndexBox{};
            for (int a = 0; a < 3; ++a) {
                const double scale = kPlacement.spacing[a] / one.placement.spacing[a];
                expected.crop->lo[a] = options.crop->lo[a] * scale;
                expected.crop->hi[a] = options.crop->hi[a] * scale;
            }
        }
        RenderReport viaLevel;
        RenderReport viaDirect;
        const Image a = caster.render(camera, t, 64, 48, options, nullptr, &viaLevel);
        const Image b = direct.render(camera, t, 64, 48, expected, nullptr, &viaDirect);
        EXPECT_EQ(a.rgba, b.rgba) << (cropped ? "cropped" : "whole");
        EXPECT_EQ(viaLevel.samples, viaDirect.samples);
        EXPECT_GT(viaLevel.samples, 0u);
    }
    // Beyond the last level: the last.
    RenderOptions far;
    far.level = 9;
    RenderOptions last;
    last.level = 2;
    EXPECT_EQ(caster.render(camera, t, 32, 24, far).rgba,
              caster.render(camera, t, 32, 24, last).rgba);
}

TEST(LevelOfDetail, ACoarserLevelTakesFewerSamplesAndLooksAlike) {
    RayCaster caster(layeredVolume(kDims), kPlacement, 2);
    const Camera camera = cameraAt(kPlacement, kDims, 150.0);
    const TransferFunction t = transfer();
    RenderReport fine;
    RenderReport coarse;
    RenderOptions options;
    const Image still = caster.render(camera, t, 64, 48, options, nullptr, &fine);
    options.level = 1;
    const Image level = caster.render(camera, t, 64, 48, options, nullptr, &coarse);
    EXPECT_LT(coarse.samples, fine.samples * 3 / 4);
    const ImageError error = compareImages(level, still);
    EXPECT_GT(error.rmse, 0.0);
    EXPECT_LT(error.rmse, 40.0) << "a blurred picture of the same volume, not another";
}

TEST(LevelOfDetail, InteractiveFramesTakeLevelsOnlyWhenRaysAndStepsAreNotEnough) {
    RayCaster caster(layeredVolume(kDims), kPlacement, 1);
    const RenderOptions still;
    EXPECT_EQ(caster.interactiveOptions(still, 0.01, 0.04).level, 0) << "the still fits";
    const RenderOptions steps = caster.interactiveOptions(still, 0.05, 0.04);
    EXPECT_EQ(steps.level, 0) << "a little over: longer steps first";
    EXPECT_DOUBLE_EQ(steps.imageSampleDistance, 1.0);
    EXPECT_GT(steps.sampleDistance, 1.5 * 0.25);
    const RenderOptions rays = caster.interactiveOptions(still, 0.12, 0.04);
    EXPECT_EQ(rays.level, 0) << "three times over: fewer rays too";
    EXPECT_DOUBLE_EQ(rays.sampleDistance, 3.0 * 0.25);
    EXPECT_GT(rays.imageSampleDistance, 1.4);
    EXPECT_LT(rays.imageSampleDistance, 4.0);
    // Rays and steps together save 3^0.45 x 4^1.5, 13.1 times.
    const RenderOptions one = caster.interactiveOptions(still, 0.6, 0.04);
    EXPECT_EQ(one.level, 1) << "fifteen times over: a level once rays and steps are spent";
    EXPECT_DOUBLE_EQ(one.imageSampleDistance, 4.0);
    EXPECT_DOUBLE_EQ(one.sampleDistance, 3.0 * 0.25);
    const RenderOptions most = caster.interactiveOptions(still, 100.0, 0.04);
    EXPECT_EQ(most.level, caster.levelCount());
    EXPECT_DOUBLE_EQ(most.imageSampleDistance, 4.0);
    // A volume too small for levels.
    RayCaster small(layeredVolume({30, 20, 10}), kPlacement, 1);
    EXPECT_EQ(small.levelCount(), 0);
    EXPECT_EQ(small.interactiveOptions(still, 100.0, 0.04).level, 0);
}

TEST(LevelOfDetail, StillFramesTakeALevelOnlyWhereItsVoxelsAreFarBelowAPixel) {
    RayCaster caster(layeredVolume(kDims), kPlacement, 1);
    EXPECT_EQ(caster.levelForScreen(cameraAt(kPlacement, kDims, 150.0), 640, 480), 0);
    EXPECT_EQ(caster.levelForScreen(cameraAt(kPlacement, kDims, 150.0), 64, 48), 0);
    // Far away in a small image a whole level-1 voxel is under half a pixel: a pixel spans
    // 2 d tan(15 deg) / 48 = 0.011 d, a level-1 voxel 3.
    EXPECT_GE(caster.levelForScreen(cameraAt(kPlacement, kDims, 2000.0), 64, 48), 1);
    // Inside the volume: never coarser.
    Camera inside = cameraAt(kPlacement, kDims, 0.0);
    inside.position = inside.focalPoint;
    inside.position.x += 0.1;
    EXPECT_EQ(caster.levelForScreen(inside, 64, 48), 0);
}

TEST(LevelOfDetail, PreparingTheLevelsReportsOneProgressAndCancelsAsAQuantisation) {
    RayCaster caster(layeredVolume(kDims), kPlacement, 2);
    std::vector<double> seen;
    caster.prepareLevels(caster.levelCount(), Quantization::Bits16, 0, [&](double f) {
        seen.push_back(f);
        return true;
    });
    ASSERT_FALSE(seen.empty());
    EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end())) << "one bar, never back to the start";
    EXPECT_NEAR(seen.back(), 1.0, 1e-9);
    RayCaster fresh(layeredVolume(kDims), kPlacement, 2);
    // The window catches one kind of cancel for the whole preparation.
    EXPECT_THROW(fresh.prepareLevels(2, Quantization::Bits16, 0, [](double) { return false; }),
                 QuantizationCancelled);
    // A frame after a cancel makes what it needs (a small volume).
    RenderOptions options;
    options.level = 1;
    RenderReport report;
    (void)fresh.render(cameraAt(kPlacement, kDims, 150.0), transfer(), 32, 24, options, nullptr,
                       &report);
    EXPECT_EQ(report.level, 1);
}

}  // namespace
}  // namespace seisview::render
