#include "ImageQuad.h"

#include <vtkOpenGLQuadHelper.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLShaderCache.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>
#include <vtkShaderProgram.h>
#include <vtkSmartPointer.h>
#include <vtkTextureObject.h>
#include <vtkWeakPointer.h>
#include <vtk_glew.h>

#include <stdexcept>

namespace seisview::scene {

namespace {

// The quad helper's texture coordinate runs 0..1 across the viewport; the texel coordinate is an
// affine function of it (mirrored: decreasing), so that texel centres land on the rays' pixels.
constexpr const char* kFragmentShader = R"(//VTK::System::Dec
//VTK::Output::Dec
in vec2 texCoord;
uniform sampler2D image;
uniform vec2 texelOffset;
uniform vec2 texelScale;
void main()
{
  gl_FragData[0] = texture(image, texelOffset + texelScale * texCoord);
}
)";

}  // namespace

struct ImageQuad::Gl {
    vtkSmartPointer<vtkTextureObject> texture;
    std::unique_ptr<vtkOpenGLQuadHelper> quad;
    vtkWeakPointer<vtkOpenGLRenderWindow> window;  // null once that window is gone
};

ImageQuad::ImageQuad() : gl_(std::make_unique<Gl>()) {}

ImageQuad::~ImageQuad() = default;

void ImageQuad::releaseGraphicsResources(vtkWindow* window) {
    if (gl_->texture != nullptr) {
        gl_->texture->ReleaseGraphicsResources(window);
    }
    if (gl_->quad != nullptr) {
        gl_->quad->ReleaseGraphicsResources(window);
    }
    gl_ = std::make_unique<Gl>();
}

void ImageQuad::draw(vtkRenderer* renderer, const unsigned char* rgba, int width, int height,
                     double spacing, bool mirrored, int viewportWidth, int viewportHeight) {
    auto* window = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
    if (window == nullptr) {
        throw std::runtime_error("the volume's image needs an OpenGL render window");
    }
    if (window != gl_->window) {
        // Another window: the texture and shader of the last one go (each releases itself with
        // the window it was made in, if that still lives: the last window may be gone).
        gl_ = std::make_unique<Gl>();
        gl_->window = window;
    }
    Gl& gl = *gl_;
    const bool exact = spacing == 1.0 && width == viewportWidth && height == viewportHeight;
    if (gl.texture == nullptr) {
        gl.texture = vtkSmartPointer<vtkTextureObject>::New();
        gl.texture->SetContext(window);
        gl.texture->SetWrapS(vtkTextureObject::ClampToEdge);
        gl.texture->SetWrapT(vtkTextureObject::ClampToEdge);
    }
    // Nearest where each pixel has its ray: the texel's value unchanged, no rounding of weights.
    const int filter = exact ? vtkTextureObject::Nearest : vtkTextureObject::Linear;
    gl.texture->SetMinificationFilter(filter);
    gl.texture->SetMagnificationFilter(filter);
    // (The texture's storage specified anew each frame, as VTK's own display helper does:
    // updating it in place takes a GL call the scene does not link against.)
    if (!gl.texture->Create2DFromRaw(static_cast<unsigned>(width), static_cast<unsigned>(height), 4,
                                     VTK_UNSIGNED_CHAR, const_cast<unsigned char*>(rgba))) {
        throw std::runtime_error("cannot make the volume's texture");
    }
    if (gl.quad == nullptr) {
        gl.quad = std::make_unique<vtkOpenGLQuadHelper>(window, nullptr, kFragmentShader, "");
    } else {
        window->GetShaderCache()->ReadyShaderProgram(gl.quad->Program);
    }
    if (gl.quad->Program == nullptr) {
        throw std::runtime_error("cannot compile the volume's texture shader");
    }

    // Pixel position X (0..viewport) is texel coordinate X / spacing; texture coordinates are
    // texel coordinates over the texture's size.
    const float scaleX = static_cast<float>(viewportWidth / (spacing * width));
    const float scaleY = static_cast<float>(viewportHeight / (spacing * height));
    const float offset[2] = {mirrored ? scaleX : 0.0f, 0.0f};
    const float scale[2] = {mirrored ? -scaleX : scaleX, scaleY};

    vtkOpenGLState* state = window->GetState();
    vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
    vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
    vtkOpenGLState::ScopedglEnableDisable cullFace(state, GL_CULL_FACE);
    vtkOpenGLState::ScopedglDepthMask depthMask(state);
    vtkOpenGLState::ScopedglBlendFuncSeparate blendFunction(state);
    // The rays end at the geometry already: the depth test must not cut the image again.
    state->vtkglDisable(GL_DEPTH_TEST);
    state->vtkglDisable(GL_CULL_FACE);  // whatever an actor before left on
    state->vtkglDepthMask(GL_FALSE);
    state->vtkglEnable(GL_BLEND);
    state->vtkglBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied over
    gl.texture->Activate();
    gl.quad->Program->SetUniformi("image", gl.texture->GetTextureUnit());
    gl.quad->Program->SetUniform2f("texelOffset", offset);
    gl.quad->Program->SetUniform2f("texelScale", scale);
    gl.quad->Render();
    gl.texture->Deactivate();
}

}  // namespace seisview::scene
