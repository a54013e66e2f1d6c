// The neighbour search against brute force, the estimators' defining properties, and the
// gridding loop into a kriged work area: what it writes, that threads and reused factorisations
// change nothing, and that a cancel or a failure leaves nothing behind.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "TestSupport.h"
#include "seisview/borehole/Gridding.h"
#include "seisview/volume/WorkAreaVolume.h"

namespace seisview::borehole {
namespace {

namespace fs = std::filesystem;

// Boreholes on a jittered grid, samples every `dz` down each, with a smooth field plus noise.
SampleSet boreholes(int wells, int perWell, double dz, unsigned seed = 7) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> where(0.0, 1000.0);
    std::normal_distribution<double> noise(0.0, 0.05);
    SampleSet set;
    set.path = "synthetic";
    for (int w = 0; w < wells; ++w) {
        const double x = where(random), y = where(random);
        set.wells.push_back("W" + std::to_string(w));
        for (int k = 0; k < perWell; ++k) {
            const double z = -dz * k;
            const double value =
                std::sin(x / 300.0) + 0.002 * z + std::cos(y / 250.0) + noise(random);
            set.samples.push_back({x, y, z, value, w});
        }
    }
    return set;
}

Variogram model() {
    return Variogram({{ModelType::Nugget, 0.01, 0.0, {}},
                      {ModelType::Spherical, 1.0, 400.0, {0.0, 0.0, 0.0, 1.0, 0.1}}});
}

std::vector<Neighbour> bruteForce(const std::vector<Sample>& samples, double x, double y,
                                  double z) {
    std::vector<Neighbour> all;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const Sample& s = samples[i];
        all.push_back({i, (s.x - x) * (s.x - x) + (s.y - y) * (s.y - y) + (s.z - z) * (s.z - z)});
    }
    std::sort(all.begin(), all.end(), [](const Neighbour& a, const Neighbour& b) {
        return a.distanceSquared < b.distanceSquared ||
               (a.distanceSquared == b.distanceSquared && a.index < b.index);
    });
    return all;
}

TEST(NeighbourSearch, TheKNearestAreThoseOfABruteForceSearch) {
    const SampleSet set = boreholes(40, 20, 5.0);
    SearchOptions options;
    options.neighbours = 16;
    const NeighbourSearch search(set.samples, options);
    std::mt19937 random(3);
    std::uniform_real_distribution<double> where(-100.0, 1100.0);
    std::vector<Neighbour> found;
    for (int q = 0; q < 200; ++q) {
        const double x = where(random), y = where(random), z = -where(random) / 10.0;
        search.find(x, y, z, found);
        const auto expected = bruteForce(set.samples, x, y, z);
        ASSERT_EQ(found.size(), 16u);
        for (std::size_t i = 0; i < found.size(); ++i) {
            EXPECT_NEAR(found[i].distanceSquared, expected[i].distanceSquared,
                        1e-9 * (1.0 + expected[i].distanceSquared));
        }
    }
}

TEST(NeighbourSearch, ARadiusABoreholeLimitAndOctantsEachHoldTheirPromise) {
    const SampleSet set = boreholes(40, 30, 2.0);
    const double x = 500.0, y = 500.0, z = -20.0;
    const auto all = bruteForce(set.samples, x, y, z);
    std::vector<Neighbour> found;

    SearchOptions radius;
    radius.neighbours = 0;
    radius.radius = 150.0;
    NeighbourSearch(set.samples, radius).find(x, y, z, found);
    const auto within = std::count_if(all.begin(), all.end(), [](const Neighbour& n) {
        return n.distanceSquared <= 150.0 * 150.0;
    });
    EXPECT_EQ(static_cast<std::ptrdiff_t>(found.size()), within);

    // Plain: the nearest 24 come from one or two boreholes; with at most 6 per borehole the
    // search goes on to four or more, still 24 in all.
    SearchOptions perWell;
    perWell.neighbours = 24;
    perWell.perBorehole = 6;
    NeighbourSearch(set.samples, perWell).find(x, y, z, found);
    ASSERT_EQ(found.size(), 24u);
    std::map<int, int> fromWell;
    for (const Neighbour& n : found) {
        ++fromWell[set.samples[n.index].well];
    }
    EXPECT_GE(fromWell.size(), 4u);
    for (const auto& [well, count] : fromWell) {
        EXPECT_LE(count, 6) << "well " << well;
    }

    // gstat's omax: of the nearest 24, at most 2 per octant.
    SearchOptions octants;
    octants.neighbours = 24;
    octants.perOctant = 2;
    NeighbourSearch(set.samples, octants).find(x, y, z, found);
    EXPECT_LE(found.size(), 16u);
    std::map<int, int> perOctant;
    for (const Neighbour& n : found) {
        EXPECT_LE(n.distanceSquared, all[23].distanceSquared);
        const Sample& s = set.samples[n.index];
        ++perOctant[(s.x > x) | (s.y > y) << 1 | (s.z > z) << 2];
    }
    for (const auto& [octant, count] : perOctant) {
        EXPECT_LE(count, 2) << "octant " << octant;
    }

    // Leaving one out.
    SearchOptions plain;
    plain.neighbours = 5;
    const NeighbourSearch search(set.samples, plain);
    const Sample& s = set.samples[100];
    search.find(s.x, s.y, s.z, found, 100);
    for (const Neighbour& n : found) {
        EXPECT_NE(n.index, 100u);
    }
}

TEST(Estimator, KrigingHonoursTheSamplesAndItsWeightsSumToOne) {
    const SampleSet set = boreholes(30, 10, 10.0);
    EstimatorOptions options;
    options.variogram = model();
    options.search.neighbours = 20;
    const NeighbourSearch search(set.samples, options.search);
    Estimator estimator(set.samples, search, options);
    for (std::size_t i : {0u, 57u, 299u}) {
        const Sample& s = set.samples[i];
        ASSERT_TRUE(estimator.weigh(s.x, s.y, s.z));
        EXPECT_NEAR(estimator.estimate(), s.value, 1e-9);  // an exact interpolator
        EXPECT_NEAR(estimator.variance(), 0.0, 1e-9);
    }
    ASSERT_TRUE(estimator.weigh(123.0, 456.0, -33.0));
    double total = 0.0;
    for (double w : estimator.weights()) {
        total += w;
    }
    EXPECT_NEAR(total, 1.0, 1e-12);
    EXPECT_GT(estimator.variance(), 0.0);
    EXPECT_LE(estimator.variance(), model().sill() + 1e-12);
}

TEST(Estimator, AReusedFactorisationGivesTheSameAnswerBitForBit) {
    const SampleSet set = boreholes(30, 10, 10.0);
    EstimatorOptions options;
    options.variogram = model();
    options.search.neighbours = 12;
    const NeighbourSearch search(set.samples, options.search);
    Estimator reusing(set.samples, search, options);
    for (int i = 0; i < 50; ++i) {
        const double x = 400.0 + 0.5 * i, y = 400.0, z = -30.0;
        ASSERT_TRUE(reusing.weigh(x, y, z));
        Estimator fresh(set.samples, search, options);
        ASSERT_TRUE(fresh.weigh(x, y, z));
        EXPECT_EQ(reusing.estimate(), fresh.estimate());
        EXPECT_EQ(reusing.variance(), fresh.variance());
    }
    EXPECT_GT(reusing.systemsReused(), 25u);  // neighbouring nodes share their neighbours
}

TEST(Estimator, SimpleKrigingFallsBackToTheMeanFarAway) {
    const SampleSet set = boreholes(10, 5, 10.0);
    EstimatorOptions options;
    options.method = Method::Simple;
    options.variogram = model();
    options.mean = 3.5;
    const NeighbourSearch search(set.samples, options.search);
    Estimator estimator(set.samples, search, options);
    ASSERT_TRUE(estimator.weigh(1e6, 1e6, 0.0));  // beyond every range
    EXPECT_NEAR(estimator.estimate(), 3.5, 1e-12);
    EXPECT_NEAR(estimator.variance(), model().sill(), 1e-12);
    options.variogram = Variogram({{ModelType::Linear, 1.0, 0.0, {}}});
    EXPECT_THROW(Estimator(set.samples, search, options), std::invalid_argument);
}

TEST(Estimator, NearlyCoincidentSamplesDoNotMakeTheSystemSingular) {
    // A Gaussian model without nugget and two samples a micrometre apart: the matrix is singular
    // to working precision. The estimate must still be a number between the samples' values.
    std::vector<Sample> samples = {
        {0, 0, 0, 1.0, -1}, {1e-6, 0, 0, 1.2, -1}, {50, 0, 0, 2.0, -1}, {0, 60, 0, 3.0, -1}};
    EstimatorOptions options;
    options.variogram = Variogram({{ModelType::Gaussian, 1.0, 100.0, {}}});
    const NeighbourSearch search(samples, options.search);
    Estimator estimator(samples, search, options);
    ASSERT_TRUE(estimator.weigh(10.0, 10.0, 0.0));
    EXPECT_TRUE(std::isfinite(estimator.estimate()));
    EXPECT_GT(estimator.estimate(), 0.5);
    EXPECT_LT(estimator.estimate(), 3.5);
    EXPECT_TRUE(std::isfinite(estimator.variance()));
}

TEST(Estimator, InverseDistanceWeightingReturnsASampleAtItsPlace) {
    std::vector<Sample> samples = {{0, 0, 0, 1.0, -1}, {10, 0, 0, 3.0, -1}};
    EstimatorOptions options;
    options.method = Method::Idw;
    options.power = 2.0;
    const NeighbourSearch search(samples, options.search);
    Estimator estimator(samples, search, options);
    ASSERT_TRUE(estimator.weigh(10, 0, 0));
    EXPECT_EQ(estimator.estimate(), 3.0);
    ASSERT_TRUE(estimator.weigh(2.5, 0, 0));  // weights 1/2.5^2 and 1/7.5^2: 9 to 1
    EXPECT_NEAR(estimator.estimate(), (9.0 * 1.0 + 1.0 * 3.0) / 10.0, 1e-12);
    EXPECT_TRUE(std::isnan(estimator.variance()));
}

GriddingOptions smallGrid() {
    GriddingOptions g;
    g.estimator.variogram = model();
    g.estimator.search.neighbours = 16;
    g.grid.count = {21, 17, 6};
    g.grid.first = {0.0, 0.0, -50.0};
    g.grid.last = {1000.0, 1000.0, 0.0};
    return g;
}

TEST(Gridding, EveryNodeGetsWhatTheEstimatorSaysThereWhateverTheThreads) {
    const SampleSet set = boreholes(30, 12, 5.0);
    GriddingOptions g = smallGrid();
    std::vector<std::vector<float>> results;
    for (unsigned threads : {1u, 2u, 3u}) {
        g.threads = threads;
        std::vector<float> estimate(g.grid.nodes(), -1.0f), variance(g.grid.nodes(), -1.0f);
        const GriddingStats stats = estimateGrid(
            set, g,
            [&](std::uint64_t first, std::size_t count, const std::vector<const float*>& v) {
                std::copy(v[0], v[0] + count,
                          estimate.begin() + static_cast<std::ptrdiff_t>(first));
                std::copy(v[1], v[1] + count,
                          variance.begin() + static_cast<std::ptrdiff_t>(first));
            });
        EXPECT_EQ(stats.nodes, g.grid.nodes());
        EXPECT_EQ(stats.systemsSolved + stats.systemsReused, g.grid.nodes());
        results.push_back(estimate);
        if (threads == 1) {
            const NeighbourSearch search(set.samples, g.estimator.search);
            Estimator estimator(set.samples, search, g.estimator);
            for (std::int64_t node : {0L, 20L, 21L * 17L * 3L + 5L, 21L * 17L * 6L - 1L}) {
                const std::int64_t i = node % 21, j = node / 21 % 17, k = node / (21 * 17);
                ASSERT_TRUE(estimator.weigh(g.grid.at(0, i), g.grid.at(1, j), g.grid.at(2, k)));
                EXPECT_EQ(estimate[node], static_cast<float>(estimator.estimate())) << node;
                EXPECT_EQ(variance[node], static_cast<float>(estimator.variance())) << node;
            }
        }
    }
    EXPECT_EQ(results[0], results[1]);
    EXPECT_EQ(results[0], results[2]);
}

TEST(Gridding, NodesBeyondTheSearchRadiusHoldNaNAndAreCounted) {
    const SampleSet set = boreholes(3, 5, 5.0);
    GriddingOptions g = smallGrid();
    g.estimator.search.radius = 100.0;
    std::uint64_t nans = 0;
    const GriddingStats stats = estimateGrid(
        set, g, [&](std::uint64_t, std::size_t count, const std::vector<const float*>& v) {
            nans += static_cast<std::uint64_t>(
                std::count_if(v[0], v[0] + count, [](float f) { return std::isnan(f); }));
        });
    EXPECT_GT(stats.unestimated, 0u);
    EXPECT_EQ(stats.unestimated, nans);
}

TEST(Gridding, BadOptionsAreRefusedBeforeAnyWork) {
    const SampleSet set = boreholes(3, 5, 5.0);
    GriddingOptions g = smallGrid();
    const GridSink none = [](std::uint64_t, std::size_t, const std::vector<const float*>&) {};
    g.grid.count[1] = 0;
    EXPECT_THROW(estimateGrid(set, g, none), std::invalid_argument);
    g = smallGrid();
    g.grid.last[0] = g.grid.first[0];
    EXPECT_THROW(estimateGrid(set, g, none), std::invalid_argument);
    g = smallGrid();
    g.estimator.method = Method::Indicator;  // values, not formations
    EXPECT_THROW(estimateGrid(set, g, none), std::invalid_argument);
    g = smallGrid();
    EXPECT_THROW(estimateGrid(SampleSet{}, g, none), std::invalid_argument);
}

TEST(KrigeToWorkArea, TheWorkAreaHoldsTheEstimateAndVarianceWhereTheyLie) {
    test::TempDir dir;
    const SampleSet set = boreholes(30, 12, 5.0);
    KrigeOptions options;
    options.gridding = smallGrid();
    const KrigeResult result = krigeToWorkArea(set, (dir / "kriged").string(), options);
    const volume::OpenWorkArea area = volume::openWorkArea(result.path);
    EXPECT_EQ(area.manifest.kind, workarea::WorkAreaKind::Kriged);
    EXPECT_EQ(area.manifest.dims(), (std::array<std::int64_t, 3>{21, 17, 6}));
    EXPECT_EQ(area.manifest.volume.axes, (std::array<std::string, 3>{"x", "y", "z"}));
    EXPECT_DOUBLE_EQ(area.manifest.grid[0].step, 50.0);
    EXPECT_DOUBLE_EQ(area.manifest.grid[2].first, -50.0);
    ASSERT_EQ(area.arrays.size(), 1u);
    EXPECT_EQ(area.arrays[0].first, "variance");
    const NeighbourSearch search(set.samples, options.gridding.estimator.search);
    Estimator estimator(set.samples, search, options.gridding.estimator);
    ASSERT_TRUE(estimator.weigh(250.0, 500.0, -20.0));  // node (5, 8, 3)
    EXPECT_EQ(area.volume.at(5, 8, 3), static_cast<float>(estimator.estimate()));
    EXPECT_EQ(area.arrays[0].second.at(5, 8, 3), static_cast<float>(estimator.variance()));
    EXPECT_GT(area.manifest.statistics.max, area.manifest.statistics.min);
    EXPECT_EQ(area.manifest.statistics.samples, 21u * 17u * 6u);
}

TEST(KrigeToWorkArea, ACancelLeavesNothingBehind) {
    test::TempDir dir;
    const SampleSet set = boreholes(30, 12, 5.0);
    KrigeOptions options;
    options.gridding = smallGrid();
    options.gridding.grid.count = {200, 200, 20};
    const fs::path target = dir / "kriged";
    EXPECT_THROW(krigeToWorkArea(set, target.string(), options,
                                 [](const GriddingProgress&) { return false; }),
                 KrigingCancelled);
    EXPECT_FALSE(fs::exists(target));
    EXPECT_TRUE(fs::is_empty(dir.path()));  // no temporary folder either
}

TEST(KrigeToWorkArea, AnExistingFolderIsNotReplaced) {
    test::TempDir dir;
    const SampleSet set = boreholes(5, 5, 5.0);
    fs::create_directory(dir / "taken");
    test::writeFile(dir / "taken" / "notes.txt", {'h', 'i'});
    KrigeOptions options;
    options.gridding = smallGrid();
    EXPECT_THROW(krigeToWorkArea(set, (dir / "taken").string(), options), workarea::WorkAreaError);
    EXPECT_TRUE(fs::exists(dir / "taken" / "notes.txt"));
}

TEST(KrigeToWorkArea, IndicatorKrigingKeepsTheMostProbableFormationAndItsProbability) {
    test::TempDir dir;
    // Two formations in layers: code 1 above -25 m, 2 below.
    SampleSet set = boreholes(30, 12, 5.0);
    set.formations = {{1, "upper", ""}, {2, "lower", ""}};
    for (Sample& s : set.samples) {
        s.value = s.z > -25.0 ? 1.0 : 2.0;
    }
    KrigeOptions options;
    options.gridding = smallGrid();
    options.gridding.estimator.method = Method::Indicator;
    options.gridding.estimator.variogram =
        Variogram({{ModelType::Nugget, 0.01, 0.0, {}},
                   {ModelType::Spherical, 0.25, 400.0, {0.0, 0.0, 0.0, 1.0, 0.1}}});
    const KrigeResult result = krigeToWorkArea(set, (dir / "facies").string(), options);
    const volume::OpenWorkArea area = volume::openWorkArea(result.path);
    ASSERT_EQ(area.arrays.size(), 1u);
    EXPECT_EQ(area.arrays[0].first, "probability");
    ASSERT_EQ(area.manifest.formations.size(), 2u);
    EXPECT_EQ(area.manifest.formations[1].name, "lower");
    for (std::int64_t k = 0; k < 6; ++k) {
        const float code = area.volume.at(10, 8, k);
        const float p = area.arrays[0].second.at(10, 8, k);
        EXPECT_EQ(code, options.gridding.grid.at(2, k) > -25.0 ? 1.0f : 2.0f) << "z index " << k;
        EXPECT_GE(p, 0.5f);
        EXPECT_LE(p, 1.0f);
    }
}

}  // namespace
}  // namespace seisview::borehole
