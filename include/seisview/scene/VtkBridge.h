#pragma once
// Conversions between VTK's objects and the render layer's: transfer functions, cameras, where a
// volume sits, image data over a volume's samples without a copy.

#include <array>
#include <optional>

#include <vector>

#include "seisview/render/Camera.h"
#include "seisview/render/Image.h"
#include "seisview/render/Reference.h"
#include "seisview/render/TransferFunction.h"
#include "seisview/volume/Volume.h"

class vtkCamera;
class vtkImageData;
class vtkMatrix4x4;
class vtkVolumeProperty;

namespace seisview::scene {

/// Image data over the volume's samples, no copy: dimensions (samples, crosslines, inlines),
/// origin 0, spacing 1, one float array "amplitude". The samples stay alive (mapped or held) as
/// long as the array does, whatever happens to `volume`. The caller owns the returned reference.
vtkImageData* newImageDataOver(const volume::Volume& volume);
/// The volume whose samples `data` points to (an array made by newImageDataOver), if any.
std::optional<volume::Volume> volumeOverArray(const float* data);

/// Sets the property to the transfer function: RGB colour and scalar opacity points (clamped),
/// the scalar opacity unit distance, linear interpolation, no shading.
void applyTransfer(const render::TransferFunction& transfer, vtkVolumeProperty* property);
/// The property's colour, scalar opacity and unit distance as a render::TransferFunction. Throws
/// std::invalid_argument for what the render layer cannot represent (a colour space other than RGB,
/// non-linear midpoints or sharpness, several components).
render::TransferFunction transferOf(vtkVolumeProperty* property);

/// The VTK camera as a render::Camera (same world), its window centre too (tiled rendering).
render::Camera cameraOf(vtkCamera* camera);

/// Ray lengths from a renderer's depth buffer (window depths 0..1, rows from the bottom, the
/// renderer's viewport): the distance along each pixel's ray (render::RayGenerator of the camera)
/// to the geometry drawn there, +infinity where the depth is 1 (nothing drawn).
render::DepthImage depthFromZBuffer(const std::vector<float>& zbuffer, int width, int height,
                                    vtkCamera* camera, double aspect);
/// The same into `depth`, in the memory it holds (a frame after another need not fault in new
/// pages).
void depthFromZBuffer(const std::vector<float>& zbuffer, int width, int height, vtkCamera* camera,
                      double aspect, render::DepthImage& depth);

/// A volume's frame: world = rotation * p + translation, p in the placement's coordinates
/// (axis-aligned, spacing along the volume's axes), and the camera in that frame. A prop matrix
/// that mirrors (one survey axis decreasing) is rendered in the world mirrored across X = 0:
/// `mirrored` says so, and the image (and any depth image) must then be flipped left to right,
/// since a mirrored camera sees the mirrored picture.
struct PlacedView {
    render::Placement placement;
    render::Camera camera;
    std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major
    std::array<double, 3> translation{};
    bool mirrored = false;
};

/// Splits the prop matrix (rotation times per-axis scale, plus translation) and places the image
/// data's origin and spacing. Throws std::invalid_argument when the matrix shears, flattens an
/// axis or is projective (the ray caster places volumes by a rotation and axis scales only).
PlacedView placedView(const vtkMatrix4x4* propMatrix, const double imageOrigin[3],
                      const double imageSpacing[3], const render::Camera& worldCamera);

/// The image flipped left to right (for a mirrored PlacedView).
void flipColumns(render::Image& image);
void flipColumns(render::DepthImage& depth);

}  // namespace seisview::scene
