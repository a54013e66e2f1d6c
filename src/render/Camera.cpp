#include "seisview/render/Camera.h"

#include <cmath>

namespace seisview::render {

RayGenerator::RayGenerator(const Camera& camera, int width, int height)
    : camera_(camera), width_(width), height_(height) {
    forward_ = normalized(camera.focalPoint - camera.position);
    right_ = normalized(cross(forward_, camera.viewUp));
    up_ = cross(right_, forward_);
    const double aspect = static_cast<double>(width) / static_cast<double>(height);
    const double pi = 3.14159265358979323846;
    halfHeight_ =
        camera.parallel ? camera.parallelScale : std::tan(camera.viewAngleDeg * pi / 360.0);
    halfWidth_ = halfHeight_ * aspect;
}

Ray RayGenerator::ray(double column, double row) const {
    const double u = (2.0 * (column + 0.5) / width_ - 1.0 + camera_.windowCenterX) * halfWidth_;
    const double v = (2.0 * (row + 0.5) / height_ - 1.0 + camera_.windowCenterY) * halfHeight_;
    if (camera_.parallel) {
        return {camera_.position + right_ * u + up_ * v, forward_};
    }
    return {camera_.position, normalized(forward_ + right_ * u + up_ * v)};
}

}  // namespace seisview::render
