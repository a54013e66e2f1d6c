#pragma once
// A camera with VTK's conventions (position, focal point, view up, vertical view angle or
// parallel scale), and the ray through each pixel. Pixel rows count from the bottom, as in
// OpenGL and VTK images.

#include "seisview/render/Geometry3.h"

namespace seisview::render {

struct Camera {
    Vec3 position{0.0, 0.0, 1.0};
    Vec3 focalPoint{0.0, 0.0, 0.0};
    Vec3 viewUp{0.0, 1.0, 0.0};
    double viewAngleDeg = 30.0;  // vertical, perspective projection
    bool parallel = false;
    double parallelScale = 1.0;  // half the height of the view, parallel projection
    /// vtkCamera's window centre: the image is centred on this point of the view, in units of
    /// its half width and half height (VTK's tiled rendering draws each tile so).
    double windowCenterX = 0.0;
    double windowCenterY = 0.0;
};

struct Ray {
    Vec3 origin;
    Vec3 direction;  // unit length: ray parameters are world distances
};

/// Makes the ray through pixel centres of a width x height image.
class RayGenerator {
  public:
    RayGenerator(const Camera& camera, int width, int height);
    /// The ray through the centre of pixel (column, row), row 0 at the bottom. Sub-pixel
    /// positions are allowed (column + 0.5 is the pixel's right edge). Inline: ray casters
    /// call it for every ray.
    Ray ray(double column, double row) const {
        const double u = ((column + 0.5) * perColumn_ - 1.0 + camera_.windowCenterX) * halfWidth_;
        const double v = ((row + 0.5) * perRow_ - 1.0 + camera_.windowCenterY) * halfHeight_;
        if (camera_.parallel) {
            return {camera_.position + right_ * u + up_ * v, forward_};
        }
        return {camera_.position, normalized(forward_ + right_ * u + up_ * v)};
    }

    /// Where `point` appears: the (column, row) whose ray passes through it, as ray() takes them;
    /// false for a point not in front of a perspective camera.
    bool project(const Vec3& point, double& column, double& row) const {
        const Vec3 q = point - camera_.position;
        double u = dot(q, right_);
        double v = dot(q, up_);
        if (!camera_.parallel) {
            const double z = dot(q, forward_);
            if (!(z > 0.0)) {
                return false;
            }
            u /= z;
            v /= z;
        }
        column = (u / halfWidth_ + 1.0 - camera_.windowCenterX) / perColumn_ - 0.5;
        row = (v / halfHeight_ + 1.0 - camera_.windowCenterY) / perRow_ - 0.5;
        return true;
    }

  private:
    Camera camera_;
    Vec3 forward_;
    Vec3 right_;
    Vec3 up_;
    double halfWidth_;  // of the image plane at distance 1 (perspective) or in world units
    double halfHeight_;
    double perColumn_;  // 2 / width: the image plane's -1 .. 1 per pixel
    double perRow_;
};

}  // namespace seisview::render
