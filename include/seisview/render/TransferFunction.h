#pragma once
// Piecewise-linear colour and scalar opacity functions with VTK's semantics
// (vtkColorTransferFunction in RGB space, vtkPiecewiseFunction, both clamping outside their
// points), so that one definition serves every renderer.

#include <array>
#include <vector>

namespace seisview::render {

struct Rgb {
    double r = 0.0;
    double g = 0.0;
    double b = 0.0;
};

class ColorFunction {
  public:
    /// Adds or replaces the point at `x`.
    void addPoint(double x, double r, double g, double b);
    /// Linear between points; outside them, the nearest end point. Black with no points.
    Rgb evaluate(double x) const;
    bool empty() const { return points_.empty(); }

    struct Point {
        double x;
        Rgb color;
    };
    /// The points, sorted by x (to hand the same function to VTK).
    const std::vector<Point>& points() const { return points_; }

  private:
    std::vector<Point> points_;  // sorted by x
};

class OpacityFunction {
  public:
    void addPoint(double x, double opacity);
    /// Linear between points; outside them, the nearest end point. 0 with no points.
    double evaluate(double x) const;
    /// The largest opacity over [lo, hi]: 0 means the whole range is transparent.
    double maximumOver(double lo, double hi) const;

    struct Point {
        double x;
        double opacity;
    };
    /// The points, sorted by x.
    const std::vector<Point>& points() const { return points_; }

  private:
    std::vector<Point> points_;
};

struct TransferFunction {
    ColorFunction color;
    OpacityFunction opacity;
    /// VTK's scalar opacity unit distance, in world units: an opacity holds for this length of
    /// ray; other sample distances are corrected, alpha' = 1 - (1 - alpha)^(d / unitDistance).
    double unitDistance = 1.0;
};

/// Opacity of a ray segment of length `segment` for a sample of opacity `alpha`.
double correctedOpacity(double alpha, double segment, double unitDistance);

}  // namespace seisview::render
