#pragma once
// The well store: well headers, formations, formation tops and sampled values of a project, kept
// in a database with a versioned schema (docs/formats.md, "The well store"). One interface over
// two backends: an SQLite file (the embedded default) and a PostgreSQL server (a team's shared
// store), told apart by the location: a `postgresql://` (or `postgres://`) connection string, or
// else a file path. Nothing here prints; errors throw WellStoreError.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "seisview/borehole/Samples.h"
#include "seisview/borehole/Tops.h"

namespace seisview::wells {

/// Something went wrong with a store; the message names the store (a path, or a connection
/// string without its password).
class WellStoreError : public std::runtime_error {
  public:
    WellStoreError(const std::string& store, const std::string& message)
        : std::runtime_error(store + ": " + message), store_(store) {}
    const std::string& store() const { return store_; }

  private:
    std::string store_;
};

/// The schema version this build writes. Older stores are migrated on opening (in one
/// transaction); newer ones are refused.
inline constexpr int kSchemaVersion = 2;

struct WellHeader {
    std::string name;
    double x = 0.0;
    double y = 0.0;
    std::optional<double> elevation;   // collar elevation, z up; a depth d is at z = elevation - d
    std::string crs;                   // coordinate reference as text ("EPSG:26911"); may be empty
    std::optional<double> totalDepth;  // below the collar
};

struct FormationRecord {
    std::string name;
    int code = 0;        // stable: given when the formation is first imported, never reused
    int order = 0;       // stratigraphic order, 1 the shallowest: by median top depth, ties by name
    std::string colour;  // "#rrggbb"
};

/// A formation top, depths below the collar.
struct TopRecord {
    std::string formation;
    double top = 0.0;
    std::optional<double> base;
};

/// A sampled value down a well: a number, or a formation (categorical samples).
struct ValueRecord {
    double x = 0.0;
    double y = 0.0;
    double z = 0.0;  // up positive, as the samples' coordinates
    std::string property;
    std::optional<double> value;  // none for a formation sample
    std::string formation;        // empty for a numeric sample
};

struct WellRecord {
    WellHeader header;
    std::vector<TopRecord> tops;      // from the collar down, as imported
    std::vector<ValueRecord> values;  // by property, then as imported
    std::string source;               // the file last imported into this well
    std::string importedAt;           // when (UTC, ISO 8601)
};

struct WellSummary {
    WellHeader header;
    std::int64_t tops = 0;
    std::int64_t values = 0;
    std::vector<std::string> formations;  // of its tops, shallowest first
    std::vector<std::string> properties;  // of its values
};

/// What one import brings: wells with the parts it replaces. A well already in the store is
/// updated, never duplicated: its header fields that the import gives are replaced, and so are
/// its tops (when `replaceTops`) and its values of each property the import carries.
struct ImportWell {
    WellHeader header;
    bool hasPosition = true;  // false: keep the stored x, y, elevation (a striplog's tops)
    /// The position places a new well but never moves a stored one (a log's first sample).
    bool positionForNewOnly = false;
    bool replaceTops = false;
    std::vector<TopRecord> tops;
    std::vector<ValueRecord> values;
};

struct ImportData {
    std::string source;  // the file, for the store's record of imports
    std::vector<ImportWell> wells;
    std::uint64_t rows = 0;
    std::uint64_t skippedRows = 0;
    std::vector<std::string> notes;
};

struct ImportReport {
    std::size_t wellsAdded = 0;
    std::size_t wellsUpdated = 0;
    std::size_t tops = 0;
    std::size_t values = 0;
    std::size_t formationsAdded = 0;
    std::uint64_t rows = 0;
    std::uint64_t skippedRows = 0;
    std::vector<std::string> notes;
};

/// A store location with any password replaced by ***, for messages and reports.
std::string redactedLocation(const std::string& location);
/// True for a PostgreSQL connection string.
bool isPostgresLocation(const std::string& location);
/// True for a PostgreSQL connection string or an existing SQLite database file (by its header),
/// so that a command taking a CSV file or a store can tell which it was given.
bool isWellStoreLocation(const std::string& location);

namespace detail {
class Connection;
}

class WellStore {
  public:
    /// Opens (an SQLite file is created when missing, its folder must exist) and creates or
    /// migrates the schema. Throws WellStoreError.
    static std::unique_ptr<WellStore> open(const std::string& location);
    /// Opens without creating: an SQLite file that does not exist is an error.
    static std::unique_ptr<WellStore> openExisting(const std::string& location);
    ~WellStore();
    WellStore(const WellStore&) = delete;
    WellStore& operator=(const WellStore&) = delete;

    const std::string& location() const;  // redacted
    bool postgres() const;
    int schemaVersion() const;

    /// One transaction: all of it or, on any error, nothing.
    ImportReport import(const ImportData& data);

    std::vector<WellSummary> wells() const;  // by name
    std::optional<WellRecord> well(const std::string& name) const;
    std::vector<FormationRecord> formations() const;  // in stratigraphic order
    std::vector<std::string> properties() const;      // of the values, by name
    /// Removes a well with its tops and values; false when there is none of that name.
    bool removeWell(const std::string& name);

    /// Every top of the chosen wells (all when `names` is empty) as a table to sample, by well
    /// (as imported) then from the collar down. A chosen well without an elevation is an error
    /// naming it; of the whole store, such wells are left out and named in the table's notes.
    borehole::TopsTable topsTable(const std::vector<std::string>& names = {}) const;
    /// The samples of one property of the chosen wells (all when empty), as readSampleCsv would
    /// give them from a CSV of those rows (formations coded by median z, coincident samples
    /// merged by `options`).
    borehole::SampleSet samples(const std::string& property,
                                const std::vector<std::string>& names = {},
                                const borehole::ReadOptions& options = {}) const;

    /// For tests and migration tools: the connection underneath.
    detail::Connection& connection();

  private:
    explicit WellStore(std::unique_ptr<detail::Connection> connection);
    static std::unique_ptr<WellStore> connect(const std::string& location, bool create);
    void prepareSchema();
    std::unique_ptr<detail::Connection> connection_;
    int version_ = 0;
};

/// Reads a file in any form the store imports, told apart by its header: a formation-top table,
/// a striplog of one well (its head from `striplogWell`, or the store when the well is there:
/// `hasPosition` false), a well-head table, or a samples CSV (x, y, z, value or formation, with
/// a well column, or grouped into wells by their exact x, y, named `<file stem>@<x>_<y>`; a
/// samples file places new wells but never moves stored ones).
struct SourceOptions {
    borehole::ReadOptions read;  // skipBadRows is honoured; coincident samples are all kept
    std::optional<borehole::WellPosition> striplogWell;
    std::string striplogName;  // the well a striplog belongs to; default: the file's stem
    /// A striplog's total depth (the base of its last top) when its position is the store's.
    std::optional<double> striplogTotalDepth;
    std::string crs;  // given to every well the file defines
};
ImportData readImportSource(const std::string& path, const SourceOptions& options = {});

/// The default colour of the formation with this code: a qualitative palette, repeated.
std::string defaultFormationColour(int code);

}  // namespace seisview::wells
