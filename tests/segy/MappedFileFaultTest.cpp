// A mapped file truncated by another program: reads past its new end give zeros and mark the
// mapping damaged, instead of SIGBUS killing the process.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "TestSupport.h"
#include "seisview/segy/Error.h"
#include "seisview/segy/MappedFile.h"

namespace seisview::segy {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

constexpr std::size_t kBytes = 64 * 4096;

fs::path writeBytes(const TempDir& dir, const std::string& name) {
    std::vector<std::uint8_t> bytes(kBytes);
    for (std::size_t i = 0; i < bytes.size(); ++i) {
        bytes[i] = static_cast<std::uint8_t>(1 + i % 251);
    }
    const fs::path path = dir / name;
    test::writeFile(path, bytes);
    return path;
}

// Sums every byte, so that the compiler cannot skip the reads.
std::uint64_t sumOf(const MappedFile& file) {
    std::uint64_t sum = 0;
    const volatile std::uint8_t* p = file.data();
    for (std::uint64_t i = 0; i < file.size(); ++i) {
        sum += p[i];
    }
    return sum;
}

TEST(MappedFileFault, ReadPastATruncationGivesZerosAndAnErrorNamingTheFile) {
    TempDir dir;
    const fs::path path = writeBytes(dir, "cut.sgy");
    MappedFile file(path.string());
    const std::uint64_t before = truncationCount();
    const std::uint64_t whole = sumOf(file);
    EXPECT_FALSE(file.damaged());
    EXPECT_NO_THROW(file.throwIfDamaged());
    EXPECT_NO_THROW(throwIfTruncatedSince(before));

    fs::resize_file(path, 4096);            // what another program's ftruncate does
    const std::uint64_t cut = sumOf(file);  // no SIGBUS: the lost pages read as zeros
    EXPECT_LT(cut, whole);
    EXPECT_EQ(file.data()[kBytes - 1], 0);
    EXPECT_EQ(file.data()[10], 11);  // the page that is still there reads as before
    EXPECT_TRUE(file.damaged());
    EXPECT_GT(truncationCount(), before);
    try {
        file.throwIfDamaged();
        ADD_FAILURE() << "no error";
    } catch (const SegyError& e) {
        const std::string text = e.what();
        EXPECT_NE(text.find(path.string()), std::string::npos) << text;
        EXPECT_NE(text.find("was truncated while seisview read it (now 4096 bytes, was " +
                            std::to_string(kBytes)),
                  std::string::npos)
            << text;
    }
    EXPECT_THROW(throwIfTruncatedSince(before), SegyError);
}

TEST(MappedFileFault, DamageIsKeptAcrossAMoveAndReportedAfterTheUnmap) {
    TempDir dir;
    const fs::path path = writeBytes(dir, "moved.sgy");
    const fs::path other = writeBytes(dir, "other.sgy");
    const MappedFile untouched(other.string());
    const std::uint64_t before = truncationCount();
    {
        MappedFile first(path.string());
        MappedFile file(std::move(first));
        ::truncate(path.c_str(), 0);
        EXPECT_EQ(sumOf(file), 0u);
        EXPECT_TRUE(file.damaged());
        EXPECT_FALSE(first.damaged());  // NOLINT(bugprone-use-after-move): moved-from is empty
    }
    EXPECT_FALSE(untouched.damaged());
    try {
        throwIfTruncatedSince(before);
        ADD_FAILURE() << "no error";
    } catch (const SegyError& e) {
        EXPECT_NE(std::string(e.what()).find(path.string() + ": was truncated"), std::string::npos)
            << e.what();
    }
}

TEST(MappedFileFault, ManyThreadsReadingATruncatedFileAllGoOn) {
    TempDir dir;
    const fs::path path = writeBytes(dir, "threads.sgy");
    const MappedFile file(path.string());
    ::truncate(path.c_str(), 8192);
    std::vector<std::uint64_t> sums(4);
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < sums.size(); ++t) {
        threads.emplace_back([&, t] { sums[t] = sumOf(file); });
    }
    for (std::thread& thread : threads) {
        thread.join();
    }
    for (std::uint64_t sum : sums) {
        EXPECT_EQ(sum, sums[0]);
    }
    EXPECT_TRUE(file.damaged());
}

TEST(MappedFileFaultDeathTest, ASigbusOutsideAnyMappingStillEndsTheProcess) {
    TempDir dir;
    const MappedFile file(writeBytes(dir, "guarded.sgy").string());  // the handler is installed
    // Killed by SIGBUS; under AddressSanitizer (whose handler comes before ours) it reports the
    // signal and, with abort_on_error, ends by SIGABRT.
    const auto killed = [](int status) {
        return WIFSIGNALED(status) && (WTERMSIG(status) == SIGBUS || WTERMSIG(status) == SIGABRT);
    };
    EXPECT_EXIT(::raise(SIGBUS), killed, "");
}

}  // namespace
}  // namespace seisview::segy
