#pragma once
// VTK's own volume mappers, set up the one way seisview compares against them: in the scene (the
// window, `seis render --renderer vtk-fixed|vtk-gpu`) and in bench/render_bench alike. Fixed
// sample distances (no automatic adjustment, not locked to the spacing), one ray a pixel, no
// jittering, composite blending; the fixed-point mapper on as many threads as seisview's own
// ray caster is given.

#include <vtkSmartPointer.h>

#include "seisview/scene/Scene.h"

class vtkImageData;
class vtkVolumeMapper;

namespace seisview::scene {

/// The number of threads a renderer given `threads` uses: `threads`, or for 0 one per core, as
/// render::ThreadPool counts them (its workers and the calling thread).
unsigned rendererThreads(unsigned threads);

/// A new VtkFixed or VtkGpu mapper of `input` with `sampleDistance` (world units along a ray),
/// the fixed-point one on rendererThreads(threads) threads. Throws std::invalid_argument for
/// RendererKind::Improved, std::runtime_error where the OpenGL volume mapper is not available.
vtkSmartPointer<vtkVolumeMapper> makeVtkVolumeMapper(RendererKind kind, vtkImageData* input,
                                                     double sampleDistance, unsigned threads);

/// Sets the still and interactive sample distances of a mapper made by makeVtkVolumeMapper.
void setVtkSampleDistance(vtkVolumeMapper* mapper, double sampleDistance);

}  // namespace seisview::scene
