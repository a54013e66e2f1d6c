#pragma once
// The chain of levels of detail the ray caster picks from per frame: each level about half the
// last along every axis, low-pass filtered so that the chain does not alias, and spanning the same
// box in the world so that the rendered volume neither moves nor shrinks between levels. Internal
// to the render layer.
//
// Along an axis of n samples the next level has m = coarserSize(n) = ceil(n / 2) samples, except
// that an axis of n <= 2 keeps its n (one sample thick stays one sample thick) and is copied, not
// filtered. Coarse sample j sits at fine index c_j = j (n - 1) / (m - 1): the first and last
// samples of both levels coincide, and the coarse spacing is h = (n - 1) / (m - 1) fine voxels
// (2 for odd n, a little more for even n).
//
// Values: each coarse sample is a weighted mean of the fine samples, separable over the three
// axes (the weight of a fine sample is the product of its three 1-D weights). The 1-D weight of
// fine sample i for coarse sample j is the tent filter of half-width h centred on c_j applied to
// the fine samples' linear interpolant (what the ray caster samples) over [0, n - 1]:
//     w_ij = integral over [0, n - 1] of hat(x - i) * tent((x - c_j) / h) dx,
// hat and tent being 1 - |u| on |u| < 1, 0 elsewhere. So a fine sample weighs in while
// |i - c_j| < h + 1. Integrating against the interpolant, rather than sampling the tent at the
// fine samples, makes the mean of a linear ramp exactly its value at c_j wherever the tent lies
// inside the volume even when h is not an integer (the sampled tent's centroid is off c_j by up
// to a few hundredths of a voxel then); a constant stays exactly constant everywhere.
//
// Samples that are not finite (NaN, +inf, -inf) are left out of the mean, its weights
// renormalised over the finite ones: the weighted sum and the sum of weights are filtered
// separately through the three passes and divided at the end, so that the result equals the
// direct 3-D renormalised mean exactly, whatever the pattern of missing samples. A coarse sample
// whose fine samples (those of non-zero weight) are all not finite is NaN. This is the rule
// QuantizedVolume follows: infinities, like NaN, are left out of the value range and coded 0, drawn
// transparent; carrying an infinity into the coarse level would instead blank (or saturate) the
// whole neighbourhood of one bad sample, and inf - inf would make NaN from finite neighbours.
// Finite input therefore always gives finite output. Sums are in double; the result is rounded to
// float once.
//
// Work: the fine volume is read once, inline by inline in ascending order within each of the
// pool's tasks (a mapped volume under a SequentialPass); each task owns a run of coarse inlines
// and also reduces the two or three fine inlines its run shares with the next. Per fine inline:
// the sample pass (n_c x n_s -> n_c x m_s), then the crossline pass (-> m_c x m_s); each coarse
// inline then sums the reduced fine inlines under its tent. The result does not depend on the
// number of threads or the split into tasks: every coarse sample is summed in the same order.
//
// Peak memory: the coarse level (m_s m_c m_i floats; 64 MB for 512^3) plus, per worker, about
// 2 (R + 1) m_s m_c + 2 m_s n_c doubles, R <= 7 the most fine inlines under one coarse inline's
// tent (5 for odd n): about 10 MB per worker for 512^3.

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "seisview/render/QuantizedVolume.h"
#include "seisview/render/Reference.h"
#include "seisview/volume/Volume.h"

namespace seisview::render {
class ThreadPool;
}

namespace seisview::render::detail {

/// One level of detail: its samples (in memory) and where they sit in the world.
struct Level {
    volume::Volume volume;
    Placement placement;
};

/// The samples along an axis of n at the next coarser level: ceil(n / 2), or n when n <= 2.
std::int64_t coarserSize(std::int64_t n);
/// coarserSize of each axis.
volume::Dims coarserDims(const volume::Dims& dims);

/// Thrown when the progress callback returns false.
/// A QuantizationCancelled: whoever cancels a volume's preparation catches one kind.
class LevelsCancelled : public QuantizationCancelled {
  public:
    LevelsCancelled()
        : QuantizationCancelled("the levels of detail of the volume were cancelled") {}
};

/// Where the level one coarser than a volume of `fine` placed by `placement` sits: the same
/// origin, each spacing times that axis's h (1 for an axis kept).
Placement coarserPlacement(const volume::Dims& fine, const Placement& placement);

/// The level one coarser than `volume` (placed by `placement`): dimensions coarserDims, the same
/// origin, each spacing times that axis's h (1 for an axis kept). Runs on all of the pool's
/// threads. `progress` (the fraction of coarse inlines done, 0..1) is called after each coarse
/// inline, from the pool's threads but never two at once; returning false stops the work and
/// throws LevelsCancelled. Throws std::invalid_argument for an empty volume, and the volume's
/// VolumeError when a mapped volume was truncated under it.
Level coarserLevel(const volume::Volume& volume, const Placement& placement, ThreadPool& pool,
                   const QuantizeProgress& progress = {});

/// The same level (dimensions, placement, progress, errors) point-sampled instead of filtered:
/// each coarse sample the fine samples' trilinear interpolant at its position (for an odd axis
/// exactly every other fine sample), non-finite corners left out with the weights renormalised,
/// NaN where every corner of non-zero weight is not finite. It keeps the amplitudes a transfer
/// function classifies: a low-pass level of band-limited seismic, or of noise, loses the peaks
/// that a steep opacity function shows, and draws fainter than the volume (docs/performance.md);
/// point samples alias instead. What the ray caster's levels are made of.
Level sampledLevel(const volume::Volume& volume, const Placement& placement, ThreadPool& pool,
                   const QuantizeProgress& progress = {});

struct LevelChainOptions {
    /// The chain ends at the first level whose largest axis is at most this (>= 2).
    std::int64_t stopSize = 32;
    /// At most this many levels; 0: no limit.
    int maxLevels = 0;
};

/// Levels 1, 2, ... (level 0 is `volume` itself and is not copied), each made by coarserLevel
/// from the one before, until the largest axis is at most options.stopSize or maxLevels are made;
/// empty when `volume` is already that small. Progress over the whole chain (each level weighted
/// by the samples it reads), cancel and errors as for coarserLevel. A 512^3 volume gives 256^3,
/// 128^3, 64^3 and 32^3.
std::vector<Level> levelChain(const volume::Volume& volume, const Placement& placement,
                              ThreadPool& pool, const LevelChainOptions& options = {},
                              const QuantizeProgress& progress = {});

}  // namespace seisview::render::detail
