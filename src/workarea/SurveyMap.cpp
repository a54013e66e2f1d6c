#include "seisview/workarea/SurveyMap.h"

#include <cmath>

namespace seisview::workarea {

std::optional<SurveyMap> SurveyMap::of(const Manifest& manifest) {
    if (manifest.kind != WorkAreaKind::Seismic || !manifest.coordinates) {
        return std::nullopt;
    }
    return SurveyMap(*manifest.coordinates, manifest.inlines.count, manifest.crosslines.count);
}

SurveyMap::SurveyMap(const Coordinates& coordinates, std::int64_t inlines, std::int64_t crosslines)
    : coordinates_(coordinates) {
    // Corners 0, 1 and 3 are (first, first), (first, last) and (last, first): an affine map is
    // fixed by three of them (the fourth agrees).
    const Corner& first = coordinates.corners[0];
    const Corner& lastCrossline = coordinates.corners[1];
    const Corner& lastInline = coordinates.corners[3];
    origin_ = {first.x, first.y};
    if (inlines > 1) {
        const auto n = static_cast<double>(inlines - 1);
        inlineStep_ = {(lastInline.x - first.x) / n, (lastInline.y - first.y) / n};
    }
    if (crosslines > 1) {
        const auto n = static_cast<double>(crosslines - 1);
        crosslineStep_ = {(lastCrossline.x - first.x) / n, (lastCrossline.y - first.y) / n};
    }
}

MapPoint SurveyMap::at(double inlineIndex, double crosslineIndex) const {
    return {origin_.x + inlineIndex * inlineStep_.x + crosslineIndex * crosslineStep_.x,
            origin_.y + inlineIndex * inlineStep_.y + crosslineIndex * crosslineStep_.y};
}

std::optional<std::array<double, 2>> SurveyMap::indexAt(const MapPoint& point) const {
    const double determinant = inlineStep_.x * crosslineStep_.y - inlineStep_.y * crosslineStep_.x;
    const double scale =
        std::hypot(inlineStep_.x, inlineStep_.y) * std::hypot(crosslineStep_.x, crosslineStep_.y);
    if (!(std::abs(determinant) > 1e-12 * scale)) {
        return std::nullopt;
    }
    const double dx = point.x - origin_.x;
    const double dy = point.y - origin_.y;
    return std::array<double, 2>{(dx * crosslineStep_.y - dy * crosslineStep_.x) / determinant,
                                 (inlineStep_.x * dy - inlineStep_.y * dx) / determinant};
}

std::optional<BinGrid> SurveyMap::binGrid() const {
    const double inlineLength = std::hypot(inlineStep_.x, inlineStep_.y);
    const double crosslineLength = std::hypot(crosslineStep_.x, crosslineStep_.y);
    const auto usable = [](double length) { return std::isfinite(length) && length > 1e-9; };
    BinGrid g;
    g.origin = origin_;
    if (usable(crosslineLength)) {
        g.crosslineDirection = {crosslineStep_.x / crosslineLength,
                                crosslineStep_.y / crosslineLength};
        // Clockwise from the crosslines, as in a survey whose inlines are numbered to the right.
        g.inlineDirection = {g.crosslineDirection.y, -g.crosslineDirection.x};
        g.crosslineSpacing = crosslineLength;
        if (usable(inlineLength)) {
            const double along =
                inlineStep_.x * g.inlineDirection.x + inlineStep_.y * g.inlineDirection.y;
            if (!usable(std::fabs(along))) {  // the inline step along the crosslines: no grid
                return std::nullopt;
            }
            if (along < 0.0) {
                g.inlineDirection = {-g.inlineDirection.x, -g.inlineDirection.y};
            }
            g.inlineSpacing = std::fabs(along);
        } else {
            g.inlineSpacing =
                usable(coordinates_.inlineSpacing) ? coordinates_.inlineSpacing : crosslineLength;
        }
        return g;
    }
    if (!usable(inlineLength)) {
        return std::nullopt;
    }
    // One crossline: the inlines give the direction.
    g.inlineDirection = {inlineStep_.x / inlineLength, inlineStep_.y / inlineLength};
    g.crosslineDirection = {-g.inlineDirection.y, g.inlineDirection.x};
    g.inlineSpacing = inlineLength;
    g.crosslineSpacing =
        usable(coordinates_.crosslineSpacing) ? coordinates_.crosslineSpacing : inlineLength;
    return g;
}

Coordinates SurveyMap::part(const LineAxis& inlines, const LineAxis& crosslines,
                            std::int64_t firstInline, std::int64_t lastInline,
                            std::int64_t firstCrossline, std::int64_t lastCrossline) const {
    Coordinates c = coordinates_;
    const std::array<std::array<std::int64_t, 2>, 4> corners = {{{firstInline, firstCrossline},
                                                                 {firstInline, lastCrossline},
                                                                 {lastInline, lastCrossline},
                                                                 {lastInline, firstCrossline}}};
    for (std::size_t k = 0; k < 4; ++k) {
        const auto [i, j] = corners[k];
        const MapPoint p = at(static_cast<double>(i), static_cast<double>(j));
        c.corners[k] = {inlines.first + i * inlines.step, crosslines.first + j * crosslines.step,
                        p.x, p.y};
    }
    return c;
}

}  // namespace seisview::workarea
