#include "seisview/volume/WorkAreaHistogram.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "seisview/workarea/AmplitudeTally.h"
#include "seisview/workarea/AtomicFile.h"

namespace seisview::volume {
namespace {

std::string cacheFile(const DerivedCache& cache) {
    return (std::filesystem::path(cache.folder) / kHistogramCacheName).string();
}

// The cache's "checksum": FNV-1a (64-bit) of the rest of its object as nlohmann::json dumps it,
// in 16 hex digits: the counts adding up to the manifest's leave a bin's key, the minimum and
// the maximum unchecked. A few KB, so byte by byte (the render caches' hash is a layer above).
std::string checksumOf(const nlohmann::json& j) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const char c : j.dump()) {
        h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
    }
    char hex[17];
    std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
    return hex;
}

// The cached histogram, while it was made from this volume (its key), is whole (its checksum)
// and counts what the manifest says; nothing for anything else (missing, stale, damaged).
std::optional<workarea::AmplitudeHistogram> readCache(const DerivedCache& cache,
                                                      std::uint64_t samples) {
    std::ifstream in(cacheFile(cache), std::ios::binary);
    if (!in) {
        return std::nullopt;
    }
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto j = nlohmann::json::parse(text, nullptr, false);
    if (!j.is_object() || !j.contains("key") || j["key"] != cache.key || !j.contains("histogram") ||
        !j.contains("checksum") || text != j.dump() + "\n") {
        return std::nullopt;  // not (or no longer) exactly what writeCache wrote
    }
    const nlohmann::json stored = j["checksum"];
    j.erase("checksum");
    if (stored != checksumOf(j)) {
        return std::nullopt;
    }
    try {
        workarea::AmplitudeHistogram h =
            workarea::AmplitudeHistogram::fromJson(j["histogram"].dump(), cacheFile(cache));
        if (samples != 0 && h.count() != samples) {
            return std::nullopt;
        }
        return h;
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

void writeCache(const DerivedCache& cache, const workarea::AmplitudeHistogram& histogram) {
    nlohmann::json j;
    j["key"] = cache.key;
    j["histogram"] = nlohmann::json::parse(histogram.toJson());
    j["checksum"] = checksumOf(j);
    const std::string text = j.dump() + "\n";
    workarea::writeFileAtomically(
        cacheFile(cache), "the amplitude histogram's cache",
        [&](std::ostream& out) {
            out.write(text.data(), static_cast<std::streamsize>(text.size()));
        },
        /*makeFolder=*/true);
}

}  // namespace

workarea::AmplitudeHistogram computeAmplitudeHistogram(const Volume& volume,
                                                       const std::vector<std::uint8_t>& traceMask) {
    if (volume.empty()) {
        return {};
    }
    const Dims& d = volume.dims();
    const std::uint64_t traces =
        static_cast<std::uint64_t>(d.crosslines) * static_cast<std::uint64_t>(d.inlines);
    const auto samples = static_cast<std::size_t>(d.samples);
    const bool masked = !traceMask.empty();
    const Volume::SequentialPass pass(volume);
    workarea::AmplitudeTally tally;
    for (std::uint64_t t = 0; t < traces; ++t) {
        if (masked && (t >= traceMask.size() || traceMask[t] == 0)) {
            continue;  // a missing trace's fill is no amplitude, as conversion counts them
        }
        tally.add(volume.data() + t * samples, samples);
    }
    return tally.histogram();
}

workarea::AmplitudeHistogram loadAmplitudeHistogram(const OpenWorkArea& area) {
    const workarea::Statistics& statistics = area.manifest.statistics;
    try {
        if (auto stored = workarea::readAmplitudeHistogram(area.path, statistics)) {
            return std::move(*stored);
        }
    } catch (const std::exception&) {
        // A damaged file is worked out again below: never a clip without a histogram.
    }
    const std::optional<DerivedCache>& cache = area.volume.derivedCache();
    if (cache) {
        if (auto cached = readCache(*cache, statistics.samples)) {
            return std::move(*cached);
        }
    }
    workarea::AmplitudeHistogram made = computeAmplitudeHistogram(area.volume, area.traceMask);
    if (cache && !area.volume.damaged()) {  // counted from zeros where a file was cut short
        try {
            writeCache(*cache, made);
        } catch (const std::exception&) {
            // The cache only saves the next opening a pass: a read-only work area still clips.
        }
    }
    return made;
}

const workarea::AmplitudeHistogram& amplitudeHistogram(OpenWorkArea& area) {
    if (area.histogram == nullptr) {
        area.histogram =
            std::make_shared<const workarea::AmplitudeHistogram>(loadAmplitudeHistogram(area));
    }
    return *area.histogram;
}

}  // namespace seisview::volume
