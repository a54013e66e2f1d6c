#include "seisview/workarea/WorkAreaWriter.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <utility>

#include "seisview/workarea/WorkArea.h"
#include "seisview/workarea/WorkAreaError.h"

namespace seisview::workarea {
namespace fs = std::filesystem;
namespace {

constexpr const char* kPartialMarker = ".seisview-partial-";

std::string errnoText() {
    return std::strerror(errno);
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

void writeAll(int fd, const void* data, std::size_t size, std::uint64_t offset,
              const std::string& path) {
    const auto* bytes = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t written = ::pwrite(fd, bytes, size, static_cast<off_t>(offset));
        if (written < 0) {
            if (errno == EINTR) {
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

// Temporary folders of writers of the same target whose process is gone (killed, crashed).
void removeStaleTemporaries(const fs::path& parent, const std::string& name) {
    const std::string prefix = "." + name + kPartialMarker;
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(parent, error)) {
        const std::string file = entry.path().filename().string();
        if (file.rfind(prefix, 0) != 0) {
            continue;
        }
        const long pid = std::strtol(file.c_str() + prefix.size(), nullptr, 10);
        if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
            fs::remove_all(entry.path(), error);
        }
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

WorkAreaWriter::VolumeFile::VolumeFile(std::string path, VtiLayout layout)
    : path_(std::move(path)), layout_(std::move(layout)) {
    FileHandle fd(::open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
    if (fd.get() < 0) {
        throw WorkAreaError(path_, "cannot create: " + errnoText());
    }
    // Reserved whole: a full disk fails now, not after hours of decoding.
    const int allocated = ::posix_fallocate(fd.get(), 0, static_cast<off_t>(layout_.fileSize()));
    if (allocated != 0) {
        throw WorkAreaError(path_, "cannot reserve " + std::to_string(layout_.fileSize() >> 20) +
                                       " MiB: " + std::strerror(allocated));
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

    removeStaleTemporaries(parent, name_);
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
}

WorkAreaWriter::VolumeFile& WorkAreaWriter::addVolume(const std::string& fileName,
                                                      const VtiLayout& layout) {
    checkFileName(temporary_, fileName);
    // The constructor is private to the writer, so no make_unique.
    std::unique_ptr<VolumeFile> file(
        new VolumeFile((fs::path(temporary_) / fileName).string(), layout));
    volumes_.push_back(std::move(file));
    return *volumes_.back();
}

void WorkAreaWriter::addFile(const std::string& fileName, const std::string& content) {
    checkFileName(temporary_, fileName);
    writeFileDurably(fs::path(temporary_) / fileName, content);
}

std::vector<std::string> WorkAreaWriter::commit() {
    if (committed_) {
        throw WorkAreaError(target_, "the work area is in place already");
    }
    for (const auto& volume : volumes_) {
        volume->flush();
    }
    fsyncPath(temporary_);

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
                (fs::path(parent_) / ("." + name_ + ".seisview-old-" + std::to_string(::getpid())))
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
    return lateWarnings;
}

}  // namespace seisview::workarea
