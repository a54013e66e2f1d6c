// Boreholes in a kriged work area's scene: a tube down each hole in its formations' colours (grey
// where no interval is known), the name above the collar, placed in the grid's coordinates where
// the kriged samples at the same x, y, z are; hidden, replaced and removed without leaving props
// behind; refused in a seismic work area. Rendered offscreen through OSMesa.

#include <gtest/gtest.h>
#include <vtkCamera.h>
#include <vtkPropCollection.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "SceneTestSupport.h"
#include "TestSupport.h"
#include "seisview/scene/OffscreenWindow.h"
#include "seisview/scene/Scene.h"
#include "seisview/volume/WorkAreaVolume.h"
#include "seisview/workarea/AmplitudeTally.h"
#include "seisview/workarea/Manifest.h"
#include "seisview/workarea/Vti.h"
#include "seisview/workarea/WorkAreaWriter.h"

namespace seisview::scene {
namespace {

using test::displayed;

// KrigedSceneTest's grid at twice its resolution: 39 x 31 x 23 nodes, x from 1000 every 50 m,
// y from 5000 every 25 m, z (elevation) from -900 every 15 m up to -570.
constexpr std::int64_t kNx = 39, kNy = 31, kNz = 23;
constexpr std::array<double, 3> kFirst = {1000.0, 5000.0, -900.0};
constexpr std::array<double, 3> kStep = {50.0, 25.0, 15.0};
constexpr double kPi = 3.14159265358979323846;

// The formations' surfaces: the top of the shale (sand above it) and the top of the basement.
double shaleTop(double x, double y) {
    return -680.0 + 45.0 * std::sin(1.3 * kPi * (x - 1000.0) / 1900.0) + 0.08 * (y - 5000.0);
}
double basementTop(double x, double y) {
    return -800.0 + 30.0 * std::cos(2.0 * kPi * (x - 1000.0) / 1900.0 + kPi * (y - 5000.0) / 750.0);
}
int codeAtPoint(double x, double y, double z) {
    return z > shaleTop(x, y) ? 1 : z > basementTop(x, y) ? 2 : 3;
}
float formationAt(std::int64_t i, std::int64_t j, std::int64_t k) {
    return static_cast<float>(codeAtPoint(kFirst[0] + kStep[0] * static_cast<double>(i),
                                          kFirst[1] + kStep[1] * static_cast<double>(j),
                                          kFirst[2] + kStep[2] * static_cast<double>(k)));
}

// Indicator kriging's most probable formation, written as `seis krige` writes it; formations 1
// sand, 2 shale, 3 basement.
volume::OpenWorkArea krigedFormations() {
    // Kept until the tests end: the ray caster may cache derived copies in the work area.
    static test::TempDir dir;
    static int made = 0;
    const std::string folder = (dir / ("wells" + std::to_string(++made))).string();
    const std::array<std::int64_t, 3> dims = {kNx, kNy, kNz};
    workarea::WorkAreaWriter writer(folder, false, 0);
    workarea::Manifest m;
    m.kind = workarea::WorkAreaKind::Kriged;
    m.source.path = "/data/tops.csv";
    m.volume.array = "formation";
    m.volume.axes = {"x", "y", "z"};
    m.grid = {workarea::GridAxis{"x", kFirst[0], kStep[0], kNx, "m"},
              workarea::GridAxis{"y", kFirst[1], kStep[1], kNy, "m"},
              workarea::GridAxis{"z", kFirst[2], kStep[2], kNz, "m"}};
    m.formations = {{1, "sand", ""}, {2, "shale", ""}, {3, "basement", ""}};
    m.krigingJson = R"({"method":"indicator"})";
    std::vector<float> values;
    for (std::int64_t k = 0; k < kNz; ++k) {
        for (std::int64_t j = 0; j < kNy; ++j) {
            for (std::int64_t i = 0; i < kNx; ++i) {
                values.push_back(formationAt(i, j, k));
            }
        }
    }
    const workarea::VtiLayout layout = workarea::vtiLayout(dims, kFirst, kStep, m.volume.array);
    writer.addVolume(workarea::kVolumeName, layout).write(0, values.data(), values.size());
    m.volume.offset = layout.dataOffset;
    workarea::AmplitudeTally tally;
    tally.add(values.data(), values.size());
    m.statistics = tally.statistics();
    writer.addFile(workarea::kManifestName, workarea::toJson(m));
    writer.commit();
    return volume::openWorkArea(folder);
}

// The colour the slices and the legend give a formation code (its place in the manifest).
std::array<unsigned char, 3> formationColour(int code) {
    const render::Rgb c = categoricalColor(static_cast<std::size_t>(code - 1));
    const auto byte = [](double v) { return static_cast<unsigned char>(std::lround(v * 255.0)); };
    return {byte(c.r), byte(c.g), byte(c.b)};
}
render::Rgb rgbOf(const std::array<unsigned char, 3>& c) {
    return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
}
const render::Rgb kGrey = {150 / 255.0, 150 / 255.0, 150 / 255.0};  // no interval known
const render::Rgb kBlack = {0.0, 0.0, 0.0};

WellDisplay::Interval interval(double top, double base, int code) {
    static const char* const names[] = {"", "sand", "shale", "basement"};
    return {top, base, formationColour(code), names[code]};
}

// A well down to `depthZ` through the formations as the surfaces have them at its place, the
// collar 10 m above the grid's top; `skip`: a formation code whose interval is not known.
WellDisplay wellThrough(const std::string& name, double x, double y, double depthZ = -880.0,
                        int skip = 0) {
    WellDisplay w;
    w.name = name;
    w.x = x;
    w.y = y;
    w.collarZ = -560.0;
    const double s1 = shaleTop(x, y);
    const double s2 = basementTop(x, y);
    const std::pair<double, double> spans[] = {{w.collarZ, s1}, {s1, s2}, {s2, depthZ}};
    for (int code = 1; code <= 3; ++code) {
        const auto [top, base] = spans[code - 1];
        if (code != skip && base < top) {
            w.intervals.push_back(interval(top, base, code));
        }
    }
    return w;
}

Scene::Options options(double verticalScale = 1.0) {
    Scene::Options o;
    o.verticalScale = verticalScale;
    o.threads = 2;
    return o;
}

struct Shown {
    explicit Shown(const Scene::Options& o = options(), int width = 240, int height = 180)
        : window(width, height), scene(krigedFormations(), o) {
        window.addRenderer(scene.renderer());
    }
    ~Shown() { window.removeRenderer(scene.renderer()); }
    render::Image frame() {
        scene.renderer()->ResetCameraClippingRange();
        window.render();
        return window.image();
    }
    // Only the wells: no volume, no slices, no legend.
    void wellsAlone() {
        scene.setVolumeVisible(false);
        for (SliceId id : scene.slices()) {
            scene.setSliceVisible(id, false);
        }
        scene.setLegendVisible(false);
    }
    // Looking along an axis with a parallel camera, `halfHeight` world units above and below the
    // centre of the view.
    void lookAlong(SliceAxis axis, double halfHeight) {
        scene.viewAlong(axis);
        vtkCamera* camera = scene.renderer()->GetActiveCamera();
        camera->ParallelProjectionOn();
        camera->SetParallelScale(halfHeight);
    }
    std::array<double, 2> at(double x, double y, double z) {
        // The world as the frame documents it for a kriged grid: x, y and z times the scale.
        return displayed(scene.renderer(), {x, y, scene.frame().verticalScale * z});
    }
    int props() { return scene.renderer()->GetViewProps()->GetNumberOfItems(); }
    OffscreenWindow window;
    Scene scene;
};

const float* pixelAt(const render::Image& image, const std::array<double, 2>& at) {
    return image.pixel(static_cast<int>(std::lround(at[0])), static_cast<int>(std::lround(at[1])));
}

bool isColor(const float* p, const render::Rgb& c, double tolerance = 3.0 / 255.0) {
    return std::fabs(p[0] - c.r) <= tolerance && std::fabs(p[1] - c.g) <= tolerance &&
           std::fabs(p[2] - c.b) <= tolerance;
}

std::string describe(const float* p) {
    return "(" + std::to_string(std::lround(p[0] * 255)) + ", " +
           std::to_string(std::lround(p[1] * 255)) + ", " +
           std::to_string(std::lround(p[2] * 255)) + ")";
}

// Pixels of the image within `tolerance` of a colour.
int countColor(const render::Image& image, const render::Rgb& c, double tolerance = 3.0 / 255.0) {
    int n = 0;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            n += isColor(image.pixel(x, y), c, tolerance) ? 1 : 0;
        }
    }
    return n;
}

// Pixels of two images of one size that differ by more than `tolerance` in a channel.
int differingPixels(const render::Image& a, const render::Image& b, double tolerance) {
    int n = 0;
    for (int y = 0; y < a.height; ++y) {
        for (int x = 0; x < a.width; ++x) {
            n += isColor(a.pixel(x, y), {b.pixel(x, y)[0], b.pixel(x, y)[1], b.pixel(x, y)[2]},
                         tolerance)
                     ? 0
                     : 1;
        }
    }
    return n;
}

// White pixels (a name's text) in a box 61 pixels wide from `yFrom` to `yTo` pixels above a point.
int textAbove(const render::Image& image, const std::array<double, 2>& at, int yFrom, int yTo) {
    int n = 0;
    const int x0 = static_cast<int>(std::lround(at[0]));
    const int y0 = static_cast<int>(std::lround(at[1]));
    for (int y = std::max(0, y0 + yFrom); y <= std::min(image.height - 1, y0 + yTo); ++y) {
        for (int x = std::max(0, x0 - 30); x <= std::min(image.width - 1, x0 + 30); ++x) {
            const float* p = image.pixel(x, y);
            n += std::min({p[0], p[1], p[2]}) > 0.85f ? 1 : 0;
        }
    }
    return n;
}

bool sameImage(const render::Image& a, const render::Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba == b.rgba;
}

// --- Without rendering ----------------------------------------------------------------------

TEST(WellScene, SurveysWithoutCoordinatesRefuseWells) {
    Scene scene(test::syntheticWorkArea());
    try {
        scene.setWells({wellThrough("A-1", 1500.0, 5300.0)});
        FAIL() << "no exception";
    } catch (const std::logic_error& e) {
        EXPECT_NE(std::string(e.what()).find("no coordinates"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(scene.wells().empty());
}

TEST(WellScene, WellsAreKeptReplacedAndRemovedWithoutLeakingProps) {
    Scene scene(krigedFormations(), options());
    const int before = scene.renderer()->GetViewProps()->GetNumberOfItems();
    EXPECT_TRUE(scene.wells().empty());
    EXPECT_TRUE(scene.wellsVisible());
    scene.setWells({wellThrough("A-1", 1500.0, 5300.0), wellThrough("B-2", 2500.0, 5600.0)});
    ASSERT_EQ(scene.wells().size(), 2u);
    EXPECT_EQ(scene.wells()[1].name, "B-2");
    const int shown = scene.renderer()->GetViewProps()->GetNumberOfItems();
    EXPECT_EQ(shown, before + 3) << "one tube prop for all wells, a label per well";
    for (int again = 0; again < 3; ++again) {
        scene.setWells({wellThrough("C-3", 1200.0, 5100.0), wellThrough("D-4", 2800.0, 5700.0)});
        EXPECT_EQ(scene.renderer()->GetViewProps()->GetNumberOfItems(), shown);
    }
    EXPECT_EQ(scene.wells()[0].name, "C-3");
    scene.setWells({});
    EXPECT_TRUE(scene.wells().empty());
    EXPECT_EQ(scene.renderer()->GetViewProps()->GetNumberOfItems(), before);
}

TEST(WellScene, BadWellsAreRefusedAndTheOldOnesKept) {
    Scene scene(krigedFormations(), options());
    scene.setWells({wellThrough("A-1", 1500.0, 5300.0)});
    WellDisplay nowhere = wellThrough("X", 1500.0, 5300.0);
    nowhere.x = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(scene.setWells({nowhere}), std::invalid_argument);
    WellDisplay upsideDown = wellThrough("Y", 1500.0, 5300.0);
    std::swap(upsideDown.intervals[1].topZ, upsideDown.intervals[1].baseZ);
    try {
        scene.setWells({upsideDown});
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("'Y'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("shale"), std::string::npos) << e.what();
    }
    ASSERT_EQ(scene.wells().size(), 1u);
    EXPECT_EQ(scene.wells()[0].name, "A-1");
}

TEST(WellScene, TheCameraStillFramesTheVolume) {
    Scene scene(krigedFormations(), options());
    vtkCamera* camera = scene.renderer()->GetActiveCamera();
    double position[3];
    double focal[3];
    camera->GetPosition(position);
    camera->GetFocalPoint(focal);
    // A well far outside the grid and far deeper.
    scene.setWells({wellThrough("Far", 9000.0, 9000.0, -5000.0)});
    scene.resetCamera();
    for (int c = 0; c < 3; ++c) {
        EXPECT_DOUBLE_EQ(camera->GetPosition()[c], position[c]);
        EXPECT_DOUBLE_EQ(camera->GetFocalPoint()[c], focal[c]);
    }
    // Its whole length within the clipping range, so that it is not cut off.
    double range[2];
    camera->GetClippingRange(range);
    const double* eye = camera->GetPosition();
    const double* d = camera->GetDirectionOfProjection();
    for (const double z : {-560.0, -5000.0}) {
        const double p[3] = {9000.0, 9000.0, z};
        const double depth =
            (p[0] - eye[0]) * d[0] + (p[1] - eye[1]) * d[1] + (p[2] - eye[2]) * d[2];
        EXPECT_GT(depth, range[0]) << z;
        EXPECT_LT(depth, range[1]) << z;
    }
}

// --- Rendered -------------------------------------------------------------------------------

TEST(WellSceneRender, ATubeStandsAtItsWellsXY) {
    Shown s;
    s.wellsAlone();
    // Inside the grid, and one beyond its last y (5750).
    const WellDisplay inside = wellThrough("", 1700.0, 5250.0);
    const WellDisplay outside = wellThrough("", 2300.0, 5820.0);
    s.scene.setWells({inside, outside});
    s.lookAlong(SliceAxis::TimeSlice, 500.0);
    const render::Image image = s.frame();
    for (const WellDisplay& w : {inside, outside}) {
        SCOPED_TRACE("y " + std::to_string(w.y));
        // From above: the top of the hole, in the first formation's colour.
        const float* p = pixelAt(image, s.at(w.x, w.y, w.collarZ));
        EXPECT_TRUE(isColor(p, rgbOf(w.intervals.front().colour))) << describe(p);
    }
    // Far from both: the background.
    for (const auto& [x, y] : {std::pair<double, double>{1100.0, 5050.0}, {2300.0, 5700.0}}) {
        const float* p = pixelAt(image, s.at(x, y, -560.0));
        EXPECT_TRUE(isColor(p, kBlack, 0.0)) << x << ", " << y << ": " << describe(p);
    }
    // Thin: the tube's radius is 0.7% of the grid's diagonal in the world (14.5 m). Seen closely
    // from straight above the well, 0.9 pixels a metre.
    vtkCamera* camera = s.scene.renderer()->GetActiveCamera();
    camera->SetFocalPoint(inside.x, inside.y, camera->GetFocalPoint()[2]);
    camera->SetPosition(inside.x, inside.y, camera->GetPosition()[2]);
    camera->SetParallelScale(100.0);
    const render::Image close = s.frame();
    const double radius = 0.007 * std::hypot(1900.0, 750.0, 330.0) * close.height / 200.0;
    const std::array<double, 2> centre = s.at(inside.x, inside.y, inside.collarZ);
    const render::Rgb rim = {0.05, 0.05, 0.05};  // around the tube, 0.3 of its radius wide
    for (const auto& [dx, dy] : {std::pair<double, double>{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}}) {
        const auto out = [&, dx = dx, dy = dy](double r) {
            return pixelAt(close, {centre[0] + dx * r, centre[1] + dy * r});
        };
        EXPECT_FALSE(isColor(out(radius - 1.5), rim, 0.1)) << describe(out(radius - 1.5));
        EXPECT_TRUE(isColor(out(1.15 * radius), rim)) << describe(out(1.15 * radius));
        EXPECT_TRUE(isColor(out(1.3 * radius + 1.5), kBlack, 0.0))
            << describe(out(1.3 * radius + 1.5));
    }
}

TEST(WellSceneRender, EachFormationShowsAtItsHeights) {
    Shown s(options(2.0));  // the scene's vertical scale applies to the wells
    s.wellsAlone();
    // A hole whose shale is not known: grey between the sand's base and the basement's top.
    const WellDisplay w = wellThrough("", 1900.0, 5400.0, -880.0, 2);
    ASSERT_EQ(w.intervals.size(), 2u);
    s.scene.setWells({w});
    // From the low-y side: x to the right, z up.
    s.lookAlong(SliceAxis::CrossLine, 400.0);
    const render::Image image = s.frame();
    const double sand = 0.5 * (w.collarZ + shaleTop(w.x, w.y));
    const double gap = 0.5 * (shaleTop(w.x, w.y) + basementTop(w.x, w.y));
    const double basement = 0.5 * (basementTop(w.x, w.y) - 880.0);
    for (const auto& [z, colour, what] :
         {std::tuple<double, render::Rgb, const char*>{sand, rgbOf(formationColour(1)), "sand"},
          {gap, kGrey, "no interval known"},
          {basement, rgbOf(formationColour(3)), "basement"}}) {
        const float* p = pixelAt(image, s.at(w.x, w.y, z));
        EXPECT_TRUE(isColor(p, colour, 4.0 / 255.0))
            << what << " at z " << z << ": " << describe(p);
    }
    // The tube runs from the collar to the deepest base, exactly: the column of pixels through
    // its axis is drawn from the collar's row down to the base's, not beyond.
    const auto top = s.at(w.x, w.y, w.collarZ);
    const auto bottom = s.at(w.x, w.y, -880.0);
    const int column = static_cast<int>(std::lround(top[0]));
    int highest = -1;
    int lowest = image.height;
    for (int y = 0; y < image.height; ++y) {
        if (!isColor(image.pixel(column, y), kBlack, 0.0)) {
            highest = std::max(highest, y);
            lowest = std::min(lowest, y);
        }
    }
    EXPECT_NEAR(highest, top[1], 1.0);
    EXPECT_NEAR(lowest, bottom[1], 1.0);
    // Beside the tube: nothing.
    EXPECT_TRUE(isColor(pixelAt(image, {top[0] + 8.0, 0.5 * (top[1] + bottom[1])}), kBlack, 0.0));
}

TEST(WellSceneRender, NamesShowAboveTheCollarsAndHidingRemovesEverything) {
    Shown s;
    s.wellsAlone();
    s.lookAlong(SliceAxis::TimeSlice, 500.0);
    const render::Image without = s.frame();
    const WellDisplay w = wellThrough("KB-7", 1900.0, 5400.0);
    s.scene.setWells({w});
    const render::Image with = s.frame();
    // White text in a box just above the collar on screen, none below it.
    const auto collar = s.at(w.x, w.y, w.collarZ);
    EXPECT_GT(textAbove(with, collar, 5, 25), 15) << "the name above the collar";
    EXPECT_EQ(textAbove(with, collar, -25, -5), 0) << "nothing below the collar";
    // Seen from the side too: the name stays above the collar.
    s.lookAlong(SliceAxis::InLine, 500.0);
    EXPECT_GT(textAbove(s.frame(), s.at(w.x, w.y, w.collarZ), 5, 25), 15);
    // Hidden: tubes and names gone, the frame as without wells.
    s.lookAlong(SliceAxis::TimeSlice, 500.0);
    s.scene.setWellsVisible(false);
    EXPECT_FALSE(s.scene.wellsVisible());
    EXPECT_TRUE(sameImage(s.frame(), without));
    // Wells set while hidden stay hidden; shown again, they are back.
    s.scene.setWells({w});
    EXPECT_TRUE(sameImage(s.frame(), without));
    s.scene.setWellsVisible(true);
    EXPECT_TRUE(sameImage(s.frame(), with));
    s.scene.setWells({});
    EXPECT_TRUE(sameImage(s.frame(), without));
}

// Two wells side by side whose names would overlap: the nearer (here the first) keeps its name,
// the other's is hidden; far enough apart, both show.
TEST(WellSceneRender, NamesThatWouldOverlapShowOnlyOnce) {
    Shown s;
    s.wellsAlone();
    s.lookAlong(SliceAxis::TimeSlice, 500.0);
    const WellDisplay first = wellThrough("Kimberlina-1", 1900.0, 5400.0);
    WellDisplay second = wellThrough("Kimberlina-2", 1900.0, 5400.0);
    s.scene.setWells({first});
    const render::Image alone = s.frame();
    s.scene.setWells({first, second});
    EXPECT_TRUE(sameImage(s.frame(), alone)) << "the second name drawn over the first";
    // Apart: the second's name shows above its own collar.
    second.x = 2600.0;
    s.scene.setWells({first, second});
    const render::Image apart = s.frame();
    EXPECT_GT(textAbove(apart, s.at(first.x, first.y, first.collarZ), 5, 25), 15);
    EXPECT_GT(textAbove(apart, s.at(second.x, second.y, second.collarZ), 5, 25), 15);
}

TEST(WellSceneRender, ReplacingTheWellsReplacesTheirColours) {
    Shown s;
    s.wellsAlone();
    s.lookAlong(SliceAxis::TimeSlice, 500.0);
    const std::array<unsigned char, 3> magenta = {255, 0, 255};
    WellDisplay old = wellThrough("Old", 1700.0, 5300.0);
    old.intervals.front().colour = magenta;
    s.scene.setWells({old});
    const int props = s.props();
    EXPECT_GT(countColor(s.frame(), rgbOf(magenta)), 5);
    WellDisplay next = wellThrough("New", 2300.0, 5500.0);
    s.scene.setWells({next});
    EXPECT_EQ(s.props(), props);
    const render::Image image = s.frame();
    EXPECT_EQ(countColor(image, rgbOf(magenta), 0.1), 0) << "the old well is gone";
    EXPECT_TRUE(isColor(pixelAt(image, s.at(next.x, next.y, next.collarZ)),
                        rgbOf(next.intervals.front().colour)));
}

TEST(WellSceneRender, NamesOfWellsBehindTheCameraAreNotShown) {
    Shown s;
    s.wellsAlone();
    const WellDisplay ahead = wellThrough("Ahead", 2600.0, 5400.0);
    const WellDisplay behind = wellThrough("Behind", 1200.0, 5400.0);
    // A perspective camera inside the grid, looking towards +x: one well ahead, one behind it.
    vtkCamera* camera = s.scene.renderer()->GetActiveCamera();
    camera->ParallelProjectionOff();
    camera->SetPosition(2000.0, 5400.0, -540.0);
    camera->SetFocalPoint(2600.0, 5400.0, -600.0);
    camera->SetViewUp(0.0, 0.0, 1.0);
    s.scene.setWells({ahead});
    const render::Image one = s.frame();
    EXPECT_GT(test::meanRgb(one), 0.0);
    s.scene.setWells({ahead, behind});
    // The same but for rounding (the clipping range now holds the well behind).
    const render::Image two = s.frame();
    EXPECT_EQ(differingPixels(two, one, 4.0 / 255.0), 0) << "no mirrored label of the well behind";
}

// --- Golden ---------------------------------------------------------------------------------

// The view a geologist opens: indicator kriging's formations on three slices (the horizontal one
// low, in the basement, so that the wells show above it), the legend, four wells with their
// names, from the default camera, at the app's vertical exaggeration. Cedar-3 has no shale
// interval: grey there.
TEST(WellSceneGolden, KrigedFormationsWithWells) {
    const volume::OpenWorkArea area = krigedFormations();
    Shown s(options(0.6 * SurveyFrame::automaticVerticalScale(area.manifest)), 640, 400);
    s.scene.setVolumeVisible(false);
    s.scene.setSliceIndex(*s.scene.primarySlice(SliceAxis::TimeSlice), 2);
    // Ash-1 in front of both vertical slices, Birch-2 and Cedar-3 beside them, Dune-4 behind both
    // (its name still shows).
    s.scene.setWells({wellThrough("Ash-1", 1450.0, 5600.0), wellThrough("Birch-2", 2700.0, 5550.0),
                      wellThrough("Cedar-3", 1150.0, 5100.0, -860.0, 2),
                      wellThrough("Dune-4", 2500.0, 5150.0, -840.0)});
    s.scene.resetCamera();
    EXPECT_TRUE(test::matchesGolden(s.frame(), "wells-kriged"));
}

}  // namespace
}  // namespace seisview::scene
