#include "seisview/app/Session.h"

#include <vtkCamera.h>
#include <vtkRenderer.h>
#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>
#include <QSignalBlocker>
#include <QStandardPaths>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "seisview/app/MainWindow.h"
#include "seisview/app/SceneView3D.h"
#include "seisview/app/SectionTools.h"
#include "seisview/app/SlicesPanel.h"
#include "seisview/app/TransferFunctionEditor.h"

namespace seisview::app {
namespace {

constexpr const char* kFormat = "seisview-session";
constexpr scene::SliceAxis kAxes[] = {scene::SliceAxis::InLine, scene::SliceAxis::CrossLine,
                                      scene::SliceAxis::TimeSlice};
using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;  // rows

QString tr(const char* text, int n = -1) {
    return QObject::tr(text, nullptr, n);
}

std::size_t dataAxisOf(const scene::SurveyFrame& frame, scene::SliceAxis axis) {
    return static_cast<std::size_t>(frame.dataAxis(axis));
}

// --- Survey space -----------------------------------------------------------------------------
// Positions along InLine, CrossLine and TimeSlice. Survey space and the world are affine images
// of index space, so a plane of one is a plane of the other.

Vec3 surveyOf(const scene::SurveyFrame& frame, const Vec3& world) {
    const Vec3 index = frame.indexOf(world);
    Vec3 survey{};
    for (std::size_t a = 0; a < 3; ++a) {
        survey[a] = frame.surveyValueOf(kAxes[a], index[dataAxisOf(frame, kAxes[a])]);
    }
    return survey;
}

Vec3 worldOfSurvey(const scene::SurveyFrame& frame, const Vec3& survey) {
    Vec3 index{};
    for (std::size_t a = 0; a < 3; ++a) {
        index[dataAxisOf(frame, kAxes[a])] = frame.indexOf(kAxes[a], survey[a]);
    }
    return frame.worldOf(index[0], index[1], index[2]);
}

// d(world)/d(survey): column a is the world step of a unit step along survey axis a (one
// difference per axis is exact for an affine map).
Mat3 surveyJacobian(const scene::SurveyFrame& frame) {
    Vec3 base{};
    Vec3 step{};
    for (std::size_t a = 0; a < 3; ++a) {
        base[a] = frame.surveyValueOf(kAxes[a], 0.0);
        step[a] = frame.surveyValueOf(kAxes[a], 1.0) - base[a];
    }
    const Vec3 origin = worldOfSurvey(frame, base);
    Mat3 j{};
    for (std::size_t a = 0; a < 3; ++a) {
        Vec3 s = base;
        s[a] += step[a];
        const Vec3 w = worldOfSurvey(frame, s);
        for (std::size_t r = 0; r < 3; ++r) {
            j[r][a] = (w[r] - origin[r]) / step[a];
        }
    }
    return j;
}

double determinant(const Mat3& m) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

// x with m x = b (Cramer's rule: a 3 x 3 system once per plane).
std::optional<Vec3> solve(const Mat3& m, const Vec3& b) {
    const double d = determinant(m);
    if (!(std::abs(d) > 0.0) || !std::isfinite(d)) {
        return std::nullopt;
    }
    Vec3 x{};
    for (std::size_t c = 0; c < 3; ++c) {
        Mat3 mc = m;
        for (std::size_t r = 0; r < 3; ++r) {
            mc[r][c] = b[r];
        }
        x[c] = determinant(mc) / d;
    }
    return x;
}

std::optional<Vec3> unit(const Vec3& v) {
    const double length = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(length > 0.0) || !std::isfinite(length)) {
        return std::nullopt;
    }
    return Vec3{v[0] / length, v[1] / length, v[2] / length};
}

// A normal is a covector: it goes from the world to survey space by the transposed Jacobian.
SurveyPlane surveyPlaneOf(const scene::SurveyFrame& frame, const Mat3& j, const Vec3& point,
                          const Vec3& normal) {
    SurveyPlane plane;
    plane.point = surveyOf(frame, point);
    Vec3 n{};
    for (std::size_t a = 0; a < 3; ++a) {
        n[a] = j[0][a] * normal[0] + j[1][a] * normal[1] + j[2][a] * normal[2];
    }
    plane.normal = unit(n).value_or(n);
    return plane;
}

std::optional<std::pair<Vec3, Vec3>> worldPlaneOf(const scene::SurveyFrame& frame, const Mat3& j,
                                                  const SurveyPlane& plane) {
    Mat3 transposed{};
    for (std::size_t r = 0; r < 3; ++r) {
        for (std::size_t c = 0; c < 3; ++c) {
            transposed[r][c] = j[c][r];
        }
    }
    const auto n = solve(transposed, plane.normal);
    const auto normal = n ? unit(*n) : std::nullopt;
    if (!normal) {
        return std::nullopt;
    }
    return std::pair{worldOfSurvey(frame, plane.point), *normal};
}

bool insideSurvey(const scene::SurveyFrame& frame, scene::SliceAxis axis, double value,
                  double tolerance) {
    const double index = frame.indexOf(axis, value);
    return std::isfinite(index) && index >= -tolerance &&
           index <= static_cast<double>(frame.count(axis) - 1) + tolerance;
}

std::array<double, 6> worldBounds(const scene::Scene& scene) {
    const volume::Dims& d = scene.workArea().volume.dims();
    std::array<double, 6> b = {HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3 w = scene.frame().worldOf((corner & 1) ? double(d.samples - 1) : 0.0,
                                             (corner & 2) ? double(d.crosslines - 1) : 0.0,
                                             (corner & 4) ? double(d.inlines - 1) : 0.0);
        for (std::size_t a = 0; a < 3; ++a) {
            b[2 * a] = std::min(b[2 * a], w[a]);
            b[2 * a + 1] = std::max(b[2 * a + 1], w[a]);
        }
    }
    return b;
}

bool sameBounds(const std::array<double, 6>& a, const std::array<double, 6>& b) {
    double extent = 1.0;
    for (std::size_t i = 0; i < 6; i += 2) {
        extent = std::max(extent, a[i + 1] - a[i]);
    }
    for (std::size_t i = 0; i < 6; ++i) {
        if (!(std::abs(a[i] - b[i]) <= 1e-6 * extent)) {
            return false;
        }
    }
    return true;
}

std::array<std::int64_t, 2>& rangeOf(scene::IndexBox& box, std::size_t dataAxis) {
    return dataAxis == 0 ? box.samples : dataAxis == 1 ? box.crosslines : box.inlines;
}

const std::array<std::int64_t, 2>& rangeOf(const scene::IndexBox& box, std::size_t dataAxis) {
    return dataAxis == 0 ? box.samples : dataAxis == 1 ? box.crosslines : box.inlines;
}

// The box of survey ranges in whole samples and lines, cut to the volume; nullopt where it
// misses the volume.
std::optional<scene::IndexBox> indexBoxOf(const scene::SurveyFrame& frame,
                                          const std::array<std::array<double, 2>, 3>& ranges) {
    scene::IndexBox box;
    for (std::size_t a = 0; a < 3; ++a) {
        const double lo = frame.indexOf(kAxes[a], ranges[a][0]);
        const double hi = frame.indexOf(kAxes[a], ranges[a][1]);
        if (!std::isfinite(lo) || !std::isfinite(hi)) {
            return std::nullopt;
        }
        const std::int64_t last = frame.count(kAxes[a]) - 1;
        const std::int64_t first = std::max<std::int64_t>(0, std::llround(std::min(lo, hi)));
        const std::int64_t end = std::min<std::int64_t>(last, std::llround(std::max(lo, hi)));
        if (first > end) {
            return std::nullopt;
        }
        rangeOf(box, dataAxisOf(frame, kAxes[a])) = {first, end};
    }
    return box;
}

std::optional<scene::SliceAxis> axisNamed(const scene::SurveyFrame& frame,
                                          const std::string& name) {
    for (const scene::SliceAxis axis : kAxes) {
        if (name == frame.axisName(axis)) {
            return axis;
        }
    }
    return std::nullopt;
}

// --- JSON -------------------------------------------------------------------------------------

template <std::size_t N>
QJsonArray jsonOf(const std::array<double, N>& values) {
    QJsonArray array;
    for (const double v : values) {
        array.append(v);
    }
    return array;
}

// Exactly N finite numbers.
template <std::size_t N>
bool read(const QJsonValue& value, std::array<double, N>& out) {
    const QJsonArray array = value.toArray();
    if (!value.isArray() || array.size() != static_cast<int>(N)) {
        return false;
    }
    for (std::size_t i = 0; i < N; ++i) {
        const QJsonValue e = array.at(static_cast<int>(i));
        if (!e.isDouble() || !std::isfinite(e.toDouble())) {
            return false;
        }
        out[i] = e.toDouble();
    }
    return true;
}

bool readNumber(const QJsonObject& o, const char* key, double& out) {
    const QJsonValue v = o.value(key);
    if (!v.isDouble() || !std::isfinite(v.toDouble())) {
        return false;
    }
    out = v.toDouble();
    return true;
}

// A boolean that may be absent (its default stands) but not of another type.
bool readBool(const QJsonObject& o, const char* key, bool& out) {
    const QJsonValue v = o.value(key);
    if (v.isUndefined()) {
        return true;
    }
    if (!v.isBool()) {
        return false;
    }
    out = v.toBool();
    return true;
}

const char* kindName(scene::SliceKind kind) {
    switch (kind) {
        case scene::SliceKind::Axis:
            return "axis";
        case scene::SliceKind::Plane:
            return "plane";
        case scene::SliceKind::RandomLine:
            return "random_line";
    }
    return "axis";
}

QJsonObject jsonOf(const SurveyPlane& plane) {
    return {{"point", jsonOf(plane.point)}, {"normal", jsonOf(plane.normal)}};
}

bool read(const QJsonValue& value, SurveyPlane& plane) {
    const QJsonObject o = value.toObject();
    return value.isObject() && read(o.value("point"), plane.point) &&
           read(o.value("normal"), plane.normal) && unit(plane.normal).has_value();
}

QJsonObject jsonOf(const SessionSlice& s) {
    QJsonObject o{{"kind", kindName(s.kind)},
                  {"shown", s.visible},
                  {"opacity", s.opacity},
                  {"color_map", s.colorMap ? scene::colorMapName(*s.colorMap) : "volume"}};
    switch (s.kind) {
        case scene::SliceKind::Axis:
            o["axis"] = QString::fromStdString(s.axis);
            o["position"] = s.position;
            o["bounds_volume"] = s.boundsVolume;
            break;
        case scene::SliceKind::Plane:
            o["plane"] = jsonOf(s.plane);
            break;
        case scene::SliceKind::RandomLine: {
            QJsonArray nodes;
            for (const scene::MapNode& node : s.nodes) {
                nodes.append(jsonOf(node));
            }
            o["nodes"] = nodes;
            break;
        }
    }
    if (s.in2d) {
        o["in_2d"] = true;
    }
    return o;
}

std::optional<SessionSlice> sliceFrom(const QJsonValue& value) {
    const QJsonObject o = value.toObject();
    if (!value.isObject()) {
        return std::nullopt;
    }
    SessionSlice s;
    const QString kind = o.value("kind").toString();
    if (kind == "axis") {
        s.kind = scene::SliceKind::Axis;
        s.axis = o.value("axis").toString().toStdString();
        if (s.axis.empty() || !readNumber(o, "position", s.position) ||
            !readBool(o, "bounds_volume", s.boundsVolume)) {
            return std::nullopt;
        }
    } else if (kind == "plane") {
        s.kind = scene::SliceKind::Plane;
        if (!read(o.value("plane"), s.plane)) {
            return std::nullopt;
        }
    } else if (kind == "random_line") {
        s.kind = scene::SliceKind::RandomLine;
        for (const QJsonValue& node : o.value("nodes").toArray()) {
            scene::MapNode n{};
            if (!read(node, n)) {
                return std::nullopt;
            }
            s.nodes.push_back(n);
        }
        if (s.nodes.empty()) {
            return std::nullopt;
        }
    } else {
        return std::nullopt;
    }
    if (o.contains("opacity") &&
        (!readNumber(o, "opacity", s.opacity) || s.opacity < 0.0 || s.opacity > 1.0)) {
        return std::nullopt;
    }
    if (!readBool(o, "shown", s.visible) || !readBool(o, "in_2d", s.in2d)) {
        return std::nullopt;
    }
    const QString map = o.value("color_map").toString("volume");
    if (map != "volume") {
        s.colorMap = scene::colorMapFromName(map.toStdString());
        if (!s.colorMap) {
            return std::nullopt;
        }
    }
    return s;
}

QJsonObject jsonOf(const SessionCamera& c) {
    return {{"position", jsonOf(c.position)},
            {"focal_point", jsonOf(c.focalPoint)},
            {"view_up", jsonOf(c.viewUp)},
            {"view_angle", c.viewAngle},
            {"parallel_projection", c.parallelProjection},
            {"parallel_scale", c.parallelScale},
            {"world_bounds", jsonOf(c.worldBounds)}};
}

std::optional<SessionCamera> cameraFrom(const QJsonValue& value) {
    const QJsonObject o = value.toObject();
    SessionCamera c;
    if (!value.isObject() || !read(o.value("position"), c.position) ||
        !read(o.value("focal_point"), c.focalPoint) || !read(o.value("view_up"), c.viewUp) ||
        !readNumber(o, "view_angle", c.viewAngle) ||
        !readNumber(o, "parallel_scale", c.parallelScale) ||
        !readBool(o, "parallel_projection", c.parallelProjection) ||
        !read(o.value("world_bounds"), c.worldBounds)) {
        return std::nullopt;
    }
    return c;
}

QJsonObject jsonOf(const SessionClip& c) {
    QJsonObject o{{"clip_box", c.clipBox},
                  {"inverted", c.inverted},
                  {"clip_plane", c.clipPlane},
                  {"slices_clipped", c.slicesClipped},
                  {"between_slices", c.betweenSlices}};
    if (c.box) {
        QJsonArray box;
        for (const auto& range : *c.box) {
            box.append(jsonOf(range));
        }
        o["box"] = box;
    }
    QJsonArray planes;
    for (const SurveyPlane& plane : c.planes) {
        planes.append(jsonOf(plane));
    }
    o["planes"] = planes;
    return o;
}

std::optional<SessionClip> clipFrom(const QJsonValue& value) {
    const QJsonObject o = value.toObject();
    SessionClip c;
    if (!value.isObject() || !readBool(o, "clip_box", c.clipBox) ||
        !readBool(o, "inverted", c.inverted) || !readBool(o, "clip_plane", c.clipPlane) ||
        !readBool(o, "slices_clipped", c.slicesClipped) ||
        !readBool(o, "between_slices", c.betweenSlices)) {
        return std::nullopt;
    }
    if (o.contains("box")) {
        const QJsonArray box = o.value("box").toArray();
        std::array<std::array<double, 2>, 3> ranges{};
        if (box.size() != 3) {
            return std::nullopt;
        }
        for (int a = 0; a < 3; ++a) {
            if (!read(box.at(a), ranges[static_cast<std::size_t>(a)])) {
                return std::nullopt;
            }
        }
        c.box = ranges;
    }
    for (const QJsonValue& plane : o.value("planes").toArray()) {
        SurveyPlane p;
        if (!read(plane, p)) {
            return std::nullopt;
        }
        c.planes.push_back(p);
    }
    return c;
}

}  // namespace

// --- The clip ---------------------------------------------------------------------------------

ClipState clipStateOf(const MainWindow& window) {
    ClipState c;
    const SectionTools* tools = window.sectionTools();
    const SlicesPanel* panel = window.slicesPanel();
    c.clipBox = tools->clipBoxAction()->isChecked();
    c.clipPlane = tools->clipPlaneAction()->isChecked();
    c.betweenSlices = panel->boxCheck()->isChecked();
    const scene::Scene* scene = window.scene();
    if (scene == nullptr) {
        return c;
    }
    c.inverted = scene->volumeBoxInverted();
    c.slicesClipped = scene->slicesClipped();
    c.box = scene->volumeBox();
    c.planes = scene->clipPlanes();
    for (const scene::SliceId id : scene->slices()) {
        if (const QCheckBox* check = panel->boundsCheck(id)) {
            c.bounds[id] = check->isChecked();
        }
    }
    return c;
}

void applyClipState(MainWindow& window, const ClipState& state) {
    scene::Scene* scene = window.scene();
    if (scene == nullptr) {
        return;
    }
    SectionTools* tools = window.sectionTools();
    SlicesPanel* panel = window.slicesPanel();
    SceneView3D* view = window.view3d();
    // The checks without their signals: each would change the scene its own way; the scene is
    // set below as a whole.
    const std::pair<QAction*, bool> checks[] = {{tools->clipBoxAction(), state.clipBox},
                                                {tools->invertBoxAction(), state.inverted},
                                                {tools->clipPlaneAction(), state.clipPlane},
                                                {tools->clipSlicesAction(), state.slicesClipped}};
    for (const auto& [action, on] : checks) {
        const QSignalBlocker block(action);
        action->setChecked(on);
    }
    tools->flipClipPlaneAction()->setEnabled(state.clipPlane);
    {
        const QSignalBlocker block(panel->boxCheck());
        panel->boxCheck()->setChecked(state.betweenSlices);
    }
    if (state.betweenSlices) {
        for (const auto& [id, on] : state.bounds) {
            if (QCheckBox* check = panel->boundsCheck(id)) {
                const QSignalBlocker block(check);
                check->setChecked(on);
            }
        }
    }
    scene->setVolumeBoxInverted(state.inverted);
    scene->setSlicesClipped(state.slicesClipped);
    const std::vector<scene::SliceId> bounding = panel->boundingSlices();
    if (state.betweenSlices && !bounding.empty()) {
        scene->setVolumeBoxBetweenSlices(bounding);
    } else {
        scene->setVolumeBox(state.betweenSlices ? std::nullopt : state.box);
    }
    // The handles go on what the scene now holds; the plane's handle switched off takes the
    // planes with it, so they are set after it.
    view->setClipBoxHandle(state.clipBox);
    if (state.clipPlane && !state.planes.empty()) {
        scene->setClipPlanes(state.planes);
        view->setClipPlaneHandle(true);
    } else {
        view->setClipPlaneHandle(false);
        scene->setClipPlanes(state.planes);
    }
}

bool sameClip(const ClipState& a, const ClipState& b) {
    if (a.clipBox != b.clipBox || a.inverted != b.inverted || a.clipPlane != b.clipPlane ||
        a.slicesClipped != b.slicesClipped || a.betweenSlices != b.betweenSlices ||
        a.planes.size() != b.planes.size()) {
        return false;
    }
    for (std::size_t i = 0; i < a.planes.size(); ++i) {
        if (a.planes[i].point != b.planes[i].point || a.planes[i].normal != b.planes[i].normal) {
            return false;
        }
    }
    if (a.betweenSlices) {
        // Slices that come or go are not clip changes: only those both know are compared.
        for (const auto& [id, on] : a.bounds) {
            const auto it = b.bounds.find(id);
            if (it != b.bounds.end() && it->second != on) {
                return false;
            }
        }
        return true;
    }
    if (a.box.has_value() != b.box.has_value()) {
        return false;
    }
    return !a.box || (a.box->samples == b.box->samples && a.box->crosslines == b.box->crosslines &&
                      a.box->inlines == b.box->inlines);
}

// --- Capture and apply ------------------------------------------------------------------------

Session captureSession(const MainWindow& window) {
    const scene::Scene* scene = window.scene();
    if (scene == nullptr) {
        throw std::logic_error("no work area is open");
    }
    const scene::SurveyFrame& frame = scene->frame();
    const SlicesPanel* panel = window.slicesPanel();
    const Mat3 j = surveyJacobian(frame);
    Session session;
    session.verticalScale = window.verticalExaggeration();
    session.renderer = scene->rendererKind();
    session.volumeShown = panel->volumeCheck()->isChecked();
    session.array = scene->shownArray();
    session.transfer = window.transferEditor()->preset();

    std::vector<SessionSlice> slices;
    for (const scene::SliceId id : scene->slices()) {
        SessionSlice s;
        s.kind = scene->sliceKind(id);
        switch (s.kind) {
            case scene::SliceKind::Axis:
                s.axis = frame.axisName(scene->sliceAxis(id));
                s.position = scene->slicePosition(id);
                if (const QCheckBox* bounds = panel->boundsCheck(id)) {
                    s.boundsVolume = bounds->isChecked();
                }
                break;
            case scene::SliceKind::Plane: {
                const scene::SlicePlane plane = scene->slicePlane(id);
                s.plane = surveyPlaneOf(frame, j, plane.point, plane.normal);
                break;
            }
            case scene::SliceKind::RandomLine:
                s.nodes = scene->randomLineNodes(id);
                break;
        }
        s.visible = scene->sliceVisible(id);
        s.opacity = scene->sliceOpacity(id);
        const QComboBox* combo = panel->colorMapCombo(id);
        if (combo != nullptr && !panel->followsVolumeColorMap(id)) {
            bool ok = false;
            const int map = combo->currentData().toInt(&ok);
            if (ok && map >= 0) {
                s.colorMap = static_cast<scene::ColorMapName>(map);
            }
        }
        s.in2d = window.sliceIn2d() == id;
        slices.push_back(std::move(s));
    }
    session.slices = std::move(slices);

    vtkCamera* camera = scene->renderer()->GetActiveCamera();
    SessionCamera c;
    camera->GetPosition(c.position.data());
    camera->GetFocalPoint(c.focalPoint.data());
    camera->GetViewUp(c.viewUp.data());
    c.viewAngle = camera->GetViewAngle();
    c.parallelProjection = camera->GetParallelProjection() != 0;
    c.parallelScale = camera->GetParallelScale();
    c.worldBounds = worldBounds(*scene);
    session.camera = c;

    const ClipState state = clipStateOf(window);
    SessionClip clip;
    clip.clipBox = state.clipBox;
    clip.inverted = state.inverted;
    clip.clipPlane = state.clipPlane;
    clip.slicesClipped = state.slicesClipped;
    clip.betweenSlices = state.betweenSlices;
    if (state.box && !state.betweenSlices) {
        std::array<std::array<double, 2>, 3> ranges{};
        for (std::size_t a = 0; a < 3; ++a) {
            const auto& range = rangeOf(*state.box, dataAxisOf(frame, kAxes[a]));
            ranges[a] = {frame.surveyValueOf(kAxes[a], static_cast<double>(range[0])),
                         frame.surveyValueOf(kAxes[a], static_cast<double>(range[1]))};
        }
        clip.box = ranges;
    }
    for (const scene::ClipPlane& plane : state.planes) {
        clip.planes.push_back(surveyPlaneOf(frame, j, plane.point, plane.normal));
    }
    session.clip = clip;
    return session;
}

QStringList applySession(MainWindow& window, const Session& session) {
    QStringList notes;
    scene::Scene* scene = window.scene();
    if (scene == nullptr) {
        return notes;
    }
    const scene::SurveyFrame& frame = scene->frame();
    SlicesPanel* panel = window.slicesPanel();
    const Mat3 j = surveyJacobian(frame);

    // The array first: showing another gives the slices its default colour maps.
    if (!session.array.empty() && session.array != scene->shownArray()) {
        const std::vector<std::string> names = scene->arrayNames();
        if (std::find(names.begin(), names.end(), session.array) != names.end()) {
            window.showArray(QString::fromStdString(session.array));
        } else {
            notes << tr("no array %1").arg(QString::fromStdString(session.array));
        }
    }

    struct Placed {
        scene::SliceId id;
        const SessionSlice* from;
    };
    std::vector<Placed> placed;
    if (session.slices) {
        // The slices the scene opened with serve the session's of their axis (they stay the
        // primary ones); those left over go, unless nothing of the session fits.
        std::vector<scene::SliceId> unused = scene->slices();
        int dropped = 0;
        for (const SessionSlice& s : *session.slices) {
            std::optional<scene::SliceId> id;
            try {
                switch (s.kind) {
                    case scene::SliceKind::Axis: {
                        const auto axis = axisNamed(frame, s.axis);
                        // Off the survey (a work area re-made over fewer lines): left out, not
                        // moved to the edge.
                        if (!axis || !insideSurvey(frame, *axis, s.position, 0.5)) {
                            break;
                        }
                        const std::int64_t index =
                            std::clamp<std::int64_t>(std::llround(frame.indexOf(*axis, s.position)),
                                                     0, frame.count(*axis) - 1);
                        const auto reuse =
                            std::find_if(unused.begin(), unused.end(), [&](scene::SliceId u) {
                                return scene->sliceKind(u) == scene::SliceKind::Axis &&
                                       scene->sliceAxis(u) == *axis;
                            });
                        if (reuse != unused.end()) {
                            id = *reuse;
                            unused.erase(reuse);
                            scene->setSliceIndex(*id, index);
                        } else {
                            id = scene->addSlice(*axis, index);
                        }
                        break;
                    }
                    case scene::SliceKind::Plane: {
                        bool inside = true;
                        for (std::size_t a = 0; a < 3; ++a) {
                            inside = inside && insideSurvey(frame, kAxes[a], s.plane.point[a], 0.5);
                        }
                        const auto plane = inside ? worldPlaneOf(frame, j, s.plane) : std::nullopt;
                        if (plane) {
                            id = scene->addPlane({plane->first, plane->second});
                        }
                        break;
                    }
                    case scene::SliceKind::RandomLine: {
                        bool inside = true;
                        for (const scene::MapNode& node : s.nodes) {
                            inside =
                                inside &&
                                insideSurvey(frame, scene::SliceAxis::InLine, node[0], 1e-6) &&
                                insideSurvey(frame, scene::SliceAxis::CrossLine, node[1], 1e-6);
                        }
                        if (inside && !s.nodes.empty()) {
                            id = scene->addRandomLine(s.nodes);
                        }
                        break;
                    }
                }
            } catch (const std::exception&) {
                id.reset();  // the scene refused it: it does not fit
            }
            if (!id) {
                ++dropped;
                continue;
            }
            scene->setSliceVisible(*id, s.visible);
            scene->setSliceOpacity(*id, std::clamp(s.opacity, 0.0, 1.0));
            placed.push_back({*id, &s});
        }
        if (!placed.empty() || session.slices->empty()) {
            for (const scene::SliceId id : unused) {
                scene->removeSlice(id);
            }
        }
        if (dropped > 0) {
            notes << tr("%n slice(s) outside the work area left out", dropped);
        }
        panel->setScene(scene);  // rows for the slices as they are now
        std::optional<scene::SliceId> in2d;
        for (const Placed& p : placed) {
            panel->setSliceColorMap(p.id, p.from->colorMap);
            if (QCheckBox* bounds = panel->boundsCheck(p.id)) {
                bounds->setChecked(p.from->boundsVolume);
            }
            if (p.from->in2d) {
                in2d = p.id;
            }
        }
        const auto shown = window.sliceIn2d();
        if (in2d) {
            window.showSliceIn2d(*in2d);
        } else if ((!shown || !scene->hasSlice(*shown)) && !scene->slices().empty()) {
            window.showSliceIn2d(scene->slices().front());
        }
    }

    if (session.clip) {
        const SessionClip& c = *session.clip;
        ClipState state;
        state.clipBox = c.clipBox;
        state.inverted = c.inverted;
        state.clipPlane = c.clipPlane;
        state.slicesClipped = c.slicesClipped;
        // One box at a time, as the window has it; a hand-made file may say both.
        state.betweenSlices = c.betweenSlices && !c.clipBox;
        if (c.box) {
            state.box = indexBoxOf(frame, *c.box);
            if (!state.box) {
                notes << tr("the clip box lies outside the work area");
            }
        }
        for (const SurveyPlane& plane : c.planes) {
            if (const auto world = worldPlaneOf(frame, j, plane)) {
                state.planes.push_back({world->first, world->second});
            }
        }
        state.clipPlane = state.clipPlane && !state.planes.empty();
        for (const Placed& p : placed) {
            if (p.from->kind == scene::SliceKind::Axis) {
                state.bounds[p.id] = p.from->boundsVolume;
            }
        }
        try {
            applyClipState(window, state);
        } catch (const std::exception&) {
            notes << tr("the clip could not be restored");
        }
    }

    if (session.camera) {
        const SessionCamera& c = *session.camera;
        vtkRenderer* renderer = scene->renderer();
        vtkCamera* camera = renderer->GetActiveCamera();
        std::array<double, 6> bounds = worldBounds(*scene);
        const Vec3 back = {c.position[0] - c.focalPoint[0], c.position[1] - c.focalPoint[1],
                           c.position[2] - c.focalPoint[2]};
        const auto direction = unit(back);
        const auto up = unit(c.viewUp);
        const auto across = direction && up
                                ? unit({(*direction)[1] * (*up)[2] - (*direction)[2] * (*up)[1],
                                        (*direction)[2] * (*up)[0] - (*direction)[0] * (*up)[2],
                                        (*direction)[0] * (*up)[1] - (*direction)[1] * (*up)[0]})
                                : std::nullopt;
        if (!across) {
            notes << tr("the camera could not be restored");
        } else {
            camera->SetViewUp(c.viewUp.data());
            camera->SetViewAngle(std::clamp(c.viewAngle, 1.0, 179.0));
            camera->SetParallelProjection(c.parallelProjection ? 1 : 0);
            if (sameBounds(bounds, c.worldBounds)) {
                camera->SetFocalPoint(c.focalPoint.data());
                camera->SetPosition(c.position.data());
                if (c.parallelScale > 0.0) {
                    camera->SetParallelScale(c.parallelScale);
                }
                renderer->ResetCameraClippingRange(bounds.data());
            } else {
                // Another world (another vertical exaggeration): the same direction of view,
                // fitted to the volume.
                const double centre[3] = {0.5 * (bounds[0] + bounds[1]),
                                          0.5 * (bounds[2] + bounds[3]),
                                          0.5 * (bounds[4] + bounds[5])};
                camera->SetFocalPoint(centre);
                camera->SetPosition(centre[0] + (*direction)[0], centre[1] + (*direction)[1],
                                    centre[2] + (*direction)[2]);
                renderer->ResetCamera(bounds.data());
            }
        }
    }
    window.view3d()->renderNow();  // the camera as restored, even with the volume off
    return notes;
}

// --- The file ---------------------------------------------------------------------------------

QByteArray sessionToJson(const Session& session, const QString& workArea) {
    QJsonObject root{{"format", kFormat},
                     {"version", Session::kVersion},
                     {"work_area", workArea},
                     {"saved", QDateTime::currentDateTimeUtc().toString(Qt::ISODate)},
                     {"vertical_scale", session.verticalScale}};
    if (session.renderer) {
        root["renderer"] = scene::rendererName(*session.renderer);
    }
    if (session.volumeShown) {
        root["volume_shown"] = *session.volumeShown;
    }
    if (!session.array.empty()) {
        root["array"] = QString::fromStdString(session.array);
    }
    if (session.transfer) {
        root["transfer"] =
            QJsonDocument::fromJson(QByteArray::fromStdString(scene::toJson(*session.transfer)))
                .object();
    }
    if (session.slices) {
        QJsonArray slices;
        for (const SessionSlice& s : *session.slices) {
            slices.append(jsonOf(s));
        }
        root["slices"] = slices;
    }
    if (session.camera) {
        root["camera"] = jsonOf(*session.camera);
    }
    if (session.clip) {
        root["clip"] = jsonOf(*session.clip);
    }
    return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

std::optional<Session> sessionFromJson(const QByteArray& json, const QString& workArea,
                                       QStringList* notes) {
    QStringList ignored;
    QStringList& say = notes != nullptr ? *notes : ignored;
    QJsonParseError error{};
    const QJsonDocument document = QJsonDocument::fromJson(json, &error);
    const QJsonObject root = document.object();
    if (!document.isObject() || root.value("format").toString() != kFormat) {
        say << tr("the saved session is not one (%1)")
                   .arg(document.isNull() ? error.errorString() : tr("no \"format\""));
        return std::nullopt;
    }
    const int version = root.value("version").toInt(0);
    if (version < 1 || version > Session::kVersion) {
        say << tr("the saved session is of version %1, this seisview reads %2")
                   .arg(version)
                   .arg(Session::kVersion);
        return std::nullopt;
    }
    if (root.value("work_area").toString() != workArea) {
        return std::nullopt;  // another work area's (a moved file): not this one's
    }
    Session session;
    QStringList dropped;
    if (root.contains("vertical_scale") &&
        (!readNumber(root, "vertical_scale", session.verticalScale) ||
         session.verticalScale < 0.0)) {
        session.verticalScale = 0.0;
        dropped << tr("vertical exaggeration");
    }
    if (root.contains("renderer")) {
        session.renderer = scene::rendererFromName(root.value("renderer").toString().toStdString());
        if (!session.renderer) {
            dropped << tr("renderer %1").arg(root.value("renderer").toString());
        }
    }
    if (root.value("volume_shown").isBool()) {
        session.volumeShown = root.value("volume_shown").toBool();
    }
    session.array = root.value("array").toString().toStdString();
    if (root.contains("transfer")) {
        try {
            session.transfer = scene::transferPresetFromJson(
                QJsonDocument(root.value("transfer").toObject()).toJson().toStdString(),
                "the saved session");
        } catch (const std::exception&) {
            dropped << tr("transfer function");
        }
    }
    if (root.contains("slices")) {
        std::vector<SessionSlice> slices;
        int bad = 0;
        for (const QJsonValue& value : root.value("slices").toArray()) {
            if (auto s = sliceFrom(value)) {
                slices.push_back(std::move(*s));
            } else {
                ++bad;
            }
        }
        if (bad > 0) {
            dropped << tr("%n slice(s)", bad);
        }
        if (!slices.empty() || bad == 0) {
            session.slices = std::move(slices);
        }
    }
    if (root.contains("camera")) {
        session.camera = cameraFrom(root.value("camera"));
        if (!session.camera) {
            dropped << tr("camera");
        }
    }
    if (root.contains("clip")) {
        session.clip = clipFrom(root.value("clip"));
        if (!session.clip) {
            dropped << tr("clip");
        }
    }
    if (!dropped.isEmpty()) {
        say << tr("unreadable, left out: %1").arg(dropped.join(", "));
    }
    return session;
}

QString sessionFilePath(const QString& workArea) {
    const QString canonical = QFileInfo(workArea).canonicalFilePath();
    const QString folder = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
    if (canonical.isEmpty() || folder.isEmpty()) {
        return {};
    }
    // The folder's name, for a person looking; the hash of its path, to tell apart two work
    // areas of one name.
    const QByteArray hash =
        QCryptographicHash::hash(canonical.toUtf8(), QCryptographicHash::Sha1).toHex().left(16);
    return QDir(folder).filePath(
        QString("sessions/%1-%2.json").arg(QFileInfo(canonical).fileName(), QString(hash)));
}

void writeSession(const QString& workArea, const Session& session) {
    const QString path = sessionFilePath(workArea);
    if (path.isEmpty()) {
        throw std::runtime_error(workArea.toStdString() +
                                 ": no such work area, or no place for sessions");
    }
    if (!QDir().mkpath(QFileInfo(path).absolutePath())) {
        throw std::runtime_error(QFileInfo(path).absolutePath().toStdString() +
                                 ": could not make the folder");
    }
    QSaveFile file(path);
    const QByteArray json = sessionToJson(session, QFileInfo(workArea).canonicalFilePath());
    if (!file.open(QIODevice::WriteOnly) || file.write(json) != json.size() || !file.commit()) {
        throw std::runtime_error(path.toStdString() + ": " + file.errorString().toStdString());
    }
}

std::optional<Session> readSession(const QString& workArea, QStringList* notes) {
    const QString path = sessionFilePath(workArea);
    if (path.isEmpty() || !QFileInfo::exists(path)) {
        return std::nullopt;
    }
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly)) {
        if (notes != nullptr) {
            *notes << tr("the saved session could not be read: %1").arg(file.errorString());
        }
        return std::nullopt;
    }
    return sessionFromJson(file.readAll(), QFileInfo(workArea).canonicalFilePath(), notes);
}

}  // namespace seisview::app
