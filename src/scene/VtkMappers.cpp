#include "seisview/scene/VtkMappers.h"

#include <stdexcept>
#include <thread>

#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>

namespace seisview::scene {

unsigned rendererThreads(unsigned threads) {
    if (threads > 0) {
        return threads;
    }
    const unsigned cores = std::thread::hardware_concurrency();
    return cores > 0 ? cores : 1;
}

vtkSmartPointer<vtkVolumeMapper> makeVtkVolumeMapper(RendererKind kind, vtkImageData* input,
                                                     double sampleDistance, unsigned threads) {
    if (kind == RendererKind::VtkFixed) {
        auto fixed = vtkSmartPointer<vtkFixedPointVolumeRayCastMapper>::New();
        fixed->SetInputData(input);
        fixed->SetBlendModeToComposite();
        fixed->SetAutoAdjustSampleDistances(0);
        fixed->SetLockSampleDistanceToInputSpacing(0);
        fixed->SetImageSampleDistance(1.0f);
        fixed->SetMinimumImageSampleDistance(1.0f);
        fixed->SetMaximumImageSampleDistance(1.0f);
        fixed->SetIntermixIntersectingGeometry(1);  // the slices cut the volume
        fixed->SetNumberOfThreads(static_cast<int>(rendererThreads(threads)));
        setVtkSampleDistance(fixed, sampleDistance);
        return fixed;
    }
    if (kind == RendererKind::VtkGpu) {
        // Through the object factory: vtkOpenGLGPUVolumeRayCastMapper where RenderingVolumeOpenGL2
        // is initialised, null otherwise.
        vtkSmartPointer<vtkGPUVolumeRayCastMapper> gpu;
        gpu.TakeReference(vtkGPUVolumeRayCastMapper::New());
        if (gpu == nullptr) {
            throw std::runtime_error(
                "vtkGPUVolumeRayCastMapper is not available (RenderingVolumeOpenGL2 not "
                "initialised)");
        }
        gpu->SetInputData(input);
        gpu->SetBlendModeToComposite();
        gpu->SetAutoAdjustSampleDistances(0);
        gpu->SetLockSampleDistanceToInputSpacing(0);
        gpu->SetUseJittering(0);
        gpu->SetImageSampleDistance(1.0f);
        gpu->SetMinimumImageSampleDistance(1.0f);
        gpu->SetMaximumImageSampleDistance(1.0f);
        setVtkSampleDistance(gpu, sampleDistance);
        return gpu;
    }
    throw std::invalid_argument("makeVtkVolumeMapper: not one of VTK's mappers");
}

void setVtkSampleDistance(vtkVolumeMapper* mapper, double sampleDistance) {
    const auto d = static_cast<float>(sampleDistance);
    if (auto* fixed = vtkFixedPointVolumeRayCastMapper::SafeDownCast(mapper)) {
        fixed->SetSampleDistance(d);
        fixed->SetInteractiveSampleDistance(d);
    } else if (auto* gpu = vtkGPUVolumeRayCastMapper::SafeDownCast(mapper)) {
        gpu->SetSampleDistance(d);
    }
}

}  // namespace seisview::scene
