#pragma once
// Interval iteration along a ray, after Open VKL's interval iterators: the ray walks the blocks
// of the min-max grid (MinMaxGrid.h), leaps over the ones a transfer function leaves transparent
// and hands back the runs of samples in the others, for the caller to composite (with
// detail::compositeRun where it can). Internal to the render layer.

#include <cmath>
#include <cstdint>
#include <vector>

#include "Classification.h"
#include "ClipIntervals.h"
#include "MinMaxGrid.h"
#include "seisview/render/Reference.h"

namespace seisview::render::detail {

/// Where the samples of one kept interval [entry, exit] of a ray lie: segments of dt from the
/// entry, each sampled at its middle; the last one, of `rest`, may be shorter.
struct IntervalSamples {
    double entry = 0.0;
    double dt = 1.0;
    std::int64_t whole = 0;  // segments of the full dt
    double rest = 0.0;       // the shorter last segment's length, 0 where there is none
    std::int64_t total = 0;  // samples: whole, and one more for a rest of any length
    double perSample = 1.0;  // 1 / dt

    IntervalSamples(double entryAt, double exitAt, double step) : entry(entryAt), dt(step) {
        const double span = exitAt - entry;
        whole = static_cast<std::int64_t>(std::floor(span / dt));
        rest = span - static_cast<double>(whole) * dt;
        total = whole + (rest > 1e-9 * dt ? 1 : 0);
        perSample = 1.0 / dt;
    }
    /// The ray parameter of sample k.
    double at(std::int64_t k) const {
        return k < whole ? entry + (static_cast<double>(k) + 0.5) * dt
                         : entry + static_cast<double>(whole) * dt + 0.5 * rest;
    }
    /// The index of the first sample at or past ray parameter t.
    std::int64_t firstFrom(double t) const {
        return static_cast<std::int64_t>(std::ceil((t - entry) * perSample - 0.5));
    }
};

/// Which blocks of `grid` the table leaves transparent: those whose every code interpolates to
/// zero opacity, and those holding only non-finite samples.
std::vector<std::uint8_t> transparentBlocks(const MinMaxGrid& grid, const Classification& table);

/// What every ray of a frame walks: the grid of a volume of n[0] x n[1] x n[2] voxels, its
/// transparent blocks, how far each may leap (MinMaxGrid::distances), and the box around the
/// blocks that are not transparent (a ray that misses it sees nothing). Holds the grid by
/// reference.
struct IntervalContext {
    IntervalContext(const MinMaxGrid& grid, std::vector<std::uint8_t> transparent,
                    const volume::Dims& dims);

    const MinMaxGrid& grid;
    std::vector<std::uint8_t> transparent;
    std::vector<std::uint8_t> distance;
    // The same for the blocks a run may cross without a look (neither transparent nor touching
    // a non-finite voxel): d where every block within d - 1 of one is such a block too, so that
    // a run leaves the whole cube at once instead of stepping block by block.
    std::vector<std::uint8_t> runReach;
    std::int64_t n[3];
    bool anyVisible = false;
    IndexBox visible{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};  // in index coordinates
    int blockShift = -1;  // log2 of the block size where it is a power of two

    /// The block along an axis of a position clamped to the volume (before the clamp to the
    /// last block). A shift for power-of-two block sizes, spared a 64-bit division.
    std::int64_t blockOf(double clamped) const {
        const auto voxel = static_cast<std::int64_t>(clamped);
        return blockShift >= 0 ? voxel >> blockShift : voxel / grid.block;
    }
};

/// Samples [begin, end) of a kept interval (IntervalSamples' indices).
struct SampleRun {
    std::int64_t begin = 0;
    std::int64_t end = 0;
    /// The run lies in one block that touches a non-finite voxel: each sample must be checked
    /// for non-finite corners. Where false, no block of the run touches one.
    bool checkFinite = false;
};

/// The walk of one kept interval [entry, exit] of `ray` (index space) with samples every dt.
///
/// Contract. The samples considered are [position(), stop()), a part of [0, total): those
/// outside lie outside the context's visible box (none where nothing is visible). next() yields
/// runs in order along the ray, each non-empty, each beginning at or after the end of the one
/// before, all inside [position(), stop()). A sample is in no run only where the walk leapt it:
/// its position lies in a transparent block (or, within rounding, on the face of one, where it
/// interpolates only voxels that block holds), so it classifies to zero opacity or touches a
/// non-finite voxel. A run without checkFinite covers consecutive blocks that are neither
/// transparent nor touch a non-finite voxel, as many as follow each other along the ray until
/// it holds kRunSamples samples, so that batches are full. A block is the one holding the sample's
/// position clamped to the volume (clamped to the last block on each axis).
///
/// The caller composites each run front to back and stops asking where the ray is opaque;
/// what it has not composited of a run is not yielded again. blocksLeapt() counts the leaps
/// over a transparent block or an empty cube of them (RenderReport::blocksLeapt).
class IntervalIterator {
  public:
    /// Where a run carried on through visible blocks stops (at the end of a block, or inside
    /// one where it crosses a cube of them at once): four batches of the fast run.
    static constexpr double kRunSamples = 64.0;

    IntervalIterator(const IntervalContext& context, const IndexRay& ray, double entry, double exit,
                     double dt);

    const IntervalSamples& samples() const { return samples_; }
    /// The next sample the walk looks at; stop() once it is done.
    std::int64_t position() const { return k_; }
    std::int64_t stop() const { return stop_; }
    std::uint64_t blocksLeapt() const { return blocksLeapt_; }

    /// The next run of samples in blocks that are not transparent; false when there is none.
    bool next(SampleRun& run);

  private:
    const IntervalContext& context_;
    const IndexRay& ray_;
    double exit_;
    IntervalSamples samples_;
    std::int64_t k_ = 0;
    std::int64_t stop_ = 0;
    double blockDelta_[3] = {0.0, 0.0, 0.0};  // ray parameter across one block along each axis
    std::uint64_t blocksLeapt_ = 0;
};

}  // namespace seisview::render::detail
