#pragma once
// The CSV reading shared by the borehole files (samples, formation tops, striplogs, well heads):
// libcsv rows that know their line, header matching, numbers checked, bad rows counted. Internal
// to src/borehole.

#include <csv.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "seisview/borehole/Samples.h"

namespace seisview::borehole::csv {

/// The index of the first byte of `text` that is not part of valid UTF-8, npos when all is.
std::size_t firstNonUtf8(std::string_view text);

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
        if (const std::size_t bad = firstNonUtf8(text); bad != std::string::npos) {
            // Names go into stores and JSON, which hold UTF-8 text only.
            char byte[8];
            std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(text[bad]));
            throw BoreholeError(path_, line_,
                                std::string("is not UTF-8 text (byte ") + byte + " at column " +
                                    std::to_string(bad + 1) + "): save the file as UTF-8");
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

std::string_view trim(std::string_view s, std::string_view chars = " \t\r\n");
/// A header field without blanks or quotes around it.
std::string headerName(std::string_view s);
std::string lower(std::string s);
std::string quoted(const std::string& s);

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

Header readHeader(CsvReader& reader, const std::string& path);

/// Parses a finite number; otherwise says why not, for "<column> <why>".
bool parseNumber(std::string_view text, double& out, std::string& why);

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
    void record(std::uint64_t& skippedRows, std::vector<std::string>& notes) const {
        skippedRows += count_;
        if (count_ > 0) {
            notes.push_back(summary());
        }
    }
    void record(SampleSet& set) const { record(set.skippedRows, set.notes); }

  private:
    const std::string& path_;
    bool skip_;
    std::uint64_t count_ = 0;
    std::int64_t firstLine_ = 0;
    std::string firstWhy_;
};

/// R's median(): the mean of the middle two is R's mean(), a long-double sum with a correction.
double rMedian(std::vector<double> v);
/// Codes formations 1..n in the order of their keys (median z or depth), ties by name; fills
/// set.formations and returns the code of each formation index.
std::vector<int> codeFormations(SampleSet& set, const std::vector<std::string>& names,
                                const std::vector<double>& keys, bool descending);
/// The index of `name` in `names`, added when new.
int internName(std::unordered_map<std::string, int>& index, std::vector<std::string>& names,
               const std::string& name);
/// R's seq(from, to, by = by) for from <= to, by > 0 (seq.default's arithmetic, fuzz included).
std::vector<double> rSeq(double from, double to, double by);

}  // namespace seisview::borehole::csv
