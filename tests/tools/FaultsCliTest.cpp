// The real `seis` under faults: the file size limit and a full file system during convert, krige
// and export; two conversions into one target; listing while converting; kill -9 at any moment.
// Each leaves the old state or the new one, never a half one, and the source untouched.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "SeisProcess.h"
#include "TestSupport.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/WorkArea.h"

namespace seisview::test {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool has(const std::string& text, const std::string& part) {
    return containsInsensitive(text, part);
}

// `seis args...` with the file size limit (ulimit -f) at `bytes`. The shell leaves SIGXFSZ at its
// default action, which kills: seis must ignore it itself.
RunResult runLimited(std::uint64_t bytes, const std::vector<std::string>& args) {
    RunOptions options;
    options.executable = "/bin/sh";
    std::vector<std::string> words = {
        "-c", "ulimit -f " + std::to_string(bytes / 512) + " && exec \"$0\" \"$@\"",
        seisExecutable()};
    words.insert(words.end(), args.begin(), args.end());
    return run(words, options);
}

std::vector<std::string> hiddenIn(const fs::path& folder) {
    std::vector<std::string> hidden;
    for (const std::string& name : namesIn(folder)) {
        if (name[0] == '.') {
            hidden.push_back(name);
        }
    }
    return hidden;
}

// A survey of `inlines` x 100 x 500 IBM samples, made once per size and seed for the whole run.
fs::path survey(std::int64_t inlines, int seed = 1) {
    static TempDir store;
    const fs::path path =
        store / ("s" + std::to_string(inlines) + "-" + std::to_string(seed) + ".sgy");
    if (!fs::exists(path)) {
        synth(path, {"--inlines", std::to_string(inlines), "--crosslines", "100", "--samples",
                     "500", "--seed", std::to_string(seed)});
    }
    return path;
}

// The bytes of `file` from the first `marker` on (from byte 3200 without one), hashed: what two
// runs of one command write alike (a .vti header's placement may differ in its last digits, a
// SEG-Y text header names the time).
std::string hashFrom(const fs::path& file, const std::string& marker) {
    const auto bytes = readFile(file);
    const std::string text(bytes.begin(), bytes.end());
    const std::size_t at = marker.empty() ? 3200 : text.find(marker);
    EXPECT_NE(at, std::string::npos) << file;
    const std::size_t from = std::min(at, text.size());
    // std::hash, not SHA-256: tens of MB are hashed many times over, and no adversary is near.
    return std::to_string(bytes.size()) + ":" +
           std::to_string(std::hash<std::string_view>{}(std::string_view(text).substr(from)));
}

// A work area's samples (a .vti's appended data), to compare with another's.
std::string volumeHash(const fs::path& area) {
    return hashFrom(area / "volume.vti", "<AppendedData");
}

// Every work area `seis list` shows opens, and whole.
void expectListedAreasWhole(const fs::path& folder) {
    const RunResult listed = run({"list", folder.string()});
    ASSERT_TRUE(exitedWith(listed, 0)) << listed;
    for (const auto& entry : workarea::listWorkAreas(folder.string())) {
        EXPECT_NE(listed.out.find(fs::path(entry.path).filename().string()), std::string::npos);
        EXPECT_NO_THROW(volume::openWorkArea(entry.path)) << entry.path;
    }
    EXPECT_EQ(listed.out.find(".seisview"), std::string::npos) << listed.out;
}

// ---------------------------------------------------------------------------------------------
// The file size limit and a full file system

TEST(Faults, ConvertPastTheFileSizeLimitFailsCleanly) {
    TempDir dir;
    const fs::path source = dir / "s.sgy";
    fs::copy_file(survey(40), source);
    const FileState before = fileState(source);
    const RunResult r = runLimited(1 << 20, {"convert", source.string(), (dir / "wa").string()});
    EXPECT_TRUE(exitedWith(r, 1)) << r;
    EXPECT_TRUE(has(r.err, "file size limit")) << r.err;
    EXPECT_TRUE(has(r.err, dir.path().string())) << r.err;
    EXPECT_EQ(namesIn(dir.path()), std::vector<std::string>{"s.sgy"});
    expectSameState(before, fileState(source), source);
}

TEST(Faults, KrigePastTheFileSizeLimitFailsCleanly) {
    TempDir dir;
    const fs::path csv = dir / "samples.csv";
    std::ofstream(csv) << "x,y,z,value\n0,0,0,1\n10,0,10,2\n0,10,0,3\n10,10,10,4\n";
    const FileState before = fileState(csv);
    const RunResult r = runLimited(256 * 1024, {"krige", csv.string(), (dir / "area").string(),
                                                "--grid", "100,100,20", "--method", "idw"});
    EXPECT_TRUE(exitedWith(r, 1)) << r;
    EXPECT_TRUE(has(r.err, "file size limit")) << r.err;
    EXPECT_EQ(namesIn(dir.path()), std::vector<std::string>{"samples.csv"});
    expectSameState(before, fileState(csv), csv);
}

TEST(Faults, ExportPastTheFileSizeLimitFailsCleanlyInEveryFormat) {
    TempDir dir;
    ASSERT_TRUE(exitedWith(run({"convert", survey(40).string(), (dir / "wa").string()}), 0));
    const FileState volumeBefore = fileState(dir / "wa" / "volume.vti");
    fs::create_directory(dir / "out");
    for (const char* name : {"part.sgy", "part.vti", "part"}) {
        const fs::path target = dir / "out" / name;
        const RunResult r =
            runLimited(1 << 20, {"export", (dir / "wa").string(), "-o", target.string()});
        EXPECT_TRUE(exitedWith(r, 1)) << name << ": " << r;
        EXPECT_TRUE(has(r.err, "file size limit")) << r.err;
        EXPECT_TRUE(has(r.err, target.string())) << r.err;
        EXPECT_EQ(namesIn(dir / "out"), std::vector<std::string>{}) << name;
    }
    // An old output replaced with --force stays as it was.
    ASSERT_TRUE(exitedWith(run({"export", (dir / "wa").string(), "-o",
                                (dir / "out" / "old.sgy").string(), "--inlines", "1000:1001"}),
                           0));
    const FileState oldBefore = fileState(dir / "out" / "old.sgy");
    const RunResult r = runLimited(1 << 20, {"export", (dir / "wa").string(), "-o",
                                             (dir / "out" / "old.sgy").string(), "--force"});
    EXPECT_TRUE(exitedWith(r, 1)) << r;
    expectSameState(oldBefore, fileState(dir / "out" / "old.sgy"), dir / "out" / "old.sgy");
    EXPECT_EQ(namesIn(dir / "out"), std::vector<std::string>{"old.sgy"});
    expectSameState(volumeBefore, fileState(dir / "wa" / "volume.vti"), dir / "wa" / "volume.vti");
}

TEST(Faults, AFullFileSystemFailsCleanly) {
    TempDir dir;
    const fs::path small = dir / "small";
    fs::create_directory(small);
    if (::mount("tmpfs", small.c_str(), "tmpfs", 0, "size=1m") != 0) {
        GTEST_SKIP() << "cannot mount a small tmpfs here (" << std::strerror(errno) << ")";
    }
    struct Unmount {
        std::string path;
        ~Unmount() { ::umount(path.c_str()); }
    } unmount{small.string()};
    ASSERT_TRUE(exitedWith(run({"convert", survey(40).string(), (dir / "wa").string()}), 0));
    const RunResult convert = run({"convert", survey(40).string(), (small / "wa").string()});
    EXPECT_TRUE(exitedWith(convert, 1)) << convert;
    EXPECT_TRUE(has(convert.err, "not enough free space")) << convert.err;
    for (const char* name : {"part.sgy", "part.vti", "part"}) {
        const fs::path target = small / name;
        const RunResult r = run({"export", (dir / "wa").string(), "-o", target.string()});
        EXPECT_TRUE(exitedWith(r, 1)) << name << ": " << r;
        EXPECT_TRUE(has(r.err, "no space left on device") || has(r.err, "not enough free space"))
            << r.err;
        EXPECT_TRUE(has(r.err, small.string())) << r.err;
    }
    EXPECT_EQ(namesIn(small), std::vector<std::string>{});
}

// ---------------------------------------------------------------------------------------------
// Two processes at once

// Stops `child` once it holds the flock on `lock` (it makes the file just before it locks it),
// so that it can neither finish nor let go while the test tries a second writer.
bool stopHoldingLock(const Child& child, const fs::path& lock) {
    const auto deadline = Clock::now() + std::chrono::seconds(20);
    while (Clock::now() < deadline) {
        if (fs::exists(lock)) {
            siginfo_t info{};
            if (::kill(child.pid, SIGSTOP) != 0 ||
                ::waitid(P_PID, static_cast<id_t>(child.pid), &info, WSTOPPED | WNOWAIT) != 0) {
                return false;
            }
            bool held = false;
            const int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC);
            if (fd >= 0) {
                held = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
                ::close(fd);  // and with it a lock the probe took
            }
            if (held) {
                return true;
            }
            ::kill(child.pid, SIGCONT);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
}

TEST(Faults, ASecondConversionIntoOneTargetFailsAtOnceAndTheFirstFinishes) {
    TempDir dir;
    const fs::path target = dir / "wa";
    Child first = spawn({"convert", survey(200).string(), target.string()});
    // Held still while the others try, so that it cannot finish first however fast it runs.
    ASSERT_TRUE(stopHoldingLock(first, dir / ".wa.seisview-lock"));
    for (const bool force : {false, true}) {
        std::vector<std::string> args = {"convert", survey(40).string(), target.string()};
        if (force) {
            args.push_back("--force");
        }
        const auto start = Clock::now();
        const RunResult second = run(args);
        const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
        EXPECT_FALSE(fs::exists(target));
        EXPECT_TRUE(exitedWith(second, 1)) << second;
        // The pid is there once the first has written it into the lock file (at once, but after
        // the file appears): the in-process test checks it exactly.
        EXPECT_TRUE(has(second.err, "another seisview process")) << second.err;
        EXPECT_TRUE(has(second.err, "is writing this work area now")) << second.err;
        EXPECT_TRUE(has(second.err, target.string())) << second.err;
        EXPECT_LT(seconds, 5.0) << "the second conversion waited";
    }
    ASSERT_EQ(::kill(first.pid, SIGCONT), 0);
    const RunResult done = finish(first);
    ASSERT_TRUE(exitedWith(done, 0)) << done;
    const volume::OpenWorkArea area = volume::openWorkArea(target.string());
    EXPECT_EQ(area.manifest.inlines.count, 200);
    EXPECT_EQ(hiddenIn(dir.path()), std::vector<std::string>{});
}

TEST(Faults, ListingWhileConvertingNeverShowsAHalfWorkArea) {
    TempDir dir;
    fs::create_directory(dir / "areas");
    ASSERT_TRUE(
        exitedWith(run({"convert", survey(40).string(), (dir / "areas" / "old").string()}), 0));
    std::atomic<bool> done{false};
    int listings = 0;
    std::thread lister([&] {
        while (!done) {
            try {
                const auto areas = workarea::listWorkAreas((dir / "areas").string());
                for (const auto& entry : areas) {
                    const std::string name = fs::path(entry.path).filename().string();
                    EXPECT_TRUE(name == "old" || name == "new") << name;
                    EXPECT_NE(name[0], '.');
                }
                ++listings;
            } catch (const std::exception& e) {
                ADD_FAILURE() << "listing failed: " << e.what();
            }
            if (listings % 20 == 0) {
                const RunResult listed = run({"list", (dir / "areas").string()});
                EXPECT_TRUE(exitedWith(listed, 0)) << listed;
                EXPECT_EQ(listed.out.find(".seisview"), std::string::npos) << listed.out;
            }
        }
    });
    for (const char* name : {"new", "old"}) {  // a new one, then one replacing an old one
        Child child =
            spawn({"convert", survey(200).string(), (dir / "areas" / name).string(), "--force"});
        const RunResult r = finish(child);
        EXPECT_TRUE(exitedWith(r, 0)) << r;
    }
    done = true;
    lister.join();
    EXPECT_GT(listings, 10);
    EXPECT_EQ(workarea::listWorkAreas((dir / "areas").string()).size(), 2u);
    expectListedAreasWhole(dir / "areas");
}

// ---------------------------------------------------------------------------------------------
// kill -9 at any moment

// Runs `args` and kills it with SIGKILL after `delay`; true when it was killed before it ended.
bool killAfter(const std::vector<std::string>& args, std::chrono::microseconds delay) {
    Child child = spawn(args);
    std::this_thread::sleep_for(delay);
    ::kill(child.pid, SIGKILL);
    const RunResult r = finish(child);
    EXPECT_TRUE(r.exited ? r.status == 0 : r.signal == SIGKILL) << r;
    return !r.exited;
}

double secondsOf(const std::vector<std::string>& args) {
    const auto start = Clock::now();
    const RunResult r = run(args);
    EXPECT_TRUE(exitedWith(r, 0)) << r;
    return std::chrono::duration<double>(Clock::now() - start).count();
}

std::chrono::microseconds moment(double seconds, int k, int of) {
    return std::chrono::microseconds(static_cast<std::int64_t>(1e6 * seconds * (k + 0.5) / of));
}

TEST(Faults, KillNineDuringConvertLeavesTheOldOrTheNewWorkArea) {
    TempDir dir;
    const fs::path fresh = survey(200);
    const fs::path oldSource = survey(40);  // another survey: its volume tells it apart
    // The work areas as they must be, and how long a conversion takes.
    const double seconds = secondsOf({"convert", fresh.string(), (dir / "reference-new").string()});
    ASSERT_TRUE(
        exitedWith(run({"convert", oldSource.string(), (dir / "reference-old").string()}), 0));
    const std::string newHash = volumeHash(dir / "reference-new");
    const std::string oldHash = volumeHash(dir / "reference-old");
    ASSERT_NE(newHash, oldHash);

    constexpr int kMoments = 8;
    int killed = 0;
    for (int k = 0; k < kMoments; ++k) {
        const bool replacing = k % 2 == 1;
        const fs::path target = dir / (replacing ? "replaced" : "created");
        std::error_code ignored;
        fs::remove_all(target, ignored);
        if (replacing) {
            ASSERT_TRUE(exitedWith(run({"convert", oldSource.string(), target.string()}), 0));
        }
        killed += killAfter({"convert", fresh.string(), target.string(), "--force"},
                            moment(seconds, k, kMoments))
                      ? 1
                      : 0;
        SCOPED_TRACE("killed after " + std::to_string(moment(seconds, k, kMoments).count()) +
                     " us, replacing: " + std::to_string(replacing));
        if (!fs::exists(target)) {
            EXPECT_FALSE(replacing) << "the old work area is gone";
        } else {
            ASSERT_NO_THROW(volume::openWorkArea(target.string()));
            const std::string hash = volumeHash(target);
            EXPECT_TRUE(hash == newHash || (replacing && hash == oldHash));
        }
        expectListedAreasWhole(dir.path());
    }
    EXPECT_GE(killed, kMoments / 2) << "the moments missed the conversion";
    // The next conversion cleans what the killed ones left.
    ASSERT_TRUE(
        exitedWith(run({"convert", fresh.string(), (dir / "created").string(), "--force"}), 0));
    ASSERT_TRUE(
        exitedWith(run({"convert", fresh.string(), (dir / "replaced").string(), "--force"}), 0));
    EXPECT_EQ(hiddenIn(dir.path()), std::vector<std::string>{});
    EXPECT_EQ(volumeHash(dir / "created"), newHash);
}

TEST(Faults, KillNineDuringKrigeLeavesNoHalfWorkArea) {
    TempDir dir;
    const fs::path csv = dir / "samples.csv";
    {
        std::ofstream out(csv);
        out << "x,y,z,value\n";
        for (int i = 0; i < 200; ++i) {
            out << (i * 37) % 1000 << "," << (i * 91) % 1000 << "," << (i % 10) * 10 << ","
                << i % 17 << "\n";
        }
    }
    const std::vector<std::string> args = {"krige",  csv.string(), (dir / "area").string(),
                                           "--grid", "80,80,20",   "--method",
                                           "idw",    "--force"};
    const double seconds = secondsOf(args);
    const std::string hash = volumeHash(dir / "area");
    constexpr int kMoments = 4;
    for (int k = 0; k < kMoments; ++k) {
        killAfter(args, moment(seconds, k, kMoments));
        ASSERT_TRUE(workarea::isWorkArea((dir / "area").string()));  // old or new, never none
        ASSERT_NO_THROW(volume::openWorkArea((dir / "area").string()));
        EXPECT_EQ(volumeHash(dir / "area"), hash);
        expectListedAreasWhole(dir.path());
    }
    ASSERT_TRUE(exitedWith(run(args), 0));
    EXPECT_EQ(hiddenIn(dir.path()), std::vector<std::string>{});
}

TEST(Faults, KillNineDuringExportLeavesTheOldOrTheNewOutput) {
    TempDir dir;
    const fs::path area = dir / "wa";
    ASSERT_TRUE(exitedWith(run({"convert", survey(60).string(), area.string()}), 0));
    fs::create_directory(dir / "out");
    for (const char* name : {"part.sgy", "part.vti", "part"}) {
        const fs::path target = dir / "out" / name;
        const std::vector<std::string> args = {"export", area.string(), "-o", target.string(),
                                               "--force"};
        const double seconds = secondsOf(args);
        const bool folder = fs::is_directory(target);
        const bool segy = target.extension() == ".sgy";
        const auto state = [&] {
            return folder ? volumeHash(target)
                          : hashFrom(target, segy ? std::string() : std::string("<AppendedData"));
        };
        const std::string hash = state();
        constexpr int kMoments = 3;
        for (int k = 0; k < kMoments; ++k) {
            fs::remove_all(target);
            killAfter(args, moment(seconds, k, kMoments));
            if (fs::exists(target)) {  // never half a file
                EXPECT_EQ(state(), hash) << name;
            }
        }
        ASSERT_TRUE(exitedWith(run(args), 0));  // cleans what the killed ones left
        EXPECT_EQ(state(), hash);
        EXPECT_EQ(namesIn(dir / "out"), std::vector<std::string>{name});
        fs::remove_all(target);
    }
}

// ---------------------------------------------------------------------------------------------
// A file truncated while seis reads it

// Runs `args` and cuts `victim` to `keep` bytes after `delay`, as another program might. seis
// either finished first or says what happened; it never dies of SIGBUS.
RunResult truncateDuring(const std::vector<std::string>& args, const fs::path& victim,
                         std::uint64_t keep, std::chrono::microseconds delay) {
    Child child = spawn(args);
    std::this_thread::sleep_for(delay);
    fs::resize_file(victim, keep);
    return finish(child);
}

TEST(Faults, ASourceOrVolumeCutShortWhileReadEndsWithAMessageNotACrash) {
    TempDir dir;
    const fs::path source = dir / "s.sgy";
    const fs::path pristine = dir / "pristine";
    const fs::path area = dir / "wa";
    fs::create_directory(dir / "out");
    constexpr int kMoments = 4;
    int caught = 0;
    // The moments come from timings taken beforehand: on a loaded machine they can all miss the
    // reads, so a round that caught nothing is timed and tried again.
    for (int round = 0; round < 3 && caught == 0; ++round) {
        fs::remove_all(pristine);
        const double convertSeconds =
            secondsOf({"convert", survey(120).string(), pristine.string()});
        const double exportSeconds =
            secondsOf({"export", pristine.string(), "-o", (dir / "out" / "all.sgy").string()});
        fs::remove(dir / "out" / "all.sgy");
        for (int k = 0; k < kMoments; ++k) {
            fs::copy_file(survey(120), source, fs::copy_options::overwrite_existing);
            const RunResult convert =
                truncateDuring({"convert", source.string(), (dir / "new").string()}, source,
                               3600 + 10 * 2240, moment(convertSeconds, k, kMoments));
            ASSERT_TRUE(convert.exited) << convert;
            if (convert.status != 0) {
                EXPECT_EQ(convert.status, 1) << convert;
                EXPECT_TRUE(has(convert.err, source.string())) << convert.err;
                EXPECT_FALSE(fs::exists(dir / "new"));
                caught += has(convert.err, "was truncated while seisview read it") ? 1 : 0;
            }
            std::error_code ignored;
            fs::remove_all(dir / "new", ignored);

            const fs::path volume = area / "volume.vti";
            for (const char* name : {"part.sgy", "part.vti"}) {
                fs::remove_all(area);  // a fresh copy of the work area, whole
                fs::copy(pristine, area, fs::copy_options::recursive);
                const RunResult r = truncateDuring(
                    {"export", area.string(), "-o", (dir / "out" / name).string()}, volume,
                    fs::file_size(volume) / 8, moment(exportSeconds, k, kMoments));
                ASSERT_TRUE(r.exited) << r;
                if (r.status != 0) {
                    EXPECT_EQ(r.status, 1) << r;
                    // Cut before seis opened it, the volume is refused as short; cut while mapped,
                    // its reads end with the truncation named.
                    const bool whileRead = has(r.err, volume.string() +
                                                          ": was truncated while "
                                                          "seisview read it");
                    EXPECT_TRUE(whileRead || has(r.err, "cut short") || has(r.err, "too short"))
                        << r.err;
                    EXPECT_TRUE(has(r.err, area.string())) << r.err;
                    EXPECT_FALSE(fs::exists(dir / "out" / name)) << name;
                    caught += whileRead ? 1 : 0;
                }
            }
            EXPECT_EQ(hiddenIn(dir / "out"), std::vector<std::string>{});
            for (const std::string& name : namesIn(dir / "out")) {
                fs::remove(dir / "out" / name);
            }
        }
    }
    EXPECT_GT(caught, 0) << "no truncation came while a file was read";
    RecordProperty("caught", caught);
}

}  // namespace
}  // namespace seisview::test
