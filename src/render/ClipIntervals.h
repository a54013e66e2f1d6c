#pragma once
// Where a ray runs through what a clip keeps: the volume, cut by the crop box (kept inside, or
// outside when inverted) and by any number of clipping planes. The ray caster and the reference
// both walk these intervals, so they clip alike. Internal to the render layer.

#include <algorithm>
#include <limits>
#include <optional>
#include <vector>

#include "seisview/render/Reference.h"

namespace seisview::render::detail {

struct RayInterval {
    double entry = 0.0;
    double exit = 0.0;
};

/// At most two: a box kept outside splits a ray into the part before it and the part after it.
struct KeptIntervals {
    int count = 0;
    RayInterval interval[2];
};

/// A ray in index coordinates, p(t) = o + t * d, with the inverse directions the slab tests (and
/// the ray caster's block stepping) use: infinite where d is zero.
struct IndexRay {
    double o[3];
    double d[3];
    double inverse[3];
};

inline IndexRay indexRay(const Ray& ray, const Placement& placement) {
    IndexRay r;
    for (int a = 0; a < 3; ++a) {
        const double perSpacing = 1.0 / placement.spacing[a];
        r.o[a] = (ray.origin[a] - placement.origin[a]) * perSpacing;
        r.d[a] = ray.direction[a] * perSpacing;
        r.inverse[a] = r.d[a] == 0.0 ? std::numeric_limits<double>::infinity() : 1.0 / r.d[a];
    }
    return r;
}

/// Narrows [entry, exit] to where the ray is inside `box` (lo <= hi on each axis, faces
/// included); false where the ray misses it or runs along an axis outside it.
inline bool narrowToBox(const IndexRay& r, const IndexBox& box, double& entry, double& exit) {
    for (int a = 0; a < 3; ++a) {
        if (r.d[a] == 0.0) {
            if (!(r.o[a] >= box.lo[a] && r.o[a] <= box.hi[a])) {
                return false;
            }
            continue;
        }
        const double t0 = (box.lo[a] - r.o[a]) * r.inverse[a];
        const double t1 = (box.hi[a] - r.o[a]) * r.inverse[a];
        entry = std::max(entry, std::min(t0, t1));
        exit = std::min(exit, std::max(t0, t1));
    }
    return true;
}

/// The ray parameters t in [tMin, tMax] whose points ray.origin + t * ray.direction (in the
/// placement's coordinates) lie
///  - inside `volume` (index coordinates, lo <= hi),
///  - where `crop` is given (index coordinates, each axis's bounds in either order): inside it,
///    or with `inverted` outside it,
///  - on the kept side of every plane: dot(plane.normal, p) >= plane.offset. A plane the ray
///    runs parallel to keeps all of it or none; a zero normal keeps everything when offset <= 0.
/// Returned as 0, 1 or 2 intervals, sorted front to back, each of positive length (entry < exit)
/// and with a gap of positive length between two: parts of zero length (a ray grazing an edge,
/// a box of zero thickness) are dropped, and a kept-outside box the ray only grazes does not
/// split it. Boundaries are closed, the inverted box's too (outside it is an open set): the
/// two differ only on its faces. `index` is the ray in index coordinates (indexRay).
inline KeptIntervals clipIntervals(const Ray& ray, const IndexRay& index, const IndexBox& volume,
                                   const std::optional<IndexBox>& crop, bool inverted,
                                   const std::vector<ClipPlane>& planes, double tMin, double tMax) {
    KeptIntervals kept;
    double entry = tMin;
    double exit = tMax;
    if (!narrowToBox(index, volume, entry, exit)) {
        return kept;
    }
    for (const ClipPlane& plane : planes) {
        // dot(n, o + t d) >= offset: a half-line of t, or all or nothing when n . d is zero.
        const double along = dot(plane.normal, ray.direction);
        const double at = dot(plane.normal, ray.origin);
        if (along > 0.0) {
            entry = std::max(entry, (plane.offset - at) / along);
        } else if (along < 0.0) {
            exit = std::min(exit, (plane.offset - at) / along);
        } else if (!(at >= plane.offset)) {
            return kept;
        }
    }
    if (!(exit > entry)) {
        return kept;
    }
    if (!crop) {
        kept.interval[kept.count++] = {entry, exit};
        return kept;
    }
    IndexBox box;
    for (int a = 0; a < 3; ++a) {
        box.lo[a] = std::min(crop->lo[a], crop->hi[a]);
        box.hi[a] = std::max(crop->lo[a], crop->hi[a]);
    }
    if (!inverted) {
        if (narrowToBox(index, box, entry, exit) && exit > entry) {
            kept.interval[kept.count++] = {entry, exit};
        }
        return kept;
    }
    double boxEntry = -std::numeric_limits<double>::infinity();
    double boxExit = std::numeric_limits<double>::infinity();
    if (!narrowToBox(index, box, boxEntry, boxExit) || !(boxExit > boxEntry)) {
        kept.interval[kept.count++] = {entry, exit};  // grazing a face removes nothing
        return kept;
    }
    if (std::min(exit, boxEntry) > entry) {
        kept.interval[kept.count++] = {entry, std::min(exit, boxEntry)};
    }
    if (exit > std::max(entry, boxExit)) {
        kept.interval[kept.count++] = {std::max(entry, boxExit), exit};
    }
    return kept;
}

/// The same for a ray in the placement's coordinates alone.
inline KeptIntervals clipIntervals(const Ray& ray, const Placement& placement,
                                   const IndexBox& volume, const std::optional<IndexBox>& crop,
                                   bool inverted, const std::vector<ClipPlane>& planes, double tMin,
                                   double tMax) {
    return clipIntervals(ray, indexRay(ray, placement), volume, crop, inverted, planes, tMin, tMax);
}

}  // namespace seisview::render::detail
