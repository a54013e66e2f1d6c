// `seis krige` as a user meets it: the real binary on the shared borehole data, its answers
// read back from the work area's volume file as any VTK reader would find them (through
// `seis info --json`) and compared with gstat's, and its refusals of bad input and command lines.

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "SeisProcess.h"
#include "TestSupport.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using seisview::test::containsInsensitive;
using seisview::test::exitedWith;
using seisview::test::parseJson;
using seisview::test::run;
using seisview::test::sharedData;
using seisview::test::TempDir;

fs::path borehole(const std::string& name) {
    return sharedData() / "borehole" / name;
}

const std::vector<std::string> kKimGrid = {"--grid", "9,9,9", "--bounds",
                                           "280000,320000,3915000,3955000,-4000,0"};

std::vector<std::string> krige(const fs::path& samples, const fs::path& target,
                               std::vector<std::string> options) {
    std::vector<std::string> args = {"krige", samples.string(), target.string()};
    args.insert(args.end(), options.begin(), options.end());
    return args;
}

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

// One array of a work area, found as a reader would: the manifest names file and offset.
std::vector<float> readArray(const fs::path& workArea, const std::string& name) {
    const auto info = run({"info", workArea.string(), "--json"});
    json manifest;
    EXPECT_TRUE(exitedWith(info, 0) && parseJson(info.out, manifest)) << info;
    std::string file;
    std::uint64_t offset = 0;
    if (manifest["volume"]["array"] == name) {
        file = manifest["volume"]["path"];
        offset = manifest["volume"]["offset"];
    }
    for (const auto& a : manifest["arrays"]) {
        if (a["name"] == name) {
            file = a["path"];
            offset = a["offset"];
        }
    }
    EXPECT_FALSE(file.empty()) << "no array " << name;
    const auto& shape = manifest["volume"]["shape"];
    const std::size_t count =
        shape[0].get<std::size_t>() * shape[1].get<std::size_t>() * shape[2].get<std::size_t>();
    std::vector<float> values(count);
    std::ifstream in(workArea / file, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(offset));
    in.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(count * 4));
    EXPECT_TRUE(in) << workArea / file;
    return values;
}

// gstat's grid answers, one column, in the grid's order (x fastest, as expand.grid writes it).
std::vector<double> gstatColumn(const fs::path& csv, const std::string& column) {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> names;
    std::stringstream header(line);
    for (std::string cell; std::getline(header, cell, ',');) {
        names.push_back(cell.substr(1, cell.size() - 2));
    }
    const auto at = std::find(names.begin(), names.end(), column) - names.begin();
    std::vector<double> values;
    while (std::getline(in, line)) {
        std::stringstream row(line);
        std::string cell;
        for (std::ptrdiff_t i = 0; i <= at; ++i) {
            std::getline(row, cell, ',');
        }
        values.push_back(std::stod(cell));
    }
    return values;
}

TEST(Krige, OrdinaryKrigingOfTheKimberlinaSamplesIsGstats) {
    const fs::path samples = borehole("gstat-reference/kim_samples_50m.csv");
    const fs::path answers = borehole("gstat-reference/kim_ok_sk_idw_9x9x9.csv");
    SEISVIEW_REQUIRE_SHARED(samples);
    SEISVIEW_REQUIRE_SHARED(answers);
    TempDir dir;
    const fs::path area = dir / "kim";
    const auto r = run(krige(samples, area,
                             with(kKimGrid, {"--model", "0.1 Nug(0) + 4 Sph(15000)", "--anisotropy",
                                             "0,0,0,1,0.05", "--neighbours", "24", "--json"})));
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json report;
    ASSERT_TRUE(parseJson(r.out, report)) << r.out;
    EXPECT_EQ(report["method"], "ordinary");
    EXPECT_EQ(report["samples"], 4355);
    EXPECT_EQ(report["nodes"], 729);
    EXPECT_EQ(report["arrays"], json::parse(R"(["estimate","variance"])"));
    const std::vector<float> estimate = readArray(area, "estimate");
    const std::vector<float> variance = readArray(area, "variance");
    const std::vector<double> gstat = gstatColumn(answers, "ok_pred");
    const std::vector<double> gstatVariance = gstatColumn(answers, "ok_var");
    ASSERT_EQ(estimate.size(), gstat.size());
    for (std::size_t i = 0; i < gstat.size(); ++i) {
        EXPECT_NEAR(estimate[i], gstat[i], 1e-6 * std::abs(gstat[i]) + 1e-6) << "node " << i;
        EXPECT_NEAR(variance[i], gstatVariance[i], 1e-6 * gstatVariance[i] + 1e-6) << i;
    }
}

TEST(Krige, TheRoundedOrdinaryKrigedCodeOfFormationsStaysAvailable) {
    const fs::path tops = borehole("subsurface_kim_ready.csv");
    const fs::path answers = borehole("gstat-reference/kim_ok_sk_idw_9x9x9.csv");
    SEISVIEW_REQUIRE_SHARED(tops);
    SEISVIEW_REQUIRE_SHARED(answers);
    TempDir dir;
    const fs::path area = dir / "codes";
    const auto r =
        run(krige(tops, area,
                  with(kKimGrid, {"--spacing", "50", "--model", "0.1 Nug(0) + 4 Sph(15000)",
                                  "--anisotropy", "0,0,0,1,0.05", "--json"})));
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json report;
    ASSERT_TRUE(parseJson(r.out, report));
    EXPECT_EQ(report["arrays"], json::parse(R"(["estimate","variance","rounded_code"])"));
    const std::vector<float> rounded = readArray(area, "rounded_code");
    const std::vector<double> gstatCode = gstatColumn(answers, "ok_code");  // round(ok_pred)
    ASSERT_EQ(rounded.size(), gstatCode.size());
    for (std::size_t i = 0; i < gstatCode.size(); ++i) {
        EXPECT_EQ(rounded[i], gstatCode[i]) << "node " << i;
    }
}

TEST(Krige, IndicatorKrigingOfTheFormationTopsKeepsGstatsMostProbableFormation) {
    const fs::path tops = borehole("subsurface_kim_ready.csv");
    const fs::path answers = borehole("gstat-reference/kim_ik_argmax_9x9x9.csv");
    SEISVIEW_REQUIRE_SHARED(tops);
    SEISVIEW_REQUIRE_SHARED(answers);
    TempDir dir;
    const fs::path area = dir / "facies";
    // The formation tops sampled every 50 m down each hole: make_golden.R's samples.
    const auto r = run(krige(tops, area,
                             with(kKimGrid, {"--spacing", "50", "--method", "indicator", "--model",
                                             "0.01 Nug(0) + 0.2 Sph(15000)", "--anisotropy",
                                             "0,0,0,1,0.05", "--json"})));
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json report;
    ASSERT_TRUE(parseJson(r.out, report));
    EXPECT_EQ(report["formations"], 15);
    const std::vector<float> formation = readArray(area, "formation");
    const std::vector<float> probability = readArray(area, "probability");
    const std::vector<double> gstat = gstatColumn(answers, "ik_code");
    ASSERT_EQ(formation.size(), gstat.size());
    for (std::size_t i = 0; i < gstat.size(); ++i) {
        EXPECT_EQ(formation[i], gstat[i]) << "node " << i;
        EXPECT_GT(probability[i], 1.0f / 15.0f);
        EXPECT_LE(probability[i], 1.0f);
    }
    // The formation table travels with the work area, so the viewer can name them.
    const auto info = run({"info", area.string(), "--json"});
    json manifest;
    ASSERT_TRUE(parseJson(info.out, manifest));
    EXPECT_EQ(manifest["kind"], "kriged");
    EXPECT_EQ(manifest["volume"]["axes"], json::parse(R"(["x","y","z"])"));
    ASSERT_EQ(manifest["formations"].size(), 15u);
    EXPECT_EQ(manifest["formations"][0]["name"], "topo");
    EXPECT_EQ(manifest["kriging"]["method"], "indicator");
}

TEST(Krige, FitsTheVariogramAndSavesItWithTheResult) {
    const fs::path samples = borehole("gstat-reference/kim_samples_50m.csv");
    SEISVIEW_REQUIRE_SHARED(samples);
    TempDir dir;
    const auto r = run(krige(samples, dir / "fitted",
                             with(kKimGrid, {"--fit", "--variogram", "spherical", "--anisotropy",
                                             "0,0,0,1,0.05", "--cross-validate"})));
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_TRUE(containsInsensitive(r.out, "experimental variogram")) << r.out;
    EXPECT_TRUE(containsInsensitive(r.out, "cross-validation")) << r.out;
    const auto info = run({"info", (dir / "fitted").string(), "--json"});
    json manifest;
    ASSERT_TRUE(parseJson(info.out, manifest));
    const json& kriging = manifest["kriging"];
    ASSERT_TRUE(kriging.contains("experimental_variogram"));
    EXPECT_GE(kriging["experimental_variogram"].size(), 5u);
    ASSERT_TRUE(kriging.contains("fit"));
    const json& fitted = kriging["variogram"];
    ASSERT_EQ(fitted.size(), 2u);
    EXPECT_EQ(fitted[1]["model"], "Sph");
    EXPECT_GT(fitted[1]["range"].get<double>(), 0.0);
    EXPECT_GT(kriging["cross_validation"]["rmse"].get<double>(), 0.0);
}

TEST(Krige, ABadRowIsNamedByFileAndLineAndNothingIsMade) {
    TempDir dir;
    const fs::path csv = dir / "samples.csv";
    std::ofstream(csv) << "x,y,z,value\n0,0,0,1\n10,0,0,two\n0,10,0,3\n10,10,0,4\n";
    const auto r = run(krige(csv, dir / "area", {"--grid", "3,3,1"}));
    EXPECT_TRUE(exitedWith(r, 1)) << r;
    EXPECT_NE(r.err.find(csv.string() + ":3"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "area"));
    // Skipped on request, counted and reported.
    const auto skipped =
        run(krige(csv, dir / "area", {"--grid", "3,3,1", "--skip-bad-rows", "--method", "idw"}));
    EXPECT_TRUE(exitedWith(skipped, 0)) << skipped;
    EXPECT_TRUE(containsInsensitive(skipped.out, "skipped")) << skipped.out;
}

TEST(Krige, AWrongCommandLineIsExitStatusTwo) {
    TempDir dir;
    const fs::path csv = dir / "samples.csv";
    std::ofstream(csv) << "x,y,z,value\n0,0,0,1\n10,0,0,2\n0,10,0,3\n";
    for (const std::vector<std::string>& options : {std::vector<std::string>{"--grid", "3,3"},
                                                    {"--grid", "3,3,3", "--method", "cubic"},
                                                    {"--grid", "3,3,3", "--variogram", "circular"},
                                                    {"--grid", "3,3,3", "--bounds", "1,2"},
                                                    {"--grid", "3,3,3", "--anisotropy", "1,2,3"},
                                                    {"--grid", "3,3,3", "--model", "Sph"},
                                                    {"--method", "idw"}}) {
        const auto r = run(krige(csv, dir / "area", options));
        EXPECT_TRUE(exitedWith(r, 2)) << r;
        EXPECT_FALSE(fs::exists(dir / "area"));
    }
}

TEST(Krige, AnExistingWorkAreaIsReplacedOnlyWithForce) {
    TempDir dir;
    const fs::path csv = dir / "samples.csv";
    std::ofstream(csv) << "x,y,z,value\n0,0,0,1\n10,0,0,2\n0,10,0,3\n";
    const std::vector<std::string> options = {"--grid", "3,3,1", "--method", "idw"};
    ASSERT_TRUE(exitedWith(run(krige(csv, dir / "area", options)), 0));
    const auto again = run(krige(csv, dir / "area", options));
    EXPECT_TRUE(exitedWith(again, 1)) << again;
    EXPECT_TRUE(containsInsensitive(again.err, "--force")) << again.err;
    EXPECT_TRUE(exitedWith(run(krige(csv, dir / "area", with(options, {"--force"}))), 0));
}

// The grid where it lies: the manifest's placement and every .vti header's, in the samples' own
// coordinates with z up, so that ParaView shows the grid where the wells are.
TEST(Krige, TheWorkAreaIsPlacedInTheSamplesCoordinates) {
    TempDir dir;
    const fs::path csv = dir / "samples.csv";
    std::ofstream(csv) << "x,y,z,value\n0,0,-5,1\n30,0,-5,2\n0,20,-10,3\n30,20,0,4\n";
    const auto r = run(krige(
        csv, dir / "area", {"--grid", "4,3,2", "--bounds", "0,30,0,20,-10,0", "--method", "idw"}));
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    const auto info = run({"info", (dir / "area").string(), "--json"});
    json manifest;
    ASSERT_TRUE(exitedWith(info, 0) && parseJson(info.out, manifest)) << info;
    EXPECT_EQ(manifest["format_version"], 2);
    EXPECT_EQ(manifest["placement"]["frame"], "grid");
    EXPECT_EQ(manifest["placement"]["origin"], json({0.0, 0.0, -10.0}));
    EXPECT_EQ(manifest["placement"]["spacing"], json({10.0, 10.0, 10.0}));
    EXPECT_EQ(manifest["placement"]["direction"], json({1, 0, 0, 0, 1, 0, 0, 0, 1}));
    std::ifstream in(dir / "area" / manifest["volume"]["path"].get<std::string>());
    std::string header(manifest["volume"]["offset"].get<std::size_t>(), '\0');
    in.read(header.data(), static_cast<std::streamsize>(header.size()));
    EXPECT_NE(header.find("WholeExtent=\"0 3 0 2 0 1\" Origin=\"0 0 -10\" Spacing=\"10 10 10\" "
                          "Direction=\"1 0 0 0 1 0 0 0 1\""),
              std::string::npos)
        << header;
    EXPECT_EQ(header.size() % 64, 0u);
}

TEST(Krige, AnInterruptCancelsAndLeavesNothing) {
    TempDir dir;
    const fs::path csv = dir / "samples.csv";
    {
        std::ofstream out(csv);
        out << "x,y,z,value\n";
        for (int i = 0; i < 2000; ++i) {
            out << (i * 37) % 1000 << "," << (i * 91) % 1000 << "," << -(i % 50) << ","
                << std::sin(i * 0.1) << "\n";
        }
    }
    auto child = seisview::test::spawn(
        krige(csv, dir / "area", {"--grid", "400,400,100", "--neighbours", "16"}));
    // Once the hidden temporary folder exists the grid is being written.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    bool writing = false;
    while (!writing && std::chrono::steady_clock::now() < deadline) {
        for (const auto& entry : fs::directory_iterator(dir.path())) {
            writing |=
                entry.path().filename().string().find(".seisview-partial-") != std::string::npos;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_TRUE(writing);
    ::kill(child.pid, SIGINT);
    const auto r = seisview::test::finish(child);
    EXPECT_TRUE(exitedWith(r, 1)) << r;
    EXPECT_TRUE(containsInsensitive(r.err, "cancelled")) << r.err;
    EXPECT_FALSE(fs::exists(dir / "area"));
    for (const auto& entry : fs::directory_iterator(dir.path())) {
        EXPECT_EQ(entry.path().filename(), "samples.csv") << "left behind: " << entry.path();
    }
}

}  // namespace
