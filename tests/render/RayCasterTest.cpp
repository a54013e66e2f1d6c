// The improved ray caster against the reference, and at the extremes.

#include "seisview/render/RayCaster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "Upsample.h"

namespace seisview::render {
namespace {

// A small seismic-like volume: dipping layers, a fault, noise; amplitudes around zero.
volume::Volume seismicVolume(const volume::Dims& dims, float scale = 1.0f) {
    std::vector<float> samples(dims.count());
    std::mt19937 random(9);
    std::normal_distribution<float> noise(0.0f, 0.05f);
    for (std::int64_t k = 0; k < dims.inlines; ++k) {
        for (std::int64_t j = 0; j < dims.crosslines; ++j) {
            const double shift = 0.15 * j + 0.1 * k + (j > dims.crosslines / 2 ? 4.0 : 0.0);
            for (std::int64_t i = 0; i < dims.samples; ++i) {
                const double t = i + shift;
                const double v = std::sin(t * 0.45) * std::exp(-0.002 * t * t * 0.01) +
                                 0.5 * std::sin(t * 1.3 + 0.2 * j);
                samples[(k * dims.crosslines + j) * dims.samples + i] =
                    scale * (static_cast<float>(v) + noise(random));
            }
        }
    }
    return volume::Volume::fromSamples(dims, std::move(samples));
}

// Transparent near zero, red-white-blue, more opaque with amplitude.
TransferFunction seismicTransfer(double amplitude = 1.0) {
    TransferFunction t;
    t.color.addPoint(-1.5 * amplitude, 0.0, 0.0, 1.0);
    t.color.addPoint(0.0, 1.0, 1.0, 1.0);
    t.color.addPoint(1.5 * amplitude, 1.0, 0.0, 0.0);
    t.opacity.addPoint(-1.5 * amplitude, 0.6);
    t.opacity.addPoint(-0.6 * amplitude, 0.0);
    t.opacity.addPoint(0.6 * amplitude, 0.0);
    t.opacity.addPoint(1.5 * amplitude, 0.6);
    t.unitDistance = 1.0;
    return t;
}

// Opaque enough that most rays end early, wherever they enter.
TransferFunction denseTransfer() {
    TransferFunction dense = seismicTransfer();
    dense.opacity = {};
    dense.opacity.addPoint(-2.0, 0.9);
    dense.opacity.addPoint(2.0, 0.9);
    return dense;
}

Camera obliqueCamera(const volume::Dims& dims, double distance = 2.5) {
    const Vec3 centre{0.5 * (dims.samples - 1), 0.5 * (dims.crosslines - 1),
                      0.5 * (dims.inlines - 1)};
    const double radius = 0.5 * std::sqrt(static_cast<double>(dims.samples * dims.samples +
                                                              dims.crosslines * dims.crosslines +
                                                              dims.inlines * dims.inlines));
    Camera c;
    c.focalPoint = centre;
    c.position = centre + normalized(Vec3{-0.6, -1.0, 0.7}) * (distance * radius);
    c.viewUp = {0.0, 0.0, 1.0};
    return c;
}

TEST(RayCaster, AgreesWithTheReference) {
    const volume::Dims dims{48, 40, 32};
    const auto volume = seismicVolume(dims);
    const TransferFunction transfer = seismicTransfer();
    const Camera camera = obliqueCamera(dims);
    ReferenceOptions exact;
    const Image reference = renderReference(volume, {}, camera, transfer, 64, 64, exact);
    RayCaster caster(volume, {});
    for (Quantization q : {Quantization::Float, Quantization::Bits16, Quantization::Bits8}) {
        RenderOptions options;
        options.quantization = q;
        options.sampleDistance = 0.25;
        RenderReport report;
        const Image image = caster.render(camera, transfer, 64, 64, options, nullptr, &report);
        const ImageError error = compareImages(image, reference);
        SCOPED_TRACE(quantizationName(q));
        EXPECT_LT(error.rmse, q == Quantization::Bits8 ? 2.0 : 1.0);
        EXPECT_LT(error.maxDifference, q == Quantization::Bits8 ? 16.0 : 8.0);
        EXPECT_GT(report.samples, 0u);
        EXPECT_GT(report.raysHit, 0u);
    }
}

// The seismic volume, faded out away from one bright region: most blocks are near zero.
volume::Volume brightSpotVolume(const volume::Dims& dims) {
    const volume::Volume base = seismicVolume(dims);
    std::vector<float> samples(base.data(), base.data() + dims.count());
    for (std::int64_t k = 0; k < dims.inlines; ++k) {
        for (std::int64_t j = 0; j < dims.crosslines; ++j) {
            for (std::int64_t i = 0; i < dims.samples; ++i) {
                const double r2 = std::pow((i - 0.6 * dims.samples) / 8.0, 2) +
                                  std::pow((j - 0.4 * dims.crosslines) / 8.0, 2) +
                                  std::pow((k - 0.5 * dims.inlines) / 8.0, 2);
                samples[(k * dims.crosslines + j) * dims.samples + i] *=
                    static_cast<float>(std::exp(-r2));
            }
        }
    }
    return volume::Volume::fromSamples(dims, std::move(samples));
}

TEST(RayCaster, BlockSizeFollowsTheTransferFunctionAndTheSteps) {
    // A typical seismic function hides the amplitudes around zero, which every block spans:
    // nothing to skip, so the largest blocks (the fewest steps from block to block). One that
    // shows only a bright spot leaves most blocks transparent: the fine blocks, which skip more.
    const volume::Dims dims{48, 40, 32};
    const TransferFunction typical = seismicTransfer();
    TransferFunction sparse = seismicTransfer();
    sparse.opacity = {};
    sparse.opacity.addPoint(1.2, 0.0);
    sparse.opacity.addPoint(1.6, 0.8);
    const Camera camera = obliqueCamera(dims);
    const auto blockSizeOf = [&](RayCaster& caster, const TransferFunction& transfer,
                                 RenderOptions options) {
        RenderReport report;
        const Image image = caster.render(camera, transfer, 40, 40, options, nullptr, &report);
        return std::make_pair(report.blockSize, image.rgba);
    };
    RayCaster seismic(seismicVolume(dims), {});
    RayCaster spot(brightSpotVolume(dims), {});
    const auto [typicalBlock, typicalImage] = blockSizeOf(seismic, typical, {});
    const auto [sparseBlock, sparseImage] = blockSizeOf(spot, sparse, {});
    EXPECT_EQ(typicalBlock, 64);
    EXPECT_EQ(sparseBlock, 8);
    // The choice changes the work, never the image.
    for (int block : {8, 16, 32}) {
        RenderOptions fixed;
        fixed.blockSize = block;
        EXPECT_EQ(blockSizeOf(seismic, typical, fixed).second, typicalImage) << block;
        EXPECT_EQ(blockSizeOf(spot, sparse, fixed).second, sparseImage) << block;
        EXPECT_EQ(blockSizeOf(spot, sparse, fixed).first, block);
    }
    // A function that hides nothing leaves nothing to skip either.
    RenderOptions noSkipping;
    noSkipping.emptySpaceSkipping = false;
    EXPECT_EQ(blockSizeOf(spot, sparse, noSkipping).first, 64);
    // Longer steps take larger blocks: a leap saves fewer samples, a step between blocks costs
    // as much as before.
    RenderOptions longSteps;
    int previous = sparseBlock;
    for (const double distance : {1.0, 2.0, 3.0}) {
        longSteps.sampleDistance = distance;
        const int block = blockSizeOf(spot, sparse, longSteps).first;
        EXPECT_GE(block, previous) << distance;
        previous = block;
    }
    EXPECT_GT(previous, sparseBlock);
    longSteps.sampleDistance = 3.0;
    const auto longImage = blockSizeOf(spot, sparse, longSteps).second;
    longSteps.blockSize = 8;
    EXPECT_EQ(blockSizeOf(spot, sparse, longSteps).second, longImage);
}

TEST(RayCaster, EmptySpaceSkippingChangesNothingButTheWork) {
    const volume::Dims dims{48, 40, 32};
    const auto volume = brightSpotVolume(dims);
    TransferFunction sparse = seismicTransfer();
    sparse.opacity = {};
    sparse.opacity.addPoint(1.2, 0.0);
    sparse.opacity.addPoint(1.6, 0.8);  // only the strongest peaks show
    RayCaster caster(volume, {});
    // Small blocks make wide empty cubes around the spot that rays leap at once; the cameras
    // look along every sign of every axis.
    Camera behind = obliqueCamera(dims);
    behind.position = behind.focalPoint * 2.0 - behind.position;
    Camera alongAxis = obliqueCamera(dims);
    alongAxis.position = alongAxis.focalPoint + Vec3{0.0, 0.0, 90.0};
    alongAxis.viewUp = {0.0, 1.0, 0.0};
    for (int block : {2, 4, 8, 16, 24}) {  // 16 and 24 merged from the 8^3 grid
        for (const Camera& camera : {obliqueCamera(dims), behind, alongAxis}) {
            RenderOptions skip;
            skip.blockSize = block;
            RenderOptions every = skip;
            every.emptySpaceSkipping = false;
            RenderReport skipped;
            RenderReport full;
            const Image a = caster.render(camera, sparse, 48, 48, skip, nullptr, &skipped);
            const Image b = caster.render(camera, sparse, 48, 48, every, nullptr, &full);
            EXPECT_EQ(a.rgba, b.rgba) << "block " << block;
            EXPECT_GT(skipped.blocksLeapt, 0u);
            EXPECT_EQ(full.blocksLeapt, 0u);
            EXPECT_LT(skipped.samples, full.samples / 2) << "block " << block;
        }
    }
}

TEST(RayCaster, ConstantSlabMatchesTheClosedFormAtAnySampleDistance) {
    const volume::Dims dims{41, 5, 5};
    const auto volume = volume::Volume::fromSamples(dims, std::vector<float>(dims.count(), 2.0f));
    TransferFunction transfer;
    transfer.color.addPoint(0.0, 0.2, 0.6, 1.0);
    transfer.opacity.addPoint(0.0, 0.05);
    transfer.unitDistance = 2.0;
    Camera camera;
    camera.position = {-10.0, 2.0, 2.0};
    camera.focalPoint = {0.0, 2.0, 2.0};
    camera.viewUp = {0.0, 0.0, 1.0};
    camera.parallel = true;
    camera.parallelScale = 0.25;
    RayCaster caster(volume, {});
    const double expected = 1.0 - std::pow(0.95, 40.0 / 2.0);
    for (double distance : {1.0 / 64.0, 0.3, 1.0, 7.3, 16.0}) {
        RenderOptions options;
        options.sampleDistance = distance;
        options.terminationOpacity = 1.0;
        const Image image = caster.render(camera, transfer, 1, 1, options);
        // Float compositing of up to 2560 samples: within 1e-4 of the closed form.
        EXPECT_NEAR(image.pixel(0, 0)[3], expected, 1e-4) << distance;
        EXPECT_NEAR(image.pixel(0, 0)[2], expected, 1e-4) << distance;
    }
}

TEST(RayCaster, EarlyTerminationStopsRaysAtTheThreshold) {
    const volume::Dims dims{48, 40, 32};
    const auto volume = seismicVolume(dims);
    const TransferFunction dense = denseTransfer();
    RayCaster caster(volume, {});
    RenderOptions early;
    RenderOptions never;
    never.terminationOpacity = 2.0;
    RenderReport stopped;
    RenderReport all;
    const Image a = caster.render(obliqueCamera(dims), dense, 32, 32, early, nullptr, &stopped);
    const Image b = caster.render(obliqueCamera(dims), dense, 32, 32, never, nullptr, &all);
    EXPECT_GT(stopped.raysEndedEarly, 0u);
    EXPECT_LT(stopped.samples, all.samples / 4);
    EXPECT_LT(compareImages(a, b).maxDifference, 0.01 * 255 + 1e-3);
}

TEST(RayCaster, FixedPointPositionsAreExactFarFromTheOrigin) {
    for (std::int64_t k : {0, 1, 12345, 32768, 65535}) {
        const double p = 4000.0 + static_cast<double>(k) / 65536.0;
        const AxisPosition a = fixedPosition(p, 8000);
        EXPECT_EQ(a.index, 4000);
        EXPECT_EQ(a.weight, k);
    }
    // Rounding to nearest, and the last voxel interpolated towards from the one before.
    EXPECT_EQ(fixedPosition(4000.0 + 0.7 / 65536.0, 8000).weight, 1);
    EXPECT_EQ(fixedPosition(7999.0, 8000).index, 7998);
    EXPECT_EQ(fixedPosition(7999.0, 8000).weight, kOne);
    EXPECT_EQ(fixedPosition(-3.0, 10).index, 0);
    EXPECT_EQ(fixedPosition(5.5, 1).index, 0);
}

TEST(RayCaster, ExtremesStayFiniteAndDefined) {
    RenderOptions options;
    // Constant, one voxel thick along each axis, and a 1x1x1 volume.
    for (const volume::Dims& dims :
         {volume::Dims{8, 8, 8}, volume::Dims{1, 8, 8}, volume::Dims{8, 1, 8},
          volume::Dims{8, 8, 1}, volume::Dims{1, 1, 1}}) {
        const auto volume =
            volume::Volume::fromSamples(dims, std::vector<float>(dims.count(), 0.7f));
        TransferFunction transfer = seismicTransfer();
        transfer.opacity.addPoint(0.7, 0.5);
        RayCaster caster(volume, {});
        for (Quantization q : {Quantization::Float, Quantization::Bits16, Quantization::Bits8}) {
            options.quantization = q;
            const Image image = caster.render(obliqueCamera(dims), transfer, 16, 16, options);
            const Image reference =
                renderReference(volume, {}, obliqueCamera(dims), transfer, 16, 16);
            for (float v : image.rgba) {
                ASSERT_TRUE(std::isfinite(v));
            }
            EXPECT_LT(compareImages(image, reference).maxDifference, 3.0);
        }
    }
}

TEST(RayCaster, NonFiniteDataIsTransparentAndCounted) {
    const volume::Dims dims{24, 24, 24};
    std::vector<float> samples(dims.count(), 1.0f);
    samples[12 + 24 * (12 + 24 * 12)] = std::numeric_limits<float>::quiet_NaN();
    samples[5 + 24 * (5 + 24 * 5)] = std::numeric_limits<float>::infinity();
    samples[6 + 24 * (18 + 24 * 7)] = -std::numeric_limits<float>::infinity();
    const auto volume = volume::Volume::fromSamples(dims, samples);
    TransferFunction transfer;
    transfer.color.addPoint(0.0, 1.0, 1.0, 1.0);
    transfer.opacity.addPoint(0.0, 0.02);
    RayCaster caster(volume, {});
    const Image reference = renderReference(volume, {}, obliqueCamera(dims), transfer, 40, 40);
    for (Quantization q : {Quantization::Float, Quantization::Bits16, Quantization::Bits8}) {
        RenderOptions options;
        options.quantization = q;
        RenderReport report;
        const Image image =
            caster.render(obliqueCamera(dims), transfer, 40, 40, options, nullptr, &report);
        EXPECT_GT(report.nonFiniteSamples, 0u) << quantizationName(q);
        for (float v : image.rgba) {
            ASSERT_TRUE(std::isfinite(v));
        }
        EXPECT_LT(compareImages(image, reference).maxDifference, 3.0) << quantizationName(q);
    }
    EXPECT_EQ(caster.quantized(16).nonFiniteCount(), 3u);
}

TEST(RayCaster, HugeAndTinyAmplitudes) {
    const volume::Dims dims{32, 24, 20};
    for (float scale : {1e30f, 1e-30f}) {
        const auto volume = seismicVolume(dims, scale);
        const TransferFunction transfer = seismicTransfer(scale);
        RayCaster caster(volume, {});
        const Image reference = renderReference(volume, {}, obliqueCamera(dims), transfer, 32, 32);
        const Image image = caster.render(obliqueCamera(dims), transfer, 32, 32);
        EXPECT_LT(compareImages(image, reference).rmse, 1.5) << scale;
        double alpha = 0.0;
        for (std::size_t i = 3; i < image.rgba.size(); i += 4) {
            alpha += image.rgba[i];
        }
        EXPECT_GT(alpha, 1.0) << scale;  // something is drawn
    }
}

TEST(RayCaster, OpacityAllZeroAllOneAndAStep) {
    const volume::Dims dims{32, 24, 20};
    const auto volume = seismicVolume(dims);
    RayCaster caster(volume, {});
    TransferFunction none = seismicTransfer();
    none.opacity = {};
    none.opacity.addPoint(0.0, 0.0);
    RenderReport report;
    const Image empty = caster.render(obliqueCamera(dims), none, 24, 24, {}, nullptr, &report);
    for (float v : empty.rgba) {
        ASSERT_EQ(v, 0.0f);
    }
    // Nothing is visible: every ray ends at the (empty) box around the visible blocks, before
    // it takes a sample or leaps a block.
    EXPECT_EQ(report.samples, 0u);
    EXPECT_EQ(report.blocksLeapt, 0u);
    EXPECT_GT(report.raysHit, 0u);

    // With opaque samples the first sample decides the pixel, so the caster samples where the
    // reference does (segments of 1/16 voxel, sampled in their middle).
    RenderOptions fine;
    fine.sampleDistance = 1.0 / 16.0;
    TransferFunction solid = seismicTransfer();
    solid.opacity = {};
    solid.opacity.addPoint(0.0, 1.0);
    const Image full = caster.render(obliqueCamera(dims), solid, 24, 24, fine);
    const Image fullReference = renderReference(volume, {}, obliqueCamera(dims), solid, 24, 24);
    EXPECT_LT(compareImages(full, fullReference).maxDifference, 3.0);

    TransferFunction step = seismicTransfer();
    step.opacity = {};
    step.opacity.addPoint(0.5, 0.0);
    step.opacity.addPoint(0.5001, 0.7);
    const Image stepped = caster.render(obliqueCamera(dims), step, 32, 32, fine);
    const Image steppedReference = renderReference(volume, {}, obliqueCamera(dims), step, 32, 32);
    EXPECT_LT(compareImages(stepped, steppedReference).rmse, 3.0);
}

TEST(RayCaster, CamerasInsideAlignedGrazingAndFar) {
    const volume::Dims dims{32, 24, 20};
    const auto volume = seismicVolume(dims);
    const TransferFunction transfer = seismicTransfer();
    RayCaster caster(volume, {});
    std::vector<Camera> cameras;
    Camera inside;
    inside.position = {16.0, 12.0, 10.0};
    inside.focalPoint = {30.0, 12.0, 10.0};
    inside.viewUp = {0.0, 0.0, 1.0};
    inside.viewAngleDeg = 60.0;
    cameras.push_back(inside);
    Camera aligned;  // exactly down the inline axis
    aligned.position = {15.5, 11.5, -50.0};
    aligned.focalPoint = {15.5, 11.5, 9.5};
    aligned.viewUp = {0.0, 1.0, 0.0};
    cameras.push_back(aligned);
    Camera grazing;  // along the face x = 0
    grazing.position = {0.0, -40.0, 9.5};
    grazing.focalPoint = {0.0, 11.5, 9.5};
    grazing.viewUp = {0.0, 0.0, 1.0};
    grazing.parallel = true;
    grazing.parallelScale = 12.0;
    cameras.push_back(grazing);
    cameras.push_back(obliqueCamera(dims, 200.0));  // far away
    // A parallel view of no size: every ray is the one through the focal point, and the
    // volume's outline (the rays not cast) has no finite bounds.
    Camera pinhole = obliqueCamera(dims);
    pinhole.parallel = true;
    pinhole.parallelScale = 0.0;
    cameras.push_back(pinhole);
    for (const Camera& camera : cameras) {
        const Image image = caster.render(camera, transfer, 32, 32);
        const Image reference = renderReference(volume, {}, camera, transfer, 32, 32);
        for (float v : image.rgba) {
            ASSERT_TRUE(std::isfinite(v));
        }
        EXPECT_LT(compareImages(image, reference).rmse, 2.0);
    }
}

TEST(RayCaster, DepthImageEndsRaysLikeTheReference) {
    const volume::Dims dims{32, 24, 20};
    const auto volume = seismicVolume(dims);
    TransferFunction transfer = seismicTransfer();
    transfer.opacity.addPoint(0.0, 0.05);
    const Camera camera = obliqueCamera(dims);
    DepthImage depth{24, 24, std::vector<double>(24 * 24)};
    const double toCentre = length(camera.focalPoint - camera.position);
    for (int i = 0; i < 24 * 24; ++i) {
        depth.distance[i] = i % 3 == 0 ? std::numeric_limits<double>::infinity() : toCentre;
    }
    RayCaster caster(volume, {});
    const Image image = caster.render(camera, transfer, 24, 24, {}, &depth);
    const Image reference = renderReference(volume, {}, camera, transfer, 24, 24, {}, &depth);
    EXPECT_LT(compareImages(image, reference).rmse, 1.0);
}

TEST(RayCaster, ImageSampleDistanceCastsFewerRays) {
    const volume::Dims dims{48, 40, 32};
    const auto volume = seismicVolume(dims);
    const TransferFunction transfer = seismicTransfer();
    RayCaster caster(volume, {});
    RenderOptions coarse;
    coarse.imageSampleDistance = 2.0;
    RenderReport fewer;
    const Image full = caster.render(obliqueCamera(dims), transfer, 64, 64);
    const Image image =
        caster.render(obliqueCamera(dims), transfer, 64, 64, coarse, nullptr, &fewer);
    EXPECT_EQ(image.width, 64);
    EXPECT_EQ(fewer.rays, 32u * 32u);
    EXPECT_LT(compareImages(image, full).rmse, 12.0);
}

// For a display that fills in between the rays itself: the rays' own image, whose fill is the
// frame filled in, ray for ray the same.
TEST(RayCaster, TheRaysImageIsTheFrameBeforeItIsFilledIn) {
    const volume::Dims dims{48, 40, 32};
    const auto volume = seismicVolume(dims);
    const TransferFunction transfer = seismicTransfer();
    RayCaster caster(volume, {});
    for (const double spacing : {1.5, 2.0, 3.7}) {
        SCOPED_TRACE(spacing);
        RenderOptions options;
        options.imageSampleDistance = spacing;
        const Image filled = caster.render(obliqueCamera(dims), transfer, 61, 47, options);
        options.fillBetweenRays = false;
        RenderReport report;
        const Image rays =
            caster.render(obliqueCamera(dims), transfer, 61, 47, options, nullptr, &report);
        EXPECT_EQ(rays.width, static_cast<int>(std::ceil(61 / spacing)));
        EXPECT_EQ(rays.height, static_cast<int>(std::ceil(47 / spacing)));
        EXPECT_EQ(report.rays, static_cast<std::uint64_t>(rays.width) * rays.height);
        EXPECT_EQ(detail::upsample(rays, 61, 47, spacing).rgba, filled.rgba);
    }
    // One ray a pixel: the frame itself either way.
    RenderOptions still;
    still.fillBetweenRays = false;
    EXPECT_EQ(caster.render(obliqueCamera(dims), transfer, 61, 47, still).rgba,
              caster.render(obliqueCamera(dims), transfer, 61, 47).rgba);
}

// A window draws frame after frame: each one draws into the memory of one given back, and must
// come out as a fresh caster's frame would, whatever the image held (rays that miss the volume
// and pixels filled between rays too).
TEST(RayCaster, FramesDrawnIntoRecycledImagesEqualFreshOnes) {
    const volume::Dims dims{48, 40, 32};
    const auto volume = seismicVolume(dims);
    const TransferFunction dense = denseTransfer();
    const TransferFunction typical = seismicTransfer();
    RayCaster recycling(volume, {});
    // Near and far: the far frame's rays mostly miss, onto pixels the near, dense one filled.
    const Camera cameras[] = {obliqueCamera(dims, 1.2), obliqueCamera(dims, 6.0)};
    // Frames that change what the last one kept (the image, the transparent blocks): fewer
    // rays, another sample distance, another block size, no skipping.
    std::vector<RenderOptions> settings(6);
    settings[3].imageSampleDistance = 2.0;
    settings[4].sampleDistance = 0.9;
    settings[4].blockSize = 8;
    settings[5].emptySpaceSkipping = false;
    settings[5].imageSampleDistance = 1.5;
    Image shown = recycling.render(cameras[0], dense, 48, 40);
    for (std::size_t frame = 0; frame < 12; ++frame) {
        const Camera& camera = cameras[frame % 2];
        const TransferFunction& transfer = frame % 3 == 0 ? dense : typical;
        const RenderOptions& options = settings[frame % settings.size()];
        const float* memory = shown.rgba.data();
        recycling.recycle(std::move(shown));
        shown = recycling.render(camera, transfer, 48, 40, options);
        if (frame < 3) {
            EXPECT_EQ(shown.rgba.data(), memory) << "frame " << frame << " took new memory";
        }
        RayCaster fresh(volume, {});  // nothing kept from a frame before
        const Image expected = fresh.render(camera, transfer, 48, 40, options);
        ASSERT_EQ(shown.rgba, expected.rgba) << "frame " << frame;
    }
}

TEST(RayCaster, OnePixelAndLargeImages) {
    const volume::Dims dims{16, 16, 16};
    const auto volume = seismicVolume(dims);
    const TransferFunction transfer = seismicTransfer();
    RayCaster caster(volume, {});
    const Image one = caster.render(obliqueCamera(dims), transfer, 1, 1);
    EXPECT_EQ(one.rgba.size(), 4u);
    RenderReport report;
    const Image large =
        caster.render(obliqueCamera(dims, 1.2), transfer, 4096, 4096, {}, nullptr, &report);
    EXPECT_EQ(report.rays, 4096u * 4096u);
    EXPECT_EQ(large.rgba.size(), 4096u * 4096u * 4u);
}

// Sample distances far below and far above a voxel. Compositing stays stable at 1/64 voxel
// (thousands of samples a ray) and 16 voxels (two or three), and agrees with the reference at
// the same steps; against the fine reference, opacity correction keeps an image of smooth data
// close at any step, while steps longer than the seismic wavelet alias it (the figures are in
// docs/performance.md).
TEST(RayCaster, SampleDistancesFarBelowAndAboveAVoxel) {
    const volume::Dims dims{48, 40, 32};
    const auto seismic = seismicVolume(dims);
    std::vector<float> blob(dims.count());
    for (std::int64_t k = 0; k < dims.inlines; ++k) {
        for (std::int64_t j = 0; j < dims.crosslines; ++j) {
            for (std::int64_t i = 0; i < dims.samples; ++i) {
                const double r2 =
                    std::pow(i - 24.0, 2) + std::pow(j - 20.0, 2) + std::pow(k - 16.0, 2);
                blob[static_cast<std::size_t>((k * dims.crosslines + j) * dims.samples + i)] =
                    static_cast<float>(1.5 * std::exp(-r2 / (2.0 * 12.0 * 12.0)));
            }
        }
    }
    const auto smooth = volume::Volume::fromSamples(dims, std::move(blob));
    const TransferFunction transfer = seismicTransfer();
    const Camera camera = obliqueCamera(dims);
    // Bounds on RMSE (1/255) against the fine reference: {step, seismic, smooth}.
    const double bounds[][3] = {{1.0 / 64.0, 1.0, 1.0},
                                {0.25, 1.0, 1.0},
                                {1.0, 3.0, 1.0},
                                {4.0, 35.0, 2.0},
                                {16.0, 120.0, 30.0}};
    for (const auto* volume : {&seismic, &smooth}) {
        const bool isSmooth = volume == &smooth;
        const Image fine = renderReference(*volume, {}, camera, transfer, 48, 48);
        RayCaster caster(*volume, {});
        for (const auto& bound : bounds) {
            RenderOptions options;
            options.sampleDistance = bound[0];
            const Image image = caster.render(camera, transfer, 48, 48, options);
            for (float v : image.rgba) {
                ASSERT_TRUE(std::isfinite(v) && v >= 0.0f && v <= 1.0001f) << bound[0];
            }
            ReferenceOptions sameSteps;
            sameSteps.stepVoxels = bound[0];
            const Image same = renderReference(*volume, {}, camera, transfer, 48, 48, sameSteps);
            const ImageError toFine = compareImages(image, fine);
            const ImageError toSame = compareImages(image, same);
            std::printf(
                "%s, sample distance %g: RMSE %.3f (max %.1f) to the fine reference, "
                "%.3f (max %.1f) to the reference at the same steps\n",
                isSmooth ? "smooth" : "seismic", bound[0], toFine.rmse, toFine.maxDifference,
                toSame.rmse, toSame.maxDifference);
            EXPECT_LT(toFine.rmse, bound[isSmooth ? 2 : 1]) << "sample distance " << bound[0];
            EXPECT_LT(toSame.rmse, 1.0) << "sample distance " << bound[0];
        }
    }
}

TEST(RayCaster, CroppingRendersOnlyTheBoxLikeACopyOfIt) {
    const volume::Dims dims{48, 40, 32};
    const auto volume = seismicVolume(dims);
    const TransferFunction transfer = seismicTransfer();
    const Camera camera = obliqueCamera(dims);
    const IndexBox box{{6.0, 8.0, 3.0}, {40.0, 30.0, 28.0}};
    // The same samples as a volume of their own, placed where they lie.
    const volume::Dims part{35, 23, 26};
    std::vector<float> samples;
    for (std::int64_t k = 3; k <= 28; ++k) {
        for (std::int64_t j = 8; j <= 30; ++j) {
            for (std::int64_t i = 6; i <= 40; ++i) {
                samples.push_back(volume.at(i, j, k));
            }
        }
    }
    const auto copy = volume::Volume::fromSamples(part, std::move(samples));
    RayCaster whole(volume, {});
    RayCaster cropped(copy, {{6.0, 8.0, 3.0}, {1.0, 1.0, 1.0}});
    RenderOptions options;
    options.quantization = Quantization::Float;
    options.crop = box;
    const Image image = whole.render(camera, transfer, 48, 48, options);
    options.crop.reset();
    const Image expected = cropped.render(camera, transfer, 48, 48, options);
    // The same rays and samples: only the code mapping (each volume's own range) differs.
    EXPECT_LT(compareImages(image, expected).rmse, 0.3);
    EXPECT_LT(compareImages(image, expected).maxDifference, 2.0);
    // And the reference crops the same way.
    ReferenceOptions exact;
    exact.crop = box;
    const Image reference = renderReference(volume, {}, camera, transfer, 48, 48, exact);
    EXPECT_LT(compareImages(image, reference).rmse, 1.0);
    // Not the uncropped picture.
    EXPECT_GT(compareImages(image, whole.render(camera, transfer, 48, 48)).rmse, 5.0);
    // A box outside the volume, or turned inside out by the clamping, draws nothing.
    options.crop = IndexBox{{50.0, 0.0, 0.0}, {60.0, 10.0, 10.0}};
    const Image nothing = whole.render(camera, transfer, 16, 16, options);
    for (float v : nothing.rgba) {
        ASSERT_EQ(v, 0.0f);
    }
}

// The clips the tests below render: a box kept inside and outside, one and two planes, and a
// box kept outside with a plane, on the 48 x 40 x 32 test volume.
struct NamedClip {
    const char* name;
    std::optional<IndexBox> crop;
    bool inverted = false;
    std::vector<ClipPlane> planes;

    RenderOptions applied(RenderOptions options) const {
        options.crop = crop;
        options.cropInverted = inverted;
        options.clipPlanes = planes;
        return options;
    }
    ReferenceOptions applied(ReferenceOptions options) const {
        options.crop = crop;
        options.cropInverted = inverted;
        options.clipPlanes = planes;
        return options;
    }
};

std::vector<NamedClip> testClips(const IndexBox& box = {{10.0, 6.0, 4.0}, {36.0, 30.0, 26.0}}) {
    const ClipPlane oblique{normalized(Vec3{1.0, -0.7, 0.4}), 8.0};
    const ClipPlane across{{0.0, 0.0, -1.0}, -20.5};  // z <= 20.5
    return {{"box", box, false, {}},
            {"inverted box", box, true, {}},
            {"one plane", std::nullopt, false, {oblique}},
            {"two planes", std::nullopt, false, {oblique, across}},
            {"inverted box and a plane", box, true, {across}}};
}

TEST(RayCaster, ClipsLikeTheReference) {
    const volume::Dims dims{48, 40, 32};
    const auto volume = seismicVolume(dims);
    const TransferFunction transfer = seismicTransfer();
    const Camera camera = obliqueCamera(dims);
    RayCaster caster(volume, {});
    RenderOptions options;
    options.sampleDistance = 0.25;
    const Image whole = caster.render(camera, transfer, 64, 64, options);
    for (const NamedClip& clip : testClips()) {
        SCOPED_TRACE(clip.name);
        RenderReport report;
        const Image image =
            caster.render(camera, transfer, 64, 64, clip.applied(options), nullptr, &report);
        const Image reference =
            renderReference(volume, {}, camera, transfer, 64, 64, clip.applied(ReferenceOptions{}));
        // The tolerances of the unclipped comparison (AgreesWithTheReference).
        const ImageError error = compareImages(image, reference);
        EXPECT_LT(error.rmse, 1.0);
        EXPECT_LT(error.maxDifference, 8.0);
        EXPECT_GT(report.raysHit, 0u);
        EXPECT_GT(compareImages(image, whole).rmse, 3.0);  // it did clip
    }
    // A plane that keeps the whole volume changes nothing; one that keeps none of it draws
    // nothing and no ray hits.
    NamedClip none{"keeps all", std::nullopt, false, {{{0.0, 1.0, 0.0}, -0.5}}};
    EXPECT_EQ(caster.render(camera, transfer, 64, 64, none.applied(options)).rgba, whole.rgba);
    NamedClip all{"keeps nothing", std::nullopt, false, {{{0.0, 1.0, 0.0}, 39.5}}};
    RenderReport report;
    const Image nothing =
        caster.render(camera, transfer, 64, 64, all.applied(options), nullptr, &report);
    EXPECT_EQ(report.raysHit, 0u);
    for (float v : nothing.rgba) {
        ASSERT_EQ(v, 0.0f);
    }
    // A box kept outside that holds the whole volume leaves nothing; one outside it, everything.
    NamedClip around{"around", IndexBox{{-1.0, -1.0, -1.0}, {50.0, 50.0, 50.0}}, true, {}};
    EXPECT_EQ(caster.render(camera, transfer, 16, 16, around.applied(options)).rgba,
              std::vector<float>(16 * 16 * 4, 0.0f));
    NamedClip beside{"beside", IndexBox{{60.0, 0.0, 0.0}, {70.0, 10.0, 10.0}}, true, {}};
    EXPECT_EQ(caster.render(camera, transfer, 64, 64, beside.applied(options)).rgba, whole.rgba);
}

TEST(RayCaster, EmptySpaceSkippingAndEarlyTerminationWorkInsideAClip) {
    const volume::Dims dims{48, 40, 32};
    const auto spot = brightSpotVolume(dims);
    TransferFunction sparse = seismicTransfer();
    sparse.opacity = {};
    sparse.opacity.addPoint(1.2, 0.0);
    sparse.opacity.addPoint(1.6, 0.8);
    RayCaster caster(spot, {});
    Camera behind = obliqueCamera(dims);
    behind.position = behind.focalPoint * 2.0 - behind.position;
    // A box through the bright spot (around 28.8, 16, 16), which then shows inside it and on
    // both sides outside it.
    for (const NamedClip& clip : testClips({{26.0, 10.0, 8.0}, {33.0, 24.0, 26.0}})) {
        for (int block : {4, 8}) {
            for (const Camera& camera : {obliqueCamera(dims), behind}) {
                SCOPED_TRACE(::testing::Message() << clip.name << ", block " << block);
                RenderOptions skip;
                skip.blockSize = block;
                RenderOptions every = skip;
                every.emptySpaceSkipping = false;
                RenderReport skipped;
                RenderReport full;
                const Image a =
                    caster.render(camera, sparse, 48, 48, clip.applied(skip), nullptr, &skipped);
                const Image b =
                    caster.render(camera, sparse, 48, 48, clip.applied(every), nullptr, &full);
                EXPECT_EQ(a.rgba, b.rgba);  // bit for bit, as without a clip
                EXPECT_GT(skipped.blocksLeapt, 0u);
                EXPECT_LT(skipped.samples, full.samples);
            }
        }
    }
    // An opaque function ends rays at the threshold inside the clip as well, and in the part
    // before an inverted box (the part after it is not walked).
    const auto volume = seismicVolume(dims);
    const TransferFunction dense = denseTransfer();
    RayCaster opaque(volume, {});
    for (const NamedClip& clip : testClips()) {
        SCOPED_TRACE(clip.name);
        RenderOptions early;
        RenderOptions never;
        never.terminationOpacity = 2.0;
        RenderReport stopped;
        RenderReport all;
        const Image a = opaque.render(obliqueCamera(dims), dense, 32, 32, clip.applied(early),
                                      nullptr, &stopped);
        const Image b =
            opaque.render(obliqueCamera(dims), dense, 32, 32, clip.applied(never), nullptr, &all);
        EXPECT_GT(stopped.raysEndedEarly, 0u);
        EXPECT_EQ(all.raysEndedEarly, 0u);
        EXPECT_LT(stopped.samples, all.samples / 2);
        EXPECT_LT(compareImages(a, b).maxDifference, 0.01 * 255 + 1e-3);
    }
}

TEST(RayCaster, APlaneThroughHalfTheVolumeEqualsTheCropOfThatHalf) {
    const volume::Dims dims{48, 40, 32};
    const auto volume = seismicVolume(dims);
    const TransferFunction transfer = seismicTransfer();
    // Placed away from the origin with uneven spacing: the planes are in world coordinates.
    const Placement placement{{100.0, -50.0, 7.0}, {2.0, 1.5, 0.5}};
    Camera camera = obliqueCamera(dims);
    const auto toWorld = [&](const Vec3& index) {
        return Vec3{placement.origin.x + index.x * placement.spacing.x,
                    placement.origin.y + index.y * placement.spacing.y,
                    placement.origin.z + index.z * placement.spacing.z};
    };
    camera.position = toWorld(camera.position);
    camera.focalPoint = toWorld(camera.focalPoint);
    RayCaster caster(volume, placement);
    const struct {
        ClipPlane plane;
        IndexBox half;
    } cases[] = {
        // x <= 100 + 2 * 23.5: samples 0 .. 23.5.
        {{{-1.0, 0.0, 0.0}, -147.0}, {{0.0, 0.0, 0.0}, {23.5, 39.0, 31.0}}},
        // z >= 7 + 0.5 * 15: inlines 15 .. 31.
        {{{0.0, 0.0, 2.0}, 29.0}, {{0.0, 0.0, 15.0}, {47.0, 39.0, 31.0}}},
    };
    for (const auto& c : cases) {
        for (Quantization q : {Quantization::Float, Quantization::Bits16}) {
            SCOPED_TRACE(quantizationName(q));
            RenderOptions options;
            options.quantization = q;
            RenderOptions byPlane = options;
            byPlane.clipPlanes = {c.plane};
            RenderOptions byBox = options;
            byBox.crop = c.half;
            const Image plane = caster.render(camera, transfer, 48, 48, byPlane);
            const Image box = caster.render(camera, transfer, 48, 48, byBox);
            // The same rays and samples; the entries come from different arithmetic.
            const ImageError error = compareImages(plane, box);
            EXPECT_LT(error.rmse, 0.05);
            EXPECT_LE(error.maxDifference, 1.0);
            EXPECT_GT(compareImages(plane, caster.render(camera, transfer, 48, 48, options)).rmse,
                      3.0);
        }
    }
}

TEST(RayCaster, InteractiveLevelOfDetailFitsTheBudget) {
    const volume::Dims dims{48, 40, 32};
    const auto volume = seismicVolume(dims);
    const TransferFunction transfer = seismicTransfer();
    RayCaster caster(volume, {{0.0, 0.0, 0.0}, {1.0, 2.0, 4.0}});
    const RenderOptions still;
    // Within the budget: nothing changes.
    double planned = 0.0;
    const RenderOptions same = caster.interactiveOptions(still, 0.05, 0.1, &planned);
    EXPECT_EQ(same.imageSampleDistance, still.imageSampleDistance);
    EXPECT_EQ(same.sampleDistance, still.sampleDistance);
    EXPECT_DOUBLE_EQ(planned, 0.05);
    // A little over: longer steps alone (a frame costs steps^-0.45).
    const RenderOptions little = caster.interactiveOptions(still, 0.12, 0.1, &planned);
    EXPECT_DOUBLE_EQ(little.imageSampleDistance, 1.0);
    EXPECT_NEAR(little.sampleDistance, 0.5 * std::pow(1.2, 1.0 / 0.45), 1e-12);
    EXPECT_NEAR(planned, 0.1, 1e-12);
    // Four times over: steps three times as long, then fewer rays (spacing^-1.5) for the rest.
    const RenderOptions four = caster.interactiveOptions(still, 0.4, 0.1, &planned);
    EXPECT_DOUBLE_EQ(four.sampleDistance, 1.5);  // three times half the smallest spacing
    EXPECT_NEAR(four.imageSampleDistance, std::pow(4.0 / std::pow(3.0, 0.45), 1.0 / 1.5), 1e-12);
    EXPECT_NEAR(planned, 0.1, 1e-12);
    // Far over: bounded, so the picture stays recognisable, then the coarsest level.
    RenderOptions far = caster.interactiveOptions(still, 100.0, 0.1, &planned);
    EXPECT_DOUBLE_EQ(far.imageSampleDistance, 4.0);
    EXPECT_DOUBLE_EQ(far.sampleDistance, 1.5);
    EXPECT_EQ(far.level, caster.levelCount());
    EXPECT_GT(planned, 0.1);
    far.level = 0;
    // And the work shrinks as promised, measured on a render: a sixteenth of the rays, and with
    // steps three times as long about a 48th of the samples.
    RenderReport full;
    RenderReport fast;
    const Image a = caster.render(obliqueCamera(dims), transfer, 64, 64, still, nullptr, &full);
    const Image b = caster.render(obliqueCamera(dims), transfer, 64, 64, far, nullptr, &fast);
    EXPECT_EQ(fast.rays * 16, full.rays);
    EXPECT_LT(static_cast<double>(fast.samples), 0.03 * static_cast<double>(full.samples));
    EXPECT_LT(compareImages(b, a).rmse, 16.0);  // 13 here: rays every 4 pixels blur it
}

TEST(ThreadPool, RunsEveryTaskOnceAndPassesOnFailures) {
    ThreadPool pool(3);
    std::vector<int> seen(1000, 0);
    pool.run(1000, [&](std::int64_t i, unsigned worker) {
        ASSERT_LT(worker, pool.size());
        ++seen[i];
    });
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), 1000);
    EXPECT_THROW(pool.run(10,
                          [](std::int64_t i, unsigned) {
                              if (i == 7) {
                                  throw std::runtime_error("tile 7");
                              }
                          }),
                 std::runtime_error);
    pool.run(0, [](std::int64_t, unsigned) {});
}

}  // namespace
}  // namespace seisview::render
