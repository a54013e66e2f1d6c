#include "seisview/render/TransferFunction.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seisview/render/Image.h"

namespace seisview::render {
namespace {

TEST(TransferFunction, PiecewiseLinearAndClampedLikeVtk) {
    ColorFunction color;
    color.addPoint(-1.0, 0.0, 0.0, 1.0);
    color.addPoint(1.0, 1.0, 0.0, 0.0);
    color.addPoint(0.0, 1.0, 1.0, 1.0);
    EXPECT_DOUBLE_EQ(color.evaluate(-0.5).r, 0.5);
    EXPECT_DOUBLE_EQ(color.evaluate(-0.5).b, 1.0);
    EXPECT_DOUBLE_EQ(color.evaluate(0.25).g, 0.75);
    EXPECT_DOUBLE_EQ(color.evaluate(-7.0).b, 1.0);  // clamped below
    EXPECT_DOUBLE_EQ(color.evaluate(9.0).r, 1.0);   // and above
    color.addPoint(1.0, 0.0, 1.0, 0.0);             // replaces the point at 1
    EXPECT_DOUBLE_EQ(color.evaluate(1.0).g, 1.0);
    EXPECT_DOUBLE_EQ(ColorFunction().evaluate(3.0).r, 0.0);

    OpacityFunction opacity;
    opacity.addPoint(-2.0, 1.0);
    opacity.addPoint(0.0, 0.0);
    opacity.addPoint(2.0, 1.5);  // clamped to 1
    EXPECT_DOUBLE_EQ(opacity.evaluate(-1.0), 0.5);
    EXPECT_DOUBLE_EQ(opacity.evaluate(1.0), 0.5);
    EXPECT_DOUBLE_EQ(opacity.evaluate(5.0), 1.0);
    EXPECT_DOUBLE_EQ(opacity.evaluate(std::nan("")), 1.0);  // NaN takes the first point
    EXPECT_DOUBLE_EQ(OpacityFunction().evaluate(1.0), 0.0);
}

TEST(TransferFunction, MaximumOverARange) {
    OpacityFunction opacity;
    opacity.addPoint(-10.0, 0.8);
    opacity.addPoint(-1.0, 0.0);
    opacity.addPoint(1.0, 0.0);
    opacity.addPoint(10.0, 0.6);
    EXPECT_DOUBLE_EQ(opacity.maximumOver(-0.5, 0.5), 0.0);  // transparent near zero
    EXPECT_DOUBLE_EQ(opacity.maximumOver(-1.0, 1.0), 0.0);
    EXPECT_GT(opacity.maximumOver(0.5, 1.5), 0.0);
    EXPECT_DOUBLE_EQ(opacity.maximumOver(-20.0, 20.0), 0.8);
    EXPECT_DOUBLE_EQ(opacity.maximumOver(-5.0, 5.0), opacity.evaluate(-5.0));
}

TEST(TransferFunction, OpacityCorrectionComposes) {
    // Two half segments make one whole: 1 - (1 - a')^2 = a for a' at half the distance.
    for (double a : {0.0, 0.01, 0.3, 0.9, 0.999999, 1.0}) {
        const double half = correctedOpacity(a, 0.5, 1.0);
        EXPECT_NEAR(1.0 - (1.0 - half) * (1.0 - half), a, 1e-12) << a;
        EXPECT_NEAR(correctedOpacity(a, 2.0, 2.0), a, 1e-15);
    }
}

TEST(ImageMetrics, ErrorsInEightBitUnits) {
    Image a(2, 1);
    Image b(2, 1);
    EXPECT_EQ(compareImages(a, b).rmse, 0.0);
    EXPECT_TRUE(std::isinf(compareImages(a, b).psnr));
    b.pixel(1, 0)[2] = 3.0f / 255.0f;
    const ImageError e = compareImages(a, b);
    EXPECT_NEAR(e.maxDifference, 3.0, 1e-5);
    EXPECT_NEAR(e.rmse, std::sqrt(9.0 / 8.0), 1e-5);
    EXPECT_NEAR(e.psnr, 20.0 * std::log10(255.0 / e.rmse), 1e-9);
    EXPECT_DOUBLE_EQ(e.shareOffBy2, 0.5);
    EXPECT_THROW(compareImages(a, Image(1, 2)), std::invalid_argument);
}

TEST(ImageMetrics, CompositingOverABackground) {
    Image image(1, 2);
    image.pixel(0, 0)[0] = 0.5f;  // half-transparent red at the bottom row
    image.pixel(0, 0)[3] = 0.5f;
    const auto rgb = toRgb8(image, 0.0f, 0.0f, 1.0f);
    ASSERT_EQ(rgb.size(), 6u);
    EXPECT_EQ(rgb[0], 0);  // top row: untouched background
    EXPECT_EQ(rgb[2], 255);
    EXPECT_EQ(rgb[3], 128);  // bottom row: red over blue
    EXPECT_EQ(rgb[5], 128);
}

}  // namespace
}  // namespace seisview::render
