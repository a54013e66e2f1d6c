// The sample variogram and the model fit against R gstat 2.1: meuse (from R's sp package, written
// by the borehole_export_meuse fixture) and synthetic data with known answers.

#include "seisview/borehole/VariogramFit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "TestSupport.h"

#ifndef SEISVIEW_MEUSE_DIR
#define SEISVIEW_MEUSE_DIR ""
#endif
#ifndef SEISVIEW_HAVE_RSCRIPT
#define SEISVIEW_HAVE_RSCRIPT 0
#endif

namespace {

using namespace seisview::borehole;
namespace fs = std::filesystem;

fs::path meuseFile(const std::string& name) {
    return fs::path(SEISVIEW_MEUSE_DIR) / name;
}

// The fixture's output is missing: skipped with the reason, failed when CI is set (CI installs R).
void requireMeuse(const fs::path& path, bool& present) {
    present = fs::exists(path);
    if (present) {
        return;
    }
    const std::string why =
        SEISVIEW_HAVE_RSCRIPT
            ? "Rscript did not write " + path.string() +
                  " (R packages sp and gstat needed; run ctest so the borehole_export_meuse "
                  "fixture runs)"
            : "Rscript not found when configuring: cannot write " + path.string() +
                  " (install R with packages sp and gstat)";
    if (std::getenv("CI") != nullptr) {
        ADD_FAILURE() << why;
    } else {
        GTEST_SKIP() << why;
    }
}

#define REQUIRE_MEUSE(path)             \
    do {                                \
        bool present_ = false;          \
        requireMeuse((path), present_); \
        if (!present_) {                \
            return;                     \
        }                               \
    } while (false)

// A CSV with a header, as rows of fields.
std::vector<std::vector<std::string>> readCsv(const fs::path& path) {
    std::ifstream in(path);
    std::vector<std::vector<std::string>> rows;
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        if (line.empty()) {
            continue;
        }
        std::vector<std::string> fields;
        std::stringstream ss(line);
        std::string field;
        while (std::getline(ss, field, ',')) {
            if (field.size() >= 2 && field.front() == '"' && field.back() == '"') {
                field = field.substr(1, field.size() - 2);
            }
            fields.push_back(field);
        }
        rows.push_back(fields);
    }
    return rows;
}

// log(zinc) at the meuse points, as gstat's vignette uses them.
std::vector<Sample> meuseLogZinc() {
    std::vector<Sample> samples;
    for (const auto& row : readCsv(meuseFile("meuse.csv"))) {
        Sample s;
        s.x = std::stod(row.at(0));
        s.y = std::stod(row.at(1));
        s.value = std::log(std::stod(row.at(2)));
        samples.push_back(s);
    }
    return samples;
}

Variogram nuggetPlus(ModelType type, double psill, double range, double nugget) {
    Structure n;
    n.type = ModelType::Nugget;
    n.partialSill = nugget;
    n.range = 0.0;
    Structure s;
    s.type = type;
    s.partialSill = psill;
    s.range = range;
    return Variogram({n, s});
}

// Bins whose semivariances are the model's exactly, at lags `from`, `from + step`, ...
std::vector<VariogramBin> exactBins(const Variogram& model, double from, double step, int count) {
    std::vector<VariogramBin> bins;
    for (int i = 0; i < count; ++i) {
        VariogramBin b;
        b.distance = from + step * i;
        b.semivariance = model.semivarianceAt(b.distance);
        b.pairs = 50 + 7 * static_cast<std::uint64_t>(i % 5);
        bins.push_back(b);
    }
    return bins;
}

double relative(double a, double b) {
    return std::abs(a - b) / std::abs(b);
}

TEST(VariogramFit, ExperimentalFollowsGstatBinBoundaries) {
    // Integer lags on a line, two pairs at lag 0; R: variogram(z ~ 1, d, cutoff = 4, width = 1)
    // gives np 7 6 5 1, dist 0.7142857143 2 3 4, gamma 5.071428571 4.083333333 6.3 2: bins are
    // (k w, (k + 1) w], lag 0 in the first, and the cutoff inclusive.
    const std::vector<double> xs{0, 0, 1, 2, 3, 3, 5};
    const std::vector<double> zs{1, 2, 4, 3, 7, 1, 2};
    std::vector<Sample> samples;
    for (std::size_t i = 0; i < xs.size(); ++i) {
        Sample s;
        s.x = xs[i];
        s.value = zs[i];
        samples.push_back(s);
    }
    ExperimentalOptions options;
    options.cutoff = 4.0;
    options.width = 1.0;
    auto bins = experimentalVariogram(samples, options);
    ASSERT_EQ(bins.size(), 4U);
    const std::uint64_t np[] = {7, 6, 5, 1};
    const double dist[] = {5.0 / 7.0, 2.0, 3.0, 4.0};
    const double gamma[] = {71.0 / 14.0, 49.0 / 12.0, 6.3, 2.0};
    for (std::size_t i = 0; i < bins.size(); ++i) {
        EXPECT_EQ(bins[i].pairs, np[i]) << i;
        EXPECT_NEAR(bins[i].distance, dist[i], 1e-12) << i;
        EXPECT_NEAR(bins[i].semivariance, gamma[i], 1e-12) << i;
    }
    options.cutoff = 3.5;  // R: the lag-4 pair is beyond it, the same three bins before
    bins = experimentalVariogram(samples, options);
    ASSERT_EQ(bins.size(), 3U);
    EXPECT_EQ(bins[2].pairs, 5U);
    options.cutoff = 3.0;
    EXPECT_EQ(experimentalVariogram(samples, options).size(), 3U);

    // The defaults, a third of the diagonal (5 / 3) in 15 bins: R gives the two lag-0 pairs
    // (gamma 9.25) and five at lag 1 (gamma 3.4).
    bins = experimentalVariogram(samples);
    ASSERT_EQ(bins.size(), 2U);
    EXPECT_EQ(bins[0].pairs, 2U);
    EXPECT_EQ(bins[0].distance, 0.0);
    EXPECT_NEAR(bins[0].semivariance, 9.25, 1e-12);
    EXPECT_EQ(bins[1].pairs, 5U);
    EXPECT_NEAR(bins[1].distance, 1.0, 1e-12);
    EXPECT_NEAR(bins[1].semivariance, 3.4, 1e-12);
}

TEST(VariogramFit, ExperimentalMatchesGstatOnMeuse) {
    const fs::path reference = meuseFile("meuse_variogram.csv");
    REQUIRE_MEUSE(meuseFile("meuse.csv"));
    REQUIRE_MEUSE(reference);
    const auto bins = experimentalVariogram(meuseLogZinc());
    const auto rows = readCsv(reference);
    ASSERT_EQ(rows.size(), 15U);
    ASSERT_EQ(bins.size(), rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        EXPECT_EQ(bins[i].pairs, std::stoull(rows[i].at(0))) << i;
        EXPECT_LT(relative(bins[i].distance, std::stod(rows[i].at(1))), 1e-12) << i;
        EXPECT_LT(relative(bins[i].semivariance, std::stod(rows[i].at(2))), 1e-12) << i;
    }
}

TEST(VariogramFit, MeuseFitMatchesGstatReference) {
    const fs::path golden =
        seisview::test::sharedData() / "borehole" / "gstat-reference" / "meuse_lzn_fit.csv";
    SEISVIEW_REQUIRE_SHARED(golden);
    REQUIRE_MEUSE(meuseFile("meuse.csv"));
    const auto rows = readCsv(golden);  // Nug psill; Sph psill, range
    ASSERT_EQ(rows.size(), 2U);
    const double nugget = std::stod(rows[0].at(1));
    const double psill = std::stod(rows[1].at(1));
    const double range = std::stod(rows[1].at(2));

    // fit.variogram(variogram(log(zinc) ~ 1, meuse), vgm(1, "Sph", 900, 1))
    const FitResult fit = fitVariogram(experimentalVariogram(meuseLogZinc()),
                                       nuggetPlus(ModelType::Spherical, 1.0, 900.0, 1.0));
    ASSERT_EQ(fit.model.structures().size(), 2U);
    EXPECT_TRUE(fit.converged);
    EXPECT_EQ(fit.model.structures()[0].type, ModelType::Nugget);
    EXPECT_EQ(fit.model.structures()[1].type, ModelType::Spherical);
    EXPECT_LT(relative(fit.model.structures()[0].partialSill, nugget), 1e-4);
    EXPECT_LT(relative(fit.model.structures()[1].partialSill, psill), 1e-4);
    EXPECT_LT(relative(fit.model.structures()[1].range, range), 1e-4);
    // gstat's Levenberg-Marquardt stops a little short of the minimum (SSErr 9.0111944e-6).
    EXPECT_LE(fit.weightedSquares, 9.01119439892861e-06 * (1.0 + 1e-12));
    EXPECT_LT(relative(fit.weightedSquares, 9.01119439892861e-06), 1e-6);
}

TEST(VariogramFit, MeuseFitsMatchGstatForEachWeighting) {
    const fs::path reference = meuseFile("meuse_fits.csv");
    REQUIRE_MEUSE(meuseFile("meuse.csv"));
    REQUIRE_MEUSE(reference);
    const auto bins = experimentalVariogram(meuseLogZinc());
    const auto rows =
        readCsv(reference);  // model, method, start_range, nugget, psill, range, sserr
    ASSERT_EQ(rows.size(), 6U);
    for (const auto& row : rows) {
        const ModelType type = parseModelType(row.at(0));
        const int method = std::stoi(row.at(1));
        const FitWeights weights = method == 7   ? FitWeights::PairsOverDistanceSquared
                                   : method == 1 ? FitWeights::Pairs
                                                 : FitWeights::Ordinary;
        const FitResult fit =
            fitVariogram(bins, nuggetPlus(type, 1.0, std::stod(row.at(2)), 1.0), weights);
        SCOPED_TRACE(row.at(0) + " fit.method " + row.at(1));
        const double nugget = std::stod(row.at(3));
        const double sserr = std::stod(row.at(6));
        EXPECT_TRUE(fit.converged);
        // An exponential wants a negative nugget here: gstat and the NNLS both pin it at 0.
        if (nugget == 0.0) {
            EXPECT_EQ(fit.model.structures()[0].partialSill, 0.0);
        } else {
            EXPECT_LT(relative(fit.model.structures()[0].partialSill, nugget), 2e-4);
        }
        // gstat stops where a step gains less than 1e-6 of SSErr: its Sph ranges lie within 3e-5
        // of the minimum, its Exp ranges (flatter valleys) within 2e-4.
        const double tolerance = type == ModelType::Spherical ? 1e-4 : 3e-4;
        EXPECT_LT(relative(fit.model.structures()[1].partialSill, std::stod(row.at(4))), tolerance);
        EXPECT_LT(relative(fit.model.structures()[1].range, std::stod(row.at(5))), tolerance);
        EXPECT_LE(fit.weightedSquares, sserr * (1.0 + 1e-12));
        EXPECT_LT(relative(fit.weightedSquares, sserr), 1e-6);
    }
}

TEST(VariogramFit, RecoversSphericalFromExactSemivariances) {
    const Variogram truth = nuggetPlus(ModelType::Spherical, 1.3, 150.0, 0.2);
    const auto bins = exactBins(truth, 10.0, 20.0, 15);
    for (const FitWeights weights :
         {FitWeights::PairsOverDistanceSquared, FitWeights::Pairs, FitWeights::Ordinary}) {
        const FitResult fit =
            fitVariogram(bins, nuggetPlus(ModelType::Spherical, 1.0, 80.0, 0.5), weights);
        EXPECT_TRUE(fit.converged);
        EXPECT_NEAR(fit.model.structures()[0].partialSill, 0.2, 1e-7);
        EXPECT_NEAR(fit.model.structures()[1].partialSill, 1.3, 1e-7);
        EXPECT_NEAR(fit.model.structures()[1].range, 150.0, 1e-5);
        EXPECT_LT(fit.weightedSquares, 1e-16);
    }
}

TEST(VariogramFit, RecoversExponentialWithNugget) {
    const Variogram truth = nuggetPlus(ModelType::Exponential, 2.0, 40.0, 0.5);
    const FitResult fit = fitVariogram(exactBins(truth, 5.0, 12.5, 16),
                                       nuggetPlus(ModelType::Exponential, 1.0, 100.0, 0.1));
    EXPECT_TRUE(fit.converged);
    EXPECT_NEAR(fit.model.nugget(), 0.5, 1e-7);
    EXPECT_NEAR(fit.model.structures()[1].partialSill, 2.0, 1e-7);
    EXPECT_NEAR(fit.model.structures()[1].range, 40.0, 1e-5);
}

TEST(VariogramFit, RecoversNestedSphericals) {
    Structure nugget;
    nugget.type = ModelType::Nugget;
    nugget.partialSill = 0.1;
    nugget.range = 0.0;
    Structure shortRange;
    shortRange.partialSill = 0.6;
    shortRange.range = 60.0;
    Structure longRange;
    longRange.partialSill = 1.0;
    longRange.range = 400.0;
    const auto bins = exactBins(Variogram({nugget, shortRange, longRange}), 8.0, 16.0, 30);
    shortRange.range = 100.0;
    longRange.range = 250.0;
    const FitResult fit = fitVariogram(bins, Variogram({nugget, shortRange, longRange}));
    ASSERT_EQ(fit.model.structures().size(), 3U);
    EXPECT_TRUE(fit.converged);
    EXPECT_NEAR(fit.model.structures()[0].partialSill, 0.1, 1e-5);
    EXPECT_NEAR(fit.model.structures()[1].partialSill, 0.6, 1e-5);
    EXPECT_NEAR(fit.model.structures()[1].range, 60.0, 1e-3);
    EXPECT_NEAR(fit.model.structures()[2].partialSill, 1.0, 1e-5);
    EXPECT_NEAR(fit.model.structures()[2].range, 400.0, 1e-3);
}

TEST(VariogramFit, FewerBinsThanParametersThrows) {
    const Variogram initial = nuggetPlus(ModelType::Spherical, 1.0, 100.0, 0.1);  // 3 parameters
    const auto bins = exactBins(initial, 10.0, 30.0, 3);
    EXPECT_THROW(fitVariogram({bins[0], bins[1]}, initial), std::invalid_argument);
    EXPECT_THROW(fitVariogram({}, initial), std::invalid_argument);
    EXPECT_NO_THROW(fitVariogram(bins, initial));
}

TEST(VariogramFit, FewerThanTwoSamplesThrows) {
    EXPECT_THROW(experimentalVariogram({}), std::invalid_argument);
    EXPECT_THROW(experimentalVariogram({Sample{}}), std::invalid_argument);
}

TEST(VariogramFit, AnisotropyMeasuresVerticalLagsInMajorUnits) {
    // The major axis east (azimuth 90), the minor horizontal range half, the vertical a tenth:
    // 2 m down counts as 20 m east, 10 m north as 20 m east.
    ExperimentalOptions options;
    options.anisotropy.azimuthDeg = 90.0;
    options.anisotropy.ratioMinor = 0.5;
    options.anisotropy.ratioVertical = 0.1;
    options.cutoff = 100.0;
    options.width = 5.0;
    Sample a, b, c, d;
    b.z = -2.0;
    b.value = 1.0;
    c.x = 20.0;
    c.value = 3.0;
    d.y = 10.0;
    d.value = 2.0;
    auto bins = experimentalVariogram({a, b}, options);
    ASSERT_EQ(bins.size(), 1U);
    EXPECT_NEAR(bins[0].distance, 20.0, 1e-12);
    bins = experimentalVariogram({a, b, c, d}, options);
    ASSERT_FALSE(bins.empty());
    EXPECT_EQ(bins[0].pairs, 3U);  // a-b, a-c, a-d all at 20
    EXPECT_NEAR(bins[0].distance, 20.0, 1e-12);

    // gstat's rotated case: variogramLine(vgm(1, "Lin", 0, anis = c(30, 20, 10, 0.5, 0.25)),
    // dir = ...) at unit lags along x, y, z and (0.3, -0.7, 0.2) / |.|.
    options.anisotropy = Anisotropy{30.0, 20.0, 10.0, 0.5, 0.25};
    const double lags[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.3, -0.7, 0.2}};
    const double gstat[4] = {1.82801355955113, 1.93198075521606, 3.73173107117488,
                             2.68298466509332};
    for (int i = 0; i < 4; ++i) {
        const double norm =
            std::sqrt(lags[i][0] * lags[i][0] + lags[i][1] * lags[i][1] + lags[i][2] * lags[i][2]);
        Sample p, q;
        q.x = 10.0 * lags[i][0] / norm;
        q.y = 10.0 * lags[i][1] / norm;
        q.z = 10.0 * lags[i][2] / norm;
        bins = experimentalVariogram({p, q}, options);
        ASSERT_EQ(bins.size(), 1U);
        EXPECT_NEAR(bins[0].distance, 10.0 * gstat[i], 1e-10) << i;
    }
}

TEST(VariogramFit, ThinsToAReproducibleSubset) {
    std::vector<Sample> samples;
    for (int i = 0; i < 300; ++i) {
        Sample s;
        s.x = i % 20;
        s.y = i / 20;
        s.value = std::sin(0.37 * i);
        samples.push_back(s);
    }
    ExperimentalOptions options;
    options.maxSamples = 100;
    options.cutoff = 1000.0;  // every pair
    options.width = 1000.0;
    const auto bins = experimentalVariogram(samples, options);
    ASSERT_EQ(bins.size(), 1U);
    EXPECT_EQ(bins[0].pairs, 100U * 99U / 2U);
    const auto again = experimentalVariogram(samples, options);
    EXPECT_EQ(again[0].semivariance, bins[0].semivariance);
    options.maxSamples = 0;
    EXPECT_EQ(experimentalVariogram(samples, options)[0].pairs, 300U * 299U / 2U);
}

}  // namespace
