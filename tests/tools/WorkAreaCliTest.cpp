// Tests of the work-area subcommands of `seis` (convert, info, list, delete) as a user meets them:
// the real binary runs as a child process, and the tests look at its exit status, at what it
// prints, and at what it leaves on disk. Interrupted conversions are killed (SIGKILL) or cancelled
// (SIGTERM, SIGINT) while they write.

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "SeisProcess.h"
#include "TestSupport.h"
#include "Version1WorkArea.h"
#include "seisview/segy/HeaderFields.h"
#include "seisview/segy/SegyFile.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using seisview::test::Child;
using seisview::test::containsInsensitive;
using seisview::test::exitedWith;
using seisview::test::expectAxis;
using seisview::test::expectSameState;
using seisview::test::FileState;
using seisview::test::fileState;
using seisview::test::finish;
using seisview::test::FormatCase;
using seisview::test::formatCaseName;
using seisview::test::kFormats;
using seisview::test::parseJson;
using seisview::test::readFile;
using seisview::test::run;
using seisview::test::RunOptions;
using seisview::test::RunResult;
using seisview::test::sha256Hex;
using seisview::test::sharedData;
using seisview::test::spawn;
using seisview::test::synth;
using seisview::test::TempDir;
using seisview::test::writeFile;

// The hidden folder a conversion writes into: ".<name>.seisview-partial-<pid>" beside the target.
constexpr const char* kPartialMarker = ".seisview-partial-";

// ---------------------------------------------------------------------------------------------
// Running the binary (spawn() and finish() in SeisProcess.h let a test act on a running
// conversion).

/// True while the child runs. Does not reap it, so its process id stays taken.
bool stillRunning(const Child& child) {
    siginfo_t info{};
    if (::waitid(P_PID, static_cast<id_t>(child.pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0) {
        return false;
    }
    return info.si_pid == 0;
}

// ---------------------------------------------------------------------------------------------
// Files

/// A file, or a folder and everything under it, by path relative to `root` ("" is `root`).
using TreeState = std::map<std::string, FileState>;

TreeState treeState(const fs::path& root) {
    TreeState tree;
    tree[""] = fileState(root);
    std::error_code error;
    if (tree[""].directory) {
        for (auto it = fs::recursive_directory_iterator(root, error);
             !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
            tree[fs::relative(it->path(), root).string()] = fileState(it->path());
        }
    }
    return tree;
}

void expectSameTree(const TreeState& before, const TreeState& after, const fs::path& root) {
    std::vector<std::string> namesBefore;
    std::vector<std::string> namesAfter;
    for (const auto& entry : before) {
        namesBefore.push_back(entry.first);
    }
    for (const auto& entry : after) {
        namesAfter.push_back(entry.first);
    }
    EXPECT_EQ(namesBefore, namesAfter) << "the files under " << root << " changed";
    for (const auto& [name, state] : before) {
        const auto found = after.find(name);
        if (found != after.end()) {
            expectSameState(state, found->second, root / name);
        }
    }
}

/// The names in a folder, sorted.
std::vector<std::string> namesIn(const fs::path& folder) {
    std::vector<std::string> names;
    std::error_code error;
    for (auto it = fs::directory_iterator(folder, error); !error && it != fs::directory_iterator();
         it.increment(error)) {
        names.push_back(it->path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

/// The hidden temporary folders of conversions in `folder`.
std::vector<std::string> partialsIn(const fs::path& folder) {
    std::vector<std::string> partials;
    for (const std::string& name : namesIn(folder)) {
        if (!name.empty() && name[0] == '.' && name.find(kPartialMarker) != std::string::npos) {
            partials.push_back(name);
        }
    }
    return partials;
}

/// Where the conversion by process `pid` into `target` writes until it is complete.
fs::path partialPath(const fs::path& target, pid_t pid) {
    return target.parent_path() /
           ("." + target.filename().string() + kPartialMarker + std::to_string(pid));
}

std::string fileText(const fs::path& path) {
    const std::vector<std::uint8_t> bytes = readFile(path);
    return {bytes.begin(), bytes.end()};
}

constexpr fs::perms kMode755 = fs::perms::owner_all | fs::perms::group_read |
                               fs::perms::group_exec | fs::perms::others_read |
                               fs::perms::others_exec;
constexpr fs::perms kMode644 =
    fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read;

// ---------------------------------------------------------------------------------------------
// The subcommands

/// A small survey: 6 inlines x 4 crosslines x 50 samples unless told otherwise.
void smallSurvey(const fs::path& out, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> options = {"--inlines", "6", "--crosslines", "4", "--samples", "50"};
    options.insert(options.end(), extra.begin(), extra.end());
    synth(out, options);
}

RunResult convert(const fs::path& source, const fs::path& target,
                  const std::vector<std::string>& extra = {}, const RunOptions& options = {}) {
    std::vector<std::string> args = {"convert", source.string(), target.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args, options);
}

/// `seis convert SOURCE TARGET [extra...]` must succeed.
void convertOk(const fs::path& source, const fs::path& target,
               const std::vector<std::string>& extra = {}) {
    const RunResult r = convert(source, target, extra);
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    ASSERT_TRUE(fs::is_directory(target)) << target;
}

/// Runs `seis info WORKAREA --json` and parses its one JSON object.
void infoJson(const fs::path& workArea, json& report) {
    const RunResult r = run({"info", workArea.string(), "--json"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    ASSERT_TRUE(parseJson(r.out, report)) << "stdout is not one JSON value:\n" << r.out;
    ASSERT_TRUE(report.is_object()) << r.out;
}

/// Runs `seis list FOLDER --json` and parses its one JSON object.
void listJson(const fs::path& folder, json& report) {
    const RunResult r = run({"list", folder.string(), "--json"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    ASSERT_TRUE(parseJson(r.out, report)) << "stdout is not one JSON value:\n" << r.out;
    ASSERT_TRUE(report.is_object()) << r.out;
    ASSERT_TRUE(report.contains("work_areas") && report["work_areas"].is_array()) << r.out;
}

/// A refused conversion: exit status 1, nothing on standard output, a message on standard error
/// that names `path` and says each of `mentions`.
void expectRefusal(const RunResult& r, const fs::path& path,
                   const std::vector<std::string>& mentions = {}) {
    EXPECT_TRUE(r.exited) << "the command crashed: " << r;
    EXPECT_TRUE(exitedWith(r, 1)) << r;
    EXPECT_EQ(r.out, "") << r;
    EXPECT_NE(r.err.find(path.string()), std::string::npos)
        << "the message does not name " << path << ": " << r;
    for (const std::string& word : mentions) {
        EXPECT_TRUE(containsInsensitive(r.err, word))
            << "the message does not say '" << word << "': " << r;
    }
}

std::uint64_t littleEndian64(const std::vector<std::uint8_t>& bytes, std::uint64_t at) {
    std::uint64_t value = 0;
    for (int i = 7; i >= 0; --i) {
        value = (value << 8) | bytes[at + static_cast<std::uint64_t>(i)];
    }
    return value;
}

/// Checks, as a second reader would, that the work area described by `info` holds `source`: every
/// trace of the file, decoded by seisview::segy::SegyFile, at the grid position its inline and
/// crossline numbers give, as little-endian float32 bit for bit, in the order inline-major,
/// crossline, sample fastest; zeros at the positions no trace fills, with the trace mask saying
/// which are which; and the amplitude statistics of the traces.
void expectVolumeHoldsSource(const fs::path& workArea, const json& info, const fs::path& source,
                             std::uint64_t expectedMissing) {
    namespace segy = seisview::segy;
    ASSERT_EQ(info.at("volume").at("axes"), json({"sample", "crossline", "inline"}));
    ASSERT_EQ(info["volume"].at("dtype"), "float32");
    const auto ns = info.at("samples").at("count").get<std::int64_t>();
    const auto nxl = info.at("crossline").at("count").get<std::int64_t>();
    const auto nil = info.at("inline").at("count").get<std::int64_t>();
    const auto xlFirst = info["crossline"].at("first").get<std::int64_t>();
    const auto xlStep = info["crossline"].at("step").get<std::int64_t>();
    const auto ilFirst = info["inline"].at("first").get<std::int64_t>();
    const auto ilStep = info["inline"].at("step").get<std::int64_t>();
    ASSERT_NE(xlStep, 0);
    ASSERT_NE(ilStep, 0);
    const std::int64_t cells = nxl * nil;

    const std::vector<std::uint8_t> volume =
        readFile(workArea / info["volume"].at("path").get<std::string>());
    const auto offset = info["volume"].at("offset").get<std::uint64_t>();
    const std::uint64_t dataBytes = 4ull * static_cast<std::uint64_t>(cells * ns);
    ASSERT_GE(offset, 8u);
    ASSERT_GE(volume.size(), offset + dataBytes) << "the volume file is shorter than its samples";
    EXPECT_EQ(littleEndian64(volume, offset - 8), dataBytes)
        << "the UInt64 byte count before the appended samples";
    const std::string header(volume.begin(), volume.begin() + static_cast<std::ptrdiff_t>(offset));
    EXPECT_EQ(header.rfind("<?xml", 0), 0u) << header;
    EXPECT_NE(header.find("type=\"ImageData\""), std::string::npos) << header;
    EXPECT_NE(header.find("header_type=\"UInt64\""), std::string::npos) << header;
    EXPECT_NE(header.find("byte_order=\"LittleEndian\""), std::string::npos) << header;
    EXPECT_NE(header.find("<AppendedData encoding=\"raw\">"), std::string::npos) << header;
    EXPECT_NE(header.find("Name=\"" + info["volume"].at("array").get<std::string>() + "\""),
              std::string::npos)
        << header;

    const std::vector<std::uint8_t> mask = readFile(workArea / "trace-mask.u8");
    ASSERT_EQ(mask.size(), static_cast<std::size_t>(cells)) << "one byte per trace position";

    std::vector<int> filled(static_cast<std::size_t>(cells), 0);
    double min = std::numeric_limits<double>::infinity();
    double max = -std::numeric_limits<double>::infinity();
    double sum = 0.0;
    double sumOfSquares = 0.0;
    std::uint64_t count = 0;
    std::int64_t mismatchedTraces = 0;
    std::string firstMismatch;
    try {
        const segy::SegyFile file(source.string());
        ASSERT_EQ(file.samplesPerTrace(), ns);
        std::vector<float> trace(static_cast<std::size_t>(ns));
        for (std::int64_t t = 0; t < file.traceCount(); ++t) {
            const std::int64_t il = file.traceField(t, segy::tracebyte::kInline, 4);
            const std::int64_t xl = file.traceField(t, segy::tracebyte::kCrossline, 4);
            ASSERT_EQ((il - ilFirst) % ilStep, 0) << "trace " << t << " inline " << il;
            ASSERT_EQ((xl - xlFirst) % xlStep, 0) << "trace " << t << " crossline " << xl;
            const std::int64_t i = (il - ilFirst) / ilStep;
            const std::int64_t j = (xl - xlFirst) / xlStep;
            ASSERT_TRUE(i >= 0 && i < nil && j >= 0 && j < nxl)
                << "trace " << t << " at " << il << "/" << xl << " is outside the volume's axes";
            const std::int64_t cell = i * nxl + j;
            ++filled[static_cast<std::size_t>(cell)];
            file.readTrace(t, trace.data());
            const std::uint8_t* stored = volume.data() + offset + 4ull * cell * ns;
            for (std::int64_t s = 0; s < ns; ++s) {
                std::uint32_t bits = 0;
                std::memcpy(&bits, &trace[static_cast<std::size_t>(s)], 4);
                const std::uint8_t expected[4] = {
                    static_cast<std::uint8_t>(bits), static_cast<std::uint8_t>(bits >> 8),
                    static_cast<std::uint8_t>(bits >> 16), static_cast<std::uint8_t>(bits >> 24)};
                if (std::memcmp(expected, stored + 4 * s, 4) != 0) {
                    if (mismatchedTraces++ == 0) {
                        float got = 0.0f;
                        const std::uint32_t gotBits =
                            stored[4 * s] | (stored[4 * s + 1] << 8) | (stored[4 * s + 2] << 16) |
                            (static_cast<std::uint32_t>(stored[4 * s + 3]) << 24);
                        std::memcpy(&got, &gotBits, 4);
                        firstMismatch = "trace " + std::to_string(t) + " (inline " +
                                        std::to_string(il) + ", crossline " + std::to_string(xl) +
                                        ") sample " + std::to_string(s) + ": the file has " +
                                        std::to_string(trace[static_cast<std::size_t>(s)]) +
                                        ", the volume " + std::to_string(got);
                    }
                    break;
                }
            }
            for (const float v : trace) {
                if (std::isfinite(v)) {
                    min = std::min(min, static_cast<double>(v));
                    max = std::max(max, static_cast<double>(v));
                    sum += v;
                    sumOfSquares += static_cast<double>(v) * v;
                    ++count;
                }
            }
        }
    } catch (const std::exception& e) {
        FAIL() << "cannot read " << source << " for comparison: " << e.what();
    }
    EXPECT_EQ(mismatchedTraces, 0) << "traces differ from the source; the first: " << firstMismatch;

    std::uint64_t missing = 0;
    std::int64_t wrongMask = 0;
    std::int64_t nonZeroHoles = 0;
    for (std::int64_t cell = 0; cell < cells; ++cell) {
        const bool present = filled[static_cast<std::size_t>(cell)] > 0;
        EXPECT_LE(filled[static_cast<std::size_t>(cell)], 1) << "two traces at cell " << cell;
        wrongMask += (mask[static_cast<std::size_t>(cell)] == (present ? 1 : 0)) ? 0 : 1;
        if (!present) {
            ++missing;
            const std::uint8_t* stored = volume.data() + offset + 4ull * cell * ns;
            nonZeroHoles += std::any_of(stored, stored + 4 * ns, [](std::uint8_t b) { return b; });
        }
    }
    EXPECT_EQ(missing, expectedMissing) << "positions no trace of the source fills";
    EXPECT_EQ(wrongMask, 0) << "trace-mask bytes that disagree with the source's traces";
    EXPECT_EQ(nonZeroHoles, 0) << "missing traces whose samples are not 0";
    EXPECT_EQ(info.at("missing_traces"), expectedMissing);

    const json& statistics = info.at("statistics");
    ASSERT_GT(count, 0u);
    EXPECT_DOUBLE_EQ(statistics.at("min").get<double>(), min) << statistics;
    EXPECT_DOUBLE_EQ(statistics.at("max").get<double>(), max) << statistics;
    const double scale = std::max(std::fabs(min), std::fabs(max));
    EXPECT_NEAR(statistics.at("mean").get<double>(), sum / count, 1e-9 * scale) << statistics;
    EXPECT_NEAR(statistics.at("rms").get<double>(), std::sqrt(sumOfSquares / count), 1e-9 * scale)
        << statistics;
    const json& percentiles = statistics.at("percentiles");
    ASSERT_TRUE(percentiles.is_object()) << statistics;
    EXPECT_EQ(percentiles.size(), 6u) << statistics;
    double previous = min;
    for (const auto& [name, value] : percentiles.items()) {
        const double v = value.get<double>();
        EXPECT_GE(v, previous) << "percentile " << name << " out of order: " << statistics;
        EXPECT_LE(v, max) << "percentile " << name << ": " << statistics;
        previous = v;
    }
}

// ---------------------------------------------------------------------------------------------
// 1. A conversion: exactly the work area's files, and the survey in them.

TEST(Convert, MakesAWorkAreaThatHoldsTheSurvey) {
    TempDir dir;
    const fs::path source = dir / "survey.sgy";
    ASSERT_NO_FATAL_FAILURE(
        synth(source, {"--inlines", "7", "--crosslines", "5", "--samples", "33", "--first-inline",
                       "300", "--first-crossline", "40", "--inline-step", "2", "--crossline-step",
                       "3", "--interval-us", "2000"}));
    const FileState sourceBefore = fileState(source);

    // Relative paths, from the folder they are in: the manifest must still name the source fully.
    RunOptions here;
    here.workingDirectory = dir.path();
    const RunResult r = run({"convert", "survey.sgy", "wa"}, here);
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_EQ(r.err, "") << "no progress bar or warnings when standard error is not a terminal";
    const fs::path workArea = dir / "wa";
    EXPECT_NE(r.out.find(workArea.string()), std::string::npos) << r;

    EXPECT_EQ(namesIn(workArea),
              (std::vector<std::string>{"amplitude-histogram.json", "trace-mask.u8", "volume.vti",
                                        "workarea.json"}));
    EXPECT_EQ(namesIn(dir.path()), (std::vector<std::string>{"survey.sgy", "wa"}))
        << "a temporary folder was left beside the work area";
    expectSameState(sourceBefore, fileState(source), source);

    json info;
    ASSERT_NO_FATAL_FAILURE(infoJson(workArea, info));
    for (const char* key :
         {"volume", "inline", "crossline", "samples", "statistics", "missing_traces", "source"}) {
        EXPECT_TRUE(info.contains(key)) << "no key " << key << " in " << info.dump(2);
    }
    ASSERT_FALSE(::testing::Test::HasFailure());
    for (const char* key : {"path", "array", "offset", "dtype", "axes"}) {
        EXPECT_TRUE(info["volume"].contains(key)) << "no volume." << key << " in " << info.dump(2);
    }
    ASSERT_FALSE(::testing::Test::HasFailure());
    EXPECT_EQ(info["volume"]["path"], "volume.vti");
    EXPECT_EQ(info["volume"]["dtype"], "float32");
    EXPECT_EQ(info["volume"]["axes"], json({"sample", "crossline", "inline"}));
    EXPECT_EQ(info["volume"]["offset"].get<std::uint64_t>() % 64, 0u)
        << "the samples must start on a 64-byte boundary";
    expectAxis(info["inline"], 300, 312, 2, 7);
    expectAxis(info["crossline"], 40, 52, 3, 5);
    EXPECT_EQ(info["samples"].at("count"), 33);
    EXPECT_DOUBLE_EQ(info["samples"].at("interval_us").get<double>(), 2000.0);
    EXPECT_DOUBLE_EQ(info["samples"].at("first_ms").get<double>(), 0.0);
    EXPECT_EQ(info["missing_traces"], 0);

    const json& from = info["source"];
    ASSERT_TRUE(from.is_object()) << info.dump(2);
    const fs::path recorded = from.at("path").get<std::string>();
    EXPECT_TRUE(recorded.is_absolute()) << recorded;
    std::error_code error;
    EXPECT_TRUE(fs::equivalent(recorded, source, error)) << recorded << " is not " << source;
    EXPECT_EQ(from.at("changed"), false) << from;
    EXPECT_EQ(from.at("size"), fs::file_size(source)) << from;

    ASSERT_NO_FATAL_FAILURE(expectVolumeHoldsSource(workArea, info, source, 0));
}

TEST(Convert, DecreasingInlinesKeepTheirGridOrder) {
    TempDir dir;
    const fs::path source = dir / "decreasing.sgy";
    ASSERT_NO_FATAL_FAILURE(synth(
        source, {"--inlines", "6", "--crosslines", "5", "--samples", "20", "--inline-step", "-2"}));
    const fs::path workArea = dir / "wa";
    ASSERT_NO_FATAL_FAILURE(convertOk(source, workArea));
    json info;
    ASSERT_NO_FATAL_FAILURE(infoJson(workArea, info));
    expectAxis(info["inline"], 1000, 990, -2, 6);
    ASSERT_NO_FATAL_FAILURE(expectVolumeHoldsSource(workArea, info, source, 0));
}

TEST(Convert, ADepthSurveySaysItsUnit) {
    TempDir dir;
    const fs::path source = dir / "depth.sgy";
    ASSERT_NO_FATAL_FAILURE(synth(source, {"--inlines", "3", "--crosslines", "4", "--samples", "20",
                                           "--interval-us", "5000"}));
    const fs::path workArea = dir / "wa";
    const RunResult r =
        run({"convert", source.string(), workArea.string(), "--vertical-unit", "m"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json info;
    ASSERT_NO_FATAL_FAILURE(infoJson(workArea, info));
    EXPECT_EQ(info["samples"].at("unit"), "m");
    const RunResult text = run({"info", workArea.string()});
    ASSERT_TRUE(exitedWith(text, 0)) << text;
    EXPECT_NE(text.out.find("20 at 5 m from 0 m"), std::string::npos) << text.out;
    // Anything else is refused before a byte is written.
    const RunResult bad =
        run({"convert", source.string(), (dir / "wb").string(), "--vertical-unit", "s"});
    EXPECT_TRUE(exitedWith(bad, 2)) << bad;
    EXPECT_FALSE(fs::exists(dir / "wb"));
}

// The round trip of `seis synth` files in every format it writes, in both byte orders.
class ConvertFormatTest : public ::testing::TestWithParam<std::tuple<FormatCase, std::string>> {};

TEST_P(ConvertFormatTest, HoldsWhatTheFileDecodesTo) {
    const FormatCase& format = std::get<0>(GetParam());
    const std::string& endian = std::get<1>(GetParam());
    TempDir dir;
    const fs::path source = dir / "survey.sgy";
    ASSERT_NO_FATAL_FAILURE(synth(source, {"--inlines", "4", "--crosslines", "3", "--samples", "40",
                                           "--format", format.name, "--endian", endian}));
    const fs::path workArea = dir / "wa";
    ASSERT_NO_FATAL_FAILURE(convertOk(source, workArea));
    json info;
    ASSERT_NO_FATAL_FAILURE(infoJson(workArea, info));
    EXPECT_EQ(info["source"].at("format"), format.code);
    EXPECT_EQ(info["source"].at("endian"), endian);
    ASSERT_NO_FATAL_FAILURE(expectVolumeHoldsSource(workArea, info, source, 0));
}

INSTANTIATE_TEST_SUITE_P(EveryFormat, ConvertFormatTest,
                         ::testing::Combine(::testing::ValuesIn(kFormats),
                                            ::testing::Values("big", "little")),
                         formatCaseName);

// ---------------------------------------------------------------------------------------------
// 2. An existing target.

TEST(Convert, RefusesToOverwriteAWorkAreaWithoutForce) {
    TempDir dir;
    const fs::path source = dir / "survey.sgy";
    ASSERT_NO_FATAL_FAILURE(smallSurvey(source));
    const fs::path workArea = dir / "wa";
    ASSERT_NO_FATAL_FAILURE(convertOk(source, workArea));
    const std::string manifest = fileText(workArea / "workarea.json");
    const TreeState before = treeState(workArea);

    const RunResult again = convert(source, workArea);
    expectRefusal(again, workArea, {"exists", "--force"});
    EXPECT_EQ(fileText(workArea / "workarea.json"), manifest);
    expectSameTree(before, treeState(workArea), workArea);
    EXPECT_TRUE(partialsIn(dir.path()).empty()) << "left a temporary folder";
}

TEST(Convert, ForceReplacesTheWorkArea) {
    TempDir dir;
    const fs::path first = dir / "first.sgy";
    const fs::path second = dir / "second.sgy";
    ASSERT_NO_FATAL_FAILURE(smallSurvey(first));
    ASSERT_NO_FATAL_FAILURE(
        synth(second, {"--inlines", "9", "--crosslines", "7", "--samples", "30", "--seed", "7"}));
    const fs::path workArea = dir / "wa";
    ASSERT_NO_FATAL_FAILURE(convertOk(first, workArea));

    const RunResult r = convert(second, workArea, {"--force"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_EQ(namesIn(workArea),
              (std::vector<std::string>{"amplitude-histogram.json", "trace-mask.u8", "volume.vti",
                                        "workarea.json"}));
    EXPECT_EQ(namesIn(dir.path()), (std::vector<std::string>{"first.sgy", "second.sgy", "wa"}))
        << "the old work area or a temporary folder was left behind";
    json info;
    ASSERT_NO_FATAL_FAILURE(infoJson(workArea, info));
    std::error_code error;
    EXPECT_TRUE(fs::equivalent(info["source"].at("path").get<std::string>(), second, error))
        << info["source"];
    expectAxis(info["inline"], 1000, 1008, 1, 9);
    expectAxis(info["crossline"], 2000, 2006, 1, 7);
    EXPECT_EQ(info["samples"].at("count"), 30);
    ASSERT_NO_FATAL_FAILURE(expectVolumeHoldsSource(workArea, info, second, 0));
}

TEST(Convert, RefusesATargetThatIsNotAWorkArea) {
    TempDir dir;
    const fs::path source = dir / "survey.sgy";
    ASSERT_NO_FATAL_FAILURE(smallSurvey(source));
    const fs::path folder = dir / "notes";
    fs::create_directory(folder);
    writeFile(folder / "todo.txt", {'k', 'e', 'e', 'p', '\n'});
    const fs::path file = dir / "report.txt";
    writeFile(file, {'m', 'i', 'n', 'e', '\n'});

    for (const fs::path& target : {folder, file}) {
        for (const bool force : {false, true}) {
            SCOPED_TRACE(target.string() + (force ? " --force" : ""));
            const TreeState before = treeState(target);
            const RunResult r =
                convert(source, target,
                        force ? std::vector<std::string>{"--force"} : std::vector<std::string>{});
            expectRefusal(r, target, {"not a work area"});
            expectSameTree(before, treeState(target), target);
            EXPECT_TRUE(partialsIn(dir.path()).empty()) << "left a temporary folder";
        }
    }
}

// `wa/` is the folder `wa`, as for every other command: what a shell's completion gives for a
// work area that exists already.
TEST(Convert, TrailingSlashNamesTheSameFolder) {
    TempDir dir;
    const fs::path source = dir / "survey.sgy";
    ASSERT_NO_FATAL_FAILURE(smallSurvey(source));
    const std::string withSlash = (dir / "wa").string() + "/";
    const RunResult made = convert(source, withSlash);
    EXPECT_TRUE(exitedWith(made, 0)) << made;
    EXPECT_TRUE(fs::is_regular_file(dir / "wa" / "workarea.json"));

    ASSERT_NO_FATAL_FAILURE(convertOk(source, dir / "wa", {"--force"}));
    const RunResult replaced = convert(source, withSlash, {"--force"});
    EXPECT_TRUE(exitedWith(replaced, 0)) << replaced;
    EXPECT_EQ(namesIn(dir.path()), (std::vector<std::string>{"survey.sgy", "wa"}));
}

// ---------------------------------------------------------------------------------------------
// 3. Sources that are refused.

void expectSourceRefused(const fs::path& source, const std::vector<std::string>& mentions) {
    TempDir dir;
    const fs::path workArea = dir / "wa";
    const FileState before = fileState(source);
    const RunResult r = convert(source, workArea);
    expectRefusal(r, source, mentions);
    EXPECT_FALSE(fs::exists(workArea)) << "a work area was made from a refused source";
    EXPECT_TRUE(namesIn(dir.path()).empty()) << "the conversion left files in the target folder";
    expectSameState(before, fileState(source), source);
}

TEST(Convert, RefusesAnUnstructuredSource) {
    const fs::path source = sharedData() / "segy/segyio/tutorials/viking_small.segy";
    SEISVIEW_REQUIRE_SHARED(source);
    expectSourceRefused(source, {"unstructured"});
}

TEST(Convert, RefusesAPreStackSource) {
    const fs::path source = sharedData() / "segy/segyio/small-ps.sgy";
    SEISVIEW_REQUIRE_SHARED(source);
    expectSourceRefused(source, {"pre-stack"});
}

TEST(Convert, ForceWithARefusedSourceKeepsTheWorkArea) {
    const fs::path unstructured = sharedData() / "segy/segyio/tutorials/viking_small.segy";
    SEISVIEW_REQUIRE_SHARED(unstructured);
    TempDir dir;
    const fs::path source = dir / "survey.sgy";
    ASSERT_NO_FATAL_FAILURE(smallSurvey(source));
    const fs::path workArea = dir / "wa";
    ASSERT_NO_FATAL_FAILURE(convertOk(source, workArea));
    const TreeState before = treeState(workArea);
    const RunResult r = convert(unstructured, workArea, {"--force"});
    expectRefusal(r, unstructured, {"unstructured"});
    expectSameTree(before, treeState(workArea), workArea);
    EXPECT_EQ(namesIn(dir.path()), (std::vector<std::string>{"survey.sgy", "wa"}));
}

TEST(Convert, RefusesATruncatedSource) {
    TempDir sources;
    const fs::path whole = sources / "whole.sgy";
    ASSERT_NO_FATAL_FAILURE(smallSurvey(whole));
    std::vector<std::uint8_t> bytes = readFile(whole);
    bytes.resize(bytes.size() - 100);  // into the last trace
    const fs::path cut = sources / "cut.sgy";
    writeFile(cut, bytes);
    expectSourceRefused(cut, {});
}

TEST(Convert, RefusesAMissingSource) {
    TempDir sources;
    expectSourceRefused(sources / "no-such.sgy", {});
    EXPECT_FALSE(fs::exists(sources / "no-such.sgy"));
}

TEST(Convert, RefusesATargetInAMissingFolder) {
    TempDir dir;
    const fs::path source = dir / "survey.sgy";
    ASSERT_NO_FATAL_FAILURE(smallSurvey(source));
    const fs::path target = dir / "no-such-folder" / "wa";
    const RunResult r = convert(source, target);
    expectRefusal(r, dir / "no-such-folder");
    EXPECT_FALSE(fs::exists(dir / "no-such-folder"));
}

// ---------------------------------------------------------------------------------------------
// 4. A folder the user may not write in.

TEST(Convert, ReadOnlyTargetFolder) {
    constexpr uid_t kNobody = 65534;
    constexpr gid_t kNogroup = 65534;
    TempDir dir;
    fs::permissions(dir.path(), kMode755);
    const fs::path source = dir / "survey.sgy";
    ASSERT_NO_FATAL_FAILURE(smallSurvey(source));
    fs::permissions(source, kMode644);
    const fs::path locked = dir / "locked";
    fs::create_directory(locked);
    RunOptions options;
    if (::geteuid() == 0) {
        // As root every folder is writable: run seis as nobody, for whom a root-owned 0755 folder
        // is read-only. seis is copied beside the survey in case the build folder is closed to
        // nobody.
        fs::permissions(locked, kMode755);
        options.user = kNobody;
        options.group = kNogroup;
        const fs::path seis = dir / "seis";
        fs::copy_file(SEIS_EXECUTABLE, seis);
        fs::permissions(seis, kMode755);
        options.executable = seis.string();
        const RunResult probe = run({"--help"}, options);
        ASSERT_TRUE(exitedWith(probe, 0)) << "seis does not run as nobody: " << probe;
        const RunResult readable = run({"scan", source.string()}, options);
        ASSERT_TRUE(exitedWith(readable, 0)) << "nobody cannot read the survey: " << readable;
    } else {
        fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec |
                                    fs::perms::group_read | fs::perms::group_exec |
                                    fs::perms::others_read | fs::perms::others_exec);
    }
    const TreeState before = treeState(locked);
    const FileState sourceBefore = fileState(source);
    const fs::path target = locked / "wa";
    const RunResult r = convert(source, target, {}, options);
    expectRefusal(r, locked, {"permission denied"});
    EXPECT_TRUE(namesIn(locked).empty()) << "the conversion created files in the folder";
    expectSameTree(before, treeState(locked), locked);
    expectSameState(sourceBefore, fileState(source), source);
}

// ---------------------------------------------------------------------------------------------
// 5 and 6. Conversions killed or cancelled while they write. The survey is large enough that
// writing takes over a second (about 380 MB); it is made once and kept beside the test binary, so
// that the test processes ctest starts one by one share it.

constexpr std::int64_t kBigInlines = 300;
constexpr std::int64_t kBigCrosslines = 300;
constexpr std::int64_t kBigSamples = 1000;
constexpr std::uint64_t kBigSize =
    3600 + static_cast<std::uint64_t>(kBigInlines * kBigCrosslines) * (240 + 4 * kBigSamples);

/// Makes the big survey in `folder` (under a temporary name, renamed into place) unless it is
/// there already. Returns its path, or nothing when it cannot be made there.
std::optional<fs::path> bigSurveyIn(const fs::path& folder) {
    const fs::path path = folder / "workarea-cli-survey-300x300x1000.sgy";
    std::error_code error;
    if (fs::file_size(path, error) == kBigSize && !error) {
        return path;
    }
    const fs::path partial =
        folder / ("workarea-cli-survey-" + std::to_string(::getpid()) + ".partial.sgy");
    const RunResult r =
        run({"synth", partial.string(), "--inlines", std::to_string(kBigInlines), "--crosslines",
             std::to_string(kBigCrosslines), "--samples", std::to_string(kBigSamples)});
    if (!exitedWith(r, 0) || fs::file_size(partial, error) != kBigSize) {
        std::cerr << "cannot make the big survey in " << folder << ": " << r << "\n";
        fs::remove(partial, error);
        return std::nullopt;
    }
    fs::rename(partial, path, error);
    if (error) {
        fs::remove(partial, error);
        return std::nullopt;
    }
    return path;
}

class InterruptedConversionTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        std::error_code error;
        const fs::path binary = fs::read_symlink("/proc/self/exe", error);
        std::optional<fs::path> made;
        if (!error) {
            made = bigSurveyIn(binary.parent_path());
        }
        if (!made) {
            fallback_ = new TempDir;
            made = bigSurveyIn(fallback_->path());
        }
        big_ = made.value_or(fs::path());
    }
    static void TearDownTestSuite() {
        delete fallback_;
        fallback_ = nullptr;
    }
    void SetUp() override { ASSERT_FALSE(big_.empty()) << "could not make the big survey"; }

    /// Waits until `child`, converting into `target`, writes its volume (its temporary folder
    /// holds volume.vti), then `settle` more. False when the child ended first.
    static bool waitUntilWriting(const Child& child, const fs::path& target,
                                 std::chrono::milliseconds settle) {
        const fs::path volume = partialPath(target, child.pid) / "volume.vti";
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
        while (std::chrono::steady_clock::now() < deadline && stillRunning(child)) {
            std::error_code error;
            if (fs::exists(volume, error)) {
                std::this_thread::sleep_for(settle);
                return stillRunning(child);
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        return false;
    }

    /// Starts `seis convert BIG TARGET [extra...]`, and sends `signal` once it writes.
    RunResult interrupt(const fs::path& target, int signal,
                        const std::vector<std::string>& extra = {}) {
        std::vector<std::string> args = {"convert", big_.string(), target.string()};
        args.insert(args.end(), extra.begin(), extra.end());
        Child child = spawn(args);
        if (child.pid < 0) {
            return {};
        }
        pid_ = child.pid;
        // A kill lands a little later, in the middle of writing; a cancel is sent at once, as
        // the converter only listens for it while it decodes, which is quick on many cores.
        const auto settle = std::chrono::milliseconds(signal == SIGKILL ? 50 : 5);
        const bool writing = waitUntilWriting(child, target, settle);
        if (writing) {
            ::kill(child.pid, signal);
        }
        RunResult result = finish(child);
        EXPECT_TRUE(writing) << "the conversion was not seen writing (it ended first, or never "
                                "made its temporary folder): "
                             << result;
        return result;
    }

    /// A small work area at `target`.
    void previousWorkArea(const fs::path& target) {
        const fs::path source = dir_ / "previous.sgy";
        ASSERT_NO_FATAL_FAILURE(smallSurvey(source));
        ASSERT_NO_FATAL_FAILURE(convertOk(source, target));
    }

    static fs::path big_;
    static TempDir* fallback_;
    TempDir dir_;
    pid_t pid_ = -1;  // of the last interrupted conversion
};

fs::path InterruptedConversionTest::big_;
TempDir* InterruptedConversionTest::fallback_ = nullptr;

TEST_F(InterruptedConversionTest, KillNineLeavesNoWorkArea) {
    const fs::path target = dir_ / "wa";
    const RunResult killed = interrupt(target, SIGKILL);
    ASSERT_FALSE(::testing::Test::HasFailure());
    ASSERT_FALSE(killed.exited) << killed;
    EXPECT_EQ(killed.signal, SIGKILL) << killed;

    EXPECT_FALSE(fs::exists(target)) << "a killed conversion left something at the target";
    const RunResult info = run({"info", target.string()});
    EXPECT_TRUE(exitedWith(info, 1)) << info;
    json list;
    ASSERT_NO_FATAL_FAILURE(listJson(dir_.path(), list));
    EXPECT_TRUE(list["work_areas"].empty()) << "a half-written work area is listed: " << list;
    const fs::path stale = partialPath(target, pid_);
    EXPECT_TRUE(fs::is_directory(stale))
        << "expected the dead conversion's temporary folder, which kill -9 leaves: "
        << ::testing::PrintToString(namesIn(dir_.path()));

    // The next conversion into the same target works, and clears the dead one's leftovers.
    const RunResult again = convert(big_, target);
    ASSERT_TRUE(exitedWith(again, 0)) << again;
    EXPECT_FALSE(fs::exists(stale)) << "the dead conversion's temporary folder is still there";
    EXPECT_EQ(namesIn(dir_.path()), std::vector<std::string>{"wa"});
    json report;
    ASSERT_NO_FATAL_FAILURE(infoJson(target, report));
    EXPECT_EQ(report["inline"].at("count"), kBigInlines);
    EXPECT_EQ(report["crossline"].at("count"), kBigCrosslines);
    EXPECT_EQ(report["samples"].at("count"), kBigSamples);
    EXPECT_EQ(report["missing_traces"], 0);
    EXPECT_EQ(fs::file_size(target / "volume.vti"),
              report["volume"].at("offset").get<std::uint64_t>() +
                  4ull * kBigInlines * kBigCrosslines * kBigSamples +
                  std::string("\n  </AppendedData>\n</VTKFile>\n").size());
}

TEST_F(InterruptedConversionTest, KillNineWithForceKeepsThePreviousWorkArea) {
    const fs::path target = dir_ / "wa";
    ASSERT_NO_FATAL_FAILURE(previousWorkArea(target));
    const std::string manifest = fileText(target / "workarea.json");
    const TreeState before = treeState(target);

    const RunResult killed = interrupt(target, SIGKILL, {"--force"});
    ASSERT_FALSE(::testing::Test::HasFailure());
    ASSERT_FALSE(killed.exited) << killed;

    EXPECT_EQ(fileText(target / "workarea.json"), manifest);
    expectSameTree(before, treeState(target), target);
    json info;
    ASSERT_NO_FATAL_FAILURE(infoJson(target, info));
    EXPECT_EQ(info["inline"].at("count"), 6);
    json list;
    ASSERT_NO_FATAL_FAILURE(listJson(dir_.path(), list));
    ASSERT_EQ(list["work_areas"].size(), 1u) << list;
    EXPECT_EQ(list["work_areas"][0].at("inlines"), 6) << list;

    // A later conversion with --force replaces it and clears the dead one's leftovers.
    const fs::path stale = partialPath(target, pid_);
    const fs::path other = dir_ / "other.sgy";
    ASSERT_NO_FATAL_FAILURE(
        synth(other, {"--inlines", "3", "--crosslines", "4", "--samples", "50"}));
    ASSERT_NO_FATAL_FAILURE(convertOk(other, target, {"--force"}));
    EXPECT_FALSE(fs::exists(stale)) << "the dead conversion's temporary folder is still there";
    EXPECT_TRUE(partialsIn(dir_.path()).empty());
    ASSERT_NO_FATAL_FAILURE(infoJson(target, info));
    EXPECT_EQ(info["inline"].at("count"), 3);
}

void expectCancelled(const RunResult& r) {
    EXPECT_TRUE(r.exited) << "the conversion died of the signal instead of cancelling: " << r;
    EXPECT_TRUE(exitedWith(r, 1)) << r;
    EXPECT_TRUE(containsInsensitive(r.err, "cancel"))
        << "the message does not say cancelled: " << r;
}

TEST_F(InterruptedConversionTest, SigtermCancelsCleanly) {
    const fs::path target = dir_ / "wa";
    const RunResult r = interrupt(target, SIGTERM);
    ASSERT_FALSE(::testing::Test::HasFailure());
    expectCancelled(r);
    EXPECT_FALSE(fs::exists(target));
    EXPECT_TRUE(namesIn(dir_.path()).empty())
        << "a cancelled conversion left files: " << ::testing::PrintToString(namesIn(dir_.path()));
}

TEST_F(InterruptedConversionTest, SigintCancelsCleanly) {
    const fs::path target = dir_ / "wa";
    const RunResult r = interrupt(target, SIGINT);
    ASSERT_FALSE(::testing::Test::HasFailure());
    expectCancelled(r);
    EXPECT_FALSE(fs::exists(target));
    EXPECT_TRUE(namesIn(dir_.path()).empty())
        << "a cancelled conversion left files: " << ::testing::PrintToString(namesIn(dir_.path()));
}

TEST_F(InterruptedConversionTest, CancelWithForceKeepsThePreviousWorkArea) {
    const fs::path target = dir_ / "wa";
    ASSERT_NO_FATAL_FAILURE(previousWorkArea(target));
    const TreeState before = treeState(target);
    const RunResult r = interrupt(target, SIGTERM, {"--force"});
    ASSERT_FALSE(::testing::Test::HasFailure());
    expectCancelled(r);
    expectSameTree(before, treeState(target), target);
    EXPECT_EQ(namesIn(dir_.path()), (std::vector<std::string>{"previous.sgy", "wa"}))
        << "a cancelled conversion left files";
    json info;
    ASSERT_NO_FATAL_FAILURE(infoJson(target, info));
    EXPECT_EQ(info["inline"].at("count"), 6);
}

// ---------------------------------------------------------------------------------------------
// 7. A source that changes after the conversion.

class ChangedSourceTest : public ::testing::Test {
  protected:
    void SetUp() override {
        source_ = dir_ / "survey.sgy";
        workArea_ = dir_ / "wa";
        ASSERT_NO_FATAL_FAILURE(smallSurvey(source_));
        ASSERT_NO_FATAL_FAILURE(convertOk(source_, workArea_));
        json info;
        ASSERT_NO_FATAL_FAILURE(infoJson(workArea_, info));
        ASSERT_EQ(info["source"].at("changed"), false) << info["source"];
        const RunResult text = run({"info", workArea_.string()});
        ASSERT_TRUE(exitedWith(text, 0)) << text;
        ASSERT_FALSE(containsInsensitive(text.out, "changed") ||
                     containsInsensitive(text.out, "modified"))
            << "a warning about an unchanged source: " << text;
        json list;
        ASSERT_NO_FATAL_FAILURE(listJson(dir_.path(), list));
        ASSERT_EQ(list["work_areas"].size(), 1u) << list;
        ASSERT_EQ(list["work_areas"][0].at("source_changed"), false) << list;
    }

    /// info --json, text info and list --json all say the source changed.
    void expectNoticed() {
        json info;
        ASSERT_NO_FATAL_FAILURE(infoJson(workArea_, info));
        EXPECT_EQ(info["source"].at("changed"), true) << info["source"];
        ASSERT_TRUE(info["source"].contains("change")) << info["source"];
        EXPECT_TRUE(info["source"]["change"].is_string() &&
                    !info["source"]["change"].get<std::string>().empty())
            << info["source"];
        const RunResult text = run({"info", workArea_.string()});
        ASSERT_TRUE(exitedWith(text, 0)) << text;
        EXPECT_TRUE(containsInsensitive(text.out, "changed") ||
                    containsInsensitive(text.out, "modified") ||
                    containsInsensitive(text.out, "gone"))
            << "seis info does not say the source changed: " << text;
        json list;
        ASSERT_NO_FATAL_FAILURE(listJson(dir_.path(), list));
        ASSERT_EQ(list["work_areas"].size(), 1u) << list;
        EXPECT_EQ(list["work_areas"][0].at("source_changed"), true) << list;
    }

    TempDir dir_;
    fs::path source_;
    fs::path workArea_;
};

TEST_F(ChangedSourceTest, NewModificationTime) {
    struct stat info {};
    ASSERT_EQ(::stat(source_.c_str(), &info), 0);
    const timespec times[2] = {{0, UTIME_OMIT}, {info.st_mtim.tv_sec + 10, info.st_mtim.tv_nsec}};
    ASSERT_EQ(::utimensat(AT_FDCWD, source_.c_str(), times, 0), 0) << std::strerror(errno);
    expectNoticed();
}

TEST_F(ChangedSourceTest, BytesAppended) {
    {
        std::ofstream out(source_, std::ios::binary | std::ios::app);
        out << "appended";
    }
    expectNoticed();
    json info;
    ASSERT_NO_FATAL_FAILURE(infoJson(workArea_, info));
    EXPECT_TRUE(containsInsensitive(info["source"].value("change", ""), "size")) << info["source"];
}

TEST_F(ChangedSourceTest, SourceRemoved) {
    fs::remove(source_);
    expectNoticed();
}

// ---------------------------------------------------------------------------------------------
// 8. Listing.

TEST(List, ListsEveryWorkAreaInTheFolder) {
    TempDir dir;
    const fs::path sources = dir / "sources";
    fs::create_directory(sources);
    const fs::path a = sources / "a.sgy";
    const fs::path b = sources / "b.sgy";
    ASSERT_NO_FATAL_FAILURE(smallSurvey(a));
    ASSERT_NO_FATAL_FAILURE(synth(b, {"--inlines", "5", "--crosslines", "8", "--samples", "21"}));
    const fs::path areas = dir / "areas";
    fs::create_directory(areas);
    ASSERT_NO_FATAL_FAILURE(convertOk(a, areas / "alpha"));
    ASSERT_NO_FATAL_FAILURE(convertOk(b, areas / "beta"));
    fs::create_directory(areas / "unrelated");
    writeFile(areas / "unrelated" / "notes.txt", {'h', 'i', '\n'});
    writeFile(areas / "readme.txt", {'h', 'i', '\n'});

    json list;
    ASSERT_NO_FATAL_FAILURE(listJson(areas, list));
    const json& found = list["work_areas"];
    ASSERT_EQ(found.size(), 2u) << list.dump(2);
    struct Expected {
        fs::path path;
        std::int64_t inlines, crosslines, samples;
    };
    const Expected expected[] = {{areas / "alpha", 6, 4, 50}, {areas / "beta", 5, 8, 21}};
    for (const Expected& e : expected) {
        SCOPED_TRACE(e.path.string());
        const auto entry = std::find_if(found.begin(), found.end(), [&](const json& j) {
            std::error_code error;
            return j.contains("path") &&
                   fs::equivalent(j["path"].get<std::string>(), e.path, error);
        });
        ASSERT_NE(entry, found.end()) << list.dump(2);
        EXPECT_EQ(entry->at("inlines"), e.inlines) << *entry;
        EXPECT_EQ(entry->at("crosslines"), e.crosslines) << *entry;
        EXPECT_EQ(entry->at("samples"), e.samples) << *entry;
        std::uint64_t bytes = 0;
        for (const char* name :
             {"workarea.json", "volume.vti", "trace-mask.u8", "amplitude-histogram.json"}) {
            bytes += fs::file_size(e.path / name);
        }
        EXPECT_EQ(entry->at("bytes"), bytes) << *entry;
        EXPECT_EQ(entry->at("source_changed"), false) << *entry;
    }

    const RunResult text = run({"list", areas.string()});
    ASSERT_TRUE(exitedWith(text, 0)) << text;
    EXPECT_NE(text.out.find("alpha"), std::string::npos) << text;
    EXPECT_NE(text.out.find("beta"), std::string::npos) << text;
    EXPECT_EQ(text.out.find("unrelated"), std::string::npos) << text;
}

TEST(List, EmptyFolderListsNothing) {
    TempDir dir;
    json list;
    ASSERT_NO_FATAL_FAILURE(listJson(dir.path(), list));
    EXPECT_TRUE(list["work_areas"].empty()) << list;
}

TEST(List, MissingFolderIsAnError) {
    TempDir dir;
    const fs::path missing = dir / "no-such-folder";
    for (const bool asJson : {false, true}) {
        std::vector<std::string> args = {"list", missing.string()};
        if (asJson) {
            args.push_back("--json");
        }
        const RunResult r = run(args);
        expectRefusal(r, missing);
    }
    EXPECT_FALSE(fs::exists(missing));
}

// ---------------------------------------------------------------------------------------------
// 9. Deleting, and info on what is not a work area.

TEST(Delete, RemovesTheWorkArea) {
    TempDir dir;
    const fs::path source = dir / "survey.sgy";
    ASSERT_NO_FATAL_FAILURE(smallSurvey(source));
    const fs::path workArea = dir / "wa";
    ASSERT_NO_FATAL_FAILURE(convertOk(source, workArea));
    const FileState sourceBefore = fileState(source);
    const RunResult r = run({"delete", workArea.string()});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_FALSE(fs::exists(workArea));
    EXPECT_EQ(namesIn(dir.path()), std::vector<std::string>{"survey.sgy"});
    expectSameState(sourceBefore, fileState(source), source);
    const RunResult info = run({"info", workArea.string()});
    EXPECT_TRUE(exitedWith(info, 1)) << info;
}

TEST(Delete, RefusesWhatIsNotAWorkArea) {
    TempDir dir;
    const fs::path folder = dir / "photos";
    fs::create_directory(folder);
    fs::create_directory(folder / "2024");
    writeFile(folder / "2024" / "a.jpg", {1, 2, 3});
    writeFile(folder / "index.txt", {'x'});
    const fs::path file = dir / "plain.txt";
    writeFile(file, {'y'});
    // A folder with a workarea.json that is not a manifest.
    const fs::path impostor = dir / "impostor";
    fs::create_directory(impostor);
    writeFile(impostor / "workarea.json", {'n', 'o', 't', ' ', 'j', 's', 'o', 'n'});
    writeFile(impostor / "thesis.tex", {'z'});

    for (const fs::path& target : {folder, file, impostor}) {
        SCOPED_TRACE(target.string());
        const TreeState before = treeState(target);
        const RunResult r = run({"delete", target.string()});
        expectRefusal(r, target);
        expectSameTree(before, treeState(target), target);
    }
}

TEST(Delete, RefusesAMissingPath) {
    TempDir dir;
    const fs::path missing = dir / "gone";
    const RunResult r = run({"delete", missing.string()});
    expectRefusal(r, missing);
    EXPECT_TRUE(namesIn(dir.path()).empty());
}

TEST(Info, RefusesWhatIsNotAWorkArea) {
    TempDir dir;
    const fs::path folder = dir / "plain";
    fs::create_directory(folder);
    for (const fs::path& target : {folder, dir / "missing"}) {
        for (const bool asJson : {false, true}) {
            SCOPED_TRACE(target.string() + (asJson ? " --json" : ""));
            std::vector<std::string> args = {"info", target.string()};
            if (asJson) {
                args.push_back("--json");
            }
            expectRefusal(run(args), target);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 10. A survey with dead traces: filled with 0 and recorded in the mask.

TEST(Convert, MissingTracesAreFilledWithZeroAndRecorded) {
    const fs::path source = sharedData() / "segy/segysak/f3-withdead.sgy";
    SEISVIEW_REQUIRE_SHARED(source);
    TempDir dir;
    const fs::path workArea = dir / "wa";
    const RunResult r = convert(source, workArea);
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_NE(r.out.find("175"), std::string::npos) << "the missing traces are not reported: " << r;
    json info;
    ASSERT_NO_FATAL_FAILURE(infoJson(workArea, info));
    EXPECT_EQ(info["missing_traces"], 175);
    expectAxis(info["inline"], 111, 133, 1, 23);
    expectAxis(info["crossline"], 875, 892, 1, 18);

    const std::vector<std::uint8_t> mask = readFile(workArea / "trace-mask.u8");
    ASSERT_EQ(mask.size(), 23u * 18u);
    EXPECT_EQ(std::count(mask.begin(), mask.end(), std::uint8_t{0}), 175);
    EXPECT_EQ(std::count(mask.begin(), mask.end(), std::uint8_t{1}), 23 * 18 - 175);
    ASSERT_NO_FATAL_FAILURE(expectVolumeHoldsSource(workArea, info, source, 175));
}

// ---------------------------------------------------------------------------------------------
// 11. A kriged work area, written here as docs/formats.md describes one (no seis command makes
// one yet): info and list describe its grid, method and arrays.

/// A raw-appended float32 VTK ImageData file of `count` samples of `value`, and where they start.
std::uint64_t writeVti(const fs::path& path, const std::string& array, std::size_t count,
                       float value) {
    std::string text =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" "
        "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        "  <ImageData WholeExtent=\"0 3 0 2 0 1\" Origin=\"500 1000 -50\" "
        "Spacing=\"25 25 5\">\n    <Piece Extent=\"0 3 0 2 0 1\">\n"
        "      <PointData Scalars=\"" +
        array + "\">\n        <DataArray type=\"Float32\" Name=\"" + array +
        "\" NumberOfComponents=\"1\" format=\"appended\" offset=\"0\"/>\n"
        "      </PointData>\n    </Piece>\n  </ImageData>\n";
    const std::string appended = "  <AppendedData encoding=\"raw\">\n   _";
    // Padded as seisview pads it, so that the samples start on a 64-byte boundary.
    text.append((64 - (text.size() + appended.size() + 8) % 64) % 64, ' ');
    text += appended;
    const std::uint64_t bytes = count * sizeof(float);
    for (int i = 0; i < 8; ++i) {
        text.push_back(static_cast<char>((bytes >> (8 * i)) & 0xff));
    }
    const std::uint64_t offset = text.size();
    for (std::size_t i = 0; i < count; ++i) {
        text.append(reinterpret_cast<const char*>(&value), sizeof value);
    }
    text += "\n  </AppendedData>\n</VTKFile>\n";
    writeFile(path, std::vector<std::uint8_t>(text.begin(), text.end()));
    return offset;
}

void writeKrigedWorkArea(const fs::path& folder, const fs::path& samples) {
    struct stat info {};
    ASSERT_EQ(::stat(samples.c_str(), &info), 0) << samples;
    fs::create_directory(folder);
    const std::uint64_t estimate = writeVti(folder / "volume.vti", "porosity", 24, 0.25f);
    const std::uint64_t variance = writeVti(folder / "variance.vti", "variance", 24, 0.01f);
    const auto axis = [](double first, double step, int count) {
        return json{{"first", first},
                    {"step", step},
                    {"count", count},
                    {"last", first + step * (count - 1)},
                    {"unit", "m"}};
    };
    const json manifest = {
        {"format_version", 1},
        {"kind", "kriged"},
        {"created", "2026-12-14T12:00:00Z"},
        {"volume",
         {{"path", "volume.vti"},
          {"array", "porosity"},
          {"offset", estimate},
          {"dtype", "float32"},
          {"byte_order", "little"},
          {"axes", {"x", "y", "z"}},
          {"shape", {4, 3, 2}}}},
        {"grid", {{"x", axis(500, 25, 4)}, {"y", axis(1000, 25, 3)}, {"z", axis(-50, 5, 2)}}},
        {"arrays",
         {{{"name", "variance"},
           {"path", "variance.vti"},
           {"offset", variance},
           {"description", "kriging variance"}}}},
        {"formations", json::array()},
        {"kriging", {{"method", "ordinary"}, {"variogram", {{"model", "spherical"}}}}},
        {"statistics",
         {{"min", 0.25},
          {"max", 0.25},
          {"mean", 0.25},
          {"rms", 0.25},
          {"percentiles", json::object()},
          {"samples", 24},
          {"non_finite", 0},
          {"overflowed", 0}}},
        {"source",
         {{"path", samples.string()},
          {"size", fs::file_size(samples)},
          {"mtime_ns",
           static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1000000000 + info.st_mtim.tv_nsec}}}};
    const std::string text = manifest.dump(2);
    writeFile(folder / "workarea.json", std::vector<std::uint8_t>(text.begin(), text.end()));
}

TEST(Info, DescribesAKrigedWorkArea) {
    TempDir dir;
    const fs::path samples = dir / "wells.csv";
    writeFile(samples, {'x', ',', 'y', '\n'});
    const fs::path workArea = dir / "areas" / "porosity";
    fs::create_directory(dir / "areas");
    ASSERT_NO_FATAL_FAILURE(writeKrigedWorkArea(workArea, samples));

    const RunResult text = run({"info", workArea.string()});
    ASSERT_TRUE(exitedWith(text, 0)) << text;
    for (const char* says : {"kriged", "4 x 3 x 2", "x 500..575 m", "y 1000..1050 m",
                             "z -50..-45 m", "ordinary", "variance", "kriging variance"}) {
        EXPECT_NE(text.out.find(says), std::string::npos)
            << "does not say " << says << ": " << text;
    }
    EXPECT_EQ(text.out.find("inlines"), std::string::npos) << text;

    json info;
    ASSERT_NO_FATAL_FAILURE(infoJson(workArea, info));
    EXPECT_EQ(info["kind"], "kriged") << info;
    EXPECT_EQ(info["volume"]["path"], "volume.vti") << info;
    EXPECT_EQ(info["volume"]["array"], "porosity") << info;
    EXPECT_EQ(info["volume"]["axes"], json({"x", "y", "z"})) << info;
    EXPECT_EQ(info["volume"]["shape"], json({4, 3, 2})) << info;
    EXPECT_EQ(info["grid"]["z"]["first"], -50.0) << info;
    EXPECT_EQ(info["arrays"][0]["path"], "variance.vti") << info;
    EXPECT_EQ(info["kriging"]["method"], "ordinary") << info;
    EXPECT_EQ(info["kriging"]["variogram"]["model"], "spherical") << info;
    EXPECT_EQ(info["source"]["changed"], false) << info;
    EXPECT_FALSE(info.contains("inline")) << info;
    EXPECT_FALSE(info.contains("trace_mask")) << info;
    // volume.path and volume.array lead a reader to the estimate.
    const std::vector<std::uint8_t> volume = readFile(workArea / "volume.vti");
    const auto offset = info["volume"]["offset"].get<std::uint64_t>();
    ASSERT_GE(offset, 8u);
    EXPECT_EQ(littleEndian64(volume, offset - 8), 24u * 4u);
    float first = 0.0f;
    std::memcpy(&first, volume.data() + offset, sizeof first);
    EXPECT_EQ(first, 0.25f);

    json list;
    ASSERT_NO_FATAL_FAILURE(listJson(dir / "areas", list));
    ASSERT_EQ(list["work_areas"].size(), 1u) << list;
    EXPECT_EQ(list["work_areas"][0]["kind"], "kriged") << list;
    EXPECT_EQ(list["work_areas"][0]["shape"], json({4, 3, 2})) << list;
    const RunResult listed = run({"list", (dir / "areas").string()});
    ASSERT_TRUE(exitedWith(listed, 0)) << listed;
    EXPECT_NE(listed.out.find("porosity"), std::string::npos) << listed;
    EXPECT_NE(listed.out.find("kriged"), std::string::npos) << listed;
}

// ---------------------------------------------------------------------------------------------
// 12. Format versions: `seis info` says which a work area has and where its .vti header places
// the volume; version 1 work areas (headers in ms and line numbers) are read as they are, a newer
// version is refused naming the manifest.

TEST(Info, SaysTheFormatAndReadsAVersion1WorkAreaAsItIs) {
    TempDir dir;
    synth(dir / "s.sgy", {"--inlines", "6", "--crosslines", "5", "--samples", "10"});
    convertOk(dir / "s.sgy", dir / "wa");
    RunResult r = run({"info", (dir / "wa").string()});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_NE(r.out.find("format        2, its .vti header on the map (CDP X/Y in m, time down)"),
              std::string::npos)
        << r.out;
    json info;
    ASSERT_NO_FATAL_FAILURE(infoJson(dir / "wa", info));
    EXPECT_EQ(info["format_version"], 2);
    EXPECT_EQ(info["placement"]["frame"], "map");
    EXPECT_EQ(info["placement"]["units"], json({"m", "m", "ms"}));
    EXPECT_EQ(info["placement"]["direction"].size(), 9u);
    EXPECT_EQ(info.count("header_placement"), 0u);

    seisview::test::downgradeToVersion1(dir / "wa");
    r = run({"info", (dir / "wa").string()});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_NE(r.out.find("format        1, its .vti header in ms and line numbers"),
              std::string::npos)
        << r.out;
    EXPECT_TRUE(containsInsensitive(r.out, "not on the map")) << r.out;
    ASSERT_NO_FATAL_FAILURE(infoJson(dir / "wa", info));
    EXPECT_EQ(info["format_version"], 1);
    EXPECT_EQ(info.count("placement"), 0u);
    EXPECT_EQ(info["header_placement"]["frame"], "survey");
    EXPECT_EQ(info["header_placement"]["origin"], json({0.0, 2000.0, 1000.0}));
    EXPECT_EQ(info["header_placement"]["spacing"], json({4.0, 1.0, 1.0}));
    const RunResult listed = run({"list", dir.path().string(), "--json"});
    ASSERT_TRUE(exitedWith(listed, 0)) << listed;
    EXPECT_NE(listed.out.find((dir / "wa").string()), std::string::npos) << listed;
    // Exported from, it gives format 2 placed on the map.
    const RunResult exported =
        run({"export", (dir / "wa").string(), "-o", (dir / "part").string(), "--inlines", "1002"});
    ASSERT_TRUE(exitedWith(exported, 0)) << exported;
    ASSERT_NO_FATAL_FAILURE(infoJson(dir / "part", info));
    EXPECT_EQ(info["format_version"], 2);
    EXPECT_EQ(info["placement"]["frame"], "map");
}

TEST(Info, AWorkAreaOfANewerFormatIsRefusedNamingItsManifest) {
    TempDir dir;
    synth(dir / "s.sgy", {"--inlines", "4", "--crosslines", "3", "--samples", "5"});
    convertOk(dir / "s.sgy", dir / "wa");
    const fs::path manifest = dir / "wa" / "workarea.json";
    const std::vector<std::uint8_t> bytes = readFile(manifest);
    json j = json::parse(bytes.begin(), bytes.end());
    j["format_version"] = 3;
    const std::string text = j.dump(2);
    writeFile(manifest, std::vector<std::uint8_t>(text.begin(), text.end()));
    for (const bool asJson : {false, true}) {
        SCOPED_TRACE(asJson ? "--json" : "text");
        std::vector<std::string> args = {"info", (dir / "wa").string()};
        if (asJson) {
            args.push_back("--json");
        }
        expectRefusal(run(args), manifest, {"version 3", "made by a newer seisview"});
    }
    expectRefusal(run({"export", (dir / "wa").string(), "-o", (dir / "p.sgy").string()}), manifest,
                  {"newer seisview"});
    EXPECT_FALSE(fs::exists(dir / "p.sgy"));
}

}  // namespace
