#pragma once
// The 3-D view: the scene's renderer in a QVTKOpenGLNativeWidget (GLX under Qt). The left button
// pressed on a slice drags it along its normal; pressed elsewhere (or with Alt) it rotates, the
// middle button (or Shift + left) pans, the wheel and the right button zoom (VTK's trackball
// camera). While the camera moves the scene renders with its
// interactive level of detail and refines when the mouse is released. Each frame's time and what
// lies under the cursor are reported.

#include <QVTKOpenGLNativeWidget.h>
#include <QImage>
#include <memory>
#include <optional>

#include "seisview/scene/Scene.h"

class vtkObject;
class vtkBoxWidget2;

namespace seisview::app {

class SceneView3D : public QVTKOpenGLNativeWidget {
    Q_OBJECT
  public:
    explicit SceneView3D(QWidget* parent = nullptr);
    ~SceneView3D() override;

    /// The scene to show (not owned; null shows nothing). Resets the camera.
    void setScene(scene::Scene* scene);
    scene::Scene* scene() const { return scene_; }
    /// Renders a still (full quality) frame now.
    void renderNow();
    /// Renders a frame at the interactive level of detail (while something is being dragged).
    void renderInteractive();
    /// A still frame at `size` pixels (cut to its aspect ratio): larger than the view, the scene
    /// rendered again at a whole multiple of the view's size (scene::captureWindow), not a
    /// stretched frame.
    QImage renderImage(const QSize& size);
    double lastFrameSeconds() const { return lastFrameSeconds_; }
    /// What is under a widget position (Qt's coordinates, origin top left), or empty.
    QString describe(const QPoint& position) const;
    /// Moves slice `id` to the position under widget point `position`, as dragging it does
    /// from `grabbed` (the widget point where the slice was picked).
    void dragSlice(scene::SliceId id, const QPoint& grabbed, const QPoint& position);

    // Handles (VTK's 3-D widgets) that edit the scene; a left press on one goes to it, not to
    // the slice beneath.
    /// A plane handle on oblique plane `id` (nullopt: none): dragging the plane moves it, its
    /// arrow turns it (scene::Scene::setSlicePlane).
    void editPlane(std::optional<scene::SliceId> id);
    std::optional<scene::SliceId> editedPlane() const;
    /// A box handle on the volume box (the whole volume when there is none): dragging its faces
    /// sets the scene's volume box, in whole samples and lines.
    void setClipBoxHandle(bool on);
    bool clipBoxHandle() const;
    /// The clip box's handle, for tests that move it as a drag would.
    vtkBoxWidget2* clipBoxWidget() const;
    /// A plane handle that clips the volume (the scene's one clip plane); off removes the clip
    /// plane.
    void setClipPlaneHandle(bool on);
    bool clipPlaneHandle() const;

  signals:
    void frameRendered(double seconds, bool interactive);
    void hovered(const QString& description);
    void sliceDragged(scene::SliceId id);
    /// The volume box or the clip plane was changed by its handle.
    void clipChanged();

  protected:
    bool event(QEvent* event) override;

  private:
    void onStartInteraction(vtkObject*, unsigned long, void*);
    void onEndInteraction(vtkObject*, unsigned long, void*);
    void onRendered(vtkObject*, unsigned long, void*);
    std::array<double, 2> toDisplay(const QPoint& position) const;
    bool onHandle(const QPoint& position) const;
    void onHandleMoved(vtkObject* caller, unsigned long, void*);

    scene::Scene* scene_ = nullptr;
    bool interacting_ = false;
    double lastFrameSeconds_ = 0.0;
    struct Drag {
        scene::SliceId slice;
        QPoint grabbed;
        std::array<double, 3> start;  // world point picked
    };
    std::optional<Drag> drag_;
    struct Handles;
    std::unique_ptr<Handles> handles_;
};

}  // namespace seisview::app
