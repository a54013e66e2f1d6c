#include "MinMaxGrid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "CacheFile.h"
#include "EmptySpace.h"

namespace seisview::render::detail {
namespace {

// The grid cache file: magic, then fixed fields in this machine's (little-endian) byte order,
// the key, then the blocks' lowest codes, highest codes (float32) and non-finite flags, then the
// checksum of all of that (detail::Checksum): a damaged range could hide visible blocks.
constexpr char kGridMagic[8] = {'S', 'V', 'G', 'R', 'I', 'D', '0', '2'};

// Each row of codes reduced per block along the samples, then merged into the blocks of the
// rows that share it.
template <typename Code>
void reduceBlocks(const Code* codes, const std::int64_t n[3], std::int64_t bz, MinMaxGrid& g) {
    const int block = g.block;
    const auto rowBlocks = static_cast<std::size_t>(g.blocks[0]);
    std::vector<std::uint32_t> rowLow(rowBlocks);
    std::vector<std::uint32_t> rowHigh(rowBlocks);
    std::vector<std::uint8_t> rowBad(rowBlocks);
    const std::int64_t k0 = bz * block;
    const std::int64_t k1 = std::min(n[2] - 1, (bz + 1) * block);
    for (std::int64_t k = k0; k <= k1; ++k) {
        for (std::int64_t j = 0; j < n[1]; ++j) {
            const Code* row =
                codes + static_cast<std::uint64_t>(k * n[1] + j) * static_cast<std::uint64_t>(n[0]);
            for (std::size_t bx = 0; bx < rowBlocks; ++bx) {
                const std::int64_t i0 = static_cast<std::int64_t>(bx) * block;
                const std::int64_t i1 = std::min(n[0] - 1, i0 + block);
                std::uint32_t lo = 0xFFFFFFFFu;
                std::uint32_t hi = 0;
                std::uint32_t bad = 0;
                for (std::int64_t i = i0; i <= i1; ++i) {
                    const std::uint32_t c = row[i];
                    bad |= c == 0 ? 1u : 0u;  // code 0: not finite, in no range
                    lo = std::min(lo, c == 0 ? 0xFFFFFFFFu : c);
                    hi = std::max(hi, c);
                }
                rowLow[bx] = lo;
                rowHigh[bx] = hi;
                rowBad[bx] = static_cast<std::uint8_t>(bad);
            }
            // A row on a block border belongs to the blocks on both sides.
            for (std::int64_t by : {j / block, j / block - 1}) {
                if (by < 0 || by >= g.blocks[1] || j > (by + 1) * block) {
                    continue;
                }
                for (std::size_t bx = 0; bx < rowBlocks; ++bx) {
                    const auto b = static_cast<std::size_t>(
                        g.blockIndex(static_cast<std::int64_t>(bx), by, bz));
                    if (rowLow[bx] <= rowHigh[bx]) {
                        g.low[b] = std::min(g.low[b], static_cast<float>(rowLow[bx]));
                        g.high[b] = std::max(g.high[b], static_cast<float>(rowHigh[bx]));
                    }
                    g.nonFinite[b] |= rowBad[bx];
                }
            }
        }
    }
}

}  // namespace

MinMaxGrid::MinMaxGrid(int blockSize, const volume::Dims& dims, const CodeMapping& codes)
    : block(blockSize), mapping(codes) {
    const std::int64_t n[3] = {dims.samples, dims.crosslines, dims.inlines};
    for (int a = 0; a < 3; ++a) {
        blocks[a] = blocksAlong(n[a], blockSize);
    }
    const auto count = static_cast<std::size_t>(blocks[0] * blocks[1] * blocks[2]);
    low.assign(count, std::numeric_limits<float>::infinity());
    high.assign(count, -std::numeric_limits<float>::infinity());
    nonFinite.assign(count, 0);
}

std::vector<std::uint8_t> MinMaxGrid::distances(
    const std::vector<std::uint8_t>& transparent) const {
    const std::lock_guard<std::mutex> lock(distanceMutex_);
    if (transparent != lastTransparent_) {
        lastDistance_ = blockDistances(transparent, blocks);
        lastTransparent_ = transparent;
    }
    return lastDistance_;
}

void reduceCodes(const QuantizedVolume& codes, std::int64_t bz, MinMaxGrid& grid) {
    const volume::Dims& d = codes.dims();
    const std::int64_t n[3] = {d.samples, d.crosslines, d.inlines};
    codes.bits() == 8 ? reduceBlocks(codes.codes8(), n, bz, grid)
                      : reduceBlocks(codes.codes16(), n, bz, grid);
}

void reduceSamples(const volume::Volume& volume, MinMaxGrid& g) {
    const volume::Dims& d = volume.dims();
    const std::int64_t n[3] = {d.samples, d.crosslines, d.inlines};
    const int blockSize = g.block;
    for (std::int64_t bz = 0; bz < g.blocks[2]; ++bz) {
        for (std::int64_t by = 0; by < g.blocks[1]; ++by) {
            for (std::int64_t bx = 0; bx < g.blocks[0]; ++bx) {
                const std::int64_t b = g.blockIndex(bx, by, bz);
                float lo = std::numeric_limits<float>::infinity();
                float hi = -lo;
                std::uint8_t bad = 0;
                const std::int64_t k1 = std::min(n[2] - 1, (bz + 1) * blockSize);
                const std::int64_t j1 = std::min(n[1] - 1, (by + 1) * blockSize);
                const std::int64_t i1 = std::min(n[0] - 1, (bx + 1) * blockSize);
                for (std::int64_t k = bz * blockSize; k <= k1; ++k) {
                    for (std::int64_t j = by * blockSize; j <= j1; ++j) {
                        const std::uint64_t row = volume.index(0, j, k);
                        for (std::int64_t i = bx * blockSize; i <= i1; ++i) {
                            const float v = volume.data()[row + i];
                            if (!std::isfinite(v)) {
                                bad = 1;
                                continue;
                            }
                            const auto c = static_cast<float>(g.mapping.codeOf(v));
                            lo = std::min(lo, c);
                            hi = std::max(hi, c);
                        }
                    }
                }
                g.low[b] = lo;
                g.high[b] = hi;
                g.nonFinite[b] = bad;
            }
        }
    }
}

void mergeFine(const MinMaxGrid& fine, MinMaxGrid& g) {
    const std::int64_t f = g.block / fine.block;
    for (std::int64_t bz = 0; bz < g.blocks[2]; ++bz) {
        for (std::int64_t by = 0; by < g.blocks[1]; ++by) {
            for (std::int64_t bx = 0; bx < g.blocks[0]; ++bx) {
                const auto b = static_cast<std::size_t>(g.blockIndex(bx, by, bz));
                for (std::int64_t z = bz * f; z < std::min((bz + 1) * f, fine.blocks[2]); ++z) {
                    for (std::int64_t y = by * f; y < std::min((by + 1) * f, fine.blocks[1]); ++y) {
                        for (std::int64_t x = bx * f; x < std::min((bx + 1) * f, fine.blocks[0]);
                             ++x) {
                            const auto i = static_cast<std::size_t>(fine.blockIndex(x, y, z));
                            g.low[b] = std::min(g.low[b], fine.low[i]);
                            g.high[b] = std::max(g.high[b], fine.high[i]);
                            g.nonFinite[b] |= fine.nonFinite[i];
                        }
                    }
                }
            }
        }
    }
}

std::string gridCacheFile(const std::string& folder, Quantization quantization, int blockSize) {
    return (std::filesystem::path(folder) / ("grid-" + std::string(quantizationName(quantization)) +
                                             "-" + std::to_string(blockSize) + ".bin"))
        .string();
}

std::unique_ptr<MinMaxGrid> readGrid(const std::string& file, const std::string& key,
                                     Quantization quantization, int blockSize,
                                     const volume::Dims& dims, const QuantizedVolume* codes) {
    // Small (9 bytes a block): read whole, its checksum verified before any field is believed.
    std::string bytes;
    {
        std::ifstream whole(file, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(whole), std::istreambuf_iterator<char>());
    }
    std::uint64_t stored = 0;
    if (bytes.size() < sizeof(kGridMagic) + sizeof(stored)) {
        return nullptr;
    }
    std::memcpy(&stored, bytes.data() + bytes.size() - sizeof(stored), sizeof(stored));
    bytes.resize(bytes.size() - sizeof(stored));
    if (stored != checksumOf(bytes.data(), bytes.size())) {
        return nullptr;  // damaged, cut short or extended
    }
    std::istringstream in(bytes);
    char magic[sizeof(kGridMagic)] = {};
    std::int32_t storedQuantization = -1;
    std::int32_t storedBlock = 0;
    auto g = std::make_unique<MinMaxGrid>();
    std::uint64_t keyLength = 0;
    if (!in.read(magic, sizeof(magic)) || !std::equal(magic, magic + sizeof(magic), kGridMagic) ||
        !readValue(in, storedQuantization) || !readValue(in, storedBlock) ||
        !readValue(in, g->blocks[0]) || !readValue(in, g->blocks[1]) ||
        !readValue(in, g->blocks[2]) || !readValue(in, g->mapping.offset) ||
        !readValue(in, g->mapping.scale) || !readValue(in, g->mapping.maxCode) ||
        !readValue(in, keyLength) || keyLength != key.size()) {
        return nullptr;
    }
    std::string storedKey(key.size(), '\0');
    if (!in.read(storedKey.data(), static_cast<std::streamsize>(storedKey.size())) ||
        storedKey != key || storedQuantization != static_cast<std::int32_t>(quantization) ||
        storedBlock != blockSize) {
        return nullptr;
    }
    const std::int64_t n[3] = {dims.samples, dims.crosslines, dims.inlines};
    for (int a = 0; a < 3; ++a) {
        if (g->blocks[a] != blocksAlong(n[a], blockSize)) {
            return nullptr;
        }
    }
    // Its codes must mean what the quantised copy's mean.
    if (codes != nullptr && (g->mapping.offset != codes->mapping().offset ||
                             g->mapping.scale != codes->mapping().scale ||
                             g->mapping.maxCode != codes->mapping().maxCode)) {
        return nullptr;
    }
    const auto count = static_cast<std::size_t>(g->blocks[0] * g->blocks[1] * g->blocks[2]);
    g->block = blockSize;
    g->low.resize(count);
    g->high.resize(count);
    g->nonFinite.resize(count);
    in.read(reinterpret_cast<char*>(g->low.data()), static_cast<std::streamsize>(count * 4));
    in.read(reinterpret_cast<char*>(g->high.data()), static_cast<std::streamsize>(count * 4));
    in.read(reinterpret_cast<char*>(g->nonFinite.data()), static_cast<std::streamsize>(count));
    if (!in || in.peek() != std::char_traits<char>::eof()) {
        return nullptr;  // cut short, or longer than a grid of this shape
    }
    return g;
}

void writeGrid(const std::string& file, const std::string& key, Quantization quantization,
               const MinMaxGrid& g) {
    // Made in memory (9 bytes an 8^3 block) to be checksummed before it is written.
    std::ostringstream out;
    out.write(kGridMagic, sizeof(kGridMagic));
    writeValue(out, static_cast<std::int32_t>(quantization));
    writeValue(out, static_cast<std::int32_t>(g.block));
    for (const std::int64_t blocks : g.blocks) {
        writeValue(out, blocks);
    }
    writeValue(out, g.mapping.offset);
    writeValue(out, g.mapping.scale);
    writeValue(out, g.mapping.maxCode);
    writeValue(out, static_cast<std::uint64_t>(key.size()));
    out.write(key.data(), static_cast<std::streamsize>(key.size()));
    out.write(reinterpret_cast<const char*>(g.low.data()),
              static_cast<std::streamsize>(g.low.size() * 4));
    out.write(reinterpret_cast<const char*>(g.high.data()),
              static_cast<std::streamsize>(g.high.size() * 4));
    out.write(reinterpret_cast<const char*>(g.nonFinite.data()),
              static_cast<std::streamsize>(g.nonFinite.size()));
    const std::string bytes = out.str();
    writeFileAtomically(file, "the min-max grid's cache", [&](std::ostream& stream) {
        stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        writeValue(stream, checksumOf(bytes.data(), bytes.size()));
    });
}

}  // namespace seisview::render::detail
