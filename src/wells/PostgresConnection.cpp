// The PostgreSQL backend over libpq, and the two location helpers of WellStore.h (a location is
// a PostgreSQL one by libpq's own URI designators). Parameters go as text for the server to type
// from their use; results come back as text and are typed by their column's OID.

#include <libpq-fe.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <system_error>

#include "Connection.h"
#include "seisview/wells/WellStore.h"

namespace seisview::wells {

namespace {

constexpr const char* kDesignators[] = {"postgresql://", "postgres://"};

bool startsWith(const std::string& s, const char* prefix) {
    return s.compare(0, std::strlen(prefix), prefix) == 0;
}

int hexDigit(char c) {
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
}

std::string percentDecoded(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && hexDigit(s[i + 1]) >= 0 && hexDigit(s[i + 2]) >= 0) {
            out += static_cast<char>(hexDigit(s[i + 1]) * 16 + hexDigit(s[i + 2]));
            i += 2;
        } else {
            out += s[i];
        }
    }
    return out;
}

/// A span [begin, end) of a location that holds a password.
struct Span {
    std::size_t begin;
    std::size_t end;
};

/// Where the passwords of a location are: a URI's user:password@ (which libpq ends at the first
/// '@' or '/') and its password= query parameters, or the password= of a keyword/value string.
std::vector<Span> passwordSpans(const std::string& location) {
    std::vector<Span> spans;
    std::size_t start = std::string::npos;
    for (const char* designator : kDesignators) {
        if (startsWith(location, designator)) {
            start = std::strlen(designator);
        }
    }
    if (start != std::string::npos) {
        const std::size_t stop = location.find_first_of("@/", start);
        if (stop != std::string::npos && location[stop] == '@') {
            const std::size_t colon = location.find(':', start);
            if (colon < stop) {
                spans.push_back({colon + 1, stop});
            }
        }
        const std::size_t question = location.find('?', start);
        for (std::size_t p = question; p != std::string::npos && p < location.size();) {
            const std::size_t key = p + 1;
            const std::size_t next = location.find('&', key);
            const std::size_t end = next == std::string::npos ? location.size() : next;
            const std::size_t equals = location.find('=', key);
            if (equals < end && location.compare(key, equals - key, "password") == 0) {
                spans.push_back({equals + 1, end});
            }
            p = next;
        }
        return spans;
    }
    // keyword = value pairs: a value is a single-quoted string (with \' and \\) or a word.
    for (std::size_t p = 0; p < location.size();) {
        while (p < location.size() && std::isspace(static_cast<unsigned char>(location[p]))) {
            ++p;
        }
        const std::size_t key = p;
        while (p < location.size() && location[p] != '=' &&
               !std::isspace(static_cast<unsigned char>(location[p]))) {
            ++p;
        }
        const std::string keyword = location.substr(key, p - key);
        while (p < location.size() && std::isspace(static_cast<unsigned char>(location[p]))) {
            ++p;
        }
        if (p >= location.size() || location[p] != '=') {
            break;  // not a keyword/value string (or a malformed one): nothing to find
        }
        ++p;
        while (p < location.size() && std::isspace(static_cast<unsigned char>(location[p]))) {
            ++p;
        }
        const std::size_t value = p;
        if (p < location.size() && location[p] == '\'') {
            for (++p; p < location.size() && location[p] != '\''; ++p) {
                if (location[p] == '\\') {
                    ++p;
                }
            }
            p = std::min(p + 1, location.size());
        } else {
            while (p < location.size() && !std::isspace(static_cast<unsigned char>(location[p]))) {
                ++p;
            }
        }
        if (keyword == "password") {
            spans.push_back({value, p});
        }
    }
    return spans;
}

}  // namespace

bool isPostgresLocation(const std::string& location) {
    return std::any_of(std::begin(kDesignators), std::end(kDesignators),
                       [&](const char* d) { return startsWith(location, d); });
}

std::string redactedLocation(const std::string& location) {
    std::string out = location;
    auto spans = passwordSpans(location);
    // From the back, so that earlier spans keep their offsets.
    std::sort(spans.begin(), spans.end(), [](Span a, Span b) { return a.begin > b.begin; });
    for (const Span& span : spans) {
        out.replace(span.begin, span.end - span.begin, "***");
    }
    return out;
}

namespace detail {

namespace {

// Column types by the OIDs of pg_type.h (stable across versions).
constexpr Oid kInt8 = 20;
constexpr Oid kInt2 = 21;
constexpr Oid kInt4 = 23;
constexpr Oid kFloat4 = 700;
constexpr Oid kFloat8 = 701;
constexpr Oid kNumeric = 1700;

/// One line, trimmed: libpq's messages end in newlines and indent their hints with tabs.
std::string oneLine(const std::string& s) {
    std::string out;
    bool space = false;
    for (char c : s) {
        if (std::isspace(static_cast<unsigned char>(c))) {
            space = !out.empty();
            continue;
        }
        if (space) {
            out += ' ';
            space = false;
        }
        out += c;
    }
    return out;
}

std::string sqlHead(const std::string& sql) {
    constexpr std::size_t kHead = 60;
    const std::string line = oneLine(sql);
    if (line.size() <= kHead) {
        return line;
    }
    std::size_t cut = kHead;
    while (cut > 0 && (static_cast<unsigned char>(line[cut]) & 0xC0) == 0x80) {
        --cut;  // not inside a UTF-8 sequence
    }
    return line.substr(0, cut) + "...";
}

/// Shortest text that reads back as the same double (std::to_chars), in PostgreSQL's spelling
/// for the special values.
std::string realText(double d) {
    if (std::isnan(d)) {
        return "NaN";
    }
    if (std::isinf(d)) {
        return d > 0 ? "Infinity" : "-Infinity";
    }
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, d);
    return std::string(buffer, result.ptr);
}

using Result = std::unique_ptr<PGresult, decltype(&PQclear)>;

class PostgresConnection final : public Connection {
  public:
    explicit PostgresConnection(const std::string& uri) : location_(redactedLocation(uri)) {
        for (const Span& span : passwordSpans(uri)) {
            const std::string raw = uri.substr(span.begin, span.end - span.begin);
            if (!raw.empty()) {
                secrets_.push_back(raw);
                secrets_.push_back(percentDecoded(raw));
            }
        }
        // A server that does not answer fails in seconds, not the system's TCP minutes; the
        // connection string's own connect_timeout wins (libpq takes the last value given).
        const char* keys[] = {"connect_timeout", "dbname", nullptr};
        const char* values[] = {"10", uri.c_str(), nullptr};
        conn_ = PQconnectdbParams(keys, values, /*expand_dbname=*/1);
        if (conn_ == nullptr) {
            throw WellStoreError(location_, "cannot connect: out of memory");
        }
        if (PQstatus(conn_) != CONNECTION_OK) {
            // libpq may quote parts of the string it could not parse.
            const std::string message = scrubbed(oneLine(PQerrorMessage(conn_)));
            PQfinish(conn_);
            throw WellStoreError(location_, "cannot connect: " + message);
        }
        PQsetNoticeProcessor(
            conn_, [](void*, const char*) {}, nullptr);  // the layers never print
        try {
            // Shortest exact float output (the default from PostgreSQL 12, asked for to be sure),
            // our strings are UTF-8 whatever the database's encoding.
            execute(
                "SET client_min_messages = warning; SET extra_float_digits = 3; "
                "SET client_encoding = 'UTF8'");
        } catch (...) {
            PQfinish(conn_);
            throw;
        }
    }

    ~PostgresConnection() override { PQfinish(conn_); }

    PostgresConnection(const PostgresConnection&) = delete;
    PostgresConnection& operator=(const PostgresConnection&) = delete;

    Dialect dialect() const override { return Dialect::Postgres; }
    const std::string& location() const override { return location_; }

    void execute(const std::string& sql) override {
        Result result(PQexec(conn_, sql.c_str()), &PQclear);
        check(result.get(), sql);
    }

    std::vector<Row> query(const std::string& sql, const std::vector<Value>& params) override {
        std::vector<std::string> texts(params.size());
        std::vector<const char*> values(params.size(), nullptr);
        for (std::size_t i = 0; i < params.size(); ++i) {
            const Value& p = params[i];
            if (const auto* n = std::get_if<std::int64_t>(&p)) {
                texts[i] = std::to_string(*n);
            } else if (const auto* d = std::get_if<double>(&p)) {
                texts[i] = realText(*d);
            } else if (const auto* s = std::get_if<std::string>(&p)) {
                if (s->find('\0') != std::string::npos) {
                    fail("parameter $" + std::to_string(i + 1) + " holds a NUL character", sql);
                }
                texts[i] = *s;
            } else {
                continue;  // NULL
            }
            values[i] = texts[i].c_str();
        }
        Result result(PQexecParams(conn_, sql.c_str(), static_cast<int>(params.size()), nullptr,
                                   values.data(), nullptr, nullptr, 0),
                      &PQclear);
        check(result.get(), sql);

        std::vector<Row> rows;
        if (PQresultStatus(result.get()) != PGRES_TUPLES_OK) {
            return rows;
        }
        const int fields = PQnfields(result.get());
        const int count = PQntuples(result.get());
        rows.reserve(static_cast<std::size_t>(count));
        for (int r = 0; r < count; ++r) {
            Row row;
            row.reserve(static_cast<std::size_t>(fields));
            for (int f = 0; f < fields; ++f) {
                row.push_back(field(result.get(), r, f, sql));
            }
            rows.push_back(std::move(row));
        }
        return rows;
    }

    bool tableExists(const std::string& name) override {
        // to_regclass reads the name as SQL does (unquoted names fold to lower case) and gives
        // NULL for none; a table of that name elsewhere on the search path does not count.
        return !query(
                    "SELECT 1 FROM pg_class WHERE oid = to_regclass($1) AND relkind IN "
                    "('r', 'p') AND relnamespace = current_schema()::regnamespace",
                    {name})
                    .empty();
    }

    void beginWrite() override { execute("BEGIN"); }

  private:
    std::string scrubbed(std::string message) const {
        for (const std::string& secret : secrets_) {
            for (std::size_t p = message.find(secret); p != std::string::npos;
                 p = message.find(secret, p + 3)) {
                message.replace(p, secret.size(), "***");
            }
        }
        return message;
    }

    [[noreturn]] void fail(const std::string& message, const std::string& sql) const {
        throw WellStoreError(location_, message + " (in \"" + sqlHead(sql) + "\")");
    }

    void check(const PGresult* result, const std::string& sql) const {
        if (result == nullptr) {
            fail(oneLine(PQerrorMessage(conn_)), sql);  // out of memory, or the server is gone
        }
        const auto status = PQresultStatus(result);
        if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK ||
            status == PGRES_EMPTY_QUERY) {
            return;
        }
        // The primary message with its detail and hint, without the "ERROR:  " of the full text.
        const char* primary = PQresultErrorField(result, PG_DIAG_MESSAGE_PRIMARY);
        std::string message = primary != nullptr ? primary : PQresultErrorMessage(result);
        for (const int code : {PG_DIAG_MESSAGE_DETAIL, PG_DIAG_MESSAGE_HINT}) {
            if (primary != nullptr) {
                if (const char* more = PQresultErrorField(result, code)) {
                    message += std::string("; ") + more;
                }
            }
        }
        message = oneLine(message);
        if (message.empty()) {
            message = std::string("statement failed: ") + PQresStatus(status);
        }
        fail(message, sql);
    }

    Value field(const PGresult* result, int r, int f, const std::string& sql) const {
        if (PQgetisnull(result, r, f) != 0) {
            return std::monostate{};
        }
        const char* text = PQgetvalue(result, r, f);
        const char* end = text + PQgetlength(result, r, f);
        switch (PQftype(result, f)) {
            case kInt2:
            case kInt4:
            case kInt8: {
                std::int64_t n = 0;
                const auto parsed = std::from_chars(text, end, n);
                if (parsed.ec != std::errc() || parsed.ptr != end) {
                    badField(result, f, text, "an integer", sql);
                }
                return n;
            }
            case kFloat4:
            case kFloat8:
            case kNumeric: {
                double d = 0.0;
                // from_chars reads NaN and [-]Infinity, whatever the process's locale.
                const auto parsed = std::from_chars(text, end, d);
                if (parsed.ec != std::errc() || parsed.ptr != end) {
                    badField(result, f, text, "a double", sql);
                }
                return d;
            }
            default:
                return std::string(text, end);
        }
    }

    [[noreturn]] void badField(const PGresult* result, int f, const char* text,
                               const char* expected, const std::string& sql) const {
        fail(std::string("column ") + PQfname(result, f) + " holds \"" + text +
                 "\", not readable as " + expected,
             sql);
    }

    std::string location_;
    std::vector<std::string> secrets_;
    PGconn* conn_ = nullptr;
};

}  // namespace

std::unique_ptr<Connection> openPostgres(const std::string& uri) {
    return std::make_unique<PostgresConnection>(uri);
}

}  // namespace detail

}  // namespace seisview::wells
