#pragma once
// Helpers shared by the tests of the `seis` command (SeisCliTest.cpp, WorkAreaCliTest.cpp): running
// the real binary as a child process, reading what it prints, and seeing that a file was left
// alone.

#include <gtest/gtest.h>
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

namespace seisview::test {

// ---------------------------------------------------------------------------------------------
// Running the binary

/// The `seis` binary under test.
const char* seisExecutable();

struct RunResult {
    bool exited = false;  // ended by exit(), not by a signal
    int status = -1;      // exit status when exited
    int signal = 0;       // the signal that ended it otherwise
    bool timedOut = false;
    std::string out;
    std::string err;
};

std::ostream& operator<<(std::ostream& os, const RunResult& r);

struct RunOptions {
    std::string executable = seisExecutable();
    /// Run the child as this user and group (needs root): to test permissions as root.
    std::optional<uid_t> user;
    std::optional<gid_t> group;
    /// Run the child in this folder.
    std::optional<std::filesystem::path> workingDirectory;
    std::chrono::seconds timeout{60};
};

/// A child process started by spawn(); finish() collects its output and reaps it.
struct Child {
    pid_t pid = -1;
    int out = -1;
    int err = -1;
};

/// Starts `executable args...` with standard input from /dev/null and both output streams piped.
Child spawn(const std::vector<std::string>& args, const RunOptions& options = {});

/// Reads the child's output until it closes both streams (killing it after `timeout`) and reaps it.
RunResult finish(Child& child, std::chrono::seconds timeout = std::chrono::seconds(60));

/// Runs `executable args...` with standard input from /dev/null, capturing standard output and
/// standard error, and waits for it to end.
RunResult run(const std::vector<std::string>& args, const RunOptions& options = {});

bool exitedWith(const RunResult& r, int status);

// ---------------------------------------------------------------------------------------------
// What it prints

std::string lower(std::string text);

bool containsInsensitive(const std::string& text, const std::string& part);

bool parseJson(const std::string& text, nlohmann::json& out);

/// An axis of a JSON report ({"first", "last", "step", "count"}) must be these.
void expectAxis(const nlohmann::json& axis, std::int64_t first, std::int64_t last,
                std::int64_t step, std::int64_t count);

// ---------------------------------------------------------------------------------------------
// Files

/// What a user would compare to see that a file or folder was left alone.
struct FileState {
    bool exists = false;
    bool regular = false;
    bool directory = false;
    std::uint64_t size = 0;
    mode_t mode = 0;
    uid_t owner = 0;
    std::int64_t mtimeNs = 0;
    std::string sha256;
};

FileState fileState(const std::filesystem::path& path);

void expectSameState(const FileState& before, const FileState& after,
                     const std::filesystem::path& path);

/// Writes a synthetic survey with `seis synth`.
void synth(const std::filesystem::path& out, const std::vector<std::string>& options);

// ---------------------------------------------------------------------------------------------
// The sample formats, for tests that run over every one

struct FormatCase {
    const char* name;
    int code;
    bool isSigned;
    bool isInteger;
    double lowest;  // the format's range, for integers
    double highest;
};

inline constexpr FormatCase kFormats[] = {
    {"ibm", 1, true, false, 0, 0},
    {"int32", 2, true, true, -2147483648.0, 2147483647.0},
    {"int16", 3, true, true, -32768, 32767},
    {"ieee", 5, true, false, 0, 0},
    {"ieee64", 6, true, false, 0, 0},
    {"int24", 7, true, true, -8388608, 8388607},
    {"int8", 8, true, true, -128, 127},
    {"int64", 9, true, true, -9.3e18, 9.3e18},
    {"uint32", 10, false, true, 0, 4294967295.0},
    {"uint16", 11, false, true, 0, 65535},
    {"uint64", 12, false, true, 0, 1.85e19},
    {"uint24", 15, false, true, 0, 16777215},
    {"uint8", 16, false, true, 0, 255},
};

void PrintTo(const FormatCase& format, std::ostream* os);

/// Names a test of one format and one byte order: "int16_little".
std::string formatCaseName(
    const ::testing::TestParamInfo<std::tuple<FormatCase, std::string>>& param);

}  // namespace seisview::test
