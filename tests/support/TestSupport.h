#pragma once
// Helpers shared by the test suites: the shared data folder, temporary folders, SHA-256.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace seisview::test {

/// ../shared/data (or $SEISVIEW_SHARED_DATA).
std::filesystem::path sharedData();

/// True when `path` exists. Otherwise the test fails when $CI is set, and is skipped with a message
/// naming the path when it is not. Use as: if (!haveSharedFile(p)) return;
bool haveSharedFile(const std::filesystem::path& path);

/// A fresh folder removed with everything in it at the end of the scope.
class TempDir {
  public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

  private:
    std::filesystem::path path_;
};

/// Lower-case hex SHA-256 of a byte range.
std::string sha256Hex(const void* data, std::size_t size);

/// Reads a whole file.
std::vector<std::uint8_t> readFile(const std::filesystem::path& path);
/// Writes a whole file.
void writeFile(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes);

/// The names in a folder, sorted: what a failed write left behind shows as a name too many.
std::vector<std::string> namesIn(const std::filesystem::path& folder);

}  // namespace seisview::test

#define SEISVIEW_REQUIRE_SHARED(path)                  \
    do {                                               \
        if (!::seisview::test::haveSharedFile(path)) { \
            return;                                    \
        }                                              \
    } while (false)
