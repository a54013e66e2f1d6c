#pragma once
// Offscreen OpenGL for the render tests, `seis render` and the benchmarks (DESIGN.md, "Offscreen
// rendering"): an OSMesa context on a buffer in memory, plus (in src/scene/offscreen/OsmesaGlx.cpp,
// target seisview_offscreen) the GLX stand-ins GLEW needs to initialise without a display. Link
// only into executables that always render offscreen: the stand-ins replace GLX for the whole
// process. No GL header here, so that VTK's GLEW headers are never mixed with Mesa's gl.h.

#include <cstdint>
#include <vector>

namespace seisview::scene {

class OsmesaContext {
  public:
    /// A compatibility-profile RGBA context with a 24-bit depth buffer, current on a
    /// width x height buffer of 8-bit RGBA (rows from the bottom). Throws std::runtime_error.
    OsmesaContext(int width, int height);
    ~OsmesaContext();
    OsmesaContext(const OsmesaContext&) = delete;
    OsmesaContext& operator=(const OsmesaContext&) = delete;

    void makeCurrent();
    /// glFinish: all rendering so far has reached the buffer.
    static void finish();
    /// GL_VERSION and GL_RENDERER of the current context.
    static const char* version();
    static const char* renderer();

    int width() const { return width_; }
    int height() const { return height_; }
    const std::uint8_t* buffer() const { return buffer_.data(); }

  private:
    void* context_ = nullptr;
    int width_;
    int height_;
    std::vector<std::uint8_t> buffer_;
};

}  // namespace seisview::scene
