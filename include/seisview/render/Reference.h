#pragma once
// The ground truth: a ray caster in double precision with exact trilinear interpolation of the
// float volume, a tiny step, no early termination and no empty-space skipping. Every speed
// setting of the fast renderer is measured against it.

#include <cstdint>
#include <optional>
#include <vector>

#include "seisview/render/Camera.h"
#include "seisview/render/Image.h"
#include "seisview/render/TransferFunction.h"
#include "seisview/volume/Volume.h"

namespace seisview::render {

/// Where the volume sits: the point of voxel (i, j, k) is origin + (i sx, j sy, k sz), with i the
/// fastest axis (the sample axis of a work area).
struct Placement {
    Vec3 origin;
    Vec3 spacing{1.0, 1.0, 1.0};
};

/// A box in index coordinates: the voxel points lo .. hi along the sample, crossline and inline
/// axes (fractions allowed), as VTK's sub-volume cropping planes give it.
struct IndexBox {
    Vec3 lo;
    Vec3 hi;
};

/// A clipping plane: keeps the points p with dot(normal, p) >= offset, p in the renderer's world
/// (the placement's coordinates, origin + index * spacing). The normal need not be of unit length.
/// VTK's volume mappers keep the side of a clipping vtkPlane (origin o, normal n) that its normal
/// points to, dot(n, p - o) >= 0 (vtkFixedPointVolumeRayCastMapper's
/// ClipRayAgainstClippingPlanes; the GPU mapper discards dot(n, o - p) > 0): {n, dot(n, o)}, with
/// n and o taken into the placement's coordinates (ImprovedVolumeMapper does that).
struct ClipPlane {
    Vec3 normal;
    double offset = 0.0;
};

struct ReferenceOptions {
    double stepVoxels = 1.0 / 16.0;     // in units of the smallest spacing
    unsigned threads = 0;               // 0: one per core
    std::optional<IndexBox> crop;       // as RenderOptions::crop
    bool cropInverted = false;          // as RenderOptions::cropInverted
    std::vector<ClipPlane> clipPlanes;  // as RenderOptions::clipPlanes
};

/// What a render did, so that a benchmark shows where the time goes.
struct RenderReport {
    std::uint64_t rays = 0;
    std::uint64_t raysHit = 0;           // rays that crossed the volume
    std::uint64_t samples = 0;           // interpolated samples classified
    std::uint64_t nonFiniteSamples = 0;  // samples touching NaN or infinity: transparent
    std::uint64_t raysEndedEarly = 0;    // by the termination opacity
    std::uint64_t blocksLeapt = 0;       // leaps over a transparent block or an empty cube of them
    std::uint64_t runs = 0;              // stretches of visible blocks sampled in one go
    int blockSize = 0;                   // of the min-max grid the ray caster used (0: none)
    int level = 0;                       // of detail the ray caster rendered
    std::vector<double> threadSeconds;   // busy time of each worker
};

/// The volume's box (voxel points 0 .. n - 1), or the part of it inside `crop`.
IndexBox renderedBox(const volume::Dims& dims, const std::optional<IndexBox>& crop);

/// The ray parameters where a ray is inside `box`; false when it misses (or the box is empty).
/// `exit` may equal `entry` for a box of zero thickness.
bool intersectBox(const Ray& ray, const Placement& placement, const IndexBox& box, double& entry,
                  double& exit);

/// Renders width x height pixels. A depth image (same size) ends each ray at its distance.
Image renderReference(const volume::Volume& volume, const Placement& placement,
                      const Camera& camera, const TransferFunction& transfer, int width, int height,
                      const ReferenceOptions& options = {}, const DepthImage* depth = nullptr,
                      RenderReport* report = nullptr);

/// The exact trilinear value at index-space point p (clamped to the volume), NaN when a
/// neighbour is not finite.
double trilinear(const volume::Volume& volume, const Vec3& p);

}  // namespace seisview::render
