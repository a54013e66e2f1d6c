#include "seisview/volume/Section.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace seisview::volume {
namespace {

// f(i, j, k) = 2i + 3j - 5k + 7: trilinear interpolation reproduces it exactly.
double linear(const IndexPoint& p) {
    return 2.0 * p[0] + 3.0 * p[1] - 5.0 * p[2] + 7.0;
}

Volume linearVolume(const Dims& dims) {
    std::vector<float> samples(dims.count());
    for (std::int64_t k = 0; k < dims.inlines; ++k) {
        for (std::int64_t j = 0; j < dims.crosslines; ++j) {
            for (std::int64_t i = 0; i < dims.samples; ++i) {
                samples[static_cast<std::size_t>((k * dims.crosslines + j) * dims.samples + i)] =
                    static_cast<float>(linear({double(i), double(j), double(k)}));
            }
        }
    }
    return Volume::fromSamples(dims, std::move(samples));
}

bool inside(const Dims& dims, const IndexPoint& p) {
    const double n[3] = {double(dims.samples), double(dims.crosslines), double(dims.inlines)};
    for (int a = 0; a < 3; ++a) {
        if (p[a] < -1e-6 || p[a] > n[a] - 1 + 1e-6) {
            return false;
        }
    }
    return true;
}

const IndexMetric kMetric{4.0, 12.5, 25.0};  // ms, m, m: a seismic survey's steps

TEST(Section, ObliquePlaneOfALinearFieldIsExactAndCoversTheCut) {
    const Dims dims{21, 17, 13};
    const Volume volume = linearVolume(dims);
    std::mt19937 random(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
        const IndexPoint point{10.3 + 5 * unit(random), 8.1 + 4 * unit(random),
                               6.7 + 3 * unit(random)};
        const std::array<double, 3> normal{unit(random), unit(random), unit(random)};
        const PlaneAxes axes = planeAxes(normal, {1, 0, 0}, {0, -1, 0}, {0, 0, 1});
        const Section section = planeSection(dims, kMetric, point, axes);
        ASSERT_FALSE(section.empty()) << trial;
        const std::vector<float> values = sampleSection(volume, section);
        ASSERT_EQ(values.size(), std::size_t(section.columnCount() * section.rows));
        std::int64_t finite = 0;
        for (std::int64_t c = 0; c < section.columnCount(); ++c) {
            for (std::int64_t r = 0; r < section.rows; ++r) {
                const IndexPoint p = section.pointAt(c, double(r));
                const float v = values[std::size_t(c * section.rows + r)];
                if (inside(dims, p)) {
                    ASSERT_TRUE(std::isfinite(v));
                    EXPECT_NEAR(v, linear(p), 1e-4) << trial << " " << c << "," << r;
                    ++finite;
                } else {
                    EXPECT_TRUE(std::isnan(v));
                }
            }
        }
        EXPECT_GT(finite, 0);
        // Every point of the cut lies in the rectangle the section samples.
        const double stepAcross =
            section.columnCount() > 1 ? section.distance[1] - section.distance[0] : 1.0;
        const IndexPoint& first = section.columns[0];
        for (int probe = 0; probe < 2000; ++probe) {
            const double a = 200.0 * unit(random);
            const double b = 200.0 * unit(random);
            IndexPoint p{};
            for (int k = 0; k < 3; ++k) {
                p[k] = point[k] + (a * axes.across[k] + b * axes.down[k]) / kMetric[k];
            }
            if (!inside(dims, p)) {
                continue;
            }
            double u = 0.0;
            double v = 0.0;
            for (int k = 0; k < 3; ++k) {
                u += (p[k] - first[k]) * kMetric[k] * axes.across[k];
                v += (p[k] - first[k]) * kMetric[k] * axes.down[k];
            }
            EXPECT_GE(u, -1e-6) << trial;
            EXPECT_LE(u, double(section.columnCount() - 1) * stepAcross + 1e-6) << trial;
            EXPECT_GE(v, -1e-6) << trial;
            EXPECT_LE(v, double(section.rows - 1) * section.rowStep + 1e-6) << trial;
        }
        // Steps of at most one index on every axis, in both directions of the plane.
        for (int a = 0; a < 3; ++a) {
            EXPECT_LE(std::abs(section.down[a]), 1.0 + 1e-9);
            if (section.columnCount() > 1) {
                EXPECT_LE(std::abs(section.columns[1][a] - section.columns[0][a]), 1.0 + 1e-9);
            }
        }
        // Columns are `distance` apart in metric space.
        if (section.columnCount() > 1) {
            double d = 0.0;
            for (int a = 0; a < 3; ++a) {
                const double step = (section.columns[1][a] - section.columns[0][a]) * kMetric[a];
                d += step * step;
            }
            EXPECT_NEAR(std::sqrt(d), section.distance[1] - section.distance[0], 1e-9);
        }
    }
}

TEST(Section, PlaneThroughOneVoxelLayerEqualsTheAxisSlice) {
    const Dims dims{11, 9, 7};
    std::vector<float> noise(dims.count());
    std::mt19937 random(3);
    std::normal_distribution<float> gauss;
    for (float& v : noise) {
        v = gauss(random);
    }
    const Volume volume = Volume::fromSamples(dims, noise);
    // An inline: columns along crosslines, rows down the samples.
    const Section expected = axisSection(dims, kMetric, 2, 4, 1, 0);
    const Section plane = planeSection(dims, kMetric, {3.0, 5.0, 4.0},
                                       planeAxes({0, 0, 1}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}));
    ASSERT_EQ(plane.columnCount(), dims.crosslines);
    ASSERT_EQ(plane.rows, dims.samples);
    const std::vector<float> a = sampleSection(volume, expected);
    const std::vector<float> b = sampleSection(volume, plane);
    ASSERT_EQ(a, b);
    for (std::int64_t j = 0; j < dims.crosslines; ++j) {
        for (std::int64_t i = 0; i < dims.samples; ++i) {
            ASSERT_EQ(a[std::size_t(j * dims.samples + i)], volume.at(i, j, 4));
        }
    }
    EXPECT_DOUBLE_EQ(plane.distance.back(), (dims.crosslines - 1) * kMetric[1]);
    // Its point anywhere in the layer: the same voxels.
    const Section offLattice = planeSection(dims, kMetric, {4.5, 3.5, 4.0},
                                            planeAxes({0, 0, 1}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}));
    EXPECT_EQ(sampleSection(volume, offLattice), a);

    // A time slice seen as a map: inlines across, crosslines up the screen.
    const Section map = axisSection(dims, kMetric, 0, 6, 2, 1, true);
    const Section mapPlane = planeSection(dims, kMetric, {6.0, 0.0, 0.0},
                                          planeAxes({1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 0, 1}));
    EXPECT_EQ(sampleSection(volume, map), sampleSection(volume, mapPlane));
    EXPECT_EQ(sampleSection(volume, map)[0], volume.at(6, dims.crosslines - 1, 0));
}

TEST(Section, PlaneThatMissesTheVolumeIsEmptyAndOneOnAFaceIsNot) {
    const Dims dims{5, 4, 3};
    const PlaneAxes axes = planeAxes({0, 0, 1}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0});
    EXPECT_TRUE(planeSection(dims, kMetric, {0, 0, 3.5}, axes).empty());
    EXPECT_TRUE(planeSection(dims, kMetric, {0, 0, -0.01}, axes).empty());
    const Section face = planeSection(dims, kMetric, {0, 0, 2}, axes);
    EXPECT_EQ(face.columnCount(), 4);
    EXPECT_EQ(face.rows, 5);
    const Volume volume = linearVolume(dims);
    EXPECT_EQ(sampleSection(volume, face)[0], volume.at(0, 0, 2));
}

TEST(Section, RandomLineOfALinearFieldIsExactAndPassesThroughEveryNode) {
    const Dims dims{15, 30, 20};
    const Volume volume = linearVolume(dims);
    const std::vector<IndexPoint> nodes = {
        {0, 2.5, 1.0}, {0, 20.0, 7.25}, {0, 20.0, 7.25}, {0, 3.0, 18.0}, {0, 29, 19}};
    const Section line = randomLineSection(dims, kMetric, 0, nodes);
    ASSERT_EQ(line.nodeColumns.size(), nodes.size());
    EXPECT_EQ(line.nodeColumns.front(), 0);
    EXPECT_EQ(line.nodeColumns.back(), line.columnCount() - 1);
    EXPECT_EQ(line.nodeColumns[1], line.nodeColumns[2]);  // a repeated node adds no column
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        const IndexPoint& p = line.columns[std::size_t(line.nodeColumns[k])];
        EXPECT_DOUBLE_EQ(p[1], nodes[k][1]);
        EXPECT_DOUBLE_EQ(p[2], nodes[k][2]);
    }
    for (std::int64_t c = 1; c < line.columnCount(); ++c) {
        const IndexPoint& a = line.columns[std::size_t(c - 1)];
        const IndexPoint& b = line.columns[std::size_t(c)];
        EXPECT_LE(std::abs(b[1] - a[1]), 1.0 + 1e-9);
        EXPECT_LE(std::abs(b[2] - a[2]), 1.0 + 1e-9);
        const double mapStep = std::hypot((b[1] - a[1]) * kMetric[1], (b[2] - a[2]) * kMetric[2]);
        EXPECT_NEAR(line.distance[std::size_t(c)] - line.distance[std::size_t(c - 1)], mapStep,
                    1e-9);
    }
    const std::vector<float> values = sampleSection(volume, line);
    for (std::int64_t c = 0; c < line.columnCount(); ++c) {
        for (std::int64_t r = 0; r < line.rows; ++r) {
            EXPECT_NEAR(values[std::size_t(c * line.rows + r)], linear(line.pointAt(c, double(r))),
                        1e-4);
        }
    }
}

TEST(Section, RandomLineAlongASurveyEdgeTakesItsTraces) {
    const Dims dims{8, 6, 5};
    std::vector<float> noise(dims.count());
    std::mt19937 random(11);
    std::uniform_real_distribution<float> any(-1, 1);
    for (float& v : noise) {
        v = any(random);
    }
    const Volume volume = Volume::fromSamples(dims, noise);
    // Along the last inline from its first crossline to its last, then down the last crossline:
    // nodes on corners.
    const Section line = randomLineSection(dims, kMetric, 0, {{0, 0, 4}, {0, 5, 4}, {0, 5, 0}});
    ASSERT_EQ(line.columnCount(), 6 + 4);
    const std::vector<float> values = sampleSection(volume, line);
    for (std::int64_t c = 0; c < line.columnCount(); ++c) {
        const auto j = static_cast<std::int64_t>(line.columns[std::size_t(c)][1]);
        const auto k = static_cast<std::int64_t>(line.columns[std::size_t(c)][2]);
        for (std::int64_t i = 0; i < dims.samples; ++i) {
            ASSERT_EQ(values[std::size_t(c * dims.samples + i)], volume.at(i, j, k)) << c;
        }
    }
    EXPECT_DOUBLE_EQ(line.distance.back(), 5 * kMetric[1] + 4 * kMetric[2]);
}

TEST(Section, OneTraceLineAndNodesOutside) {
    const Dims dims{6, 4, 3};
    const Volume volume = linearVolume(dims);
    const Section one = randomLineSection(dims, kMetric, 0, {{0, 2, 1}});
    ASSERT_EQ(one.columnCount(), 1);
    EXPECT_EQ(one.nodeColumns, std::vector<std::int64_t>{0});
    const std::vector<float> trace = sampleSection(volume, one);
    for (std::int64_t i = 0; i < dims.samples; ++i) {
        EXPECT_EQ(trace[std::size_t(i)], volume.at(i, 2, 1));
    }
    const std::vector<float> outside =
        sampleSection(volume, randomLineSection(dims, kMetric, 0, {{0, -2, 1}}));
    for (float v : outside) {
        EXPECT_TRUE(std::isnan(v));
    }
    EXPECT_THROW(randomLineSection(dims, kMetric, 0, {}), VolumeError);
    EXPECT_THROW(randomLineSection(dims, kMetric, 0,
                                   {{0, 1, 1}, {0, std::numeric_limits<double>::infinity(), 1}}),
                 VolumeError);
    EXPECT_THROW(randomLineSection(dims, kMetric, 0, {{0, 1, 1}, {0, 1e9, 1}}), VolumeError);
}

TEST(Section, SamplingAtTheExtremes) {
    // A one-sample-thick volume: a vertical section is one row.
    const Dims thin{1, 5, 4};
    const Volume flat = linearVolume(thin);
    const Section line = randomLineSection(thin, kMetric, 0, {{0, 0, 0}, {0, 4, 3}});
    EXPECT_EQ(line.rows, 1);
    for (std::int64_t c = 0; c < line.columnCount(); ++c) {
        EXPECT_NEAR(sampleSection(flat, line)[std::size_t(c)], linear(line.pointAt(c, 0)), 1e-4);
    }
    // A NaN neighbour counts only where it has a weight.
    std::vector<float> samples(8, 1.0f);
    samples[7] = std::numeric_limits<float>::quiet_NaN();  // (1, 1, 1)
    const Volume cube = Volume::fromSamples({2, 2, 2}, samples);
    EXPECT_EQ(sampleAt(cube, {0, 0, 0}), 1.0f);
    EXPECT_EQ(sampleAt(cube, {1, 1, 0}), 1.0f);
    EXPECT_TRUE(std::isnan(sampleAt(cube, {0.5, 0.5, 0.5})));
    EXPECT_TRUE(std::isnan(sampleAt(cube, {1, 1, 1})));
    EXPECT_TRUE(std::isnan(sampleAt(cube, {0, 0, 1.01})));
    EXPECT_EQ(sampleAt(cube, {0, 0, 1.0 + 1e-12}), 1.0f);
    EXPECT_THROW(planeAxes({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}), VolumeError);
    EXPECT_THROW(axisSection(thin, kMetric, 0, 1, 1, 2), VolumeError);
    EXPECT_THROW(axisSection(thin, kMetric, 0, 0, 0, 2), VolumeError);
}

// Columns on voxels are read directly; every other point is interpolated. Both give what sampleAt
// gives, NaN included.
TEST(Section, SamplingASectionIsSamplingEachOfItsPoints) {
    const Dims dims{9, 7, 6};
    std::vector<float> noise(dims.count());
    std::mt19937 random(5);
    std::uniform_real_distribution<float> any(-1, 1);
    for (float& v : noise) {
        v = any(random);
    }
    noise[100] = std::numeric_limits<float>::quiet_NaN();
    noise[200] = std::numeric_limits<float>::infinity();
    const Volume volume = Volume::fromSamples(dims, noise);
    std::vector<Section> sections = {
        axisSection(dims, kMetric, 2, 3, 1, 0), axisSection(dims, kMetric, 0, 4, 2, 1, true),
        axisSection(dims, kMetric, 1, 6, 0, 2, true),
        randomLineSection(dims, kMetric, 0, {{0, -1, 0}, {0, 6, 2}, {0, 3, 5.5}, {0, 9, 5}}),
        planeSection(dims, kMetric, {4, 3, 2},
                     planeAxes({0.3, 1, -0.2}, {1, 0, 0}, {0, -1, 0}, {0, 0, 1}))};
    // A column that runs out of the volume half way.
    Section partly = axisSection(dims, kMetric, 2, 1, 1, 0);
    partly.columns[2][0] = 4.0;
    sections.push_back(partly);
    for (const Section& section : sections) {
        const std::vector<float> values = sampleSection(volume, section);
        for (std::int64_t c = 0; c < section.columnCount(); ++c) {
            for (std::int64_t r = 0; r < section.rows; ++r) {
                const float expected = sampleAt(volume, section.pointAt(c, double(r)));
                const float got = values[std::size_t(c * section.rows + r)];
                if (std::isnan(expected)) {
                    ASSERT_TRUE(std::isnan(got)) << c << "," << r;
                } else {
                    ASSERT_EQ(got, expected) << c << "," << r;
                }
            }
        }
    }
}

}  // namespace
}  // namespace seisview::volume
