#include "seisview/app/SectionTools.h"

#include <QAction>
#include <QFileDialog>
#include <QInputDialog>
#include <QLineEdit>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QPointer>
#include <QProgressDialog>
#include <QStringList>
#include <QtConcurrent>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "seisview/app/ErrorMessage.h"
#include "seisview/app/SceneView3D.h"
#include "seisview/app/SliceView2D.h"
#include "seisview/volume/Extract.h"

namespace seisview::app {

SectionTools::SectionTools(QMainWindow* window, SceneView3D* view3d, SliceView2D* view2d)
    : QObject(window), window_(window), view3d_(view3d), view2d_(view2d) {
    sections_ = window->menuBar()->addMenu(tr("Se&ctions"));
    sections_->setObjectName("menuSections");
    QAction* plane = sections_->addAction(tr("Add an &oblique plane"));
    plane->setObjectName("actionAddPlane");
    plane->setToolTip(tr("A plane through the middle of the volume: drag it or its arrow in 3-D"));
    connect(plane, &QAction::triggered, this, [this] { addPlane(); });
    QAction* line = sections_->addAction(tr("Add a &random line…"));
    line->setObjectName("actionAddRandomLine");
    connect(line, &QAction::triggered, this, &SectionTools::askRandomLine);
    drawLine_ = sections_->addAction(tr("&Draw a random line on the time slice"));
    drawLine_->setObjectName("actionDrawRandomLine");
    drawLine_->setCheckable(true);
    drawLine_->setToolTip(
        tr("Click its nodes on the time slice in the 2-D view; Enter or a double click ends it"));
    connect(drawLine_, &QAction::toggled, this, [this](bool on) {
        if (on) {
            emit timeSliceWanted();
        }
        view2d_->setNodePicking(on);
    });
    connect(view2d_, &SliceView2D::randomLineDrawn, this,
            [this](const std::vector<std::array<double, 2>>& nodes) {
                drawLine_->setChecked(false);
                if (scene_ == nullptr || nodes.empty()) {
                    return;
                }
                const scene::SliceId id = scene_->addRandomLine(nodes);
                emit sliceAdded(id);
                emit sceneChanged();
            });

    QMenu* data = sections_->addMenu(tr("&Export data"));
    data->setObjectName("menuExportData");
    const std::pair<const char*, ExportWhat> exports[] = {
        {QT_TR_NOOP("The &clip box…"), ExportWhat::ClipBox},
        {QT_TR_NOOP("The &box between the bounding slices…"), ExportWhat::BoxBetweenSlices},
        {QT_TR_NOOP("The &random line…"), ExportWhat::RandomLine}};
    for (const auto& [text, what] : exports) {
        QAction* action = data->addAction(tr(text));
        connect(action, &QAction::triggered, this, [this, what = what] { askExport(what); });
    }
    connect(&exportWatcher_, &QFutureWatcher<ExportOutcome>::finished, this, [this] {
        if (exportProgress_ != nullptr) {
            exportProgress_->deleteLater();
            exportProgress_ = nullptr;
        }
        const ExportOutcome outcome = exportWatcher_.result();
        if (outcome.cancelled) {
            emit exportCancelled(outcome.message);
        } else {
            emit exportFinished(outcome.written, outcome.message);
        }
    });

    clip_ = window->menuBar()->addMenu(tr("C&lip"));
    clip_->setObjectName("menuClip");
    clipBox_ = clip_->addAction(tr("Clip &box"));
    clipBox_->setObjectName("actionClipBox");
    clipBox_->setCheckable(true);
    clipBox_->setToolTip(tr("Render only inside a box: drag its faces in 3-D"));
    connect(clipBox_, &QAction::toggled, this, &SectionTools::setClipBox);
    invertBox_ = clip_->addAction(tr("Keep what lies &outside the box"));
    invertBox_->setObjectName("actionInvertClip");
    invertBox_->setCheckable(true);
    connect(invertBox_, &QAction::toggled, this, [this](bool on) {
        if (scene_ != nullptr) {
            scene_->setVolumeBoxInverted(on);
            emit sceneChanged();
        }
    });
    clipPlane_ = clip_->addAction(tr("Clip &plane"));
    clipPlane_->setObjectName("actionClipPlane");
    clipPlane_->setCheckable(true);
    clipPlane_->setToolTip(tr("Cut the volume by a plane: drag it or turn its arrow in 3-D"));
    connect(clipPlane_, &QAction::toggled, this, [this](bool on) {
        view3d_->setClipPlaneHandle(on);
        emit sceneChanged();
    });
    flipPlane_ = clip_->addAction(tr("&Flip the clip plane"));
    flipPlane_->setObjectName("actionFlipClipPlane");
    flipPlane_->setToolTip(tr("Keep the other side of the clip plane"));
    connect(flipPlane_, &QAction::triggered, this, [this] {
        if (scene_ == nullptr || scene_->clipPlanes().empty()) {
            return;
        }
        scene::ClipPlane flipped = scene_->clipPlanes().front();
        for (double& c : flipped.normal) {
            c = -c;
        }
        scene_->setClipPlanes({flipped});
        view3d_->setClipPlaneHandle(true);  // the handle turned with it
        emit sceneChanged();
    });
    connect(clipPlane_, &QAction::toggled, flipPlane_, &QAction::setEnabled);
    flipPlane_->setEnabled(false);
    clipSlices_ = clip_->addAction(tr("Clip the &slices too"));
    clipSlices_->setObjectName("actionClipSlices");
    clipSlices_->setCheckable(true);
    connect(clipSlices_, &QAction::toggled, this, [this](bool on) {
        if (scene_ != nullptr) {
            scene_->setSlicesClipped(on);
            emit sceneChanged();
        }
    });
    connect(view3d_, &SceneView3D::clipChanged, this, &SectionTools::sceneChanged);
    setScene(nullptr);
}

SectionTools::~SectionTools() {
    exportCancel_ = true;  // the job reads a copy of the work area, but reports to this
    exportWatcher_.waitForFinished();
}

void SectionTools::setScene(scene::Scene* scene) {
    scene_ = scene;
    for (QAction* action : {clipBox_, invertBox_, clipPlane_, clipSlices_, drawLine_}) {
        const QSignalBlocker block(action);
        action->setChecked(false);
    }
    flipPlane_->setEnabled(false);
    view2d_->setNodePicking(false);
    sections_->setEnabled(scene != nullptr);
    clip_->setEnabled(scene != nullptr);
}

void SectionTools::setBoundingSlices(std::function<std::vector<scene::SliceId>()> slices) {
    boundingSlices_ = std::move(slices);
}

void SectionTools::setSliceIn2d(std::function<std::optional<scene::SliceId>()> sliceIn2d) {
    sliceIn2d_ = std::move(sliceIn2d);
}

bool SectionTools::exportData(ExportWhat what, const QString& target) {
    const auto refuse = [this](const QString& why) {
        emit exportFinished(false, why);
        return false;
    };
    if (scene_ == nullptr) {
        return refuse(tr("No work area is open."));
    }
    if (exporting()) {
        return refuse(tr("An export is running."));
    }
    const volume::Dims& dims = scene_->workArea().volume.dims();
    volume::ExtractBox box = volume::ExtractBox::whole(dims);
    std::vector<volume::LineNode> nodes;
    switch (what) {
        case ExportWhat::ClipBox: {
            const auto clip = scene_->volumeBox();
            if (!clipBox_->isChecked() || !clip || scene_->volumeBoxInverted()) {
                return refuse(tr("There is no clip box (kept inside) to export."));
            }
            box.axes = {volume::IndexRange{clip->samples[0], clip->samples[1]},
                        volume::IndexRange{clip->crosslines[0], clip->crosslines[1]},
                        volume::IndexRange{clip->inlines[0], clip->inlines[1]}};
            break;
        }
        case ExportWhat::BoxBetweenSlices: {
            // Per axis with two or more bounding slices, from the lowest to the highest.
            std::array<std::vector<std::int64_t>, 3> at;
            for (const scene::SliceId id :
                 boundingSlices_ ? boundingSlices_() : std::vector<scene::SliceId>{}) {
                if (scene_->hasSlice(id) && scene_->sliceKind(id) == scene::SliceKind::Axis) {
                    const auto a =
                        static_cast<std::size_t>(scene_->frame().dataAxis(scene_->sliceAxis(id)));
                    at[a].push_back(scene_->sliceIndex(id));
                }
            }
            bool bounded = false;
            for (std::size_t a = 0; a < 3; ++a) {
                if (at[a].size() >= 2) {
                    const auto [lo, hi] = std::minmax_element(at[a].begin(), at[a].end());
                    box.axes[a] = {*lo, *hi};
                    bounded = true;
                }
            }
            if (!bounded) {
                return refuse(tr("No two bounding slices of one axis: nothing bounds a box."));
            }
            break;
        }
        case ExportWhat::RandomLine: {
            std::optional<scene::SliceId> line = sliceIn2d_ ? sliceIn2d_() : std::nullopt;
            if (!line || !scene_->hasSlice(*line) ||
                scene_->sliceKind(*line) != scene::SliceKind::RandomLine) {
                line.reset();
                for (const scene::SliceId id : scene_->slices()) {
                    if (scene_->sliceKind(id) == scene::SliceKind::RandomLine) {
                        line = id;
                    }
                }
            }
            if (!line) {
                return refuse(tr("There is no random line to export."));
            }
            for (const scene::MapNode& node : scene_->randomLineNodes(*line)) {
                nodes.push_back({node[0], node[1]});
            }
            break;
        }
    }
    // A copy: the mapped samples are shared, and stay mapped while the export reads them.
    volume::OpenWorkArea source = scene_->workArea();
    exportCancel_ = false;
    exportProgress_ =
        new QProgressDialog(tr("Exporting to %1…").arg(target), tr("Cancel"), 0, 1000, window_);
    exportProgress_->setObjectName("exportProgress");
    exportProgress_->setMinimumDuration(500);
    exportProgress_->setAutoClose(false);
    exportProgress_->setAutoReset(false);
    connect(exportProgress_, &QProgressDialog::canceled, this, [this] { exportCancel_ = true; });
    QPointer<QProgressDialog> dialog = exportProgress_;
    const volume::ExtractProgress progress = [this, dialog](double fraction) {
        QMetaObject::invokeMethod(
            this,
            [dialog, fraction] {
                if (dialog != nullptr) {
                    dialog->setValue(static_cast<int>(std::lround(fraction * 1000.0)));
                }
            },
            Qt::QueuedConnection);
        return !exportCancel_.load();
    };
    const std::string path = target.toStdString();
    exportWatcher_.setFuture(QtConcurrent::run([source = std::move(source), box, nodes, what, path,
                                                progress]() -> ExportOutcome {
        try {
            volume::ExtractResult result;
            if (what == ExportWhat::RandomLine) {
                if (volume::exportKindOf(path) != volume::ExportKind::Segy) {
                    return {false, tr("A random line is written as SEG-Y (.sgy or .segy).")};
                }
                result = volume::extractRandomLine(source, nodes, box.axes[0], path, {}, progress);
            } else {
                switch (volume::exportKindOf(path)) {
                    case volume::ExportKind::Segy:
                        result = volume::extractToSegy(source, box, path, {}, progress);
                        break;
                    case volume::ExportKind::Vti:
                        result = volume::extractToVti(source, box, path, {}, progress);
                        break;
                    case volume::ExportKind::WorkArea:
                        result = volume::extractToWorkArea(source, box, path, {}, progress);
                        break;
                }
            }
            return {true, tr("Wrote %1 traces of %2 samples to %3")
                              .arg(result.traces)
                              .arg(result.samples)
                              .arg(QString::fromStdString(result.path))};
        } catch (const volume::ExtractCancelled&) {
            return {false, tr("Export cancelled: nothing was written."), true};
        } catch (const std::exception& e) {
            return {false, messageOf(e)};
        }
    }));
    return true;
}

void SectionTools::askExport(ExportWhat what) {
    const QString filter = what == ExportWhat::RandomLine
                               ? tr("SEG-Y (*.sgy *.segy)")
                               : tr("SEG-Y (*.sgy *.segy);;VTK image data (*.vti);;Work area "
                                    "(a new folder) (*)");
    const QString target = QFileDialog::getSaveFileName(window_, tr("Export data"), {}, filter);
    if (target.isEmpty()) {
        return;
    }
    exportData(what, target);
}

scene::SliceId SectionTools::addPlane() {
    if (scene_ == nullptr) {
        throw std::logic_error("no work area is open");
    }
    const volume::Dims& d = scene_->workArea().volume.dims();
    const std::array<double, 3> centre = scene_->frame().worldOf(
        0.5 * double(d.samples - 1), 0.5 * double(d.crosslines - 1), 0.5 * double(d.inlines - 1));
    // Vertical, across the default view's line of sight (it looks from the first inlines and the
    // last crosslines), so that it faces the user.
    const scene::SliceId id = scene_->addPlane({centre, {1.0, -1.0, 0.0}});
    view3d_->editPlane(id);
    emit sliceAdded(id);
    emit sceneChanged();
    return id;
}

std::vector<scene::MapNode> SectionTools::parseNodes(const QString& text) {
    std::vector<scene::MapNode> nodes;
    const QStringList pairs = text.split(':', Qt::SkipEmptyParts);
    for (const QString& pair : pairs) {
        const QStringList values = pair.split(',');
        bool okA = false;
        bool okB = false;
        const double a = values.size() == 2 ? values[0].trimmed().toDouble(&okA) : 0.0;
        const double b = values.size() == 2 ? values[1].trimmed().toDouble(&okB) : 0.0;
        if (!okA || !okB || !std::isfinite(a) || !std::isfinite(b)) {
            throw std::invalid_argument("'" + pair.trimmed().toStdString() +
                                        "' is not a node: give IL,XL pairs separated by ':'");
        }
        nodes.push_back({a, b});
    }
    if (nodes.empty()) {
        throw std::invalid_argument("no nodes: give IL,XL pairs separated by ':'");
    }
    return nodes;
}

scene::SliceId SectionTools::addRandomLine(const QString& text) {
    if (scene_ == nullptr) {
        throw std::logic_error("no work area is open");
    }
    const std::vector<scene::MapNode> nodes = parseNodes(text);
    const scene::SurveyFrame& frame = scene_->frame();
    for (const scene::MapNode& node : nodes) {
        const double i = frame.indexOf(scene::SliceAxis::InLine, node[0]);
        const double j = frame.indexOf(scene::SliceAxis::CrossLine, node[1]);
        const auto outside = [](double index, std::int64_t count) {
            return index < -1e-6 || index > static_cast<double>(count - 1) + 1e-6;
        };
        if (outside(i, frame.count(scene::SliceAxis::InLine)) ||
            outside(j, frame.count(scene::SliceAxis::CrossLine))) {
            throw std::invalid_argument(QString("the node %1,%2 lies outside the survey")
                                            .arg(node[0])
                                            .arg(node[1])
                                            .toStdString());
        }
    }
    const scene::SliceId id = scene_->addRandomLine(nodes);
    emit sliceAdded(id);
    emit sceneChanged();
    return id;
}

void SectionTools::askRandomLine() {
    if (scene_ == nullptr) {
        return;
    }
    const scene::SurveyFrame& frame = scene_->frame();
    const QString label =
        frame.kriged ? tr("Nodes as x,y pairs separated by ':' (two nodes: a vertical section)")
                     : tr("Nodes as inline,crossline pairs separated by ':' (two nodes: a "
                          "vertical section between them)");
    const auto first = [&](scene::SliceAxis axis) { return frame.surveyValueOf(axis, 0.0); };
    const auto last = [&](scene::SliceAxis axis) {
        return frame.surveyValueOf(axis, static_cast<double>(frame.count(axis) - 1));
    };
    const QString example = QString("%1,%2:%3,%4")
                                .arg(first(scene::SliceAxis::InLine))
                                .arg(first(scene::SliceAxis::CrossLine))
                                .arg(last(scene::SliceAxis::InLine))
                                .arg(last(scene::SliceAxis::CrossLine));
    bool ok = false;
    const QString text =
        QInputDialog::getText(window_, tr("Random line"), label, QLineEdit::Normal, example, &ok);
    if (!ok) {
        return;
    }
    try {
        addRandomLine(text);
    } catch (const std::exception& e) {
        showError(window_, tr("Random line"), messageOf(e));
    }
}

void SectionTools::setClipBox(bool on) {
    if (scene_ == nullptr) {
        return;
    }
    // On, it starts as the whole volume (the box between slices gives way to it); off, the
    // whole volume is rendered.
    scene_->setVolumeBox(std::nullopt);
    view3d_->setClipBoxHandle(on);
    emit sceneChanged();
}

}  // namespace seisview::app
