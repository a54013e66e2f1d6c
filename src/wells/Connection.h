#pragma once
// The SQL underneath the well store, internal to src/wells: one small interface over SQLite and
// libpq, so that the store's schema, migrations and queries are written once. Statements use $1,
// $2, ... placeholders numbered in order of first use (both databases take them); each backend
// throws WellStoreError naming its location and the database's own message.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace seisview::wells::detail {

/// A parameter or a result field. Integers and reals come back typed from both backends.
using Value = std::variant<std::monostate, std::int64_t, double, std::string>;
using Row = std::vector<Value>;

enum class Dialect { Sqlite, Postgres };

class Connection {
  public:
    virtual ~Connection() = default;
    virtual Dialect dialect() const = 0;
    /// Where the database is, for messages: a path, or the connection string without password.
    virtual const std::string& location() const = 0;
    /// Runs statements without parameters or results (DDL, BEGIN, COMMIT); several may be given,
    /// separated by semicolons.
    virtual void execute(const std::string& sql) = 0;
    /// Runs one statement with parameters; returns its rows (none for INSERT without RETURNING).
    virtual std::vector<Row> query(const std::string& sql,
                                   const std::vector<Value>& params = {}) = 0;
    /// Whether a table of this name exists (in the default schema).
    virtual bool tableExists(const std::string& name) = 0;
    /// Starts a transaction that holds the write lock from its start (SQLite: BEGIN IMMEDIATE), so
    /// that two writers wait for each other instead of failing midway.
    virtual void beginWrite() = 0;
};

/// Opens or creates an SQLite database file (its folder must exist; `create` false: the file
/// must exist). Foreign keys on, a busy timeout of 10 s for concurrent writers.
std::unique_ptr<Connection> openSqlite(const std::string& path, bool create);

/// Connects to a PostgreSQL server by a libpq connection string (postgresql://...).
std::unique_ptr<Connection> openPostgres(const std::string& uri);

// Field accessors that name what was expected when the type is wrong.
bool isNull(const Value& v);
std::int64_t asInteger(const Value& v);
double asReal(const Value& v);  // an integer converts
std::string asText(const Value& v);
std::optional<double> asOptionalReal(const Value& v);
Value optionalReal(const std::optional<double>& v);

}  // namespace seisview::wells::detail
