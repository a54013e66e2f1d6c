// The workstation under a real X server (Xvfb, started by the ctest command): the window on a
// work area, the slice controls, the transfer function editor, conversion from the dialog,
// a broken SEG-Y, a screenshot of the 3-D view, a kriged work area, and wells: the store's
// panel, tubes in 3-D (against golden images), a well's column beside the 2-D view, and kriging
// from the window.

#include <QVTKOpenGLNativeWidget.h>
#include <vtkBoxRepresentation.h>
#include <vtkBoxWidget2.h>
#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkImageProperty.h>
#include <vtkImageSlice.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPolyData.h>
#include <vtkProp3D.h>
#include <vtkRenderer.h>
#include <vtkScalarsToColors.h>
#include <vtkTransform.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPointer>
#include <QProgressBar>
#include <QProgressDialog>
#include <QPushButton>
#include <QRegularExpression>
#include <QSaveFile>
#include <QScopeGuard>
#include <QScreen>
#include <QSemaphore>
#include <QSettings>
#include <QSignalSpy>
#include <QSlider>
#include <QSpinBox>
#include <QStandardItem>
#include <QStandardItemModel>
#include <QStandardPaths>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QThreadPool>
#include <QTimer>
#include <QToolButton>
#include <QTreeView>
#include <QTreeWidget>
#include <QUndoStack>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>

#include "TestSupport.h"
#include "seisview/app/ColorBarWidget.h"
#include "seisview/app/CreateWorkAreaDialog.h"
#include "seisview/app/ErrorMessage.h"
#include "seisview/app/HeadersPanel.h"
#include "seisview/app/KrigeDialog.h"
#include "seisview/app/MainWindow.h"
#include "seisview/app/SceneView3D.h"
#include "seisview/app/SectionTools.h"
#include "seisview/app/Session.h"
#include "seisview/app/SliceView2D.h"
#include "seisview/app/SlicesPanel.h"
#include "seisview/app/TransferFunctionEditor.h"
#include "seisview/app/VariogramPlot.h"
#include "seisview/app/WellColumnWidget.h"
#include "seisview/app/WellsPanel.h"
#include "seisview/app/WorkAreaPanel.h"
#include "seisview/borehole/Gridding.h"
#include "seisview/borehole/Tops.h"
#include "seisview/scene/ImprovedVolumeMapper.h"
#include "seisview/segy/Error.h"
#include "seisview/segy/SegyFile.h"
#include "seisview/segy/Synthetic.h"
#include "seisview/volume/SliceCopy.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/wells/WellStore.h"
#include "seisview/workarea/AmplitudeTally.h"
#include "seisview/workarea/Converter.h"
#include "seisview/workarea/SurveyMap.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkArea.h"
#include "seisview/workarea/WorkAreaWriter.h"

using namespace seisview;

namespace {

constexpr int kWait = 20000;  // ms; generous for the sanitizer build

// A small survey: big enough for slices to be told apart, small enough to render in moments.
segy::SyntheticSpec tinySpec() {
    segy::SyntheticSpec spec;
    spec.inlines = 24;
    spec.crosslines = 20;
    spec.samples = 60;
    spec.firstInline = 100;
    spec.firstCrossline = 300;
    spec.inlineStep = 2;
    return spec;
}

// A kriged work area of 12 x 10 x 8 nodes, as `seis krige` writes one: x from 500 every 25, y
// from 1000 every 20, z (elevation) from -400 every 50; the estimate rises with z (1 at the bottom,
// 2.4 at the top), NaN where x index < 2 (no sample within the search); variance 10 + x index;
// the rounded code, formations 1 sand, 2 shale.
constexpr std::int64_t kKx = 12, kKy = 10, kKz = 8;
float krigedEstimate(std::int64_t i, std::int64_t, std::int64_t k) {
    return i < 2 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(1.0 + 0.2 * k);
}

void writeKrigedWorkArea(const std::string& folder) {
    const std::array<std::int64_t, 3> dims = {kKx, kKy, kKz};
    const std::array<double, 3> first = {500.0, 1000.0, -400.0};
    const std::array<double, 3> step = {25.0, 20.0, 50.0};
    const auto samples =
        [&](const std::function<float(std::int64_t, std::int64_t, std::int64_t)>& f) {
            std::vector<float> v;
            for (std::int64_t k = 0; k < kKz; ++k) {
                for (std::int64_t j = 0; j < kKy; ++j) {
                    for (std::int64_t i = 0; i < kKx; ++i) {
                        v.push_back(f(i, j, k));
                    }
                }
            }
            return v;
        };
    workarea::WorkAreaWriter writer(folder, false, 0);
    workarea::Manifest m;
    m.kind = workarea::WorkAreaKind::Kriged;
    m.source.path = "/data/wells.csv";
    m.volume.array = "estimate";
    m.volume.axes = {"x", "y", "z"};
    m.grid = {workarea::GridAxis{"x", first[0], step[0], kKx, "m"},
              workarea::GridAxis{"y", first[1], step[1], kKy, "m"},
              workarea::GridAxis{"z", first[2], step[2], kKz, "m"}};
    m.formations = {{1, "sand", ""}, {2, "shale", ""}};
    m.krigingJson = R"({"method":"ordinary"})";
    const std::vector<float> estimate = samples(krigedEstimate);
    const workarea::VtiLayout layout = workarea::vtiLayout(dims, first, step, "estimate");
    writer.addVolume(workarea::kVolumeName, layout).write(0, estimate.data(), estimate.size());
    m.volume.offset = layout.dataOffset;
    workarea::AmplitudeTally tally;
    tally.add(estimate.data(), estimate.size());
    m.statistics = tally.statistics();
    const std::pair<std::string, std::function<float(std::int64_t, std::int64_t, std::int64_t)>>
        arrays[] = {{"variance",
                     [](std::int64_t i, std::int64_t j, std::int64_t k) {
                         return std::isfinite(krigedEstimate(i, j, k)) ? 10.0f + i
                                                                       : krigedEstimate(i, j, k);
                     }},
                    {"rounded_code", [](std::int64_t i, std::int64_t j, std::int64_t k) {
                         return std::round(krigedEstimate(i, j, k));
                     }}};
    for (const auto& [name, f] : arrays) {
        const std::vector<float> v = samples(f);
        const workarea::VtiLayout l = workarea::vtiLayout(dims, first, step, name);
        writer.addVolume(name + ".vti", l).write(0, v.data(), v.size());
        m.arrays.push_back({name, name + ".vti", l.dataOffset, name});
    }
    writer.addFile(workarea::kManifestName, workarea::toJson(m));
    writer.commit();
}

QMessageBox* findBox(const QWidget* parent, const char* name) {
    for (QMessageBox* box : parent->findChildren<QMessageBox*>(name)) {
        if (box->isVisible()) {
            return box;
        }
    }
    return nullptr;
}

}  // namespace

class AppTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase();
    void init();
    void cleanup();
    void windowOpensOnWorkArea();
    void headersStepThroughTraces();
    void sliceSpinBoxMovesSliceInScene();
    void transferEditorChangesMapperTables();
    void editingColourStopsRecoloursVolumeAndSlices();
    void clipSpinBoxSetsTheSlicesRangeAtAnyPercentile();
    void volumeBoxSpansTheChosenSlices();
    void conversionFromDialogCompletes();
    void cancelledConversionLeavesNothing();
    void scanCancelsPromptlyAndDialogStaysUsable();
    void brokenSegyShowsErrorAndWindowStaysUsable();
    void screenshotShowsSlicesAndVolume();
    void draggingSliceMovesIt();
    void cameraDragRendersCoarseThenRefines();
    void view2dZoomsAndTellsWhatIsUnderTheCursor();
    void exportWritesPngsOfChosenSize();
    void settingsPersistBetweenRuns();
    void bigVolumeIsPreparedOffTheGuiThread();
    void krigedWorkAreaIsShownAsASurveyIs();
    void wellsPanelListsTheStoresWells();
    void wellTubesAndLegendMatchGolden();
    void wellColumnShowsTheSelectedWell();
    void krigingFromWindowOpensTheResult();
    void cancelledKrigingLeavesNothing();
    void variogramPlotShowsFit();
    void sectionsFromTheMenus();
    void clipFromTheMenus();
    void exportFromTheWindow();
    void sessionComesBackAfterReopening();
    void sessionThatDoesNotFitStillOpens();
    void verticalExaggerationKeepsTheSession();
    void undoAndRedoSliceMovesTransferAndClip();
    void windowSizeFollowsTheScreen();
    void damagedWorkAreaIsMarkedAndRefused();
    void workAreaDeletedWhileOpen();
    void volumeCutShortWhileOpenClosesIt();
    void sliceCopyIsBuiltInTheBackground();
    void sliceCopyThatCannotBeWrittenLeavesTheSlicesAsTheyWere();
    void sliceCopyStopsWhenCancelledOrLeft();
    void rendererMemoryMakesABigSurveyDrawFromItsLevels();

  private:
    /// A window with the tiny work area (or `path`) open; null when it did not open.
    std::unique_ptr<app::MainWindow> openWindow();
    std::unique_ptr<app::MainWindow> openWindow(const QString& path);
    /// The Kimberlina tops imported into an SQLite store (made once per run).
    QString kimberlinaStore();
    /// A small kriged work area (indicator kriging of the formation tops of `wells`, sampled
    /// every 100 m, onto `counts` nodes over their extent), made with the C++ API.
    /// A work area of `inlines` x `crosslines` x `samples` 16-bit synthetic samples, converted
    /// into NAME-areas/NAME (not the window's folder of work areas: other tests list it).
    QString syntheticWorkArea(const QString& name, std::int64_t inlines, std::int64_t crosslines,
                              std::int64_t samples);
    QString krigedFromWells(const QStringList& wells, const QString& name,
                            const std::array<std::int64_t, 3>& counts);

    QTemporaryDir dir_;
    QString survey_;
    QString workArea_;
    QString workAreas_;  // the window's folder of work areas
    QString store_;      // kimberlinaStore()
};

void AppTest::initTestCase() {
    QVERIFY(dir_.isValid());
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, dir_.filePath("settings"));
    // Sessions go under QStandardPaths::AppDataLocation: here, never the user's own.
    qputenv("XDG_DATA_HOME", dir_.filePath("data").toUtf8());
    QVERIFY(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation)
                .startsWith(dir_.filePath("data")));
    survey_ = dir_.filePath("tiny.sgy");
    segy::writeSyntheticSurvey(survey_.toStdString(), tinySpec());
    workAreas_ = dir_.filePath("areas");
    QVERIFY(QDir().mkpath(workAreas_));
    workArea_ = QDir(workAreas_).filePath("tiny");
    workarea::convertToWorkArea(survey_.toStdString(), workArea_.toStdString());
}

void AppTest::init() {
    QSettings settings;
    settings.clear();
    settings.setValue("workAreas/folder", workAreas_);
    // Each test opens the work areas as if for the first time.
    QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/sessions")
        .removeRecursively();
}

void AppTest::cleanup() {
    for (QWidget* widget : QApplication::topLevelWidgets()) {
        if (qobject_cast<QMessageBox*>(widget) != nullptr) {
            widget->close();
        }
    }
}

std::unique_ptr<app::MainWindow> AppTest::openWindow() {
    return openWindow(workArea_);
}

std::unique_ptr<app::MainWindow> AppTest::openWindow(const QString& path) {
    auto window = std::make_unique<app::MainWindow>();
    window->resize(1000, 700);
    window->show();
    QSignalSpy opened(window.get(), &app::MainWindow::workAreaOpened);
    window->openPath(path);
    if (!opened.wait(kWait)) {
        return nullptr;
    }
    return window;
}

void AppTest::windowOpensOnWorkArea() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    QVERIFY(window->workArea() != nullptr);
    QVERIFY(window->scene() != nullptr);
    QVERIFY(window->windowTitle().contains("tiny"));
    QCOMPARE(window->workArea()->manifest.inlines.count, tinySpec().inlines);
    // The three slices, and the work area listed and remembered.
    QCOMPARE(window->scene()->slices().size(), std::size_t{3});
    QCOMPARE(window->workAreaPanel()->listed(), QStringList{workArea_});
    QCOMPARE(window->workAreaPanel()->recent().value(0), QFileInfo(workArea_).absoluteFilePath());
    // The 2-D view shows the inline slice through the middle.
    QCOMPARE(window->view2d()->axis(), scene::SliceAxis::InLine);
    QCOMPARE(window->view2d()->sliceImage().width(), static_cast<int>(tinySpec().crosslines));
    QCOMPARE(window->view2d()->sliceImage().height(), static_cast<int>(tinySpec().samples));
}

void AppTest::headersStepThroughTraces() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    app::HeadersPanel* headers = window->headersPanel();
    QVERIFY(headers->file() != nullptr);
    const QStringList lines = headers->textView()->toPlainText().split('\n');
    QCOMPARE(lines.size(), 40);
    for (const QString& line : lines) {
        QCOMPARE(line.size(), 80);
    }
    QCOMPARE(headers->binaryTable()->rowCount(),
             static_cast<int>(segy::binaryHeaderFields().size()));
    // Trace 30 is inline index 1, crossline index 10 of the inline-sorted survey.
    headers->traceSpin()->setValue(30);
    QTableWidget* table = headers->traceTable();
    const auto valueOf = [table](const QString& name) {
        for (int row = 0; row < table->rowCount(); ++row) {
            if (table->item(row, 1)->text() == name) {
                return table->item(row, 2)->text();
            }
        }
        return QString();
    };
    QCOMPARE(valueOf("iline"), QString::number(tinySpec().firstInline + tinySpec().inlineStep));
    QCOMPARE(valueOf("xline"), QString::number(tinySpec().firstCrossline + 10));
}

void AppTest::sliceSpinBoxMovesSliceInScene() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    scene::Scene* scene = window->scene();
    const auto id = scene->primarySlice(scene::SliceAxis::InLine);
    QVERIFY(id.has_value());
    QDoubleSpinBox* spin = window->slicesPanel()->positionSpin(*id);
    QVERIFY(spin != nullptr);
    // Inline 106 is index 3 (first 100, step 2).
    spin->setValue(106);
    QCOMPARE(scene->sliceIndex(*id), std::int64_t{3});
    QCOMPARE(scene->slicePosition(*id), 106.0);
    QCOMPARE(window->slicesPanel()->positionSlider(*id)->value(), 3);
    // The slice is drawn at inline 106: alone in the view, it is what a ray through the point
    // of inline 106 on screen hits, there.
    for (const scene::SliceId other : scene->slices()) {
        scene->setSliceVisible(other, other == *id);
    }
    scene->setVolumeVisible(false);
    window->view3d()->renderNow();
    const scene::SurveyFrame& frame = scene->frame();
    const auto world = frame.worldOf(frame.samples.count / 2, frame.crosslines.count / 2, 3);
    vtkRenderer* renderer = scene->renderer();
    renderer->SetWorldPoint(world[0], world[1], world[2], 1.0);
    renderer->WorldToDisplay();
    const double* display = renderer->GetDisplayPoint();
    const auto pick = scene->pick(display[0], display[1]);
    QVERIFY(pick.has_value());
    QCOMPARE(pick->slice, id);
    QCOMPARE(pick->point.inlineIndex, std::int64_t{3});
    QVERIFY(std::abs(pick->world[0] - world[0]) < 1e-3);
    // The 2-D view follows the slice it shows.
    QCOMPARE(window->view2d()->index(), std::int64_t{3});
    // The time slice moves by ms.
    const auto time = scene->primarySlice(scene::SliceAxis::TimeSlice);
    QVERIFY(time.has_value());
    window->slicesPanel()->positionSpin(*time)->setValue(40.0);  // 4 ms samples: index 10
    QCOMPARE(scene->sliceIndex(*time), std::int64_t{10});
}

void AppTest::transferEditorChangesMapperTables() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    scene::Scene* scene = window->scene();
    app::TransferFunctionEditor* editor = window->transferEditor();
    const scene::AmplitudeRange range = scene->amplitudeRange();
    vtkVolumeProperty* property = scene->volumeProp()->GetProperty();

    // Drag the rightmost point (the positive clip) down to opacity 0.
    app::OpacityCurveWidget* curve = editor->curve();
    curve->resize(400, 200);
    const auto last = curve->points().back();
    QVERIFY(last.second > 0.0);
    const QPoint from = curve->toWidget(last.first, last.second).toPoint();
    const QPoint to = curve->toWidget(last.first, 0.0).toPoint();
    QTest::mousePress(curve, Qt::LeftButton, {}, from);
    QMouseEvent move(QEvent::MouseMove, to, Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(curve, &move);
    QTest::mouseRelease(curve, Qt::LeftButton, {}, to);
    QCOMPARE(curve->points().back().second, 0.0);

    const double amplitude = range.low + (last.first + 1.0) / 2.0 * (range.high - range.low);
    QVERIFY(std::abs(scene->transferFunction().opacity.evaluate(amplitude)) < 1e-9);
    QVERIFY(std::abs(property->GetScalarOpacity()->GetValue(amplitude)) < 1e-9);

    // A click on empty space adds a point; the mapper's table has it.
    const QPoint add = curve->toWidget(0.0, 0.8).toPoint();
    const std::size_t before = curve->points().size();
    QTest::mouseClick(curve, Qt::LeftButton, {}, add);
    QCOMPARE(curve->points().size(), before + 1);
    const double centre = (range.low + range.high) / 2.0;
    QVERIFY(std::abs(property->GetScalarOpacity()->GetValue(centre) - 0.8) < 0.02);
    // A right click removes it again.
    QTest::mouseClick(curve, Qt::RightButton, {}, add);
    QCOMPARE(curve->points().size(), before);

    // Another colour map changes the colour table: grey is black at the negative clip.
    QComboBox* maps = editor->colorMapCombo();
    const int grey = maps->findText("grey");
    QVERIFY(grey >= 0);
    maps->setCurrentIndex(grey);
    emit maps->activated(grey);
    double rgb[3];
    property->GetRGBTransferFunction()->GetColor(range.low, rgb);
    QVERIFY2(
        rgb[0] < 0.05 && rgb[1] < 0.05 && rgb[2] < 0.05,
        qPrintable(QString("colour at the low clip %1 %2 %3").arg(rgb[0]).arg(rgb[1]).arg(rgb[2])));

    // Saved as JSON and loaded again: the same preset, and the scene follows the load.
    const QString saved = dir_.filePath("edited.json");
    editor->save(saved);
    const scene::TransferPreset edited = editor->preset();
    editor->setPreset(*scene::builtInPreset("transparent"));
    editor->load(saved);
    QCOMPARE(editor->preset().opacity, edited.opacity);
    QCOMPARE(editor->preset().colorMap, scene::colorStops(scene::ColorMapName::Grey));
    property->GetRGBTransferFunction()->GetColor(range.low, rgb);
    QVERIFY(rgb[0] < 0.05);
    // A broken file is refused with its name; the editor keeps what it had.
    const QString broken = dir_.filePath("broken.json");
    {
        QFile file(broken);
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write("{\"name\": \"x\", \"opacity\": 3}");
    }
    try {
        editor->load(broken);
        QFAIL("a broken transfer function file was accepted");
    } catch (const std::exception& e) {
        QVERIFY2(QString(e.what()).contains("broken.json"), e.what());
    }
    QCOMPARE(editor->preset().opacity, edited.opacity);
}

namespace {

render::Rgb volumeColorAt(scene::Scene* scene, double amplitude) {
    double rgb[3];
    scene->volumeProp()->GetProperty()->GetRGBTransferFunction()->GetColor(amplitude, rgb);
    return {rgb[0], rgb[1], rgb[2]};
}

render::Rgb sliceColorAt(scene::Scene* scene, scene::SliceId id, double amplitude) {
    double rgb[3];
    vtkImageSlice::SafeDownCast(scene->sliceProp(id))
        ->GetProperty()
        ->GetLookupTable()
        ->GetColor(amplitude, rgb);
    return {rgb[0], rgb[1], rgb[2]};
}

bool near(const render::Rgb& a, const render::Rgb& b, double tolerance) {
    return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance &&
           std::abs(a.b - b.b) <= tolerance;
}

QString text(const render::Rgb& c) {
    return QString("(%1, %2, %3)").arg(c.r).arg(c.g).arg(c.b);
}

// Answers the colour dialog a double click opens (modal: it runs its own event loop).
void chooseInColorDialog(const QColor& color) {
    auto* timer = new QTimer;
    QObject::connect(timer, &QTimer::timeout, [timer, color] {
        for (QWidget* widget : QApplication::topLevelWidgets()) {
            if (auto* dialog = qobject_cast<QColorDialog*>(widget); dialog && dialog->isVisible()) {
                dialog->setCurrentColor(color);
                dialog->accept();
                timer->stop();
                timer->deleteLater();
                return;
            }
        }
    });
    timer->start(20);
}

}  // namespace

void AppTest::editingColourStopsRecoloursVolumeAndSlices() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    scene::Scene* scene = window->scene();
    app::TransferFunctionEditor* editor = window->transferEditor();
    app::ColorBarWidget* bar = editor->colorBar();
    window->findChild<QDockWidget*>("transferDock")
        ->raise();  // the editor in view, as a user has it
    QTRY_VERIFY(bar->isVisible() && bar->width() > 150);
    const scene::AmplitudeRange range = editor->range();
    const auto amplitudeAt = [&range](double fraction) {
        return range.low + fraction * (range.high - range.low);
    };
    const auto inlineSlice = scene->primarySlice(scene::SliceAxis::InLine);
    const auto timeSlice = scene->primarySlice(scene::SliceAxis::TimeSlice);
    QVERIFY(inlineSlice && timeSlice);
    // The time slice keeps a map of its own; the others follow the volume's.
    QComboBox* timeMaps = window->slicesPanel()->colorMapCombo(*timeSlice);
    timeMaps->setCurrentIndex(timeMaps->findText("seismic"));
    emit timeMaps->activated(timeMaps->currentIndex());
    QVERIFY(!window->slicesPanel()->followsVolumeColorMap(*timeSlice));
    QVERIFY(window->slicesPanel()->followsVolumeColorMap(*inlineSlice));
    const QImage before2d = window->view2d()->sliceImage();

    // The bar's width may change as layouts run (the colour dialog's event loop): positions are
    // worked out when used.
    const auto at = [bar](double fraction) {
        return QPoint(static_cast<int>(std::lround(bar->toWidgetX(fraction))), bar->height() / 3);
    };
    // A click on the bar at a quarter adds a stop of the colour already there.
    const QPoint quarter = at(0.25);
    const render::Rgb seismicAtQuarter =
        volumeColorAt(scene, amplitudeAt(bar->fractionAt(quarter.x())));
    QTest::mouseClick(bar, Qt::LeftButton, {}, quarter);
    QCOMPARE(bar->stops().size(), std::size_t{4});
    QCOMPARE(bar->stopNear(quarter), 1);
    const double fraction = bar->stops()[1].fraction;
    QVERIFY(std::abs(fraction - 0.25) < 0.01);
    QVERIFY(near(volumeColorAt(scene, amplitudeAt(fraction)), seismicAtQuarter, 0.01));
    QCOMPARE(editor->colorMapCombo()->currentIndex(), -1);  // "custom"

    // A double click on it chooses its colour: green, in the volume's colour function and in the
    // lookup table of the slices that follow it, not in the time slice's.
    chooseInColorDialog(QColor(0, 255, 0));
    QTest::mouseDClick(bar, Qt::LeftButton, {}, at(fraction));
    const render::Rgb green{0.0, 1.0, 0.0};
    QVERIFY2(near(bar->stops()[1].color, green, 1e-3), qPrintable(text(bar->stops()[1].color)));
    const render::Rgb volumeColor = volumeColorAt(scene, amplitudeAt(fraction));
    QVERIFY2(near(volumeColor, green, 1e-3), qPrintable(text(volumeColor)));
    const render::Rgb sliceColor = sliceColorAt(scene, *inlineSlice, amplitudeAt(fraction));
    QVERIFY2(near(sliceColor, green, 0.02), qPrintable(text(sliceColor)));
    QVERIFY(near(sliceColorAt(scene, *timeSlice, amplitudeAt(fraction)), seismicAtQuarter, 0.02));
    QVERIFY(window->view2d()->sliceImage() != before2d);  // the 2-D view shows the inline slice

    // Dragged to 0.4: green is there now.
    const QPoint to = at(0.4);
    QTest::mousePress(bar, Qt::LeftButton, {}, at(fraction));
    QMouseEvent move(QEvent::MouseMove, to, Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(bar, &move);
    QTest::mouseRelease(bar, Qt::LeftButton, {}, to);
    QCOMPARE(bar->stops().size(), std::size_t{4});
    const double moved = bar->stops()[1].fraction;
    QVERIFY2(std::abs(moved - 0.4) < 0.01, qPrintable(QString::number(moved)));
    QVERIFY(near(volumeColorAt(scene, amplitudeAt(moved)), green, 1e-3));
    QVERIFY(near(sliceColorAt(scene, *inlineSlice, amplitudeAt(moved)), green, 0.02));

    // Saved and loaded: the same stops, shown as custom.
    const QString saved = dir_.filePath("stops.json");
    editor->save(saved);
    const scene::ColorStops edited = editor->preset().colorMap;
    editor->setPreset(*scene::builtInPreset("grey-strong"));
    editor->load(saved);
    QCOMPARE(editor->preset().colorMap, edited);
    QCOMPARE(bar->stops(), edited);
    QCOMPARE(editor->colorMapCombo()->currentIndex(), -1);
    QVERIFY(near(volumeColorAt(scene, amplitudeAt(moved)), green, 1e-3));

    // The ends stay; Delete removes the stop clicked last, and seismic is back.
    QTest::mouseClick(bar, Qt::RightButton, {}, at(0.0));
    QCOMPARE(bar->stops().size(), std::size_t{4});
    QTest::mouseClick(bar, Qt::LeftButton, {}, at(moved));
    QCOMPARE(bar->selectedStop(), 1);
    QTest::keyClick(bar, Qt::Key_Delete);
    QCOMPARE(bar->stops(), scene::colorStops(scene::ColorMapName::Seismic));
    QCOMPARE(editor->colorMapCombo()->currentText(), QString("seismic"));
    QVERIFY(near(sliceColorAt(scene, *inlineSlice, amplitudeAt(fraction)), seismicAtQuarter, 0.02));
}

void AppTest::clipSpinBoxSetsTheSlicesRangeAtAnyPercentile() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    scene::Scene* scene = window->scene();
    app::TransferFunctionEditor* editor = window->transferEditor();
    const auto inlineSlice = scene->primarySlice(scene::SliceAxis::InLine);
    QVERIFY(inlineSlice && window->slicesPanel()->followsVolumeColorMap(*inlineSlice));
    // The magnitudes of the work area's samples, sorted: the clips they give.
    const volume::OpenWorkArea area = volume::openWorkArea(workArea_.toStdString());
    std::vector<double> magnitudes;
    const auto samples = static_cast<std::size_t>(area.volume.dims().samples);
    for (std::size_t t = 0; t < area.traceMask.size(); ++t) {
        for (std::size_t s = 0; area.traceMask[t] != 0 && s < samples; ++s) {
            magnitudes.push_back(std::fabs(area.volume.data()[t * samples + s]));
        }
    }
    std::sort(magnitudes.begin(), magnitudes.end());
    const auto clipAt = [&](double percent) {
        const double rank = percent / 100.0 * static_cast<double>(magnitudes.size());
        return magnitudes[static_cast<std::size_t>(std::max(std::ceil(rank), 1.0)) - 1];
    };
    const auto expectRange = [&](const scene::AmplitudeRange& range, double percent) {
        const double exact = clipAt(percent);
        QVERIFY2(
            std::abs(range.high - exact) <= exact / 128.0,
            qPrintable(QString("%1 against %2 at %3").arg(range.high).arg(exact).arg(percent)));
        QCOMPARE(range.low, -range.high);
    };
    // Opened: the slices and the 2-D view at the default clip.
    QCOMPARE(editor->preset().clipPercentile, scene::kDefaultClipPercentile);
    expectRange(scene->sliceColorMap(*inlineSlice).range, scene::kDefaultClipPercentile);
    // Any clip typed in the spin box: the slices following the volume's map, the volume and the
    // 2-D view's section and colour bar all take it.
    QDoubleSpinBox* spin = editor->clipSpin();
    for (const double percent : {97.3, 99.95, 62.5}) {
        spin->setValue(percent);
        emit spin->editingFinished();
        QCOMPARE(editor->preset().clipPercentile, percent);
        const scene::AmplitudeRange range = scene->sliceColorMap(*inlineSlice).range;
        expectRange(range, percent);
        QCOMPARE(editor->range().high, range.high);
        QCOMPARE(scene->transferFunction().color.points().back().x, range.high);
        QCOMPARE(window->view2d()->colorMap().range.high, range.high);
        QCOMPARE(window->view2d()->colorBarLabels().front(), QString::number(range.high, 'g', 4));
    }
}

void AppTest::volumeBoxSpansTheChosenSlices() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    scene::Scene* scene = window->scene();
    app::SlicesPanel* panel = window->slicesPanel();
    // Three inline slices at indices 4, 10 and 17 (inlines 108, 120, 134).
    const auto first = scene->primarySlice(scene::SliceAxis::InLine);
    QVERIFY(first.has_value());
    const scene::SliceId second = panel->addSlice(scene::SliceAxis::InLine);
    const scene::SliceId third = panel->addSlice(scene::SliceAxis::InLine);
    panel->positionSlider(*first)->setValue(4);
    panel->positionSlider(second)->setValue(17);
    panel->positionSlider(third)->setValue(10);
    QCOMPARE(scene->sliceIndex(third), std::int64_t{10});
    // The one at 4 does not bound the volume; the box is on: inlines 10..17, the rest whole (one
    // crossline and one time slice bound nothing).
    QTest::mouseClick(panel->boundsCheck(*first), Qt::LeftButton);
    QVERIFY(!panel->boundsCheck(*first)->isChecked());
    QVERIFY(!scene->volumeBox().has_value());  // the box is still off
    QTest::mouseClick(panel->boxCheck(), Qt::LeftButton);
    QVERIFY(panel->boxCheck()->isChecked());
    const scene::SurveyFrame& frame = scene->frame();
    auto box = scene->volumeBox();
    QVERIFY(box.has_value());
    QCOMPARE(box->inlines, (std::array<std::int64_t, 2>{10, 17}));
    QCOMPARE(box->crosslines, (std::array<std::int64_t, 2>{0, frame.crosslines.count - 1}));
    QCOMPARE(box->samples, (std::array<std::int64_t, 2>{0, frame.samples.count - 1}));
    // It follows the chosen slices as they move, not the other one.
    panel->positionSlider(third)->setValue(12);
    panel->positionSlider(*first)->setValue(2);
    QCOMPARE(scene->volumeBox()->inlines, (std::array<std::int64_t, 2>{12, 17}));
    // Choosing the first again widens the box to it; unchoosing all renders the whole volume.
    QTest::mouseClick(panel->boundsCheck(*first), Qt::LeftButton);
    QCOMPARE(scene->volumeBox()->inlines, (std::array<std::int64_t, 2>{2, 17}));
    for (const scene::SliceId id : scene->slices()) {
        panel->boundsCheck(id)->setChecked(false);
    }
    QVERIFY(!scene->volumeBox().has_value());
    window->view3d()->renderNow();  // and it still renders
}

void AppTest::conversionFromDialogCompletes() {
    app::MainWindow window;
    window.show();
    app::CreateWorkAreaDialog* dialog = window.createWorkArea(survey_);
    QSignalSpy scanned(dialog, &app::CreateWorkAreaDialog::scanFinished);
    QVERIFY(scanned.wait(kWait));
    QCOMPARE(scanned.front().front().toBool(), true);
    QVERIFY(dialog->convertButton()->isEnabled());
    const QString target = QDir(workAreas_).filePath("from-dialog");
    QCOMPARE(dialog->target(), QDir(workAreas_).filePath("tiny"));  // proposed from the name
    dialog->setTarget(target);
    QSignalSpy ended(dialog, &app::CreateWorkAreaDialog::conversionEnded);
    QSignalSpy opened(&window, &app::MainWindow::workAreaOpened);
    QTest::mouseClick(dialog->convertButton(), Qt::LeftButton);
    QVERIFY(dialog->progressDialog() != nullptr);
    QVERIFY(ended.wait(kWait));
    QCOMPARE(ended.front().at(0).toBool(), true);
    QVERIFY(workarea::isWorkArea(target.toStdString()));
    // The new work area opens in the window and is listed.
    QVERIFY(opened.wait(kWait));
    QCOMPARE(QFileInfo(window.workArea()->path.c_str()), QFileInfo(target));
    QVERIFY(window.workAreaPanel()->listed().contains(target));
    workarea::deleteWorkArea(target.toStdString());
}

void AppTest::cancelledConversionLeavesNothing() {
    app::MainWindow window;
    window.show();
    app::CreateWorkAreaDialog* dialog = window.createWorkArea(survey_);
    QSignalSpy scanned(dialog, &app::CreateWorkAreaDialog::scanFinished);
    QVERIFY(scanned.wait(kWait));
    const QString target = QDir(workAreas_).filePath("cancelled");
    dialog->setTarget(target);
    QSignalSpy ended(dialog, &app::CreateWorkAreaDialog::conversionEnded);
    dialog->convert();
    QProgressDialog* progress = dialog->progressDialog();
    QVERIFY(progress != nullptr);
    // The Cancel button, before the converter's first report (it scans the file first).
    QTest::mouseClick(progress->findChild<QPushButton*>(), Qt::LeftButton);
    QVERIFY(ended.wait(kWait));
    QCOMPARE(ended.front().at(0).toBool(), false);
    QCOMPARE(ended.front().at(1).toBool(), true);
    QVERIFY(!QFileInfo::exists(target));
    // No hidden partial folder either: only what was there before.
    const QStringList left =
        QDir(workAreas_).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot);
    QCOMPARE(left, QStringList{"tiny"});
    QVERIFY(dialog->isVisible());  // the user can try again
    QVERIFY(findBox(dialog, app::kErrorBoxName) == nullptr);
}

void AppTest::scanCancelsPromptlyAndDialogStaysUsable() {
    // 600 000 traces (one int8 sample each, 145 MB): reading their headers takes a while.
    const QString big = dir_.filePath("big.sgy");
    segy::SyntheticSpec spec;
    spec.inlines = 750;
    spec.crosslines = 800;
    spec.samples = 1;
    spec.format = segy::SampleFormat::Int8;
    segy::writeSyntheticSurvey(big.toStdString(), spec);
    const auto removeBig = qScopeGuard([&big] { QFile::remove(big); });

    app::MainWindow window;
    window.show();
    app::CreateWorkAreaDialog* dialog = window.createWorkArea();
    // Shown and painted first: the times below are the scan's, not the first paint's.
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(QTest::qWaitForWindowExposed(dialog));
    QTest::qWait(50);
    QSignalSpy scanned(dialog, &app::CreateWorkAreaDialog::scanFinished);
    dialog->setSource(big);
    QVERIFY(dialog->scanning());
    QVERIFY(dialog->cancelScanButton()->isEnabled());
    QElapsedTimer clock;
    clock.start();
    QTest::mouseClick(dialog->cancelScanButton(), Qt::LeftButton);
    QVERIFY(scanned.wait(kWait));
    const qint64 cancelledMs = clock.elapsed();
    QCOMPARE(scanned.front().front().toBool(), false);
    QVERIFY(dialog->lastScan().cancelled);
    QVERIFY(dialog->lastScan().file == nullptr);
    QVERIFY2(dialog->statusText().contains("cancelled"), qPrintable(dialog->statusText()));
    QVERIFY(findBox(dialog, app::kErrorBoxName) == nullptr);  // a cancel is no error
    QVERIFY(!dialog->convertButton()->isEnabled());
    QVERIFY(!dialog->cancelScanButton()->isEnabled());
    QVERIFY(dialog->isVisible());
    // The headers of the file, opened before the scan, still show.
    QCOMPARE(window.headersPanel()->textView()->toPlainText().split('\n').size(), 40);

    // The whole scan, for comparison: the cancel came back in well under half of it (most of
    // that is the dialog repainting; the scan itself stops at its first report).
    scanned.clear();
    clock.restart();
    dialog->rescan();
    QVERIFY(scanned.wait(kWait));
    const qint64 wholeMs = clock.elapsed();
    QCOMPARE(scanned.front().front().toBool(), true);
    QCOMPARE(dialog->lastScan().geometry.traceCount, std::int64_t{750 * 800});
    QVERIFY2(
        cancelledMs * 2 < wholeMs,
        qPrintable(
            QString("cancelled after %1 ms, the whole scan %2 ms").arg(cancelledMs).arg(wholeMs)));

    // And the dialog carries on with another file.
    scanned.clear();
    dialog->setSource(survey_);
    QVERIFY(scanned.wait(kWait));
    QCOMPARE(scanned.front().front().toBool(), true);
    QVERIFY(dialog->convertButton()->isEnabled());
}

void AppTest::brokenSegyShowsErrorAndWindowStaysUsable() {
    const QString broken = dir_.filePath("broken.sgy");
    {
        QFile file(broken);
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write(QByteArray(3000, 'x'));  // shorter than the 3600 header bytes
    }
    QString expected;
    try {
        segy::SegyFile file(broken.toStdString());
    } catch (const segy::SegyError& e) {
        expected = QString::fromUtf8(e.what());  // what `seis scan` prints after "seis scan: "
    }
    QVERIFY(!expected.isEmpty());

    app::MainWindow window;
    window.show();
    app::CreateWorkAreaDialog* dialog = window.createWorkArea(broken);
    QSignalSpy scanned(dialog, &app::CreateWorkAreaDialog::scanFinished);
    QVERIFY(scanned.wait(kWait));
    QCOMPARE(scanned.front().front().toBool(), false);
    QMessageBox* box = findBox(dialog, app::kErrorBoxName);
    QVERIFY(box != nullptr);
    QCOMPARE(box->text(), expected);
    QVERIFY(!dialog->convertButton()->isEnabled());
    box->close();
    dialog->close();

    // The window carries on: a good work area opens.
    QSignalSpy opened(&window, &app::MainWindow::workAreaOpened);
    window.openWorkArea(workArea_);
    QVERIFY(opened.wait(kWait));
    QVERIFY(window.scene() != nullptr);

    // And a folder that is no work area is an error with the work area layer's message.
    QSignalSpy failed(&window, &app::MainWindow::openFailed);
    window.openWorkArea(dir_.filePath("nowhere"));
    QVERIFY(failed.wait(kWait));
    QVERIFY(findBox(&window, app::kErrorBoxName) != nullptr);
    QVERIFY(failed.front().front().toString().contains("nowhere"));
    QVERIFY(window.scene() != nullptr);  // the open work area stays
    findBox(&window, app::kErrorBoxName)->close();

    // A file cut short after its headers: the error names the trace, the headers still show.
    const QString cut = dir_.filePath("cut.sgy");
    {
        QFile source(survey_);
        QVERIFY(source.open(QIODevice::ReadOnly));
        QFile file(cut);
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write(source.read(3600 + 100));
    }
    QString cutMessage;
    try {
        segy::SegyFile file(cut.toStdString());
    } catch (const segy::SegyError& e) {
        cutMessage = QString::fromUtf8(e.what());
    }
    QVERIFY(!cutMessage.isEmpty());
    app::CreateWorkAreaDialog* second = window.createWorkArea(cut);
    QSignalSpy scannedCut(second, &app::CreateWorkAreaDialog::scanFinished);
    QVERIFY(scannedCut.wait(kWait));
    QCOMPARE(findBox(second, app::kErrorBoxName)->text(), cutMessage);
    QCOMPARE(window.headersPanel()->textView()->toPlainText().split('\n').size(), 40);
    QVERIFY(window.headersPanel()->textView()->toPlainText().startsWith("C 1"));
}

namespace {

QColor backgroundOf(vtkRenderer* renderer) {
    double rgb[3];
    renderer->GetBackground(rgb);
    return QColor::fromRgbF(rgb[0], rgb[1], rgb[2]);
}

bool near(const QColor& a, const QColor& b, int tolerance) {
    return std::abs(a.red() - b.red()) <= tolerance &&
           std::abs(a.green() - b.green()) <= tolerance &&
           std::abs(a.blue() - b.blue()) <= tolerance;
}

// Where a world point lands in a grabbed image (rows from the top).
QPoint onScreen(vtkRenderer* renderer, const std::array<double, 3>& world, const QImage& image) {
    renderer->SetWorldPoint(world[0], world[1], world[2], 1.0);
    renderer->WorldToDisplay();
    const double* display = renderer->GetDisplayPoint();
    return {static_cast<int>(std::lround(display[0])),
            image.height() - 1 - static_cast<int>(std::lround(display[1]))};
}

}  // namespace

void AppTest::screenshotShowsSlicesAndVolume() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    scene::Scene* scene = window->scene();
    app::SceneView3D* view = window->view3d();
    vtkRenderer* renderer = scene->renderer();
    const scene::SurveyFrame& frame = scene->frame();
    const volume::Volume& volume = window->workArea()->volume;
    const QColor background = backgroundOf(renderer);

    // 1. The time slice alone, seen from above: each trace's colour where the trace is.
    const auto time = scene->primarySlice(scene::SliceAxis::TimeSlice);
    QVERIFY(time.has_value());
    for (const scene::SliceId id : scene->slices()) {
        scene->setSliceVisible(id, id == *time);
    }
    for (QDockWidget* dock : window->findChildren<QDockWidget*>()) {
        dock->hide();  // the view gets the whole window
    }
    QTRY_VERIFY(view->width() > 800);
    scene->setVolumeVisible(false);
    scene->viewAlong(scene::SliceAxis::TimeSlice);
    view->renderNow();
    QImage shot = view->grabFramebuffer();
    // Zoom until the slice fills most of the view: a trace is then several pixels wide.
    const QPoint first = onScreen(renderer, frame.worldOf(0, 0, 0), shot);
    const QPoint last = onScreen(
        renderer, frame.worldOf(0, frame.crosslines.count - 1, frame.inlines.count - 1), shot);
    const double zoom = 0.8 * std::min(shot.width() / (std::abs(last.x() - first.x()) + 1.0),
                                       shot.height() / (std::abs(last.y() - first.y()) + 1.0));
    renderer->GetActiveCamera()->Zoom(zoom);
    view->renderNow();
    shot = view->grabFramebuffer();
    QVERIFY(!shot.isNull());
    const render::ColorFunction colors = scene::colorFunction(scene->sliceColorMap(*time));
    const std::int64_t sample = scene->sliceIndex(*time);
    int matched = 0;
    int total = 0;
    QString firstMismatch;
    for (std::int64_t il = 2; il < frame.inlines.count - 2; il += 3) {
        for (std::int64_t xl = 2; xl < frame.crosslines.count - 2; xl += 3) {
            const QPoint at = onScreen(renderer, frame.worldOf(sample, xl, il), shot);
            QVERIFY(shot.rect().contains(at));
            const render::Rgb c = colors.evaluate(volume.at(sample, xl, il));
            const QColor expected = QColor::fromRgbF(c.r, c.g, c.b);
            ++total;
            if (near(shot.pixelColor(at), expected, 40)) {
                ++matched;
            } else if (firstMismatch.isEmpty()) {
                firstMismatch =
                    QString("inline index %1, crossline index %2 at (%3, %4): %5, expected %6")
                        .arg(il)
                        .arg(xl)
                        .arg(at.x())
                        .arg(at.y())
                        .arg(shot.pixelColor(at).name(), expected.name());
            }
        }
    }
    QVERIFY2(matched >= total * 9 / 10, qPrintable(QString("%1 of %2 traces in their colour; %3")
                                                       .arg(matched)
                                                       .arg(total)
                                                       .arg(firstMismatch)));
    QVERIFY(near(shot.pixelColor(1, 1), background, 2));

    // 2. The volume alone, everything opaque, obliquely: inside the outline of the volume's box
    // something is drawn, well outside it nothing (the north arrow and the colour bar, which the
    // window shows in the corners, taken off).
    scene->setNorthArrowVisible(false);
    scene->setColorBarVisible(false);
    scene->setSliceVisible(*time, false);
    scene->setVolumeVisible(true);
    scene->setTransferPreset(*scene::builtInPreset("opaque"));
    scene->resetCamera();
    view->renderNow();
    shot = view->grabFramebuffer();
    QRect outline;
    const double corners[2][3] = {{0, 0, 0},
                                  {static_cast<double>(frame.samples.count - 1),
                                   static_cast<double>(frame.crosslines.count - 1),
                                   static_cast<double>(frame.inlines.count - 1)}};
    for (int corner = 0; corner < 8; ++corner) {
        const QPoint p =
            onScreen(renderer,
                     frame.worldOf(corners[corner & 1][0], corners[(corner >> 1) & 1][1],
                                   corners[(corner >> 2) & 1][2]),
                     shot);
        outline = outline.isNull() ? QRect(p, QSize(1, 1)) : outline.united(QRect(p, QSize(1, 1)));
    }
    const QPoint middle =
        onScreen(renderer,
                 frame.worldOf((frame.samples.count - 1) / 2.0, (frame.crosslines.count - 1) / 2.0,
                               (frame.inlines.count - 1) / 2.0),
                 shot);
    QVERIFY2(!near(shot.pixelColor(middle), background, 8),
             qPrintable(QString("nothing drawn at the volume's centre (%1, %2)")
                            .arg(middle.x())
                            .arg(middle.y())));
    const QRect outside = outline.adjusted(-4, -4, 4, 4);
    int strays = 0;
    for (int y = 0; y < shot.height(); y += 4) {
        for (int x = 0; x < shot.width(); x += 4) {
            if (!outside.contains(x, y) && !near(shot.pixelColor(x, y), background, 8)) {
                ++strays;
            }
        }
    }
    QCOMPARE(strays, 0);

    // 3. A transparent transfer function draws nothing at all.
    scene->setTransferPreset(*scene::builtInPreset("transparent"));
    view->renderNow();
    shot = view->grabFramebuffer();
    QVERIFY(near(shot.pixelColor(middle), background, 8));

    // 4. Every renderer of the Renderer menu draws the opaque volume there.
    scene->setTransferPreset(*scene::builtInPreset("opaque"));
    for (const scene::RendererKind kind :
         {scene::RendererKind::VtkFixed, scene::RendererKind::VtkGpu,
          scene::RendererKind::Improved}) {
        window->setRenderer(kind);
        QCOMPARE(scene->rendererKind(), kind);
        shot = view->grabFramebuffer();
        QVERIFY2(!near(shot.pixelColor(middle), background, 8), scene::rendererName(kind));
        QVERIFY2(near(shot.pixelColor(1, 1), background, 8), scene::rendererName(kind));
    }
}

namespace {

// A world point in the widget's coordinates (origin top left).
QPoint inWidget(vtkRenderer* renderer, const std::array<double, 3>& world, const QWidget* widget) {
    renderer->SetWorldPoint(world[0], world[1], world[2], 1.0);
    renderer->WorldToDisplay();
    const double* display = renderer->GetDisplayPoint();
    const double ratio = widget->devicePixelRatioF();
    return {static_cast<int>(std::lround(display[0] / ratio)),
            widget->height() - 1 - static_cast<int>(std::lround(display[1] / ratio))};
}

}  // namespace

void AppTest::draggingSliceMovesIt() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    scene::Scene* scene = window->scene();
    app::SceneView3D* view = window->view3d();
    const auto id = scene->primarySlice(scene::SliceAxis::InLine);
    QVERIFY(id.has_value());
    for (const scene::SliceId other : scene->slices()) {
        scene->setSliceVisible(other, other == *id);
    }
    scene->setVolumeVisible(false);
    view->renderNow();
    const scene::SurveyFrame& frame = scene->frame();
    const std::int64_t start = scene->sliceIndex(*id);
    const double sample = frame.samples.count / 2.0;
    const double crossline = frame.crosslines.count / 2.0;
    vtkRenderer* renderer = scene->renderer();
    const QPoint grabbed = inWidget(renderer, frame.worldOf(sample, crossline, start), view);
    // What is under the cursor: the slice's inline.
    QVERIFY2(
        view->describe(grabbed).startsWith(QString("inline %1,").arg(frame.inlineNumber(start))),
        qPrintable(view->describe(grabbed)));

    // A left drag that starts on the slice, no modifier: the slice follows the cursor along its
    // normal, and the camera stays.
    vtkCamera* camera = renderer->GetActiveCamera();
    double cameraBefore[3];
    camera->GetPosition(cameraBefore);
    const QPoint to = inWidget(renderer, frame.worldOf(sample, crossline, start - 5), view);
    QTest::mousePress(view, Qt::LeftButton, {}, grabbed);
    QMouseEvent move(QEvent::MouseMove, to, Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(view, &move);
    QTest::mouseRelease(view, Qt::LeftButton, {}, to);
    QCOMPARE(scene->sliceIndex(*id), start - 5);
    double cameraAfter[3];
    camera->GetPosition(cameraAfter);
    QCOMPARE(std::hypot(cameraAfter[0] - cameraBefore[0], cameraAfter[1] - cameraBefore[1],
                        cameraAfter[2] - cameraBefore[2]),
             0.0);
    // The spin box and the 2-D view follow.
    QCOMPARE(window->slicesPanel()->positionSpin(*id)->value(), frame.inlineNumber(start - 5));
    QCOMPARE(window->view2d()->index(), start - 5);

    // A left drag that starts off the slices rotates the camera and moves no slice.
    const QPoint empty(8, 8);
    QVERIFY2(view->describe(empty).isEmpty(), qPrintable(view->describe(empty)));
    QTest::mousePress(view, Qt::LeftButton, {}, empty);
    for (int step = 1; step <= 4; ++step) {
        QMouseEvent rotate(QEvent::MouseMove, empty + QPoint(15 * step, 10 * step), Qt::NoButton,
                           Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(view, &rotate);
    }
    QTest::mouseRelease(view, Qt::LeftButton, {}, empty + QPoint(60, 40));
    camera->GetPosition(cameraAfter);
    QVERIFY(std::hypot(cameraAfter[0] - cameraBefore[0], cameraAfter[1] - cameraBefore[1],
                       cameraAfter[2] - cameraBefore[2]) > 1e-3);
    QCOMPARE(scene->sliceIndex(*id), start - 5);
}

void AppTest::cameraDragRendersCoarseThenRefines() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    app::SceneView3D* view = window->view3d();
    vtkCamera* camera = window->scene()->renderer()->GetActiveCamera();
    double before[3];
    camera->GetPosition(before);
    QSignalSpy frames(view, &app::SceneView3D::frameRendered);
    // Off the slices (a press on one would drag it), near the view's corner.
    const QPoint pressed(12, 12);
    QVERIFY(view->describe(pressed).isEmpty());
    QTest::mousePress(view, Qt::LeftButton, {}, pressed);
    for (int step = 1; step <= 5; ++step) {
        QMouseEvent move(QEvent::MouseMove, pressed + QPoint(12 * step, 4 * step), Qt::NoButton,
                         Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(view, &move);
        QTest::qWait(30);
    }
    QTest::mouseRelease(view, Qt::LeftButton, {}, pressed + QPoint(60, 20));
    QTRY_VERIFY_WITH_TIMEOUT(!frames.isEmpty() && !frames.back().at(1).toBool(), kWait);
    double after[3];
    camera->GetPosition(after);
    QVERIFY(std::hypot(after[0] - before[0], after[1] - before[1], after[2] - before[2]) > 1e-3);
    int coarse = 0;
    for (const QList<QVariant>& frame : frames) {
        coarse += frame.at(1).toBool() ? 1 : 0;
    }
    QVERIFY2(coarse > 0, "no frame rendered at the interactive level of detail while rotating");
    QVERIFY(window->findChild<QLabel*>("frameTime")->text().contains("still frame"));
}

void AppTest::view2dZoomsAndTellsWhatIsUnderTheCursor() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    app::SliceView2D* view = window->view2d();
    view->resize(600, 400);
    const volume::Volume& volume = window->workArea()->volume;
    const scene::SurveyFrame frame = window->scene()->frame();
    const std::int64_t inlineIndex = view->index();
    // Pixel (crossline 7, sample 30) of the inline section.
    const QPointF at = view->widgetPosition({7.5, 30.5});
    // The lines, the time, the trace's map X/Y (its CDP X/Y, as the manifest's fit of them puts
    // it) and the value.
    const QString readout = view->describe(at);
    const QRegularExpressionMatch parts =
        QRegularExpression(
            "^inline (\\S+), crossline (\\S+), (\\S+) ms, X (\\S+) Y (\\S+): (\\S+)$")
            .match(readout);
    QVERIFY2(parts.hasMatch(), qPrintable(readout));
    QCOMPARE(parts.captured(1), QString::number(frame.inlineNumber(inlineIndex)));
    QCOMPARE(parts.captured(2), QString::number(frame.crosslineNumber(7)));
    QCOMPARE(parts.captured(3), QString::number(frame.timeMs(30)));
    const workarea::MapPoint trace = workarea::SurveyMap::of(window->workArea()->manifest)
                                         ->at(static_cast<double>(inlineIndex), 7.0);
    QVERIFY2(std::abs(parts.captured(4).toDouble() - trace.x) < 0.1, qPrintable(readout));
    QVERIFY2(std::abs(parts.captured(5).toDouble() - trace.y) < 0.1, qPrintable(readout));
    QCOMPARE(parts.captured(6), QString::number(volume.at(30, 7, inlineIndex), 'g', 5));
    // A rectangle dragged with the left button is what the view shows next.
    const QPoint from = view->widgetPosition({4.0, 10.0}).toPoint();
    const QPoint to = view->widgetPosition({12.0, 40.0}).toPoint();
    QTest::mousePress(view, Qt::LeftButton, {}, from);
    QMouseEvent move(QEvent::MouseMove, to, Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(view, &move);
    QTest::mouseRelease(view, Qt::LeftButton, {}, to);
    const QRectF visible = view->visibleRect();
    QVERIFY2(std::abs(visible.left() - 4.0) < 0.2 && std::abs(visible.right() - 12.0) < 0.2 &&
                 std::abs(visible.top() - 10.0) < 0.2 && std::abs(visible.bottom() - 40.0) < 0.2,
             qPrintable(QString("visible %1,%2 %3x%4")
                            .arg(visible.left())
                            .arg(visible.top())
                            .arg(visible.width())
                            .arg(visible.height())));
    // The same pixel still tells the same.
    QVERIFY(view->describe(view->widgetPosition({7.5, 30.5}))
                .contains(QString("crossline %1,").arg(frame.crosslineNumber(7))));
    view->showWholeSlice();
    QCOMPARE(view->visibleRect(), QRectF(0, 0, frame.crosslines.count, frame.samples.count));
}

void AppTest::exportWritesPngsOfChosenSize() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    // The north arrow and the colour bar keep their pixel sizes in a bigger export; the picture
    // compared here is the scene's.
    window->scene()->setNorthArrowVisible(false);
    window->scene()->setColorBarVisible(false);
    const QString png3d = dir_.filePath("view.png");
    const QString png2d = dir_.filePath("slice.png");
    window->export3d(png3d, {320, 200});
    window->export2d(png2d, {300, 240});
    QCOMPARE(QImage(png3d).size(), QSize(320, 200));
    // Larger than the view (rendered again at twice its size, then cut to 1.5 times): the same
    // picture, scaled back down it matches the view's frame, and the view is as it was.
    const QSize viewSize = window->view3d()->size();
    const QSize big(viewSize.width() * 3 / 2, viewSize.height() * 3 / 2);
    const QString pngBig = dir_.filePath("view-big.png");
    window->export3d(pngBig, big);
    const QImage bigImage(pngBig);
    QCOMPARE(bigImage.size(), big);
    const QImage small = window->view3d()->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    const QImage shrunk =
        bigImage.scaled(small.size(), Qt::IgnoreAspectRatio, Qt::SmoothTransformation)
            .convertToFormat(QImage::Format_RGB32);
    double difference = 0.0;
    for (int y = 0; y < small.height(); ++y) {
        for (int x = 0; x < small.width(); ++x) {
            const QRgb a = small.pixel(x, y);
            const QRgb b = shrunk.pixel(x, y);
            difference += std::abs(qRed(a) - qRed(b)) + std::abs(qGreen(a) - qGreen(b)) +
                          std::abs(qBlue(a) - qBlue(b));
        }
    }
    difference /= 3.0 * small.width() * small.height();
    QVERIFY2(difference < 12.0, qPrintable(QString("mean difference %1 of 255").arg(difference)));
    QCOMPARE(QImage(png2d).size(), QSize(300, 240));
}

void AppTest::settingsPersistBetweenRuns() {
    {
        const auto window = openWindow();
        QVERIFY(window != nullptr);
        window->transferEditor()->presetCombo()->setCurrentIndex(1);
        emit window->transferEditor()->presetCombo()->activated(1);
        window->transferEditor()->colorBar()->setStopColor(1, {0.0, 1.0, 0.0});  // a stop edited
        window->close();
    }
    const QString presetName = QString::fromStdString(scene::builtInPresets().at(1).name);
    QSettings settings;
    QCOMPARE(settings.value("workAreas/last").toString(), QFileInfo(workArea_).absoluteFilePath());
    app::MainWindow again;
    QCOMPARE(QString::fromStdString(again.transferEditor()->preset().name), presetName + "-edited");
    QCOMPARE(again.transferEditor()->preset().colorMap.at(1).color.g, 1.0);
    QCOMPARE(again.transferEditor()->preset().colorMap.at(1).color.r, 0.0);
    QCOMPARE(again.workAreaPanel()->recent().value(0), QFileInfo(workArea_).absoluteFilePath());
}

void AppTest::bigVolumeIsPreparedOffTheGuiThread() {
    // 200 x 200 x 400 samples (64 MB): the first frame's quantised copy and min-max grid take a
    // good part of a second. Not in the window's folder of work areas (other tests list it).
    const QString big = syntheticWorkArea("big", 200, 200, 400);
    QVERIFY(std::uint64_t{200} * 200 * 400 >= app::MainWindow::kPrepareInBackgroundSamples);

    app::MainWindow window;
    window.resize(1000, 700);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QSignalSpy opened(&window, &app::MainWindow::workAreaOpened);
    QSignalSpy shown(&window, &app::MainWindow::volumeShown);
    QSignalSpy cancelled(&window, &app::MainWindow::volumePreparationCancelled);
    auto* progress = window.findChild<QProgressBar*>("volumePreparationProgress");
    auto* cancel = window.findChild<QToolButton*>("cancelVolumePreparation");
    QVERIFY(progress != nullptr && cancel != nullptr);

    // Opened with the volume on: the volume is prepared in the background and drawn once it is
    // ready (whether the window answers meanwhile is checked below, where it cannot race).
    window.openPath(big);
    QVERIFY(opened.wait(kWait));
    scene::Scene* scene = window.scene();
    QVERIFY(scene != nullptr);
    if (window.preparingVolume()) {  // it may have finished already on a fast machine
        QVERIFY(!scene->volumeVisible());
        QVERIFY(progress->isVisible() && cancel->isVisible());
    }
    QTRY_COMPARE_WITH_TIMEOUT(shown.size(), 1, kWait);
    QVERIFY(scene->volumeVisible());
    QVERIFY(!window.preparingVolume());
    QVERIFY(!progress->isVisible());
    QCOMPARE(progress->value(), 100);
    QVERIFY(!scene->volumePreparation());  // nothing left for the first frame to build
    const auto* mapper =
        scene::ImprovedVolumeMapper::SafeDownCast(scene->volumeProp()->GetMapper());
    QVERIFY(mapper != nullptr);
    QVERIFY(mapper->GetLastImage().width > 0);  // the volume was drawn
    QVERIFY2(mapper->GetLastError().empty(), mapper->GetLastError().c_str());

    // The copy and the grid were kept in the work area's cache for the next time it opens.
    const std::filesystem::path cache = std::filesystem::path(big.toStdString()) / "cache";
    QTRY_VERIFY_WITH_TIMEOUT(std::filesystem::exists(cache / "quantized-16.bin"), kWait);
    QVERIFY(std::filesystem::exists(cache / "grid-16-bit-8.bin"));
    QTRY_VERIFY_WITH_TIMEOUT(!window.buildingSliceCopy(), kWait);  // nothing writes there now

    // Opened again (a new scene, nothing prepared) with no cache to read back (a file stands
    // where its folder would be) and the preparation cancelled at once: the volume stays off,
    // and the window carries on.
    std::filesystem::remove_all(cache);
    std::ofstream(cache) << "not a folder";
    opened.clear();
    window.openWorkArea(big);
    QVERIFY(opened.wait(kWait));
    scene = window.scene();
    QVERIFY(window.preparingVolume());
    QTest::mouseClick(cancel, Qt::LeftButton);
    QVERIFY(cancelled.wait(kWait));
    QVERIFY(!window.preparingVolume());
    QVERIFY(!scene->volumeVisible());
    QVERIFY(!window.slicesPanel()->volumeCheck()->isChecked());
    QVERIFY(!progress->isVisible());
    QCOMPARE(shown.size(), 1);
    QVERIFY(findBox(&window, app::kErrorBoxName) == nullptr);  // a cancel is no error
    const auto inlineSlice = scene->primarySlice(scene::SliceAxis::InLine);
    QVERIFY(inlineSlice.has_value());
    window.slicesPanel()->positionSlider(*inlineSlice)->setValue(7);
    QCOMPARE(scene->sliceIndex(*inlineSlice), std::int64_t{7});
    QVERIFY(scene->volumePreparation());  // nothing was kept half made
    // Switched on again while every worker thread is busy elsewhere, so that the preparation
    // cannot finish before the test lets it: the window answers (a timer fires, a slice moves)
    // while the volume waits, and the volume is drawn once the preparation has run.
    QThreadPool* pool = QThreadPool::globalInstance();
    QSemaphore started;
    QSemaphore release;
    const int workers = pool->maxThreadCount();
    for (int i = 0; i < workers; ++i) {
        pool->start([&started, &release] {
            started.release();
            release.acquire();
        });
    }
    auto releaseWorkers = qScopeGuard([&release, workers] { release.release(workers); });
    QVERIFY(started.tryAcquire(workers, kWait));
    window.slicesPanel()->volumeCheck()->setChecked(true);
    QVERIFY(window.preparingVolume());
    QVERIFY(!scene->volumeVisible());
    QVERIFY(progress->isVisible());
    bool timerFired = false;
    QTimer::singleShot(0, &window, [&timerFired] { timerFired = true; });
    QTRY_VERIFY_WITH_TIMEOUT(timerFired, kWait);
    window.slicesPanel()->positionSlider(*inlineSlice)->setValue(9);
    QCOMPARE(scene->sliceIndex(*inlineSlice), std::int64_t{9});
    QVERIFY(window.preparingVolume());
    QVERIFY(!scene->volumeVisible());
    QCOMPARE(shown.size(), 1);
    releaseWorkers.dismiss();
    release.release(workers);
    QVERIFY(shown.wait(kWait));
    QVERIFY(scene->volumeVisible());
    workarea::deleteWorkArea(big.toStdString());
}

void AppTest::krigedWorkAreaIsShownAsASurveyIs() {
    // In a folder of its own, so that the other tests' listing stays as it is.
    const QString folder = dir_.filePath("kriged-areas");
    QVERIFY(QDir().mkpath(folder));
    const QString path = QDir(folder).filePath("wells");
    writeKrigedWorkArea(path.toStdString());
    app::MainWindow window;
    window.resize(1000, 700);
    window.show();
    QSignalSpy opened(&window, &app::MainWindow::workAreaOpened);
    window.openPath(path);
    QVERIFY(opened.wait(kWait));
    scene::Scene* scene = window.scene();
    QVERIFY(scene != nullptr);
    QVERIFY(scene->frame().kriged);
    QVERIFY(findBox(&window, app::kErrorBoxName) == nullptr);
    // What it holds, and no SEG-Y headers.
    const QString info = window.workAreaPanel()->info()->text();
    QVERIFY2(info.contains("ordinary kriging") && info.contains("12 x 10 x 8") &&
                 info.contains("variance") && info.contains("2 shale"),
             qPrintable(info));
    auto* headersDock = window.findChild<QDockWidget*>("headersDock");
    QVERIFY(headersDock != nullptr);
    QVERIFY(headersDock->isHidden());
    QVERIFY(!headersDock->toggleViewAction()->isEnabled());
    // Slices in grid coordinates: the X section through the middle is at x = 500 + 6 * 25.
    const auto x = scene->primarySlice(scene::SliceAxis::InLine);
    QVERIFY(x.has_value());
    QDoubleSpinBox* spin = window.slicesPanel()->positionSpin(*x);
    QCOMPARE(spin->value(), 650.0);
    QCOMPARE(spin->suffix(), QString(" m"));
    spin->setValue(700.0);  // x index 8
    QCOMPARE(scene->sliceIndex(*x), std::int64_t{8});
    // The 2-D view: y across, z up (the top row is the highest z).
    app::SliceView2D* view = window.view2d();
    view->resize(600, 400);
    QCOMPARE(view->axis(), scene::SliceAxis::InLine);
    QCOMPARE(view->index(), std::int64_t{8});
    QCOMPARE(view->sliceImage().size(), QSize(kKy, kKz));
    QCOMPARE(
        view->describe(view->widgetPosition({3.5, 0.5})),
        QString("x 700.0 m, y 1060.0 m, z -50.0 m: %1").arg(krigedEstimate(8, 3, 7), 0, 'g', 5));
    QCOMPARE(view->describe(view->widgetPosition({3.5, kKz - 0.5})),
             QString("x 700.0 m, y 1060.0 m, z -400.0 m: 1"));
    // The estimate's range, unclipped, spans the transfer function; the clip is not offered.
    const scene::AmplitudeRange range = scene->amplitudeRange();
    QVERIFY(std::abs(range.low - 1.0) < 1e-6 && std::abs(range.high - 2.4) < 1e-6);
    QCOMPARE(window.transferEditor()->range().low, range.low);
    QCOMPARE(window.slicesPanel()->colorMapCombo(*x) != nullptr, true);
    QCOMPARE(scene->sliceColorMap(*x).range.high, range.high);
    // The array combo switches what is shown everywhere.
    QComboBox* arrays = window.slicesPanel()->arrayCombo();
    QVERIFY(arrays->isVisible());
    QCOMPARE(arrays->count(), 3);
    const int variance = arrays->findText("variance");
    arrays->setCurrentIndex(variance);
    emit arrays->activated(variance);
    QCOMPARE(scene->shownArray(), std::string("variance"));
    QCOMPARE(scene->amplitudeRange().low, 12.0);  // 10 + the first x index with a value
    QCOMPARE(scene->amplitudeRange().high, 21.0);
    QCOMPARE(window.transferEditor()->range().high, 21.0);
    QCOMPARE(scene->sliceColorMap(*x).range.high, 21.0);
    QVERIFY(view->describe(view->widgetPosition({3.5, 0.5})).endsWith(": 18"));
    const int codes = arrays->findText("rounded_code");
    arrays->setCurrentIndex(codes);
    emit arrays->activated(codes);
    QVERIFY(scene->categorical());
    QVERIFY(view->describe(view->widgetPosition({3.5, 0.5})).endsWith(": 2 shale"));
    // Nodes without an estimate are background in the 2-D view and say so.
    window.slicesPanel()->positionSpin(*x)->setValue(525.0);  // x index 1: all NaN
    QCOMPARE(view->index(), std::int64_t{1});
    QCOMPARE(qAlpha(view->sliceImage().pixel(3, 3)), 0);
    QVERIFY(view->describe(view->widgetPosition({3.5, 3.5})).endsWith("no estimate"));
    // It renders and exports as a survey does.
    window.showVolume(true);
    const QString png3d = dir_.filePath("kriged-3d.png");
    const QString png2d = dir_.filePath("kriged-2d.png");
    window.export3d(png3d, {320, 200});
    window.export2d(png2d, {300, 240});
    const QImage picture(png3d);
    QCOMPARE(picture.size(), QSize(320, 200));
    int lit = 0;
    for (int py = 0; py < picture.height(); ++py) {
        for (int px = 0; px < picture.width(); ++px) {
            lit += qGray(picture.pixel(px, py)) > 20;
        }
    }
    QVERIFY2(lit > 2000, qPrintable(QString("%1 lit pixels").arg(lit)));
    QCOMPARE(QImage(png2d).size(), QSize(300, 240));
    // A seismic work area brings its headers back.
    opened.clear();
    window.openPath(workArea_);
    QVERIFY(opened.wait(kWait));
    QVERIFY(!headersDock->isHidden());
    QVERIFY(headersDock->toggleViewAction()->isEnabled());
    QVERIFY(!window.slicesPanel()->arrayCombo()->isVisible());
}

// --- Wells ------------------------------------------------------------------------------------

namespace {

// Four real wells within 1.7 km of each other, each with eleven tops down to the basement.
const QStringList kNearWells = {"KerncoXX", "PACIFIC_STATESXX", "Roe3", "RoeXX"};

std::filesystem::path kimberlinaCsv() {
    return test::sharedData() / "borehole" / "subsurface_kim_ready.csv";
}

// The rows of the source per well: what the store keeps as that well's tops.
std::map<QString, QStringList> formationsPerWell(const std::filesystem::path& csv) {
    std::map<QString, QStringList> wells;
    QFile file(QString::fromStdString(csv.string()));
    if (!file.open(QIODevice::ReadOnly | QIODevice::Text)) {
        return wells;
    }
    const QStringList header = QString::fromUtf8(file.readLine()).trimmed().split(',');
    const int name = header.indexOf("name");
    const int formation = header.indexOf("formation");
    while (!file.atEnd()) {
        const QStringList fields = QString::fromUtf8(file.readLine()).trimmed().split(',');
        if (fields.size() == header.size()) {
            wells[fields[name]] << (fields[formation].isEmpty() ? QString(borehole::kBelowLastTop)
                                                                : fields[formation]);
        }
    }
    return wells;
}

// Golden images of the window: tests/app/golden/NAME.png, every channel within `tolerance`/255.
// SEISVIEW_UPDATE_GOLDEN=1 rewrites the golden. On failure NAME-actual.png and
// NAME-difference.png (x8) go to the build's tests/app/output, named in the message returned
// (empty on success).
QString compareWithGolden(const QImage& shot, const QString& name, int tolerance) {
    const QImage image = shot.convertToFormat(QImage::Format_RGB32);
    const QString golden = QDir(SEISVIEW_APP_GOLDEN).filePath(name + ".png");
    if (qEnvironmentVariable("SEISVIEW_UPDATE_GOLDEN") == "1") {
        QDir().mkpath(SEISVIEW_APP_GOLDEN);
        return image.save(golden, "PNG") ? QString() : "could not write " + golden;
    }
    QDir().mkpath(SEISVIEW_APP_TEST_OUTPUT);
    const QString actual = QDir(SEISVIEW_APP_TEST_OUTPUT).filePath(name + "-actual.png");
    const QImage expected = QImage(golden).convertToFormat(QImage::Format_RGB32);
    if (expected.isNull()) {
        image.save(actual, "PNG");
        return QString("no golden %1 (SEISVIEW_UPDATE_GOLDEN=1 makes it); the image is %2")
            .arg(golden, actual);
    }
    if (expected.size() != image.size()) {
        image.save(actual, "PNG");
        return QString("%1 is %2x%3, its golden %4x%5; the image is %6")
            .arg(name)
            .arg(image.width())
            .arg(image.height())
            .arg(expected.width())
            .arg(expected.height())
            .arg(actual);
    }
    QImage difference(image.size(), QImage::Format_RGB32);
    int largest = 0;
    int off = 0;
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
            const QRgb a = image.pixel(x, y);
            const QRgb b = expected.pixel(x, y);
            const int dr = std::abs(qRed(a) - qRed(b));
            const int dg = std::abs(qGreen(a) - qGreen(b));
            const int db = std::abs(qBlue(a) - qBlue(b));
            const int d = std::max({dr, dg, db});
            largest = std::max(largest, d);
            off += d > tolerance;
            difference.setPixel(
                x, y, qRgb(std::min(255, 8 * dr), std::min(255, 8 * dg), std::min(255, 8 * db)));
        }
    }
    if (largest <= tolerance) {
        return {};
    }
    image.save(actual, "PNG");
    const QString diff = QDir(SEISVIEW_APP_TEST_OUTPUT).filePath(name + "-difference.png");
    difference.save(diff, "PNG");
    return QString(
               "%1 differs from %2: largest channel difference %3/255 (tolerance %4), %5 "
               "pixels beyond; the image is %6, the difference %7")
        .arg(name, golden)
        .arg(largest)
        .arg(tolerance)
        .arg(off)
        .arg(actual, diff);
}

bool closeTo(const QColor& a, const QColor& b, int tolerance) {
    return std::abs(a.red() - b.red()) <= tolerance &&
           std::abs(a.green() - b.green()) <= tolerance &&
           std::abs(a.blue() - b.blue()) <= tolerance;
}

}  // namespace

QString AppTest::syntheticWorkArea(const QString& name, std::int64_t inlines,
                                   std::int64_t crosslines, std::int64_t samples) {
    segy::SyntheticSpec spec;
    spec.inlines = inlines;
    spec.crosslines = crosslines;
    spec.samples = samples;
    spec.format = segy::SampleFormat::Int16;
    const QString source = dir_.filePath(name + "-volume.sgy");
    const QString area = dir_.filePath(name + "-areas/" + name);
    QDir().mkpath(dir_.filePath(name + "-areas"));
    segy::writeSyntheticSurvey(source.toStdString(), spec);
    workarea::convertToWorkArea(source.toStdString(), area.toStdString());
    QFile::remove(source);
    return area;
}

QString AppTest::kimberlinaStore() {
    if (!store_.isEmpty()) {
        return store_;
    }
    const QString path = dir_.filePath("kimberlina.sqlite");
    const auto store = wells::WellStore::open(path.toStdString());
    store->import(wells::readImportSource(kimberlinaCsv().string()));
    store_ = path;
    return store_;
}

QString AppTest::krigedFromWells(const QStringList& wellNames, const QString& name,
                                 const std::array<std::int64_t, 3>& counts) {
    const auto store = wells::WellStore::openExisting(kimberlinaStore().toStdString());
    std::vector<std::string> names;
    for (const QString& well : wellNames) {
        names.push_back(well.toStdString());
    }
    borehole::ReadOptions read;
    read.spacing = 100.0;
    const borehole::SampleSet set = borehole::sampleTops(store->topsTable(names), read);
    borehole::KrigeOptions options;
    borehole::GriddingOptions& g = options.gridding;
    g.estimator.method = borehole::Method::Indicator;
    g.estimator.variogram =
        borehole::Variogram({{borehole::ModelType::Spherical, 0.25, 1500.0, {}}});
    g.estimator.search.neighbours = 16;
    g.grid.count = counts;
    g.grid.first = {HUGE_VAL, HUGE_VAL, HUGE_VAL};
    g.grid.last = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (const borehole::Sample& s : set.samples) {
        const double p[3] = {s.x, s.y, s.z};
        for (int a = 0; a < 3; ++a) {
            g.grid.first[a] = std::min(g.grid.first[a], p[a]);
            g.grid.last[a] = std::max(g.grid.last[a], p[a]);
        }
    }
    const QString folder = dir_.filePath("well-areas");
    QDir().mkpath(folder);
    const QString path = QDir(folder).filePath(name);
    borehole::krigeToWorkArea(set, path.toStdString(), options);
    return path;
}

void AppTest::wellsPanelListsTheStoresWells() {
    if (!std::filesystem::exists(kimberlinaCsv())) {
        QSKIP(
            qPrintable("shared data missing: " + QString::fromStdString(kimberlinaCsv().string())));
    }
    const std::map<QString, QStringList> source = formationsPerWell(kimberlinaCsv());
    QCOMPARE(source.size(), std::size_t{69});
    const QString store = kimberlinaStore();
    app::MainWindow window;
    window.resize(1000, 700);
    window.show();
    QVERIFY(window.openWellStore(store));
    app::WellsPanel* panel = window.wellsPanel();
    QVERIFY(panel->isVisible());
    QVERIFY(panel->storeLabel()->text().contains("69 wells"));
    QCOMPARE(panel->locationEdit()->text(), store);
    // Every well, with as many tops as the source has rows for it.
    QStandardItemModel* model = panel->wellModel();
    QCOMPARE(model->rowCount(), 69);
    for (int row = 0; row < model->rowCount(); ++row) {
        const QString name = model->item(row, app::WellsPanel::NameColumn)->text();
        QVERIFY2(source.count(name) == 1, qPrintable(name));
        QCOMPARE(model->item(row, app::WellsPanel::TopsColumn)->text().toInt(),
                 static_cast<int>(source.at(name).size()));
        QCOMPARE(model->item(row, app::WellsPanel::ShowColumn)->checkState(), Qt::Unchecked);
        QCOMPARE(model->item(row, app::WellsPanel::KrigeColumn)->checkState(), Qt::Checked);
    }
    QCOMPARE(model->item(0, app::WellsPanel::NameColumn)->text() <
                 model->item(1, app::WellsPanel::NameColumn)->text(),
             true);  // by name
    // The first well: x, y as the source gives them.
    const int kcl12 = panel->wellNames().indexOf("KCL12");
    QVERIFY(kcl12 >= 0);
    QCOMPARE(model->item(kcl12, app::WellsPanel::XColumn)->text(), QString("303412.0"));
    QCOMPARE(model->item(kcl12, app::WellsPanel::YColumn)->text(), QString("3913997.0"));
    QVERIFY(model->item(kcl12, app::WellsPanel::FormationsColumn)->text().startsWith("topo, "));

    // Selecting a well lists its tops beneath: formation, top, base, in the store's colours.
    QSignalSpy selected(panel, &app::WellsPanel::wellSelected);
    panel->selectWell("KCL12");
    QCOMPARE(selected.size(), 1);
    QCOMPARE(selected.front().front().toString(), QString("KCL12"));
    QTableWidget* tops = panel->topsTable();
    QCOMPARE(tops->rowCount(), source.at("KCL12").size());
    QStringList formations;
    for (int row = 0; row < tops->rowCount(); ++row) {
        formations << tops->item(row, 1)->text();
        const QColor swatch = tops->item(row, 0)->background().color();
        QCOMPARE(swatch, panel->formationColours().at(tops->item(row, 1)->text().toStdString()));
    }
    QCOMPARE(formations, source.at("KCL12"));
    QCOMPARE(tops->item(0, 2)->text(), QString("0.0"));
    QCOMPARE(tops->item(1, 2)->text(), QString("1035.6"));  // etchegoin
    QCOMPARE(tops->item(1, 3)->text(), QString("1652.2"));
    QVERIFY(window.findChild<QLabel*>("wellInfo")->text().contains("collar 108.7"));
    // The column beside the 2-D view shows it too (no work area is open: its own depth range).
    QVERIFY(!window.wellColumn()->isHidden());
    QCOMPARE(window.wellColumn()->wellName(), QString("KCL12"));

    // Select all and none.
    panel->setAllToKrige(false);
    QVERIFY(panel->wellsToKrige().isEmpty());
    QVERIFY(!panel->krigeButton()->isEnabled());
    QTest::mouseClick(panel->findChild<QToolButton*>("krigeAllButton"), Qt::LeftButton);
    QCOMPARE(panel->wellsToKrige().size(), 69);
    QVERIFY(panel->krigeButton()->isEnabled());
    QSignalSpy shown(panel, &app::WellsPanel::shownChanged);
    QTest::mouseClick(panel->findChild<QToolButton*>("showAllButton"), Qt::LeftButton);
    QCOMPARE(panel->shownWells().size(), 69);
    QCOMPARE(shown.size(), 1);  // one change for all
    panel->setShown("KCL12", false);
    QCOMPARE(panel->shownWells().size(), 68);
    QCOMPARE(shown.size(), 2);

    // A file that is no store: the error in a box, the store open before stays.
    const QString bad = dir_.filePath("not-a-store.sqlite");
    {
        QFile file(bad);
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write("name,x,y\nthis is no database\n");
    }
    QVERIFY(!window.openWellStore(bad));
    QMessageBox* box = findBox(panel, app::kErrorBoxName);
    QVERIFY(box != nullptr);
    QVERIFY2(box->text().contains("not-a-store.sqlite"), qPrintable(box->text()));
    box->close();
    QCOMPARE(model->rowCount(), 69);
    QCOMPARE(panel->location(), store);
    // A store that does not exist is not made.
    QVERIFY(!window.openWellStore(dir_.filePath("missing.sqlite")));
    QVERIFY(!QFileInfo::exists(dir_.filePath("missing.sqlite")));
    findBox(panel, app::kErrorBoxName)->close();

    // The store is remembered, and offered again in the next window.
    window.close();
    QCOMPARE(QSettings().value("wells/store").toString(), store);
    app::MainWindow again;
    QCOMPARE(again.wellsPanel()->locationEdit()->text(), store);
}

void AppTest::wellTubesAndLegendMatchGolden() {
    if (!std::filesystem::exists(kimberlinaCsv())) {
        QSKIP(
            qPrintable("shared data missing: " + QString::fromStdString(kimberlinaCsv().string())));
    }
    const QString area = krigedFromWells(kNearWells, "near-wells", {8, 6, 10});
    app::MainWindow window;
    window.resize(1100, 760);
    window.show();
    QSignalSpy opened(&window, &app::MainWindow::workAreaOpened);
    window.openPath(area);
    QVERIFY(opened.wait(kWait));
    QVERIFY(window.openWellStore(kimberlinaStore()));
    app::WellsPanel* panel = window.wellsPanel();
    QVERIFY(panel->showEnabled());
    scene::Scene* scene = window.scene();
    QVERIFY(scene != nullptr);
    QVERIFY(scene->categorical());
    QVERIFY(scene->wells().empty());

    // Checking Show draws the wells, in the store's colours, z = elevation - depth.
    app::SceneView3D* view = window.view3d();
    QSignalSpy rendered(view, &app::SceneView3D::frameRendered);
    for (const QString& name : kNearWells) {
        panel->setShown(name, true);
    }
    QVERIFY(rendered.size() >= kNearWells.size());
    QCOMPARE(scene->wells().size(), std::size_t(kNearWells.size()));
    QVERIFY(scene->wellsVisible());
    const scene::WellDisplay& roe = scene->wells()[2];
    QCOMPARE(QString::fromStdString(roe.name), QString("Roe3"));
    const wells::WellRecord* record = panel->record("Roe3");
    QVERIFY(record != nullptr);
    QCOMPARE(roe.collarZ, *record->header.elevation);
    QCOMPARE(roe.intervals.size(), record->tops.size());
    // The tubes take the legend's colours, which a work area kriged from the store keeps from it.
    const std::map<std::string, QColor> colours = window.wellColours();
    const std::vector<workarea::Formation>& formations = window.workArea()->manifest.formations;
    const std::vector<render::Rgb> legend = scene::formationColors(formations);
    QCOMPARE(legend.size(), formations.size());
    for (std::size_t i = 0; i < formations.size(); ++i) {
        const QColor store = panel->formationColours().at(formations[i].name);
        QCOMPARE(colours.at(formations[i].name), store);
        QVERIFY(closeTo(QColor::fromRgbF(legend[i].r, legend[i].g, legend[i].b), store, 1));
    }
    for (std::size_t i = 0; i < roe.intervals.size(); ++i) {
        QCOMPARE(roe.intervals[i].topZ, *record->header.elevation - record->tops[i].top);
        const QColor colour = colours.at(record->tops[i].formation);
        QCOMPARE(QColor(roe.intervals[i].colour[0], roe.intervals[i].colour[1],
                        roe.intervals[i].colour[2]),
                 colour);
    }
    // Unchecking one takes it out again.
    rendered.clear();
    panel->setShown("KerncoXX", false);
    QCOMPARE(scene->wells().size(), std::size_t(kNearWells.size() - 1));
    QVERIFY(!rendered.isEmpty());
    panel->setShown("KerncoXX", true);

    // The picture: the bottom z slice as a floor, the tubes and their names, the legend; the
    // view at a fixed size so that the golden does not depend on the window's layout.
    for (const scene::SliceId id : scene->slices()) {
        scene->setSliceVisible(id, scene->sliceAxis(id) == scene::SliceAxis::TimeSlice);
        if (scene->sliceAxis(id) == scene::SliceAxis::TimeSlice) {
            scene->setSliceIndex(id, 0);
        }
    }
    window.showVolume(false);
    view->setFixedSize(640, 400);
    QTRY_COMPARE(view->size(), QSize(640, 400));
    scene->resetCamera();
    view->renderNow();
    const QImage shot = view->grabFramebuffer();
    QCOMPARE(shot.size(), QSize(640, 400));
    const QString tubes = compareWithGolden(shot, "well-tubes", 8);
    QVERIFY2(tubes.isEmpty(), qPrintable(tubes));

    // The wells panel on its own at a fixed size: the list with its checks, a well's tops with
    // their colour swatches.
    // Opened by a relative path, so that the picture holds no temporary folder's name.
    app::WellsPanel alone;
    alone.resize(540, 560);
    alone.show();
    const QString cwd = QDir::currentPath();
    const auto back = qScopeGuard([&cwd] { QDir::setCurrent(cwd); });
    QDir::setCurrent(QFileInfo(kimberlinaStore()).absolutePath());
    QVERIFY(alone.openStore(QFileInfo(kimberlinaStore()).fileName()));
    for (const QString& name : kNearWells) {
        alone.setShown(name, true);
    }
    alone.selectWell("Roe3");
    QVERIFY(QTest::qWaitForWindowExposed(&alone));
    const QString panelGolden = compareWithGolden(alone.grab().toImage(), "wells-panel", 8);
    QVERIFY2(panelGolden.isEmpty(), qPrintable(panelGolden));

    // A seismic work area on the map takes them too, at their map X/Y, where they lie over it:
    // these lie far from the synthetic survey (the status bar says so). Only a survey without
    // coordinates refuses them (the scene test WellScene.SurveysWithoutCoordinatesRefuseWells).
    opened.clear();
    window.openPath(workArea_);
    QVERIFY(opened.wait(kWait));
    QVERIFY(panel->showEnabled());
    QVERIFY(panel->wellModel()->item(0, app::WellsPanel::ShowColumn)->isEnabled());
    QVERIFY(window.scene()->wells().empty());
    QVERIFY(findBox(&window, app::kErrorBoxName) == nullptr);
    // Back in a kriged one, the wells checked are drawn again.
    opened.clear();
    window.openPath(area);
    QVERIFY(opened.wait(kWait));
    QVERIFY(panel->showEnabled());
    QCOMPARE(window.scene()->wells().size(), std::size_t(kNearWells.size()));
}

void AppTest::wellColumnShowsTheSelectedWell() {
    if (!std::filesystem::exists(kimberlinaCsv())) {
        QSKIP(
            qPrintable("shared data missing: " + QString::fromStdString(kimberlinaCsv().string())));
    }
    const QString area = krigedFromWells(kNearWells, "column-wells", {8, 6, 10});
    app::MainWindow window;
    window.resize(1100, 760);
    window.show();
    QSignalSpy opened(&window, &app::MainWindow::workAreaOpened);
    window.openPath(area);
    QVERIFY(opened.wait(kWait));
    QVERIFY(window.openWellStore(kimberlinaStore()));
    app::WellsPanel* panel = window.wellsPanel();
    app::WellColumnWidget* column = window.wellColumn();
    QVERIFY(column->isHidden());
    auto* tabs = window.findChild<QTabWidget*>("viewTabs");
    QVERIFY(tabs != nullptr);
    tabs->setCurrentWidget(window.findChild<QWidget*>("view2dPage"));
    panel->selectWell("RoeXX");
    QVERIFY(!column->isHidden());
    QCOMPARE(column->wellName(), QString("RoeXX"));

    // The column's rows are the well's tops, in order, in the store's colours.
    const wells::WellRecord* record = panel->record("RoeXX");
    QVERIFY(record != nullptr);
    QCOMPARE(column->rows().size(), record->tops.size());
    for (std::size_t i = 0; i < record->tops.size(); ++i) {
        QCOMPARE(column->rows()[i].formation, QString::fromStdString(record->tops[i].formation));
        QCOMPARE(column->rows()[i].top, record->tops[i].top);
        QCOMPARE(column->rows()[i].colour, window.wellColours().at(record->tops[i].formation));
        if (i > 0) {
            QVERIFY(column->rows()[i].top >= column->rows()[i - 1].top);
        }
    }

    // The 2-D view shows the x section through the well.
    app::SliceView2D* view = window.view2d();
    const scene::SurveyFrame& frame = window.scene()->frame();
    QCOMPARE(view->axis(), scene::SliceAxis::InLine);
    const auto expectedIndex = std::clamp<std::int64_t>(
        std::llround(frame.indexOf(scene::SliceAxis::InLine, record->header.x)), 0,
        frame.count(scene::SliceAxis::InLine) - 1);
    QCOMPARE(view->index(), expectedIndex);
    QCOMPARE(window.scene()->sliceIndex(*window.sliceIn2d()), expectedIndex);

    // Its z axis is the 2-D view's: an elevation stands at the same height in both.
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY(column->mapping().has_value());
    const workarea::GridAxis& z = window.workArea()->manifest.grid[2];
    const double rows = view->sliceImage().height();
    const double offset =
        column->mapTo(&window, QPoint(0, 0)).y() - view->mapTo(&window, QPoint(0, 0)).y();
    for (const double fraction : {0.1, 0.5, 0.9}) {
        const double elevation = z.first + fraction * z.step * (z.count - 1);
        const double c = rows - 0.5 - (elevation - z.first) / z.step;
        const double inView = view->widgetPosition({0.0, c}).y();
        QVERIFY2(std::abs(column->yOf(elevation) + offset - inView) < 1.0,
                 qPrintable(QString("z %1: %2 in the column, %3 in the view")
                                .arg(elevation)
                                .arg(column->yOf(elevation) + offset)
                                .arg(inView)));
    }
    // Zooming the 2-D view takes the column along.
    const auto before = *column->mapping();
    view->setVisibleRect(QRectF(0, 0, view->sliceImage().width(), rows / 2.0));
    QTRY_VERIFY(column->mapping() && !(*column->mapping() == before));

    // Painted: at each interval's mid-height its colour (or that of a later interval drawn over
    // it, where tops overlap), formations top to bottom.
    view->showWholeSlice();
    window.showWellInSection({});  // no well: the column goes
    QVERIFY(column->isHidden());
    panel->selectWell("Roe3");
    panel->selectWell("RoeXX");
    QTRY_VERIFY(column->mapping().has_value());
    const QImage painted = column->grab().toImage();
    const double middle = (column->barLeft() + column->barRight()) / 2.0;
    int checked = 0;
    for (std::size_t i = 0; i < column->rows().size(); ++i) {
        const QRectF bar = column->barRect(i);
        const double plotBottom = column->height() - app::WellColumnWidget::kBottomMargin;
        if (bar.height() < 4.0 || bar.center().y() < app::WellColumnWidget::kTopMargin ||
            bar.center().y() > plotBottom) {
            continue;  // too thin to hit, or beyond the section's z range
        }
        const QPointF at(middle, bar.center().y());
        bool onLine = false;
        for (std::size_t j = 0; j < column->rows().size(); ++j) {
            const double y = column->yOf(*record->header.elevation - column->rows()[j].top);
            onLine = onLine || std::abs(y - at.y()) < 2.0;
        }
        if (onLine) {
            continue;
        }
        QColor expected;
        for (std::size_t j = 0; j < column->rows().size(); ++j) {
            if (column->barRect(j).contains(at)) {
                expected = column->rows()[j].colour;
            }
        }
        const QColor got = painted.pixelColor(at.toPoint());
        QVERIFY2(closeTo(got, expected, 2), qPrintable(QString("%1 at y %2: %3, expected %4")
                                                           .arg(column->rows()[i].formation)
                                                           .arg(at.y())
                                                           .arg(got.name(), expected.name())));
        ++checked;
    }
    QVERIFY2(checked >= 6, qPrintable(QString("%1 intervals checked").arg(checked)));
}

void AppTest::krigingFromWindowOpensTheResult() {
    if (!std::filesystem::exists(kimberlinaCsv())) {
        QSKIP(
            qPrintable("shared data missing: " + QString::fromStdString(kimberlinaCsv().string())));
    }
    const QString folder = dir_.filePath("krige-window");
    QVERIFY(QDir().mkpath(folder));
    app::MainWindow window;
    window.resize(1000, 700);
    window.show();
    QVERIFY(window.openWellStore(kimberlinaStore()));
    app::WellsPanel* panel = window.wellsPanel();
    panel->setAllToKrige(false);
    for (const QString& name : kNearWells) {
        panel->setToKrige(name, true);
    }
    panel->setShown("Roe3", true);
    panel->setShown("RoeXX", true);
    QPointer<app::KrigeDialog> dialog = window.krige();
    QVERIFY(dialog != nullptr);
    QCOMPARE(dialog->wells(), kNearWells);
    // seis krige's defaults for formation tops: indicator kriging, the bounds the samples' box.
    QCOMPARE(dialog->input(), app::KrigeDialog::Input::FormationTops);
    QCOMPARE(dialog->method(), borehole::Method::Indicator);
    dialog->setSpacing(100.0);
    const borehole::SampleSet samples = dialog->samples();
    QVERIFY(samples.categorical());
    double zLow = HUGE_VAL, zHigh = -HUGE_VAL;
    for (const borehole::Sample& s : samples.samples) {
        zLow = std::min(zLow, s.z);
        zHigh = std::max(zHigh, s.z);
    }
    QCOMPARE(dialog->grid().first[2], std::round(zLow * 10.0) / 10.0);
    QCOMPARE(dialog->grid().last[2], std::round(zHigh * 10.0) / 10.0);
    dialog->setGridCounts({6, 5, 8});
    const QString target = QDir(folder).filePath("from-window");
    dialog->setTarget(target);
    QSignalSpy ended(dialog.data(), &app::KrigeDialog::krigingEnded);
    QSignalSpy opened(&window, &app::MainWindow::workAreaOpened);
    QTest::mouseClick(dialog->runButton(), Qt::LeftButton);
    QVERIFY(dialog->running() || !ended.isEmpty());
    QVERIFY(ended.wait(kWait) || !ended.isEmpty());
    QCOMPARE(ended.front().at(0).toBool(), true);
    QVERIFY(opened.wait(kWait));
    // The result opens as a work area, its manifest listing the formations of the samples.
    QCOMPARE(QFileInfo(QString::fromStdString(window.workArea()->path)), QFileInfo(target));
    const workarea::Manifest& m = window.workArea()->manifest;
    QCOMPARE(m.kind, workarea::WorkAreaKind::Kriged);
    QCOMPARE(m.dims(), (std::array<std::int64_t, 3>{6, 5, 8}));
    QCOMPARE(m.formations.size(), samples.formations.size());
    QVERIFY(m.formations.size() >= 10);
    for (std::size_t i = 0; i < m.formations.size(); ++i) {
        QCOMPARE(m.formations[i].name, samples.formations[i].name);
        QCOMPARE(m.formations[i].code, samples.formations[i].code);
    }
    QVERIFY2(QString::fromStdString(m.krigingJson).contains("\"command\":\"seisview\"") &&
                 QString::fromStdString(m.krigingJson).contains("PACIFIC_STATESXX"),
             m.krigingJson.c_str());
    QVERIFY(window.scene()->categorical());
    // The wells checked Show are drawn in it.
    QCOMPARE(window.scene()->wells().size(), std::size_t{2});
    QVERIFY(findBox(&window, app::kErrorBoxName) == nullptr);
    QTRY_VERIFY(dialog.isNull());  // closed on success, as the conversion dialog is
}

void AppTest::cancelledKrigingLeavesNothing() {
    if (!std::filesystem::exists(kimberlinaCsv())) {
        QSKIP(
            qPrintable("shared data missing: " + QString::fromStdString(kimberlinaCsv().string())));
    }
    const QString folder = dir_.filePath("krige-cancel");
    QVERIFY(QDir().mkpath(folder));
    app::MainWindow window;
    window.show();
    QVERIFY(window.openWellStore(kimberlinaStore()));
    app::KrigeDialog* dialog = window.krige();  // every well: a few seconds of kriging
    QVERIFY(dialog != nullptr);
    QCOMPARE(dialog->wells().size(), 69);
    dialog->setGridCounts({100, 100, 60});
    const QString target = QDir(folder).filePath("cancelled");
    dialog->setTarget(target);
    QSignalSpy ended(dialog, &app::KrigeDialog::krigingEnded);
    dialog->run();
    QVERIFY(dialog->running());
    QVERIFY(dialog->cancelButton()->isEnabled());
    QVERIFY(!dialog->runButton()->isEnabled());
    QTest::mouseClick(dialog->cancelButton(), Qt::LeftButton);
    QVERIFY(ended.wait(kWait));
    QCOMPARE(ended.front().at(0).toBool(), false);
    QCOMPARE(ended.front().at(1).toBool(), true);
    QVERIFY(!QFileInfo::exists(target));
    // No hidden partial folder either.
    QCOMPARE(QDir(folder).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot),
             QStringList{});
    QVERIFY(dialog->isVisible());  // the user can try again
    QVERIFY(dialog->runButton()->isEnabled());
    QVERIFY2(dialog->statusText().contains("Cancelled"), qPrintable(dialog->statusText()));
    QVERIFY(findBox(dialog, app::kErrorBoxName) == nullptr);
    QVERIFY(window.workArea() == nullptr);
}

namespace {

// gstat's fit criterion, sum N/h^2 (gamma_model - gamma)^2.
double weightedSquares(const std::vector<borehole::VariogramBin>& bins,
                       const borehole::Variogram& model) {
    double sum = 0.0;
    for (const borehole::VariogramBin& b : bins) {
        if (b.distance > 0.0) {
            const double r = model.semivarianceAt(b.distance) - b.semivariance;
            sum += static_cast<double>(b.pairs) / (b.distance * b.distance) * r * r;
        }
    }
    return sum;
}

// Whether a colour close to `colour` is within a pixel of `at`.
bool colourNear(const QImage& image, const QPointF& at, const QColor& colour, int tolerance) {
    for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
            const QPoint p(static_cast<int>(std::floor(at.x())) + dx,
                           static_cast<int>(std::floor(at.y())) + dy);
            if (image.rect().contains(p) && closeTo(image.pixelColor(p), colour, tolerance)) {
                return true;
            }
        }
    }
    return false;
}

}  // namespace

void AppTest::variogramPlotShowsFit() {
    if (!std::filesystem::exists(kimberlinaCsv())) {
        QSKIP(
            qPrintable("shared data missing: " + QString::fromStdString(kimberlinaCsv().string())));
    }
    const auto store = std::shared_ptr<wells::WellStore>(
        wells::WellStore::openExisting(kimberlinaStore().toStdString()));
    app::KrigeDialog dialog(store, kNearWells);
    dialog.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dialog));
    app::VariogramPlot* plot = dialog.plot();
    const std::vector<borehole::VariogramBin>& bins = dialog.experimental();
    QVERIFY(bins.size() >= 5);
    QCOMPARE(plot->experimental().size(), bins.size());
    // The defaults of seis krige: no nugget, the indicators' variance as the sill.
    QCOMPARE(dialog.nuggetSpin()->value(), 0.0);
    QVERIFY(dialog.sillSpin()->value() > 0.0 && dialog.sillSpin()->value() <= 0.25);
    QVERIFY(plot->model().has_value());

    // Every bin's dot, and the model's curve where it runs clear of them.
    const auto curveShown = [&](const QImage& image, int* checked) {
        int shown = 0;
        *checked = 0;
        for (int i = 10; i < app::VariogramPlot::kCurveSteps; i += 10) {
            const QPointF point = plot->curve()[i + 1];
            const QPointF at = plot->toWidget(point.x(), point.y());
            bool nearDot = false;
            for (const borehole::VariogramBin& b : bins) {
                const QPointF dot = plot->toWidget(b.distance, b.semivariance);
                nearDot = nearDot || QLineF(dot, at).length() < 10.0;
            }
            if (nearDot || !plot->plotArea().contains(at)) {
                continue;
            }
            ++*checked;
            shown += colourNear(image, at, app::VariogramPlot::curveColour(), 60);
        }
        return shown;
    };
    QImage shot = plot->grab().toImage();
    for (const borehole::VariogramBin& b : bins) {
        const QPointF at = plot->toWidget(b.distance, b.semivariance);
        QVERIFY2(closeTo(shot.pixelColor(at.toPoint()), app::VariogramPlot::pointColour(), 30),
                 qPrintable(QString("bin at %1: %2")
                                .arg(b.distance)
                                .arg(shot.pixelColor(at.toPoint()).name())));
    }
    int checked = 0;
    int shown = curveShown(shot, &checked);
    QVERIFY2(checked >= 5 && shown >= checked - 1,
             qPrintable(QString("curve at %1 of %2 points").arg(shown).arg(checked)));

    // A parameter changes the curve at once.
    const QVector<QPointF> before = plot->curve();
    const double range = dialog.rangeSpin()->value();
    dialog.rangeSpin()->setValue(range * 3.0);
    QCOMPARE(plot->model()->structures().back().range, dialog.rangeSpin()->value());
    QVERIFY(plot->curve()[20].y() < before[20].y());  // a longer range rises more slowly
    shot = plot->grab().toImage();
    shown = curveShown(shot, &checked);
    QVERIFY2(checked >= 5 && shown >= checked - 1,
             qPrintable(QString("new curve at %1 of %2 points").arg(shown).arg(checked)));
    const QPointF old = plot->toWidget(before[20].x(), before[20].y());
    const QPointF now = plot->toWidget(plot->curve()[20].x(), plot->curve()[20].y());
    QVERIFY(QLineF(old, now).length() > 4.0);
    QVERIFY(!colourNear(shot, old, app::VariogramPlot::curveColour(), 60));

    // Fit: the fields take the fitted model, which fits the bins no worse than the start.
    const double initial = weightedSquares(bins, dialog.variogram());
    QTest::mouseClick(dialog.fitButton(), Qt::LeftButton);
    QVERIFY2(dialog.statusText().startsWith("Fitted"), qPrintable(dialog.statusText()));
    const borehole::Variogram fitted = dialog.variogram();
    QCOMPARE(plot->model()->describe(), fitted.describe());
    QVERIFY(std::abs(dialog.rangeSpin()->value() - range * 3.0) > 1e-6);
    QVERIFY2(weightedSquares(bins, fitted) <= initial * 1.0001,
             qPrintable(QString("%1 after the fit, %2 before")
                            .arg(weightedSquares(bins, fitted))
                            .arg(initial)));
    // Another model type changes the curve too.
    const QVector<QPointF> sphere = plot->curve();
    dialog.modelCombo()->setCurrentIndex(dialog.modelCombo()->findText("exponential"));
    QVERIFY(plot->curve()[30].y() != sphere[30].y());
    // Inverse distance weighting has no variogram.
    dialog.methodCombo()->setCurrentIndex(
        dialog.methodCombo()->findData(static_cast<int>(borehole::Method::Idw)));
    QVERIFY(!plot->model().has_value());
}

void AppTest::sectionsFromTheMenus() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    scene::Scene* scene = window->scene();
    app::SectionTools* tools = window->sectionTools();
    const auto lastOfKind = [scene](scene::SliceKind kind) {
        std::optional<scene::SliceId> found;
        for (const scene::SliceId id : scene->slices()) {
            if (scene->sliceKind(id) == kind) {
                found = id;
            }
        }
        return found;
    };
    // An oblique plane: in the scene, in the slices panel, in the 2-D view, its handle on.
    window->findChild<QAction*>("actionAddPlane")->trigger();
    const auto plane = lastOfKind(scene::SliceKind::Plane);
    QVERIFY(plane.has_value());
    QVERIFY(window->slicesPanel()->colorMapCombo(*plane) != nullptr);
    QVERIFY(window->slicesPanel()->positionSpin(*plane) == nullptr);
    QCOMPARE(window->sliceIn2d(), plane);
    QVERIFY(!window->view2d()->showsAxisSlice());
    QCOMPARE(window->view2d()->section().columnCount(), scene->sliceSection(*plane).columnCount());
    QCOMPARE(window->view3d()->editedPlane(), plane);
    window->view3d()->renderNow();

    // Typed nodes make a random line; text that is not nodes, or a node off the survey, is
    // refused with a message.
    const scene::SliceId line = tools->addRandomLine("100,300 : 130,310 : 146,319");
    QCOMPARE(scene->randomLineNodes(line).size(), std::size_t{3});
    QCOMPARE(window->sliceIn2d(), line);
    QCOMPARE(window->view2d()->section().nodeColumns.size(), std::size_t{3});
    QVERIFY_EXCEPTION_THROWN(tools->addRandomLine("100,300:oops"), std::invalid_argument);
    QVERIFY_EXCEPTION_THROWN(tools->addRandomLine("100,300:200,310"), std::invalid_argument);

    // Drawn on the map: the 2-D view turns to a time slice; two clicks and Enter make a line.
    tools->drawRandomLineAction()->trigger();
    app::SliceView2D* view = window->view2d();
    QVERIFY(view->showsAxisSlice());
    QCOMPARE(view->axis(), scene::SliceAxis::TimeSlice);
    QVERIFY(view->nodePicking());
    // The map's columns are the inlines, its rows the crosslines as they lie on the ground: seis
    // synth's crosslines run clockwise from its inlines, so from the first one down.
    QVERIFY(scene->frame().mirrored());
    QTest::mouseClick(view, Qt::LeftButton, {}, view->widgetPosition({2.5, 3.5}).toPoint());
    QTest::mouseClick(view, Qt::LeftButton, {}, view->widgetPosition({20.5, 15.5}).toPoint());
    QTest::keyClick(view, Qt::Key_Return);
    QVERIFY(!view->nodePicking());
    const auto drawn = lastOfKind(scene::SliceKind::RandomLine);
    QVERIFY(drawn.has_value() && *drawn != line);
    const std::vector<scene::MapNode> expected = {{104.0, 303.0}, {140.0, 315.0}};
    QCOMPARE(scene->randomLineNodes(*drawn), expected);
    QCOMPARE(window->sliceIn2d(), drawn);
    window->view3d()->renderNow();

    // Removed from the panel, the plane takes its handle with it; the 2-D view shows another.
    emit window->slicesPanel()->showIn2d(*plane);
    window->view3d()->editPlane(plane);
    QToolButton* remove = nullptr;
    for (QToolButton* button : window->slicesPanel()
                                   ->colorMapCombo(*plane)
                                   ->parentWidget()
                                   ->findChildren<QToolButton*>()) {
        if (button->text() == "Remove") {
            remove = button;
        }
    }
    QVERIFY(remove != nullptr);
    QTest::mouseClick(remove, Qt::LeftButton);
    QVERIFY(!scene->hasSlice(*plane));
    QVERIFY(!window->view3d()->editedPlane().has_value());
    QVERIFY(window->sliceIn2d().has_value() && *window->sliceIn2d() != *plane);
    window->view3d()->renderNow();
}

void AppTest::clipFromTheMenus() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    scene::Scene* scene = window->scene();
    app::SectionTools* tools = window->sectionTools();
    app::SceneView3D* view = window->view3d();
    window->showVolume(true);
    tools->clipBoxAction()->trigger();
    QVERIFY(view->clipBoxHandle());
    scene->setVolumeBox(scene::IndexBox{{10, 40}, {4, 15}, {5, 18}});
    {
        // On the rotated survey the handle lies along the survey's lines: its corners are the
        // box's, and moved two inlines along their direction (as a drag of its face moves it) it
        // changes the inlines alone.
        view->setClipBoxHandle(true);
        auto* representation =
            vtkBoxRepresentation::SafeDownCast(view->clipBoxWidget()->GetRepresentation());
        QVERIFY(representation != nullptr);
        const scene::SurveyFrame& frame = scene->frame();
        vtkNew<vtkPolyData> box;
        representation->GetPolyData(box);
        const auto onEither = [](double v, double a, double b) {
            return std::abs(v - a) < 1e-6 || std::abs(v - b) < 1e-6;
        };
        for (vtkIdType k = 0; k < 8; ++k) {
            double w[3];
            box->GetPoint(k, w);
            const auto index = frame.indexOf({w[0], w[1], w[2]});
            QVERIFY(onEither(index[0], 10, 40) && onEither(index[1], 4, 15) &&
                    onEither(index[2], 5, 18));
        }
        vtkNew<vtkTransform> moved;
        representation->GetTransform(moved);
        moved->PostMultiply();
        const auto along = frame.inlineDirection();
        const double bins = 2.0 * frame.dataSpacing()[2];
        moved->Translate(bins * along[0], bins * along[1], bins * along[2]);
        representation->SetTransform(moved);
        view->clipBoxWidget()->InvokeEvent(vtkCommand::InteractionEvent);
        QVERIFY(scene->volumeBox().has_value());
        const scene::IndexBox shifted = *scene->volumeBox();
        QCOMPARE(shifted.inlines, (std::array<std::int64_t, 2>{7, 20}));
        QCOMPARE(shifted.crosslines, (std::array<std::int64_t, 2>{4, 15}));
        QCOMPARE(shifted.samples, (std::array<std::int64_t, 2>{10, 40}));
        scene->setVolumeBox(scene::IndexBox{{10, 40}, {4, 15}, {5, 18}});
    }
    tools->invertBoxAction()->trigger();
    QVERIFY(scene->volumeBoxInverted());
    tools->clipPlaneAction()->trigger();
    QVERIFY(view->clipPlaneHandle());
    QCOMPARE(scene->clipPlanes().size(), std::size_t{1});
    const std::array<double, 3> normal = scene->clipPlanes().front().normal;
    tools->flipClipPlaneAction()->trigger();
    QCOMPARE(scene->clipPlanes().front().normal[0], -normal[0]);
    QVERIFY(view->clipPlaneHandle());
    tools->clipSlicesAction()->trigger();
    QVERIFY(scene->slicesClipped());
    view->renderNow();
    const auto* mapper =
        scene::ImprovedVolumeMapper::SafeDownCast(scene->volumeProp()->GetMapper());
    QVERIFY(mapper != nullptr);
    QVERIFY2(mapper->GetLastError().empty(), mapper->GetLastError().c_str());
    // Off again: the plane goes, the box goes, the volume is whole.
    tools->clipPlaneAction()->trigger();
    QVERIFY(scene->clipPlanes().empty());
    QVERIFY(!view->clipPlaneHandle());
    tools->clipBoxAction()->trigger();
    QVERIFY(!scene->volumeBox().has_value());
    QVERIFY(!view->clipBoxHandle());
    view->renderNow();
}

void AppTest::exportFromTheWindow() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    scene::Scene* scene = window->scene();
    app::SectionTools* tools = window->sectionTools();
    QSignalSpy finished(tools, &app::SectionTools::exportFinished);
    const auto exported = [&](app::SectionTools::ExportWhat what, const QString& target) {
        const int before = finished.count();
        if (tools->exportData(what, target)) {
            finished.wait(kWait);
        }
        return finished.count() > before && finished.last().at(0).toBool();
    };
    // The clip box as SEG-Y: 10 inlines x 9 crosslines of 26 samples. Off, there is none.
    scene->setVolumeBox(scene::IndexBox{{5, 30}, {2, 10}, {3, 12}});
    QVERIFY(!exported(app::SectionTools::ExportWhat::ClipBox, dir_.filePath("off.sgy")));
    tools->clipBoxAction()->trigger();
    scene->setVolumeBox(scene::IndexBox{{5, 30}, {2, 10}, {3, 12}});
    const QString box = dir_.filePath("box.sgy");
    QVERIFY2(exported(app::SectionTools::ExportWhat::ClipBox, box),
             qPrintable(finished.last().at(1).toString()));
    const segy::SegyFile boxFile(box.toStdString());
    QCOMPARE(boxFile.traceCount(), std::int64_t{90});
    QCOMPARE(boxFile.samplesPerTrace(), std::int64_t{26});
    // Kept outside, the box is no sub-volume: refused, with the reason.
    scene->setVolumeBoxInverted(true);
    QVERIFY(!exported(app::SectionTools::ExportWhat::ClipBox, dir_.filePath("outside.sgy")));
    QVERIFY(finished.last().at(1).toString().contains("clip box"));
    QVERIFY(!QFileInfo::exists(dir_.filePath("outside.sgy")));
    scene->setVolumeBoxInverted(false);

    // The box between two inline slices (the others bound nothing) as a new work area.
    QVERIFY(!exported(app::SectionTools::ExportWhat::BoxBetweenSlices, dir_.filePath("none")));
    const scene::SliceId second = window->slicesPanel()->addSlice(scene::SliceAxis::InLine);
    scene->setSliceIndex(second, 4);
    const QString part = dir_.filePath("between");
    QVERIFY2(exported(app::SectionTools::ExportWhat::BoxBetweenSlices, part),
             qPrintable(finished.last().at(1).toString()));
    const volume::OpenWorkArea between = volume::openWorkArea(part.toStdString());
    const auto first = scene->sliceIndex(*scene->primarySlice(scene::SliceAxis::InLine));
    QCOMPARE(between.manifest.inlines.count, first - 4 + 1);
    QCOMPARE(between.manifest.inlines.first, scene->frame().inlines.first + 4 * 2);
    QCOMPARE(between.volume.at(7, 3, 0), scene->workArea().volume.at(7, 3, 4));

    // The random line as a 2-D SEG-Y line; as anything but SEG-Y it is refused.
    QVERIFY(!exported(app::SectionTools::ExportWhat::RandomLine, dir_.filePath("line.sgy")));
    tools->addRandomLine("100,300:146,319");
    QVERIFY(!exported(app::SectionTools::ExportWhat::RandomLine, dir_.filePath("line.vti")));
    QVERIFY(!QFileInfo::exists(dir_.filePath("line.vti")));
    const QString line = dir_.filePath("line.sgy");
    QVERIFY2(exported(app::SectionTools::ExportWhat::RandomLine, line),
             qPrintable(finished.last().at(1).toString()));
    const segy::SegyFile lineFile(line.toStdString());
    QCOMPARE(lineFile.traceCount(), std::int64_t{24});  // one per inline along the diagonal
    QCOMPARE(lineFile.samplesPerTrace(), std::int64_t{tinySpec().samples});
}

namespace {

std::optional<scene::SliceId> lastSliceOfKind(const scene::Scene* scene, scene::SliceKind kind) {
    std::optional<scene::SliceId> found;
    for (const scene::SliceId id : scene->slices()) {
        if (scene->sliceKind(id) == kind) {
            found = id;
        }
    }
    return found;
}

QString numbers(const double* v, int n) {
    QStringList parts;
    for (int i = 0; i < n; ++i) {
        parts << QString::number(std::abs(v[i]) < 1e-9 ? 0.0 : v[i], 'g', 6);
    }
    return parts.join(",");
}

// Each slice as the window shows it: kind and place, shown, opacity, colour map (the panel's
// choice), whether the 2-D view shows it.
QStringList slicesOf(const app::MainWindow& window) {
    const scene::Scene* scene = window.scene();
    const app::SlicesPanel* panel = window.slicesPanel();
    QStringList out;
    for (const scene::SliceId id : scene->slices()) {
        QString place;
        switch (scene->sliceKind(id)) {
            case scene::SliceKind::Axis:
                place = QString("%1 %2 (spin %3)")
                            .arg(scene::sliceAxisName(scene->sliceAxis(id)))
                            .arg(scene->slicePosition(id))
                            .arg(panel->positionSpin(id)->value());
                break;
            case scene::SliceKind::Plane: {
                const scene::SlicePlane plane = scene->slicePlane(id);
                place = "plane " + numbers(plane.point.data(), 3) + " " +
                        numbers(plane.normal.data(), 3);
                break;
            }
            case scene::SliceKind::RandomLine:
                place = "line";
                for (const scene::MapNode& node : scene->randomLineNodes(id)) {
                    place += " " + numbers(node.data(), 2);
                }
                break;
        }
        out << QString("%1 shown %2 opacity %3 map %4%5")
                   .arg(place)
                   .arg(scene->sliceVisible(id))
                   .arg(scene->sliceOpacity(id))
                   .arg(panel->followsVolumeColorMap(id) ? QString("volume")
                                                         : panel->colorMapCombo(id)->currentText())
                   .arg(window.sliceIn2d() == id ? " in 2-D" : "");
    }
    return out;
}

QString cameraOf(const scene::Scene* scene) {
    vtkCamera* camera = scene->renderer()->GetActiveCamera();
    return QString("from %1 at %2 up %3 angle %4 parallel %5")
        .arg(numbers(camera->GetPosition(), 3), numbers(camera->GetFocalPoint(), 3),
             numbers(camera->GetViewUp(), 3))
        .arg(camera->GetViewAngle())
        .arg(camera->GetParallelProjection());
}

QString clipOf(const app::MainWindow& window) {
    const app::ClipState c = app::clipStateOf(window);
    QString box = "none";
    if (c.box) {
        box = QString("%1-%2 %3-%4 %5-%6")
                  .arg(c.box->samples[0])
                  .arg(c.box->samples[1])
                  .arg(c.box->crosslines[0])
                  .arg(c.box->crosslines[1])
                  .arg(c.box->inlines[0])
                  .arg(c.box->inlines[1]);
    }
    QString planes;
    for (const scene::ClipPlane& p : c.planes) {
        planes += " " + numbers(p.point.data(), 3) + " " + numbers(p.normal.data(), 3);
    }
    return QString("box %1 (%2) inverted %3 plane %4%5 slices %6 between %7 handles %8 %9")
        .arg(c.clipBox)
        .arg(box)
        .arg(c.inverted)
        .arg(c.clipPlane)
        .arg(planes)
        .arg(c.slicesClipped)
        .arg(c.betweenSlices)
        .arg(window.view3d()->clipBoxHandle())
        .arg(window.view3d()->clipPlaneHandle());
}

// What a work area holds but its cache (which the renderers fill as they need).
QStringList filesIn(const QString& folder) {
    QStringList files;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(folder.toStdString())) {
        const QString path = QString::fromStdString(entry.path().string());
        if (!path.contains("/cache")) {
            files << path;
        }
    }
    files.sort();
    return files;
}

}  // namespace

void AppTest::sessionComesBackAfterReopening() {
    const QStringList workAreaFiles = filesIn(workArea_);
    QString slices;
    QString camera;
    QString clip;
    std::string transfer;
    {
        auto window = openWindow();
        QVERIFY(window != nullptr);
        // The vertical exaggeration first: it builds the scene again.
        window->setVerticalExaggeration(2.5);
        scene::Scene* scene = window->scene();
        QCOMPARE(scene->frame().verticalScale, 2.5);
        app::SlicesPanel* panel = window->slicesPanel();
        app::SectionTools* tools = window->sectionTools();
        panel->volumeCheck()->setChecked(false);
        window->setRenderer(scene::RendererKind::VtkFixed);
        // Slices of every kind, moved, hidden, translucent, in their own colours.
        panel->positionSpin(*scene->primarySlice(scene::SliceAxis::InLine))->setValue(106);
        scene->setSliceVisible(*scene->primarySlice(scene::SliceAxis::TimeSlice), false);
        const scene::SliceId crossline = panel->addSlice(scene::SliceAxis::CrossLine);
        panel->positionSpin(crossline)->setValue(310);
        scene->setSliceOpacity(crossline, 0.5);
        panel->setSliceColorMap(crossline, scene::ColorMapName::Grey);
        tools->addPlane();
        const scene::SliceId plane = *lastSliceOfKind(scene, scene::SliceKind::Plane);
        scene::SlicePlane turned = scene->slicePlane(plane);
        turned.point[0] += 3.0;
        turned.normal = {0.8, -0.5, 0.33};
        scene->setSlicePlane(plane, turned);
        tools->addRandomLine("100,300:130,310:146,319");
        window->showSliceIn2d(crossline);
        // The transfer function, edited away from its preset.
        window->transferEditor()->presetCombo()->setCurrentIndex(1);
        emit window->transferEditor()->presetCombo()->activated(1);
        window->transferEditor()->colorBar()->setStopColor(1, {0.0, 1.0, 0.0});
        // The clip: a box kept outside, a plane flipped, the slices clipped.
        tools->clipBoxAction()->trigger();
        scene->setVolumeBox(scene::IndexBox{{10, 40}, {4, 15}, {5, 18}});
        tools->invertBoxAction()->trigger();
        tools->clipPlaneAction()->trigger();
        tools->flipClipPlaneAction()->trigger();
        tools->clipSlicesAction()->trigger();
        // The camera somewhere of the user's own.
        scene->setViewAngles(130.0, 50.0);
        scene->renderer()->GetActiveCamera()->Dolly(1.4);
        window->view3d()->renderNow();

        slices = slicesOf(*window).join("\n");
        camera = cameraOf(scene);
        clip = clipOf(*window);
        transfer = scene::toJson(window->transferEditor()->preset());
        window->close();
    }
    // Kept outside the work area, in the session folder (this test's own).
    const QString file = app::sessionFilePath(workArea_);
    QVERIFY(file.startsWith(dir_.filePath("data")));
    QVERIFY(QFileInfo::exists(file));
    QCOMPARE(filesIn(workArea_), workAreaFiles);

    const auto window = openWindow();
    QVERIFY(window != nullptr);
    const scene::Scene* scene = window->scene();
    QCOMPARE(window->verticalExaggeration(), 2.5);
    QCOMPARE(scene->frame().verticalScale, 2.5);
    QCOMPARE(scene->rendererKind(), scene::RendererKind::VtkFixed);
    QVERIFY(window->findChild<QAction*>("actionRendererFixedPoint")->isChecked());
    QVERIFY(!window->slicesPanel()->volumeCheck()->isChecked());
    QVERIFY(!scene->volumeVisible());
    QCOMPARE(slicesOf(*window).join("\n"), slices);
    QVERIFY(scene->primarySlice(scene::SliceAxis::InLine).has_value());
    QCOMPARE(scene::toJson(window->transferEditor()->preset()), transfer);
    QCOMPARE(clipOf(*window), clip);
    QVERIFY(window->sectionTools()->invertBoxAction()->isChecked());
    QVERIFY(window->sectionTools()->clipSlicesAction()->isChecked());
    QVERIFY(window->sectionTools()->flipClipPlaneAction()->isEnabled());
    QCOMPARE(cameraOf(scene), camera);
    // The 2-D view shows the slice it showed.
    QCOMPARE(window->view2d()->axis(), scene::SliceAxis::CrossLine);
    QCOMPARE(window->view2d()->index(), std::int64_t{10});
    QVERIFY(window->undoStack()->count() == 0);  // restoring is not an edit

    // A kriged work area: its array shown and its x, y, z positions come back too.
    const QString folder = dir_.filePath("kriged-sessions");
    QVERIFY(QDir().mkpath(folder));
    const QString kriged = QDir(folder).filePath("wells");
    writeKrigedWorkArea(kriged.toStdString());
    const auto openKriged = [&kriged] {
        auto w = std::make_unique<app::MainWindow>();
        w->show();
        QSignalSpy opened(w.get(), &app::MainWindow::workAreaOpened);
        w->openPath(kriged);
        return opened.wait(kWait) ? std::move(w) : nullptr;
    };
    {
        auto first = openKriged();
        QVERIFY(first != nullptr);
        first->showArray("variance");
        const auto x = first->scene()->primarySlice(scene::SliceAxis::InLine);
        first->slicesPanel()->positionSpin(*x)->setValue(550.0);
        first->close();
    }
    const auto second = openKriged();
    QVERIFY(second != nullptr);
    QCOMPARE(second->scene()->shownArray(), std::string("variance"));
    QCOMPARE(second->slicesPanel()->arrayCombo()->currentText(), QString("variance"));
    const auto x = second->scene()->primarySlice(scene::SliceAxis::InLine);
    QCOMPARE(second->scene()->slicePosition(*x), 550.0);
}

void AppTest::sessionThatDoesNotFitStillOpens() {
    // A session saved by this window, then changed as a work area re-made over other lines
    // would leave it: slices beyond the survey, an unknown renderer, a broken transfer function,
    // a clip box elsewhere.
    {
        auto window = openWindow();
        QVERIFY(window != nullptr);
        window->close();
    }
    const QString file = app::sessionFilePath(workArea_);
    QFile saved(file);
    QVERIFY(saved.open(QIODevice::ReadOnly));
    QJsonObject root = QJsonDocument::fromJson(saved.readAll()).object();
    saved.close();
    QCOMPARE(root.value("version").toInt(), app::Session::kVersion);
    QJsonArray slices;
    const auto axisSlice = [](const char* axis, double position) {
        return QJsonObject{{"kind", "axis"}, {"axis", axis}, {"position", position}};
    };
    slices.append(axisSlice("inline", 9999.0));
    slices.append(axisSlice("crossline", 310.0));
    slices.append(axisSlice("time", -50.0));
    slices.append(axisSlice("depth", 10.0));
    slices.append(QJsonObject{{"kind", "plane"},
                              {"plane", QJsonObject{{"point", QJsonArray{500.0, 300.0, 100.0}},
                                                    {"normal", QJsonArray{1.0, 0.0, 0.0}}}}});
    slices.append(
        QJsonObject{{"kind", "random_line"},
                    {"nodes", QJsonArray{QJsonArray{100.0, 300.0}, QJsonArray{400.0, 310.0}}}});
    slices.append(QJsonObject{{"kind", "spiral"}});
    root["slices"] = slices;
    root["renderer"] = "warp-drive";
    root["transfer"] = QJsonObject{{"name", 5}};
    root["clip"] = QJsonObject{
        {"clip_box", true},
        {"box",
         QJsonArray{QJsonArray{1000.0, 2000.0}, QJsonArray{300.0, 310.0}, QJsonArray{0.0, 50.0}}}};
    const auto write = [&file](const QByteArray& bytes) {
        QSaveFile out(file);
        return out.open(QIODevice::WriteOnly) && out.write(bytes) == bytes.size() && out.commit();
    };
    QVERIFY(write(QJsonDocument(root).toJson()));

    {
        const auto window = openWindow();
        QVERIFY(window != nullptr);
        const scene::Scene* scene = window->scene();
        QVERIFY(scene != nullptr);
        // What fits comes back: the crossline; the rest is left out and said so.
        QCOMPARE(scene->slices().size(), std::size_t{1});
        const scene::SliceId crossline = scene->slices().front();
        QCOMPARE(scene->sliceAxis(crossline), scene::SliceAxis::CrossLine);
        QCOMPARE(scene->slicePosition(crossline), 310.0);
        QCOMPARE(window->slicesPanel()->positionSpin(crossline)->value(), 310.0);
        QCOMPARE(scene->rendererKind(), scene::RendererKind::Improved);
        QCOMPARE(window->transferEditor()->preset().name, scene::builtInPresets().front().name);
        QVERIFY(!scene->volumeBox().has_value());  // the box missed the survey: the whole volume
        const QString message = window->statusBar()->currentMessage();
        QVERIFY2(message.contains("Session:") && message.contains("left out"), qPrintable(message));
        QCOMPARE(window->sliceIn2d(), std::optional<scene::SliceId>(crossline));
    }

    // Not a session at all, or one of a later version: the work area opens as if new.
    for (const QByteArray& bytes :
         {QByteArray("{ not json"),
          QJsonDocument(QJsonObject{{"format", "seisview-session"}, {"version", 99}}).toJson()}) {
        QVERIFY(write(bytes));
        const auto window = openWindow();
        QVERIFY(window != nullptr);
        QCOMPARE(window->scene()->slices().size(), std::size_t{3});
        QVERIFY(window->statusBar()->currentMessage().contains("Session:"));
    }
}

void AppTest::verticalExaggerationKeepsTheSession() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    QAction* action = window->findChild<QAction*>("actionVerticalExaggeration");
    QVERIFY(action != nullptr && action->isEnabled());
    scene::Scene* scene = window->scene();
    const workarea::Manifest& manifest = window->workArea()->manifest;
    QCOMPARE(window->verticalExaggeration(), 0.0);
    QCOMPARE(scene->frame().verticalScale,
             0.6 * scene::SurveyFrame::automaticVerticalScale(manifest));
    const scene::SliceId inlineSlice = *scene->primarySlice(scene::SliceAxis::InLine);
    window->slicesPanel()->positionSpin(inlineSlice)->setValue(106);
    const scene::SliceId plane = window->sectionTools()->addPlane();
    scene->setSlicePlane(plane, {scene->slicePlane(plane).point, {0.6, -0.6, 0.5}});
    // Three sample positions on the plane: on it, whatever the scale.
    const scene::SlicePlane before = scene->slicePlane(plane);
    std::vector<std::array<double, 3>> onPlane;
    for (const auto& offset :
         {std::array<double, 3>{0.0, 0.0, 0.0}, {0.6, 0.6, 0.0}, {0.3, -0.3, -0.72}}) {
        const double length = 40.0;
        onPlane.push_back(scene->frame().indexOf({before.point[0] + length * offset[0],
                                                  before.point[1] + length * offset[1],
                                                  before.point[2] + length * offset[2]}));
    }
    window->sectionTools()->clipPlaneAction()->trigger();
    scene->viewAlong(scene::SliceAxis::CrossLine);
    vtkCamera* camera = scene->renderer()->GetActiveCamera();
    const auto direction = [](vtkCamera* c) {
        double p[3];
        double f[3];
        c->GetPosition(p);
        c->GetFocalPoint(f);
        const double length = std::hypot(p[0] - f[0], p[1] - f[1], p[2] - f[2]);
        return std::array<double, 3>{(p[0] - f[0]) / length, (p[1] - f[1]) / length,
                                     (p[2] - f[2]) / length};
    };
    const std::array<double, 3> looking = direction(camera);
    window->slicesPanel()->positionSpin(inlineSlice)->setValue(108);
    QVERIFY(window->undoStack()->count() > 0);

    window->setVerticalExaggeration(4.0);
    scene = window->scene();
    QCOMPARE(window->verticalExaggeration(), 4.0);
    QCOMPARE(scene->frame().verticalScale, 4.0);
    QCOMPARE(scene->slices().size(), std::size_t{4});
    QCOMPARE(scene->slicePosition(*scene->primarySlice(scene::SliceAxis::InLine)), 108.0);
    const auto rebuiltPlane = lastSliceOfKind(scene, scene::SliceKind::Plane);
    QVERIFY(rebuiltPlane.has_value());
    const scene::SlicePlane after = scene->slicePlane(*rebuiltPlane);
    for (const auto& index : onPlane) {
        const auto w = scene->frame().worldOf(index[0], index[1], index[2]);
        const double distance = (w[0] - after.point[0]) * after.normal[0] +
                                (w[1] - after.point[1]) * after.normal[1] +
                                (w[2] - after.point[2]) * after.normal[2];
        QVERIFY2(std::abs(distance) < 1e-6, qPrintable(QString::number(distance)));
    }
    QVERIFY(window->view3d()->clipPlaneHandle());
    QCOMPARE(scene->clipPlanes().size(), std::size_t{1});
    // The camera looks the same way, fitted to the taller volume.
    const std::array<double, 3> now = direction(scene->renderer()->GetActiveCamera());
    QVERIFY(std::abs(now[0] - looking[0]) + std::abs(now[1] - looking[1]) +
                std::abs(now[2] - looking[2]) <
            1e-6);
    QCOMPARE(window->undoStack()->count(), 0);  // the old scene's commands went with it

    window->setVerticalExaggeration(0.0);  // automatic again
    QCOMPARE(window->scene()->frame().verticalScale,
             0.6 * scene::SurveyFrame::automaticVerticalScale(manifest));
}

void AppTest::undoAndRedoSliceMovesTransferAndClip() {
    const auto window = openWindow();
    QVERIFY(window != nullptr);
    scene::Scene* scene = window->scene();
    app::SlicesPanel* panel = window->slicesPanel();
    QUndoStack* stack = window->undoStack();
    QAction* undo = window->findChild<QAction*>("actionUndo");
    QAction* redo = window->findChild<QAction*>("actionRedo");
    QVERIFY(undo != nullptr && redo != nullptr);
    QVERIFY(window->findChild<QMenu*>("menuEdit")->actions().contains(undo));
    QVERIFY(undo->shortcuts().contains(QKeySequence("Ctrl+Z")));
    QVERIFY(redo->shortcuts().contains(QKeySequence("Ctrl+Shift+Z")));
    QCOMPARE(stack->count(), 0);
    QVERIFY(!undo->isEnabled());

    // Slice moves from the spin box: one command each, the panels follow undo and redo.
    const scene::SliceId id = *scene->primarySlice(scene::SliceAxis::InLine);
    QCOMPARE(scene->slicePosition(id), 124.0);
    QDoubleSpinBox* spin = panel->positionSpin(id);
    spin->setValue(106);
    QCOMPARE(stack->count(), 1);
    QCOMPARE(stack->undoText(), QString("Move inline 124 to 106"));
    QCOMPARE(undo->text(), QString("&Undo Move inline 124 to 106"));
    spin->setValue(110);
    QCOMPARE(stack->count(), 2);
    undo->trigger();
    QCOMPARE(scene->slicePosition(id), 106.0);
    QCOMPARE(spin->value(), 106.0);
    QCOMPARE(panel->positionSlider(id)->value(), 3);
    QCOMPARE(window->view2d()->index(), std::int64_t{3});
    undo->trigger();
    QCOMPARE(scene->sliceIndex(id), std::int64_t{12});
    QCOMPARE(spin->value(), 124.0);
    redo->trigger();
    QCOMPARE(spin->value(), 106.0);
    QCOMPARE(stack->count(), 2);
    const auto time = *scene->primarySlice(scene::SliceAxis::TimeSlice);
    panel->positionSpin(time)->setValue(40.0);
    QCOMPARE(stack->undoText(), QString("Move time slice 120 ms to 40 ms"));
    undo->trigger();

    // A drag in 3-D: one command however many steps it takes.
    app::SceneView3D* view = window->view3d();
    for (const scene::SliceId other : scene->slices()) {
        scene->setSliceVisible(other, other == id);
    }
    window->showVolume(false);
    const scene::SurveyFrame& frame = scene->frame();
    const double sample = frame.samples.count / 2.0;
    const double crossline = frame.crosslines.count / 2.0;
    vtkRenderer* renderer = scene->renderer();
    const QPoint grabbed = inWidget(renderer, frame.worldOf(sample, crossline, 3), view);
    QTest::mousePress(view, Qt::LeftButton, {}, grabbed);
    for (const std::int64_t to : {5, 7, 9}) {
        QMouseEvent move(QEvent::MouseMove,
                         inWidget(renderer, frame.worldOf(sample, crossline, to), view),
                         Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(view, &move);
    }
    QTest::mouseRelease(view, Qt::LeftButton, {},
                        inWidget(renderer, frame.worldOf(sample, crossline, 9), view));
    QCoreApplication::processEvents();  // the gesture ends once its release is handled
    // Where it ends depends on the projection; that it moved, and once, does not.
    const double dragged = scene->slicePosition(id);
    QVERIFY(dragged > 106.0);
    QCOMPARE(stack->count(), 2);  // the undone time slice move gave way to it
    QCOMPARE(stack->undoText(), QString("Move inline 106 to %1").arg(dragged));
    undo->trigger();
    QCOMPARE(scene->sliceIndex(id), std::int64_t{3});
    QCOMPARE(spin->value(), 106.0);
    redo->trigger();
    QCOMPARE(spin->value(), dragged);
    spin->setValue(118);

    // A transfer-function edit: the editor, the volume and the slices go back.
    app::TransferFunctionEditor* editor = window->transferEditor();
    // An opacity point dragged: one command for the drag and its release.
    app::OpacityCurveWidget* curve = editor->curve();
    const auto pointsBefore = editor->preset().opacity;
    const int countBefore = stack->count();
    const auto [fraction, opacity] = pointsBefore.back();
    QTest::mousePress(curve, Qt::LeftButton, {}, curve->toWidget(fraction, opacity).toPoint());
    for (const double lower : {0.1, 0.2, 0.3}) {
        QMouseEvent move(QEvent::MouseMove,
                         curve->toWidget(fraction, std::max(0.0, opacity - lower)), Qt::NoButton,
                         Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(curve, &move);
    }
    QTest::mouseRelease(curve, Qt::LeftButton, {},
                        curve->toWidget(fraction, std::max(0.0, opacity - 0.3)).toPoint());
    QCoreApplication::processEvents();
    QVERIFY(editor->preset().opacity != pointsBefore);
    QCOMPARE(stack->count(), countBefore + 1);
    QCOMPARE(stack->undoText(), QString("Edit the opacity curve"));
    undo->trigger();
    QVERIFY(editor->preset().opacity == pointsBefore);
    QVERIFY(curve->points() == pointsBefore);
    const std::string presetBefore = scene::toJson(editor->preset());
    const scene::ColorStops sliceBefore = scene->sliceColorMap(id).stops;
    editor->colorBar()->setStopColor(1, {0.0, 1.0, 0.0});
    QCOMPARE(stack->undoText(), QString("Edit the colour map"));
    QVERIFY(scene::toJson(editor->preset()) != presetBefore);
    QVERIFY(!(scene->sliceColorMap(id).stops == sliceBefore));
    const std::string presetEdited = scene::toJson(editor->preset());
    undo->trigger();
    QCOMPARE(scene::toJson(editor->preset()), presetBefore);
    QVERIFY(scene->sliceColorMap(id).stops == sliceBefore);
    QCOMPARE(editor->colorBar()->stops(), editor->preset().colorMap);
    redo->trigger();
    QCOMPARE(scene::toJson(editor->preset()), presetEdited);
    editor->presetCombo()->setCurrentIndex(2);
    emit editor->presetCombo()->activated(2);
    QCOMPARE(stack->undoText(),
             QString("Choose the preset %1")
                 .arg(QString::fromStdString(scene::builtInPresets().at(2).name)));
    undo->trigger();
    QCOMPARE(scene::toJson(editor->preset()), presetEdited);

    // Clip changes from the menu: the scene, the menu's checks and the handles go back. One
    // menu action is one command, however many handlers it goes through; the event loop turns
    // between the user's actions.
    app::SectionTools* tools = window->sectionTools();
    tools->clipBoxAction()->trigger();
    QCOMPARE(stack->undoText(), QString("Clip box on"));
    QCoreApplication::processEvents();
    tools->clipPlaneAction()->trigger();
    QCOMPARE(stack->undoText(), QString("Clip plane on"));
    QCoreApplication::processEvents();
    const scene::ClipPlane plane = scene->clipPlanes().front();
    tools->flipClipPlaneAction()->trigger();
    QCOMPARE(stack->undoText(), QString("Flip the clip plane"));
    undo->trigger();
    QCOMPARE(scene->clipPlanes().front().normal, plane.normal);
    QVERIFY(view->clipPlaneHandle());
    undo->trigger();
    QVERIFY(scene->clipPlanes().empty());
    QVERIFY(!tools->clipPlaneAction()->isChecked());
    QVERIFY(!view->clipPlaneHandle());
    QVERIFY(!tools->flipClipPlaneAction()->isEnabled());
    undo->trigger();
    QVERIFY(!tools->clipBoxAction()->isChecked());
    QVERIFY(!view->clipBoxHandle());
    QVERIFY(!scene->volumeBox().has_value());
    redo->trigger();
    QVERIFY(tools->clipBoxAction()->isChecked());
    QVERIFY(view->clipBoxHandle());
    QCoreApplication::processEvents();
    // The box between the bounding slices is a clip change too; a slice moving it is not.
    panel->boxCheck()->setChecked(true);
    QCOMPARE(stack->undoText(), QString("Volume between the bounding slices"));
    QVERIFY(!tools->clipBoxAction()->isChecked());
    const int count = stack->count();
    spin->setValue(120);
    QCOMPARE(stack->count(), count + 1);
    QCOMPARE(stack->undoText(), QString("Move inline 118 to 120"));
    undo->trigger();
    undo->trigger();
    QVERIFY(!panel->boxCheck()->isChecked());
    QVERIFY(tools->clipBoxAction()->isChecked());
    view->renderNow();
}

void AppTest::windowSizeFollowsTheScreen() {
    const QRect available = QGuiApplication::primaryScreen()->availableGeometry();
    QRect shown;
    {
        app::MainWindow window;
        const QRect g = window.geometry();
        QVERIFY2(std::abs(g.width() - 0.8 * available.width()) <= 2 &&
                     std::abs(g.height() - 0.8 * available.height()) <= 2,
                 qPrintable(QString("%1x%2 on %3x%4")
                                .arg(g.width())
                                .arg(g.height())
                                .arg(available.width())
                                .arg(available.height())));
        QVERIFY((g.center() - available.center()).manhattanLength() <= 2);
        window.show();
        window.setGeometry(available.x() + 20, available.y() + 30, 900, 600);
        QTest::qWait(50);
        shown = window.geometry();
        window.close();
    }
    // Remembered, then.
    app::MainWindow again;
    QCOMPARE(again.size(), shown.size());
}

namespace {

// A copy of the tiny work area in a folder of its own (the other tests' listing stays as it is).
QString copyOfWorkArea(const QString& from, const QString& folder, const QString& name) {
    std::filesystem::create_directories(folder.toStdString());
    const std::filesystem::path to =
        std::filesystem::path(folder.toStdString()) / name.toStdString();
    std::filesystem::remove_all(to);
    std::filesystem::copy(from.toStdString(), to, std::filesystem::copy_options::recursive);
    return QString::fromStdString(to.string());
}

}  // namespace

void AppTest::damagedWorkAreaIsMarkedAndRefused() {
    const QString folder = dir_.filePath("damaged-areas");
    copyOfWorkArea(workArea_, folder, "good");
    const QString cut = copyOfWorkArea(workArea_, folder, "cut");
    std::filesystem::resize_file(std::filesystem::path(cut.toStdString()) / "volume.vti", 5000);
    app::MainWindow window;
    window.resize(1000, 700);
    window.show();
    window.workAreaPanel()->setFolder(folder);
    QTreeWidget* list = window.workAreaPanel()->list();
    QCOMPARE(list->topLevelItemCount(), 2);
    const QTreeWidgetItem* cutItem = list->topLevelItem(0);
    const QTreeWidgetItem* goodItem = list->topLevelItem(1);
    QCOMPARE(cutItem->text(0), QString("cut"));
    QCOMPARE(cutItem->text(1), QString("damaged"));
    QVERIFY2(cutItem->toolTip(1).contains("volume.vti: is 5000 bytes"),
             qPrintable(cutItem->toolTip(1)));
    QVERIFY(goodItem->text(1) != "damaged");
    window.workAreaPanel()->select(cut);
    QVERIFY2(window.workAreaPanel()->info()->text().startsWith("Damaged"),
             qPrintable(window.workAreaPanel()->info()->text()));

    // Opening it is refused with the same words; the window carries on with a good one.
    QSignalSpy failed(&window, &app::MainWindow::openFailed);
    window.openWorkArea(cut);
    QVERIFY(failed.wait(kWait));
    const QString message = failed.front().front().toString();
    QVERIFY2(message.contains(cut + ": damaged: volume.vti: is 5000 bytes"), qPrintable(message));
    QVERIFY(findBox(&window, app::kErrorBoxName) != nullptr);
    QVERIFY(window.scene() == nullptr);
    findBox(&window, app::kErrorBoxName)->close();
    QSignalSpy opened(&window, &app::MainWindow::workAreaOpened);
    window.openWorkArea(QDir(folder).filePath("good"));
    QVERIFY(opened.wait(kWait));
    QVERIFY(window.scene() != nullptr);
    QVERIFY(!std::filesystem::exists(std::filesystem::path(cut.toStdString()) / "cache"));
}

void AppTest::workAreaDeletedWhileOpen() {
    // Deleted by another program (`seis delete`, a file manager) while the window shows it: the
    // window keeps what it has mapped, draws on, and brings nothing of the folder back.
    const QString folder = dir_.filePath("deleted-areas");
    const QString doomed = copyOfWorkArea(workArea_, folder, "doomed");
    const auto opened = openWindow(doomed);
    QVERIFY(opened != nullptr);
    app::MainWindow& window = *opened;
    scene::Scene* scene = window.scene();
    QVERIFY(scene != nullptr);
    const auto inlineSlice = scene->primarySlice(scene::SliceAxis::InLine);
    QVERIFY(inlineSlice.has_value());
    QTRY_VERIFY_WITH_TIMEOUT(!window.buildingSliceCopy(), kWait);  // nothing writes there now
    std::filesystem::remove_all(std::filesystem::path(doomed.toStdString()) / "cache");
    workarea::deleteWorkArea(doomed.toStdString());
    QVERIFY(!std::filesystem::exists(doomed.toStdString()));
    window.slicesPanel()->positionSlider(*inlineSlice)->setValue(20);
    QCOMPARE(scene->sliceIndex(*inlineSlice), std::int64_t{20});
    window.slicesPanel()->volumeCheck()->setChecked(false);
    window.slicesPanel()->volumeCheck()->setChecked(true);  // the first frame builds its copy
    QTest::qWait(300);                                      // where its cache would be written
    QVERIFY(scene->volumeVisible());
    QVERIFY(window.scene() == scene);
    QVERIFY(findBox(&window, app::kErrorBoxName) == nullptr);
    QVERIFY2(!std::filesystem::exists(doomed.toStdString()), "the work area's folder came back");
    window.workAreaPanel()->refresh();
    QVERIFY(!window.workAreaPanel()->listed().contains(doomed));
}

void AppTest::volumeCutShortWhileOpenClosesIt() {
    // Cut short by another program while shown: the pages lost read as zeros (no SIGBUS), and
    // the window closes the work area saying which file, instead of showing made-up data.
    const QString folder = dir_.filePath("cut-areas");
    const QString victim = copyOfWorkArea(workArea_, folder, "victim");
    const auto opened = openWindow(victim);
    QVERIFY(opened != nullptr);
    app::MainWindow& window = *opened;
    scene::Scene* scene = window.scene();
    QVERIFY(scene != nullptr);
    const auto inlineSlice = scene->primarySlice(scene::SliceAxis::InLine);
    QVERIFY(inlineSlice.has_value());
    const std::string volumePath =
        (std::filesystem::path(victim.toStdString()) / "volume.vti").string();
    std::filesystem::resize_file(volumePath, 8192);
    window.slicesPanel()->positionSlider(*inlineSlice)->setValue(22);
    QTRY_VERIFY_WITH_TIMEOUT(window.scene() == nullptr, kWait);
    QMessageBox* box = findBox(&window, app::kErrorBoxName);
    QVERIFY(box != nullptr);
    QVERIFY2(box->text().contains(QString::fromStdString(volumePath)) &&
                 box->text().contains("was truncated while seisview read it"),
             qPrintable(box->text()));
    box->close();
}

namespace {

// The volume's samples in memory: no slice copy, every slice read from the samples themselves.
volume::Volume inMemory(const volume::Volume& volume) {
    return volume::Volume::fromSamples(
        volume.dims(), std::vector<float>(volume.data(), volume.data() + volume.dims().count()));
}

// What a SliceView2D showing `samples` draws of `axis` at `index`, in `window`'s colours.
QImage sliceDrawnFrom(const app::MainWindow& window, const volume::Volume& samples,
                      scene::SliceAxis axis, std::int64_t index) {
    app::SliceView2D view;
    view.setWorkArea(window.workArea());
    view.setShownVolume(samples);
    view.setColorMap(window.view2d()->colorMap());
    view.setSlice(axis, index);
    return view.sliceImage();
}

// Whether a slice copy, or a part of one, lies in `cache`.
bool anySliceCopyIn(const std::filesystem::path& cache) {
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(cache, error)) {
        if (entry.path().filename().string().rfind(volume::kSliceCopyName, 0) == 0) {
            return true;
        }
    }
    return false;
}

}  // namespace

void AppTest::sliceCopyIsBuiltInTheBackground() {
    // Opened once, a work area gets its slice copy off the GUI thread; the open volume and the
    // 2-D view then read time slices and crosslines from it: the samples' values, bit for bit.
    const QString path = copyOfWorkArea(workArea_, dir_.filePath("slice-copy-areas"), "copied");
    const std::filesystem::path cache = std::filesystem::path(path.toStdString()) / "cache";
    std::filesystem::remove_all(cache);
    const auto opened = openWindow(path);
    QVERIFY(opened != nullptr);
    app::MainWindow& window = *opened;
    QTRY_VERIFY_WITH_TIMEOUT(!window.buildingSliceCopy(), kWait);
    QVERIFY(std::filesystem::exists(cache / volume::kSliceCopyName));
    QVERIFY(!window.findChild<QProgressBar*>("sliceCopyProgress")->isVisible());
    QVERIFY(findBox(&window, app::kErrorBoxName) == nullptr);
    const auto area = window.workArea();  // the window's, with the copy attached
    const volume::Volume& shown = area->volume;
    QVERIFY(shown.hasSliceCopy());
    // The scene's sections and Export read from it too.
    QVERIFY(window.scene() != nullptr);
    QVERIFY(window.scene()->workArea().volume.hasSliceCopy());
    QCOMPARE(window.scene()->workArea().volume.sliceCopy(), shown.sliceCopy());
    const volume::Dims dims = shown.dims();
    for (const std::int64_t t : {std::int64_t{0}, dims.samples / 2, dims.samples - 1}) {
        const std::vector<float> slice = shown.timeSlice(t);
        for (std::int64_t il = 0; il < dims.inlines; ++il) {
            for (std::int64_t xl = 0; xl < dims.crosslines; ++xl) {
                QCOMPARE(slice[static_cast<std::size_t>(il * dims.crosslines + xl)],
                         shown.at(t, xl, il));
            }
        }
    }
    const std::vector<float> crossline = shown.crosslineSlice(dims.crosslines / 3);
    for (std::int64_t il = 0; il < dims.inlines; ++il) {
        for (std::int64_t t = 0; t < dims.samples; ++t) {
            QCOMPARE(crossline[static_cast<std::size_t>(il * dims.samples + t)],
                     shown.at(t, dims.crosslines / 3, il));
        }
    }
    QVERIFY(!shown.sliceCopy()->damaged());  // every run read was whole

    // The 2-D view's time slice is the one drawn from the samples.
    const volume::Volume samples = inMemory(shown);
    window.view2d()->setSlice(scene::SliceAxis::TimeSlice, dims.samples / 2);
    QVERIFY(!window.view2d()->sliceImage().isNull());
    QCOMPARE(window.view2d()->sliceImage(),
             sliceDrawnFrom(window, samples, scene::SliceAxis::TimeSlice, dims.samples / 2));
    // It reads the copy: a copy damaged under it is found so, and the view draws from the
    // samples instead (the last byte of the file is in the last time slice's last run).
    {
        std::fstream file(cache / volume::kSliceCopyName,
                          std::ios::in | std::ios::out | std::ios::binary);
        file.seekg(-1, std::ios::end);
        const char last = static_cast<char>(file.get());
        file.seekp(-1, std::ios::end);
        file.put(static_cast<char>(last ^ 0x5a));
    }
    window.view2d()->setSlice(scene::SliceAxis::TimeSlice, dims.samples - 1);
    QVERIFY(window.workArea()->volume.sliceCopy()->damaged());
    QVERIFY(!window.workArea()->volume.hasSliceCopy());
    QCOMPARE(window.view2d()->sliceImage(),
             sliceDrawnFrom(window, samples, scene::SliceAxis::TimeSlice, dims.samples - 1));
}

void AppTest::sliceCopyThatCannotBeWrittenLeavesTheSlicesAsTheyWere() {
    // A cache that cannot be written (a file stands where its folder would be): the window says
    // so in the status bar, and the slices are read from the volume as before.
    const QString path = copyOfWorkArea(workArea_, dir_.filePath("unwritable-areas"), "stuck");
    const std::filesystem::path cache = std::filesystem::path(path.toStdString()) / "cache";
    std::filesystem::remove_all(cache);
    std::ofstream(cache) << "not a folder";
    const auto opened = openWindow(path);
    QVERIFY(opened != nullptr);
    app::MainWindow& window = *opened;
    QTRY_VERIFY_WITH_TIMEOUT(!window.buildingSliceCopy(), kWait);
    const QString message = window.statusBar()->currentMessage();
    QVERIFY2(message.contains("The slice copy was not written") &&
                 message.contains(QString::fromStdString(cache.string())),
             qPrintable(message));
    QVERIFY(findBox(&window, app::kErrorBoxName) == nullptr);
    QVERIFY(window.scene() != nullptr);
    const auto area = window.workArea();
    const volume::Volume& shown = area->volume;
    QVERIFY(!shown.hasSliceCopy());
    const volume::Dims dims = shown.dims();
    window.view2d()->setSlice(scene::SliceAxis::TimeSlice, 7);
    QVERIFY(!window.view2d()->sliceImage().isNull());
    QCOMPARE(window.view2d()->sliceImage(),
             sliceDrawnFrom(window, inMemory(shown), scene::SliceAxis::TimeSlice, 7));
    const std::vector<float> slice = shown.timeSlice(7);
    QCOMPARE(slice[static_cast<std::size_t>(dims.crosslines + 2)], shown.at(7, 2, 1));
}

void AppTest::sliceCopyStopsWhenCancelledOrLeft() {
    // 150 x 150 x 300 samples; each window holds its copy at its first step, so the test acts on
    // one surely still building.
    segy::SyntheticSpec spec;
    spec.inlines = 150;
    spec.crosslines = 150;
    spec.samples = 300;
    spec.format = segy::SampleFormat::Int16;
    const QString source = dir_.filePath("copied-volume.sgy");
    QVERIFY(QDir().mkpath(dir_.filePath("copy-areas")));
    const QString big = dir_.filePath("copy-areas/big");
    segy::writeSyntheticSurvey(source.toStdString(), spec);
    workarea::convertToWorkArea(source.toStdString(), big.toStdString());
    QFile::remove(source);
    const std::filesystem::path cache = std::filesystem::path(big.toStdString()) / "cache";
    {
        // Cancelled from the status bar: nothing on disk, the slices from the volume.
        app::MainWindow window;
        window.resize(1000, 700);
        window.show();
        QSignalSpy opened(&window, &app::MainWindow::workAreaOpened);
        auto* cancel = window.findChild<QToolButton*>("cancelSliceCopy");
        QVERIFY(cancel != nullptr);
        window.holdSliceCopyForTesting(true);
        window.openWorkArea(big);
        QVERIFY(opened.wait(kWait));
        QVERIFY(window.buildingSliceCopy());
        QVERIFY(cancel->isVisible());
        QTest::mouseClick(cancel, Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(!window.buildingSliceCopy(), kWait);
        QVERIFY(!cancel->isVisible());
        QVERIFY2(window.statusBar()->currentMessage().contains("Slice copy cancelled"),
                 qPrintable(window.statusBar()->currentMessage()));
        QVERIFY(!window.workArea()->volume.hasSliceCopy());
        QVERIFY(!anySliceCopyIn(cache));
        QVERIFY(findBox(&window, app::kErrorBoxName) == nullptr);
        // Opened again, it starts again; the window closed meanwhile stops it.
        opened.clear();
        window.openWorkArea(big);
        QVERIFY(opened.wait(kWait));
        QVERIFY(window.buildingSliceCopy());
    }
    QVERIFY(!anySliceCopyIn(cache));
    // Left for another work area while it builds: stopped too; the other one gets its own.
    app::MainWindow window;
    window.resize(1000, 700);
    window.show();
    QSignalSpy opened(&window, &app::MainWindow::workAreaOpened);
    window.holdSliceCopyForTesting(true);
    window.openWorkArea(big);
    QVERIFY(opened.wait(kWait));
    QVERIFY(window.buildingSliceCopy());
    const QString other = copyOfWorkArea(workArea_, dir_.filePath("copy-areas"), "other");
    opened.clear();
    window.openWorkArea(other);
    QVERIFY(opened.wait(kWait));
    QVERIFY(!anySliceCopyIn(cache));  // the first was stopped while held
    window.holdSliceCopyForTesting(false);
    QTRY_VERIFY_WITH_TIMEOUT(!window.buildingSliceCopy(), kWait);
    QVERIFY(window.workArea()->volume.hasSliceCopy());
    QVERIFY(std::filesystem::exists(std::filesystem::path(other.toStdString()) / "cache" /
                                    volume::kSliceCopyName));
    QVERIFY(findBox(&window, app::kErrorBoxName) == nullptr);
    QVERIFY(!anySliceCopyIn(cache));
}

void AppTest::rendererMemoryMakesABigSurveyDrawFromItsLevels() {
    // 200 x 100 x 100 samples: a 16-bit copy of 3.8 MiB, level 1's (and the coarser ones') 0.5.
    const QString area = syntheticWorkArea("memory", 100, 100, 200);

    const auto opened = openWindow(area);
    QVERIFY(opened != nullptr);
    app::MainWindow& window = *opened;
    QCOMPARE(window.rendererMemory(), 0);
    scene::Scene* scene = window.scene();
    QVERIFY(scene != nullptr && scene->volumeVisible());
    const auto lastLevel = [&] {
        const auto* mapper =
            scene::ImprovedVolumeMapper::SafeDownCast(window.scene()->volumeProp()->GetMapper());
        return mapper != nullptr ? mapper->GetLastReport().level : -1;
    };
    QTRY_COMPARE_WITH_TIMEOUT(lastLevel(), 0, kWait);  // voxels of pixels: the volume itself

    window.setRendererMemory(1);
    QCOMPARE(window.rendererMemory(), 1);
    QCOMPARE(QSettings().value("renderer/memoryMiB").toInt(), 1);
    QCOMPARE(scene->memoryBudget(), std::uint64_t{1} << 20);
    QTRY_COMPARE_WITH_TIMEOUT(lastLevel(), 1, kWait);
    QVERIFY(findBox(&window, app::kErrorBoxName) == nullptr);

    // A work area opened later takes it too; 0 goes back to the default.
    window.openWorkArea(area);
    QTRY_VERIFY_WITH_TIMEOUT(window.scene() != nullptr && window.scene() != scene, kWait);
    QCOMPARE(window.scene()->memoryBudget(), std::uint64_t{1} << 20);
    window.setRendererMemory(0);
    QCOMPARE(window.scene()->memoryBudget(), std::uint64_t{0});
    QTRY_COMPARE_WITH_TIMEOUT(lastLevel(), 0, kWait);
    QTRY_VERIFY_WITH_TIMEOUT(!window.buildingSliceCopy(), kWait);
}

int main(int argc, char** argv) {
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication application(argc, argv);
    QApplication::setOrganizationName("seisview-tests");
    QApplication::setApplicationName("seisview-tests");
    AppTest test;
    return QTest::qExec(&test, argc, argv);
}

#include "AppTest.moc"
