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

/// Opens a work area: reads the manifest and the trace mask and maps the volume. Reads no
/// samples. Throws workarea::WorkAreaError or VolumeError naming the file.
OpenWorkArea openWorkArea(const std::string& folder);

}  // namespace seisview::volume
