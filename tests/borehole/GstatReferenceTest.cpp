// seisview's kriging against the answers R gstat 2.1 computed on the shared data
// (../shared/data/borehole/gstat-reference, made by make_golden.R there). Every model and option
// below is the one make_golden.R used; where a convention differs it is said and converted.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "TestSupport.h"
#include "seisview/borehole/Kriging.h"

namespace seisview::borehole {
namespace {

namespace fs = std::filesystem;

fs::path reference(const std::string& name) {
    return test::sharedData() / "borehole" / "gstat-reference" / name;
}

// A CSV as R's write.csv writes it: a quoted header, numbers, quoted strings.
struct Table {
    std::map<std::string, std::size_t> column;
    std::vector<std::vector<std::string>> rows;

    double number(std::size_t row, const std::string& name) const {
        return std::stod(rows.at(row).at(column.at(name)));
    }
};

std::string unquote(std::string field) {
    if (field.size() >= 2 && field.front() == '"' && field.back() == '"') {
        field = field.substr(1, field.size() - 2);
    }
    return field;
}

Table readTable(const fs::path& path, char separator = ',') {
    std::ifstream in(path);
    Table table;
    std::string line;
    bool header = true;
    while (std::getline(in, line)) {
        std::vector<std::string> fields;
        if (separator == ' ') {
            std::istringstream words(line);
            std::string word;
            while (words >> word) {
                fields.push_back(word);
            }
        } else {
            std::istringstream cells(line);
            std::string cell;
            while (std::getline(cells, cell, separator)) {
                fields.push_back(unquote(cell));
            }
        }
        if (fields.empty()) {
            continue;
        }
        if (header) {
            for (std::size_t i = 0; i < fields.size(); ++i) {
                table.column[fields[i]] = i;
            }
            header = false;
        } else {
            table.rows.push_back(fields);
        }
    }
    return table;
}

std::vector<Sample> samplesOf(const Table& t, const std::string& x, const std::string& y,
                              const std::string& z, const std::string& value) {
    std::vector<Sample> samples;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
        samples.push_back({t.number(r, x), t.number(r, y), t.number(r, z), t.number(r, value), -1});
    }
    return samples;
}

// make_golden.R's model for the formation codes: vgm(psill = 4, "Sph", range = 15000,
// nugget = 0.1, anis = c(0, 0, 0, 1, 0.05)): horizontal range 15 km, vertical 750 m.
Variogram kimModel(double psill = 4.0, double nugget = 0.1) {
    const Anisotropy strata{0.0, 0.0, 0.0, 1.0, 0.05};
    return Variogram(
        {{ModelType::Nugget, nugget, 0.0, {}}, {ModelType::Spherical, psill, 15000.0, strata}});
}

struct Estimates {
    std::vector<double> value;
    std::vector<double> variance;
};

Estimates estimateAt(const std::vector<Sample>& samples, const Table& nodes,
                     const EstimatorOptions& options) {
    const NeighbourSearch search(samples, options.search);
    Estimator estimator(samples, search, options);
    Estimates e;
    for (std::size_t r = 0; r < nodes.rows.size(); ++r) {
        const bool found =
            estimator.weigh(nodes.number(r, "x"), nodes.number(r, "y"), nodes.number(r, "z"));
        e.value.push_back(found ? estimator.estimate() : NAN);
        e.variance.push_back(found ? estimator.variance() : NAN);
    }
    return e;
}

// |a - b| within `relative` of |b| (absolute near zero).
::testing::AssertionResult close(double actual, double expected, double relative) {
    if (std::abs(actual - expected) <= relative * std::max(std::abs(expected), 1.0)) {
        return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << actual << " vs gstat's " << expected;
}

TEST(GstatReference, Kt3dOrdinaryKrigingWithALinearVariogram) {
    const fs::path data = test::sharedData() / "borehole" / "pykrige_kt3d" / "test3d_data.txt";
    const fs::path answer = reference("kt3d_vs_gstat_ok3d.csv");
    SEISVIEW_REQUIRE_SHARED(data);
    SEISVIEW_REQUIRE_SHARED(answer);
    const Table points = readTable(data, ' ');
    const Table expected = readTable(answer);
    ASSERT_EQ(points.rows.size(), 10u);
    ASSERT_EQ(expected.rows.size(), 1000u);
    // vgm(1, "Lin", 0, 0.1): gstat's linear model with range 0 is a slope of 1 per unit, plus
    // the nugget 0.1; unbounded, so kriged through its pseudo-covariance. Global neighbourhood.
    EstimatorOptions options;
    options.variogram =
        Variogram({{ModelType::Nugget, 0.1, 0.0, {}}, {ModelType::Linear, 1.0, 0.0, {}}});
    const std::vector<Sample> samples = samplesOf(points, "X", "Y", "Z", "VAR");
    const NeighbourSearch search(samples, options.search);
    Estimator estimator(samples, search, options);
    double worstKt3d = 0.0;
    for (std::size_t r = 0; r < expected.rows.size(); ++r) {
        ASSERT_TRUE(estimator.weigh(expected.number(r, "X"), expected.number(r, "Y"),
                                    expected.number(r, "Z")));
        EXPECT_TRUE(close(estimator.estimate(), expected.number(r, "gstat_pred"), 1e-9)) << r;
        EXPECT_TRUE(close(estimator.variance(), expected.number(r, "gstat_var"), 1e-9)) << r;
        // KT3D printed three decimals: within 1e-3 of its answer (half a unit of the last digit,
        // plus KT3D's single precision).
        worstKt3d =
            std::max({worstKt3d, std::abs(estimator.estimate() - expected.number(r, "kt3d_pred")),
                      std::abs(estimator.variance() - expected.number(r, "kt3d_var"))});
    }
    EXPECT_LE(worstKt3d, 1e-3);
}

class KimGrid : public ::testing::Test {
  protected:
    void SetUp() override {
        const fs::path samplesFile = reference("kim_samples_50m.csv");
        const fs::path gridFile = reference("kim_ok_sk_idw_9x9x9.csv");
        SEISVIEW_REQUIRE_SHARED(samplesFile);
        SEISVIEW_REQUIRE_SHARED(gridFile);
        samples = samplesOf(readTable(samplesFile), "x", "y", "z", "code");
        grid = readTable(gridFile);
        ready = samples.size() == 4355 && grid.rows.size() == 729;
        ASSERT_TRUE(ready) << samples.size() << " samples, " << grid.rows.size() << " nodes";
    }
    std::vector<Sample> samples;
    Table grid;
    bool ready = false;
};

TEST_F(KimGrid, OrdinaryKrigingWithTheNearest24AndItsVariance) {
    if (!ready)
        return;
    EstimatorOptions options;
    options.variogram = kimModel();
    options.search.neighbours = 24;  // nmax = 24: the nearest by plain distance, as gstat
    const Estimates e = estimateAt(samples, grid, options);
    for (std::size_t r = 0; r < grid.rows.size(); ++r) {
        EXPECT_TRUE(close(e.value[r], grid.number(r, "ok_pred"), 1e-6)) << "node " << r;
        EXPECT_TRUE(close(e.variance[r], grid.number(r, "ok_var"), 1e-6)) << "node " << r;
    }
}

TEST_F(KimGrid, SimpleKrigingAboutTheSampleMean) {
    if (!ready)
        return;
    double mean = 0.0;
    for (const Sample& s : samples) {
        mean += s.value;
    }
    EstimatorOptions options;
    options.method = Method::Simple;
    options.variogram = kimModel();
    options.mean = mean / static_cast<double>(samples.size());  // beta = mean(pts$code)
    options.search.neighbours = 24;
    const Estimates e = estimateAt(samples, grid, options);
    for (std::size_t r = 0; r < grid.rows.size(); ++r) {
        EXPECT_TRUE(close(e.value[r], grid.number(r, "sk_pred"), 1e-6)) << "node " << r;
    }
}

TEST_F(KimGrid, InverseDistanceWeightingOfPowerTwo) {
    if (!ready)
        return;
    EstimatorOptions options;
    options.method = Method::Idw;
    options.power = 2.0;
    options.search.neighbours = 24;
    const Estimates e = estimateAt(samples, grid, options);
    for (std::size_t r = 0; r < grid.rows.size(); ++r) {
        EXPECT_TRUE(close(e.value[r], grid.number(r, "idw_pred"), 1e-6)) << "node " << r;
    }
}

TEST_F(KimGrid, OctantSearchWithinARadius) {
    if (!ready)
        return;
    EstimatorOptions options;
    options.variogram = kimModel();
    options.search.neighbours = 24;
    options.search.radius = 20000.0;  // maxdist
    options.search.perOctant = 3;     // omax
    const Estimates e = estimateAt(samples, grid, options);
    std::size_t missing = 0;
    for (std::size_t r = 0; r < grid.rows.size(); ++r) {
        const std::string& expected = grid.rows[r][grid.column.at("ok_octant_pred")];
        if (expected == "NA") {  // gstat: no sample within maxdist
            EXPECT_TRUE(std::isnan(e.value[r])) << "node " << r;
            ++missing;
            continue;
        }
        EXPECT_TRUE(close(e.value[r], std::stod(expected), 1e-6)) << "node " << r;
    }
    RecordProperty("nodes_without_samples", static_cast<int>(missing));
}

TEST_F(KimGrid, IndicatorKrigingKeepsTheMostProbableFormation) {
    if (!ready)
        return;
    const fs::path ikFile = reference("kim_ik_argmax_9x9x9.csv");
    SEISVIEW_REQUIRE_SHARED(ikFile);
    const Table ik = readTable(ikFile);
    ASSERT_EQ(ik.rows.size(), grid.rows.size());
    std::size_t formations = 0;
    for (const Sample& s : samples) {
        formations = std::max(formations, static_cast<std::size_t>(s.value));
    }
    EstimatorOptions options;
    options.method = Method::Indicator;
    // make_golden.R: vgm(0.2, "Sph", 15000, 0.01, anis = c(0, 0, 0, 1, 0.05)) for every indicator.
    options.variogram = kimModel(0.2, 0.01);
    options.search.neighbours = 24;
    const NeighbourSearch search(samples, options.search);
    Estimator estimator(samples, search, options);
    std::vector<double> probabilities;
    std::size_t agree = 0;
    std::size_t roundedAgree = 0;
    for (std::size_t r = 0; r < ik.rows.size(); ++r) {
        ASSERT_TRUE(estimator.weigh(ik.number(r, "x"), ik.number(r, "y"), ik.number(r, "z")));
        const std::size_t best = indicatorProbabilities(
            samples, estimator.neighbours(), estimator.weights(), formations, probabilities);
        double total = 0.0;
        for (double p : probabilities) {
            EXPECT_GE(p, 0.0);
            EXPECT_LE(p, 1.0);
            total += p;
        }
        EXPECT_NEAR(total, 1.0, 1e-12);
        agree += static_cast<double>(best + 1) == ik.number(r, "ik_code");
        roundedAgree += ik.number(r, "ik_code") == ik.number(r, "ok_code");
    }
    EXPECT_EQ(agree, ik.rows.size());
    // Why indicator kriging: rounding an ordinary-kriged code invents formations between two
    // that touch, so the two answers differ at a good share of the nodes.
    EXPECT_LT(roundedAgree, ik.rows.size());
}

TEST(GstatReference, LeaveOneOutCrossValidationOn300Samples) {
    const fs::path cvFile = reference("kim_cv300.csv");
    SEISVIEW_REQUIRE_SHARED(cvFile);
    const Table cv = readTable(cvFile);
    ASSERT_EQ(cv.rows.size(), 300u);
    // krige.cv on the subset alone: each sample predicted from the other 299.
    const std::vector<Sample> subset = samplesOf(cv, "x", "y", "z", "observed");
    EstimatorOptions options;
    options.variogram = kimModel();
    options.search.neighbours = 24;
    const std::vector<CrossValidation> results = crossValidate(subset, options);
    ASSERT_EQ(results.size(), 300u);
    double squares = 0.0;
    for (std::size_t r = 0; r < results.size(); ++r) {
        EXPECT_TRUE(close(results[r].predicted, cv.number(r, "var1.pred"), 1e-6)) << r;
        EXPECT_TRUE(close(results[r].variance, cv.number(r, "var1.var"), 1e-6)) << r;
        EXPECT_NEAR(results[r].residual(), cv.number(r, "residual"), 1e-6);
        squares += results[r].residual() * results[r].residual();
    }
    EXPECT_GT(std::sqrt(squares / 300.0), 0.0);
}

}  // namespace
}  // namespace seisview::borehole
