#pragma once
// The colour map as an editable bar under the opacity curve: its stops are markers on the bar.
// A click on the bar adds a stop (of the colour already there), dragging moves a stop between
// its neighbours, a double click opens a colour dialog for it, a right click or Delete removes
// it. The stops at the ends stay (they can be recoloured, not moved or removed).

#include <QColor>
#include <QWidget>

#include "seisview/scene/ColorMaps.h"

namespace seisview::app {

/// An RGB of 0..1 components as a QColor (clamped).
QColor toQColor(const render::Rgb& rgb);

class ColorBarWidget : public QWidget {
    Q_OBJECT
  public:
    explicit ColorBarWidget(QWidget* parent = nullptr);

    void setStops(scene::ColorStops stops);
    const scene::ColorStops& stops() const { return stops_; }
    /// The bar spans the widget less this margin on each side (to line up with the curve above).
    void setHorizontalMargin(double margin);

    /// Widget x of a fraction of the map, and back (clamped to 0..1).
    double toWidgetX(double fraction) const;
    double fractionAt(double x) const;
    /// The stop under a widget position, or -1.
    int stopNear(const QPointF& position) const;
    /// The stop last clicked (Delete removes it), or -1.
    int selectedStop() const { return selected_; }

    void setStopColor(int index, const render::Rgb& color);
    /// Removes an inner stop; the ends stay.
    void removeStop(int index);

    QSize sizeHint() const override { return {320, 24}; }
    QSize minimumSizeHint() const override { return {100, 20}; }

  signals:
    /// While dragging (`dragging` true) and once more when the drag ends.
    void stopsEdited(bool dragging);

  protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;

  private:
    QRectF barRect() const;

    scene::ColorStops stops_ = scene::colorStops(scene::ColorMapName::Seismic);
    double margin_ = 0.0;
    int selected_ = -1;
    int dragged_ = -1;
    bool moved_ = false;
};

}  // namespace seisview::app
