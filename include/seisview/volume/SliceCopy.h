#pragma once
// The slice copy: a time-major copy of a volume's float32 samples in its derived cache, so that
// a time slice reads one contiguous plane and a crossline one run per sample instead of touching
// every page of the volume (docs/formats.md, "The slice copy"). Exact: the same floats, bit for
// bit. Each run carries its own checksum, verified whenever it is read, so no slice is served
// from a damaged copy and a read touches only the bytes of its own runs.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "seisview/volume/Volume.h"

namespace seisview::volume {

/// The slice copy's file in a volume's derived cache folder.
constexpr const char* kSliceCopyName = "slices-float32.bin";

/// Fraction done in [0, 1]; returning false cancels (SliceCopyCancelled, nothing left on disk).
using SliceCopyProgress = std::function<bool(double)>;

class SliceCopyCancelled : public VolumeError {
  public:
    SliceCopyCancelled() : VolumeError("the slice copy was cancelled") {}
};

class SliceCopy {
  public:
    /// The copy in `file` when it was made from a volume of `dims` with this key (its header
    /// read and checked, nothing else); null where the file is missing, stale (another key or
    /// shape, or a size that does not fit them) or no slice copy this seisview writes.
    static std::shared_ptr<const SliceCopy> open(const std::string& file, const std::string& key,
                                                 const Dims& dims);
    /// Writes the copy of `volume` to `file` (its folder made where missing) through a temporary
    /// file renamed into place; a cancel or an error, or a volume cut short meanwhile
    /// (VolumeError), leaves no file. Reads the volume once: in blocks of whole crosslines (of
    /// every inline and sample) of up to `blockBytes` (256 MiB; a smaller one for tests), each
    /// block's runs written whole at their places in the file.
    static void build(const Volume& volume, const std::string& file, const std::string& key,
                      const SliceCopyProgress& progress = {},
                      std::uint64_t blockBytes = std::uint64_t{256} << 20);

    ~SliceCopy();
    SliceCopy(const SliceCopy&) = delete;
    SliceCopy& operator=(const SliceCopy&) = delete;

    const std::string& path() const { return path_; }
    const Dims& dims() const { return dims_; }
    /// The bytes of one run (a crossline of one sample: its inlines' floats and a checksum).
    std::uint64_t runBytes() const { return runBytes_; }
    /// Reads every run and checks its checksum: false where any differs (the copy is then
    /// damaged()). Progress and cancel as for build.
    bool verify(const SliceCopyProgress& progress = {}) const;

    /// The time slice at `sample` into `out` (inlines x crosslines, crosslines fastest, as
    /// Volume::timeSlice): one read of its plane. False, `out` undefined, where a run's checksum
    /// differs or the file cannot be read: the copy is damaged from then on.
    bool timeSlice(std::int64_t sample, float* out) const;
    /// The crossline at `crossline` into `out` (inlines x samples, samples fastest, as
    /// Volume::crosslineSlice): one run read per sample. False as for timeSlice.
    bool crosslineSlice(std::int64_t crossline, float* out) const;
    /// Whether a read found the copy damaged; such a copy serves no more slices.
    bool damaged() const { return damaged_.load(std::memory_order_relaxed); }

  private:
    SliceCopy() = default;
    bool readRuns(std::uint64_t firstRun, std::uint64_t runs, unsigned char* buffer) const;
    bool runIntact(std::uint64_t run, const unsigned char* bytes) const;

    std::string path_;
    Dims dims_;
    int fd_ = -1;
    std::uint64_t headerBytes_ = 0;
    std::uint64_t runBytes_ = 0;
    mutable std::atomic<bool> damaged_{false};
};

/// What prepareSliceCopy found and did.
struct SliceCopyStatus {
    bool built = false;  // false: the copy on disk was current and whole
    std::string reason;  // why it was built: "missing", "stale", "damaged"; empty when current
    std::string path;
};

/// Makes the slice copy of `volume` in its derived cache current: the copy on disk, when its
/// key and shape are the volume's, is read whole to check every run; one that is missing, stale
/// or damaged is built again. Throws VolumeError for a volume without a derived cache or one cut
/// short while it was read (nothing is then written), SliceCopyCancelled, or std::runtime_error
/// naming the file where it cannot be written.
/// `progress` goes once from 0 to 1 over the check and the build.
SliceCopyStatus prepareSliceCopy(const Volume& volume, const SliceCopyProgress& progress = {});

/// The volume with its slice copy attached when its derived cache holds a current one (only the
/// copy's header is read); the volume as it is otherwise.
Volume withCurrentSliceCopy(const Volume& volume);

}  // namespace seisview::volume
