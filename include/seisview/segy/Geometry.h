#pragma once
// The survey geometry read from the trace headers: which inline and crossline each trace sits at,
// how the traces are sorted, the line axes, and which grid positions are missing or doubled.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "seisview/segy/HeaderFields.h"
#include "seisview/segy/Progress.h"

namespace seisview::segy {

class SegyFile;

/// Where the line keys sit in each trace header (1-based bytes, 4-byte integers).
struct KeyBytes {
    int inlineByte = tracebyte::kInline;
    int crosslineByte = tracebyte::kCrossline;
    int offsetByte = tracebyte::kOffset;
};

enum class Sorting { Inline, Crossline, Unstructured };
const char* sortingName(Sorting sorting);

/// A line axis in file order: `first` is the line met first, `step` is negative when the line
/// numbers decrease.
struct LineAxis {
    std::int64_t first = 0;
    std::int64_t last = 0;
    std::int64_t step = 1;
    std::int64_t count = 1;

    /// Index of a line number on this axis, or -1 when it is not on it.
    std::int64_t indexOf(std::int64_t line) const;
    std::int64_t lineAt(std::int64_t index) const { return first + index * step; }
};

struct GridPosition {
    std::int64_t inlineNumber;
    std::int64_t crosslineNumber;
};

struct DuplicateTrace {
    std::int64_t trace;  // the later of the traces at the same position
    std::int64_t firstTrace;
    std::int64_t inlineNumber;
    std::int64_t crosslineNumber;
    std::int64_t offset;
};

struct Geometry {
    Sorting sorting = Sorting::Unstructured;
    std::string unstructuredReason;  // why no grid was found, for the user
    std::optional<LineAxis> inlines;
    std::optional<LineAxis> crosslines;
    /// Offsets per location: 1 for post-stack data, more for pre-stack gathers.
    std::int64_t offsets = 1;
    std::vector<std::int64_t> offsetValues;  // distinct offsets in file order, when pre-stack
    std::vector<GridPosition> missing;       // grid positions with no trace
    std::vector<DuplicateTrace> duplicates;  // traces at a position already taken
    std::int64_t traceCount = 0;

    bool structured() const { return sorting != Sorting::Unstructured; }
    bool prestack() const { return offsets > 1; }
    /// For a structured survey: the trace at each grid position (inline-major, crossline fastest,
    /// both in axis order), -1 where missing. Pre-stack: the first offset's trace.
    std::vector<std::int64_t> traceIndexGrid;
};

/// Thrown by inferGeometry when its progress callback returned false.
class ScanCancelled : public std::runtime_error {
  public:
    explicit ScanCancelled(const std::string& path);
};

/// Reads every trace header's keys through the map and infers the geometry. Throws SegyError when
/// a key byte lies outside the trace header. Reading the headers of a big file on disk is the
/// slow part (a page per trace): `progress` hears the fraction of them read, every few thousand
/// traces, from the calling thread; returning false stops the scan with ScanCancelled.
Geometry inferGeometry(const SegyFile& file, const KeyBytes& keys = {},
                       const Progress& progress = {});

/// The same inference over keys already read (one entry per trace), for tests and other sources.
Geometry inferGeometry(const std::vector<std::int32_t>& inlines,
                       const std::vector<std::int32_t>& crosslines,
                       const std::vector<std::int32_t>& offsets);

}  // namespace seisview::segy
