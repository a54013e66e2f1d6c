#include "Levels.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <limits>
#include <mutex>

#include "seisview/render/ThreadPool.h"

namespace seisview::render::detail {

namespace {

// The 1-D weights of one axis: coarse sample j sums the fine samples first[j] ..
// first[j] + count(j) - 1 with weights[offset[j] ..].
struct AxisFilter {
    std::vector<std::int64_t> first;
    std::vector<std::size_t> offset;  // m + 1 entries
    std::vector<double> weights;
    std::vector<double> total;  // per coarse sample: its weights summed in order
    double step = 1.0;          // h: the coarse spacing in fine voxels
    std::int64_t maxTaps = 1;

    std::int64_t size() const { return static_cast<std::int64_t>(first.size()); }
    std::int64_t count(std::int64_t j) const {
        return static_cast<std::int64_t>(offset[static_cast<std::size_t>(j) + 1] -
                                         offset[static_cast<std::size_t>(j)]);
    }
    const double* weightsOf(std::int64_t j) const {
        return weights.data() + offset[static_cast<std::size_t>(j)];
    }
};

// The integral over [0, n - 1] of hat(x - i) * tent((x - c) / h). The product of the two is
// quadratic between the breakpoints (the ends, i and c), where Simpson's rule is exact.
double hatTentWeight(double i, double c, double h, double last) {
    const double a = std::max({0.0, i - 1.0, c - h});
    const double b = std::min({last, i + 1.0, c + h});
    if (!(b > a)) {
        return 0.0;
    }
    double points[4] = {a, b, 0.0, 0.0};
    int count = 2;
    for (const double p : {i, c}) {
        if (p > a && p < b) {
            points[count++] = p;
        }
    }
    // At most four: by insertion (GCC 12 warns falsely of bounds in std::sort's inlined loops).
    for (int k = 1; k < count; ++k) {
        for (int j = k; j > 0 && points[j] < points[j - 1]; --j) {
            std::swap(points[j], points[j - 1]);
        }
    }
    const auto f = [&](double x) {
        return std::max(0.0, 1.0 - std::abs(x - i)) * std::max(0.0, 1.0 - std::abs(x - c) / h);
    };
    double sum = 0.0;
    for (int k = 0; k + 1 < count; ++k) {
        const double p = points[k];
        const double q = points[k + 1];
        sum += (q - p) / 6.0 * (f(p) + 4.0 * f(0.5 * (p + q)) + f(q));
    }
    return sum;
}

AxisFilter axisFilter(std::int64_t n) {
    const std::int64_t m = coarserSize(n);
    AxisFilter filter;
    filter.first.resize(static_cast<std::size_t>(m));
    filter.offset.assign(1, 0);
    if (m == n) {  // kept: copied
        for (std::int64_t j = 0; j < m; ++j) {
            filter.first[static_cast<std::size_t>(j)] = j;
            filter.weights.push_back(1.0);
            filter.offset.push_back(filter.weights.size());
        }
        filter.total.assign(static_cast<std::size_t>(m), 1.0);
        return filter;
    }
    const double last = static_cast<double>(n - 1);
    filter.step = last / static_cast<double>(m - 1);
    const double h = filter.step;
    for (std::int64_t j = 0; j < m; ++j) {
        // Exactly n - 1 for the last: (m - 1)(n - 1) / (m - 1) is exact in double.
        const double c = static_cast<double>(j) * last / static_cast<double>(m - 1);
        const auto lo = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(c - h)) - 1);
        const auto hi =
            std::min<std::int64_t>(n - 1, static_cast<std::int64_t>(std::ceil(c + h)) + 1);
        std::vector<double> w;
        std::int64_t start = -1;
        for (std::int64_t i = lo; i <= hi; ++i) {
            const double wi = hatTentWeight(static_cast<double>(i), c, h, last);
            if (wi > 0.0) {
                if (start < 0) {
                    start = i;
                }
                // Zero weights between positive ones cannot happen (the support is an
                // interval); keep the run contiguous all the same.
                w.resize(static_cast<std::size_t>(i - start), 0.0);
                w.push_back(wi);
            }
        }
        filter.first[static_cast<std::size_t>(j)] = start;
        filter.weights.insert(filter.weights.end(), w.begin(), w.end());
        filter.offset.push_back(filter.weights.size());
        filter.maxTaps =
            std::max<std::int64_t>(filter.maxTaps, static_cast<std::int64_t>(w.size()));
        // As the sample pass sums the weights of a row without missing samples (w * 1.0 == w).
        double total = 0.0;
        for (const double wi : w) {
            total += wi;
        }
        filter.total.push_back(total);
    }
    return filter;
}

// One fine inline reduced along samples and crosslines: the weighted sums of the finite samples
// and of their weights, m_c x m_s, samples fastest.
struct Reduced {
    std::vector<double> sum;
    std::vector<double> weight;
};

// A worker's buffers, kept for the task's run of coarse inlines.
class PlaneReducer {
  public:
    PlaneReducer(const volume::Volume& volume, const AxisFilter& samples,
                 const AxisFilter& crosslines)
        : volume_(volume), samples_(samples), crosslines_(crosslines) {
        const auto ns = static_cast<std::size_t>(volume.dims().samples);
        const auto nc = static_cast<std::size_t>(volume.dims().crosslines);
        const auto ms = static_cast<std::size_t>(samples.size());
        value_.resize(ns);
        finite_.resize(ns);
        rowSum_.resize(ms * nc);
        rowWeight_.resize(ms * nc);
    }

    void reduce(std::int64_t inlineIndex, Reduced& out) {
        const volume::Dims& dims = volume_.dims();
        const std::int64_t ns = dims.samples;
        const std::int64_t nc = dims.crosslines;
        const std::int64_t ms = samples_.size();
        const std::int64_t mc = crosslines_.size();
        const float* plane = volume_.inlineSlice(inlineIndex);
        // Along samples: n_c x n_s -> n_c x m_s.
        for (std::int64_t x = 0; x < nc; ++x) {
            const float* row = plane + x * ns;
            double* sumOut = rowSum_.data() + x * ms;
            double* weightOut = rowWeight_.data() + x * ms;
            bool allFinite = true;
            for (std::int64_t s = 0; s < ns; ++s) {
                allFinite &= std::isfinite(row[s]);
            }
            if (allFinite) {  // the same sums as below, the weights' sums known
                for (std::int64_t j = 0; j < ms; ++j) {
                    const double* w = samples_.weightsOf(j);
                    const std::int64_t taps = samples_.count(j);
                    const float* v = row + samples_.first[static_cast<std::size_t>(j)];
                    double sum = 0.0;
                    for (std::int64_t t = 0; t < taps; ++t) {
                        sum += w[t] * static_cast<double>(v[t]);
                    }
                    sumOut[j] = sum;
                    weightOut[j] = samples_.total[static_cast<std::size_t>(j)];
                }
                continue;
            }
            for (std::int64_t s = 0; s < ns; ++s) {
                const float v = row[s];
                const bool finite = std::isfinite(v);
                value_[static_cast<std::size_t>(s)] = finite ? static_cast<double>(v) : 0.0;
                finite_[static_cast<std::size_t>(s)] = finite ? 1.0 : 0.0;
            }
            for (std::int64_t j = 0; j < ms; ++j) {
                const double* w = samples_.weightsOf(j);
                const std::int64_t taps = samples_.count(j);
                const double* v = value_.data() + samples_.first[static_cast<std::size_t>(j)];
                const double* f = finite_.data() + samples_.first[static_cast<std::size_t>(j)];
                double sum = 0.0;
                double weight = 0.0;
                for (std::int64_t t = 0; t < taps; ++t) {
                    sum += w[t] * v[t];
                    weight += w[t] * f[t];
                }
                sumOut[j] = sum;
                weightOut[j] = weight;
            }
        }
        // Along crosslines: n_c x m_s -> m_c x m_s.
        out.sum.resize(static_cast<std::size_t>(ms * mc));
        out.weight.resize(static_cast<std::size_t>(ms * mc));
        for (std::int64_t j = 0; j < mc; ++j) {
            const double* w = crosslines_.weightsOf(j);
            const std::int64_t taps = crosslines_.count(j);
            const std::int64_t first = crosslines_.first[static_cast<std::size_t>(j)];
            double* sumOut = out.sum.data() + j * ms;
            double* weightOut = out.weight.data() + j * ms;
            for (std::int64_t t = 0; t < taps; ++t) {
                const double* sumIn = rowSum_.data() + (first + t) * ms;
                const double* weightIn = rowWeight_.data() + (first + t) * ms;
                const double wt = w[t];
                if (t == 0) {
                    for (std::int64_t s = 0; s < ms; ++s) {
                        sumOut[s] = wt * sumIn[s];
                        weightOut[s] = wt * weightIn[s];
                    }
                    continue;
                }
                for (std::int64_t s = 0; s < ms; ++s) {
                    sumOut[s] += wt * sumIn[s];
                    weightOut[s] += wt * weightIn[s];
                }
            }
        }
    }

  private:
    const volume::Volume& volume_;
    const AxisFilter& samples_;
    const AxisFilter& crosslines_;
    std::vector<double> value_;
    std::vector<double> finite_;
    std::vector<double> rowSum_;
    std::vector<double> rowWeight_;
};

// Reports the coarse inlines done, one call at a time, and remembers a cancel.
class LevelProgress {
  public:
    LevelProgress(const QuantizeProgress& progress, std::int64_t total)
        : progress_(progress), total_(std::max<std::int64_t>(total, 1)) {}
    bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }
    void inlineDone() {
        if (!progress_) {
            return;
        }
        const std::lock_guard<std::mutex> lock(mutex_);
        ++done_;
        if (!cancelled_ && !progress_(static_cast<double>(done_) / static_cast<double>(total_))) {
            cancelled_ = true;
        }
    }

  private:
    const QuantizeProgress& progress_;
    std::int64_t total_;
    std::int64_t done_ = 0;
    std::mutex mutex_;
    std::atomic<bool> cancelled_{false};
};

// A level's end, whichever way its samples were made: a cancel or a volume cut short meanwhile
// leaves nothing; the placement keeps the origin, each spacing times the axis's coarse step.
Level finishedLevel(const volume::Volume& volume, const Placement& placement,
                    const volume::Dims& coarse, std::vector<float> samples,
                    const LevelProgress& report) {
    if (report.cancelled()) {
        throw LevelsCancelled();
    }
    volume.throwIfDamaged();
    Level level;
    level.volume = volume::Volume::fromSamples(coarse, std::move(samples));
    level.placement = coarserPlacement(volume.dims(), placement);
    return level;
}

}  // namespace

Placement coarserPlacement(const volume::Dims& fine, const Placement& placement) {
    const volume::Dims coarse = coarserDims(fine);
    const auto step = [](std::int64_t n, std::int64_t m) {
        return m == n ? 1.0 : static_cast<double>(n - 1) / static_cast<double>(m - 1);
    };
    Placement coarser;
    coarser.origin = placement.origin;
    coarser.spacing = Vec3{placement.spacing.x * step(fine.samples, coarse.samples),
                           placement.spacing.y * step(fine.crosslines, coarse.crosslines),
                           placement.spacing.z * step(fine.inlines, coarse.inlines)};
    return coarser;
}

std::int64_t coarserSize(std::int64_t n) {
    return n <= 2 ? n : (n + 1) / 2;
}

volume::Dims coarserDims(const volume::Dims& dims) {
    return {coarserSize(dims.samples), coarserSize(dims.crosslines), coarserSize(dims.inlines)};
}

Level coarserLevel(const volume::Volume& volume, const Placement& placement, ThreadPool& pool,
                   const QuantizeProgress& progress) {
    if (volume.empty() || !volume.dims().valid()) {
        throw std::invalid_argument("levels of detail: the volume is empty");
    }
    const volume::Dims& dims = volume.dims();
    const AxisFilter samples = axisFilter(dims.samples);
    const AxisFilter crosslines = axisFilter(dims.crosslines);
    const AxisFilter inlines = axisFilter(dims.inlines);
    const volume::Dims coarse = coarserDims(dims);
    const auto planeSize = static_cast<std::size_t>(coarse.samples * coarse.crosslines);
    std::vector<float> out(coarse.count());

    LevelProgress report(progress, coarse.inlines);
    // A few runs of coarse inlines per thread: runs share only the fine inlines at their ends,
    // so fewer runs re-read fewer of them. The split does not change the result.
    const std::int64_t runs =
        std::min<std::int64_t>(coarse.inlines, 2 * static_cast<std::int64_t>(pool.size()));
    const volume::Volume::SequentialPass sequential(volume);
    pool.run(runs, [&](std::int64_t run, unsigned) {
        const std::int64_t k0 = coarse.inlines * run / runs;
        const std::int64_t k1 = coarse.inlines * (run + 1) / runs;
        PlaneReducer reducer(volume, samples, crosslines);
        // The reduced fine inlines under the current coarse inline's tent, fine inline f in slot
        // f % ring.size(); the tents' first fine inlines never decrease.
        std::vector<Reduced> ring(static_cast<std::size_t>(inlines.maxTaps));
        std::int64_t next = inlines.first[static_cast<std::size_t>(k0)];  // to reduce next
        std::vector<double> sum(planeSize);
        std::vector<double> weight(planeSize);
        for (std::int64_t k = k0; k < k1; ++k) {
            if (report.cancelled()) {
                return;
            }
            const std::int64_t first = inlines.first[static_cast<std::size_t>(k)];
            const std::int64_t taps = inlines.count(k);
            for (; next < first + taps; ++next) {
                reducer.reduce(next, ring[static_cast<std::size_t>(next) % ring.size()]);
            }
            const double* w = inlines.weightsOf(k);
            for (std::int64_t t = 0; t < taps; ++t) {
                const Reduced& plane = ring[static_cast<std::size_t>(first + t) % ring.size()];
                const double wt = w[t];
                if (t == 0) {
                    for (std::size_t p = 0; p < planeSize; ++p) {
                        sum[p] = wt * plane.sum[p];
                        weight[p] = wt * plane.weight[p];
                    }
                    continue;
                }
                for (std::size_t p = 0; p < planeSize; ++p) {
                    sum[p] += wt * plane.sum[p];
                    weight[p] += wt * plane.weight[p];
                }
            }
            float* dest = out.data() + static_cast<std::size_t>(k) * planeSize;
            for (std::size_t p = 0; p < planeSize; ++p) {
                dest[p] = weight[p] > 0.0 ? static_cast<float>(sum[p] / weight[p])
                                          : std::numeric_limits<float>::quiet_NaN();
            }
            report.inlineDone();
        }
    });
    return finishedLevel(volume, placement, coarse, std::move(out), report);
}

Level sampledLevel(const volume::Volume& volume, const Placement& placement, ThreadPool& pool,
                   const QuantizeProgress& progress) {
    if (volume.empty() || !volume.dims().valid()) {
        throw std::invalid_argument("levels of detail: the volume is empty");
    }
    const volume::Dims& dims = volume.dims();
    const volume::Dims coarse = coarserDims(dims);
    // Along one axis: coarse j's fine sample below and the weight of the one above.
    struct Tap {
        std::int64_t below;
        double above;
    };
    const auto taps = [](std::int64_t n, std::int64_t m) {
        std::vector<Tap> t(static_cast<std::size_t>(m));
        for (std::int64_t j = 0; j < m; ++j) {
            const double c = m == n ? static_cast<double>(j)
                                    : static_cast<double>(j) * static_cast<double>(n - 1) /
                                          static_cast<double>(m - 1);
            auto below = static_cast<std::int64_t>(std::floor(c));
            below = std::clamp<std::int64_t>(below, 0, std::max<std::int64_t>(n - 2, 0));
            const double above =
                n == 1 ? 0.0 : std::clamp(c - static_cast<double>(below), 0.0, 1.0);
            t[static_cast<std::size_t>(j)] = {below, above};
        }
        return t;
    };
    const std::vector<Tap> ts = taps(dims.samples, coarse.samples);
    const std::vector<Tap> tx = taps(dims.crosslines, coarse.crosslines);
    const std::vector<Tap> ti = taps(dims.inlines, coarse.inlines);
    std::vector<float> out(coarse.count());
    LevelProgress report(progress, coarse.inlines);
    // The fine inlines a coarse inline reads (one, where its weight above is zero), asked for
    // whole before they are read: a mapped volume otherwise faults its pages in one at a time
    // (it maps for random slices, without readahead), about 80 MB/s from this machine's disk
    // against 2 GB/s read ahead. Those of the next coarse inline too, so that the disk reads
    // while this one is worked out.
    const auto readAhead = [&](std::int64_t k) {
        if (!volume.isMapped() || k >= coarse.inlines) {
            return;
        }
        const Tap& a = ti[static_cast<std::size_t>(k)];
        (void)volume.inlineSlice(a.below);
        if (a.above > 0.0) {
            (void)volume.inlineSlice(a.below + 1);
        }
    };
    pool.run(coarse.inlines, [&](std::int64_t k, unsigned) {
        if (report.cancelled()) {
            return;
        }
        readAhead(k);
        readAhead(k + 1);
        const Tap& a = ti[static_cast<std::size_t>(k)];
        float* dest = out.data() + static_cast<std::size_t>(k) *
                                       static_cast<std::size_t>(coarse.crosslines * coarse.samples);
        for (std::int64_t y = 0; y < coarse.crosslines; ++y) {
            const Tap& b = tx[static_cast<std::size_t>(y)];
            for (std::int64_t x = 0; x < coarse.samples; ++x) {
                const Tap& c = ts[static_cast<std::size_t>(x)];
                double sum = 0.0;
                double weight = 0.0;
                for (int di = 0; di < 2; ++di) {
                    const double wi = di == 0 ? 1.0 - a.above : a.above;
                    for (int dy = 0; dy < 2; ++dy) {
                        const double wy = dy == 0 ? 1.0 - b.above : b.above;
                        for (int dx = 0; dx < 2; ++dx) {
                            const double w = wi * wy * (dx == 0 ? 1.0 - c.above : c.above);
                            if (w <= 0.0) {
                                continue;  // also keeps the index inside an axis of one
                            }
                            const float v = volume.at(c.below + dx, b.below + dy, a.below + di);
                            if (std::isfinite(v)) {
                                sum += w * static_cast<double>(v);
                                weight += w;
                            }
                        }
                    }
                }
                dest[y * coarse.samples + x] = weight > 0.0
                                                   ? static_cast<float>(sum / weight)
                                                   : std::numeric_limits<float>::quiet_NaN();
            }
        }
        report.inlineDone();
    });
    return finishedLevel(volume, placement, coarse, std::move(out), report);
}

std::vector<Level> levelChain(const volume::Volume& volume, const Placement& placement,
                              ThreadPool& pool, const LevelChainOptions& options,
                              const QuantizeProgress& progress) {
    if (options.stopSize < 2) {
        throw std::invalid_argument("levels of detail: the stop size must be at least 2");
    }
    if (volume.empty() || !volume.dims().valid()) {
        throw std::invalid_argument("levels of detail: the volume is empty");
    }
    const auto largest = [](const volume::Dims& d) {
        return std::max({d.samples, d.crosslines, d.inlines});
    };
    // The dimensions each level reads, for the chain's progress.
    std::vector<volume::Dims> inputs;
    for (volume::Dims d = volume.dims();
         largest(d) > options.stopSize &&
         (options.maxLevels <= 0 || static_cast<int>(inputs.size()) < options.maxLevels);
         d = coarserDims(d)) {
        inputs.push_back(d);
    }
    double total = 0.0;
    for (const volume::Dims& d : inputs) {
        total += static_cast<double>(d.count());
    }
    std::vector<Level> chain;
    chain.reserve(inputs.size());
    double done = 0.0;
    for (const volume::Dims& d : inputs) {
        const double share = static_cast<double>(d.count());
        const volume::Volume& from = chain.empty() ? volume : chain.back().volume;
        const Placement& at = chain.empty() ? placement : chain.back().placement;
        Level level =
            coarserLevel(from, at, pool, progressPart(progress, done / total, share / total));
        chain.push_back(std::move(level));
        done += share;
    }
    return chain;
}

}  // namespace seisview::render::detail
