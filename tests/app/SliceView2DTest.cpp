// The 2-D view on the shared section sampler, without the window: axis slices as sections,
// random lines and oblique planes flat, what the cursor reads on them, and random lines drawn by
// clicking on a time slice. It paints with QPainter only, so Qt's offscreen platform serves.

#include <QApplication>
#include <QSignalSpy>
#include <QTest>

#include <cmath>
#include <limits>

#include "seisview/app/SliceView2D.h"

using namespace seisview;

namespace {

// 30 samples (4 ms) x 12 crosslines (300, 301, ...) x 10 inlines (100, 102, ...), every sample
// its own value, so that any flip or shift shows.
constexpr std::int64_t kSamples = 30, kCrosslines = 12, kInlines = 10;

float seismicValue(std::int64_t s, std::int64_t xl, std::int64_t il) {
    return static_cast<float>(0.01 * s + 0.4 * xl + 5.0 * il);
}

std::shared_ptr<volume::OpenWorkArea> seismicWorkArea(bool coordinates = false) {
    const volume::Dims dims{kSamples, kCrosslines, kInlines};
    std::vector<float> samples;
    samples.reserve(dims.count());
    for (std::int64_t il = 0; il < kInlines; ++il) {
        for (std::int64_t xl = 0; xl < kCrosslines; ++xl) {
            for (std::int64_t s = 0; s < kSamples; ++s) {
                samples.push_back(seismicValue(s, xl, il));
            }
        }
    }
    auto area = std::make_shared<volume::OpenWorkArea>();
    area->path = "in memory";
    area->manifest.inlines = {100, 100 + 2 * (kInlines - 1), 2, kInlines};
    area->manifest.crosslines = {300, 300 + kCrosslines - 1, 1, kCrosslines};
    area->manifest.samples.count = kSamples;
    area->manifest.samples.intervalUs = 4000.0;
    if (coordinates) {
        workarea::Coordinates c;
        c.inlineSpacing = 25.0;
        c.crosslineSpacing = 12.5;
        area->manifest.coordinates = c;
    }
    area->traceMask.assign(static_cast<std::size_t>(kInlines * kCrosslines), 1);
    area->volume = volume::Volume::fromSamples(dims, std::move(samples));
    return area;
}

// A kriged grid of 8 x 6 x 5 nodes: x from 500 every 25 m, y from 1000 every 20 m, z (elevation)
// from -400 every 50 m; the value rises with z.
constexpr std::int64_t kKx = 8, kKy = 6, kKz = 5;

float krigedValue(std::int64_t i, std::int64_t j, std::int64_t k) {
    return static_cast<float>(1.0 + 0.2 * k + 0.01 * i + 0.001 * j);
}

std::shared_ptr<volume::OpenWorkArea> krigedWorkArea() {
    std::vector<float> samples;
    for (std::int64_t k = 0; k < kKz; ++k) {
        for (std::int64_t j = 0; j < kKy; ++j) {
            for (std::int64_t i = 0; i < kKx; ++i) {
                samples.push_back(krigedValue(i, j, k));
            }
        }
    }
    auto area = std::make_shared<volume::OpenWorkArea>();
    area->path = "kriged in memory";
    area->manifest.kind = workarea::WorkAreaKind::Kriged;
    area->manifest.volume.axes = {"x", "y", "z"};
    area->manifest.grid = {workarea::GridAxis{"x", 500.0, 25.0, kKx, "m"},
                           workarea::GridAxis{"y", 1000.0, 20.0, kKy, "m"},
                           workarea::GridAxis{"z", -400.0, 50.0, kKz, "m"}};
    area->traceMask.assign(static_cast<std::size_t>(kKy * kKz), 1);
    area->volume = volume::Volume::fromSamples({kKx, kKy, kKz}, std::move(samples));
    return area;
}

// A view of 600 x 400 on the work area, coloured over its whole range.
struct View {
    explicit View(std::shared_ptr<const volume::OpenWorkArea> workArea, double low, double high)
        : area(std::move(workArea)) {
        view.resize(600, 400);
        view.setWorkArea(area);
        view.setColorMap(scene::ColorMap(scene::ColorMapName::Viridis, {low, high}));
    }
    std::shared_ptr<const volume::OpenWorkArea> area;
    app::SliceView2D view;
};

View seismicView(bool coordinates = false) {
    return View(seismicWorkArea(coordinates), seismicValue(0, 0, 0),
                seismicValue(kSamples - 1, kCrosslines - 1, kInlines - 1));
}

// The centre of image pixel (x, y) in the widget.
QPoint pixelAt(const app::SliceView2D& view, double x, double y) {
    return view.widgetPosition({x + 0.5, y + 0.5}).toPoint();
}

}  // namespace

class SliceView2DTest : public QObject {
    Q_OBJECT
  private slots:
    void axisSliceIsItsSection();
    void krigedAxisSliceIsItsSection();
    void randomLineShowsEachColumnAndMarksNodes();
    void randomLineIsMeasuredInMetresWithCoordinates();
    void krigedRandomLineHasZUp();
    void obliquePlaneLeavesOutsideAsBackground();
    void nodesArePickedOnTheTimeSlice();
    void doubleClickFinishesAndEscapeDrops();
    void krigedNodesAreGridCoordinates();
    void colorBarShowsTheMapItsRangeAndTheArray();
    void colorBarOfKrigedArraysAndFormations();
};

void SliceView2DTest::axisSliceIsItsSection() {
    View v = seismicView();
    app::SliceView2D& view = v.view;
    const scene::SurveyFrame frame = view.frame();
    const volume::Dims dims = v.area->volume.dims();
    for (const scene::SliceAxis axis :
         {scene::SliceAxis::InLine, scene::SliceAxis::CrossLine, scene::SliceAxis::TimeSlice}) {
        for (const std::int64_t index : {std::int64_t{0}, std::int64_t{3}}) {
            view.setSlice(axis, index);
            QVERIFY(view.showsAxisSlice());
            QCOMPARE(view.axis(), axis);
            QCOMPARE(view.index(), index);
            const QImage slice = view.sliceImage().copy();
            const QString said = view.describe(view.widgetPosition({2.5, 1.5}));
            view.setSection(frame.axisSection(dims, axis, index));
            QVERIFY(!view.showsAxisSlice());
            QCOMPARE(view.sliceImage(), slice);
            // The same point, read from the general section, names the same place.
            QVERIFY2(view.describe(view.widgetPosition({2.5, 1.5})).startsWith(said),
                     qPrintable(view.describe(view.widgetPosition({2.5, 1.5})) + " / " + said));
        }
    }
    // Each voxel in the same colour whichever slice shows it, where the 2-D view has always put
    // it: an inline's crosslines across and time down, a time slice's crosslines up.
    const std::int64_t s = 7, xl = 4, il = 6;
    view.setSlice(scene::SliceAxis::InLine, il);
    const QRgb colour = view.sliceImage().pixel(xl, s);
    QCOMPARE(qAlpha(colour), 255);
    view.setSlice(scene::SliceAxis::CrossLine, xl);
    QCOMPARE(view.sliceImage().pixel(il, s), colour);
    view.setSlice(scene::SliceAxis::TimeSlice, s);
    QCOMPARE(view.sliceImage().size(), QSize(kInlines, kCrosslines));
    QCOMPARE(view.sliceImage().pixel(il, kCrosslines - 1 - xl), colour);
    view.setSlice(scene::SliceAxis::InLine, il);
    QCOMPARE(
        view.describe(view.widgetPosition({xl + 0.5, s + 0.5})),
        QString("inline 112, crossline 304, 28 ms: %1").arg(seismicValue(s, xl, il), 0, 'g', 5));
}

void SliceView2DTest::krigedAxisSliceIsItsSection() {
    View v(krigedWorkArea(), krigedValue(0, 0, 0), krigedValue(kKx - 1, kKy - 1, kKz - 1));
    app::SliceView2D& view = v.view;
    const volume::Dims dims = v.area->volume.dims();
    for (const scene::SliceAxis axis :
         {scene::SliceAxis::InLine, scene::SliceAxis::CrossLine, scene::SliceAxis::TimeSlice}) {
        view.setSlice(axis, 2);
        const QImage slice = view.sliceImage().copy();
        view.setSection(view.frame().axisSection(dims, axis, 2));
        QCOMPARE(view.sliceImage(), slice);
    }
    // Constant x: y across, z up.
    view.setSlice(scene::SliceAxis::InLine, 3);
    QCOMPARE(view.sliceImage().size(), QSize(kKy, kKz));
    QCOMPARE(view.describe(view.widgetPosition({1.5, 0.5})),
             QString("x 575.0 m, y 1020.0 m, z -200.0 m: %1").arg(krigedValue(3, 1, 4), 0, 'g', 5));
}

void SliceView2DTest::randomLineShowsEachColumnAndMarksNodes() {
    View v = seismicView();
    app::SliceView2D& view = v.view;
    const scene::SurveyFrame frame = view.frame();
    const volume::Dims dims = v.area->volume.dims();
    // Inline 102 crossline 301 to inline 112 crossline 306 to inline 118 crossline 310.
    const std::vector<std::array<double, 2>> nodes = {{102, 301}, {112, 306}, {118, 310}};
    std::vector<volume::IndexPoint> points;
    for (const auto& [inlineNumber, crosslineNumber] : nodes) {
        points.push_back(frame.mapIndexOf(inlineNumber, crosslineNumber));
    }
    const volume::Section line =
        volume::randomLineSection(dims, frame.indexMetric(), frame.verticalDataAxis(), points);
    view.setSection(line);
    QCOMPARE(view.sliceImage().width(), static_cast<int>(line.columnCount()));
    QCOMPARE(view.sliceImage().height(), static_cast<int>(kSamples));
    QCOMPARE(view.section().nodeColumns, line.nodeColumns);
    QCOMPARE(view.visibleRect(), QRectF(0, 0, line.columnCount(), kSamples));
    const QImage image = view.sliceImage().copy();

    // On each node the column is the node's trace, in the colours its inline shows it in.
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        const auto column = static_cast<int>(line.nodeColumns[k]);
        const auto inlineIndex = static_cast<std::int64_t>(frame.inlineIndexOf(nodes[k][0]));
        const auto crosslineIndex = static_cast<int>(frame.crosslineIndexOf(nodes[k][1]));
        app::SliceView2D inlineView;
        inlineView.setWorkArea(v.area);
        inlineView.setColorMap(scene::ColorMap(
            scene::ColorMapName::Viridis,
            {seismicValue(0, 0, 0), seismicValue(kSamples - 1, kCrosslines - 1, kInlines - 1)}));
        inlineView.setSlice(scene::SliceAxis::InLine, inlineIndex);
        for (int r = 0; r < kSamples; ++r) {
            QCOMPARE(image.pixel(column, r), inlineView.sliceImage().pixel(crosslineIndex, r));
        }
    }
    // The cursor on a node names its lines, the time, the value and how far along it is.
    const int middle = static_cast<int>(line.nodeColumns[1]);
    const double along = std::hypot(5.0, 5.0);  // bins: 5 inlines and 5 crosslines on
    QCOMPARE(view.describe(view.widgetPosition({middle + 0.5, 10.5})),
             QString("inline 112, crossline 306, 40 ms: %1, %2 bins along the section")
                 .arg(seismicValue(10, 6, 6), 0, 'g', 5)
                 .arg(std::round(along * 10) / 10));
    QVERIFY(view.describe(view.widgetPosition({0.5, 0.5})).startsWith("inline 102, crossline 301"));
    // Between nodes the positions are fractional, rounded to a tenth: the second segment
    // steps 0.75 inline index and 1 crossline a column.
    QVERIFY(view.describe(view.widgetPosition({middle + 1.5, 0.5}))
                .startsWith("inline 113.5, crossline 307, 0 ms: "));

    // The nodes are marked in what is drawn: each node column crossed by a black line.
    const QImage drawn = view.render(view.size());
    for (const std::int64_t column : line.nodeColumns) {
        const QPoint at = view.widgetPosition({column + 0.5, kSamples / 2.0}).toPoint();
        bool marked = false;
        for (int dx = -1; dx <= 1; ++dx) {
            const QRgb p = drawn.pixel(at + QPoint(dx, 0));
            marked = marked || (qRed(p) < 40 && qGreen(p) < 40 && qBlue(p) < 40);
        }
        QVERIFY2(marked, qPrintable(QString("node column %1 unmarked").arg(column)));
    }
}

void SliceView2DTest::randomLineIsMeasuredInMetresWithCoordinates() {
    View v = seismicView(true);
    app::SliceView2D& view = v.view;
    const scene::SurveyFrame frame = view.frame();
    const std::vector<volume::IndexPoint> points = {frame.mapIndexOf(100, 300),
                                                    frame.mapIndexOf(110, 305)};
    view.setSection(volume::randomLineSection(v.area->volume.dims(), frame.indexMetric(),
                                              frame.verticalDataAxis(), points));
    // 5 inlines of 25 m and 5 crosslines of 12.5 m.
    const int last = view.sliceImage().width() - 1;
    QVERIFY2(
        view.describe(view.widgetPosition({last + 0.5, 0.5})).endsWith("139.8 m along the section"),
        qPrintable(view.describe(view.widgetPosition({last + 0.5, 0.5}))));
}

void SliceView2DTest::krigedRandomLineHasZUp() {
    View v(krigedWorkArea(), krigedValue(0, 0, 0), krigedValue(kKx - 1, kKy - 1, kKz - 1));
    app::SliceView2D& view = v.view;
    const scene::SurveyFrame frame = view.frame();
    const std::vector<volume::IndexPoint> points = {frame.mapIndexOf(500, 1000),
                                                    frame.mapIndexOf(600, 1060)};
    view.setSection(volume::randomLineSection(v.area->volume.dims(), frame.indexMetric(),
                                              frame.verticalDataAxis(), points));
    QCOMPARE(view.sliceImage().height(), static_cast<int>(kKz));
    QVERIFY(view.section().down[2] < 0.0);
    // The top row is the highest z, as on the axis sections.
    QCOMPARE(view.describe(view.widgetPosition({0.5, 0.5})),
             QString("x 500.0 m, y 1000.0 m, z -200.0 m: %1, 0 m along the section")
                 .arg(krigedValue(0, 0, kKz - 1), 0, 'g', 5));
    const int last = view.sliceImage().width() - 1;
    QVERIFY(view.describe(view.widgetPosition({last + 0.5, kKz - 0.5}))
                .startsWith("x 600.0 m, y 1060.0 m, z -400.0 m"));
}

void SliceView2DTest::obliquePlaneLeavesOutsideAsBackground() {
    View v = seismicView();
    app::SliceView2D& view = v.view;
    const scene::SurveyFrame frame = view.frame();
    const volume::Dims dims = v.area->volume.dims();
    // A plane turned about every axis, through the middle of the volume.
    const volume::PlaneAxes axes = frame.sectionPlaneAxes({1.0, 0.7, 0.4});
    const volume::IndexPoint middle{(kSamples - 1) / 2.0, (kCrosslines - 1) / 2.0,
                                    (kInlines - 1) / 2.0};
    const volume::Section plane = volume::planeSection(dims, frame.indexMetric(), middle, axes);
    QVERIFY(!plane.empty());
    view.setSection(plane);
    const QImage& image = view.sliceImage();
    QCOMPARE(image.size(),
             QSize(static_cast<int>(plane.columnCount()), static_cast<int>(plane.rows)));
    int outside = 0;
    int inside = 0;
    QPoint outsidePixel;
    for (int c = 0; c < image.width(); ++c) {
        for (int r = 0; r < image.height(); ++r) {
            const float value = volume::sampleAt(v.area->volume, plane.pointAt(c, r));
            if (std::isfinite(value)) {
                QCOMPARE(qAlpha(image.pixel(c, r)), 255);
                ++inside;
            } else {
                QCOMPARE(qAlpha(image.pixel(c, r)), 0);
                outsidePixel = {c, r};
                ++outside;
            }
        }
    }
    QVERIFY(inside > 0);
    QVERIFY(outside > 0);
    // The background shows there in what is drawn, and the cursor says where it is.
    const QImage drawn = view.render(view.size());
    QCOMPARE(drawn.pixel(pixelAt(view, outsidePixel.x(), outsidePixel.y())),
             view.palette().window().color().rgb());
    QVERIFY(view.describe(pixelAt(view, outsidePixel.x(), outsidePixel.y()))
                .contains("outside the survey"));
}

void SliceView2DTest::nodesArePickedOnTheTimeSlice() {
    View v = seismicView();
    app::SliceView2D& view = v.view;
    view.show();
    view.setSlice(scene::SliceAxis::TimeSlice, 10);
    view.setNodePicking(true);
    QVERIFY(view.nodePicking());
    QSignalSpy drawn(&view, &app::SliceView2D::randomLineDrawn);
    QVERIFY(drawn.isValid());
    // A map: inlines across, crosslines up. Inline index 1 crossline index 2 is inline 102,
    // crossline 302.
    const auto click = [&](int inlineIndex, int crosslineIndex) {
        QTest::mouseClick(&view, Qt::LeftButton, {},
                          pixelAt(view, inlineIndex, kCrosslines - 1 - crosslineIndex));
    };
    const QRectF before = view.visibleRect();
    click(1, 2);
    click(4, 9);
    click(4, 9);  // the same trace again adds nothing
    click(8, 3);
    QCOMPARE(view.pickedNodes(), (app::MapNodes{{102, 302}, {108, 309}, {116, 303}}));
    QCOMPARE(view.visibleRect(), before);
    // A drag adds a node where it was pressed and does not zoom while picking.
    QTest::mousePress(&view, Qt::LeftButton, {}, pixelAt(view, 6, 6));
    QMouseEvent move(QEvent::MouseMove, pixelAt(view, 9, 1), Qt::NoButton, Qt::LeftButton,
                     Qt::NoModifier);
    QApplication::sendEvent(&view, &move);
    QTest::mouseRelease(&view, Qt::LeftButton, {}, pixelAt(view, 9, 1));
    QCOMPARE(view.visibleRect(), before);
    QCOMPARE(view.pickedNodes().size(), std::size_t{4});
    // Backspace takes it back; Enter finishes.
    QTest::keyClick(&view, Qt::Key_Backspace);
    QCOMPARE(view.pickedNodes().size(), std::size_t{3});
    QTest::keyClick(&view, Qt::Key_Return);
    QCOMPARE(drawn.count(), 1);
    QCOMPARE(qvariant_cast<app::MapNodes>(drawn.at(0).at(0)),
             (app::MapNodes{{102, 302}, {108, 309}, {116, 303}}));
    QVERIFY(view.pickedNodes().empty());
    // Picking off: the left button zooms again.
    view.setNodePicking(false);
    QTest::mousePress(&view, Qt::LeftButton, {}, pixelAt(view, 1, 1));
    QMouseEvent drag(QEvent::MouseMove, pixelAt(view, 8, 9), Qt::NoButton, Qt::LeftButton,
                     Qt::NoModifier);
    QApplication::sendEvent(&view, &drag);
    QTest::mouseRelease(&view, Qt::LeftButton, {}, pixelAt(view, 8, 9));
    QVERIFY(view.visibleRect() != before);
    QVERIFY(view.pickedNodes().empty());
}

void SliceView2DTest::doubleClickFinishesAndEscapeDrops() {
    View v = seismicView();
    app::SliceView2D& view = v.view;
    view.show();
    view.setSlice(scene::SliceAxis::TimeSlice, 0);
    view.setNodePicking(true);
    QSignalSpy drawn(&view, &app::SliceView2D::randomLineDrawn);
    QTest::mouseClick(&view, Qt::LeftButton, {}, pixelAt(view, 0, kCrosslines - 1));
    QTest::keyClick(&view, Qt::Key_Return);  // one node is no line
    QCOMPARE(drawn.count(), 0);
    QTest::keyClick(&view, Qt::Key_Escape);
    QVERIFY(view.pickedNodes().empty());
    QTest::mouseClick(&view, Qt::LeftButton, {}, pixelAt(view, 0, kCrosslines - 1));
    // Drawn over the map: the marker in yellow.
    const QImage withNode = view.render(view.size());
    const QRgb marker = withNode.pixel(pixelAt(view, 0, kCrosslines - 1));
    QVERIFY2(qRed(marker) > 200 && qGreen(marker) > 200 && qBlue(marker) < 80,
             qPrintable(QString::number(marker, 16)));
    QTest::mouseDClick(&view, Qt::LeftButton, {}, pixelAt(view, kInlines - 1, 0));
    QCOMPARE(drawn.count(), 1);
    QCOMPARE(qvariant_cast<app::MapNodes>(drawn.at(0).at(0)),
             (app::MapNodes{{100, 300}, {118, 311}}));
    // On an inline there is no map to pick on: a click does nothing to the nodes.
    view.setSlice(scene::SliceAxis::InLine, 2);
    QTest::mouseClick(&view, Qt::LeftButton, {}, pixelAt(view, 3, 3));
    QVERIFY(view.pickedNodes().empty());
}

void SliceView2DTest::krigedNodesAreGridCoordinates() {
    View v(krigedWorkArea(), krigedValue(0, 0, 0), krigedValue(kKx - 1, kKy - 1, kKz - 1));
    app::SliceView2D& view = v.view;
    view.show();
    view.setSlice(scene::SliceAxis::TimeSlice, 1);
    view.setNodePicking(true);
    // x across, y up.
    QTest::mouseClick(&view, Qt::LeftButton, {}, pixelAt(view, 2, kKy - 1 - 1));
    QTest::mouseClick(&view, Qt::LeftButton, {}, pixelAt(view, 7, kKy - 1 - 5));
    QCOMPARE(view.pickedNodes(), (app::MapNodes{{550, 1020}, {675, 1100}}));
}

// Whether a colour is near (r, g, b), each within 40 of 255.
bool near(QRgb c, int r, int g, int b) {
    return std::abs(qRed(c) - r) < 40 && std::abs(qGreen(c) - g) < 40 &&
           std::abs(qBlue(c) - b) < 40;
}

void SliceView2DTest::colorBarShowsTheMapItsRangeAndTheArray() {
    View v = seismicView();
    app::SliceView2D& view = v.view;
    view.setColorMap(scene::ColorMap(scene::ColorMapName::Seismic, {-5.0, 5.0}));
    view.setSlice(scene::SliceAxis::InLine, 2);
    QCOMPARE(view.colorBarTitle(), QString("amplitude"));
    QStringList labels = view.colorBarLabels();
    QVERIFY2(labels.size() >= 3, qPrintable(labels.join(" ")));
    QCOMPARE(labels.front(), QString("5"));
    QCOMPARE(labels.back(), QString("-5"));
    QVERIFY2(labels.contains("0"), qPrintable(labels.join(" ")));
    // Beside the section, not over it, inside the view.
    const QRect area(QPoint(0, 0), view.size());
    const QRectF bar = view.colorBarRect(area);
    QVERIFY(!bar.isEmpty());
    QVERIFY(view.widgetPosition(QPointF(view.sliceImage().width(), 0)).x() < bar.left());
    QVERIFY(bar.right() < area.right());
    // Drawn in the map's colours: blue at the high end (top), white at zero, red at the low end.
    const QImage image = view.render(view.size());
    const int x = static_cast<int>(bar.center().x());
    QVERIFY(near(image.pixel(x, static_cast<int>(bar.top()) + 3), 0, 0, 255));
    QVERIFY(near(image.pixel(x, static_cast<int>(bar.center().y())), 255, 255, 255));
    QVERIFY(near(image.pixel(x, static_cast<int>(bar.bottom()) - 3), 255, 0, 0));
    // It follows the colour map and its range.
    view.setColorMap(scene::ColorMap(scene::ColorMapName::Grey, {-1234.4, 1234.4}));
    labels = view.colorBarLabels();
    QCOMPARE(labels.front(), QString("1234"));  // four digits: the clip as it is, not rounded
    QCOMPARE(labels.back(), QString("-1234"));
    const QImage grey = view.render(view.size());
    const QRectF greyBar = view.colorBarRect(area);
    QVERIFY(near(
        grey.pixel(static_cast<int>(greyBar.center().x()), static_cast<int>(greyBar.top()) + 3),
        255, 255, 255));
    QVERIFY(near(
        grey.pixel(static_cast<int>(greyBar.center().x()), static_cast<int>(greyBar.bottom()) - 3),
        0, 0, 0));
    // No section, no bar.
    view.setWorkArea(nullptr);
    QVERIFY(view.colorBarRect(area).isEmpty());
}

void SliceView2DTest::colorBarOfKrigedArraysAndFormations() {
    auto area = krigedWorkArea();
    area->manifest.volume.array = "estimate";
    std::vector<float> variance(area->volume.dims().count(), 0.5f);
    area->arrays.emplace_back("variance",
                              volume::Volume::fromSamples(area->volume.dims(), variance));
    View v(area, 1.0, 2.0);
    app::SliceView2D& view = v.view;
    view.setSlice(scene::SliceAxis::InLine, 2);
    QCOMPARE(view.colorBarTitle(), QString("estimate"));
    QCOMPARE(view.colorBarLabels().front(), QString("2"));
    view.setShownVolume(area->arrays.front().second);
    QCOMPARE(view.colorBarTitle(), QString("variance"));
    // Formation codes are named, not numbered.
    area->manifest.formations = {{1, "topo", ""}, {2, "etchegoin", ""}, {3, "macoma", ""}};
    view.setShownVolume(area->volume, true);
    view.setColorMap(scene::categoricalColorMap({1, 2, 3}));
    QCOMPARE(view.colorBarLabels(), (QStringList{"macoma", "etchegoin", "topo"}));
}

int main(int argc, char** argv) {
    // Nothing here needs a display.
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
        qputenv("QT_QPA_PLATFORM", "offscreen");
    }
    QApplication app(argc, argv);
    SliceView2DTest test;
    return QTest::qExec(&test, argc, argv);
}

#include "SliceView2DTest.moc"
