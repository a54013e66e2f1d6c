#include "Classification.h"

namespace seisview::render::detail {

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

}  // namespace seisview::render::detail
