#pragma once
// What the window says about a work area and a point in it, seismic or kriged: the lines of the
// info panel and of the status bar, and the value under the cursor.

#include <QString>
#include <array>

#include "seisview/scene/SurveyFrame.h"
#include "seisview/workarea/Manifest.h"

namespace seisview::app {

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

}  // namespace seisview::app
