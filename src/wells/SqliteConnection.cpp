// The SQLite backend: a project's well store is one file. The default rollback journal is kept
// (no WAL): users copy the project file, and a WAL store would leave its latest writes in a
// second file beside it.

#include <sqlite3.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <string>
#include <system_error>
#include <unordered_map>

#include "Connection.h"
#include "seisview/wells/WellStore.h"

namespace seisview::wells::detail {

namespace {

constexpr int kBusyTimeoutMs = 10000;

/// The start of a statement for messages: whitespace runs collapsed, about 60 characters.
std::string sqlHead(const std::string& sql) {
    constexpr std::size_t kHead = 60;
    std::string head;
    bool space = false;
    for (char c : sql) {
        if (std::isspace(static_cast<unsigned char>(c))) {
            space = !head.empty();
            continue;
        }
        if (space) {
            head += ' ';
            space = false;
        }
        if (head.size() >= kHead && (static_cast<unsigned char>(c) & 0xC0) != 0x80) {
            return head + "...";
        }
        head += c;
    }
    return head;
}

class SqliteConnection final : public Connection {
  public:
    SqliteConnection(const std::string& path, bool create) : path_(path) {
        checkPath(create);
        const int flags =
            SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0) | SQLITE_OPEN_EXRESCODE;
        const int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
        if (rc != SQLITE_OK) {
            // db_ may hold a handle (with the message) even when opening failed.
            std::string message = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
            sqlite3_close_v2(db_);
            db_ = nullptr;
            throw WellStoreError(path_, "cannot open: " + message);
        }
        // Before the first read, so that opening while another process commits waits for it.
        sqlite3_busy_timeout(db_, kBusyTimeoutMs);
        try {
            // Opening reads nothing: the first statement finds a file that is not a database.
            char* error = nullptr;
            if (sqlite3_exec(db_, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, &error) !=
                SQLITE_OK) {
                const int code = sqlite3_errcode(db_) & 0xFF;
                std::string message = error != nullptr ? error : sqlite3_errmsg(db_);
                sqlite3_free(error);
                if (code == SQLITE_NOTADB) {
                    throw WellStoreError(path_, "not an SQLite database (" + message + ")");
                }
                throw WellStoreError(path_, "cannot read: " + message);
            }
            execute("PRAGMA foreign_keys = ON");
        } catch (...) {
            sqlite3_close_v2(db_);
            db_ = nullptr;
            throw;
        }
    }

    ~SqliteConnection() override {
        for (auto& entry : statements_) {
            sqlite3_finalize(entry.second.statement);
        }
        // An open transaction is rolled back by closing.
        sqlite3_close_v2(db_);
    }

    SqliteConnection(const SqliteConnection&) = delete;
    SqliteConnection& operator=(const SqliteConnection&) = delete;

    Dialect dialect() const override { return Dialect::Sqlite; }
    const std::string& location() const override { return path_; }

    void execute(const std::string& sql) override {
        char* error = nullptr;
        if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
            std::string message = error != nullptr ? error : sqlite3_errmsg(db_);
            sqlite3_free(error);
            fail(message, sql);
        }
    }

    std::vector<Row> query(const std::string& sql, const std::vector<Value>& params) override {
        const Prepared& prepared = prepare(sql);
        sqlite3_stmt* statement = prepared.statement;
        // Reset whatever happens: a statement left stepping holds its read lock.
        struct Reset {
            sqlite3_stmt* s;
            ~Reset() {
                sqlite3_reset(s);
                sqlite3_clear_bindings(s);
            }
        } reset{statement};
        bind(prepared, sql, params);

        std::vector<Row> rows;
        const int columns = sqlite3_column_count(statement);
        for (;;) {
            const int rc = sqlite3_step(statement);
            if (rc == SQLITE_DONE) {
                break;
            }
            if (rc != SQLITE_ROW) {
                fail(sqlite3_errmsg(db_), sql);
            }
            Row row;
            row.reserve(static_cast<std::size_t>(columns));
            for (int c = 0; c < columns; ++c) {
                row.push_back(column(statement, c, sql));
            }
            rows.push_back(std::move(row));
        }
        return rows;
    }

    bool tableExists(const std::string& name) override {
        // Table names are case-insensitive in SQLite, as unquoted names are in PostgreSQL.
        return !query(
                    "SELECT 1 FROM sqlite_master WHERE type = 'table' AND lower(name) = "
                    "lower($1)",
                    {name})
                    .empty();
    }

    void beginWrite() override { execute("BEGIN IMMEDIATE"); }

  private:
    void checkPath(bool create) const {
        namespace fs = std::filesystem;
        std::error_code ec;
        const fs::path path(path_);
        const auto status = fs::status(path, ec);
        if (fs::is_directory(status)) {
            throw WellStoreError(path_, "is a folder, not a well store file");
        }
        if (fs::exists(status)) {
            return;
        }
        if (!create) {
            throw WellStoreError(path_, "no such well store");
        }
        const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
        if (!fs::is_directory(parent, ec)) {
            throw WellStoreError(path_, "its folder " + parent.string() + " does not exist");
        }
    }

    [[noreturn]] void fail(const std::string& message, const std::string& sql) const {
        throw WellStoreError(path_, message + " (in \"" + sqlHead(sql) + "\")");
    }

    // A statement with the number each of its placeholders spells: SQLite takes $1 as a named
    // parameter and numbers names in order of first appearance, so "$2 ... $1" would bind the
    // first value to $2. Looked up once here (a name lookup walks all the names).
    struct Prepared {
        sqlite3_stmt* statement = nullptr;
        std::vector<std::size_t> numbers;  // of parameter index i + 1
        std::size_t highest = 0;
    };

    const Prepared& prepare(const std::string& sql) {
        const auto found = statements_.find(sql);
        if (found != statements_.end()) {
            return found->second;
        }
        sqlite3_stmt* statement = nullptr;
        const char* tail = nullptr;
        if (sqlite3_prepare_v3(db_, sql.c_str(), static_cast<int>(sql.size() + 1),
                               SQLITE_PREPARE_PERSISTENT, &statement, &tail) != SQLITE_OK) {
            fail(sqlite3_errmsg(db_), sql);
        }
        if (statement == nullptr) {
            fail("no statement to run", sql);
        }
        Prepared prepared;
        prepared.statement = statement;
        try {
            for (; tail != nullptr && *tail != '\0'; ++tail) {
                if (!std::isspace(static_cast<unsigned char>(*tail)) && *tail != ';') {
                    fail("query runs one statement; use execute for several", sql);
                }
            }
            const int count = sqlite3_bind_parameter_count(statement);
            for (int i = 1; i <= count; ++i) {
                const char* name = sqlite3_bind_parameter_name(statement, i);
                std::size_t number = 0;
                const char* end =
                    name != nullptr ? name + std::char_traits<char>::length(name) : name;
                if (name == nullptr || name[0] != '$' ||
                    std::from_chars(name + 1, end, number).ptr != end || number == 0) {
                    fail(std::string("placeholder ") + (name != nullptr ? name : "?") +
                             " is not one of $1, $2, ...",
                         sql);
                }
                prepared.numbers.push_back(number);
                prepared.highest = std::max(prepared.highest, number);
            }
        } catch (...) {
            sqlite3_finalize(statement);
            throw;
        }
        return statements_.emplace(sql, std::move(prepared)).first->second;
    }

    void bind(const Prepared& prepared, const std::string& sql,
              const std::vector<Value>& params) const {
        if (prepared.highest > params.size()) {
            fail("placeholder $" + std::to_string(prepared.highest) + " but " +
                     std::to_string(params.size()) + " parameters given",
                 sql);
        }
        if (prepared.highest != params.size()) {
            fail(std::to_string(params.size()) + " parameters given for placeholders up to $" +
                     std::to_string(prepared.highest),
                 sql);
        }
        for (std::size_t i = 0; i < prepared.numbers.size(); ++i) {
            bindOne(prepared.statement, static_cast<int>(i + 1), params[prepared.numbers[i] - 1],
                    sql);
        }
    }

    void bindOne(sqlite3_stmt* statement, int index, const Value& value,
                 const std::string& sql) const {
        int rc = SQLITE_OK;
        if (std::holds_alternative<std::monostate>(value)) {
            rc = sqlite3_bind_null(statement, index);
        } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
            rc = sqlite3_bind_int64(statement, index, *i);
        } else if (const auto* d = std::get_if<double>(&value)) {
            rc = sqlite3_bind_double(statement, index, *d);
        } else {
            const auto& s = std::get<std::string>(value);
            rc = sqlite3_bind_text64(statement, index, s.data(), s.size(), SQLITE_TRANSIENT,
                                     SQLITE_UTF8);
        }
        if (rc != SQLITE_OK) {
            fail(sqlite3_errmsg(db_), sql);
        }
    }

    Value column(sqlite3_stmt* statement, int c, const std::string& sql) const {
        switch (sqlite3_column_type(statement, c)) {
            case SQLITE_NULL:
                return std::monostate{};
            case SQLITE_INTEGER:
                return static_cast<std::int64_t>(sqlite3_column_int64(statement, c));
            case SQLITE_FLOAT:
                return sqlite3_column_double(statement, c);
            case SQLITE_TEXT: {
                const auto* text = sqlite3_column_text(statement, c);
                const int bytes = sqlite3_column_bytes(statement, c);
                return std::string(reinterpret_cast<const char*>(text),
                                   static_cast<std::size_t>(bytes));
            }
            default:
                fail(std::string("column ") + sqlite3_column_name(statement, c) +
                         " holds a BLOB, which the store does not use",
                     sql);
        }
    }

    std::string path_;
    sqlite3* db_ = nullptr;
    std::unordered_map<std::string, Prepared> statements_;
};

}  // namespace

std::unique_ptr<Connection> openSqlite(const std::string& path, bool create) {
    return std::make_unique<SqliteConnection>(path, create);
}

}  // namespace seisview::wells::detail
