#include "seisview/app/TransferFunctionEditor.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QPushButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <exception>

#include "seisview/app/ColorBarWidget.h"
#include "seisview/app/ErrorMessage.h"

namespace seisview::app {
namespace {

constexpr int kHistogramBins = 128;
constexpr double kGrabRadius = 7.0;  // pixels

}  // namespace

OpacityCurveWidget::OpacityCurveWidget(QWidget* parent) : QWidget(parent) {
    setObjectName("opacityCurve");
    setMinimumSize(200, 120);
    setMouseTracking(false);
    setToolTip(
        tr("Drag a point to change the opacity; click to add a point; right click or "
           "double click a point to remove it."));
}

void OpacityCurveWidget::setPoints(std::vector<std::pair<double, double>> points) {
    points_ = std::move(points);
    sortPoints();
    dragged_ = -1;
    update();
}

void OpacityCurveWidget::setColorMap(scene::ColorStops stops) {
    colorMap_ = std::move(stops);
    update();
}

void OpacityCurveWidget::setHistogram(std::vector<std::uint64_t> counts) {
    histogram_ = std::move(counts);
    update();
}

QRectF OpacityCurveWidget::plotRect() const {
    return QRectF(kGrabRadius, kGrabRadius, width() - 2 * kGrabRadius, height() - 2 * kGrabRadius);
}

QPointF OpacityCurveWidget::toWidget(double fraction, double opacity) const {
    const QRectF r = plotRect();
    return {r.left() + (fraction + 1.0) / 2.0 * r.width(), r.bottom() - opacity * r.height()};
}

std::pair<double, double> OpacityCurveWidget::fromWidget(const QPointF& position) const {
    const QRectF r = plotRect();
    const double fraction = (position.x() - r.left()) / r.width() * 2.0 - 1.0;
    const double opacity = (r.bottom() - position.y()) / r.height();
    return {std::clamp(fraction, -1.0, 1.0), std::clamp(opacity, 0.0, 1.0)};
}

void OpacityCurveWidget::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.fillRect(rect(), palette().base());
    const QRectF r = plotRect();

    // Histogram, log counts: seismic amplitudes pile up near zero.
    if (!histogram_.empty()) {
        const double top = std::log1p(
            static_cast<double>(*std::max_element(histogram_.begin(), histogram_.end())));
        const double barWidth = r.width() / static_cast<double>(histogram_.size());
        for (std::size_t i = 0; i < histogram_.size(); ++i) {
            const double h = top > 0 ? std::log1p(static_cast<double>(histogram_[i])) / top : 0;
            painter.fillRect(QRectF(r.left() + i * barWidth, r.bottom() - h * r.height(),
                                    barWidth + 0.5, h * r.height()),
                             QColor(200, 200, 200));
        }
    }
    painter.setPen(QPen(palette().mid().color(), 1, Qt::DashLine));
    painter.drawLine(toWidget(0.0, 0.0), toWidget(0.0, 1.0));
    painter.setPen(palette().mid().color());
    painter.drawRect(r);

    painter.setRenderHint(QPainter::Antialiasing);
    QPainterPath curve;
    if (!points_.empty()) {
        curve.moveTo(toWidget(-1.0, points_.front().second));
        for (const auto& [fraction, opacity] : points_) {
            curve.lineTo(toWidget(fraction, opacity));
        }
        curve.lineTo(toWidget(1.0, points_.back().second));  // flat beyond the ends, as VTK does
    }
    painter.setPen(QPen(palette().text().color(), 1.5));
    painter.drawPath(curve);
    for (std::size_t i = 0; i < points_.size(); ++i) {
        const auto& [fraction, opacity] = points_[i];
        const double colorFraction = (fraction + 1.0) / 2.0;
        painter.setBrush(toQColor(scene::colorAt(colorMap_, colorFraction)));
        painter.setPen(QPen(static_cast<int>(i) == dragged_ ? Qt::red : Qt::black, 1));
        painter.drawEllipse(toWidget(fraction, opacity), 5.0, 5.0);
    }
}

int OpacityCurveWidget::pointNear(const QPointF& position) const {
    int best = -1;
    double bestDistance = kGrabRadius;
    for (std::size_t i = 0; i < points_.size(); ++i) {
        const QPointF p = toWidget(points_[i].first, points_[i].second);
        const double distance = std::hypot(p.x() - position.x(), p.y() - position.y());
        if (distance <= bestDistance) {
            best = static_cast<int>(i);
            bestDistance = distance;
        }
    }
    return best;
}

void OpacityCurveWidget::sortPoints() {
    std::stable_sort(points_.begin(), points_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
}

void OpacityCurveWidget::removePoint(int index) {
    if (index < 0 || points_.size() <= 2) {
        return;  // a curve needs two points to be a curve
    }
    points_.erase(points_.begin() + index);
    dragged_ = -1;
    update();
    emit pointsEdited(false);
}

void OpacityCurveWidget::mousePressEvent(QMouseEvent* event) {
    const int near = pointNear(event->localPos());
    if (event->button() == Qt::RightButton) {
        removePoint(near);
        return;
    }
    if (event->button() != Qt::LeftButton) {
        return;
    }
    if (near >= 0) {
        dragged_ = near;
    } else {
        points_.push_back(fromWidget(event->localPos()));
        sortPoints();
        dragged_ = pointNear(event->localPos());
        emit pointsEdited(true);
    }
    update();
}

void OpacityCurveWidget::mouseMoveEvent(QMouseEvent* event) {
    if (dragged_ < 0) {
        return;
    }
    auto moved = fromWidget(event->localPos());
    // A point stays between its neighbours, so that dragging never reorders the curve.
    const double left = dragged_ > 0 ? points_[dragged_ - 1].first : -1.0;
    const double right =
        dragged_ + 1 < static_cast<int>(points_.size()) ? points_[dragged_ + 1].first : 1.0;
    moved.first = std::clamp(moved.first, left, right);
    points_[dragged_] = moved;
    update();
    emit pointsEdited(true);
}

void OpacityCurveWidget::mouseReleaseEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton && dragged_ >= 0) {
        dragged_ = -1;
        update();
        emit pointsEdited(false);
    }
}

void OpacityCurveWidget::mouseDoubleClickEvent(QMouseEvent* event) {
    removePoint(pointNear(event->localPos()));
}

TransferFunctionEditor::TransferFunctionEditor(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    auto* form = new QFormLayout;
    presetCombo_ = new QComboBox(this);
    presetCombo_->setObjectName("presetCombo");
    for (const scene::TransferPreset& preset : scene::builtInPresets()) {
        presetCombo_->addItem(QString::fromStdString(preset.name));
    }
    form->addRow(tr("Preset"), presetCombo_);
    colorMapCombo_ = new QComboBox(this);
    colorMapCombo_->setObjectName("colorMapCombo");
    for (const scene::ColorMapName map : scene::allColorMaps()) {
        colorMapCombo_->addItem(scene::colorMapName(map), static_cast<int>(map));
    }
    colorMapCombo_->setPlaceholderText(tr("custom"));  // shown once the stops are edited
    form->addRow(tr("Colour map"), colorMapCombo_);
    clipSpin_ = new QDoubleSpinBox(this);
    clipSpin_->setRange(50.0, 100.0);
    clipSpin_->setDecimals(2);  // 99.95 is a clip interpreters use
    clipSpin_->setSuffix(tr(" %"));
    clipSpin_->setToolTip(
        tr("The colour range is +- this percentile of |amplitude|: the rest saturate"));
    form->addRow(tr("Clip at"), clipSpin_);
    layout->addLayout(form);
    curve_ = new OpacityCurveWidget(this);
    layout->addWidget(curve_, 1);
    colorBar_ = new ColorBarWidget(this);
    colorBar_->setHorizontalMargin(kGrabRadius);  // lines up with the curve's plot
    layout->addWidget(colorBar_);
    rangeLabel_ = new QLabel(this);
    layout->addWidget(rangeLabel_);
    auto* buttons = new QHBoxLayout;
    auto* loadButton = new QPushButton(tr("Load…"), this);
    auto* saveButton = new QPushButton(tr("Save…"), this);
    buttons->addWidget(loadButton);
    buttons->addWidget(saveButton);
    layout->addLayout(buttons);

    connect(presetCombo_, qOverload<int>(&QComboBox::activated), this, [this](int index) {
        setPreset(scene::builtInPresets().at(static_cast<std::size_t>(index)));
        changed(false);
    });
    connect(colorMapCombo_, qOverload<int>(&QComboBox::activated), this, [this](int) {
        preset_.colorMap = scene::colorStops(
            static_cast<scene::ColorMapName>(colorMapCombo_->currentData().toInt()));
        showColorMap();
        changed(false);
    });
    connect(colorBar_, &ColorBarWidget::stopsEdited, this, [this](bool dragging) {
        preset_.colorMap = colorBar_->stops();
        showColorMap(false);
        changed(dragging);
    });
    connect(clipSpin_, &QDoubleSpinBox::editingFinished, this, [this] {
        if (clipSpin_->value() != preset_.clipPercentile) {
            preset_.clipPercentile = clipSpin_->value();
            rebinHistogram();
            changed(false);
        }
    });
    connect(curve_, &OpacityCurveWidget::pointsEdited, this, [this](bool dragging) {
        preset_.opacity = curve_->points();
        changed(dragging);
    });
    connect(loadButton, &QPushButton::clicked, this, &TransferFunctionEditor::loadWithDialog);
    connect(saveButton, &QPushButton::clicked, this, &TransferFunctionEditor::saveWithDialog);
    setPreset(scene::builtInPresets().front());
}

void TransferFunctionEditor::setPreset(const scene::TransferPreset& preset) {
    preset_ = preset;
    showPreset();
    rebinHistogram();
}

void TransferFunctionEditor::applyPreset(const scene::TransferPreset& preset) {
    setPreset(preset);
    emit presetChanged(preset_, false);
}

void TransferFunctionEditor::showPreset() {
    const int presetIndex = presetCombo_->findText(QString::fromStdString(preset_.name));
    if (presetIndex >= 0) {
        presetCombo_->setCurrentIndex(presetIndex);
    } else {
        presetCombo_->setCurrentIndex(-1);
        presetCombo_->setPlaceholderText(QString::fromStdString(preset_.name));
    }
    clipSpin_->setValue(preset_.clipPercentile);
    curve_->setPoints(preset_.opacity);
    showColorMap();
}

void TransferFunctionEditor::showColorMap(bool resetBar) {
    const auto named = scene::namedColorMap(preset_.colorMap);
    colorMapCombo_->setCurrentIndex(named ? colorMapCombo_->findData(static_cast<int>(*named))
                                          : -1);  // -1 shows "custom"
    curve_->setColorMap(preset_.colorMap);
    if (resetBar) {
        colorBar_->setStops(preset_.colorMap);
    }
}

void TransferFunctionEditor::setAmplitudes(const workarea::AmplitudeHistogram& amplitudes,
                                           double low, double high,
                                           const std::vector<std::uint64_t>& counts) {
    amplitudes_ = amplitudes;
    histogramLow_ = low;
    histogramHigh_ = high;
    counts_ = counts;
    rebinHistogram();
}

void TransferFunctionEditor::setFixedRange(std::optional<scene::AmplitudeRange> range) {
    fixedRange_ = range;
    clipSpin_->setEnabled(!fixedRange_);
    rebinHistogram();
}

scene::AmplitudeRange TransferFunctionEditor::range() const {
    if (fixedRange_) {
        return *fixedRange_;
    }
    return scene::defaultAmplitudeRange(amplitudes_, preset_.clipPercentile);
}

void TransferFunctionEditor::rebinHistogram() {
    const scene::AmplitudeRange clip = range();
    if (fixedRange_) {
        rangeLabel_->setText(
            tr("Values %1 to %2").arg(clip.low, 0, 'g', 4).arg(clip.high, 0, 'g', 4));
    } else {
        rangeLabel_->setText(tr("Amplitudes %1 to %2 (clip at %3 %)")
                                 .arg(clip.low, 0, 'g', 4)
                                 .arg(clip.high, 0, 'g', 4)
                                 .arg(preset_.clipPercentile));
    }
    std::vector<std::uint64_t> bins(kHistogramBins, 0);
    if (counts_.empty() || histogramHigh_ <= histogramLow_ || clip.high <= clip.low) {
        curve_->setHistogram({});
        return;
    }
    const double sourceWidth = (histogramHigh_ - histogramLow_) / counts_.size();
    for (std::size_t i = 0; i < counts_.size(); ++i) {
        const double amplitude = histogramLow_ + (i + 0.5) * sourceWidth;
        const double fraction = (amplitude - clip.low) / (clip.high - clip.low);
        if (fraction >= 0.0 && fraction < 1.0) {
            bins[static_cast<std::size_t>(fraction * kHistogramBins)] += counts_[i];
        }
    }
    curve_->setHistogram(std::move(bins));
}

void TransferFunctionEditor::changed(bool dragging) {
    if (!dragging && presetCombo_->currentIndex() >= 0) {
        // Edited away from the built-in it started from: say so, keep the name for saving.
        const auto builtIn = scene::builtInPreset(preset_.name);
        if (builtIn &&
            (builtIn->opacity != preset_.opacity || builtIn->colorMap != preset_.colorMap ||
             builtIn->clipPercentile != preset_.clipPercentile)) {
            preset_.name += "-edited";
            showPreset();
        }
    }
    emit presetChanged(preset_, dragging);
}

void TransferFunctionEditor::loadWithDialog() {
    const QString path = QFileDialog::getOpenFileName(this, tr("Load transfer function"), {},
                                                      tr("JSON (*.json);;All files (*)"));
    if (path.isEmpty()) {
        return;
    }
    try {
        load(path);
    } catch (const std::exception& e) {
        showError(this, tr("Load transfer function"), messageOf(e));
    }
}

void TransferFunctionEditor::saveWithDialog() {
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Save transfer function"), QString::fromStdString(preset_.name) + ".json",
        tr("JSON (*.json)"));
    if (path.isEmpty()) {
        return;
    }
    try {
        save(path);
    } catch (const std::exception& e) {
        showError(this, tr("Save transfer function"), messageOf(e));
    }
}

void TransferFunctionEditor::save(const QString& path) const {
    scene::saveTransferPreset(preset_, path.toStdString());
}

void TransferFunctionEditor::load(const QString& path) {
    setPreset(scene::loadTransferPreset(path.toStdString()));
    emit presetChanged(preset_, false);
}

}  // namespace seisview::app
