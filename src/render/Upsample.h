#pragma once
// Fewer rays than pixels (RenderOptions::imageSampleDistance > 1): where the rays go in the
// image, and the image filled in bilinearly between them. Internal to the render layer.

#include <algorithm>
#include <cmath>

#include "seisview/render/Image.h"

namespace seisview::render {
class ThreadPool;
}

namespace seisview::render::detail {

/// Rays across `pixels` at one every `spacing` pixels (spacing >= 1): at least one.
inline int rayCount(int pixels, double spacing) {
    return std::max(1, static_cast<int>(std::ceil(pixels / spacing)));
}

/// The position of ray `ray` in full-resolution pixels (pixel p's centre is at p): rays sit at
/// the centres of spacing x spacing cells of pixels.
inline double rayPixel(int ray, double spacing) {
    return (ray + 0.5) * spacing - 0.5;
}

/// The width x height image filled bilinearly from `rays`, an image of one pixel a ray, the rays
/// placed as rayPixel does (spacing >= 1); beyond the outermost rays, their colours. Rows on the
/// pool's threads where one is given (the same values: each pixel is worked out alone).
Image upsample(const Image& rays, int width, int height, double spacing,
               ThreadPool* pool = nullptr);
/// The same into `image` (its size the output's; every pixel written).
void upsampleInto(const Image& rays, Image& image, double spacing, ThreadPool* pool = nullptr);

}  // namespace seisview::render::detail
