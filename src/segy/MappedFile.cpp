#include "seisview/segy/MappedFile.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "seisview/segy/Error.h"

namespace seisview::segy {

MappedFile::MappedFile(const std::string& path) : path_(path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        throw SegyError(path, std::string("cannot open for reading: ") + std::strerror(errno));
    }
    struct stat info {};
    if (::fstat(fd, &info) != 0) {
        const int error = errno;
        ::close(fd);
        throw SegyError(path, std::string("cannot read file status: ") + std::strerror(error));
    }
    if (S_ISDIR(info.st_mode)) {
        ::close(fd);
        throw SegyError(path, "is a directory, not a SEG-Y file");
    }
    if (!S_ISREG(info.st_mode)) {
        ::close(fd);
        throw SegyError(path, "is not a regular file");
    }
    size_ = static_cast<std::uint64_t>(info.st_size);
    mtimeNs_ = static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1000000000LL + info.st_mtim.tv_nsec;
    if (size_ == 0) {
        ::close(fd);
        throw SegyError(path, "is empty (0 bytes)");
    }
    void* mapped = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    const int error = errno;
    ::close(fd);
    if (mapped == MAP_FAILED) {
        throw SegyError(path, std::string("cannot map into memory: ") + std::strerror(error));
    }
    data_ = static_cast<const std::uint8_t*>(mapped);
}

MappedFile::~MappedFile() {
    release();
}

MappedFile::MappedFile(MappedFile&& other) noexcept
    : path_(std::move(other.path_)),
      data_(std::exchange(other.data_, nullptr)),
      size_(std::exchange(other.size_, 0)),
      mtimeNs_(other.mtimeNs_) {}

MappedFile& MappedFile::operator=(MappedFile&& other) noexcept {
    if (this != &other) {
        release();
        path_ = std::move(other.path_);
        data_ = std::exchange(other.data_, nullptr);
        size_ = std::exchange(other.size_, 0);
        mtimeNs_ = other.mtimeNs_;
    }
    return *this;
}

void MappedFile::adviseSequential() const {
    if (data_ != nullptr) {
        ::madvise(const_cast<std::uint8_t*>(data_), size_, MADV_SEQUENTIAL);
    }
}

void MappedFile::release() noexcept {
    if (data_ != nullptr) {
        ::munmap(const_cast<std::uint8_t*>(data_), size_);
        data_ = nullptr;
    }
}

}  // namespace seisview::segy
