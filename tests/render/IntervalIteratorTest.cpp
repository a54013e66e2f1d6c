// The block walk along a ray against brute force on small random volumes: every sample that
// classifies to a visible colour lies in a run the iterator hands back, no run that skips the
// non-finite check holds a sample touching a non-finite voxel, and runs are ordered, disjoint and
// start only in blocks that are not transparent.

#include "IntervalIterator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "seisview/render/RayCaster.h"

namespace seisview::render::detail {
namespace {

// Blobs of either sign on a background near zero, so that a transfer function hiding the
// amplitudes around zero leaves some blocks transparent and others not; a few non-finite samples.
volume::Volume blobVolume(const volume::Dims& dims, std::mt19937& random) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    struct Blob {
        double centre[3];
        double radius;
        double amplitude;
    };
    std::vector<Blob> blobs(8);
    for (Blob& b : blobs) {
        b.centre[0] = unit(random) * dims.samples;
        b.centre[1] = unit(random) * dims.crosslines;
        b.centre[2] = unit(random) * dims.inlines;
        b.radius = 2.5 + 3.5 * unit(random);
        b.amplitude = (unit(random) < 0.5 ? -2.0 : 2.0) * (0.5 + unit(random));
    }
    std::vector<float> samples(dims.count());
    for (std::int64_t k = 0; k < dims.inlines; ++k) {
        for (std::int64_t j = 0; j < dims.crosslines; ++j) {
            for (std::int64_t i = 0; i < dims.samples; ++i) {
                double v = 0.1 * (unit(random) - 0.5);
                for (const Blob& b : blobs) {
                    const double dx = i - b.centre[0];
                    const double dy = j - b.centre[1];
                    const double dz = k - b.centre[2];
                    v += b.amplitude *
                         std::exp(-(dx * dx + dy * dy + dz * dz) / (b.radius * b.radius));
                }
                samples[static_cast<std::size_t>((k * dims.crosslines + j) * dims.samples + i)] =
                    static_cast<float>(v);
            }
        }
    }
    for (int i = 0; i < 4; ++i) {
        samples[static_cast<std::size_t>(unit(random) * static_cast<double>(samples.size()))] =
            i % 2 == 0 ? std::numeric_limits<float>::quiet_NaN()
                       : std::numeric_limits<float>::infinity();
    }
    return volume::Volume::fromSamples(dims, std::move(samples));
}

TransferFunction hideAroundZero() {
    TransferFunction t;
    t.color.addPoint(-3.0, 0.0, 0.0, 1.0);
    t.color.addPoint(3.0, 1.0, 0.0, 0.0);
    t.opacity.addPoint(-3.0, 0.8);
    t.opacity.addPoint(-0.7, 0.0);
    t.opacity.addPoint(0.7, 0.0);
    t.opacity.addPoint(3.0, 0.8);
    t.unitDistance = 1.0;
    return t;
}

// One sample as the ray caster's general loop sees it: the corners it weighs, the 16.16 code
// they interpolate to (rounded once from the exact value, so within the corners' range), and
// the table's opacity there.
struct BruteSample {
    bool nonFinite = false;
    float alpha = 0.0f;
};

BruteSample classifySample(const QuantizedVolume& codes, const Classification& table,
                           const double p[3]) {
    const volume::Dims& dims = codes.dims();
    const std::int64_t n[3] = {dims.samples, dims.crosslines, dims.inlines};
    AxisPosition at[3];
    for (int a = 0; a < 3; ++a) {
        at[a] = fixedPosition(p[a], n[a]);
    }
    std::uint64_t sum = 0;  // code x weight product, 48 fraction bits: exact
    BruteSample s;
    for (int corner = 0; corner < 8; ++corner) {
        std::int64_t voxel[3];
        std::uint64_t weight = 1;
        for (int a = 0; a < 3; ++a) {
            const bool upper = (corner >> a & 1) != 0;
            const auto w = static_cast<std::uint64_t>(upper ? at[a].weight : kOne - at[a].weight);
            weight *= w;
            voxel[a] = at[a].index + (upper && n[a] > 1 ? 1 : 0);
        }
        if (weight == 0) {
            continue;
        }
        const auto index = static_cast<std::size_t>((voxel[2] * n[1] + voxel[1]) * n[0] + voxel[0]);
        const std::uint32_t code =
            codes.bits() == 8 ? codes.codes8()[index] : codes.codes16()[index];
        s.nonFinite = s.nonFinite || code == 0;
        sum += code * weight;
    }
    if (s.nonFinite) {
        return s;
    }
    const std::uint64_t fixed = (sum + (std::uint64_t{1} << 31)) >> 32;
    const double position =
        std::ldexp(static_cast<double>(fixed) / static_cast<double>(kOne), -table.shift);
    const auto entry = static_cast<std::size_t>(position);
    const auto w = static_cast<float>(position - static_cast<double>(entry));
    s.alpha = table.entries[entry][3] + (table.entries[entry + 1][3] - table.entries[entry][3]) * w;
    return s;
}

// The block holding a position, as the walk finds it.
std::int64_t blockAt(const IntervalContext& context, const double p[3]) {
    std::int64_t block[3];
    for (int a = 0; a < 3; ++a) {
        const double clamped = std::clamp(p[a], 0.0, static_cast<double>(context.n[a] - 1));
        block[a] = std::min(static_cast<std::int64_t>(clamped) / context.grid.block,
                            context.grid.blocks[a] - 1);
    }
    return context.grid.blockIndex(block[0], block[1], block[2]);
}

IndexRay randomRay(const volume::Dims& dims, std::mt19937& random) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> normal(0.0, 1.0);
    const double n[3] = {static_cast<double>(dims.samples), static_cast<double>(dims.crosslines),
                         static_cast<double>(dims.inlines)};
    // From anywhere around the volume, most through it.
    IndexRay r;
    for (int a = 0; a < 3; ++a) {
        r.o[a] = (unit(random) * 1.6 - 0.3) * n[a];
        r.d[a] = unit(random) * n[a] - r.o[a] + 2.0 * normal(random);
    }
    // Some rays run parallel to one or two axes.
    const double axes = unit(random);
    if (axes < 0.15) {
        r.d[static_cast<int>(unit(random) * 3)] = 0.0;
    } else if (axes < 0.25) {
        const int keep = static_cast<int>(unit(random) * 3);
        for (int a = 0; a < 3; ++a) {
            r.d[a] = a == keep ? r.d[a] : 0.0;
        }
    }
    // Unit length, so that dt is in voxels.
    const double length = std::sqrt(r.d[0] * r.d[0] + r.d[1] * r.d[1] + r.d[2] * r.d[2]);
    for (int a = 0; a < 3; ++a) {
        r.d[a] /= length;
        r.inverse[a] = r.d[a] == 0.0 ? std::numeric_limits<double>::infinity() : 1.0 / r.d[a];
    }
    return r;
}

TEST(IntervalIterator, RunsHoldEverySampleThatCanBeSeen) {
    std::mt19937 random(17);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const volume::Dims dims{29, 23, 19};
    const volume::Volume volume = blobVolume(dims, random);
    const TransferFunction transfer = hideAroundZero();
    std::uint64_t visibleSamples = 0;
    std::uint64_t leapt = 0;
    std::uint64_t finiteChecks = 0;
    for (const int bits : {8, 16}) {
        const QuantizedVolume codes(volume, bits);
        for (const int blockSize : {2, 3, 4, 8}) {
            SCOPED_TRACE(::testing::Message() << bits << " bits, blocks of " << blockSize);
            MinMaxGrid grid(blockSize, dims, codes.mapping());
            for (std::int64_t bz = 0; bz < grid.blocks[2]; ++bz) {
                reduceCodes(codes, bz, grid);
            }
            const double dt = 0.3 + unit(random);
            const Classification table = classify(transfer, grid.mapping, dt);
            const IntervalContext context(grid, transparentBlocks(grid, table), dims);
            const IndexBox volumeBox{
                {0.0, 0.0, 0.0}, {dims.samples - 1.0, dims.crosslines - 1.0, dims.inlines - 1.0}};
            for (int i = 0; i < 300; ++i) {
                const IndexRay ray = randomRay(dims, random);
                double entry = 0.0;
                double exit = 1e9;
                if (!narrowToBox(ray, volumeBox, entry, exit) || !(exit > entry)) {
                    continue;
                }
                IntervalIterator intervals(context, ray, entry, exit, dt);
                const IntervalSamples& samples = intervals.samples();
                ASSERT_GE(intervals.position(), 0);
                ASSERT_LE(intervals.position(), intervals.stop());
                ASSERT_LE(intervals.stop(), samples.total);
                // Which run holds each sample (-1: none).
                std::vector<int> runOf(static_cast<std::size_t>(samples.total), -1);
                std::vector<SampleRun> runs;
                std::int64_t previousEnd = intervals.position();
                SampleRun run;
                while (intervals.next(run)) {
                    ASSERT_LT(run.begin, run.end);
                    ASSERT_GE(run.begin, previousEnd);
                    ASSERT_LE(run.end, intervals.stop());
                    previousEnd = run.end;
                    for (std::int64_t k = run.begin; k < run.end; ++k) {
                        runOf[static_cast<std::size_t>(k)] = static_cast<int>(runs.size());
                    }
                    runs.push_back(run);
                }
                ASSERT_EQ(intervals.position(), intervals.stop());
                ASSERT_FALSE(intervals.next(run));  // stays done
                leapt += intervals.blocksLeapt();
                for (const SampleRun& r : runs) {
                    double p[3];
                    for (int a = 0; a < 3; ++a) {
                        p[a] = ray.o[a] + ray.d[a] * samples.at(r.begin);
                    }
                    const auto b = static_cast<std::size_t>(blockAt(context, p));
                    EXPECT_FALSE(context.transparent[b]) << "a run starting in a transparent block";
                    if (r.checkFinite) {
                        EXPECT_TRUE(grid.nonFinite[b]) << "a needless non-finite check";
                    }
                }
                for (std::int64_t k = 0; k < samples.total; ++k) {
                    double p[3];
                    for (int a = 0; a < 3; ++a) {
                        p[a] = ray.o[a] + ray.d[a] * samples.at(k);
                    }
                    const int holder = runOf[static_cast<std::size_t>(k)];
                    const auto b = static_cast<std::size_t>(blockAt(context, p));
                    if (!context.transparent[b]) {
                        EXPECT_GE(holder, 0) << "sample " << k << " of a visible block left out";
                    }
                    if (holder >= 0 && !runs[static_cast<std::size_t>(holder)].checkFinite) {
                        EXPECT_FALSE(grid.nonFinite[b] || context.transparent[b])
                            << "sample " << k << " in the wrong kind of run";
                    }
                    const BruteSample s = classifySample(codes, table, p);
                    if (s.nonFinite) {
                        if (holder >= 0) {
                            EXPECT_TRUE(runs[static_cast<std::size_t>(holder)].checkFinite)
                                << "sample " << k << " touches a non-finite voxel unchecked";
                            ++finiteChecks;
                        }
                    } else if (s.alpha > 0.0f) {
                        ++visibleSamples;
                        EXPECT_GE(holder, 0) << "visible sample " << k << " left out";
                    }
                }
            }
        }
    }
    // The volume and rays exercised what they were meant to.
    EXPECT_GT(visibleSamples, 1000u);
    EXPECT_GT(leapt, 1000u);
    EXPECT_GT(finiteChecks, 0u);
}

TEST(IntervalIterator, NothingVisibleGivesNoRuns) {
    std::mt19937 random(3);
    const volume::Dims dims{17, 12, 9};
    const volume::Volume volume = blobVolume(dims, random);
    const QuantizedVolume codes(volume, 16);
    MinMaxGrid grid(4, dims, codes.mapping());
    for (std::int64_t bz = 0; bz < grid.blocks[2]; ++bz) {
        reduceCodes(codes, bz, grid);
    }
    const IntervalContext context(grid, std::vector<std::uint8_t>(grid.low.size(), 1), dims);
    EXPECT_FALSE(context.anyVisible);
    for (int i = 0; i < 50; ++i) {
        const IndexRay ray = randomRay(dims, random);
        IntervalIterator intervals(context, ray, 0.0, 40.0, 0.5);
        SampleRun run;
        EXPECT_FALSE(intervals.next(run));
        EXPECT_EQ(intervals.position(), intervals.stop());
        EXPECT_EQ(intervals.blocksLeapt(), 0u);
    }
}

// With no block transparent and no non-finite sample, the runs cover every sample in order.
TEST(IntervalIterator, NothingTransparentCoversTheInterval) {
    std::mt19937 random(4);
    const volume::Dims dims{21, 14, 11};
    std::vector<float> samples(dims.count());
    std::uniform_real_distribution<float> value(-1.0f, 1.0f);
    for (float& v : samples) {
        v = value(random);
    }
    const QuantizedVolume codes(volume::Volume::fromSamples(dims, std::move(samples)), 16);
    for (const int blockSize : {3, 8}) {
        MinMaxGrid grid(blockSize, dims, codes.mapping());
        for (std::int64_t bz = 0; bz < grid.blocks[2]; ++bz) {
            reduceCodes(codes, bz, grid);
        }
        const IntervalContext context(grid, std::vector<std::uint8_t>(grid.low.size(), 0), dims);
        const IndexBox volumeBox{{0.0, 0.0, 0.0},
                                 {dims.samples - 1.0, dims.crosslines - 1.0, dims.inlines - 1.0}};
        for (int i = 0; i < 100; ++i) {
            const IndexRay ray = randomRay(dims, random);
            double entry = 0.0;
            double exit = 1e9;
            if (!narrowToBox(ray, volumeBox, entry, exit) || !(exit > entry)) {
                continue;
            }
            IntervalIterator intervals(context, ray, entry, exit, 0.45);
            std::int64_t covered = 0;
            SampleRun run;
            while (intervals.next(run)) {
                EXPECT_EQ(run.begin, covered);
                EXPECT_FALSE(run.checkFinite);
                covered = run.end;
            }
            EXPECT_EQ(covered, intervals.samples().total);
            EXPECT_EQ(intervals.blocksLeapt(), 0u);
        }
    }
}

}  // namespace
}  // namespace seisview::render::detail
