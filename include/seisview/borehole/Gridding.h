#pragma once
// Boreholes onto a regular grid: every node estimated in parallel slabs of rows, streamed into a
// kriged work area's volume files (nothing held twice, memory bounded whatever the grid).

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "seisview/borehole/Kriging.h"
#include "seisview/borehole/Samples.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/WorkAreaError.h"

namespace seisview::borehole {

/// Nodes on x, y, z (x fastest): `count` nodes from `first` to `last` on each axis, both on the
/// grid.
struct GridSpec {
    std::array<std::int64_t, 3> count{1, 1, 1};
    std::array<double, 3> first{};
    std::array<double, 3> last{};

    /// The spacing along an axis; an axis of one node gets spacing 1 (VTK needs one).
    double step(int axis) const {
        return count[axis] > 1 ? (last[axis] - first[axis]) / static_cast<double>(count[axis] - 1)
                               : 1.0;
    }
    double at(int axis, std::int64_t index) const {
        return count[axis] > 1 ? first[axis] + step(axis) * static_cast<double>(index)
                               : first[axis];
    }
    std::uint64_t nodes() const {
        return static_cast<std::uint64_t>(count[0]) * static_cast<std::uint64_t>(count[1]) *
               static_cast<std::uint64_t>(count[2]);
    }
    /// Throws std::invalid_argument when counts are not positive, a bound is not finite, or an
    /// axis of several nodes has first == last.
    void validate() const;
};

/// The arrays a method gives, in the order the sink receives them: the first is the volume.
/// ordinary/simple: estimate, variance (and, on formation codes, the rounded code);
/// indicator: formation (the most probable code), probability; idw: estimate.
std::vector<std::string> outputArrays(Method method, bool categorical);

struct GriddingOptions {
    EstimatorOptions estimator;
    GridSpec grid;
    unsigned threads = 0;  // 0: one per core
};

struct GriddingProgress {
    double fraction = 0.0;  // of the nodes
    double seconds = 0.0;
};
/// Called about ten times a second from the calling thread; false cancels.
using GriddingCallback = std::function<bool(const GriddingProgress&)>;

/// Receives `count` consecutive nodes from node `first` (x fastest), one pointer per output
/// array; called from the worker threads at once, each with nodes of its own.
using GridSink =
    std::function<void(std::uint64_t first, std::size_t count, const std::vector<const float*>&)>;

struct GriddingStats {
    std::uint64_t nodes = 0;
    std::uint64_t unestimated = 0;  // no sample within the search: NaN
    std::uint64_t systemsSolved = 0;
    std::uint64_t systemsReused = 0;
    double seconds = 0.0;
    bool cancelled = false;
};

/// Estimates every node of options.grid from `samples` and hands the values to `sink`. Formation
/// samples (samples.categorical()) are needed for indicator kriging.
GriddingStats estimateGrid(const SampleSet& samples, const GriddingOptions& options,
                           const GridSink& sink, const GriddingCallback& progress = {});

struct KrigeOptions {
    GriddingOptions gridding;
    bool overwrite = false;
    /// Added to the manifest's "kriging" object (a JSON object as text): the fit, the experimental
    /// variogram, what the command line asked for.
    std::string extraJson;
};

struct KrigeResult {
    std::string path;  // the work area, absolute
    workarea::Manifest manifest;
    GriddingStats stats;
    std::vector<std::string> warnings;
};

/// Thrown when the callback cancelled; nothing is left behind.
class KrigingCancelled : public workarea::WorkAreaError {
  public:
    using workarea::WorkAreaError::WorkAreaError;
};

/// Grids `samples` into a kriged work area at `target` through the atomic work-area writer: the
/// work area appears whole or not at all. Throws workarea::WorkAreaError (target, space, I/O),
/// std::invalid_argument (options), KrigingCancelled.
KrigeResult krigeToWorkArea(const SampleSet& samples, const std::string& target,
                            const KrigeOptions& options, const GriddingCallback& progress = {});

}  // namespace seisview::borehole
