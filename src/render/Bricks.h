#pragma once
// The bricked copy of a volume (docs/formats.md, "The bricked copy"): the 16-bit codes in bricks
// of 64^3 cells, each with the voxels of its far faces (a one-voxel apron) so that trilinear
// interpolation never leaves it, with the min-max grid made in the same pass; and the bounded
// cache through which the ray caster reads them, so that level 0 of a survey whose whole copy
// does not fit the memory budget still renders, from the bricks its rays reach. Internal to the
// render layer.

#include <algorithm>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "MinMaxGrid.h"
#include "seisview/render/QuantizedVolume.h"
#include "seisview/volume/Volume.h"

namespace seisview::render::detail {

/// Cells along each axis of a brick: a multiple of every min-max block size, so that each block
/// lies in one brick.
constexpr std::int64_t kBrickCells = 64;

/// Where each brick lies. Brick (bx, by, bz) holds the voxels bx * 64 .. bx * 64 + 64 along the
/// samples (those inside the volume; the others are zero and never read), and so on; bricks are
/// numbered samples fastest. Every brick has the same size, so that its place in a file is its
/// number times that size.
struct BrickLayout {
    std::int64_t n[3] = {1, 1, 1};       // the volume's voxels along each axis
    std::int64_t bricks[3] = {1, 1, 1};  // bricks along each axis
    std::int64_t stored[3] = {1, 1, 1};  // voxels a brick holds along each axis: min(n, 65)

    explicit BrickLayout(const volume::Dims& dims);
    std::int64_t count() const { return bricks[0] * bricks[1] * bricks[2]; }
    /// Codes a brick takes, with the zeroed padding the runs' pair reads need after the last.
    std::uint64_t codesPerBrick() const;
    std::int64_t index(std::int64_t bx, std::int64_t by, std::int64_t bz) const {
        return (bz * bricks[1] + by) * bricks[0] + bx;
    }
    /// The brick holding the cell whose lower voxel is `cell` along `axis`.
    std::int64_t brickOf(int axis, std::int64_t cell) const {
        const std::int64_t b = cell / kBrickCells;
        return b < bricks[axis] ? b : bricks[axis] - 1;
    }
};

/// Brick `index`'s codes (layout.codesPerBrick() of them) from the volume's samples, quantised
/// exactly as QuantizedVolume quantises them with `mapping`.
void makeBrick(const volume::Volume& volume, const CodeMapping& mapping, const BrickLayout& layout,
               std::int64_t index, std::uint16_t* out);
/// Reduces brick `index`'s codes into the blocks of `grid` (of block size dividing 64) that lie
/// in it: the ranges reduceCodes gives from the whole copy.
void reduceBrick(const std::uint16_t* codes, const BrickLayout& layout, std::int64_t index,
                 MinMaxGrid& grid);

/// Whether a volume of `dims` is bricked: a fast run's positions hold it (fewer than 2^15 voxels
/// along every axis), as the bricked walk needs.
bool brickable(const volume::Dims& dims);

/// The bricked copy's file in a volume's derived cache, and what it holds: the mapping, each
/// brick's checksum, and where the bricks begin.
struct BrickFile {
    std::string path;
    CodeMapping mapping;
    std::vector<std::uint64_t> checksums;  // a brick
    std::uint64_t dataOffset = 0;
    std::uint64_t brickBytes = 0;
};
std::string brickFileName(const std::string& cacheFolder);
/// The bricked copy in `file` when it holds one for this key and shape (its header and table of
/// checksums whole); nothing where it is missing, stale or damaged. Bricks are checked as read.
std::unique_ptr<BrickFile> openBrickFile(const std::string& file, const std::string& key,
                                         const volume::Dims& dims);

/// Makes every brick of `volume` with `mapping` (on the pool's threads, bricks of one slab of
/// inlines at a time so that a mapped volume is read front to back) and reduces them into
/// `grid` (the 8-voxel grid, mapping set). With a non-empty `file`, writes them there through a
/// temporary file renamed into place, and returns what openBrickFile would; else null. Progress
/// and cancel (QuantizationCancelled, nothing left) as for the quantised copy.
std::unique_ptr<BrickFile> makeBricks(const volume::Volume& volume, const CodeMapping& mapping,
                                      const std::string& file, const std::string& key,
                                      MinMaxGrid& grid, ThreadPool& pool,
                                      const QuantizeProgress& progress);

/// The bricks a render reads, at most `capacity` bytes of them held (and those in use beyond
/// it): the least recently used are let go. A brick is read from the bricked file where there
/// is one and it passes its checksum, else made from the volume's samples, the same codes.
/// Thread-safe.
class BrickCache {
  public:
    BrickCache(volume::Volume volume, CodeMapping mapping, std::unique_ptr<BrickFile> file,
               std::uint64_t capacity);
    ~BrickCache();
    BrickCache(const BrickCache&) = delete;
    BrickCache& operator=(const BrickCache&) = delete;

    const BrickLayout& layout() const { return layout_; }
    const CodeMapping& mapping() const { return mapping_; }
    bool hasFile() const { return file_ != nullptr; }
    std::uint64_t brickBytes() const { return layout_.codesPerBrick() * sizeof(std::uint16_t); }

    /// Brick `index`'s codes, loaded where they are not held; valid until release(index).
    const std::uint16_t* acquire(std::int64_t index);
    void release(std::int64_t index);
    void setCapacity(std::uint64_t bytes);
    std::uint64_t capacity() const;

    struct Counts {
        std::uint64_t loads = 0;      // bricks read or made
        std::uint64_t fromFile = 0;   // of them read from the bricked file
        std::uint64_t damaged = 0;    // read, failed their checksum, made again
        std::uint64_t evictions = 0;  // let go for others
        std::uint64_t heldBytes = 0;  // now
        std::uint64_t capacity = 0;
    };
    Counts counts() const;

  private:
    struct Entry;
    struct Slab {
        void* data;
        std::uint64_t bytes;
    };
    static constexpr std::uint64_t kSlabBytes = std::uint64_t{64} << 20;
    void load(std::int64_t index, std::uint16_t* out);
    void evictOverCapacity();   // with mutex_ held
    std::uint16_t* takeSlot();  // with mutex_ held
    std::uint64_t slotBytes() const;

    volume::Volume volume_;
    CodeMapping mapping_;
    BrickLayout layout_;
    std::unique_ptr<BrickFile> file_;
    int fd_ = -1;
    mutable std::mutex mutex_;
    std::condition_variable loaded_;
    std::vector<std::unique_ptr<Entry>> entries_;  // made on first use
    std::list<std::int64_t> unused_;               // held but not in use, least recent first
    std::vector<Slab> slabs_;                      // the bricks' memory, never given back
    std::vector<std::uint16_t*> free_;             // slots of the slabs no brick holds
    Counts counts_;
};

/// A worker's hold on the bricks it read last: a ray's runs and the next rays of its tile keep
/// to a few bricks, which it takes again without the cache's lock (a lock at every brick a run
/// passed into made a frame three times slower). Held bricks stay in memory; the hold lets go
/// of the least recently used beyond kHeld, and of all when it goes.
class BrickHold {
  public:
    static constexpr int kHeld = 32;

    /// Holds at most `most` bricks (1 .. kHeld): a share of the cache's capacity.
    BrickHold(BrickCache* cache, int most) : cache_(cache), most_(std::clamp(most, 1, kHeld)) {}
    ~BrickHold() {
        for (int i = 0; i < count_; ++i) {
            cache_->release(held_[i].index);
        }
    }
    BrickHold(const BrickHold&) = delete;
    BrickHold& operator=(const BrickHold&) = delete;

    const std::uint16_t* get(std::int64_t index) {
        ++clock_;
        int oldest = 0;
        for (int i = 0; i < count_; ++i) {
            if (held_[i].index == index) {
                held_[i].used = clock_;
                return held_[i].codes;
            }
            if (held_[i].used < held_[oldest].used) {
                oldest = i;
            }
        }
        // Taken before a slot is given up or counted: an acquire that throws leaves the hold
        // as it was.
        const std::uint16_t* codes = cache_->acquire(index);
        int slot = oldest;
        if (count_ < most_) {
            slot = count_++;
        } else {
            cache_->release(held_[slot].index);
        }
        held_[slot] = {index, codes, clock_};
        return codes;
    }

  private:
    struct Held {
        std::int64_t index = -1;
        const std::uint16_t* codes = nullptr;
        std::uint64_t used = 0;
    };
    BrickCache* cache_;
    int most_;
    Held held_[kHeld];
    int count_ = 0;
    std::uint64_t clock_ = 0;
};

}  // namespace seisview::render::detail
