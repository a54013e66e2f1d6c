// The work-area writer and the atomic file writer under faults: a second writer of one target, a
// writer that died, a source truncated meanwhile, the file size limit, a full file system.

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "TestSupport.h"
#include "seisview/segy/Error.h"
#include "seisview/segy/MappedFile.h"
#include "seisview/segy/Synthetic.h"
#include "seisview/workarea/AtomicFile.h"
#include "seisview/workarea/Converter.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkArea.h"
#include "seisview/workarea/WorkAreaError.h"
#include "seisview/workarea/WorkAreaWriter.h"

namespace seisview::workarea {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

// The names in `folder` that start with a dot: what a writer keeps out of sight.
std::vector<std::string> hiddenIn(const fs::path& folder) {
    std::vector<std::string> hidden;
    for (const std::string& name : test::namesIn(folder)) {
        if (!name.empty() && name[0] == '.') {
            hidden.push_back(name);
        }
    }
    return hidden;
}

TEST(WriterFaults, ASecondWriterOfOneTargetFailsAtOnceAndLeavesTheFirstAlone) {
    TempDir dir;
    const std::string target = (dir / "wa").string();
    auto first = std::make_unique<WorkAreaWriter>(target, false, 0);
    first->addFile("a.txt", "first");
    try {
        WorkAreaWriter second(target, false, 0);
        ADD_FAILURE() << "two writers of one target";
    } catch (const WorkAreaError& e) {
        EXPECT_TRUE(contains(e.what(), target)) << e.what();
        EXPECT_TRUE(contains(e.what(), "another seisview process (pid " +
                                           std::to_string(::getpid()) +
                                           ") is writing this work area now"))
            << e.what();
    }
    EXPECT_TRUE(fs::exists(fs::path(first->temporaryPath()) / "a.txt"));
    first->addFile(kManifestName, "{}");
    first->commit();
    first.reset();
    EXPECT_EQ(hiddenIn(dir.path()), std::vector<std::string>{}) << "the lock file was left";
    // The target is free again.
    EXPECT_NO_THROW(WorkAreaWriter(target, true, 0));
    // Another name in the same folder never waited for the lock.
    WorkAreaWriter a((dir / "a").string(), false, 0);
    EXPECT_NO_THROW(WorkAreaWriter((dir / "b").string(), false, 0));
}

TEST(WriterFaults, AWriterThatDiedLeavesWhatTheNextOneCleansUp) {
    TempDir dir;
    const std::string target = (dir / "wa").string();
    const pid_t child = ::fork();
    if (child == 0) {  // dies mid-write, as kill -9 would: no destructor runs
        auto* writer = new WorkAreaWriter(target, false, 0);
        writer->addFile("half", std::string(1000, 'x'));
        ::_exit(0);
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_EQ(hiddenIn(dir.path()).size(), 2u) << "the child's temporary folder and lock file";
    EXPECT_EQ(listWorkAreas(dir.path().string()).size(), 0u);
    {
        WorkAreaWriter writer(target, false, 0);  // the dead writer's lock is free
        EXPECT_EQ(hiddenIn(dir.path()).size(), 2u) << "its own temporary folder and lock only";
        EXPECT_FALSE(fs::exists(dir / (".wa.seisview-partial-" + std::to_string(child))));
        writer.addFile(kManifestName, "{}");
        writer.commit();
    }
    EXPECT_EQ(hiddenIn(dir.path()), std::vector<std::string>{});
    EXPECT_TRUE(isWorkArea(target));
}

TEST(WriterFaults, CommitRefusesWhenAMappedSourceWasTruncatedMeanwhile) {
    TempDir dir;
    test::writeFile(dir / "source.sgy", std::vector<std::uint8_t>(16 * 4096, 7));
    const segy::MappedFile source((dir / "source.sgy").string());
    const std::string target = (dir / "wa").string();
    {
        WorkAreaWriter writer(target, false, 0);
        writer.addFile(kManifestName, "{}");
        fs::resize_file(dir / "source.sgy", 100);
        volatile std::uint8_t last = source.data()[source.size() - 1];  // zeros, no SIGBUS
        EXPECT_EQ(last, 0);
        try {
            writer.commit();
            ADD_FAILURE() << "committed what a truncated source gave";
        } catch (const segy::SegyError& e) {
            EXPECT_TRUE(contains(
                e.what(), (dir / "source.sgy").string() + ": was truncated while seisview read it"))
                << e.what();
        }
    }
    EXPECT_EQ(test::namesIn(dir.path()), std::vector<std::string>{"source.sgy"});
}

TEST(WriterFaults, AConversionWhoseSourceIsCutShortFailsAndLeavesNothing) {
    TempDir dir;
    segy::SyntheticSpec spec;
    spec.inlines = 40;
    spec.crosslines = 40;
    spec.samples = 250;
    const fs::path source = dir / "s.sgy";
    segy::writeSyntheticSurvey(source.string(), spec);
    bool cut = false;
    const auto progress = [&](const ConvertProgress& p) {
        if (!p.scanning && !cut) {  // mapped and scanned; the samples not read yet
            fs::resize_file(source, fs::file_size(source) / 3);
            cut = true;
        }
        return true;
    };
    try {
        convertToWorkArea(source.string(), (dir / "wa").string(), {}, progress);
        ADD_FAILURE() << "converted a source cut short under it";
    } catch (const std::exception& e) {
        EXPECT_TRUE(cut);
        EXPECT_TRUE(contains(e.what(), source.string() + ": was truncated while seisview read it"))
            << e.what();
    }
    EXPECT_EQ(test::namesIn(dir.path()), std::vector<std::string>{"s.sgy"});
}

// Lowers the file size limit for the test's life; SIGXFSZ is ignored, as seis does, so that
// writes past it fail with EFBIG.
class FileSizeLimit {
  public:
    explicit FileSizeLimit(rlim_t bytes) {
        previousHandler_ = std::signal(SIGXFSZ, SIG_IGN);
        ::getrlimit(RLIMIT_FSIZE, &previous_);
        rlimit limit = previous_;
        limit.rlim_cur = bytes;
        ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    ~FileSizeLimit() {
        ::setrlimit(RLIMIT_FSIZE, &previous_);
        std::signal(SIGXFSZ, previousHandler_);
    }
    FileSizeLimit(const FileSizeLimit&) = delete;
    FileSizeLimit& operator=(const FileSizeLimit&) = delete;

  private:
    rlimit previous_{};
    void (*previousHandler_)(int) = nullptr;
};

void writeBig(const fs::path& file) {
    writeFileAtomically(file.string(), "the test's table", [](std::ostream& out) {
        const std::string line(1000, 'x');
        for (int i = 0; i < 1000; ++i) {
            out << line << "\n";
        }
    });
}

TEST(WriterFaults, AnAtomicFileBeyondTheFileSizeLimitFailsAndKeepsTheOldOne) {
    TempDir dir;
    const fs::path file = dir / "table.csv";
    test::writeFile(file, {'o', 'l', 'd'});
    {
        const FileSizeLimit limit(64 * 1024);
        try {
            writeBig(file);
            ADD_FAILURE() << "wrote past the file size limit";
        } catch (const std::runtime_error& e) {
            EXPECT_TRUE(contains(e.what(), file.string() + ": cannot write the test's table"))
                << e.what();
            EXPECT_TRUE(contains(e.what(), "file size limit")) << e.what();
        }
    }
    EXPECT_EQ(test::namesIn(dir.path()), std::vector<std::string>{"table.csv"});
    EXPECT_EQ(test::readFile(file), (std::vector<std::uint8_t>{'o', 'l', 'd'}));
    writeBig(file);  // without the limit it goes in place
    EXPECT_EQ(fs::file_size(file), 1001000u);
}

TEST(WriterFaults, AVolumeBeyondTheFileSizeLimitIsRefusedBeforeAnySample) {
    TempDir dir;
    const VtiLayout layout = vtiLayout({256, 64, 64}, {0, 0, 0}, {1, 1, 1}, "a");  // 4 MiB
    {
        const FileSizeLimit limit(1024 * 1024);
        try {
            WorkAreaWriter writer((dir / "wa").string(), false, 0);
            writer.addVolume(kVolumeName, layout);
            ADD_FAILURE() << "reserved past the file size limit";
        } catch (const WorkAreaError& e) {
            EXPECT_TRUE(contains(e.what(), kVolumeName)) << e.what();
            EXPECT_TRUE(contains(e.what(), "file size limit")) << e.what();
        }
    }
    EXPECT_EQ(test::namesIn(dir.path()), std::vector<std::string>{});
}

TEST(WriterFaults, AFullFileSystemFailsWithItsNameAndLeavesNothing) {
    TempDir dir;
    const fs::path small = dir / "small";
    fs::create_directory(small);
    if (::mount("tmpfs", small.c_str(), "tmpfs", 0, "size=256k") != 0) {
        GTEST_SKIP() << "cannot mount a small tmpfs here (" << std::strerror(errno) << ")";
    }
    struct Unmount {
        std::string path;
        ~Unmount() { ::umount(path.c_str()); }
    } unmount{small.string()};
    try {
        writeBig(small / "table.csv");
        ADD_FAILURE() << "wrote 1 MB onto 256 KiB";
    } catch (const std::runtime_error& e) {
        EXPECT_TRUE(contains(e.what(), (small / "table.csv").string())) << e.what();
        EXPECT_TRUE(contains(e.what(), "no space left on device")) << e.what();
    }
    try {
        WorkAreaWriter writer((small / "wa").string(), false, 0);
        writer.addFile("mask", std::string(1 << 20, 'm'));
        ADD_FAILURE() << "wrote 1 MiB onto 256 KiB";
    } catch (const WorkAreaError& e) {
        EXPECT_TRUE(contains(e.what(), "mask")) << e.what();
        EXPECT_TRUE(contains(e.what(), "no space left on device")) << e.what();
    }
    EXPECT_EQ(test::namesIn(small), std::vector<std::string>{});
}

}  // namespace
}  // namespace seisview::workarea
