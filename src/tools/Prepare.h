#pragma once
// Building a work area's whole derived cache, for `seis prepare` and `seis convert --prepare`.
// Internal to src/tools.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "Commands.h"

namespace seisview::tools {

/// One cache file: what it is, and whether it was built now or found current.
struct PreparedCache {
    std::string name;  // "quantized_copy", "min_max_grid", "level_1", ..., "slice_copy" (JSON)
    std::string what;  // for people: "quantised copy (16-bit)"
    std::string file;  // the cache file (a level's: its folder)
    bool built = false;
    /// Why it was built: "missing", "stale", "damaged", "stale or damaged"; why it was skipped.
    std::string reason;
    double seconds = 0.0;
    /// Not built, as the window would not build it: a copy larger than the memory budget.
    bool skipped = false;
};

struct Prepared {
    std::string path;  // the work area
    std::vector<PreparedCache> caches;
    double seconds = 0.0;
};

/// Makes the work area's derived cache current, as the window would on first use: the ray
/// caster's quantised copy and min-max grid with the window's defaults (RenderOptions: 16-bit,
/// blocks of 8; the volume's own skipped where they exceed `memoryBudget` bytes, 0: the ray
/// caster's default), each level of detail (its samples, quantised copy and grid), and the slice
/// copy. A progress bar on `err` when `console` is a terminal; Ctrl-C cancels. Throws, naming the
/// file, for a damaged work area (nothing is written into it), a cache that cannot be written,
/// or a cancel; every cache file is written whole or not at all.
Prepared prepareWorkArea(const std::string& folder, const Console& console, std::ostream& err,
                         std::uint64_t memoryBudget = 0);

/// "  slice copy   built (missing)  0.42 s  FILE" lines, one a cache.
void writePrepared(const Prepared& prepared, std::ostream& out);
nlohmann::ordered_json preparedJson(const Prepared& prepared);

}  // namespace seisview::tools
