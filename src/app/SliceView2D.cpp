#include "seisview/app/SliceView2D.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "seisview/app/AxisTicks.h"
#include "seisview/app/WorkAreaText.h"

namespace seisview::app {
namespace {

constexpr int kLeftMargin = 64;
constexpr int kBottomMargin = 40;
constexpr int kTopMargin = 8;
constexpr int kRightMargin = 12;
constexpr int kColorSteps = 1024;

}  // namespace

SliceView2D::SliceView2D(QWidget* parent) : QWidget(parent) {
    setObjectName("sliceView2D");
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
}

void SliceView2D::setWorkArea(std::shared_ptr<const volume::OpenWorkArea> area) {
    area_ = std::move(area);
    volume_ = volume::Volume();
    formationCodes_ = false;
    if (area_ != nullptr) {
        frame_ = scene::SurveyFrame::fromManifest(area_->manifest);
        volume_ = area_->volume;
    }
    index_ = 0;
    rebuild();
    showWholeSlice();
}

void SliceView2D::setSlice(scene::SliceAxis axis, std::int64_t index) {
    const bool sameShape = axis == axis_;
    axis_ = axis;
    index_ = index;
    rebuild();
    if (!sameShape) {
        showWholeSlice();
    }
    update();
}

void SliceView2D::setShownVolume(const volume::Volume& volume, bool formationCodes) {
    volume_ = volume;
    formationCodes_ = formationCodes;
    rebuild();
    update();
}

void SliceView2D::setColorMap(const scene::ColorMap& map) {
    colorMap_ = map;
    rebuild();
    update();
}

void SliceView2D::rebuild() {
    if (area_ == nullptr || volume_.empty()) {
        image_ = QImage();
        return;
    }
    const volume::Volume& v = volume_;
    const volume::Dims& dims = v.dims();
    const std::int64_t count = frame_.count(axis_);
    index_ = std::clamp<std::int64_t>(index_, 0, count - 1);

    // The colour map as a table; the scene's colour function defines it.
    const render::ColorFunction colors = scene::colorFunction(colorMap_);
    std::vector<QRgb> table(kColorSteps);
    const double low = colorMap_.range.low;
    const double high = colorMap_.range.high;
    for (int i = 0; i < kColorSteps; ++i) {
        const render::Rgb c = colors.evaluate(low + (high - low) * i / (kColorSteps - 1));
        table[i] = qRgb(static_cast<int>(std::lround(std::clamp(c.r, 0.0, 1.0) * 255)),
                        static_cast<int>(std::lround(std::clamp(c.g, 0.0, 1.0) * 255)),
                        static_cast<int>(std::lround(std::clamp(c.b, 0.0, 1.0) * 255)));
    }
    const double scale = high > low ? (kColorSteps - 1) / (high - low) : 0.0;
    const auto colorOf = [&](float value) {
        const double position = std::isfinite(value) ? (value - low) * scale : 0.0;
        return table[static_cast<std::size_t>(std::clamp(position, 0.0, kColorSteps - 1.0))];
    };

    if (frame_.kriged) {
        // No estimate (NaN): transparent, so the background shows. Rows from the top: z and y
        // increase upwards.
        const auto kriged = [&](float value) { return std::isfinite(value) ? colorOf(value) : 0u; };
        switch (axis_) {
            case scene::SliceAxis::InLine: {  // constant x: y across, z up
                image_ = QImage(dims.crosslines, dims.inlines, QImage::Format_ARGB32);
                const std::vector<float> slice = v.timeSlice(index_);  // [z][y]
                for (std::int64_t z = 0; z < dims.inlines; ++z) {
                    auto* line = reinterpret_cast<QRgb*>(image_.scanLine(dims.inlines - 1 - z));
                    for (std::int64_t y = 0; y < dims.crosslines; ++y) {
                        line[y] = kriged(slice[z * dims.crosslines + y]);
                    }
                }
                break;
            }
            case scene::SliceAxis::CrossLine: {  // constant y: x across, z up
                image_ = QImage(dims.samples, dims.inlines, QImage::Format_ARGB32);
                const std::vector<float> slice = v.crosslineSlice(index_);  // [z][x]
                for (std::int64_t z = 0; z < dims.inlines; ++z) {
                    auto* line = reinterpret_cast<QRgb*>(image_.scanLine(dims.inlines - 1 - z));
                    for (std::int64_t x = 0; x < dims.samples; ++x) {
                        line[x] = kriged(slice[z * dims.samples + x]);
                    }
                }
                break;
            }
            case scene::SliceAxis::TimeSlice: {  // constant z: a map, x across, y up
                image_ = QImage(dims.samples, dims.crosslines, QImage::Format_ARGB32);
                const float* slice = v.inlineSlice(index_);  // [y][x]
                for (std::int64_t y = 0; y < dims.crosslines; ++y) {
                    auto* line = reinterpret_cast<QRgb*>(image_.scanLine(dims.crosslines - 1 - y));
                    for (std::int64_t x = 0; x < dims.samples; ++x) {
                        line[x] = kriged(slice[y * dims.samples + x]);
                    }
                }
                break;
            }
        }
        return;
    }

    switch (axis_) {
        case scene::SliceAxis::InLine: {  // crosslines across, samples down
            image_ = QImage(dims.crosslines, dims.samples, QImage::Format_RGB32);
            const float* slice = v.inlineSlice(index_);
            for (std::int64_t s = 0; s < dims.samples; ++s) {
                auto* line = reinterpret_cast<QRgb*>(image_.scanLine(s));
                for (std::int64_t xl = 0; xl < dims.crosslines; ++xl) {
                    line[xl] = colorOf(slice[xl * dims.samples + s]);
                }
            }
            break;
        }
        case scene::SliceAxis::CrossLine: {  // inlines across, samples down
            image_ = QImage(dims.inlines, dims.samples, QImage::Format_RGB32);
            const std::vector<float> slice = v.crosslineSlice(index_);
            for (std::int64_t s = 0; s < dims.samples; ++s) {
                auto* line = reinterpret_cast<QRgb*>(image_.scanLine(s));
                for (std::int64_t il = 0; il < dims.inlines; ++il) {
                    line[il] = colorOf(slice[il * dims.samples + s]);
                }
            }
            break;
        }
        case scene::SliceAxis::TimeSlice: {  // a map: inlines across, crosslines up
            image_ = QImage(dims.inlines, dims.crosslines, QImage::Format_RGB32);
            const std::vector<float> slice = v.timeSlice(index_);
            for (std::int64_t xl = 0; xl < dims.crosslines; ++xl) {
                auto* line = reinterpret_cast<QRgb*>(image_.scanLine(dims.crosslines - 1 - xl));
                for (std::int64_t il = 0; il < dims.inlines; ++il) {
                    line[il] = colorOf(slice[il * dims.crosslines + xl]);
                }
            }
            break;
        }
    }
}

void SliceView2D::setVisibleRect(const QRectF& rect) {
    visible_ = rect.normalized().intersected(QRectF(QPointF(0, 0), image_.size()));
    if (visible_.width() < 2 || visible_.height() < 2) {
        visible_ = QRectF(visible_.center() - QPointF(1, 1), QSizeF(2, 2));
    }
    update();
}

void SliceView2D::showWholeSlice() {
    visible_ = QRectF(QPointF(0, 0), image_.size());
    update();
}

QRectF SliceView2D::plotArea(const QRect& area) const {
    return QRectF(area.left() + kLeftMargin, area.top() + kTopMargin,
                  std::max(area.width() - kLeftMargin - kRightMargin, 1),
                  std::max(area.height() - kTopMargin - kBottomMargin, 1));
}

QPointF SliceView2D::toImage(const QPointF& position) const {
    const QRectF plot = plotArea(rect());
    return {visible_.left() + (position.x() - plot.left()) / plot.width() * visible_.width(),
            visible_.top() + (position.y() - plot.top()) / plot.height() * visible_.height()};
}

QPointF SliceView2D::widgetPosition(const QPointF& imagePoint) const {
    const QRectF plot = plotArea(rect());
    return {plot.left() + (imagePoint.x() - visible_.left()) / visible_.width() * plot.width(),
            plot.top() + (imagePoint.y() - visible_.top()) / visible_.height() * plot.height()};
}

double SliceView2D::horizontalValue(double x) const {
    if (frame_.kriged) {  // y across constant-x sections, else x
        return frame_.surveyValueOf(axis_ == scene::SliceAxis::InLine ? scene::SliceAxis::CrossLine
                                                                      : scene::SliceAxis::InLine,
                                    x);
    }
    return axis_ == scene::SliceAxis::InLine ? frame_.crosslineNumber(x) : frame_.inlineNumber(x);
}

double SliceView2D::verticalValue(double y) const {
    if (frame_.kriged) {  // z up the sections, y up the map; rows count from the top
        return frame_.surveyValueOf(axis_ == scene::SliceAxis::TimeSlice
                                        ? scene::SliceAxis::CrossLine
                                        : scene::SliceAxis::TimeSlice,
                                    image_.height() - 1 - y);
    }
    if (axis_ == scene::SliceAxis::TimeSlice) {
        return frame_.crosslineNumber(image_.height() - 1 - y);
    }
    return frame_.timeMs(y);
}

QString SliceView2D::horizontalTitle() const {
    if (frame_.kriged) {
        const scene::SliceAxis across = axis_ == scene::SliceAxis::InLine
                                            ? scene::SliceAxis::CrossLine
                                            : scene::SliceAxis::InLine;
        const std::string unit = frame_.axisUnit(across);
        return QString(frame_.axisName(across)) +
               (unit.empty() ? QString() : QString(" (%1)").arg(QString::fromStdString(unit)));
    }
    return axis_ == scene::SliceAxis::InLine ? tr("crossline") : tr("inline");
}

QString SliceView2D::verticalTitle() const {
    if (frame_.kriged) {
        const scene::SliceAxis up = axis_ == scene::SliceAxis::TimeSlice
                                        ? scene::SliceAxis::CrossLine
                                        : scene::SliceAxis::TimeSlice;
        const std::string unit = frame_.axisUnit(up);
        return QString(frame_.axisName(up)) +
               (unit.empty() ? QString() : QString(" (%1)").arg(QString::fromStdString(unit)));
    }
    return axis_ == scene::SliceAxis::TimeSlice
               ? tr("crossline")
               : QString::fromStdString(frame_.samples.unit.empty() ? "ms" : frame_.samples.unit);
}

std::array<std::int64_t, 3> SliceView2D::voxelOf(int x, int y) const {
    if (frame_.kriged) {  // (x, y, z); rows from the top, z and y upwards
        const std::int64_t up = image_.height() - 1 - y;
        switch (axis_) {
            case scene::SliceAxis::InLine:
                return {index_, x, up};
            case scene::SliceAxis::CrossLine:
                return {x, index_, up};
            case scene::SliceAxis::TimeSlice:
                break;
        }
        return {x, up, index_};
    }
    switch (axis_) {
        case scene::SliceAxis::InLine:
            return {y, x, index_};
        case scene::SliceAxis::CrossLine:
            return {y, index_, x};
        case scene::SliceAxis::TimeSlice:
            break;
    }
    return {index_, image_.height() - 1 - y, x};
}

QString SliceView2D::describe(const QPointF& position) const {
    if (area_ == nullptr || image_.isNull() || !plotArea(rect()).contains(position)) {
        return {};
    }
    const QPointF at = toImage(position);
    const int x = static_cast<int>(std::floor(at.x()));
    const int y = static_cast<int>(std::floor(at.y()));
    if (x < 0 || y < 0 || x >= image_.width() || y >= image_.height()) {
        return {};
    }
    const auto [sample, crossline, inlineIndex] = voxelOf(x, y);
    const float value = volume_.at(sample, crossline, inlineIndex);
    if (frame_.kriged) {
        const std::array<std::int64_t, 3> node = {sample, crossline, inlineIndex};
        std::array<double, 3> where{};
        const scene::SliceAxis axes[] = {scene::SliceAxis::InLine, scene::SliceAxis::CrossLine,
                                         scene::SliceAxis::TimeSlice};
        for (int a = 0; a < 3; ++a) {
            where[a] =
                frame_.surveyValueOf(axes[a], static_cast<double>(node[frame_.dataAxis(axes[a])]));
        }
        return describeGridPoint(frame_, where, value, area_->manifest, formationCodes_);
    }
    const std::size_t trace =
        static_cast<std::size_t>(inlineIndex * frame_.crosslines.count + crossline);
    const bool missing = trace < area_->traceMask.size() && area_->traceMask[trace] == 0;
    return tr("inline %1, crossline %2, %3 ms: %4%5")
        .arg(frame_.inlineNumber(inlineIndex))
        .arg(frame_.crosslineNumber(crossline))
        .arg(frame_.timeMs(sample))
        .arg(value, 0, 'g', 5)
        .arg(missing ? tr(" (missing trace)") : QString());
}

void SliceView2D::paintTo(QPainter& painter, const QRect& area) const {
    painter.fillRect(area, palette().window());
    if (image_.isNull()) {
        painter.drawText(area, Qt::AlignCenter, tr("No work area open"));
        return;
    }
    const QRectF plot = plotArea(area);
    painter.drawImage(plot, image_, visible_);
    painter.setPen(palette().text().color());
    painter.drawRect(plot);

    // Ticks at round survey values; a pixel's centre carries its value.
    const QFontMetrics metrics = painter.fontMetrics();
    const auto drawTicks = [&](bool horizontal) {
        const double first = horizontal ? visible_.left() : visible_.top();
        const double last = horizontal ? visible_.right() : visible_.bottom();
        const auto valueAt = [&](double c) {
            return horizontal ? horizontalValue(c - 0.5) : verticalValue(c - 0.5);
        };
        const double a = valueAt(first);
        const double b = valueAt(last);
        const double step = niceTickStep(b - a, horizontal ? 6 : 8);
        const double lo = std::min(a, b);
        const double hi = std::max(a, b);
        for (double value = std::ceil(lo / step) * step; value <= hi; value += step) {
            const double c = first + (value - a) / (b - a) * (last - first);
            if (horizontal) {
                const double x = plot.left() + (c - first) / (last - first) * plot.width();
                painter.drawLine(QPointF(x, plot.bottom()), QPointF(x, plot.bottom() + 4));
                const QString label = QString::number(value, 'g', 6);
                painter.drawText(QPointF(x - metrics.horizontalAdvance(label) / 2.0,
                                         plot.bottom() + 4 + metrics.ascent()),
                                 label);
            } else {
                const double y = plot.top() + (c - first) / (last - first) * plot.height();
                painter.drawLine(QPointF(plot.left() - 4, y), QPointF(plot.left(), y));
                const QString label = QString::number(value, 'g', 6);
                painter.drawText(QPointF(plot.left() - 6 - metrics.horizontalAdvance(label),
                                         y + metrics.ascent() / 2.0),
                                 label);
            }
        }
    };
    drawTicks(true);
    drawTicks(false);
    const QString title = tr("%1 %2")
                              .arg(frame_.axisName(axis_))
                              .arg(frame_.surveyValueOf(axis_, static_cast<double>(index_)));
    painter.drawText(
        QRectF(plot.left(), plot.bottom() + 4 + metrics.height(), plot.width(), metrics.height()),
        Qt::AlignCenter, horizontalTitle() + "    (" + title + ")");
    painter.save();
    painter.translate(area.left() + metrics.height() / 2.0 + 2, plot.center().y());
    painter.rotate(-90);
    painter.drawText(
        QRectF(-plot.height() / 2, -metrics.height() / 2.0, plot.height(), metrics.height()),
        Qt::AlignCenter, verticalTitle());
    painter.restore();
}

QImage SliceView2D::render(const QSize& size) const {
    QImage image(size, QImage::Format_RGB32);
    QPainter painter(&image);
    paintTo(painter, QRect(QPoint(0, 0), size));
    return image;
}

void SliceView2D::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    paintTo(painter, rect());
    if (dragButton_ == Qt::LeftButton && !rubberBand_.isNull()) {
        painter.setPen(QPen(Qt::yellow, 1, Qt::DashLine));
        painter.drawRect(rubberBand_.normalized());
    }
}

void SliceView2D::mousePressEvent(QMouseEvent* event) {
    dragButton_ = event->button();
    pressAt_ = event->pos();
    pressVisible_ = visible_;
    rubberBand_ = QRect();
}

void SliceView2D::mouseMoveEvent(QMouseEvent* event) {
    if (dragButton_ == Qt::LeftButton) {
        rubberBand_ = QRect(pressAt_, event->pos());
        update();
    } else if (dragButton_ == Qt::MiddleButton || dragButton_ == Qt::RightButton) {
        const QRectF plot = plotArea(rect());
        const QPointF moved = event->pos() - pressAt_;
        const QPointF shift(moved.x() / plot.width() * pressVisible_.width(),
                            moved.y() / plot.height() * pressVisible_.height());
        visible_ = pressVisible_.translated(-shift);
        update();
    }
    emit hovered(describe(event->localPos()));
}

void SliceView2D::mouseReleaseEvent(QMouseEvent* event) {
    if (dragButton_ == Qt::LeftButton && event->button() == Qt::LeftButton) {
        const QRect band = QRect(pressAt_, event->pos()).normalized();
        rubberBand_ = QRect();
        if (band.width() > 4 && band.height() > 4) {
            setVisibleRect(QRectF(toImage(band.topLeft()), toImage(band.bottomRight())));
        }
        update();
    }
    dragButton_ = Qt::NoButton;
}

void SliceView2D::mouseDoubleClickEvent(QMouseEvent*) {
    showWholeSlice();
}

void SliceView2D::wheelEvent(QWheelEvent* event) {
    const double factor = event->angleDelta().y() > 0 ? 0.8 : 1.25;
    const QPointF about = toImage(event->position());
    setVisibleRect(QRectF(about + (visible_.topLeft() - about) * factor, visible_.size() * factor));
}

void SliceView2D::leaveEvent(QEvent*) {
    emit hovered({});
}

}  // namespace seisview::app
