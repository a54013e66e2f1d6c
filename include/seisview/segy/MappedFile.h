#pragma once
// A file mapped read-only into memory. The source is never opened for writing.
//
// The one place in seisview that maps files (SEG-Y sources and work-area volumes alike). Another
// program may truncate a mapped file; reading its pages past the new end would raise SIGBUS and
// kill the process. Every mapping is therefore registered with a process-wide SIGBUS handler that
// puts zero pages where the file went (so the read goes on) and marks the mapping damaged; the
// operation that read it checks at its end and fails with a message instead of a crash.

#include <cstddef>
#include <cstdint>
#include <string>

namespace seisview::segy {

class MappedFile {
  public:
    /// Maps `path` read-only. Throws SegyError when it is missing, a directory, unreadable or
    /// empty.
    explicit MappedFile(const std::string& path);
    ~MappedFile();
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;
    MappedFile(MappedFile&& other) noexcept;
    MappedFile& operator=(MappedFile&& other) noexcept;

    const std::string& path() const { return path_; }
    const std::uint8_t* data() const { return data_; }
    std::uint64_t size() const { return size_; }
    /// Modification time of the file, in nanoseconds since the epoch.
    std::int64_t modificationTimeNs() const { return mtimeNs_; }

    /// Tells the kernel that the whole file will be read front to back.
    void adviseSequential() const;

    /// True once a read found pages that the file no longer has (it was truncated while mapped):
    /// they read as zeros. Cheap; safe from any thread.
    bool damaged() const;
    /// Throws SegyError naming the file when damaged(): "was truncated while seisview read it
    /// (now N bytes, was M)".
    void throwIfDamaged() const;

  private:
    void release() noexcept;

    std::string path_;
    const std::uint8_t* data_ = nullptr;
    std::uint64_t size_ = 0;
    std::int64_t mtimeNs_ = 0;
    int slot_ = -1;  // in the registry of mappings; -1 when it is full or nothing is mapped
};

/// How many pages of mapped files have been found gone, in this process, so far. An operation
/// reads it at its start and passes it to throwIfTruncatedSince() at its end.
std::uint64_t truncationCount();

/// Throws SegyError naming the file when a mapped file (mapped still or released since) was
/// found truncated after truncationCount() returned `count`.
void throwIfTruncatedSince(std::uint64_t count);

}  // namespace seisview::segy
