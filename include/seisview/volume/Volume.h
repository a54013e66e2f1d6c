#pragma once
// A seismic volume of float32 samples, samples fastest, then crosslines, then inlines: either a
// read-only view over a memory-mapped work area (opening reads no samples) or samples held in
// memory (tests, kriging output). Indices are 64-bit: volumes pass 2^31 samples.

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace seisview::volume {

class SliceCopy;

class VolumeError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// Dimensions, fastest first.
struct Dims {
    std::int64_t samples = 0;
    std::int64_t crosslines = 0;
    std::int64_t inlines = 0;
    std::uint64_t count() const {
        return static_cast<std::uint64_t>(samples) * static_cast<std::uint64_t>(crosslines) *
               static_cast<std::uint64_t>(inlines);
    }
    /// Whether every size is positive and the bytes of float32 samples fit 63 bits (so that
    /// count() and its byte size do not wrap, whatever a manifest claims).
    bool valid() const;
};

/// Where representations derived from a volume (the ray caster's quantised copy and min-max
/// grid) may be kept between runs, and what says they were built from it: a cache whose key
/// differs is stale.
struct DerivedCache {
    std::string folder;  // made on the first write; may be deleted at any time
    std::string key;     // the source's identity (for a work area: its volume file's size,
                         // modification time, data offset and dimensions)
};

class Volume {
  public:
    Volume() = default;
    /// A volume over samples held in memory; `samples.size()` must be `dims.count()`.
    static Volume fromSamples(const Dims& dims, std::vector<float> samples);
    /// Maps `dims.count()` floats at byte `offset` of `path`, read-only. Reads no samples.
    static Volume mapFile(const std::string& path, std::uint64_t offset, const Dims& dims);

    const Dims& dims() const { return dims_; }
    const float* data() const { return data_; }
    bool isMapped() const { return mapping_ != nullptr; }
    bool empty() const { return data_ == nullptr; }
    /// The mapped file; empty for a volume in memory.
    const std::string& mappedPath() const;

    /// True once a read of a mapped volume found its file truncated (by another program) under
    /// it: the missing pages read as zeros instead of crashing with SIGBUS. An operation over the
    /// samples calls throwIfDamaged() at its end (a window: after each frame it draws) and
    /// reports the error instead of its result.
    bool damaged() const;
    /// Throws VolumeError naming the file: "was truncated while seisview read it (now N bytes,
    /// was M)".
    void throwIfDamaged() const;

    /// Where derived representations of these samples may be cached; none for a volume that
    /// nothing on disk stands behind.
    const std::optional<DerivedCache>& derivedCache() const { return derivedCache_; }
    /// The same samples, with their derived representations cached at `cache`.
    Volume withDerivedCache(DerivedCache cache) const;

    /// The same samples, their crossline and time slices served from `copy` (SliceCopy.h) while
    /// it is whole, from the samples themselves otherwise. `copy` must be of these dims.
    Volume withSliceCopy(std::shared_ptr<const SliceCopy> copy) const;
    /// The slice copy attached, if any (it may have been found damaged since: see
    /// SliceCopy::damaged).
    const std::shared_ptr<const SliceCopy>& sliceCopy() const { return sliceCopy_; }
    /// Whether crossline and time slices are read from a slice copy now.
    bool hasSliceCopy() const;

    std::uint64_t index(std::int64_t sample, std::int64_t crossline,
                        std::int64_t inlineIndex) const {
        return (static_cast<std::uint64_t>(inlineIndex) *
                    static_cast<std::uint64_t>(dims_.crosslines) +
                static_cast<std::uint64_t>(crossline)) *
                   static_cast<std::uint64_t>(dims_.samples) +
               static_cast<std::uint64_t>(sample);
    }
    float at(std::int64_t sample, std::int64_t crossline, std::int64_t inlineIndex) const {
        return data_[index(sample, crossline, inlineIndex)];
    }

    /// While the returned guard lives, a mapped volume reads ahead, for a pass over all of it
    /// (quantising, min-max grids, time slices); the map otherwise reads only the pages asked
    /// for. A volume in memory ignores it.
    class SequentialPass {
      public:
        explicit SequentialPass(const volume::Volume& volume);
        ~SequentialPass();
        SequentialPass(const SequentialPass&) = delete;
        SequentialPass& operator=(const SequentialPass&) = delete;

      private:
        std::shared_ptr<const void> mapping_;
    };

    /// An inline (by index) is contiguous: crosslines x samples, samples fastest. No copy.
    const float* inlineSlice(std::int64_t inlineIndex) const;
    /// A crossline (by index): inlines x samples, samples fastest. Copies only that slice: from
    /// the slice copy where it has one and that reads fewer pages (one run per sample, against
    /// one per inline here).
    std::vector<float> crosslineSlice(std::int64_t crosslineIndex) const;
    /// A time slice (by sample index): inlines x crosslines, crosslines fastest. From the slice
    /// copy where there is one (one plane); from the samples otherwise (every page of them).
    std::vector<float> timeSlice(std::int64_t sampleIndex) const;

  private:
    friend class SequentialPass;
    struct Mapping;
    Dims dims_;
    const float* data_ = nullptr;
    std::shared_ptr<const std::vector<float>> memory_;
    std::shared_ptr<const Mapping> mapping_;
    std::optional<DerivedCache> derivedCache_;
    std::shared_ptr<const SliceCopy> sliceCopy_;
};

}  // namespace seisview::volume
