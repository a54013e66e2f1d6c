#include "SceneAnnotations.h"

#include <vtkActor2D.h>
#include <vtkAxisActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <vector>

namespace seisview::scene {

namespace {

using Vec3 = std::array<double, 3>;

constexpr double kPi = 3.14159265358979323846;

// Sizes on screen, in pixels.
constexpr double kLabelPixels = 11.0;   // the labels' (vtkVectorText) height
constexpr double kTitlePixels = 13.0;   // the titles'
constexpr double kTickPixels = 6.0;     // major ticks; minor ones half
constexpr double kLabelSpacing = 70.0;  // about one label per this many pixels along an axis
constexpr double kEndOnPixels = 30.0;   // an axis shorter than this on screen is hidden
constexpr double kArrowRadius = 34.0;   // the compass ring
constexpr double kArrowMargin = 14.0;   // from the viewport's lower left corner
constexpr double kBarWidth = 90.0;      // the colour bar's frame: its labels and the bar
constexpr double kBarHeight = 420.0;    // at most
constexpr double kBarMargin = 8.0;      // from the right edge

constexpr double kAxisGrey[3] = {0.85, 0.85, 0.85};
// The compass: a bluish ring, the needle's north half red, its south half light grey.
constexpr double kRingColour[3] = {0.55, 0.65, 0.8};
constexpr double kNorthColour[3] = {0.9, 0.15, 0.1};
constexpr double kSouthColour[3] = {0.8, 0.8, 0.8};

Vec3 sub(const Vec3& a, const Vec3& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double norm(const Vec3& a) {
    return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}
Vec3 unit(const Vec3& a) {
    const double n = norm(a);
    return n > 0.0 ? Vec3{a[0] / n, a[1] / n, a[2] / n} : Vec3{0.0, 0.0, 0.0};
}
Vec3 scaled(const Vec3& a, double s) {
    return {a[0] * s, a[1] * s, a[2] * s};
}

// A step of 1, 2 or 5 times a power of ten near span / count, never below `least` (a line
// axis labels whole lines); its minor ticks divide it in 5 (in 4 for a 2).
struct Ticks {
    double major = 1.0;
    double minor = 0.2;
};
Ticks niceTicks(double span, double count, double least) {
    const double raw = span / std::max(count, 1.0);
    if (!(raw > 0.0) || !std::isfinite(raw)) {
        return {1.0, 1.0};
    }
    const double power = std::pow(10.0, std::floor(std::log10(raw)));
    double mantissa = 10.0;
    for (const double m : {1.0, 2.0, 5.0}) {
        if (m * power >= raw * (1.0 - 1e-9)) {
            mantissa = m;
            break;
        }
    }
    Ticks t;
    t.major = mantissa * power;
    t.minor = t.major / (mantissa == 2.0 ? 4.0 : 5.0);
    if (least > 0.0 && t.major < least) {
        t.major = least;
    }
    if (least > 0.0 && t.minor < least) {
        t.minor = t.major;  // no ticks between lines
    }
    return t;
}

// A label: whole numbers as such, others with the decimals the step needs.
std::string labelOf(double value, double step) {
    std::ostringstream s;
    const double rounded = std::round(value);
    if (std::fabs(step - std::round(step)) < 1e-9 * std::max(1.0, step) &&
        std::fabs(value - rounded) < 1e-6 * std::max(1.0, std::fabs(step))) {
        s << static_cast<long long>(rounded);
    } else {
        const int decimals =
            std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 9);
        s << std::fixed << std::setprecision(decimals) << value;
    }
    std::string text = s.str();
    return text == "-0" ? "0" : text;
}

// "Inline", "Crossline", "Time (ms)" or "Depth (m)"; kriged "X (m)", ...
std::string axisTitleOf(const SurveyFrame& frame, SliceAxis axis) {
    std::string title = frame.axisTitle(axis);
    const std::string unit = frame.axisUnit(axis);
    if (!frame.kriged && axis == SliceAxis::TimeSlice && (unit == "m" || unit == "ft")) {
        title = "Depth";
    }
    return unit.empty() ? title : title + " (" + unit + ")";
}

}  // namespace

struct SceneAnnotations::Impl {
    vtkRenderer* renderer = nullptr;
    const SurveyFrame* frame = nullptr;
    volume::Dims dims;
    std::function<std::optional<ColorBarContent>()> colorBarContent;
    vtkNew<vtkCallbackCommand> beforeRender;
    unsigned long observer = 0;

    // Axes: InLine, CrossLine, TimeSlice.
    bool axesWanted = false;
    std::array<vtkSmartPointer<vtkAxisActor>, 3> axes;
    std::array<AxisAnnotation, 3> placed;
    // The labels each axis has, and those it wants this frame (values at its major ticks).
    std::array<std::vector<std::string>, 3> labelsBuilt;
    std::array<std::vector<std::string>, 3> labels;
    std::array<std::vector<double>, 3> labelValues;

    // The north arrow: the horizontal unit circle and the needle lying in the map plane, seen
    // as the camera sees them, and an N beyond the needle's tip.
    bool arrowWanted = false;
    vtkSmartPointer<vtkPolyData> compass;
    vtkSmartPointer<vtkActor2D> compassActor;
    vtkSmartPointer<vtkTextActor> north;

    bool barWanted = false;
    vtkSmartPointer<vtkScalarBarActor> bar;
    vtkSmartPointer<vtkLookupTable> barTable;
    std::optional<ColorBarContent> barShown;

    static void onStart(vtkObject*, unsigned long, void* self, void*) {
        static_cast<Impl*>(self)->placeAll();
    }

    void placeAll() {
        if (axesWanted) {
            placeAxes();
        }
        placeArrow();
        updateBar();
    }

    void observe() {
        if (observer == 0 && (axesWanted || arrowWanted || barWanted)) {
            observer = renderer->AddObserver(vtkCommand::StartEvent, beforeRender);
        }
    }

    std::array<double, 3> lastIndex() const {
        return {static_cast<double>(dims.samples - 1), static_cast<double>(dims.crosslines - 1),
                static_cast<double>(dims.inlines - 1)};
    }
    Vec3 worldAt(const std::array<double, 3>& index) const {
        return frame->worldOf(index[0], index[1], index[2]);
    }
    std::array<double, 3> display(const Vec3& world) const {
        renderer->SetWorldPoint(world[0], world[1], world[2], 1.0);
        renderer->WorldToDisplay();
        double d[3];
        renderer->GetDisplayPoint(d);
        return {d[0], d[1], d[2]};
    }
    // World length of one pixel at a point (perspective: at its distance from the camera).
    double worldPerPixel(const Vec3& at) const {
        vtkCamera* camera = renderer->GetActiveCamera();
        const int* size = renderer->GetSize();
        const double height = size[1] > 0 ? size[1] : 1.0;
        if (camera->GetParallelProjection() != 0) {
            return 2.0 * camera->GetParallelScale() / height;
        }
        double eye[3];
        camera->GetPosition(eye);
        const double distance = norm(sub(at, {eye[0], eye[1], eye[2]}));
        return 2.0 * std::tan(camera->GetViewAngle() * kPi / 360.0) * distance / height;
    }

    // --- Axes ---------------------------------------------------------------------------------

    // The survey's box in the world: every axis's bounds, as VTK's cube axes give theirs, so
    // that the camera's clipping range holds the edges (the top face, say, when only a deep
    // time slice is shown).
    std::array<double, 6> surveyBounds() const {
        const std::array<double, 3> last = lastIndex();
        std::array<double, 6> b{HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
        for (int corner = 0; corner < 8; ++corner) {
            const Vec3 w = worldAt({(corner & 1) ? last[0] : 0.0, (corner & 2) ? last[1] : 0.0,
                                    (corner & 4) ? last[2] : 0.0});
            for (std::size_t c = 0; c < 3; ++c) {
                b[2 * c] = std::min(b[2 * c], w[c]);
                b[2 * c + 1] = std::max(b[2 * c + 1], w[c]);
            }
        }
        return b;
    }

    vtkSmartPointer<vtkAxisActor> makeAxis() {
        auto a = vtkSmartPointer<vtkAxisActor>::New();
        a->SetCalculateLabelOffset(0);  // deprecated in 9.1: warns unless off
        a->SetCalculateTitleOffset(0);
        a->SetTickLocationToOutside();  // away from the data
        a->SetExponentVisibility(false);
        a->SetDrawGridlines(0);
        a->SetLabelOffset(4.0);
        a->SetTitleOffset(10.0);
        a->SetScreenSize(kLabelPixels);
        a->GetProperty()->SetColor(kAxisGrey[0], kAxisGrey[1], kAxisGrey[2]);
        a->GetAxisLinesProperty()->SetColor(kAxisGrey[0], kAxisGrey[1], kAxisGrey[2]);
        a->GetTitleTextProperty()->SetColor(1.0, 1.0, 1.0);
        a->GetLabelTextProperty()->SetColor(kAxisGrey[0], kAxisGrey[1], kAxisGrey[2]);
        a->SetPickable(0);
        renderer->AddActor(a);
        return a;
    }

    // The axes exist with their bounds as soon as they are wanted, so that a camera's clipping
    // range worked out from the props before the first frame holds them; the frame places them.
    void makeAxes() {
        const std::array<double, 3> last = lastIndex();
        for (std::size_t a = 0; a < 3; ++a) {
            if (axes[a] == nullptr) {
                axes[a] = makeAxis();
                std::array<double, 3> end{0.0, 0.0, 0.0};
                end[static_cast<std::size_t>(frame->dataAxis(static_cast<SliceAxis>(a)))] =
                    last[static_cast<std::size_t>(frame->dataAxis(static_cast<SliceAxis>(a)))];
                const Vec3 p1 = worldAt({0.0, 0.0, 0.0});
                const Vec3 p2 = worldAt(end);
                axes[a]->SetPoint1(p1[0], p1[1], p1[2]);
                axes[a]->SetPoint2(p2[0], p2[1], p2[2]);
                axes[a]->SetCamera(renderer->GetActiveCamera());
            }
            axes[a]->SetBounds(surveyBounds().data());
            axes[a]->SetVisibility(1);
        }
    }

    // Places each axis on the survey edge that reads best from the camera now: a horizontal
    // axis on the top face, on the edge further from the picture's centre (an outline edge,
    // its labels outside the picture of the survey); the vertical axis on the leftmost vertical
    // edge. An axis seen end on is hidden.
    void placeAxes() {
        if (renderer->GetVTKWindow() == nullptr) {
            return;  // placed at the first frame: the screen decides
        }
        const SurveyFrame& f = *frame;
        const std::array<double, 3> last = lastIndex();
        std::array<double, 3> centreIndex{0.5 * last[0], 0.5 * last[1], 0.5 * last[2]};
        const auto centre = display(worldAt(centreIndex));
        const Vec3 eye = [&] {
            double e[3];
            renderer->GetActiveCamera()->GetPosition(e);
            return Vec3{e[0], e[1], e[2]};
        }();
        // Unit world directions of increasing index.
        std::array<Vec3, 3> dirs;
        const Vec3 origin = worldAt({0.0, 0.0, 0.0});
        for (int k = 0; k < 3; ++k) {
            std::array<double, 3> step{0.0, 0.0, 0.0};
            step[static_cast<std::size_t>(k)] = 1.0;
            dirs[static_cast<std::size_t>(k)] = unit(sub(worldAt(step), origin));
        }
        const int vertical = f.verticalDataAxis();
        // The top of the survey along the vertical index axis (time 0, or a grid's highest z).
        const double top = dirs[static_cast<std::size_t>(vertical)][2] > 0.0
                               ? last[static_cast<std::size_t>(vertical)]
                               : 0.0;
        const double diagonal = norm(sub(worldAt(last), origin));

        for (int a = 0; a < 3; ++a) {
            const auto axis = static_cast<SliceAxis>(a);  // InLine, CrossLine, TimeSlice
            const int d = f.dataAxis(axis);
            const auto du = static_cast<std::size_t>(d);
            int others[2];
            for (int k = 0, n = 0; k < 3; ++k) {
                if (k != d) {
                    others[n++] = k;
                }
            }
            // Candidate edges: the index of the two other axes at either end.
            std::vector<std::array<double, 3>> candidates;
            for (const double p : {0.0, 1.0}) {
                for (const double q : {0.0, 1.0}) {
                    std::array<double, 3> at{0.0, 0.0, 0.0};
                    at[static_cast<std::size_t>(others[0])] =
                        p * last[static_cast<std::size_t>(others[0])];
                    at[static_cast<std::size_t>(others[1])] =
                        q * last[static_cast<std::size_t>(others[1])];
                    if (axis != SliceAxis::TimeSlice &&
                        at[static_cast<std::size_t>(vertical)] != top) {
                        continue;
                    }
                    candidates.push_back(at);
                }
            }
            double bestScore = -HUGE_VAL;
            std::array<double, 3> best = candidates.front();
            for (std::array<double, 3> at : candidates) {
                at[du] = 0.5 * last[du];
                const Vec3 mid = worldAt(at);
                const auto p = display(mid);
                // Pixels, rounded so that ties break the same way frame after frame: a nearer
                // edge first (not behind the data), then the lower one.
                const double outward = axis == SliceAxis::TimeSlice
                                           ? -p[0]
                                           : std::hypot(p[0] - centre[0], p[1] - centre[1]);
                const double score = std::round(outward) * 1e6 -
                                     norm(sub(mid, eye)) / std::max(diagonal, 1e-300) * 1e3 -
                                     p[1] * 1e-3;
                if (score > bestScore) {
                    bestScore = score;
                    best = at;
                }
            }
            placeAxis(axis, best, dirs);
        }
        clearSharedCorners(diagonal);
        for (std::size_t a = 0; a < 3; ++a) {
            if (placed[a].shown && labels[a] != labelsBuilt[a]) {
                vtkNew<vtkStringArray> texts;
                for (const std::string& text : labels[a]) {
                    texts->InsertNextValue(text);
                }
                axes[a]->SetLabels(texts);
                labelsBuilt[a] = labels[a];
            }
        }
    }

    // Where two axes meet at a corner with a label each, the two would print over each other:
    // the inline's is kept, then the crossline's, and the other is left blank.
    void clearSharedCorners(double diagonal) {
        const double near = 1e-9 * std::max(diagonal, 1.0);
        for (std::size_t keep = 0; keep < 3; ++keep) {
            for (std::size_t clear = keep + 1; clear < 3; ++clear) {
                if (!placed[keep].shown || !placed[clear].shown || labels[clear].empty()) {
                    continue;
                }
                const auto labelled = [&](std::size_t a, int end) {
                    const std::vector<double>& v = labelValues[a];
                    if (v.empty()) {
                        return false;
                    }
                    const double at = placed[a].range[static_cast<std::size_t>(end)];
                    const double value = end == 0 ? v.front() : v.back();
                    const double span = placed[a].range[1] - placed[a].range[0];
                    return std::fabs(value - at) <= 1e-9 * std::max(span, 1.0);
                };
                for (int e = 0; e < 2; ++e) {
                    const Vec3& corner = e == 0 ? placed[clear].point1 : placed[clear].point2;
                    for (int k = 0; k < 2; ++k) {
                        const Vec3& other = k == 0 ? placed[keep].point1 : placed[keep].point2;
                        if (norm(sub(corner, other)) <= near && labelled(clear, e) &&
                            labelled(keep, k)) {
                            (e == 0 ? labels[clear].front() : labels[clear].back()).clear();
                        }
                    }
                }
            }
        }
    }

    void placeAxis(SliceAxis axis, std::array<double, 3> edge, const std::array<Vec3, 3>& dirs) {
        const SurveyFrame& f = *frame;
        const auto slot = static_cast<std::size_t>(axis);
        const int d = f.dataAxis(axis);
        const auto du = static_cast<std::size_t>(d);
        const double last = lastIndex()[du];
        vtkAxisActor* actor = axes[slot];
        AxisAnnotation& shown = placed[slot];

        // Point1 at the lower survey value, so that the range increases along the axis.
        const double v0 = f.surveyValueOf(axis, 0.0);
        const double v1 = f.surveyValueOf(axis, last);
        const bool increasing = v1 >= v0;
        edge[du] = increasing ? 0.0 : last;
        const Vec3 p1 = worldAt(edge);
        edge[du] = increasing ? last : 0.0;
        const Vec3 p2 = worldAt(edge);
        shown.point1 = p1;
        shown.point2 = p2;
        shown.range = {std::min(v0, v1), std::max(v0, v1)};
        shown.title = axisTitleOf(f, axis);

        const auto s1 = display(p1);
        const auto s2 = display(p2);
        const double pixels = std::hypot(s2[0] - s1[0], s2[1] - s1[1]);
        const int* size = renderer->GetSize();
        const double endOn = std::max(kEndOnPixels, 0.1 * std::min(size[0], size[1]));
        shown.shown = last > 0.0 && pixels >= endOn && axesWanted;
        actor->SetVisibility(shown.shown ? 1 : 0);
        if (!shown.shown) {
            return;
        }

        // VTK's axis builds its ticks in a frame of three base vectors (its own direction and
        // the two it ticks along), chosen by its type X, Y or Z; its labels' side of the axis is
        // worked out from the world axes of that type. So the type is the world axis the edge
        // runs nearest to, and each base the survey direction nearest its world axis, pointing
        // its way: then a rotated (or mirrored) survey's axis ticks and labels as a straight one.
        const Vec3 along = unit(sub(p2, p1));
        int type = 2;
        if (axis != SliceAxis::TimeSlice) {
            type = std::fabs(along[0]) >= std::fabs(along[1]) ? 0 : 1;
        }
        const int u = type == 0 ? 1 : 0;
        const int v = type == 2 ? 1 : 2;
        int others[2];
        for (int k = 0, n = 0; k < 3; ++k) {
            if (k != d) {
                others[n++] = k;
            }
        }
        const auto component = [&](int k, int w) {
            return dirs[static_cast<std::size_t>(k)][static_cast<std::size_t>(w)];
        };
        if (std::fabs(component(others[1], u)) > std::fabs(component(others[0], u))) {
            std::swap(others[0], others[1]);
        }
        std::array<Vec3, 3> base;
        base[static_cast<std::size_t>(type)] = along;
        bool atMax[2];
        const int world[2] = {u, v};
        for (int n = 0; n < 2; ++n) {
            const int k = others[n];
            const double sign = component(k, world[n]) < 0.0 ? -1.0 : 1.0;
            base[static_cast<std::size_t>(world[n])] =
                scaled(dirs[static_cast<std::size_t>(k)], sign);
            const double at = edge[static_cast<std::size_t>(k)];
            const double end = lastIndex()[static_cast<std::size_t>(k)];
            atMax[n] = end > 0.0 && ((at == end) == (sign > 0.0));
        }
        actor->SetAxisType(type);
        actor->SetAxisBaseForX(base[0].data());
        actor->SetAxisBaseForY(base[1].data());
        actor->SetAxisBaseForZ(base[2].data());
        // VTK's positions: MINMIN, MINMAX, MAXMAX, MAXMIN along (u, v).
        actor->SetAxisPosition(atMax[0] ? (atMax[1] ? 2 : 3) : (atMax[1] ? 1 : 0));
        actor->SetPoint1(p1[0], p1[1], p1[2]);
        actor->SetPoint2(p2[0], p2[1], p2[2]);
        actor->SetBounds(surveyBounds().data());
        actor->SetRange(shown.range[0], shown.range[1]);
        actor->SetTitle(shown.title.c_str());
        actor->SetCamera(renderer->GetActiveCamera());

        // Labels about every kLabelSpacing pixels, at round values; whole lines on line axes.
        const double span = shown.range[1] - shown.range[0];
        const bool lines = !f.kriged && axis != SliceAxis::TimeSlice;
        const double lineStep = lines ? std::fabs(f.surveyValueOf(axis, 1.0) - v0) : 0.0;
        const Ticks ticks = niceTicks(span, std::max(2.0, pixels / kLabelSpacing), lineStep);
        const double start = std::ceil(shown.range[0] / ticks.major - 1e-9) * ticks.major;
        labels[slot].clear();
        labelValues[slot].clear();
        for (double value = start; value <= shown.range[1] + 1e-9 * std::max(span, 1.0);
             value += ticks.major) {
            labels[slot].push_back(labelOf(value, ticks.major));
            labelValues[slot].push_back(value);
        }
        actor->SetMajorRangeStart(start);
        actor->SetDeltaRangeMajor(ticks.major);
        actor->SetMinorRangeStart(std::ceil(shown.range[0] / ticks.minor - 1e-9) * ticks.minor);
        actor->SetDeltaRangeMinor(ticks.minor);
        actor->SetMinorTicksVisible(ticks.minor < ticks.major);
        // The same size on screen however far the camera is (VTK's cube axes do this too).
        const Vec3 middle = scaled({p1[0] + p2[0], p1[1] + p2[1], p1[2] + p2[2]}, 0.5);
        const double pixel = worldPerPixel(middle);
        actor->SetMajorTickSize(kTickPixels * pixel);
        actor->SetMinorTickSize(0.5 * kTickPixels * pixel);
        actor->SetLabelScale(kLabelPixels * pixel);
        actor->SetTitleScale(kTitlePixels * pixel);
        // Gridlines are off, but VTK still reads the major step in world units.
        actor->SetDeltaMajor(type, span > 0.0 ? ticks.major * norm(sub(p2, p1)) / span : 1.0);
    }

    // --- North arrow --------------------------------------------------------------------------

    void makeArrow() {
        compass = vtkSmartPointer<vtkPolyData>::New();
        vtkNew<vtkPolyDataMapper2D> mapper;
        mapper->SetInputData(compass);
        mapper->SetColorModeToDirectScalars();
        compassActor = vtkSmartPointer<vtkActor2D>::New();
        compassActor->SetMapper(mapper);
        compassActor->SetPickable(0);
        renderer->AddActor2D(compassActor);
        north = vtkSmartPointer<vtkTextActor>::New();
        north->SetInput("N");
        vtkTextProperty* text = north->GetTextProperty();
        text->SetFontSize(14);
        text->SetFontFamilyToArial();
        text->BoldOn();
        text->SetColor(kNorthColour[0], kNorthColour[1], kNorthColour[2]);
        text->SetJustificationToCentered();
        text->SetVerticalJustificationToCentered();
        north->SetPickable(0);
        renderer->AddActor2D(north);
    }

    // The map plane's east and north seen by the camera: their directions on screen (pixels
    // right and up per map unit, as an orthographic view of the map at the focal point).
    void placeArrow() {
        const bool show = arrowWanted && frame->georeferenced();
        if (!show) {
            if (compassActor != nullptr) {
                compassActor->SetVisibility(0);
                north->SetVisibility(0);
            }
            return;
        }
        if (compassActor == nullptr) {
            makeArrow();
        }
        vtkMatrix4x4* view = renderer->GetActiveCamera()->GetViewTransformMatrix();
        const double east[2] = {view->GetElement(0, 0), view->GetElement(1, 0)};
        const double northward[2] = {view->GetElement(0, 1), view->GetElement(1, 1)};
        const double cx = kArrowMargin + kArrowRadius;
        const double cy = kArrowMargin + kArrowRadius;
        const auto at = [&](double e, double n) {
            return std::array<double, 2>{cx + kArrowRadius * (e * east[0] + n * northward[0]),
                                         cy + kArrowRadius * (e * east[1] + n * northward[1])};
        };
        vtkNew<vtkPoints> points;
        vtkNew<vtkCellArray> lines;
        vtkNew<vtkCellArray> polys;
        vtkNew<vtkUnsignedCharArray> colours;
        colours->SetNumberOfComponents(3);
        const auto colour = [&](const double c[3]) {
            const unsigned char rgb[3] = {static_cast<unsigned char>(std::lround(255.0 * c[0])),
                                          static_cast<unsigned char>(std::lround(255.0 * c[1])),
                                          static_cast<unsigned char>(std::lround(255.0 * c[2]))};
            colours->InsertNextTypedTuple(rgb);
        };
        const auto point = [&](double e, double n) {
            const auto p = at(e, n);
            return points->InsertNextPoint(p[0], p[1], 0.0);
        };
        constexpr int kRingPoints = 48;
        std::vector<vtkIdType> ring;
        for (int i = 0; i <= kRingPoints; ++i) {
            const double t = 2.0 * kPi * i / kRingPoints;
            ring.push_back(i < kRingPoints ? point(std::cos(t), std::sin(t)) : ring.front());
        }
        lines->InsertNextCell(static_cast<vtkIdType>(ring.size()), ring.data());
        colour(kRingColour);
        // The needle: a kite on the map, north half red, south half grey.
        const vtkIdType tip = point(0.0, 0.95);
        const vtkIdType eastSide = point(0.3, 0.0);
        const vtkIdType tail = point(0.0, -0.7);
        const vtkIdType westSide = point(-0.3, 0.0);
        const vtkIdType northHalf[3] = {westSide, eastSide, tip};
        const vtkIdType southHalf[3] = {eastSide, westSide, tail};
        polys->InsertNextCell(3, northHalf);
        polys->InsertNextCell(3, southHalf);
        // A line along the needle, so that it shows when the map is seen edge on.
        const vtkIdType spine[2] = {tail, tip};
        lines->InsertNextCell(2, spine);
        colour(kNorthColour);  // cells: lines first, then polygons
        colour(kNorthColour);
        colour(kSouthColour);
        compass->Initialize();
        compass->SetPoints(points);
        compass->SetLines(lines);
        compass->SetPolys(polys);
        compass->GetCellData()->SetScalars(colours);
        compass->Modified();
        const auto n = at(0.0, 1.25);
        north->SetPosition(n[0], n[1]);
        compassActor->SetVisibility(1);
        north->SetVisibility(1);
    }

    // --- Colour bar ---------------------------------------------------------------------------

    void makeBar() {
        bar = vtkSmartPointer<vtkScalarBarActor>::New();
        bar->SetNumberOfLabels(5);
        bar->SetLabelFormat("%.3g");
        // Its text a fixed size (VTK's default scales it with the bar: tiny in a narrow view),
        // on the bar's left, so that it stays in the window (placeBar).
        bar->SetTextPositionToPrecedeScalarBar();
        bar->UnconstrainedFontSizeOn();
        for (vtkTextProperty* text : {bar->GetLabelTextProperty(), bar->GetTitleTextProperty()}) {
            text->SetFontFamilyToArial();
            text->ItalicOff();
            text->ShadowOn();
            text->SetColor(1.0, 1.0, 1.0);
        }
        bar->GetLabelTextProperty()->SetFontSize(14);
        bar->GetTitleTextProperty()->SetFontSize(15);
        bar->GetTitleTextProperty()->BoldOn();
        bar->SetPickable(0);
        bar->SetVisibility(0);
        renderer->AddActor2D(bar);
    }

    static bool same(const ColorBarContent& a, const ColorBarContent& b) {
        return a.title == b.title && a.map.stops == b.map.stops &&
               a.map.range.low == b.map.range.low && a.map.range.high == b.map.range.high;
    }

    void updateBar() {
        if (!barWanted) {
            if (bar != nullptr) {
                bar->SetVisibility(0);
            }
            return;
        }
        if (bar == nullptr) {
            makeBar();
        }
        const std::optional<ColorBarContent> content = colorBarContent();
        if (!content) {
            bar->SetVisibility(0);
            return;
        }
        if (!barShown || !same(*barShown, *content)) {
            barTable = vtkSmartPointer<vtkLookupTable>::Take(newLookupTable(content->map));
            bar->SetLookupTable(barTable);
            bar->SetTitle(content->title.c_str());
            barShown = content;
        }
        placeBar();
        bar->SetVisibility(1);
    }

    // At the right edge, where the formations' legend stands (the two never show together), a
    // fixed width in pixels whatever the view's, and no taller than reads well.
    void placeBar() {
        const int* size = renderer->GetSize();
        if (size[0] <= 0 || size[1] <= 0) {
            return;
        }
        const double width = kBarWidth / size[0];
        const double height = std::min(0.7 * size[1], kBarHeight) / size[1];
        bar->SetPosition(std::max(0.0, 1.0 - width - kBarMargin / size[0]), 0.5 * (1.0 - height));
        bar->SetWidth(std::min(width, 1.0));
        bar->SetHeight(height);
    }
};

SceneAnnotations::SceneAnnotations(vtkRenderer* renderer, const SurveyFrame& frame,
                                   const volume::Dims& dims,
                                   std::function<std::optional<ColorBarContent>()> colorBar)
    : impl_(std::make_unique<Impl>()) {
    impl_->renderer = renderer;
    impl_->frame = &frame;
    impl_->dims = dims;
    impl_->colorBarContent = std::move(colorBar);
    impl_->beforeRender->SetCallback(&Impl::onStart);
    impl_->beforeRender->SetClientData(impl_.get());
}

SceneAnnotations::~SceneAnnotations() {
    Impl& s = *impl_;
    if (s.observer != 0) {
        s.renderer->RemoveObserver(s.observer);
    }
    for (const auto& axis : s.axes) {
        if (axis != nullptr) {
            s.renderer->RemoveViewProp(axis);
        }
    }
    for (vtkProp* prop : {static_cast<vtkProp*>(s.compassActor), static_cast<vtkProp*>(s.north),
                          static_cast<vtkProp*>(s.bar)}) {
        if (prop != nullptr) {
            s.renderer->RemoveViewProp(prop);
        }
    }
}

void SceneAnnotations::setAxesVisible(bool visible) {
    Impl& s = *impl_;
    s.axesWanted = visible;
    s.observe();
    if (visible) {
        s.makeAxes();
        s.placeAxes();
    } else {
        for (std::size_t a = 0; a < 3; ++a) {
            if (s.axes[a] != nullptr) {
                s.axes[a]->SetVisibility(0);
            }
            s.placed[a].shown = false;
        }
    }
}

bool SceneAnnotations::axesVisible() const {
    return impl_->axesWanted;
}

std::array<AxisAnnotation, 3> SceneAnnotations::axes() const {
    return impl_->placed;
}

void SceneAnnotations::setNorthArrowVisible(bool visible) {
    impl_->arrowWanted = visible;
    impl_->observe();
    impl_->placeArrow();
}

bool SceneAnnotations::northArrowVisible() const {
    return impl_->arrowWanted && impl_->frame->georeferenced();
}

void SceneAnnotations::setColorBarVisible(bool visible) {
    impl_->barWanted = visible;
    impl_->observe();
    impl_->updateBar();
}

bool SceneAnnotations::colorBarVisible() const {
    return impl_->bar != nullptr && impl_->bar->GetVisibility() != 0;
}

vtkScalarBarActor* SceneAnnotations::colorBar() const {
    if (impl_->barWanted) {
        impl_->updateBar();
    }
    return impl_->bar;
}

}  // namespace seisview::scene
