// Damaged work areas as users make them (a copy cut short, a file deleted or edited by hand, a
// header overwritten): `seis info` names each problem and exits 3, `seis list` marks the work
// area, `seis export` and `seis render` refuse it naming the problem, and nothing is written.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "SeisProcess.h"
#include "TestSupport.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using seisview::test::containsInsensitive;
using seisview::test::exitedWith;
using seisview::test::parseJson;
using seisview::test::readFile;
using seisview::test::run;
using seisview::test::RunResult;
using seisview::test::synth;
using seisview::test::TempDir;
using seisview::test::writeFile;

constexpr int kDamagedStatus = 3;

std::vector<std::uint8_t> bytesOf(const std::string& text) {
    return {text.begin(), text.end()};
}

json readJson(const fs::path& file) {
    const auto bytes = readFile(file);
    return json::parse(bytes.begin(), bytes.end());
}

void writeJson(const fs::path& file, const json& j) {
    writeFile(file, bytesOf(j.dump(2)));
}

// Every file under `folder` by relative path, with its bytes: what must not change.
std::map<std::string, std::vector<std::uint8_t>> treeOf(const fs::path& folder) {
    std::map<std::string, std::vector<std::uint8_t>> tree;
    for (const auto& entry : fs::recursive_directory_iterator(folder)) {
        const std::string name = fs::relative(entry.path(), folder).string();
        tree[name] = entry.is_regular_file() ? readFile(entry.path()) : std::vector<std::uint8_t>{};
    }
    return tree;
}

// A message a terminal shows as it is: no control bytes but newlines, valid UTF-8 only.
bool printable(const std::string& text) {
    for (std::size_t i = 0; i < text.size(); ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if ((c < 0x20 && c != '\n') || c == 0x7F || c >= 0x80) {
            return false;  // the tests' damage quotes no non-ASCII text
        }
    }
    return true;
}

struct Damage {
    std::string name;
    std::function<void(const fs::path& workArea)> apply;
    std::vector<std::string> says;  // what `seis info` and the refusals must mention
    bool manifestUnreadable = false;
};

std::vector<Damage> damages(const fs::path& dir) {
    const auto editManifest = [](const std::function<void(json&)>& edit) {
        return [edit](const fs::path& wa) {
            json j = readJson(wa / "workarea.json");
            edit(j);
            writeJson(wa / "workarea.json", j);
        };
    };
    return {
        {"volume cut short",
         [](const fs::path& wa) { fs::resize_file(wa / "volume.vti", 1000); },
         {"volume.vti", "1000 bytes", "cut short"}},
        {"volume emptied",
         [](const fs::path& wa) { fs::resize_file(wa / "volume.vti", 0); },
         {"volume.vti", "is 0 bytes"}},
        {"volume missing",
         [](const fs::path& wa) { fs::remove(wa / "volume.vti"); },
         {"volume.vti", "missing"}},
        {"volume a folder",
         [](const fs::path& wa) {
             fs::remove(wa / "volume.vti");
             fs::create_directory(wa / "volume.vti");
         },
         {"volume.vti", "is a folder"}},
        {"shape lies",
         editManifest([](json& j) {
             j["inline"]["count"] = 7;
             j["inline"]["last"] = 1006;
             j["volume"]["shape"][2] = 7;
         }),
         {"volume.vti", "bytes, not the"}},
        {"shape disagrees with the axes",
         editManifest([](json& j) { j["volume"]["shape"][0] = 11; }),
         {"workarea.json", "shape"},
         true},
        {"offset lies",
         editManifest([](json& j) { j["volume"]["offset"] = 960; }),
         {"volume.vti", "at byte 960"}},
        {"type lies",
         editManifest([](json& j) { j["volume"]["dtype"] = "float64\x1b[2J"; }),
         {"workarea.json", "float64\\x1b[2J"}},
        {"mask missing",
         [](const fs::path& wa) { fs::remove(wa / "trace-mask.u8"); },
         {"trace-mask.u8", "missing"}},
        {"mask not zeros and ones",
         [](const fs::path& wa) {
             auto mask = readFile(wa / "trace-mask.u8");
             mask[3] = 7;
             writeFile(wa / "trace-mask.u8", mask);
         },
         {"trace-mask.u8", "other than 0 and 1"}},
        {"path out of the folder",
         [dir](const fs::path& wa) {
             fs::copy_file(wa / "volume.vti", dir / "elsewhere.vti",
                           fs::copy_options::overwrite_existing);
             fs::remove(wa / "volume.vti");
             json j = readJson(wa / "workarea.json");
             j["volume"]["path"] = "../elsewhere.vti";
             writeJson(wa / "workarea.json", j);
         },
         {"../elsewhere.vti", "outside the work area"}},
        {"link out of the folder",
         [dir](const fs::path& wa) {
             fs::copy_file(wa / "volume.vti", dir / "linked.vti",
                           fs::copy_options::overwrite_existing);
             fs::remove(wa / "volume.vti");
             fs::create_symlink(dir / "linked.vti", wa / "volume.vti");
         },
         {"volume.vti", "link that leads outside"}},
        {"header overwritten",
         [](const fs::path& wa) {
             auto bytes = readFile(wa / "volume.vti");
             for (std::size_t i = 0; i < 300; ++i) {
                 bytes[i] = static_cast<std::uint8_t>((i * 37 + 1) % 256);
             }
             writeFile(wa / "volume.vti", bytes);
         },
         {"volume.vti", "not a VTK ImageData header", "\\x"}},
        {"header extent edited",
         [](const fs::path& wa) {
             auto bytes = readFile(wa / "volume.vti");
             std::string text(bytes.begin(), bytes.end());
             const auto at = text.find("WholeExtent=\"0 9 ");
             ASSERT_NE(at, std::string::npos);
             bytes[at + 15] = '8';
             writeFile(wa / "volume.vti", bytes);
         },
         {"volume.vti", "extent \"0 8 "}},
        {"byte count edited",
         [](const fs::path& wa) {
             auto bytes = readFile(wa / "volume.vti");
             const auto offset =
                 readJson(wa / "workarea.json")["volume"]["offset"].get<std::size_t>();
             bytes[offset - 8] ^= 0x10;
             writeFile(wa / "volume.vti", bytes);
         },
         {"volume.vti", "appended data says"}},
        {"manifest of binary bytes",
         [](const fs::path& wa) {
             writeFile(wa / "workarea.json",
                       std::vector<std::uint8_t>{0x7B, 0x01, 0xFF, 0x1B, '[', '2', 'J', 0x00});
         },
         {"workarea.json", "malformed manifest"},
         true},
        {"manifest string of control bytes",
         editManifest([](json& j) { j["kind"] = std::string("\x1b[2J\x07"); }),
         {"workarea.json", "\\x1b[2J\\x07"},
         true},
    };
}

class DamagedWorkArea : public ::testing::Test {
  protected:
    void SetUp() override {
        synth(dir_ / "s.sgy", {"--inlines", "6", "--crosslines", "5", "--samples", "10"});
        const RunResult r =
            run({"convert", (dir_ / "s.sgy").string(), (dir_ / "healthy").string()});
        ASSERT_TRUE(exitedWith(r, 0)) << r;
    }

    fs::path damagedCopy(const Damage& damage) {
        const fs::path wa = dir_ / "areas" / "wa";
        fs::remove_all(wa.parent_path());
        fs::create_directories(wa.parent_path());
        fs::copy(dir_ / "healthy", wa, fs::copy_options::recursive);
        damage.apply(wa);
        return wa;
    }

    void expectSays(const std::string& text, const Damage& damage) {
        for (const std::string& word : damage.says) {
            EXPECT_TRUE(containsInsensitive(text, word))
                << "does not say '" << word << "': " << text;
        }
        EXPECT_TRUE(printable(text)) << "quotes raw bytes: " << text;
    }

    TempDir dir_;
};

TEST_F(DamagedWorkArea, InfoNamesEachProblemAndExitsNonZero) {
    const RunResult healthy = run({"info", (dir_ / "healthy").string()});
    EXPECT_TRUE(exitedWith(healthy, 0)) << healthy;
    EXPECT_EQ(healthy.out.find("damaged"), std::string::npos) << healthy;
    for (const Damage& damage : damages(dir_.path())) {
        SCOPED_TRACE(damage.name);
        const fs::path wa = damagedCopy(damage);
        const auto before = treeOf(wa);
        const RunResult text = run({"info", wa.string()});
        EXPECT_TRUE(text.exited) << text;
        if (damage.manifestUnreadable) {
            EXPECT_TRUE(exitedWith(text, 1)) << text;
            expectSays(text.err, damage);
        } else {
            EXPECT_TRUE(exitedWith(text, kDamagedStatus)) << text;
            EXPECT_NE(text.out.find("  damaged       "), std::string::npos) << text;
            expectSays(text.out, damage);
            const RunResult asJson = run({"info", wa.string(), "--json"});
            EXPECT_TRUE(exitedWith(asJson, kDamagedStatus)) << asJson;
            json report;
            ASSERT_TRUE(parseJson(asJson.out, report)) << asJson;
            EXPECT_EQ(report["healthy"], false);
            ASSERT_FALSE(report["problems"].empty());
            EXPECT_TRUE(report["problems"][0]["file"].is_string());
        }
        EXPECT_EQ(treeOf(wa), before) << "info changed the work area";
    }
}

TEST_F(DamagedWorkArea, ListMarksItAndListsTheOthers) {
    fs::create_directories(dir_ / "areas-list");
    fs::copy(dir_ / "healthy", dir_ / "areas-list" / "good", fs::copy_options::recursive);
    for (const Damage& damage : damages(dir_.path())) {
        SCOPED_TRACE(damage.name);
        const fs::path wa = dir_ / "areas-list" / "wa";
        fs::remove_all(wa);
        fs::copy(dir_ / "healthy", wa, fs::copy_options::recursive);
        damage.apply(wa);
        const RunResult text = run({"list", (dir_ / "areas-list").string()});
        ASSERT_TRUE(exitedWith(text, 0)) << text;
        std::string goodLine;
        std::string damagedLine;
        for (std::size_t at = 0; at < text.out.size();) {
            const std::size_t end = text.out.find('\n', at);
            const std::string line = text.out.substr(at, end - at);
            (line.find("/good ") != std::string::npos ? goodLine : damagedLine) += line;
            at = end == std::string::npos ? text.out.size() : end + 1;
        }
        EXPECT_EQ(goodLine.find("damaged"), std::string::npos) << text;
        EXPECT_NE(damagedLine.find("damaged"), std::string::npos) << text;
        expectSays(damagedLine, damage);
        const RunResult asJson = run({"list", (dir_ / "areas-list").string(), "--json"});
        json report;
        ASSERT_TRUE(parseJson(asJson.out, report)) << asJson;
        ASSERT_EQ(report["work_areas"].size(), 2u) << asJson;
        EXPECT_EQ(report["work_areas"][0]["damaged"], false);
        EXPECT_EQ(report["work_areas"][1]["damaged"], true);
        EXPECT_FALSE(report["work_areas"][1]["problems"].empty());
    }
}

TEST_F(DamagedWorkArea, ExportAndRenderRefuseItWritingNothing) {
#ifdef SEIS_HAS_RENDER
    const bool canRender = true;
#else
    const bool canRender = false;  // a build without VTK has no `seis render`
#endif
    for (const Damage& damage : damages(dir_.path())) {
        SCOPED_TRACE(damage.name);
        const fs::path wa = damagedCopy(damage);
        const auto before = treeOf(wa);
        std::vector<std::pair<std::vector<std::string>, fs::path>> commands = {
            {{"export", wa.string(), "-o", (dir_ / "out.sgy").string()}, dir_ / "out.sgy"},
            {{"export", wa.string(), "-o", (dir_ / "out.vti").string()}, dir_ / "out.vti"},
        };
        if (canRender) {
            commands.push_back(
                {{"render", wa.string(), "-o", (dir_ / "out.png").string(), "--size", "64x48"},
                 dir_ / "out.png"});
        }
        for (const auto& [args, output] : commands) {
            SCOPED_TRACE(args[0] + " " + output.filename().string());
            const RunResult r = run(args);
            EXPECT_TRUE(exitedWith(r, 1)) << r;
            EXPECT_EQ(r.out, "") << r;
            if (!damage.manifestUnreadable) {
                EXPECT_NE(r.err.find(wa.string() + ": damaged: "), std::string::npos) << r;
            }
            expectSays(r.err, damage);
            EXPECT_FALSE(fs::exists(output)) << "wrote " << output;
        }
        EXPECT_EQ(treeOf(wa), before) << "a refusal changed the work area";
    }
}

}  // namespace
