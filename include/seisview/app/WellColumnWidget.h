#pragma once
// One well's formation column, drawn beside the 2-D view: its intervals as coloured bars down a
// vertical axis of elevation (z up, as a kriged work area's sections), each named with its top
// depth below the collar. The axis either spans the well or follows the 2-D view's z axis, so
// that an interval stands beside the section where it lies.

#include <QColor>
#include <QString>
#include <QWidget>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "seisview/wells/WellStore.h"

namespace seisview::app {

class WellColumnWidget : public QWidget {
    Q_OBJECT
  public:
    /// An interval of the column, depths below the collar; z = elevation - depth.
    struct Row {
        QString formation;
        double top = 0.0;
        std::optional<double> base;  // none: a top alone (drawn as a line)
        QColor colour;
    };
    /// How z maps to this widget's y: z `zTop` at y `yTop`, `zBottom` at `yBottom` (any z).
    struct Mapping {
        double zTop = 0.0;
        double yTop = 0.0;
        double zBottom = 0.0;
        double yBottom = 1.0;
        bool operator==(const Mapping& o) const {
            return zTop == o.zTop && yTop == o.yTop && zBottom == o.zBottom && yBottom == o.yBottom;
        }
    };

    explicit WellColumnWidget(QWidget* parent = nullptr);

    /// The rows of a well, as the scene draws its tube: the tops by depth, the last one without a
    /// base down to the total depth when that is known.
    static std::vector<Row> rowsOf(const wells::WellRecord& well,
                                   const std::map<std::string, QColor>& colours);

    void setWell(const wells::WellRecord& well, const std::map<std::string, QColor>& colours);
    void clear();
    QString wellName() const { return name_; }
    const std::vector<Row>& rows() const { return rows_; }
    /// The collar's elevation; none: the well is drawn in depth (z = -depth).
    std::optional<double> elevation() const { return elevation_; }

    /// Follows another view's z axis (nullopt: spans the well's own intervals).
    void setMapping(const std::optional<Mapping>& mapping);
    const std::optional<Mapping>& mapping() const { return mapping_; }
    /// The widget y of an elevation, and the elevation of a widget y.
    double yOf(double z) const;
    double zOf(double y) const;
    /// Where row `i`'s bar is painted (empty for a top without a base).
    QRectF barRect(std::size_t i) const;
    /// The column's bar: its left and right edges.
    double barLeft() const;
    double barRight() const;

    /// The plot margins, the 2-D view's (SliceView2D), so that without a mapping the two line up.
    static constexpr int kTopMargin = 8;
    static constexpr int kBottomMargin = 40;

    QSize sizeHint() const override { return {210, 480}; }
    QSize minimumSizeHint() const override { return {120, 200}; }

  protected:
    void paintEvent(QPaintEvent* event) override;

  private:
    double zOfDepth(double depth) const;
    /// The mapping in use: the one set, or the well's own range.
    Mapping effective() const;

    QString name_;
    std::optional<double> elevation_;
    std::vector<Row> rows_;
    std::optional<Mapping> mapping_;
};

}  // namespace seisview::app
