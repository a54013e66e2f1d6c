// The field accessors of Connection.h. They know no location (the caller does); a wrong type
// means a query that does not fit the schema or a store written by something else, so the message
// says what was expected and what was found.

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>

#include "Connection.h"

namespace seisview::wells::detail {

namespace {

std::string describe(const Value& v) {
    std::ostringstream out;
    if (std::holds_alternative<std::monostate>(v)) {
        out << "NULL";
    } else if (const auto* i = std::get_if<std::int64_t>(&v)) {
        out << "the integer " << *i;
    } else if (const auto* d = std::get_if<double>(&v)) {
        out.precision(17);
        out << "the real " << *d;
    } else {
        const auto& s = std::get<std::string>(v);
        constexpr std::size_t kShown = 40;
        out << "the text \"" << s.substr(0, kShown) << (s.size() > kShown ? "...\"" : "\"");
    }
    return out.str();
}

[[noreturn]] void wrongType(const char* expected, const Value& v) {
    throw std::runtime_error(std::string("expected ") + expected + ", found " + describe(v));
}

}  // namespace

bool isNull(const Value& v) {
    return std::holds_alternative<std::monostate>(v);
}

std::int64_t asInteger(const Value& v) {
    if (const auto* i = std::get_if<std::int64_t>(&v)) {
        return *i;
    }
    // PostgreSQL gives numeric for SUM() and the like, and SQLite a real for an integral value
    // of a REAL column: a real that is exactly an integer loses nothing.
    if (const auto* d = std::get_if<double>(&v)) {
        constexpr double kLimit = 9223372036854775808.0;  // 2^63
        if (std::trunc(*d) == *d && *d >= -kLimit && *d < kLimit) {
            return static_cast<std::int64_t>(*d);
        }
    }
    wrongType("an integer", v);
}

double asReal(const Value& v) {
    if (const auto* d = std::get_if<double>(&v)) {
        return *d;
    }
    if (const auto* i = std::get_if<std::int64_t>(&v)) {
        return static_cast<double>(*i);
    }
    wrongType("a number", v);
}

std::string asText(const Value& v) {
    if (const auto* s = std::get_if<std::string>(&v)) {
        return *s;
    }
    wrongType("text", v);
}

std::optional<double> asOptionalReal(const Value& v) {
    if (isNull(v)) {
        return std::nullopt;
    }
    if (!std::holds_alternative<double>(v) && !std::holds_alternative<std::int64_t>(v)) {
        wrongType("a number or NULL", v);
    }
    return asReal(v);
}

Value optionalReal(const std::optional<double>& v) {
    if (v) {
        return *v;
    }
    return std::monostate{};
}

}  // namespace seisview::wells::detail
