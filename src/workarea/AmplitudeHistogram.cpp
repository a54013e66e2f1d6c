#include "seisview/workarea/AmplitudeHistogram.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "seisview/workarea/WorkAreaError.h"
#include "seisview/workarea/WorkAreaWriter.h"

namespace seisview::workarea {
namespace {

constexpr int kKeyShift = 16;
constexpr const char* kFormat = "seisview amplitude histogram";
constexpr int kFormatVersion = 1;
// Bins 0x0000-0x007f hold -inf and negative NaN, 0xff80-0xffff +inf and NaN: no finite float.
constexpr std::uint32_t kFirstFiniteBin = 0x0080;
constexpr std::uint32_t kLastFiniteBin = 0xff7f;
// A magnitude's bin m is the positive bin 0x8000 + m and the negative bin 0x7fff - m.
constexpr std::uint32_t kZeroBin = 0x8000;

float floatOf(std::uint32_t bits) {
    float v;
    std::memcpy(&v, &bits, 4);
    return v;
}

float fromOrderKey(std::uint32_t key) {
    return floatOf((key & 0x80000000u) ? (key & 0x7fffffffu) : ~key);
}

std::vector<std::uint64_t> cumulativeOf(const std::vector<AmplitudeHistogram::Bin>& bins) {
    std::vector<std::uint64_t> cumulative;
    cumulative.reserve(bins.size());
    std::uint64_t total = 0;
    for (const AmplitudeHistogram::Bin& b : bins) {
        total += b.count;
        cumulative.push_back(total);
    }
    return cumulative;
}

// The value at `percent` of the samples in `bins`: found in its bin, interpolated linearly from
// the bin's lowest value (`low(key)`) to its highest, inside [lowest, highest] of the data.
template <typename Low, typename High>
double quantile(const std::vector<AmplitudeHistogram::Bin>& bins,
                const std::vector<std::uint64_t>& cumulative, double percent, const Low& low,
                const High& high, double lowest, double highest) {
    if (bins.empty()) {
        return 0.0;
    }
    const double rank =
        std::clamp(percent, 0.0, 100.0) / 100.0 * static_cast<double>(cumulative.back());
    // The first bin whose samples reach the rank: it holds the sample of that rank.
    const auto found = std::lower_bound(cumulative.begin(), cumulative.end(), rank,
                                        [](std::uint64_t c, double r) { return c < r; });
    const auto i = static_cast<std::size_t>(
        std::min<std::ptrdiff_t>(found - cumulative.begin(), bins.size() - 1));
    const auto count = static_cast<double>(bins[i].count);
    const double below = static_cast<double>(cumulative[i]) - count;
    const double lo = std::clamp<double>(low(bins[i].key), lowest, highest);
    const double hi = std::clamp<double>(high(bins[i].key), lowest, highest);
    return lo + (hi - lo) * std::clamp((rank - below) / count, 0.0, 1.0);
}

}  // namespace

std::uint32_t AmplitudeHistogram::binOf(float value) {
    std::uint32_t bits;
    std::memcpy(&bits, &value, 4);
    const std::uint32_t key = (bits & 0x80000000u) ? ~bits : (bits | 0x80000000u);
    return key >> kKeyShift;
}

float AmplitudeHistogram::binLow(std::uint32_t key) {
    return fromOrderKey(key << kKeyShift);
}

float AmplitudeHistogram::binHigh(std::uint32_t key) {
    return fromOrderKey((key << kKeyShift) | 0xffffu);
}

AmplitudeHistogram::AmplitudeHistogram(std::vector<Bin> bins, double min, double max)
    : bins_(std::move(bins)), min_(min), max_(max) {
    for (std::size_t i = 0; i < bins_.size(); ++i) {
        const Bin& b = bins_[i];
        if (b.count == 0 || b.key < kFirstFiniteBin || b.key > kLastFiniteBin ||
            (i > 0 && b.key <= bins_[i - 1].key)) {
            throw std::invalid_argument("histogram bin " + std::to_string(i) +
                                        " is empty, of no finite float, or out of order");
        }
    }
    if (bins_.empty()) {
        min_ = max_ = 0.0;
        return;
    }
    if (!std::isfinite(min_) || !std::isfinite(max_) || min_ > max_ ||
        min_ < binLow(bins_.front().key) || min_ > binHigh(bins_.front().key) ||
        max_ < binLow(bins_.back().key) || max_ > binHigh(bins_.back().key)) {
        throw std::invalid_argument("the histogram's minimum and maximum are not in its end bins");
    }
    cumulative_ = cumulativeOf(bins_);
    // Magnitudes: the negative bins run from the largest magnitude down, the positive ones up;
    // merged by magnitude bin, in increasing order.
    std::vector<Bin> negative;
    std::vector<Bin> positive;
    for (const Bin& b : bins_) {
        (b.key >= kZeroBin ? positive : negative).push_back(b);
    }
    std::reverse(negative.begin(), negative.end());
    auto n = negative.begin();
    auto p = positive.begin();
    while (n != negative.end() || p != positive.end()) {
        const std::uint32_t nm = n != negative.end() ? (kZeroBin - 1) - n->key : UINT32_MAX;
        const std::uint32_t pm = p != positive.end() ? p->key - kZeroBin : UINT32_MAX;
        const std::uint32_t m = std::min(nm, pm);
        std::uint64_t count = 0;
        if (nm == m) {
            count += (n++)->count;
        }
        if (pm == m) {
            count += (p++)->count;
        }
        magnitudeBins_.push_back({m, count});
    }
    magnitudeCumulative_ = cumulativeOf(magnitudeBins_);
}

double AmplitudeHistogram::percentile(double percent) const {
    // The two bins at zero (zeros and subnormals of either sign, 1e-40 wide) read as zero: dead
    // traces and mutes are zeros, and a percentile among them is zero, not 1e-40.
    const auto low = [](std::uint32_t key) {
        return key == kZeroBin || key == kZeroBin - 1 ? 0.0f : binLow(key);
    };
    const auto high = [](std::uint32_t key) {
        return key == kZeroBin || key == kZeroBin - 1 ? 0.0f : binHigh(key);
    };
    return quantile(bins_, cumulative_, percent, low, high, min_, max_);
}

double AmplitudeHistogram::absolutePercentile(double percent) const {
    // A magnitude bin m covers the same magnitudes as the positive bin 0x8000 + m.
    const auto low = [](std::uint32_t m) { return m == 0 ? 0.0f : binLow(kZeroBin + m); };
    const auto high = [](std::uint32_t m) { return m == 0 ? 0.0f : binHigh(kZeroBin + m); };
    const double smallest = min_ >= 0.0 ? min_ : (max_ <= 0.0 ? -max_ : 0.0);
    const double largest = std::max(std::fabs(min_), std::fabs(max_));
    return quantile(magnitudeBins_, magnitudeCumulative_, percent, low, high, smallest, largest);
}

std::string AmplitudeHistogram::toJson() const {
    // A run bridges a gap of a few empty bins with zeros: shorter than starting a new run
    // (integer-valued data, an int16 survey's, leave gaps between its bins near zero).
    constexpr std::uint32_t kLongestBridge = 4;
    nlohmann::ordered_json runs = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < bins_.size();) {
        nlohmann::ordered_json run = nlohmann::ordered_json::array({bins_[i].key});
        std::size_t j = i;
        run.push_back(bins_[j++].count);
        while (j < bins_.size() && bins_[j].key - bins_[j - 1].key <= kLongestBridge + 1) {
            for (std::uint32_t k = bins_[j - 1].key + 1; k < bins_[j].key; ++k) {
                run.push_back(0);
            }
            run.push_back(bins_[j++].count);
        }
        runs.push_back(std::move(run));
        i = j;
    }
    nlohmann::ordered_json j;
    j["format"] = kFormat;
    j["version"] = kFormatVersion;
    j["bins_per_octave"] = kBinsPerOctave;
    j["samples"] = count();
    j["min"] = min_;
    j["max"] = max_;
    j["runs"] = std::move(runs);
    return j.dump() + "\n";
}

AmplitudeHistogram AmplitudeHistogram::fromJson(const std::string& text,
                                                const std::string& origin) {
    const auto j = nlohmann::json::parse(text, nullptr, false);
    const auto fail = [&](const std::string& what) {
        return WorkAreaError(origin, "not an amplitude histogram this seisview reads: " + what);
    };
    if (!j.is_object() || j.value("format", "") != kFormat) {
        throw fail("no \"format\": \"" + std::string(kFormat) + "\"");
    }
    try {
        if (j.at("version").get<int>() != kFormatVersion ||
            j.at("bins_per_octave").get<int>() != kBinsPerOctave) {
            throw fail("version " + j.at("version").dump() + ", " + j.at("bins_per_octave").dump() +
                       " bins per octave");
        }
        std::vector<Bin> bins;
        for (const auto& run : j.at("runs")) {
            if (!run.is_array() || run.size() < 2) {
                throw fail("a run is not [first key, count, ...]");
            }
            const auto first = run[0].get<std::uint32_t>();
            if (first > kLastFiniteBin || run.size() - 1 > kLastFiniteBin - first + 1) {
                throw fail("a run goes beyond the bins of finite floats");
            }
            for (std::size_t k = 1; k < run.size(); ++k) {
                if (const auto count = run[k].get<std::uint64_t>(); count != 0) {
                    bins.push_back({first + static_cast<std::uint32_t>(k - 1), count});
                }
            }
        }
        AmplitudeHistogram h(std::move(bins), j.at("min").get<double>(), j.at("max").get<double>());
        if (h.count() != j.at("samples").get<std::uint64_t>()) {
            throw fail("its bins do not add up to its sample count");
        }
        return h;
    } catch (const nlohmann::json::exception& e) {
        throw fail(e.what());
    } catch (const std::invalid_argument& e) {
        throw fail(e.what());
    }
}

std::optional<AmplitudeHistogram> readAmplitudeHistogram(const std::string& folder,
                                                         const Statistics& statistics) {
    if (statistics.histogramPath.empty()) {
        return std::nullopt;
    }
    const std::string path = (std::filesystem::path(folder) / statistics.histogramPath).string();
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw WorkAreaError(path, "the amplitude histogram the manifest names cannot be read");
    }
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    AmplitudeHistogram h = AmplitudeHistogram::fromJson(text, path);
    if (h.count() != statistics.samples) {
        throw WorkAreaError(path, "the amplitude histogram counts " + std::to_string(h.count()) +
                                      " samples, the manifest " +
                                      std::to_string(statistics.samples));
    }
    return h;
}

void addAmplitudeHistogram(WorkAreaWriter& writer, const AmplitudeHistogram& histogram,
                           Statistics& statistics) {
    writer.addFile(kHistogramName, histogram.toJson());
    statistics.histogramPath = kHistogramName;
}

}  // namespace seisview::workarea
