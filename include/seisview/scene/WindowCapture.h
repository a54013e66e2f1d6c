#pragma once
// A render window's picture, at its size or larger: a larger one is rendered again tile by tile
// (VTK's tiled rendering, vtkWindowToImageFilter), each tile a true render of its part, the
// volume by our mapper too (it honours each tile's window centre).

#include "seisview/render/Image.h"

class vtkRenderWindow;

namespace seisview::scene {

/// The window's renderers drawn at `scale` (1 or more) times the window's size: RGBA 0..1
/// (alpha 1), rows from the bottom. Throws std::invalid_argument for a scale below 1 and
/// std::runtime_error when nothing could be read back.
render::Image captureWindow(vtkRenderWindow* window, int scale = 1);

}  // namespace seisview::scene
