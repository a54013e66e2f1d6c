// The well store over either backend: imports in one transaction, queries, and the tables and
// samples kriging reads (WellStore.h). Every statement is written once, for both databases.
#include "seisview/wells/WellStore.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <set>
#include <unordered_map>
#include <utility>

#include "Connection.h"
#include "Schema.h"

namespace seisview::wells {
namespace {

using detail::asInteger;
using detail::asOptionalReal;
using detail::asReal;
using detail::asText;
using detail::Connection;
using detail::Dialect;
using detail::isNull;
using detail::optionalReal;
using detail::Value;

std::string utcNow() {
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&now, &tm);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return text;
}

std::string quoted(const std::string& s) {
    return "'" + s + "'";
}

/// R's median of a non-empty vector (as the borehole layer orders formations).
double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

/// Names ordered by a key each may have (those without after, by name), ties by name.
std::vector<std::string> orderedByKey(const std::map<std::string, std::vector<double>>& keys,
                                      const std::vector<std::string>& names) {
    std::vector<std::pair<std::string, double>> keyed;
    for (const auto& name : names) {
        const auto it = keys.find(name);
        keyed.emplace_back(name,
                           it == keys.end() || it->second.empty() ? HUGE_VAL : median(it->second));
    }
    std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
        return a.second != b.second ? a.second < b.second : a.first < b.first;
    });
    std::vector<std::string> out;
    for (auto& [name, key] : keyed) {
        out.push_back(name);
    }
    return out;
}

/// Intervals that order formations: a base below the top (as sampleTops has it).
bool ordersFormations(double top, const std::optional<double>& base) {
    return base && *base > top;
}

/// The stratigraphic order of every formation, worked out again over the store's tops.
void updateStratigraphicOrder(Connection& c) {
    std::map<std::string, std::vector<double>> depths;
    std::vector<std::string> names;
    std::map<std::string, std::int64_t> ids;
    for (const auto& row : c.query("SELECT id, name FROM formations")) {
        ids[asText(row[1])] = asInteger(row[0]);
        names.push_back(asText(row[1]));
    }
    for (const auto& row : c.query("SELECT f.name, t.top_depth, t.base_depth FROM tops t"
                                   " JOIN formations f ON f.id = t.formation_id")) {
        const double top = asReal(row[1]);
        if (ordersFormations(top, asOptionalReal(row[2]))) {
            depths[asText(row[0])].push_back(top);
        }
    }
    std::int64_t order = 0;
    for (const auto& name : orderedByKey(depths, names)) {
        c.query("UPDATE formations SET strat_order = $2 WHERE id = $1", {ids.at(name), ++order});
    }
}

// Rows inserted many to a statement: one round trip to a server for hundreds of rows, not one
// each (85,000 samples took 33 times as long as psql's \copy one by one).
class RowInserter {
  public:
    RowInserter(Connection& c, std::string head, std::size_t columns)
        : c_(c), head_(std::move(head)), columns_(columns) {}
    void add(std::vector<Value> row) {
        for (auto& v : row) {
            params_.push_back(std::move(v));
        }
        if (++rows_ == kRowsPerStatement) {
            flush();
        }
    }
    void flush() {
        if (rows_ == 0) {
            return;
        }
        std::string sql = head_ + " VALUES ";
        std::size_t n = 0;
        for (std::size_t r = 0; r < rows_; ++r) {
            sql += r == 0 ? "(" : ", (";
            for (std::size_t k = 0; k < columns_; ++k) {
                sql += (k == 0 ? "$" : ", $") + std::to_string(++n);
            }
            sql += ")";
        }
        c_.query(sql, params_);
        params_.clear();
        rows_ = 0;
    }

  private:
    // Well under both databases' limits on parameters (SQLite 32766, PostgreSQL 65535).
    static constexpr std::size_t kRowsPerStatement = 256;
    Connection& c_;
    std::string head_;
    std::size_t columns_;
    std::vector<Value> params_;
    std::size_t rows_ = 0;
};

class Transaction {
  public:
    explicit Transaction(Connection& c) : c_(c) { c_.beginWrite(); }
    ~Transaction() {
        if (!done_) {
            try {
                c_.execute("ROLLBACK");
            } catch (...) {
                // The error being thrown is the one to report.
            }
        }
    }
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    void commit() {
        c_.execute("COMMIT");
        done_ = true;
    }

  private:
    Connection& c_;
    bool done_ = false;
};

}  // namespace

bool isWellStoreLocation(const std::string& location) {
    if (isPostgresLocation(location)) {
        return true;
    }
    std::ifstream in(location, std::ios::binary);
    char magic[16] = {};
    return in.read(magic, sizeof magic) && std::memcmp(magic, "SQLite format 3", 16) == 0;
}

std::string defaultFormationColour(int code) {
    // Matplotlib's tab20, dark shades first: the scene's categorical colours for codes 1, 2, ...
    static constexpr const char* kTab20[20] = {
        "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
        "#7f7f7f", "#bcbd22", "#17becf", "#aec7e8", "#ffbb78", "#98df8a", "#ff9896",
        "#c5b0d5", "#c49c94", "#f7b6d2", "#c7c7c7", "#dbdb8d", "#9edae5"};
    const int index = ((code - 1) % 20 + 20) % 20;
    return kTab20[index];
}

WellStore::WellStore(std::unique_ptr<detail::Connection> connection)
    : connection_(std::move(connection)) {}

WellStore::~WellStore() = default;

std::unique_ptr<WellStore> WellStore::open(const std::string& location) {
    return connect(location, /*create=*/true);
}

std::unique_ptr<WellStore> WellStore::openExisting(const std::string& location) {
    return connect(location, /*create=*/false);
}

std::unique_ptr<WellStore> WellStore::connect(const std::string& location, bool create) {
    std::unique_ptr<WellStore> store(new WellStore(isPostgresLocation(location)
                                                       ? detail::openPostgres(location)
                                                       : detail::openSqlite(location, create)));
    store->prepareSchema();
    return store;
}

void WellStore::prepareSchema() {
    detail::prepareSchema(*connection_);
    version_ = detail::storedSchemaVersion(*connection_);
}

const std::string& WellStore::location() const {
    return connection_->location();
}

bool WellStore::postgres() const {
    return connection_->dialect() == Dialect::Postgres;
}

int WellStore::schemaVersion() const {
    return version_;
}

detail::Connection& WellStore::connection() {
    return *connection_;
}

ImportReport WellStore::import(const ImportData& data) {
    Connection& c = *connection_;
    ImportReport report;
    report.rows = data.rows;
    report.skippedRows = data.skippedRows;
    report.notes = data.notes;
    {
        std::set<std::string> names;
        for (const auto& well : data.wells) {
            if (well.header.name.empty()) {
                throw WellStoreError(location(), data.source + ": a well without a name");
            }
            if (!names.insert(well.header.name).second) {
                throw WellStoreError(location(), data.source + ": well " +
                                                     quoted(well.header.name) +
                                                     " comes twice in one import");
            }
        }
    }
    Transaction transaction(c);
    if (c.dialect() == Dialect::Postgres) {
        // Formation codes are given as max + 1: two imports at once take turns.
        c.query("SELECT pg_advisory_xact_lock(727190114)");
    }

    // Formations: new ones get the next codes, in the stratigraphic order of this import.
    std::unordered_map<std::string, std::int64_t> formationId;
    int maxCode = 0;
    for (const auto& row : c.query("SELECT id, name, code FROM formations")) {
        formationId[asText(row[1])] = asInteger(row[0]);
        maxCode = std::max(maxCode, static_cast<int>(asInteger(row[2])));
    }
    std::map<std::string, std::vector<double>> topDepths;
    std::vector<std::string> newFormations;
    auto note = [&](const std::string& name) {
        if (!formationId.count(name) &&
            std::find(newFormations.begin(), newFormations.end(), name) == newFormations.end()) {
            newFormations.push_back(name);
        }
    };
    for (const auto& well : data.wells) {
        for (const auto& top : well.tops) {
            note(top.formation);
            if (ordersFormations(top.top, top.base)) {
                topDepths[top.formation].push_back(top.top);
            }
        }
        for (const auto& value : well.values) {
            if (!value.formation.empty()) {
                note(value.formation);
            }
        }
    }
    for (const auto& name : orderedByKey(topDepths, newFormations)) {
        const int code = ++maxCode;
        const auto rows = c.query(
            "INSERT INTO formations (name, code, strat_order, colour) VALUES ($1, $2, $3, $4)"
            " RETURNING id",
            {name, std::int64_t{code}, std::int64_t{code}, defaultFormationColour(code)});
        formationId[name] = asInteger(rows.at(0)[0]);
        ++report.formationsAdded;
    }

    const auto importRows = c.query(
        "INSERT INTO imports (source, imported_at, wells, tops, well_values)"
        " VALUES ($1, $2, 0, 0, 0) RETURNING id",
        {data.source, utcNow()});
    const std::int64_t importId = asInteger(importRows.at(0)[0]);

    for (const auto& well : data.wells) {
        const WellHeader& h = well.header;
        const auto found = c.query("SELECT id FROM wells WHERE name = $1", {h.name});
        std::int64_t id = 0;
        if (found.empty()) {
            if (!well.hasPosition) {
                throw WellStoreError(location(),
                                     data.source + ": well " + quoted(h.name) +
                                         " is not in the store and the file gives no position:"
                                         " import its head first, or give x, y and elevation");
            }
            id = asInteger(
                c.query("INSERT INTO wells (name, x, y, elevation, crs, total_depth, import_id)"
                        " VALUES ($1, $2, $3, $4, $5, $6, $7) RETURNING id",
                        {h.name, h.x, h.y, optionalReal(h.elevation), h.crs,
                         optionalReal(h.totalDepth), importId})
                    .at(0)[0]);
            ++report.wellsAdded;
        } else {
            id = asInteger(found[0][0]);
            // Only what this import gives replaces what is stored.
            if (well.hasPosition && !well.positionForNewOnly) {
                c.query("UPDATE wells SET x = $2, y = $3 WHERE id = $1", {id, h.x, h.y});
            }
            if (h.elevation) {
                c.query("UPDATE wells SET elevation = $2 WHERE id = $1", {id, *h.elevation});
            }
            if (!h.crs.empty()) {
                c.query("UPDATE wells SET crs = $2 WHERE id = $1", {id, h.crs});
            }
            if (h.totalDepth) {
                c.query("UPDATE wells SET total_depth = $2 WHERE id = $1", {id, *h.totalDepth});
            }
            c.query("UPDATE wells SET import_id = $2 WHERE id = $1", {id, importId});
            ++report.wellsUpdated;
        }
        if (well.replaceTops) {
            c.query("DELETE FROM tops WHERE well_id = $1", {id});
            RowInserter tops(
                c, "INSERT INTO tops (well_id, seq, formation_id, top_depth, base_depth)", 5);
            std::int64_t seq = 0;
            for (const auto& top : well.tops) {
                tops.add(
                    {id, ++seq, formationId.at(top.formation), top.top, optionalReal(top.base)});
            }
            tops.flush();
            report.tops += well.tops.size();
        }
        std::set<std::string> replaced;
        std::map<std::string, std::int64_t> seqOf;
        RowInserter values(
            c, "INSERT INTO well_values (well_id, property, seq, x, y, z, value, formation_id)", 8);
        for (const auto& value : well.values) {
            if (replaced.insert(value.property).second) {
                values.flush();  // rows of this property inserted before are not deleted
                c.query("DELETE FROM well_values WHERE well_id = $1 AND property = $2",
                        {id, value.property});
            }
            const Value formation =
                value.formation.empty() ? Value{} : Value{formationId.at(value.formation)};
            values.add({id, value.property, ++seqOf[value.property], value.x, value.y, value.z,
                        value.formation.empty() ? optionalReal(value.value) : Value{}, formation});
        }
        values.flush();
        report.values += well.values.size();
    }

    updateStratigraphicOrder(c);
    c.query("UPDATE imports SET wells = $2, tops = $3, well_values = $4 WHERE id = $1",
            {importId, static_cast<std::int64_t>(data.wells.size()),
             static_cast<std::int64_t>(report.tops), static_cast<std::int64_t>(report.values)});
    transaction.commit();
    return report;
}

std::vector<WellSummary> WellStore::wells() const {
    Connection& c = *connection_;
    std::map<std::int64_t, WellSummary> byId;
    for (const auto& row :
         c.query("SELECT id, name, x, y, elevation, crs, total_depth FROM wells")) {
        WellSummary& s = byId[asInteger(row[0])];
        s.header = {asText(row[1]),         asReal(row[2]), asReal(row[3]),
                    asOptionalReal(row[4]), asText(row[5]), asOptionalReal(row[6])};
    }
    // Three reads: rows of a well another session adds in between are left out, not an error.
    for (const auto& row : c.query("SELECT t.well_id, f.name FROM tops t JOIN formations f"
                                   " ON f.id = t.formation_id ORDER BY t.well_id, t.seq")) {
        const auto it = byId.find(asInteger(row[0]));
        if (it == byId.end()) {
            continue;
        }
        WellSummary& s = it->second;
        ++s.tops;
        const std::string name = asText(row[1]);
        if (std::find(s.formations.begin(), s.formations.end(), name) == s.formations.end()) {
            s.formations.push_back(name);
        }
    }
    for (const auto& row : c.query("SELECT well_id, property, count(*) FROM well_values"
                                   " GROUP BY well_id, property")) {
        const auto it = byId.find(asInteger(row[0]));
        if (it == byId.end()) {
            continue;
        }
        WellSummary& s = it->second;
        s.values += asInteger(row[2]);
        s.properties.push_back(asText(row[1]));
    }
    std::vector<WellSummary> out;
    for (auto& [id, s] : byId) {
        std::sort(s.properties.begin(), s.properties.end());
        out.push_back(std::move(s));
    }
    // By name, bytewise: the same order whatever the server's collation.
    std::sort(out.begin(), out.end(), [](const WellSummary& a, const WellSummary& b) {
        return a.header.name < b.header.name;
    });
    return out;
}

std::optional<WellRecord> WellStore::well(const std::string& name) const {
    Connection& c = *connection_;
    const auto rows = c.query(
        "SELECT w.id, w.name, w.x, w.y, w.elevation, w.crs, w.total_depth, i.source,"
        " i.imported_at FROM wells w LEFT JOIN imports i ON i.id = w.import_id WHERE w.name = $1",
        {name});
    if (rows.empty()) {
        return std::nullopt;
    }
    const auto& row = rows[0];
    WellRecord record;
    const std::int64_t id = asInteger(row[0]);
    record.header = {asText(row[1]),         asReal(row[2]), asReal(row[3]),
                     asOptionalReal(row[4]), asText(row[5]), asOptionalReal(row[6])};
    record.source = isNull(row[7]) ? std::string() : asText(row[7]);
    record.importedAt = isNull(row[8]) ? std::string() : asText(row[8]);
    for (const auto& t : c.query("SELECT f.name, t.top_depth, t.base_depth FROM tops t"
                                 " JOIN formations f ON f.id = t.formation_id"
                                 " WHERE t.well_id = $1 ORDER BY t.seq",
                                 {id})) {
        record.tops.push_back({asText(t[0]), asReal(t[1]), asOptionalReal(t[2])});
    }
    for (const auto& v :
         c.query("SELECT v.property, v.x, v.y, v.z, v.value, f.name FROM well_values v"
                 " LEFT JOIN formations f ON f.id = v.formation_id WHERE v.well_id = $1"
                 " ORDER BY v.property, v.seq",
                 {id})) {
        record.values.push_back({asReal(v[1]), asReal(v[2]), asReal(v[3]), asText(v[0]),
                                 asOptionalReal(v[4]),
                                 isNull(v[5]) ? std::string() : asText(v[5])});
    }
    // ORDER BY property follows the collation; bytewise is the same on both backends.
    std::stable_sort(
        record.values.begin(), record.values.end(),
        [](const ValueRecord& a, const ValueRecord& b) { return a.property < b.property; });
    return record;
}

std::vector<FormationRecord> WellStore::formations() const {
    std::vector<FormationRecord> out;
    for (const auto& row :
         connection_->query("SELECT name, code, strat_order, colour FROM formations")) {
        out.push_back({asText(row[0]), static_cast<int>(asInteger(row[1])),
                       static_cast<int>(asInteger(row[2])), asText(row[3])});
    }
    std::sort(out.begin(), out.end(), [](const FormationRecord& a, const FormationRecord& b) {
        return a.order != b.order ? a.order < b.order : a.name < b.name;
    });
    return out;
}

std::vector<std::string> WellStore::properties() const {
    std::vector<std::string> out;
    for (const auto& row : connection_->query("SELECT DISTINCT property FROM well_values")) {
        out.push_back(asText(row[0]));
    }
    std::sort(out.begin(), out.end());
    return out;
}

bool WellStore::removeWell(const std::string& name) {
    Transaction transaction(*connection_);
    const auto rows = connection_->query("DELETE FROM wells WHERE name = $1 RETURNING id", {name});
    transaction.commit();
    return !rows.empty();
}

namespace {

/// The chosen wells' ids, all when `names` is empty; an unknown name is an error naming it.
std::set<std::string> chosen(const std::string& location, const std::vector<std::string>& names,
                             const std::vector<WellSummary>& wells) {
    std::set<std::string> known;
    for (const auto& w : wells) {
        known.insert(w.header.name);
    }
    if (names.empty()) {
        return known;
    }
    std::set<std::string> out;
    for (const auto& name : names) {
        if (!known.count(name)) {
            throw WellStoreError(location, "no well " + quoted(name) + " in the store");
        }
        out.insert(name);
    }
    return out;
}

}  // namespace

borehole::TopsTable WellStore::topsTable(const std::vector<std::string>& names) const {
    const std::set<std::string> wanted = chosen(location(), names, wells());
    borehole::TopsTable table;
    table.path = location();
    std::set<std::string> noElevation;
    for (const auto& row :
         connection_->query("SELECT w.name, w.x, w.y, w.elevation, f.name, t.top_depth,"
                            " t.base_depth FROM tops t JOIN wells w ON w.id = t.well_id"
                            " JOIN formations f ON f.id = t.formation_id"
                            " ORDER BY t.well_id, t.seq")) {
        std::string well = asText(row[0]);
        if (!wanted.count(well)) {
            continue;
        }
        if (isNull(row[3])) {
            noElevation.insert(well);
            continue;
        }
        borehole::TopInterval in;
        in.well = std::move(well);
        in.x = asReal(row[1]);
        in.y = asReal(row[2]);
        in.altitude = asReal(row[3]);
        in.formation = asText(row[4]);
        in.top = asReal(row[5]);
        in.base = asOptionalReal(row[6]);
        table.intervals.push_back(std::move(in));
    }
    if (!noElevation.empty()) {
        std::string list;
        for (const auto& name : noElevation) {
            list += (list.empty() ? "" : ", ") + quoted(name);
        }
        // Wells asked for by name must all be there; of the whole store, the others are used.
        if (!names.empty() || table.intervals.empty()) {
            throw WellStoreError(location(), "no collar elevation for " + list +
                                                 ": their tops cannot be placed in z (import "
                                                 "their heads with an elevation)");
        }
        table.notes.push_back(std::to_string(noElevation.size()) +
                              (noElevation.size() == 1 ? " well" : " wells") +
                              " without a collar elevation left out: " + list);
    }
    table.rows = table.intervals.size();
    for (const auto& f : formations()) {
        table.colours[f.name] = f.colour;
    }
    if (table.intervals.empty()) {
        throw WellStoreError(location(), names.empty() ? "the store holds no formation tops"
                                                       : "the chosen wells have no formation tops");
    }
    return table;
}

borehole::SampleSet WellStore::samples(const std::string& property,
                                       const std::vector<std::string>& names,
                                       const borehole::ReadOptions& options) const {
    const std::set<std::string> wanted = chosen(location(), names, wells());
    borehole::SampleSet set;
    set.path = location();
    set.valueName = property;
    std::unordered_map<std::string, int> wellIndex;
    std::unordered_map<std::string, int> formationIndex;
    std::vector<std::string> formationNames;
    bool numeric = false;
    for (const auto& row : connection_->query(
             "SELECT w.name, v.x, v.y, v.z, v.value, f.name FROM well_values v"
             " JOIN wells w ON w.id = v.well_id LEFT JOIN formations f ON f.id = v.formation_id"
             " WHERE v.property = $1 ORDER BY v.well_id, v.seq",
             {property})) {
        const std::string well = asText(row[0]);
        if (!wanted.count(well)) {
            continue;
        }
        borehole::Sample s;
        s.x = asReal(row[1]);
        s.y = asReal(row[2]);
        s.z = asReal(row[3]);
        const auto [it, added] = wellIndex.emplace(well, static_cast<int>(set.wells.size()));
        if (added) {
            set.wells.push_back(well);
        }
        s.well = it->second;
        if (isNull(row[5])) {
            s.value = asReal(row[4]);
            numeric = true;
        } else {
            const std::string formation = asText(row[5]);
            const auto [f, fresh] =
                formationIndex.emplace(formation, static_cast<int>(formationNames.size()));
            if (fresh) {
                formationNames.push_back(formation);
            }
            s.value = f->second;
        }
        set.samples.push_back(s);
    }
    set.rows = set.samples.size();
    if (set.samples.empty()) {
        throw WellStoreError(location(), "no values of property " + quoted(property) +
                                             (names.empty() ? "" : " in the chosen wells"));
    }
    if (numeric && !formationNames.empty()) {
        throw WellStoreError(location(),
                             "property " + quoted(property) + " holds both numbers and formations");
    }
    if (!formationNames.empty()) {
        borehole::codeFormationsByElevation(set, formationNames);
        std::map<std::string, std::string> colours;
        for (const auto& f : formations()) {
            colours[f.name] = f.colour;
        }
        for (auto& f : set.formations) {
            f.colour = colours[f.name];
        }
    }
    borehole::mergeCoincident(set, options.coincident, options.coincidentTolerance);
    return set;
}

}  // namespace seisview::wells
