#pragma once
// Formation tops and well heads as files hold them: the intervals of a formation-top table (the
// Kimberlina form), a striplog depth table of one well (GemPy's .tops), and a well-head table;
// and the sampling of tops down each hole into kriging samples. The well store keeps exactly
// these rows; kriging samples them.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "seisview/borehole/Samples.h"

namespace seisview::borehole {

/// The name an empty formation takes in a top table: the rock below the last top.
inline constexpr const char* kBelowLastTop = "below_last_top";

/// One formation interval of one well, depths below the collar (positive down).
struct TopInterval {
    std::string well;
    double x = 0.0;
    double y = 0.0;
    double altitude = 0.0;  // the collar's elevation; a sample's z = altitude - depth
    std::string formation;  // never empty (kBelowLastTop where the file had none)
    double top = 0.0;
    std::optional<double> base;  // none: the last interval of a well whose depth is unknown
    std::int64_t line = 0;       // the file's line it was read from; 0 when none
};

/// Intervals in file order (a store returns them by well, then by depth).
struct TopsTable {
    std::string path;  // the file, or the store, they came from
    std::vector<TopInterval> intervals;
    std::uint64_t rows = 0;
    std::uint64_t skippedRows = 0;
    std::vector<std::string> notes;
    /// Formations' colours by name ("#rrggbb"), where the source keeps them (a well store).
    std::map<std::string, std::string> colours;
};

/// Reads a formation-top table: columns x, y, name, altitude, top, base, formation (others are
/// ignored, as the Kimberlina table's extra columns); an empty base is unknown. Bad rows are errors
/// naming file:line and the column, or skipped and counted with options.skipBadRows. Every interval
/// is kept, including those whose base is not below their top; sampleTops skips those.
TopsTable readTopsTable(const std::string& path, const ReadOptions& options = {});

/// The head of a well whose file gives no position (a striplog).
struct WellPosition {
    std::string name;
    double x = 0.0;
    double y = 0.0;
    double altitude = 0.0;
    std::optional<double> totalDepth;  // the last interval's base
};

/// Reads a striplog depth table of one well: a header naming a `top` (or `depth`) column and a
/// formation column (`formation`, `lith`, `comp lith`, `lithology` or `name`), one row per top,
/// depths increasing. Each interval's base is the next top; the last one's is the well's total
/// depth, or none. Tops out of order are an error naming the line.
TopsTable readStriplog(const std::string& path, const WellPosition& well,
                       const ReadOptions& options = {});

/// Tells striplogs apart from other tables: a top or depth column, a formation-like column, and
/// no x, y columns.
bool isStriplog(const std::string& path);

/// Samples each interval down its hole at options.spacing, the first half a spacing below each
/// top (top + spacing/2, then every spacing to the base); intervals whose base is not below their
/// top, or without a base, are skipped and counted. Formations are coded 1.. by the median top
/// depth of their sampled intervals (shallowest first, ties by name). Samples at the same x, y, z
/// are dropped but the first; then mergeCoincident runs with options.coincident. Formations take
/// their colours from table.colours.
SampleSet sampleTops(const TopsTable& table, const ReadOptions& options = {});

/// readTopsTable then sampleTops: a formation-top table as kriging samples.
SampleSet readFormationTops(const std::string& path, const ReadOptions& options = {});

/// A row of a well-head table.
struct WellHead {
    std::string name;
    double x = 0.0;
    double y = 0.0;
    std::optional<double> elevation;   // collar elevation
    std::optional<double> totalDepth;  // below the collar
    std::string crs;                   // the coordinate reference, as text; empty when not given
    std::int64_t line = 0;
};

struct WellHeadTable {
    std::string path;
    std::vector<WellHead> heads;
    std::uint64_t rows = 0;
    std::uint64_t skippedRows = 0;
    std::vector<std::string> notes;
};

/// Reads a well-head table: name (or well), x, y, and optionally elevation (or altitude, kb),
/// total_depth (or td), crs. Any other column is an error naming it. A name twice is an error
/// naming both lines. Bad rows as readTopsTable.
WellHeadTable readWellHeads(const std::string& path, const ReadOptions& options = {});

/// True for a table with name (or well), x and y columns but no z and no top: a well-head table.
bool isWellHeadTable(const std::string& path);

/// True for a table with altitude, top and base columns: a formation-top table.
bool isTopsTable(const std::string& path);

}  // namespace seisview::borehole
