#include "seisview/render/RayCaster.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "CacheFile.h"
#include "ClipIntervals.h"
#include "EmptySpace.h"
#include "RayRun.h"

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

// The block sizes the renderer chooses between (RenderOptions::blockSize 0): the coarse one
// where fewer than kCoarseBelow of the fine blocks are transparent. Measured on a 256^3 survey,
// a typical seismic function leaves 1 % of 8^3 blocks transparent and renders 5-7 % faster on
// 16^3 blocks; a sparse one leaves 90 % and renders 12-16 % slower on them.
constexpr int kFineBlock = 8;
constexpr int kCoarseBlock = 16;
constexpr double kCoarseBelow = 0.1;

// Premultiplied, opacity-corrected classification at every 2^shift-th code (entry i stands for
// code i << shift), interpolated between entries. 4097 entries (64 KiB) stay in the first-level
// caches where one per 16-bit code (1 MiB) did not; between entries lies at most 1/4096 of the
// volume's range, over which a piecewise-linear function is linear except at its points.
constexpr int kTableBits = 12;

struct Classification {
    int shift = 0;
    std::vector<std::array<float, 4>> entries;
    std::vector<std::uint32_t> opaqueBefore;  // entries with alpha > 0 below each index

    /// Whether every entry that interpolating codes lo .. hi reads with a weight is transparent:
    /// the entries around each position, and the one above only where a fraction reaches it.
    bool transparentBetween(double lo, double hi) const {
        const double first = std::floor(std::ldexp(lo, -shift));
        const double top = std::ldexp(hi, -shift);
        const double below = std::floor(top);
        const auto end =
            std::min(static_cast<std::size_t>(below) + (top > below ? 2 : 1), entries.size());
        return opaqueBefore[end] == opaqueBefore[static_cast<std::size_t>(first)];
    }
};

Classification classify(const TransferFunction& transfer, const CodeMapping& mapping,
                        double sampleDistance) {
    Classification c;
    int bits = 0;
    while ((std::uint32_t{1} << bits) <= mapping.maxCode) {
        ++bits;
    }
    c.shift = std::max(0, bits - kTableBits);
    // Up to the entry above the largest code, so that every code has two entries around it.
    c.entries.resize((mapping.maxCode >> c.shift) + 2);
    for (std::size_t i = 0; i < c.entries.size(); ++i) {
        const double value = mapping.valueOf(static_cast<double>(i << c.shift));
        const double a = correctedOpacity(transfer.opacity.evaluate(value), sampleDistance,
                                          transfer.unitDistance);
        const Rgb rgb = transfer.color.evaluate(value);
        c.entries[i] = {static_cast<float>(rgb.r * a), static_cast<float>(rgb.g * a),
                        static_cast<float>(rgb.b * a), static_cast<float>(a)};
    }
    c.opaqueBefore.assign(c.entries.size() + 1, 0);
    for (std::size_t i = 0; i < c.entries.size(); ++i) {
        c.opaqueBefore[i + 1] = c.opaqueBefore[i] + (c.entries[i][3] > 0.0f);
    }
    return c;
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

// The min-max grid: blocks of `block` voxels on each axis that share their border voxels, so the
// values a sample inside a block interpolates from all lie in that block's range.
struct RayCaster::Grid {
    int block = 8;
    std::int64_t blocks[3] = {1, 1, 1};
    CodeMapping mapping;
    std::vector<float> low;               // lowest code of each block
    std::vector<float> high;              // highest code
    std::vector<std::uint8_t> nonFinite;  // a block touching NaN or infinity

    // The distances for the last set of transparent blocks a render used: an opacity function
    // being edited changes it, a camera turning around the volume does not.
    mutable std::mutex distanceMutex;
    mutable std::vector<std::uint8_t> lastTransparent;
    mutable std::vector<std::uint8_t> lastDistance;

    std::vector<std::uint8_t> distances(const std::vector<std::uint8_t>& transparent) const {
        const std::lock_guard<std::mutex> lock(distanceMutex);
        if (transparent != lastTransparent) {
            lastDistance = detail::blockDistances(transparent, blocks);
            lastTransparent = transparent;
        }
        return lastDistance;
    }

    std::int64_t blockIndex(std::int64_t bx, std::int64_t by, std::int64_t bz) const {
        return (bz * blocks[1] + by) * blocks[0] + bx;
    }
};

// The ranges of the blocks in block row `bz` (along the inlines): each row of codes reduced per
// block along the samples, then merged into the blocks of the rows that share it.
template <typename Code>
void RayCaster::reduceBlocks(const Code* codes, const std::int64_t n[3], std::int64_t bz, Grid& g) {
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

RayCaster::RayCaster(volume::Volume volume, Placement placement, unsigned threads)
    : volume_(std::move(volume)), placement_(placement), pool_(threads) {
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
    std::lock_guard<std::mutex> lock(writerMutex_);
    if (cacheWriter_.joinable()) {
        cacheWriter_.join();
    }
}

RenderOptions RayCaster::interactiveOptions(const RenderOptions& still, double stillSeconds,
                                            double budgetSeconds) const {
    RenderOptions fast = still;
    if (!(stillSeconds > budgetSeconds) || !(budgetSeconds > 0.0)) {
        return fast;
    }
    double speedup = stillSeconds / budgetSeconds;
    const double stillRays = std::max(1.0, still.imageSampleDistance);
    const double fewerRays = std::min(2.0, std::sqrt(speedup));
    speedup /= fewerRays * fewerRays;
    const double longerSteps = std::clamp(speedup, 1.0, 2.0);
    speedup /= longerSteps;
    const double fewerStill = std::clamp(std::sqrt(speedup), 1.0, 2.0);
    fast.imageSampleDistance = stillRays * fewerRays * fewerStill;
    const double smallest =
        std::min({placement_.spacing.x, placement_.spacing.y, placement_.spacing.z});
    const double stillStep = still.sampleDistance > 0.0 ? still.sampleDistance : 0.5 * smallest;
    fast.sampleDistance = stillStep * longerSteps;
    return fast;
}

namespace {

// The grid cache file: magic, then fixed fields in this machine's (little-endian) byte order,
// the key, then the blocks' lowest codes, highest codes (float32) and non-finite flags, then the
// checksum of all of that (detail::Checksum): a damaged range could hide visible blocks.
constexpr char kGridMagic[8] = {'S', 'V', 'G', 'R', 'I', 'D', '0', '2'};

}  // namespace

std::unique_ptr<RayCaster::Grid> RayCaster::readGrid(const std::string& file,
                                                     const std::string& key,
                                                     Quantization quantization, int blockSize,
                                                     const volume::Dims& dims,
                                                     const QuantizedVolume* codes) {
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
    if (stored != detail::checksumOf(bytes.data(), bytes.size())) {
        return nullptr;  // damaged, cut short or extended
    }
    std::istringstream in(bytes);
    char magic[sizeof(kGridMagic)] = {};
    std::int32_t storedQuantization = -1;
    std::int32_t storedBlock = 0;
    auto g = std::make_unique<Grid>();
    std::uint64_t keyLength = 0;
    if (!in.read(magic, sizeof(magic)) || !std::equal(magic, magic + sizeof(magic), kGridMagic) ||
        !detail::readValue(in, storedQuantization) || !detail::readValue(in, storedBlock) ||
        !detail::readValue(in, g->blocks[0]) || !detail::readValue(in, g->blocks[1]) ||
        !detail::readValue(in, g->blocks[2]) || !detail::readValue(in, g->mapping.offset) ||
        !detail::readValue(in, g->mapping.scale) || !detail::readValue(in, g->mapping.maxCode) ||
        !detail::readValue(in, keyLength) || keyLength != key.size()) {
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
        if (g->blocks[a] != std::max<std::int64_t>(1, (n[a] - 1 + blockSize - 1) / blockSize)) {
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

void RayCaster::writeGrid(const std::string& file, const std::string& key,
                          Quantization quantization, const Grid& g) {
    // Made in memory (9 bytes an 8^3 block) to be checksummed before it is written.
    std::ostringstream out;
    out.write(kGridMagic, sizeof(kGridMagic));
    detail::writeValue(out, static_cast<std::int32_t>(quantization));
    detail::writeValue(out, static_cast<std::int32_t>(g.block));
    for (const std::int64_t blocks : g.blocks) {
        detail::writeValue(out, blocks);
    }
    detail::writeValue(out, g.mapping.offset);
    detail::writeValue(out, g.mapping.scale);
    detail::writeValue(out, g.mapping.maxCode);
    detail::writeValue(out, static_cast<std::uint64_t>(key.size()));
    out.write(key.data(), static_cast<std::streamsize>(key.size()));
    out.write(reinterpret_cast<const char*>(g.low.data()),
              static_cast<std::streamsize>(g.low.size() * 4));
    out.write(reinterpret_cast<const char*>(g.high.data()),
              static_cast<std::streamsize>(g.high.size() * 4));
    out.write(reinterpret_cast<const char*>(g.nonFinite.data()),
              static_cast<std::streamsize>(g.nonFinite.size()));
    const std::string bytes = out.str();
    detail::writeFileAtomically(file, "the min-max grid's cache", [&](std::ostream& stream) {
        stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        detail::writeValue(stream, detail::checksumOf(bytes.data(), bytes.size()));
    });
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
    const std::string file =
        (std::filesystem::path(cache->folder) / ("quantized-" + std::to_string(bits) + ".bin"))
            .string();
    slot = QuantizedVolume::readCache(file, cache->key, volume_.dims(), bits, progress);
    if (!slot) {
        slot = std::make_unique<QuantizedVolume>(volume_, bits, &pool_, progress);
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
    std::lock_guard<std::mutex> lock(problemMutex_);
    return cacheProblem_;
}

void RayCaster::prepare(Quantization quantization, int blockSize,
                        const QuantizeProgress& progress) {
    if (quantization != Quantization::Float) {
        (void)quantized(quantization == Quantization::Bits8 ? 8 : 16, progress);
    }
    (void)grid(quantization, blockSize == 0 ? kFineBlock : blockSize);
}

const RayCaster::Grid& RayCaster::grid(Quantization quantization, int blockSize) {
    const int bits = quantization == Quantization::Bits8 ? 8 : 16;
    const QuantizedVolume* codes = quantization == Quantization::Float ? nullptr : &quantized(bits);
    // A multiple of the fine block size is merged from the fine grid: O(blocks), exact (blocks
    // share their borders, so a coarse block's voxels are its fine blocks' voxels).
    const Grid* fine = blockSize > kFineBlock && blockSize % kFineBlock == 0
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
    const std::string file = cacheable ? (std::filesystem::path(cache->folder) /
                                          ("grid-" + std::string(quantizationName(quantization)) +
                                           "-" + std::to_string(blockSize) + ".bin"))
                                             .string()
                                       : std::string();
    if (cacheable) {
        slot = readGrid(file, cache->key, quantization, blockSize, volume_.dims(), codes);
        if (slot) {
            return *slot;
        }
    }
    const auto keep = [&](std::unique_ptr<Grid> made) -> const Grid& {
        if (cacheable) {
            try {
                volume_.throwIfDamaged();  // a grid of a volume cut short is not kept
                writeGrid(file, cache->key, quantization, *made);
            } catch (const std::exception& e) {
                const std::lock_guard<std::mutex> problem(problemMutex_);
                cacheProblem_ = e.what();
            }
        }
        slot = std::move(made);
        return *slot;
    };
    auto g = std::make_unique<Grid>();
    g->block = blockSize;
    const volume::Dims& d = volume_.dims();
    const std::int64_t n[3] = {d.samples, d.crosslines, d.inlines};
    g->mapping = codes != nullptr ? codes->mapping() : codeMapping(volume_, 16, &pool_);
    for (int a = 0; a < 3; ++a) {
        g->blocks[a] = std::max<std::int64_t>(1, (n[a] - 1 + blockSize - 1) / blockSize);
    }
    const std::int64_t count = g->blocks[0] * g->blocks[1] * g->blocks[2];
    const volume::Volume::SequentialPass pass(volume_);
    g->low.assign(static_cast<std::size_t>(count), std::numeric_limits<float>::infinity());
    g->high.assign(static_cast<std::size_t>(count), -std::numeric_limits<float>::infinity());
    g->nonFinite.assign(static_cast<std::size_t>(count), 0);
    if (fine != nullptr) {
        const std::int64_t f = blockSize / kFineBlock;
        for (std::int64_t bz = 0; bz < g->blocks[2]; ++bz) {
            for (std::int64_t by = 0; by < g->blocks[1]; ++by) {
                for (std::int64_t bx = 0; bx < g->blocks[0]; ++bx) {
                    const auto b = static_cast<std::size_t>(g->blockIndex(bx, by, bz));
                    for (std::int64_t z = bz * f; z < std::min((bz + 1) * f, fine->blocks[2]);
                         ++z) {
                        for (std::int64_t y = by * f; y < std::min((by + 1) * f, fine->blocks[1]);
                             ++y) {
                            for (std::int64_t x = bx * f;
                                 x < std::min((bx + 1) * f, fine->blocks[0]); ++x) {
                                const auto i = static_cast<std::size_t>(fine->blockIndex(x, y, z));
                                g->low[b] = std::min(g->low[b], fine->low[i]);
                                g->high[b] = std::max(g->high[b], fine->high[i]);
                                g->nonFinite[b] |= fine->nonFinite[i];
                            }
                        }
                    }
                }
            }
        }
        slot = std::move(g);
        return *slot;
    }
    if (codes != nullptr) {
        // One pass over the codes, a block row of inlines a task (border rows twice: blocks
        // share them), each row reduced per block with loops the compiler vectorises.
        pool_.run(g->blocks[2], [&](std::int64_t bz, unsigned) {
            codes->bits() == 8 ? reduceBlocks(codes->codes8(), n, bz, *g)
                               : reduceBlocks(codes->codes16(), n, bz, *g);
        });
        return keep(std::move(g));
    }
    for (std::int64_t bz = 0; bz < g->blocks[2]; ++bz) {
        for (std::int64_t by = 0; by < g->blocks[1]; ++by) {
            for (std::int64_t bx = 0; bx < g->blocks[0]; ++bx) {
                const std::int64_t b = g->blockIndex(bx, by, bz);
                float lo = std::numeric_limits<float>::infinity();
                float hi = -lo;
                std::uint8_t bad = 0;
                const std::int64_t k1 = std::min(n[2] - 1, (bz + 1) * blockSize);
                const std::int64_t j1 = std::min(n[1] - 1, (by + 1) * blockSize);
                const std::int64_t i1 = std::min(n[0] - 1, (bx + 1) * blockSize);
                for (std::int64_t k = bz * blockSize; k <= k1; ++k) {
                    for (std::int64_t j = by * blockSize; j <= j1; ++j) {
                        const std::uint64_t row = volume_.index(0, j, k);
                        for (std::int64_t i = bx * blockSize; i <= i1; ++i) {
                            const float v = volume_.data()[row + i];
                            if (!std::isfinite(v)) {
                                bad = 1;
                                continue;
                            }
                            const auto c = static_cast<float>(g->mapping.codeOf(v));
                            lo = std::min(lo, c);
                            hi = std::max(hi, c);
                        }
                    }
                }
                g->low[b] = lo;
                g->high[b] = hi;
                g->nonFinite[b] = bad;
            }
        }
    }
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
    const volume::Dims& dims = volume_.dims();
    const double smallest =
        std::min({placement_.spacing.x, placement_.spacing.y, placement_.spacing.z});
    const double dt = options.sampleDistance > 0.0 ? options.sampleDistance : 0.5 * smallest;
    const Quantization q = options.quantization;
    const QuantizedVolume* codes =
        q == Quantization::Float ? nullptr : &quantized(q == Quantization::Bits8 ? 8 : 16);
    const Grid* chosen = &grid(q, options.blockSize == 0 ? kFineBlock : options.blockSize);
    const Classification table = classify(transfer, chosen->mapping, dt);
    // Transparent blocks for this opacity function: O(blocks) with the prefix counts.
    const auto transparentBlocks = [&](const Grid& grid) {
        std::vector<std::uint8_t> transparent(grid.low.size(), 0);
        if (options.emptySpaceSkipping) {
            for (std::size_t b = 0; b < grid.low.size(); ++b) {
                transparent[b] = !(grid.low[b] <= grid.high[b])  // only non-finite samples
                                 || table.transparentBetween(grid.low[b], grid.high[b]);
            }
        }
        return transparent;
    };
    std::vector<std::uint8_t> transparent = transparentBlocks(*chosen);
    if (options.blockSize == 0) {
        const auto skippable = std::count(transparent.begin(), transparent.end(), 1);
        if (static_cast<double>(skippable) <
            kCoarseBelow * static_cast<double>(transparent.size())) {
            chosen = &grid(q, kCoarseBlock);
            transparent = transparentBlocks(*chosen);
        }
    }
    const Grid& g = *chosen;
    // How many blocks around each transparent one are transparent too: what a ray may leap.
    const std::vector<std::uint8_t> distance = g.distances(transparent);
    // The box around the blocks that are not transparent, in index coordinates: a ray that
    // misses it sees nothing, one that hits it need not look before or after it.
    IndexBox visible{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    bool anyVisible = false;
    {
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
    }

    const double isd = std::max(1.0, options.imageSampleDistance);
    const int rayWidth = std::max(1, static_cast<int>(std::ceil(width / isd)));
    const int rayHeight = std::max(1, static_cast<int>(std::ceil(height / isd)));
    Image coarse(rayWidth, rayHeight);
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
    const int blockSize = g.block;

    // What the batched run needs about the volume; each ray adds its start and step.
    const bool fastRun =
        codes != nullptr && detail::fitsFastRun(dims.samples, dims.crosslines, dims.inlines);
    detail::RunInputs runTemplate;
    const detail::RunKind runKind = detail::fastestRun();
    if (fastRun) {
        runTemplate.bits = codes->bits();
        runTemplate.codes = codes->bits() == 8 ? static_cast<const void*>(codes->codes8())
                                               : static_cast<const void*>(codes->codes16());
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

    // The block of a clamped position: a shift for the usual power-of-two block sizes, where a
    // 64-bit division would cost a sparse frame's rays several of them each.
    int blockShift = -1;
    for (int shift = 0; shift < 31; ++shift) {
        if (blockSize == 1 << shift) {
            blockShift = shift;
        }
    }
    const auto blockOf = [blockShift, blockSize](double clamped) {
        const auto voxel = static_cast<std::int64_t>(clamped);
        return blockShift >= 0 ? voxel >> blockShift : voxel / blockSize;
    };
    const IndexBox volumeBox = renderedBox(dims, std::nullopt);
    // One kept interval [entry, exit] of a ray (o, d, inverse: the ray in index space),
    // composited into `color`; true where the ray reached the termination opacity in it.
    const auto walk = [&](const double* o, const double* d, const double* inverse, double entry,
                          double exit, RenderReport& r, float* color) {
        // Segments of dt from the entry, each sampled at its middle; the last one may be shorter.
        const double span = exit - entry;
        const auto whole = static_cast<std::int64_t>(std::floor(span / dt));
        const double rest = span - static_cast<double>(whole) * dt;
        const std::int64_t total = whole + (rest > 1e-9 * dt ? 1 : 0);
        const auto sampleAt = [&](std::int64_t k) {
            return k < whole ? entry + (static_cast<double>(k) + 0.5) * dt
                             : entry + static_cast<double>(whole) * dt + 0.5 * rest;
        };
        // Samples keep their places from the interval's entry; those outside the visible box
        // are not looked at.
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
        if (!anyVisible || !(visibleExit > visibleEntry)) {
            return false;
        }
        const double perSample = 1.0 / dt;
        // The index of the first sample at or past ray parameter t.
        const auto firstSampleFrom = [&](double t) {
            return static_cast<std::int64_t>(std::ceil((t - entry) * perSample - 0.5));
        };
        std::int64_t k = std::clamp<std::int64_t>(firstSampleFrom(visibleEntry) - 1, 0, total);
        const std::int64_t stop =
            std::clamp<std::int64_t>(firstSampleFrom(visibleExit) + 1, k, total);
        double blockDelta[3];
        for (int a = 0; a < 3; ++a) {
            blockDelta[a] = static_cast<double>(blockSize) * std::fabs(inverse[a]);
        }
        detail::RunInputs run = runTemplate;
        for (int a = 0; a < 3; ++a) {
            run.start[a] = o[a] + d[a] * (entry + 0.5 * dt);
            run.step[a] = d[a] * dt;
        }
        while (k < stop && color[3] < threshold) {
            const double t = sampleAt(k);
            std::int64_t block[3];
            double blockEnd[3];  // ray parameter where it leaves the block along each axis
            for (int a = 0; a < 3; ++a) {
                const double p = std::clamp(o[a] + d[a] * t, 0.0, static_cast<double>(n[a] - 1));
                block[a] = std::min(blockOf(p), g.blocks[a] - 1);
                blockEnd[a] =
                    d[a] == 0.0
                        ? std::numeric_limits<double>::infinity()
                        : (static_cast<double>((d[a] > 0.0 ? block[a] + 1 : block[a]) * blockSize) -
                           o[a]) *
                              inverse[a];
            }
            std::int64_t b = g.blockIndex(block[0], block[1], block[2]);
            if (transparent[b]) {
                // Leap block after block through the grid (a 3-D DDA) to the first one that is
                // not transparent, then resume at the first sample past where the ray enters it.
                double leaveAt = t;
                bool inside = true;
                while (transparent[b]) {
                    ++r.blocksLeapt;
                    const std::int64_t reach = distance[b];
                    if (reach <= 1) {
                        // A neighbour is visible: on to the next block.
                        const int a = blockEnd[0] <= blockEnd[1]
                                          ? (blockEnd[0] <= blockEnd[2] ? 0 : 2)
                                          : (blockEnd[1] <= blockEnd[2] ? 1 : 2);
                        leaveAt = blockEnd[a];
                        block[a] += d[a] > 0.0 ? 1 : -1;
                        if (leaveAt >= exit || block[a] < 0 || block[a] >= g.blocks[a]) {
                            inside = false;
                            break;
                        }
                        blockEnd[a] += blockDelta[a];
                        b = g.blockIndex(block[0], block[1], block[2]);
                        continue;
                    }
                    // Every block within reach - 1 of this one is transparent: leave that cube
                    // at once, then find the block the ray has come to.
                    int leaving = 0;
                    leaveAt = std::numeric_limits<double>::infinity();
                    for (int a = 0; a < 3; ++a) {
                        if (d[a] == 0.0) {
                            continue;
                        }
                        const std::int64_t face =
                            d[a] > 0.0 ? block[a] + reach : block[a] - reach + 1;
                        const double at =
                            (static_cast<double>(face * blockSize) - o[a]) * inverse[a];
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
                            const double p = std::clamp(o[a] + d[a] * leaveAt, 0.0,
                                                        static_cast<double>(n[a] - 1));
                            block[a] = std::min(blockOf(p), g.blocks[a] - 1);
                        }
                    }
                    if (block[leaving] < 0 || block[leaving] >= g.blocks[leaving]) {
                        inside = false;
                        break;
                    }
                    for (int a = 0; a < 3; ++a) {
                        blockEnd[a] =
                            d[a] == 0.0 ? std::numeric_limits<double>::infinity()
                                        : (static_cast<double>(
                                               (d[a] > 0.0 ? block[a] + 1 : block[a]) * blockSize) -
                                           o[a]) *
                                              inverse[a];
                    }
                    b = g.blockIndex(block[0], block[1], block[2]);
                }
                k = inside ? std::clamp<std::int64_t>(firstSampleFrom(leaveAt), k + 1, stop) : stop;
                continue;
            }
            const bool checkFinite = g.nonFinite[b] != 0;
            // Carry the run on through the following blocks that are not transparent either
            // (nor touch non-finite samples), so that runs are long and batches full.
            double runExit = std::min({blockEnd[0], blockEnd[1], blockEnd[2]});
            while (!checkFinite && runExit < exit) {
                const int a = blockEnd[0] <= blockEnd[1] ? (blockEnd[0] <= blockEnd[2] ? 0 : 2)
                                                         : (blockEnd[1] <= blockEnd[2] ? 1 : 2);
                block[a] += d[a] > 0.0 ? 1 : -1;
                if (block[a] < 0 || block[a] >= g.blocks[a]) {
                    break;
                }
                const std::int64_t next = g.blockIndex(block[0], block[1], block[2]);
                if (transparent[next] || g.nonFinite[next]) {
                    break;
                }
                blockEnd[a] += blockDelta[a];
                runExit = std::min({blockEnd[0], blockEnd[1], blockEnd[2]});
            }
            const double blockExit = std::min(exit, runExit);
            const std::int64_t end =
                std::clamp<std::int64_t>(firstSampleFrom(blockExit), k + 1, stop);
            if (fastRun && !checkFinite && k < whole) {
                // The batched, vectorised run for the whole segments; the shorter last one
                // and blocks touching non-finite samples take the general loop below.
                const std::int64_t before = k;
                ++r.runs;
                k = detail::compositeRun(runKind, run, k, std::min(end, whole), color);
                r.samples += static_cast<std::uint64_t>(k - before);
            }
            for (; k < end && color[3] < threshold; ++k) {
                const double ts = sampleAt(k);
                const AxisPosition px = fixedPosition(o[0] + d[0] * ts, n[0]);
                const AxisPosition py = fixedPosition(o[1] + d[1] * ts, n[1]);
                const AxisPosition pz = fixedPosition(o[2] + d[2] * ts, n[2]);
                const std::uint64_t base = static_cast<std::uint64_t>(pz.index) * strideZ +
                                           static_cast<std::uint64_t>(py.index) * strideY +
                                           static_cast<std::uint64_t>(px.index);
                ++r.samples;
                double code;
                if (codes != nullptr) {
                    std::uint32_t v[8];
                    const std::uint64_t offsets[8] = {
                        0,       step[0],           step[1],           step[0] + step[1],
                        step[2], step[0] + step[2], step[1] + step[2], step[0] + step[1] + step[2]};
                    if (codes->bits() == 8) {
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
                const float remaining = 1.0f - color[3];
                for (int c = 0; c < 4; ++c) {
                    color[c] += remaining * sample[c];
                }
            }
        }
        return color[3] >= threshold && k < stop;
    };
    const auto castRay = [&](const Ray& ray, double limit, RenderReport& r, float* out) {
        ++r.rays;
        // Where the clip keeps the ray: entry and exit distances, no copy of the volume.
        const detail::IndexRay index = detail::indexRay(ray, placement_);
        const detail::KeptIntervals kept =
            detail::clipIntervals(ray, index, volumeBox, options.crop, options.cropInverted,
                                  options.clipPlanes, 0.0, limit);
        if (kept.count == 0) {
            return;
        }
        ++r.raysHit;
        float color[4] = {0.0f, 0.0f, 0.0f, 0.0f};
        for (int i = 0; i < kept.count; ++i) {
            // Front to back; opaque after the first interval, the second one is hidden.
            if ((i > 0 && color[3] >= threshold) ||
                walk(index.o, index.d, index.inverse, kept.interval[i].entry, kept.interval[i].exit,
                     r, color)) {
                ++r.raysEndedEarly;
                break;
            }
        }
        for (int c = 0; c < 4; ++c) {
            out[c] = color[c];
        }
    };

    pool_.run(static_cast<std::int64_t>(tilesX) * tilesY, [&](std::int64_t tile, unsigned worker) {
        const auto started = std::chrono::steady_clock::now();
        RenderReport& r = reports[worker].counts;
        const int x0 = static_cast<int>(tile % tilesX) * tileWidth;
        const int y0 = static_cast<int>(tile / tilesX) * tileHeight;
        for (int y = y0; y < std::min(y0 + tileHeight, rayHeight); ++y) {
            for (int x = x0; x < std::min(x0 + tileWidth, rayWidth); ++x) {
                // The ray's position in full-resolution pixels.
                const double column = (x + 0.5) * isd - 0.5;
                const double row = (y + 0.5) * isd - 0.5;
                double limit = std::numeric_limits<double>::infinity();
                if (depth != nullptr) {
                    const int dx = std::clamp(static_cast<int>(std::lround(column)), 0, width - 1);
                    const int dy = std::clamp(static_cast<int>(std::lround(row)), 0, height - 1);
                    limit = depth->distance[static_cast<std::size_t>(dy) * width + dx];
                }
                castRay(rays.ray(column, row), limit, r, coarse.pixel(x, y));
            }
        }
        r.threadSeconds[0] +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    });

    if (report != nullptr) {
        *report = {};
        report->blockSize = g.block;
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
    if (rayWidth == width && rayHeight == height) {
        return coarse;
    }
    // Fewer rays than pixels: fill in bilinearly between the rays.
    Image image(width, height);
    for (int y = 0; y < height; ++y) {
        const double fy = std::clamp((y + 0.5) / isd - 0.5, 0.0, rayHeight - 1.0);
        const int y0 = static_cast<int>(fy);
        const int y1 = std::min(y0 + 1, rayHeight - 1);
        const float wy = static_cast<float>(fy - y0);
        for (int x = 0; x < width; ++x) {
            const double fx = std::clamp((x + 0.5) / isd - 0.5, 0.0, rayWidth - 1.0);
            const int x0 = static_cast<int>(fx);
            const int x1 = std::min(x0 + 1, rayWidth - 1);
            const float wx = static_cast<float>(fx - x0);
            float* out = image.pixel(x, y);
            for (int c = 0; c < 4; ++c) {
                const float top = coarse.pixel(x0, y0)[c] * (1 - wx) + coarse.pixel(x1, y0)[c] * wx;
                const float bottom =
                    coarse.pixel(x0, y1)[c] * (1 - wx) + coarse.pixel(x1, y1)[c] * wx;
                out[c] = top * (1 - wy) + bottom * wy;
            }
        }
    }
    return image;
}

}  // namespace seisview::render
