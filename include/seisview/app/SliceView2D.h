#pragma once
// A slice shown flat: inlines and crosslines with time down, time slices as a map (inlines to the
// right, crosslines up); a kriged grid's sections of constant x (y across) and y (x across) with
// z up, its horizontal slices as a map (x to the right, y up), nodes without an estimate (NaN)
// left as background. Axes in survey units; the slice's own colour map; a rectangle dragged
// with the left button zooms to it, the middle or right button pans, the wheel zooms about the
// cursor, a double click shows the whole slice. What lies under the cursor is reported.

#include <QImage>
#include <QWidget>
#include <memory>

#include "seisview/scene/ColorMaps.h"
#include "seisview/scene/SurveyFrame.h"
#include "seisview/volume/WorkAreaVolume.h"

namespace seisview::app {

class SliceView2D : public QWidget {
    Q_OBJECT
  public:
    explicit SliceView2D(QWidget* parent = nullptr);

    /// Shows the work area's volume (a kriged one's estimate) until setShownVolume.
    void setWorkArea(std::shared_ptr<const volume::OpenWorkArea> area);
    /// The samples shown: the volume or one of a kriged work area's arrays (same dims);
    /// `formationCodes` when they are formation codes (the cursor names the formation).
    void setShownVolume(const volume::Volume& volume, bool formationCodes = false);
    void setSlice(scene::SliceAxis axis, std::int64_t index);
    void setColorMap(const scene::ColorMap& map);
    scene::SliceAxis axis() const { return axis_; }
    std::int64_t index() const { return index_; }

    /// The part of the slice in view, in image pixels (one per trace or sample).
    QRectF visibleRect() const { return visible_; }
    void setVisibleRect(const QRectF& rect);
    void showWholeSlice();

    /// The slice as shown, axes included, at `size` pixels.
    QImage render(const QSize& size) const;
    /// The image of the slice itself: one pixel per trace and sample.
    const QImage& sliceImage() const { return image_; }
    /// The widget position of an image coordinate (pixel (x, y) spans x..x+1, y..y+1).
    QPointF widgetPosition(const QPointF& imagePoint) const;
    /// What is at a widget position: "inline 1010, crossline 2004, 120 ms: 0.153" (kriged
    /// "x 1500.0 m, y 5300.0 m, z -690.0 m: 2.4"), or empty.
    QString describe(const QPointF& position) const;

    QSize sizeHint() const override { return {640, 480}; }

  signals:
    void hovered(const QString& description);

  protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void leaveEvent(QEvent* event) override;

  private:
    void rebuild();
    void paintTo(QPainter& painter, const QRect& area) const;
    QRectF plotArea(const QRect& area) const;
    /// Image pixel coordinates (fractional) of a widget position.
    QPointF toImage(const QPointF& position) const;
    /// Survey value along the image's horizontal or vertical axis at an image coordinate.
    double horizontalValue(double x) const;
    double verticalValue(double y) const;
    QString horizontalTitle() const;
    QString verticalTitle() const;
    /// The volume's indices (fastest first) of an image pixel.
    std::array<std::int64_t, 3> voxelOf(int x, int y) const;

    std::shared_ptr<const volume::OpenWorkArea> area_;
    volume::Volume volume_;
    bool formationCodes_ = false;
    scene::SurveyFrame frame_;
    scene::SliceAxis axis_ = scene::SliceAxis::InLine;
    std::int64_t index_ = 0;
    scene::ColorMap colorMap_;
    QImage image_;
    QRectF visible_;
    QPoint pressAt_;
    QRectF pressVisible_;
    Qt::MouseButton dragButton_ = Qt::NoButton;
    QRect rubberBand_;
};

}  // namespace seisview::app
