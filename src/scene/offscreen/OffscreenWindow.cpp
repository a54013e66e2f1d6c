#include "seisview/scene/OffscreenWindow.h"

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkUnsignedCharArray.h>

#include <stdexcept>
#include <string>

#include "seisview/scene/OsmesaContext.h"

namespace seisview::scene {

struct OffscreenWindow::Impl {
    Impl(int width, int height) : gl(width, height) {}
    OsmesaContext gl;
    vtkNew<vtkGenericOpenGLRenderWindow> window;
};

OffscreenWindow::OffscreenWindow(int width, int height) {
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
        throw std::invalid_argument("offscreen window size " + std::to_string(width) + "x" +
                                    std::to_string(height) + " is not in 1..16384");
    }
    impl_ = std::make_unique<Impl>(width, height);
    vtkGenericOpenGLRenderWindow* w = impl_->window;
    w->SetSize(width, height);
    w->SetMultiSamples(0);  // deterministic images: no multisampling
    w->SetIsDirect(1);
    w->SetSupportsOpenGL(1);
    w->SetMapped(1);
    w->SetReadyForRendering(true);
    w->SetIsCurrent(true);
    if (!w->InitializeFromCurrentContext()) {
        throw std::runtime_error(
            "offscreen rendering: VTK's OpenGL initialisation failed on the OSMesa context");
    }
}

OffscreenWindow::~OffscreenWindow() {
    impl_->gl.makeCurrent();
    vtkRendererCollection* renderers = impl_->window->GetRenderers();
    renderers->InitTraversal();
    while (vtkRenderer* r = renderers->GetNextItem()) {
        r->ReleaseGraphicsResources(impl_->window);
    }
    impl_->window->Finalize();  // VTK's GL resources go while the context is still current
}

int OffscreenWindow::width() const {
    return impl_->gl.width();
}
int OffscreenWindow::height() const {
    return impl_->gl.height();
}

vtkRenderWindow* OffscreenWindow::window() const {
    return impl_->window;
}

void OffscreenWindow::addRenderer(vtkRenderer* renderer) {
    impl_->window->AddRenderer(renderer);
}

void OffscreenWindow::removeRenderer(vtkRenderer* renderer) {
    impl_->gl.makeCurrent();
    renderer->ReleaseGraphicsResources(impl_->window);
    impl_->window->RemoveRenderer(renderer);
}

void OffscreenWindow::render() {
    impl_->gl.makeCurrent();
    impl_->window->Render();
    OsmesaContext::finish();
}

render::Image OffscreenWindow::image() const {
    const int w = width();
    const int h = height();
    vtkNew<vtkUnsignedCharArray> pixels;
    impl_->window->GetRGBACharPixelData(0, 0, w - 1, h - 1, 0, pixels);
    if (pixels->GetNumberOfTuples() != static_cast<vtkIdType>(w) * h) {
        throw std::runtime_error("offscreen rendering: read back " +
                                 std::to_string(pixels->GetNumberOfTuples()) + " pixels, not " +
                                 std::to_string(static_cast<long long>(w) * h));
    }
    return render::fromOpaqueRgba8(pixels->GetPointer(0), w, h);
}

}  // namespace seisview::scene
