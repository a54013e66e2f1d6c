#include "seisview/app/VariogramPlot.h"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

namespace seisview::app {
namespace {

constexpr int kLeftMargin = 58;
constexpr int kBottomMargin = 38;
constexpr int kTopMargin = 22;
constexpr int kRightMargin = 14;

// gstat's short form of a model: "0.02 Nug + 0.21 Sph(5200)".
QString modelText(const borehole::Variogram& model) {
    QStringList terms;
    for (const borehole::Structure& s : model.structures()) {
        QString term =
            QString("%1 %2").arg(s.partialSill, 0, 'g', 3).arg(borehole::modelShortName(s.type));
        if (s.type != borehole::ModelType::Nugget) {
            term += QString("(%1)").arg(s.range, 0, 'g', 4);
        }
        terms << term;
    }
    return terms.join(" + ");
}

}  // namespace

VariogramPlot::VariogramPlot(QWidget* parent) : QWidget(parent) {
    setObjectName("variogramPlot");
    setAutoFillBackground(false);
}

void VariogramPlot::setExperimental(std::vector<borehole::VariogramBin> bins) {
    bins_ = std::move(bins);
    update();
}

void VariogramPlot::setModel(std::optional<borehole::Variogram> model) {
    model_ = std::move(model);
    update();
}

double VariogramPlot::maxLag() const {
    double lag = 0.0;
    for (const borehole::VariogramBin& b : bins_) {
        lag = std::max(lag, b.distance);
    }
    if (lag > 0.0) {
        return 1.08 * lag;
    }
    // No bins: far enough to show the model reach its sill.
    if (model_) {
        for (const borehole::Structure& s : model_->structures()) {
            if (s.type != borehole::ModelType::Nugget && s.type != borehole::ModelType::Power) {
                lag = std::max(lag, 3.0 * s.range);
            }
        }
    }
    return lag > 0.0 ? lag : 1.0;
}

double VariogramPlot::maxSemivariance() const {
    double top = 0.0;
    for (const borehole::VariogramBin& b : bins_) {
        top = std::max(top, b.semivariance);
    }
    if (model_) {
        top = std::max(top, model_->semivarianceAt(maxLag()));
        if (model_->bounded()) {
            top = std::max(top, model_->sill());
        }
    }
    return top > 0.0 && std::isfinite(top) ? 1.12 * top : 1.0;
}

QRectF VariogramPlot::plotArea() const {
    return QRectF(kLeftMargin, kTopMargin, std::max(width() - kLeftMargin - kRightMargin, 1),
                  std::max(height() - kTopMargin - kBottomMargin, 1));
}

QPointF VariogramPlot::toWidget(double lag, double semivariance) const {
    const QRectF plot = plotArea();
    return {plot.left() + lag / maxLag() * plot.width(),
            plot.bottom() - semivariance / maxSemivariance() * plot.height()};
}

QVector<QPointF> VariogramPlot::curve() const {
    QVector<QPointF> points;
    if (!model_ || model_->structures().empty()) {
        return points;
    }
    const double last = maxLag();
    points.reserve(kCurveSteps + 2);
    points << QPointF(0.0, 0.0);
    // The nugget is a jump just beyond lag 0: draw it as one, not as a slope over the first step.
    points << QPointF(0.0, model_->semivarianceAt(last * 1e-9));
    for (int i = 1; i <= kCurveSteps; ++i) {
        const double h = last * i / kCurveSteps;
        points << QPointF(h, model_->semivarianceAt(h));
    }
    return points;
}

void VariogramPlot::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.fillRect(rect(), palette().base());
    const QRectF plot = plotArea();
    const QColor text = palette().text().color();
    const QFontMetrics metrics = painter.fontMetrics();
    const double lagSpan = maxLag();
    const double gammaSpan = maxSemivariance();

    // Ticks at round values, with faint grid lines.
    QColor grid = text;
    grid.setAlpha(40);
    const double lagStep = niceTickStep(lagSpan, 5);
    for (double h = 0.0; h <= lagSpan * (1 + 1e-9); h += lagStep) {
        const double x = toWidget(h, 0.0).x();
        painter.setPen(grid);
        painter.drawLine(QPointF(x, plot.top()), QPointF(x, plot.bottom()));
        painter.setPen(text);
        painter.drawLine(QPointF(x, plot.bottom()), QPointF(x, plot.bottom() + 4));
        const QString label = QString::number(h, 'g', 6);
        painter.drawText(QPointF(x - metrics.horizontalAdvance(label) / 2.0,
                                 plot.bottom() + 4 + metrics.ascent()),
                         label);
    }
    const double gammaStep = niceTickStep(gammaSpan, 5);
    for (double g = 0.0; g <= gammaSpan * (1 + 1e-9); g += gammaStep) {
        const double y = toWidget(0.0, g).y();
        painter.setPen(grid);
        painter.drawLine(QPointF(plot.left(), y), QPointF(plot.right(), y));
        painter.setPen(text);
        painter.drawLine(QPointF(plot.left() - 4, y), QPointF(plot.left(), y));
        const QString label = QString::number(g, 'g', 4);
        painter.drawText(QPointF(plot.left() - 6 - metrics.horizontalAdvance(label),
                                 y + metrics.ascent() / 2.0 - 1),
                         label);
    }
    painter.setPen(text);
    painter.drawRect(plot);
    painter.drawText(
        QRectF(plot.left(), height() - metrics.height() - 2, plot.width(), metrics.height()),
        Qt::AlignCenter, tr("lag distance"));
    painter.save();
    painter.translate(metrics.height() / 2.0 + 2, plot.center().y());
    painter.rotate(-90);
    painter.drawText(
        QRectF(-plot.height() / 2, -metrics.height() / 2.0, plot.height(), metrics.height()),
        Qt::AlignCenter, tr("semivariance"));
    painter.restore();

    painter.setClipRect(plot.adjusted(-8, -8, 8, 8));
    painter.setRenderHint(QPainter::Antialiasing, true);
    const QVector<QPointF> points = curve();
    if (!points.isEmpty()) {
        QPainterPath path;
        path.moveTo(toWidget(points.front().x(), points.front().y()));
        for (int i = 1; i < points.size(); ++i) {
            path.lineTo(toWidget(points[i].x(), points[i].y()));
        }
        painter.setPen(QPen(curveColour(), 2.0));
        painter.setBrush(Qt::NoBrush);
        painter.drawPath(path);
    }
    // Dots over the curve: their area grows with the pairs behind them, so a bin of few pairs
    // (which the fit weighs little) looks as light as it counts.
    std::uint64_t mostPairs = 1;
    for (const borehole::VariogramBin& b : bins_) {
        mostPairs = std::max(mostPairs, b.pairs);
    }
    std::vector<QRectF> taken;  // the dots, then the labels placed: labels go where these are not
    std::vector<std::pair<QPointF, double>> dots;
    for (const borehole::VariogramBin& b : bins_) {
        const QPointF at = toWidget(b.distance, b.semivariance);
        const double radius =
            2.5 + 4.5 * std::sqrt(static_cast<double>(b.pairs) / static_cast<double>(mostPairs));
        painter.setPen(QPen(pointColour().darker(140), 1.0));
        painter.setBrush(pointColour());
        painter.drawEllipse(at, radius, radius);
        dots.emplace_back(at, radius);
        taken.emplace_back(at - QPointF(radius, radius), QSizeF(2 * radius, 2 * radius));
    }
    QFont small = painter.font();
    small.setPointSizeF(std::max(6.0, small.pointSizeF() * 0.8));
    painter.setFont(small);
    const QFontMetrics smallMetrics(small);
    painter.setPen(text);
    for (std::size_t i = 0; i < bins_.size(); ++i) {
        const auto [at, radius] = dots[i];
        const QString label = QString::number(bins_[i].pairs);
        const QSizeF size(smallMetrics.horizontalAdvance(label), smallMetrics.height());
        const double gap = radius + 1.0;
        // Above right, below right, above left, below left; a count with no room is left out
        // (its dot's size still tells it).
        const QPointF corners[4] = {at + QPointF(gap, -gap - size.height()), at + QPointF(gap, gap),
                                    at + QPointF(-gap - size.width(), -gap - size.height()),
                                    at + QPointF(-gap - size.width(), gap)};
        for (const QPointF& corner : corners) {
            const QRectF box(corner, size);
            if (!plot.contains(box) ||
                std::any_of(taken.begin(), taken.end(),
                            [&box](const QRectF& other) { return other.intersects(box); })) {
                continue;
            }
            painter.drawText(box, Qt::AlignLeft | Qt::AlignVCenter, label);
            taken.push_back(box);
            break;
        }
    }
    painter.setClipping(false);
    if (model_ && !model_->structures().empty()) {
        const QString label = modelText(*model_);
        painter.setPen(curveColour().darker(120));
        painter.drawText(
            QRectF(plot.left(), 2, plot.width(), kTopMargin - 4), Qt::AlignRight | Qt::AlignVCenter,
            smallMetrics.elidedText(label, Qt::ElideLeft, static_cast<int>(plot.width())));
    }
    if (bins_.empty()) {
        painter.setPen(text);
        painter.drawText(plot, Qt::AlignCenter, tr("No experimental variogram"));
    }
}

}  // namespace seisview::app
