#include "seisview/render/RayCaster.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include "Bricks.h"
#include "Classification.h"
#include "ClipIntervals.h"
#include "IntervalIterator.h"
#include "LevelCache.h"
#include "Levels.h"
#include "MinMaxGrid.h"
#include "RayRun.h"
#include "Upsample.h"

namespace seisview::render {
namespace {

// A tile's rays read the cache lines around their paths; a line holds a run of samples along
// the volume's fastest axis, so a tile long along that axis's direction in the image uses the
// lines it reads more fully before another tile reads them again. Typical 256^3 frames, against
// 16x16 tiles: 8x128 along the axis 7-13 % faster at 1024^2 and 512^2, 32x8 across it 10 %
// slower (8x32 along it: 5 %). Square tiles where the axis runs mostly along the rays.
constexpr int kTileSquare = 16;
constexpr int kTileLong = 128;
constexpr int kTileShort = 8;

constexpr int kFineBlock = 8;
// Of a bricked copy's making, the pass that finds the range (the other makes the bricks).
constexpr double kMappingShare = 0.4;
// The least room for bricks in which level 0's frames read them.
constexpr std::uint64_t kFewestBricks = 2;
// The block sizes the renderer chooses from (RenderOptions::blockSize 0), for each frame the one
// of least expected cost per voxel of a ray's path: the samples it takes in blocks that are not
// transparent, (1 - transparent share) / step (in voxels), and the steps from block to block,
// kBlockStepCost / block, in samples. Fitted on the benchmark's 256^3 survey at 512^2 (typical
// and sparse functions, steps of 0.5, 1 and 1.5 voxels, blocks of 8 to 32 and none), whose best
// block it picks in each case within the noise: the sparse function 8^3 at half-voxel steps and
// 16^3 at 1.5 voxels, the typical one 32^3 and up at 1.5 voxels (a quarter faster than 8^3).
constexpr int kBlockSizes[] = {8, 16, 32, 64};
constexpr double kBlockStepCost = 2.8;
// Interval contexts kept: one a block size, so that still and interactive frames (whose grids
// may differ, and an interactive frame's with its steps) find theirs as the camera stops and
// moves. A coarse grid's context is small.
constexpr std::size_t kContextsKept = std::size(kBlockSizes);

// What each step of preparing levels 1 .. last weighs, for one progress over them: the samples
// it reads (a level's making reads the finer level, its quantising and grid its own samples).
std::vector<double> levelWeights(volume::Dims d, int last) {
    std::vector<double> weights;
    for (int l = 1; l <= last; ++l) {
        const double finer = static_cast<double>(d.count());
        d = detail::coarserDims(d);
        weights.push_back(finer);
        weights.push_back(static_cast<double>(d.count()));
    }
    return weights;
}

// A cached copy's check as it is read, reported over the first kCheckShare of its step and
// remembered in `reached`: a copy made instead of one that failed its check goes on from there
// (the bar never moves back, and still moves while the copy is made); one that passed ends the
// step (finishStep). Reading a copy takes about a quarter of the time making it does.
constexpr double kCheckShare = 0.25;

QuantizeProgress checkProgress(const QuantizeProgress& progress, double& reached) {
    if (!progress) {
        return {};
    }
    return [&progress, &reached](double f) {
        reached = kCheckShare * f;
        return progress(reached);
    };
}

// The end of a step whose last reports may have fallen short of it (a cache read that passed
// its check, steps that report nothing): nothing is left to cancel.
void finishStep(const QuantizeProgress& progress) {
    if (progress) {
        (void)progress(1.0);
    }
}

// The levels of detail end at the first whose largest axis is at most this many samples.
constexpr std::int64_t kCoarsestLevelSize = 32;

// The interactive frames' cost model (interactiveOptions), fitted to the window's default view of
// a 512^3 survey at 800 x 600 on the 2-core VM (docs/performance.md): a frame's time falls as
// the steps' length to this power (three times the steps, in blocks grown with them: 1.6 times
// faster) ...
constexpr double kStepCostExponent = 0.45;
// ... and as the spacing of the rays to this one (half as many each way: 2.8 times faster).
constexpr double kRayCostExponent = 1.5;
constexpr double kLongestSteps = 3.0;  // times the still frame's sample distance
constexpr double kFewestRays = 4.0;    // the most pixels between rays
// Up to this many samples a frame makes the level it asks for (a fraction of a second); beyond,
// it waits for prepareLevels rather than freeze the window.
constexpr std::uint64_t kLevelsMadeInFrame = std::uint64_t{1} << 24;

double smallestSpacing(const Placement& placement) {
    return std::min({placement.spacing.x, placement.spacing.y, placement.spacing.z});
}

}  // namespace

AxisPosition fixedPosition(double p, std::int64_t n) {
    if (n <= 1) {
        return {0, 0};
    }
    const double clamped = std::clamp(p, 0.0, static_cast<double>(n - 1));
    const auto fixed = static_cast<std::int64_t>(clamped * static_cast<double>(kOne) + 0.5);
    std::int64_t index = fixed >> kFractionBits;
    std::int64_t weight = fixed & (kOne - 1);
    if (index >= n - 1) {  // the last voxel: interpolate towards it from the one before
        index = n - 2;
        weight = kOne;
    }
    return {index, weight};
}

RayCaster::RayCaster(volume::Volume volume, Placement placement, unsigned threads)
    : volume_(std::move(volume)),
      placement_(placement),
      threads_(threads),
      memoryBudget_(defaultMemoryBudget()),
      pool_(threads) {
    if (volume_.empty()) {
        throw std::invalid_argument("nothing to render: the volume is empty");
    }
    for (int a = 0; a < 3; ++a) {
        if (!(placement_.spacing[a] > 0.0)) {
            throw std::invalid_argument("voxel spacing must be positive");
        }
    }
}

RayCaster::~RayCaster() {
    finishCacheWrites();
}

void RayCaster::finishCacheWrites() {
    {
        const std::lock_guard<std::mutex> lock(writerMutex_);
        if (cacheWriter_.joinable()) {
            cacheWriter_.join();
        }
    }
    const std::lock_guard<std::mutex> lock(levelsMutex_);
    for (const auto& level : levels_) {
        level->finishCacheWrites();
    }
}

RenderOptions RayCaster::interactiveOptions(const RenderOptions& still, double stillSeconds,
                                            double budgetSeconds, double* plannedSeconds) const {
    RenderOptions fast = still;
    if (plannedSeconds != nullptr) {
        *plannedSeconds = stillSeconds;
    }
    if (!(stillSeconds > budgetSeconds) || !(budgetSeconds > 0.0)) {
        return fast;
    }
    double speedup = stillSeconds / budgetSeconds;
    // Longer steps first: opacity correction keeps the colours, and in the window's default
    // view three times the still steps lost 0.1 dB where the rays that save as much lost 2 dB
    // (docs/performance.md). A frame's cost falls only as a small power of the steps' length,
    // most of it being per ray.
    const double longerSteps =
        std::clamp(std::pow(speedup, 1.0 / kStepCostExponent), 1.0, kLongestSteps);
    speedup /= std::pow(longerSteps, kStepCostExponent);
    // Then fewer rays (the image only blurs), up to kFewestRays times fewer each way; a frame
    // costs less than their count: rays farther apart share fewer cache lines.
    const double stillRays = std::max(1.0, still.imageSampleDistance);
    const double fewerRays = std::clamp(std::pow(speedup, 1.0 / kRayCostExponent), 1.0,
                                        std::max(1.0, kFewestRays / stillRays));
    speedup /= std::pow(fewerRays, kRayCostExponent);
    fast.imageSampleDistance = stillRays * fewerRays;
    // Only then coarser levels: each halves the samples a ray takes and the data it reads is an
    // eighth, but what a steep transfer function shows of a coarser volume differs the most
    // (docs/performance.md): for surveys too large for the rest to do.
    int level = still.level;
    const int levels = levelCount();
    while (speedup > 1.0 + 1e-9 && level < levels) {  // not for rounding's sake
        ++level;
        speedup /= 2.0;
    }
    fast.level = level;
    const double stillStep =
        still.sampleDistance > 0.0 ? still.sampleDistance : 0.5 * smallestSpacing(placement_);
    fast.sampleDistance = stillStep * longerSteps;
    if (plannedSeconds != nullptr) {
        const double saved = std::pow(longerSteps, kStepCostExponent) *
                             std::pow(fewerRays, kRayCostExponent) *
                             std::pow(2.0, level - still.level);
        *plannedSeconds = stillSeconds / saved;
    }
    return fast;
}

int RayCaster::levelCount() const {
    volume::Dims d = volume_.dims();
    int count = 0;
    while (std::max({d.samples, d.crosslines, d.inlines}) > kCoarsestLevelSize) {
        d = detail::coarserDims(d);
        ++count;
    }
    return count;
}

int RayCaster::levelForScreen(const Camera& camera, int width, int height,
                              double pixelsPerVoxel) const {
    (void)width;
    const volume::Dims& d = volume_.dims();
    // World units a pixel spans at the volume's nearest point (the view angle is vertical).
    const Vec3 lo = placement_.origin;
    const Vec3 hi{lo.x + placement_.spacing.x * static_cast<double>(d.samples - 1),
                  lo.y + placement_.spacing.y * static_cast<double>(d.crosslines - 1),
                  lo.z + placement_.spacing.z * static_cast<double>(d.inlines - 1)};
    double worldPerPixel = 0.0;
    if (camera.parallel) {
        worldPerPixel = 2.0 * camera.parallelScale / height;
    } else {
        const Vec3 nearest{std::clamp(camera.position.x, lo.x, hi.x),
                           std::clamp(camera.position.y, lo.y, hi.y),
                           std::clamp(camera.position.z, lo.z, hi.z)};
        const Vec3 forward = normalized(camera.focalPoint - camera.position);
        const double depth = dot(nearest - camera.position, forward);
        if (!(depth > 0.0)) {
            return 0;  // the camera is inside the volume: its voxels are as large as they come
        }
        const double pi = std::acos(-1.0);
        worldPerPixel = 2.0 * depth * std::tan(camera.viewAngleDeg * pi / 360.0) / height;
    }
    if (!(worldPerPixel > 0.0) || !std::isfinite(worldPerPixel)) {
        return 0;
    }
    // A level's voxel is its largest spacing; level L's about 2^L times the volume's.
    const double largest =
        std::max({placement_.spacing.x, placement_.spacing.y, placement_.spacing.z});
    int level = 0;
    double voxel = largest * 2.0;
    const int levels = levelCount();
    while (level < levels && voxel / worldPerPixel <= pixelsPerVoxel) {
        ++level;
        voxel *= 2.0;
    }
    return level;
}

void RayCaster::setMemoryBudget(std::uint64_t bytes) {
    memoryBudget_.store(bytes);
    {
        const std::lock_guard<std::mutex> lock(bricksMutex_);
        if (bricks_) {
            // Where the volume's own copy fits now, frames read it: the bricks are let go.
            bricks_->setCapacity(ownCopyFits(Quantization::Bits16) ? 0 : brickCapacity());
        }
    }
    const std::lock_guard<std::mutex> lock(levelsMutex_);
    for (const auto& level : levels_) {
        level->setMemoryBudget(bytes);
    }
}

std::uint64_t RayCaster::memoryBudget() const {
    return memoryBudget_.load();
}

std::uint64_t RayCaster::defaultMemoryBudget() {
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long pageSize = ::sysconf(_SC_PAGESIZE);
    if (pages <= 0 || pageSize <= 0) {
        return std::uint64_t{1} << 30;  // unknown: a size any machine seisview runs on has
    }
    return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize) / 4;
}

int RayCaster::finestLevelInBudget(Quantization quantization) const {
    return frameBricks(quantization) ? 0 : finestCopyInBudget(quantization);
}

std::vector<std::uint64_t> RayCaster::copyBytes(Quantization quantization) const {
    const std::uint64_t bytesPerCode = quantization == Quantization::Bits8 ? 1 : 2;
    std::vector<std::uint64_t> copies;
    volume::Dims d = volume_.dims();
    for (int l = 0; l <= levelCount(); ++l, d = detail::coarserDims(d)) {
        copies.push_back((d.count() + detail::kCodePadding) * bytesPerCode);
    }
    return copies;
}

bool RayCaster::ownCopyFits(Quantization quantization) const {
    if (quantization == Quantization::Float) {
        return true;
    }
    const std::vector<std::uint64_t> copies = copyBytes(quantization);
    return std::accumulate(copies.begin(), copies.end(), std::uint64_t{0}) <= memoryBudget();
}

std::uint64_t RayCaster::brickCapacity() const {
    const std::vector<std::uint64_t> copies = copyBytes(Quantization::Bits16);
    const std::uint64_t coarser =
        std::accumulate(copies.begin() + 1, copies.end(), std::uint64_t{0});
    const std::uint64_t budget = memoryBudget();
    return budget > coarser ? budget - coarser : 0;
}

std::shared_ptr<detail::BrickCache> RayCaster::frameBricks(Quantization quantization) const {
    if (quantization != Quantization::Bits16 || ownCopyFits(quantization)) {
        return nullptr;
    }
    std::shared_ptr<detail::BrickCache> bricks;
    {
        const std::lock_guard<std::mutex> lock(bricksMutex_);
        bricks = bricks_;
    }
    if (!bricks || !roomForBricks()) {
        return nullptr;
    }
    return bricks;
}

bool RayCaster::roomForBricks() const {
    // Two bricks, whatever the cores: the bricks the workers are reading are held beyond the
    // capacity where it is smaller, a brick each at most.
    const std::uint64_t brickBytes =
        detail::BrickLayout(volume_.dims()).codesPerBrick() * sizeof(std::uint16_t);
    return brickCapacity() >= kFewestBricks * brickBytes;
}

std::string RayCaster::whyNoBricks() const {
    if (ownCopyFits(Quantization::Bits16)) {
        return "not needed: the quantised copy fits the memory budget";
    }
    if (!detail::brickable(volume_.dims())) {
        return "not made: an axis of 32768 voxels or more";
    }
    if (!roomForBricks()) {
        return "not made: the levels' copies leave the memory budget no room for two bricks";
    }
    return {};
}

std::string RayCaster::brickCacheFile() const {
    const auto& cache = volume_.derivedCache();
    return cache ? detail::brickFileName(cache->folder) : std::string();
}

namespace {

bool sameMapping(const CodeMapping& a, const CodeMapping& b) {
    return a.offset == b.offset && a.scale == b.scale && a.maxCode == b.maxCode;
}

}  // namespace

bool RayCaster::openBricks() {
    const auto& cache = volume_.derivedCache();
    if (!cache) {
        return false;
    }
    std::unique_ptr<detail::BrickFile> file =
        detail::openBrickFile(brickCacheFile(), cache->key, volume_.dims());
    if (!file) {
        return false;
    }
    // The grid the bricks were reduced into, kept beside them (the quantised copy's is the same).
    std::unique_ptr<detail::MinMaxGrid> fine =
        detail::readGrid(gridCacheFile(Quantization::Bits16, kFineBlock), cache->key,
                         Quantization::Bits16, kFineBlock, volume_.dims(), nullptr);
    if (!fine || !sameMapping(fine->mapping, file->mapping)) {
        return false;
    }
    const CodeMapping mapping = file->mapping;
    installBricks(mapping, std::move(file), std::move(fine));
    return true;
}

void RayCaster::installBricks(const CodeMapping& mapping, std::unique_ptr<detail::BrickFile> file,
                              std::unique_ptr<detail::MinMaxGrid> fine) {
    {
        const std::lock_guard<std::mutex> lock(cacheMutex_);
        auto& slot = grids_[{static_cast<int>(Quantization::Bits16), kFineBlock}];
        if (!slot) {
            slot = std::move(fine);
        }
    }
    auto bricks = std::make_shared<detail::BrickCache>(volume_, mapping, std::move(file), 0);
    const std::lock_guard<std::mutex> lock(bricksMutex_);
    bricks_ = std::move(bricks);
    // Under the lock setMemoryBudget takes after storing a budget: this capacity is the latest.
    bricks_->setCapacity(ownCopyFits(Quantization::Bits16) ? 0 : brickCapacity());
}

void RayCaster::prepareBricks(const QuantizeProgress& progress) {
    const std::lock_guard<std::mutex> making(bricksMaking_);
    bool made = false;
    {
        const std::lock_guard<std::mutex> lock(bricksMutex_);
        made = bricks_ != nullptr;
    }
    if (made || !whyNoBricks().empty()) {
        finishStep(progress);
        return;
    }
    if (openBricks()) {
        finishStep(progress);
        return;
    }
    const auto& cache = volume_.derivedCache();
    // A pool of its own: frames may be running on pool_ from another thread meanwhile.
    ThreadPool pool(threads_);
    // The range first (a pass over the samples), then the bricks and their grid (another).
    const CodeMapping mapping =
        codeMapping(volume_, 16, &pool, progressPart(progress, 0.0, kMappingShare));
    const QuantizeProgress rest = progressPart(progress, kMappingShare, 1.0 - kMappingShare);
    auto fine = std::make_unique<detail::MinMaxGrid>(kFineBlock, volume_.dims(), mapping);
    std::unique_ptr<detail::BrickFile> file;
    try {
        file = detail::makeBricks(volume_, mapping, cache ? brickCacheFile() : std::string(),
                                  cache ? cache->key : std::string(), *fine, pool, rest);
    } catch (const QuantizationCancelled&) {
        throw;
    } catch (const std::exception& e) {
        if (!cache) {
            throw;
        }
        // The cache only saves time: without its file the bricks are made from the samples
        // as frames reach them.
        {
            const std::lock_guard<std::mutex> problem(problemMutex_);
            cacheProblem_ = e.what();
        }
        fine = std::make_unique<detail::MinMaxGrid>(kFineBlock, volume_.dims(), mapping);
        (void)detail::makeBricks(volume_, mapping, {}, {}, *fine, pool, {});
    }
    if (cache && file) {
        try {
            volume_.throwIfDamaged();
            // The quantised copy's grid, where one is kept, is this one: left as it is.
            const std::string gridFile = gridCacheFile(Quantization::Bits16, kFineBlock);
            const std::unique_ptr<detail::MinMaxGrid> kept = detail::readGrid(
                gridFile, cache->key, Quantization::Bits16, kFineBlock, volume_.dims(), nullptr);
            if (!kept || !sameMapping(kept->mapping, mapping) || kept->low != fine->low ||
                kept->high != fine->high || kept->nonFinite != fine->nonFinite) {
                detail::writeGrid(gridFile, cache->key, Quantization::Bits16, *fine);
            }
        } catch (const std::exception& e) {
            const std::lock_guard<std::mutex> problem(problemMutex_);
            cacheProblem_ = e.what();
        }
    }
    installBricks(mapping, std::move(file), std::move(fine));
    finishStep(progress);
}

void RayCaster::openCachedBricks() {
    if (bricksLooked_.load() || volume_.derivedCache() == std::nullopt ||
        ownCopyFits(Quantization::Bits16)) {
        return;
    }
    // Never waits for a preparation making them: that one installs them when done.
    std::unique_lock<std::mutex> making(bricksMaking_, std::try_to_lock);
    if (!making.owns_lock()) {
        return;
    }
    bricksLooked_.store(true);
    {
        const std::lock_guard<std::mutex> lock(bricksMutex_);
        if (bricks_) {
            return;
        }
    }
    (void)openBricks();
}

RayCaster::BrickCounts RayCaster::brickCounts() const {
    std::shared_ptr<detail::BrickCache> bricks;
    {
        const std::lock_guard<std::mutex> lock(bricksMutex_);
        bricks = bricks_;
    }
    BrickCounts counts;
    if (bricks) {
        const detail::BrickCache::Counts c = bricks->counts();
        counts.bricks = static_cast<std::uint64_t>(bricks->layout().count());
        counts.loads = c.loads;
        counts.fromFile = c.fromFile;
        counts.damaged = c.damaged;
        counts.evictions = c.evictions;
        counts.heldBytes = c.heldBytes;
        counts.capacityBytes = c.capacity;
    }
    return counts;
}

int RayCaster::finestCopyInBudget(Quantization quantization) const {
    const int levels = levelCount();
    if (quantization == Quantization::Float) {
        return 0;
    }
    // The copies of levels l, l + 1, ... (interactive frames take the coarser ones too).
    const std::vector<std::uint64_t> copies = copyBytes(quantization);
    std::uint64_t fromHere = 0;
    const std::uint64_t budget = memoryBudget();
    int finest = levels;
    for (int l = levels; l >= 0; --l) {
        fromHere += copies[static_cast<std::size_t>(l)];
        if (fromHere > budget) {
            break;
        }
        finest = l;
    }
    return finest;
}

std::uint64_t RayCaster::quantizedBytes() const {
    std::uint64_t bytes = 0;
    {
        const std::lock_guard<std::mutex> lock(cacheMutex_);
        for (const auto& [bits, copy] : quantized_) {
            if (copy) {
                bytes += (copy->dims().count() + detail::kCodePadding) *
                         static_cast<std::uint64_t>(bits / 8);
            }
        }
    }
    const std::lock_guard<std::mutex> lock(levelsMutex_);
    for (const auto& level : levels_) {
        bytes += level->quantizedBytes();
    }
    return bytes;
}

std::string RayCaster::levelCacheFile(int level) const {
    const auto& cache = volume_.derivedCache();
    return cache ? detail::levelSamplesFile(*cache, level) : std::string();
}

RayCaster& RayCaster::levelCaster(int level, const QuantizeProgress& progress) {
    std::lock_guard<std::mutex> lock(levelsMutex_);
    while (static_cast<int>(levels_.size()) < level) {
        const RayCaster& finer = levels_.empty() ? *this : *levels_.back();
        const int made = static_cast<int>(levels_.size()) + 1;
        const volume::Dims dims = detail::coarserDims(finer.volume_.dims());
        const Placement placement =
            detail::coarserPlacement(finer.volume_.dims(), finer.placement_);
        const auto& cache = volume_.derivedCache();
        std::optional<volume::Volume> samples;
        if (cache) {
            const volume::DerivedCache own = detail::levelCache(*cache, made);
            double reached = 0.0;
            samples = detail::readLevelSamples(levelCacheFile(made), own.key, dims,
                                               checkProgress(progress, reached));
            if (samples) {
                finishStep(progress);
            } else {
                // Making it is most of the work, writing it the rest (a disk writes slower
                // than the samples are made); from where the check of the cache stopped.
                const double rest = 1.0 - reached;
                // A pool of its own: a frame may be running on pool_ from another thread.
                ThreadPool pool(threads_);
                detail::Level coarser =
                    detail::sampledLevel(finer.volume_, finer.placement_, pool,
                                         progressPart(progress, reached, 0.7 * rest));
                try {
                    // Mapped from the file once written: the page cache holds it, not us.
                    samples = detail::writeLevelSamples(
                        levelCacheFile(made), own.key, coarser.volume,
                        progressPart(progress, reached + 0.7 * rest, 0.3 * rest));
                } catch (const QuantizationCancelled&) {
                    throw;  // a cancel is not a cache problem
                } catch (const std::exception& e) {
                    // The cache only saves time: a work area that cannot take it still renders.
                    const std::lock_guard<std::mutex> problem(problemMutex_);
                    cacheProblem_ = e.what();
                    samples = std::move(coarser.volume);
                }
            }
            samples = samples->withDerivedCache(own);
        } else {
            ThreadPool pool(threads_);
            samples = std::move(
                detail::sampledLevel(finer.volume_, finer.placement_, pool, progress).volume);
        }
        levels_.push_back(std::make_unique<RayCaster>(std::move(*samples), placement, threads_));
        levels_.back()->setMemoryBudget(memoryBudget());
    }
    return *levels_[static_cast<std::size_t>(level) - 1];
}

void RayCaster::prepareLevels(int level, Quantization quantization, int blockSize,
                              const QuantizeProgress& progress) {
    const int last = std::min(level, levelCount());
    const std::vector<double> weights = levelWeights(volume_.dims(), last);
    const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
    double done = 0.0;
    std::size_t step = 0;
    const auto stage = [&]() {
        return progressPart(progress, done / total, weights[step] / total);
    };
    const int finest = finestLevelInBudget(quantization);
    for (int l = 1; l <= last; ++l) {
        RayCaster& caster = levelCaster(l, stage());
        done += weights[step++];
        if (l >= finest) {  // a level too large for the budget is only a step to the next
            caster.prepare(quantization, blockSize, stage());
        }
        done += weights[step++];
    }
    finishStep(progress);  // the levels too large for the budget report only their making
}

void RayCaster::prepareAll(Quantization quantization, int blockSize,
                           const QuantizeProgress& progress) {
    const int levels = levelCount();
    const bool bricked = quantization == Quantization::Bits16 && whyNoBricks().empty();
    if (finestCopyInBudget(quantization) > 0 || bricked) {
        // The levels (one pass over the samples for the first), then the bricked copy (two
        // more) that level 0's frames read instead of a copy too large for the budget.
        const double share = bricked ? 1.0 / 3.0 : 1.0;
        prepareLevels(levels, quantization, blockSize, progressPart(progress, 0.0, share));
        if (bricked) {
            prepareBricks(progressPart(progress, share, 1.0 - share));
        }
        finishStep(progress);
        return;
    }
    // The volume's own copy reads its samples once; the levels as prepareLevels weighs them.
    const std::vector<double> weights = levelWeights(volume_.dims(), levels);
    const double own =
        quantization == Quantization::Float ? 0.0 : static_cast<double>(volume_.dims().count());
    const double total = own + std::accumulate(weights.begin(), weights.end(), 0.0);
    const double share = total > 0.0 ? own / total : 1.0;
    prepare(quantization, blockSize, progressPart(progress, 0.0, share));
    prepareLevels(levels, quantization, blockSize, progressPart(progress, share, 1.0 - share));
    finishStep(progress);  // Float's steps make only grids, which report nothing
}

const QuantizedVolume& RayCaster::quantized(int bits, const QuantizeProgress& progress) {
    std::lock_guard<std::mutex> lock(cacheMutex_);
    auto& slot = quantized_[bits];
    if (slot) {
        return *slot;
    }
    const auto& cache = volume_.derivedCache();
    if (!cache) {
        slot = std::make_unique<QuantizedVolume>(volume_, bits, &pool_, progress);
        return *slot;
    }
    const std::string file = quantizedCacheFile(bits);
    double reached = 0.0;
    slot = QuantizedVolume::readCache(file, cache->key, volume_.dims(), bits,
                                      checkProgress(progress, reached));
    if (slot) {
        finishStep(progress);
    } else {
        slot = std::make_unique<QuantizedVolume>(volume_, bits, &pool_,
                                                 progressPart(progress, reached, 1.0 - reached));
        // Written while the first frames render (a copy of a large survey takes seconds to
        // write); the copy lives as long as the caster, which waits for the write.
        std::lock_guard<std::mutex> writing(writerMutex_);
        if (cacheWriter_.joinable()) {
            cacheWriter_.join();
        }
        cacheWriter_ = std::thread([this, copy = slot.get(), file, key = cache->key] {
            try {
                // A copy made from a volume cut short meanwhile holds zeros: never kept.
                volume_.throwIfDamaged();
                copy->writeCache(file, key);
            } catch (const std::exception& e) {
                // The cache only saves time: a work area that cannot take it still renders.
                const std::lock_guard<std::mutex> problem(problemMutex_);
                cacheProblem_ = e.what();
            }
        });
    }
    return *slot;
}

std::string RayCaster::cacheProblem() const {
    {
        const std::lock_guard<std::mutex> lock(problemMutex_);
        if (!cacheProblem_.empty()) {
            return cacheProblem_;
        }
    }
    const std::lock_guard<std::mutex> lock(levelsMutex_);
    for (const auto& level : levels_) {
        std::string problem = level->cacheProblem();
        if (!problem.empty()) {
            return problem;
        }
    }
    return {};
}

std::string RayCaster::quantizedCacheFile(int bits) const {
    const auto& cache = volume_.derivedCache();
    if (!cache) {
        return {};
    }
    return (std::filesystem::path(cache->folder) / ("quantized-" + std::to_string(bits) + ".bin"))
        .string();
}

std::string RayCaster::gridCacheFile(Quantization quantization, int blockSize) const {
    const auto& cache = volume_.derivedCache();
    return cache ? detail::gridCacheFile(cache->folder, quantization,
                                         blockSize == 0 ? kFineBlock : blockSize)
                 : std::string();
}

void RayCaster::prepare(Quantization quantization, int blockSize,
                        const QuantizeProgress& progress) {
    if (frameBricks(quantization)) {
        (void)grid(quantization, blockSize == 0 ? kFineBlock : blockSize);  // from the bricks'
        finishStep(progress);
        return;
    }
    const int finest = finestCopyInBudget(quantization);
    if (finest > 0) {
        prepareLevels(finest, quantization, blockSize, progress);
        return;
    }
    if (quantization != Quantization::Float) {
        (void)quantized(quantization == Quantization::Bits8 ? 8 : 16, progress);
    }
    (void)grid(quantization, blockSize == 0 ? kFineBlock : blockSize);
}

const detail::MinMaxGrid& RayCaster::grid(Quantization quantization, int blockSize) {
    const int bits = quantization == Quantization::Bits8 ? 8 : 16;
    {
        const std::lock_guard<std::mutex> lock(cacheMutex_);
        const auto made = grids_.find({static_cast<int>(quantization), blockSize});
        if (made != grids_.end() && made->second) {
            return *made->second;
        }
    }
    // Where level 0 reads the bricked copy, the fine grid came with it and the others are merged
    // from that: the copy that does not fit is never made.
    const bool bricked = frameBricks(quantization) != nullptr;
    const QuantizedVolume* codes =
        quantization == Quantization::Float || bricked ? nullptr : &quantized(bits);
    // A multiple of the fine block size is merged from the fine grid: O(blocks), exact (blocks
    // share their borders, so a coarse block's voxels are its fine blocks' voxels).
    const detail::MinMaxGrid* fine = blockSize > kFineBlock && blockSize % kFineBlock == 0
                                         ? &grid(quantization, kFineBlock)
                                         : nullptr;
    std::lock_guard<std::mutex> lock(cacheMutex_);
    auto& slot = grids_[{static_cast<int>(quantization), blockSize}];
    if (slot) {
        return *slot;
    }
    // Grids made by a pass over the volume are kept in its derived cache (merged ones cost
    // O(blocks) and are not), and read back while their key holds.
    const auto& cache = volume_.derivedCache();
    const bool cacheable = cache.has_value() && fine == nullptr;
    const std::string file =
        cacheable ? detail::gridCacheFile(cache->folder, quantization, blockSize) : std::string();
    if (cacheable) {
        slot = detail::readGrid(file, cache->key, quantization, blockSize, volume_.dims(), codes);
        if (slot) {
            return *slot;
        }
    }
    const auto keep = [&](std::unique_ptr<detail::MinMaxGrid> made) -> const detail::MinMaxGrid& {
        if (cacheable) {
            try {
                volume_.throwIfDamaged();  // a grid of a volume cut short is not kept
                detail::writeGrid(file, cache->key, quantization, *made);
            } catch (const std::exception& e) {
                const std::lock_guard<std::mutex> problem(problemMutex_);
                cacheProblem_ = e.what();
            }
        }
        slot = std::move(made);
        return *slot;
    };
    auto g = std::make_unique<detail::MinMaxGrid>(
        blockSize, volume_.dims(),
        codes != nullptr  ? codes->mapping()
        : fine != nullptr ? fine->mapping  // the fine grid's: no second pass over the volume
                          : codeMapping(volume_, 16, &pool_));
    const volume::Volume::SequentialPass pass(volume_);
    if (fine != nullptr) {
        detail::mergeFine(*fine, *g);
        slot = std::move(g);
        return *slot;
    }
    if (codes != nullptr) {
        // One pass over the codes, a block row of inlines a task (border rows twice: blocks
        // share them), each row reduced per block with loops the compiler vectorises.
        pool_.run(g->blocks[2],
                  [&](std::int64_t bz, unsigned) { detail::reduceCodes(*codes, bz, *g); });
        return keep(std::move(g));
    }
    detail::reduceSamples(volume_, *g);
    return keep(std::move(g));
}

Image RayCaster::render(const Camera& camera, const TransferFunction& transfer, int width,
                        int height, const RenderOptions& options, const DepthImage* depth,
                        RenderReport* report) {
    if (width <= 0 || height <= 0) {
        throw std::invalid_argument("an image needs a positive size");
    }
    if (depth != nullptr && (depth->width != width || depth->height != height)) {
        throw std::invalid_argument("the depth image's size differs from the image's");
    }
    if (options.blockSize != 0 && options.blockSize < 2) {
        throw std::invalid_argument("min-max blocks need at least 2 voxels");
    }
    if (options.quantization == Quantization::Bits16) {
        openCachedBricks();
    }
    // A level whose copy does not fit the budget is never taken: where even the finest that
    // fits is not made yet, this frame makes it, however long that takes.
    const int finest = finestLevelInBudget(options.quantization);
    int level = std::max(std::min(options.level, levelCount()), finest);
    if (level > finest && volume_.dims().count() > kLevelsMadeInFrame) {
        const std::lock_guard<std::mutex> lock(levelsMutex_);
        level = std::max(finest, std::min(level, static_cast<int>(levels_.size())));
    }
    if (level > 0) {
        RayCaster& coarse = levelCaster(level);
        RenderOptions o = options;
        o.level = 0;
        // The same world: a given sample distance keeps its share of a voxel, the crop its
        // place (index times spacing).
        o.sampleDistance = options.sampleDistance > 0.0
                               ? options.sampleDistance * smallestSpacing(coarse.placement_) /
                                     smallestSpacing(placement_)
                               : 0.0;
        if (o.crop) {
            for (int a = 0; a < 3; ++a) {
                const double scale = placement_.spacing[a] / coarse.placement_.spacing[a];
                o.crop->lo[a] *= scale;
                o.crop->hi[a] *= scale;
            }
        }
        Image image = coarse.renderLevel(camera, transfer, width, height, o, depth, report, *this);
        if (report != nullptr) {
            report->level = level;
        }
        return image;
    }
    return renderLevel(camera, transfer, width, height, options, depth, report, *this);
}

void RayCaster::recycle(Image&& image) {
    constexpr std::size_t kSpares = 3;  // a frame's rays, its image, the image shown
    if (image.rgba.capacity() == 0) {
        return;
    }
    const std::lock_guard<std::mutex> lock(sparesMutex_);
    if (spares_.size() == kSpares) {
        // The smallest goes: frames keep their sizes, so the large ones come back.
        const auto smallest = std::min_element(
            spares_.begin(), spares_.end(),
            [](const auto& a, const auto& b) { return a.capacity() < b.capacity(); });
        if (smallest->capacity() >= image.rgba.capacity()) {
            return;
        }
        spares_.erase(smallest);
    }
    spares_.push_back(std::move(image.rgba));
}

Image RayCaster::spareImage(int width, int height) {
    const std::size_t size = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4;
    Image image;
    image.width = width;
    image.height = height;
    {
        const std::lock_guard<std::mutex> lock(sparesMutex_);
        // The smallest spare that holds it, so that a larger one stays for a larger image.
        auto best = spares_.end();
        for (auto it = spares_.begin(); it != spares_.end(); ++it) {
            if (it->capacity() >= size &&
                (best == spares_.end() || it->capacity() < best->capacity())) {
                best = it;
            }
        }
        if (best != spares_.end()) {
            image.rgba = std::move(*best);
            spares_.erase(best);
        }
    }
    image.rgba.resize(size);
    return image;
}

std::shared_ptr<const detail::IntervalContext> RayCaster::intervalContext(
    Quantization quantization, const detail::MinMaxGrid& asked, const RenderOptions& options,
    const detail::Classification& table, double stepVoxels) {
    // Transparent blocks for this opacity function: O(blocks) with the prefix counts.
    const auto transparentBlocks = [&](const detail::MinMaxGrid& grid) {
        return options.emptySpaceSkipping ? detail::transparentBlocks(grid, table)
                                          : std::vector<std::uint8_t>(grid.low.size(), 0);
    };
    TableKey key{quantization, options.emptySpaceSkipping, table.shift, table.opaqueBefore};
    const detail::MinMaxGrid* chosen = &asked;
    std::optional<std::size_t> chosenSize;  // in kBlockSizes, where chosen here
    if (options.blockSize == 0) {
        // Each size's transparent blocks and share, kept while the table's transparent entries
        // are: the choice needs the shares, the context the chosen size's blocks.
        std::unique_lock<std::mutex> lock(contextMutex_);
        if (blockSizes_.empty() || !(blockSizesKey_ == key)) {
            lock.unlock();
            std::vector<SizeTransparency> sizes;
            for (const int block : kBlockSizes) {
                std::vector<std::uint8_t> t = transparentBlocks(grid(quantization, block));
                const double share = static_cast<double>(std::count(t.begin(), t.end(), 1)) /
                                     static_cast<double>(t.size());
                sizes.push_back({std::move(t), share});
            }
            lock.lock();
            blockSizesKey_ = key;
            blockSizes_ = std::move(sizes);
        }
        double best = std::numeric_limits<double>::infinity();
        std::size_t bestIndex = 0;  // the smallest size wins a tie
        for (std::size_t i = 0; i < std::size(kBlockSizes); ++i) {
            const double cost = (1.0 - blockSizes_[i].share) / stepVoxels +
                                kBlockStepCost / static_cast<double>(kBlockSizes[i]);
            if (cost < best) {
                best = cost;
                bestIndex = i;
            }
        }
        lock.unlock();
        chosenSize = bestIndex;
        chosen = &grid(quantization, kBlockSizes[bestIndex]);
    }
    {
        const std::lock_guard<std::mutex> lock(contextMutex_);
        for (auto it = contexts_.begin(); it != contexts_.end(); ++it) {
            if (it->grid == chosen && it->table == key) {
                std::rotate(contexts_.begin(), it, it + 1);  // the most recent first
                return contexts_.front().context;
            }
        }
    }
    // The chosen size's transparent blocks as the choice found them, where still current.
    std::vector<std::uint8_t> transparent;
    if (chosenSize) {
        const std::lock_guard<std::mutex> lock(contextMutex_);
        if (blockSizesKey_ == key && *chosenSize < blockSizes_.size()) {
            transparent = blockSizes_[*chosenSize].transparent;
        }
    }
    if (transparent.empty()) {
        transparent = transparentBlocks(*chosen);
    }
    auto context = std::make_shared<const detail::IntervalContext>(*chosen, std::move(transparent),
                                                                   volume_.dims());
    const std::lock_guard<std::mutex> lock(contextMutex_);
    contexts_.insert(contexts_.begin(), {chosen, std::move(key), context});
    if (contexts_.size() > kContextsKept) {
        contexts_.pop_back();
    }
    return context;
}

Image RayCaster::renderLevel(const Camera& camera, const TransferFunction& transfer, int width,
                             int height, const RenderOptions& options, const DepthImage* depth,
                             RenderReport* report, RayCaster& spares) {
    const volume::Dims& dims = volume_.dims();
    const double smallest =
        std::min({placement_.spacing.x, placement_.spacing.y, placement_.spacing.z});
    const double dt = options.sampleDistance > 0.0 ? options.sampleDistance : 0.5 * smallest;
    const Quantization q = options.quantization;
    // Level 0 of a volume whose copy does not fit the budget: the bricks the rays reach.
    const std::shared_ptr<detail::BrickCache> bricks = frameBricks(q);
    const QuantizedVolume* codes = q == Quantization::Float || bricks
                                       ? nullptr
                                       : &quantized(q == Quantization::Bits8 ? 8 : 16);
    // A bricked volume's grids are the fine one and those merged from it (block sizes of
    // multiples of 8); skipping never changes the image, so another size takes the fine one.
    const bool fixedSize =
        options.blockSize != 0 && !(bricks && options.blockSize % kFineBlock != 0);
    const detail::MinMaxGrid& asked = grid(q, fixedSize ? options.blockSize : kFineBlock);
    const detail::Classification table = detail::classify(transfer, asked.mapping, dt);
    const std::shared_ptr<const detail::IntervalContext> frameContext =
        intervalContext(q, asked, options, table, dt / smallest);
    const detail::IntervalContext& context = *frameContext;
    const detail::MinMaxGrid& g = context.grid;

    const double isd = std::max(1.0, options.imageSampleDistance);
    const int rayWidth = detail::rayCount(width, isd);
    const int rayHeight = detail::rayCount(height, isd);
    const bool fillIn = (rayWidth != width || rayHeight != height) && options.fillBetweenRays;
    // The full-size image first, so that it takes the largest spare and a missing one costs
    // only the rays' smaller image (the first frame with fewer rays after a still one).
    Image image = fillIn ? spares.spareImage(width, height) : Image();
    Image coarse = spares.spareImage(rayWidth, rayHeight);  // castRay writes every pixel
    const RayGenerator rays(camera, width, height);
    int tileWidth = kTileSquare;
    int tileHeight = kTileSquare;
    {
        // The fastest axis (world x: the placement is axis-aligned) in the image's directions.
        const Vec3 forward = normalized(camera.focalPoint - camera.position);
        const Vec3 right = normalized(cross(forward, camera.viewUp));
        const Vec3 up = cross(right, forward);
        const double across = std::fabs(right.x);
        const double along = std::fabs(up.x);
        if (std::max(across, along) > 0.5) {  // not mostly along the rays
            tileWidth = across > along ? kTileLong : kTileShort;
            tileHeight = across > along ? kTileShort : kTileLong;
        }
    }
    const int tilesX = (rayWidth + tileWidth - 1) / tileWidth;
    const int tilesY = (rayHeight + tileHeight - 1) / tileHeight;
    // A report a worker, each on cache lines of its own: the counters change every run, and
    // neighbouring reports sharing a line cost each worker its line at every change.
    struct alignas(64) WorkerReport {
        RenderReport counts;
    };
    std::vector<WorkerReport> reports(pool_.size());
    for (auto& r : reports) {
        r.counts.threadSeconds.assign(1, 0.0);
    }

    const std::int64_t n[3] = {dims.samples, dims.crosslines, dims.inlines};
    const std::uint64_t strideY = static_cast<std::uint64_t>(dims.samples);
    const std::uint64_t strideZ = strideY * static_cast<std::uint64_t>(dims.crosslines);
    const std::uint64_t step[3] = {n[0] > 1 ? 1u : 0u, n[1] > 1 ? strideY : 0u,
                                   n[2] > 1 ? strideZ : 0u};
    const float threshold = static_cast<float>(options.terminationOpacity);

    // What the batched run needs about the volume; each ray adds its start and step.
    const bool fastRun = (codes != nullptr || bricks) &&
                         detail::fitsFastRun(dims.samples, dims.crosslines, dims.inlines);
    detail::RunInputs runTemplate;
    const detail::RunKind runKind = detail::fastestRun();
    if (fastRun) {
        runTemplate.bits = codes != nullptr ? codes->bits() : 16;
        if (codes != nullptr) {  // a bricked run takes each brick's codes as it reaches it
            runTemplate.codes = codes->bits() == 8 ? static_cast<const void*>(codes->codes8())
                                                   : static_cast<const void*>(codes->codes16());
        }
        for (int a = 0; a < 3; ++a) {
            runTemplate.last[a] = static_cast<double>(n[a] - 1);
            runTemplate.maxIndex[a] =
                static_cast<std::int32_t>(std::max<std::int64_t>(n[a] - 2, 0));
        }
        runTemplate.strideY = static_cast<std::int64_t>(strideY);
        runTemplate.strideZ = static_cast<std::int64_t>(strideZ);
        runTemplate.cornerY = static_cast<std::int64_t>(step[1]);
        runTemplate.cornerZ = static_cast<std::int64_t>(step[2]);
        runTemplate.table = table.entries.data();
        runTemplate.tableShift = table.shift;
        runTemplate.threshold = threshold;
        runTemplate.skipTransparent =
            detail::widestTransparentCodes(table.entries.data(), table.entries.size(), table.shift,
                                           runTemplate.transparentLow, runTemplate.transparentSpan);
    }

    const IndexBox volumeBox = renderedBox(dims, std::nullopt);
    // Bricked: a ray's run is split where its samples pass into another brick (as the runs
    // compute their cells, so each sample reads the same codes as from a whole copy), each
    // part run on its brick's codes with the brick's voxels as the clamp, so that the lanes
    // past a part's end stay inside the brick.
    const detail::BrickLayout* layout = bricks ? &bricks->layout() : nullptr;
    const std::int64_t brickStride[3] = {1, layout ? layout->stored[0] : 0,
                                         layout ? layout->stored[0] * layout->stored[1] : 0};
    const std::uint64_t brickStep[3] = {n[0] > 1 ? 1u : 0u,
                                        n[1] > 1 ? static_cast<std::uint64_t>(brickStride[1]) : 0u,
                                        n[2] > 1 ? static_cast<std::uint64_t>(brickStride[2]) : 0u};
    // The first sample after k, up to end, whose cell along `axis` is at or past `boundary`
    // (rising) or below it (falling): where the run leaves its brick on that axis.
    const auto leaves = [](const detail::RunInputs& run, std::int64_t k, std::int64_t end, int axis,
                           std::int64_t boundary, bool rising) {
        const auto crossed = [&](std::int64_t s) {
            const std::int64_t cell = detail::sampleCell(run, s, axis);
            return rising ? cell >= boundary : cell < boundary;
        };
        const double at = run.start[axis] + static_cast<double>(k) * run.step[axis];
        const double ahead = (static_cast<double>(boundary) - at) / run.step[axis];
        std::int64_t s = end;
        if (ahead < static_cast<double>(end - k)) {
            s = k + std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(ahead)));
        }
        while (s > k + 1 && crossed(s - 1)) {
            --s;
        }
        while (s < end && !crossed(s)) {
            ++s;
        }
        return s;
    };
    const auto brickRun = [&](const detail::RunInputs& run, std::int64_t k, std::int64_t end,
                              float* color, detail::BrickHold& hold) {
        while (k < end && detail::opacityOf(color) < threshold) {
            std::int64_t b[3];
            std::int64_t partEnd = end;
            for (int a = 0; a < 3; ++a) {
                b[a] = layout->brickOf(a, detail::sampleCell(run, k, a));
                if (run.step[a] > 0.0 && b[a] + 1 < layout->bricks[a]) {
                    partEnd = std::min(
                        partEnd, leaves(run, k, end, a, (b[a] + 1) * detail::kBrickCells, true));
                } else if (run.step[a] < 0.0 && b[a] > 0) {
                    partEnd = std::min(partEnd,
                                       leaves(run, k, end, a, b[a] * detail::kBrickCells, false));
                }
            }
            const std::uint16_t* brick = hold.get(layout->index(b[0], b[1], b[2]));
            detail::RunInputs part = run;
            std::int64_t origin = 0;  // of the brick's first voxel, in the brick's strides
            for (int a = 0; a < 3; ++a) {
                const std::int64_t lo = b[a] * detail::kBrickCells;
                part.first[a] = static_cast<double>(lo);
                part.last[a] = static_cast<double>(std::min(lo + detail::kBrickCells, n[a] - 1));
                part.maxIndex[a] = static_cast<std::int32_t>(
                    std::max<std::int64_t>(std::min(lo + detail::kBrickCells - 1, n[a] - 2), 0));
                if (a < 2) {
                    origin += lo * brickStride[a];
                }
            }
            // The runs take volume indices: the brick's codes with its first voxel's place.
            part.codes = brick;
            part.originOffset = static_cast<std::int32_t>(origin);
            part.originInline = b[2] * detail::kBrickCells;
            part.strideY = brickStride[1];
            part.strideZ = brickStride[2];
            part.cornerY = static_cast<std::int64_t>(brickStep[1]);
            part.cornerZ = static_cast<std::int64_t>(brickStep[2]);
            k = detail::compositeRun(runKind, part, k, partEnd, color);
        }
        return k;
    };
    // One kept interval [entry, exit] of a ray, composited into `color`: the runs of samples the
    // interval iterator hands back, batched where the fast run can take them; true where the ray
    // reached the termination opacity in it.
    const auto walk = [&](const detail::IndexRay& ray, double entry, double exit, RenderReport& r,
                          float* color, detail::BrickHold* hold) {
        const double* o = ray.o;
        const double* d = ray.d;
        detail::IntervalIterator intervals(context, ray, entry, exit, dt);
        if (intervals.position() == intervals.stop()) {
            return false;  // nothing visible on this interval
        }
        const detail::IntervalSamples& samples = intervals.samples();
        const std::int64_t whole = samples.whole;
        const double rest = samples.rest;
        detail::RunInputs run = runTemplate;
        for (int a = 0; a < 3; ++a) {
            run.start[a] = o[a] + d[a] * (entry + 0.5 * dt);
            run.step[a] = d[a] * dt;
        }
        std::int64_t k = intervals.position();
        if (fastRun && hold == nullptr) {
            // The first batches' lines, asked for before the walk finds the first run: a run's
            // first batch is not prefetched by the run, and most rays of a seismic view turn
            // opaque within two or three (measured 7-9 % faster frames).
            detail::prefetchSamples(run, k, 2 * detail::kBatch);
        }
        detail::SampleRun visibleRun;
        while (detail::opacityOf(color) < threshold && intervals.next(visibleRun)) {
            k = visibleRun.begin;
            const bool checkFinite = visibleRun.checkFinite;
            const std::int64_t end = visibleRun.end;
            if (fastRun && !checkFinite && k < whole) {
                // The batched, vectorised run for the whole segments; the shorter last one
                // and blocks touching non-finite samples take the general loop below.
                const std::int64_t before = k;
                ++r.runs;
                k = hold != nullptr
                        ? brickRun(run, k, std::min(end, whole), color, *hold)
                        : detail::compositeRun(runKind, run, k, std::min(end, whole), color);
                r.samples += static_cast<std::uint64_t>(k - before);
            }
            for (; k < end && detail::opacityOf(color) < threshold; ++k) {
                const double ts = samples.at(k);
                const AxisPosition px = fixedPosition(o[0] + d[0] * ts, n[0]);
                const AxisPosition py = fixedPosition(o[1] + d[1] * ts, n[1]);
                const AxisPosition pz = fixedPosition(o[2] + d[2] * ts, n[2]);
                const std::uint64_t base = static_cast<std::uint64_t>(pz.index) * strideZ +
                                           static_cast<std::uint64_t>(py.index) * strideY +
                                           static_cast<std::uint64_t>(px.index);
                ++r.samples;
                double code;
                if (codes != nullptr || hold != nullptr) {
                    std::uint32_t v[8];
                    const std::uint64_t* stride = hold != nullptr ? brickStep : step;
                    const std::uint64_t offsets[8] = {0,
                                                      stride[0],
                                                      stride[1],
                                                      stride[0] + stride[1],
                                                      stride[2],
                                                      stride[0] + stride[2],
                                                      stride[1] + stride[2],
                                                      stride[0] + stride[1] + stride[2]};
                    if (hold != nullptr) {
                        // The brick of the sample's cell holds its eight voxels.
                        const std::int64_t cell[3] = {px.index, py.index, pz.index};
                        std::int64_t b[3];
                        std::uint64_t at = 0;
                        for (int a = 0; a < 3; ++a) {
                            b[a] = layout->brickOf(a, cell[a]);
                            at += static_cast<std::uint64_t>(
                                (cell[a] - b[a] * detail::kBrickCells) * brickStride[a]);
                        }
                        const std::uint16_t* c = hold->get(layout->index(b[0], b[1], b[2])) + at;
                        for (int i = 0; i < 8; ++i) {
                            v[i] = c[offsets[i]];
                        }
                    } else if (codes->bits() == 8) {
                        const std::uint8_t* c = codes->codes8() + base;
                        for (int i = 0; i < 8; ++i) {
                            v[i] = c[offsets[i]];
                        }
                    } else {
                        const std::uint16_t* c = codes->codes16() + base;
                        for (int i = 0; i < 8; ++i) {
                            v[i] = c[offsets[i]];
                        }
                    }
                    if (checkFinite && (v[0] == 0 || v[1] == 0 || v[2] == 0 || v[3] == 0 ||
                                        v[4] == 0 || v[5] == 0 || v[6] == 0 || v[7] == 0)) {
                        ++r.nonFiniteSamples;
                        continue;
                    }
                    // Integer trilinear: 16.16 fixed point, weights summing to 2^16 exactly,
                    // rounded to nearest at each stage.
                    const auto wx1 = static_cast<std::uint32_t>(px.weight);
                    const auto wx0 = static_cast<std::uint32_t>(kOne) - wx1;
                    const std::uint64_t wy1 = static_cast<std::uint64_t>(py.weight);
                    const std::uint64_t wy0 = static_cast<std::uint64_t>(kOne) - wy1;
                    const std::uint64_t wz1 = static_cast<std::uint64_t>(pz.weight);
                    const std::uint64_t wz0 = static_cast<std::uint64_t>(kOne) - wz1;
                    const std::uint64_t x00 = v[0] * wx0 + v[1] * wx1;
                    const std::uint64_t x10 = v[2] * wx0 + v[3] * wx1;
                    const std::uint64_t x01 = v[4] * wx0 + v[5] * wx1;
                    const std::uint64_t x11 = v[6] * wx0 + v[7] * wx1;
                    const std::uint64_t y0 = (x00 * wy0 + x10 * wy1 + (kOne >> 1)) >> kFractionBits;
                    const std::uint64_t y1 = (x01 * wy0 + x11 * wy1 + (kOne >> 1)) >> kFractionBits;
                    const std::uint64_t s = (y0 * wz0 + y1 * wz1 + (kOne >> 1)) >> kFractionBits;
                    code = static_cast<double>(s) / static_cast<double>(kOne);
                } else {
                    const float* f = volume_.data() + base;
                    const double wx = static_cast<double>(px.weight) / kOne;
                    const double wy = static_cast<double>(py.weight) / kOne;
                    const double wz = static_cast<double>(pz.weight) / kOne;
                    const double x00 = f[0] + (f[step[0]] - f[0]) * wx;
                    const double x10 = f[step[1]] + (f[step[0] + step[1]] - f[step[1]]) * wx;
                    const double x01 = f[step[2]] + (f[step[0] + step[2]] - f[step[2]]) * wx;
                    const double x11 = f[step[1] + step[2]] +
                                       (f[step[0] + step[1] + step[2]] - f[step[1] + step[2]]) * wx;
                    const double y0 = x00 + (x10 - x00) * wy;
                    const double y1 = x01 + (x11 - x01) * wy;
                    const double value = y0 + (y1 - y0) * wz;
                    if (!std::isfinite(value)) {
                        ++r.nonFiniteSamples;
                        continue;
                    }
                    code = g.mapping.codeOf(value);
                }
                const double position = std::ldexp(code, -table.shift);
                const auto index = static_cast<std::size_t>(position);
                const auto w = static_cast<float>(position - static_cast<double>(index));
                const auto& e0 = table.entries[index];
                const auto& e1 = table.entries[index + 1];
                float sample[4];
                for (int c = 0; c < 4; ++c) {
                    sample[c] = e0[c] + (e1[c] - e0[c]) * w;
                }
                if (k == whole && rest > 0.0 && sample[3] > 0.0f) {
                    // The shorter last segment: its own opacity correction.
                    const float a =
                        sample[3] >= 1.0f
                            ? 1.0f
                            : static_cast<float>(1.0 - std::pow(1.0 - sample[3], rest / dt));
                    const float ratio = a / sample[3];
                    for (int c = 0; c < 4; ++c) {
                        sample[c] *= ratio;
                    }
                }
                // Front to back in transmittance, as the batched run does (RayRun.h).
                const float transmittance = color[3];
                for (int c = 0; c < 3; ++c) {
                    color[c] += transmittance * sample[c];
                }
                color[3] = transmittance * (1.0f - sample[3]);
            }
        }
        r.blocksLeapt += intervals.blocksLeapt();
        return detail::opacityOf(color) >= threshold && k < intervals.stop();
    };
    const auto castRay = [&](const Ray& ray, double limit, RenderReport& r, float* out,
                             detail::BrickHold* hold) {
        ++r.rays;
        // Where the clip keeps the ray: entry and exit distances, no copy of the volume.
        const detail::IndexRay index = detail::indexRay(ray, placement_);
        const detail::KeptIntervals kept =
            detail::clipIntervals(ray, index, volumeBox, options.crop, options.cropInverted,
                                  options.clipPlanes, 0.0, limit);
        if (kept.count == 0) {
            std::fill(out, out + 4, 0.0f);
            return;
        }
        ++r.raysHit;
        float color[4] = {0.0f, 0.0f, 0.0f, 1.0f};  // transmittance last (RayRun.h)
        for (int i = 0; i < kept.count; ++i) {
            // Front to back; opaque after the first interval, the second one is hidden.
            if ((i > 0 && detail::opacityOf(color) >= threshold) ||
                walk(index, kept.interval[i].entry, kept.interval[i].exit, r, color, hold)) {
                ++r.raysEndedEarly;
                break;
            }
        }
        for (int c = 0; c < 3; ++c) {
            out[c] = color[c];
        }
        out[3] = detail::opacityOf(color);
    };

    // The volume's outline on the image: the bounds of its corners' projections, a pixel wider
    // for rounding. A ray outside misses the volume and is not cast (two thirds of the rays of
    // the default view at 512^2). No outline where a corner is behind the camera.
    double outline[4] = {-std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::infinity()};  // columns, then rows
    {
        double bounds[4] = {
            std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
        bool inFront = true;
        for (int corner = 0; corner < 8 && inFront; ++corner) {
            const double i = (corner & 1) ? volumeBox.hi.x : volumeBox.lo.x;
            const double j = (corner & 2) ? volumeBox.hi.y : volumeBox.lo.y;
            const double k = (corner & 4) ? volumeBox.hi.z : volumeBox.lo.z;
            const Vec3 world{placement_.origin.x + i * placement_.spacing.x,
                             placement_.origin.y + j * placement_.spacing.y,
                             placement_.origin.z + k * placement_.spacing.z};
            double column = 0.0;
            double row = 0.0;
            inFront = rays.project(world, column, row);
            bounds[0] = std::min(bounds[0], column);
            bounds[1] = std::max(bounds[1], column);
            bounds[2] = std::min(bounds[2], row);
            bounds[3] = std::max(bounds[3], row);
        }
        // (A degenerate camera, a parallel scale or view angle of zero, projects to no number.)
        if (inFront && std::all_of(bounds, bounds + 4, [](double b) { return std::isfinite(b); })) {
            outline[0] = bounds[0] - 1.0;
            outline[1] = bounds[1] + 1.0;
            outline[2] = bounds[2] - 1.0;
            outline[3] = bounds[3] + 1.0;
        }
    }

    // A worker keeps the brick it read last from one run, ray and tile to the next.
    std::vector<std::unique_ptr<detail::BrickHold>> holds(pool_.size());
    if (bricks) {
        // The workers' holds together within the capacity where it allows.
        const auto most = static_cast<int>(std::min<std::uint64_t>(
            detail::BrickHold::kHeld, bricks->capacity() / (bricks->brickBytes() * holds.size())));
        for (auto& hold : holds) {
            hold = std::make_unique<detail::BrickHold>(bricks.get(), most);
        }
    }
    pool_.run(static_cast<std::int64_t>(tilesX) * tilesY, [&](std::int64_t tile, unsigned worker) {
        const auto started = std::chrono::steady_clock::now();
        RenderReport& r = reports[worker].counts;
        detail::BrickHold* hold = holds[worker].get();
        const int x0 = static_cast<int>(tile % tilesX) * tileWidth;
        const int y0 = static_cast<int>(tile / tilesX) * tileHeight;
        for (int y = y0; y < std::min(y0 + tileHeight, rayHeight); ++y) {
            for (int x = x0; x < std::min(x0 + tileWidth, rayWidth); ++x) {
                // The ray's position in full-resolution pixels.
                const double column = detail::rayPixel(x, isd);
                const double row = detail::rayPixel(y, isd);
                if (!(column >= outline[0] && column <= outline[1] && row >= outline[2] &&
                      row <= outline[3])) {
                    ++r.rays;
                    std::fill_n(coarse.pixel(x, y), 4, 0.0f);
                    continue;
                }
                double limit = std::numeric_limits<double>::infinity();
                if (depth != nullptr) {
                    const int dx = std::clamp(static_cast<int>(std::lround(column)), 0, width - 1);
                    const int dy = std::clamp(static_cast<int>(std::lround(row)), 0, height - 1);
                    limit = depth->distance[static_cast<std::size_t>(dy) * width + dx];
                }
                castRay(rays.ray(column, row), limit, r, coarse.pixel(x, y), hold);
            }
        }
        r.threadSeconds[0] +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    });

    if (report != nullptr) {
        *report = {};
        report->blockSize = g.block;
        report->level = 0;
        for (const auto& [r] : reports) {
            report->rays += r.rays;
            report->raysHit += r.raysHit;
            report->samples += r.samples;
            report->nonFiniteSamples += r.nonFiniteSamples;
            report->raysEndedEarly += r.raysEndedEarly;
            report->blocksLeapt += r.blocksLeapt;
            report->runs += r.runs;
            report->threadSeconds.push_back(r.threadSeconds[0]);
        }
    }
    if (!fillIn) {
        return coarse;
    }
    // Fewer rays than pixels: fill in bilinearly between the rays.
    detail::upsampleInto(coarse, image, isd, &pool_);
    spares.recycle(std::move(coarse));
    return image;
}

}  // namespace seisview::render
