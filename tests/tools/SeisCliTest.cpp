// Tests of the `seis` command as a user meets it: the real binary runs as a child process, and the
// tests look at what it prints on standard output and standard error and at its exit status.

#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>
#include <tuple>
#include <vector>

#include "SeisProcess.h"
#include "TestSupport.h"
#include "seisview/segy/Writer.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using seisview::test::containsInsensitive;
using seisview::test::exitedWith;
using seisview::test::expectAxis;
using seisview::test::expectSameState;
using seisview::test::FileState;
using seisview::test::fileState;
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
using seisview::test::synth;
using seisview::test::TempDir;
using seisview::test::writeFile;

// ---------------------------------------------------------------------------------------------
// Reading what it prints

std::vector<std::string> splitLines(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t end = text.find('\n', start);
        if (end == std::string::npos) {
            lines.push_back(text.substr(start));
            break;
        }
        lines.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    return lines;
}

/// The numbers N in "byte N", "bytes N" or "offset N" in a message.
std::vector<std::uint64_t> byteOffsetsIn(const std::string& message) {
    static const std::regex pattern(R"(\b(?:byte|bytes|offset) (\d+)\b)");
    std::vector<std::uint64_t> offsets;
    for (std::sregex_iterator it(message.begin(), message.end(), pattern), end; it != end; ++it) {
        offsets.push_back(std::stoull((*it)[1].str()));
    }
    return offsets;
}

/// The numbers N in "trace N" in a message.
std::vector<std::int64_t> tracesIn(const std::string& message) {
    static const std::regex pattern(R"(\btrace (\d+)\b)");
    std::vector<std::int64_t> traces;
    for (std::sregex_iterator it(message.begin(), message.end(), pattern), end; it != end; ++it) {
        traces.push_back(std::stoll((*it)[1].str()));
    }
    return traces;
}

/// Runs `seis scan FILE --json [extra...]` and parses its one JSON object.
void scanJson(const fs::path& file, json& report, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {"scan", file.string(), "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = run(args);
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    ASSERT_TRUE(parseJson(r.out, report)) << "stdout is not one JSON value:\n" << r.out;
    ASSERT_TRUE(report.is_object()) << r.out;
}

// The harness itself tells a crash from an exit, and sees both streams.
TEST(Harness, TellsDeathBySignalFromExit) {
    RunOptions shell;
    shell.executable = "/bin/sh";
    const RunResult killed = run({"-c", "echo out; echo err >&2; kill -SEGV $$"}, shell);
    EXPECT_FALSE(killed.exited) << killed;
    EXPECT_EQ(killed.signal, SIGSEGV) << killed;
    EXPECT_EQ(killed.out, "out\n");
    EXPECT_EQ(killed.err, "err\n");
    const RunResult exited = run({"-c", "exit 3"}, shell);
    EXPECT_TRUE(exitedWith(exited, 3)) << exited;
}

// ---------------------------------------------------------------------------------------------
// 1. Broken inputs: exit status 1, one message line naming the file (and where), nothing on
//    standard output, no crash, and the file left as it was.

struct Where {
    bool byteOffset = false;                     // the message must name a byte offset
    std::vector<std::uint64_t> acceptedOffsets;  // ...one of these, when given
    std::optional<std::int64_t> trace;           // the message must name this trace
    std::vector<std::string> mentions;           // and say these words (any case)
};

void expectOneMessageLine(const RunResult& r, const std::string& path, const Where& where) {
    EXPECT_TRUE(r.exited) << "the command crashed: " << r;
    EXPECT_TRUE(exitedWith(r, 1)) << r;
    EXPECT_EQ(r.out, "") << "nothing belongs on standard output when the input is refused";
    ASSERT_FALSE(r.err.empty()) << "no message on standard error: " << r;
    EXPECT_EQ(r.err.back(), '\n') << r;
    const std::vector<std::string> lines = splitLines(r.err);
    ASSERT_EQ(lines.size(), 1u) << "want exactly one message line on standard error: " << r;
    const std::string& message = lines.front();
    EXPECT_NE(message.find(path), std::string::npos)
        << "the message does not name the file " << path << ": " << message;
    if (where.byteOffset) {
        const std::vector<std::uint64_t> offsets = byteOffsetsIn(message);
        EXPECT_FALSE(offsets.empty()) << "the message names no byte offset: " << message;
        if (!where.acceptedOffsets.empty()) {
            const bool named = std::any_of(offsets.begin(), offsets.end(), [&](std::uint64_t o) {
                return std::find(where.acceptedOffsets.begin(), where.acceptedOffsets.end(), o) !=
                       where.acceptedOffsets.end();
            });
            EXPECT_TRUE(named) << "the message names none of the expected byte offsets: "
                               << message;
        }
    }
    if (where.trace) {
        const std::vector<std::int64_t> traces = tracesIn(message);
        EXPECT_NE(std::find(traces.begin(), traces.end(), *where.trace), traces.end())
            << "the message does not name trace " << *where.trace << ": " << message;
    }
    for (const std::string& word : where.mentions) {
        EXPECT_TRUE(containsInsensitive(message, word))
            << "the message does not say '" << word << "': " << message;
    }
}

/// Runs each of `commands` on `path` (`{"scan", "--json"}` runs `seis scan PATH --json`) and checks
/// that every one refuses it properly and leaves it untouched.
void expectRefused(const fs::path& path, const Where& where,
                   const std::vector<std::vector<std::string>>& commands = {{"scan"},
                                                                            {"scan", "--json"}},
                   const RunOptions& options = {}) {
    const FileState before = fileState(path);
    for (const std::vector<std::string>& command : commands) {
        std::vector<std::string> args = {command.front(), path.string()};
        args.insert(args.end(), command.begin() + 1, command.end());
        std::string shown = "seis";
        for (const std::string& a : args) {
            shown += " " + a;
        }
        SCOPED_TRACE(shown);
        const RunResult r = run(args, options);
        expectOneMessageLine(r, path.string(), where);
    }
    expectSameState(before, fileState(path), path);
}

// The survey every broken file is cut from: 7 x 5 traces of 33 IBM samples.
constexpr std::uint64_t kHeaders = 3600;
constexpr std::uint64_t kTraceBytes = 240 + 33 * 4;
constexpr std::int64_t kTraces = 35;
constexpr std::uint64_t kValidSize = kHeaders + kTraces * kTraceBytes;

class BrokenInputTest : public ::testing::Test {
  protected:
    void SetUp() override {
        valid_ = dir_ / "valid.sgy";
        ASSERT_NO_FATAL_FAILURE(
            synth(valid_, {"--inlines", "7", "--crosslines", "5", "--samples", "33"}));
        bytes_ = readFile(valid_);
        ASSERT_EQ(bytes_.size(), kValidSize);
    }

    fs::path write(const std::string& name, const std::vector<std::uint8_t>& bytes) {
        const fs::path path = dir_ / name;
        writeFile(path, bytes);
        return path;
    }

    TempDir dir_;
    fs::path valid_;
    std::vector<std::uint8_t> bytes_;
};

TEST_F(BrokenInputTest, TheValidSurveyItIsCutFromScans) {
    const RunResult r = run({"scan", valid_.string()});
    EXPECT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_EQ(r.err, "");
}

TEST_F(BrokenInputTest, TruncatedMidTrace) {
    const std::uint64_t cutTraceStart = kHeaders + 17 * kTraceBytes;
    std::vector<std::uint8_t> cut(bytes_.begin(), bytes_.begin() + cutTraceStart + 100);
    const fs::path path = write("truncated.sgy", cut);
    Where where;
    where.byteOffset = true;
    where.acceptedOffsets = {cutTraceStart, cut.size()};
    where.trace = 17;
    expectRefused(path, where, {{"scan"}, {"scan", "--json"}, {"scan", "--check-samples"}});
}

TEST_F(BrokenInputTest, TraceBytesDoNotDivideTheFileSize) {
    std::vector<std::uint8_t> longer = bytes_;
    longer.insert(longer.end(), 100, std::uint8_t{0x5a});
    const fs::path path = write("trailing.sgy", longer);
    Where where;
    where.byteOffset = true;
    where.acceptedOffsets = {kValidSize, longer.size()};
    where.trace = kTraces;
    expectRefused(path, where);
}

TEST_F(BrokenInputTest, AbsurdSampleCountInTheBinaryHeader) {
    std::vector<std::uint8_t> bytes = bytes_;
    bytes[3220] = 0xfd;  // 65000 samples per trace (big-endian, bytes 3221-3222)
    bytes[3221] = 0xe8;
    const fs::path path = write("samples65000.sgy", bytes);
    Where where;
    where.byteOffset = true;
    where.mentions = {"65000"};
    expectRefused(path, where, {{"scan"}, {"scan", "--json"}, {"headers", "--trace", "0"}});
}

TEST_F(BrokenInputTest, UnknownFormatCode) {
    std::vector<std::uint8_t> bytes = bytes_;
    bytes[3224] = 0;  // format 99 at bytes 3225-3226
    bytes[3225] = 99;
    const fs::path path = write("format99.sgy", bytes);
    Where where;
    where.byteOffset = true;
    where.acceptedOffsets = {3224, 3225};  // as a 0-based offset or as SEG-Y's byte number
    where.mentions = {"99"};
    expectRefused(path, where);
}

TEST_F(BrokenInputTest, ZeroLengthFile) {
    const fs::path path = write("empty.sgy", {});
    expectRefused(path, Where{}, {{"scan"}, {"scan", "--json"}, {"headers", "--text"}});
}

TEST_F(BrokenInputTest, ShorterThanTheHeaders) {
    const fs::path path = write("short.sgy", {bytes_.begin(), bytes_.begin() + 100});
    Where where;
    where.byteOffset = true;
    expectRefused(path, where,
                  {{"scan"}, {"scan", "--json"}, {"headers", "--text"}, {"headers", "--binary"}});
}

TEST_F(BrokenInputTest, TextFileThatIsNotSegy) {
    // A few kilobytes of prose: longer than the SEG-Y headers, so the check goes past the size.
    std::string text;
    const char* words[] = {"the", "survey", "was",   "shot",       "in",    "1994",   "over",
                           "a",   "salt",   "dome;", "processing", "notes", "follow."};
    std::uint32_t state = 12345;
    while (text.size() < 5000) {
        state = state * 1103515245u + 12345u;
        text += words[(state >> 16) % (sizeof words / sizeof words[0])];
        text += (state >> 8) % 11 == 0 ? "\n" : " ";
    }
    const fs::path path = write("notes.sgy", {text.begin(), text.end()});
    Where where;
    where.byteOffset = true;
    expectRefused(path, where);
}

TEST_F(BrokenInputTest, Directory) {
    const fs::path path = dir_ / "a-folder.sgy";
    fs::create_directory(path);
    Where where;
    where.mentions = {"directory"};
    expectRefused(path, where, {{"scan"}, {"scan", "--json"}, {"headers", "--text"}});
}

TEST_F(BrokenInputTest, MissingPath) {
    const fs::path path = dir_ / "no-such-file.sgy";
    const RunResult r = run({"scan", path.string()});
    expectOneMessageLine(r, path.string(), Where{});
    EXPECT_TRUE(containsInsensitive(r.err, "no such file") ||
                containsInsensitive(r.err, "not exist") || containsInsensitive(r.err, "missing"))
        << r;
    expectRefused(path, Where{}, {{"scan", "--json"}, {"headers", "--text"}});
    EXPECT_FALSE(fs::exists(path)) << "reading must not create the file";
}

TEST_F(BrokenInputTest, FileWithoutReadPermission) {
    // As root every file is readable; run seis as nobody so that open() really fails with EACCES.
    // The folder is traversable by anyone, the file has mode 000, and seis is copied beside it in
    // case the build folder is not open to nobody.
    constexpr uid_t kNobody = 65534;
    constexpr gid_t kNogroup = 65534;
    RunOptions options;
    fs::permissions(dir_.path(), fs::perms::owner_all | fs::perms::group_read |
                                     fs::perms::group_exec | fs::perms::others_read |
                                     fs::perms::others_exec);
    if (::geteuid() == 0) {
        options.user = kNobody;
        options.group = kNogroup;
        const fs::path seis = dir_ / "seis";
        fs::copy_file(SEIS_EXECUTABLE, seis);
        fs::permissions(seis, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec);
        options.executable = seis.string();
        // The child can run at all as nobody (so a failure below is about the file).
        const RunResult probe = run({"--help"}, options);
        ASSERT_TRUE(exitedWith(probe, 0)) << "seis does not run as nobody: " << probe;
    }
    const fs::path path = write("locked.sgy", bytes_);
    fs::permissions(path, fs::perms::none);
    Where where;
    where.mentions = {"permission denied"};
    expectRefused(path, where, {{"scan"}, {"scan", "--json"}, {"headers", "--text"}}, options);
}

TEST_F(BrokenInputTest, HeadersWithoutTraces) {
    const fs::path path = write("headers-only.sgy", {bytes_.begin(), bytes_.begin() + kHeaders});
    Where where;
    where.byteOffset = true;
    expectRefused(path, where);
}

TEST(BrokenRealFile, SegyioBrokenSgy) {
    const fs::path path = sharedData() / "segy/segyio/broken.sgy";
    SEISVIEW_REQUIRE_SHARED(path);
    Where where;
    where.byteOffset = true;
    expectRefused(path, where, {{"scan"}, {"scan", "--json"}, {"scan", "--check-samples"}});
}

// ---------------------------------------------------------------------------------------------
// 2. Command-line errors: exit status 2 with a usage hint on standard error.

void expectUsageError(const std::vector<std::string>& args,
                      const std::vector<std::string>& mentions = {}) {
    std::string shown = "seis";
    for (const std::string& a : args) {
        shown += " " + a;
    }
    SCOPED_TRACE(shown);
    const RunResult r = run(args);
    EXPECT_TRUE(r.exited) << "the command crashed: " << r;
    EXPECT_TRUE(exitedWith(r, 2)) << r;
    EXPECT_EQ(r.out, "") << r;
    EXPECT_TRUE(containsInsensitive(r.err, "usage")) << "no usage hint on standard error: " << r;
    EXPECT_NE(r.err.find("--help"), std::string::npos)
        << "the hint does not point at --help: " << r;
    for (const std::string& word : mentions) {
        EXPECT_TRUE(containsInsensitive(r.err, word))
            << "the message does not name '" << word << "': " << r;
    }
}

class CommandLineTest : public ::testing::Test {
  protected:
    void SetUp() override {
        file_ = dir_ / "small.sgy";
        ASSERT_NO_FATAL_FAILURE(
            synth(file_, {"--inlines", "3", "--crosslines", "2", "--samples", "10"}));
    }
    TempDir dir_;
    fs::path file_;
};

TEST_F(CommandLineTest, NoSubcommand) {
    expectUsageError({});
}

TEST_F(CommandLineTest, UnknownSubcommand) {
    expectUsageError({"frobnicate"}, {"frobnicate"});
}

TEST_F(CommandLineTest, UnknownOption) {
    expectUsageError({"scan", file_.string(), "--bogus"}, {"--bogus"});
}

TEST_F(CommandLineTest, MissingFileArgument) {
    expectUsageError({"scan"}, {"file"});
    expectUsageError({"headers", "--text"}, {"file"});
    expectUsageError({"synth"});
}

TEST_F(CommandLineTest, BadFormat) {
    expectUsageError({"scan", file_.string(), "--format", "99"}, {"99"});
    const fs::path out = dir_ / "never.sgy";
    expectUsageError({"synth", out.string(), "--format", "99"}, {"99"});
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(CommandLineTest, BadEndian) {
    expectUsageError({"scan", file_.string(), "--endian", "middle"}, {"middle"});
}

TEST_F(CommandLineTest, BadInlineByte) {
    expectUsageError({"scan", file_.string(), "--iline-byte", "0"}, {"iline-byte"});
}

TEST_F(CommandLineTest, ZeroLineStepIsACommandLineError) {
    const fs::path out = dir_ / "never.sgy";
    expectUsageError({"synth", out.string(), "--inlines", "2", "--crosslines", "2", "--samples",
                      "4", "--inline-step", "0"},
                     {"step"});
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(CommandLineTest, FileIsUntouchedByCommandLineErrors) {
    const FileState before = fileState(file_);
    expectUsageError({"scan", file_.string(), "--iline-byte", "0"});
    expectUsageError({"headers", file_.string(), "--text", "--binary"});
    expectSameState(before, fileState(file_), file_);
}

// ---------------------------------------------------------------------------------------------
// 3. `seis scan --json` on synthetic surveys.

TEST(ScanJson, SyntheticSurveyWithDefaults) {
    TempDir dir;
    const fs::path file = dir / "survey.sgy";
    ASSERT_NO_FATAL_FAILURE(
        synth(file, {"--inlines", "7", "--crosslines", "5", "--samples", "33"}));
    const RunResult r = run({"scan", file.string(), "--json"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_EQ(r.err, "");
    json report;
    ASSERT_TRUE(parseJson(r.out, report)) << "not exactly one JSON value:\n" << r.out;
    ASSERT_TRUE(report.is_object());
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one object, one line";

    for (const char* key : {"path", "traces", "format", "endian", "sorting", "inline", "crossline",
                            "samples", "missing_traces", "duplicate_traces", "offsets"}) {
        EXPECT_TRUE(report.contains(key)) << "no key " << key << " in " << r.out;
    }
    ASSERT_FALSE(HasFailure());
    EXPECT_EQ(report["path"], file.string());
    EXPECT_EQ(report["traces"], 35);
    EXPECT_EQ(report["format"], 1);
    EXPECT_EQ(report["endian"], "big");
    EXPECT_EQ(report["sorting"], "inline");
    expectAxis(report["inline"], 1000, 1006, 1, 7);
    expectAxis(report["crossline"], 2000, 2004, 1, 5);
    ASSERT_TRUE(report["samples"].is_object());
    EXPECT_EQ(report["samples"].at("count"), 33);
    EXPECT_DOUBLE_EQ(report["samples"].at("interval_us").get<double>(), 4000.0);
    EXPECT_DOUBLE_EQ(report["samples"].at("first_ms").get<double>(), 0.0);
    EXPECT_EQ(report["missing_traces"], 0);
    EXPECT_EQ(report["duplicate_traces"], 0);
    EXPECT_EQ(report["offsets"], 1);
}

TEST(ScanJson, SynthOptionsShowInTheScan) {
    TempDir dir;
    const fs::path file = dir / "custom.sgy";
    ASSERT_NO_FATAL_FAILURE(
        synth(file, {"--inlines", "4", "--crosslines", "6", "--samples", "21", "--first-inline",
                     "300", "--first-crossline", "40", "--crossline-step", "3", "--interval-us",
                     "2000", "--format", "ieee", "--endian", "little"}));
    json report;
    ASSERT_NO_FATAL_FAILURE(scanJson(file, report));
    EXPECT_EQ(report["traces"], 24);
    EXPECT_EQ(report["format"], 5);
    EXPECT_EQ(report["endian"], "little");
    EXPECT_EQ(report["sorting"], "inline");
    expectAxis(report["inline"], 300, 303, 1, 4);
    expectAxis(report["crossline"], 40, 55, 3, 6);
    EXPECT_EQ(report["samples"]["count"], 21);
    EXPECT_DOUBLE_EQ(report["samples"]["interval_us"].get<double>(), 2000.0);
}

TEST(ScanJson, NegativeInlineStepGivesADecreasingAxis) {
    TempDir dir;
    const fs::path file = dir / "decreasing.sgy";
    ASSERT_NO_FATAL_FAILURE(synth(
        file, {"--inlines", "7", "--crosslines", "5", "--samples", "12", "--inline-step", "-2"}));
    json report;
    ASSERT_NO_FATAL_FAILURE(scanJson(file, report));
    EXPECT_EQ(report["sorting"], "inline");
    expectAxis(report["inline"], 1000, 988, -2, 7);
    expectAxis(report["crossline"], 2000, 2004, 1, 5);
    EXPECT_EQ(report["missing_traces"], 0);
    EXPECT_EQ(report["duplicate_traces"], 0);
}

TEST(ScanJson, AllTracesAtOnePositionIsUnstructured) {
    TempDir dir;
    const fs::path file = dir / "pile.sgy";
    {
        namespace segy = seisview::segy;
        segy::WriterOptions options;
        options.format = segy::SampleFormat::Ieee32;
        options.samples = 8;
        options.textHeader = "C 1 EVERY TRACE AT INLINE 5 CROSSLINE 7";
        segy::SegyWriter writer(file.string(), options);
        const std::vector<float> samples = {0.f, 1.f, -1.f, 2.f, -2.f, 1.f, 0.5f, 0.f};
        for (int t = 0; t < 6; ++t) {
            segy::TraceHeaderBytes header = writer.makeTraceHeader();
            header.set(189, 4, 5);
            header.set(193, 4, 7);
            writer.writeTrace(header, samples.data());
        }
        writer.finish();
    }
    json report;
    ASSERT_NO_FATAL_FAILURE(scanJson(file, report));
    EXPECT_EQ(report["traces"], 6);
    EXPECT_EQ(report["sorting"], "unstructured");
    EXPECT_TRUE(report.contains("inline") && report["inline"].is_null()) << report.dump();
    EXPECT_TRUE(report.contains("crossline") && report["crossline"].is_null()) << report.dump();
}

TEST(ScanJson, VikingSmallIsUnstructured) {
    const fs::path file = sharedData() / "segy/segyio/tutorials/viking_small.segy";
    SEISVIEW_REQUIRE_SHARED(file);
    json report;
    ASSERT_NO_FATAL_FAILURE(scanJson(file, report));
    EXPECT_EQ(report["sorting"], "unstructured");
    EXPECT_TRUE(report.contains("inline") && report["inline"].is_null()) << report.dump();
    EXPECT_TRUE(report.contains("crossline") && report["crossline"].is_null()) << report.dump();
}

// ---------------------------------------------------------------------------------------------
// 4. `seis synth`: deterministic, and every format it accepts reads back.

TEST(Synth, SameSeedGivesTheSameBytes) {
    TempDir dir;
    const std::vector<std::string> options = {"--inlines", "6",  "--crosslines", "4",
                                              "--samples", "50", "--seed",       "42"};
    ASSERT_NO_FATAL_FAILURE(synth(dir / "a.sgy", options));
    ASSERT_NO_FATAL_FAILURE(synth(dir / "b.sgy", options));
    const auto a = readFile(dir / "a.sgy");
    const auto b = readFile(dir / "b.sgy");
    EXPECT_EQ(sha256Hex(a.data(), a.size()), sha256Hex(b.data(), b.size()));
    EXPECT_EQ(a.size(), kHeaders + 24 * (240 + 50 * 4));
}

TEST(Synth, AnotherSeedChangesTheSamplesOnly) {
    TempDir dir;
    const std::vector<std::string> options = {"--inlines", "6",         "--crosslines",
                                              "4",         "--samples", "50"};
    auto seeded = [&](const std::string& seed) {
        std::vector<std::string> o = options;
        o.push_back("--seed");
        o.push_back(seed);
        return o;
    };
    ASSERT_NO_FATAL_FAILURE(synth(dir / "a.sgy", seeded("42")));
    ASSERT_NO_FATAL_FAILURE(synth(dir / "b.sgy", seeded("43")));
    const auto a = readFile(dir / "a.sgy");
    const auto b = readFile(dir / "b.sgy");
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.size(), kHeaders + 24 * (240 + 50 * 4));
    EXPECT_TRUE(std::equal(a.begin() + 3200, a.begin() + kHeaders, b.begin() + 3200))
        << "the binary headers differ";
    bool samplesDiffer = false;
    const std::size_t stride = 240 + 50 * 4;
    for (std::size_t t = 0; t < 24; ++t) {
        const auto header = a.begin() + kHeaders + t * stride;
        EXPECT_TRUE(std::equal(header, header + 240, b.begin() + kHeaders + t * stride))
            << "trace header " << t << " differs";
        samplesDiffer = samplesDiffer || !std::equal(header + 240, header + stride,
                                                     b.begin() + kHeaders + t * stride + 240);
    }
    EXPECT_TRUE(samplesDiffer) << "seeds 42 and 43 gave the same samples";
}

class SynthFormatTest : public ::testing::TestWithParam<std::tuple<FormatCase, std::string>> {};

TEST_P(SynthFormatTest, ScanReadsTheFormatAndByteOrderBack) {
    const FormatCase& format = std::get<0>(GetParam());
    const std::string& endian = std::get<1>(GetParam());
    TempDir dir;
    const fs::path file = dir / (std::string(format.name) + "-" + endian + ".sgy");
    ASSERT_NO_FATAL_FAILURE(synth(file, {"--inlines", "5", "--crosslines", "4", "--samples", "80",
                                         "--format", format.name, "--endian", endian}));
    json report;
    ASSERT_NO_FATAL_FAILURE(scanJson(file, report, {"--check-samples"}));
    EXPECT_EQ(report["format"], format.code);
    EXPECT_EQ(report["endian"], endian);
    EXPECT_EQ(report["traces"], 20);
    EXPECT_EQ(report["samples"]["count"], 80);
    EXPECT_EQ(report["sorting"], "inline");
    ASSERT_TRUE(report.contains("decoded")) << report.dump();
    const json& decoded = report["decoded"];
    EXPECT_EQ(decoded.at("overflowed"), 0) << decoded;
    EXPECT_EQ(decoded.at("nan"), 0) << decoded;
    EXPECT_EQ(decoded.at("infinite"), 0) << decoded;
    ASSERT_TRUE(decoded.at("min").is_number() && decoded.at("max").is_number()) << decoded;
    const double lo = decoded["min"].get<double>();
    const double hi = decoded["max"].get<double>();
    EXPECT_LT(lo, hi) << decoded;
    if (format.isSigned) {
        EXPECT_LT(lo, 0.0) << decoded;
        EXPECT_GT(hi, 0.0) << decoded;
    } else {
        EXPECT_GE(lo, 0.0) << decoded;
    }
    if (format.isInteger) {
        EXPECT_GE(lo, format.lowest) << decoded;
        EXPECT_LE(hi, format.highest) << decoded;
        EXPECT_GE(hi - lo, 4.0) << "an integer survey with hardly any amplitude levels: "
                                << decoded;
    }
}

INSTANTIATE_TEST_SUITE_P(EveryFormat, SynthFormatTest,
                         ::testing::Combine(::testing::ValuesIn(kFormats),
                                            ::testing::Values("big", "little")),
                         formatCaseName);

// ---------------------------------------------------------------------------------------------
// 5. `seis headers`.

class HeadersTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new TempDir;
        file_ = dir_->path() / "headers.sgy";
        const RunResult r =
            run({"synth", file_.string(), "--inlines", "7", "--crosslines", "5", "--samples", "33",
                 "--format", "int16", "--first-inline", "300", "--first-crossline", "40",
                 "--inline-step", "2", "--crossline-step", "5"});
        made_ = exitedWith(r, 0);
        if (!made_) {
            std::cerr << "seis synth failed: " << r << "\n";
        }
    }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    void SetUp() override { ASSERT_TRUE(made_) << "could not make the test survey"; }

    static TempDir* dir_;
    static fs::path file_;
    static bool made_;
};

TempDir* HeadersTest::dir_ = nullptr;
fs::path HeadersTest::file_;
bool HeadersTest::made_ = false;

TEST_F(HeadersTest, TextIsFortyLinesOfEighty) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"headers", file_.string(), "--text"},
          std::vector<std::string>{"headers", file_.string()}}) {
        const RunResult r = run(args);
        ASSERT_TRUE(exitedWith(r, 0)) << r;
        EXPECT_EQ(r.err, "");
        ASSERT_FALSE(r.out.empty());
        EXPECT_EQ(r.out.back(), '\n');
        const std::vector<std::string> lines = splitLines(r.out);
        ASSERT_EQ(lines.size(), 40u) << r.out;
        for (std::size_t i = 0; i < lines.size(); ++i) {
            EXPECT_EQ(lines[i].size(), 80u) << "line " << i + 1 << ": '" << lines[i] << "'";
        }
        EXPECT_EQ(lines[0].rfind("C 1 SEISVIEW SYNTHETIC SURVEY", 0), 0u) << lines[0];
    }
}

TEST_F(HeadersTest, TextAsJson) {
    const RunResult r = run({"headers", file_.string(), "--text", "--json"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r.out;
    ASSERT_TRUE(j.is_object());
    ASSERT_TRUE(j.contains("encoding") && j.contains("lines") && j.contains("extended")) << r.out;
    EXPECT_TRUE(j["encoding"] == "ebcdic" || j["encoding"] == "ascii") << j["encoding"];
    ASSERT_TRUE(j["lines"].is_array());
    ASSERT_EQ(j["lines"].size(), 40u);
    for (const json& line : j["lines"]) {
        ASSERT_TRUE(line.is_string());
        EXPECT_EQ(line.get<std::string>().size(), 80u) << line;
    }
    EXPECT_EQ(j["lines"][0].get<std::string>().rfind("C 1 SEISVIEW SYNTHETIC SURVEY", 0), 0u);
    ASSERT_TRUE(j["extended"].is_array());
    EXPECT_TRUE(j["extended"].empty());
}

TEST_F(HeadersTest, BinaryAsJson) {
    const RunResult r = run({"headers", file_.string(), "--binary", "--json"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r.out;
    ASSERT_TRUE(j.is_object() && j.contains("fields") && j["fields"].is_object()) << r.out;
    EXPECT_EQ(j["fields"]["format"], 3);
    EXPECT_EQ(j["fields"]["samples_per_trace"], 33);
    EXPECT_EQ(j["fields"]["sample_interval"], 4000);
}

TEST_F(HeadersTest, BinaryAsText) {
    const RunResult r = run({"headers", file_.string(), "--binary"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_NE(r.out.find("samples_per_trace"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("format"), std::string::npos) << r.out;
}

TEST_F(HeadersTest, FirstAndLastTraceHeaders) {
    const RunResult first = run({"headers", file_.string(), "--trace", "0", "--json"});
    ASSERT_TRUE(exitedWith(first, 0)) << first;
    json j;
    ASSERT_TRUE(parseJson(first.out, j)) << first.out;
    ASSERT_TRUE(j.is_object() && j.contains("fields")) << first.out;
    EXPECT_EQ(j["fields"]["iline"], 300);
    EXPECT_EQ(j["fields"]["xline"], 40);

    const RunResult last = run({"headers", file_.string(), "--trace", "34", "--json"});
    ASSERT_TRUE(exitedWith(last, 0)) << last;
    ASSERT_TRUE(parseJson(last.out, j)) << last.out;
    EXPECT_EQ(j["fields"]["iline"], 312);
    EXPECT_EQ(j["fields"]["xline"], 60);
}

TEST_F(HeadersTest, TraceBeyondTheLastIsRefused) {
    const FileState before = fileState(file_);
    for (const char* trace : {"35", "1000000"}) {
        SCOPED_TRACE(std::string("--trace ") + trace);
        const RunResult r = run({"headers", file_.string(), "--trace", trace, "--json"});
        Where where;
        where.trace = std::stoll(trace);
        expectOneMessageLine(r, file_.string(), where);
    }
    expectSameState(before, fileState(file_), file_);
}

// ---------------------------------------------------------------------------------------------
// 6. Help.

TEST(Help, TopLevel) {
    const RunResult r = run({"--help"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_EQ(r.err, "");
    EXPECT_TRUE(containsInsensitive(r.out, "usage")) << r.out;
    for (const char* subcommand : {"synth", "scan", "headers"}) {
        EXPECT_NE(r.out.find(subcommand), std::string::npos) << r.out;
    }
}

TEST(Help, Scan) {
    const RunResult r = run({"scan", "--help"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_EQ(r.err, "");
    EXPECT_TRUE(containsInsensitive(r.out, "usage")) << r.out;
    for (const char* option : {"scan", "--json", "--iline-byte", "--format", "--endian"}) {
        EXPECT_NE(r.out.find(option), std::string::npos) << r.out;
    }
}

}  // namespace
