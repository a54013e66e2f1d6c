#include "seisview/app/ColorBarWidget.h"

#include <QColorDialog>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

namespace seisview::app {
namespace {

constexpr double kGrabRadius = 6.0;  // pixels
constexpr double kMarkerHeight = 7.0;

}  // namespace

QColor toQColor(const render::Rgb& rgb) {
    return QColor::fromRgbF(std::clamp(rgb.r, 0.0, 1.0), std::clamp(rgb.g, 0.0, 1.0),
                            std::clamp(rgb.b, 0.0, 1.0));
}

ColorBarWidget::ColorBarWidget(QWidget* parent) : QWidget(parent) {
    setObjectName("colorBar");
    setFocusPolicy(Qt::ClickFocus);  // Delete removes the stop clicked last
    setToolTip(
        tr("The colour map: click to add a stop, drag a stop to move it, double click to choose "
           "its colour, right click or Delete to remove it."));
}

void ColorBarWidget::setStops(scene::ColorStops stops) {
    stops_ = std::move(stops);
    selected_ = -1;
    dragged_ = -1;
    update();
}

void ColorBarWidget::setHorizontalMargin(double margin) {
    margin_ = margin;
    update();
}

QRectF ColorBarWidget::barRect() const {
    return QRectF(margin_, 0.0, std::max(width() - 2.0 * margin_, 1.0),
                  std::max(height() - kMarkerHeight - 1.0, 1.0));
}

double ColorBarWidget::toWidgetX(double fraction) const {
    const QRectF bar = barRect();
    return bar.left() + fraction * bar.width();
}

double ColorBarWidget::fractionAt(double x) const {
    const QRectF bar = barRect();
    return std::clamp((x - bar.left()) / bar.width(), 0.0, 1.0);
}

int ColorBarWidget::stopNear(const QPointF& position) const {
    int best = -1;
    double bestDistance = kGrabRadius;
    for (std::size_t i = 0; i < stops_.size(); ++i) {
        const double distance = std::abs(toWidgetX(stops_[i].fraction) - position.x());
        if (distance <= bestDistance) {
            best = static_cast<int>(i);
            bestDistance = distance;
        }
    }
    return best;
}

void ColorBarWidget::setStopColor(int index, const render::Rgb& color) {
    if (index < 0 || index >= static_cast<int>(stops_.size())) {
        return;
    }
    stops_[static_cast<std::size_t>(index)].color = color;
    update();
    emit stopsEdited(false);
}

void ColorBarWidget::removeStop(int index) {
    if (index <= 0 || index >= static_cast<int>(stops_.size()) - 1) {
        return;  // the ends stay
    }
    stops_.erase(stops_.begin() + index);
    selected_ = -1;
    dragged_ = -1;
    update();
    emit stopsEdited(false);
}

void ColorBarWidget::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    const QRectF bar = barRect();
    for (int x = 0; x < static_cast<int>(std::ceil(bar.width())); ++x) {
        const double fraction = x / std::max(bar.width() - 1.0, 1.0);
        painter.setPen(toQColor(scene::colorAt(stops_, fraction)));
        painter.drawLine(QPointF(bar.left() + x, bar.top()), QPointF(bar.left() + x, bar.bottom()));
    }
    painter.setPen(palette().mid().color());
    painter.setBrush(Qt::NoBrush);
    painter.drawRect(bar);
    // A triangle under the bar per stop, filled with its colour; the selected one outlined red.
    painter.setRenderHint(QPainter::Antialiasing);
    for (std::size_t i = 0; i < stops_.size(); ++i) {
        const double x = toWidgetX(stops_[i].fraction);
        QPainterPath marker;
        marker.moveTo(x, bar.bottom());
        marker.lineTo(x - kMarkerHeight / 2.0, bar.bottom() + kMarkerHeight);
        marker.lineTo(x + kMarkerHeight / 2.0, bar.bottom() + kMarkerHeight);
        marker.closeSubpath();
        painter.setPen(QPen(static_cast<int>(i) == selected_ ? Qt::red : Qt::black, 1));
        painter.setBrush(toQColor(stops_[i].color));
        painter.drawPath(marker);
    }
}

void ColorBarWidget::mousePressEvent(QMouseEvent* event) {
    const int near = stopNear(event->localPos());
    if (event->button() == Qt::RightButton) {
        removeStop(near);
        return;
    }
    if (event->button() != Qt::LeftButton) {
        return;
    }
    moved_ = false;
    if (near >= 0) {
        selected_ = near;
        // The ends keep their fractions.
        dragged_ = near > 0 && near + 1 < static_cast<int>(stops_.size()) ? near : -1;
        update();
        return;
    }
    const double fraction = fractionAt(event->localPos().x());
    const auto after = std::upper_bound(
        stops_.begin(), stops_.end(), fraction,
        [](double value, const scene::ColorStop& stop) { return value < stop.fraction; });
    if (after == stops_.begin() || after == stops_.end() ||
        fraction - (after - 1)->fraction < scene::kMinimumStopGap ||
        after->fraction - fraction < scene::kMinimumStopGap) {
        return;  // too close to a stop to be a new one
    }
    const auto inserted = stops_.insert(after, {fraction, scene::colorAt(stops_, fraction)});
    selected_ = static_cast<int>(inserted - stops_.begin());
    dragged_ = selected_;
    update();
    emit stopsEdited(false);
}

void ColorBarWidget::mouseMoveEvent(QMouseEvent* event) {
    if (dragged_ < 0) {
        return;
    }
    const auto index = static_cast<std::size_t>(dragged_);
    const double low = stops_[index - 1].fraction + scene::kMinimumStopGap;
    const double high = stops_[index + 1].fraction - scene::kMinimumStopGap;
    stops_[index].fraction = std::clamp(fractionAt(event->localPos().x()), low, high);
    moved_ = true;
    update();
    emit stopsEdited(true);
}

void ColorBarWidget::mouseReleaseEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton && dragged_ >= 0) {
        dragged_ = -1;
        if (moved_) {
            emit stopsEdited(false);
        }
    }
}

void ColorBarWidget::mouseDoubleClickEvent(QMouseEvent* event) {
    const int near = stopNear(event->localPos());
    if (near < 0 || event->button() != Qt::LeftButton) {
        return;
    }
    dragged_ = -1;
    const QColor chosen = QColorDialog::getColor(
        toQColor(stops_[static_cast<std::size_t>(near)].color), this, tr("Colour of the stop"));
    if (chosen.isValid()) {
        setStopColor(near, {chosen.redF(), chosen.greenF(), chosen.blueF()});
    }
}

void ColorBarWidget::keyPressEvent(QKeyEvent* event) {
    if (event->key() == Qt::Key_Delete || event->key() == Qt::Key_Backspace) {
        removeStop(selected_);
        return;
    }
    QWidget::keyPressEvent(event);
}

}  // namespace seisview::app
