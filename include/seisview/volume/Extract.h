#pragma once
// Part of a work area taken out as data: a sub-volume as SEG-Y, as VTK image data (.vti) or as a
// new work area, and a random line as a 2-D SEG-Y line. What `seis export` runs, and the window
// on a worker thread. The source is only read; every output is written under a temporary name and
// renamed into place, so an error or a cancel leaves nothing behind.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "seisview/volume/Section.h"
#include "seisview/volume/Volume.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/Manifest.h"

namespace seisview::volume {

/// A range, a node or a target refused, or an export that failed; the message names the option
/// or the file.
class ExtractError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// The progress callback cancelled; nothing was left on disk.
class ExtractCancelled : public ExtractError {
  public:
    using ExtractError::ExtractError;
};

/// Indices first..last (inclusive) along one axis.
struct IndexRange {
    std::int64_t first = 0;
    std::int64_t last = 0;
    std::int64_t count() const { return last - first + 1; }
};

/// Part of a volume: an inclusive index range per axis, fastest first (seismic: sample,
/// crossline, inline; kriged: x, y, z).
struct ExtractBox {
    std::array<IndexRange, 3> axes{};

    static ExtractBox whole(const Dims& dims);
    Dims dims() const { return {axes[0].count(), axes[1].count(), axes[2].count()}; }
    /// Whether every range is non-empty and inside `dims`.
    bool within(const Dims& dims) const;
};

/// A closed range as a user gives it, in survey units, its ends in either order.
struct Range {
    double from = 0.0;
    double to = 0.0;
};

/// Parses "A:B" (or "A", a range of one value) given to `option` ("--inlines"). Throws
/// std::invalid_argument naming the option for anything else.
Range parseRange(const std::string& option, const std::string& text);

/// What a user asked for, by option; an absent range is the whole axis.
struct ExtractRanges {
    std::optional<Range> inlines;     // seismic: inline numbers
    std::optional<Range> crosslines;  // seismic: crossline numbers
    std::optional<Range> times;       // seismic: the survey's time unit (manifest samples.unit)
    std::optional<Range> x;           // kriged: grid coordinates
    std::optional<Range> y;
    std::optional<Range> z;
};

/// The box holding every node whose line number, time or grid coordinate lies in the ranges.
/// Throws ExtractError naming the option: the other kind's option (--x on a seismic work area,
/// --inlines on a kriged one), a range with an end outside the survey (the message gives the
/// survey's range), a line number that is not a whole number, a range that holds no node.
ExtractBox extractBox(const workarea::Manifest& manifest, const ExtractRanges& ranges);

/// A random line's node as a user gives it: line numbers (fractions lie between lines).
struct LineNode {
    double inlineNumber = 0.0;
    double crosslineNumber = 0.0;
};

/// Parses "IL,XL:IL,XL[:IL,XL...]" given to `option`. Throws std::invalid_argument naming the
/// option.
std::vector<LineNode> parseRandomLine(const std::string& option, const std::string& text);

/// The nodes as index points of a seismic work area's volume (sample 0, crossline index, inline
/// index), for randomLineSection. Throws ExtractError for a kriged work area, no nodes, or a node
/// outside the survey (naming it and the survey's lines).
std::vector<IndexPoint> randomLineNodes(const workarea::Manifest& manifest,
                                        const std::vector<LineNode>& nodes);

/// Fraction done in [0, 1], from the exporting thread; returning false cancels (ExtractCancelled).
using ExtractProgress = std::function<bool(double)>;

struct ExtractOptions {
    bool overwrite = false;  // replace an existing output (never the source or a file in it)
};

struct ExtractResult {
    std::string path;             // what was written, absolute
    std::int64_t traces = 0;      // traces (columns of a kriged grid) written
    std::int64_t deadTraces = 0;  // of those, where the survey had no trace
    std::int64_t samples = 0;     // per trace
    std::vector<std::string> warnings;
};

/// The box of a seismic work area as a SEG-Y file, inline by inline in the source's order:
/// standard headers whatever the source was (docs/formats.md, "SEG-Y as seisview writes it"),
/// dead traces where the survey had none. Throws ExtractError for a kriged work area (a grid in
/// map coordinates with z up is no SEG-Y survey), an existing target without `overwrite`, a
/// target inside the source, a sampling the headers cannot hold, I/O errors.
ExtractResult extractToSegy(const OpenWorkArea& source, const ExtractBox& box,
                            const std::string& target, const ExtractOptions& options = {},
                            const ExtractProgress& progress = {});

/// The box's volume (a kriged work area: its estimate) as one VTK XML ImageData file, in the
/// work area's own volume format, placed as a work area of this format places its volume
/// (workarea::volumePlacement): seismic on the map (its first trace at its CDP X/Y, time down;
/// in line numbers without coordinates), kriged in grid coordinates, whatever the source's
/// format. Missing traces hold 0, as in the work area.
ExtractResult extractToVti(const OpenWorkArea& source, const ExtractBox& box,
                           const std::string& target, const ExtractOptions& options = {},
                           const ExtractProgress& progress = {});

/// The box as a new work area of the same kind (a kriged one with every array), through the work
/// area writer, in this seisview's format: axes, coordinates corners, placement (its origin the
/// part's first trace), trace mask and statistics of the part, the source's provenance kept and
/// `extracted_from` naming the source work area and the box.
ExtractResult extractToWorkArea(const OpenWorkArea& source, const ExtractBox& box,
                                const std::string& target, const ExtractOptions& options = {},
                                const ExtractProgress& progress = {});

/// A random line through `nodes` (line numbers) as a 2-D SEG-Y line over samples `samples`
/// (indices): the columns of randomLineSection, each trace interpolated between the four
/// surrounding traces by sampleSection, carrying the CDP X/Y of its own position and the nearest
/// inline and crossline numbers; a dead trace where a surrounding trace is missing. Throws as
/// randomLineNodes and extractToSegy do.
ExtractResult extractRandomLine(const OpenWorkArea& source, const std::vector<LineNode>& nodes,
                                const IndexRange& samples, const std::string& target,
                                const ExtractOptions& options = {},
                                const ExtractProgress& progress = {});

/// What an output path asks for: SEG-Y (.sgy, .segy), a .vti file, or a work area (a folder
/// that exists, or a name without an extension). Throws ExtractError for another extension.
enum class ExportKind { Segy, Vti, WorkArea };
ExportKind exportKindOf(const std::string& target);

}  // namespace seisview::volume
