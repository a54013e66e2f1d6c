#include "seisview/render/QuantizedVolume.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "RayRun.h"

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

CodeMapping codeMapping(const volume::Volume& volume, int bits) {
    const std::uint64_t n = volume.dims().count();
    const float* data = volume.data();
    const volume::Volume::SequentialPass pass(volume);
    // Branch-free, in float (exact: the extremes are floats), so that the loop vectorises.
    float lowest = std::numeric_limits<float>::infinity();
    float highest = -lowest;
    for (std::uint64_t i = 0; i < n; ++i) {
        const float v = data[i];
        const bool finite = std::fabs(v) <= std::numeric_limits<float>::max();
        lowest = std::min(lowest, finite ? v : std::numeric_limits<float>::infinity());
        highest = std::max(highest, finite ? v : -std::numeric_limits<float>::infinity());
    }
    double lo = lowest;
    double hi = highest;
    if (!std::isfinite(lo)) {  // nothing finite at all
        lo = hi = 0.0;
    }
    CodeMapping mapping;
    mapping.maxCode = (1u << bits) - 1u;
    mapping.offset = lo;
    mapping.scale = hi > lo ? (hi - lo) / (mapping.maxCode - 1.0) : 0.0;
    return mapping;
}

double CodeMapping::codeOf(double value) const {
    if (scale == 0.0) {
        return 1.0;
    }
    return std::clamp(1.0 + (value - offset) / scale, 1.0, static_cast<double>(maxCode));
}

QuantizedVolume::QuantizedVolume(const volume::Volume& volume, int bits)
    : dims_(volume.dims()), bits_(bits) {
    if (bits != 8 && bits != 16) {
        throw std::invalid_argument("quantisation is 8 or 16 bits");
    }
    mapping_ = codeMapping(volume, bits);
    const std::uint64_t n = dims_.count();
    const float* data = volume.data();
    const double inverse = mapping_.scale > 0.0 ? 1.0 / mapping_.scale : 0.0;
    const volume::Volume::SequentialPass pass(volume);
    const auto quantize = [&](auto& codes) {
        // Zeroed padding past the end: the ray caster's run reads neighbour pairs in one go.
        codes.reserve(n + detail::kCodePadding);
        adviseHugePages(codes.data(), codes.capacity() * sizeof(codes[0]));
        codes.assign(n + detail::kCodePadding, 0);
        using Code = std::remove_reference_t<decltype(codes[0])>;
        const double top = static_cast<double>(maxCode());
        Code* out = codes.data();
        std::uint64_t nonFinite = 0;
        for (std::uint64_t i = 0; i < n; ++i) {
            const float v = data[i];
            const bool finite = std::fabs(v) <= std::numeric_limits<float>::max();
            nonFinite += finite ? 0 : 1;
            // Rounded to nearest (x >= 0 for a finite value), clamped: 1 .. maxCode; 0 for
            // NaN and infinities.
            const double x = finite ? (static_cast<double>(v) - mapping_.offset) * inverse : 0.0;
            const double code = std::min(1.0 + std::floor(x + 0.5), top);
            out[i] = finite ? static_cast<Code>(code) : Code{0};
        }
        nonFinite_ = nonFinite;
    };
    if (bits == 8) {
        quantize(codes8_);
    } else {
        quantize(codes16_);
    }
}

}  // namespace seisview::render
