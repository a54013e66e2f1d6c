#pragma once
// The work area manifest, workarea.json: everything a reader needs to place every sample of the
// volume file, and what the volume was made from.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "seisview/workarea/VolumePlacement.h"

namespace seisview::workarea {

/// What this seisview writes. Version 2 places the volume on the map (VolumePlacement); version
/// 1's .vti headers were in ms and line numbers. Both are read; a newer one is refused.
constexpr int kManifestFormatVersion = 2;
constexpr int kOldestManifestFormatVersion = 1;
constexpr const char* kManifestName = "workarea.json";
constexpr const char* kVolumeName = "volume.vti";
constexpr const char* kTraceMaskName = "trace-mask.u8";

/// A line axis in file order, as `seis scan --json` prints it.
struct LineAxis {
    std::int64_t first = 0;
    std::int64_t last = 0;
    std::int64_t step = 1;
    std::int64_t count = 1;
};

struct SampleAxis {
    std::int64_t count = 0;
    double intervalUs = 0.0;
    double firstMs = 0.0;
    std::string unit = "ms";
};

struct Source {
    std::string path;  // absolute
    std::uint64_t size = 0;
    std::int64_t modificationTimeNs = 0;
    int inlineByte = 189;
    int crosslineByte = 193;
    int offsetByte = 37;
    std::string endian;  // as read: "big" or "little"
    int format = 1;      // sample format code used
    std::string endianOption = "auto";
    std::string formatOption = "auto";
};

struct VolumeFile {
    std::string path = kVolumeName;  // relative to the work area
    std::string array = "amplitude";
    std::uint64_t offset = 0;  // byte offset of the first sample in the file
    std::string dtype = "float32";
    std::string byteOrder = "little";
    /// Fastest first.
    std::array<std::string, 3> axes = {"sample", "crossline", "inline"};
};

struct Corner {
    std::int64_t inlineNumber;
    std::int64_t crosslineNumber;
    double x;
    double y;
};

/// Survey coordinates from an affine fit of every trace's CDP X/Y to its line numbers.
struct Coordinates {
    std::array<Corner, 4>
        corners{};  // (first il, first xl), (first il, last xl), (last, last), (last, first)
    /// Azimuth (degrees clockwise from north, +Y) of the direction of increasing crossline
    /// index along an inline.
    double rotationDeg = 0.0;
    double inlineSpacing = 0.0;     // distance between neighbouring inlines
    double crosslineSpacing = 0.0;  // distance between neighbouring crosslines
    double fitResidual = 0.0;       // RMS distance of the traces from the fitted grid
    std::string unit;  // of CDP X/Y: "m" or "ft" as the SEG-Y's byte 3255 says, "" unknown
};

struct Statistics {
    double min = 0.0;
    double max = 0.0;
    double mean = 0.0;
    double rms = 0.0;
    /// Percentile -> value, for 0.5, 1, 2, 98, 99, 99.5.
    std::vector<std::pair<double, double>> percentiles;
    std::uint64_t nonFinite = 0;   // NaN and infinities, left out of the statistics
    std::uint64_t overflowed = 0;  // values beyond float's range, stored as +-FLT_MAX
    std::uint64_t samples = 0;     // finite samples counted (missing traces excluded)
    /// The amplitude histogram's file (AmplitudeHistogram.h), relative to the work area; empty
    /// in work areas made before histograms were kept.
    std::string histogramPath;
};

/// What a work area holds: a survey converted from SEG-Y, or a grid interpolated from boreholes.
enum class WorkAreaKind { Seismic, Kriged };

/// A regular axis of a kriged grid, in the samples' own coordinates: node i at first + i * step.
struct GridAxis {
    std::string name;  // "x", "y" or "z"
    double first = 0.0;
    double step = 1.0;
    std::int64_t count = 1;
    std::string unit;  // the samples' unit ("m"), or empty when unknown
};

/// A further array beside the volume, in a .vti file of its own with the volume's shape.
struct ExtraArray {
    std::string name;          // "variance", "probability", ...
    std::string path;          // relative to the work area
    std::uint64_t offset = 0;  // byte offset of the first sample in the file
    std::string description;   // for the user
};

/// A formation of a kriged work area: the code the volume holds for it, in stratigraphic order.
struct Formation {
    int code = 0;
    std::string name;
    std::string colour;  // "#rrggbb" as the well store has it; empty: the scene's default
};

struct Manifest {
    int formatVersion = kManifestFormatVersion;
    WorkAreaKind kind = WorkAreaKind::Seismic;
    std::string created;  // UTC, ISO 8601
    Source source;        // for a kriged work area: the samples file (path, size, time)
    VolumeFile volume;
    // Seismic work areas: the line and sample axes.
    LineAxis inlines;
    LineAxis crosslines;
    SampleAxis samples;
    // Kriged work areas: the grid's axes x, y, z (fastest first), the arrays beside the estimate,
    // the formation table (indicator kriging or coded formations) and what was done, as a JSON
    // object in text (method, variogram, neighbourhood, fit, counts), written as it is.
    std::array<GridAxis, 3> grid;
    std::vector<ExtraArray> arrays;
    std::vector<Formation> formations;
    std::string krigingJson;
    std::optional<Coordinates> coordinates;
    std::uint64_t missingTraces = 0;
    std::uint64_t duplicateTraces = 0;           // left out: the first trace at a position is kept
    std::string traceMaskPath = kTraceMaskName;  // uint8 per trace, crossline fastest: 1 present
    Statistics statistics;
    /// A work area taken out of another (`seis export`): what it was taken from (the work area,
    /// the ranges), a JSON object in text written as it is; empty for one made from its source.
    std::string extractionJson;
    /// Where the volume file's header places the volume, as a format-2 manifest records it;
    /// nothing for version 1 (headerPlacement gives its header's). Writers leave it empty or set
    /// it to volumePlacement(): toJson writes volumePlacement() where it is empty.
    std::optional<VolumePlacement> placement;

    /// The volume's node counts, fastest first: (samples, crosslines, inlines) for a seismic
    /// work area, (x, y, z) for a kriged one.
    std::array<std::int64_t, 3> dims() const {
        if (kind == WorkAreaKind::Kriged) {
            return {grid[0].count, grid[1].count, grid[2].count};
        }
        return {samples.count, crosslines.count, inlines.count};
    }
    std::uint64_t sampleCount() const {
        const auto d = dims();
        return static_cast<std::uint64_t>(d[0]) * static_cast<std::uint64_t>(d[1]) *
               static_cast<std::uint64_t>(d[2]);
    }
};

std::string toJson(const Manifest& manifest);
/// A placement as the manifest's "placement" object (one line of JSON).
std::string placementJson(const VolumePlacement& placement);
/// Parses a manifest; throws WorkAreaError naming `origin` on malformed content.
Manifest manifestFromJson(const std::string& text, const std::string& origin);

/// Reads FOLDER/workarea.json. Throws WorkAreaError when it is missing or malformed.
Manifest readManifest(const std::string& folder);

/// Now in UTC, ISO 8601 ("2026-12-17T08:00:00Z"): a manifest's `created`.
std::string utcNow();

/// Percentiles the manifest records.
inline const std::array<double, 6> kPercentiles = {0.5, 1.0, 2.0, 98.0, 99.0, 99.5};

}  // namespace seisview::workarea
