#pragma once
// The experimental variogram and a model over it, drawn so that a user can judge the fit: each
// bin a dot whose area grows with its pair count (the count written beside it), the model's curve
// (the nugget's jump at the origin included), axes with ticks and labels.

#include <QPointF>
#include <QVector>
#include <QWidget>

#include <optional>
#include <vector>
#include "seisview/app/AxisTicks.h"

#include "seisview/borehole/Variogram.h"
#include "seisview/borehole/VariogramFit.h"

namespace seisview::app {

class VariogramPlot : public QWidget {
    Q_OBJECT
  public:
    explicit VariogramPlot(QWidget* parent = nullptr);

    void setExperimental(std::vector<borehole::VariogramBin> bins);
    const std::vector<borehole::VariogramBin>& experimental() const { return bins_; }
    /// The model drawn over the bins; nullopt draws none (inverse distance weighting).
    void setModel(std::optional<borehole::Variogram> model);
    const std::optional<borehole::Variogram>& model() const { return model_; }

    /// The curve as drawn: (lag, semivariance) from 0 to the plot's largest lag.
    QVector<QPointF> curve() const;
    /// The axes' extents: lags 0..maxLag(), semivariances 0..maxSemivariance().
    double maxLag() const;
    double maxSemivariance() const;
    /// Where a (lag, semivariance) lands in the widget.
    QPointF toWidget(double lag, double semivariance) const;
    /// The plot area inside the axes.
    QRectF plotArea() const;

    static constexpr int kCurveSteps = 200;
    /// Colours of the dots and of the curve (tests look for them).
    static QColor pointColour() { return {31, 119, 180}; }
    static QColor curveColour() { return {214, 39, 40}; }

    QSize sizeHint() const override { return {380, 240}; }
    QSize minimumSizeHint() const override { return {220, 150}; }

  protected:
    void paintEvent(QPaintEvent* event) override;

  private:
    std::vector<borehole::VariogramBin> bins_;
    std::optional<borehole::Variogram> model_;
};

}  // namespace seisview::app
