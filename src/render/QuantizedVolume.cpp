#include "seisview/render/QuantizedVolume.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "CacheFile.h"
#include "HugePages.h"
#include "Quantize.h"
#include "RayRun.h"
#include "seisview/render/ThreadPool.h"

namespace seisview::render {

QuantizeProgress progressPart(const QuantizeProgress& progress, double start, double share) {
    if (!progress) {
        return {};
    }
    return [&progress, start, share](double f) { return progress(start + share * f); };
}

const char* quantizationName(Quantization q) {
    switch (q) {
        case Quantization::Bits8:
            return "8-bit";
        case Quantization::Bits16:
            return "16-bit";
        case Quantization::Float:
            return "float";
    }
    return "16-bit";
}

namespace {

// Whole-volume passes in chunks of 2^20 samples, on the pool's threads where there is one.
constexpr std::uint64_t kChunk = std::uint64_t{1} << 20;

// Counts the chunks of the construction's passes for its progress callback, and remembers a
// cancel: the chunks after it are skipped.
class ChunkProgress {
  public:
    ChunkProgress(const QuantizeProgress& progress, std::uint64_t totalChunks)
        : progress_(progress), total_(std::max<std::uint64_t>(totalChunks, 1)) {}
    bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }
    void chunkDone() {
        if (!progress_) {
            return;
        }
        const std::lock_guard<std::mutex> lock(mutex_);  // one call at a time
        ++done_;
        if (!cancelled_ && !progress_(static_cast<double>(done_) / static_cast<double>(total_))) {
            cancelled_ = true;
        }
    }
    void throwIfCancelled() const {
        if (cancelled()) {
            throw QuantizationCancelled();
        }
    }

  private:
    const QuantizeProgress& progress_;
    std::uint64_t total_;
    std::uint64_t done_ = 0;
    std::mutex mutex_;
    std::atomic<bool> cancelled_{false};
};

std::uint64_t chunkCount(std::uint64_t n) {
    return (n + kChunk - 1) / kChunk;
}

void forEachChunk(std::uint64_t n, ThreadPool* pool, ChunkProgress* progress,
                  const std::function<void(std::uint64_t, std::uint64_t, unsigned)>& chunk) {
    const auto chunks = static_cast<std::int64_t>(chunkCount(n));
    const auto run = [&](std::int64_t c, unsigned worker) {
        if (progress != nullptr && progress->cancelled()) {
            return;
        }
        const std::uint64_t first = static_cast<std::uint64_t>(c) * kChunk;
        chunk(first, std::min(n, first + kChunk), worker);
        if (progress != nullptr) {
            progress->chunkDone();
        }
    };
    if (pool != nullptr) {
        pool->run(chunks, run);
    } else {
        for (std::int64_t c = 0; c < chunks; ++c) {
            run(c, 0);
        }
    }
}

CodeMapping codeMappingOf(const volume::Volume& volume, int bits, ThreadPool* pool,
                          ChunkProgress* progress) {
    const std::uint64_t n = volume.dims().count();
    const float* data = volume.data();
    const volume::Volume::SequentialPass pass(volume);
    const unsigned workers = pool != nullptr ? pool->size() : 1;
    std::vector<float> lowest(workers, std::numeric_limits<float>::infinity());
    std::vector<float> highest(workers, -std::numeric_limits<float>::infinity());
    forEachChunk(n, pool, progress, [&](std::uint64_t first, std::uint64_t end, unsigned worker) {
        // Branch-free, in float (exact: the extremes are floats).
        float lo = lowest[worker];
        float hi = highest[worker];
        for (std::uint64_t i = first; i < end; ++i) {
            const float v = data[i];
            const bool finite = std::fabs(v) <= std::numeric_limits<float>::max();
            lo = std::min(lo, finite ? v : std::numeric_limits<float>::infinity());
            hi = std::max(hi, finite ? v : -std::numeric_limits<float>::infinity());
        }
        lowest[worker] = lo;
        highest[worker] = hi;
    });
    double lo = *std::min_element(lowest.begin(), lowest.end());
    double hi = *std::max_element(highest.begin(), highest.end());
    if (!std::isfinite(lo)) {  // nothing finite at all
        lo = hi = 0.0;
    }
    CodeMapping mapping;
    mapping.maxCode = (1u << bits) - 1u;
    mapping.offset = lo;
    mapping.scale = hi > lo ? (hi - lo) / (mapping.maxCode - 1.0) : 0.0;
    return mapping;
}

}  // namespace

CodeMapping codeMapping(const volume::Volume& volume, int bits, ThreadPool* pool,
                        const QuantizeProgress& progress) {
    if (!progress) {
        return codeMappingOf(volume, bits, pool, nullptr);
    }
    ChunkProgress chunks(progress, chunkCount(volume.dims().count()));
    const CodeMapping mapping = codeMappingOf(volume, bits, pool, &chunks);
    chunks.throwIfCancelled();
    return mapping;
}

double CodeMapping::codeOf(double value) const {
    if (scale == 0.0) {
        return 1.0;
    }
    return std::clamp(1.0 + (value - offset) / scale, 1.0, static_cast<double>(maxCode));
}

QuantizedVolume::QuantizedVolume(const volume::Volume& volume, int bits, ThreadPool* pool,
                                 const QuantizeProgress& progress)
    : dims_(volume.dims()), bits_(bits) {
    if (bits != 8 && bits != 16) {
        throw std::invalid_argument("quantisation is 8 or 16 bits");
    }
    const std::uint64_t n = dims_.count();
    ChunkProgress chunks(progress, 2 * chunkCount(n));  // two passes
    mapping_ = codeMappingOf(volume, bits, pool, &chunks);
    chunks.throwIfCancelled();
    const float* data = volume.data();
    const double inverse = detail::inverseScale(mapping_);
    const volume::Volume::SequentialPass pass(volume);
    const unsigned workers = pool != nullptr ? pool->size() : 1;
    std::vector<std::uint64_t> nonFinite(workers, 0);
    const auto quantize = [&](auto& storage) {
        using Code = std::remove_reference_t<decltype(storage[0])>;
        // Left uninitialised (every code is written below) but for the zeroed padding past the
        // end: the ray caster's run reads neighbour pairs in one go.
        storage.reset(new Code[n + detail::kCodePadding]);
        Code* out = storage.get();
        // Rays cross inlines (the slowest axis) at a page or more per step.
        detail::adviseHugePages(out, (n + detail::kCodePadding) * sizeof(Code));
        std::fill(out + n, out + n + detail::kCodePadding, Code{0});
        forEachChunk(n, pool, &chunks,
                     [&](std::uint64_t first, std::uint64_t end, unsigned worker) {
                         std::uint64_t bad = 0;
                         for (std::uint64_t i = first; i < end; ++i) {
                             out[i] = detail::quantizeSample<Code>(data[i], mapping_, inverse);
                             bad += out[i] == 0 ? 1 : 0;
                         }
                         nonFinite[worker] += bad;
                     });
        chunks.throwIfCancelled();
    };
    if (bits == 8) {
        quantize(codes8_);
    } else {
        quantize(codes16_);
    }
    for (std::uint64_t count : nonFinite) {
        nonFinite_ += count;
    }
}

}  // namespace seisview::render

// The cache file: a header of fixed fields in this machine's (little-endian) byte order, the
// key, then the codes with their zeroed padding, as the copy holds them, then the checksum of
// all of that (detail::Checksum).
namespace seisview::render {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the cache format is little-endian");
constexpr char kCacheMagic[8] = {'S', 'V', 'Q', 'C', 'O', 'D', 'E', '2'};
// Read and written in chunks, with progress and cancel between them.
constexpr std::uint64_t kCacheChunkBytes = std::uint64_t{1} << 24;

std::string cacheHeader(const volume::Dims& dims, int bits, const CodeMapping& mapping,
                        std::uint64_t nonFinite, const std::string& key) {
    std::ostringstream bytes;
    bytes.write(kCacheMagic, sizeof(kCacheMagic));
    detail::writeValue(bytes, static_cast<std::uint32_t>(bits));
    detail::writeValue(bytes, mapping.maxCode);
    detail::writeValue(bytes, dims.samples);
    detail::writeValue(bytes, dims.crosslines);
    detail::writeValue(bytes, dims.inlines);
    detail::writeValue(bytes, mapping.offset);
    detail::writeValue(bytes, mapping.scale);
    detail::writeValue(bytes, nonFinite);
    detail::writeValue(bytes, static_cast<std::uint64_t>(key.size()));
    bytes << key;
    return bytes.str();
}

}  // namespace

std::unique_ptr<QuantizedVolume> QuantizedVolume::readCache(const std::string& file,
                                                            const std::string& key,
                                                            const volume::Dims& dims, int bits,
                                                            const QuantizeProgress& progress) {
    if (bits != 8 && bits != 16) {
        throw std::invalid_argument("quantisation is 8 or 16 bits");
    }
    std::ifstream in(file, std::ios::binary);
    char magic[sizeof(kCacheMagic)] = {};
    std::uint32_t storedBits = 0;
    CodeMapping mapping;
    volume::Dims stored{};
    std::uint64_t nonFinite = 0;
    std::uint64_t keyLength = 0;
    if (!in.read(magic, sizeof(magic)) || !std::equal(magic, magic + sizeof(magic), kCacheMagic) ||
        !detail::readValue(in, storedBits) || !detail::readValue(in, mapping.maxCode) ||
        !detail::readValue(in, stored.samples) || !detail::readValue(in, stored.crosslines) ||
        !detail::readValue(in, stored.inlines) || !detail::readValue(in, mapping.offset) ||
        !detail::readValue(in, mapping.scale) || !detail::readValue(in, nonFinite) ||
        !detail::readValue(in, keyLength)) {
        return nullptr;  // missing, or not a cache this seisview wrote
    }
    const auto expectedMaxCode = static_cast<std::uint32_t>((1u << bits) - 1u);
    if (storedBits != static_cast<std::uint32_t>(bits) || mapping.maxCode != expectedMaxCode ||
        stored.samples != dims.samples || stored.crosslines != dims.crosslines ||
        stored.inlines != dims.inlines || keyLength != key.size() ||
        !(std::isfinite(mapping.offset) && std::isfinite(mapping.scale) && mapping.scale >= 0.0)) {
        return nullptr;
    }
    std::string storedKey(key.size(), '\0');
    if (!in.read(storedKey.data(), static_cast<std::streamsize>(storedKey.size())) ||
        storedKey != key) {
        return nullptr;  // built from another volume, or from this one before it changed
    }
    const std::uint64_t n = dims.count();
    const std::uint64_t codeBytes =
        (n + detail::kCodePadding) * static_cast<std::uint64_t>(bits / 8);
    std::error_code error;
    const auto header = static_cast<std::uint64_t>(in.tellg());  // the codes start here
    if (std::filesystem::file_size(file, error) != header + codeBytes + 8 || error) {
        return nullptr;  // truncated or extended
    }
    // The header's bytes are the fields just read, written again: no second read of the file.
    detail::Checksum sum;
    sum.add(cacheHeader(dims, bits, mapping, nonFinite, key));
    auto copy = std::unique_ptr<QuantizedVolume>(new QuantizedVolume(dims, bits));
    copy->mapping_ = mapping;
    copy->nonFinite_ = nonFinite;
    copy->fromCache_ = true;
    const auto read = [&](auto& storage) {
        using Code = std::remove_reference_t<decltype(storage[0])>;
        storage.reset(new Code[n + detail::kCodePadding]);
        detail::adviseHugePages(storage.get(), codeBytes);
        char* out = reinterpret_cast<char*>(storage.get());
        for (std::uint64_t done = 0; done < codeBytes;) {
            const std::uint64_t chunk = std::min(kCacheChunkBytes, codeBytes - done);
            if (!in.read(out + done, static_cast<std::streamsize>(chunk))) {
                return false;
            }
            sum.add(out + done, chunk);  // as it is read: the file is read once
            done += chunk;
            if (progress && !progress(static_cast<double>(done) / static_cast<double>(codeBytes))) {
                throw QuantizationCancelled();
            }
        }
        std::uint64_t storedSum = 0;
        if (!detail::readValue(in, storedSum) || storedSum != sum.value()) {
            return false;  // damaged on disk after it was written whole
        }
        // The runs read past the last code: the padding is zero whatever the file says.
        std::fill(storage.get() + n, storage.get() + n + detail::kCodePadding, Code{0});
        return true;
    };
    const bool whole = bits == 8 ? read(copy->codes8_) : read(copy->codes16_);
    return whole ? std::move(copy) : nullptr;
}

void QuantizedVolume::writeCache(const std::string& file, const std::string& key) const {
    const std::string header = cacheHeader(dims_, bits_, mapping_, nonFinite_, key);
    const char* codes = bits_ == 8 ? reinterpret_cast<const char*>(codes8_.get())
                                   : reinterpret_cast<const char*>(codes16_.get());
    const std::uint64_t codeBytes =
        (dims_.count() + detail::kCodePadding) * static_cast<std::uint64_t>(bits_ / 8);
    detail::writeFileAtomically(file, "the quantised copy's cache", [&](std::ostream& out) {
        detail::writeSummed(out, header, codes, codeBytes);
    });
}

}  // namespace seisview::render
