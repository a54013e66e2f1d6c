#include "EmptySpace.h"

#include <algorithm>
#include <stdexcept>

namespace seisview::render::detail {

std::vector<std::uint8_t> blockDistances(const std::vector<std::uint8_t>& transparent,
                                         const std::int64_t blocks[3]) {
    const std::int64_t nx = blocks[0];
    const std::int64_t ny = blocks[1];
    const std::int64_t nz = blocks[2];
    if (nx < 1 || ny < 1 || nz < 1 ||
        static_cast<std::int64_t>(transparent.size()) != nx * ny * nz) {
        throw std::invalid_argument("block distances: the transparency does not match the grid");
    }
    // The grid with a border of one block on each side that is as far as can be, so that the
    // passes read every neighbour without a bounds test.
    const std::int64_t px = nx + 2;
    const std::int64_t py = ny + 2;
    const std::int64_t pz = nz + 2;
    std::vector<std::uint8_t> padded(static_cast<std::size_t>(px * py * pz), kMaxBlockDistance);
    const auto at = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
        return static_cast<std::size_t>(((z + 1) * py + (y + 1)) * px + (x + 1));
    };
    for (std::int64_t z = 0; z < nz; ++z) {
        for (std::int64_t y = 0; y < ny; ++y) {
            for (std::int64_t x = 0; x < nx; ++x) {
                if (!transparent[static_cast<std::size_t>((z * ny + y) * nx + x)]) {
                    padded[at(x, y, z)] = 0;
                }
            }
        }
    }
    // The 13 neighbours that precede a block in raster order (dz = -1; or dz = 0, dy = -1; or
    // dz = dy = 0, dx = -1); those that follow it are their negatives.
    std::ptrdiff_t before[13];
    int count = 0;
    for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                if (dz == -1 || (dz == 0 && (dy == -1 || (dy == 0 && dx == -1)))) {
                    before[count++] = (dz * py + dy) * px + dx;
                }
            }
        }
    }
    // Forward, then backward: each block takes one more than the least of the neighbours the
    // pass has already visited.
    const auto relax = [&](std::size_t i, int sign) {
        std::uint8_t& d = padded[i];
        if (d == 0) {
            return;
        }
        unsigned nearest = d;
        for (const std::ptrdiff_t offset : before) {
            const auto neighbour =
                static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + sign * offset);
            nearest = std::min(nearest, padded[neighbour] + 1u);
        }
        d = static_cast<std::uint8_t>(std::min<unsigned>(nearest, kMaxBlockDistance));
    };
    for (std::int64_t z = 0; z < nz; ++z) {
        for (std::int64_t y = 0; y < ny; ++y) {
            for (std::int64_t x = 0; x < nx; ++x) {
                relax(at(x, y, z), 1);
            }
        }
    }
    for (std::int64_t z = nz - 1; z >= 0; --z) {
        for (std::int64_t y = ny - 1; y >= 0; --y) {
            for (std::int64_t x = nx - 1; x >= 0; --x) {
                relax(at(x, y, z), -1);
            }
        }
    }
    std::vector<std::uint8_t> distance(transparent.size());
    for (std::int64_t z = 0; z < nz; ++z) {
        for (std::int64_t y = 0; y < ny; ++y) {
            for (std::int64_t x = 0; x < nx; ++x) {
                distance[static_cast<std::size_t>((z * ny + y) * nx + x)] = padded[at(x, y, z)];
            }
        }
    }
    return distance;
}

}  // namespace seisview::render::detail
