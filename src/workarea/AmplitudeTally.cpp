#include "seisview/workarea/AmplitudeTally.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace seisview::workarea {
namespace {

constexpr int kKeyShift = 16;
constexpr std::size_t kBins = std::size_t{1} << (32 - kKeyShift);
constexpr int kLanes = 8;

std::uint32_t bitsOf(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    return bits;
}

// A key whose unsigned order is the floats' order: negatives flipped, positives above them.
std::uint32_t orderKey(float v) {
    const std::uint32_t bits = bitsOf(v);
    return (bits & 0x80000000u) ? ~bits : (bits | 0x80000000u);
}

bool isFiniteBits(std::uint32_t bits) {
    return (bits & 0x7f800000u) != 0x7f800000u;
}

}  // namespace

AmplitudeTally::AmplitudeTally()
    : min_(std::numeric_limits<float>::infinity()),
      max_(-std::numeric_limits<float>::infinity()),
      histogram_(kBins, 0) {}

void AmplitudeTally::add(const float* values, std::size_t count) {
    // NaN and infinities are rare: look for them with a loop the compiler vectorises, and take
    // the slow path only for a block that has them.
    std::uint32_t special = 0;
    for (std::size_t i = 0; i < count; ++i) {
        special += !isFiniteBits(bitsOf(values[i]));
    }
    if (special != 0) {
        for (std::size_t i = 0; i < count; ++i) {
            if (isFiniteBits(bitsOf(values[i]))) {
                add(values + i, 1);
            } else {
                ++nonFinite_;
            }
        }
        return;
    }
    // Lanes let min, max and the sums vectorise without reassociation flags.
    float lo[kLanes];
    float hi[kLanes];
    double sum[kLanes] = {};
    double squares[kLanes] = {};
    std::fill(lo, lo + kLanes, min_);
    std::fill(hi, hi + kLanes, max_);
    std::size_t i = 0;
    for (; i + kLanes <= count; i += kLanes) {
        for (int k = 0; k < kLanes; ++k) {
            const float v = values[i + k];
            lo[k] = std::min(lo[k], v);
            hi[k] = std::max(hi[k], v);
            sum[k] += v;
            squares[k] += static_cast<double>(v) * v;
        }
    }
    double total = 0.0;
    double totalSquares = 0.0;
    for (int k = 0; k < kLanes; ++k) {
        min_ = std::min(min_, lo[k]);
        max_ = std::max(max_, hi[k]);
        total += sum[k];
        totalSquares += squares[k];
    }
    for (; i < count; ++i) {
        const float v = values[i];
        min_ = std::min(min_, v);
        max_ = std::max(max_, v);
        total += v;
        totalSquares += static_cast<double>(v) * v;
    }
    sum_ += total;
    sumOfSquares_ += totalSquares;
    finite_ += count;
    for (std::size_t j = 0; j < count; ++j) {
        ++histogram_[orderKey(values[j]) >> kKeyShift];
    }
}

void AmplitudeTally::merge(const AmplitudeTally& other) {
    min_ = std::min(min_, other.min_);
    max_ = std::max(max_, other.max_);
    sum_ += other.sum_;
    sumOfSquares_ += other.sumOfSquares_;
    finite_ += other.finite_;
    nonFinite_ += other.nonFinite_;
    for (std::size_t b = 0; b < kBins; ++b) {
        histogram_[b] += other.histogram_[b];
    }
}

double AmplitudeTally::percentile(double percent) const {
    return histogram().percentile(percent);
}

AmplitudeHistogram AmplitudeTally::histogram() const {
    std::vector<AmplitudeHistogram::Bin> bins;
    for (std::size_t b = 0; b < kBins; ++b) {
        if (histogram_[b] != 0) {
            bins.push_back({static_cast<std::uint32_t>(b), histogram_[b]});
        }
    }
    if (bins.empty()) {
        return {};
    }
    return {std::move(bins), min_, max_};
}

Statistics AmplitudeTally::statistics() const {
    Statistics s;
    s.samples = finite_;
    s.nonFinite = nonFinite_;
    if (finite_ == 0) {
        return s;
    }
    s.min = min_;
    s.max = max_;
    s.mean = sum_ / static_cast<double>(finite_);
    s.rms = std::sqrt(sumOfSquares_ / static_cast<double>(finite_));
    const AmplitudeHistogram h = histogram();
    for (double p : kPercentiles) {
        s.percentiles.emplace_back(p, h.percentile(p));
    }
    return s;
}

}  // namespace seisview::workarea
