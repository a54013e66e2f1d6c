#pragma once
// One sample's code: the quantised copy and the bricked copy quantise alike, so that a frame
// drawn from either is the same to the bit. Internal to the render layer.

#include <algorithm>
#include <cmath>
#include <limits>

#include "seisview/render/QuantizedVolume.h"

namespace seisview::render::detail {

/// Finite samples rounded to nearest onto 1 .. maxCode (x >= 0 for a finite value, clamped),
/// NaN and infinities to 0. `inverse` is 1 / mapping.scale, or 0 for a constant volume.
template <typename Code>
inline Code quantizeSample(float v, const CodeMapping& mapping, double inverse) {
    const bool finite = std::fabs(v) <= std::numeric_limits<float>::max();
    const double x = finite ? (static_cast<double>(v) - mapping.offset) * inverse : 0.0;
    const double code = std::min(1.0 + std::floor(x + 0.5), static_cast<double>(mapping.maxCode));
    return finite ? static_cast<Code>(code) : Code{0};
}

inline double inverseScale(const CodeMapping& mapping) {
    return mapping.scale > 0.0 ? 1.0 / mapping.scale : 0.0;
}

}  // namespace seisview::render::detail
