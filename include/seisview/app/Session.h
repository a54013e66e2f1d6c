#pragma once
// A work area's session: what the user set up in the window (the slices, the camera, the
// renderer, the transfer function, the clip, the array shown and the vertical exaggeration),
// kept per work area outside it (the work area may be read-only or shared) and restored when it
// opens again. Positions are kept in survey units (line numbers and ms, or a kriged grid's x, y,
// z) and planes in survey space, not in the world, so that a session outlives a change of the
// world (another vertical exaggeration, georeferencing) and a work area re-made over other lines
// keeps what still fits. The file format is in docs/formats.md ("The session file").

#include <QByteArray>
#include <QString>
#include <QStringList>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "seisview/scene/Scene.h"

namespace seisview::app {

class MainWindow;

/// The clip as the window holds it: the Clip menu's checks, the slices panel's box between the
/// bounding slices, and what they put in the scene. Undo and the session share it.
struct ClipState {
    bool clipBox = false;        // the Clip menu's box (and its handle)
    bool inverted = false;       // what lies outside the box is kept
    bool clipPlane = false;      // the Clip menu's plane (and its handle)
    bool slicesClipped = false;  // the slices are clipped too
    bool betweenSlices = false;  // the slices panel's "Only between the bounding slices"
    std::optional<scene::IndexBox> box;
    std::vector<scene::ClipPlane> planes;
    std::map<scene::SliceId, bool> bounds;  // "bounds volume" of each axis slice
};
ClipState clipStateOf(const MainWindow& window);
/// Sets the scene, the Clip menu, the slices panel's checks and the 3-D handles to `state`.
void applyClipState(MainWindow& window, const ClipState& state);
/// Whether two states clip alike. The box between the slices follows them, so it is not compared
/// while that is on (a slice move is not a clip change), nor are the bounding checks while it is
/// off (they do nothing then).
bool sameClip(const ClipState& a, const ClipState& b);

/// A plane in survey space: a point as positions along InLine, CrossLine and TimeSlice (line
/// numbers and ms, or x, y, z) and its normal there, so that it stays the same plane of the
/// samples whatever the world's scale.
struct SurveyPlane {
    std::array<double, 3> point{};
    std::array<double, 3> normal{0.0, 0.0, 1.0};
};

struct SessionSlice {
    scene::SliceKind kind = scene::SliceKind::Axis;
    std::string axis;       // Axis: SurveyFrame::axisName ("inline", "crossline", "time"; "x"...)
    double position = 0.0;  // Axis: line number, ms or grid coordinate
    SurveyPlane plane;      // Plane
    std::vector<scene::MapNode> nodes;  // RandomLine
    bool visible = true;
    double opacity = 1.0;
    std::optional<scene::ColorMapName> colorMap;  // nullopt: the volume's, following it
    bool boundsVolume = true;                     // axis slices: "bounds volume"
    bool in2d = false;                            // the slice the 2-D view shows
};

struct SessionCamera {
    std::array<double, 3> position{};
    std::array<double, 3> focalPoint{};
    std::array<double, 3> viewUp{0.0, 0.0, 1.0};
    double viewAngle = 30.0;
    bool parallelProjection = false;
    double parallelScale = 1.0;
    /// The volume's world bounds when it was saved: in another world (another vertical
    /// exaggeration) the camera keeps its direction and is fitted to the volume again.
    std::array<double, 6> worldBounds{};
};

struct SessionClip {
    bool clipBox = false;
    bool inverted = false;
    bool clipPlane = false;
    bool slicesClipped = false;
    bool betweenSlices = false;
    /// The box as survey ranges along InLine, CrossLine and TimeSlice.
    std::optional<std::array<std::array<double, 2>, 3>> box;
    std::vector<SurveyPlane> planes;
};

/// What is absent is left as the window has it.
struct Session {
    static constexpr int kVersion = 1;
    double verticalScale = 0.0;  // MainWindow::verticalExaggeration; 0: automatic
    std::optional<scene::RendererKind> renderer;
    std::optional<bool> volumeShown;
    std::string array;  // the array shown (kriged work areas); empty: the default
    std::optional<scene::TransferPreset> transfer;
    std::optional<std::vector<SessionSlice>> slices;
    std::optional<SessionCamera> camera;
    std::optional<SessionClip> clip;
};

/// The window's session of its open work area. Throws std::logic_error when none is open.
Session captureSession(const MainWindow& window);
/// Applies what is scene-bound (array, slices, clip, camera) to the window's freshly opened
/// scene; the renderer, the volume and the transfer function go in before the scene is built
/// (MainWindow). What does not fit the work area is dropped: the notes say what.
QStringList applySession(MainWindow& window, const Session& session);

/// As JSON; `workArea` is the canonical path it belongs to.
QByteArray sessionToJson(const Session& session, const QString& workArea);
/// Reads what it can: nullopt (with a note) for a file that is not a session or is of a newer
/// version; entries of the wrong kind are dropped with a note.
std::optional<Session> sessionFromJson(const QByteArray& json, const QString& workArea,
                                       QStringList* notes);

/// The session file of a work area: one JSON file per work area under
/// QStandardPaths::AppDataLocation/sessions, named after the folder and a hash of its canonical
/// path. Empty when the folder does not exist.
QString sessionFilePath(const QString& workArea);
/// Writes it atomically (QSaveFile); throws std::runtime_error naming the file.
void writeSession(const QString& workArea, const Session& session);
/// Reads it; nullopt where there is none or it cannot be used (notes say why).
std::optional<Session> readSession(const QString& workArea, QStringList* notes);

}  // namespace seisview::app
