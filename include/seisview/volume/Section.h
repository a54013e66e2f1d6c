#pragma once
// Sections through a volume: a plane at any position and orientation, or a polyline of map nodes
// (a random line), resampled by trilinear interpolation so that a linear field is reproduced
// exactly. The one sampler behind the scene's slices, the 2-D view and `seis export`.
//
// Positions are index coordinates, fastest axis first (seismic: sample, crossline, inline;
// kriged: x, y, z). A metric gives the physical length of one index step along each axis, for
// distances along a section and for orienting planes; it need not be isotropic.

#include <array>
#include <cstdint>
#include <vector>

#include "seisview/volume/Volume.h"

namespace seisview::volume {

using IndexPoint = std::array<double, 3>;
/// Physical length of one index step along each axis (e.g. ms, m, m), all positive.
using IndexMetric = std::array<double, 3>;

/// A section as the points it samples: row r of column c lies at columns[c] + r * down.
/// Column after column is how its values are stored (a column's rows contiguous, as a trace's
/// samples are).
struct Section {
    std::vector<IndexPoint> columns;
    IndexPoint down{};
    std::int64_t rows = 0;
    /// Per column, the distance along the section from its first column (metric units).
    std::vector<double> distance;
    /// The physical length of a step between rows (metric units).
    double rowStep = 0.0;
    /// A random line's nodes: the column on each, in order (empty for a plane).
    std::vector<std::int64_t> nodeColumns;

    std::int64_t columnCount() const { return static_cast<std::int64_t>(columns.size()); }
    bool empty() const { return columns.empty() || rows <= 0; }
    /// The index point of a row of a column (fractional rows allowed).
    IndexPoint pointAt(std::int64_t column, double row) const;
};

/// The slice of constant index `index` along `fixedAxis`: columns along `acrossAxis`, rows along
/// `downAxis` (the remaining two axes, in either order), every point on a voxel, so sampling it
/// gives the voxels themselves. `downReversed` runs the rows from the last index to the first (a
/// map view with the axis pointing up on screen). Throws VolumeError for axes that are not a
/// permutation or an index outside the volume.
Section axisSection(const Dims& dims, const IndexMetric& metric, int fixedAxis, std::int64_t index,
                    int acrossAxis, int downAxis, bool downReversed = false);

/// Orthonormal in-plane directions (in metric space) of a plane with normal `normal`: `down` is
/// `downHint` projected onto the plane (or `fallbackDown` where `downHint` is about parallel to the
/// normal), `across` completes them, turned to point along `acrossHint` (or against nothing where
/// it is perpendicular). Throws VolumeError for a zero normal.
struct PlaneAxes {
    std::array<double, 3> across{};
    std::array<double, 3> down{};
};
PlaneAxes planeAxes(const std::array<double, 3>& normal, const std::array<double, 3>& downHint,
                    const std::array<double, 3>& fallbackDown,
                    const std::array<double, 3>& acrossHint);

/// The part of the plane through `point` (index space) spanned by the orthonormal directions
/// `axes` (metric space) that lies inside the volume, as a rectangle of samples covering all of
/// it: steps along each direction at most one index step on every axis, on a lattice through the
/// index origin's foot on the plane (so a plane along the index axes samples the voxels
/// themselves, and equals axisSection wherever its point lies in the voxel layer). Points of the
/// rectangle outside the volume sample as NaN. Empty where the plane misses the volume.
Section planeSection(const Dims& dims, const IndexMetric& metric, const IndexPoint& point,
                     const PlaneAxes& axes);

/// The most columns a random line may have (some 40 GB of samples for 1000 rows).
constexpr std::int64_t kMaxRandomLineColumns = 10'000'000;

/// A random line: vertical columns along `verticalAxis` (every index of it, first to last)
/// through the map nodes (index points; their vertical coordinate is ignored), starting and ending
/// on the nodes and passing through every one, columns no further apart than one index step along
/// each map axis (so a segment along a line axis takes every trace of it). Distances are measured
/// on the map with the metric. Repeated consecutive nodes count once in the columns (each still
/// names its column). Nodes may lie outside the volume: their points sample as NaN. Throws
/// VolumeError without nodes, for a node that is not finite, or for more columns than
/// kMaxRandomLineColumns.
Section randomLineSection(const Dims& dims, const IndexMetric& metric, int verticalAxis,
                          const std::vector<IndexPoint>& nodes);

/// The trilinear value at an index point: NaN outside the volume (beyond a tolerance of 1e-6
/// index steps) or where a neighbour with a non-zero weight is not finite. Coordinates within
/// 1e-9 of an integer are taken as that integer, so points on voxels give the voxels exactly.
float sampleAt(const Volume& volume, const IndexPoint& point);

/// Samples every point of a section, column after column (section.columnCount() * section.rows
/// values).
std::vector<float> sampleSection(const Volume& volume, const Section& section);

}  // namespace seisview::volume
