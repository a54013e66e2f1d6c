#pragma once
// A work area opened for viewing: its manifest, its volume mapped read-only, its trace mask.

#include <string>
#include <vector>

#include "seisview/volume/Volume.h"
#include "seisview/workarea/Manifest.h"

namespace seisview::volume {

struct OpenWorkArea {
    std::string path;
    workarea::Manifest manifest;
    Volume volume;
    std::vector<std::uint8_t> traceMask;  // crossline fastest; 1 where a trace was present
};

/// The folder of a work area that holds caches of derived representations (see DerivedCache).
constexpr const char* kDerivedCacheFolder = "cache";

/// Opens a work area: reads the manifest and the trace mask and maps the volume (with its
/// derived cache in the work area's cache folder). Reads no samples. Throws
/// workarea::WorkAreaError or VolumeError naming the file.
OpenWorkArea openWorkArea(const std::string& folder);

}  // namespace seisview::volume
