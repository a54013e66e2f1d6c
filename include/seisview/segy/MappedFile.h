#pragma once
// A file mapped read-only into memory. The source is never opened for writing.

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

  private:
    void release() noexcept;

    std::string path_;
    const std::uint8_t* data_ = nullptr;
    std::uint64_t size_ = 0;
    std::int64_t mtimeNs_ = 0;
};

}  // namespace seisview::segy
