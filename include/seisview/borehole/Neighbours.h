#pragma once
// The samples a node is estimated from: the K nearest by plain Euclidean distance (gstat's nmax,
// which measures distance without the variogram's anisotropy), optionally within a radius
// (maxdist) and at most so many from one borehole; of those, at most so many per octant
// (gstat's omax, which filters the chosen ones rather than searching further).

#include <cstddef>
#include <memory>
#include <vector>

#include "seisview/borehole/Samples.h"

namespace seisview::borehole {

struct SearchOptions {
    std::size_t neighbours = 0;   // the K nearest; 0: every sample (a global neighbourhood)
    double radius = 0.0;          // only samples this close; 0: no limit
    std::size_t perOctant = 0;    // of the chosen, the nearest this many per octant; 0: no limit
    std::size_t perBorehole = 0;  // at most this many from one borehole (the search goes on
                                  // to further boreholes to find K); 0: no limit

    bool plain() const { return radius == 0.0 && perOctant == 0 && perBorehole == 0; }
};

struct Neighbour {
    std::size_t index;  // into the samples
    double distanceSquared;
};

/// What one thread keeps between queries of a plain search: where the last query was and how far
/// its K-th neighbour lay. The next query, usually at the neighbouring node, then searches only
/// within that distance plus the step between them (the K it had still lie inside), which prunes
/// most of the tree from the start. The answer is the same as without it.
struct SearchHint {
    bool valid = false;
    double x = 0.0;
    double y = 0.0;
    double z = 0.0;
    double reach = 0.0;  // the distance of the last query's K-th neighbour
};

/// A k-d tree (nanoflann) over the samples' points. Thread-safe for queries.
class NeighbourSearch {
  public:
    NeighbourSearch(const std::vector<Sample>& samples, const SearchOptions& options);
    ~NeighbourSearch();
    NeighbourSearch(const NeighbourSearch&) = delete;
    NeighbourSearch& operator=(const NeighbourSearch&) = delete;

    /// The samples to use for a node, nearest first (equal distances by index); empty when none
    /// qualifies. Samples tied at the K-th distance are chosen in the tree's order, the same for
    /// every run and thread (gstat breaks such ties its own way).
    /// `exclude` (an index, or SIZE_MAX) is left out: leave-one-out cross-validation.
    void find(double x, double y, double z, std::vector<Neighbour>& out,
              std::size_t exclude = static_cast<std::size_t>(-1), SearchHint* hint = nullptr) const;
    const SearchOptions& options() const { return options_; }

  private:
    void keepPerOctant(std::vector<Neighbour>& chosen, double x, double y, double z) const;
    /// The plain K nearest, through the hint when it has one; false when the bound was too small.
    bool nearestWithin(const double query[3], std::size_t k, double bound,
                       std::vector<Neighbour>& out) const;

    struct Tree;
    const std::vector<Sample>& samples_;
    SearchOptions options_;
    std::unique_ptr<Tree> tree_;
};

}  // namespace seisview::borehole
