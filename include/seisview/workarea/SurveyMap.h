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

/// The survey's bin grid as a rigid frame on the map, the placement VTK wants (an orthonormal
/// direction matrix, true spacings): the first trace's position, the unit directions of increasing
/// inline and crossline index, and the bin sizes. The crossline direction is the fit's; the inline
/// direction is perpendicular to it, on the side the fit's inline step points to. It departs from
/// the affine map only by the fit's shear (none for a regular survey).
struct BinGrid {
    MapPoint origin;              // the first trace (index 0, 0)
    MapPoint inlineDirection;     // unit
    MapPoint crosslineDirection;  // unit
    double inlineSpacing = 1.0;   // map distance between neighbouring inlines
    double crosslineSpacing = 1.0;
    /// Whether (inline, crossline, up) is a left-handed frame: the map is then a mirror image of
    /// the line numbers' plan (as when crosslines increase clockwise from the inlines).
    bool mirrored() const {
        return inlineDirection.x * crosslineDirection.y - inlineDirection.y * crosslineDirection.x <
               0.0;
    }
    MapPoint at(double inlineIndex, double crosslineIndex) const {
        return {origin.x + inlineIndex * inlineSpacing * inlineDirection.x +
                    crosslineIndex * crosslineSpacing * crosslineDirection.x,
                origin.y + inlineIndex * inlineSpacing * inlineDirection.y +
                    crosslineIndex * crosslineSpacing * crosslineDirection.y};
    }
    /// (inline, crossline) indices of a map point.
    std::array<double, 2> indexAt(const MapPoint& point) const {
        const double dx = point.x - origin.x;
        const double dy = point.y - origin.y;
        return {(dx * inlineDirection.x + dy * inlineDirection.y) / inlineSpacing,
                (dx * crosslineDirection.x + dy * crosslineDirection.y) / crosslineSpacing};
    }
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
    /// The rigid bin grid closest to this map; nothing for a single trace or degenerate corners.
    std::optional<BinGrid> binGrid() const;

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
