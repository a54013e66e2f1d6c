// The files the well store imports, read into wells (WellStore.h, readImportSource).
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <unordered_map>

#include "seisview/borehole/Tops.h"
#include "seisview/wells/WellStore.h"

namespace seisview::wells {
namespace {

// The shortest text that reads back as the same double.
std::string shortest(double v) {
    for (int digits = 6; digits < 17; ++digits) {
        std::ostringstream s;
        s.precision(digits);
        s << v;
        if (std::stod(s.str()) == v) {
            return s.str();
        }
    }
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

std::string positionText(const borehole::TopInterval& in) {
    return "(" + shortest(in.x) + ", " + shortest(in.y) + ", altitude " + shortest(in.altitude) +
           ")";
}

/// A formation-top table's intervals as wells, in the order they first appear; every row of a
/// well must give the same position.
ImportData fromTopsTable(const borehole::TopsTable& table, bool hasPosition,
                         const std::optional<double>& totalDepth) {
    ImportData data;
    data.source = table.path;
    data.rows = table.rows;
    data.skippedRows = table.skippedRows;
    data.notes = table.notes;
    std::unordered_map<std::string, std::size_t> index;
    std::vector<const borehole::TopInterval*> first;
    for (const auto& in : table.intervals) {
        const auto [it, added] = index.emplace(in.well, data.wells.size());
        if (added) {
            ImportWell well;
            well.header.name = in.well;
            well.header.x = in.x;
            well.header.y = in.y;
            if (hasPosition) {
                well.header.elevation = in.altitude;
            }
            well.header.totalDepth = totalDepth;
            well.hasPosition = hasPosition;
            well.replaceTops = true;
            data.wells.push_back(std::move(well));
            first.push_back(&in);
        } else if (hasPosition) {
            const auto& f = *first[it->second];
            if (f.x != in.x || f.y != in.y || f.altitude != in.altitude) {
                throw borehole::BoreholeError(
                    table.path, in.line,
                    "well '" + in.well + "' is at " + positionText(in) + " here but at " +
                        positionText(f) + " on line " + std::to_string(f.line) +
                        " (the store keeps vertical wells: one position per well)");
            }
        }
        data.wells[it->second].tops.push_back({in.formation, in.top, in.base});
    }
    return data;
}

/// A samples CSV's samples as values down wells: by its well column, or by exact x, y.
ImportData fromSamples(const borehole::SampleSet& set, const std::string& path) {
    ImportData data;
    data.source = path;
    data.rows = set.rows;
    data.skippedRows = set.skippedRows;
    data.notes = set.notes;
    const std::string stem = std::filesystem::path(path).stem().string();
    std::unordered_map<std::string, std::size_t> index;
    std::map<int, std::string> formationName;
    for (const auto& f : set.formations) {
        formationName[f.code] = f.name;
    }
    for (const auto& s : set.samples) {
        const std::string name = s.well >= 0 ? set.wells[static_cast<std::size_t>(s.well)]
                                             : stem + "@" + shortest(s.x) + "_" + shortest(s.y);
        const auto [it, added] = index.emplace(name, data.wells.size());
        if (added) {
            ImportWell well;
            well.header.name = name;
            well.header.x = s.x;
            well.header.y = s.y;
            well.positionForNewOnly = true;  // a log's first sample never moves a stored collar
            data.wells.push_back(std::move(well));
        }
        ValueRecord v;
        v.x = s.x;
        v.y = s.y;
        v.z = s.z;
        v.property = set.valueName;
        if (set.categorical()) {
            v.formation = formationName.at(static_cast<int>(s.value));
        } else {
            v.value = s.value;
        }
        data.wells[it->second].values.push_back(std::move(v));
    }
    return data;
}

ImportData fromHeads(const borehole::WellHeadTable& table) {
    ImportData data;
    data.source = table.path;
    data.rows = table.rows;
    data.skippedRows = table.skippedRows;
    data.notes = table.notes;
    for (const auto& head : table.heads) {
        ImportWell well;
        well.header = {head.name, head.x, head.y, head.elevation, head.crs, head.totalDepth};
        data.wells.push_back(std::move(well));
    }
    return data;
}

}  // namespace

ImportData readImportSource(const std::string& path, const SourceOptions& given) {
    // The store keeps every row the file has: samples at one point are merged when kriged.
    SourceOptions options = given;
    options.read.coincident = borehole::CoincidentPolicy::Keep;
    ImportData data;
    if (borehole::isTopsTable(path)) {
        data = fromTopsTable(borehole::readTopsTable(path, options.read), true, std::nullopt);
    } else if (borehole::isStriplog(path)) {
        borehole::WellPosition position;
        if (options.striplogWell) {
            position = *options.striplogWell;
        }
        if (options.striplogTotalDepth) {
            position.totalDepth = options.striplogTotalDepth;
        }
        position.name =
            !options.striplogName.empty()
                ? options.striplogName
                : (!position.name.empty() ? position.name
                                          : std::filesystem::path(path).stem().string());
        data = fromTopsTable(borehole::readStriplog(path, position, options.read),
                             options.striplogWell.has_value(), position.totalDepth);
    } else if (borehole::isWellHeadTable(path)) {
        data = fromHeads(borehole::readWellHeads(path, options.read));
    } else {
        data = fromSamples(borehole::readSampleCsv(path, options.read), path);
    }
    if (!options.crs.empty()) {
        for (auto& well : data.wells) {
            well.header.crs = options.crs;
        }
    }
    return data;
}

}  // namespace seisview::wells
