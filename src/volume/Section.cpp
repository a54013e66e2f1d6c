#include "seisview/volume/Section.h"

#include <algorithm>
#include <cmath>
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
    const double tolerance = 1e-9 * std::max({metric[0], metric[1], metric[2]});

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
    // Start on a whole number of steps from the point, so that a plane through a voxel layer
    // samples its voxels.
    const double u0 = std::floor(lo[0] / stepAcross + 1e-9) * stepAcross;
    const double v0 = std::floor(lo[1] / stepDown + 1e-9) * stepDown;
    const auto columns =
        static_cast<std::int64_t>(std::floor((hi[0] - u0) / stepAcross + 1e-9)) + 1;
    section.rows = static_cast<std::int64_t>(std::floor((hi[1] - v0) / stepDown + 1e-9)) + 1;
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
    const auto n = sizes(dims);
    const auto vertical = static_cast<std::size_t>(verticalAxis);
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

float sampleAt(const Volume& volume, const IndexPoint& point) {
    const auto n = sizes(volume.dims());
    constexpr double kOutside = 1e-6;
    std::int64_t base[3];
    double weight[3];  // of the voxel above
    for (std::size_t a = 0; a < 3; ++a) {
        const double p = snapped(point[a]);
        const auto last = static_cast<double>(n[a] - 1);
        if (!(p >= -kOutside && p <= last + kOutside)) {
            return std::numeric_limits<float>::quiet_NaN();
        }
        const double clamped = std::clamp(p, 0.0, last);
        auto below = static_cast<std::int64_t>(std::floor(clamped));
        if (below >= n[a] - 1) {
            below = std::max<std::int64_t>(n[a] - 2, 0);
        }
        base[a] = below;
        weight[a] = n[a] == 1 ? 0.0 : clamped - static_cast<double>(below);
    }
    double sum = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
        double w = 1.0;
        std::int64_t at[3];
        for (std::size_t a = 0; a < 3; ++a) {
            const bool upper = ((corner >> a) & 1) != 0;
            w *= upper ? weight[a] : 1.0 - weight[a];
            at[a] = base[a] + (upper ? 1 : 0);
        }
        if (w == 0.0) {
            continue;  // a neighbour that does not count may be NaN, or past a one-voxel axis
        }
        const float v = volume.at(at[0], at[1], at[2]);
        if (!std::isfinite(v)) {
            return std::numeric_limits<float>::quiet_NaN();
        }
        sum += w * static_cast<double>(v);
    }
    return static_cast<float>(sum);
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
    for (int a = 0; a < 3; ++a) {
        const double d = section.down[static_cast<std::size_t>(a)];
        if (d == 1.0 || d == -1.0) {
            stepAxis = stepAxis == -1 ? a : 3;
        } else if (d != 0.0) {
            stepAxis = 3;
        }
    }
    const auto n = sizes(volume.dims());
    const float* data = volume.data();
    for (std::int64_t c = 0; c < section.columnCount(); ++c) {
        const IndexPoint& start = section.columns[static_cast<std::size_t>(c)];
        bool onVoxels = stepAxis >= 0 && stepAxis < 3;
        std::int64_t at[3] = {0, 0, 0};
        for (std::size_t a = 0; a < 3 && onVoxels; ++a) {
            at[a] = static_cast<std::int64_t>(start[a]);
            onVoxels = static_cast<double>(at[a]) == start[a] && at[a] >= 0 && at[a] < n[a];
        }
        if (onVoxels) {
            const auto axis = static_cast<std::size_t>(stepAxis);
            const auto step = static_cast<std::int64_t>(section.down[axis]);
            const std::int64_t end = at[axis] + step * (section.rows - 1);
            onVoxels = end >= 0 && end < n[axis];
        }
        if (!onVoxels) {
            for (std::int64_t r = 0; r < section.rows; ++r) {
                values.push_back(sampleAt(volume, section.pointAt(c, static_cast<double>(r))));
            }
            continue;
        }
        const std::uint64_t first = volume.index(at[0], at[1], at[2]);
        const std::int64_t strides[3] = {1, n[0], n[0] * n[1]};
        const std::int64_t stride =
            static_cast<std::int64_t>(section.down[static_cast<std::size_t>(stepAxis)]) *
            strides[stepAxis];
        for (std::int64_t r = 0; r < section.rows; ++r) {
            values.push_back(data[static_cast<std::int64_t>(first) + r * stride]);
        }
    }
    return values;
}

}  // namespace seisview::volume
