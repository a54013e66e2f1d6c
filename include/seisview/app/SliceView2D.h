#pragma once
// A section shown flat, sampled by the shared section sampler (volume/Section.h), so that the
// 2-D view, the scene and the command line agree on every point. Axis slices as the scene shows
// them: inlines and crosslines with time down, time slices as a map (inlines to the right,
// crosslines up); a kriged grid's sections of constant x (y across) and y (x across) with z up,
// its horizontal slices as a map (x to the right, y up). Any other section (an oblique plane, a
// random line) with the distance along it across and a random line's nodes marked. Samples
// without a value (NaN: no estimate, or outside the volume) are left as background. The
// section's own colour map, with a colour bar of it beside the section (range and what the
// values are); a rectangle dragged with the left button zooms to it, the middle or right button
// pans, the wheel zooms about the cursor, a double click shows the whole section.
// What lies under the cursor is reported. On a map, random-line nodes can be picked by clicking.

#include <QImage>
#include <QMetaType>
#include <QStringList>
#include <QWidget>
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "seisview/scene/ColorMaps.h"
#include "seisview/scene/SurveyFrame.h"
#include "seisview/volume/Section.h"
#include "seisview/volume/WorkAreaVolume.h"

namespace seisview::app {

/// Map positions as (InLine-axis value, CrossLine-axis value): line numbers, or a kriged grid's
/// x and y.
using MapNodes = std::vector<std::array<double, 2>>;

class SliceView2D : public QWidget {
    Q_OBJECT
  public:
    explicit SliceView2D(QWidget* parent = nullptr);

    /// Shows the work area's volume (a kriged one's estimate) until setShownVolume, on the first
    /// slice along the current axis; forgets picked nodes.
    void setWorkArea(std::shared_ptr<const volume::OpenWorkArea> area);
    /// The samples shown: the volume or one of a kriged work area's arrays (same dims);
    /// `formationCodes` when they are formation codes (the cursor names the formation).
    void setShownVolume(const volume::Volume& volume, bool formationCodes = false);
    /// Shows an axis slice: frame().axisSection(dims, axis, index) (the index clamped into the
    /// volume), with its axes in survey units.
    void setSlice(scene::SliceAxis axis, std::int64_t index);
    /// Shows any section through the shown volume, in index coordinates of its volume: column c
    /// is image column c, row r image row r. The horizontal axis is the distance along the
    /// section from its first column (metres where a seismic work area has coordinates, else
    /// bins; a kriged grid's own unit), the vertical one time (kriged z) where the rows run down
    /// the vertical axis, else the distance down the plane. Rows along the vertical axis that
    /// run up in the world (a kriged random line from z's first node) are turned over first, so
    /// that up is up: section() then returns the section as shown.
    void setSection(const volume::Section& section);
    void setColorMap(const scene::ColorMap& map);
    const scene::ColorMap& colorMap() const { return colorMap_; }

    /// Whether the section shown is an axis slice (setSlice) rather than a general section.
    bool showsAxisSlice() const { return axisSlice_; }
    /// The axis slice shown, or, while a general section is, the last one.
    scene::SliceAxis axis() const { return axis_; }
    std::int64_t index() const { return index_; }
    /// The section shown (empty before a work area is open).
    const volume::Section& section() const { return section_; }
    const scene::SurveyFrame& frame() const { return frame_; }

    /// The part of the section in view, in image pixels (one per column and row).
    QRectF visibleRect() const { return visible_; }
    void setVisibleRect(const QRectF& rect);
    void showWholeSlice();

    /// The colour bar right of the section in `area` (the widget's rect, or an image's from
    /// render()): the colour map over its range, top the high end; empty without a section.
    QRectF colorBarRect(const QRect& area) const;
    /// What the bar is titled: the array shown ("amplitude": seismic amplitudes rarely have a
    /// known unit; a kriged array's name, "estimate", "variance").
    QString colorBarTitle() const;
    /// The bar's labels from the top down: its ends' values and round values between them
    /// (formation codes: the formations' names), as painted beside a bar of `barHeight` pixels.
    QStringList colorBarLabels(double barHeight = 400.0) const;

    /// The section as shown, axes, node marks and picked nodes included, at `size` pixels.
    QImage render(const QSize& size) const;
    /// The image of the section itself: one pixel per column and row.
    const QImage& sliceImage() const { return image_; }
    /// The widget position of an image coordinate (pixel (x, y) spans x..x+1, y..y+1).
    QPointF widgetPosition(const QPointF& imagePoint) const;
    /// What is at a widget position: "inline 1010, crossline 2004, 120 ms: 0.153" (kriged
    /// "x 1500.0 m, y 5300.0 m, z -690.0 m: 2.4"), or empty. On a general section the positions
    /// are rounded to a tenth of a line (or ms) and the distance along it follows: "inline
    /// 1012.5, crossline 2004, 120 ms: 0.153, 312.5 m along the section".
    QString describe(const QPointF& position) const;

    /// Random-line drawing: while on and a map (a time slice, kriged a horizontal slice) is
    /// shown, a left click adds a node at the clicked trace (kriged: grid node), Backspace takes
    /// the last one back, a double click or Enter finishes a line of two nodes or more
    /// (randomLineDrawn) and Escape drops it. The left button does not zoom meanwhile. Turning it
    /// off drops the nodes.
    void setNodePicking(bool on);
    bool nodePicking() const { return nodePicking_; }
    /// The nodes picked so far, in order.
    const MapNodes& pickedNodes() const { return pickedNodes_; }

    QSize sizeHint() const override { return {640, 480}; }

  signals:
    void hovered(const QString& description);
    /// A random line drawn on the map, its nodes in order (line numbers, kriged x and y).
    void randomLineDrawn(const seisview::app::MapNodes& nodes);

  protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void leaveEvent(QEvent* event) override;

  private:
    void rebuild();
    /// The distances along the columns and the vertical axis' kind, for the axes and describe.
    void measureSection();
    void paintTo(QPainter& painter, const QRect& area) const;
    void paintNodeMarks(QPainter& painter, const QRectF& plot) const;
    void paintPickedNodes(QPainter& painter, const QRectF& plot) const;
    void paintColorBar(QPainter& painter, const QRect& area) const;
    struct BarLabel {
        double fraction;  // of the range, 0 at the low end
        QString text;
    };
    /// The labels that fit beside a bar of `barHeight` pixels (none closer than a line).
    std::vector<BarLabel> colorBarTicks(double barHeight) const;
    /// The room right of the plot: the bar, its labels and its title.
    int rightMargin() const;
    QRectF plotArea(const QRect& area) const;
    /// Image pixel coordinates (fractional) of a widget position, and back within `plot`.
    QPointF toImage(const QPointF& position) const;
    QPointF toPlot(const QRectF& plot, const QPointF& imagePoint) const;
    /// The index point at fractional column and row coordinates (column c's points at c),
    /// between the columns and beyond the ends along the nearest pair.
    volume::IndexPoint indexPointAt(double column, double row) const;
    /// Axis value at an image column or row coordinate (column c's centre at c).
    double horizontalValue(double x) const;
    double verticalValue(double y) const;
    /// Whether the horizontal axis is linear in the column (axis slices; a random line is not).
    bool horizontalIsLinear() const { return axisSlice_; }
    QString horizontalTitle() const;
    QString verticalTitle() const;
    /// The volume's indices (fastest first) of an image pixel of an axis slice.
    std::array<std::int64_t, 3> voxelOf(int x, int y) const;
    QString describeSectionPoint(int column, int row) const;
    /// A map position's label: "1010/2004" (kriged "500/1000").
    QString mapLabel(const volume::IndexPoint& point) const;
    bool mapShown() const;
    /// The trace (kriged node) under a widget position on the map, or nothing outside it.
    std::optional<std::array<double, 2>> mapNodeAt(const QPointF& position) const;
    /// Where a map node lies in the map's image (a pixel's centre on its trace).
    QPointF mapImagePointOf(const std::array<double, 2>& node) const;
    void addNodeAt(const QPointF& position);
    void finishRandomLine();

    std::shared_ptr<const volume::OpenWorkArea> area_;
    volume::Volume volume_;
    bool formationCodes_ = false;
    scene::SurveyFrame frame_;
    bool axisSlice_ = true;
    scene::SliceAxis axis_ = scene::SliceAxis::InLine;
    std::int64_t index_ = 0;
    volume::Section section_;
    std::vector<float> values_;  // sampleSection(volume_, section_)
    scene::ColorMap colorMap_;
    QImage image_;

    // How a general section is measured (measureSection).
    std::vector<double> columnDistance_;  // along the section, in distanceUnit_
    QString distanceUnit_;
    bool rowsAlongVertical_ = false;  // rows down the vertical data axis: time (z) down
    double rowDistance_ = 0.0;        // else the distance between rows (0: counted in rows)

    QRectF visible_;
    QPoint pressAt_;
    QRectF pressVisible_;
    Qt::MouseButton dragButton_ = Qt::NoButton;
    QRect rubberBand_;

    bool nodePicking_ = false;
    MapNodes pickedNodes_;
    std::optional<QPointF> hoverAt_;  // for the segment from the last node to the cursor
};

}  // namespace seisview::app

Q_DECLARE_METATYPE(seisview::app::MapNodes)
