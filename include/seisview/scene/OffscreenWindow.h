#pragma once
// A VTK render window on an OSMesa context: renders a scene with no display (tests, `seis render`).
// Part of seisview_offscreen, which carries the GLX stand-ins: never link it into the Qt app.

#include <memory>

#include "seisview/render/Image.h"

class vtkRenderWindow;
class vtkRenderer;

namespace seisview::scene {

class OffscreenWindow {
  public:
    /// A width x height window, no multisampling. Throws std::runtime_error when OSMesa or VTK's
    /// OpenGL initialisation fails.
    OffscreenWindow(int width, int height);
    ~OffscreenWindow();
    OffscreenWindow(const OffscreenWindow&) = delete;
    OffscreenWindow& operator=(const OffscreenWindow&) = delete;

    int width() const;
    int height() const;
    vtkRenderWindow* window() const;
    void addRenderer(vtkRenderer* renderer);
    /// Removes the renderer's props' graphics resources while the context is current.
    void removeRenderer(vtkRenderer* renderer);

    /// Renders one frame and waits until it is in the buffer.
    void render();
    /// What the window shows: RGBA (alpha 1, composited over the background), rows from the
    /// bottom, channels the 8-bit values / 255.
    render::Image image() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace seisview::scene
