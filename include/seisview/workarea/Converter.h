#pragma once
// SEG-Y into a work area: one pass over the traces, decoded in parallel into the memory-mapped
// volume file, under a temporary name that is renamed into place when everything is on disk.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "seisview/segy/Geometry.h"
#include "seisview/segy/SegyFile.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/WorkAreaError.h"

namespace seisview::workarea {

struct ConvertOptions {
    segy::OpenOptions open;
    segy::KeyBytes keys;
    std::string endianOption = "auto";  // recorded in the manifest as the user gave them
    std::string formatOption = "auto";
    bool overwrite = false;  // replace an existing work area
    unsigned threads = 0;    // 0: one per core
    /// The vertical axis: "ms" (time), or "m" or "ft" for a depth-domain survey, whose sample
    /// interval SEG-Y gives in thousandths of the unit (and its first sample's delay in the unit).
    std::string verticalUnit = "ms";
};

struct ConvertProgress {
    double fraction = 0.0;        // of the traces done
    std::uint64_t bytesRead = 0;  // of the source
    double seconds = 0.0;         // since the conversion started
    bool scanning = false;        // still reading the trace headers (nothing converted yet)
};

/// Called from the converting thread about ten times a second, from the start of the scan of the
/// trace headers on (a big file's scan takes a while too); returning false cancels.
using ConvertCallback = std::function<bool(const ConvertProgress&)>;

struct ConvertResult {
    std::string path;  // the work area, absolute
    Manifest manifest;
    std::vector<std::string> warnings;
    double seconds = 0.0;
};

/// Thrown when the callback cancelled; nothing is left behind.
class ConversionCancelled : public WorkAreaError {
  public:
    using WorkAreaError::WorkAreaError;
};

/// Converts `source` into the work area folder `target`. Throws segy::SegyError for a bad source,
/// WorkAreaError for everything else (unstructured or pre-stack source, existing target, no
/// space, I/O), ConversionCancelled on cancel. On any failure no work area is left at `target`
/// (or the previous one is), and no temporary files.
ConvertResult convertToWorkArea(const std::string& source, const std::string& target,
                                const ConvertOptions& options = {},
                                const ConvertCallback& progress = {});

}  // namespace seisview::workarea
