// The CSV reading shared by the borehole files (Csv.h).
#include "Csv.h"

#include <cfloat>
#include <charconv>
#include <cmath>

namespace seisview::borehole::csv {

std::size_t firstNonUtf8(std::string_view text) {
    const auto* s = reinterpret_cast<const unsigned char*>(text.data());
    const std::size_t n = text.size();
    std::size_t i = 0;
    while (i < n) {
        const unsigned char c = s[i];
        std::size_t length = 0;
        unsigned lowest = 0;
        if (c < 0x80) {
            ++i;
            continue;
        } else if ((c & 0xE0) == 0xC0) {
            length = 2;
            lowest = 0x80;
        } else if ((c & 0xF0) == 0xE0) {
            length = 3;
            lowest = 0x800;
        } else if ((c & 0xF8) == 0xF0 && c <= 0xF4) {
            length = 4;
            lowest = 0x10000;
        } else {
            return i;
        }
        if (i + length > n) {
            return i;
        }
        unsigned code = c & (0xFF >> (length + 1));
        for (std::size_t k = 1; k < length; ++k) {
            if ((s[i + k] & 0xC0) != 0x80) {
                return i;
            }
            code = (code << 6) | (s[i + k] & 0x3F);
        }
        // Overlong forms, surrogates and code points past U+10FFFF are not UTF-8.
        if (code < lowest || (code >= 0xD800 && code <= 0xDFFF) || code > 0x10FFFF) {
            return i;
        }
        i += length;
    }
    return std::string_view::npos;
}

std::string_view trim(std::string_view s, std::string_view chars) {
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
        set.formations.push_back({static_cast<int>(rank) + 1, names[order[rank]], ""});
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

}  // namespace seisview::borehole::csv
