#pragma once
// One node's estimate from its neighbours: ordinary and simple kriging (with the kriging
// variance), indicator kriging's weights, and inverse distance weighting.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "seisview/borehole/Neighbours.h"
#include "seisview/borehole/Samples.h"
#include "seisview/borehole/Variogram.h"

namespace seisview::borehole {

enum class Method { Ordinary, Simple, Indicator, Idw };

const char* methodName(Method method);  // "ordinary", "simple", "indicator", "idw"
/// Throws std::invalid_argument naming the word.
Method parseMethod(const std::string& name);

struct EstimatorOptions {
    Method method = Method::Ordinary;
    Variogram variogram;  // kriging; for indicator kriging, the indicators' variogram
    double mean = 0.0;    // simple kriging's known mean
    double power = 2.0;   // inverse distance weighting's power
    SearchOptions search;
};

/// Estimates nodes one at a time; one per thread. While consecutive nodes have the same
/// neighbours (neighbouring nodes mostly do), the kriging matrix's factorisation is reused and
/// only the right-hand side is new.
class Estimator {
  public:
    /// Throws std::invalid_argument for simple kriging with an unbounded variogram.
    Estimator(const std::vector<Sample>& samples, const NeighbourSearch& search,
              const EstimatorOptions& options);
    ~Estimator();
    Estimator(const Estimator&) = delete;
    Estimator& operator=(const Estimator&) = delete;

    /// Finds the node's neighbours and their weights; false when it has none (the node gets no
    /// estimate). `exclude` leaves one sample out (cross-validation).
    bool weigh(double x, double y, double z, std::size_t exclude = static_cast<std::size_t>(-1));

    /// After weigh(): the neighbours (by sample index, ascending) and their weights.
    const std::vector<std::size_t>& neighbours() const { return indices_; }
    const std::vector<double>& weights() const { return lambda_; }
    /// After weigh(): the estimate of the samples' values (simple kriging adds the mean's share).
    double estimate() const;
    /// After weigh(): the kriging variance; NaN for inverse distance weighting.
    double variance() const { return variance_; }

    std::uint64_t systemsSolved() const { return solved_; }
    std::uint64_t systemsReused() const { return reused_; }

  private:
    void solveKriging(double x, double y, double z, bool reuse);
    double covariance(std::size_t sample, std::size_t other) const;
    double covarianceTo(std::size_t sample, const double scaledNode[3], double x, double y,
                        double z) const;

    const std::vector<Sample>& samples_;
    const NeighbourSearch& search_;
    EstimatorOptions options_;
    double c0_ = 0.0;
    // With one anisotropy for the whole model, the samples' points scaled by it once (relative to
    // their centroid): a lag is then a difference of two scaled points.
    bool scaled_ = false;
    double scaling_[3][3] = {};
    double centre_[3] = {};
    std::vector<double> scaledPoints_;  // x, y, z per sample
    std::vector<Neighbour> found_;
    SearchHint hint_;
    std::vector<std::size_t> indices_;
    std::vector<std::size_t> factored_;  // the neighbours of the factorisation held
    std::vector<double> lambda_;
    double variance_ = std::numeric_limits<double>::quiet_NaN();
    struct System;  // Eigen's matrices and factorisation, kept out of this header
    std::unique_ptr<System> system_;
    std::uint64_t solved_ = 0;
    std::uint64_t reused_ = 0;
};

/// One left-out sample's cross-validation result, as gstat's krige.cv gives it.
struct CrossValidation {
    double predicted = 0.0;
    double variance = 0.0;
    double observed = 0.0;
    double residual() const { return observed - predicted; }
};

/// Leave-one-out cross-validation: each sample estimated from the others.
std::vector<CrossValidation> crossValidate(const std::vector<Sample>& samples,
                                           const EstimatorOptions& options);

/// Indicator kriging's probabilities at a node from its weights: each formation's indicator
/// estimate clipped to [0, 1], renormalised to sum 1 (as make_golden.R and GSLIB's order-relation
/// correction do). `probabilities` gets one entry per formation (code 1 first). Returns the index
/// of the most probable (the first on ties).
std::size_t indicatorProbabilities(const std::vector<Sample>& samples,
                                   const std::vector<std::size_t>& neighbours,
                                   const std::vector<double>& weights, std::size_t formations,
                                   std::vector<double>& probabilities);

}  // namespace seisview::borehole
