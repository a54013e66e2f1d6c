#pragma once
// A work area opened for viewing: its manifest, its volume mapped read-only, its trace mask.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "seisview/volume/Volume.h"
#include "seisview/workarea/Manifest.h"

namespace seisview::workarea {
class AmplitudeHistogram;
}

namespace seisview::volume {

struct OpenWorkArea {
    std::string path;
    workarea::Manifest manifest;
    /// Indexed fastest first: (sample, crossline, inline) for a seismic work area, (x, y, z) for
    /// a kriged one, whatever the names of Dims' fields say.
    Volume volume;
    /// Crossline fastest; 1 where a trace was present. All ones for a kriged work area (sized
    /// dims[1] x dims[2]): every node has an estimate.
    std::vector<std::uint8_t> traceMask;
    /// A kriged work area's further arrays (variance, ...) by name, in the manifest's order, each
    /// with the volume's dims.
    std::vector<std::pair<std::string, Volume>> arrays;
    /// The volume's amplitude histogram once amplitudeHistogram() (WorkAreaHistogram.h) has
    /// read or worked it out: kept, and shared by the copies made after.
    std::shared_ptr<const workarea::AmplitudeHistogram> histogram;
};

/// The folder of a work area that holds caches of derived representations (see DerivedCache).
constexpr const char* kDerivedCacheFolder = "cache";

/// Opens a work area, seismic or kriged: reads the manifest and the trace mask and maps the
/// volume (with its derived cache in the work area's cache folder) and any further arrays. Reads
/// no samples. Throws
/// workarea::WorkAreaError or VolumeError naming the file.
OpenWorkArea openWorkArea(const std::string& folder);

/// Throws an error naming the file when one of the work area's mapped files was cut short while
/// it was read (Volume::throwIfDamaged): what was read from it since is not to be shown.
void throwIfDamaged(const OpenWorkArea& area);

}  // namespace seisview::volume
