#pragma once
// seisview's improved CPU ray caster (DESIGN.md, "The improved ray caster"): no shading;
// interpolate, then classify; fixed-point trilinear interpolation of a quantised copy; front-to-
// back compositing with early ray termination; rays that leap over blocks of a min-max grid whose
// values are all transparent. Image tiles are scheduled dynamically on a persistent thread pool.

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "seisview/render/QuantizedVolume.h"
#include "seisview/render/Reference.h"
#include "seisview/render/ThreadPool.h"

namespace seisview::render {

namespace detail {
struct MinMaxGrid;       // src/render/MinMaxGrid.h
struct Classification;   // src/render/Classification.h
struct IntervalContext;  // src/render/IntervalIterator.h
class BrickCache;        // src/render/Bricks.h
struct BrickFile;
}  // namespace detail

struct RenderOptions {
    double sampleDistance = 0.0;       // world units along the ray; 0: half the smallest spacing
    double imageSampleDistance = 1.0;  // >= 1: one ray per this many pixels, filled in between
    double terminationOpacity = 0.99;  // a ray ends when its opacity reaches this
    /// Of the min-max grid, in voxels (at least 2). 0, the default: chosen for the sample
    /// distance and the transfer function from 8, 16, 32 and 64, the one of least expected
    /// cost: smaller blocks leave more of a ray's path transparent to leap, larger ones take
    /// fewer steps from block to block, which long steps feel most.
    int blockSize = 0;
    Quantization quantization = Quantization::Bits16;
    bool emptySpaceSkipping = true;
    /// Renders only the part of the volume inside this box (VTK's sub-volume cropping): rays
    /// start and end on its faces. No copy, no new quantisation or min-max grid.
    std::optional<IndexBox> crop;
    /// Keeps the part of the volume outside `crop` instead (VTK's cropping region flags
    /// 0x7ffdfff: every region but the centre): a ray crossing the box is walked before it and
    /// after it, the gap adding nothing.
    bool cropInverted = false;
    /// Keeps only what lies on the kept side of every plane (see ClipPlane), as VTK's mappers do
    /// their clipping planes. Like the crop, each ray's entry and exit move: the empty-space
    /// skipping and early termination work inside the clip as without it.
    std::vector<ClipPlane> clipPlanes;
    /// Of detail: 0 samples the volume itself, L > 0 the level 2^L times coarser along each axis
    /// (RayCaster::levelCount; beyond the last, the last). A level not made yet is made on first
    /// use for a volume of up to 2^24 samples (a fraction of a second); a larger volume's frame
    /// takes the coarsest level made so far instead (prepareLevels makes them in the background).
    /// The sample distance, the crop and the clip planes keep their meaning: a given sample
    /// distance is scaled with the level's spacing, a crop is converted to its indices, planes are
    /// world.
    int level = 0;
    /// With fewer rays than pixels: true, the default, returns the width x height image filled
    /// in bilinearly between the rays; false returns the rays' own image, one pixel a ray
    /// (ceil(width / imageSampleDistance) x ceil(height / ...)), ray (i, j) through the point
    /// ((i + 0.5) d, (j + 0.5) d) pixels from the image's corner (d = imageSampleDistance), for a
    /// display that fills in between them itself.
    bool fillBetweenRays = true;
};

/// Fixed-point trilinear weights: 16 fraction bits, w0 + w1 = 2^16 exactly.
constexpr int kFractionBits = 16;
constexpr std::int64_t kOne = std::int64_t{1} << kFractionBits;

/// The fixed-point position of index coordinate `p` on an axis of `n` voxels: the voxel below and
/// the weight of the one above, rounded to nearest. Positions are computed from the ray's start
/// for every sample, so they do not drift along the ray.
struct AxisPosition {
    std::int64_t index;
    std::int64_t weight;  // 0 .. 2^16
};
AxisPosition fixedPosition(double p, std::int64_t n);

class RayCaster {
  public:
    RayCaster(volume::Volume volume, Placement placement, unsigned threads = 0);
    ~RayCaster();
    RayCaster(const RayCaster&) = delete;
    RayCaster& operator=(const RayCaster&) = delete;

    const volume::Volume& volume() const { return volume_; }
    const Placement& placement() const { return placement_; }

    Image render(const Camera& camera, const TransferFunction& transfer, int width, int height,
                 const RenderOptions& options = {}, const DepthImage* depth = nullptr,
                 RenderReport* report = nullptr);
    /// Gives back an image a frame returned, for the next frames to draw into: new memory faults
    /// in a page at a time, about 50 ms for the 16 MB of a 1024^2 frame on a virtual machine.
    /// Keeps at most a few; their pixels are overwritten.
    void recycle(Image&& image);

    /// The level of detail for frames while the camera moves: from the still settings and the
    /// seconds the last still frame took, settings expected to fit in `budgetSeconds`. Longer
    /// steps first (up to three times the still sample distance: opacity correction keeps the
    /// colours; a frame's cost falls as about the 0.45th power of the steps' length), then fewer
    /// rays (up to one every 4 pixels, filled in between: the image blurs; the cost falls as
    /// about the 1.5th power of their spacing), then coarser levels (each half the cost). The
    /// still settings where they already fit.
    /// `plannedSeconds`, where given, receives the time these settings are expected to take (the
    /// still time over the work they save, by that model), for a caller that corrects it.
    RenderOptions interactiveOptions(const RenderOptions& still, double stillSeconds,
                                     double budgetSeconds, double* plannedSeconds = nullptr) const;

    /// The memory the quantised copies may take, this volume's and its levels' together:
    /// a frame at a level whose copy (with the coarser levels' copies) would not fit renders
    /// the finest level that does, so that a survey larger than memory renders from its levels
    /// (RenderReport::level says which). Defaults to defaultMemoryBudget().
    void setMemoryBudget(std::uint64_t bytes);
    std::uint64_t memoryBudget() const;
    /// A quarter of the machine's physical memory.
    static std::uint64_t defaultMemoryBudget();
    /// The finest level (0 .. levelCount()) whose quantised copy of these bits, with those of
    /// the coarser levels, fits the memory budget; levelCount() where none does, 0 for Float
    /// (which reads the samples, mapped, without a copy). 0 too where the volume's own 16-bit
    /// copy does not fit but its bricked copy is prepared (prepareBricks) and the coarser
    /// levels' copies leave room for bricks: frames at level 0 then read the bricks their rays
    /// reach through a cache of what the budget leaves.
    int finestLevelInBudget(Quantization quantization) const;
    /// Makes the bricked copy of the volume (16-bit codes in bricks of 64^3 cells with a
    /// one-voxel apron, and the min-max grid from them; docs/formats.md, "The bricked copy"),
    /// or opens the one its derived cache keeps: two passes over the samples to make, a read of
    /// its header to open. Progress and cancel as for the quantised copy. Nothing for a volume
    /// of 2^15 voxels or more along an axis. Safe on another thread than render's.
    void prepareBricks(const QuantizeProgress& progress = {});
    /// Where the derived cache keeps the bricked copy; empty without one.
    std::string brickCacheFile() const;
    /// Why level 0's frames would not read a bricked copy, empty where they would: the volume's
    /// own copy fits the budget, an axis has 2^15 voxels or more, or the levels' copies leave
    /// the budget less than two bricks. prepareBricks makes none then.
    std::string whyNoBricks() const;
    /// What the bricked copy's cache has read and holds (all zero before prepareBricks).
    struct BrickCounts {
        std::uint64_t bricks = 0;         // of the volume
        std::uint64_t loads = 0;          // bricks read or made for frames
        std::uint64_t fromFile = 0;       // of them read from the bricked copy's file
        std::uint64_t damaged = 0;        // read, failed their checksum, made from the samples
        std::uint64_t evictions = 0;      // let go for others
        std::uint64_t heldBytes = 0;      // now
        std::uint64_t capacityBytes = 0;  // what the memory budget leaves them
    };
    BrickCounts brickCounts() const;
    /// The bytes of the quantised copies held now, this volume's and its levels'.
    std::uint64_t quantizedBytes() const;
    /// How many coarser levels of detail the volume has (each about half the last along every
    /// axis, down to about 32 samples; none for a volume that small already).
    int levelCount() const;
    /// The coarsest level whose voxels, seen at the part of the volume nearest the camera,
    /// span at most `pixelsPerVoxel` pixels of a width x height image: what still frames can
    /// take without visible loss. 0 where even the volume's own voxels are larger.
    int levelForScreen(const Camera& camera, int width, int height,
                       double pixelsPerVoxel = 0.5) const;

    /// The quantised copy, made on first use and kept (`progress`: see QuantizeProgress; a
    /// cancelled copy is not kept). Where the volume has a derived cache (a work area's), the
    /// copy is read from it when it is current, else made and written there on a thread of its
    /// own while rendering goes on.
    const QuantizedVolume& quantized(int bits, const QuantizeProgress& progress = {});
    /// Waits for the writes to the derived cache under way, the levels' too (the destructor
    /// waits too).
    void finishCacheWrites();
    /// Why the last finished write to the volume's derived cache failed (the copy is used all
    /// the same); empty where none did.
    std::string cacheProblem() const;
    /// Makes now what the first render with these settings would: the quantised copy (with
    /// progress and cancel) and the min-max grid, of the volume or, where its copy does not fit
    /// the memory budget, of the finest level whose copy does (and the levels on the way).
    /// Safe on another thread than render's.
    void prepare(Quantization quantization, int blockSize, const QuantizeProgress& progress = {});
    /// Makes the levels of detail up to `level` (at most levelCount()) and the quantised
    /// copies and grids of those within the memory budget, as interactive frames would on first
    /// use. Where the volume has a derived cache, each level's samples are read from it when
    /// current (then mapped, not held in memory), else made and written there; its copies and
    /// grids are cached beside them (docs/formats.md).
    void prepareLevels(int level, Quantization quantization, int blockSize,
                       const QuantizeProgress& progress = {});
    /// What a window prepares before its frames need it, with one progress over all of it:
    /// prepare's copy and grid, and every level of detail (prepareLevels up to levelCount()).
    void prepareAll(Quantization quantization, int blockSize,
                    const QuantizeProgress& progress = {});
    /// Where the volume's derived cache keeps the quantised copy of these bits and the min-max
    /// grid of these settings (blockSize 0: the fine grid prepare makes); empty without one.
    std::string quantizedCacheFile(int bits) const;
    std::string gridCacheFile(Quantization quantization, int blockSize) const;
    /// Where the derived cache keeps level `level`'s samples; empty without one.
    std::string levelCacheFile(int level) const;

  private:
    /// The frame at level 0 of this caster; its images from `spares` (the top caster's).
    Image renderLevel(const Camera& camera, const TransferFunction& transfer, int width, int height,
                      const RenderOptions& options, const DepthImage* depth, RenderReport* report,
                      RayCaster& spares);
    /// A width x height image whose pixels the caller writes every one of: a spare's memory
    /// where one is large enough.
    Image spareImage(int width, int height);
    /// The grid a frame walks (the block size chosen, see RenderOptions::blockSize) with its
    /// transparent blocks for this classification: the last frame's where only the colours or
    /// the camera changed (which blocks are transparent depends only on which table entries
    /// are), since finding them takes milliseconds on one thread for a 512^3 volume.
    /// `asked` is the grid of the options' block size (the fine one for 0), which the table was
    /// classified with; for 0 the block size is chosen for the steps, `stepVoxels` (the sample
    /// distance over the smallest spacing). One context a block size is kept.
    std::shared_ptr<const detail::IntervalContext> intervalContext(
        Quantization quantization, const detail::MinMaxGrid& asked, const RenderOptions& options,
        const detail::Classification& table, double stepVoxels);

    /// The min-max grid of this block size for the quantisation's codes, made on first use and
    /// kept (read from and written to the derived cache where the volume has one).
    const detail::MinMaxGrid& grid(Quantization quantization, int blockSize);

    /// The ray caster of level `level` (1 .. levelCount()), made from the one before on first
    /// use; `progress` as for the quantised copy.
    RayCaster& levelCaster(int level, const QuantizeProgress& progress = {});

    /// finestLevelInBudget without the bricked copy: by the quantised copies alone.
    int finestCopyInBudget(Quantization quantization) const;
    /// The bytes of the quantised copy of each level, 0 .. levelCount(), with their padding.
    std::vector<std::uint64_t> copyBytes(Quantization quantization) const;
    /// Whether the volume's own copy of this quantisation fits the budget with its levels'.
    bool ownCopyFits(Quantization quantization) const;
    /// The budget less the copies of levels 1, 2, ...: what the bricks may take.
    std::uint64_t brickCapacity() const;
    /// Whether that leaves two bricks (the workers hold the bricks they read beyond it).
    bool roomForBricks() const;
    /// The bricked copy where it is prepared and level 0's frames read it (the volume's own
    /// 16-bit copy does not fit the budget, the coarser levels' leave room); else null.
    std::shared_ptr<detail::BrickCache> frameBricks(Quantization quantization) const;
    /// Opens the bricked copy a derived cache keeps, once per caster: a frame never makes it.
    void openCachedBricks();
    /// The bricked copy and its grid from the derived cache, installed; false where missing,
    /// stale or damaged.
    bool openBricks();
    void installBricks(const CodeMapping& mapping, std::unique_ptr<detail::BrickFile> file,
                       std::unique_ptr<detail::MinMaxGrid> fine);

    volume::Volume volume_;
    Placement placement_;
    unsigned threads_;
    std::atomic<std::uint64_t> memoryBudget_;
    ThreadPool pool_;
    mutable std::mutex levelsMutex_;
    std::vector<std::unique_ptr<RayCaster>> levels_;  // levels 1, 2, ...
    mutable std::mutex cacheMutex_;
    std::mutex writerMutex_;
    std::thread cacheWriter_;
    mutable std::mutex problemMutex_;
    std::string cacheProblem_;
    std::map<int, std::unique_ptr<QuantizedVolume>> quantized_;
    std::map<std::pair<int, int>, std::unique_ptr<detail::MinMaxGrid>> grids_;
    std::mutex bricksMaking_;  // held while the bricked copy is made or opened
    mutable std::mutex bricksMutex_;
    std::shared_ptr<detail::BrickCache> bricks_;
    std::atomic<bool> bricksLooked_{false};  // openCachedBricks has run
    std::mutex sparesMutex_;
    std::vector<std::vector<float>> spares_;  // recycle()
    // What decides which blocks of a grid are transparent: its codes and the table's
    // transparent entries.
    struct TableKey {
        Quantization quantization = Quantization::Bits16;
        bool skipping = true;
        int shift = 0;
        std::vector<std::uint32_t> opaqueBefore;  // Classification::opaqueBefore
        bool operator==(const TableKey& o) const {
            return quantization == o.quantization && skipping == o.skipping && shift == o.shift &&
                   opaqueBefore == o.opaqueBefore;
        }
    };
    struct CachedContext {
        const detail::MinMaxGrid* grid = nullptr;
        TableKey table;
        std::shared_ptr<const detail::IntervalContext> context;
    };
    std::mutex contextMutex_;
    std::vector<CachedContext> contexts_;  // the most recently used first
    struct SizeTransparency {
        std::vector<std::uint8_t> transparent;  // detail::transparentBlocks of that size's grid
        double share = 0.0;                     // of its blocks
    };
    TableKey blockSizesKey_;                    // the table of blockSizes_
    std::vector<SizeTransparency> blockSizes_;  // each size chosen from, in kBlockSizes' order
};

}  // namespace seisview::render
