#include "seisview/render/Image.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace seisview::render {

ImageError compareImages(const Image& image, const Image& reference) {
    if (image.width != reference.width || image.height != reference.height) {
        throw std::invalid_argument("images of " + std::to_string(image.width) + "x" +
                                    std::to_string(image.height) + " and " +
                                    std::to_string(reference.width) + "x" +
                                    std::to_string(reference.height) + " cannot be compared");
    }
    ImageError error;
    const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
    if (pixels == 0) {
        error.psnr = std::numeric_limits<double>::infinity();
        return error;
    }
    double squares = 0.0;
    std::size_t off = 0;
    for (std::size_t p = 0; p < pixels; ++p) {
        bool pixelOff = false;
        for (int c = 0; c < 4; ++c) {
            const double d = 255.0 * std::fabs(static_cast<double>(image.rgba[p * 4 + c]) -
                                               reference.rgba[p * 4 + c]);
            squares += d * d;
            error.maxDifference = std::max(error.maxDifference, d);
            pixelOff = pixelOff || d > 2.0;
        }
        off += pixelOff;
    }
    error.rmse = std::sqrt(squares / static_cast<double>(pixels * 4));
    error.psnr = error.rmse > 0.0 ? 20.0 * std::log10(255.0 / error.rmse)
                                  : std::numeric_limits<double>::infinity();
    error.shareOffBy2 = static_cast<double>(off) / static_cast<double>(pixels);
    return error;
}

std::vector<std::uint8_t> toRgb8(const Image& image, float red, float green, float blue) {
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(image.width) * image.height * 3);
    const float background[3] = {red, green, blue};
    for (int row = 0; row < image.height; ++row) {
        const int outRow = image.height - 1 - row;
        for (int column = 0; column < image.width; ++column) {
            const float* p = image.pixel(column, row);
            for (int c = 0; c < 3; ++c) {
                const float v = p[c] + (1.0f - p[3]) * background[c];
                rgb[(static_cast<std::size_t>(outRow) * image.width + column) * 3 + c] =
                    static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
            }
        }
    }
    return rgb;
}

Image fromOpaqueRgba8(const std::uint8_t* rgba, int width, int height) {
    Image image(width, height);
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
        for (int c = 0; c < 3; ++c) {
            image.rgba[i + c] = static_cast<float>(rgba[i + c]) / 255.0f;
        }
        image.rgba[i + 3] = 1.0f;
    }
    return image;
}

}  // namespace seisview::render
