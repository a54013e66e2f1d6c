#include "seisview/app/SliceView2D.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <limits>

#include "seisview/app/AxisTicks.h"
#include "seisview/app/ColorBarWidget.h"
#include "seisview/app/WorkAreaText.h"

namespace seisview::app {
namespace {

constexpr int kLeftMargin = 64;
constexpr int kBottomMargin = 40;
constexpr int kTopMargin = 8;
constexpr int kRightMargin = 12;
constexpr int kColorSteps = 1024;
// The colour bar right of the section: its gap, width and tick length; its labels and title
// take the room they need beyond it.
constexpr int kColorBarGap = 14;
constexpr int kColorBarWidth = 14;
constexpr int kColorBarTick = 4;

/// Whether a section's rows run down index axis `axis` alone, every column from the same index
/// along it.
bool rowsRunAlong(const volume::Section& section, int axis) {
    const auto a = static_cast<std::size_t>(axis);
    for (std::size_t other = 0; other < 3; ++other) {
        if (other != a && section.down[other] != 0.0) {
            return false;
        }
    }
    if (section.down[a] == 0.0 || section.columns.empty()) {
        return false;
    }
    const double start = section.columns.front()[a];
    return std::all_of(section.columns.begin(), section.columns.end(),
                       [&](const volume::IndexPoint& p) { return std::abs(p[a] - start) < 1e-9; });
}

/// " (unit)", or nothing without one.
QString unitSuffix(const std::string& unit) {
    return unit.empty() ? QString() : QString(" (%1)").arg(QString::fromStdString(unit));
}

}  // namespace

SliceView2D::SliceView2D(QWidget* parent) : QWidget(parent) {
    qRegisterMetaType<MapNodes>("seisview::app::MapNodes");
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
    // A general section belongs to the volume it was made for.
    axisSlice_ = true;
    section_ = volume::Section();
    index_ = 0;
    pickedNodes_.clear();
    rebuild();
    showWholeSlice();
}

void SliceView2D::setSlice(scene::SliceAxis axis, std::int64_t index) {
    const bool sameShape = axisSlice_ && axis == axis_;
    axisSlice_ = true;
    axis_ = axis;
    index_ = index;
    rebuild();
    if (!sameShape) {
        showWholeSlice();
    }
    update();
}

void SliceView2D::setSection(const volume::Section& section) {
    const QSize before = image_.size();
    axisSlice_ = false;
    section_ = section;
    // Rows along the vertical axis run down the world, as in the axis slices: a kriged random
    // line, made from z's first (lowest) node, is turned over.
    const int vertical = frame_.verticalDataAxis();
    if (!section_.empty() && rowsRunAlong(section_, vertical)) {
        volume::IndexPoint step{0.0, 0.0, 0.0};
        step[static_cast<std::size_t>(vertical)] =
            section_.down[static_cast<std::size_t>(vertical)];
        const double rise =
            frame_.worldOf(step[0], step[1], step[2])[2] - frame_.worldOf(0, 0, 0)[2];
        if (rise > 0.0) {
            const auto v = static_cast<std::size_t>(vertical);
            for (volume::IndexPoint& column : section_.columns) {
                column[v] += static_cast<double>(section_.rows - 1) * section_.down[v];
            }
            section_.down[v] = -section_.down[v];
        }
    }
    rebuild();
    if (image_.size() != before) {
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
    values_.clear();
    if (area_ == nullptr || volume_.empty()) {
        image_ = QImage();
        return;
    }
    if (axisSlice_) {
        const std::int64_t count = frame_.count(axis_);
        index_ = std::clamp<std::int64_t>(index_, 0, std::max<std::int64_t>(count - 1, 0));
        section_ = frame_.axisSection(volume_.dims(), axis_, index_);
    }
    measureSection();
    if (section_.empty()) {  // a plane that misses the volume
        image_ = QImage();
        return;
    }
    values_ = volume::sampleSection(volume_, section_);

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
    // No value (NaN: no estimate, outside the volume): transparent, so the background shows.
    const auto colorOf = [&](float value) -> QRgb {
        if (!std::isfinite(value)) {
            return 0u;
        }
        const double position = (value - low) * scale;
        return table[static_cast<std::size_t>(std::clamp(position, 0.0, kColorSteps - 1.0))];
    };
    const auto columns = static_cast<int>(section_.columnCount());
    const auto rows = static_cast<int>(section_.rows);
    image_ = QImage(columns, rows, QImage::Format_ARGB32);
    for (int r = 0; r < rows; ++r) {
        auto* line = reinterpret_cast<QRgb*>(image_.scanLine(r));
        for (int c = 0; c < columns; ++c) {
            line[c] = colorOf(values_[static_cast<std::size_t>(c) * rows + r]);
        }
    }
}

void SliceView2D::measureSection() {
    columnDistance_.clear();
    distanceUnit_.clear();
    rowsAlongVertical_ = false;
    rowDistance_ = 0.0;
    if (section_.empty() || axisSlice_) {
        return;
    }
    // The length of one index step along each axis. Seismic: on the map only (the bin sizes
    // where the survey has coordinates, else one bin), as interpreters measure a line.
    std::array<double, 3> length{0.0, 0.0, 0.0};
    if (frame_.kriged) {
        for (std::size_t a = 0; a < 3; ++a) {
            length[a] = std::abs(frame_.grid[a].step);
        }
        distanceUnit_ = QString::fromStdString(frame_.grid[0].unit);
    } else {
        const auto& coordinates = area_->manifest.coordinates;
        const bool metric = coordinates.has_value() && coordinates->inlineSpacing > 0.0 &&
                            coordinates->crosslineSpacing > 0.0;
        length[static_cast<std::size_t>(frame_.dataAxis(scene::SliceAxis::InLine))] =
            metric ? coordinates->inlineSpacing : 1.0;
        length[static_cast<std::size_t>(frame_.dataAxis(scene::SliceAxis::CrossLine))] =
            metric ? coordinates->crosslineSpacing : 1.0;
        distanceUnit_ = metric ? tr("m") : tr("bins");
    }
    const auto measured = [&](const volume::IndexPoint& d) {
        double sum = 0.0;
        for (std::size_t a = 0; a < 3; ++a) {
            sum += d[a] * length[a] * d[a] * length[a];
        }
        return std::sqrt(sum);
    };
    columnDistance_.reserve(section_.columns.size());
    columnDistance_.push_back(0.0);
    for (std::size_t c = 1; c < section_.columns.size(); ++c) {
        const volume::IndexPoint& a = section_.columns[c - 1];
        const volume::IndexPoint& b = section_.columns[c];
        columnDistance_.push_back(columnDistance_.back() +
                                  measured({b[0] - a[0], b[1] - a[1], b[2] - a[2]}));
    }
    const int vertical = frame_.verticalDataAxis();
    rowsAlongVertical_ = rowsRunAlong(section_, vertical);
    // Down a tilted seismic plane, time and map distance have no common unit: rows are counted.
    const bool downMixesTime =
        !frame_.kriged && section_.down[static_cast<std::size_t>(vertical)] != 0.0;
    if (!rowsAlongVertical_ && !downMixesTime) {
        rowDistance_ = measured(section_.down);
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
                  std::max(area.width() - kLeftMargin - rightMargin(), 1),
                  std::max(area.height() - kTopMargin - kBottomMargin, 1));
}

int SliceView2D::rightMargin() const {
    if (image_.isNull()) {
        return kRightMargin;
    }
    const QFontMetrics metrics = fontMetrics();
    int widest = 0;
    for (const BarLabel& label : colorBarTicks(std::numeric_limits<double>::infinity())) {
        widest = std::max(widest, metrics.horizontalAdvance(label.text));
    }
    return kColorBarGap + kColorBarWidth + kColorBarTick + 2 + widest + 6 + metrics.height() + 2;
}

QRectF SliceView2D::colorBarRect(const QRect& area) const {
    if (image_.isNull()) {
        return {};
    }
    const QRectF plot = plotArea(area);
    return {plot.right() + kColorBarGap, plot.top(), static_cast<double>(kColorBarWidth),
            plot.height()};
}

QString SliceView2D::colorBarTitle() const {
    if (area_ == nullptr) {
        return {};
    }
    if (volume_.data() == area_->volume.data()) {
        return QString::fromStdString(area_->manifest.volume.array);
    }
    for (const auto& [name, array] : area_->arrays) {
        if (array.data() == volume_.data()) {
            return QString::fromStdString(name);
        }
    }
    return tr("value");
}

QStringList SliceView2D::colorBarLabels(double barHeight) const {
    QStringList labels;
    for (const BarLabel& label : colorBarTicks(barHeight)) {
        labels << label.text;
    }
    return labels;
}

std::vector<SliceView2D::BarLabel> SliceView2D::colorBarTicks(double barHeight) const {
    const double low = colorMap_.range.low;
    const double high = colorMap_.range.high;
    if (!(high > low) || !std::isfinite(high - low)) {
        return {};
    }
    const auto fractionOf = [&](double value) { return (value - low) / (high - low); };
    // Candidates from the top down; the ends of an amplitude range always show (the clip).
    std::vector<BarLabel> candidates;
    const bool codes = formationCodes_ && area_ != nullptr;
    if (codes) {  // the ends are half a code beyond the first and last: names, not values
        std::vector<workarea::Formation> formations = area_->manifest.formations;
        std::sort(formations.begin(), formations.end(),
                  [](const auto& a, const auto& b) { return a.code > b.code; });
        for (const workarea::Formation& f : formations) {
            const double fraction = fractionOf(f.code);
            if (fraction > 0.0 && fraction < 1.0) {
                candidates.push_back({fraction, QString::fromStdString(f.name)});
            }
        }
    } else {
        candidates.push_back({1.0, QString::number(high, 'g', 4)});
        const double step = niceTickStep(high - low, 5);
        for (auto k = static_cast<std::int64_t>(std::floor(high / step)); k * step > low; --k) {
            const double fraction = fractionOf(static_cast<double>(k) * step);
            if (fraction < 1.0) {
                candidates.push_back({fraction, QString::number(k * step, 'g', 4)});
            }
        }
        candidates.push_back({0.0, QString::number(low, 'g', 4)});
    }
    // None closer than a line of text to the last one kept (nor to the low end).
    const double gap = 1.2 * fontMetrics().height() / std::max(barHeight, 1.0);
    std::vector<BarLabel> kept;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        const BarLabel& c = candidates[i];
        const bool end = !codes && (i == 0 || i + 1 == candidates.size());
        const bool clear = kept.empty() || kept.back().fraction - c.fraction >= gap;
        const bool clearOfLow = codes || c.fraction >= gap;
        if (end || (clear && clearOfLow)) {
            kept.push_back(c);
        }
    }
    return kept;
}

void SliceView2D::paintColorBar(QPainter& painter, const QRect& area) const {
    const QRectF bar = colorBarRect(area);
    if (bar.isEmpty()) {
        return;
    }
    // The map as the section takes it (colorAt over the stops), the high end at the top.
    constexpr int kSteps = 256;
    QImage strip(1, kSteps, QImage::Format_RGB32);
    for (int i = 0; i < kSteps; ++i) {
        const double fraction = 1.0 - (i + 0.5) / kSteps;
        strip.setPixel(0, i, toQColor(scene::colorAt(colorMap_.stops, fraction)).rgb());
    }
    painter.drawImage(bar, strip);
    painter.setPen(palette().text().color());
    painter.drawRect(bar);
    const QFontMetrics metrics = painter.fontMetrics();
    for (const BarLabel& label : colorBarTicks(bar.height())) {
        const double y = bar.bottom() - label.fraction * bar.height();
        painter.drawLine(QPointF(bar.right(), y), QPointF(bar.right() + kColorBarTick, y));
        painter.drawText(QPointF(bar.right() + kColorBarTick + 2, y + metrics.ascent() / 2.0 - 1),
                         label.text);
    }
    painter.save();
    painter.translate(area.right() - 2 - metrics.height() / 2.0, bar.center().y());
    painter.rotate(-90);
    painter.drawText(
        QRectF(-bar.height() / 2, -metrics.height() / 2.0, bar.height(), metrics.height()),
        Qt::AlignCenter, colorBarTitle());
    painter.restore();
}

QPointF SliceView2D::toImage(const QPointF& position) const {
    const QRectF plot = plotArea(rect());
    return {visible_.left() + (position.x() - plot.left()) / plot.width() * visible_.width(),
            visible_.top() + (position.y() - plot.top()) / plot.height() * visible_.height()};
}

QPointF SliceView2D::toPlot(const QRectF& plot, const QPointF& imagePoint) const {
    return {plot.left() + (imagePoint.x() - visible_.left()) / visible_.width() * plot.width(),
            plot.top() + (imagePoint.y() - visible_.top()) / visible_.height() * plot.height()};
}

QPointF SliceView2D::widgetPosition(const QPointF& imagePoint) const {
    return toPlot(plotArea(rect()), imagePoint);
}

volume::IndexPoint SliceView2D::indexPointAt(double column, double row) const {
    const std::vector<volume::IndexPoint>& columns = section_.columns;
    if (columns.empty()) {
        return {0.0, 0.0, 0.0};
    }
    volume::IndexPoint p = columns.front();
    if (columns.size() > 1) {
        const double c =
            std::clamp(std::floor(column), 0.0, static_cast<double>(columns.size() - 2));
        const auto i = static_cast<std::size_t>(c);
        const double t = column - c;
        for (std::size_t a = 0; a < 3; ++a) {
            p[a] = columns[i][a] + t * (columns[i + 1][a] - columns[i][a]);
        }
    }
    for (std::size_t a = 0; a < 3; ++a) {
        p[a] += row * section_.down[a];
    }
    return p;
}

double SliceView2D::horizontalValue(double x) const {
    if (axisSlice_) {  // crosslines across inlines, inlines (kriged x) across the rest
        const scene::SliceAxis across = axis_ == scene::SliceAxis::InLine
                                            ? scene::SliceAxis::CrossLine
                                            : scene::SliceAxis::InLine;
        return frame_.surveyValueOf(
            across, indexPointAt(x, 0.0)[static_cast<std::size_t>(frame_.dataAxis(across))]);
    }
    const std::size_t n = columnDistance_.size();
    if (n < 2) {
        return n == 1 ? columnDistance_.front() : 0.0;
    }
    const double c = std::clamp(std::floor(x), 0.0, static_cast<double>(n - 2));
    const auto i = static_cast<std::size_t>(c);
    return columnDistance_[i] + (x - c) * (columnDistance_[i + 1] - columnDistance_[i]);
}

double SliceView2D::verticalValue(double y) const {
    if (axisSlice_ || rowsAlongVertical_) {  // time (kriged z) down; the map's crosslines (y)
        const scene::SliceAxis down = axisSlice_ && axis_ == scene::SliceAxis::TimeSlice
                                          ? scene::SliceAxis::CrossLine
                                          : scene::SliceAxis::TimeSlice;
        return frame_.surveyValueOf(
            down, indexPointAt(0.0, y)[static_cast<std::size_t>(frame_.dataAxis(down))]);
    }
    return rowDistance_ > 0.0 ? y * rowDistance_ : y;
}

QString SliceView2D::horizontalTitle() const {
    if (!axisSlice_) {
        return tr("distance along the section") + unitSuffix(distanceUnit_.toStdString());
    }
    const scene::SliceAxis across =
        axis_ == scene::SliceAxis::InLine ? scene::SliceAxis::CrossLine : scene::SliceAxis::InLine;
    if (frame_.kriged) {
        return QString(frame_.axisName(across)) + unitSuffix(frame_.axisUnit(across));
    }
    return axis_ == scene::SliceAxis::InLine ? tr("crossline") : tr("inline");
}

QString SliceView2D::verticalTitle() const {
    if (!axisSlice_ && !rowsAlongVertical_) {
        return rowDistance_ > 0.0
                   ? tr("distance down the plane") + unitSuffix(distanceUnit_.toStdString())
                   : tr("rows down the plane");
    }
    const scene::SliceAxis up = axisSlice_ && axis_ == scene::SliceAxis::TimeSlice
                                    ? scene::SliceAxis::CrossLine
                                    : scene::SliceAxis::TimeSlice;
    if (frame_.kriged) {
        return QString(frame_.axisName(up)) + unitSuffix(frame_.axisUnit(up));
    }
    return up == scene::SliceAxis::CrossLine
               ? tr("crossline")
               : QString::fromStdString(frame_.samples.unit.empty() ? "ms" : frame_.samples.unit);
}

std::array<std::int64_t, 3> SliceView2D::voxelOf(int x, int y) const {
    // An axis section's points lie on voxels.
    const volume::IndexPoint p = section_.pointAt(x, y);
    return {std::llround(p[0]), std::llround(p[1]), std::llround(p[2])};
}

QString SliceView2D::mapLabel(const volume::IndexPoint& point) const {
    const auto valueOf = [&](scene::SliceAxis axis) {
        return compactNumber(
            frame_.surveyValueOf(axis, point[static_cast<std::size_t>(frame_.dataAxis(axis))]), 1);
    };
    return valueOf(scene::SliceAxis::InLine) + "/" + valueOf(scene::SliceAxis::CrossLine);
}

QString SliceView2D::describeSectionPoint(int column, int row) const {
    const volume::IndexPoint p = section_.pointAt(column, row);
    const float value =
        values_[static_cast<std::size_t>(column) * static_cast<std::size_t>(section_.rows) +
                static_cast<std::size_t>(row)];
    const QString along =
        tr("%1 along the section")
            .arg(compactNumber(columnDistance_[static_cast<std::size_t>(column)], 1) +
                 (distanceUnit_.isEmpty() ? QString() : " " + distanceUnit_));
    if (frame_.kriged) {
        std::array<double, 3> where{};
        const scene::SliceAxis axes[] = {scene::SliceAxis::InLine, scene::SliceAxis::CrossLine,
                                         scene::SliceAxis::TimeSlice};
        for (std::size_t a = 0; a < 3; ++a) {
            where[a] = frame_.surveyValueOf(axes[a],
                                            p[static_cast<std::size_t>(frame_.dataAxis(axes[a]))]);
        }
        return describeGridPoint(frame_, where, value, area_->manifest, formationCodes_) + ", " +
               along;
    }
    const volume::Dims& dims = volume_.dims();
    const std::array<std::int64_t, 3> sizes = {dims.samples, dims.crosslines, dims.inlines};
    bool inside = true;
    for (std::size_t a = 0; a < 3; ++a) {
        inside = inside && p[a] > -1e-6 && p[a] < static_cast<double>(sizes[a] - 1) + 1e-6;
    }
    // A point on a trace that was missing says so, as on the axis slices.
    bool missing = false;
    const double crossline = std::nearbyint(p[1]);
    const double inlineIndex = std::nearbyint(p[2]);
    if (inside && std::abs(p[1] - crossline) < 1e-6 && std::abs(p[2] - inlineIndex) < 1e-6) {
        const auto trace = static_cast<std::size_t>(inlineIndex) *
                               static_cast<std::size_t>(frame_.crosslines.count) +
                           static_cast<std::size_t>(crossline);
        missing = trace < area_->traceMask.size() && area_->traceMask[trace] == 0;
    }
    const QString what = std::isfinite(value) ? QString::number(value, 'g', 5)
                         : inside             ? tr("no value")
                                              : tr("outside the survey");
    return describeSeismicPoint(frame_, p[0], p[1], p[2], what, missing) + ", " + along;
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
    if (!axisSlice_) {
        return describeSectionPoint(x, y);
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
    return describeSeismicPoint(frame_, static_cast<double>(sample), static_cast<double>(crossline),
                                static_cast<double>(inlineIndex), QString::number(value, 'g', 5),
                                missing);
}

bool SliceView2D::mapShown() const {
    return axisSlice_ && axis_ == scene::SliceAxis::TimeSlice && !image_.isNull();
}

std::optional<std::array<double, 2>> SliceView2D::mapNodeAt(const QPointF& position) const {
    if (!mapShown() || !plotArea(rect()).contains(position)) {
        return std::nullopt;
    }
    const QPointF at = toImage(position);
    const int x = static_cast<int>(std::floor(at.x()));
    const int y = static_cast<int>(std::floor(at.y()));
    if (x < 0 || y < 0 || x >= image_.width() || y >= image_.height()) {
        return std::nullopt;
    }
    // The pixel's own trace: a map section's points lie on them.
    const volume::IndexPoint p = section_.pointAt(x, y);
    const auto valueOf = [&](scene::SliceAxis axis) {
        return frame_.surveyValueOf(axis, p[static_cast<std::size_t>(frame_.dataAxis(axis))]);
    };
    return std::array<double, 2>{valueOf(scene::SliceAxis::InLine),
                                 valueOf(scene::SliceAxis::CrossLine)};
}

QPointF SliceView2D::mapImagePointOf(const std::array<double, 2>& node) const {
    // The map's columns run along the inlines (kriged x), its rows along the crosslines (y).
    const auto across = static_cast<std::size_t>(frame_.dataAxis(scene::SliceAxis::InLine));
    const auto down = static_cast<std::size_t>(frame_.dataAxis(scene::SliceAxis::CrossLine));
    const volume::IndexPoint p = frame_.mapIndexOf(node[0], node[1]);
    const volume::IndexPoint& first = section_.columns.front();
    const double columnStep =
        section_.columns.size() > 1 ? section_.columns[1][across] - first[across] : 1.0;
    const double rowStep = section_.down[down] != 0.0 ? section_.down[down] : 1.0;
    return {(p[across] - first[across]) / columnStep + 0.5,
            (p[down] - first[down]) / rowStep + 0.5};
}

void SliceView2D::setNodePicking(bool on) {
    nodePicking_ = on;
    if (!on) {
        pickedNodes_.clear();
        hoverAt_.reset();
    }
    if (on) {
        setCursor(Qt::CrossCursor);
    } else {
        unsetCursor();
    }
    update();
}

void SliceView2D::addNodeAt(const QPointF& position) {
    // The same trace twice in a row adds nothing to the line.
    if (const auto node = mapNodeAt(position);
        node.has_value() && (pickedNodes_.empty() || pickedNodes_.back() != *node)) {
        pickedNodes_.push_back(*node);
        update();
    }
}

void SliceView2D::finishRandomLine() {
    if (pickedNodes_.size() < 2) {
        return;  // one node is no line yet
    }
    MapNodes nodes;
    nodes.swap(pickedNodes_);
    update();
    emit randomLineDrawn(nodes);
}

void SliceView2D::paintNodeMarks(QPainter& painter, const QRectF& plot) const {
    if (axisSlice_ || section_.nodeColumns.empty()) {
        return;
    }
    const QFontMetrics metrics = painter.fontMetrics();
    painter.save();
    painter.setClipRect(plot);
    for (const std::int64_t column : section_.nodeColumns) {
        if (column < 0 || column >= section_.columnCount()) {
            continue;
        }
        const double x = toPlot(plot, {static_cast<double>(column) + 0.5, 0.0}).x();
        if (x < plot.left() || x > plot.right()) {
            continue;
        }
        painter.setPen(QPen(Qt::black, 1.5));
        painter.drawLine(QPointF(x, plot.top()), QPointF(x, plot.bottom()));
        // The label on a light box, readable over any colour map; kept inside the plot.
        const QString label = mapLabel(section_.columns[static_cast<std::size_t>(column)]);
        const double width = metrics.horizontalAdvance(label) + 6.0;
        const double left = std::clamp(x - width / 2.0, plot.left(), plot.right() - width);
        const QRectF box(left, plot.top() + 2.0, width, metrics.height() + 2.0);
        painter.fillRect(box, QColor(255, 255, 255, 210));
        painter.drawText(box, Qt::AlignCenter, label);
    }
    painter.restore();
}

void SliceView2D::paintPickedNodes(QPainter& painter, const QRectF& plot) const {
    if (!mapShown() || pickedNodes_.empty()) {
        return;
    }
    QPolygonF line;
    for (const std::array<double, 2>& node : pickedNodes_) {
        line << toPlot(plot, mapImagePointOf(node));
    }
    painter.save();
    painter.setClipRect(plot);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.setPen(QPen(Qt::yellow, 2.0));
    painter.drawPolyline(line);
    painter.setPen(QPen(Qt::black, 1.0));
    painter.setBrush(Qt::yellow);
    for (const QPointF& node : line) {
        painter.drawEllipse(node, 4.0, 4.0);
    }
    painter.restore();
}

void SliceView2D::paintTo(QPainter& painter, const QRect& area) const {
    painter.fillRect(area, palette().window());
    if (image_.isNull()) {
        painter.drawText(area, Qt::AlignCenter,
                         area_ == nullptr ? tr("No work area open")
                                          : tr("The section does not cross the volume"));
        return;
    }
    const QRectF plot = plotArea(area);
    painter.drawImage(plot, image_, visible_);
    paintNodeMarks(painter, plot);
    paintPickedNodes(painter, plot);
    painter.setPen(palette().text().color());
    painter.drawRect(plot);

    // Ticks at round values; a pixel's centre carries its value.
    const QFontMetrics metrics = painter.fontMetrics();
    const auto drawTicks = [&](bool horizontal) {
        const double first = horizontal ? visible_.left() : visible_.top();
        const double last = horizontal ? visible_.right() : visible_.bottom();
        const auto valueAt = [&](double c) {
            return horizontal ? horizontalValue(c - 0.5) : verticalValue(c - 0.5);
        };
        const double a = valueAt(first);
        const double b = valueAt(last);
        if (!(std::abs(b - a) > 0.0)) {
            return;  // a section of one column has no extent to mark
        }
        const bool linear = !horizontal || horizontalIsLinear();
        // Where an axis that only grows (the distance along a random line) takes a value.
        const auto positionOf = [&](double value) {
            if (linear) {
                return first + (value - a) / (b - a) * (last - first);
            }
            double lo = first;
            double hi = last;
            for (int i = 0; i < 60; ++i) {
                const double mid = 0.5 * (lo + hi);
                (valueAt(mid) < value ? lo : hi) = mid;
            }
            return 0.5 * (lo + hi);
        };
        const double step = niceTickStep(b - a, horizontal ? 6 : 8);
        const double lo = std::min(a, b);
        const double hi = std::max(a, b);
        for (double value = std::ceil(lo / step) * step; value <= hi; value += step) {
            const double c = positionOf(value);
            const QString label = QString::number(value, 'g', 6);
            if (horizontal) {
                const double x = plot.left() + (c - first) / (last - first) * plot.width();
                painter.drawLine(QPointF(x, plot.bottom()), QPointF(x, plot.bottom() + 4));
                painter.drawText(QPointF(x - metrics.horizontalAdvance(label) / 2.0,
                                         plot.bottom() + 4 + metrics.ascent()),
                                 label);
            } else {
                const double y = plot.top() + (c - first) / (last - first) * plot.height();
                painter.drawLine(QPointF(plot.left() - 4, y), QPointF(plot.left(), y));
                painter.drawText(QPointF(plot.left() - 6 - metrics.horizontalAdvance(label),
                                         y + metrics.ascent() / 2.0),
                                 label);
            }
        }
    };
    drawTicks(true);
    drawTicks(false);
    paintColorBar(painter, area);
    QString title;
    if (axisSlice_) {
        title = tr("%1 %2")
                    .arg(frame_.axisName(axis_))
                    .arg(frame_.surveyValueOf(axis_, static_cast<double>(index_)));
    } else if (!section_.nodeColumns.empty()) {
        title = tr("random line, %1 nodes").arg(section_.nodeColumns.size());
    }
    painter.drawText(
        QRectF(plot.left(), plot.bottom() + 4 + metrics.height(), plot.width(), metrics.height()),
        Qt::AlignCenter, horizontalTitle() + (title.isEmpty() ? QString() : "    (" + title + ")"));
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
    // The segment the next click would add.
    if (nodePicking_ && mapShown() && !pickedNodes_.empty() && hoverAt_.has_value()) {
        const QRectF plot = plotArea(rect());
        const QPointF last = toPlot(plot, mapImagePointOf(pickedNodes_.back()));
        painter.setClipRect(plot);
        painter.setPen(QPen(Qt::yellow, 1, Qt::DashLine));
        painter.drawLine(last, *hoverAt_);
    }
}

void SliceView2D::mousePressEvent(QMouseEvent* event) {
    if (nodePicking_ && event->button() == Qt::LeftButton && mapShown()) {
        // A click adds a node instead of starting a zoom rectangle.
        dragButton_ = Qt::NoButton;
        addNodeAt(event->localPos());
        return;
    }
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
    if (nodePicking_) {
        hoverAt_ = event->localPos();
        if (!pickedNodes_.empty()) {
            update();
        }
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

void SliceView2D::mouseDoubleClickEvent(QMouseEvent* event) {
    // The double click's first press has placed the last node already, as a rule.
    if (nodePicking_ && event->button() == Qt::LeftButton && mapShown()) {
        addNodeAt(event->localPos());
        finishRandomLine();
        return;
    }
    showWholeSlice();
}

void SliceView2D::wheelEvent(QWheelEvent* event) {
    const double factor = event->angleDelta().y() > 0 ? 0.8 : 1.25;
    const QPointF about = toImage(event->position());
    setVisibleRect(QRectF(about + (visible_.topLeft() - about) * factor, visible_.size() * factor));
}

void SliceView2D::keyPressEvent(QKeyEvent* event) {
    if (nodePicking_) {
        switch (event->key()) {
            case Qt::Key_Backspace:
                if (!pickedNodes_.empty()) {
                    pickedNodes_.pop_back();
                    update();
                }
                return;
            case Qt::Key_Return:
            case Qt::Key_Enter:
                finishRandomLine();
                return;
            case Qt::Key_Escape:
                pickedNodes_.clear();
                update();
                return;
            default:
                break;
        }
    }
    QWidget::keyPressEvent(event);
}

void SliceView2D::leaveEvent(QEvent*) {
    if (hoverAt_.has_value()) {
        hoverAt_.reset();
        update();
    }
    emit hovered({});
}

}  // namespace seisview::app
