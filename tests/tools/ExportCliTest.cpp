// Tests of `seis export` as a user meets it: the real binary on a survey made by `seis synth` and
// `seis convert`, its outputs read back by segyio (python3-segyio, the reference SEG-Y reader),
// by `seis info` and byte by byte, its refusals, and the source left as it was.

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "SeisProcess.h"
#include "TestSupport.h"
#include "TestSurveys.h"
#include "seisview/volume/WorkAreaVolume.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using seisview::test::containsInsensitive;
using seisview::test::exitedWith;
using seisview::test::expectSameState;
using seisview::test::FileState;
using seisview::test::fileState;
using seisview::test::parseJson;
using seisview::test::readFile;
using seisview::test::run;
using seisview::test::RunResult;
using seisview::test::synth;
using seisview::test::TempDir;

constexpr double kPi = 3.14159265358979323846;

// Where `seis synth` puts trace (inline index i, crossline index j): its own formula, not the
// work area's fit of it.
std::array<double, 2> synthPosition(double i, double j) {
    const double azimuth = 30.0 * kPi / 180.0;
    return {600000.0 + i * 25.0 * std::sin(azimuth) + j * 12.5 * std::cos(azimuth),
            6000000.0 + i * 25.0 * std::cos(azimuth) - j * 12.5 * std::sin(azimuth)};
}

// What segyio reads (segyio_read.py): "cube" with the file's geometry, "line" without.
json segyioRead(const fs::path& file, const std::string& mode) {
    if (::access(DEBIAN_PYTHON, X_OK) != 0) {
        ADD_FAILURE() << DEBIAN_PYTHON << " with python3-segyio is needed (scripts/setup.sh)";
        return json();
    }
    const std::string command = std::string(DEBIAN_PYTHON) + " " + SEGYIO_READ_SCRIPT + " '" +
                                file.string() + "' " + mode + " 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr) {
        ADD_FAILURE() << "cannot run " << command;
        return json();
    }
    std::string output;
    char buffer[65536];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) {
        output.append(buffer, n);
    }
    const int status = ::pclose(pipe);
    json report;
    if (status != 0 || !parseJson(output, report)) {
        ADD_FAILURE() << "segyio could not read " << file << ":\n" << output;
        return json();
    }
    return report;
}

// Every file under a folder (or the file itself), by path, as a user would compare them.
std::map<std::string, FileState> treeState(const fs::path& root) {
    std::map<std::string, FileState> tree;
    tree[root.string()] = fileState(root);
    if (fs::is_directory(root)) {
        for (const auto& entry : fs::recursive_directory_iterator(root)) {
            tree[entry.path().string()] = fileState(entry.path());
        }
    }
    return tree;
}

using seisview::test::namesIn;

// A survey of 10 inlines (1000..1009) x 8 crosslines (2000..2007) x 60 samples every 4 ms,
// converted to the work area "wa".
class ExportCli : public ::testing::Test {
  protected:
    void SetUp() override {
        synth(dir / "s.sgy", {"--inlines", "10", "--crosslines", "8", "--samples", "60"});
        const RunResult convert = run({"convert", (dir / "s.sgy").string(), wa().string()});
        ASSERT_TRUE(exitedWith(convert, 0)) << convert;
        source = seisview::volume::openWorkArea(wa().string());
    }
    fs::path wa() const { return dir / "wa"; }
    RunResult exportWith(const std::vector<std::string>& options) {
        std::vector<std::string> args = {"export", wa().string()};
        args.insert(args.end(), options.begin(), options.end());
        return run(args);
    }

    TempDir dir;
    seisview::volume::OpenWorkArea source;
};

TEST_F(ExportCli, SubVolumeSegyReadsBackThroughSegyio) {
    const auto before = treeState(wa());
    const auto sourceBefore = fileState(dir / "s.sgy");
    const fs::path out = dir / "sub.sgy";
    // Ranges in either order, inclusive.
    const RunResult r = exportWith({"-o", out.string(), "--inlines", "1007:1002", "--crosslines",
                                    "2001:2005", "--times", "120:40"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_EQ(r.out,
              out.string() + ": SEG-Y of 6 inlines x 5 crosslines x 21 samples (30 traces)\n");
    const json f = segyioRead(out, "cube");
    ASSERT_FALSE(f.is_null());
    EXPECT_EQ(f["ilines"], json({1002, 1003, 1004, 1005, 1006, 1007}));
    EXPECT_EQ(f["xlines"], json({2001, 2002, 2003, 2004, 2005}));
    EXPECT_EQ(f["shape"], json({6, 5, 21}));
    EXPECT_EQ(f["format"], 5);
    ASSERT_EQ(f["samples"].size(), 21u);
    for (std::size_t s = 0; s < 21; ++s) {
        EXPECT_EQ(f["samples"][s].get<double>(), 40.0 + 4.0 * static_cast<double>(s));
    }
    ASSERT_EQ(f["traces"].size(), 30u);
    std::size_t t = 0;
    for (std::int64_t i = 2; i <= 7; ++i) {
        for (std::int64_t j = 1; j <= 5; ++j, ++t) {
            SCOPED_TRACE(t);
            const json& trace = f["traces"][t];
            EXPECT_EQ(trace["il"], 1000 + i);
            EXPECT_EQ(trace["xl"], 2000 + j);
            EXPECT_EQ(trace["id"], 1);
            const auto p = synthPosition(static_cast<double>(i), static_cast<double>(j));
            EXPECT_NEAR(trace["cdp_x"].get<double>(), p[0], 0.01);
            EXPECT_NEAR(trace["cdp_y"].get<double>(), p[1], 0.01);
            const auto data = trace["data"].get<std::vector<float>>();
            ASSERT_EQ(data.size(), 21u);
            for (std::int64_t s = 0; s < 21; ++s) {
                ASSERT_EQ(data[static_cast<std::size_t>(s)], source.volume.at(s + 10, j, i)) << s;
            }
        }
    }
    // `seis scan` reads it as the same part of the survey.
    const RunResult scan = run({"scan", out.string(), "--json"});
    ASSERT_TRUE(exitedWith(scan, 0)) << scan;
    json report;
    ASSERT_TRUE(parseJson(scan.out, report)) << scan.out;
    EXPECT_EQ(report["samples"]["first_ms"], 40.0);
    EXPECT_EQ(report["revision"], "1.0");
    EXPECT_EQ(report["text_encoding"], "ebcdic");
    EXPECT_EQ(report["endian"], "big");
    // The textual header says what was taken from what.
    const RunResult text = run({"headers", out.string(), "--text"});
    ASSERT_TRUE(exitedWith(text, 0)) << text;
    EXPECT_NE(text.out.find("C 1 SEISVIEW EXPORT: A SUB-VOLUME OF A WORK AREA"), std::string::npos)
        << text.out;
    EXPECT_NE(text.out.find("FROM THE WORK AREA " + wa().string()), std::string::npos);
    EXPECT_NE(text.out.find("INLINES 1002 TO 1007 STEP 1 (6)"), std::string::npos);
    EXPECT_NE(text.out.find("TIMES 40 TO 120 ms"), std::string::npos);

    const auto after = treeState(wa());
    for (const auto& [path, state] : before) {
        ASSERT_TRUE(after.count(path)) << path;
        expectSameState(state, after.at(path), path);
    }
    EXPECT_EQ(after.size(), before.size());
    expectSameState(sourceBefore, fileState(dir / "s.sgy"), dir / "s.sgy");
}

TEST_F(ExportCli, MissingTracesGoOutAsDeadTracesAndTheCubeStaysRegular) {
    auto keys = seisview::test::gridKeys(1, 1, 4, 10, 2, 3);
    keys.erase(keys.begin() + 4);  // inline 2, crossline 12
    seisview::test::writeSurvey(dir / "holes.sgy", keys, 12);
    ASSERT_TRUE(
        exitedWith(run({"convert", (dir / "holes.sgy").string(), (dir / "holes").string()}), 0));
    const fs::path out = dir / "holes-out.sgy";
    const RunResult r = run({"export", (dir / "holes").string(), "-o", out.string()});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_NE(r.out.find("1 dead where the survey had no trace"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("warning: the survey's traces carry no map coordinates"),
              std::string::npos)
        << r.out;
    const auto holes = seisview::volume::openWorkArea((dir / "holes").string());
    const json f = segyioRead(out, "cube");
    ASSERT_FALSE(f.is_null());
    EXPECT_EQ(f["ilines"], json({1, 2, 3, 4}));
    EXPECT_EQ(f["xlines"], json({10, 12, 14}));
    ASSERT_EQ(f["traces"].size(), 12u);
    for (std::size_t t = 0; t < 12; ++t) {
        const json& trace = f["traces"][t];
        const bool dead = t == 4;
        EXPECT_EQ(trace["id"], dead ? 2 : 1) << t;
        const auto data = trace["data"].get<std::vector<float>>();
        ASSERT_EQ(data.size(), 12u);
        for (std::int64_t s = 0; s < 12; ++s) {
            EXPECT_EQ(data[static_cast<std::size_t>(s)],
                      dead ? 0.0f
                           : holes.volume.at(s, static_cast<std::int64_t>(t % 3),
                                             static_cast<std::int64_t>(t / 3)))
                << t << " " << s;
        }
    }
}

TEST_F(ExportCli, RandomLineReadsBackThroughSegyioAsA2dLine) {
    const fs::path out = dir / "line.sgy";
    const RunResult r = exportWith(
        {"--random-line", "1000,2000:1009,2003:1004,2007", "-o", out.string(), "--times", "8:200"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    const json f = segyioRead(out, "line");
    ASSERT_FALSE(f.is_null());
    // The columns worked out here: every segment cut into as many equal steps as the larger of
    // its inline and crossline spans, so no step is longer than a bin along either axis.
    const std::vector<std::array<double, 2>> nodes = {{0, 0}, {9, 3}, {4, 7}};
    std::vector<std::array<double, 2>> columns = {nodes[0]};
    std::vector<std::size_t> nodeColumns = {0};
    for (std::size_t k = 1; k < nodes.size(); ++k) {
        const double di = nodes[k][0] - nodes[k - 1][0];
        const double dj = nodes[k][1] - nodes[k - 1][1];
        const int steps = static_cast<int>(std::ceil(std::max(std::abs(di), std::abs(dj))));
        for (int s = 1; s <= steps; ++s) {
            columns.push_back({nodes[k - 1][0] + di * s / steps, nodes[k - 1][1] + dj * s / steps});
        }
        nodeColumns.push_back(columns.size() - 1);
    }
    ASSERT_EQ(f["traces"].size(), columns.size());
    EXPECT_EQ(r.out, out.string() + ": random line of " + std::to_string(columns.size()) +
                         " traces x 49 samples through 3 nodes\n");
    ASSERT_EQ(f["samples"].size(), 49u);
    EXPECT_EQ(f["samples"][0], 8.0);
    EXPECT_EQ(f["samples"][48], 200.0);
    const auto& dims = source.volume.dims();
    for (std::size_t c = 0; c < columns.size(); ++c) {
        SCOPED_TRACE(c);
        const json& trace = f["traces"][c];
        const auto [i, j] = columns[c];
        // The nearest lines, and the trace's own map position to a centimetre.
        EXPECT_EQ(trace["il"], 1000 + std::llround(i));
        EXPECT_EQ(trace["xl"], 2000 + std::llround(j));
        const auto p = synthPosition(i, j);
        EXPECT_NEAR(trace["cdp_x"].get<double>(), p[0], 0.01);
        EXPECT_NEAR(trace["cdp_y"].get<double>(), p[1], 0.01);
        if (c > 0) {  // no further apart than a bin along either axis
            EXPECT_LE(std::abs(i - columns[c - 1][0]), 1.0 + 1e-9);
            EXPECT_LE(std::abs(j - columns[c - 1][1]), 1.0 + 1e-9);
        }
        // Samples between the four surrounding traces.
        const auto i0 = static_cast<std::int64_t>(std::floor(i));
        const auto j0 = static_cast<std::int64_t>(std::floor(j));
        const std::int64_t i1 = std::min(i0 + 1, dims.inlines - 1);
        const std::int64_t j1 = std::min(j0 + 1, dims.crosslines - 1);
        const double wi = i - static_cast<double>(i0);
        const double wj = j - static_cast<double>(j0);
        const auto data = trace["data"].get<std::vector<float>>();
        ASSERT_EQ(data.size(), 49u);
        for (std::int64_t s = 0; s < 49; ++s) {
            const std::int64_t sample = s + 2;
            const double expected = (1 - wi) * (1 - wj) * source.volume.at(sample, j0, i0) +
                                    (1 - wi) * wj * source.volume.at(sample, j1, i0) +
                                    wi * (1 - wj) * source.volume.at(sample, j0, i1) +
                                    wi * wj * source.volume.at(sample, j1, i1);
            ASSERT_NEAR(data[static_cast<std::size_t>(s)], expected,
                        1e-5 * (1.0 + std::abs(expected)))
                << s;
        }
    }
    // The nodes' traces are the survey's traces there, exactly.
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        const auto data = f["traces"][nodeColumns[k]]["data"].get<std::vector<float>>();
        const auto i = static_cast<std::int64_t>(nodes[k][0]);
        const auto j = static_cast<std::int64_t>(nodes[k][1]);
        for (std::int64_t s = 0; s < 49; ++s) {
            ASSERT_EQ(data[static_cast<std::size_t>(s)], source.volume.at(s + 2, j, i)) << k;
        }
    }
    const RunResult text = run({"headers", out.string(), "--text"});
    EXPECT_NE(text.out.find("3 NODES (INLINE,CROSSLINE): (1000,2000) (1009,2003) (1004,2007)"),
              std::string::npos)
        << text.out;
}

TEST_F(ExportCli, VtiHoldsTheSubVolumeInTheWorkAreasFormat) {
    const fs::path out = dir / "part.vti";
    const RunResult r =
        exportWith({"-o", out.string(), "--crosslines", "2006:2002", "--times", "0:20"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_EQ(r.out, out.string() +
                         ": VTK image data of 10 inlines x 5 crosslines x 6 samples (50 traces)\n");
    const auto bytes = readFile(out);
    const std::string text(bytes.begin(), bytes.end());
    // Placed as the work area's volume, from the part's first trace (crossline 2002): on the
    // map, time down (GeoreferenceTest reads such files through VTK).
    const std::string extent = "WholeExtent=\"0 5 0 4 0 9\" Origin=\"";
    const auto origin = text.find(extent);
    ASSERT_NE(origin, std::string::npos) << text.substr(0, 600);
    ASSERT_TRUE(source.manifest.placement);
    std::istringstream numbers(text.substr(origin + extent.size(), 200));
    const auto first = source.manifest.placement->at({0.0, 2.0, 0.0});
    for (std::size_t a = 0; a < 3; ++a) {
        double value = 0.0;
        numbers >> value;
        EXPECT_NEAR(value, first[a], 1e-6) << a;
    }
    EXPECT_EQ(first[2], 0.0);
    EXPECT_NE(text.find(" Direction=\""), std::string::npos) << text.substr(0, 600);
    EXPECT_NE(text.find("header_type=\"UInt64\""), std::string::npos);
    const auto underscore = text.find("<AppendedData encoding=\"raw\">");
    ASSERT_NE(underscore, std::string::npos);
    const std::size_t count = text.find('_', underscore) + 1;
    std::uint64_t byteCount = 0;
    std::memcpy(&byteCount, bytes.data() + count, 8);
    ASSERT_EQ(byteCount, 10u * 5u * 6u * 4u);
    const std::size_t data = count + 8;
    EXPECT_EQ(data % 64, 0u);  // aligned, as a work area's volume is
    std::vector<float> values(300);
    std::memcpy(values.data(), bytes.data() + data, 1200);
    std::size_t n = 0;
    for (std::int64_t i = 0; i < 10; ++i) {
        for (std::int64_t j = 2; j <= 6; ++j) {
            for (std::int64_t s = 0; s < 6; ++s, ++n) {
                ASSERT_EQ(values[n], source.volume.at(s, j, i));
            }
        }
    }
    EXPECT_EQ(text.substr(data + 1200), "\n  </AppendedData>\n</VTKFile>\n");
}

TEST_F(ExportCli, WorkAreaExportOpensInSeisInfo) {
    const fs::path out = dir / "part";
    const RunResult r = exportWith({"-o", out.string(), "--inlines", "1003:1008", "--crosslines",
                                    "2002:2007", "--times", "100:40", "--json"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json result;
    ASSERT_TRUE(parseJson(r.out, result)) << r.out;
    EXPECT_EQ(result["path"], out.string());
    EXPECT_EQ(result["format"], "work area");
    EXPECT_EQ(result["traces"], 36);
    EXPECT_EQ(result["samples"], 16);
    const RunResult info = run({"info", out.string(), "--json"});
    ASSERT_TRUE(exitedWith(info, 0)) << info;
    json m;
    ASSERT_TRUE(parseJson(info.out, m)) << info.out;
    seisview::test::expectAxis(m["inline"], 1003, 1008, 1, 6);
    seisview::test::expectAxis(m["crossline"], 2002, 2007, 1, 6);
    EXPECT_EQ(m["samples"]["count"], 16);
    EXPECT_EQ(m["samples"]["first_ms"], 40.0);
    EXPECT_EQ(m["volume"]["shape"], json({16, 6, 6}));
    EXPECT_EQ(m["extracted_from"]["work_area"], wa().string());
    EXPECT_EQ(m["extracted_from"]["crosslines"], json({2002, 2007}));
    EXPECT_EQ(m["source"]["path"], (dir / "s.sgy").string());
    EXPECT_FALSE(m["source"]["changed"].get<bool>());
    // Corners where seis synth put those traces.
    const auto& corners = m["coordinates"]["corners"];
    ASSERT_EQ(corners.size(), 4u);
    const std::array<std::array<int, 2>, 4> at = {{{3, 2}, {3, 7}, {8, 7}, {8, 2}}};
    for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_EQ(corners[k]["inline"], 1000 + at[k][0]);
        EXPECT_EQ(corners[k]["crossline"], 2000 + at[k][1]);
        const auto p = synthPosition(at[k][0], at[k][1]);
        EXPECT_NEAR(corners[k]["x"].get<double>(), p[0], 0.01);
        EXPECT_NEAR(corners[k]["y"].get<double>(), p[1], 0.01);
    }
    EXPECT_EQ(m["statistics"]["samples"], 16 * 36);
    const auto part = seisview::volume::openWorkArea(out.string());
    for (std::int64_t k = 0; k < 6; ++k) {
        for (std::int64_t j = 0; j < 6; ++j) {
            for (std::int64_t s = 0; s < 16; ++s) {
                ASSERT_EQ(part.volume.at(s, j, k), source.volume.at(s + 10, j + 2, k + 3));
            }
        }
    }
    const RunResult text = run({"info", out.string()});
    ASSERT_TRUE(exitedWith(text, 0)) << text;
    EXPECT_NE(text.out.find("extracted     from " + wa().string() +
                            ": inlines 1003 to 1008, crosslines 2002 to 2007, times 40 to 100"),
              std::string::npos)
        << text.out;
    // An existing work area is replaced only with --force.
    const RunResult again = exportWith({"-o", out.string()});
    EXPECT_TRUE(exitedWith(again, 1)) << again;
    EXPECT_TRUE(containsInsensitive(again.err, "--force")) << again.err;
    ASSERT_TRUE(exitedWith(exportWith({"-o", out.string(), "--force"}), 0));
    EXPECT_EQ(seisview::volume::openWorkArea(out.string()).manifest.inlines.count, 10);
}

TEST_F(ExportCli, RefusalsSayWhyAndLeaveNothing) {
    const auto before = namesIn(dir.path());
    const auto waBefore = treeState(wa());
    struct Case {
        std::vector<std::string> options;
        int status;
        std::vector<std::string> said;
    };
    const std::vector<Case> cases = {
        {{"-o", "a.sgy", "--inlines", "990:1002"},
         1,
         {"--inlines 990:1002 is outside the survey's inlines, 1000 to 1009"}},
        {{"-o", "a.sgy", "--crosslines", "2003:2010"}, 1, {"--crosslines", "2000 to 2007"}},
        {{"-o", "a.vti", "--times", "0:240"}, 1, {"--times 0:240 ms", "0 to 236 every 4 ms"}},
        {{"-o", "a", "--times", "41:43"}, 1, {"holds none of the survey's times"}},
        {{"-o", "a.sgy", "--random-line", "1000,2000:1010,2003"},
         1,
         {"node 2 (1010,2003) is outside the survey: inlines 1000 to 1009, crosslines 2000 to "
          "2007"}},
        {{"-o", "a.sgy", "--inlines", "a:b"}, 2, {"--inlines a:b", "not a number"}},
        {{"-o", "a.sgy", "--random-line", "1000;2000"}, 2, {"INLINE,CROSSLINE"}},
        {{"-o", "a.png"}, 2, {"not .png"}},
        {{"-o", "a.vti", "--random-line", "1000,2000"}, 2, {"2-D SEG-Y line"}},
        {{"-o", "a.sgy", "--random-line", "1000,2000", "--inlines", "1000:1001"},
         2,
         {"--random-line takes --times only"}},
        {{"-o", "a.sgy", "--x", "0:1"}, 2, {"--x, --y and --z are for kriged work areas"}},
        {{"-o", "wa/inside.vti"}, 1, {"is in the source work area"}},
    };
    for (const Case& c : cases) {
        std::vector<std::string> options = c.options;
        options[1] = (dir / options[1]).string();
        const RunResult r = exportWith(options);
        SCOPED_TRACE(c.options[1]);
        EXPECT_TRUE(exitedWith(r, c.status)) << r;
        EXPECT_TRUE(r.out.empty()) << r.out;
        for (const std::string& part : c.said) {
            EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
        }
        EXPECT_EQ(r.err.rfind("seis export", 0), 0u) << r.err;
        EXPECT_EQ(namesIn(dir.path()), before) << "left something behind";
    }
    // An existing file is replaced only with --force.
    seisview::test::writeFile(dir / "taken.sgy", {1, 2, 3});
    const auto taken = fileState(dir / "taken.sgy");
    const RunResult refused = exportWith({"-o", (dir / "taken.sgy").string()});
    EXPECT_TRUE(exitedWith(refused, 1)) << refused;
    EXPECT_NE(refused.err.find("exists: give --force to replace it"), std::string::npos);
    expectSameState(taken, fileState(dir / "taken.sgy"), dir / "taken.sgy");
    EXPECT_TRUE(exitedWith(exportWith({"-o", (dir / "taken.sgy").string(), "--force"}), 0));
    EXPECT_GT(fs::file_size(dir / "taken.sgy"), 3600u);
    const auto waAfter = treeState(wa());
    EXPECT_EQ(waAfter.size(), waBefore.size());
    for (const auto& [path, state] : waBefore) {
        ASSERT_TRUE(waAfter.count(path)) << path;
        expectSameState(state, waAfter.at(path), path);
    }
}

}  // namespace
