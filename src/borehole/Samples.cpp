// Borehole samples read from CSV files of samples, and coincident samples merged (Samples.h).
#include "seisview/borehole/Samples.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "Csv.h"
#include "seisview/borehole/Tops.h"

namespace seisview::borehole {
using namespace csv;
namespace {

std::string describe(const Sample& s, std::size_t index) {
    return s.line > 0 ? "line " + std::to_string(s.line) : "sample " + std::to_string(index + 1);
}

std::string formationName(const SampleSet& set, double code) {
    for (const auto& f : set.formations) {
        if (f.code == code) {
            return f.name;
        }
    }
    std::ostringstream s;
    s << "code " << code;
    return s.str();
}

std::string point(const Sample& s) {
    std::ostringstream out;
    out.precision(10);
    out << "(" << s.x << ", " << s.y << ", " << s.z << ")";
    return out.str();
}

struct CellKey {
    std::int64_t i, j, k;
    bool operator==(const CellKey& o) const { return i == o.i && j == o.j && k == o.k; }
};
struct CellHash {
    std::size_t operator()(const CellKey& c) const {
        std::uint64_t h = 1469598103934665603ULL;
        for (std::int64_t v : {c.i, c.j, c.k}) {
            h = (h ^ static_cast<std::uint64_t>(v)) * 1099511628211ULL;
            h ^= h >> 29;
        }
        return static_cast<std::size_t>(h);
    }
};

std::int64_t exactBits(double v) {
    if (v == 0.0) {
        v = 0.0;  // -0 and +0 are one point (as R's duplicated() has it)
    }
    std::int64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    return bits;
}

}  // namespace

void mergeCoincident(SampleSet& set, CoincidentPolicy policy, double tolerance) {
    if (policy == CoincidentPolicy::Keep) {
        return;
    }
    if (!std::isfinite(tolerance) || tolerance < 0.0) {
        throw BoreholeError(set.path, 0, "the coincidence tolerance must be a number >= 0");
    }
    const bool exact = tolerance == 0.0;
    // Cells at least the tolerance wide; wider where coordinates / tolerance would overflow.
    double cell = tolerance;
    if (!exact) {
        double largest = 0.0;
        for (const auto& s : set.samples) {
            largest = std::max({largest, std::abs(s.x), std::abs(s.y), std::abs(s.z)});
        }
        cell = std::max(cell, largest * 0x1p-50);
    }
    auto keyOf = [&](const Sample& s) {
        if (exact) {
            return CellKey{exactBits(s.x), exactBits(s.y), exactBits(s.z)};
        }
        return CellKey{static_cast<std::int64_t>(std::floor(s.x / cell)),
                       static_cast<std::int64_t>(std::floor(s.y / cell)),
                       static_cast<std::int64_t>(std::floor(s.z / cell))};
    };
    auto near = [&](const Sample& a, const Sample& b) {
        return std::abs(a.x - b.x) <= tolerance && std::abs(a.y - b.y) <= tolerance &&
               std::abs(a.z - b.z) <= tolerance;
    };

    std::unordered_map<CellKey, std::vector<std::size_t>, CellHash> grid;  // kept, by cell
    std::vector<Sample> kept;
    std::vector<double> sum;
    std::vector<std::uint32_t> count;
    kept.reserve(set.samples.size());
    std::uint64_t merged = 0;
    const bool categorical = set.categorical();

    for (std::size_t n = 0; n < set.samples.size(); ++n) {
        const Sample& s = set.samples[n];
        const CellKey key = keyOf(s);
        // The earliest kept sample within the tolerance, so the result follows file order.
        std::size_t match = kept.size();
        auto look = [&](const CellKey& c) {
            const auto it = grid.find(c);
            if (it == grid.end()) {
                return;
            }
            for (std::size_t k : it->second) {
                if (k < match && near(kept[k], s)) {
                    match = k;
                }
            }
        };
        if (exact) {
            look(key);
        } else {
            for (std::int64_t di = -1; di <= 1; ++di) {
                for (std::int64_t dj = -1; dj <= 1; ++dj) {
                    for (std::int64_t dk = -1; dk <= 1; ++dk) {
                        look({key.i + di, key.j + dj, key.k + dk});
                    }
                }
            }
        }
        if (match == kept.size()) {
            grid[key].push_back(kept.size());
            kept.push_back(s);
            sum.push_back(s.value);
            count.push_back(1);
            continue;
        }
        const Sample& first = kept[match];
        if (policy == CoincidentPolicy::Fail) {
            throw BoreholeError(set.path, s.line,
                                "sample at " + point(s) + " coincides with the one at " +
                                    describe(first, match) + " " + point(first));
        }
        if (policy == CoincidentPolicy::Mean) {
            if (categorical && s.value != first.value) {
                throw BoreholeError(set.path, s.line,
                                    "formations " + quoted(formationName(set, s.value)) + " and " +
                                        quoted(formationName(set, first.value)) + " (" +
                                        describe(first, match) + ") at one point " + point(s));
            }
            sum[match] += s.value;
            ++count[match];
        }
        ++merged;
    }
    if (merged == 0) {
        return;
    }
    if (policy == CoincidentPolicy::Mean && !categorical) {
        for (std::size_t k = 0; k < kept.size(); ++k) {
            if (count[k] > 1) {
                kept[k].value = sum[k] / count[k];
            }
        }
    }
    std::ostringstream note;
    note << merged << " coincident " << (merged == 1 ? "sample" : "samples");
    if (policy == CoincidentPolicy::Mean) {
        note << (categorical ? " of the same formation merged" : " merged, values averaged");
    } else {
        note << " dropped, the first at each point kept";
    }
    if (!exact) {
        note << " (tolerance " << tolerance << ")";
    }
    set.notes.push_back(note.str());
    set.mergedSamples += merged;
    set.samples = std::move(kept);
}

void codeFormationsByElevation(SampleSet& set, const std::vector<std::string>& names) {
    std::vector<std::vector<double>> zs(names.size());
    for (const auto& s : set.samples) {
        zs.at(static_cast<std::size_t>(s.value)).push_back(s.z);
    }
    std::vector<double> medians;
    for (auto& z : zs) {
        medians.push_back(z.empty() ? -HUGE_VAL : rMedian(std::move(z)));
    }
    const auto code = codeFormations(set, names, medians, /*descending=*/true);
    for (auto& s : set.samples) {
        s.value = code[static_cast<std::size_t>(s.value)];
    }
}

SampleSet readSampleCsv(const std::string& path, const ReadOptions& options) {
    CsvReader reader(path);
    const Header header = readHeader(reader, path);
    SampleSet set;
    set.path = path;

    const int ix = header.find(path, "x");
    const int iy = header.find(path, "y");
    const int iz = header.find(path, "z");
    std::string missing;
    const std::pair<int, const char*> xyz[] = {{ix, "x"}, {iy, "y"}, {iz, "z"}};
    for (const auto& [column, name] : xyz) {
        if (column < 0) {
            missing += (missing.empty() ? "" : ", ") + std::string(name);
        }
    }
    if (!missing.empty()) {
        throw BoreholeError(path, header.line, "no " + missing + " column in the header");
    }
    int iwell = header.find(path, "well");
    if (iwell < 0) {
        iwell = header.find(path, "name");
    }
    int ivalue = header.find(path, "value");
    const int iformation = header.find(path, "formation");
    if (ivalue >= 0 && iformation >= 0) {
        throw BoreholeError(path, header.line,
                            "both a value and a formation column: a samples file has one");
    }
    auto used = [&](int c) { return c == ix || c == iy || c == iz || c == iwell; };
    const int columns = static_cast<int>(header.keys.size());
    if (ivalue < 0 && iformation < 0) {
        // Neither named: the first other column (the fourth in x, y, z, v) holds the values.
        for (int c = 0; c < columns && ivalue < 0; ++c) {
            if (!used(c)) {
                ivalue = c;
            }
        }
        if (ivalue < 0) {
            throw BoreholeError(path, header.line,
                                "no value column: name one value or formation, or add a fourth");
        }
    }
    const int idata = ivalue >= 0 ? ivalue : iformation;
    std::string unknown;
    int unknownCount = 0;
    for (int c = 0; c < columns; ++c) {
        if (!used(c) && c != idata) {
            unknown += (unknown.empty() ? "" : ", ") + quoted(header.names[c]);
            ++unknownCount;
        }
    }
    if (!unknown.empty()) {
        throw BoreholeError(path, header.line,
                            (unknownCount == 1 ? "unknown column " : "unknown columns ") + unknown +
                                (header.formationTops()
                                     ? " (this is a formation-top table: read it with readSamples)"
                                     : " (a samples file has x, y, z, value or formation, and "
                                       "well or name)"));
    }
    set.valueName = ivalue >= 0 ? header.names[ivalue] : std::string("formation");

    BadRows bad(path, options.skipBadRows);
    std::unordered_map<std::string, int> wellIndex;
    std::unordered_map<std::string, int> formationIndex;
    std::vector<std::string> formationNames;
    Row row;
    std::string why;
    while (reader.next(row)) {
        ++set.rows;
        if (row.fields.size() != header.keys.size()) {
            bad.add(row.line, "has " + std::to_string(row.fields.size()) +
                                  " fields, the header has " + std::to_string(header.keys.size()));
            continue;
        }
        Sample s;
        s.line = row.line;
        bool good = true;
        const std::pair<int, double*> numbers[] = {
            {ix, &s.x}, {iy, &s.y}, {iz, &s.z}, {ivalue, &s.value}};
        for (const auto& [column, target] : numbers) {
            if (column >= 0 && good && !parseNumber(row.fields[column], *target, why)) {
                bad.add(row.line, header.names[column] + " " + why);
                good = false;
            }
        }
        if (!good) {
            continue;
        }
        // Text columns: names, so an empty one is a missing field.
        std::string formation;
        if (iformation >= 0) {
            formation = std::string(trim(row.fields[iformation]));
            if (formation.empty()) {
                bad.add(row.line, header.names[iformation] + " is empty");
                continue;
            }
        }
        if (iwell >= 0) {
            const std::string well(trim(row.fields[iwell]));
            if (well.empty()) {
                bad.add(row.line, header.names[iwell] + " is empty");
                continue;
            }
            s.well = internName(wellIndex, set.wells, well);
        }
        if (iformation >= 0) {
            s.value = internName(formationIndex, formationNames, formation);
        }
        set.samples.push_back(s);
    }
    bad.record(set);
    if (set.samples.empty()) {
        throw BoreholeError(
            path, 0,
            set.rows == 0 ? std::string("no data rows") : "no good data rows: " + bad.summary());
    }
    if (iformation >= 0) {
        codeFormationsByElevation(set, formationNames);
    }
    mergeCoincident(set, options.coincident, options.coincidentTolerance);
    return set;
}

SampleSet readSamples(const std::string& path, const ReadOptions& options) {
    bool tops = false;
    {
        CsvReader reader(path);
        Row row;
        if (reader.next(row)) {
            Header header;
            for (const auto& field : row.fields) {
                header.keys.push_back(lower(headerName(field)));
            }
            tops = header.formationTops();
        }
    }
    return tops ? sampleTops(readTopsTable(path, options), options) : readSampleCsv(path, options);
}

}  // namespace seisview::borehole
