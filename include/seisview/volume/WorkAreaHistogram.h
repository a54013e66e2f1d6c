#pragma once
// The amplitude histogram of an open work area, for clips at any percentile. Work areas keep it
// beside their manifest since they were first made with one; for an older work area (or one
// whose histogram file is damaged) it is worked out from the mapped volume in one pass (about a
// second per GB) and kept in the work area's cache folder, never in its main files.

#include <cstdint>
#include <vector>

#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/AmplitudeHistogram.h"

namespace seisview::volume {

/// The work area's histogram of the finite samples of the traces present (a kriged grid: every
/// finite node), as conversion tallies them. Read or worked out on the first call, then kept in
/// `area.histogram`. Not thread-safe for one `area`.
const workarea::AmplitudeHistogram& amplitudeHistogram(OpenWorkArea& area);

/// The same, not kept: the file the manifest names; else the copy in the derived cache while its
/// key holds; else one pass over the volume, written to the cache (a work area that cannot take
/// it still gets its histogram).
workarea::AmplitudeHistogram loadAmplitudeHistogram(const OpenWorkArea& area);

/// One pass over `volume`: the finite samples of the traces whose `traceMask` byte (crossline
/// fastest) is not 0; every trace with an empty mask.
workarea::AmplitudeHistogram computeAmplitudeHistogram(const Volume& volume,
                                                       const std::vector<std::uint8_t>& traceMask);

/// The cache file's name in the derived cache folder.
constexpr const char* kHistogramCacheName = "amplitude-histogram.json";

}  // namespace seisview::volume
