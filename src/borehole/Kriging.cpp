#include "seisview/borehole/Kriging.h"

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace seisview::borehole {

const char* methodName(Method method) {
    switch (method) {
        case Method::Ordinary:
            return "ordinary";
        case Method::Simple:
            return "simple";
        case Method::Indicator:
            return "indicator";
        case Method::Idw:
            return "idw";
    }
    return "?";
}

Method parseMethod(const std::string& name) {
    std::string word;
    for (char c : name) {
        word.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    }
    if (word == "ordinary" || word == "ok")
        return Method::Ordinary;
    if (word == "simple" || word == "sk")
        return Method::Simple;
    if (word == "indicator" || word == "ik")
        return Method::Indicator;
    if (word == "idw")
        return Method::Idw;
    throw std::invalid_argument("'" + name +
                                "' is not a method (ordinary, simple, indicator, idw)");
}

struct Estimator::System {
    Eigen::MatrixXd matrix;
    Eigen::VectorXd rhs;
    Eigen::VectorXd solution;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu;
    bool useLeastSquares = false;  // the matrix was singular: minimum-norm least squares
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
};

Estimator::Estimator(const std::vector<Sample>& samples, const NeighbourSearch& search,
                     const EstimatorOptions& options)
    : samples_(samples), search_(search), options_(options), system_(std::make_unique<System>()) {
    if (options_.method == Method::Simple && !options_.variogram.bounded()) {
        throw std::invalid_argument(
            "simple kriging needs a variogram with a sill (no linear or power structure)");
    }
    if (options_.method == Method::Idw && !(options_.power > 0.0)) {
        throw std::invalid_argument("the inverse distance power must be > 0");
    }
    c0_ = options_.variogram.covariance(0.0, 0.0, 0.0);
    if (options_.method != Method::Idw && options_.variogram.commonAnisotropy(scaling_)) {
        scaled_ = true;
        for (const Sample& s : samples_) {
            centre_[0] += s.x / static_cast<double>(samples_.size());
            centre_[1] += s.y / static_cast<double>(samples_.size());
            centre_[2] += s.z / static_cast<double>(samples_.size());
        }
        scaledPoints_.resize(3 * samples_.size());
        for (std::size_t i = 0; i < samples_.size(); ++i) {
            const double p[3] = {samples_[i].x - centre_[0], samples_[i].y - centre_[1],
                                 samples_[i].z - centre_[2]};
            for (int r = 0; r < 3; ++r) {
                scaledPoints_[3 * i + r] =
                    scaling_[r][0] * p[0] + scaling_[r][1] * p[1] + scaling_[r][2] * p[2];
            }
        }
    }
}

double Estimator::covariance(std::size_t sample, std::size_t other) const {
    if (scaled_) {
        const double* a = &scaledPoints_[3 * sample];
        const double* b = &scaledPoints_[3 * other];
        const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
        return options_.variogram.covarianceAt(std::sqrt(dx * dx + dy * dy + dz * dz));
    }
    const Sample& a = samples_[sample];
    const Sample& b = samples_[other];
    return options_.variogram.covariance(a.x - b.x, a.y - b.y, a.z - b.z);
}

double Estimator::covarianceTo(std::size_t sample, const double scaledNode[3], double x, double y,
                               double z) const {
    if (scaled_) {
        const double* a = &scaledPoints_[3 * sample];
        const double dx = a[0] - scaledNode[0], dy = a[1] - scaledNode[1],
                     dz = a[2] - scaledNode[2];
        const double h = std::sqrt(dx * dx + dy * dy + dz * dz);
        // A node on a sample is at lag 0 exactly, whatever the scaling's rounding.
        const Sample& s = samples_[sample];
        if (s.x == x && s.y == y && s.z == z) {
            return c0_;
        }
        return options_.variogram.covarianceAt(h);
    }
    const Sample& a = samples_[sample];
    return options_.variogram.covariance(a.x - x, a.y - y, a.z - z);
}

Estimator::~Estimator() = default;

bool Estimator::weigh(double x, double y, double z, std::size_t exclude) {
    search_.find(x, y, z, found_, exclude, &hint_);
    indices_.clear();
    lambda_.clear();
    variance_ = std::numeric_limits<double>::quiet_NaN();
    if (found_.empty()) {
        return false;
    }
    if (options_.method == Method::Idw) {
        // gstat: a sample at the node is the estimate; otherwise weights 1 / d^p.
        for (const Neighbour& n : found_) {
            indices_.push_back(n.index);
        }
        std::sort(indices_.begin(), indices_.end());
        lambda_.assign(indices_.size(), 0.0);
        double total = 0.0;
        for (std::size_t i = 0; i < indices_.size(); ++i) {
            const Sample& s = samples_[indices_[i]];
            const double d2 = (s.x - x) * (s.x - x) + (s.y - y) * (s.y - y) + (s.z - z) * (s.z - z);
            if (d2 == 0.0) {
                std::fill(lambda_.begin(), lambda_.end(), 0.0);
                lambda_[i] = 1.0;
                return true;
            }
            lambda_[i] = std::pow(d2, -0.5 * options_.power);
            total += lambda_[i];
        }
        for (double& w : lambda_) {
            w /= total;
        }
        return true;
    }
    for (const Neighbour& n : found_) {
        indices_.push_back(n.index);
    }
    std::sort(indices_.begin(), indices_.end());
    const bool reuse = indices_ == factored_;
    solveKriging(x, y, z, reuse);
    return true;
}

void Estimator::solveKriging(double x, double y, double z, bool reuse) {
    const bool ordinary = options_.method != Method::Simple;
    const std::size_t n = indices_.size();
    const std::size_t size = ordinary ? n + 1 : n;
    System& sys = *system_;
    if (!reuse) {
        sys.matrix.resize(static_cast<Eigen::Index>(size), static_cast<Eigen::Index>(size));
        for (std::size_t i = 0; i < n; ++i) {
            sys.matrix(i, i) = c0_;
            for (std::size_t j = i + 1; j < n; ++j) {
                const double c = covariance(indices_[i], indices_[j]);
                sys.matrix(i, j) = c;
                sys.matrix(j, i) = c;
            }
        }
        if (ordinary) {
            for (std::size_t i = 0; i < n; ++i) {
                sys.matrix(i, n) = 1.0;
                sys.matrix(n, i) = 1.0;
            }
            sys.matrix(n, n) = 0.0;
        }
        sys.lu.compute(sys.matrix);
        // Samples too close for this variogram (a Gaussian model without nugget, say) make the
        // matrix singular to working precision, which LU's pivots need not show: below a
        // condition of 1e12 the weights would keep fewer than four digits, so the minimum-norm
        // least-squares weights (rank-revealing) are used instead.
        sys.useLeastSquares = !(sys.lu.rcond() > 1e-12);
        if (sys.useLeastSquares) {
            sys.cod.setThreshold(1e-10);
            sys.cod.compute(sys.matrix);
        }
        factored_ = indices_;
        ++solved_;
    } else {
        ++reused_;
    }
    sys.rhs.resize(static_cast<Eigen::Index>(size));
    double node[3] = {};
    if (scaled_) {
        const double p[3] = {x - centre_[0], y - centre_[1], z - centre_[2]};
        for (int r = 0; r < 3; ++r) {
            node[r] = scaling_[r][0] * p[0] + scaling_[r][1] * p[1] + scaling_[r][2] * p[2];
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        sys.rhs(i) = covarianceTo(indices_[i], node, x, y, z);
    }
    if (ordinary) {
        sys.rhs(n) = 1.0;
    }
    sys.solution = sys.useLeastSquares ? Eigen::VectorXd(sys.cod.solve(sys.rhs))
                                       : Eigen::VectorXd(sys.lu.solve(sys.rhs));
    lambda_.resize(n);
    double explained = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        lambda_[i] = sys.solution(i);
        explained += lambda_[i] * sys.rhs(i);
    }
    variance_ = c0_ - explained - (ordinary ? sys.solution(n) : 0.0);
    if (variance_ < 0.0 && variance_ > -1e-10 * std::max(1.0, std::abs(c0_))) {
        variance_ = 0.0;  // rounding at a node on a sample
    }
}

double Estimator::estimate() const {
    double value = 0.0;
    double total = 0.0;
    for (std::size_t i = 0; i < indices_.size(); ++i) {
        value += lambda_[i] * samples_[indices_[i]].value;
        total += lambda_[i];
    }
    if (options_.method == Method::Simple) {
        value += (1.0 - total) * options_.mean;
    }
    return value;
}

std::vector<CrossValidation> crossValidate(const std::vector<Sample>& samples,
                                           const EstimatorOptions& options) {
    const NeighbourSearch search(samples, options.search);
    Estimator estimator(samples, search, options);
    std::vector<CrossValidation> results;
    results.reserve(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const Sample& s = samples[i];
        CrossValidation cv;
        cv.observed = s.value;
        if (estimator.weigh(s.x, s.y, s.z, i)) {
            cv.predicted = estimator.estimate();
            cv.variance = estimator.variance();
        } else {
            cv.predicted = std::numeric_limits<double>::quiet_NaN();
            cv.variance = std::numeric_limits<double>::quiet_NaN();
        }
        results.push_back(cv);
    }
    return results;
}

std::size_t indicatorProbabilities(const std::vector<Sample>& samples,
                                   const std::vector<std::size_t>& neighbours,
                                   const std::vector<double>& weights, std::size_t formations,
                                   std::vector<double>& probabilities) {
    probabilities.assign(formations, 0.0);
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
        const auto code = static_cast<std::int64_t>(samples[neighbours[i]].value);
        if (code >= 1 && code <= static_cast<std::int64_t>(formations)) {
            probabilities[static_cast<std::size_t>(code - 1)] += weights[i];
        }
    }
    double total = 0.0;
    for (double& p : probabilities) {
        p = std::clamp(p, 0.0, 1.0);
        total += p;
    }
    total = std::max(total, 1e-12);
    std::size_t best = 0;
    for (std::size_t k = 0; k < formations; ++k) {
        probabilities[k] /= total;
        if (probabilities[k] > probabilities[best]) {
            best = k;
        }
    }
    return best;
}

}  // namespace seisview::borehole
