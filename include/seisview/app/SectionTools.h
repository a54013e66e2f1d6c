#pragma once
// The window's sections and clipping, in two menus. Sections: an oblique plane through the middle
// of the volume, moved and turned by its handle in 3-D; a random line given as inline,crossline
// pairs (a kriged grid's x,y) or drawn by clicking nodes on a time slice in the 2-D view (two
// nodes: a vertical section between two map points); the data of the clip box, of the box
// between the bounding slices or of the random line shown, exported as SEG-Y, .vti or a work
// area. Clip: the box with its handle, kept inside or outside, a clip plane with its handle (and
// flipped to keep its other side), and the slices clipped with the volume.
// Exports run on a worker thread over a copy of the open work area (its samples mapped, shared),
// so closing the work area meanwhile leaves them whole.

#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "seisview/scene/Scene.h"

class QAction;
class QMainWindow;
class QMenu;
class QProgressDialog;

namespace seisview::app {

class SceneView3D;
class SliceView2D;

class SectionTools : public QObject {
    Q_OBJECT
  public:
    /// Adds the Sections and Clip menus to the window's menu bar.
    SectionTools(QMainWindow* window, SceneView3D* view3d, SliceView2D* view2d);
    /// Cancels an export under way and waits for it.
    ~SectionTools() override;

    /// The scene to work on (not owned; null disables the menus). Clears the clip handles.
    void setScene(scene::Scene* scene);
    /// What the box between slices is (the slices panel's bounding slices).
    void setBoundingSlices(std::function<std::vector<scene::SliceId>()> boundingSlices);
    /// Which slice the 2-D view shows (the random line exported is that one when it is one).
    void setSliceIn2d(std::function<std::optional<scene::SliceId>()> sliceIn2d);

    /// Adds an oblique plane through the middle of the volume, facing the camera's side, with
    /// its handle on.
    scene::SliceId addPlane();
    /// Adds a random line from "IL,XL:IL,XL[:...]" (a kriged grid's "x,y:x,y"). Throws
    /// std::invalid_argument saying what is wrong with the text.
    scene::SliceId addRandomLine(const QString& nodes);
    /// The nodes of "IL,XL:IL,XL[:...]"; throws std::invalid_argument.
    static std::vector<scene::MapNode> parseNodes(const QString& text);

    /// What can be exported as data.
    enum class ExportWhat {
        ClipBox,           // the clip box (on, and kept inside)
        BoxBetweenSlices,  // between the bounding axis slices, per axis with two or more
        RandomLine,        // the random line in the 2-D view, else the last one added
    };
    /// Starts writing it to `target` on a worker thread, by its extension as `seis export`
    /// does (.sgy/.segy, .vti, else a new work area; a random line only as SEG-Y), with progress
    /// and Cancel; exportFinished follows. False, with exportFinished already emitted, where
    /// there is nothing of that kind or an export is running.
    bool exportData(ExportWhat what, const QString& target);
    bool exporting() const { return exportWatcher_.isRunning(); }
    void cancelExport() { exportCancel_ = true; }

    QMenu* sectionsMenu() const { return sections_; }
    QMenu* clipMenu() const { return clip_; }
    QAction* drawRandomLineAction() const { return drawLine_; }
    QAction* clipBoxAction() const { return clipBox_; }
    QAction* invertBoxAction() const { return invertBox_; }
    QAction* clipPlaneAction() const { return clipPlane_; }
    QAction* clipSlicesAction() const { return clipSlices_; }
    QAction* flipClipPlaneAction() const { return flipPlane_; }

  signals:
    /// A slice was added here: the slices panel gets a row for it, the 2-D view shows it.
    void sliceAdded(scene::SliceId id);
    /// The user wants to draw a random line: the 2-D view should show a time slice.
    void timeSliceWanted();
    void sceneChanged();
    /// An export ended: what was written, or why nothing was.
    void exportFinished(bool written, const QString& message);
    /// The user cancelled an export: nothing was left behind.
    void exportCancelled(const QString& message);

  private:
    struct ExportOutcome {
        bool written = false;
        QString message;
        bool cancelled = false;
    };
    void askRandomLine();
    void askExport(ExportWhat what);
    void setClipBox(bool on);

    QMainWindow* window_;
    SceneView3D* view3d_;
    SliceView2D* view2d_;
    scene::Scene* scene_ = nullptr;
    std::function<std::vector<scene::SliceId>()> boundingSlices_;
    std::function<std::optional<scene::SliceId>()> sliceIn2d_;
    QMenu* sections_;
    QMenu* clip_;
    QAction* drawLine_;
    QAction* clipBox_;
    QAction* invertBox_;
    QAction* clipPlane_;
    QAction* clipSlices_;
    QAction* flipPlane_;
    QFutureWatcher<ExportOutcome> exportWatcher_;
    std::atomic<bool> exportCancel_{false};
    QProgressDialog* exportProgress_ = nullptr;
};

}  // namespace seisview::app
