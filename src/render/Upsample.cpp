#include "Upsample.h"

namespace seisview::render::detail {

Image upsample(const Image& rays, int width, int height, double spacing) {
    const int rayWidth = rays.width;
    const int rayHeight = rays.height;
    Image image(width, height);
    for (int y = 0; y < height; ++y) {
        const double fy = std::clamp((y + 0.5) / spacing - 0.5, 0.0, rayHeight - 1.0);
        const int y0 = static_cast<int>(fy);
        const int y1 = std::min(y0 + 1, rayHeight - 1);
        const float wy = static_cast<float>(fy - y0);
        for (int x = 0; x < width; ++x) {
            const double fx = std::clamp((x + 0.5) / spacing - 0.5, 0.0, rayWidth - 1.0);
            const int x0 = static_cast<int>(fx);
            const int x1 = std::min(x0 + 1, rayWidth - 1);
            const float wx = static_cast<float>(fx - x0);
            float* out = image.pixel(x, y);
            for (int c = 0; c < 4; ++c) {
                const float top = rays.pixel(x0, y0)[c] * (1 - wx) + rays.pixel(x1, y0)[c] * wx;
                const float bottom = rays.pixel(x0, y1)[c] * (1 - wx) + rays.pixel(x1, y1)[c] * wx;
                out[c] = top * (1 - wy) + bottom * wy;
            }
        }
    }
    return image;
}

}  // namespace seisview::render::detail
