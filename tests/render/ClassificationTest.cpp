// The classification table behind interpolate-then-classify and the block walk's transparency
// test, against the transfer function itself and a brute-force scan of the entries codes read.

#include "Classification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace seisview::render::detail {
namespace {

// A function with transparent stretches of several widths, some narrower than an entry.
TransferFunction bands() {
    TransferFunction t;
    t.color.addPoint(-10.0, 0.0, 0.2, 1.0);
    t.color.addPoint(10.0, 1.0, 0.5, 0.0);
    t.opacity.addPoint(-10.0, 0.9);
    t.opacity.addPoint(-4.0, 0.0);
    t.opacity.addPoint(-1.0, 0.0);
    t.opacity.addPoint(-0.999, 0.3);
    t.opacity.addPoint(2.0, 0.3);
    t.opacity.addPoint(2.001, 0.0);
    t.opacity.addPoint(2.002, 0.5);
    t.opacity.addPoint(6.0, 0.0);
    t.opacity.addPoint(10.0, 0.0);
    t.unitDistance = 1.0;
    return t;
}

// Whether interpolating any code in [lo, hi] reads an opaque entry: codes on the half-code grid
// meet every entry the range reads (entries change only at whole codes).
bool bruteTransparent(const Classification& table, double lo, double hi) {
    for (double c = lo; c <= hi; c += 0.5) {
        const double position = std::ldexp(c, -table.shift);
        const auto entry = static_cast<std::size_t>(position);
        if (table.entries[entry][3] > 0.0f ||
            (position > static_cast<double>(entry) && table.entries[entry + 1][3] > 0.0f)) {
            return false;
        }
    }
    return true;
}

TEST(Classification, TransparentRangesAreThoseReadingOnlyTransparentEntries) {
    std::mt19937 random(11);
    for (const std::uint32_t maxCode : {255u, 4095u, 65535u}) {
        SCOPED_TRACE(maxCode);
        CodeMapping mapping;
        mapping.offset = -10.0;
        mapping.maxCode = maxCode;
        mapping.scale = 20.0 / (maxCode - 1.0);
        const Classification table = classify(bands(), mapping, 0.5);
        ASSERT_EQ(table.entries.size(), (maxCode >> table.shift) + 2u);
        std::uniform_int_distribution<std::uint32_t> code(1, maxCode);
        std::uniform_int_distribution<std::uint32_t> span(0, 300);
        int transparent = 0;
        for (int i = 0; i < 3000; ++i) {
            const std::uint32_t lo = code(random);
            const std::uint32_t hi = std::min(maxCode, lo + span(random));
            const bool expected = bruteTransparent(table, lo, hi);
            transparent += expected ? 1 : 0;
            ASSERT_EQ(table.transparentBetween(lo, hi), expected) << lo << " .. " << hi;
        }
        EXPECT_GT(transparent, 100);  // both answers exercised
        EXPECT_LT(transparent, 2900);
    }
}

// Between entries, the table is the transfer function premultiplied and opacity-corrected, to
// within the function's change over one entry.
TEST(Classification, EntriesFollowTheTransferFunction) {
    CodeMapping mapping;
    mapping.offset = -10.0;
    mapping.scale = 20.0 / 65534.0;
    const TransferFunction transfer = bands();
    const double dt = 0.7;
    const Classification table = classify(transfer, mapping, dt);
    EXPECT_EQ(table.shift, 4);
    for (std::size_t i = 0; i + 1 < table.entries.size(); ++i) {
        const double value = mapping.valueOf(static_cast<double>(i << table.shift));
        const double a =
            correctedOpacity(transfer.opacity.evaluate(value), dt, transfer.unitDistance);
        const Rgb rgb = transfer.color.evaluate(value);
        const auto& e = table.entries[i];
        EXPECT_NEAR(e[3], a, 1e-6);
        EXPECT_NEAR(e[0], rgb.r * a, 1e-6);
        EXPECT_NEAR(e[1], rgb.g * a, 1e-6);
        EXPECT_NEAR(e[2], rgb.b * a, 1e-6);
        EXPECT_EQ(table.opaqueBefore[i + 1] - table.opaqueBefore[i], a > 0.0 ? 1u : 0u);
    }
}

}  // namespace
}  // namespace seisview::render::detail
