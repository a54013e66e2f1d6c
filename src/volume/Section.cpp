#include "seisview/volume/Section.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

namespace seisview::volume {

namespace {

using Vec = std::array<double, 3>;

double dot(const Vec& a, const Vec& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec cross(const Vec& a, const Vec& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec scaled(const Vec& a, double s) {
    return {a[0] * s, a[1] * s, a[2] * s};
}
Vec minus(const Vec& a, const Vec& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double length(const Vec& a) {
    return std::sqrt(dot(a, a));
}

std::array<std::int64_t, 3> sizes(const Dims& dims) {
    return {dims.samples, dims.crosslines, dims.inlines};
}

void checkMetric(const IndexMetric& metric) {
    for (double m : metric) {
        if (!(m > 0.0) || !std::isfinite(m)) {
            throw VolumeError("a section's metric must be positive and finite on every axis");
        }
    }
}

// Snaps a coordinate within 1e-9 of an integer onto it, so that points meant to be on voxels
// (reached through sums of steps) sample the voxels exactly.
double snapped(double x) {
    const double r = std::nearbyint(x);
    return std::abs(x - r) < 1e-9 ? r : x;
}

// The step along a unit direction (metric space) that moves no index by more than one.
double unitIndexStep(const Vec& direction, const IndexMetric& metric) {
    double largest = 0.0;
    for (int a = 0; a < 3; ++a) {
        largest = std::max(largest, std::abs(direction[static_cast<std::size_t>(a)]) /
                                        metric[static_cast<std::size_t>(a)]);
    }
    return 1.0 / largest;
}

}  // namespace

IndexPoint Section::pointAt(std::int64_t column, double row) const {
    const IndexPoint& start = columns.at(static_cast<std::size_t>(column));
    return {start[0] + row * down[0], start[1] + row * down[1], start[2] + row * down[2]};
}

Section axisSection(const Dims& dims, const IndexMetric& metric, int fixedAxis, std::int64_t index,
                    int acrossAxis, int downAxis, bool downReversed) {
    checkMetric(metric);
    const bool permutation = fixedAxis >= 0 && fixedAxis < 3 && acrossAxis >= 0 && acrossAxis < 3 &&
                             downAxis >= 0 && downAxis < 3 && fixedAxis != acrossAxis &&
                             fixedAxis != downAxis && acrossAxis != downAxis;
    if (!permutation) {
        throw VolumeError("an axis section needs three different axes");
    }
    const auto n = sizes(dims);
    const auto fixed = static_cast<std::size_t>(fixedAxis);
    const auto across = static_cast<std::size_t>(acrossAxis);
    const auto vertical = static_cast<std::size_t>(downAxis);
    if (index < 0 || index >= n[fixed]) {
        throw VolumeError("slice index " + std::to_string(index) + " outside 0.." +
                          std::to_string(n[fixed] - 1));
    }
    Section section;
    section.rows = n[vertical];
    section.down[vertical] = downReversed ? -1.0 : 1.0;
    section.rowStep = metric[vertical];
    section.columns.reserve(static_cast<std::size_t>(n[across]));
    section.distance.reserve(static_cast<std::size_t>(n[across]));
    for (std::int64_t c = 0; c < n[across]; ++c) {
        IndexPoint start{};
        start[fixed] = static_cast<double>(index);
        start[across] = static_cast<double>(c);
        start[vertical] = downReversed ? static_cast<double>(n[vertical] - 1) : 0.0;
        section.columns.push_back(start);
        section.distance.push_back(static_cast<double>(c) * metric[across]);
    }
    return section;
}

PlaneAxes planeAxes(const std::array<double, 3>& normal, const std::array<double, 3>& downHint,
                    const std::array<double, 3>& fallbackDown,
                    const std::array<double, 3>& acrossHint) {
    const double normalLength = length(normal);
    if (!(normalLength > 0.0) || !std::isfinite(normalLength)) {
        throw VolumeError("a section plane needs a non-zero normal");
    }
    const Vec n = scaled(normal, 1.0 / normalLength);
    const auto projected = [&](const Vec& v) { return minus(v, scaled(n, dot(v, n))); };
    Vec down = projected(downHint);
    // Within about 1 degree of the normal, the hint says nothing about the plane.
    if (length(down) < 0.02 * std::max(length(downHint), 1e-300)) {
        down = projected(fallbackDown);
    }
    if (!(length(down) > 0.0)) {
        throw VolumeError("a section plane's down direction lies along its normal");
    }
    down = scaled(down, 1.0 / length(down));
    Vec across = cross(down, n);
    if (dot(across, acrossHint) < 0.0) {
        across = scaled(across, -1.0);
    }
    return {across, down};
}

Section planeSection(const Dims& dims, const IndexMetric& metric, const IndexPoint& point,
                     const PlaneAxes& axes) {
    checkMetric(metric);
    const auto n = sizes(dims);
    // Work in metric space, where the axes are orthonormal.
    const Vec origin{point[0] * metric[0], point[1] * metric[1], point[2] * metric[2]};
    const Vec normal = cross(axes.across, axes.down);
    // As far past a face as sampleAt still samples: 1e-6 index steps.
    const double tolerance = 1e-6 * std::min({metric[0], metric[1], metric[2]});

    // The polygon where the plane cuts the box of voxel points: the crossings of its 12 edges
    // (and corners on the plane), projected onto the plane's axes.
    double lo[2] = {std::numeric_limits<double>::infinity(),
                    std::numeric_limits<double>::infinity()};
    double hi[2] = {-lo[0], -lo[1]};
    bool hit = false;
    const auto include = [&](const Vec& p) {
        const Vec d = minus(p, origin);
        const double u = dot(d, axes.across);
        const double v = dot(d, axes.down);
        lo[0] = std::min(lo[0], u);
        hi[0] = std::max(hi[0], u);
        lo[1] = std::min(lo[1], v);
        hi[1] = std::max(hi[1], v);
        hit = true;
    };
    const auto corner = [&](int bits) {
        Vec c{};
        for (std::size_t a = 0; a < 3; ++a) {
            c[a] = ((bits >> a) & 1) ? static_cast<double>(n[a] - 1) * metric[a] : 0.0;
        }
        return c;
    };
    for (int bits = 0; bits < 8; ++bits) {
        const Vec c = corner(bits);
        const double side = dot(minus(c, origin), normal);
        if (std::abs(side) <= tolerance) {
            include(c);
        }
        for (int a = 0; a < 3; ++a) {
            if ((bits >> a) & 1) {
                continue;  // each edge once, from its low corner
            }
            const Vec e = corner(bits | (1 << a));
            const double sideE = dot(minus(e, origin), normal);
            if ((side < -tolerance && sideE > tolerance) ||
                (side > tolerance && sideE < -tolerance)) {
                const double t = side / (side - sideE);
                include(
                    {c[0] + t * (e[0] - c[0]), c[1] + t * (e[1] - c[1]), c[2] + t * (e[2] - c[2])});
            }
        }
    }
    Section section;
    if (!hit) {
        return section;
    }
    const double stepAcross = unitIndexStep(axes.across, metric);
    const double stepDown = unitIndexStep(axes.down, metric);
    // Steps from the index origin's place on the plane, so that a plane through a voxel layer
    // samples its voxels wherever its point lies in it; far enough to cover the whole cut.
    const double originU = -dot(origin, axes.across);
    const double originV = -dot(origin, axes.down);
    const double u0 = originU + std::floor((lo[0] - originU) / stepAcross + 1e-9) * stepAcross;
    const double v0 = originV + std::floor((lo[1] - originV) / stepDown + 1e-9) * stepDown;
    const auto columns = static_cast<std::int64_t>(std::ceil((hi[0] - u0) / stepAcross - 1e-9)) + 1;
    section.rows = static_cast<std::int64_t>(std::ceil((hi[1] - v0) / stepDown - 1e-9)) + 1;
    section.rowStep = stepDown;
    for (std::size_t a = 0; a < 3; ++a) {
        section.down[a] = snapped(axes.down[a] * stepDown / metric[a]);
    }
    section.columns.reserve(static_cast<std::size_t>(columns));
    section.distance.reserve(static_cast<std::size_t>(columns));
    for (std::int64_t c = 0; c < columns; ++c) {
        const double u = u0 + static_cast<double>(c) * stepAcross;
        IndexPoint start{};
        for (std::size_t a = 0; a < 3; ++a) {
            start[a] = snapped((origin[a] + u * axes.across[a] + v0 * axes.down[a]) / metric[a]);
        }
        section.columns.push_back(start);
        section.distance.push_back(static_cast<double>(c) * stepAcross);
    }
    return section;
}

Section randomLineSection(const Dims& dims, const IndexMetric& metric, int verticalAxis,
                          const std::vector<IndexPoint>& nodes) {
    checkMetric(metric);
    if (verticalAxis < 0 || verticalAxis > 2) {
        throw VolumeError("a random line's vertical axis must be 0, 1 or 2");
    }
    if (nodes.empty()) {
        throw VolumeError("a random line needs at least one node");
    }
    const auto vertical = static_cast<std::size_t>(verticalAxis);
    // Columns no further apart than an index step: refuse lines that would take more than
    // kMaxRandomLineColumns of them (a node far off the survey) before making any.
    double totalSteps = 1.0;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        for (std::size_t a = 0; a < 3; ++a) {
            if (a != vertical && !std::isfinite(nodes[k][a])) {
                throw VolumeError("a random line's nodes must be finite positions");
            }
        }
        if (k > 0) {
            double largest = 0.0;
            for (std::size_t a = 0; a < 3; ++a) {
                if (a != vertical) {
                    largest = std::max(largest, std::abs(nodes[k][a] - nodes[k - 1][a]));
                }
            }
            totalSteps += std::ceil(largest);
        }
    }
    if (totalSteps > static_cast<double>(kMaxRandomLineColumns)) {
        throw VolumeError("a random line of more than " + std::to_string(kMaxRandomLineColumns) +
                          " traces: its nodes lie too far apart");
    }
    const auto n = sizes(dims);
    Section section;
    section.rows = n[vertical];
    section.down[vertical] = 1.0;
    section.rowStep = metric[vertical];
    const auto place = [&](IndexPoint p, double distance) {
        p[vertical] = 0.0;
        for (double& x : p) {
            x = snapped(x);
        }
        section.columns.push_back(p);
        section.distance.push_back(distance);
    };
    place(nodes.front(), 0.0);
    section.nodeColumns.push_back(0);
    double travelled = 0.0;
    for (std::size_t k = 1; k < nodes.size(); ++k) {
        const IndexPoint& from = nodes[k - 1];
        const IndexPoint& to = nodes[k];
        double largestStep = 0.0;
        double mapLength = 0.0;
        for (std::size_t a = 0; a < 3; ++a) {
            if (a == vertical) {
                continue;
            }
            const double d = to[a] - from[a];
            largestStep = std::max(largestStep, std::abs(d));
            mapLength += d * metric[a] * d * metric[a];
        }
        mapLength = std::sqrt(mapLength);
        // No further apart than one index step on either map axis.
        const auto steps = static_cast<std::int64_t>(std::ceil(largestStep - 1e-9));
        for (std::int64_t s = 1; s <= steps; ++s) {
            const double t = static_cast<double>(s) / static_cast<double>(steps);
            IndexPoint p{};
            for (std::size_t a = 0; a < 3; ++a) {
                p[a] = s == steps ? to[a] : from[a] + t * (to[a] - from[a]);
            }
            place(p, travelled + t * mapLength);
        }
        travelled += mapLength;
        section.nodeColumns.push_back(section.columnCount() - 1);
    }
    return section;
}

namespace {

// The volume as the sampler reads it: sizes, strides of the fastest-first index, samples.
struct Grid {
    const float* data = nullptr;
    std::int64_t n[3] = {0, 0, 0};
    std::int64_t stride[3] = {0, 0, 0};
    double last[3] = {0.0, 0.0, 0.0};
};

Grid gridOf(const Volume& volume) {
    const auto n = sizes(volume.dims());
    Grid g;
    g.data = volume.data();
    for (std::size_t a = 0; a < 3; ++a) {
        g.n[a] = n[a];
        g.last[a] = static_cast<double>(n[a] - 1);
    }
    g.stride[0] = 1;
    g.stride[1] = n[0];
    g.stride[2] = n[0] * n[1];
    return g;
}

constexpr double kOutside = 1e-6;

// Where a coordinate falls on axis `a`: the offset of the voxel below it and the weight of the
// voxel above. False outside the volume (beyond kOutside). Coordinates within 1e-9 of an integer
// are taken as that integer.
inline bool placeOnAxis(const Grid& g, std::size_t a, double coordinate, std::int64_t& offset,
                        double& weight) {
    const double p = snapped(coordinate);
    if (!(p >= -kOutside && p <= g.last[a] + kOutside)) {
        return false;
    }
    const double clamped = std::clamp(p, 0.0, g.last[a]);
    // clamped >= 0: truncation is floor.
    auto below = static_cast<std::int64_t>(clamped);
    if (below >= g.n[a] - 1) {
        below = std::max<std::int64_t>(g.n[a] - 2, 0);
    }
    offset = below * g.stride[a];
    weight = g.n[a] == 1 ? 0.0 : clamped - static_cast<double>(below);
    return true;
}

// The trilinear sum over the eight voxels around `base` (the offset of the lowest), given the
// weight of the upper voxel on each axis: NaN where a voxel with a non-zero weight is not finite.
// A corner's weight is the product of its axes' weights, first axis first, and the corners are
// summed in order (first axis fastest) from +0, skipping those of weight zero. Where all eight
// voxels are finite, adding a corner of weight zero adds a zero, which changes nothing (the sum
// is never -0), so the sum is taken without asking.
inline float blend(const Grid& g, std::int64_t base, const double weight[3]) {
    const double f0[2] = {1.0 - weight[0], weight[0]};
    const double f1[2] = {1.0 - weight[1], weight[1]};
    const double f2[2] = {1.0 - weight[2], weight[2]};
    const double f01[4] = {f0[0] * f1[0], f0[1] * f1[0], f0[0] * f1[1], f0[1] * f1[1]};
    // An axis of one voxel has weight 0 above: its upper corners are read at the lower one (never
    // past the volume) and count for nothing.
    const std::int64_t s0 = g.n[0] > 1 ? g.stride[0] : 0;
    const std::int64_t s1 = g.n[1] > 1 ? g.stride[1] : 0;
    const std::int64_t s2 = g.n[2] > 1 ? g.stride[2] : 0;
    const float* at = g.data + base;
    const float v[8] = {at[0],  at[s0],      at[s1],      at[s0 + s1],
                        at[s2], at[s0 + s2], at[s1 + s2], at[s0 + s1 + s2]};
    // Any voxel with an exponent of all ones (infinite or NaN) sets the top bit.
    std::uint32_t bits[8];
    std::memcpy(bits, v, sizeof bits);
    std::uint32_t special = 0;
    for (std::uint32_t b : bits) {
        special |= (b & 0x7f800000u) + 0x00800000u;
    }
    double sum = 0.0;
    if ((special & 0x80000000u) == 0) {
        for (int corner = 0; corner < 8; ++corner) {
            sum += f01[corner & 3] * f2[corner >> 2] * static_cast<double>(v[corner]);
        }
        return static_cast<float>(sum);
    }
    for (int corner = 0; corner < 8; ++corner) {
        const double w = f01[corner & 3] * f2[corner >> 2];
        if (w == 0.0) {
            continue;  // a neighbour that does not count may be NaN
        }
        if (!std::isfinite(v[corner])) {
            return std::numeric_limits<float>::quiet_NaN();
        }
        sum += w * static_cast<double>(v[corner]);
    }
    return static_cast<float>(sum);
}

inline float trilinear(const Grid& g, const IndexPoint& point) {
    std::int64_t base = 0;
    double weight[3];
    for (std::size_t a = 0; a < 3; ++a) {
        std::int64_t offset = 0;
        if (!placeOnAxis(g, a, point[a], offset, weight[a])) {
            return std::numeric_limits<float>::quiet_NaN();
        }
        base += offset;
    }
    return blend(g, base, weight);
}

// A section that lies in one crossline or time slice (every point's index on that axis the same
// integer: the window's axis slices), sampled from that slice alone where the volume has a slice
// copy: it reads the slice's own bytes, not a page per trace. The slice's axis gets stride 0, so
// the sampler reads every voxel on it from the slice, and since each point's weight along it is
// 0 (or 1 at the last index, whose lower voxel then weighs 0) the values are the same bits.
Grid sliceGridOf(const Volume& volume, const Section& section, std::vector<float>& plane) {
    Grid g = gridOf(volume);
    if (!volume.hasSliceCopy()) {
        return g;
    }
    for (std::size_t a = 0; a < 2; ++a) {  // the time and the crossline axes
        if (section.down[a] != 0.0) {
            continue;
        }
        const double at = snapped(section.columns.front()[a]);
        const bool onOne = at >= 0.0 && at <= g.last[a] && at == std::floor(at) &&
                           std::all_of(section.columns.begin(), section.columns.end(),
                                       [&](const IndexPoint& p) { return snapped(p[a]) == at; });
        if (!onOne) {
            continue;
        }
        const auto index = static_cast<std::int64_t>(at);
        plane = a == 0 ? volume.timeSlice(index) : volume.crosslineSlice(index);
        g.data = plane.data();
        g.stride[a] = 0;
        if (a == 0) {  // a time slice: inlines x crosslines, crosslines fastest
            g.stride[1] = 1;
            g.stride[2] = g.n[1];
        } else {  // a crossline: inlines x samples, samples fastest
            g.stride[2] = g.n[0];
        }
        return g;
    }
    return g;
}

}  // namespace

float sampleAt(const Volume& volume, const IndexPoint& point) {
    return trilinear(gridOf(volume), point);
}

std::vector<float> sampleSection(const Volume& volume, const Section& section) {
    std::vector<float> values;
    if (section.empty()) {
        return values;
    }
    values.reserve(static_cast<std::size_t>(section.columnCount()) *
                   static_cast<std::size_t>(section.rows));
    // Rows one index step apart along one axis: a column that starts on a voxel and stays inside
    // is the voxels themselves (axis slices, random lines through traces), read directly.
    int stepAxis = -1;
    // The one axis the rows move along, if they move along one only (random lines, vertical
    // planes): on the others every row's coordinate is the column's.
    int movingAxis = -1;
    for (int a = 0; a < 3; ++a) {
        const double d = section.down[static_cast<std::size_t>(a)];
        if (d == 1.0 || d == -1.0) {
            stepAxis = stepAxis == -1 ? a : 3;
        } else if (d != 0.0) {
            stepAxis = 3;
        }
        if (d != 0.0) {
            movingAxis = movingAxis == -1 ? a : 3;
        }
    }
    std::vector<float> plane;  // the slice a section in one slice is sampled from
    const Grid g = sliceGridOf(volume, section, plane);
    const auto& n = g.n;
    const float* data = g.data;
    const IndexPoint& down = section.down;
    const auto rows = static_cast<std::size_t>(section.rows);
    std::vector<float> column(rows);  // a column sampled, then appended
    for (std::int64_t c = 0; c < section.columnCount(); ++c) {
        const IndexPoint& start = section.columns[static_cast<std::size_t>(c)];
        bool onVoxels = stepAxis >= 0 && stepAxis < 3;
        std::int64_t at[3] = {0, 0, 0};
        for (std::size_t a = 0; a < 3 && onVoxels; ++a) {
            // In range first (false for NaN): only then is the conversion defined.
            onVoxels = start[a] >= 0.0 && start[a] < static_cast<double>(n[a]);
            if (onVoxels) {
                at[a] = static_cast<std::int64_t>(start[a]);
                onVoxels = static_cast<double>(at[a]) == start[a];
            }
        }
        if (onVoxels) {
            const auto axis = static_cast<std::size_t>(stepAxis);
            const auto step = static_cast<std::int64_t>(down[axis]);
            const std::int64_t end = at[axis] + step * (section.rows - 1);
            onVoxels = end >= 0 && end < n[axis];
        }
        if (onVoxels) {
            const std::int64_t first =
                at[0] * g.stride[0] + at[1] * g.stride[1] + at[2] * g.stride[2];
            const std::int64_t stride =
                static_cast<std::int64_t>(down[static_cast<std::size_t>(stepAxis)]) *
                g.stride[stepAxis];
            if (stride == 1) {
                values.insert(values.end(), data + first, data + first + section.rows);
            } else {
                for (std::int64_t r = 0; r < section.rows; ++r) {
                    column[static_cast<std::size_t>(r)] = data[first + r * stride];
                }
                values.insert(values.end(), column.begin(), column.end());
            }
            // Infinities are NaN, as sampleAt gives them.
            for (auto v = values.end() - section.rows; v != values.end(); ++v) {
                if (std::isinf(*v)) {
                    *v = std::numeric_limits<float>::quiet_NaN();
                }
            }
            continue;
        }
        // Each point as sampleAt samples it, at the coordinates pointAt gives (start + row *
        // down on each axis).
        if (movingAxis >= 0 && movingAxis < 3) {
            // On the fixed axes row * down is a zero (of down's sign) for every row: place them
            // once for the column.
            const auto moving = static_cast<std::size_t>(movingAxis);
            std::int64_t base = 0;
            double weight[3] = {0.0, 0.0, 0.0};
            bool inside = true;
            for (std::size_t a = 0; a < 3 && inside; ++a) {
                if (a != moving) {
                    std::int64_t offset = 0;
                    inside = placeOnAxis(g, a, start[a] + 0.0 * down[a], offset, weight[a]);
                    base += offset;
                }
            }
            if (!inside) {
                values.insert(values.end(), rows, std::numeric_limits<float>::quiet_NaN());
                continue;
            }
            for (std::int64_t r = 0; r < section.rows; ++r) {
                const double row = static_cast<double>(r);
                std::int64_t offset = 0;
                column[static_cast<std::size_t>(r)] =
                    placeOnAxis(g, moving, start[moving] + row * down[moving], offset,
                                weight[moving])
                        ? blend(g, base + offset, weight)
                        : std::numeric_limits<float>::quiet_NaN();
            }
            values.insert(values.end(), column.begin(), column.end());
            continue;
        }
        for (std::int64_t r = 0; r < section.rows; ++r) {
            const double row = static_cast<double>(r);
            column[static_cast<std::size_t>(r)] = trilinear(
                g, {start[0] + row * down[0], start[1] + row * down[1], start[2] + row * down[2]});
        }
        values.insert(values.end(), column.begin(), column.end());
    }
    return values;
}

}  // namespace seisview::volume
