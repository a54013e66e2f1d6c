#include "seisview/scene/SurveyFrame.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace seisview::scene {

const char* sliceAxisName(SliceAxis axis) {
    switch (axis) {
        case SliceAxis::InLine:
            return "inline";
        case SliceAxis::CrossLine:
            return "crossline";
        case SliceAxis::TimeSlice:
            return "time";
    }
    return "?";
}

namespace {

double sign(double step) {
    return step > 0.0 ? 1.0 : -1.0;
}

}  // namespace

SurveyFrame SurveyFrame::fromManifest(const workarea::Manifest& manifest, double verticalScale) {
    if (manifest.kind == workarea::WorkAreaKind::Kriged) {
        for (const workarea::GridAxis& axis : manifest.grid) {
            if (!(std::isfinite(axis.step) && axis.step != 0.0 && std::isfinite(axis.first)) ||
                axis.count < 1) {
                throw std::invalid_argument("the kriged grid's axis " + axis.name +
                                            " has no step, no nodes or no place");
            }
        }
        if (!(verticalScale > 0.0)) {
            throw std::invalid_argument("the vertical scale must be positive");
        }
        SurveyFrame f;
        f.kriged = true;
        f.grid = manifest.grid;
        f.verticalScale = verticalScale;
        return f;
    }
    if (manifest.inlines.step == 0 || manifest.crosslines.step == 0 ||
        !(manifest.samples.intervalUs > 0.0)) {
        throw std::invalid_argument("the work area's line steps or sample interval are zero");
    }
    if (!(verticalScale > 0.0)) {
        throw std::invalid_argument("the vertical scale must be positive");
    }
    SurveyFrame f;
    f.inlines = manifest.inlines;
    f.crosslines = manifest.crosslines;
    f.samples = manifest.samples;
    f.verticalScale = verticalScale;
    if (const auto map = workarea::SurveyMap::of(manifest)) {
        f.bins = map->binGrid();
        if (f.bins) {
            f.mapOrigin = f.bins->origin;
        }
    }
    return f;
}

double SurveyFrame::automaticVerticalScale(const workarea::Manifest& m) {
    if (m.kind == workarea::WorkAreaKind::Kriged) {
        // A grid tens of km wide and a few km deep would be a sheet at its true scale.
        const auto extent = [&](int a) {
            return std::fabs(m.grid[a].step) * static_cast<double>(m.grid[a].count - 1);
        };
        const double horizontal = std::max(extent(0), extent(1));
        const double vertical = extent(2);
        return vertical > 0.0 && horizontal > 0.0 && std::isfinite(horizontal / vertical)
                   ? horizontal / vertical
                   : 1.0;
    }
    std::optional<workarea::BinGrid> bins;
    if (const auto map = workarea::SurveyMap::of(m)) {
        bins = map->binGrid();
    }
    const double inlines =
        (bins ? bins->inlineSpacing : std::fabs(static_cast<double>(m.inlines.step))) *
        static_cast<double>(m.inlines.count - 1);
    const double crosslines =
        (bins ? bins->crosslineSpacing : std::fabs(static_cast<double>(m.crosslines.step))) *
        static_cast<double>(m.crosslines.count - 1);
    const double time = m.samples.intervalUs / 1000.0 * static_cast<double>(m.samples.count - 1);
    const double horizontal = std::max({inlines, crosslines, 1.0});
    return time > 0.0 ? horizontal / time : 1.0;
}

int SurveyFrame::dataAxis(SliceAxis axis) const {
    switch (axis) {
        case SliceAxis::InLine:
            return kriged ? 0 : 2;
        case SliceAxis::CrossLine:
            return 1;
        case SliceAxis::TimeSlice:
            return kriged ? 2 : 0;
    }
    return 0;
}

const char* SurveyFrame::axisName(SliceAxis axis) const {
    if (!kriged) {
        return sliceAxisName(axis);
    }
    switch (axis) {
        case SliceAxis::InLine:
            return "x";
        case SliceAxis::CrossLine:
            return "y";
        case SliceAxis::TimeSlice:
            return "z";
    }
    return "?";
}

const char* SurveyFrame::axisTitle(SliceAxis axis) const {
    switch (axis) {
        case SliceAxis::InLine:
            return kriged ? "X" : "Inline";
        case SliceAxis::CrossLine:
            return kriged ? "Y" : "Crossline";
        case SliceAxis::TimeSlice:
            return kriged ? "Z" : "Time";
    }
    return "?";
}

std::string SurveyFrame::axisUnit(SliceAxis axis) const {
    if (kriged) {
        return grid[static_cast<std::size_t>(dataAxis(axis))].unit;
    }
    if (axis == SliceAxis::TimeSlice) {
        return samples.unit.empty() ? "ms" : samples.unit;
    }
    return {};
}

std::int64_t SurveyFrame::count(SliceAxis axis) const {
    if (kriged) {
        return grid[static_cast<std::size_t>(dataAxis(axis))].count;
    }
    switch (axis) {
        case SliceAxis::InLine:
            return inlines.count;
        case SliceAxis::CrossLine:
            return crosslines.count;
        case SliceAxis::TimeSlice:
            return samples.count;
    }
    return 0;
}

double SurveyFrame::indexOf(SliceAxis axis, double surveyValue) const {
    if (kriged) {
        const workarea::GridAxis& g = grid[static_cast<std::size_t>(dataAxis(axis))];
        return (surveyValue - g.first) / g.step;
    }
    switch (axis) {
        case SliceAxis::InLine:
            return inlineIndexOf(surveyValue);
        case SliceAxis::CrossLine:
            return crosslineIndexOf(surveyValue);
        case SliceAxis::TimeSlice:
            return sampleIndexOf(surveyValue);
    }
    return 0.0;
}

double SurveyFrame::surveyValueOf(SliceAxis axis, double index) const {
    if (kriged) {
        const workarea::GridAxis& g = grid[static_cast<std::size_t>(dataAxis(axis))];
        return g.first + index * g.step;
    }
    switch (axis) {
        case SliceAxis::InLine:
            return inlineNumber(index);
        case SliceAxis::CrossLine:
            return crosslineNumber(index);
        case SliceAxis::TimeSlice:
            return timeMs(index);
    }
    return 0.0;
}

std::array<double, 3> SurveyFrame::worldOf(double i0, double i1, double i2) const {
    if (kriged) {
        return {grid[0].first + i0 * grid[0].step, grid[1].first + i1 * grid[1].step,
                verticalScale * (grid[2].first + i2 * grid[2].step)};
    }
    if (bins) {  // relative to the origin first: no cancellation of map coordinates' millions
        const workarea::BinGrid& b = *bins;
        const double u = i2 * b.inlineSpacing;
        const double v = i1 * b.crosslineSpacing;
        return {(b.origin.x - mapOrigin.x) + u * b.inlineDirection.x + v * b.crosslineDirection.x,
                (b.origin.y - mapOrigin.y) + u * b.inlineDirection.y + v * b.crosslineDirection.y,
                -verticalScale * timeMs(i0)};
    }
    return {inlineNumber(i2), crosslineNumber(i1), -verticalScale * timeMs(i0)};
}

std::array<double, 3> SurveyFrame::indexOf(const std::array<double, 3>& world) const {
    if (kriged) {
        return {(world[0] - grid[0].first) / grid[0].step,
                (world[1] - grid[1].first) / grid[1].step,
                (world[2] / verticalScale - grid[2].first) / grid[2].step};
    }
    if (bins) {
        const workarea::BinGrid& b = *bins;
        const double dx = world[0] - (b.origin.x - mapOrigin.x);
        const double dy = world[1] - (b.origin.y - mapOrigin.y);
        return {sampleIndexOf(-world[2] / verticalScale),
                (dx * b.crosslineDirection.x + dy * b.crosslineDirection.y) / b.crosslineSpacing,
                (dx * b.inlineDirection.x + dy * b.inlineDirection.y) / b.inlineSpacing};
    }
    return {sampleIndexOf(-world[2] / verticalScale), crosslineIndexOf(world[1]),
            inlineIndexOf(world[0])};
}

std::array<double, 16> SurveyFrame::indexToWorld() const {
    if (kriged) {  // no permutation: x, y, z are world X, Y, Z (z up)
        return {grid[0].step,
                0.0,
                0.0,
                grid[0].first,
                0.0,
                grid[1].step,
                0.0,
                grid[1].first,
                0.0,
                0.0,
                verticalScale * grid[2].step,
                verticalScale * grid[2].first,
                0.0,
                0.0,
                0.0,
                1.0};
    }
    // Columns: the sample axis goes to -Z, the crossline and inline axes along the map.
    const double dz = -verticalScale * samples.intervalUs / 1000.0;
    const std::array<double, 3> o = worldOf(0.0, 0.0, 0.0);
    const std::array<double, 3> x = worldOf(0.0, 1.0, 0.0);
    const std::array<double, 3> i = worldOf(0.0, 0.0, 1.0);
    return {0.0, x[0] - o[0], i[0] - o[0], o[0], 0.0, x[1] - o[1], i[1] - o[1], o[1],
            dz,  0.0,         0.0,         o[2], 0.0, 0.0,         0.0,         1.0};
}

std::array<double, 3> SurveyFrame::dataSpacing() const {
    if (kriged) {
        return {std::fabs(grid[0].step), std::fabs(grid[1].step),
                verticalScale * std::fabs(grid[2].step)};
    }
    if (bins) {
        return {verticalScale * samples.intervalUs / 1000.0, bins->crosslineSpacing,
                bins->inlineSpacing};
    }
    return {verticalScale * samples.intervalUs / 1000.0,
            std::fabs(static_cast<double>(crosslines.step)),
            std::fabs(static_cast<double>(inlines.step))};
}

std::array<double, 16> SurveyFrame::dataToWorld() const {
    if (kriged) {
        // The signs of the steps; a grid with one decreasing axis is mirrored, as a survey can be.
        return {sign(grid[0].step),
                0.0,
                0.0,
                grid[0].first,
                0.0,
                sign(grid[1].step),
                0.0,
                grid[1].first,
                0.0,
                0.0,
                sign(grid[2].step),
                verticalScale * grid[2].first,
                0.0,
                0.0,
                0.0,
                1.0};
    }
    // The sample axis to -Z, the crossline and inline axes along their map directions (a survey
    // whose inline x crossline points down is mirrored, which the mappers handle).
    const std::array<double, 3> x = crosslineDirection();
    const std::array<double, 3> i = inlineDirection();
    const std::array<double, 3> o = worldOf(0.0, 0.0, 0.0);
    return {0.0, x[0], i[0], o[0], 0.0, x[1], i[1], o[1], -1.0, 0.0, 0.0, o[2], 0.0, 0.0, 0.0, 1.0};
}

}  // namespace seisview::scene

namespace seisview::scene {

namespace {

// The world displacement of one index step along data axis `a`.
std::array<double, 3> indexStep(const SurveyFrame& frame, int a) {
    std::array<double, 3> unit{0.0, 0.0, 0.0};
    unit[static_cast<std::size_t>(a)] = 1.0;
    const auto p = frame.worldOf(unit[0], unit[1], unit[2]);
    const auto o = frame.worldOf(0.0, 0.0, 0.0);
    return {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
}

double dot3(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

}  // namespace

std::array<double, 3> SurveyFrame::inlineDirection() const {
    if (bins) {
        return {bins->inlineDirection.x, bins->inlineDirection.y, 0.0};
    }
    const auto step = indexStep(*this, dataAxis(SliceAxis::InLine));
    const double length = std::hypot(step[0], step[1]);
    return {step[0] / length, step[1] / length, 0.0};
}

std::array<double, 3> SurveyFrame::crosslineDirection() const {
    if (bins) {
        return {bins->crosslineDirection.x, bins->crosslineDirection.y, 0.0};
    }
    const auto step = indexStep(*this, dataAxis(SliceAxis::CrossLine));
    const double length = std::hypot(step[0], step[1]);
    return {step[0] / length, step[1] / length, 0.0};
}

bool SurveyFrame::mirrored() const {
    const auto i = inlineDirection();
    const auto x = crosslineDirection();
    return i[0] * x[1] - i[1] * x[0] < 0.0;
}

std::optional<workarea::MapPoint> SurveyFrame::mapOf(const std::array<double, 3>& world) const {
    if (!georeferenced()) {
        return std::nullopt;
    }
    return workarea::MapPoint{world[0] + mapOrigin.x, world[1] + mapOrigin.y};
}

std::array<double, 3> SurveyFrame::worldOfMap(double x, double y, double elevation) const {
    if (kriged) {
        return {x - mapOrigin.x, y - mapOrigin.y, verticalScale * elevation};
    }
    if (!bins) {
        throw std::logic_error("the survey has no coordinates: its world is line numbers");
    }
    double below = -elevation;  // metres below elevation 0
    if (samples.unit == "ft") {
        below /= 0.3048;
    } else if (samples.unit != "m") {  // two-way time, ms
        below *= 2000.0 / kTimeDepthVelocity;
    }
    return {x - mapOrigin.x, y - mapOrigin.y, -verticalScale * below};
}

std::array<double, 3> SurveyFrame::metricDirectionOf(
    const std::array<double, 3>& worldDirection) const {
    const std::array<double, 3> h = indexMetric();
    std::array<double, 3> m{};
    for (int a = 0; a < 3; ++a) {
        const auto i = static_cast<std::size_t>(a);
        m[i] = dot3(worldDirection, indexStep(*this, a)) / h[i];
    }
    return m;
}

std::array<double, 3> SurveyFrame::worldDirectionOf(
    const std::array<double, 3>& metricDirection) const {
    const std::array<double, 3> h = indexMetric();
    std::array<double, 3> w{0.0, 0.0, 0.0};
    for (int a = 0; a < 3; ++a) {
        const auto i = static_cast<std::size_t>(a);
        const auto step = indexStep(*this, a);
        for (std::size_t k = 0; k < 3; ++k) {
            w[k] += metricDirection[i] * step[k] / h[i];
        }
    }
    return w;
}

volume::Section SurveyFrame::axisSection(const volume::Dims& dims, SliceAxis axis,
                                         std::int64_t index) const {
    const int fixed = dataAxis(axis);
    int across = 0;
    int down = 0;
    bool downReversed = false;
    if (axis == SliceAxis::TimeSlice) {
        across = dataAxis(SliceAxis::InLine);
        down = dataAxis(SliceAxis::CrossLine);
        // Rows down the screen so that the map is not mirrored: with crosslines to the left of
        // the inlines (as X and Y), from the last crossline down.
        downReversed = !mirrored();
    } else {
        across = dataAxis(axis == SliceAxis::InLine ? SliceAxis::CrossLine : SliceAxis::InLine);
        down = verticalDataAxis();
        downReversed = indexStep(*this, down)[2] > 0.0;  // rows down the world: -Z
    }
    return volume::axisSection(dims, indexMetric(), fixed, index, across, down, downReversed);
}

volume::PlaneAxes SurveyFrame::sectionPlaneAxes(const std::array<double, 3>& worldNormal) const {
    return volume::planeAxes(metricDirectionOf(worldNormal), metricDirectionOf({0.0, 0.0, -1.0}),
                             metricDirectionOf({0.0, -1.0, 0.0}),
                             metricDirectionOf({1.0, 0.0, 0.0}));
}

volume::IndexPoint SurveyFrame::mapIndexOf(double inlineValue, double crosslineValue) const {
    volume::IndexPoint p{0.0, 0.0, 0.0};
    p[static_cast<std::size_t>(dataAxis(SliceAxis::InLine))] =
        indexOf(SliceAxis::InLine, inlineValue);
    p[static_cast<std::size_t>(dataAxis(SliceAxis::CrossLine))] =
        indexOf(SliceAxis::CrossLine, crosslineValue);
    return p;
}

}  // namespace seisview::scene
