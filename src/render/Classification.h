#pragma once
// The ray caster's classification table: the transfer function looked up by quantised code
// (interpolate, then classify), premultiplied and corrected for the sample distance. The block
// walk asks it which value ranges are transparent. Internal to the render layer.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "seisview/render/QuantizedVolume.h"
#include "seisview/render/TransferFunction.h"

namespace seisview::render::detail {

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

/// The table for codes 0 .. mapping.maxCode, with opacities corrected for segments of
/// `sampleDistance` world units.
Classification classify(const TransferFunction& transfer, const CodeMapping& mapping,
                        double sampleDistance);

}  // namespace seisview::render::detail
