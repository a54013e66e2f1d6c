#include "seisview/app/SceneView3D.h"

#include <QVTKInteractor.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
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

SceneView3D::SceneView3D(QWidget* parent) : QVTKOpenGLNativeWidget(parent) {
    setObjectName("sceneView3D");
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    setRenderWindow(window);
    vtkNew<vtkInteractorStyleTrackballCamera> style;
    interactor()->SetInteractorStyle(style);
    style->AddObserver(vtkCommand::StartInteractionEvent, this, &SceneView3D::onStartInteraction);
    style->AddObserver(vtkCommand::EndInteractionEvent, this, &SceneView3D::onEndInteraction);
    window->AddObserver(vtkCommand::EndEvent, this, &SceneView3D::onRendered);
    setMouseTracking(true);
    setToolTip({});
}

SceneView3D::~SceneView3D() {
    setScene(nullptr);
}

void SceneView3D::setScene(scene::Scene* scene) {
    vtkRenderWindow* window = renderWindow();
    if (scene_ != nullptr) {
        window->RemoveRenderer(scene_->renderer());
    }
    scene_ = scene;
    drag_.reset();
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
    return tr("inline %1, crossline %2, %3 ms: %4%5")
        .arg(p.inlineNumber, 0, 'f', 0)
        .arg(p.crosslineNumber, 0, 'f', 0)
        .arg(p.timeMs, 0, 'f', 1)
        .arg(p.value, 0, 'g', 5)
        .arg(p.traceMissing ? tr(" (missing trace)") : QString());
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
            (modifiers == Qt::NoModifier || modifiers == Qt::ControlModifier)) {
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
