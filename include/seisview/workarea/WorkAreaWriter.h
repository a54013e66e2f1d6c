#pragma once
// The one atomic work-area writer, shared by conversion, kriging and extraction: everything is
// written into a hidden temporary folder beside the target, flushed, and renamed into place, so a
// crash or a cancel never leaves a half-written work area that looks whole.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkAreaError.h"

namespace seisview::workarea {

class WorkAreaWriter {
  public:
    /// A float32 VTK XML ImageData file in the temporary folder: its whole size reserved up front
    /// (a full disk fails before any sample is written; unwritten samples read as 0), the header
    /// and trailer in place. Samples are written by index from any number of threads at once.
    class VolumeFile {
      public:
        VolumeFile(const VolumeFile&) = delete;
        VolumeFile& operator=(const VolumeFile&) = delete;
        ~VolumeFile();

        /// Writes `count` samples starting at sample index `first` (fastest axis first). Starts
        /// writing them to disk at once, so the final flush does not wait for gigabytes.
        /// Throws WorkAreaError naming the file when the range lies outside the volume.
        void write(std::uint64_t first, const float* samples, std::size_t count);
        /// Waits until every sample written is on disk. commit() does it too; calling it first
        /// lets a caller keep that wait (seconds for a large volume) where it can still cancel.
        void flush();
        /// Replaces the header with `layout`'s, which must have the same data offset, samples
        /// and trailer: the placement, known once the samples are read. Throws WorkAreaError.
        void replaceHeader(const VtiLayout& layout);
        const VtiLayout& layout() const { return layout_; }
        const std::string& path() const { return path_; }

      private:
        friend class WorkAreaWriter;
        VolumeFile(std::string path, VtiLayout layout);

        std::string path_;
        VtiLayout layout_;
        int fd_ = -1;
    };

    /// Checks the target and prepares the temporary folder. `target` must not exist, or be a work
    /// area and `overwrite` set; its parent folder must exist and have `bytesNeeded` free.
    /// Locks the target (an flock'd hidden file beside it, `.NAME.seisview-lock`) for the
    /// writer's life: a second writer of the same target, in this process or another, fails at
    /// once with "another seisview process ... is writing this work area now". With the lock
    /// held, temporary folders of the target are dead writers' and are removed. Throws
    /// WorkAreaError naming the folder.
    WorkAreaWriter(const std::string& target, bool overwrite, std::uint64_t bytesNeeded);
    /// Without commit(), removes the temporary folder and everything in it.
    ~WorkAreaWriter();
    WorkAreaWriter(const WorkAreaWriter&) = delete;
    WorkAreaWriter& operator=(const WorkAreaWriter&) = delete;

    /// The target, absolute and normalised.
    const std::string& targetPath() const { return target_; }
    /// Where the work area is being written until commit().
    const std::string& temporaryPath() const { return temporary_; }
    /// True when the target exists and will be replaced.
    bool replacing() const { return replacing_; }

    /// Creates `fileName` (a name, not a path) in the temporary folder with `layout`. The writer
    /// owns it: the reference lasts as long as the writer, and commit() closes the file.
    VolumeFile& addVolume(const std::string& fileName, const VtiLayout& layout);
    /// Writes a whole small file (the manifest, a mask) named `fileName`, flushed to disk.
    void addFile(const std::string& fileName, const std::string& content);

    /// Flushes every file and the folder, and renames the folder into place (an old work area is
    /// swapped out in one step and removed). Refuses (segy::SegyError naming the file) when a
    /// mapped file, such as the source, was found truncated while the writer lived. Returns
    /// warnings about what happened after the work area was in place (its folder entry not yet
    /// flushed); throws WorkAreaError before that.
    std::vector<std::string> commit();

  private:
    struct TargetLock;
    WorkAreaError asTargets(const WorkAreaError& e, const std::string& fileName) const;
    std::unique_ptr<TargetLock> lock_;
    std::uint64_t truncationsAtStart_ = 0;
    std::string target_;
    std::string parent_;
    std::string name_;
    std::string temporary_;
    bool replacing_ = false;
    bool committed_ = false;
    std::string removeOnExit_;  // the temporary folder, or the old work area once swapped out
    std::vector<std::unique_ptr<VolumeFile>> volumes_;
};

}  // namespace seisview::workarea
