// seisview [WORKAREA | FILE.sgy]: the workstation. With no argument it opens the last work area.

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QSettings>
#include <QSurfaceFormat>

#include "seisview/app/MainWindow.h"

int main(int argc, char** argv) {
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
    parser.addPositionalArgument("path", "a work area folder, or a SEG-Y file to make one from",
                                 "[WORKAREA | FILE.sgy]");
    parser.process(application);  // exits with status 0 for --help, 1 for an unknown option
    if (parser.positionalArguments().size() > 1) {
        parser.showHelp(2);
    }

    seisview::app::MainWindow window;
    window.show();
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
