#pragma once
// The transfer function editor: the work area's amplitude histogram under the opacity curve,
// whose points are dragged (a click on empty space adds one, a right click or a double click
// removes one), the colour map under it as a bar of editable stops (ColorBarWidget) that starts
// from a named map chosen from a list, the amplitude clip, the built-in presets, and saving and
// loading as JSON. It edits a scene::TransferPreset (opacity over fractions of the
// clip) and says so on every change, so that the views follow as the user drags.

#include <QWidget>
#include <cstdint>
#include <optional>
#include <vector>

#include "seisview/scene/TransferPresets.h"
#include "seisview/workarea/AmplitudeHistogram.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;

namespace seisview::app {

class ColorBarWidget;

/// The canvas: histogram, opacity curve and its points (in the colour map's colours). Coordinates:
/// x is a fraction of the clip, -1..1; y the opacity, 0..1.
class OpacityCurveWidget : public QWidget {
    Q_OBJECT
  public:
    explicit OpacityCurveWidget(QWidget* parent = nullptr);

    void setPoints(std::vector<std::pair<double, double>> points);
    const std::vector<std::pair<double, double>>& points() const { return points_; }
    void setColorMap(scene::ColorStops stops);
    /// Counts in equal bins over [-1, 1] of the clip.
    void setHistogram(std::vector<std::uint64_t> counts);
    const std::vector<std::uint64_t>& histogram() const { return histogram_; }

    /// Widget position of a curve point, and back.
    QPointF toWidget(double fraction, double opacity) const;
    std::pair<double, double> fromWidget(const QPointF& position) const;

    QSize sizeHint() const override { return {320, 180}; }

  signals:
    /// While dragging (`dragging` true) and once more when the drag ends.
    void pointsEdited(bool dragging);

  protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;

  private:
    QRectF plotRect() const;
    int pointNear(const QPointF& position) const;
    void removePoint(int index);
    void sortPoints();

    std::vector<std::pair<double, double>> points_;
    std::vector<std::uint64_t> histogram_;
    scene::ColorStops colorMap_ = scene::colorStops(scene::ColorMapName::Seismic);
    int dragged_ = -1;
};

class TransferFunctionEditor : public QWidget {
    Q_OBJECT
  public:
    explicit TransferFunctionEditor(QWidget* parent = nullptr);

    void setPreset(const scene::TransferPreset& preset);
    /// Sets the preset and says so (presetChanged), as loading one does: undo and redo.
    void applyPreset(const scene::TransferPreset& preset);
    const scene::TransferPreset& preset() const { return preset_; }
    /// The work area's amplitude histogram (scene::Scene::amplitudeHistogram: the clip at any
    /// percentile) and the histogram drawn, in equal bins over [low, high].
    void setAmplitudes(const workarea::AmplitudeHistogram& amplitudes, double low, double high,
                       const std::vector<std::uint64_t>& counts);
    /// Values that are not amplitudes about zero (a kriged work area's arrays): the preset spans
    /// this range, unclipped, and the clip is not offered; nullopt goes back to the clip.
    void setFixedRange(std::optional<scene::AmplitudeRange> range);
    /// The amplitude range the preset's clip gives for the current work area (or the fixed one).
    scene::AmplitudeRange range() const;

    /// Saves or loads the preset as JSON; throws std::runtime_error naming the file.
    void save(const QString& path) const;
    void load(const QString& path);
    /// The same, the file chosen in a dialog and errors shown in a message box.
    void loadWithDialog();
    void saveWithDialog();

    OpacityCurveWidget* curve() const { return curve_; }
    QComboBox* presetCombo() const { return presetCombo_; }
    QComboBox* colorMapCombo() const { return colorMapCombo_; }
    /// The clip percentile (any value in 50..100, two decimals), applied when editing finishes.
    QDoubleSpinBox* clipSpin() const { return clipSpin_; }
    ColorBarWidget* colorBar() const { return colorBar_; }

  signals:
    /// The preset changed; `dragging` while a point is being dragged (views may render coarsely).
    void presetChanged(const seisview::scene::TransferPreset& preset, bool dragging);

  private:
    void showPreset();
    /// The colour map's name (or "custom") and colours; `resetBar` false while the bar edits.
    void showColorMap(bool resetBar = true);
    void rebinHistogram();
    void changed(bool dragging);

    scene::TransferPreset preset_;
    workarea::AmplitudeHistogram amplitudes_;
    double histogramLow_ = 0.0;
    double histogramHigh_ = 0.0;
    std::vector<std::uint64_t> counts_;
    std::optional<scene::AmplitudeRange> fixedRange_;
    OpacityCurveWidget* curve_;
    ColorBarWidget* colorBar_;
    QComboBox* presetCombo_;
    QComboBox* colorMapCombo_;
    QDoubleSpinBox* clipSpin_;
    QLabel* rangeLabel_;
};

}  // namespace seisview::app
