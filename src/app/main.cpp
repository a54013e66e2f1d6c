// seisview [WORKAREA | FILE.sgy] [--wells STORE]: the workstation. With no argument it opens the
// last work area (and the last well store, when that is a file).

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QMessageBox>
#include <QSettings>
#include <QSurfaceFormat>
#include <QTimer>
#include <csignal>
#include <cstdio>

#include "seisview/app/ErrorMessage.h"
#include "seisview/app/MainWindow.h"
#include "seisview/app/WellsPanel.h"
#include "seisview/wells/WellStore.h"

int main(int argc, char** argv) {
    // Past the file size limit a write fails with EFBIG (a message, nothing left behind) instead
    // of SIGXFSZ ending the workstation.
    std::signal(SIGXFSZ, SIG_IGN);
    // VTK needs an OpenGL 3.2 core context; it must be the default before the application exists.
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication application(argc, argv);
    QApplication::setOrganizationName("seisview");
    QApplication::setApplicationName("seisview");
    QApplication::setApplicationVersion(SEISVIEW_VERSION);

    QCommandLineParser parser;
    parser.setApplicationDescription("seisview: seismic interpretation workstation");
    parser.addHelpOption();
    parser.addVersionOption();
    const QCommandLineOption screenshot(
        "screenshot", "open the work area, save the window as a PNG, and quit", "PNG");
    parser.addOption(screenshot);
    const QCommandLineOption wellStore(
        "wells",
        "open a well store (an SQLite file or a postgresql:// connection string) with its wells "
        "shown",
        "STORE");
    parser.addOption(wellStore);
    parser.addPositionalArgument("path", "a work area folder, or a SEG-Y file to make one from",
                                 "[WORKAREA | FILE.sgy]");
    // A wrong command line exits with 2, as `seis` does (QCommandLineParser::process gives 1).
    if (!parser.parse(QApplication::arguments())) {
        std::fprintf(stderr, "seisview: %s\n%s", qPrintable(parser.errorText()),
                     qPrintable(parser.helpText()));
        return 2;
    }
    if (parser.isSet("help")) {
        parser.showHelp(0);
    }
    if (parser.isSet("version")) {
        parser.showVersion();
    }
    if (parser.positionalArguments().size() > 1) {
        std::fprintf(stderr, "seisview: one work area or SEG-Y file at most\n%s",
                     qPrintable(parser.helpText()));
        return 2;
    }

    seisview::app::MainWindow window;
    window.show();
    if (parser.isSet(wellStore)) {
        if (window.openWellStore(parser.value(wellStore))) {
            window.wellsPanel()->setAllShown(true);  // asked for at start: shown
        } else if (parser.isSet(screenshot)) {
            const auto* box = window.findChild<QMessageBox*>(seisview::app::kErrorBoxName);
            std::fprintf(stderr, "seisview: %s\n",
                         qPrintable(box != nullptr
                                        ? box->text()
                                        : QString::fromStdString(seisview::wells::redactedLocation(
                                              parser.value(wellStore).toStdString()))));
            return 1;
        }
    } else if (!parser.isSet(screenshot)) {
        const QString lastStore = QSettings().value("wells/store").toString();
        if (!lastStore.isEmpty() && QFileInfo(lastStore).isFile()) {
            window.openWellStore(lastStore);
        }
    }
    if (parser.isSet(screenshot)) {
        // For the README and for checking a build: no dialog may wait for an answer here, and
        // the picture is of the defaults, not of the last session.
        window.setSessionsEnabled(false);
        if (parser.positionalArguments().isEmpty()) {
            std::fprintf(stderr, "seisview: --screenshot needs a work area\n");
            return 2;
        }
        const QString png = parser.value(screenshot);
        QObject::connect(&window, &seisview::app::MainWindow::workAreaOpened, [&window, png] {
            QTimer::singleShot(1000, &window, [&window, png] {
                if (!window.grab().save(png, "PNG")) {
                    std::fprintf(stderr, "seisview: %s: could not write the PNG\n",
                                 qPrintable(png));
                    QApplication::exit(1);
                    return;
                }
                std::printf("%s\n", qPrintable(png));
                QApplication::exit(0);
            });
        });
        QObject::connect(&window, &seisview::app::MainWindow::openFailed,
                         [](const QString& message) {
                             std::fprintf(stderr, "seisview: %s\n", qPrintable(message));
                             QApplication::exit(1);
                         });
        window.openWorkArea(parser.positionalArguments().front());
        return QApplication::exec();
    }
    if (!parser.positionalArguments().isEmpty()) {
        window.openPath(parser.positionalArguments().front());
    } else {
        const QString last = QSettings().value("workAreas/last").toString();
        if (!last.isEmpty() && QFileInfo(last).isDir()) {
            window.openWorkArea(last);
        }
    }
    return QApplication::exec();
}
