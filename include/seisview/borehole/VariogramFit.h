#pragma once
// The experimental variogram of a sample set and a model fitted to it by weighted least squares,
// as gstat's variogram() and fit.variogram() compute them, so that a user need not guess.

#include <cstdint>
#include <vector>

#include "seisview/borehole/Kriging.h"
#include "seisview/borehole/Samples.h"
#include "seisview/borehole/Variogram.h"

namespace seisview::borehole {

struct VariogramBin {
    double distance = 0.0;      // mean lag of the pairs in the bin
    double semivariance = 0.0;  // half the mean squared difference
    std::uint64_t pairs = 0;
};

struct ExperimentalOptions {
    /// Largest lag; 0: a third of the diagonal of the samples' bounding box (gstat's default).
    double cutoff = 0.0;
    /// Bin width; 0: cutoff / 15 (gstat's default).
    double width = 0.0;
    /// Lags are measured after this anisotropy's scaling (so that a vertical lag counts as the
    /// horizontal lag of the same correlation), in the major axis's units.
    Anisotropy anisotropy;
    /// More samples than this are thinned to an evenly spread subset of this size (pairs grow with
    /// the square): the first maxSamples of a fixed-seed shuffle, the same on every run and
    /// platform. The default cutoff still comes from all samples. 0: all.
    std::uint64_t maxSamples = 6000;
};

/// Bins of (distance, semivariance, pairs), empty bins left out, as gstat's variogram(): bin k
/// holds the lags in (k width, (k + 1) width], lags up to the cutoff inclusive, and pairs at lag 0
/// fall in the first bin. With an anisotropy the default cutoff is a third of the diagonal of the
/// scaled samples' bounding box. Throws std::invalid_argument when fewer than two samples are
/// given, or on a negative cutoff or width or a non-positive anisotropy ratio.
std::vector<VariogramBin> experimentalVariogram(const std::vector<Sample>& samples,
                                                const ExperimentalOptions& options = {});

enum class FitWeights {
    PairsOverDistanceSquared,  // gstat's default, fit.method = 7: N_j / h_j^2
    Pairs,                     // fit.method = 1: N_j
    Ordinary,                  // fit.method = 6: unweighted
};

struct FitResult {
    Variogram model;
    double weightedSquares = 0.0;  // the minimised sum of weighted squared residuals
    bool converged = false;
};

/// Fits the sills and ranges of `initial`'s structures (types and anisotropies kept, a nugget
/// fitted when `initial` has one) to `bins`, minimising sum w_j (gamma_model(h_j) - gamma_j)^2 as
/// gstat's fit.variogram() does. Sills are kept non-negative (solved exactly for each trial of the
/// ranges); ranges are searched over [0.1 min h, 10 max h] (widened to hold the initial range)
/// from the whole bracket, so the result is the best minimum rather than the one nearest the
/// initial ranges. A nugget and a linear structure of range 0 (a slope) have no range; a power
/// structure's exponent is fitted in (0, 2). Bins at h = 0 are left out with N/h^2 weights.
/// `converged` is false when the search ran out of iterations or a range ended at its bracket
/// (the data show no range: a pure nugget or a trend). Throws std::invalid_argument when there
/// are fewer usable bins than parameters (sills plus ranges) or `initial` is empty.
FitResult fitVariogram(const std::vector<VariogramBin>& bins, const Variogram& initial,
                       FitWeights weights = FitWeights::PairsOverDistanceSquared);

/// Where modelling starts when the user gives no model, the same for `seis krige` and the window.
struct ModellingDefaults {
    /// The values the variogram models: the samples, or for indicator kriging the indicator (1 or
    /// 0) of the commonest formation, whose variance p (1 - p) is the largest of the indicators'.
    std::vector<Sample> modelled;
    double mean = 0.0;      // of the samples' values: simple kriging's default mean
    double variance = 0.0;  // of the modelled values (n - 1): the default total sill
    /// The diagonal of the samples' bounding box, the vertical extent divided by the anisotropy's
    /// vertical ratio: gstat's default cutoff is a third of it, the default range a ninth.
    double diagonal = 0.0;
};
ModellingDefaults modellingDefaults(const SampleSet& samples, Method method,
                                    const Anisotropy& anisotropy);

}  // namespace seisview::borehole
