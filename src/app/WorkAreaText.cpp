#include "seisview/app/WorkAreaText.h"

#include <QCoreApplication>
#include <QJsonDocument>
#include <QJsonObject>
#include <QStringList>
#include <cmath>

namespace seisview::app {
namespace {

QString tr(const char* text) {
    return QCoreApplication::translate("seisview::app::WorkAreaText", text);
}

QString withUnit(const std::string& unit) {
    return unit.empty() ? QString() : " " + QString::fromStdString(unit);
}

}  // namespace

QString compactNumber(double value, int decimals) {
    QString text = QString::number(value, 'f', decimals);
    if (text.contains('.')) {
        while (text.endsWith('0')) {
            text.chop(1);
        }
        if (text.endsWith('.')) {
            text.chop(1);
        }
    }
    return text == "-0" ? QString("0") : text;
}

QString krigingMethod(const workarea::Manifest& m) {
    const QJsonDocument document =
        QJsonDocument::fromJson(QByteArray::fromStdString(m.krigingJson));
    return document.object().value("method").toString();
}

QString workAreaSize(const workarea::Manifest& m) {
    const auto d = m.dims();
    if (m.kind == workarea::WorkAreaKind::Kriged) {
        return QString("%1 x %2 x %3").arg(d[0]).arg(d[1]).arg(d[2]);
    }
    return QString("%1 x %2 x %3")
        .arg(m.inlines.count)
        .arg(m.crosslines.count)
        .arg(m.samples.count);
}

QString describeWorkArea(const workarea::Manifest& m) {
    QStringList lines;
    const workarea::Statistics& s = m.statistics;
    if (m.kind != workarea::WorkAreaKind::Kriged) {
        lines << tr("Seismic survey: inlines %1-%2 (step %3), crosslines %4-%5 (step %6)")
                     .arg(m.inlines.first)
                     .arg(m.inlines.last)
                     .arg(m.inlines.step)
                     .arg(m.crosslines.first)
                     .arg(m.crosslines.last)
                     .arg(m.crosslines.step);
        lines << tr("%1 samples of %2 ms from %3 ms; amplitudes %4 to %5")
                     .arg(m.samples.count)
                     .arg(m.samples.intervalUs / 1000.0)
                     .arg(m.samples.firstMs)
                     .arg(s.min, 0, 'g', 4)
                     .arg(s.max, 0, 'g', 4);
        return lines.join('\n');
    }
    const QString method = krigingMethod(m);
    lines << tr("Kriged grid (%1), %2 nodes")
                 .arg(method.isEmpty() ? tr("method not recorded")
                                       : (method == "idw" ? tr("inverse distance")
                                                          : tr("%1 kriging").arg(method)))
                 .arg(workAreaSize(m));
    for (const workarea::GridAxis& a : m.grid) {
        lines << tr("  %1 %2 to %3%4, step %5")
                     .arg(QString::fromStdString(a.name))
                     .arg(a.first, 0, 'g', 8)
                     .arg(a.first + a.step * static_cast<double>(a.count - 1), 0, 'g', 8)
                     .arg(withUnit(a.unit))
                     .arg(a.step, 0, 'g', 6);
    }
    QStringList arrays{QString::fromStdString(m.volume.array)};
    for (const workarea::ExtraArray& a : m.arrays) {
        arrays << QString::fromStdString(a.name);
    }
    lines << tr("Arrays: %1").arg(arrays.join(", "));
    lines << tr("%1: %2 to %3%4")
                 .arg(QString::fromStdString(m.volume.array))
                 .arg(s.min, 0, 'g', 5)
                 .arg(s.max, 0, 'g', 5)
                 .arg(s.nonFinite > 0 ? tr(", %1 nodes without an estimate").arg(s.nonFinite)
                                      : QString());
    if (!m.formations.empty()) {
        QStringList formations;
        for (const workarea::Formation& f : m.formations) {
            formations << QString("%1 %2").arg(f.code).arg(QString::fromStdString(f.name));
        }
        lines << tr("Formations: %1").arg(formations.join(", "));
    }
    return lines.join('\n');
}

QString describeGridPoint(const scene::SurveyFrame& frame, const std::array<double, 3>& position,
                          float value, const workarea::Manifest& manifest, bool codes) {
    const scene::SliceAxis axes[] = {scene::SliceAxis::InLine, scene::SliceAxis::CrossLine,
                                     scene::SliceAxis::TimeSlice};
    QStringList where;
    for (int a = 0; a < 3; ++a) {
        where << QString("%1 %2%3")
                     .arg(frame.axisName(axes[a]))
                     .arg(position[a], 0, 'f', 1)
                     .arg(withUnit(frame.axisUnit(axes[a])));
    }
    QString what;
    if (!std::isfinite(value)) {
        what = tr("no estimate");
    } else {
        what = QString::number(value, 'g', 5);
        if (codes) {
            for (const workarea::Formation& f : manifest.formations) {
                if (static_cast<float>(f.code) == value) {
                    what += " " + QString::fromStdString(f.name);
                }
            }
        }
    }
    return where.join(", ") + ": " + what;
}

QString describeSeismicPoint(const scene::SurveyFrame& frame, double sampleIndex,
                             double crosslineIndex, double inlineIndex, const QString& what,
                             bool missing) {
    QString text = tr("inline %1, crossline %2, %3%4")
                       .arg(compactNumber(frame.inlineNumber(inlineIndex), 1))
                       .arg(compactNumber(frame.crosslineNumber(crosslineIndex), 1))
                       .arg(compactNumber(frame.timeMs(sampleIndex), 1))
                       .arg(withUnit(frame.axisUnit(scene::SliceAxis::TimeSlice)));
    if (const auto map = frame.mapOf(frame.worldOf(sampleIndex, crosslineIndex, inlineIndex))) {
        text += tr(", X %1 Y %2").arg(map->x, 0, 'f', 1).arg(map->y, 0, 'f', 1);
    }
    return text + ": " + what + (missing ? tr(" (missing trace)") : QString());
}

}  // namespace seisview::app
