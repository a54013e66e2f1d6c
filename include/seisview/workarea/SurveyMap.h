#pragma once
// Where a seismic survey's traces lie on the map: the affine fit of CDP X/Y to trace positions
// that a manifest's coordinates corners record. Pure arithmetic, no I/O.

#include <array>
#include <cstdint>
#include <optional>

#include "seisview/workarea/Manifest.h"

namespace seisview::workarea {

struct MapPoint {
    double x = 0.0;
    double y = 0.0;
};

class SurveyMap {
  public:
    /// The map of a seismic manifest; nothing where its traces carry no coordinates, or for a
    /// kriged work area (whose grid is in map coordinates already).
    static std::optional<SurveyMap> of(const Manifest& manifest);

    /// From the corners of a survey of `inlines` x `crosslines` traces (the counts of the
    /// manifest's axes). An axis with one line has no direction: its step is (0, 0).
    SurveyMap(const Coordinates& coordinates, std::int64_t inlines, std::int64_t crosslines);

    /// The map position of a trace position given by indices (0 = an axis's first line in file
    /// order; fractions lie between traces).
    MapPoint at(double inlineIndex, double crosslineIndex) const;
    /// How far the map moves from one inline index to the next, and from one crossline to the next.
    const MapPoint& inlineStep() const { return inlineStep_; }
    const MapPoint& crosslineStep() const { return crosslineStep_; }

    /// The (inline, crossline) indices at a map point, or nothing where the steps do not span the
    /// map (a survey of one line).
    std::optional<std::array<double, 2>> indexAt(const MapPoint& point) const;

    /// The coordinates of the part of the survey between inline indices `firstInline` and
    /// `lastInline` and crossline indices `firstCrossline` and `lastCrossline` (inclusive):
    /// its corners, in the manifest's order, with line numbers from `inlines` and `crosslines`;
    /// rotation, spacings and fit residual are the whole survey's (the same fit).
    Coordinates part(const LineAxis& inlines, const LineAxis& crosslines, std::int64_t firstInline,
                     std::int64_t lastInline, std::int64_t firstCrossline,
                     std::int64_t lastCrossline) const;

  private:
    Coordinates coordinates_;
    MapPoint origin_;
    MapPoint inlineStep_;
    MapPoint crosslineStep_;
};

}  // namespace seisview::workarea
