#pragma once
// Rendered images and how far they differ.

#include <cstdint>
#include <string>
#include <vector>

namespace seisview::render {

/// Premultiplied RGBA in [0, 1], rows from the bottom.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<float> rgba;

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0.0f) {}
    float* pixel(int column, int row) {
        return rgba.data() + (static_cast<std::size_t>(row) * width + column) * 4;
    }
    const float* pixel(int column, int row) const {
        return rgba.data() + (static_cast<std::size_t>(row) * width + column) * 4;
    }
};

/// Per-pixel ray lengths: a ray stops at this world distance (opaque geometry drawn before).
struct DepthImage {
    int width = 0;
    int height = 0;
    std::vector<double> distance;  // +infinity where nothing is in the way
};

/// How far an image is from a reference, on 8-bit channel values of RGBA.
struct ImageError {
    double rmse = 0.0;           // root mean square over all channels, in 1/255 units
    double psnr = 0.0;           // 20 log10(255 / rmse); +infinity when identical
    double maxDifference = 0.0;  // the largest channel difference, in 1/255 units
    double shareOffBy2 = 0.0;    // share of pixels with a channel off by more than 2/255
};

/// Compares two images of the same size. Throws std::invalid_argument on different sizes.
ImageError compareImages(const Image& image, const Image& reference);

/// The image composited over an opaque background colour, as 8-bit RGB rows from the top
/// (the order of PNG and PPM files).
std::vector<std::uint8_t> toRgb8(const Image& image, float red, float green, float blue);

/// An opaque picture read back from a render window (8-bit RGBA, rows from the bottom, alpha
/// ignored) as an Image with alpha 1.
Image fromOpaqueRgba8(const std::uint8_t* rgba, int width, int height);

}  // namespace seisview::render
