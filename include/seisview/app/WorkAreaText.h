#pragma once
// What the window says about a work area and a point in it, seismic or kriged: the lines of the
// info panel and of the status bar, and the value under the cursor.

#include <QString>
#include <array>

#include "seisview/scene/SurveyFrame.h"
#include "seisview/workarea/Manifest.h"

namespace seisview::app {

/// A number with at most `decimals` decimals and no trailing zeros: "1050", "1050.5".
QString compactNumber(double value, int decimals);
/// The kriging method the manifest records ("ordinary", "indicator", ...), or empty.
QString krigingMethod(const workarea::Manifest& manifest);
/// "24 x 20 x 60" (inlines, crosslines, samples) or, kriged, "60 x 60 x 40" (x, y, z).
QString workAreaSize(const workarea::Manifest& manifest);
/// A few lines for the info panel: the geometry (lines and samples, or the grid, the method, the
/// arrays and the formations) and the value range.
QString describeWorkArea(const workarea::Manifest& manifest);
/// "x 1500, y 5300, z -690 m: 2.4" or, where the value is a formation code, ": 2 shale";
/// NaN says "no estimate". Positions along the slice axes InLine, CrossLine, TimeSlice.
QString describeGridPoint(const scene::SurveyFrame& frame, const std::array<double, 3>& position,
                          float value, const workarea::Manifest& manifest, bool codes);

/// A point of a seismic survey by index coordinates (fractions allowed): "inline 1050, crossline
/// 2040, 1200 ms, X 601234.5 Y 6001234.5: `what`" (map X/Y where the survey has coordinates; the
/// vertical unit the survey's), with " (missing trace)" where `missing`.
QString describeSeismicPoint(const scene::SurveyFrame& frame, double sampleIndex,
                             double crosslineIndex, double inlineIndex, const QString& what,
                             bool missing);

}  // namespace seisview::app
