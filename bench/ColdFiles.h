#pragma once
// What the benchmark programs that read from disk share: the process's block input and dropping
// a file from the page cache, so that a read is cold.

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <string>

namespace seisview::bench {

/// Bytes the process has read from block devices (getrusage ru_inblock, 512-byte units).
inline std::uint64_t blockInput() {
    rusage usage{};
    ::getrusage(RUSAGE_SELF, &usage);
    return static_cast<std::uint64_t>(usage.ru_inblock) * 512;
}

/// Writes `file`'s dirty pages and drops its pages from the page cache (only this file's). Pages
/// a live map holds cannot be dropped: unmap first.
inline void dropFromPageCache(const std::string& file) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        return;
    }
    ::fsync(fd);
    ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
    ::close(fd);
}

}  // namespace seisview::bench
