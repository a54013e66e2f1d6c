// Borehole samples read from CSV files: sample tables and formation-top tables (see Samples.h).
#include "seisview/borehole/Samples.h"

#include <csv.h>

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <utility>

namespace seisview::borehole {
namespace {

constexpr const char* kBelowLastTop = "below_last_top";

struct Row {
    std::vector<std::string> fields;
    std::int64_t line = 0;  // where the row starts
};

// Streams the rows of a CSV file through libcsv. It is fed one physical line at a time so that
// each row knows the real line it starts on, quoted fields spanning lines included.
class CsvReader {
  public:
    explicit CsvReader(const std::string& path) : path_(path) {
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) {
            throw BoreholeError(path, 0, "no such file");
        }
        if (std::filesystem::is_directory(path, ec)) {
            throw BoreholeError(path, 0, "is a folder, not a CSV file");
        }
        in_.open(path, std::ios::binary);
        if (!in_) {
            throw BoreholeError(path, 0, "cannot open the file");
        }
        if (csv_init(&parser_, CSV_STRICT | CSV_STRICT_FINI) != 0) {
            throw BoreholeError(path, 0, "cannot start the CSV parser");
        }
    }
    ~CsvReader() { csv_free(&parser_); }
    CsvReader(const CsvReader&) = delete;
    CsvReader& operator=(const CsvReader&) = delete;

    /// The next row, false at the end of the file.
    bool next(Row& row) {
        while (ready_.empty() && !done_) {
            feed();
        }
        if (ready_.empty()) {
            return false;
        }
        row = std::move(ready_.front());
        ready_.pop_front();
        return true;
    }

  private:
    void feed() {
        std::string text;
        if (!std::getline(in_, text)) {
            if (in_.bad()) {
                throw BoreholeError(path_, line_, "cannot read the file");
            }
            done_ = true;
            if (csv_fini(&parser_, &CsvReader::onField, &CsvReader::onRowEnd, this) != 0) {
                throw BoreholeError(path_, line_, "a quoted field is not closed");
            }
            check();
            return;
        }
        ++line_;
        if (line_ == 1 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) {
            text.erase(0, 3);  // UTF-8 byte-order mark
        }
        if (!in_.eof()) {
            text.push_back('\n');
        }
        const std::size_t used = csv_parse(&parser_, text.data(), text.size(), &CsvReader::onField,
                                           &CsvReader::onRowEnd, this);
        if (used != text.size()) {
            const int error = csv_error(&parser_);
            throw BoreholeError(path_, line_,
                                error == CSV_EPARSE ? std::string("malformed CSV (a stray quote)")
                                                    : std::string(csv_strerror(error)));
        }
        check();
    }

    void check() const {
        if (failed_) {
            throw BoreholeError(path_, line_, "out of memory reading the file");
        }
    }

    // The callbacks run inside C code: nothing may be thrown through it.
    static void onField(void* data, std::size_t size, void* self) {
        auto* reader = static_cast<CsvReader*>(self);
        try {
            const char* text = static_cast<const char*>(data);
            if (reader->current_.fields.empty()) {
                // A quoted field may hold line breaks: the row began that many lines up.
                const auto breaks = std::count(text, text + size, '\n');
                reader->current_.line = reader->line_ - breaks;
            }
            reader->current_.fields.emplace_back(text, size);
        } catch (...) {
            reader->failed_ = true;
        }
    }
    static void onRowEnd(int /*terminator*/, void* self) {
        auto* reader = static_cast<CsvReader*>(self);
        try {
            reader->ready_.push_back(std::move(reader->current_));
            reader->current_ = Row{};
        } catch (...) {
            reader->failed_ = true;
        }
    }

    std::string path_;
    std::ifstream in_;
    csv_parser parser_{};
    std::int64_t line_ = 0;  // the physical line last fed
    Row current_;
    std::deque<Row> ready_;
    bool done_ = false;
    bool failed_ = false;
};

std::string_view trim(std::string_view s, std::string_view chars = " \t\r\n") {
    const auto first = s.find_first_not_of(chars);
    if (first == std::string_view::npos) {
        return {};
    }
    const auto last = s.find_last_not_of(chars);
    return s.substr(first, last - first + 1);
}

std::string headerName(std::string_view s) {
    return std::string(trim(s, " \t\r\n\"'"));
}

std::string lower(std::string s) {
    for (char& c : s) {
        if (c >= 'A' && c <= 'Z') {
            c = static_cast<char>(c - 'A' + 'a');
        }
    }
    return s;
}

std::string quoted(const std::string& s) {
    return "'" + s + "'";
}

// The header's column names, as written (trimmed) and as matched (lower case).
struct Header {
    std::vector<std::string> names;
    std::vector<std::string> keys;
    std::int64_t line = 0;

    /// The column called `key`, -1 when there is none; twice is an error.
    int find(const std::string& path, const std::string& key) const {
        int found = -1;
        for (std::size_t i = 0; i < keys.size(); ++i) {
            if (keys[i] == key) {
                if (found >= 0) {
                    throw BoreholeError(path, line, "two columns are called " + quoted(key));
                }
                found = static_cast<int>(i);
            }
        }
        return found;
    }
    bool has(const std::string& key) const {
        return std::find(keys.begin(), keys.end(), key) != keys.end();
    }
    bool formationTops() const { return has("altitude") && has("top") && has("base"); }
};

Header readHeader(CsvReader& reader, const std::string& path) {
    Row row;
    if (!reader.next(row)) {
        throw BoreholeError(path, 0, "the file is empty: no header row");
    }
    Header header;
    header.line = row.line;
    for (const auto& field : row.fields) {
        header.names.push_back(headerName(field));
        header.keys.push_back(lower(header.names.back()));
    }
    return header;
}

/// Parses a finite number; otherwise says why not, for "<column> <why>".
bool parseNumber(std::string_view text, double& out, std::string& why) {
    const std::string_view s = trim(text);
    if (s.empty()) {
        why = "is empty";
        return false;
    }
    std::string_view digits = s;
    if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-' && digits[1] != '+') {
        digits.remove_prefix(1);  // from_chars takes no plus sign
    }
    double v = 0.0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (ec == std::errc::result_out_of_range) {
        why = "is out of range (" + quoted(std::string(s)) + ")";
        return false;
    }
    if (ec != std::errc() || end != digits.data() + digits.size()) {
        why = "is not a number (" + quoted(std::string(s)) + ")";
        return false;
    }
    if (std::isnan(v)) {
        why = "is NaN";
        return false;
    }
    if (std::isinf(v)) {
        why = "is infinite (" + quoted(std::string(s)) + ")";
        return false;
    }
    out = v;
    return true;
}

// Bad rows: the first is an error, or with skipBadRows they are counted and summed up in a note.
class BadRows {
  public:
    BadRows(const std::string& path, bool skip) : path_(path), skip_(skip) {}

    void add(std::int64_t line, const std::string& why) {
        if (!skip_) {
            throw BoreholeError(path_, line, why);
        }
        if (count_++ == 0) {
            firstLine_ = line;
            firstWhy_ = why;
        }
    }
    std::uint64_t count() const { return count_; }
    std::string summary() const {
        std::ostringstream s;
        s << count_ << (count_ == 1 ? " row" : " rows")
          << " skipped: " << (count_ == 1 ? "" : "first ") << "at line " << firstLine_ << ": "
          << firstWhy_;
        return s.str();
    }
    void record(SampleSet& set) const {
        set.skippedRows += count_;
        if (count_ > 0) {
            set.notes.push_back(summary());
        }
    }

  private:
    const std::string& path_;
    bool skip_;
    std::uint64_t count_ = 0;
    std::int64_t firstLine_ = 0;
    std::string firstWhy_;
};

/// R's median(): the mean of the middle two is R's mean(), a long-double sum with a correction.
double rMedian(std::vector<double> v) {
    const std::size_t n = v.size();
    const std::size_t half = n / 2;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(half), v.end());
    const double upper = v[half];
    if (n % 2 == 1) {
        return upper;
    }
    const double lowerValue =
        *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(half));
    long double s = (static_cast<long double>(lowerValue) + upper) / 2.0L;
    const long double t = (lowerValue - s) + (upper - s);
    s += t / 2.0L;
    return static_cast<double>(s);
}

/// Codes formations 1..n in the order of their keys (median z or depth), ties by name; fills
/// set.formations and returns the code of each formation index.
std::vector<int> codeFormations(SampleSet& set, const std::vector<std::string>& names,
                                const std::vector<double>& keys, bool descending) {
    std::vector<std::size_t> order(names.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
        order[i] = i;
    }
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        if (keys[a] != keys[b]) {
            return descending ? keys[a] > keys[b] : keys[a] < keys[b];
        }
        return names[a] < names[b];
    });
    std::vector<int> code(names.size());
    set.formations.clear();
    for (std::size_t rank = 0; rank < order.size(); ++rank) {
        code[order[rank]] = static_cast<int>(rank) + 1;
        set.formations.push_back({static_cast<int>(rank) + 1, names[order[rank]]});
    }
    return code;
}

int internName(std::unordered_map<std::string, int>& index, std::vector<std::string>& names,
               const std::string& name) {
    const auto [it, added] = index.emplace(name, static_cast<int>(names.size()));
    if (added) {
        names.push_back(name);
    }
    return it->second;
}

/// R's seq(from, to, by = by) for from <= to, by > 0 (seq.default's arithmetic, fuzz included).
std::vector<double> rSeq(double from, double to, double by) {
    const double del = to - from;
    if (del == 0.0 && to == 0.0) {
        return {to};
    }
    const double n = del / by;
    const double dd = std::abs(del) / std::max(std::abs(to), std::abs(from));
    if (dd < 100.0 * DBL_EPSILON) {
        return {from};
    }
    const auto count = static_cast<std::int64_t>(n + 1e-10);
    std::vector<double> out;
    out.reserve(static_cast<std::size_t>(count) + 1);
    for (std::int64_t i = 0; i <= count; ++i) {
        out.push_back(std::min(from + static_cast<double>(i) * by, to));
    }
    return out;
}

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
        std::vector<std::vector<double>> zs(formationNames.size());
        for (const auto& s : set.samples) {
            zs[static_cast<std::size_t>(s.value)].push_back(s.z);
        }
        std::vector<double> medians;
        for (auto& z : zs) {
            medians.push_back(rMedian(std::move(z)));
        }
        const auto code = codeFormations(set, formationNames, medians, /*descending=*/true);
        for (auto& s : set.samples) {
            s.value = code[static_cast<std::size_t>(s.value)];
        }
    }
    mergeCoincident(set, options.coincident, options.coincidentTolerance);
    return set;
}

SampleSet readFormationTops(const std::string& path, const ReadOptions& options) {
    if (!std::isfinite(options.spacing) || options.spacing <= 0.0) {
        throw BoreholeError(path, 0, "the sample spacing must be a positive number");
    }
    CsvReader reader(path);
    const Header header = readHeader(reader, path);
    SampleSet set;
    set.path = path;
    set.valueName = "formation";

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

    struct Interval {
        double x, y, altitude, top, base;
        int formation;
        std::string well;
        std::int64_t line;
    };
    std::vector<Interval> intervals;
    std::unordered_map<std::string, int> formationIndex;
    std::vector<std::string> formationNames;
    BadRows bad(path, options.skipBadRows);
    std::uint64_t notBelow = 0;
    std::int64_t firstNotBelow = 0;
    Row row;
    std::string why;
    while (reader.next(row)) {
        ++set.rows;
        if (row.fields.size() != header.keys.size()) {
            bad.add(row.line, "has " + std::to_string(row.fields.size()) +
                                  " fields, the header has " + std::to_string(header.keys.size()));
            continue;
        }
        Interval in{};
        in.line = row.line;
        bool good = true;
        const std::pair<int, double*> numbers[] = {{ix, &in.x},
                                                   {iy, &in.y},
                                                   {ialtitude, &in.altitude},
                                                   {itop, &in.top},
                                                   {ibase, &in.base}};
        for (const auto& [c, target] : numbers) {
            if (good && !parseNumber(row.fields[c], *target, why)) {
                bad.add(row.line, header.names[c] + " " + why);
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
        std::string formation(trim(row.fields[iformation]));
        if (formation.empty() || formation == "NA") {
            formation = kBelowLastTop;
        }
        if (!(in.base > in.top)) {
            if (notBelow++ == 0) {
                firstNotBelow = row.line;
            }
            continue;
        }
        in.formation = internName(formationIndex, formationNames, formation);
        intervals.push_back(std::move(in));
    }
    bad.record(set);
    if (notBelow > 0) {
        set.notes.push_back(
            std::to_string(notBelow) + (notBelow == 1 ? " interval" : " intervals") +
            " skipped: base not below top (first at line " + std::to_string(firstNotBelow) + ")");
    }
    if (intervals.empty()) {
        throw BoreholeError(path, 0,
                            set.rows == 0 ? std::string("no data rows")
                                          : std::string("no intervals with a base below the top"));
    }

    // Stratigraphic order: the median top depth of each formation, shallowest first.
    std::vector<std::vector<double>> tops(formationNames.size());
    for (const auto& in : intervals) {
        tops[static_cast<std::size_t>(in.formation)].push_back(in.top);
    }
    std::vector<double> medians;
    for (auto& t : tops) {
        medians.push_back(rMedian(std::move(t)));
    }
    const auto code = codeFormations(set, formationNames, medians, /*descending=*/false);

    const double half = options.spacing / 2.0;
    std::unordered_map<std::string, int> wellIndex;
    for (const auto& in : intervals) {
        const double from = in.top + half;
        if (from > in.base) {
            continue;
        }
        if ((in.base - from) / options.spacing > 1e8) {
            throw BoreholeError(path, in.line, "the sample spacing is too small for this interval");
        }
        const int well = internName(wellIndex, set.wells, in.well);
        for (double depth : rSeq(from, in.base, options.spacing)) {
            Sample s;
            s.x = in.x;
            s.y = in.y;
            s.z = in.altitude - depth;
            s.value = code[static_cast<std::size_t>(in.formation)];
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
    return tops ? readFormationTops(path, options) : readSampleCsv(path, options);
}

}  // namespace seisview::borehole
