#include "seisview/workarea/VolumePlacement.h"

#include <cmath>

#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/SurveyMap.h"

namespace seisview::workarea {
namespace {

constexpr double kPi = 3.14159265358979323846;

double sign(double v) {
    return v < 0.0 ? -1.0 : 1.0;
}

// cos(90 deg) is 6e-17, not 0: such noise would make every header and manifest harder to read.
double tidy(double v) {
    return std::abs(v) < 1e-15 ? 0.0 : v;
}

void setColumn(VolumePlacement& p, int axis, double x, double y, double z) {
    p.direction[static_cast<std::size_t>(axis)] = tidy(x);
    p.direction[static_cast<std::size_t>(3 + axis)] = tidy(y);
    p.direction[static_cast<std::size_t>(6 + axis)] = tidy(z);
}

std::string verticalUnit(const Manifest& m) {
    return m.samples.unit.empty() ? "ms" : m.samples.unit;
}

}  // namespace

std::array<double, 3> VolumePlacement::at(const std::array<double, 3>& index) const {
    std::array<double, 3> world = origin;
    for (std::size_t r = 0; r < 3; ++r) {
        for (std::size_t a = 0; a < 3; ++a) {
            world[r] += direction[3 * r + a] * spacing[a] * index[a];
        }
    }
    return world;
}

VolumePlacement gridPlacement(const GridAxis& x, const GridAxis& y, const GridAxis& z) {
    VolumePlacement p;
    p.frame = PlacementFrame::Grid;
    p.origin = {x.first, y.first, z.first};
    p.spacing = {std::abs(x.step), std::abs(y.step), std::abs(z.step)};
    setColumn(p, 0, sign(x.step), 0.0, 0.0);
    setColumn(p, 1, 0.0, sign(y.step), 0.0);
    setColumn(p, 2, 0.0, 0.0, sign(z.step));
    p.units = {x.unit, y.unit, z.unit};
    return p;
}

VolumePlacement volumePlacement(const Manifest& m) {
    if (m.kind == WorkAreaKind::Kriged) {
        return gridPlacement(m.grid[0], m.grid[1], m.grid[2]);
    }
    VolumePlacement p;
    // Time (or depth) increases downwards: the sample axis points to -z.
    p.origin[2] = 0.0 - m.samples.firstMs;  // not -0 for a survey from 0 ms
    p.spacing[0] = m.samples.intervalUs / 1000.0;
    setColumn(p, 0, 0.0, 0.0, -1.0);
    p.units[2] = verticalUnit(m);
    const auto map = SurveyMap::of(m);
    const std::optional<BinGrid> grid = map ? map->binGrid() : std::nullopt;
    if (grid) {
        p.frame = PlacementFrame::Map;
        p.origin[0] = grid->origin.x;
        p.origin[1] = grid->origin.y;
        p.spacing[1] = grid->crosslineSpacing;
        p.spacing[2] = grid->inlineSpacing;
        setColumn(p, 1, grid->crosslineDirection.x, grid->crosslineDirection.y, 0.0);
        setColumn(p, 2, grid->inlineDirection.x, grid->inlineDirection.y, 0.0);
        p.units[0] = p.units[1] = m.coordinates->unit;
    } else if (m.coordinates) {
        // A single trace (or traces all at one point): where it is, turned by the recorded
        // azimuth, with BinGrid's convention of inlines clockwise from the crosslines.
        const Coordinates& c = *m.coordinates;
        const double azimuth = c.rotationDeg * kPi / 180.0;
        const auto positive = [](double v) { return std::isfinite(v) && v > 0.0 ? v : 1.0; };
        p.frame = PlacementFrame::Map;
        p.origin[0] = c.corners[0].x;
        p.origin[1] = c.corners[0].y;
        p.spacing[1] = positive(c.crosslineSpacing);
        p.spacing[2] = positive(c.inlineSpacing);
        setColumn(p, 1, std::sin(azimuth), std::cos(azimuth), 0.0);
        setColumn(p, 2, std::cos(azimuth), -std::sin(azimuth), 0.0);
        p.units[0] = p.units[1] = c.unit;
    } else {
        p.frame = PlacementFrame::LineNumbers;
        p.origin[0] = static_cast<double>(m.inlines.first);
        p.origin[1] = static_cast<double>(m.crosslines.first);
        p.spacing[1] = std::abs(static_cast<double>(m.crosslines.step));
        p.spacing[2] = std::abs(static_cast<double>(m.inlines.step));
        setColumn(p, 1, 0.0, sign(static_cast<double>(m.crosslines.step)), 0.0);
        setColumn(p, 2, sign(static_cast<double>(m.inlines.step)), 0.0, 0.0);
        p.units[0] = p.units[1] = "line";
    }
    return p;
}

VolumePlacement headerPlacement(const Manifest& m) {
    if (m.formatVersion >= 2) {
        return m.placement ? *m.placement : volumePlacement(m);
    }
    VolumePlacement p;
    if (m.kind == WorkAreaKind::Kriged) {
        p.frame = PlacementFrame::Grid;
        for (std::size_t a = 0; a < 3; ++a) {
            p.origin[a] = m.grid[a].first;
            p.spacing[a] = m.grid[a].step;
            p.units[a] = m.grid[a].unit;
        }
        return p;
    }
    p.frame = PlacementFrame::Survey;
    p.origin = {m.samples.firstMs, static_cast<double>(m.crosslines.first),
                static_cast<double>(m.inlines.first)};
    p.spacing = {m.samples.intervalUs / 1000.0, static_cast<double>(m.crosslines.step),
                 static_cast<double>(m.inlines.step)};
    p.units = {verticalUnit(m), "line", "line"};
    return p;
}

const char* placementFrameName(PlacementFrame frame) {
    switch (frame) {
        case PlacementFrame::Map:
            return "map";
        case PlacementFrame::LineNumbers:
            return "lines";
        case PlacementFrame::Grid:
            return "grid";
        case PlacementFrame::Survey:
            return "survey";
    }
    return "grid";
}

std::optional<PlacementFrame> placementFrameNamed(const std::string& name) {
    for (const PlacementFrame f : {PlacementFrame::Map, PlacementFrame::LineNumbers,
                                   PlacementFrame::Grid, PlacementFrame::Survey}) {
        if (name == placementFrameName(f)) {
            return f;
        }
    }
    return std::nullopt;
}

}  // namespace seisview::workarea
