#include "seisview/borehole/Gridding.h"

#include <sys/stat.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "seisview/workarea/AmplitudeTally.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkAreaWriter.h"
#include "seisview/workarea/Workers.h"

namespace seisview::borehole {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// The rounded ordinary-kriged code, as R's round() (halves to even), kept to the table's codes.
float roundedCode(double estimate, std::size_t formations) {
    if (!std::isfinite(estimate)) {
        return std::numeric_limits<float>::quiet_NaN();
    }
    const double code = std::nearbyint(estimate);
    return static_cast<float>(std::clamp(code, 1.0, static_cast<double>(formations)));
}

}  // namespace

void GridSpec::validate() const {
    static const char* names[3] = {"x", "y", "z"};
    for (int axis = 0; axis < 3; ++axis) {
        const std::string name = names[axis];
        if (count[axis] < 1) {
            throw std::invalid_argument("the grid needs at least one node along " + name);
        }
        if (!std::isfinite(first[axis]) || !std::isfinite(last[axis])) {
            throw std::invalid_argument("the grid's bounds along " + name + " must be numbers");
        }
        if (count[axis] > 1 && !(last[axis] > first[axis])) {
            throw std::invalid_argument("the grid's last node along " + name +
                                        " must lie beyond its first");
        }
    }
    std::uint64_t total = 0;
    if (__builtin_mul_overflow(static_cast<std::uint64_t>(count[0]),
                               static_cast<std::uint64_t>(count[1]), &total) ||
        __builtin_mul_overflow(total, static_cast<std::uint64_t>(count[2]), &total) ||
        total > (std::uint64_t{1} << 40)) {
        throw std::invalid_argument("the grid has too many nodes");
    }
}

std::vector<std::string> outputArrays(Method method, bool categorical) {
    switch (method) {
        case Method::Ordinary:
        case Method::Simple:
            if (categorical) {
                return {"estimate", "variance", "rounded_code"};
            }
            return {"estimate", "variance"};
        case Method::Indicator:
            return {"formation", "probability"};
        case Method::Idw:
            return {"estimate"};
    }
    return {};
}

GriddingStats estimateGrid(const SampleSet& set, const GriddingOptions& options,
                           const GridSink& sink, const GriddingCallback& progress) {
    const auto start = Clock::now();
    const GridSpec& grid = options.grid;
    grid.validate();
    const Method method = options.estimator.method;
    if (set.samples.empty()) {
        throw std::invalid_argument(set.path + ": no samples to grid");
    }
    if (method == Method::Indicator && !set.categorical()) {
        throw std::invalid_argument(set.path +
                                    ": indicator kriging needs formations, and these samples "
                                    "hold values");
    }
    const std::size_t formations = set.formations.size();
    const std::size_t arrays = outputArrays(method, set.categorical()).size();
    const NeighbourSearch search(set.samples, options.estimator.search);
    // Checks the options once, on this thread, before any worker starts.
    { const Estimator check(set.samples, search, options.estimator); }

    const std::int64_t nx = grid.count[0], ny = grid.count[1], nz = grid.count[2];
    const std::int64_t rowsPerUnit = std::clamp<std::int64_t>(65536 / nx, 1, ny);
    const std::int64_t unitsPerPlane = (ny + rowsPerUnit - 1) / rowsPerUnit;
    const std::int64_t units = unitsPerPlane * nz;
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const unsigned threads = static_cast<unsigned>(std::clamp<std::int64_t>(
        options.threads != 0 ? options.threads : cores, 1, std::min<std::int64_t>(256, units)));

    std::atomic<std::int64_t> nextUnit{0};
    std::atomic<std::uint64_t> doneNodes{0};
    std::atomic<bool> stop{false};
    std::mutex mutex;
    GriddingStats stats;
    stats.nodes = grid.nodes();

    const auto work = [&] {
        Estimator estimator(set.samples, search, options.estimator);
        std::vector<std::vector<float>> buffers(
            arrays, std::vector<float>(static_cast<std::size_t>(rowsPerUnit * nx)));
        std::vector<const float*> pointers(arrays);
        std::vector<double> probabilities;
        std::uint64_t unestimated = 0;
        const float nan = std::numeric_limits<float>::quiet_NaN();
        while (!stop.load(std::memory_order_relaxed)) {
            const std::int64_t unit = nextUnit.fetch_add(1);
            if (unit >= units) {
                break;
            }
            const std::int64_t k = unit / unitsPerPlane;
            const std::int64_t j0 = (unit % unitsPerPlane) * rowsPerUnit;
            const std::int64_t j1 = std::min(ny, j0 + rowsPerUnit);
            const double z = grid.at(2, k);
            std::size_t slot = 0;
            for (std::int64_t j = j0; j < j1; ++j) {
                const double y = grid.at(1, j);
                for (std::int64_t i = 0; i < nx; ++i, ++slot) {
                    if (!estimator.weigh(grid.at(0, i), y, z)) {
                        ++unestimated;
                        for (auto& b : buffers) {
                            b[slot] = nan;
                        }
                        continue;
                    }
                    if (method == Method::Indicator) {
                        const std::size_t best =
                            indicatorProbabilities(set.samples, estimator.neighbours(),
                                                   estimator.weights(), formations, probabilities);
                        buffers[0][slot] = static_cast<float>(best + 1);
                        buffers[1][slot] = static_cast<float>(probabilities[best]);
                        continue;
                    }
                    const double estimate = estimator.estimate();
                    buffers[0][slot] = static_cast<float>(estimate);
                    if (arrays > 1) {
                        buffers[1][slot] = static_cast<float>(estimator.variance());
                    }
                    if (arrays > 2) {
                        buffers[2][slot] = roundedCode(estimate, formations);
                    }
                }
            }
            for (std::size_t a = 0; a < arrays; ++a) {
                pointers[a] = buffers[a].data();
            }
            sink(static_cast<std::uint64_t>((k * ny + j0) * nx), slot, pointers);
            doneNodes.fetch_add(slot, std::memory_order_relaxed);
        }
        std::lock_guard<std::mutex> lock(mutex);
        stats.unestimated += unestimated;
        stats.systemsSolved += estimator.systemsSolved();
        stats.systemsReused += estimator.systemsReused();
    };

    std::function<bool()> poll;
    if (progress) {
        poll = [&] {
            return progress(
                {static_cast<double>(doneNodes.load()) / static_cast<double>(stats.nodes),
                 secondsSince(start)});
        };
    }
    stats.cancelled = !workarea::runWorkers(
        threads, [&](unsigned) { work(); }, stop, poll);
    stats.seconds = secondsSince(start);
    return stats;
}

namespace {

std::string arrayDescription(const std::string& name) {
    if (name == "variance")
        return "kriging variance of the estimate";
    if (name == "rounded_code")
        return "the estimate rounded to the nearest formation code";
    if (name == "probability")
        return "indicator kriging's probability of the formation shown";
    if (name == "formation")
        return "the most probable formation's code";
    return "the estimate";
}

nlohmann::ordered_json variogramJson(const Variogram& v) {
    nlohmann::ordered_json structures = nlohmann::ordered_json::array();
    for (const Structure& s : v.structures()) {
        nlohmann::ordered_json j{{"model", modelShortName(s.type)}, {"psill", s.partialSill}};
        if (s.type != ModelType::Nugget) {
            j["range"] = s.range;
            const Anisotropy& a = s.anisotropy;
            j["anisotropy"] = {a.azimuthDeg, a.dipDeg, a.rotationDeg, a.ratioMinor,
                               a.ratioVertical};
        }
        structures.push_back(j);
    }
    return structures;
}

}  // namespace

KrigeResult krigeToWorkArea(const SampleSet& set, const std::string& target,
                            const KrigeOptions& options, const GriddingCallback& progress) {
    const GriddingOptions& g = options.gridding;
    g.grid.validate();
    const Method method = g.estimator.method;
    const std::vector<std::string> names = outputArrays(method, set.categorical());
    std::array<std::int64_t, 3> dims = g.grid.count;
    std::array<workarea::GridAxis, 3> axes;
    static const char* axisNames[3] = {"x", "y", "z"};
    for (std::size_t axis = 0; axis < 3; ++axis) {
        axes[axis] = {axisNames[axis], g.grid.first[axis], g.grid.step(static_cast<int>(axis)),
                      dims[axis], ""};
    }
    const workarea::VolumePlacement placement = workarea::gridPlacement(axes[0], axes[1], axes[2]);
    std::vector<workarea::VtiLayout> layouts;
    std::uint64_t bytes = 0;
    for (const std::string& name : names) {
        layouts.push_back(workarea::vtiLayout(dims, placement, name));
        bytes += layouts.back().fileSize();
    }
    workarea::WorkAreaWriter writer(target, options.overwrite, bytes + (1u << 20));
    std::vector<workarea::WorkAreaWriter::VolumeFile*> files;
    for (std::size_t a = 0; a < names.size(); ++a) {
        files.push_back(
            &writer.addVolume(a == 0 ? workarea::kVolumeName : names[a] + ".vti", layouts[a]));
    }
    std::mutex tallyMutex;
    workarea::AmplitudeTally tally;
    const auto sink = [&](std::uint64_t first, std::size_t count,
                          const std::vector<const float*>& values) {
        for (std::size_t a = 0; a < files.size(); ++a) {
            files[a]->write(first, values[a], count);
        }
        workarea::AmplitudeTally piece;
        piece.add(values[0], count);
        std::lock_guard<std::mutex> lock(tallyMutex);
        tally.merge(piece);
    };
    const GriddingStats stats = estimateGrid(set, g, sink, progress);
    if (stats.cancelled) {
        throw KrigingCancelled(writer.targetPath(), "kriging cancelled");
    }

    workarea::Manifest m;
    m.kind = workarea::WorkAreaKind::Kriged;
    m.created = workarea::utcNow();
    std::error_code error;
    // A file's path made absolute; a database connection string (samples from a well store
    // server) kept as it is.
    const bool url = set.path.find("://") != std::string::npos;
    m.source.path =
        url ? set.path : std::filesystem::absolute(set.path, error).lexically_normal().string();
    struct stat info {};
    if (::stat(set.path.c_str(), &info) == 0) {
        m.source.size = static_cast<std::uint64_t>(info.st_size);
        m.source.modificationTimeNs =
            static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1000000000 + info.st_mtim.tv_nsec;
    }
    m.source.endian.clear();
    m.volume.path = workarea::kVolumeName;
    m.volume.array = names[0];
    m.volume.offset = layouts[0].dataOffset;
    m.volume.axes = {"x", "y", "z"};
    m.grid = axes;
    m.placement = placement;
    for (std::size_t a = 1; a < names.size(); ++a) {
        m.arrays.push_back(
            {names[a], names[a] + ".vti", layouts[a].dataOffset, arrayDescription(names[a])});
    }
    for (const Formation& f : set.formations) {
        m.formations.push_back({f.code, f.name, f.colour});
    }
    m.statistics = tally.statistics();
    workarea::addAmplitudeHistogram(writer, tally.histogram(), m.statistics);

    nlohmann::ordered_json k;
    k["method"] = methodName(method);
    if (method != Method::Idw) {
        k["variogram"] = variogramJson(g.estimator.variogram);
    } else {
        k["power"] = g.estimator.power;
    }
    if (method == Method::Simple) {
        k["mean"] = g.estimator.mean;
    }
    const SearchOptions& s = g.estimator.search;
    nlohmann::ordered_json search;
    search["neighbours"] = s.neighbours;  // 0: every sample
    if (s.radius > 0.0)
        search["radius"] = s.radius;
    if (s.perOctant > 0)
        search["per_octant"] = s.perOctant;
    if (s.perBorehole > 0)
        search["per_borehole"] = s.perBorehole;
    k["search"] = search;
    k["samples"] = {{"count", set.samples.size()},
                    {"rows", set.rows},
                    {"skipped_rows", set.skippedRows},
                    {"merged", set.mergedSamples},
                    {"wells", set.wells.size()},
                    {"value", set.valueName},
                    {"notes", set.notes}};
    k["nodes"] = {{"total", stats.nodes},
                  {"unestimated", stats.unestimated},
                  {"systems_solved", stats.systemsSolved},
                  {"systems_reused", stats.systemsReused}};
    k["seconds"] = stats.seconds;
    if (!options.extraJson.empty()) {
        const auto extra = nlohmann::ordered_json::parse(options.extraJson);
        for (const auto& [key, value] : extra.items()) {
            k[key] = value;
        }
    }
    m.krigingJson = k.dump();
    writer.addFile(workarea::kManifestName, workarea::toJson(m));
    if (progress && !progress({1.0, stats.seconds})) {
        throw KrigingCancelled(writer.targetPath(), "kriging cancelled");
    }
    KrigeResult result;
    result.warnings = writer.commit();
    result.path = writer.targetPath();
    result.manifest = m;
    result.stats = stats;
    if (stats.unestimated > 0) {
        result.warnings.push_back(std::to_string(stats.unestimated) +
                                  " nodes have no sample within the search and hold NaN");
    }
    return result;
}

}  // namespace seisview::borehole
