// Formation tops and well heads read from files, and tops sampled down each hole (Tops.h).
#include "seisview/borehole/Tops.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "Csv.h"

namespace seisview::borehole {
using namespace csv;
namespace {

std::string rowFieldCount(const Row& row, const Header& header) {
    return "has " + std::to_string(row.fields.size()) + " fields, the header has " +
           std::to_string(header.keys.size());
}

/// The first of `keys` the header has, -1 when none.
int findAny(const Header& header, const std::string& path,
            std::initializer_list<const char*> keys) {
    for (const char* key : keys) {
        const int column = header.find(path, key);
        if (column >= 0) {
            return column;
        }
    }
    return -1;
}

Header headerOf(const std::string& path) {
    CsvReader reader(path);
    Row row;
    Header header;
    if (reader.next(row)) {
        for (const auto& field : row.fields) {
            header.names.push_back(headerName(field));
            header.keys.push_back(lower(header.names.back()));
        }
    }
    return header;
}

// Thicker than any borehole is deep (in m or ft alike).
constexpr double kThickestInterval = 1e5;
constexpr std::initializer_list<const char*> kStriplogFormation = {"formation", "comp lith", "lith",
                                                                   "lithology", "name"};

}  // namespace

TopsTable readTopsTable(const std::string& path, const ReadOptions& options) {
    CsvReader reader(path);
    const Header header = readHeader(reader, path);
    TopsTable table;
    table.path = path;

    const char* required[] = {"x", "y", "name", "altitude", "top", "base", "formation"};
    int column[7];
    std::string missing;
    for (int i = 0; i < 7; ++i) {
        column[i] = header.find(path, required[i]);
        if (column[i] < 0) {
            missing += (missing.empty() ? "" : ", ") + std::string(required[i]);
        }
    }
    if (!missing.empty()) {
        throw BoreholeError(path, header.line,
                            "not a formation-top table: no " + missing + " column");
    }
    const int ix = column[0], iy = column[1], iname = column[2], ialtitude = column[3],
              itop = column[4], ibase = column[5], iformation = column[6];

    BadRows bad(path, options.skipBadRows);
    Row row;
    std::string why;
    while (reader.next(row)) {
        ++table.rows;
        if (row.fields.size() != header.keys.size()) {
            bad.add(row.line, rowFieldCount(row, header));
            continue;
        }
        TopInterval in;
        in.line = row.line;
        double base = 0.0;
        bool good = true;
        const std::pair<int, double*> numbers[] = {
            {ix, &in.x}, {iy, &in.y}, {ialtitude, &in.altitude}, {itop, &in.top}};
        for (const auto& [c, target] : numbers) {
            if (good && !parseNumber(row.fields[c], *target, why)) {
                bad.add(row.line, header.names[c] + " " + why);
                good = false;
            }
        }
        // An empty base is unknown (a well's last interval when its depth is not known).
        if (good && !trim(row.fields[ibase]).empty()) {
            if (parseNumber(row.fields[ibase], base, why)) {
                in.base = base;
            } else {
                bad.add(row.line, header.names[ibase] + " " + why);
                good = false;
            }
        }
        if (!good) {
            continue;
        }
        in.well = std::string(trim(row.fields[iname]));
        if (in.well.empty()) {
            bad.add(row.line, header.names[iname] + " is empty");
            continue;
        }
        // The recipe's read.csv reads "NA" as missing, and missing is below the last top.
        in.formation = std::string(trim(row.fields[iformation]));
        if (in.formation.empty() || in.formation == "NA") {
            in.formation = kBelowLastTop;
        }
        table.intervals.push_back(std::move(in));
    }
    bad.record(table.skippedRows, table.notes);
    if (table.intervals.empty()) {
        throw BoreholeError(
            path, 0,
            table.rows == 0 ? std::string("no data rows") : "no good data rows: " + bad.summary());
    }
    return table;
}

TopsTable readStriplog(const std::string& path, const WellPosition& well,
                       const ReadOptions& options) {
    CsvReader reader(path);
    const Header header = readHeader(reader, path);
    TopsTable table;
    table.path = path;
    const int itop = findAny(header, path, {"top", "depth"});
    const int iformation = findAny(header, path, kStriplogFormation);
    if (itop < 0 || iformation < 0) {
        throw BoreholeError(path, header.line,
                            "not a striplog: it needs a top (or depth) column and a formation "
                            "(or lith) column");
    }
    if (header.keys.size() != 2) {
        throw BoreholeError(path, header.line,
                            "a striplog has two columns, a top and a formation; this header has " +
                                std::to_string(header.keys.size()));
    }
    if (well.name.empty()) {
        throw BoreholeError(path, 0, "the well of a striplog needs a name");
    }
    BadRows bad(path, options.skipBadRows);
    Row row;
    std::string why;
    std::int64_t previousLine = 0;
    while (reader.next(row)) {
        ++table.rows;
        if (row.fields.size() != header.keys.size()) {
            bad.add(row.line, rowFieldCount(row, header));
            continue;
        }
        TopInterval in;
        in.line = row.line;
        in.well = well.name;
        in.x = well.x;
        in.y = well.y;
        in.altitude = well.altitude;
        if (!parseNumber(row.fields[itop], in.top, why)) {
            bad.add(row.line, header.names[itop] + " " + why);
            continue;
        }
        in.formation = std::string(trim(row.fields[iformation]));
        if (in.formation.empty()) {
            bad.add(row.line, header.names[iformation] + " is empty");
            continue;
        }
        if (!table.intervals.empty() && in.top < table.intervals.back().top) {
            // Not a bad row to skip: the depths of the ones around it would be wrong.
            throw BoreholeError(path, row.line,
                                "the top is above the one before it (line " +
                                    std::to_string(previousLine) +
                                    "): a striplog lists its tops from the collar down");
        }
        previousLine = row.line;
        table.intervals.push_back(std::move(in));
    }
    bad.record(table.skippedRows, table.notes);
    if (table.intervals.empty()) {
        throw BoreholeError(
            path, 0,
            table.rows == 0 ? std::string("no data rows") : "no good data rows: " + bad.summary());
    }
    for (std::size_t i = 0; i + 1 < table.intervals.size(); ++i) {
        table.intervals[i].base = table.intervals[i + 1].top;
    }
    if (well.totalDepth) {
        if (*well.totalDepth < table.intervals.back().top) {
            throw BoreholeError(path, table.intervals.back().line,
                                "the last top lies below the well's total depth");
        }
        table.intervals.back().base = *well.totalDepth;
    }
    return table;
}

bool isStriplog(const std::string& path) {
    const Header header = headerOf(path);
    bool formation = false;
    for (const char* key : kStriplogFormation) {
        formation = formation || header.has(key);
    }
    return (header.has("top") || header.has("depth")) && formation && !header.has("x") &&
           !header.has("y");
}

bool isWellHeadTable(const std::string& path) {
    const Header header = headerOf(path);
    return (header.has("name") || header.has("well")) && header.has("x") && header.has("y") &&
           !header.has("z") && !header.has("top");
}

bool isTopsTable(const std::string& path) {
    return headerOf(path).formationTops();
}

WellHeadTable readWellHeads(const std::string& path, const ReadOptions& options) {
    CsvReader reader(path);
    const Header header = readHeader(reader, path);
    const int iname = findAny(header, path, {"name", "well"});
    const int ix = header.find(path, "x");
    const int iy = header.find(path, "y");
    if (iname < 0 || ix < 0 || iy < 0) {
        throw BoreholeError(path, header.line,
                            "not a well-head table: it needs name (or well), x and y columns");
    }
    const int ielevation = findAny(header, path, {"elevation", "altitude", "kb"});
    const int idepth = findAny(header, path, {"total_depth", "td"});
    const int icrs = header.find(path, "crs");
    std::string unknown;
    for (int c = 0; c < static_cast<int>(header.keys.size()); ++c) {
        if (c != iname && c != ix && c != iy && c != ielevation && c != idepth && c != icrs) {
            unknown += (unknown.empty() ? "" : ", ") + csv::quoted(header.names[c]);
        }
    }
    if (!unknown.empty()) {
        throw BoreholeError(path, header.line,
                            "unknown column " + unknown +
                                " (a well-head table has name, x, y, elevation, total_depth, crs)");
    }
    BadRows bad(path, options.skipBadRows);
    WellHeadTable table;
    table.path = path;
    std::vector<WellHead>& heads = table.heads;
    std::unordered_map<std::string, std::int64_t> seen;
    Row row;
    std::string why;
    while (reader.next(row)) {
        ++table.rows;
        if (row.fields.size() != header.keys.size()) {
            bad.add(row.line, rowFieldCount(row, header));
            continue;
        }
        WellHead head;
        head.line = row.line;
        head.name = std::string(trim(row.fields[iname]));
        if (head.name.empty()) {
            bad.add(row.line, header.names[iname] + " is empty");
            continue;
        }
        bool good = true;
        for (const auto& [c, target] : {std::pair<int, double*>{ix, &head.x}, {iy, &head.y}}) {
            if (good && !parseNumber(row.fields[c], *target, why)) {
                bad.add(row.line, header.names[c] + " " + why);
                good = false;
            }
        }
        // Elevation and total depth may be left empty: unknown.
        for (const auto& [c, target] :
             {std::pair<int, std::optional<double>*>{ielevation, &head.elevation},
              {idepth, &head.totalDepth}}) {
            if (!good || c < 0 || trim(row.fields[c]).empty()) {
                continue;
            }
            double v = 0.0;
            if (!parseNumber(row.fields[c], v, why)) {
                bad.add(row.line, header.names[c] + " " + why);
                good = false;
            } else {
                *target = v;
            }
        }
        if (!good) {
            continue;
        }
        if (icrs >= 0) {
            head.crs = std::string(trim(row.fields[icrs]));
        }
        const auto [it, added] = seen.emplace(head.name, row.line);
        if (!added) {
            throw BoreholeError(path, row.line,
                                "well " + csv::quoted(head.name) + " is already at line " +
                                    std::to_string(it->second));
        }
        heads.push_back(std::move(head));
    }
    bad.record(table.skippedRows, table.notes);
    if (heads.empty()) {
        throw BoreholeError(path, 0,
                            table.rows == 0 ? std::string("no well heads")
                                            : "no good well heads: " + bad.summary());
    }
    return table;
}

SampleSet sampleTops(const TopsTable& table, const ReadOptions& options) {
    const std::string& path = table.path;
    if (!std::isfinite(options.spacing) || options.spacing <= 0.0) {
        throw BoreholeError(path, 0, "the sample spacing must be a positive number");
    }
    SampleSet set;
    set.path = path;
    set.valueName = "formation";
    set.rows = table.rows;
    set.skippedRows = table.skippedRows;
    set.notes = table.notes;

    // Only intervals with a base below their top are sampled and order the formations.
    std::vector<const TopInterval*> intervals;
    std::vector<int> formationOf;
    std::unordered_map<std::string, int> formationIndex;
    std::vector<std::string> formationNames;
    std::uint64_t notBelow = 0;
    std::uint64_t noBase = 0;
    std::int64_t firstNotBelow = 0;
    for (const auto& in : table.intervals) {
        if (!in.base) {
            ++noBase;
            continue;
        }
        if (!(*in.base > in.top)) {
            if (notBelow++ == 0) {
                firstNotBelow = in.line;
            }
            continue;
        }
        intervals.push_back(&in);
        formationOf.push_back(internName(formationIndex, formationNames, in.formation));
    }
    if (notBelow > 0) {
        set.notes.push_back(
            std::to_string(notBelow) + (notBelow == 1 ? " interval" : " intervals") +
            " skipped: base not below top" +
            (firstNotBelow > 0 ? " (first at line " + std::to_string(firstNotBelow) + ")"
                               : std::string()));
    }
    if (noBase > 0) {
        set.notes.push_back(std::to_string(noBase) + (noBase == 1 ? " interval" : " intervals") +
                            " skipped: no base (the last of a well whose total depth is unknown)");
    }
    if (intervals.empty()) {
        throw BoreholeError(path, 0,
                            table.rows == 0 && table.intervals.empty()
                                ? std::string("no data rows")
                                : std::string("no intervals with a base below the top"));
    }

    // Stratigraphic order: the median top depth of each formation, shallowest first.
    std::vector<std::vector<double>> tops(formationNames.size());
    for (std::size_t i = 0; i < intervals.size(); ++i) {
        tops[static_cast<std::size_t>(formationOf[i])].push_back(intervals[i]->top);
    }
    std::vector<double> medians;
    for (auto& t : tops) {
        medians.push_back(rMedian(std::move(t)));
    }
    const auto code = codeFormations(set, formationNames, medians, /*descending=*/false);
    for (auto& f : set.formations) {
        const auto colour = table.colours.find(f.name);
        if (colour != table.colours.end()) {
            f.colour = colour->second;
        }
    }

    const double half = options.spacing / 2.0;
    std::unordered_map<std::string, int> wellIndex;
    for (std::size_t i = 0; i < intervals.size(); ++i) {
        const TopInterval& in = *intervals[i];
        const double from = in.top + half;
        if (from > *in.base) {
            continue;
        }
        // No formation is that thick: a mistyped top or base would ask for millions of samples.
        if (*in.base - in.top > kThickestInterval) {
            std::ostringstream why;
            why.precision(10);
            why << "the interval from " << in.top << " to " << *in.base
                << " is thicker than 100 km: a mistyped top or base?";
            throw BoreholeError(path, in.line, why.str());
        }
        if ((*in.base - from) / options.spacing > 1e8) {
            throw BoreholeError(path, in.line, "the sample spacing is too small for this interval");
        }
        const int well = internName(wellIndex, set.wells, in.well);
        for (double depth : rSeq(from, *in.base, options.spacing)) {
            Sample s;
            s.x = in.x;
            s.y = in.y;
            s.z = in.altitude - depth;
            s.value = code[static_cast<std::size_t>(formationOf[i])];
            s.well = well;
            s.line = in.line;
            set.samples.push_back(s);
        }
    }
    if (set.samples.empty()) {
        throw BoreholeError(path, 0, "no interval is long enough for a sample");
    }
    // The recipe's !duplicated(x, y, z): the first sample at a point stays, whatever its formation.
    const std::uint64_t mergedBefore = set.mergedSamples;
    const std::size_t notesBefore = set.notes.size();
    mergeCoincident(set, CoincidentPolicy::First, 0.0);
    if (set.mergedSamples > mergedBefore) {
        const std::uint64_t dropped = set.mergedSamples - mergedBefore;
        set.notes.resize(notesBefore);
        set.notes.push_back(std::to_string(dropped) + (dropped == 1 ? " sample" : " samples") +
                            " at the same x, y, z as an earlier one dropped");
    }
    mergeCoincident(set, options.coincident, options.coincidentTolerance);
    return set;
}

SampleSet readFormationTops(const std::string& path, const ReadOptions& options) {
    if (!std::isfinite(options.spacing) || options.spacing <= 0.0) {
        throw BoreholeError(path, 0, "the sample spacing must be a positive number");
    }
    return sampleTops(readTopsTable(path, options), options);
}

}  // namespace seisview::borehole
