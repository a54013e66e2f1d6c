#pragma once
// The fuzz targets' entries, one per parser of outside input. The libFuzzer programs in fuzz/
// call them, and so does tests/fuzz/FuzzRegressionTest.cpp with every saved input, so that a
// crash once found stays fixed. An entry catches what its parser throws by design (errors
// derived from std::runtime_error: SegyError, WorkAreaError, BoreholeError, ...); anything else
// escapes, and is a finding. Each returns the messages of the errors it caught, one a line, so
// that a regression test can check that a fixed input now meets the error meant for it.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace seisview::fuzz {

/// A SEG-Y file: opened (textual, binary and first trace headers), every header field read,
/// the geometry inferred from every trace header and a few traces decoded, as `seis scan` does.
std::string segyEntry(const std::uint8_t* data, std::size_t size);
/// A work area manifest, workarea.json, parsed by workarea::manifestFromJson.
std::string manifestEntry(const std::uint8_t* data, std::size_t size);
/// A work area folder opened by volume::openWorkArea: the input up to its first NUL byte is
/// workarea.json, the rest is the .vti file (and each further array's); a trace mask of ones
/// is written to fit the manifest.
std::string workAreaEntry(const std::uint8_t* data, std::size_t size);
/// A borehole file read as every importer reads it: samples CSV, formation-top table, striplog,
/// well-head table (borehole::readSamples and wells::readImportSource). The first byte picks
/// the options (skip bad rows, the file's extension); the rest is the file.
std::string boreholeEntry(const std::uint8_t* data, std::size_t size);
/// A transfer-function preset's JSON, parsed by scene::transferPresetFromJson and applied.
std::string transferPresetEntry(const std::uint8_t* data, std::size_t size);

struct Entry {
    const char* name;  // the target's name, and its folder under tests/fuzz/regressions
    std::string (*run)(const std::uint8_t*, std::size_t);
};
const std::vector<Entry>& entries();

/// A folder of this process's own in /dev/shm (or the temporary folder), made on first use and
/// removed at exit.
const std::string& scratchFolder();
/// Writes `size` bytes to scratchFolder()/name and returns its path.
std::string writeScratchFile(const std::string& name, const std::uint8_t* data, std::size_t size);

}  // namespace seisview::fuzz
