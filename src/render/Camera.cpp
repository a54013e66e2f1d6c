#include "seisview/render/Camera.h"

#include <cmath>

namespace seisview::render {

RayGenerator::RayGenerator(const Camera& camera, int width, int height) : camera_(camera) {
    forward_ = normalized(camera.focalPoint - camera.position);
    right_ = normalized(cross(forward_, camera.viewUp));
    up_ = cross(right_, forward_);
    const double aspect = static_cast<double>(width) / static_cast<double>(height);
    const double pi = 3.14159265358979323846;
    halfHeight_ =
        camera.parallel ? camera.parallelScale : std::tan(camera.viewAngleDeg * pi / 360.0);
    halfWidth_ = halfHeight_ * aspect;
    perColumn_ = 2.0 / width;
    perRow_ = 2.0 / height;
}

}  // namespace seisview::render
