#include "seisview/render/QuantizedVolume.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace seisview::render {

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
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (std::uint64_t i = 0; i < n; ++i) {
        const float v = data[i];
        if (std::isfinite(v)) {
            lo = std::min(lo, static_cast<double>(v));
            hi = std::max(hi, static_cast<double>(v));
        }
    }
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
    const auto quantize = [&](auto& codes) {
        codes.resize(n);
        for (std::uint64_t i = 0; i < n; ++i) {
            const float v = data[i];
            if (!std::isfinite(v)) {
                codes[i] = 0;
                ++nonFinite_;
                continue;
            }
            const double code =
                1.0 + std::nearbyint((static_cast<double>(v) - mapping_.offset) * inverse);
            codes[i] = static_cast<std::remove_reference_t<decltype(codes[i])>>(
                std::clamp(code, 1.0, static_cast<double>(maxCode())));
        }
    };
    if (bits == 8) {
        quantize(codes8_);
    } else {
        quantize(codes16_);
    }
}

}  // namespace seisview::render
