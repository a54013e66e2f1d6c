// A camera's window centre: a tile of a larger image, as VTK's tiled rendering sets it up.

#include <gtest/gtest.h>

#include <cmath>

#include "seisview/render/Camera.h"

namespace seisview::render {
namespace {

void expectSameRay(const Ray& a, const Ray& b) {
    EXPECT_NEAR(a.origin.x, b.origin.x, 1e-9);
    EXPECT_NEAR(a.origin.y, b.origin.y, 1e-9);
    EXPECT_NEAR(a.origin.z, b.origin.z, 1e-9);
    EXPECT_NEAR(a.direction.x, b.direction.x, 1e-12);
    EXPECT_NEAR(a.direction.y, b.direction.y, 1e-12);
    EXPECT_NEAR(a.direction.z, b.direction.z, 1e-12);
}

// The tile (x, y) of a 2 x 2 tiling of a 2w x 2h image, as vtkWindowToImageFilter makes it: the
// view angle (or parallel scale) halved, the window centre moved to the tile's centre.
Camera tileCamera(const Camera& whole, int x, int y) {
    Camera tile = whole;
    const double pi = 3.14159265358979323846;
    tile.viewAngleDeg =
        2.0 * std::atan(std::tan(whole.viewAngleDeg * pi / 360.0) / 2.0) * 360.0 / (2.0 * pi);
    tile.parallelScale = whole.parallelScale / 2.0;
    tile.windowCenterX = x == 0 ? -1.0 : 1.0;
    tile.windowCenterY = y == 0 ? -1.0 : 1.0;
    return tile;
}

// An oblique camera, perspective or parallel.
Camera obliqueCamera(bool parallel) {
    Camera camera;
    camera.position = {3.0, -40.0, 12.0};
    camera.focalPoint = {5.0, 2.0, -1.0};
    camera.viewUp = {0.0, 0.0, 1.0};
    camera.viewAngleDeg = 35.0;
    camera.parallel = parallel;
    camera.parallelScale = 7.5;
    return camera;
}

TEST(CameraWindowCenter, ATileCastsTheRaysOfItsPartOfTheWholeImage) {
    for (const bool parallel : {false, true}) {
        SCOPED_TRACE(parallel ? "parallel" : "perspective");
        const Camera whole = obliqueCamera(parallel);
        constexpr int kWidth = 12;  // of a tile
        constexpr int kHeight = 8;
        const RayGenerator wholeRays(whole, 2 * kWidth, 2 * kHeight);
        for (int ty = 0; ty < 2; ++ty) {
            for (int tx = 0; tx < 2; ++tx) {
                const RayGenerator tileRays(tileCamera(whole, tx, ty), kWidth, kHeight);
                for (int row : {0, 3, kHeight - 1}) {
                    for (int column : {0, 5, kWidth - 1}) {
                        SCOPED_TRACE(testing::Message() << "tile " << tx << "," << ty << " pixel "
                                                        << column << "," << row);
                        expectSameRay(tileRays.ray(column, row),
                                      wholeRays.ray(tx * kWidth + column, ty * kHeight + row));
                    }
                }
            }
        }
    }
}

TEST(CameraWindowCenter, ZeroIsTheUsualCentredView) {
    Camera camera;
    const RayGenerator rays(camera, 4, 4);
    const Ray centre = rays.ray(1.5, 1.5);  // between the middle four pixels
    EXPECT_NEAR(centre.direction.x, 0.0, 1e-12);
    EXPECT_NEAR(centre.direction.y, 0.0, 1e-12);
    EXPECT_NEAR(centre.direction.z, -1.0, 1e-12);
}

// What the ray caster's outline of the volume rests on: a point projected to (column, row) lies
// on the ray through (column, row); a point behind a perspective camera projects nowhere.
TEST(CameraProject, APointLiesOnTheRayThroughWhereItProjects) {
    for (const bool parallel : {false, true}) {
        SCOPED_TRACE(parallel ? "parallel" : "perspective");
        Camera camera = obliqueCamera(parallel);
        camera.windowCenterX = 0.3;
        camera.windowCenterY = -0.2;
        const RayGenerator rays(camera, 40, 30);
        for (const Vec3& point :
             {Vec3{5.0, 2.0, -1.0}, Vec3{-7.0, 10.0, 4.0}, Vec3{9.0, -3.0, 8.5}}) {
            double column = 0.0;
            double row = 0.0;
            ASSERT_TRUE(rays.project(point, column, row));
            const Ray ray = rays.ray(column, row);
            const Vec3 q = point - ray.origin;
            const double along = dot(q, ray.direction);
            const Vec3 off = q - ray.direction * along;
            EXPECT_LT(std::sqrt(dot(off, off)), 1e-9) << column << " " << row;
        }
        double column = 0.0;
        double row = 0.0;
        const Vec3 behind = camera.position * 2.0 - camera.focalPoint;
        EXPECT_EQ(rays.project(behind, column, row), parallel);
    }
}

}  // namespace
}  // namespace seisview::render
