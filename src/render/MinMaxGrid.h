#pragma once
// The ray caster's min-max grid: the range of quantised codes in each block of the volume, from
// which the block walk (IntervalIterator.h) tells the blocks a transfer function leaves
// transparent, and its cache file in a volume's derived cache. Internal to the render layer.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "seisview/render/QuantizedVolume.h"
#include "seisview/volume/Volume.h"

namespace seisview::render::detail {

/// Blocks of `block` voxels on each axis that share their border voxels, so the values a sample
/// inside a block interpolates from all lie in that block's range. Block (bx, by, bz) covers the
/// voxels bx * block .. (bx + 1) * block (clamped to the volume) along the samples, and so on;
/// blocks are stored x (samples) fastest. Ranges are codes of `mapping`, as float.
struct MinMaxGrid {
    int block = 8;
    std::int64_t blocks[3] = {1, 1, 1};
    CodeMapping mapping;
    std::vector<float> low;               // lowest code of each block
    std::vector<float> high;              // highest code
    std::vector<std::uint8_t> nonFinite;  // a block touching NaN or infinity

    MinMaxGrid() = default;
    /// Shaped for a volume of `dims`, every range empty (low +infinity, high -infinity), ready
    /// for reduceCodes, reduceSamples or mergeFine.
    MinMaxGrid(int blockSize, const volume::Dims& dims, const CodeMapping& codes);

    /// How many blocks around each transparent one are transparent too (blockDistances), for
    /// this set of transparent blocks.
    std::vector<std::uint8_t> distances(const std::vector<std::uint8_t>& transparent) const;

    std::int64_t blockIndex(std::int64_t bx, std::int64_t by, std::int64_t bz) const {
        return (bz * blocks[1] + by) * blocks[0] + bx;
    }

  private:
    // The distances for the last set of transparent blocks a render used: an opacity function
    // being edited changes it, a camera turning around the volume does not.
    mutable std::mutex distanceMutex_;
    mutable std::vector<std::uint8_t> lastTransparent_;
    mutable std::vector<std::uint8_t> lastDistance_;
};

/// Blocks of `blockSize` along an axis of `n` voxels (at least one).
inline std::int64_t blocksAlong(std::int64_t n, int blockSize) {
    return std::max<std::int64_t>(1, (n - 1 + blockSize - 1) / blockSize);
}

/// The ranges of the blocks in block row `bz` (along the inlines) from the quantised copy, code 0
/// marking a non-finite sample. Rows of different `bz` may be reduced concurrently.
void reduceCodes(const QuantizedVolume& codes, std::int64_t bz, MinMaxGrid& grid);
/// The ranges of every block from the float samples, mapped to codes by grid.mapping.
void reduceSamples(const volume::Volume& volume, MinMaxGrid& grid);
/// The ranges of every block of `grid`, whose block size is a multiple of fine.block, merged from
/// the fine grid of the same volume: exact, as the coarse block's voxels are its fine blocks'.
void mergeFine(const MinMaxGrid& fine, MinMaxGrid& grid);

/// The grid's file in a derived cache folder.
std::string gridCacheFile(const std::string& folder, Quantization quantization, int blockSize);
/// The grid that writeGrid left in `file` for this key, quantisation, block size and shape (and,
/// with codes, their mapping); null where it is missing, stale or not whole.
std::unique_ptr<MinMaxGrid> readGrid(const std::string& file, const std::string& key,
                                     Quantization quantization, int blockSize,
                                     const volume::Dims& dims, const QuantizedVolume* codes);
/// Writes the grid to `file` atomically; throws where it cannot.
void writeGrid(const std::string& file, const std::string& key, Quantization quantization,
               const MinMaxGrid& grid);

}  // namespace seisview::render::detail
