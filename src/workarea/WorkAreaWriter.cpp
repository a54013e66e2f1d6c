#include "seisview/workarea/WorkAreaWriter.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <utility>

#include "seisview/segy/MappedFile.h"
#include "seisview/workarea/WorkArea.h"
#include "seisview/workarea/WorkAreaError.h"

namespace seisview::workarea {
namespace fs = std::filesystem;
namespace {

constexpr const char* kPartialMarker = ".seisview-partial-";
constexpr const char* kOldMarker = ".seisview-old-";
constexpr const char* kLockMarker = ".seisview-lock";

// errno in words; the two ways a write runs out of room said so that a user knows which.
std::string errnoText(int error = errno) {
    if (error == EFBIG) {
        return "the file size limit was reached (" + std::string(std::strerror(error)) + ")";
    }
    if (error == ENOSPC || error == EDQUOT) {
        return "no space left on device (" + std::string(std::strerror(error)) + ")";
    }
    return std::strerror(error);
}

// A file descriptor closed at the end of its scope.
class FileHandle {
  public:
    explicit FileHandle(int fd) : fd_(fd) {}
    ~FileHandle() {
        if (fd_ >= 0) {
            ::close(fd_);
        }
    }
    FileHandle(const FileHandle&) = delete;
    FileHandle& operator=(const FileHandle&) = delete;
    int get() const { return fd_; }
    int release() {
        const int fd = fd_;
        fd_ = -1;
        return fd;
    }

  private:
    int fd_;
};

void fsyncPath(const fs::path& path) {
    FileHandle fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0 || ::fsync(fd.get()) != 0) {
        throw WorkAreaError(path.string(), "cannot flush to disk: " + errnoText());
    }
}

void touchPages(const char* bytes, std::size_t size) {
    const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    for (std::size_t i = 0; i < size; i += page) {
        [[maybe_unused]] const char byte = static_cast<const volatile char*>(bytes)[i];
    }
    if (size > 0) {
        [[maybe_unused]] const char last = static_cast<const volatile char*>(bytes)[size - 1];
    }
}

void writeAll(int fd, const void* data, std::size_t size, std::uint64_t offset,
              const std::string& path) {
    const auto* bytes = static_cast<const char*>(data);
    bool touched = false;
    while (size > 0) {
        const ssize_t written = ::pwrite(fd, bytes, size, static_cast<off_t>(offset));
        if (written < 0) {
            if (errno == EINTR) {
                continue;
            }
            if (errno == EFAULT && !touched) {
                // The samples come from a mapped file that another program cut short: the kernel
                // says EFAULT where a read would raise SIGBUS. Reading them here lets the mapping's
                // guard put zeros there and mark it damaged (commit then refuses, naming it).
                touchPages(bytes, size);
                touched = true;
                continue;
            }
            throw WorkAreaError(path, "cannot write: " + errnoText());
        }
        bytes += written;
        size -= static_cast<std::size_t>(written);
        offset += static_cast<std::uint64_t>(written);
    }
}

void writeFileDurably(const fs::path& path, const std::string& content) {
    FileHandle fd(::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
    if (fd.get() < 0) {
        throw WorkAreaError(path.string(), "cannot create: " + errnoText());
    }
    writeAll(fd.get(), content.data(), content.size(), 0, path.string());
    if (::fsync(fd.get()) != 0) {
        throw WorkAreaError(path.string(), "cannot flush to disk: " + errnoText());
    }
}

// Called with the target's lock held, so no live writer of the same target exists: a temporary
// folder of it was left by a writer that died (killed, crashed). Its pid must name no process
// too, so that a writer of a seisview without the lock is never disturbed. An old work area that
// a plain-rename replace moved aside goes back when the target is missing, else it goes.
void removeStaleTemporaries(const fs::path& parent, const std::string& name) {
    const std::string partial = "." + name + kPartialMarker;
    const std::string old = "." + name + kOldMarker;
    std::error_code error;
    fs::directory_iterator it(parent, error);
    std::vector<fs::path> stale;
    const auto dead = [](const std::string& file, std::size_t prefix) {
        const long pid = std::strtol(file.c_str() + prefix, nullptr, 10);
        return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
    };
    for (; !error && it != fs::directory_iterator(); it.increment(error)) {
        const std::string file = it->path().filename().string();
        if (file.rfind(partial, 0) == 0 && dead(file, partial.size())) {
            stale.push_back(it->path());
        } else if (file.rfind(old, 0) == 0 && dead(file, old.size())) {
            if (!fs::exists(parent / name, error) &&
                ::rename(it->path().c_str(), (parent / name).c_str()) == 0) {
                continue;
            }
            stale.push_back(it->path());
        }
    }
    for (const fs::path& path : stale) {
        fs::remove_all(path, error);
    }
}

// A file of the work area is named by itself, never by a path that could leave the folder.
void checkFileName(const fs::path& folder, const std::string& fileName) {
    if (fileName.empty() || fileName == "." || fileName == ".." ||
        fileName.find('/') != std::string::npos) {
        throw WorkAreaError((folder / fileName).string(), "is not a file name in a work area");
    }
}

}  // namespace

// An flock'd file beside the target, held while the writer lives: one writer per target at a
// time, and any temporary folder of the target found while it is held is a dead writer's. The
// lock dies with its process, so kill -9 frees it; the file is removed when the writer ends.
struct WorkAreaWriter::TargetLock {
    std::string path;
    int fd = -1;

    TargetLock(std::string lockPath, const std::string& target, const std::string& parent)
        : path(std::move(lockPath)) {
        for (;;) {
            FileHandle file(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644));
            if (file.get() < 0) {
                throw WorkAreaError(parent, "cannot create the work area here: " + errnoText());
            }
            if (::flock(file.get(), LOCK_EX | LOCK_NB) != 0) {
                if (errno != EWOULDBLOCK) {  // a file system without locks: writers go unguarded
                    fd = file.release();
                    return;
                }
                char text[32] = {};
                const ssize_t n = ::pread(file.get(), text, sizeof text - 1, 0);
                const long pid = n > 0 ? std::strtol(text, nullptr, 10) : 0;
                throw WorkAreaError(
                    target, "another seisview process" +
                                (pid > 0 ? " (pid " + std::to_string(pid) + ")" : std::string()) +
                                " is writing this work area now: wait until it has finished, or "
                                "write another");
            }
            // The lock counts only on the file still at the path: a writer that just finished
            // removed the one this was opened on.
            struct stat held {};
            struct stat named {};
            if (::fstat(file.get(), &held) == 0 && ::stat(path.c_str(), &named) == 0 &&
                held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
                const std::string pid = std::to_string(::getpid()) + "\n";
                if (::ftruncate(file.get(), 0) == 0) {  // the pid only informs: no room is fine
                    [[maybe_unused]] const ssize_t ignored =
                        ::pwrite(file.get(), pid.data(), pid.size(), 0);
                }
                fd = file.release();
                return;
            }
        }
    }
    ~TargetLock() {
        ::unlink(path.c_str());  // before the unlock, so that no one locks a removed file
        ::close(fd);
    }
    TargetLock(const TargetLock&) = delete;
    TargetLock& operator=(const TargetLock&) = delete;
};

WorkAreaWriter::VolumeFile::VolumeFile(std::string path, VtiLayout layout)
    : path_(std::move(path)), layout_(std::move(layout)) {
    FileHandle fd(::open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
    if (fd.get() < 0) {
        throw WorkAreaError(path_, "cannot create: " + errnoText());
    }
    // Reserved whole: a full disk fails now, not after hours of decoding.
    const int allocated = ::posix_fallocate(fd.get(), 0, static_cast<off_t>(layout_.fileSize()));
    if (allocated != 0) {
        const std::uint64_t size = layout_.fileSize();
        throw WorkAreaError(path_, "cannot reserve " +
                                       (size >= (1u << 20) ? std::to_string(size >> 20) + " MiB"
                                                           : std::to_string(size) + " bytes") +
                                       ": " + errnoText(allocated));
    }
    writeAll(fd.get(), layout_.header.data(), layout_.header.size(), 0, path_);
    writeAll(fd.get(), layout_.trailer.data(), layout_.trailer.size(),
             layout_.dataOffset + layout_.dataBytes, path_);
    fd_ = fd.release();
}

WorkAreaWriter::VolumeFile::~VolumeFile() {
    if (fd_ >= 0) {
        ::close(fd_);
    }
}

void WorkAreaWriter::VolumeFile::write(std::uint64_t first, const float* samples,
                                       std::size_t count) {
    const std::uint64_t total = layout_.dataBytes / sizeof(float);
    if (first > total || count > total - first) {
        throw WorkAreaError(path_, "samples " + std::to_string(first) + " to " +
                                       std::to_string(first + count) +
                                       " lie outside the volume's " + std::to_string(total));
    }
    const std::uint64_t at = layout_.dataOffset + first * sizeof(float);
    const std::size_t bytes = count * sizeof(float);
    writeAll(fd_, samples, bytes, at, path_);
    // Start writing it to disk now, while the caller goes on, rather than all in the final
    // fsync (the kernel would otherwise wait for gigabytes of dirty pages).
    ::sync_file_range(fd_, static_cast<off_t>(at), static_cast<off_t>(bytes),
                      SYNC_FILE_RANGE_WRITE);
}

void WorkAreaWriter::VolumeFile::replaceHeader(const VtiLayout& layout) {
    if (layout.dataOffset != layout_.dataOffset || layout.dataBytes != layout_.dataBytes ||
        layout.trailer != layout_.trailer || layout.header.size() != layout.dataOffset) {
        throw WorkAreaError(path_, "a new header must keep the samples where they are");
    }
    writeAll(fd_, layout.header.data(), layout.header.size(), 0, path_);
    layout_ = layout;
}

void WorkAreaWriter::VolumeFile::flush() {
    if (::fsync(fd_) != 0) {
        throw WorkAreaError(path_, "cannot flush to disk: " + errnoText());
    }
}

WorkAreaWriter::WorkAreaWriter(const std::string& target, bool overwrite,
                               std::uint64_t bytesNeeded) {
    fs::path targetPath = fs::absolute(target).lexically_normal();
    if (!targetPath.has_filename()) {  // "area/" or "area/.": the folder itself
        targetPath = targetPath.parent_path();
    }
    const fs::path parent = targetPath.parent_path();
    name_ = targetPath.filename().string();
    if (name_.empty() || name_ == "." || name_ == "..") {
        throw WorkAreaError(target, "is not a name for a work area folder");
    }
    std::error_code error;  // a path that cannot be examined is refused below, not thrown here
    if (!fs::is_directory(parent, error)) {
        throw WorkAreaError(parent.string(), "no such folder to create the work area in");
    }
    target_ = targetPath.string();
    parent_ = parent.string();
    truncationsAtStart_ = segy::truncationCount();
    lock_ = std::make_unique<TargetLock>((parent / ("." + name_ + kLockMarker)).string(), target_,
                                         parent_);
    removeStaleTemporaries(parent, name_);  // first: a dead writer's old work area may come back
    replacing_ = fs::exists(targetPath, error);
    if (replacing_ && !isWorkArea(target_)) {
        throw WorkAreaError(target_, "exists and is not a work area: choose another name");
    }
    if (replacing_ && !overwrite) {
        throw WorkAreaError(target_, "a work area exists here already: give --force to replace it");
    }

    struct statvfs space {};
    if (::statvfs(parent.c_str(), &space) == 0) {
        const std::uint64_t free = static_cast<std::uint64_t>(space.f_bavail) * space.f_frsize;
        if (free < bytesNeeded) {
            throw WorkAreaError(parent_, "not enough free space: the work area needs " +
                                             std::to_string(bytesNeeded >> 20) + " MiB, " +
                                             std::to_string(free >> 20) + " MiB are free");
        }
    }

    temporary_ = (parent / ("." + name_ + kPartialMarker + std::to_string(::getpid()))).string();
    if (::mkdir(temporary_.c_str(), 0755) != 0) {
        throw WorkAreaError(parent_, "cannot create the work area here: " + errnoText());
    }
    removeOnExit_ = temporary_;
}

WorkAreaWriter::~WorkAreaWriter() {
    volumes_.clear();  // closed before their folder goes
    if (!removeOnExit_.empty()) {
        std::error_code ignored;
        fs::remove_all(removeOnExit_, ignored);
    }
    lock_.reset();  // last: the temporary folder is gone before another writer may start
}

WorkAreaWriter::VolumeFile& WorkAreaWriter::addVolume(const std::string& fileName,
                                                      const VtiLayout& layout) {
    checkFileName(temporary_, fileName);
    try {
        // The constructor is private to the writer, so no make_unique.
        std::unique_ptr<VolumeFile> file(
            new VolumeFile((fs::path(temporary_) / fileName).string(), layout));
        volumes_.push_back(std::move(file));
    } catch (const WorkAreaError& e) {
        throw asTargets(e, fileName);
    }
    return *volumes_.back();
}

void WorkAreaWriter::addFile(const std::string& fileName, const std::string& content) {
    checkFileName(temporary_, fileName);
    try {
        writeFileDurably(fs::path(temporary_) / fileName, content);
    } catch (const WorkAreaError& e) {
        throw asTargets(e, fileName);
    }
}

// A user knows the work area by its name, not by the hidden folder it is written in.
WorkAreaError WorkAreaWriter::asTargets(const WorkAreaError& e, const std::string& fileName) const {
    const std::string text = e.what();
    const std::string message =
        text.rfind(e.path() + ": ", 0) == 0 ? text.substr(e.path().size() + 2) : text;
    return WorkAreaError((fs::path(target_) / fileName).string(), message);
}

std::vector<std::string> WorkAreaWriter::commit() {
    if (committed_) {
        throw WorkAreaError(target_, "the work area is in place already");
    }
    for (const auto& volume : volumes_) {
        volume->flush();
    }
    fsyncPath(temporary_);
    // A source mapped file cut short meanwhile read as zeros: such a work area never goes in place.
    segy::throwIfTruncatedSince(truncationsAtStart_);

    // Into place: a new name appears whole; an old work area is swapped out in one step.
    // File systems without renameat2's flags (some network ones) get plain renames: the old work
    // area moves aside first, so a crash between the two leaves it under a hidden name.
    if (replacing_) {
        if (::renameat2(AT_FDCWD, temporary_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) !=
            0) {
            if (errno != EINVAL && errno != ENOSYS) {
                throw WorkAreaError(target_, "cannot replace: " + errnoText());
            }
            const std::string aside =
                (fs::path(parent_) / ("." + name_ + kOldMarker + std::to_string(::getpid())))
                    .string();
            if (::rename(target_.c_str(), aside.c_str()) != 0) {
                throw WorkAreaError(target_, "cannot replace: " + errnoText());
            }
            if (::rename(temporary_.c_str(), target_.c_str()) != 0) {
                const std::string reason = errnoText();
                ::rename(aside.c_str(), target_.c_str());  // the old one back, if it can be
                throw WorkAreaError(target_, "cannot replace: " + reason);
            }
            removeOnExit_ = aside;
        }
        // Otherwise the old work area now sits under the temporary name, still removeOnExit_.
    } else {
        if (::renameat2(AT_FDCWD, temporary_.c_str(), AT_FDCWD, target_.c_str(),
                        RENAME_NOREPLACE) != 0) {
            if (errno != EINVAL && errno != ENOSYS) {
                throw WorkAreaError(target_, "cannot move into place: " + errnoText());
            }
            // Without RENAME_NOREPLACE a plain rename would replace a work area that appeared
            // meanwhile, so look first (a small window, but no silent loss in the common case).
            std::error_code error;
            if (fs::exists(target_, error)) {
                throw WorkAreaError(target_, "cannot move into place: it appeared meanwhile");
            }
            if (::rename(temporary_.c_str(), target_.c_str()) != 0) {
                throw WorkAreaError(target_, "cannot move into place: " + errnoText());
            }
        }
        removeOnExit_.clear();
    }
    committed_ = true;

    std::vector<std::string> lateWarnings;
    try {
        fsyncPath(parent_);
    } catch (const WorkAreaError& e) {  // the work area is in place; say what is not certain
        lateWarnings.push_back(std::string(e.what()) +
                               ": the work area is complete but its folder entry may not be on "
                               "disk yet");
    }
    for (const auto& volume : volumes_) {  // kept, so that references to them stay valid
        ::close(volume->fd_);
        volume->fd_ = -1;
    }
    if (!removeOnExit_.empty()) {  // the old work area, swapped out
        std::error_code ignored;
        fs::remove_all(removeOnExit_, ignored);
        removeOnExit_.clear();
    }
    lock_.reset();  // done: nothing of this writer is left beside the work area
    return lateWarnings;
}

}  // namespace seisview::workarea
