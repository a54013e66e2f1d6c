// Filling the pixels between rays (imageSampleDistance > 1), against a brute-force fill that sums
// every ray with its tent weight at the pixel's place among the rays.

#include "Upsample.h"
#include "seisview/render/ThreadPool.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace seisview::render::detail {
namespace {

Image randomRays(int width, int height, std::mt19937& random) {
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    Image rays(width, height);
    for (float& v : rays.rgba) {
        v = value(random);
    }
    return rays;
}

// The pixel's place among the rays, clamped to the outermost ones; each ray weighs in with
// 1 - |distance| on each axis.
Image bruteForce(const Image& rays, int width, int height, double spacing) {
    Image image(width, height);
    const auto place = [spacing](int pixel, int count) {
        return std::clamp((pixel + 0.5) / spacing - 0.5, 0.0, count - 1.0);
    };
    for (int y = 0; y < height; ++y) {
        const double fy = place(y, rays.height);
        for (int x = 0; x < width; ++x) {
            const double fx = place(x, rays.width);
            for (int c = 0; c < 4; ++c) {
                double sum = 0.0;
                for (int j = 0; j < rays.height; ++j) {
                    for (int i = 0; i < rays.width; ++i) {
                        const double w = std::max(0.0, 1.0 - std::fabs(fx - i)) *
                                         std::max(0.0, 1.0 - std::fabs(fy - j));
                        sum += w * rays.pixel(i, j)[c];
                    }
                }
                image.pixel(x, y)[c] = static_cast<float>(sum);
            }
        }
    }
    return image;
}

TEST(Upsample, AgreesWithABruteForceFill) {
    std::mt19937 random(5);
    for (const double spacing : {1.5, 2.0, 3.0, 3.7}) {
        for (const auto& [width, height] : {std::pair{31, 17}, std::pair{8, 40}, std::pair{5, 1}}) {
            SCOPED_TRACE(::testing::Message() << spacing << " " << width << "x" << height);
            const Image rays =
                randomRays(rayCount(width, spacing), rayCount(height, spacing), random);
            const Image image = upsample(rays, width, height, spacing);
            const Image expected = bruteForce(rays, width, height, spacing);
            ASSERT_EQ(image.width, width);
            ASSERT_EQ(image.height, height);
            for (std::size_t i = 0; i < image.rgba.size(); ++i) {
                ASSERT_NEAR(image.rgba[i], expected.rgba[i], 1e-5f) << "at " << i;
            }
        }
    }
}

// The fill as it was written first, a pixel at a time: what the frames drew before the taps were
// worked out once an axis and the rows shared out.
Image pixelByPixel(const Image& rays, int width, int height, double spacing) {
    Image image(width, height);
    for (int y = 0; y < height; ++y) {
        const double fy = std::clamp((y + 0.5) / spacing - 0.5, 0.0, rays.height - 1.0);
        const int y0 = static_cast<int>(fy);
        const int y1 = std::min(y0 + 1, rays.height - 1);
        const float wy = static_cast<float>(fy - y0);
        for (int x = 0; x < width; ++x) {
            const double fx = std::clamp((x + 0.5) / spacing - 0.5, 0.0, rays.width - 1.0);
            const int x0 = static_cast<int>(fx);
            const int x1 = std::min(x0 + 1, rays.width - 1);
            const float wx = static_cast<float>(fx - x0);
            for (int c = 0; c < 4; ++c) {
                const float top = rays.pixel(x0, y0)[c] * (1 - wx) + rays.pixel(x1, y0)[c] * wx;
                const float bottom = rays.pixel(x0, y1)[c] * (1 - wx) + rays.pixel(x1, y1)[c] * wx;
                image.pixel(x, y)[c] = top * (1 - wy) + bottom * wy;
            }
        }
    }
    return image;
}

// On one thread and on a pool's: the same floats, bit for bit, as the pixel-by-pixel fill.
TEST(Upsample, TheSameBitsOnAnyThreads) {
    std::mt19937 random(7);
    ThreadPool pool(3);
    for (const double spacing : {1.5, 2.0, 3.7}) {
        const Image rays = randomRays(rayCount(203, spacing), rayCount(97, spacing), random);
        const Image expected = pixelByPixel(rays, 203, 97, spacing);
        EXPECT_EQ(upsample(rays, 203, 97, spacing).rgba, expected.rgba);
        EXPECT_EQ(upsample(rays, 203, 97, spacing, &pool).rgba, expected.rgba);
    }
}

// A pixel on a ray's position takes that ray's colour exactly.
TEST(Upsample, PixelsOnRaysKeepTheirColours) {
    std::mt19937 random(6);
    const double spacing = 3.0;
    const int width = 30;
    const int height = 21;
    const Image rays = randomRays(rayCount(width, spacing), rayCount(height, spacing), random);
    const Image image = upsample(rays, width, height, spacing);
    for (int y = 0; y < rays.height; ++y) {
        for (int x = 0; x < rays.width; ++x) {
            const auto column = static_cast<int>(rayPixel(x, spacing));
            const auto row = static_cast<int>(rayPixel(y, spacing));
            ASSERT_EQ(column, rayPixel(x, spacing));
            for (int c = 0; c < 4; ++c) {
                EXPECT_EQ(image.pixel(column, row)[c], rays.pixel(x, y)[c]);
            }
        }
    }
}

TEST(Upsample, RaysCoverTheImage) {
    for (const double spacing : {1.0, 1.5, 2.0, 4.0, 100.0}) {
        for (const int pixels : {1, 2, 7, 64, 65}) {
            const int rays = rayCount(pixels, spacing);
            EXPECT_GE(rays, 1);
            // The last ray lies within the last spacing of pixels, the one before does not.
            EXPECT_GT(rays * spacing, pixels - 1e-9);
            EXPECT_LE((rays - 1) * spacing, pixels - 1e-9);
        }
    }
}

}  // namespace
}  // namespace seisview::render::detail
