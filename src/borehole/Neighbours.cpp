#include "seisview/borehole/Neighbours.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <unordered_map>

namespace seisview::borehole {

// nanoflann's dataset adaptor: the points relative to their centroid, so that squared distances
// of survey coordinates (millions of metres) keep their digits.
struct NeighbourSearch::Tree {
    struct Cloud {
        std::vector<std::array<double, 3>> points;
        std::size_t kdtree_get_point_count() const { return points.size(); }
        double kdtree_get_pt(std::size_t point, std::size_t dim) const {
            return points[point][dim];
        }
        template <class Box>
        bool kdtree_get_bbox(Box&) const {
            return false;
        }
    };
    using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>,
                                                      Cloud, 3, std::size_t>;

    Cloud cloud;
    std::array<double, 3> centre{};
    std::unique_ptr<Index> index;
};

NeighbourSearch::NeighbourSearch(const std::vector<Sample>& samples, const SearchOptions& options)
    : samples_(samples), options_(options), tree_(std::make_unique<Tree>()) {
    for (const Sample& s : samples) {
        tree_->centre[0] += s.x;
        tree_->centre[1] += s.y;
        tree_->centre[2] += s.z;
    }
    if (!samples.empty()) {
        for (double& c : tree_->centre) {
            c /= static_cast<double>(samples.size());
        }
    }
    tree_->cloud.points.reserve(samples.size());
    for (const Sample& s : samples) {
        tree_->cloud.points.push_back(
            {s.x - tree_->centre[0], s.y - tree_->centre[1], s.z - tree_->centre[2]});
    }
    tree_->index = std::make_unique<Tree::Index>(3, tree_->cloud,
                                                 nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree_->index->buildIndex();
}

NeighbourSearch::~NeighbourSearch() = default;

namespace {

// gstat's octants: one bit per axis, set where the sample lies above the node.
int octantOf(const Sample& s, double x, double y, double z) {
    return (s.x > x ? 1 : 0) | (s.y > y ? 2 : 0) | (s.z > z ? 4 : 0);
}

// nanoflann's KNNResultSet with its K-th distance starting at a known bound instead of infinity:
// the tree is pruned to that distance from the first leaf on.
class BoundedResults {
  public:
    BoundedResults(std::size_t capacity, std::size_t* indices, double* distances, double bound)
        : capacity_(capacity), indices_(indices), distances_(distances) {
        distances_[capacity_ - 1] = bound;
    }
    std::size_t size() const { return count_; }
    bool full() const { return count_ == capacity_; }
    bool addPoint(double distance, std::size_t index) {
        std::size_t i = count_;
        for (; i > 0; --i) {
            if (distances_[i - 1] > distance) {
                if (i < capacity_) {
                    distances_[i] = distances_[i - 1];
                    indices_[i] = indices_[i - 1];
                }
            } else {
                break;
            }
        }
        if (i < capacity_) {
            distances_[i] = distance;
            indices_[i] = index;
        }
        if (count_ < capacity_) {
            ++count_;
        }
        return true;
    }
    double worstDist() const { return distances_[capacity_ - 1]; }

  private:
    std::size_t capacity_;
    std::size_t count_ = 0;
    std::size_t* indices_;
    double* distances_;
};

bool nearer(const Neighbour& a, const Neighbour& b) {
    return a.distanceSquared < b.distanceSquared ||
           (a.distanceSquared == b.distanceSquared && a.index < b.index);
}

}  // namespace

// gstat's omax: of the neighbours chosen (the nearest nmax within maxdist) the nearest few in
// each octant are kept; unlike GSLIB's octant search it does not reach further to fill them.
void NeighbourSearch::keepPerOctant(std::vector<Neighbour>& chosen, double x, double y,
                                    double z) const {
    if (options_.perOctant == 0) {
        return;
    }
    std::array<std::size_t, 8> inOctant{};
    std::size_t kept = 0;
    for (const Neighbour& c : chosen) {
        std::size_t& count =
            inOctant[static_cast<std::size_t>(octantOf(samples_[c.index], x, y, z))];
        if (count < options_.perOctant) {
            ++count;
            chosen[kept++] = c;
        }
    }
    chosen.resize(kept);
}

bool NeighbourSearch::nearestWithin(const double query[3], std::size_t k, double bound,
                                    std::vector<Neighbour>& out) const {
    thread_local std::vector<std::size_t> indices;
    thread_local std::vector<double> distances;
    indices.resize(k);
    distances.resize(k);
    BoundedResults results(k, indices.data(), distances.data(), bound);
    tree_->index->findNeighbors(results, query, nanoflann::SearchParams());
    if (results.size() < k) {
        return false;
    }
    out.resize(k);
    for (std::size_t i = 0; i < k; ++i) {
        out[i] = {indices[i], distances[i]};
    }
    std::sort(out.begin(), out.end(), nearer);
    return true;
}

void NeighbourSearch::find(double x, double y, double z, std::vector<Neighbour>& out,
                           std::size_t exclude, SearchHint* hint) const {
    out.clear();
    const std::size_t n = samples_.size();
    if (n == 0) {
        return;
    }
    const double query[3] = {x - tree_->centre[0], y - tree_->centre[1], z - tree_->centre[2]};
    if (hint != nullptr && options_.plain() && options_.neighbours > 0 &&
        options_.neighbours <= n && exclude >= n) {
        const std::size_t k = options_.neighbours;
        bool found = false;
        if (hint->valid) {
            const double step =
                std::sqrt((x - hint->x) * (x - hint->x) + (y - hint->y) * (y - hint->y) +
                          (z - hint->z) * (z - hint->z));
            // The last query's K lie within reach + step of this one; a hair more for rounding.
            const double bound = (hint->reach + step) * (1.0 + 1e-12) + 1e-300;
            found = nearestWithin(query, k, bound * bound, out);
        }
        if (!found) {
            found = nearestWithin(query, k, std::numeric_limits<double>::max(), out);
        }
        *hint = {true, x, y, z, std::sqrt(out.back().distanceSquared)};
        return;
    }
    const double radiusSquared = options_.radius > 0.0 ? options_.radius * options_.radius : 0.0;
    const std::size_t wanted = options_.neighbours == 0 ? n : options_.neighbours;
    const std::size_t excluded = exclude < n ? 1 : 0;

    // Candidates nearest first, as many as the constraints may need; grown when they were not
    // enough and more samples could still qualify.
    std::size_t candidates = options_.plain() ? std::min(n, wanted + excluded)
                                              : std::min(n, std::max<std::size_t>(4 * wanted, 64));
    std::vector<std::size_t> indices;
    std::vector<double> distances;
    while (true) {
        out.clear();
        if (candidates >= n) {
            candidates = n;
        }
        indices.resize(candidates);
        distances.resize(candidates);
        if (candidates == n && options_.neighbours == 0 && options_.plain()) {
            for (std::size_t i = 0; i < n; ++i) {
                const auto& p = tree_->cloud.points[i];
                const double dx = p[0] - query[0], dy = p[1] - query[1], dz = p[2] - query[2];
                indices[i] = i;
                distances[i] = dx * dx + dy * dy + dz * dz;
            }
        } else {
            const std::size_t found =
                tree_->index->knnSearch(query, candidates, indices.data(), distances.data());
            indices.resize(found);
            distances.resize(found);
        }
        std::vector<Neighbour> sorted;
        sorted.reserve(indices.size());
        for (std::size_t i = 0; i < indices.size(); ++i) {
            if (indices[i] != exclude) {
                sorted.push_back({indices[i], distances[i]});
            }
        }
        std::sort(sorted.begin(), sorted.end(), nearer);
        if (options_.plain()) {
            if (sorted.size() > wanted) {
                sorted.resize(wanted);
            }
            out = std::move(sorted);
            return;
        }
        std::unordered_map<int, std::size_t> perWell;
        bool reachedRadius = false;
        bool enough = false;
        for (const Neighbour& c : sorted) {
            if (radiusSquared > 0.0 && c.distanceSquared > radiusSquared) {
                reachedRadius = true;
                break;
            }
            const Sample& s = samples_[c.index];
            if (options_.perBorehole > 0 && s.well >= 0) {
                std::size_t& fromWell = perWell[s.well];
                if (fromWell >= options_.perBorehole) {
                    continue;
                }
                ++fromWell;
            }
            out.push_back(c);
            if (out.size() == wanted) {
                enough = true;
                break;
            }
        }
        if (enough || reachedRadius || candidates == n) {
            keepPerOctant(out, x, y, z);
            return;
        }
        candidates *= 4;
    }
}

}  // namespace seisview::borehole
