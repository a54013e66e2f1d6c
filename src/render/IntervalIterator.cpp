#include "IntervalIterator.h"

#include <algorithm>
#include <limits>
#include <utility>

#include "EmptySpace.h"

namespace seisview::render::detail {

std::vector<std::uint8_t> transparentBlocks(const MinMaxGrid& grid, const Classification& table) {
    std::vector<std::uint8_t> transparent(grid.low.size(), 0);
    for (std::size_t b = 0; b < grid.low.size(); ++b) {
        transparent[b] = !(grid.low[b] <= grid.high[b])  // only non-finite samples
                         || table.transparentBetween(grid.low[b], grid.high[b]);
    }
    return transparent;
}

IntervalContext::IntervalContext(const MinMaxGrid& g, std::vector<std::uint8_t> transparentBlocks,
                                 const volume::Dims& dims)
    : grid(g),
      transparent(std::move(transparentBlocks)),
      distance(g.distances(transparent)),
      n{dims.samples, dims.crosslines, dims.inlines} {
    std::vector<std::uint8_t> plain(transparent.size());
    for (std::size_t b = 0; b < plain.size(); ++b) {
        plain[b] = transparent[b] == 0 && g.nonFinite[b] == 0;
    }
    runReach = blockDistances(plain, g.blocks);
    std::int64_t lowest[3] = {g.blocks[0], g.blocks[1], g.blocks[2]};
    std::int64_t highest[3] = {-1, -1, -1};
    for (std::int64_t bz = 0; bz < g.blocks[2]; ++bz) {
        for (std::int64_t by = 0; by < g.blocks[1]; ++by) {
            for (std::int64_t bx = 0; bx < g.blocks[0]; ++bx) {
                if (transparent[static_cast<std::size_t>(g.blockIndex(bx, by, bz))]) {
                    continue;
                }
                const std::int64_t at[3] = {bx, by, bz};
                for (int a = 0; a < 3; ++a) {
                    lowest[a] = std::min(lowest[a], at[a]);
                    highest[a] = std::max(highest[a], at[a]);
                }
            }
        }
    }
    anyVisible = highest[0] >= 0;
    if (anyVisible) {
        for (int a = 0; a < 3; ++a) {
            visible.lo[a] = static_cast<double>(lowest[a] * g.block);
            visible.hi[a] = static_cast<double>((highest[a] + 1) * g.block);
        }
    }
    for (int shift = 0; shift < 31; ++shift) {
        if (g.block == 1 << shift) {
            blockShift = shift;
        }
    }
}

IntervalIterator::IntervalIterator(const IntervalContext& context, const IndexRay& ray,
                                   double entry, double exit, double dt)
    : context_(context), ray_(ray), exit_(exit), samples_(entry, exit, dt) {
    const double* o = ray.o;
    const double* d = ray.d;
    const double* inverse = ray.inverse;
    const IndexBox& visible = context.visible;
    // Samples keep their places from the interval's entry; those outside the visible box are
    // not looked at.
    double visibleEntry = entry;
    double visibleExit = exit;
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0) {
            if (!(o[a] >= visible.lo[a] && o[a] <= visible.hi[a])) {
                visibleExit = -1.0;
            }
            continue;
        }
        const double t0 = (visible.lo[a] - o[a]) * inverse[a];
        const double t1 = (visible.hi[a] - o[a]) * inverse[a];
        visibleEntry = std::max(visibleEntry, std::min(t0, t1));
        visibleExit = std::min(visibleExit, std::max(t0, t1));
    }
    if (!context.anyVisible || !(visibleExit > visibleEntry)) {
        return;  // k_ == stop_ == 0: nothing to walk
    }
    k_ = std::clamp<std::int64_t>(samples_.firstFrom(visibleEntry) - 1, 0, samples_.total);
    stop_ = std::clamp<std::int64_t>(samples_.firstFrom(visibleExit) + 1, k_, samples_.total);
    for (int a = 0; a < 3; ++a) {
        blockDelta_[a] = static_cast<double>(context.grid.block) * std::fabs(inverse[a]);
    }
}

bool IntervalIterator::next(SampleRun& run) {
    const MinMaxGrid& g = context_.grid;
    const std::vector<std::uint8_t>& transparent = context_.transparent;
    const std::int64_t* n = context_.n;
    const double* o = ray_.o;
    const double* d = ray_.d;
    const double* inverse = ray_.inverse;
    const int blockSize = g.block;
    const double exit = exit_;
    std::int64_t k = k_;
    while (k < stop_) {
        const double t = samples_.at(k);
        std::int64_t block[3];
        double blockEnd[3];  // ray parameter where it leaves the block along each axis
        for (int a = 0; a < 3; ++a) {
            const double p = std::clamp(o[a] + d[a] * t, 0.0, static_cast<double>(n[a] - 1));
            block[a] = std::min(context_.blockOf(p), g.blocks[a] - 1);
            blockEnd[a] =
                d[a] == 0.0
                    ? std::numeric_limits<double>::infinity()
                    : (static_cast<double>((d[a] > 0.0 ? block[a] + 1 : block[a]) * blockSize) -
                       o[a]) *
                          inverse[a];
        }
        std::int64_t b = g.blockIndex(block[0], block[1], block[2]);
        if (transparent[b]) {
            // Leap block after block through the grid (a 3-D DDA) to the first one that is not
            // transparent, then resume at the first sample past where the ray enters it.
            double leaveAt = t;
            bool inside = true;
            while (transparent[b]) {
                ++blocksLeapt_;
                const std::int64_t reach = context_.distance[b];
                if (reach <= 1) {
                    // A neighbour is visible: on to the next block.
                    const int a = blockEnd[0] <= blockEnd[1] ? (blockEnd[0] <= blockEnd[2] ? 0 : 2)
                                                             : (blockEnd[1] <= blockEnd[2] ? 1 : 2);
                    leaveAt = blockEnd[a];
                    block[a] += d[a] > 0.0 ? 1 : -1;
                    if (leaveAt >= exit || block[a] < 0 || block[a] >= g.blocks[a]) {
                        inside = false;
                        break;
                    }
                    blockEnd[a] += blockDelta_[a];
                    b = g.blockIndex(block[0], block[1], block[2]);
                    continue;
                }
                // Every block within reach - 1 of this one is transparent: leave that cube at
                // once, then find the block the ray has come to.
                int leaving = 0;
                leaveAt = std::numeric_limits<double>::infinity();
                for (int a = 0; a < 3; ++a) {
                    if (d[a] == 0.0) {
                        continue;
                    }
                    const std::int64_t face = d[a] > 0.0 ? block[a] + reach : block[a] - reach + 1;
                    const double at = (static_cast<double>(face * blockSize) - o[a]) * inverse[a];
                    if (at < leaveAt) {
                        leaveAt = at;
                        leaving = a;
                    }
                }
                if (leaveAt >= exit) {
                    inside = false;
                    break;
                }
                for (int a = 0; a < 3; ++a) {
                    if (a == leaving) {
                        block[a] += d[a] > 0.0 ? reach : -reach;
                    } else {
                        const double p =
                            std::clamp(o[a] + d[a] * leaveAt, 0.0, static_cast<double>(n[a] - 1));
                        block[a] = std::min(context_.blockOf(p), g.blocks[a] - 1);
                    }
                }
                if (block[leaving] < 0 || block[leaving] >= g.blocks[leaving]) {
                    inside = false;
                    break;
                }
                for (int a = 0; a < 3; ++a) {
                    blockEnd[a] = d[a] == 0.0
                                      ? std::numeric_limits<double>::infinity()
                                      : (static_cast<double>(
                                             (d[a] > 0.0 ? block[a] + 1 : block[a]) * blockSize) -
                                         o[a]) *
                                            inverse[a];
                }
                b = g.blockIndex(block[0], block[1], block[2]);
            }
            k = inside ? std::clamp<std::int64_t>(samples_.firstFrom(leaveAt), k + 1, stop_)
                       : stop_;
            continue;
        }
        const bool checkFinite = g.nonFinite[b] != 0;
        // Carry the run on through the following blocks that are not transparent either (nor
        // touch non-finite samples), so that batches are full; but only until it holds
        // kRunSamples, as most rays turn opaque within a few blocks and need no walk past that.
        double runExit = std::min({blockEnd[0], blockEnd[1], blockEnd[2]});
        const double extendTo = std::min(exit, t + kRunSamples * samples_.dt);
        const std::int64_t reach = checkFinite ? 0 : context_.runReach[b];
        if (reach > 1) {
            // Every block within reach - 1 of this one may be crossed: on to where the ray
            // leaves that cube at once (or where the run stops anyway).
            double cubeExit = std::numeric_limits<double>::infinity();
            for (int a = 0; a < 3; ++a) {
                if (d[a] != 0.0) {
                    const std::int64_t face = d[a] > 0.0 ? block[a] + reach : block[a] - reach + 1;
                    cubeExit = std::min(
                        cubeExit, (static_cast<double>(face * blockSize) - o[a]) * inverse[a]);
                }
            }
            runExit = std::max(runExit, std::min(extendTo, cubeExit));
        }
        while (reach <= 1 && !checkFinite && runExit < extendTo) {
            const int a = blockEnd[0] <= blockEnd[1] ? (blockEnd[0] <= blockEnd[2] ? 0 : 2)
                                                     : (blockEnd[1] <= blockEnd[2] ? 1 : 2);
            block[a] += d[a] > 0.0 ? 1 : -1;
            if (block[a] < 0 || block[a] >= g.blocks[a]) {
                break;
            }
            const std::int64_t following = g.blockIndex(block[0], block[1], block[2]);
            if (transparent[following] || g.nonFinite[following]) {
                break;
            }
            blockEnd[a] += blockDelta_[a];
            runExit = std::min({blockEnd[0], blockEnd[1], blockEnd[2]});
        }
        const double blockExit = std::min(exit, runExit);
        const std::int64_t end =
            std::clamp<std::int64_t>(samples_.firstFrom(blockExit), k + 1, stop_);
        run = {k, end, checkFinite};
        k_ = end;
        return true;
    }
    k_ = k;
    return false;
}

}  // namespace seisview::render::detail
