#include "Bricks.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>

#include "CacheFile.h"
#include "HugePages.h"
#include "Quantize.h"
#include "RayRun.h"
#include "seisview/render/ThreadPool.h"
#include "seisview/workarea/AtomicFile.h"

namespace seisview::render::detail {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the cache format is little-endian");
constexpr char kBrickMagic[8] = {'S', 'V', 'B', 'R', 'I', 'C', 'K', '1'};
// Each brick starts on a page of the file: a read of one never takes a part of the next page.
constexpr std::uint64_t kPage = 4096;

std::uint64_t roundUp(std::uint64_t bytes, std::uint64_t to) {
    return (bytes + to - 1) / to * to;
}

// The codes a brick holds (without the padding), as bytes: what its checksum covers.
std::uint64_t storedBytes(const BrickLayout& layout) {
    return static_cast<std::uint64_t>(layout.stored[0] * layout.stored[1] * layout.stored[2]) *
           sizeof(std::uint16_t);
}

// The header's fixed fields and key, then the brick count and where the bricks begin.
std::string brickHeader(const volume::Dims& dims, const CodeMapping& mapping,
                        const std::string& key, std::uint64_t count, std::uint64_t slot,
                        std::uint64_t dataOffset) {
    std::ostringstream bytes;
    bytes.write(kBrickMagic, sizeof(kBrickMagic));
    writeValue(bytes, std::uint32_t{16});
    writeValue(bytes, static_cast<std::uint32_t>(kBrickCells));
    writeValue(bytes, dims.samples);
    writeValue(bytes, dims.crosslines);
    writeValue(bytes, dims.inlines);
    writeValue(bytes, mapping.offset);
    writeValue(bytes, mapping.scale);
    writeValue(bytes, mapping.maxCode);
    writeValue(bytes, static_cast<std::uint64_t>(key.size()));
    bytes << key;
    writeValue(bytes, count);
    writeValue(bytes, slot);
    writeValue(bytes, dataOffset);
    return bytes.str();
}

// Where the bricks begin after a header of `headerBytes` and the table of `count` checksums
// with its own checksum.
std::uint64_t dataOffsetAfter(std::uint64_t headerBytes, std::uint64_t count) {
    return roundUp(headerBytes + 8 * (count + 1), kPage);
}

}  // namespace

BrickLayout::BrickLayout(const volume::Dims& dims) {
    const std::int64_t sizes[3] = {dims.samples, dims.crosslines, dims.inlines};
    for (int a = 0; a < 3; ++a) {
        n[a] = sizes[a];
        bricks[a] = blocksAlong(sizes[a], static_cast<int>(kBrickCells));
        stored[a] = std::min<std::int64_t>(sizes[a], kBrickCells + 1);
    }
}

std::uint64_t BrickLayout::codesPerBrick() const {
    return static_cast<std::uint64_t>(stored[0] * stored[1] * stored[2]) + kCodePadding;
}

bool brickable(const volume::Dims& dims) {
    return fitsFastRun(dims.samples, dims.crosslines, dims.inlines);
}

void makeBrick(const volume::Volume& volume, const CodeMapping& mapping, const BrickLayout& layout,
               std::int64_t index, std::uint16_t* out) {
    const std::int64_t b[3] = {index % layout.bricks[0],
                               (index / layout.bricks[0]) % layout.bricks[1],
                               index / (layout.bricks[0] * layout.bricks[1])};
    std::int64_t lo[3];
    std::int64_t inside[3];  // of the brick's voxels, those in the volume
    for (int a = 0; a < 3; ++a) {
        lo[a] = b[a] * kBrickCells;
        inside[a] = std::min(layout.stored[a], layout.n[a] - lo[a]);
    }
    std::fill(out, out + layout.codesPerBrick(), std::uint16_t{0});
    const double inverse = inverseScale(mapping);
    const float* data = volume.data();
    for (std::int64_t z = 0; z < inside[2]; ++z) {
        for (std::int64_t y = 0; y < inside[1]; ++y) {
            const float* row = data + volume.index(lo[0], lo[1] + y, lo[2] + z);
            std::uint16_t* to = out + (z * layout.stored[1] + y) * layout.stored[0];
            for (std::int64_t x = 0; x < inside[0]; ++x) {
                to[x] = quantizeSample<std::uint16_t>(row[x], mapping, inverse);
            }
        }
    }
}

void reduceBrick(const std::uint16_t* codes, const BrickLayout& layout, std::int64_t index,
                 MinMaxGrid& grid) {
    const std::int64_t b[3] = {index % layout.bricks[0],
                               (index / layout.bricks[0]) % layout.bricks[1],
                               index / (layout.bricks[0] * layout.bricks[1])};
    const std::int64_t block = grid.block;
    const std::int64_t perBrick = kBrickCells / block;
    std::int64_t first[3];
    std::int64_t last[3];  // of the grid's blocks in this brick
    for (int a = 0; a < 3; ++a) {
        first[a] = b[a] * perBrick;
        last[a] = std::min(grid.blocks[a], first[a] + perBrick) - 1;
    }
    for (std::int64_t bz = first[2]; bz <= last[2]; ++bz) {
        for (std::int64_t by = first[1]; by <= last[1]; ++by) {
            for (std::int64_t bx = first[0]; bx <= last[0]; ++bx) {
                // The block's voxels, as reduceCodes takes them (clamped to the volume), in the
                // brick's own indices.
                std::int64_t from[3];
                std::int64_t to[3];
                const std::int64_t at[3] = {bx, by, bz};
                for (int a = 0; a < 3; ++a) {
                    from[a] = at[a] * block - b[a] * kBrickCells;
                    to[a] = std::min(layout.n[a] - 1, (at[a] + 1) * block) - b[a] * kBrickCells;
                }
                std::uint32_t lo = 0xFFFFFFFFu;
                std::uint32_t hi = 0;
                std::uint8_t bad = 0;
                for (std::int64_t z = from[2]; z <= to[2]; ++z) {
                    for (std::int64_t y = from[1]; y <= to[1]; ++y) {
                        const std::uint16_t* row =
                            codes + (z * layout.stored[1] + y) * layout.stored[0];
                        for (std::int64_t x = from[0]; x <= to[0]; ++x) {
                            const std::uint32_t c = row[x];
                            bad |= c == 0 ? 1 : 0;  // code 0: not finite, in no range
                            lo = std::min(lo, c == 0 ? 0xFFFFFFFFu : c);
                            hi = std::max(hi, c);
                        }
                    }
                }
                const auto i = static_cast<std::size_t>(grid.blockIndex(bx, by, bz));
                if (lo <= hi) {
                    grid.low[i] = static_cast<float>(lo);
                    grid.high[i] = static_cast<float>(hi);
                }
                grid.nonFinite[i] = bad;
            }
        }
    }
}

std::string brickFileName(const std::string& cacheFolder) {
    return (std::filesystem::path(cacheFolder) / "bricks-16.bin").string();
}

std::unique_ptr<BrickFile> openBrickFile(const std::string& file, const std::string& key,
                                         const volume::Dims& dims) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        return nullptr;
    }
    const BrickLayout layout(dims);
    char magic[sizeof(kBrickMagic)];
    std::uint32_t bits = 0;
    std::uint32_t cells = 0;
    volume::Dims stored;
    CodeMapping mapping;
    std::uint64_t keySize = 0;
    if (!in.read(magic, sizeof(magic)) || std::memcmp(magic, kBrickMagic, sizeof(magic)) != 0 ||
        !readValue(in, bits) || bits != 16 || !readValue(in, cells) || cells != kBrickCells ||
        !readValue(in, stored.samples) || !readValue(in, stored.crosslines) ||
        !readValue(in, stored.inlines) || stored.samples != dims.samples ||
        stored.crosslines != dims.crosslines || stored.inlines != dims.inlines ||
        !readValue(in, mapping.offset) || !readValue(in, mapping.scale) ||
        !readValue(in, mapping.maxCode) || mapping.maxCode != 65535 || !readValue(in, keySize) ||
        keySize != key.size()) {
        return nullptr;
    }
    std::string storedKey(keySize, '\0');
    auto result = std::make_unique<BrickFile>();
    std::uint64_t count = 0;
    if (!in.read(storedKey.data(), static_cast<std::streamsize>(keySize)) || storedKey != key ||
        !readValue(in, count) || count != static_cast<std::uint64_t>(layout.count()) ||
        !readValue(in, result->brickBytes) ||
        result->brickBytes != roundUp(storedBytes(layout), kPage) ||
        !readValue(in, result->dataOffset)) {
        return nullptr;
    }
    const std::string header =
        brickHeader(dims, mapping, key, count, result->brickBytes, result->dataOffset);
    if (result->dataOffset != dataOffsetAfter(header.size(), count)) {
        return nullptr;
    }
    result->checksums.resize(count);
    std::uint64_t sum = 0;
    if (!in.read(reinterpret_cast<char*>(result->checksums.data()),
                 static_cast<std::streamsize>(8 * count)) ||
        !readValue(in, sum)) {
        return nullptr;
    }
    Checksum check;
    check.add(header);
    check.add(result->checksums.data(), 8 * count);
    std::error_code error;
    const auto size = std::filesystem::file_size(file, error);
    if (sum != check.value() || error || size != result->dataOffset + count * result->brickBytes) {
        return nullptr;
    }
    result->path = file;
    result->mapping = mapping;
    return result;
}

std::unique_ptr<BrickFile> makeBricks(const volume::Volume& volume, const CodeMapping& mapping,
                                      const std::string& file, const std::string& key,
                                      MinMaxGrid& grid, ThreadPool& pool,
                                      const QuantizeProgress& progress) {
    const BrickLayout layout(volume.dims());
    const auto count = static_cast<std::uint64_t>(layout.count());
    const std::uint64_t slot = roundUp(storedBytes(layout), kPage);
    std::unique_ptr<BrickFile> result;
    std::unique_ptr<workarea::SizedAtomicFile> out;
    std::string header;
    if (!file.empty()) {
        result = std::make_unique<BrickFile>();
        result->brickBytes = slot;
        result->checksums.assign(count, 0);
        const std::string sized = brickHeader(volume.dims(), mapping, key, count, slot, 0);
        result->dataOffset = dataOffsetAfter(sized.size(), count);
        header = brickHeader(volume.dims(), mapping, key, count, slot, result->dataOffset);
        out = std::make_unique<workarea::SizedAtomicFile>(
            file, "the bricked copy", result->dataOffset + count * slot, /*makeFolder=*/true);
    }
    std::vector<std::vector<std::uint16_t>> buffers(pool.size());
    std::mutex writing;
    const volume::Volume::SequentialPass pass(volume);
    const std::int64_t perSlab = layout.bricks[0] * layout.bricks[1];
    for (std::int64_t bz = 0; bz < layout.bricks[2]; ++bz) {
        pool.run(perSlab, [&](std::int64_t i, unsigned worker) {
            const std::int64_t index = bz * perSlab + i;
            auto& codes = buffers[worker];
            codes.resize(layout.codesPerBrick());
            makeBrick(volume, mapping, layout, index, codes.data());
            reduceBrick(codes.data(), layout, index, grid);
            if (out) {
                result->checksums[static_cast<std::size_t>(index)] =
                    checksumOf(reinterpret_cast<const char*>(codes.data()), storedBytes(layout));
                // One write at a time: a failed one closes the file under the others.
                const std::lock_guard<std::mutex> lock(writing);
                out->write(codes.data(), storedBytes(layout),
                           result->dataOffset + static_cast<std::uint64_t>(index) * slot);
            }
        });
        if (progress &&
            !progress(static_cast<double>(bz + 1) / static_cast<double>(layout.bricks[2]))) {
            throw QuantizationCancelled();
        }
    }
    if (!out) {
        return nullptr;
    }
    volume.throwIfDamaged();  // bricks of a volume cut short meanwhile hold zeros: never kept
    Checksum check;
    check.add(header);
    check.add(result->checksums.data(), 8 * count);
    std::string table = header;
    table.append(reinterpret_cast<const char*>(result->checksums.data()), 8 * count);
    const std::uint64_t sum = check.value();
    table.append(reinterpret_cast<const char*>(&sum), sizeof(sum));
    out->write(table.data(), table.size(), 0);
    out->commit();
    result->path = file;
    result->mapping = mapping;
    return result;
}

struct BrickCache::Entry {
    std::uint16_t* codes = nullptr;  // a slot of a slab
    int users = 0;
    bool loading = false;
    std::list<std::int64_t>::iterator unusedAt;
    bool inUnused = false;
};

BrickCache::BrickCache(volume::Volume volume, CodeMapping mapping, std::unique_ptr<BrickFile> file,
                       std::uint64_t capacity)
    : volume_(std::move(volume)),
      mapping_(mapping),
      layout_(volume_.dims()),
      file_(std::move(file)),
      entries_(static_cast<std::size_t>(layout_.count())) {
    counts_.capacity = capacity;
    if (file_) {
        fd_ = ::open(file_->path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd_ < 0) {
            file_.reset();  // the bricks are then made from the volume
        }
    }
}

BrickCache::~BrickCache() {
    if (fd_ >= 0) {
        ::close(fd_);
    }
    for (const Slab& slab : slabs_) {
        ::munmap(slab.data, slab.bytes);
    }
}

void BrickCache::load(std::int64_t index, std::uint16_t* out) {
    if (file_) {
        const std::uint64_t bytes = storedBytes(layout_);
        auto* to = reinterpret_cast<char*>(out);
        std::uint64_t done = 0;
        const std::uint64_t at =
            file_->dataOffset + static_cast<std::uint64_t>(index) * file_->brickBytes;
        while (done < bytes) {
            const ssize_t n = ::pread(fd_, to + done, bytes - done, static_cast<off_t>(at + done));
            if (n < 0 && errno == EINTR) {
                continue;
            }
            if (n <= 0) {
                break;
            }
            done += static_cast<std::uint64_t>(n);
        }
        if (done == bytes &&
            checksumOf(to, bytes) == file_->checksums[static_cast<std::size_t>(index)]) {
            std::fill(out + bytes / sizeof(std::uint16_t), out + layout_.codesPerBrick(),
                      std::uint16_t{0});
            const std::lock_guard<std::mutex> lock(mutex_);
            ++counts_.fromFile;
            return;
        }
        const std::lock_guard<std::mutex> lock(mutex_);
        ++counts_.damaged;  // made from the samples instead: the same codes
    }
    makeBrick(volume_, mapping_, layout_, index, out);
}

const std::uint16_t* BrickCache::acquire(std::int64_t index) {
    std::unique_lock<std::mutex> lock(mutex_);
    auto& slot = entries_[static_cast<std::size_t>(index)];
    if (!slot) {
        slot = std::make_unique<Entry>();
    }
    Entry& entry = *slot;
    ++entry.users;
    if (entry.inUnused) {
        unused_.erase(entry.unusedAt);
        entry.inUnused = false;
    }
    if (entry.codes != nullptr) {
        return entry.codes;
    }
    if (entry.loading) {
        loaded_.wait(lock, [&] { return !entry.loading; });
        if (entry.codes != nullptr) {
            return entry.codes;
        }
    }
    // Loaded outside the lock: another worker goes on with the bricks it holds.
    entry.loading = true;
    std::uint16_t* codes = nullptr;
    try {
        codes = takeSlot();
        lock.unlock();
        load(index, codes);
    } catch (...) {
        if (!lock.owns_lock()) {
            lock.lock();
        }
        if (codes != nullptr) {
            free_.push_back(codes);
        }
        entry.loading = false;
        --entry.users;
        loaded_.notify_all();
        throw;
    }
    lock.lock();
    entry.codes = codes;
    entry.loading = false;
    ++counts_.loads;
    counts_.heldBytes += brickBytes();
    evictOverCapacity();
    loaded_.notify_all();
    return entry.codes;
}

std::uint16_t* BrickCache::takeSlot() {
    if (free_.empty()) {
        // A slab of bricks backed by 2 MiB pages where the kernel allows: a ray crosses a
        // brick's inlines a page or more apart, and 4 KiB pages made a bricked frame wait on the
        // TLB (the whole copy has huge pages too).
        const std::uint64_t slot = slotBytes();
        const std::uint64_t perSlab = std::max<std::uint64_t>(1, kSlabBytes / slot);
        const std::uint64_t bytes = perSlab * slot;
        void* slab =
            ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (slab == MAP_FAILED) {
            throw std::bad_alloc();
        }
        detail::adviseHugePages(slab, bytes);
        slabs_.push_back({slab, bytes});
        for (std::uint64_t i = perSlab; i-- > 0;) {
            free_.push_back(reinterpret_cast<std::uint16_t*>(static_cast<char*>(slab) + i * slot));
        }
    }
    std::uint16_t* codes = free_.back();
    free_.pop_back();
    return codes;
}

void BrickCache::release(std::int64_t index) {
    const std::lock_guard<std::mutex> lock(mutex_);
    Entry& entry = *entries_[static_cast<std::size_t>(index)];
    if (--entry.users == 0 && entry.codes != nullptr) {
        entry.unusedAt = unused_.insert(unused_.end(), index);
        entry.inUnused = true;
        evictOverCapacity();
    }
}

void BrickCache::setCapacity(std::uint64_t bytes) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const std::size_t before = free_.size();
    counts_.capacity = bytes;
    evictOverCapacity();
    // A smaller budget gives the memory of the bricks let go back to the system (the slots'
    // whole pages; a brick read into one later fills what it reads).
    const std::uint64_t slot = slotBytes();
    for (std::size_t i = before; i < free_.size(); ++i) {
        const auto begin = (reinterpret_cast<std::uintptr_t>(free_[i]) + kPage - 1) & ~(kPage - 1);
        const auto end = (reinterpret_cast<std::uintptr_t>(free_[i]) + slot) & ~(kPage - 1);
        if (end > begin) {
            ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_DONTNEED);
        }
    }
}

void BrickCache::evictOverCapacity() {
    while (counts_.heldBytes > counts_.capacity && !unused_.empty()) {
        Entry& entry = *entries_[static_cast<std::size_t>(unused_.front())];
        unused_.pop_front();
        entry.inUnused = false;
        free_.push_back(entry.codes);
        entry.codes = nullptr;
        counts_.heldBytes -= brickBytes();
        ++counts_.evictions;
    }
}

std::uint64_t BrickCache::slotBytes() const {
    return (brickBytes() + 63) / 64 * 64;
}

std::uint64_t BrickCache::capacity() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return counts_.capacity;
}

BrickCache::Counts BrickCache::counts() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return counts_;
}

}  // namespace seisview::render::detail
