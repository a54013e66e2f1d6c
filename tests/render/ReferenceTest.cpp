// The reference renderer against closed forms.

#include "seisview/render/Reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace seisview::render {
namespace {

volume::Volume constantVolume(const volume::Dims& dims, float value) {
    return volume::Volume::fromSamples(dims, std::vector<float>(dims.count(), value));
}

TransferFunction constantTransfer(double alpha, double unitDistance) {
    TransferFunction t;
    t.color.addPoint(0.0, 0.2, 0.6, 1.0);
    t.opacity.addPoint(0.0, alpha);
    t.unitDistance = unitDistance;
    return t;
}

// Looks along +x through the volume's middle, parallel projection, one pixel.
Camera alongX(const volume::Dims& dims, double start = -10.0) {
    Camera c;
    const double y = 0.5 * static_cast<double>(dims.crosslines - 1);
    const double z = 0.5 * static_cast<double>(dims.inlines - 1);
    c.position = {start, y, z};
    c.focalPoint = {start + 1.0, y, z};
    c.viewUp = {0.0, 0.0, 1.0};
    c.parallel = true;
    c.parallelScale = 0.25;
    return c;
}

TEST(Reference, ConstantSlabMatchesTheClosedFormAtAnyStep) {
    const volume::Dims dims{41, 5, 5};
    const auto volume = constantVolume(dims, 1.0f);
    const double alpha = 0.3;
    const double unit = 2.0;
    const TransferFunction transfer = constantTransfer(alpha, unit);
    const double length = 40.0;  // voxel points 0..40 along x
    const double expected = 1.0 - std::pow(1.0 - alpha, length / unit);
    for (double step : {1.0 / 64.0, 1.0 / 16.0, 1.0 / 3.0, 1.0, 7.3, 16.0}) {
        ReferenceOptions options;
        options.stepVoxels = step;
        RenderReport report;
        const Image image =
            renderReference(volume, {}, alongX(dims), transfer, 1, 1, options, nullptr, &report);
        const float* p = image.pixel(0, 0);
        EXPECT_NEAR(p[3], expected, 1e-6) << "step " << step;
        EXPECT_NEAR(p[0], 0.2 * expected, 1e-6) << "step " << step;
        EXPECT_NEAR(p[2], 1.0 * expected, 1e-6) << "step " << step;
        EXPECT_EQ(report.samples, static_cast<std::uint64_t>(std::ceil(length / step)));
    }
}

TEST(Reference, SpacingAndUnitDistanceAreInWorldUnits) {
    const volume::Dims dims{11, 3, 3};
    const auto volume = constantVolume(dims, 1.0f);
    Placement placement;
    placement.spacing = {4.0, 1.0, 1.0};  // 40 world units along x
    const TransferFunction transfer = constantTransfer(0.1, 10.0);
    Camera camera = alongX(dims, -5.0);
    const Image image = renderReference(volume, placement, camera, transfer, 1, 1);
    EXPECT_NEAR(image.pixel(0, 0)[3], 1.0 - std::pow(0.9, 40.0 / 10.0), 1e-6);
}

TEST(Reference, LinearFieldsInterpolateExactly) {
    const volume::Dims dims{7, 6, 5};
    std::vector<float> samples(dims.count());
    for (std::int64_t k = 0; k < 5; ++k) {
        for (std::int64_t j = 0; j < 6; ++j) {
            for (std::int64_t i = 0; i < 7; ++i) {
                samples[(k * 6 + j) * 7 + i] = static_cast<float>(2 * i + 3 * j - k + 5);
            }
        }
    }
    const auto volume = volume::Volume::fromSamples(dims, samples);
    std::mt19937 random(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int n = 0; n < 1000; ++n) {
        const Vec3 p{6.0 * u(random), 5.0 * u(random), 4.0 * u(random)};
        EXPECT_NEAR(trilinear(volume, p), 2 * p.x + 3 * p.y - p.z + 5, 1e-12);
    }
}

TEST(Reference, TransparentVolumeLeavesTheBackgroundUntouched) {
    const volume::Dims dims{8, 8, 8};
    const auto volume = constantVolume(dims, 3.0f);
    TransferFunction transfer = constantTransfer(0.0, 1.0);
    Camera camera;
    camera.position = {3.5, -20.0, 3.5};
    camera.focalPoint = {3.5, 3.5, 3.5};
    camera.viewUp = {0.0, 0.0, 1.0};
    const Image image = renderReference(volume, {}, camera, transfer, 16, 12);
    for (float v : image.rgba) {
        ASSERT_EQ(v, 0.0f);
    }
    const auto rgb = toRgb8(image, 0.1f, 0.2f, 0.3f);
    EXPECT_EQ(rgb[0], 26);
    EXPECT_EQ(rgb[1], 51);
    EXPECT_EQ(rgb[2], 77);
}

TEST(Reference, DepthImageEndsRays) {
    const volume::Dims dims{41, 5, 5};
    const auto volume = constantVolume(dims, 1.0f);
    const TransferFunction transfer = constantTransfer(0.2, 1.0);
    DepthImage depth{1, 1, {10.0 + 15.0}};  // opaque geometry 15 units into the volume
    const Image image = renderReference(volume, {}, alongX(dims), transfer, 1, 1, {}, &depth);
    EXPECT_NEAR(image.pixel(0, 0)[3], 1.0 - std::pow(0.8, 15.0), 1e-6);
}

TEST(Reference, CameraInsideTheVolumeStartsAtTheEye) {
    const volume::Dims dims{41, 5, 5};
    const auto volume = constantVolume(dims, 1.0f);
    const TransferFunction transfer = constantTransfer(0.05, 1.0);
    const Image image = renderReference(volume, {}, alongX(dims, 30.0), transfer, 1, 1);
    EXPECT_NEAR(image.pixel(0, 0)[3], 1.0 - std::pow(0.95, 10.0), 1e-6);
}

TEST(Reference, ClipsKeepTheirPartOfTheRayAndTheGapAddsNothing) {
    // Along x through a constant slab of voxel points 0..40, placed with spacing 2 (so world x
    // is twice the index; the ray enters at t = 10): opacity depends only on the length kept.
    const volume::Dims dims{41, 5, 5};
    const auto volume = constantVolume(dims, 1.0f);
    const double alpha = 0.1;
    const TransferFunction transfer = constantTransfer(alpha, 1.0);
    const Placement placement{{0.0, 0.0, 0.0}, {2.0, 1.0, 1.0}};
    const Camera camera = alongX(dims);
    const auto opacityOf = [&](const ReferenceOptions& options, RenderReport* report = nullptr) {
        return renderReference(volume, placement, camera, transfer, 1, 1, options, nullptr, report)
            .pixel(0, 0)[3];
    };
    const auto expected = [&](double length) { return 1.0 - std::pow(1.0 - alpha, length); };
    EXPECT_NEAR(opacityOf({}), expected(80.0), 1e-6);
    // Kept outside the samples 10..20: 20 + 40 world units, walked as two intervals.
    ReferenceOptions inverted;
    inverted.crop = IndexBox{{10.0, 0.0, 0.0}, {20.0, 4.0, 4.0}};
    inverted.cropInverted = true;
    RenderReport report;
    EXPECT_NEAR(opacityOf(inverted, &report), expected(60.0), 1e-6);
    EXPECT_EQ(report.samples, (20u + 40u) * 16u);  // steps of 1/16 world unit
    // A plane keeping world x >= 30 (index 15), with a normal of any length; then also a tilted
    // one keeping x <= 70, crossing the ray there.
    ReferenceOptions planes;
    planes.clipPlanes = {{{3.0, 0.0, 0.0}, 90.0}};
    EXPECT_NEAR(opacityOf(planes), expected(50.0), 1e-6);
    const Vec3 tilted = normalized(Vec3{-1.0, 0.6, -0.3});
    const Vec3 onRay{70.0, camera.position.y, camera.position.z};
    planes.clipPlanes.push_back({tilted, dot(tilted, onRay)});
    EXPECT_NEAR(opacityOf(planes), expected(40.0), 1e-6);
    // Both: the inverted box cuts 30..40 out of 30..70.
    planes.crop = inverted.crop;
    planes.cropInverted = true;
    EXPECT_NEAR(opacityOf(planes), expected(30.0), 1e-6);
    // Removing everything: nothing drawn, no ray hits.
    planes.clipPlanes = {{{1.0, 0.0, 0.0}, 81.0}};
    EXPECT_EQ(opacityOf(planes, &report), 0.0f);
    EXPECT_EQ(report.raysHit, 0u);
}

TEST(Reference, NonFiniteSamplesAreTransparentAndCounted) {
    const volume::Dims dims{21, 3, 3};
    std::vector<float> samples(dims.count(), 1.0f);
    for (std::int64_t k = 0; k < 3; ++k) {
        for (std::int64_t j = 0; j < 3; ++j) {
            samples[(k * 3 + j) * 21 + 10] = std::numeric_limits<float>::quiet_NaN();
            samples[(k * 3 + j) * 21 + 15] = std::numeric_limits<float>::infinity();
        }
    }
    const auto volume = volume::Volume::fromSamples(dims, samples);
    ReferenceOptions options;
    options.stepVoxels = 0.25;
    RenderReport report;
    const Image image = renderReference(volume, {}, alongX(dims), constantTransfer(0.1, 1.0), 1, 1,
                                        options, nullptr, &report);
    // Samples within a voxel of index 10 or 15 touch a non-finite neighbour: 4 voxels of
    // segments (9..11 and 14..16) are transparent, 16 of the 20 remain.
    EXPECT_EQ(report.nonFiniteSamples, 16u);
    EXPECT_NEAR(image.pixel(0, 0)[3], 1.0 - std::pow(0.9, 16.0), 1e-6);
    EXPECT_TRUE(std::isfinite(image.pixel(0, 0)[0]));
}

TEST(Reference, OpacityOneEverywhereStopsAtTheFirstSegment) {
    const volume::Dims dims{9, 3, 3};
    const Image image = renderReference(constantVolume(dims, 0.0f), {}, alongX(dims),
                                        constantTransfer(1.0, 1.0), 1, 1);
    EXPECT_FLOAT_EQ(image.pixel(0, 0)[3], 1.0f);
    EXPECT_FLOAT_EQ(image.pixel(0, 0)[1], 0.6f);
}

TEST(Reference, DegenerateVolumesAndImages) {
    // One voxel thick along the view: zero length, nothing drawn; a 1x1x1 volume; 1x1 image.
    for (const volume::Dims& dims : {volume::Dims{1, 5, 5}, volume::Dims{1, 1, 1},
                                     volume::Dims{5, 1, 5}, volume::Dims{5, 5, 1}}) {
        const Image image = renderReference(constantVolume(dims, 1.0f), {}, alongX(dims),
                                            constantTransfer(0.5, 1.0), 1, 1);
        const float a = image.pixel(0, 0)[3];
        EXPECT_TRUE(std::isfinite(a));
        if (dims.samples == 1) {
            EXPECT_EQ(a, 0.0f);
        } else {
            EXPECT_NEAR(a, 1.0 - std::pow(0.5, 4.0), 1e-6);  // the ray runs in the slab's plane
        }
    }
    EXPECT_THROW(renderReference(constantVolume({2, 2, 2}, 1.0f), {}, Camera{},
                                 constantTransfer(0.5, 1.0), 0, 4),
                 std::invalid_argument);
}

TEST(Reference, RaysThatMissDrawNothing) {
    const volume::Dims dims{5, 5, 5};
    Camera camera = alongX(dims);
    camera.position.y += 100.0;
    camera.focalPoint.y += 100.0;
    RenderReport report;
    const Image image = renderReference(constantVolume(dims, 1.0f), {}, camera,
                                        constantTransfer(0.5, 1.0), 4, 4, {}, nullptr, &report);
    EXPECT_EQ(report.raysHit, 0u);
    EXPECT_EQ(report.rays, 16u);
    for (float v : image.rgba) {
        EXPECT_EQ(v, 0.0f);
    }
}

}  // namespace
}  // namespace seisview::render
