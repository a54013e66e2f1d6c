#include "seisview/scene/WindowCapture.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>

#include <stdexcept>
#include <string>

namespace seisview::scene {

render::Image captureWindow(vtkRenderWindow* window, int scale) {
    if (scale < 1) {
        throw std::invalid_argument("a window is captured at 1 or more times its size, not " +
                                    std::to_string(scale));
    }
    vtkNew<vtkWindowToImageFilter> capture;
    capture->SetInput(window);
    capture->SetScale(scale);
    capture->SetInputBufferTypeToRGBA();
    capture->ReadFrontBufferOff();  // what was just rendered, before any swap
    capture->ShouldRerenderOn();
    capture->Update();
    vtkImageData* picture = capture->GetOutput();
    int dimensions[3];
    picture->GetDimensions(dimensions);
    const auto* pixels = static_cast<const unsigned char*>(picture->GetScalarPointer());
    if (pixels == nullptr || dimensions[0] <= 0 || dimensions[1] <= 0 ||
        picture->GetNumberOfScalarComponents() != 4) {
        throw std::runtime_error("could not read the render window's picture back");
    }
    return render::fromOpaqueRgba8(pixels, dimensions[0], dimensions[1]);
}

}  // namespace seisview::scene
