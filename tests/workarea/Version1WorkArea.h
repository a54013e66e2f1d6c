#pragma once
// Work areas of format version 1, as seisview wrote them before their .vti headers were placed
// on the map: for the tests that old work areas still open.

#include <filesystem>

namespace seisview::test {

/// Rewrites the work area in `folder` (one this seisview made) as version 1 wrote it: each volume
/// file's header in the survey's units (seismic: Origin the first time in ms and the first
/// crossline and inline numbers, Spacing the interval and the signed line steps; kriged: the
/// grid's first and step), without Direction, the samples after it at version 1's offset; the
/// manifest at format_version 1 without the placement and the coordinates' unit.
void downgradeToVersion1(const std::filesystem::path& folder);

}  // namespace seisview::test
