#include "seisview/app/MainWindow.h"

#include <QActionGroup>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QProgressBar>
#include <QScreen>
#include <QSettings>
#include <QStatusBar>
#include <QStyle>
#include <QThreadPool>
#include <QTimer>
#include <QToolButton>
#include <QUndoStack>
#include <QtConcurrent>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <thread>
#include <utility>

#include "seisview/app/AmplitudeHistogram.h"
#include "seisview/app/CreateWorkAreaDialog.h"
#include "seisview/app/ErrorMessage.h"
#include "seisview/app/HeadersPanel.h"
#include "seisview/app/KrigeDialog.h"
#include "seisview/app/SceneView3D.h"
#include "seisview/app/SectionTools.h"
#include "seisview/app/Session.h"
#include "seisview/app/SliceView2D.h"
#include "seisview/app/SlicesPanel.h"
#include "seisview/app/TransferFunctionEditor.h"
#include "seisview/app/UndoCommands.h"
#include "seisview/app/VerticalExaggerationDialog.h"
#include "seisview/app/WellColumnWidget.h"
#include "seisview/app/WellsPanel.h"
#include "seisview/app/WorkAreaPanel.h"
#include "seisview/app/WorkAreaText.h"
#include "seisview/render/RayCaster.h"
#include "seisview/volume/SliceCopy.h"
#include "seisview/volume/WorkAreaHistogram.h"
#include "seisview/workarea/WorkArea.h"
#include "ui_MainWindow.h"

namespace seisview::app {
namespace {

struct PreparationOutcome {
    bool cancelled = false;
    QString error;
};

struct SliceCopyOutcome {
    volume::Volume volume;  // with the copy attached, once built
    bool cancelled = false;
    QString error;
};

struct OpenOutcome {
    std::shared_ptr<const volume::OpenWorkArea> area;
    std::shared_ptr<const segy::SegyFile> source;  // null when the source is gone or unreadable
    AmplitudeHistogram histogram;
    QString error;
};

constexpr int kHistogramBins = 512;

// Whether a well's collar lies over a seismic survey (within half a bin of its traces): a
// survey's scene shows only the wells it covers, where a kriged grid shows all its store's.
bool insideSurvey(const scene::SurveyFrame& frame, const scene::WellDisplay& well) {
    if (frame.kriged) {
        return true;
    }
    const auto world = frame.worldOfMap(well.x, well.y, well.collarZ);
    const auto index = frame.indexOf(world);
    return index[1] >= -0.5 && index[1] <= static_cast<double>(frame.crosslines.count) - 0.5 &&
           index[2] >= -0.5 && index[2] <= static_cast<double>(frame.inlines.count) - 0.5;
}

// Seismic time spans far more ms than a survey spans lines: exaggerate (or shrink) time so that
// the volume is about 0.6 times as deep as it is wide, as interpreters usually look at it, unless
// the user set the exaggeration (`verticalScale` > 0).
scene::Scene::Options sceneOptions(const workarea::Manifest& m, double verticalScale) {
    scene::Scene::Options options;
    options.memoryBudget =
        static_cast<std::uint64_t>(std::max(0, QSettings().value("renderer/memoryMiB").toInt()))
        << 20;
    const double automatic = scene::SurveyFrame::automaticVerticalScale(m);
    // Kept within a thousand times either way of the automatic scale: far beyond, the volume is a
    // sheet or a needle and rays would take millions of steps.
    options.verticalScale = verticalScale > 0.0
                                ? std::clamp(verticalScale, 1e-3 * automatic, 1e3 * automatic)
                                : 0.6 * automatic;
    return options;
}

// Runs on a worker thread: mapping is cheap, but a big trace mask and a source on a slow disk
// are not.
OpenOutcome openOnWorker(const QString& folder) {
    OpenOutcome outcome;
    try {
        auto area =
            std::make_shared<volume::OpenWorkArea>(volume::openWorkArea(folder.toStdString()));
        const workarea::Source& source = area->manifest.source;
        // A kriged work area's source is a table of samples, not SEG-Y: no headers to show.
        if (area->manifest.kind != workarea::WorkAreaKind::Kriged &&
            workarea::checkSource(area->manifest).exists) {
            segy::OpenOptions options;
            options.endian = source.endian == "little" ? segy::Endian::Little : segy::Endian::Big;
            options.format = segy::sampleFormatFromCode(source.format);
            try {
                outcome.source = std::make_shared<const segy::SegyFile>(source.path, options);
            } catch (const std::exception&) {
                // The work area stands on its own; the headers panel just stays empty.
            }
        }
        // Read, or for a work area made before histograms were kept worked out (a pass over the
        // volume), here rather than on the GUI thread: the scene's clips take it from the area.
        (void)volume::amplitudeHistogram(*area);
        const workarea::Statistics& statistics = area->manifest.statistics;
        outcome.histogram =
            amplitudeHistogram(area->volume, statistics.min, statistics.max, kHistogramBins);
        outcome.area = std::move(area);
    } catch (const std::exception& e) {
        outcome.error = messageOf(e);
    }
    return outcome;
}

// The View menu's annotations of the 3-D view (made in the constructor), on a scene: applied to
// each scene as it is made, so they outlast reopening and a new vertical exaggeration.
constexpr const char* kAnnotationActions[] = {"actionShowAxes", "actionShowNorthArrow",
                                              "actionShowColorBar"};
void showAnnotations(const QWidget& window, scene::Scene& scene) {
    const auto checked = [&](const char* name) {
        const auto* action = window.findChild<QAction*>(name);
        return action != nullptr && action->isChecked();
    };
    scene.setAxesVisible(checked(kAnnotationActions[0]));
    scene.setNorthArrowVisible(checked(kAnnotationActions[1]));
    scene.setColorBarVisible(checked(kAnnotationActions[2]));
    if (auto* arrow = window.findChild<QAction*>(kAnnotationActions[1])) {
        arrow->setEnabled(scene.frame().georeferenced());  // no north in line numbers
    }
}

}  // namespace

struct MainWindow::Private {
    Ui::MainWindow ui;
    std::shared_ptr<const volume::OpenWorkArea> area;
    std::unique_ptr<scene::Scene> scene;
    QFutureWatcher<OpenOutcome> openWatcher;
    QString opening;
    AmplitudeHistogram histogram;
    SceneView3D* view3d = nullptr;
    SliceView2D* view2d = nullptr;
    SlicesPanel* slices = nullptr;
    TransferFunctionEditor* transfer = nullptr;
    QLabel* frameLabel = nullptr;
    QLabel* cursorLabel = nullptr;
    QActionGroup* renderers = nullptr;
    std::optional<scene::SliceId> slice2d;
    bool headersHidden = false;  // the headers dock, hidden while a kriged work area is open
    // The volume's first-frame work on a worker thread, with its progress in the status bar.
    QFutureWatcher<PreparationOutcome> prepareWatcher;
    std::atomic<bool> prepareCancel{false};
    bool prepareAbandoned = false;  // its outcome no longer matters (another work area)
    bool closingCutShort = false;   // a volume found cut short; closed once the frame ends
    QProgressBar* prepareBar = nullptr;
    QToolButton* prepareCancelButton = nullptr;
    // The work area's slice copy, built on a worker thread the same way.
    QFutureWatcher<SliceCopyOutcome> sliceCopyWatcher;
    // A thread of its own: Qt's global pool has one thread a core, and a copy of minutes there
    // beside the volume's preparation would hold back the opening of the next work area.
    QThreadPool sliceCopyPool;
    std::atomic<bool> sliceCopyCancel{false};
    std::atomic<bool> sliceCopyHeld{false};  // holdSliceCopyForTesting
    bool sliceCopyBusy = false;  // from its start until its outcome is taken or abandoned
    QProgressBar* sliceCopyBar = nullptr;
    QToolButton* sliceCopyCancelButton = nullptr;
    // Wells: the store's panel in a dock, the selected well's column beside the 2-D view.
    QDockWidget* wellsDock = nullptr;
    WellsPanel* wells = nullptr;
    WellColumnWidget* column = nullptr;
    SectionTools* sections = nullptr;  // the Sections and Clip menus
    // Sessions and undo (Session.h, UndoCommands.h).
    bool sessions = true;
    double verticalScale = 0.0;             // the user's vertical exaggeration; 0: automatic
    std::optional<Session> pendingSession;  // what a rebuild keeps, instead of the saved one
    QAction* verticalScaleAction = nullptr;
    std::unique_ptr<UndoController> undo;  // last: it goes first, while the panels are whole
};

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent), d_(std::make_unique<Private>()) {
    Ui::MainWindow& ui = d_->ui;
    ui.setupUi(this);
    for (QDockWidget* dock : {ui.workAreaDock, ui.headersDock, ui.transferDock, ui.slicesDock}) {
        ui.menuView->addAction(dock->toggleViewAction());
    }
    tabifyDockWidget(ui.workAreaDock, ui.headersDock);
    tabifyDockWidget(ui.slicesDock, ui.transferDock);
    setupViews();
    setupWells();
    setupSession();
    ui.workAreaDock->raise();
    ui.slicesDock->raise();

    connect(ui.actionNewWorkArea, &QAction::triggered, this, [this] { createWorkArea(); });
    connect(ui.actionOpenWorkArea, &QAction::triggered, this, [this] {
        const QString folder = QFileDialog::getExistingDirectory(this, tr("Open work area"),
                                                                 d_->ui.workAreaPanel->folder());
        if (!folder.isEmpty()) {
            openWorkArea(folder);
        }
    });
    connect(ui.workAreaPanel, &WorkAreaPanel::openRequested, this, &MainWindow::openWorkArea);
    connect(ui.workAreaPanel, &WorkAreaPanel::createRequested, this, [this] { createWorkArea(); });
    connect(ui.workAreaPanel, &WorkAreaPanel::recentChanged, this, [this] { updateRecentMenu(); });
    connect(ui.workAreaPanel, &WorkAreaPanel::aboutToDelete, this, [this](const QString& path) {
        if (d_->area != nullptr &&
            QFileInfo(QString::fromStdString(d_->area->path)) == QFileInfo(path)) {
            // Nothing written into a folder being removed: no slice copy, no quantised copy or
            // level of the volume's preparation.
            abandonSliceCopy();
            abandonVolumePreparation();
        }
    });
    connect(ui.workAreaPanel, &WorkAreaPanel::deleted, this, [this](const QString& path) {
        if (d_->area != nullptr &&
            QFileInfo(QString::fromStdString(d_->area->path)) == QFileInfo(path)) {
            showWorkArea(nullptr);  // its files are gone: let go of the map
        }
    });
    connect(&d_->openWatcher, &QFutureWatcher<OpenOutcome>::finished, this, [this] {
        const OpenOutcome outcome = d_->openWatcher.result();
        const QString folder = d_->opening;
        d_->opening.clear();
        if (outcome.area == nullptr) {
            statusBar()->showMessage(tr("Could not open %1").arg(folder), 5000);
            showError(this, tr("Open work area"), outcome.error);
            emit openFailed(outcome.error);
            return;
        }
        d_->ui.headersPanel->setFile(outcome.source);
        d_->histogram = outcome.histogram;
        showWorkArea(outcome.area);
        const QString path = QString::fromStdString(outcome.area->path);
        if (!d_->ui.workAreaPanel->listed().contains(path)) {
            d_->ui.workAreaPanel->setFolder(QFileInfo(path).absolutePath());  // its neighbours
        }
        d_->ui.workAreaPanel->addRecent(path);
        d_->ui.workAreaPanel->select(path);  // what it holds shows under the list
        emit workAreaOpened(path);
    });
    restoreSettings();
}

MainWindow::~MainWindow() {
    d_->openWatcher.waitForFinished();
    abandonVolumePreparation();
    abandonSliceCopy();
    d_->view2d->removeEventFilter(this);
    // The views hold the scene's renderer: let go of it before the scene goes.
    d_->view3d->setScene(nullptr);
    d_->slices->setScene(nullptr);
}

void MainWindow::setupViews() {
    Ui::MainWindow& ui = d_->ui;
    d_->view3d = ui.view3d;
    d_->view2d = ui.view2d;
    d_->slices = ui.slicesPanel;
    d_->transfer = ui.transferEditor;
    d_->frameLabel = new QLabel(this);
    d_->frameLabel->setObjectName("frameTime");
    d_->cursorLabel = new QLabel(this);
    d_->cursorLabel->setObjectName("underCursor");
    statusBar()->addPermanentWidget(d_->cursorLabel);
    statusBar()->addPermanentWidget(d_->frameLabel);
    d_->prepareBar = new QProgressBar(this);
    d_->prepareBar->setObjectName("volumePreparationProgress");
    d_->prepareBar->setRange(0, 100);
    d_->prepareBar->setFormat(tr("Preparing the volume %p%"));
    d_->prepareBar->setMaximumWidth(220);
    d_->prepareCancelButton = new QToolButton(this);
    d_->prepareCancelButton->setObjectName("cancelVolumePreparation");
    d_->prepareCancelButton->setText(tr("Cancel"));
    d_->prepareCancelButton->setToolTip(tr("Stop preparing the volume rendering; it stays off"));
    statusBar()->addPermanentWidget(d_->prepareBar);
    statusBar()->addPermanentWidget(d_->prepareCancelButton);
    d_->prepareBar->hide();
    d_->prepareCancelButton->hide();
    connect(d_->prepareCancelButton, &QToolButton::clicked, this,
            &MainWindow::cancelVolumePreparation);
    connect(&d_->prepareWatcher, &QFutureWatcher<PreparationOutcome>::finished, this,
            &MainWindow::onVolumePrepared);
    d_->sliceCopyBar = new QProgressBar(this);
    d_->sliceCopyBar->setObjectName("sliceCopyProgress");
    d_->sliceCopyBar->setRange(0, 100);
    d_->sliceCopyBar->setFormat(tr("Copying the slices %p%"));
    d_->sliceCopyBar->setMaximumWidth(220);
    d_->sliceCopyCancelButton = new QToolButton(this);
    d_->sliceCopyCancelButton->setObjectName("cancelSliceCopy");
    d_->sliceCopyCancelButton->setText(tr("Cancel"));
    d_->sliceCopyCancelButton->setToolTip(
        tr("Stop copying the slices; time slices and crosslines stay read from the volume"));
    statusBar()->addPermanentWidget(d_->sliceCopyBar);
    statusBar()->addPermanentWidget(d_->sliceCopyCancelButton);
    d_->sliceCopyBar->hide();
    d_->sliceCopyCancelButton->hide();
    connect(d_->sliceCopyCancelButton, &QToolButton::clicked, this, &MainWindow::cancelSliceCopy);
    connect(&d_->sliceCopyWatcher, &QFutureWatcher<SliceCopyOutcome>::finished, this,
            &MainWindow::onSliceCopyBuilt);

    d_->renderers = new QActionGroup(this);
    const std::pair<QAction*, scene::RendererKind> renderers[] = {
        {ui.actionRendererImproved, scene::RendererKind::Improved},
        {ui.actionRendererFixedPoint, scene::RendererKind::VtkFixed},
        {ui.actionRendererGpu, scene::RendererKind::VtkGpu}};
    for (const auto& [action, kind] : renderers) {
        d_->renderers->addAction(action);
        action->setData(static_cast<int>(kind));  // a restored session checks its renderer's
        connect(action, &QAction::triggered, this, [this, kind = kind] { setRenderer(kind); });
    }

    connect(ui.actionRendererMemory, &QAction::triggered, this, [this] {
        const auto defaultMiB = static_cast<int>(render::RayCaster::defaultMemoryBudget() >> 20);
        bool ok = false;
        const int chosen = QInputDialog::getInt(
            this, tr("Memory for the volume rendering"),
            tr("MiB seisview's ray caster may take for its copies of the volume (%1 MiB, a "
               "quarter of this machine's memory, by default); a survey whose copy does not "
               "fit is drawn from its levels of detail:")
                .arg(defaultMiB),
            rendererMemory() > 0 ? rendererMemory() : defaultMiB, 1, 4 * defaultMiB, 64, &ok);
        if (ok) {
            setRendererMemory(chosen == defaultMiB ? 0 : chosen);
        }
    });

    const auto render3d = [this] { d_->view3d->renderNow(); };
    connect(ui.actionResetCamera, &QAction::triggered, this, [this, render3d] {
        if (d_->scene != nullptr) {
            d_->scene->resetCamera();
            render3d();
        }
    });
    const std::pair<QAction*, scene::SliceAxis> views[] = {
        {ui.actionViewAlongInline, scene::SliceAxis::InLine},
        {ui.actionViewAlongCrossline, scene::SliceAxis::CrossLine},
        {ui.actionViewAlongTime, scene::SliceAxis::TimeSlice}};
    for (const auto& [action, axis] : views) {
        connect(action, &QAction::triggered, this, [this, render3d, axis = axis] {
            if (d_->scene != nullptr) {
                d_->scene->viewAlong(axis);
                render3d();
            }
        });
    }
    // Axes off by default (they crowd a small view), the north arrow and the colour bar on.
    const std::pair<QString, bool> annotations[] = {
        {tr("Annotated &axes"), false}, {tr("&North arrow"), true}, {tr("&Colour bar"), true}};
    for (std::size_t i = 0; i < std::size(annotations); ++i) {
        auto* action = new QAction(annotations[i].first, this);
        action->setObjectName(kAnnotationActions[i]);
        action->setCheckable(true);
        action->setChecked(annotations[i].second);
        ui.menuView->insertAction(ui.actionShowVolume, action);
        connect(action, &QAction::toggled, this, [this, render3d] {
            if (d_->scene != nullptr) {
                showAnnotations(*this, *d_->scene);
                render3d();
            }
        });
    }
    connect(ui.actionShowVolume, &QAction::toggled, d_->slices->volumeCheck(),
            &QCheckBox::setChecked);
    connect(d_->slices->volumeCheck(), &QCheckBox::toggled, ui.actionShowVolume,
            &QAction::setChecked);
    connect(ui.actionExport3d, &QAction::triggered, this, [this] { askExport(true); });
    connect(ui.actionExport2d, &QAction::triggered, this, [this] { askExport(false); });
    connect(ui.actionLoadTransfer, &QAction::triggered, d_->transfer,
            &TransferFunctionEditor::loadWithDialog);
    connect(ui.actionSaveTransfer, &QAction::triggered, d_->transfer,
            &TransferFunctionEditor::saveWithDialog);

    connect(d_->slices, &SlicesPanel::sceneChanged, this, render3d);
    connect(d_->slices, &SlicesPanel::arrayChosen, this, &MainWindow::showArray);
    connect(d_->slices, &SlicesPanel::volumeSwitched, this, &MainWindow::showVolume);
    const auto follow2d = [this](scene::SliceId id) {
        if (d_->slice2d == id) {
            showSliceIn2d(id);
        }
    };
    connect(d_->slices, &SlicesPanel::sliceMoved, this, follow2d);
    connect(d_->slices, &SlicesPanel::sliceChanged, this, follow2d);
    connect(d_->slices, &SlicesPanel::sliceRemoved, this, [this](scene::SliceId id) {
        if (d_->view3d->editedPlane() == id) {
            d_->view3d->editPlane(std::nullopt);
        }
        if (d_->slice2d == id) {
            d_->slice2d.reset();
            const auto shown =
                d_->scene != nullptr ? d_->scene->slices() : std::vector<scene::SliceId>{};
            if (!shown.empty()) {
                showSliceIn2d(shown.front());
            }
        }
    });
    connect(d_->slices, &SlicesPanel::showIn2d, this, [this](scene::SliceId id) {
        showSliceIn2d(id);
        d_->ui.viewTabs->setCurrentWidget(d_->ui.view2dPage);
    });
    connect(d_->view3d, &SceneView3D::sliceDragged, this, [this, follow2d](scene::SliceId id) {
        d_->slices->syncPositions();
        follow2d(id);
    });
    connect(d_->view3d, &SceneView3D::frameRendered, this, [this](double seconds, bool coarse) {
        d_->frameLabel->setText(tr("%1 frame %2 ms")
                                    .arg(coarse ? tr("interactive") : tr("still"))
                                    .arg(seconds * 1000.0, 0, 'f', 1));
        closeIfCutShort();
    });
    d_->sections = new SectionTools(this, d_->view3d, d_->view2d);
    connect(d_->sections, &SectionTools::sceneChanged, this, render3d);
    connect(d_->sections, &SectionTools::sliceAdded, this, [this](scene::SliceId id) {
        d_->slices->showAddedSlice(id);
        showSliceIn2d(id);
    });
    d_->sections->setBoundingSlices([this] { return d_->slices->boundingSlices(); });
    d_->sections->setSliceIn2d([this] { return d_->slice2d; });
    // The clip box and the box between the bounding slices are one box in the scene: one at a
    // time.
    connect(d_->sections->clipBoxAction(), &QAction::toggled, this, [this](bool on) {
        if (on) {
            d_->slices->boxCheck()->setChecked(false);
        }
    });
    connect(d_->slices->boxCheck(), &QCheckBox::toggled, this, [this](bool on) {
        QAction* clipBox = d_->sections->clipBoxAction();
        if (on && clipBox->isChecked()) {
            const QSignalBlocker block(clipBox);
            clipBox->setChecked(false);
            d_->view3d->setClipBoxHandle(false);  // the box stays the slices'
        }
    });
    connect(d_->sections, &SectionTools::exportCancelled, this,
            [this](const QString& message) { statusBar()->showMessage(message, 10000); });
    connect(d_->sections, &SectionTools::exportFinished, this,
            [this](bool written, const QString& message) {
                if (written) {
                    statusBar()->showMessage(message, 10000);
                } else {
                    showError(this, tr("Export data"), message);
                }
            });
    connect(d_->sections, &SectionTools::timeSliceWanted, this, [this] {
        if (d_->scene == nullptr) {
            return;
        }
        const auto times = d_->scene->slices(scene::SliceAxis::TimeSlice);
        const scene::SliceId id =
            times.empty() ? d_->slices->addSlice(scene::SliceAxis::TimeSlice) : times.front();
        showSliceIn2d(id);
        d_->ui.viewTabs->setCurrentWidget(d_->ui.view2dPage);
    });
    connect(d_->view3d, &SceneView3D::hovered, d_->cursorLabel, &QLabel::setText);
    connect(d_->view2d, &SliceView2D::hovered, d_->cursorLabel, &QLabel::setText);
    connect(d_->transfer, &TransferFunctionEditor::presetChanged, this,
            [this](const scene::TransferPreset& preset, bool dragging) {
                if (d_->scene == nullptr) {
                    return;
                }
                d_->scene->setTransferPreset(preset);
                d_->slices->setVolumeColorMap(d_->scene->volumeColorMap(preset));
                if (dragging) {
                    d_->view3d->renderInteractive();
                } else {
                    d_->view3d->renderNow();
                }
            });
}

void MainWindow::setupWells() {
    Ui::MainWindow& ui = d_->ui;
    d_->wellsDock = new QDockWidget(tr("Wells"), this);
    d_->wellsDock->setObjectName("wellsDock");
    d_->wells = new WellsPanel(d_->wellsDock);
    d_->wellsDock->setWidget(d_->wells);
    addDockWidget(Qt::LeftDockWidgetArea, d_->wellsDock);
    tabifyDockWidget(ui.headersDock, d_->wellsDock);
    ui.menuView->addAction(d_->wellsDock->toggleViewAction());

    // The column stands right of the 2-D view, sharing its height so that z can line up.
    d_->column = new WellColumnWidget(ui.view2dPage);
    ui.view2d->setMinimumWidth(240);  // the column gives way first in a narrow window
    ui.view2dLayout->removeWidget(ui.view2d);
    auto* row = new QHBoxLayout;
    row->setContentsMargins(0, 0, 0, 0);
    row->setSpacing(0);
    row->addWidget(ui.view2d, 1);
    row->addWidget(d_->column);
    ui.view2dLayout->addLayout(row);
    d_->column->hide();  // until a well is selected
    ui.view2d->installEventFilter(this);

    auto* menu = new QMenu(tr("&Wells"), this);
    menu->setObjectName("menuWells");
    menuBar()->insertMenu(ui.menuRenderer->menuAction(), menu);
    QAction* open = menu->addAction(tr("&Open well store…"));
    open->setObjectName("actionOpenWellStore");
    open->setToolTip(
        tr("An SQLite well store; type a postgresql:// connection string in the "
           "wells panel"));
    connect(open, &QAction::triggered, this, [this] {
        d_->wellsDock->show();
        d_->wellsDock->raise();
        const QString current = d_->wells->locationEdit()->text();
        const QString path = QFileDialog::getOpenFileName(
            this, tr("Open well store"),
            wells::isPostgresLocation(current.toStdString()) ? QString()
                                                             : QFileInfo(current).absolutePath(),
            tr("Well stores (*.sqlite *.sqlite3 *.db);;All files (*)"));
        if (!path.isEmpty()) {
            openWellStore(path);
        }
    });
    QAction* panel = menu->addAction(tr("Wells &panel"));
    panel->setObjectName("actionShowWellsPanel");
    connect(panel, &QAction::triggered, this, [this] {
        d_->wellsDock->show();
        d_->wellsDock->raise();
    });
    menu->addSeparator();
    QAction* krigeAction = menu->addAction(tr("&Krige…"));
    krigeAction->setObjectName("actionKrige");
    connect(krigeAction, &QAction::triggered, this, [this] { krige(); });

    connect(d_->wells, &WellsPanel::storeOpened, this, [this] {
        statusBar()->showMessage(tr("Well store %1: %2 wells")
                                     .arg(QString::fromStdString(d_->wells->store()->location()))
                                     .arg(d_->wells->wellNames().size()),
                                 5000);
        showWellInSection({});  // the last store's well is gone
    });
    connect(d_->wells, &WellsPanel::shownChanged, this, &MainWindow::updateWells);
    connect(d_->wells, &WellsPanel::wellSelected, this, &MainWindow::showWellInSection);
    connect(d_->wells, &WellsPanel::krigeRequested, this, [this] { krige(); });
}

bool MainWindow::openWellStore(const QString& location) {
    d_->wellsDock->show();
    d_->wellsDock->raise();
    return d_->wells->openStore(location);
}

KrigeDialog* MainWindow::krige() {
    const std::shared_ptr<wells::WellStore> store = d_->wells->store();
    if (store == nullptr) {
        showError(this, tr("Krige"), tr("Open a well store first (Wells, Open well store…)."));
        return nullptr;
    }
    const QStringList names = d_->wells->wellsToKrige();
    if (names.isEmpty()) {
        showError(this, tr("Krige"),
                  tr("No well is checked Krige: check the wells to krige in the wells panel."));
        return nullptr;
    }
    auto* dialog = new KrigeDialog(store, names, this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setWorkAreaFolder(d_->ui.workAreaPanel->folder());
    connect(dialog, &KrigeDialog::workAreaCreated, this, [this](const QString& path) {
        d_->ui.workAreaPanel->refresh();
        openWorkArea(path);  // the wells checked Show are drawn in it once it is open
    });
    dialog->show();
    return dialog;
}

std::map<std::string, scene::Rgb8> MainWindow::sceneWellColours() const {
    const auto store = d_->wells->store();
    if (store == nullptr) {
        return {};
    }
    // The work area's formations in the colours its sections show, the store's others in theirs.
    const bool kriged =
        d_->area != nullptr && d_->area->manifest.kind == workarea::WorkAreaKind::Kriged;
    return scene::wellColours(kriged ? d_->area->manifest : workarea::Manifest{},
                              store->formations());
}

std::map<std::string, QColor> MainWindow::wellColours() const {
    std::map<std::string, QColor> colours = d_->wells->formationColours();
    for (const auto& [name, c] : sceneWellColours()) {
        colours[name] = QColor(c[0], c[1], c[2]);
    }
    return colours;
}

void MainWindow::updateWells() {
    // A survey without coordinates has no map to place them on.
    const bool unplaceable = d_->scene != nullptr && !d_->scene->frame().georeferenced();
    d_->wells->setShowEnabled(!unplaceable,
                              unplaceable ? tr("Wells need a work area on the map: this survey's "
                                               "traces carry no coordinates")
                                          : QString());
    if (d_->scene == nullptr || unplaceable) {
        return;
    }
    std::vector<scene::WellDisplay> displays;
    QStringList unplaced;
    QStringList outside;
    const std::map<std::string, scene::Rgb8> colours = sceneWellColours();
    for (const QString& name : d_->wells->shownWells()) {
        const wells::WellRecord* record = d_->wells->record(name);
        if (record == nullptr) {
            continue;
        }
        if (auto display = scene::wellDisplayOf(*record, colours)) {
            if (insideSurvey(d_->scene->frame(), *display)) {
                displays.push_back(std::move(*display));
            } else {
                outside << name;
            }
        } else {
            unplaced << name;
        }
    }
    if (!outside.isEmpty()) {
        statusBar()->showMessage(tr("Not drawn, outside the survey: %1").arg(outside.join(", ")),
                                 8000);
    }
    if (displays.empty() && d_->scene->wells().empty()) {
        return;  // nothing drawn before, nothing now: no frame to render
    }
    try {
        d_->scene->setWells(std::move(displays));
        d_->scene->setWellsVisible(true);
    } catch (const std::exception& e) {
        showError(this, tr("Wells"), messageOf(e));
        return;
    }
    const scene::SurveyFrame& frame = d_->scene->frame();
    if (!unplaced.isEmpty()) {
        statusBar()->showMessage(tr("Not drawn, no collar elevation: %1").arg(unplaced.join(", ")),
                                 8000);
    } else if (!frame.kriged && frame.samples.unit != "m" && frame.samples.unit != "ft" &&
               !d_->scene->wells().empty()) {
        statusBar()->showMessage(tr("Wells are placed in time at %1 m/s (two-way)")
                                     .arg(scene::SurveyFrame::kTimeDepthVelocity),
                                 8000);
    }
    d_->view3d->renderNow();
}

void MainWindow::showWellInSection(const QString& name) {
    const wells::WellRecord* record = d_->wells->record(name);
    if (record == nullptr) {
        d_->column->clear();
        d_->column->hide();
        return;
    }
    d_->column->setWell(*record, wellColours());
    d_->column->show();
    if (d_->scene == nullptr || !d_->scene->frame().kriged) {
        alignWellColumn();
        return;
    }
    scene::Scene& scene = *d_->scene;
    // The section shown, when it is one of x or y; else the x section (z slices are maps).
    std::optional<scene::SliceId> id;
    if (d_->slice2d && scene.hasSlice(*d_->slice2d) &&
        scene.sliceKind(*d_->slice2d) == scene::SliceKind::Axis &&
        scene.sliceAxis(*d_->slice2d) != scene::SliceAxis::TimeSlice) {
        id = d_->slice2d;
    } else if (const auto primary = scene.primarySlice(scene::SliceAxis::InLine)) {
        id = primary;
    } else if (const auto xs = scene.slices(scene::SliceAxis::InLine); !xs.empty()) {
        id = xs.front();
    } else {
        id = d_->slices->addSlice(scene::SliceAxis::InLine);
    }
    const scene::SliceAxis axis = scene.sliceAxis(*id);
    const double at = axis == scene::SliceAxis::InLine ? record->header.x : record->header.y;
    scene.setSlicePosition(*id, at);
    d_->slices->syncPositions();
    showSliceIn2d(*id);
    d_->view3d->renderNow();
    const scene::SurveyFrame& frame = scene.frame();
    const double index = frame.indexOf(axis, at);
    const bool outside = index < -0.5 || index > static_cast<double>(frame.count(axis)) - 0.5;
    statusBar()->showMessage(outside
                                 ? tr("%1 lies outside the grid: the nearest %2 section is shown")
                                       .arg(name, frame.axisName(axis))
                                 : tr("%1: the %2 section through it, %2 = %3")
                                       .arg(name, frame.axisName(axis))
                                       .arg(scene.slicePosition(*id)),
                             6000);
    alignWellColumn();
}

void MainWindow::alignWellColumn() {
    WellColumnWidget* column = d_->column;
    const SliceView2D* view = d_->view2d;
    // Rows down the vertical axis alone (x and y sections, random lines; not maps or tilted
    // planes): the column's z can line up with them.
    const volume::Section& section = view->section();
    const auto up = static_cast<std::size_t>(view->frame().verticalDataAxis());
    bool vertical = !section.empty() && section.down[up] != 0.0;
    for (std::size_t a = 0; a < 3; ++a) {
        vertical = vertical && (a == up || section.down[a] == 0.0);
    }
    if (column->isHidden() || d_->area == nullptr ||
        d_->area->manifest.kind != workarea::WorkAreaKind::Kriged || !vertical ||
        view->sliceImage().isNull() || !column->elevation()) {
        column->setMapping(std::nullopt);  // the column spans the well
        return;
    }
    // The 2-D view puts z at image row coordinate c (rows from the top) and c at a widget y;
    // the same z goes to the same height on the screen in the column.
    const workarea::GridAxis& z = d_->area->manifest.grid[2];
    const double rows = view->sliceImage().height();
    const auto zAt = [&](double c) { return z.first + z.step * (rows - 0.5 - c); };
    const QRectF visible = view->visibleRect();
    const double offset =
        view->mapTo(this, QPoint(0, 0)).y() - column->mapTo(this, QPoint(0, 0)).y();
    WellColumnWidget::Mapping mapping;
    mapping.zTop = zAt(visible.top());
    mapping.yTop = view->widgetPosition({0.0, visible.top()}).y() + offset;
    mapping.zBottom = zAt(visible.bottom());
    mapping.yBottom = view->widgetPosition({0.0, visible.bottom()}).y() + offset;
    column->setMapping(mapping);
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
    if (watched == d_->view2d &&
        (event->type() == QEvent::Paint || event->type() == QEvent::Resize)) {
        alignWellColumn();
    }
    return QMainWindow::eventFilter(watched, event);
}

WellsPanel* MainWindow::wellsPanel() const {
    return d_->wells;
}

WellColumnWidget* MainWindow::wellColumn() const {
    return d_->column;
}

scene::Scene* MainWindow::scene() const {
    return d_->scene.get();
}

SceneView3D* MainWindow::view3d() const {
    return d_->view3d;
}

SliceView2D* MainWindow::view2d() const {
    return d_->view2d;
}

SlicesPanel* MainWindow::slicesPanel() const {
    return d_->slices;
}

SectionTools* MainWindow::sectionTools() const {
    return d_->sections;
}

TransferFunctionEditor* MainWindow::transferEditor() const {
    return d_->transfer;
}

std::optional<scene::SliceId> MainWindow::sliceIn2d() const {
    return d_->slice2d;
}

void MainWindow::showSliceIn2d(scene::SliceId id) {
    if (d_->scene == nullptr || !d_->scene->hasSlice(id)) {
        return;
    }
    d_->slice2d = id;
    d_->view2d->setColorMap(d_->scene->sliceColorMap(id));
    if (d_->scene->sliceKind(id) == scene::SliceKind::Axis) {
        d_->view2d->setSlice(d_->scene->sliceAxis(id), d_->scene->sliceIndex(id));
    } else {
        d_->view2d->setSection(d_->scene->sliceSection(id));
    }
}

void MainWindow::setRenderer(scene::RendererKind kind) {
    if (d_->scene == nullptr) {
        return;
    }
    abandonVolumePreparation();  // it was the improved renderer's
    try {
        d_->scene->setRendererKind(kind);
    } catch (const std::exception& e) {
        showError(this, tr("Renderer"), messageOf(e));
    }
    if (d_->ui.actionShowVolume->isChecked()) {
        showVolume(true);  // prepared first where the improved renderer's first frame is big
    } else {
        d_->view3d->renderNow();
    }
}

void MainWindow::setRendererMemory(int mebibytes) {
    QSettings().setValue("renderer/memoryMiB", std::max(0, mebibytes));
    if (d_->scene == nullptr) {
        return;
    }
    abandonVolumePreparation();  // made for the budget before
    d_->scene->setMemoryBudget(static_cast<std::uint64_t>(std::max(0, mebibytes)) << 20);
    if (d_->ui.actionShowVolume->isChecked()) {
        showVolume(true);  // the level the budget asks for, prepared first where it is big
    } else {
        d_->view3d->renderNow();
    }
}

int MainWindow::rendererMemory() const {
    return std::max(0, QSettings().value("renderer/memoryMiB").toInt());
}

void MainWindow::showArray(const QString& name) {
    if (d_->scene == nullptr) {
        return;
    }
    abandonVolumePreparation();  // it was the other array's
    try {
        d_->scene->showArray(name.toStdString());
    } catch (const std::exception& e) {
        showError(this, tr("Show array"), messageOf(e));
        return;
    }
    scene::Scene& scene = *d_->scene;
    {
        const QSignalBlocker block(d_->slices->arrayCombo());
        d_->slices->arrayCombo()->setCurrentText(name);
    }
    // The editor's histogram and range are the array's; kriged arrays are small enough to take
    // the histogram here (at most 4 M samples are read).
    const scene::Scene::ValueStats stats = scene.valueStats();
    d_->histogram = amplitudeHistogram(scene.shownVolume(), stats.min, stats.max, kHistogramBins);
    d_->transfer->setFixedRange(scene.amplitudeRange());
    d_->transfer->setAmplitudes(scene.amplitudeHistogram(), d_->histogram.low, d_->histogram.high,
                                d_->histogram.counts);
    d_->slices->setVolumeColorMap(scene.volumeColorMap(d_->transfer->preset()));
    d_->view2d->setShownVolume(scene.shownVolume(), scene.categorical());
    if (d_->slice2d) {
        showSliceIn2d(*d_->slice2d);
    }
    if (d_->ui.actionShowVolume->isChecked()) {
        showVolume(true);  // the new array's first frame may be prepared elsewhere
    } else {
        d_->view3d->renderNow();
    }
    statusBar()->showMessage(tr("Showing %1").arg(name), 5000);
}

void MainWindow::showVolume(bool on) {
    if (d_->scene == nullptr) {
        return;
    }
    if (!on) {
        abandonVolumePreparation();
        d_->scene->setVolumeVisible(false);
        d_->view3d->renderNow();
        return;
    }
    if (preparingVolume()) {
        return;  // on its way
    }
    std::function<void(const render::QuantizeProgress&)> job;
    try {
        job = d_->scene->volumePreparation();
    } catch (const std::exception& e) {
        showError(this, tr("Volume rendering"), messageOf(e));
    }
    if (!job || d_->scene->workArea().volume.dims().count() < kPrepareInBackgroundSamples) {
        // Nothing to prepare, or little: the first frame does it at once.
        d_->scene->setVolumeVisible(true);
        d_->view3d->renderNow();
        emit volumeShown();
        return;
    }
    d_->scene->setVolumeVisible(false);  // until its first frame is ready
    d_->prepareCancel = false;
    d_->prepareAbandoned = false;
    d_->prepareBar->setValue(0);
    d_->prepareBar->show();
    d_->prepareCancelButton->show();
    QProgressBar* bar = d_->prepareBar;
    std::atomic<bool>* cancel = &d_->prepareCancel;  // outlives the job: abandoning waits for it
    d_->prepareWatcher.setFuture(QtConcurrent::run([job = std::move(job), bar, cancel] {
        PreparationOutcome outcome;
        try {
            job([bar, cancel](double fraction) {
                QMetaObject::invokeMethod(
                    bar, [bar, fraction] { bar->setValue(static_cast<int>(fraction * 100.0)); },
                    Qt::QueuedConnection);
                return !cancel->load();
            });
        } catch (const render::QuantizationCancelled&) {
            outcome.cancelled = true;
        } catch (const std::exception& e) {
            outcome.error = messageOf(e);
        }
        return outcome;
    }));
}

bool MainWindow::preparingVolume() const {
    return d_->prepareWatcher.isRunning();
}

void MainWindow::cancelVolumePreparation() {
    d_->prepareCancel = true;  // onVolumePrepared turns the volume off
}

void MainWindow::abandonVolumePreparation() {
    if (!d_->prepareWatcher.isRunning()) {
        return;
    }
    d_->prepareAbandoned = true;
    d_->prepareCancel = true;
    d_->prepareWatcher.waitForFinished();  // stops within a chunk of 2^20 samples
    d_->prepareBar->hide();
    d_->prepareCancelButton->hide();
}

void MainWindow::onVolumePrepared() {
    if (d_->prepareAbandoned) {
        return;
    }
    d_->prepareBar->hide();
    d_->prepareCancelButton->hide();
    const PreparationOutcome outcome = d_->prepareWatcher.result();
    if (d_->scene == nullptr) {
        return;
    }
    if (outcome.cancelled || !outcome.error.isEmpty()) {
        if (!outcome.error.isEmpty()) {
            showError(this, tr("Volume rendering"), outcome.error);
        } else {
            statusBar()->showMessage(tr("Volume rendering cancelled"), 5000);
        }
        d_->ui.actionShowVolume->setChecked(false);  // the check follows; the window as it was
        emit volumePreparationCancelled();
        return;
    }
    d_->scene->setVolumeVisible(true);
    d_->view3d->renderNow();
    emit volumeShown();
}

void MainWindow::startSliceCopy() {
    // A kriged grid is small, and its arrays other than the estimate would have no copy.
    if (d_->area == nullptr || d_->scene == nullptr || d_->sliceCopyBusy ||
        d_->area->manifest.kind == workarea::WorkAreaKind::Kriged ||
        !d_->area->volume.derivedCache() || d_->area->volume.hasSliceCopy()) {
        return;
    }
    d_->sliceCopyCancel = false;
    d_->sliceCopyBusy = true;
    d_->sliceCopyBar->setValue(0);
    d_->sliceCopyBar->show();
    d_->sliceCopyCancelButton->show();
    QProgressBar* bar = d_->sliceCopyBar;
    std::atomic<bool>* cancel = &d_->sliceCopyCancel;  // outlives the job: abandoning waits
    std::atomic<bool>* held = &d_->sliceCopyHeld;
    d_->sliceCopyWatcher.setFuture(QtConcurrent::run(&d_->sliceCopyPool, [volume = d_->area->volume,
                                                                          bar, cancel, held] {
        SliceCopyOutcome outcome;
        // Abandoned before it started (waitForFinished may run it here, on the GUI thread).
        if (cancel->load()) {
            outcome.cancelled = true;
            return outcome;
        }
        int shown = 0;
        const volume::SliceCopyProgress progress = [bar, cancel, held, &shown](double fraction) {
            while (held->load() && !cancel->load()) {
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
            }
            const int percent = static_cast<int>(fraction * 100.0);
            if (percent != shown) {  // a hundred updates at most, not one per read
                shown = percent;
                QMetaObject::invokeMethod(
                    bar, [bar, percent] { bar->setValue(percent); }, Qt::QueuedConnection);
            }
            return !cancel->load();
        };
        try {
            (void)volume::prepareSliceCopy(volume, progress);
            outcome.volume = volume::withCurrentSliceCopy(volume);  // its header read here
        } catch (const volume::SliceCopyCancelled&) {
            outcome.cancelled = true;
        } catch (const std::exception& e) {
            outcome.error = messageOf(e);
        }
        return outcome;
    }));
}

bool MainWindow::buildingSliceCopy() const {
    return d_->sliceCopyBusy;
}

void MainWindow::cancelSliceCopy() {
    d_->sliceCopyCancel = true;  // onSliceCopyBuilt says so
}

void MainWindow::holdSliceCopyForTesting(bool held) {
    d_->sliceCopyHeld = held;
}

void MainWindow::abandonSliceCopy() {
    if (!d_->sliceCopyBusy) {
        return;
    }
    d_->sliceCopyBusy = false;  // its finish, when it comes, is no outcome
    d_->sliceCopyCancel = true;
    d_->sliceCopyWatcher.waitForFinished();  // within a read of 16 inlines' part of a block
    d_->sliceCopyBar->hide();
    d_->sliceCopyCancelButton->hide();
}

void MainWindow::onSliceCopyBuilt() {
    // Not the finish of one abandoned since (while another may be running).
    if (!d_->sliceCopyBusy || !d_->sliceCopyWatcher.future().isFinished()) {
        return;
    }
    d_->sliceCopyBusy = false;
    d_->sliceCopyBar->hide();
    d_->sliceCopyCancelButton->hide();
    const SliceCopyOutcome outcome = d_->sliceCopyWatcher.result();
    if (outcome.cancelled) {
        statusBar()->showMessage(tr("Slice copy cancelled: slices are read from the volume"), 5000);
        return;
    }
    if (!outcome.error.isEmpty()) {
        // The copy only saves reading: the slices go on from the volume.
        statusBar()->showMessage(tr("The slice copy was not written: %1").arg(outcome.error),
                                 10000);
        closeIfCutShort();  // where the volume was found cut short meanwhile
        return;
    }
    if (d_->area == nullptr || !outcome.volume.hasSliceCopy() ||
        outcome.volume.data() != d_->area->volume.data()) {
        return;
    }
    // The open work area, the scene (its sections, Export) and the 2-D view read from the copy
    // from now on.
    auto area = std::make_shared<volume::OpenWorkArea>(*d_->area);
    area->volume = d_->area->volume.withSliceCopy(outcome.volume.sliceCopy());
    d_->area = std::move(area);
    if (d_->scene != nullptr) {
        d_->scene->useSliceCopy(d_->area->volume.sliceCopy());
        d_->view2d->setShownVolume(d_->area->volume, d_->scene->categorical());
    }
}

void MainWindow::export3d(const QString& path, const QSize& size) {
    const QImage image = d_->view3d->renderImage(size);
    if (image.isNull() || !image.save(path, "PNG")) {
        throw std::runtime_error(path.toStdString() + ": could not write the PNG");
    }
}

void MainWindow::export2d(const QString& path, const QSize& size) {
    if (!d_->view2d->render(size).save(path, "PNG")) {
        throw std::runtime_error(path.toStdString() + ": could not write the PNG");
    }
}

void MainWindow::askExport(bool threeD) {
    const QWidget* view = threeD ? static_cast<QWidget*>(d_->view3d) : d_->view2d;
    bool ok = false;
    const QString sizeText = QInputDialog::getText(
        this, tr("Export as PNG"), tr("Size in pixels (WIDTHxHEIGHT)"), QLineEdit::Normal,
        QString("%1x%2").arg(view->width() * 2).arg(view->height() * 2), &ok);
    if (!ok) {
        return;
    }
    const QStringList parts = sizeText.toLower().split('x');
    const int width = parts.size() == 2 ? parts[0].trimmed().toInt() : 0;
    const int height = parts.size() == 2 ? parts[1].trimmed().toInt() : 0;
    if (width < 16 || height < 16 || width > 16384 || height > 16384) {
        showError(
            this, tr("Export as PNG"),
            tr("'%1' is not a size: give WIDTHxHEIGHT, 16 to 16384 pixels each.").arg(sizeText));
        return;
    }
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export as PNG"), threeD ? "view3d.png" : "slice.png", tr("PNG (*.png)"));
    if (path.isEmpty()) {
        return;
    }
    try {
        threeD ? export3d(path, {width, height}) : export2d(path, {width, height});
        statusBar()->showMessage(tr("Wrote %1").arg(path), 5000);
    } catch (const std::exception& e) {
        showError(this, tr("Export as PNG"), messageOf(e));
    }
}

void MainWindow::openPath(const QString& path) {
    const QFileInfo info(path);
    if (info.isDir() || !info.exists()) {
        openWorkArea(path);  // a missing path gets the work area layer's message
    } else {
        createWorkArea(path);
    }
}

void MainWindow::openWorkArea(const QString& folder) {
    if (opening()) {
        return;
    }
    d_->opening = folder;
    statusBar()->showMessage(tr("Opening %1…").arg(folder));
    d_->openWatcher.setFuture(QtConcurrent::run([folder] { return openOnWorker(folder); }));
}

bool MainWindow::opening() const {
    return d_->openWatcher.isRunning();
}

CreateWorkAreaDialog* MainWindow::createWorkArea(const QString& segyPath) {
    auto* dialog = new CreateWorkAreaDialog(this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setWorkAreaFolder(d_->ui.workAreaPanel->folder());
    connect(dialog, &CreateWorkAreaDialog::workAreaCreated, this, [this](const QString& path) {
        d_->ui.workAreaPanel->refresh();
        openWorkArea(path);
    });
    connect(dialog, &CreateWorkAreaDialog::scanFinished, this, [this, dialog](bool ok) {
        const ScanOutcome& scan = dialog->lastScan();
        d_->ui.headersPanel->setFile(ok ? scan.file : scan.headersOnly);
    });
    if (!segyPath.isEmpty()) {
        dialog->setSource(segyPath);
    }
    dialog->show();
    return dialog;
}

std::shared_ptr<const volume::OpenWorkArea> MainWindow::workArea() const {
    return d_->area;
}

WorkAreaPanel* MainWindow::workAreaPanel() const {
    return d_->ui.workAreaPanel;
}

HeadersPanel* MainWindow::headersPanel() const {
    return d_->ui.headersPanel;
}

void MainWindow::closeIfCutShort() {
    if (d_->area == nullptr || d_->closingCutShort) {
        return;
    }
    try {
        volume::throwIfDamaged(*d_->area);
    } catch (const std::exception& e) {
        // Pages of a file cut short read as zeros: the views would show made-up data. Closed
        // once the frame that found it has ended (this runs inside VTK's render).
        d_->closingCutShort = true;
        const QString message = messageOf(e);
        QTimer::singleShot(0, this, [this, message] {
            d_->closingCutShort = false;
            showWorkArea(nullptr);
            setWindowTitle(tr("seisview"));
            statusBar()->showMessage(tr("The work area was closed: %1").arg(message));
            showError(this, tr("Work area cut short"), message);
        });
    }
}

void MainWindow::showWorkArea(std::shared_ptr<const volume::OpenWorkArea> area) {
    if (!d_->pendingSession) {
        saveSession();  // of the work area being left
    }
    d_->undo->clear();
    abandonVolumePreparation();
    // A rebuild of the same work area (a new vertical exaggeration) lets its copy go on.
    if (area == nullptr || d_->area == nullptr || area->volume.data() != d_->area->volume.data()) {
        abandonSliceCopy();
    }
    d_->view3d->setScene(nullptr);
    d_->slices->setScene(nullptr);
    d_->sections->setScene(nullptr);
    d_->view2d->setWorkArea(nullptr);
    d_->slice2d.reset();
    d_->scene.reset();
    d_->area = std::move(area);
    const bool kriged =
        d_->area != nullptr && d_->area->manifest.kind == workarea::WorkAreaKind::Kriged;
    // A kriged grid has no trace headers: its dock goes while it is open and comes back after.
    if (kriged && !d_->headersHidden) {
        d_->headersHidden = true;
        d_->ui.headersPanel->setFile(nullptr);
        d_->ui.headersDock->hide();
        d_->ui.headersDock->toggleViewAction()->setEnabled(false);
    } else if (!kriged && d_->headersHidden) {
        d_->headersHidden = false;
        d_->ui.headersDock->toggleViewAction()->setEnabled(true);
        d_->ui.headersDock->show();
    }
    const std::pair<QAction*, scene::SliceAxis> views[] = {
        {d_->ui.actionViewAlongInline, scene::SliceAxis::InLine},
        {d_->ui.actionViewAlongCrossline, scene::SliceAxis::CrossLine}};
    for (const auto& [action, axis] : views) {
        const bool alongX = axis == scene::SliceAxis::InLine;
        if (kriged) {
            action->setText(alongX ? tr("View along x") : tr("View along y"));
        } else {
            action->setText(alongX ? tr("View along the inlines")
                                   : tr("View along the crosslines"));
        }
    }
    d_->ui.actionViewAlongTime->setText(kriged ? tr("View from above (along z)")
                                               : tr("View from above (along time)"));
    if (d_->area == nullptr) {
        setWindowTitle(tr("seisview"));
        d_->ui.headersPanel->setFile(nullptr);
        updateWells();
        alignWellColumn();
        return;
    }
    // The work area's session: what a rebuild keeps, else what it was left as. What goes in
    // before the scene is built: the vertical scale, the renderer, the volume, the transfer.
    std::optional<Session> session = std::exchange(d_->pendingSession, std::nullopt);
    QStringList sessionNotes;
    if (!session && d_->sessions) {
        session = readSession(QString::fromStdString(d_->area->path), &sessionNotes);
    }
    d_->verticalScale = session ? session->verticalScale : 0.0;
    if (session) {
        for (QAction* action : d_->renderers->actions()) {
            if (session->renderer &&
                action->data().toInt() == static_cast<int>(*session->renderer)) {
                action->setChecked(true);
            }
        }
        if (session->volumeShown) {
            d_->ui.actionShowVolume->setChecked(*session->volumeShown);
        }
        if (session->transfer) {
            d_->transfer->setPreset(*session->transfer);
        }
    }
    try {
        d_->scene = std::make_unique<scene::Scene>(
            *d_->area, sceneOptions(d_->area->manifest, d_->verticalScale));
        d_->scene->setTransferPreset(d_->transfer->preset());
        const QAction* chosen = d_->renderers->checkedAction();
        if (chosen == d_->ui.actionRendererFixedPoint) {
            d_->scene->setRendererKind(scene::RendererKind::VtkFixed);
        } else if (chosen == d_->ui.actionRendererGpu) {
            d_->scene->setRendererKind(scene::RendererKind::VtkGpu);
        }
        d_->scene->setVolumeVisible(false);  // showVolume below, once the views have the scene
        showAnnotations(*this, *d_->scene);
    } catch (const std::exception& e) {
        d_->scene.reset();
        showError(this, tr("Open work area"), messageOf(e));
    }
    // A kriged array's values are not amplitudes about zero: the preset spans them, unclipped.
    d_->transfer->setFixedRange(
        kriged && d_->scene != nullptr
            ? std::optional<scene::AmplitudeRange>(d_->scene->amplitudeRange())
            : std::nullopt);
    d_->transfer->setAmplitudes(
        d_->scene != nullptr ? d_->scene->amplitudeHistogram() : workarea::AmplitudeHistogram(),
        d_->histogram.low, d_->histogram.high, d_->histogram.counts);
    d_->view2d->setWorkArea(d_->area);
    if (d_->scene != nullptr) {
        d_->view2d->setShownVolume(d_->scene->shownVolume(), d_->scene->categorical());
        d_->slices->setVolumeColorMap(d_->scene->volumeColorMap(d_->transfer->preset()));
        d_->slices->setScene(d_->scene.get());
        d_->view3d->setScene(d_->scene.get());
        d_->sections->setScene(d_->scene.get());
        if (const auto inlineSlice = d_->scene->primarySlice(scene::SliceAxis::InLine)) {
            showSliceIn2d(*inlineSlice);
        }
        if (session) {
            sessionNotes += applySession(*this, *session);
        }
        d_->undo->reset();
        if (d_->ui.actionShowVolume->isChecked()) {
            showVolume(true);
        }
    }
    startSliceCopy();
    // The wells checked Show are drawn in a kriged work area (a seismic one disables them), and
    // the section goes through the selected well.
    updateWells();
    if (!d_->wells->selectedWell().isEmpty()) {
        showWellInSection(d_->wells->selectedWell());
    } else {
        alignWellColumn();
    }
    const workarea::Manifest& m = d_->area->manifest;
    setWindowTitle(
        tr("%1 - seisview").arg(QFileInfo(QString::fromStdString(d_->area->path)).fileName()));
    // What of the saved session did not fit is said after what was opened.
    const auto say = [this, &sessionNotes](const QString& message) {
        statusBar()->showMessage(
            sessionNotes.isEmpty()
                ? message
                : message + "  " + tr("Session: %1.").arg(sessionNotes.join("; ")),
            10000);
    };
    if (kriged) {
        say(QString::fromStdString(d_->area->path) + ": " +
            describeWorkArea(m).section('\n', 0, 0));
        return;
    }
    say(tr("%1: inlines %2-%3, crosslines %4-%5, %6 samples of %7 ms")
            .arg(QString::fromStdString(d_->area->path))
            .arg(m.inlines.first)
            .arg(m.inlines.last)
            .arg(m.crosslines.first)
            .arg(m.crosslines.last)
            .arg(m.samples.count)
            .arg(m.samples.intervalUs / 1000.0));
}

void MainWindow::updateRecentMenu() {
    QMenu* menu = d_->ui.menuRecent;
    menu->clear();
    for (const QString& path : d_->ui.workAreaPanel->recent()) {
        menu->addAction(path, this, [this, path] { openWorkArea(path); });
    }
    menu->setEnabled(!menu->isEmpty());
}

void MainWindow::restoreSettings() {
    QSettings settings;
    if (!restoreGeometry(settings.value("window/geometry").toByteArray())) {
        // First run: most of the screen, centred, whatever its size.
        if (const QScreen* screen = QGuiApplication::primaryScreen()) {
            const QRect available = screen->availableGeometry();
            setGeometry(QStyle::alignedRect(Qt::LeftToRight, Qt::AlignCenter,
                                            available.size() * 0.8, available));
        }
    }
    if (!restoreState(settings.value("window/state").toByteArray())) {
        // First run: the views get most of the window. Sizes apply once the window is laid out.
        QTimer::singleShot(0, this, [this] {
            resizeDocks({d_->ui.workAreaDock, d_->ui.slicesDock}, {300, 330}, Qt::Horizontal);
        });
    }
    d_->ui.workAreaPanel->setRecent(settings.value("workAreas/recent").toStringList());
    updateRecentMenu();
    d_->ui.workAreaPanel->setFolder(
        settings.value("workAreas/folder", QDir::homePath()).toString());
    // The last well store is offered, not opened: main() opens it (a server may be far away).
    d_->wells->locationEdit()->setText(settings.value("wells/store").toString());
    const QString preset = settings.value("transfer/preset").toString();
    if (!preset.isEmpty()) {
        try {
            d_->transfer->setPreset(
                scene::transferPresetFromJson(preset.toStdString(), "the saved settings"));
        } catch (const std::exception&) {
            // A setting from another version: the default preset stands.
        }
    }
}

void MainWindow::saveSettings() const {
    QSettings settings;
    settings.setValue("window/geometry", saveGeometry());
    settings.setValue("window/state", saveState());
    settings.setValue("workAreas/folder", d_->ui.workAreaPanel->folder());
    settings.setValue("workAreas/recent", d_->ui.workAreaPanel->recent());
    settings.setValue("transfer/preset",
                      QString::fromStdString(scene::toJson(d_->transfer->preset())));
    if (d_->area != nullptr) {
        settings.setValue("workAreas/last", QString::fromStdString(d_->area->path));
    }
    // A connection string with a password is not written down: ~/.pgpass is the place for it.
    const std::string store = d_->wells->location().toStdString();
    if (!store.empty() && wells::redactedLocation(store) == store) {
        settings.setValue("wells/store", d_->wells->location());
    }
}

void MainWindow::closeEvent(QCloseEvent* event) {
    saveSettings();
    saveSession();
    event->accept();
}

// --- Sessions and undo ------------------------------------------------------------------------

void MainWindow::setupSession() {
    d_->undo = std::make_unique<UndoController>(this);
    auto* edit = new QMenu(tr("&Edit"), this);
    edit->setObjectName("menuEdit");
    menuBar()->insertMenu(d_->ui.menuView->menuAction(), edit);
    edit->addAction(d_->undo->undoAction());
    edit->addAction(d_->undo->redoAction());

    d_->verticalScaleAction = new QAction(tr("Vertical &exaggeration…"), this);
    d_->verticalScaleAction->setObjectName("actionVerticalExaggeration");
    d_->verticalScaleAction->setToolTip(tr("Stretch or shrink the vertical axis of the 3-D view"));
    d_->verticalScaleAction->setEnabled(false);  // until a work area is open
    d_->ui.menuView->insertAction(d_->ui.actionShowVolume, d_->verticalScaleAction);
    connect(d_->verticalScaleAction, &QAction::triggered, this, [this] {
        if (d_->scene == nullptr) {
            return;
        }
        const scene::SurveyFrame& frame = d_->scene->frame();
        const auto chosen = askVerticalExaggeration(
            this, d_->verticalScale, frame.verticalScale,
            QString::fromStdString(frame.axisUnit(scene::SliceAxis::TimeSlice)),
            frame.georeferenced());
        if (chosen) {
            setVerticalExaggeration(*chosen);
        }
    });
    connect(this, &MainWindow::workAreaOpened, d_->verticalScaleAction,
            [this] { d_->verticalScaleAction->setEnabled(d_->scene != nullptr); });
}

void MainWindow::setVerticalExaggeration(double scale) {
    scale = std::isfinite(scale) && scale > 0.0 ? scale : 0.0;
    if (d_->area == nullptr || d_->scene == nullptr || opening()) {
        return;  // it belongs to a work area's session
    }
    // The scene is built again at the new scale; the session carries the rest over (the camera,
    // whose world changed, keeps its direction and is fitted again).
    Session session = captureSession(*this);
    session.verticalScale = scale;
    d_->pendingSession = std::move(session);
    showWorkArea(d_->area);
}

double MainWindow::verticalExaggeration() const {
    return d_->verticalScale;
}

QUndoStack* MainWindow::undoStack() const {
    return d_->undo->stack();
}

void MainWindow::setSessionsEnabled(bool enabled) {
    d_->sessions = enabled;
}

void MainWindow::saveSession() {
    if (!d_->sessions || d_->area == nullptr || d_->scene == nullptr) {
        return;
    }
    const QString path = QString::fromStdString(d_->area->path);
    if (sessionFilePath(path).isEmpty()) {
        return;  // the work area is gone (deleted): nothing to come back to
    }
    try {
        writeSession(path, captureSession(*this));
    } catch (const std::exception& e) {
        statusBar()->showMessage(tr("The session was not saved: %1").arg(messageOf(e)), 10000);
    }
}

}  // namespace seisview::app
