#pragma once
// Borehole samples: points x, y, z, each with a value or a formation's code, read from CSV files
// of samples or from formation-top tables sampled down each hole.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace seisview::borehole {

/// The input could not be read; the message names the file and the line.
class BoreholeError : public std::runtime_error {
  public:
    BoreholeError(const std::string& path, std::int64_t line, const std::string& message)
        : std::runtime_error(path + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                             message),
          path_(path),
          line_(line) {}
    const std::string& path() const { return path_; }
    std::int64_t line() const { return line_; }  // 1-based; 0 when the error is the whole file's

  private:
    std::string path_;
    std::int64_t line_;
};

struct Sample {
    double x = 0.0;
    double y = 0.0;
    double z = 0.0;         // up is positive (elevation), as the samples' coordinates say
    double value = 0.0;     // the value, or the formation's code
    int well = -1;          // index into SampleSet::wells, -1 when the file names no wells
    std::int64_t line = 0;  // the file's line it was read from (named in errors); 0 when none
};

/// A formation: the code its samples carry, 1-based in stratigraphic order (shallowest first).
struct Formation {
    int code = 0;
    std::string name;
    std::string colour;  // "#rrggbb" where the samples' source gives one (a well store); else empty
};

struct SampleSet {
    std::string path;             // where the samples came from
    std::vector<Sample> samples;  // in file order
    std::vector<std::string> wells;
    std::vector<Formation> formations;  // non-empty when the values are formation codes
    std::string valueName = "value";    // the value column's name, or "formation"
    // What reading did, for the user: nothing is dropped silently.
    std::uint64_t rows = 0;           // data rows in the file, bad ones included
    std::uint64_t skippedRows = 0;    // bad rows skipped (only with ReadOptions::skipBadRows)
    std::uint64_t mergedSamples = 0;  // coincident samples merged into others
    std::vector<std::string> notes;   // one line per kind of thing skipped or merged

    bool categorical() const { return !formations.empty(); }
};

/// What to do with samples at the same point.
enum class CoincidentPolicy {
    Mean,   // values averaged into one sample; formations: the same formation merges, different
            // formations at one point are an error naming both lines
    First,  // the first in file order is kept
    Fail,   // an error naming both lines
    Keep,   // all kept as they are (a store keeps what the file says; kriging merges later)
};

struct ReadOptions {
    bool skipBadRows = false;  // else the first bad row is an error naming its line
    CoincidentPolicy coincident = CoincidentPolicy::Mean;
    /// Points closer than this (in every coordinate) count as coincident.
    double coincidentTolerance = 0.0;
    /// Formation tops: the spacing of the samples down each hole, the first half a spacing below
    /// each top (as the reference data's recipe: top + spacing/2, then every spacing to the base).
    double spacing = 10.0;
};

/// Reads a CSV of samples: a header naming the columns x, y, z and either value (or, when there is
/// neither value nor formation, the first other column, e.g. the fourth, whatever its name) or
/// formation; an optional well (or name) column. Any other column is an error naming it.
/// Formations in such a file are coded in order of their median z, highest first, ties by name.
/// A bad row (field count, an empty field, not a finite number) is an error naming the file, the
/// line and the column, or with options.skipBadRows skipped and counted. Coincident samples are
/// then handled by mergeCoincident with options.coincident and options.coincidentTolerance.
SampleSet readSampleCsv(const std::string& path, const ReadOptions& options = {});

/// Samples whose values are indices into `names` (formations by name) coded as readSampleCsv
/// codes a file's formations: 1.. in order of their median z, highest first, ties by name.
void codeFormationsByElevation(SampleSet& set, const std::vector<std::string>& names);

/// A samples CSV or a formation-top table (Tops.h: readTopsTable, then sampleTops at
/// options.spacing), told apart by the header: a table with altitude, top and base columns is a
/// formation-top table.
SampleSet readSamples(const std::string& path, const ReadOptions& options = {});

/// Merges or refuses samples at the same point as `policy` says; counts what it merged or dropped
/// (mergedSamples, and a note). Formation codes are never averaged: different codes at one point
/// are an error under Mean. Exact comparison when tolerance is 0.
void mergeCoincident(SampleSet& set, CoincidentPolicy policy, double tolerance = 0.0);

}  // namespace seisview::borehole
