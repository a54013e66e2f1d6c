#pragma once
// Empty-space skipping over the min-max grid: how far each transparent block is from the nearest
// block that is not, so that a ray leaps the whole empty cube around it at once instead of one
// block at a time. Internal to the render layer.

#include <cstdint>
#include <vector>

namespace seisview::render::detail {

/// The largest distance kept: a ray leaps at most this many blocks at once.
constexpr std::uint8_t kMaxBlockDistance = 255;

/// For blocks[0] x blocks[1] x blocks[2] blocks (x fastest) and which are transparent, each
/// block's chessboard distance to the nearest block that is not, capped at kMaxBlockDistance:
/// 0 for a block that is not transparent, d when every block within d - 1 of it on each axis is
/// transparent (the grid's outside counts as transparent). Two raster passes over the 26
/// neighbours, which for unit weights give the chessboard distance exactly.
std::vector<std::uint8_t> blockDistances(const std::vector<std::uint8_t>& transparent,
                                         const std::int64_t blocks[3]);

}  // namespace seisview::render::detail
