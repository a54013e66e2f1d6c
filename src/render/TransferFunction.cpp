#include "seisview/render/TransferFunction.h"

#include <algorithm>
#include <cmath>

namespace seisview::render {
namespace {

template <typename Points, typename Point>
void insertPoint(Points& points, Point point) {
    const auto at = std::lower_bound(points.begin(), points.end(), point.x,
                                     [](const auto& p, double x) { return p.x < x; });
    if (at != points.end() && at->x == point.x) {
        *at = point;
    } else {
        points.insert(at, point);
    }
}

// Index of the segment holding x and the weight of its right end, for points sorted by x.
template <typename Points>
std::pair<std::size_t, double> locate(const Points& points, double x) {
    const auto right = std::upper_bound(points.begin(), points.end(), x,
                                        [](double v, const auto& p) { return v < p.x; });
    const auto i = static_cast<std::size_t>(right - points.begin());
    const double x0 = points[i - 1].x;
    const double x1 = points[i].x;
    return {i - 1, x1 > x0 ? (x - x0) / (x1 - x0) : 0.0};
}

}  // namespace

void ColorFunction::addPoint(double x, double r, double g, double b) {
    insertPoint(points_, Point{x, {r, g, b}});
}

Rgb ColorFunction::evaluate(double x) const {
    if (points_.empty()) {
        return {};
    }
    if (!(x > points_.front().x)) {  // also NaN
        return points_.front().color;
    }
    if (x >= points_.back().x) {
        return points_.back().color;
    }
    const auto [i, w] = locate(points_, x);
    const Rgb& a = points_[i].color;
    const Rgb& b = points_[i + 1].color;
    return {a.r + (b.r - a.r) * w, a.g + (b.g - a.g) * w, a.b + (b.b - a.b) * w};
}

void OpacityFunction::addPoint(double x, double opacity) {
    insertPoint(points_, Point{x, std::clamp(opacity, 0.0, 1.0)});
}

double OpacityFunction::evaluate(double x) const {
    if (points_.empty()) {
        return 0.0;
    }
    if (!(x > points_.front().x)) {
        return points_.front().opacity;
    }
    if (x >= points_.back().x) {
        return points_.back().opacity;
    }
    const auto [i, w] = locate(points_, x);
    return points_[i].opacity + (points_[i + 1].opacity - points_[i].opacity) * w;
}

double OpacityFunction::maximumOver(double lo, double hi) const {
    // Piecewise linear: the maximum is at an end of the range or at a point inside it.
    double best = std::max(evaluate(lo), evaluate(hi));
    for (const Point& p : points_) {
        if (p.x > lo && p.x < hi) {
            best = std::max(best, p.opacity);
        }
    }
    return best;
}

double correctedOpacity(double alpha, double segment, double unitDistance) {
    if (alpha <= 0.0) {
        return 0.0;
    }
    if (alpha >= 1.0) {
        return 1.0;
    }
    return 1.0 - std::pow(1.0 - alpha, segment / unitDistance);
}

}  // namespace seisview::render
