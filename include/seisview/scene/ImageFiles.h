#pragma once
// PNG files of rendered images (VTK's PNG writer, libpng's reader).

#include <string>

#include "seisview/render/Image.h"

namespace seisview::scene {

/// Writes the image composited over black as 8-bit RGB, under a temporary name in the same folder,
/// renamed into place when complete. Throws std::runtime_error naming the file.
void writePng(const render::Image& image, const std::string& path);

/// Reads a PNG (any colour type; converted to 8-bit RGBA) as an opaque image (alpha 1; a PNG alpha
/// channel is composited over black). Throws std::runtime_error naming the file, also for a
/// damaged or truncated one.
render::Image readPng(const std::string& path);

/// |a - b| per channel, scaled by `gain` (so that small differences show), alpha 1.
render::Image differenceImage(const render::Image& a, const render::Image& b, float gain = 8.0f);

}  // namespace seisview::scene
