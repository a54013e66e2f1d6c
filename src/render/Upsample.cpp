#include "Upsample.h"

#include <vector>

#include "seisview/render/ThreadPool.h"

namespace seisview::render::detail {
namespace {

// Where pixel p reads between the rays along one axis: the two rays and the weight of the
// second, worked out once an axis instead of once a pixel.
struct Tap {
    int below;
    int above;
    float weight;
};

std::vector<Tap> taps(int pixels, int rays, double spacing) {
    std::vector<Tap> t(static_cast<std::size_t>(pixels));
    for (int p = 0; p < pixels; ++p) {
        const double f = std::clamp((p + 0.5) / spacing - 0.5, 0.0, rays - 1.0);
        const int below = static_cast<int>(f);
        t[static_cast<std::size_t>(p)] = {below, std::min(below + 1, rays - 1),
                                          static_cast<float>(f - below)};
    }
    return t;
}

}  // namespace

Image upsample(const Image& rays, int width, int height, double spacing, ThreadPool* pool) {
    Image image(width, height);
    upsampleInto(rays, image, spacing, pool);
    return image;
}

void upsampleInto(const Image& rays, Image& image, double spacing, ThreadPool* pool) {
    const int width = image.width;
    const int height = image.height;
    const std::vector<Tap> columns = taps(width, rays.width, spacing);
    const std::vector<Tap> rows = taps(height, rays.height, spacing);
    const auto row = [&](std::int64_t y, unsigned) {
        const Tap& r = rows[static_cast<std::size_t>(y)];
        const float wy = r.weight;
        for (int x = 0; x < width; ++x) {
            const Tap& c = columns[static_cast<std::size_t>(x)];
            const float wx = c.weight;
            float* out = image.pixel(x, static_cast<int>(y));
            for (int k = 0; k < 4; ++k) {
                const float top = rays.pixel(c.below, r.below)[k] * (1 - wx) +
                                  rays.pixel(c.above, r.below)[k] * wx;
                const float bottom = rays.pixel(c.below, r.above)[k] * (1 - wx) +
                                     rays.pixel(c.above, r.above)[k] * wx;
                out[k] = top * (1 - wy) + bottom * wy;
            }
        }
    };
    if (pool != nullptr) {
        pool->run(height, row);
    } else {
        for (int y = 0; y < height; ++y) {
            row(y, 0);
        }
    }
}

}  // namespace seisview::render::detail
