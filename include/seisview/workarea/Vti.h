#pragma once
// The VTK XML ImageData header of a work area's volume: raw appended float32 samples after a
// UInt64 byte count, padded so that the samples start on a 64-byte boundary. ParaView and
// vtkXMLImageDataReader read the file as it is; seisview maps it at the samples' offset.

#include <array>
#include <cstdint>
#include <string>

#include "seisview/workarea/VolumePlacement.h"

namespace seisview::workarea {

constexpr std::uint64_t kVolumeAlignment = 64;

struct VtiLayout {
    std::string header;        // XML up to and including the 8-byte count after '_'
    std::uint64_t dataOffset;  // == header.size(), a multiple of kVolumeAlignment
    std::uint64_t dataBytes;   // the samples
    std::string trailer;       // closes the XML after the samples
    std::uint64_t fileSize() const { return dataOffset + dataBytes + trailer.size(); }
};

/// `dims` fastest first, `placement` places the points (Origin, Spacing and Direction, as VTK 9.1
/// writes them), `array` names the point data array: the work area format 2 header. Its size,
/// and so the data offset, depends on `dims` and `array` only, whatever the placement's numbers,
/// so that a writer can put the placement in once it knows it (after reading every trace).
VtiLayout vtiLayout(const std::array<std::int64_t, 3>& dims, const VolumePlacement& placement,
                    const std::string& array);

/// Format 1's header: `origin` and `spacing` alone (ms and line numbers for a seismic work area),
/// no Direction (VTK takes the identity). For reading and making version 1 work areas in tests.
VtiLayout vtiLayout(const std::array<std::int64_t, 3>& dims, const std::array<double, 3>& origin,
                    const std::array<double, 3>& spacing, const std::string& array);

}  // namespace seisview::workarea
