#include "seisview/app/MainWindow.h"

#include <QCloseEvent>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QSettings>
#include <QStatusBar>
#include <QtConcurrent>
#include <exception>

#include "seisview/app/CreateWorkAreaDialog.h"
#include "seisview/app/ErrorMessage.h"
#include "seisview/app/HeadersPanel.h"
#include "seisview/app/WorkAreaPanel.h"
#include "seisview/workarea/WorkArea.h"
#include "ui_MainWindow.h"

namespace seisview::app {
namespace {

struct OpenOutcome {
    std::shared_ptr<const volume::OpenWorkArea> area;
    std::shared_ptr<const segy::SegyFile> source;  // null when the source is gone or unreadable
    QString error;
};

// Runs on a worker thread: mapping is cheap, but a big trace mask and a source on a slow disk
// are not.
OpenOutcome openOnWorker(const QString& folder) {
    OpenOutcome outcome;
    try {
        auto area =
            std::make_shared<volume::OpenWorkArea>(volume::openWorkArea(folder.toStdString()));
        const workarea::Source& source = area->manifest.source;
        if (workarea::checkSource(area->manifest).exists) {
            segy::OpenOptions options;
            options.endian = source.endian == "little" ? segy::Endian::Little : segy::Endian::Big;
            options.format = segy::sampleFormatFromCode(source.format);
            try {
                outcome.source = std::make_shared<const segy::SegyFile>(source.path, options);
            } catch (const std::exception&) {
                // The work area stands on its own; the headers panel just stays empty.
            }
        }
        outcome.area = std::move(area);
    } catch (const std::exception& e) {
        outcome.error = messageOf(e);
    }
    return outcome;
}

}  // namespace

struct MainWindow::Private {
    Ui::MainWindow ui;
    std::shared_ptr<const volume::OpenWorkArea> area;
    QFutureWatcher<OpenOutcome> openWatcher;
    QString opening;
};

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent), d_(std::make_unique<Private>()) {
    Ui::MainWindow& ui = d_->ui;
    ui.setupUi(this);
    for (QDockWidget* dock : {ui.workAreaDock, ui.headersDock, ui.transferDock, ui.slicesDock}) {
        ui.menuView->addAction(dock->toggleViewAction());
    }
    tabifyDockWidget(ui.workAreaDock, ui.headersDock);
    ui.workAreaDock->raise();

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
        showWorkArea(outcome.area);
        const QString path = QString::fromStdString(outcome.area->path);
        d_->ui.workAreaPanel->addRecent(path);
        emit workAreaOpened(path);
    });
    restoreSettings();
}

MainWindow::~MainWindow() {
    d_->openWatcher.waitForFinished();
}

void MainWindow::openPath(const QString& path) {
    const QFileInfo info(path);
    if (info.isDir() || !info.exists()) {
        openWorkArea(path);  // a missing path gets the work area layer's message
    } else {
        createWorkArea(path)->open();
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
    if (!segyPath.isEmpty()) {
        dialog->setSource(segyPath);
        d_->ui.headersPanel->setFile(nullptr);
        connect(dialog, &CreateWorkAreaDialog::scanFinished, this, [this, dialog](bool ok) {
            if (ok) {
                d_->ui.headersPanel->setFile(dialog->lastScan().file);
            }
        });
        dialog->show();
    } else {
        connect(dialog, &CreateWorkAreaDialog::scanFinished, this, [this, dialog](bool ok) {
            if (ok) {
                d_->ui.headersPanel->setFile(dialog->lastScan().file);
            }
        });
        dialog->show();
    }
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

void MainWindow::showWorkArea(std::shared_ptr<const volume::OpenWorkArea> area) {
    d_->area = std::move(area);
    if (d_->area == nullptr) {
        setWindowTitle(tr("seisview"));
        d_->ui.headersPanel->setFile(nullptr);
        return;
    }
    const workarea::Manifest& m = d_->area->manifest;
    setWindowTitle(
        tr("%1 - seisview").arg(QFileInfo(QString::fromStdString(d_->area->path)).fileName()));
    statusBar()->showMessage(tr("%1: inlines %2-%3, crosslines %4-%5, %6 samples of %7 ms")
                                 .arg(QString::fromStdString(d_->area->path))
                                 .arg(m.inlines.first)
                                 .arg(m.inlines.last)
                                 .arg(m.crosslines.first)
                                 .arg(m.crosslines.last)
                                 .arg(m.samples.count)
                                 .arg(m.samples.intervalUs / 1000.0),
                             10000);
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
    restoreGeometry(settings.value("window/geometry").toByteArray());
    restoreState(settings.value("window/state").toByteArray());
    d_->ui.workAreaPanel->setRecent(settings.value("workAreas/recent").toStringList());
    updateRecentMenu();
    d_->ui.workAreaPanel->setFolder(
        settings.value("workAreas/folder", QDir::homePath()).toString());
}

void MainWindow::saveSettings() const {
    QSettings settings;
    settings.setValue("window/geometry", saveGeometry());
    settings.setValue("window/state", saveState());
    settings.setValue("workAreas/folder", d_->ui.workAreaPanel->folder());
    settings.setValue("workAreas/recent", d_->ui.workAreaPanel->recent());
    if (d_->area != nullptr) {
        settings.setValue("workAreas/last", QString::fromStdString(d_->area->path));
    }
}

void MainWindow::closeEvent(QCloseEvent* event) {
    saveSettings();
    event->accept();
}

}  // namespace seisview::app
