#include "seisview/render/QuantizedVolume.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <stdexcept>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "RayRun.h"
#include "seisview/render/ThreadPool.h"

namespace seisview::render {
namespace {

// Rays cross inlines (the slowest axis) at a page or more per step: backing the copy with
// 2 MiB pages, where the kernel allows them on request, saves most of the TLB misses.
void adviseHugePages(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
    const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
    if (end > begin) {
        madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // a hint only
    }
#else
    (void)data;
    (void)bytes;
#endif
}

}  // namespace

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

CodeMapping codeMapping(const volume::Volume& volume, int bits, ThreadPool* pool) {
    return codeMappingOf(volume, bits, pool, nullptr);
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
    const double inverse = mapping_.scale > 0.0 ? 1.0 / mapping_.scale : 0.0;
    const volume::Volume::SequentialPass pass(volume);
    const unsigned workers = pool != nullptr ? pool->size() : 1;
    std::vector<std::uint64_t> nonFinite(workers, 0);
    const auto quantize = [&](auto& storage) {
        using Code = std::remove_reference_t<decltype(storage[0])>;
        // Left uninitialised (every code is written below) but for the zeroed padding past the
        // end: the ray caster's run reads neighbour pairs in one go.
        storage.reset(new Code[n + detail::kCodePadding]);
        Code* out = storage.get();
        adviseHugePages(out, (n + detail::kCodePadding) * sizeof(Code));
        std::fill(out + n, out + n + detail::kCodePadding, Code{0});
        const double top = static_cast<double>(maxCode());
        forEachChunk(
            n, pool, &chunks, [&](std::uint64_t first, std::uint64_t end, unsigned worker) {
                std::uint64_t bad = 0;
                for (std::uint64_t i = first; i < end; ++i) {
                    const float v = data[i];
                    const bool finite = std::fabs(v) <= std::numeric_limits<float>::max();
                    bad += finite ? 0 : 1;
                    // Rounded to nearest (x >= 0 for a finite value), clamped: 1 .. maxCode; 0
                    // for NaN and infinities.
                    const double x =
                        finite ? (static_cast<double>(v) - mapping_.offset) * inverse : 0.0;
                    const double code = std::min(1.0 + std::floor(x + 0.5), top);
                    out[i] = finite ? static_cast<Code>(code) : Code{0};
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
