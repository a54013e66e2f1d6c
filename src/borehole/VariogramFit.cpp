// The sample variogram and the least-squares fit of a model to it, after gstat's variogram() and
// fit.variogram(). gstat fits sills and ranges together by Levenberg-Marquardt from the initial
// values; here the sills, which enter linearly, are solved exactly by non-negative least squares
// for each trial of the ranges, and only the ranges are searched, which finds the same minimum
// without gstat's step limits and its refit when a sill turns negative.

#include "seisview/borehole/VariogramFit.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace seisview::borehole {

namespace {

using Matrix3 = std::array<std::array<double, 3>, 3>;

// The anisotropy's matrix (Variogram.h) as rows that can be copied.
Matrix3 scalingMatrix(const Anisotropy& a) {
    double raw[3][3];
    anisotropyMatrix(a, raw);
    Matrix3 m{};
    for (int r = 0; r < 3; ++r) {
        m[r] = {raw[r][0], raw[r][1], raw[r][2]};
    }
    return m;
}

// splitmix64: a fixed, portable generator (std::shuffle's algorithm differs between libraries).
std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
}

// The first `keep` of a fixed Fisher-Yates shuffle of 0..n-1, in increasing order: a uniform,
// reproducible subset, spread over the data as the data are.
std::vector<std::size_t> thinnedIndices(std::size_t n, std::size_t keep) {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::uint64_t state = 0x5EED5A3B1E5ULL;
    for (std::size_t i = 0; i < keep; ++i) {
        const std::size_t j = i + static_cast<std::size_t>(splitmix64(state) % (n - i));
        std::swap(order[i], order[j]);
    }
    order.resize(keep);
    std::sort(order.begin(), order.end());
    return order;
}

bool finite(double v) {
    return std::isfinite(v);
}

void checkAnisotropy(const Anisotropy& a) {
    if (!(a.ratioMinor > 0.0) || !(a.ratioVertical > 0.0) || !finite(a.ratioMinor) ||
        !finite(a.ratioVertical) || !finite(a.azimuthDeg) || !finite(a.dipDeg) ||
        !finite(a.rotationDeg)) {
        throw std::invalid_argument("experimentalVariogram: anisotropy ratios must be positive");
    }
}

// ---- fitting ------------------------------------------------------------------------------

// How a structure's range is searched: log of the range, or the power model's exponent directly.
struct RangeParameter {
    std::size_t structure = 0;
    bool logScale = true;
    double lower = 0.0;  // bounds in the search variable
    double upper = 0.0;
    double start = 0.0;

    double toRange(double u) const { return logScale ? std::exp(u) : u; }
};

// Lawson-Hanson non-negative least squares: min |A x - b| over x >= 0, for a few columns.
Eigen::VectorXd nonNegativeLeastSquares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
    const Eigen::Index n = a.cols();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    std::vector<bool> passive(static_cast<std::size_t>(n), false);
    const double tolerance = 1e-13 * std::max(1e-300, a.norm() * b.norm());

    // The unconstrained least squares over the passive columns, zero elsewhere.
    auto solvePassive = [&]() {
        std::vector<Eigen::Index> columns;
        for (Eigen::Index j = 0; j < n; ++j) {
            if (passive[static_cast<std::size_t>(j)]) {
                columns.push_back(j);
            }
        }
        Eigen::MatrixXd sub(a.rows(), static_cast<Eigen::Index>(columns.size()));
        for (std::size_t c = 0; c < columns.size(); ++c) {
            sub.col(static_cast<Eigen::Index>(c)) = a.col(columns[c]);
        }
        const Eigen::VectorXd s = sub.colPivHouseholderQr().solve(b);
        Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
        for (std::size_t c = 0; c < columns.size(); ++c) {
            z(columns[c]) = s(static_cast<Eigen::Index>(c));
        }
        return z;
    };

    for (int outer = 0; outer < 4 * static_cast<int>(n) + 4; ++outer) {
        const Eigen::VectorXd gradient = a.transpose() * (b - a * x);
        Eigen::Index entering = -1;
        double largest = tolerance;
        for (Eigen::Index j = 0; j < n; ++j) {
            if (!passive[static_cast<std::size_t>(j)] && gradient(j) > largest) {
                entering = j;
                largest = gradient(j);
            }
        }
        if (entering < 0) {
            break;
        }
        passive[static_cast<std::size_t>(entering)] = true;
        for (int inner = 0; inner <= static_cast<int>(n); ++inner) {
            const Eigen::VectorXd z = solvePassive();
            double step = 1.0;
            bool feasible = true;
            for (Eigen::Index j = 0; j < n; ++j) {
                if (passive[static_cast<std::size_t>(j)] && z(j) <= 0.0) {
                    feasible = false;
                    step = std::min(step, x(j) / (x(j) - z(j)));
                }
            }
            if (feasible) {
                x = z;
                break;
            }
            // Step back to the boundary and drop the columns that reached zero.
            x += step * (z - x);
            for (Eigen::Index j = 0; j < n; ++j) {
                if (passive[static_cast<std::size_t>(j)] && x(j) <= 1e-15 * x.norm()) {
                    passive[static_cast<std::size_t>(j)] = false;
                    x(j) = 0.0;
                }
            }
        }
    }
    return x.cwiseMax(0.0);
}

// Brent's minimisation on [a, b] (golden sections with parabolic steps).
std::pair<double, double> brentMinimise(const std::function<double(double)>& f, double a, double b,
                                        double tolerance, int maxIterations, bool& converged) {
    const double golden = 0.3819660112501051;
    double x = a + golden * (b - a);
    double w = x, v = x;
    double fx = f(x);
    double fw = fx, fv = fx;
    double d = 0.0, e = 0.0;
    converged = false;
    for (int iteration = 0; iteration < maxIterations; ++iteration) {
        const double middle = 0.5 * (a + b);
        const double tol1 = tolerance * std::abs(x) + 1e-12;
        const double tol2 = 2.0 * tol1;
        if (std::abs(x - middle) <= tol2 - 0.5 * (b - a)) {
            converged = true;
            break;
        }
        bool parabolic = false;
        if (std::abs(e) > tol1) {
            const double r = (x - w) * (fx - fv);
            double q = (x - v) * (fx - fw);
            double p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if (q > 0.0) {
                p = -p;
            }
            q = std::abs(q);
            if (std::abs(p) < std::abs(0.5 * q * e) && p > q * (a - x) && p < q * (b - x)) {
                e = d;
                d = p / q;
                const double u = x + d;
                if (u - a < tol2 || b - u < tol2) {
                    d = x < middle ? tol1 : -tol1;
                }
                parabolic = true;
            }
        }
        if (!parabolic) {
            e = (x < middle ? b : a) - x;
            d = golden * e;
        }
        const double u = std::abs(d) >= tol1 ? x + d : x + (d > 0.0 ? tol1 : -tol1);
        const double fu = f(u);
        if (fu <= fx) {
            (u < x ? b : a) = x;
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            (u < x ? a : b) = u;
            if (fu <= fw || w == x) {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if (fu <= fv || v == x || v == w) {
                v = u;
                fv = fu;
            }
        }
    }
    return {x, fx};
}

// Nelder-Mead within a box (points are clamped into it), from `start` with steps `step`; done
// when the simplex is tiny and its values agree to rounding (`floor`: the objective's noise).
std::pair<std::vector<double>, double> nelderMead(
    const std::function<double(const std::vector<double>&)>& f, std::vector<double> start,
    const std::vector<double>& step, const std::vector<double>& lower,
    const std::vector<double>& upper, double floor, int maxEvaluations, bool& converged) {
    const std::size_t n = start.size();
    auto clamp = [&](std::vector<double>& p) {
        for (std::size_t i = 0; i < n; ++i) {
            p[i] = std::min(std::max(p[i], lower[i]), upper[i]);
        }
    };
    std::vector<std::vector<double>> simplex(n + 1, start);
    for (std::size_t i = 0; i < n; ++i) {
        simplex[i + 1][i] += (start[i] + step[i] <= upper[i] ? step[i] : -step[i]);
        clamp(simplex[i + 1]);
    }
    std::vector<double> values(n + 1);
    int evaluations = 0;
    for (std::size_t i = 0; i <= n; ++i) {
        values[i] = f(simplex[i]);
        ++evaluations;
    }
    std::vector<std::size_t> order(n + 1);
    std::vector<double> centroid(n), trial(n), trial2(n);
    converged = false;
    while (evaluations < maxEvaluations) {
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::sort(order.begin(), order.end(),
                  [&](std::size_t i, std::size_t j) { return values[i] < values[j]; });
        const std::size_t bestIndex = order.front();
        const std::size_t worst = order.back();
        const std::size_t second = order[n - 1];
        double size = 0.0;
        for (std::size_t i = 0; i <= n; ++i) {
            for (std::size_t k = 0; k < n; ++k) {
                size = std::max(size, std::abs(simplex[i][k] - simplex[bestIndex][k]));
            }
        }
        const double spread = values[worst] - values[bestIndex];
        if (size < 1e-9 && spread <= 1e-13 * std::abs(values[bestIndex]) + floor) {
            converged = true;
            break;
        }
        std::fill(centroid.begin(), centroid.end(), 0.0);
        for (std::size_t i = 0; i <= n; ++i) {
            if (i != worst) {
                for (std::size_t k = 0; k < n; ++k) {
                    centroid[k] += simplex[i][k] / static_cast<double>(n);
                }
            }
        }
        auto along = [&](double t, std::vector<double>& out) {
            for (std::size_t k = 0; k < n; ++k) {
                out[k] = centroid[k] + t * (simplex[worst][k] - centroid[k]);
            }
            clamp(out);
            ++evaluations;
            return f(out);
        };
        const double reflected = along(-1.0, trial);
        if (reflected < values[bestIndex]) {
            const double expanded = along(-2.0, trial2);
            if (expanded < reflected) {
                simplex[worst] = trial2;
                values[worst] = expanded;
            } else {
                simplex[worst] = trial;
                values[worst] = reflected;
            }
        } else if (reflected < values[second]) {
            simplex[worst] = trial;
            values[worst] = reflected;
        } else {
            const bool outside = reflected < values[worst];
            const double contracted = along(outside ? -0.5 : 0.5, trial2);
            if (contracted < (outside ? reflected : values[worst])) {
                simplex[worst] = trial2;
                values[worst] = contracted;
            } else {
                for (std::size_t i = 0; i <= n; ++i) {
                    if (i == bestIndex) {
                        continue;
                    }
                    for (std::size_t k = 0; k < n; ++k) {
                        simplex[i][k] =
                            simplex[bestIndex][k] + 0.5 * (simplex[i][k] - simplex[bestIndex][k]);
                    }
                    values[i] = f(simplex[i]);
                    ++evaluations;
                }
            }
        }
    }
    const std::size_t best =
        static_cast<std::size_t>(std::min_element(values.begin(), values.end()) - values.begin());
    return {simplex[best], values[best]};
}

}  // namespace

std::vector<VariogramBin> experimentalVariogram(const std::vector<Sample>& samples,
                                                const ExperimentalOptions& options) {
    if (samples.size() < 2) {
        throw std::invalid_argument("experimentalVariogram: needs at least two samples, got " +
                                    std::to_string(samples.size()));
    }
    if (!(options.cutoff >= 0.0) || !(options.width >= 0.0) || !finite(options.cutoff) ||
        !finite(options.width)) {
        throw std::invalid_argument("experimentalVariogram: cutoff and width must be >= 0");
    }
    checkAnisotropy(options.anisotropy);

    // The anisotropy is linear, so scaled lags are differences of scaled coordinates.
    const bool scaled = !options.anisotropy.isotropic();
    const Matrix3 m = scalingMatrix(options.anisotropy);
    auto transform = [&](const Sample& s) -> std::array<double, 3> {
        if (!scaled) {
            return {s.x, s.y, s.z};
        }
        return {m[0][0] * s.x + m[0][1] * s.y + m[0][2] * s.z,
                m[1][0] * s.x + m[1][1] * s.y + m[1][2] * s.z,
                m[2][0] * s.x + m[2][1] * s.y + m[2][2] * s.z};
    };

    double cutoff = options.cutoff;
    if (cutoff == 0.0) {
        // Over all samples, so thinning does not move the bins.
        std::array<double, 3> lo{}, hi{};
        lo.fill(std::numeric_limits<double>::infinity());
        hi.fill(-std::numeric_limits<double>::infinity());
        for (const Sample& s : samples) {
            const auto p = transform(s);
            for (int k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], p[k]);
                hi[k] = std::max(hi[k], p[k]);
            }
        }
        const double diagonal =
            std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                      (hi[2] - lo[2]) * (hi[2] - lo[2]));
        cutoff = diagonal > 0.0 ? diagonal / 3.0 : 1.0;  // gstat's fallback for one point
    }
    const double width = options.width > 0.0 ? options.width : cutoff / 15.0;
    const double binCount = std::floor(cutoff / width) + 1.0;
    if (!(binCount <= 1e7)) {
        throw std::invalid_argument("experimentalVariogram: cutoff / width too large");
    }
    const auto nBins = static_cast<std::size_t>(binCount);

    std::vector<std::size_t> chosen;
    const bool thin = options.maxSamples > 0 && samples.size() > options.maxSamples;
    if (thin) {
        chosen = thinnedIndices(samples.size(), static_cast<std::size_t>(options.maxSamples));
    }
    const std::size_t n = thin ? chosen.size() : samples.size();
    std::vector<double> xs(n), ys(n), zs(n), vs(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Sample& s = samples[thin ? chosen[i] : i];
        const auto p = transform(s);
        xs[i] = p[0];
        ys[i] = p[1];
        zs[i] = p[2];
        vs[i] = s.value;
    }

    std::vector<double> sumSquares(nBins, 0.0), sumDistance(nBins, 0.0);
    std::vector<std::uint64_t> pairs(nBins, 0);
    const double cutoff2 = cutoff * cutoff * (1.0 + 1e-12);  // quick reject; exact test below
    // The same pair order as gstat (i, then j < i), so sums agree to the last bits.
    for (std::size_t i = 1; i < n; ++i) {
        const double xi = xs[i], yi = ys[i], zi = zs[i], vi = vs[i];
        for (std::size_t j = 0; j < i; ++j) {
            const double dx = xi - xs[j], dy = yi - ys[j], dz = zi - zs[j];
            const double d2 = dx * dx + dy * dy + dz * dz;
            if (d2 > cutoff2) {
                continue;
            }
            const double d = std::sqrt(d2);
            if (d > cutoff) {
                continue;
            }
            // gstat's bins are (k w, (k+1) w]; lag 0 goes to the first.
            const double frac = d / width;
            double k = std::floor(frac);
            if (d > 0.0 && frac == k) {
                k -= 1.0;
            }
            const auto bin = std::min(static_cast<std::size_t>(k), nBins - 1);
            const double diff = vi - vs[j];
            sumSquares[bin] += diff * diff;
            sumDistance[bin] += d;
            ++pairs[bin];
        }
    }

    std::vector<VariogramBin> bins;
    for (std::size_t b = 0; b < nBins; ++b) {
        if (pairs[b] == 0) {
            continue;
        }
        VariogramBin bin;
        bin.pairs = pairs[b];
        bin.distance = sumDistance[b] / static_cast<double>(pairs[b]);
        bin.semivariance = sumSquares[b] / (2.0 * static_cast<double>(pairs[b]));
        bins.push_back(bin);
    }
    return bins;
}

FitResult fitVariogram(const std::vector<VariogramBin>& bins, const Variogram& initial,
                       FitWeights weights) {
    const std::vector<Structure>& structures = initial.structures();
    if (structures.empty()) {
        throw std::invalid_argument("fitVariogram: the initial model has no structures");
    }

    // gstat refuses N/h^2 weights at h = 0; such bins (only lag-0 pairs) are left out instead.
    std::vector<double> h, gamma, w;
    for (const VariogramBin& bin : bins) {
        if (bin.pairs == 0 || !finite(bin.distance) || !finite(bin.semivariance) ||
            bin.distance < 0.0) {
            continue;
        }
        if (weights == FitWeights::PairsOverDistanceSquared && bin.distance == 0.0) {
            continue;
        }
        const double pairs = static_cast<double>(bin.pairs);
        h.push_back(bin.distance);
        gamma.push_back(bin.semivariance);
        switch (weights) {
            case FitWeights::PairsOverDistanceSquared:
                w.push_back(pairs / (bin.distance * bin.distance));
                break;
            case FitWeights::Pairs:
                w.push_back(pairs);
                break;
            case FitWeights::Ordinary:
                w.push_back(1.0);
                break;
        }
    }
    const std::size_t m = h.size();
    double hMin = std::numeric_limits<double>::infinity(), hMax = 0.0;
    for (const double d : h) {
        if (d > 0.0) {
            hMin = std::min(hMin, d);
        }
        hMax = std::max(hMax, d);
    }

    // A nugget has no range, nor has a linear structure given with range 0 (its sill is the
    // slope); a power structure's range is its exponent, in (0, 2).
    std::vector<RangeParameter> ranges;
    for (std::size_t s = 0; s < structures.size(); ++s) {
        const Structure& st = structures[s];
        if (st.type == ModelType::Nugget || (st.type == ModelType::Linear && st.range == 0.0)) {
            continue;
        }
        RangeParameter p;
        p.structure = s;
        if (st.type == ModelType::Power) {
            p.logScale = false;
            p.lower = 1e-3;
            p.upper = 2.0 - 1e-3;
            p.start = std::min(std::max(st.range, p.lower), p.upper);
        } else {
            const double start = st.range > 0.0 ? st.range : 0.5 * hMax;
            const double lower = std::min(0.1 * hMin, 0.5 * start);
            const double upper = std::max(10.0 * hMax, 2.0 * start);
            p.lower = std::log(lower);
            p.upper = std::log(upper);
            p.start = std::log(start);
        }
        ranges.push_back(p);
    }
    const std::size_t parameters = structures.size() + ranges.size();
    if (m < parameters || m == 0 || !(hMax > 0.0)) {
        throw std::invalid_argument("fitVariogram: " + std::to_string(m) + " usable bins for " +
                                    std::to_string(parameters) + " parameters");
    }

    // Unit-sill structures, isotropic: the bins' lags are already in the major axis's units.
    auto unitStructure = [&](std::size_t s, double range) {
        Structure unit = structures[s];
        unit.partialSill = 1.0;
        unit.range = range;
        unit.anisotropy = Anisotropy{};
        return unit;
    };

    std::vector<double> sqrtW(m);
    for (std::size_t i = 0; i < m; ++i) {
        sqrtW[i] = std::sqrt(w[i]);
    }
    Eigen::VectorXd b(static_cast<Eigen::Index>(m));
    for (std::size_t i = 0; i < m; ++i) {
        b(static_cast<Eigen::Index>(i)) = sqrtW[i] * gamma[i];
    }
    Eigen::MatrixXd a(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(structures.size()));
    std::vector<double> currentRanges(structures.size());
    Eigen::VectorXd sills;

    // The weighted squares for given ranges, the sills solved for them.
    auto solveSills = [&](const std::vector<double>& u) {
        for (std::size_t s = 0; s < structures.size(); ++s) {
            currentRanges[s] = structures[s].range;
        }
        for (std::size_t r = 0; r < ranges.size(); ++r) {
            currentRanges[ranges[r].structure] = ranges[r].toRange(u[r]);
        }
        for (std::size_t s = 0; s < structures.size(); ++s) {
            const Variogram unit({unitStructure(s, currentRanges[s])});
            for (std::size_t i = 0; i < m; ++i) {
                a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(s)) =
                    sqrtW[i] * unit.semivarianceAt(h[i]);
            }
        }
        sills = nonNegativeLeastSquares(a, b);
        return (a * sills - b).squaredNorm();
    };

    std::vector<double> best(ranges.size());
    for (std::size_t r = 0; r < ranges.size(); ++r) {
        best[r] = ranges[r].start;
    }
    bool converged = true;
    if (ranges.size() == 1) {
        // A scan over the whole bracket, then Brent around its best point: the objective in
        // one range may have more than one dip.
        const RangeParameter& p = ranges.front();
        const int steps = 60;
        std::vector<double> grid(steps + 1), values(steps + 1);
        std::vector<double> u(1);
        for (int k = 0; k <= steps; ++k) {
            grid[k] = p.lower + (p.upper - p.lower) * k / steps;
            u[0] = grid[k];
            values[k] = solveSills(u);
        }
        const int k =
            static_cast<int>(std::min_element(values.begin(), values.end()) - values.begin());
        const double lo = grid[std::max(k - 1, 0)];
        const double hi = grid[std::min(k + 1, steps)];
        auto f = [&](double x) {
            u[0] = x;
            return solveSills(u);
        };
        bool brentConverged = false;
        best[0] = brentMinimise(f, lo, hi, 1e-10, 500, brentConverged).first;
        converged = brentConverged;
    } else if (ranges.size() > 1) {
        std::vector<double> lower(ranges.size()), upper(ranges.size()), step(ranges.size());
        for (std::size_t r = 0; r < ranges.size(); ++r) {
            lower[r] = ranges[r].lower;
            upper[r] = ranges[r].upper;
            step[r] = ranges[r].logScale ? 0.5 : 0.2;
        }
        // From the initial ranges and, for a few ranges, from a coarse grid's best point;
        // each restarted once where it stopped, as Nelder-Mead can stall on a ridge.
        std::vector<std::vector<double>> starts{best};
        if (ranges.size() <= 3) {
            const int perAxis = 12;
            std::vector<int> index(ranges.size(), 0);
            std::vector<double> point(ranges.size()), gridBest = best;
            double gridValue = std::numeric_limits<double>::infinity();
            for (;;) {
                for (std::size_t r = 0; r < ranges.size(); ++r) {
                    point[r] = lower[r] + (upper[r] - lower[r]) * (index[r] + 0.5) / perAxis;
                }
                const double v = solveSills(point);
                if (v < gridValue) {
                    gridValue = v;
                    gridBest = point;
                }
                std::size_t r = 0;
                while (r < ranges.size() && ++index[r] == perAxis) {
                    index[r++] = 0;
                }
                if (r == ranges.size()) {
                    break;
                }
            }
            starts.push_back(gridBest);
        }
        // An exact fit leaves only rounding, relative to the data's own sum of squares.
        const double floor = 1e-20 * b.squaredNorm();
        double bestValue = std::numeric_limits<double>::infinity();
        for (const auto& start : starts) {
            bool first = false, second = false;
            auto run = nelderMead(solveSills, start, step, lower, upper, floor, 4000, first);
            run = nelderMead(solveSills, run.first, step, lower, upper, floor, 4000, second);
            if (run.second < bestValue) {
                bestValue = run.second;
                best = run.first;
                converged = first && second;
            }
        }
    }
    // A range pinned at its bracket means the data set no range (a pure nugget or a trend).
    for (std::size_t r = 0; r < ranges.size(); ++r) {
        const double span = ranges[r].upper - ranges[r].lower;
        if (best[r] <= ranges[r].lower + 1e-6 * span || best[r] >= ranges[r].upper - 1e-6 * span) {
            converged = false;
        }
    }

    solveSills(best);
    std::vector<Structure> fitted = structures;
    for (std::size_t s = 0; s < fitted.size(); ++s) {
        fitted[s].partialSill = sills(static_cast<Eigen::Index>(s));
        fitted[s].range = currentRanges[s];
    }
    FitResult result;
    result.model = Variogram(std::move(fitted));
    for (std::size_t i = 0; i < m; ++i) {
        const double r = result.model.semivarianceAt(h[i]) - gamma[i];
        result.weightedSquares += w[i] * r * r;
    }
    result.converged = converged && finite(result.weightedSquares);
    return result;
}

namespace {

double sampleVariance(const std::vector<Sample>& samples, double* mean) {
    double sum = 0.0;
    for (const auto& s : samples) {
        sum += s.value;
    }
    *mean = samples.empty() ? 0.0 : sum / static_cast<double>(samples.size());
    double squares = 0.0;
    for (const auto& s : samples) {
        squares += (s.value - *mean) * (s.value - *mean);
    }
    return samples.size() > 1 ? squares / static_cast<double>(samples.size() - 1) : 0.0;
}

}  // namespace

ModellingDefaults modellingDefaults(const SampleSet& set, Method method,
                                    const Anisotropy& anisotropy) {
    ModellingDefaults d;
    d.variance = sampleVariance(set.samples, &d.mean);
    d.modelled = set.samples;
    if (method == Method::Indicator && set.categorical()) {
        std::vector<std::size_t> counts(set.formations.size() + 1, 0);
        for (const auto& s : set.samples) {
            counts[std::min(counts.size() - 1, static_cast<std::size_t>(std::max(0.0, s.value)))]++;
        }
        const auto commonest = static_cast<double>(
            std::max_element(counts.begin() + 1, counts.end()) - counts.begin());
        for (auto& s : d.modelled) {
            s.value = s.value == commonest ? 1.0 : 0.0;
        }
        double indicatorMean = 0.0;
        d.variance = sampleVariance(d.modelled, &indicatorMean);
    }
    if (set.samples.empty()) {
        return d;
    }
    std::array<double, 3> low{HUGE_VAL, HUGE_VAL, HUGE_VAL};
    std::array<double, 3> high{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (const auto& s : set.samples) {
        const double p[3] = {s.x, s.y, s.z};
        for (int i = 0; i < 3; ++i) {
            low[i] = std::min(low[i], p[i]);
            high[i] = std::max(high[i], p[i]);
        }
    }
    // The vertical extent counts as the horizontal lag of the same correlation.
    const double dz = (high[2] - low[2]) / anisotropy.ratioVertical;
    d.diagonal = std::sqrt((high[0] - low[0]) * (high[0] - low[0]) +
                           (high[1] - low[1]) * (high[1] - low[1]) + dz * dz);
    return d;
}

}  // namespace seisview::borehole
