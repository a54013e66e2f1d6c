// The ray caster's hot loop: the AVX2 run computes exactly what the portable run computes, and
// its fixed-point positions are those of fixedPosition, far from the origin too.

#include "RayRun.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "seisview/render/RayCaster.h"

namespace seisview::render::detail {
namespace {

struct Fixture {
    std::int64_t n[3];
    std::vector<std::uint16_t> codes16;
    std::vector<std::uint8_t> codes8;
    std::vector<std::array<float, 4>> table;

    /// Opacities up to `strongest`: weak ones (the default) keep rays running long, strong ones
    /// end them within a few batches, at any lane.
    Fixture(std::int64_t samples, std::int64_t crosslines, std::int64_t inlines, unsigned seed,
            float strongest = 0.02f)
        : n{samples, crosslines, inlines} {
        const auto count = static_cast<std::size_t>(samples * crosslines * inlines);
        std::mt19937 random(seed);
        std::uniform_int_distribution<int> code(1, 65535);
        codes16.assign(count + kCodePadding, 0);
        codes8.assign(count + kCodePadding, 0);
        for (std::size_t i = 0; i < count; ++i) {
            codes16[i] = static_cast<std::uint16_t>(code(random));
            codes8[i] = static_cast<std::uint8_t>(1 + codes16[i] % 255);
        }
        table.resize(65537);
        for (std::size_t i = 0; i < table.size(); ++i) {
            const float a = strongest * static_cast<float>((i * 7919) % 97) / 97.0f;
            table[i] = {a * 0.3f, a * 0.5f, a * 0.9f, a};
        }
    }

    RunInputs inputs(int bits, const double start[3], const double step[3]) const {
        RunInputs in;
        in.bits = bits;
        in.codes = bits == 8 ? static_cast<const void*>(codes8.data())
                             : static_cast<const void*>(codes16.data());
        for (int a = 0; a < 3; ++a) {
            in.start[a] = start[a];
            in.step[a] = step[a];
            in.last[a] = static_cast<double>(n[a] - 1);
            in.maxIndex[a] = static_cast<std::int32_t>(std::max<std::int64_t>(n[a] - 2, 0));
        }
        in.strideY = n[0];
        in.strideZ = n[0] * n[1];
        in.cornerY = n[1] > 1 ? n[0] : 0;
        in.cornerZ = n[2] > 1 ? n[0] * n[1] : 0;
        in.table = table.data();
        in.threshold = 0.99f;
        return in;
    }

    /// A ray from a random point of the volume with random steps of up to stepSpan / 2 a
    /// sample along each axis.
    RunInputs randomInputs(int bits, std::mt19937& random, double stepSpan) const {
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        double start[3];
        double step[3];
        for (int a = 0; a < 3; ++a) {
            start[a] = unit(random) * static_cast<double>(n[a] - 1);
            step[a] = (unit(random) - 0.5) * stepSpan;
        }
        return inputs(bits, start, step);
    }
};

// The vector versions this CPU runs (each test skips where there is none).
std::vector<RunKind> vectorRuns() {
    std::vector<RunKind> kinds;
    for (const RunKind kind : {RunKind::Avx2, RunKind::Avx512}) {
        if (runAvailable(kind)) {
            kinds.push_back(kind);
        }
    }
    return kinds;
}

TEST(RayRun, TheFastestRunIsOneThisCpuRuns) {
    EXPECT_TRUE(runAvailable(RunKind::Portable));
    EXPECT_TRUE(runAvailable(fastestRun())) << runName(fastestRun());
    const std::vector<RunKind> vectors = vectorRuns();
    if (!vectors.empty()) {
        EXPECT_EQ(fastestRun(), vectors.back());
    }
}

TEST(RayRun, VectorRunsEqualThePortableRun) {
    if (vectorRuns().empty()) {
        GTEST_SKIP() << "this CPU has no AVX2: only the portable run exists";
    }
    for (const RunKind kind : vectorRuns()) {
        SCOPED_TRACE(runName(kind));
        std::mt19937 random(3);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        int endedAtLastLane = 0;  // rays that turned opaque at the last sample of a batch
        for (const float strongest : {0.02f, 0.6f}) {
            for (const auto& shape :
                 {std::array<std::int64_t, 3>{37, 29, 23}, {1, 17, 9}, {12, 1, 1}}) {
                const Fixture f(shape[0], shape[1], shape[2], 11, strongest);
                for (int bits : {8, 16}) {
                    for (int trial = 0; trial < 300; ++trial) {
                        double start[3];
                        double step[3];
                        for (int a = 0; a < 3; ++a) {
                            start[a] = unit(random) * static_cast<double>(shape[a] - 1);
                            step[a] = (unit(random) - 0.5) * (trial % 3 == 0 ? 4.0 : 0.6);
                        }
                        RunInputs in = f.inputs(bits, start, step);
                        if (trial % 4 == 1) {
                            // A brick's clamp: positions held to a box inside the volume.
                            for (int a = 0; a < 3; ++a) {
                                if (shape[a] > 8) {
                                    in.first[a] = 2.0;
                                    in.last[a] = static_cast<double>(shape[a] - 3);
                                    in.maxIndex[a] = static_cast<std::int32_t>(shape[a] - 4);
                                }
                            }
                        }
                        const std::int64_t first = trial % 5;
                        const std::int64_t end = first + 1 + trial % 70;
                        float portable[4] = {0.0f, 0.0f, 0.0f, 1.0f};  // transmittance 1
                        float vector[4] = {0.0f, 0.0f, 0.0f, 1.0f};
                        const std::int64_t a =
                            compositeRun(RunKind::Portable, in, first, end, portable);
                        const std::int64_t b = compositeRun(kind, in, first, end, vector);
                        ASSERT_EQ(a, b) << "bits " << bits << " trial " << trial;
                        for (int c = 0; c < 4; ++c) {
                            ASSERT_EQ(portable[c], vector[c])
                                << "bits " << bits << " trial " << trial;
                        }
                        endedAtLastLane += a < end && (a - first) % kBatch == 0 ? 1 : 0;
                    }
                }
            }
        }
        EXPECT_GT(endedAtLastLane, 0);
    }
}

// A brick's codes (a box of the volume with its own strides, RunInputs::originOffset and
// originInline saying where it lies) give every version the codes and colours of the whole
// volume for the samples inside the box, the clamp (first, last) keeping the lanes past a run's
// end inside the brick.
TEST(RayRun, ABricksCodesGiveTheWholeVolumesColours) {
    const Fixture f(70, 50, 40, 5, 0.05f);
    const std::int64_t lo[3] = {32, 16, 8};
    const std::int64_t size[3] = {21, 17, 19};  // voxels lo .. lo + size - 1
    std::vector<std::uint16_t> brick(static_cast<std::size_t>(size[0] * size[1] * size[2]) +
                                     kCodePadding);
    for (std::int64_t z = 0; z < size[2]; ++z) {
        for (std::int64_t y = 0; y < size[1]; ++y) {
            for (std::int64_t x = 0; x < size[0]; ++x) {
                brick[static_cast<std::size_t>((z * size[1] + y) * size[0] + x)] =
                    f.codes16[static_cast<std::size_t>(((lo[2] + z) * f.n[1] + lo[1] + y) * f.n[0] +
                                                       lo[0] + x)];
            }
        }
    }
    std::mt19937 random(9);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int tried = 0;
    for (int trial = 0; trial < 2000 && tried < 300; ++trial) {
        double start[3];
        double step[3];
        for (int a = 0; a < 3; ++a) {
            start[a] = static_cast<double>(lo[a]) + unit(random) * static_cast<double>(size[a] - 1);
            step[a] = (unit(random) - 0.5) * (trial % 2 == 0 ? 0.8 : 3.0);
        }
        const RunInputs whole = f.inputs(16, start, step);
        RunInputs part = whole;
        part.codes = brick.data();
        part.strideY = size[0];
        part.strideZ = size[0] * size[1];
        part.cornerY = size[0];
        part.cornerZ = size[0] * size[1];
        part.originOffset = static_cast<std::int32_t>(lo[0] + lo[1] * size[0]);
        part.originInline = lo[2];
        for (int a = 0; a < 3; ++a) {
            part.first[a] = static_cast<double>(lo[a]);
            part.last[a] = static_cast<double>(lo[a] + size[a] - 1);
            part.maxIndex[a] = static_cast<std::int32_t>(lo[a] + size[a] - 2);
        }
        // The samples from 0 whose cells stay inside the brick.
        std::int64_t end = 0;
        const auto inside = [&](std::int64_t k) {
            for (int a = 0; a < 3; ++a) {
                const double p = start[a] + static_cast<double>(k) * step[a];
                if (!(p >= static_cast<double>(lo[a]) &&
                      p <= static_cast<double>(lo[a] + size[a] - 1))) {
                    return false;
                }
            }
            return true;
        };
        while (end < 200 && inside(end)) {
            ++end;
        }
        if (end < 2) {
            continue;
        }
        ++tried;
        for (const RunKind kind : {RunKind::Portable, RunKind::Avx2, RunKind::Avx512}) {
            if (!runAvailable(kind)) {
                continue;
            }
            float fromWhole[4] = {0.0f, 0.0f, 0.0f, 1.0f};
            float fromBrick[4] = {0.0f, 0.0f, 0.0f, 1.0f};
            ASSERT_EQ(compositeRun(kind, whole, 0, end, fromWhole),
                      compositeRun(kind, part, 0, end, fromBrick))
                << runName(kind) << " trial " << trial;
            for (int c = 0; c < 4; ++c) {
                ASSERT_EQ(fromWhole[c], fromBrick[c]) << runName(kind) << " trial " << trial;
            }
        }
    }
    EXPECT_EQ(tried, 300);
}

// The interval iterator hands a ray's samples over in runs wherever blocks and leaps split them,
// and each run starts its batches afresh: where the splits fall must change no bit.
TEST(RayRun, WhereARunIsSplitChangesNoBit) {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    // Weak opacities keep rays running to the end; strong ones end them, so that a split also
    // falls next to where a ray turns opaque.
    const Fixture weak(37, 29, 23, 11);
    const Fixture strong(37, 29, 23, 11, 0.6f);
    for (const RunKind kind : {RunKind::Portable, RunKind::Avx2, RunKind::Avx512}) {
        if (!runAvailable(kind)) {
            continue;
        }
        SCOPED_TRACE(runName(kind));
        int ended = 0;
        for (int bits : {8, 16}) {
            for (int trial = 0; trial < 200; ++trial) {
                const Fixture& f = trial % 2 == 0 ? weak : strong;
                const RunInputs in = f.randomInputs(bits, random, 0.3);
                const std::int64_t end = 20 + trial % 150;
                float whole[4] = {0.0f, 0.0f, 0.0f, 1.0f};
                const std::int64_t reached = compositeRun(kind, in, 0, end, whole);
                float split[4] = {0.0f, 0.0f, 0.0f, 1.0f};
                std::int64_t k = 0;
                while (k < end && opacityOf(split) < in.threshold) {
                    const std::int64_t piece = 1 + static_cast<std::int64_t>(unit(random) * 15.0);
                    k = compositeRun(kind, in, k, std::min(end, k + piece), split);
                }
                ASSERT_EQ(k, reached) << "bits " << bits << " trial " << trial;
                for (int c = 0; c < 4; ++c) {
                    ASSERT_EQ(split[c], whole[c]) << "bits " << bits << " trial " << trial;
                }
                ended += reached < end ? 1 : 0;
            }
        }
        EXPECT_GT(ended, 50);  // the strong opacities ended rays
    }
}

TEST(RayRun, SkippingTransparentCodesChangesNothing) {
    // About 38 % of the random codes classify to zero: entries 20000 .. 45000 transparent for
    // 16-bit codes, 90 .. 187 for 8-bit ones.
    std::mt19937 random(5);
    for (int bits : {8, 16}) {
        Fixture f(37, 29, 23, 17);
        const std::size_t first = bits == 8 ? 90 : 20000;
        const std::size_t last = bits == 8 ? 187 : 45000;
        for (std::size_t i = first; i <= last; ++i) {
            f.table[i] = {0.0f, 0.0f, 0.0f, 0.0f};
        }
        for (int trial = 0; trial < 200; ++trial) {
            const RunInputs all = f.randomInputs(bits, random, 0.6);
            RunInputs skipping = all;
            ASSERT_TRUE(widestTransparentCodes(f.table.data(), f.table.size(), 0,
                                               skipping.transparentLow, skipping.transparentSpan));
            skipping.skipTransparent = true;
            const std::int64_t end = 1 + trial % 90;
            float reference[4] = {0.0f, 0.0f, 0.0f, 1.0f};  // transmittance 1
            const std::int64_t k = compositeRun(RunKind::Portable, all, 0, end, reference);
            const auto check = [&](float color[4], std::int64_t taken, const char* run) {
                ASSERT_EQ(taken, k) << run << " bits " << bits << " trial " << trial;
                for (int c = 0; c < 4; ++c) {
                    ASSERT_EQ(color[c], reference[c]) << run << " bits " << bits;
                }
            };
            for (const RunKind kind : {RunKind::Portable, RunKind::Avx2, RunKind::Avx512}) {
                float color[4] = {0.0f, 0.0f, 0.0f, 1.0f};  // transmittance 1
                check(color, compositeRun(kind, skipping, 0, end, color), runName(kind));
            }
        }
    }
}

TEST(RayRun, TransparentCodesAreExactlyThoseReadingOnlyTransparentEntries) {
    // Entries 100 .. 300 of 1025 transparent (and a shorter stretch elsewhere), each entry
    // standing for 16 codes: the range must end where a code first reads an opaque entry.
    std::vector<std::array<float, 4>> table(1025, {0.1f, 0.1f, 0.1f, 0.2f});
    for (std::size_t i = 100; i <= 300; ++i) {
        table[i] = {0.0f, 0.0f, 0.0f, 0.0f};
    }
    for (std::size_t i = 600; i <= 610; ++i) {
        table[i] = {0.0f, 0.0f, 0.0f, 0.0f};
    }
    const int shift = 4;
    std::uint32_t low = 0;
    std::uint32_t span = 0;
    ASSERT_TRUE(widestTransparentCodes(table.data(), table.size(), shift, low, span));
    const auto readsOnlyTransparent = [&](std::uint64_t code) {
        const std::uint64_t position = code >> shift;  // 16.16, in entries
        const std::uint64_t below = position >> kFractionBits;
        const bool fraction = (position & (kOne - 1)) != 0;
        return table[below][3] == 0.0f && (!fraction || table[below + 1][3] == 0.0f);
    };
    const std::uint64_t first = low;
    const std::uint64_t last = first + span;
    EXPECT_EQ(first, std::uint64_t{100} << (kFractionBits + shift));
    EXPECT_FALSE(readsOnlyTransparent(first - 1));
    EXPECT_TRUE(readsOnlyTransparent(first));
    EXPECT_TRUE(readsOnlyTransparent(last));
    EXPECT_FALSE(readsOnlyTransparent(last + 1));
    for (std::uint64_t code = first; code <= last; code += 4099) {
        ASSERT_TRUE(readsOnlyTransparent(code)) << code;
    }
    // No two neighbouring transparent entries: nothing to skip.
    std::vector<std::array<float, 4>> opaque(64, {0.1f, 0.1f, 0.1f, 0.2f});
    opaque[10] = {0.0f, 0.0f, 0.0f, 0.0f};
    EXPECT_FALSE(widestTransparentCodes(opaque.data(), opaque.size(), 0, low, span));
}

// The code a direct evaluation gives: fixedPosition on each axis, then the same rounding.
std::uint32_t directCode(const Fixture& f, const double p[3]) {
    AxisPosition pos[3];
    for (int a = 0; a < 3; ++a) {
        pos[a] = fixedPosition(p[a], f.n[a]);
    }
    const auto at = [&](int dx, int dy, int dz) -> std::uint64_t {
        const std::int64_t i = std::min(pos[0].index + dx, f.n[0] - 1);
        const std::int64_t j = std::min(pos[1].index + dy, f.n[1] - 1);
        const std::int64_t k = std::min(pos[2].index + dz, f.n[2] - 1);
        return f.codes16[static_cast<std::size_t>((k * f.n[1] + j) * f.n[0] + i)];
    };
    const auto lerp = [](std::uint64_t a, std::uint64_t b, std::int64_t w) {
        return a * static_cast<std::uint64_t>(kOne - w) + b * static_cast<std::uint64_t>(w);
    };
    const auto round = [](std::uint64_t v) { return (v + (kOne >> 1)) >> kFractionBits; };
    const std::uint64_t y0 =
        round(lerp(lerp(at(0, 0, 0), at(1, 0, 0), pos[0].weight),
                   lerp(at(0, 1, 0), at(1, 1, 0), pos[0].weight), pos[1].weight));
    const std::uint64_t y1 =
        round(lerp(lerp(at(0, 0, 1), at(1, 0, 1), pos[0].weight),
                   lerp(at(0, 1, 1), at(1, 1, 1), pos[0].weight), pos[1].weight));
    return static_cast<std::uint32_t>(round(lerp(y0, y1, pos[2].weight)));
}

TEST(RayRun, PositionsAreExactFarFromTheOrigin) {
    // A volume 4100 voxels long along each axis in turn, sampled near its far end at steps of
    // 1/65536 voxel: every position must reach its weight exactly, rounded to nearest.
    for (int axis = 0; axis < 3; ++axis) {
        std::int64_t shape[3] = {3, 3, 3};
        shape[axis] = 4100;
        const Fixture f(shape[0], shape[1], shape[2], 5 + axis);
        for (std::int64_t fraction : {0, 1, 4096, 32767, 32768, 65535}) {
            double start[3] = {0.6, 1.3, 0.2};
            // 0.55 of a weight step past the fraction: rounding to nearest takes the next one.
            start[axis] = 3990.0 + (static_cast<double>(fraction) + 0.55) / 65536.0;
            double step[3] = {0.0, 0.0, 0.0};
            step[axis] = 1.0 / 65536.0;  // the batch's samples one weight step apart
            const RunInputs in = f.inputs(16, start, step);
            for (const RunKind kind : {RunKind::Portable, RunKind::Avx2, RunKind::Avx512}) {
                std::uint32_t codes[kBatch];
                interpolateCodes(kind, in, 0, codes);
                for (int i = 0; i < kBatch; ++i) {
                    double p[3] = {start[0], start[1], start[2]};
                    p[axis] += static_cast<double>(i) * step[axis];
                    const AxisPosition exact = fixedPosition(p[axis], shape[axis]);
                    ASSERT_EQ(exact.index, 3990 + (fraction + i + 1) / 65536);
                    ASSERT_EQ(exact.weight, (fraction + i + 1) % 65536);
                    EXPECT_EQ(codes[i], directCode(f, p))
                        << "axis " << axis << " fraction " << fraction << " lane " << i << " ("
                        << runName(kind) << ")";
                }
            }
        }
    }
}

}  // namespace
}  // namespace seisview::render::detail
