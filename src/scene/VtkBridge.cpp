#include "seisview/scene/VtkBridge.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>

namespace seisview::scene {

namespace {

// The volumes whose samples VTK arrays point to, so that the samples outlive the Volume handed
// to newImageDataOver: VTK calls releaseSamples with the pointer when the array lets it go.
std::mutex& registryMutex() {
    static std::mutex mutex;
    return mutex;
}
std::multimap<const float*, volume::Volume>& registry() {
    static std::multimap<const float*, volume::Volume> volumes;
    return volumes;
}

void releaseSamples(void* data) {
    const std::lock_guard<std::mutex> lock(registryMutex());
    auto& volumes = registry();
    const auto found = volumes.find(static_cast<const float*>(data));
    if (found != volumes.end()) {
        volumes.erase(found);
    }
}

}  // namespace

vtkImageData* newImageDataOver(const volume::Volume& volume) {
    const volume::Dims& d = volume.dims();
    if (volume.empty() || !d.valid()) {
        throw std::invalid_argument("image data over an empty volume");
    }
    constexpr std::int64_t kIntMax = 2147483647;
    if (d.samples > kIntMax || d.crosslines > kIntMax || d.inlines > kIntMax) {
        throw std::invalid_argument("the volume has more samples on an axis than VTK can index");
    }
    {
        const std::lock_guard<std::mutex> lock(registryMutex());
        registry().emplace(volume.data(), volume);
    }
    vtkFloatArray* scalars = vtkFloatArray::New();
    scalars->SetNumberOfComponents(1);
    scalars->SetName("amplitude");
    // The array never writes: the map is read-only, which VTK's const-less API cannot say.
    scalars->SetArray(const_cast<float*>(volume.data()), static_cast<vtkIdType>(d.count()), 0,
                      vtkFloatArray::VTK_DATA_ARRAY_USER_DEFINED);
    scalars->SetArrayFreeFunction(&releaseSamples);
    vtkImageData* image = vtkImageData::New();
    image->SetDimensions(static_cast<int>(d.samples), static_cast<int>(d.crosslines),
                         static_cast<int>(d.inlines));
    image->SetOrigin(0.0, 0.0, 0.0);
    image->SetSpacing(1.0, 1.0, 1.0);
    image->GetPointData()->SetScalars(scalars);
    scalars->Delete();
    return image;
}

std::optional<volume::Volume> volumeOverArray(const float* data) {
    const std::lock_guard<std::mutex> lock(registryMutex());
    const auto found = registry().find(data);
    if (found == registry().end()) {
        return std::nullopt;
    }
    return found->second;
}

void applyTransfer(const render::TransferFunction& transfer, vtkVolumeProperty* property) {
    vtkNew<vtkColorTransferFunction> color;
    color->SetColorSpaceToRGB();
    color->SetClamping(1);
    for (const auto& point : transfer.color.points()) {
        color->AddRGBPoint(point.x, point.color.r, point.color.g, point.color.b);
    }
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->SetClamping(1);
    for (const auto& point : transfer.opacity.points()) {
        opacity->AddPoint(point.x, point.opacity);
    }
    property->SetColor(color);
    property->SetScalarOpacity(opacity);
    property->SetScalarOpacityUnitDistance(transfer.unitDistance);
    property->SetInterpolationTypeToLinear();
    property->ShadeOff();
    property->IndependentComponentsOn();
}

render::TransferFunction transferOf(vtkVolumeProperty* property) {
    render::TransferFunction t;
    if (property->GetColorChannels(0) != 3) {
        throw std::invalid_argument("the volume property's colour is not an RGB transfer function");
    }
    vtkColorTransferFunction* color = property->GetRGBTransferFunction(0);
    if (color->GetColorSpace() != VTK_CTF_RGB) {
        throw std::invalid_argument("the colour transfer function is not in RGB space");
    }
    double node[6];
    for (int i = 0; i < color->GetSize(); ++i) {
        color->GetNodeValue(i, node);
        if (std::fabs(node[4] - 0.5) > 1e-9 || node[5] != 0.0) {
            throw std::invalid_argument("colour points with a midpoint or sharpness");
        }
        t.color.addPoint(node[0], node[1], node[2], node[3]);
    }
    vtkPiecewiseFunction* opacity = property->GetScalarOpacity(0);
    double point[4];
    for (int i = 0; i < opacity->GetSize(); ++i) {
        opacity->GetNodeValue(i, point);
        if (std::fabs(point[2] - 0.5) > 1e-9 || point[3] != 0.0) {
            throw std::invalid_argument("opacity points with a midpoint or sharpness");
        }
        t.opacity.addPoint(point[0], point[1]);
    }
    t.unitDistance = property->GetScalarOpacityUnitDistance(0);
    return t;
}

render::Camera cameraOf(vtkCamera* camera) {
    render::Camera c;
    const double* p = camera->GetPosition();
    const double* f = camera->GetFocalPoint();
    const double* u = camera->GetViewUp();
    c.position = {p[0], p[1], p[2]};
    c.focalPoint = {f[0], f[1], f[2]};
    c.viewUp = {u[0], u[1], u[2]};
    c.viewAngleDeg = camera->GetViewAngle();
    c.parallel = camera->GetParallelProjection() != 0;
    c.parallelScale = camera->GetParallelScale();
    const double* windowCenter = camera->GetWindowCenter();  // a tile of a larger picture
    c.windowCenterX = windowCenter[0];
    c.windowCenterY = windowCenter[1];
    return c;
}

render::DepthImage depthFromZBuffer(const std::vector<float>& zbuffer, int width, int height,
                                    vtkCamera* camera, double aspect) {
    render::DepthImage depth;
    depthFromZBuffer(zbuffer, width, height, camera, aspect, depth);
    return depth;
}

void depthFromZBuffer(const std::vector<float>& zbuffer, int width, int height, vtkCamera* camera,
                      double aspect, render::DepthImage& depth) {
    if (zbuffer.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
        throw std::invalid_argument("the depth buffer's size differs from the viewport's");
    }
    vtkNew<vtkMatrix4x4> toWorld;
    toWorld->DeepCopy(camera->GetCompositeProjectionTransformMatrix(aspect, -1.0, 1.0));
    toWorld->Invert();
    const render::RayGenerator rays(cameraOf(camera), width, height);
    depth.width = width;
    depth.height = height;
    depth.distance.assign(zbuffer.size(), std::numeric_limits<double>::infinity());
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * width + x;
            const float z = zbuffer[i];
            if (!(z < 1.0f)) {
                continue;  // the background: nothing in the way
            }
            // The pixel's centre at its depth, back through the projection into the world.
            const double ndc[4] = {2.0 * (x + 0.5) / width - 1.0, 2.0 * (y + 0.5) / height - 1.0,
                                   2.0 * z - 1.0, 1.0};
            double world[4];
            toWorld->MultiplyPoint(ndc, world);
            const render::Ray ray = rays.ray(x, y);
            const render::Vec3 p{world[0] / world[3], world[1] / world[3], world[2] / world[3]};
            depth.distance[i] = std::max(0.0, render::dot(p - ray.origin, ray.direction));
        }
    }
}

PlacedView placedView(const vtkMatrix4x4* propMatrix, const double imageOrigin[3],
                      const double imageSpacing[3], const render::Camera& worldCamera) {
    // A mirroring matrix is rendered in the world mirrored across X = 0 (row 0 negated).
    const double raw = vtkMatrix4x4::Determinant(*propMatrix->Element);
    const bool mirrored = raw < 0.0;
    const auto m = [&](int r, int c) {
        return (mirrored && r == 0 ? -1.0 : 1.0) * propMatrix->GetElement(r, c);
    };
    if (m(3, 0) != 0.0 || m(3, 1) != 0.0 || m(3, 2) != 0.0 || m(3, 3) != 1.0) {
        throw std::invalid_argument("the volume's matrix is projective");
    }
    PlacedView view;
    double scale[3];
    for (int c = 0; c < 3; ++c) {
        scale[c] = std::sqrt(m(0, c) * m(0, c) + m(1, c) * m(1, c) + m(2, c) * m(2, c));
        if (!(scale[c] > 0.0)) {
            throw std::invalid_argument("the volume's matrix flattens an axis");
        }
        for (int r = 0; r < 3; ++r) {
            view.rotation[static_cast<std::size_t>(r * 3 + c)] = m(r, c) / scale[c];
        }
    }
    const auto& R = view.rotation;
    for (int a = 0; a < 3; ++a) {
        for (int b = a + 1; b < 3; ++b) {
            const double d = R[a] * R[b] + R[3 + a] * R[3 + b] + R[6 + a] * R[6 + b];
            if (std::fabs(d) > 1e-9) {
                throw std::invalid_argument("the volume's matrix shears");
            }
        }
    }
    const double determinant = R[0] * (R[4] * R[8] - R[5] * R[7]) -
                               R[1] * (R[3] * R[8] - R[5] * R[6]) +
                               R[2] * (R[3] * R[7] - R[4] * R[6]);
    if (determinant < 0.0) {
        throw std::invalid_argument("the volume's matrix mirrors");  // not after the flip above
    }
    view.mirrored = mirrored;
    view.translation = {m(0, 3), m(1, 3), m(2, 3)};
    for (int c = 0; c < 3; ++c) {
        if (!(imageSpacing[c] > 0.0)) {
            throw std::invalid_argument("the image data's spacing is not positive");
        }
        view.placement.origin[c] = scale[c] * imageOrigin[c];
        view.placement.spacing[c] = scale[c] * imageSpacing[c];
    }
    // Into the frame: p = R^T (world - translation).
    const auto toFrame = [&](const render::Vec3& v, bool point) {
        const render::Vec3 w =
            point ? render::Vec3{v.x - view.translation[0], v.y - view.translation[1],
                                 v.z - view.translation[2]}
                  : v;
        return render::Vec3{R[0] * w.x + R[3] * w.y + R[6] * w.z,
                            R[1] * w.x + R[4] * w.y + R[7] * w.z,
                            R[2] * w.x + R[5] * w.y + R[8] * w.z};
    };
    const auto mirror = [&](render::Vec3 v) {
        if (mirrored) {
            v.x = -v.x;
        }
        return v;
    };
    view.camera = worldCamera;
    view.camera.position = toFrame(mirror(worldCamera.position), true);
    view.camera.focalPoint = toFrame(mirror(worldCamera.focalPoint), true);
    view.camera.viewUp = toFrame(mirror(worldCamera.viewUp), false);
    if (mirrored) {
        view.camera.windowCenterX = -worldCamera.windowCenterX;  // its picture is flipped back
    }
    return view;
}

void flipColumns(render::Image& image) {
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width / 2; ++x) {
            float* a = image.pixel(x, y);
            float* b = image.pixel(image.width - 1 - x, y);
            for (int c = 0; c < 4; ++c) {
                std::swap(a[c], b[c]);
            }
        }
    }
}

void flipColumns(render::DepthImage& depth) {
    for (int y = 0; y < depth.height; ++y) {
        auto row = depth.distance.begin() + static_cast<std::ptrdiff_t>(y) * depth.width;
        std::reverse(row, row + depth.width);
    }
}

}  // namespace seisview::scene
