#include "seisview/app/WellColumnWidget.h"

#include <QPainter>
#include <algorithm>
#include <cmath>

#include "seisview/app/AxisTicks.h"

namespace seisview::app {
namespace {

constexpr int kAxisRight = 48;  // the axis line's x; its labels to the left
constexpr int kBarLeft = 54;
constexpr int kBarWidth = 24;
const QColor kUnknownColour(200, 200, 200);

}  // namespace

WellColumnWidget::WellColumnWidget(QWidget* parent) : QWidget(parent) {
    setObjectName("wellColumn");
    setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Preferred);
}

std::vector<WellColumnWidget::Row> WellColumnWidget::rowsOf(
    const wells::WellRecord& well, const std::map<std::string, QColor>& colours) {
    std::vector<Row> rows;
    for (std::size_t i = 0; i < well.tops.size(); ++i) {
        const wells::TopRecord& top = well.tops[i];
        Row row;
        row.formation = QString::fromStdString(top.formation);
        row.top = top.top;
        row.base = top.base;
        if (!row.base && i + 1 == well.tops.size() && well.header.totalDepth &&
            *well.header.totalDepth > top.top) {
            row.base = well.header.totalDepth;
        }
        if (row.base && !(*row.base > row.top)) {
            row.base.reset();  // an empty interval: its top alone
        }
        const auto found = colours.find(top.formation);
        row.colour = found != colours.end() ? found->second : kUnknownColour;
        rows.push_back(row);
    }
    return rows;
}

void WellColumnWidget::setWell(const wells::WellRecord& well,
                               const std::map<std::string, QColor>& colours) {
    name_ = QString::fromStdString(well.header.name);
    elevation_ = well.header.elevation;
    rows_ = rowsOf(well, colours);
    update();
}

void WellColumnWidget::clear() {
    name_.clear();
    elevation_.reset();
    rows_.clear();
    update();
}

void WellColumnWidget::setMapping(const std::optional<Mapping>& mapping) {
    if (mapping == mapping_) {
        return;
    }
    mapping_ = mapping;
    update();
}

double WellColumnWidget::zOfDepth(double depth) const {
    return elevation_.value_or(0.0) - depth;
}

WellColumnWidget::Mapping WellColumnWidget::effective() const {
    if (mapping_ && mapping_->zTop != mapping_->zBottom && mapping_->yTop != mapping_->yBottom) {
        return *mapping_;
    }
    double deepest = 0.0;
    for (const Row& row : rows_) {
        deepest = std::max(deepest, row.base.value_or(row.top));
    }
    if (!(deepest > 0.0)) {
        deepest = 1.0;
    }
    const double pad = 0.03 * deepest;
    return {zOfDepth(-pad), static_cast<double>(kTopMargin), zOfDepth(deepest + pad),
            static_cast<double>(std::max(height() - kBottomMargin, kTopMargin + 1))};
}

double WellColumnWidget::yOf(double z) const {
    const Mapping m = effective();
    return m.yTop + (z - m.zTop) / (m.zBottom - m.zTop) * (m.yBottom - m.yTop);
}

double WellColumnWidget::zOf(double y) const {
    const Mapping m = effective();
    return m.zTop + (y - m.yTop) / (m.yBottom - m.yTop) * (m.zBottom - m.zTop);
}

double WellColumnWidget::barLeft() const {
    return kBarLeft;
}

double WellColumnWidget::barRight() const {
    return kBarLeft + kBarWidth;
}

QRectF WellColumnWidget::barRect(std::size_t i) const {
    if (i >= rows_.size() || !rows_[i].base) {
        return {};
    }
    const double top = yOf(zOfDepth(rows_[i].top));
    const double bottom = yOf(zOfDepth(*rows_[i].base));
    return QRectF(QPointF(barLeft(), std::min(top, bottom)),
                  QPointF(barRight(), std::max(top, bottom)));
}

void WellColumnWidget::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.fillRect(rect(), palette().window());
    const QColor text = palette().text().color();
    const QFontMetrics metrics = painter.fontMetrics();
    if (rows_.empty()) {
        painter.setPen(text);
        painter.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap,
                         name_.isEmpty() ? tr("Select a well") : tr("%1: no tops").arg(name_));
        return;
    }
    const QRectF plot(0, kTopMargin, width(), std::max(height() - kTopMargin - kBottomMargin, 1));

    // The axis: elevations at round values (depths where the well has no elevation).
    painter.setPen(text);
    painter.drawLine(QPointF(kAxisRight, plot.top()), QPointF(kAxisRight, plot.bottom()));
    const double zHigh = zOf(plot.top());
    const double zLow = zOf(plot.bottom());
    const double step =
        niceTickStep(zHigh - zLow, std::max(2, static_cast<int>(plot.height() / 45)));
    for (double z = std::ceil(std::min(zLow, zHigh) / step) * step; z <= std::max(zLow, zHigh);
         z += step) {
        const double y = yOf(z);
        painter.drawLine(QPointF(kAxisRight - 4, y), QPointF(kAxisRight, y));
        const double shown = elevation_ ? z : -z;
        const QString label = QString::number(shown == 0.0 ? 0.0 : shown, 'g', 6);
        painter.drawText(QPointF(kAxisRight - 6 - metrics.horizontalAdvance(label),
                                 y + metrics.ascent() / 2.0 - 1),
                         label);
    }

    // The bars, clipped to the plot (they follow the 2-D view's range when mapped to it).
    painter.save();
    painter.setClipRect(plot);
    for (std::size_t i = 0; i < rows_.size(); ++i) {
        const QRectF bar = barRect(i);
        if (bar.isEmpty()) {
            continue;
        }
        painter.fillRect(bar, rows_[i].colour);
    }
    painter.setPen(text);
    for (std::size_t i = 0; i < rows_.size(); ++i) {
        const double y = yOf(zOfDepth(rows_[i].top));
        painter.drawLine(QPointF(barLeft(), y), QPointF(barRight() + 3, y));
    }
    painter.restore();
    if (elevation_) {
        // The collar: a small triangle above the column.
        const double y = yOf(*elevation_);
        if (y >= plot.top() - 1 && y <= plot.bottom()) {
            const QPointF tip((barLeft() + barRight()) / 2.0, y);
            const QPointF corners[3] = {tip, tip + QPointF(-5, -6), tip + QPointF(5, -6)};
            painter.setBrush(text);
            painter.drawPolygon(corners, 3);
            painter.setBrush(Qt::NoBrush);
        }
    }

    // Names and top depths beside the bars, pushed down where they would overlap (thin
    // intervals), with a line back to where they belong.
    double nextFree = plot.top();
    const double labelLeft = barRight() + 8;
    for (std::size_t i = 0; i < rows_.size(); ++i) {
        const Row& row = rows_[i];
        const double top = yOf(zOfDepth(row.top));
        const double bottom = row.base ? yOf(zOfDepth(*row.base)) : top;
        double wanted = (std::max(top, plot.top()) + std::min(bottom, plot.bottom())) / 2.0;
        if (bottom < plot.top() || top > plot.bottom()) {
            continue;  // out of view
        }
        const double baseline =
            std::max(wanted + metrics.ascent() / 2.0 - 1, nextFree + metrics.ascent());
        if (baseline > plot.bottom()) {
            break;
        }
        if (baseline - metrics.ascent() / 2.0 - wanted > 2.0) {
            painter.setPen(QColor(text.red(), text.green(), text.blue(), 110));
            painter.drawLine(QPointF(barRight() + 1, wanted),
                             QPointF(labelLeft - 2, baseline - metrics.ascent() / 2.0 + 1));
        }
        painter.setPen(text);
        // The name first; the top's depth beside it where there is room for both.
        const int room = std::max(10, width() - static_cast<int>(labelLeft) - 2);
        const QString depth = QString::number(row.top, 'f', 1);
        const int depthWidth = metrics.horizontalAdvance(depth);
        const int nameWidth = metrics.horizontalAdvance(row.formation);
        if (nameWidth + metrics.horizontalAdvance("  ") + depthWidth <= room) {
            painter.drawText(QPointF(labelLeft, baseline), row.formation);
            painter.drawText(QPointF(labelLeft + room - depthWidth, baseline), depth);
        } else {
            painter.drawText(QPointF(labelLeft, baseline),
                             metrics.elidedText(row.formation, Qt::ElideRight, room));
        }
        nextFree = baseline + metrics.descent();
    }

    // What the axis is, and whose column this is, under the plot (where the 2-D view has its
    // horizontal axis).
    painter.setPen(text);
    const QRectF below(0, plot.bottom() + 4, width(), metrics.height());
    painter.drawText(below, Qt::AlignLeft | Qt::AlignVCenter,
                     elevation_ ? tr("z (elevation)") : tr("depth"));
    QFont bold = painter.font();
    bold.setBold(true);
    painter.setFont(bold);
    painter.drawText(below.translated(0, metrics.height()), Qt::AlignHCenter | Qt::AlignVCenter,
                     name_);
}

}  // namespace seisview::app
