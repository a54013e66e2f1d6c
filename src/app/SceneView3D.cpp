#include "seisview/app/SceneView3D.h"

#include <QVTKInteractor.h>
#include <vtkBoxRepresentation.h>
#include <vtkBoxWidget2.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImplicitPlaneRepresentation.h>
#include <vtkImplicitPlaneWidget2.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkTransform.h>
#include <QMouseEvent>

#include <algorithm>
#include <cmath>

#include "seisview/app/WorkAreaText.h"
#include "seisview/scene/WindowCapture.h"

namespace seisview::app {
namespace {

double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

std::array<double, 3> minus(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

}  // namespace

struct SceneView3D::Handles {
    vtkNew<vtkImplicitPlaneWidget2> planeWidget;
    vtkNew<vtkImplicitPlaneRepresentation> planeRepresentation;
    std::optional<scene::SliceId> plane;
    vtkNew<vtkBoxWidget2> boxWidget;
    vtkNew<vtkBoxRepresentation> boxRepresentation;
    vtkNew<vtkImplicitPlaneWidget2> clipWidget;
    vtkNew<vtkImplicitPlaneRepresentation> clipRepresentation;

    // The volume's world bounds (what a handle is placed over): all eight corners, as a rotated
    // survey's box is not along the world's axes.
    static std::array<double, 6> boundsOf(const scene::Scene& scene,
                                          const std::optional<scene::IndexBox>& box) {
        const volume::Dims& d = scene.workArea().volume.dims();
        const scene::IndexBox whole{{0, d.samples - 1}, {0, d.crosslines - 1}, {0, d.inlines - 1}};
        const scene::IndexBox b = box.value_or(whole);
        std::array<double, 6> bounds{};
        for (int corner = 0; corner < 8; ++corner) {
            const auto w = scene.frame().worldOf(double(b.samples[corner & 1]),
                                                 double(b.crosslines[(corner >> 1) & 1]),
                                                 double(b.inlines[(corner >> 2) & 1]));
            for (std::size_t a = 0; a < 3; ++a) {
                bounds[2 * a] = corner == 0 ? w[a] : std::min(bounds[2 * a], w[a]);
                bounds[2 * a + 1] = corner == 0 ? w[a] : std::max(bounds[2 * a + 1], w[a]);
            }
        }
        return bounds;
    }
    // The box handle is placed in the image data's frame (index x spacing) and turned into the
    // world by the props' own matrix, so that it stays along the survey's lines however the
    // survey lies on the map; its faces then move along single index axes.
    static void placeBox(vtkBoxRepresentation* r, const scene::Scene& scene,
                         const scene::IndexBox& b) {
        const std::array<double, 3> h = scene.frame().dataSpacing();
        double bounds[6] = {double(b.samples[0]) * h[0],    double(b.samples[1]) * h[0],
                            double(b.crosslines[0]) * h[1], double(b.crosslines[1]) * h[1],
                            double(b.inlines[0]) * h[2],    double(b.inlines[1]) * h[2]};
        r->SetPlaceFactor(1.0);
        r->PlaceWidget(bounds);
        vtkNew<vtkTransform> toWorld;
        toWorld->SetMatrix(scene.frame().dataToWorld().data());
        r->SetTransform(toWorld);
    }
    static void placePlane(vtkImplicitPlaneRepresentation* r, std::array<double, 6> bounds,
                           const std::array<double, 3>& origin,
                           const std::array<double, 3>& normal) {
        r->SetPlaceFactor(1.0);
        r->PlaceWidget(bounds.data());
        r->SetOrigin(origin[0], origin[1], origin[2]);
        r->SetNormal(normal[0], normal[1], normal[2]);
        r->OutlineTranslationOff();
        r->ScaleEnabledOff();
        r->SetTubing(0);
    }
};

SceneView3D::SceneView3D(QWidget* parent)
    : QVTKOpenGLNativeWidget(parent), handles_(std::make_unique<Handles>()) {
    setObjectName("sceneView3D");
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    setRenderWindow(window);
    vtkNew<vtkInteractorStyleTrackballCamera> style;
    interactor()->SetInteractorStyle(style);
    interactor()->SetDesiredUpdateRate(scene::kInteractiveFrameRate);
    style->AddObserver(vtkCommand::StartInteractionEvent, this, &SceneView3D::onStartInteraction);
    style->AddObserver(vtkCommand::EndInteractionEvent, this, &SceneView3D::onEndInteraction);
    window->AddObserver(vtkCommand::EndEvent, this, &SceneView3D::onRendered);
    setMouseTracking(true);
    setToolTip({});
    Handles& h = *handles_;
    h.planeWidget->SetRepresentation(h.planeRepresentation);
    h.boxWidget->SetRepresentation(h.boxRepresentation);
    h.boxWidget->RotationEnabledOff();  // the box stays along the survey's lines (placeBox)
    h.clipWidget->SetRepresentation(h.clipRepresentation);
    h.clipRepresentation->DrawPlaneOff();  // the cut itself shows where it is
    for (vtkAbstractWidget* w : {static_cast<vtkAbstractWidget*>(h.planeWidget),
                                 static_cast<vtkAbstractWidget*>(h.boxWidget),
                                 static_cast<vtkAbstractWidget*>(h.clipWidget)}) {
        w->SetInteractor(interactor());
        w->AddObserver(vtkCommand::InteractionEvent, this, &SceneView3D::onHandleMoved);
        w->AddObserver(vtkCommand::StartInteractionEvent, this, &SceneView3D::onStartInteraction);
        w->AddObserver(vtkCommand::EndInteractionEvent, this, &SceneView3D::onEndInteraction);
    }
}

SceneView3D::~SceneView3D() {
    setScene(nullptr);
}

void SceneView3D::editPlane(std::optional<scene::SliceId> id) {
    Handles& h = *handles_;
    if (scene_ == nullptr || !id || !scene_->hasSlice(*id) ||
        scene_->sliceKind(*id) != scene::SliceKind::Plane) {
        h.plane.reset();
        h.planeWidget->Off();
        renderNow();
        return;
    }
    h.plane = id;
    const scene::SlicePlane plane = scene_->slicePlane(*id);
    Handles::placePlane(h.planeRepresentation, Handles::boundsOf(*scene_, std::nullopt),
                        plane.point, plane.normal);
    h.planeWidget->On();
    renderNow();
}
std::optional<scene::SliceId> SceneView3D::editedPlane() const {
    return handles_->plane;
}

void SceneView3D::setClipBoxHandle(bool on) {
    Handles& h = *handles_;
    if (!on || scene_ == nullptr) {
        h.boxWidget->Off();
        renderNow();
        return;
    }
    const volume::Dims& d = scene_->workArea().volume.dims();
    Handles::placeBox(h.boxRepresentation, *scene_,
                      scene_->volumeBox().value_or(scene::IndexBox{
                          {0, d.samples - 1}, {0, d.crosslines - 1}, {0, d.inlines - 1}}));
    h.boxWidget->On();
    renderNow();
}
bool SceneView3D::clipBoxHandle() const {
    return handles_->boxWidget->GetEnabled() != 0;
}
vtkBoxWidget2* SceneView3D::clipBoxWidget() const {
    return handles_->boxWidget;
}

void SceneView3D::setClipPlaneHandle(bool on) {
    Handles& h = *handles_;
    if (!on || scene_ == nullptr) {
        h.clipWidget->Off();
        if (scene_ != nullptr && !scene_->clipPlanes().empty()) {
            scene_->setClipPlanes({});
            emit clipChanged();
        }
        renderNow();
        return;
    }
    const std::array<double, 6> bounds = Handles::boundsOf(*scene_, std::nullopt);
    const std::array<double, 3> centre{0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
                                       0.5 * (bounds[4] + bounds[5])};
    // Keeps the first inlines' half to begin with.
    const std::array<double, 3> towardsFirst = scene_->frame().inlineDirection();
    const scene::ClipPlane plane =
        scene_->clipPlanes().empty()
            ? scene::ClipPlane{centre, {-towardsFirst[0], -towardsFirst[1], -towardsFirst[2]}}
            : scene_->clipPlanes().front();
    Handles::placePlane(h.clipRepresentation, bounds, plane.point, plane.normal);
    scene_->setClipPlanes({plane});
    h.clipWidget->On();
    emit clipChanged();
    renderNow();
}
bool SceneView3D::clipPlaneHandle() const {
    return handles_->clipWidget->GetEnabled() != 0;
}

bool SceneView3D::onHandle(const QPoint& position) const {
    const auto display = toDisplay(position);
    const int x = static_cast<int>(display[0]);
    const int y = static_cast<int>(display[1]);
    const Handles& h = *handles_;
    const auto over = [&](vtkAbstractWidget* widget, vtkWidgetRepresentation* representation) {
        return widget->GetEnabled() != 0 &&
               representation->ComputeInteractionState(x, y, 0) != 0;  // 0: outside
    };
    return over(h.planeWidget, h.planeRepresentation) || over(h.boxWidget, h.boxRepresentation) ||
           over(h.clipWidget, h.clipRepresentation);
}

void SceneView3D::onHandleMoved(vtkObject* caller, unsigned long, void*) {
    if (scene_ == nullptr) {
        return;
    }
    Handles& h = *handles_;
    if (caller == h.planeWidget.GetPointer() && h.plane && scene_->hasSlice(*h.plane)) {
        scene::SlicePlane plane;
        h.planeRepresentation->GetOrigin(plane.point.data());
        h.planeRepresentation->GetNormal(plane.normal.data());
        scene_->setSlicePlane(*h.plane, plane);
        emit sliceDragged(*h.plane);
    } else if (caller == h.clipWidget.GetPointer()) {
        scene::ClipPlane plane;
        h.clipRepresentation->GetOrigin(plane.point.data());
        h.clipRepresentation->GetNormal(plane.normal.data());
        scene_->setClipPlanes({plane});
        emit clipChanged();
    } else if (caller == h.boxWidget.GetPointer()) {
        vtkNew<vtkPolyData> hexahedron;
        h.boxRepresentation->GetPolyData(hexahedron);
        // The box's corners (its first eight points) to whole samples and lines, fastest index
        // axis first.
        std::array<double, 3> lo{};
        std::array<double, 3> hi{};
        for (vtkIdType k = 0; k < 8; ++k) {
            double w[3];
            hexahedron->GetPoint(k, w);
            const auto index = scene_->frame().indexOf({w[0], w[1], w[2]});
            for (std::size_t a = 0; a < 3; ++a) {
                lo[a] = k == 0 ? index[a] : std::min(lo[a], index[a]);
                hi[a] = k == 0 ? index[a] : std::max(hi[a], index[a]);
            }
        }
        std::array<std::array<std::int64_t, 2>, 3> range{};
        for (std::size_t a = 0; a < 3; ++a) {
            range[a] = {std::llround(lo[a]), std::llround(hi[a])};
        }
        scene_->setVolumeBox(scene::IndexBox{range[0], range[1], range[2]});
        emit clipChanged();
    }
}

void SceneView3D::setScene(scene::Scene* scene) {
    vtkRenderWindow* window = renderWindow();
    if (scene_ != nullptr) {
        window->RemoveRenderer(scene_->renderer());
    }
    scene_ = scene;
    drag_.reset();
    handles_->plane.reset();
    handles_->planeWidget->Off();
    handles_->boxWidget->Off();
    handles_->clipWidget->Off();
    if (scene_ != nullptr) {
        window->AddRenderer(scene_->renderer());
        scene_->resetCamera();
    }
    renderNow();
}

void SceneView3D::renderNow() {
    if (scene_ != nullptr) {
        scene_->setInteractive(false);
    }
    renderWindow()->Render();
    update();
}

void SceneView3D::renderInteractive() {
    if (scene_ != nullptr) {
        scene_->setInteractive(true);
    }
    renderWindow()->Render();
    update();
}

std::array<double, 2> SceneView3D::toDisplay(const QPoint& position) const {
    const double ratio = devicePixelRatioF();
    return {position.x() * ratio, (height() - 1 - position.y()) * ratio};
}

QString SceneView3D::describe(const QPoint& position) const {
    if (scene_ == nullptr) {
        return {};
    }
    const auto display = toDisplay(position);
    const std::optional<scene::ScenePick> pick = scene_->pick(display[0], display[1]);
    if (!pick) {
        return {};
    }
    const scene::SurveyPoint& p = pick->point;
    if (scene_->frame().kriged) {
        return describeGridPoint(scene_->frame(), p.position, p.value, scene_->workArea().manifest,
                                 scene_->categorical());
    }
    return describeSeismicPoint(
        scene_->frame(), static_cast<double>(p.sampleIndex), static_cast<double>(p.crosslineIndex),
        static_cast<double>(p.inlineIndex), QString::number(p.value, 'g', 5), p.traceMissing);
}

void SceneView3D::dragSlice(scene::SliceId id, const QPoint& grabbed, const QPoint& position) {
    if (scene_ == nullptr || !scene_->hasSlice(id)) {
        return;
    }
    if (!drag_ || drag_->slice != id || drag_->grabbed != grabbed) {
        const auto display = toDisplay(grabbed);
        const auto pick = scene_->pick(display[0], display[1]);
        if (!pick || pick->slice != id) {
            return;
        }
        drag_ = Drag{id, grabbed, pick->world};
    }
    // The point on the line through the grabbed point along the slice's normal that comes
    // closest to the ray under the cursor.
    vtkRenderer* renderer = scene_->renderer();
    const auto display = toDisplay(position);
    std::array<double, 3> ends[2];
    for (int i = 0; i < 2; ++i) {
        renderer->SetDisplayPoint(display[0], display[1], i);
        renderer->DisplayToWorld();
        const double* w = renderer->GetWorldPoint();
        ends[i] = {w[0] / w[3], w[1] / w[3], w[2] / w[3]};
    }
    const std::array<double, 3> normal = scene_->sliceNormal(id);
    const std::array<double, 3> ray = minus(ends[1], ends[0]);
    const std::array<double, 3> w0 = minus(drag_->start, ends[0]);
    const double b = dot(normal, ray);
    const double c = dot(ray, ray);
    const double denominator = dot(normal, normal) * c - b * b;
    if (std::abs(denominator) < 1e-12 * c) {
        return;  // looking along the normal: no way to tell how far
    }
    const double t = (b * dot(ray, w0) - c * dot(normal, w0)) / denominator;
    const std::array<double, 3> target = {drag_->start[0] + t * normal[0],
                                          drag_->start[1] + t * normal[1],
                                          drag_->start[2] + t * normal[2]};
    scene_->moveSliceToWorldPoint(id, target);
    if (handles_->plane == id) {  // the handle goes with the plane it edits
        const scene::SlicePlane plane = scene_->slicePlane(id);
        handles_->planeRepresentation->SetOrigin(plane.point[0], plane.point[1], plane.point[2]);
    }
    emit sliceDragged(id);
}

bool SceneView3D::event(QEvent* event) {
    const QEvent::Type type = event->type();
    if (scene_ != nullptr && (type == QEvent::MouseButtonPress || type == QEvent::MouseMove ||
                              type == QEvent::MouseButtonRelease)) {
        auto* mouse = static_cast<QMouseEvent*>(event);
        // A left press on a slice grabs it (Ctrl too, as before); Shift (pan) and Alt (rotate)
        // go to the camera wherever they start.
        const Qt::KeyboardModifiers modifiers =
            mouse->modifiers() & (Qt::ShiftModifier | Qt::ControlModifier | Qt::AltModifier);
        if (event->type() == QEvent::MouseButtonPress && mouse->button() == Qt::LeftButton &&
            (modifiers == Qt::NoModifier || modifiers == Qt::ControlModifier) &&
            !onHandle(mouse->pos())) {
            const auto display = toDisplay(mouse->pos());
            const auto pick = scene_->pick(display[0], display[1]);
            if (pick && pick->slice) {
                drag_ = Drag{*pick->slice, mouse->pos(), pick->world};
                scene_->setInteractive(true);
                return true;  // the camera stays where it is
            }
        } else if (event->type() == QEvent::MouseMove && drag_) {
            dragSlice(drag_->slice, drag_->grabbed, mouse->pos());
            renderInteractive();
            return true;
        } else if (event->type() == QEvent::MouseButtonRelease && drag_) {
            drag_.reset();
            renderNow();
            return true;
        } else if (event->type() == QEvent::MouseMove && mouse->buttons() == Qt::NoButton) {
            emit hovered(describe(mouse->pos()));
        }
    }
    return QVTKOpenGLNativeWidget::event(event);
}

void SceneView3D::onStartInteraction(vtkObject*, unsigned long, void*) {
    interacting_ = true;
    if (scene_ != nullptr) {
        scene_->setInteractive(true);
    }
}

void SceneView3D::onEndInteraction(vtkObject*, unsigned long, void*) {
    interacting_ = false;
    // Refine: one still frame once the camera stops.
    renderNow();
}

void SceneView3D::onRendered(vtkObject*, unsigned long, void*) {
    if (scene_ == nullptr) {
        return;
    }
    lastFrameSeconds_ = scene_->renderer()->GetLastRenderTimeInSeconds();
    emit frameRendered(lastFrameSeconds_, interacting_ || drag_.has_value());
}

QImage SceneView3D::renderImage(const QSize& size) {
    if (size.isEmpty()) {
        return {};
    }
    if (scene_ != nullptr) {
        scene_->setInteractive(false);
    }
    // Up to the view's size, a still frame of it; larger, the scene rendered again at the
    // smallest whole multiple of the view's size that covers `size` (VTK's tiled rendering, which
    // our mapper follows tile by tile). Either is then scaled and cut to `size`.
    const double ratio = devicePixelRatioF();
    const QSize pixels(static_cast<int>(std::lround(width() * ratio)),
                       static_cast<int>(std::lround(height() * ratio)));
    const int scale =
        pixels.isEmpty()
            ? 1
            : static_cast<int>(std::ceil(std::max(size.width() / double(pixels.width()),
                                                  size.height() / double(pixels.height())) -
                                         1e-9));
    QImage frame;
    if (scale <= 1) {
        frame = grabFramebuffer();
    } else {
        makeCurrent();
        const render::Image picture = scene::captureWindow(renderWindow(), scale);
        doneCurrent();
        frame = QImage(picture.width, picture.height, QImage::Format_RGB32);
        for (int y = 0; y < picture.height; ++y) {
            auto* line = reinterpret_cast<QRgb*>(frame.scanLine(picture.height - 1 - y));
            for (int x = 0; x < picture.width; ++x) {
                const float* p = picture.pixel(x, y);
                line[x] = qRgb(static_cast<int>(std::lround(p[0] * 255.0f)),
                               static_cast<int>(std::lround(p[1] * 255.0f)),
                               static_cast<int>(std::lround(p[2] * 255.0f)));
            }
        }
        renderNow();  // the view itself, as it was
    }
    if (frame.isNull()) {
        return {};
    }
    if (frame.size() == size) {
        return frame;
    }
    const QImage scaled =
        frame.scaled(size, Qt::KeepAspectRatioByExpanding, Qt::SmoothTransformation);
    return scaled.copy((scaled.width() - size.width()) / 2, (scaled.height() - size.height()) / 2,
                       size.width(), size.height());
}

}  // namespace seisview::app
