// One file written through a temporary file renamed into place (AtomicFile.h).
#include "seisview/workarea/AtomicFile.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <streambuf>
#include <utility>

#include "seisview/segy/MappedFile.h"

namespace seisview::workarea {
namespace {

// A stream buffer over a file descriptor that keeps the errno of the first failed write, which
// std::ofstream loses: a user is told "file size limit" or "no space left", not "cannot write".
class FileBuffer : public std::streambuf {
  public:
    explicit FileBuffer(int fd) : fd_(fd) { setp(buffer_, buffer_ + sizeof buffer_); }
    int error() const { return error_; }

  protected:
    int_type overflow(int_type c) override {
        if (!drain()) {
            return traits_type::eof();
        }
        if (!traits_type::eq_int_type(c, traits_type::eof())) {
            *pptr() = traits_type::to_char_type(c);
            pbump(1);
        }
        return traits_type::not_eof(c);
    }
    int sync() override { return drain() ? 0 : -1; }

  private:
    bool drain() {
        const char* p = pbase();
        while (error_ == 0 && p < pptr()) {
            const ssize_t n = ::write(fd_, p, static_cast<std::size_t>(pptr() - p));
            if (n < 0 && errno == EINTR) {
                continue;
            }
            if (n <= 0) {
                error_ = n < 0 ? errno : ENOSPC;
                break;
            }
            p += n;
        }
        setp(buffer_, buffer_ + sizeof buffer_);
        return error_ == 0;
    }

    int fd_;
    int error_ = 0;
    char buffer_[1 << 16];
};

// A name of this process's own, so that two writers never share a temporary file.
std::string temporarySuffix() {
    static std::atomic<unsigned> writes{0};
    return ".partial-" + std::to_string(::getpid()) + "-" + std::to_string(writes++);
}

std::string reasonOf(int error) {
    if (error == EFBIG) {
        return "the file size limit was reached (" + std::string(std::strerror(error)) + ")";
    }
    if (error == ENOSPC || error == EDQUOT) {
        return "no space left on device (" + std::string(std::strerror(error)) + ")";
    }
    return std::strerror(error);
}

}  // namespace

void writeFileAtomically(const std::string& file, const std::string& what,
                         const std::function<void(std::ostream&)>& write, bool makeFolder) {
    namespace fs = std::filesystem;
    const fs::path target(file);
    std::error_code error;
    if (makeFolder && target.has_parent_path()) {
        // Only the folder itself: a cache of a work area deleted meanwhile must not bring the
        // work area's folder back.
        fs::create_directory(target.parent_path(), error);
        if (error) {
            throw std::runtime_error(target.parent_path().string() +
                                     ": cannot make the folder: " + error.message());
        }
    }
    const std::uint64_t truncations = segy::truncationCount();
    fs::path temporary = target;
    temporary += temporarySuffix();
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) {
        const int reason = errno;
        throw std::runtime_error(
            file + ": cannot write " + what + ": " +
            (reason == ENOENT ? std::string("no such folder") : reasonOf(reason)));
    }
    int failure = 0;
    {
        FileBuffer buffer(fd);
        std::ostream out(&buffer);
        try {
            write(out);
            out.flush();
        } catch (...) {  // a failed or cancelled writer leaves no temporary file behind
            ::close(fd);
            fs::remove(temporary, error);
            throw;
        }
        failure = buffer.error() != 0 ? buffer.error() : (out ? 0 : EIO);
    }
    // On disk before the name: a crash of the machine never leaves an empty file in place.
    if (failure == 0 && ::fsync(fd) != 0) {
        failure = errno;
    }
    if (::close(fd) != 0 && failure == 0 && errno != EINTR) {
        failure = errno;
    }
    if (failure != 0) {
        fs::remove(temporary, error);
        throw std::runtime_error(file + ": cannot write " + what + ": " + reasonOf(failure));
    }
    try {  // samples read from a file cut short meanwhile are zeros: not put in place
        segy::throwIfTruncatedSince(truncations);
    } catch (...) {
        fs::remove(temporary, error);
        throw;
    }
    fs::rename(temporary, target, error);
    if (error) {
        const std::string reason = error.message();
        fs::remove(temporary, error);
        throw std::runtime_error(file + ": cannot put " + what + " in place: " + reason);
    }
}

SizedAtomicFile::SizedAtomicFile(std::string file, std::string what, std::uint64_t size,
                                 bool makeFolder)
    : file_(std::move(file)), what_(std::move(what)), truncations_(segy::truncationCount()) {
    namespace fs = std::filesystem;
    const fs::path target(file_);
    if (makeFolder && target.has_parent_path()) {
        // Only the folder itself: a cache of a work area deleted meanwhile must not bring the
        // work area's folder back.
        std::error_code error;
        fs::create_directory(target.parent_path(), error);
        if (error) {
            throw std::runtime_error(target.parent_path().string() +
                                     ": cannot make the folder: " + error.message());
        }
    }
    temporary_ = file_ + temporarySuffix();
    fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd_ < 0) {
        const int reason = errno;
        fail(reason == ENOENT ? std::string("no such folder") : reasonOf(reason));
    }
    ours_ = true;
    int reserved = ::posix_fallocate(fd_, 0, static_cast<off_t>(size));
    if (reserved == EOPNOTSUPP || reserved == EINVAL) {  // a filesystem that cannot
        reserved = ::ftruncate(fd_, static_cast<off_t>(size)) == 0 ? 0 : errno;
    }
    if (reserved != 0) {
        fail(reasonOf(reserved));
    }
}

SizedAtomicFile::~SizedAtomicFile() {
    discard();
}

void SizedAtomicFile::write(const void* data, std::uint64_t bytes, std::uint64_t offset) {
    const auto* p = static_cast<const char*>(data);
    while (bytes > 0) {
        const ssize_t n =
            ::pwrite(fd_, p, std::min<std::uint64_t>(bytes, 1u << 30), static_cast<off_t>(offset));
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            fail(reasonOf(n < 0 ? errno : ENOSPC));
        }
        p += n;
        offset += static_cast<std::uint64_t>(n);
        bytes -= static_cast<std::uint64_t>(n);
    }
}

void SizedAtomicFile::commit() {
    // On disk before the name: a crash of the machine never leaves an empty file in place.
    if (::fsync(fd_) != 0) {
        fail(reasonOf(errno));
    }
    const int closed = ::close(fd_);
    const int reason = errno;
    fd_ = -1;
    if (closed != 0 && reason != EINTR) {
        fail(reasonOf(reason));
    }
    try {  // samples read from a file cut short meanwhile are zeros: not put in place
        segy::throwIfTruncatedSince(truncations_);
    } catch (...) {
        discard();
        throw;
    }
    std::error_code error;
    std::filesystem::rename(temporary_, file_, error);
    if (error) {
        const std::string message = error.message();
        discard();
        throw std::runtime_error(file_ + ": cannot put " + what_ + " in place: " + message);
    }
    ours_ = false;
}

// Also from the constructor, whose throw runs no destructor.
void SizedAtomicFile::fail(const std::string& reason) {
    discard();
    throw std::runtime_error(file_ + ": cannot write " + what_ + ": " + reason);
}

void SizedAtomicFile::discard() {
    if (fd_ >= 0) {
        ::close(fd_);
        fd_ = -1;
    }
    if (ours_) {
        std::error_code error;
        std::filesystem::remove(temporary_, error);
        ours_ = false;
    }
}

}  // namespace seisview::workarea
