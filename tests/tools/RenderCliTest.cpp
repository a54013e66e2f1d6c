// seis render, run as a child process: the image, the JSON report, the metrics against a
// reference, and refusals with exit status 1 (input) or 2 (command line); a kriged work area made
// by seis krige, its slices by --x, --y, --z and its arrays; random lines in both.

#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "SeisProcess.h"
#include "TestSupport.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using seisview::test::containsInsensitive;
using seisview::test::exitedWith;
using seisview::test::parseJson;
using seisview::test::run;
using seisview::test::RunResult;
using seisview::test::TempDir;

// A PNG's size from its IHDR chunk.
std::pair<int, int> pngSize(const fs::path& path) {
    const std::vector<std::uint8_t> b = seisview::test::readFile(path);
    if (b.size() < 24 || b[1] != 'P' || b[2] != 'N' || b[3] != 'G') {
        return {0, 0};
    }
    const auto be32 = [&](std::size_t at) {
        return static_cast<int>((b[at] << 24) | (b[at + 1] << 16) | (b[at + 2] << 8) | b[at + 3]);
    };
    return {be32(16), be32(20)};
}

// A PNG's pixels, RGBA, rows from the top; empty when it cannot be read.
struct Pixels {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;
    const std::uint8_t* at(int x, int y) const {
        return &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
    }
    // Anything but the black background.
    bool drawn(int x, int y) const {
        const std::uint8_t* p = at(x, y);
        return p[0] > 8 || p[1] > 8 || p[2] > 8;
    }
    std::size_t drawnCount() const {
        std::size_t n = 0;
        for (int y = 0; y < height; ++y) {
            for (int x = 0; x < width; ++x) {
                n += drawn(x, y) ? 1 : 0;
            }
        }
        return n;
    }
};

Pixels readPixels(const fs::path& path) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    Pixels p;
    if (png_image_begin_read_from_file(&image, path.c_str()) == 0) {
        return p;
    }
    image.format = PNG_FORMAT_RGBA;
    p.rgba.resize(PNG_IMAGE_SIZE(image));
    if (png_image_finish_read(&image, nullptr, p.rgba.data(), 0, nullptr) == 0) {
        png_image_free(&image);
        return {};
    }
    p.width = static_cast<int>(image.width);
    p.height = static_cast<int>(image.height);
    return p;
}

class RenderCommand : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        folder_ = std::make_unique<TempDir>();
        ASSERT_NO_FATAL_FAILURE(seisview::test::synth(
            *folder_ / "s.sgy", {"--inlines", "16", "--crosslines", "12", "--samples", "40",
                                 "--first-inline", "500", "--inline-step", "2"}));
        const RunResult r =
            run({"convert", (*folder_ / "s.sgy").string(), (*folder_ / "wa").string()});
        ASSERT_TRUE(exitedWith(r, 0)) << r;
    }
    static void TearDownTestSuite() { folder_.reset(); }
    static std::string workArea() { return (*folder_ / "wa").string(); }

    RunResult render(std::vector<std::string> extra) {
        std::vector<std::string> args = {"render", workArea()};
        args.insert(args.end(), extra.begin(), extra.end());
        return run(args);
    }
    static void expectUsage(const RunResult& r, const std::string& part) {
        EXPECT_TRUE(exitedWith(r, 2)) << r;
        EXPECT_TRUE(containsInsensitive(r.err, part)) << r;
        EXPECT_EQ(r.out, "") << r;
    }
    static void expectFailure(const RunResult& r, const std::string& part) {
        EXPECT_TRUE(exitedWith(r, 1)) << r;
        EXPECT_TRUE(containsInsensitive(r.err, part)) << r;
        EXPECT_EQ(r.err.find("ERR|"), std::string::npos) << "VTK printed its own error: " << r;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r;
    }

    TempDir dir_;
    static std::unique_ptr<TempDir> folder_;
};
std::unique_ptr<TempDir> RenderCommand::folder_;

TEST_F(RenderCommand, WritesThePngAndReportsTheTiming) {
    const fs::path out = dir_ / "volume.png";
    const RunResult r = render({"-o", out.string(), "--size", "64x48", "--frames", "3", "--json",
                                "--inline", "510", "--time", "80"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_EQ(pngSize(out), (std::pair<int, int>{64, 48}));
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_EQ(j["renderer"], "improved");
    EXPECT_EQ(j["width"], 64);
    EXPECT_EQ(j["height"], 48);
    EXPECT_EQ(j["frames"], 3);
    EXPECT_GT(j["ms_per_frame"].get<double>(), 0.0);
    EXPECT_GT(j["samples_per_second"].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(j["slices"]["inline"].get<double>(), 510.0);
    EXPECT_DOUBLE_EQ(j["slices"]["time"].get<double>(), 80.0);
    EXPECT_FALSE(j.contains("reference"));
    std::size_t entries = 0;
    for (const auto& e : fs::directory_iterator(dir_.path())) {
        (void)e;
        ++entries;
    }
    EXPECT_EQ(entries, 1u) << "a temporary file was left behind";
}

TEST_F(RenderCommand, ComparesWithAReference) {
    const fs::path first = dir_ / "first.png";
    ASSERT_TRUE(exitedWith(render({"-o", first.string(), "--size", "48x40"}), 0));
    // The same rendering again: identical.
    RunResult r = render({"-o", (dir_ / "again.png").string(), "--size", "48x40", "--json",
                          "--reference", first.string()});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_EQ(j["reference"]["rmse"], 0.0);
    EXPECT_EQ(j["reference"]["max_difference"], 0.0);
    EXPECT_TRUE(j["reference"]["psnr"].is_null());  // infinite
    // The reference renderer agrees with ours, slices included.
    const fs::path ours = dir_ / "ours.png";
    ASSERT_TRUE(exitedWith(
        render({"-o", ours.string(), "--size", "48x40", "--crossline", "2005", "--time", "60"}),
        0));
    r = render({"-o", (dir_ / "truth.png").string(), "--size", "48x40", "--crossline", "2005",
                "--time", "60", "--renderer", "reference", "--json", "--reference", ours.string()});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_EQ(j["renderer"], "reference");
    EXPECT_LT(j["reference"]["rmse"].get<double>(), 2.0);
    EXPECT_GT(j["reference"]["rmse"].get<double>(), 0.0);
}

TEST_F(RenderCommand, VtkRenderersRenderTheSameScene) {
    const fs::path ours = dir_ / "ours.png";
    ASSERT_TRUE(exitedWith(render({"-o", ours.string(), "--size", "48x40"}), 0));
    for (const char* renderer : {"vtk-fixed", "vtk-gpu"}) {
        const RunResult r =
            render({"-o", (dir_ / (std::string(renderer) + ".png")).string(), "--size", "48x40",
                    "--renderer", renderer, "--json", "--reference", ours.string()});
        ASSERT_TRUE(exitedWith(r, 0)) << r;
        json j;
        ASSERT_TRUE(parseJson(r.out, j)) << r;
        EXPECT_EQ(j["renderer"], renderer);
        EXPECT_TRUE(j["samples_per_second"].is_null()) << "VTK does not count its samples";
        EXPECT_LT(j["reference"]["rmse"].get<double>(), 10.0) << renderer;
    }
}

TEST_F(RenderCommand, OrbitTurnsAFullCircleFromTheAzimuth) {
    const fs::path orbit = dir_ / "orbit.png";
    RunResult r = render({"-o", orbit.string(), "--size", "48x40", "--orbit", "--frames", "4",
                          "--azimuth", "30", "--json"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_TRUE(j["orbit"].get<bool>());
    ASSERT_EQ(j["frame_ms"].size(), 4u);
    double sum = 0.0;
    for (const auto& ms : j["frame_ms"]) {
        sum += ms.get<double>();
    }
    EXPECT_NEAR(j["ms_per_frame"].get<double>(), sum / 4.0, 1e-9) << "the mean, not the median";
    // The PNG is the first frame, at --azimuth: the same picture as a still render there; the
    // half-turned view is another.
    const fs::path still = dir_ / "still.png";
    ASSERT_TRUE(
        exitedWith(render({"-o", still.string(), "--size", "48x40", "--azimuth", "30"}), 0));
    EXPECT_EQ(readPixels(orbit).rgba, readPixels(still).rgba);
    const fs::path half = dir_ / "half.png";
    ASSERT_TRUE(
        exitedWith(render({"-o", half.string(), "--size", "48x40", "--azimuth", "210"}), 0));
    EXPECT_NE(readPixels(orbit).rgba, readPixels(half).rgba);
}

TEST_F(RenderCommand, InteractiveFramesAreTheWindowsCoarserOnes) {
    const fs::path still = dir_ / "still.png";
    ASSERT_TRUE(exitedWith(render({"-o", still.string(), "--size", "96x80"}), 0));
    const RunResult r = render({"-o", (dir_ / "moving.png").string(), "--size", "96x80",
                                "--interactive", "--json", "--reference", still.string()});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_TRUE(j["interactive"].get<bool>());
    EXPECT_GT(j["still_ms"].get<double>(), 0.0);
    // A frame this small fits the budget at full quality; what matters is that it is the still
    // picture or close to it, never another.
    EXPECT_LT(j["reference"]["rmse"].get<double>(), 8.0);
    expectUsage(
        render({"-o", (dir_ / "x.png").string(), "--renderer", "reference", "--interactive"}),
        "--interactive");
}

TEST_F(RenderCommand, VtkFixedPointRunsOnTheThreadsAsked) {
    for (const char* threads : {"1", "2"}) {
        const RunResult r = render({"-o", (dir_ / "f.png").string(), "--size", "48x40",
                                    "--renderer", "vtk-fixed", "--threads", threads, "--json"});
        ASSERT_TRUE(exitedWith(r, 0)) << r;
        json j;
        ASSERT_TRUE(parseJson(r.out, j)) << r;
        EXPECT_EQ(j["threads"], std::stoi(threads));
    }
}

TEST_F(RenderCommand, ASurveyWhoseCopyDoesNotFitTheMemoryRendersFromItsLevels) {
    const TempDir dir;
    // 200 x 60 x 50 samples: a 16-bit copy of 1.1 MiB, level 1's with the coarser ones 0.16 MiB.
    seisview::test::synth(dir / "s.sgy",
                          {"--inlines", "50", "--crosslines", "60", "--samples", "200"});
    const fs::path wa = dir / "wa";
    ASSERT_TRUE(exitedWith(run({"convert", (dir / "s.sgy").string(), wa.string()}), 0));
    const auto level = [&](const std::vector<std::string>& extra) {
        std::vector<std::string> args = {"render", wa.string(), "-o",    (dir / "f.png").string(),
                                         "--size", "640x480",   "--json"};
        args.insert(args.end(), extra.begin(), extra.end());
        const RunResult r = run(args);
        EXPECT_TRUE(exitedWith(r, 0)) << r;
        json j;
        EXPECT_TRUE(parseJson(r.out, j)) << r;
        EXPECT_EQ(pngSize(dir / "f.png"), std::make_pair(640, 480));
        return j["level"];
    };
    EXPECT_EQ(level({}), 0);  // voxels of about a pixel: the volume itself
    EXPECT_FALSE(fs::exists(wa / "cache" / "level-1"));
    EXPECT_EQ(level({"--memory", "1"}), 1);
    EXPECT_TRUE(fs::is_regular_file(wa / "cache" / "level-1" / "samples-float32.bin"));
    EXPECT_TRUE(fs::is_regular_file(wa / "cache" / "level-1" / "quantized-16.bin"));
    expectUsage(run({"render", wa.string(), "-o", (dir / "f.png").string(), "--memory", "0"}),
                "--memory");
}

TEST_F(RenderCommand, BadCommandLinesExit2) {
    const std::string out = (dir_ / "x.png").string();
    expectUsage(run({"render", workArea()}), "--output");
    expectUsage(render({"-o", out, "--size", "64"}), "--size");
    expectUsage(render({"-o", out, "--size", "0x10"}), "--size");
    expectUsage(render({"-o", out, "--size", "99999x10"}), "--size");
    expectUsage(render({"-o", out, "--renderer", "raytracer"}), "--renderer");
    expectUsage(render({"-o", out, "--frames", "0"}), "--frames");
    expectUsage(render({"-o", out, "--elevation", "95"}), "--elevation");
    expectUsage(render({"-o", out, "--sample-distance", "-1"}), "--sample-distance");
    expectUsage(render({"-o", out, "--transfer", "no-such-preset"}), "no-such-preset");
    const RunResult outside = render({"-o", out, "--inline", "400"});
    expectUsage(outside, "500 to 530");
    expectUsage(render({"-o", out, "--time", "1e6"}), "--time");
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(RenderCommand, BrokenInputsExit1) {
    const std::string out = (dir_ / "x.png").string();
    expectFailure(run({"render", (dir_ / "missing").string(), "-o", out}), "missing");
    // A work area whose volume file is cut short.
    const fs::path broken = dir_ / "broken";
    fs::copy(workArea(), broken, fs::copy_options::recursive);
    fs::resize_file(broken / "volume.vti", fs::file_size(broken / "volume.vti") / 2);
    expectFailure(run({"render", broken.string(), "-o", out}), "volume.vti");
    // A manifest that is not JSON.
    const fs::path bad = dir_ / "bad";
    fs::copy(workArea(), bad, fs::copy_options::recursive);
    std::ofstream(bad / "workarea.json") << "{ not json";
    expectFailure(run({"render", bad.string(), "-o", out}), "workarea.json");
    // A transfer preset file that is malformed.
    const fs::path preset = dir_ / "preset.json";
    std::ofstream(preset) << R"({"opacity": [[0, 7]]})";
    expectFailure(render({"-o", out, "--transfer", preset.string()}), "preset.json");
    // A reference that is not a PNG, or of another size.
    const fs::path text = dir_ / "ref.png";
    std::ofstream(text) << "not a png";
    expectFailure(render({"-o", out, "--reference", text.string()}), "ref.png");
    const fs::path small = dir_ / "small.png";
    ASSERT_TRUE(exitedWith(render({"-o", small.string(), "--size", "20x10"}), 0));
    // A PNG cut short after its header.
    std::vector<std::uint8_t> bytes = seisview::test::readFile(small);
    bytes.resize(60);
    const fs::path cut = dir_ / "cut.png";
    seisview::test::writeFile(cut, bytes);
    expectFailure(render({"-o", out, "--size", "20x10", "--reference", cut.string()}), "cut.png");
    expectFailure(render({"-o", out, "--size", "30x10", "--reference", small.string()}),
                  "small.png");
    // An output folder that does not exist.
    const fs::path nowhere = dir_ / "no" / "such" / "x.png";
    expectFailure(render({"-o", nowhere.string(), "--size", "20x10"}), nowhere.string());
    EXPECT_FALSE(fs::exists(out));
}

// A random line through line numbers: drawn (the picture changes with nothing else visible), its
// nodes listed in the JSON beside the axis slices, which keep their keys.
TEST_F(RenderCommand, DrawsARandomLineAndListsItsNodes) {
    const fs::path plain = dir_ / "plain.png";
    ASSERT_TRUE(exitedWith(
        render({"-o", plain.string(), "--size", "64x48", "--transfer", "transparent"}), 0));
    const fs::path line = dir_ / "line.png";
    RunResult r =
        render({"-o", line.string(), "--size", "64x48", "--transfer", "transparent", "--json",
                "--random-line", "502,2001:516,2010.5:528,2003", "--reference", plain.string()});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_EQ(pngSize(line), (std::pair<int, int>{64, 48}));
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_EQ(j["random_lines"], json::parse("[[[502, 2001], [516, 2010.5], [528, 2003]]]"));
    EXPECT_TRUE(j["slices"].is_object());
    EXPECT_TRUE(j["slices"].empty());
    EXPECT_GT(j["reference"]["rmse"].get<double>(), 1.0) << "the random line drew nothing";

    // With an axis slice and a second line (a vertical section between two map points).
    r = render({"-o", line.string(), "--size", "64x48", "--json", "--inline", "510",
                "--random-line", "502,2001:516,2010.5:528,2003", "--random-line",
                "500,2011:530,2000"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_EQ(j["slices"], json::parse(R"({"inline": 510.0})"));
    ASSERT_EQ(j["random_lines"].size(), 2u);
    EXPECT_EQ(j["random_lines"][1], json::parse("[[500, 2011], [530, 2000]]"));
    // Without one, the key is there and empty.
    r = render({"-o", line.string(), "--size", "16x12", "--json"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_EQ(j["random_lines"], json::array());
}

// The reference renderer's rays stop at the random line as at any slice.
TEST_F(RenderCommand, TheReferenceRendererAgreesWithARandomLine) {
    const auto withLine = [&](std::vector<std::string> args) {
        args.insert(args.end(),
                    {"--size", "48x40", "--random-line", "502,2001:516,2010.5:528,2003"});
        return render(args);
    };
    const fs::path ours = dir_ / "ours.png";
    ASSERT_TRUE(exitedWith(withLine({"-o", ours.string()}), 0));
    const RunResult r = withLine({"-o", (dir_ / "truth.png").string(), "--renderer", "reference",
                                  "--json", "--reference", ours.string()});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_LT(j["reference"]["rmse"].get<double>(), 2.0);
}

TEST_F(RenderCommand, RandomLineNodesOutsideTheSurveyExit2) {
    const std::string out = (dir_ / "x.png").string();
    expectUsage(render({"-o", out, "--random-line", "500,2000:540,2003"}),
                "--random-line: node 2 (540,2003) is outside the survey: inlines 500 to 530, "
                "crosslines 2000 to 2011");
    expectUsage(render({"-o", out, "--random-line", "510,2005:510,1999.5"}),
                "node 2 (510,1999.5) is outside the survey");
    expectUsage(render({"-o", out, "--random-line", "500;2000"}), "INLINE,CROSSLINE");
    expectUsage(render({"-o", out, "--random-line", "500,x"}), "--random-line");
    EXPECT_FALSE(fs::exists(out));
}

// Nine boreholes 400 m apart, a sample every 25 m down each: sand above about -120 m, shale
// above about -260 m, basement below, the contacts dipping to the east. Kriged by `seis krige`
// onto 11 x 11 x 9 nodes (every 100 m in x and y, 50 m in z), samples only within 200 m: the
// corners between the holes have no estimate (NaN).
class RenderKriged : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        folder_ = std::make_unique<TempDir>();
        const fs::path csv = *folder_ / "wells.csv";
        {
            std::ofstream out(csv);
            out << "x,y,z,formation,well\n";
            int well = 0;
            for (const double x : {100.0, 500.0, 900.0}) {
                for (const double y : {100.0, 500.0, 900.0}) {
                    ++well;
                    for (double z = -390.0; z <= -10.0; z += 25.0) {
                        const double dip = 0.05 * x;
                        const char* formation =
                            z > -120.0 - dip ? "sand" : (z > -260.0 - dip ? "shale" : "basement");
                        out << x << "," << y << "," << z << "," << formation << ",W" << well
                            << "\n";
                    }
                }
            }
        }
        const RunResult r =
            run({"krige", csv.string(), (*folder_ / "kriged").string(), "--model",
                 "0.01 Nug(0) + 1 Sph(800)", "--anisotropy", "0,0,0,1,0.2", "--grid", "11,11,9",
                 "--bounds", "0,1000,0,1000,-400,0", "--radius", "200"});
        ASSERT_TRUE(exitedWith(r, 0)) << r;
    }
    static void TearDownTestSuite() { folder_.reset(); }
    static std::string workArea() { return (*folder_ / "kriged").string(); }

    RunResult render(std::vector<std::string> extra) {
        std::vector<std::string> args = {"render", workArea()};
        args.insert(args.end(), extra.begin(), extra.end());
        return run(args);
    }

    TempDir dir_;
    static std::unique_ptr<TempDir> folder_;
};
std::unique_ptr<TempDir> RenderKriged::folder_;

TEST_F(RenderKriged, RendersWithTheDefaults) {
    const fs::path out = dir_ / "kriged.png";
    const RunResult r = render({"-o", out.string(), "--size", "64x48", "--json"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    EXPECT_EQ(pngSize(out), (std::pair<int, int>{64, 48}));
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_EQ(j["array"], "estimate");
    EXPECT_DOUBLE_EQ(j["vertical_scale"].get<double>(), 1000.0 / 400.0) << "z as long as x";
    EXPECT_TRUE(j["slices"].empty());
    // Something is drawn: it differs from the same view with nothing visible.
    const fs::path nothing = dir_ / "nothing.png";
    ASSERT_TRUE(exitedWith(
        render({"-o", nothing.string(), "--size", "64x48", "--transfer", "transparent"}), 0));
    const RunResult compared = render({"-o", (dir_ / "again.png").string(), "--size", "64x48",
                                       "--json", "--reference", nothing.string()});
    ASSERT_TRUE(exitedWith(compared, 0)) << compared;
    ASSERT_TRUE(parseJson(compared.out, j)) << compared;
    EXPECT_GT(j["reference"]["rmse"].get<double>(), 5.0);
}

TEST_F(RenderKriged, SlicesAtGridCoordinatesAndOtherArrays) {
    const fs::path out = dir_ / "slices.png";
    RunResult r = render({"-o", out.string(), "--size", "64x48", "--json", "--x", "500", "--y",
                          "310", "--z", "-200"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_DOUBLE_EQ(j["slices"]["x"].get<double>(), 500.0);
    EXPECT_DOUBLE_EQ(j["slices"]["y"].get<double>(), 300.0) << "the nearest node";
    EXPECT_DOUBLE_EQ(j["slices"]["z"].get<double>(), -200.0);
    // Several per axis, negative values too.
    r = render({"-o", out.string(), "--size", "64x48", "--json", "--z", "-300,-100", "--z", "-50",
                "--x", "200", "--x", "800"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_EQ(j["slice_positions"],
              json::parse(R"({"x": [200.0, 800.0], "z": [-300.0, -100.0, -50.0]})"));
    for (const char* array : {"variance", "rounded_code"}) {
        r = render({"-o", out.string(), "--size", "64x48", "--json", "--array", array, "--z",
                    "-200", "--transfer", "opaque"});
        ASSERT_TRUE(exitedWith(r, 0)) << r;
        ASSERT_TRUE(parseJson(r.out, j)) << r;
        EXPECT_EQ(j["array"], array);
    }
}

// The nodes without an estimate are see-through in every renderer: a haze over the whole range
// shows every gap between the holes. VTK's mappers, had they classified NaN as they do by
// default, would fill the gaps (RMSE 24 and 32 against ours); with the stand-in they keep only a
// thin edge of each cell next to a node without a value, which ours and the reference leave out.
TEST_F(RenderKriged, EveryRendererAgreesWhereNodesHaveNoEstimate) {
    const fs::path ours = dir_ / "ours.png";
    ASSERT_TRUE(exitedWith(render({"-o", ours.string(), "--size", "48x40", "--transfer",
                                   "seismic-soft", "--x", "500"}),
                           0));
    for (const char* renderer : {"reference", "vtk-fixed", "vtk-gpu"}) {
        const RunResult r =
            render({"-o", (dir_ / (std::string(renderer) + ".png")).string(), "--size", "48x40",
                    "--transfer", "seismic-soft", "--x", "500", "--renderer", renderer, "--json",
                    "--reference", ours.string()});
        ASSERT_TRUE(exitedWith(r, 0)) << r;
        json j;
        ASSERT_TRUE(parseJson(r.out, j)) << r;
        const double allowed = std::string(renderer) == "reference" ? 2.0 : 6.0;
        EXPECT_LT(j["reference"]["rmse"].get<double>(), allowed) << renderer;
    }
}

TEST_F(RenderKriged, SeismicOptionsAndPositionsOutsideTheGridExit2) {
    const std::string out = (dir_ / "x.png").string();
    const auto expectUsage = [](const RunResult& r, const std::string& part) {
        EXPECT_TRUE(exitedWith(r, 2)) << r;
        EXPECT_TRUE(containsInsensitive(r.err, part)) << r;
    };
    expectUsage(render({"-o", out, "--inline", "3"}), "--x, --y and --z");
    expectUsage(render({"-o", out, "--time", "100"}), "kriged");
    expectUsage(render({"-o", out, "--z", "100"}), "outside the grid (-400 to 0)");
    expectUsage(render({"-o", out, "--x", "-500"}), "--x");
    expectUsage(render({"-o", out, "--array", "porosity"}), "estimate, variance, rounded_code");
    EXPECT_FALSE(fs::exists(out));
}

// A random line through the grid's x and y: drawn, listed, and refused outside the grid.
TEST_F(RenderKriged, DrawsARandomLineInGridCoordinates) {
    const fs::path plain = dir_ / "plain.png";
    ASSERT_TRUE(exitedWith(
        render({"-o", plain.string(), "--size", "64x48", "--transfer", "transparent"}), 0));
    const fs::path line = dir_ / "line.png";
    const RunResult r =
        render({"-o", line.string(), "--size", "64x48", "--transfer", "transparent", "--json",
                "--random-line", "100,500:500,900:900,450", "--reference", plain.string()});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_EQ(j["random_lines"], json::parse("[[[100, 500], [500, 900], [900, 450]]]"));
    EXPECT_TRUE(j["slices"].empty());
    EXPECT_GT(j["reference"]["rmse"].get<double>(), 1.0) << "the random line drew nothing";

    const std::string out = (dir_ / "x.png").string();
    const RunResult outside = render({"-o", out, "--random-line", "100,500:1200,500"});
    EXPECT_TRUE(exitedWith(outside, 2)) << outside;
    EXPECT_TRUE(containsInsensitive(
        outside.err,
        "--random-line: node 2 (1200,500) is outside the grid: x 0 to 1000, y 0 to 1000"))
        << outside;
    const RunResult bad = render({"-o", out, "--random-line", "100;500"});
    EXPECT_TRUE(exitedWith(bad, 2)) << bad;
    EXPECT_TRUE(containsInsensitive(bad.err, "X,Y")) << bad;
    EXPECT_FALSE(fs::exists(out));
}

// A store's wells drawn as tubes in the kriged work area: the picture changes where they stand.
TEST_F(RenderKriged, DrawsTheWellsOfAStore) {
    const fs::path tops = dir_ / "tops.csv";
    std::ofstream(tops) << "name,x,y,altitude,top,base,formation\n"
                        << "W1,300,300,0,0,130,sand\nW1,300,300,0,130,280,shale\n"
                        << "W1,300,300,0,280,400,basement\nW2,700,700,0,0,150,sand\n"
                        << "W2,700,700,0,150,400,shale\n";
    const std::string store = (dir_ / "wells.sqlite").string();
    ASSERT_TRUE(exitedWith(run({"wells", "import", tops.string(), store}), 0));
    const fs::path plain = dir_ / "plain.png";
    ASSERT_TRUE(exitedWith(render({"-o", plain.string(), "--size", "160x120"}), 0));
    const fs::path withWells = dir_ / "wells.png";
    const RunResult r = render({"-o", withWells.string(), "--size", "160x120", "--wells", store,
                                "--json", "--reference", plain.string()});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_EQ(j["wells"], 2);
    EXPECT_GT(j["reference"]["rmse"].get<double>(), 0.5) << "the tubes and names changed nothing";
    const RunResult one = render({"-o", (dir_ / "one.png").string(), "--size", "160x120", "--wells",
                                  store, "--well", "W2", "--json"});
    ASSERT_TRUE(exitedWith(one, 0)) << one;
    ASSERT_TRUE(parseJson(one.out, j)) << one;
    EXPECT_EQ(j["wells"], 1);
    const RunResult unknown =
        render({"-o", (dir_ / "no.png").string(), "--wells", store, "--well", "W9"});
    EXPECT_TRUE(exitedWith(unknown, 1)) << unknown;
    EXPECT_TRUE(containsInsensitive(unknown.err, "no well 'W9'")) << unknown;
    EXPECT_FALSE(fs::exists(dir_ / "no.png"));
}

// --no-volume: the slices alone, the background wherever only the volume was.
TEST_F(RenderCommand, NoVolumeDrawsTheSlicesOnly) {
    const fs::path withVolume = dir_ / "with.png";
    const fs::path slicesOnly = dir_ / "slices.png";
    const fs::path nothing = dir_ / "nothing.png";
    ASSERT_TRUE(exitedWith(render({"-o", withVolume.string(), "--size", "64x48", "--inline", "510",
                                   "--transfer", "opaque"}),
                           0));
    RunResult r = render({"-o", slicesOnly.string(), "--size", "64x48", "--inline", "510",
                          "--transfer", "opaque", "--no-volume", "--json"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_EQ(j["volume"], false);
    EXPECT_TRUE(j["samples_per_second"].is_null()) << "no volume, no samples";
    ASSERT_TRUE(exitedWith(render({"-o", nothing.string(), "--size", "64x48", "--no-volume"}), 0));
    const Pixels a = readPixels(withVolume);
    const Pixels b = readPixels(slicesOnly);
    ASSERT_EQ(b.width, 64);
    EXPECT_EQ(readPixels(nothing).drawnCount(), 0u) << "nothing asked for, something drawn";
    std::size_t volumeOnly = 0;
    for (int y = 0; y < b.height; ++y) {
        for (int x = 0; x < b.width; ++x) {
            if (b.drawn(x, y)) {
                EXPECT_TRUE(a.drawn(x, y)) << "the slice at " << x << "," << y;
            } else {
                volumeOnly += a.drawn(x, y) ? 1 : 0;
            }
        }
    }
    EXPECT_GT(b.drawnCount(), 100u) << "the inline is drawn";
    EXPECT_GT(volumeOnly, 300u) << "the opaque volume's box around the slice";
    // The reference renderer draws VTK's slices only, the same picture.
    r = render({"-o", (dir_ / "ref.png").string(), "--size", "64x48", "--inline", "510",
                "--transfer", "opaque", "--no-volume", "--renderer", "reference", "--json",
                "--reference", slicesOnly.string()});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_EQ(j["reference"]["max_difference"], 0.0);
}

// Several slices per axis, repeated or in comma lists: each drawn, each listed.
TEST_F(RenderCommand, SeveralSlicesPerAxis) {
    const auto slices = [&](const fs::path& out, std::vector<std::string> args) {
        args.insert(args.end(), {"-o", out.string(), "--size", "80x60", "--no-volume", "--json"});
        const RunResult r = render(args);
        json j;
        EXPECT_TRUE(exitedWith(r, 0)) << r;
        EXPECT_TRUE(parseJson(r.out, j)) << r;
        return j;
    };
    const fs::path first = dir_ / "first.png";
    const fs::path second = dir_ / "second.png";
    const fs::path both = dir_ / "both.png";
    const fs::path listed = dir_ / "listed.png";
    slices(first, {"--inline", "502"});
    slices(second, {"--inline", "526"});
    json j = slices(both, {"--inline", "502", "--inline", "526", "--time", "40,100"});
    EXPECT_EQ(j["slices"], json::parse(R"({"inline": 502.0, "time": 40.0})"))
        << "the first of each axis, as before";
    EXPECT_EQ(j["slice_positions"],
              json::parse(R"({"inline": [502.0, 526.0], "time": [40.0, 100.0]})"));
    j = slices(listed, {"--inline", "502,526"});
    EXPECT_EQ(j["slice_positions"], json::parse(R"({"inline": [502.0, 526.0]})"));
    EXPECT_EQ(j["slices"], json::parse(R"({"inline": 502.0})"));
    // Two sections: whatever either draws alone, the pair draws (the nearer may hide part of the
    // further one), and nothing else.
    const Pixels a = readPixels(first);
    const Pixels b = readPixels(second);
    const Pixels ab = readPixels(listed);
    ASSERT_EQ(ab.width, 80);
    std::size_t mismatched = 0;
    for (int y = 0; y < ab.height; ++y) {
        for (int x = 0; x < ab.width; ++x) {
            mismatched += ab.drawn(x, y) != (a.drawn(x, y) || b.drawn(x, y)) ? 1 : 0;
        }
    }
    EXPECT_LE(mismatched, 4u);
    EXPECT_GT(ab.drawnCount(), a.drawnCount() + 100);
    EXPECT_GT(ab.drawnCount(), b.drawnCount() + 100);
    // The time slices as well.
    EXPECT_GT(readPixels(both).drawnCount(), ab.drawnCount());
    // A value outside the survey in a list is refused by name.
    expectUsage(render({"-o", (dir_ / "x.png").string(), "--inline", "502,400"}),
                "--inline 400 is outside the survey (500 to 530)");
}

// --transfer colours the slices as the window does: the preset's map over its clip.
TEST_F(RenderCommand, TheTransferPresetColoursTheSlices) {
    const auto slice = [&](const fs::path& out, const std::string& transfer) {
        const RunResult r = render({"-o", out.string(), "--size", "64x48", "--no-volume",
                                    "--crossline", "2005", "--transfer", transfer});
        EXPECT_TRUE(exitedWith(r, 0)) << r;
        return readPixels(out);
    };
    const Pixels grey = slice(dir_ / "grey.png", "grey-strong");
    const Pixels seismic = slice(dir_ / "seismic.png", "seismic-strong");
    std::size_t drawn = 0;
    std::size_t coloured = 0;
    for (int y = 0; y < grey.height; ++y) {
        for (int x = 0; x < grey.width; ++x) {
            if (!grey.drawn(x, y)) {
                continue;
            }
            ++drawn;
            const std::uint8_t* p = grey.at(x, y);
            EXPECT_LE(std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}), 2)
                << "a grey preset, a coloured slice at " << x << "," << y;
            const std::uint8_t* q = seismic.at(x, y);
            coloured += std::abs(q[0] - q[2]) > 30 ? 1 : 0;
        }
    }
    EXPECT_GT(drawn, 100u);
    EXPECT_GT(coloured, drawn / 4) << "the seismic preset's slice is red and blue";
    // Its clip, too: a preset file that clips at another percentile colours the slice otherwise.
    const fs::path clipped = dir_ / "clipped.json";
    std::ofstream(clipped) << R"({"name": "clipped", "color_map": "grey", "clip_percentile": 75,
                                 "opacity": [[-1, 0], [1, 1]]})";
    const fs::path out = dir_ / "clipped.png";
    ASSERT_TRUE(slice(out, clipped.string()).width == 64);
    const RunResult r = render({"-o", (dir_ / "again.png").string(), "--size", "64x48",
                                "--no-volume", "--crossline", "2005", "--transfer", "grey-strong",
                                "--json", "--reference", out.string()});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_GT(j["reference"]["rmse"].get<double>(), 5.0) << "the clip changed nothing";
}

// The annotations: off by default (the image as before), each drawn when asked.
TEST_F(RenderCommand, DrawsTheAnnotationsWhenAsked) {
    const fs::path plain = dir_ / "plain.png";
    RunResult r = render({"-o", plain.string(), "--size", "200x150", "--inline", "510", "--json"});
    ASSERT_TRUE(exitedWith(r, 0)) << r;
    json j;
    ASSERT_TRUE(parseJson(r.out, j)) << r;
    EXPECT_EQ(j["axes"], false);
    EXPECT_EQ(j["north_arrow"], false);
    EXPECT_EQ(j["color_bar"], false);
    const std::pair<std::string, std::string> flags[] = {
        {"--axes", "axes"}, {"--north-arrow", "north_arrow"}, {"--color-bar", "color_bar"}};
    for (const auto& [flag, key] : flags) {
        r = render({"-o", (dir_ / "annotated.png").string(), "--size", "200x150", "--inline", "510",
                    flag, "--json", "--reference", plain.string()});
        ASSERT_TRUE(exitedWith(r, 0)) << r;
        ASSERT_TRUE(parseJson(r.out, j)) << r;
        if (key == "north_arrow" && j[key] == false) {
            // A survey placed by line numbers has no north: said, and nothing drawn.
            EXPECT_TRUE(containsInsensitive(r.err, "no north arrow")) << r;
            EXPECT_EQ(j["reference"]["max_difference"], 0.0);
            continue;
        }
        EXPECT_EQ(j[key], true) << flag;
        EXPECT_GT(j["reference"]["max_difference"].get<double>(), 100.0) << flag << " drew nothing";
    }
}

TEST_F(RenderCommand, KrigedOptionsAreRefusedForASurvey) {
    const std::string out = (dir_ / "x.png").string();
    expectUsage(render({"-o", out, "--wells", (dir_ / "none.sqlite").string()}), "kriged");
    expectUsage(render({"-o", out, "--z", "100"}), "--inline, --crossline and --time");
    expectUsage(render({"-o", out, "--array", "variance"}), "kriged");
}

}  // namespace
