#pragma once
// Internal to the scene: the ray caster's image drawn over a renderer's viewport, composited
// (premultiplied "over") onto what is drawn already and in front of it. One texel a ray: where
// rays are fewer than pixels the texture unit fills in between them bilinearly, where there is a
// ray a pixel each pixel takes its texel unchanged.

#include <memory>

class vtkRenderer;
class vtkWindow;

namespace seisview::scene {

class ImageQuad {
  public:
    ImageQuad();
    ~ImageQuad();
    ImageQuad(const ImageQuad&) = delete;
    ImageQuad& operator=(const ImageQuad&) = delete;

    /// Draws `rgba` (width x height texels, 8-bit premultiplied RGBA, rows from the bottom) over
    /// the renderer's viewport of viewportWidth x viewportHeight pixels. Texel (i, j) is the ray
    /// through ((i + 0.5) s, (j + 0.5) s) pixels from the viewport's lower left corner (s =
    /// `spacing` >= 1), or from its lower right corner where `mirrored` (columns right to left).
    /// spacing 1: texel (i, j) is pixel (i, j) exactly; beyond the outermost texels, theirs.
    void draw(vtkRenderer* renderer, const unsigned char* rgba, int width, int height,
              double spacing, bool mirrored, int viewportWidth, int viewportHeight);
    void releaseGraphicsResources(vtkWindow* window);

  private:
    struct Gl;
    std::unique_ptr<Gl> gl_;
};

}  // namespace seisview::scene
