#include "seisview/app/UndoCommands.h"

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QKeySequence>
#include <QMouseEvent>
#include <QTimer>
#include <QUndoCommand>
#include <QUndoStack>
#include <functional>
#include <map>

#include "seisview/app/MainWindow.h"
#include "seisview/app/SceneView3D.h"
#include "seisview/app/SectionTools.h"
#include "seisview/app/Session.h"
#include "seisview/app/SlicesPanel.h"
#include "seisview/app/TransferFunctionEditor.h"

namespace seisview::app {
namespace {

// QUndoCommand::id: commands of one kind may merge.
enum Kind { kSliceMove = 1, kTransfer = 2, kClip = 3 };

// Where a slice is: what undoing a move puts back.
struct SlicePose {
    scene::SliceKind kind = scene::SliceKind::Axis;
    std::int64_t index = 0;
    scene::SlicePlane plane;
    std::vector<scene::MapNode> nodes;
};

bool operator==(const SlicePose& a, const SlicePose& b) {
    if (a.kind != b.kind) {
        return false;
    }
    switch (a.kind) {
        case scene::SliceKind::Axis:
            return a.index == b.index;
        case scene::SliceKind::Plane:
            return a.plane.point == b.plane.point && a.plane.normal == b.plane.normal;
        case scene::SliceKind::RandomLine:
            return a.nodes == b.nodes;
    }
    return true;
}

SlicePose poseOf(const scene::Scene& scene, scene::SliceId id) {
    SlicePose pose;
    pose.kind = scene.sliceKind(id);
    switch (pose.kind) {
        case scene::SliceKind::Axis:
            pose.index = scene.sliceIndex(id);
            break;
        case scene::SliceKind::Plane:
            pose.plane = scene.slicePlane(id);
            break;
        case scene::SliceKind::RandomLine:
            pose.nodes = scene.randomLineNodes(id);
            break;
    }
    return pose;
}

bool sameLook(const scene::TransferPreset& a, const scene::TransferPreset& b) {
    return a.colorMap == b.colorMap && a.clipPercentile == b.clipPercentile &&
           a.opacity == b.opacity && a.unitDistanceVoxels == b.unitDistanceVoxels;
}

bool samePreset(const scene::TransferPreset& a, const scene::TransferPreset& b) {
    return a.name == b.name && sameLook(a, b);
}

QString describeTransfer(const scene::TransferPreset& before, const scene::TransferPreset& after) {
    if (after.name != before.name) {
        const auto builtIn = scene::builtInPreset(after.name);
        if (builtIn && sameLook(*builtIn, after)) {
            return QObject::tr("Choose the preset %1").arg(QString::fromStdString(after.name));
        }
    }
    if (after.clipPercentile != before.clipPercentile) {
        return QObject::tr("Clip at %1 %").arg(after.clipPercentile);
    }
    if (after.colorMap != before.colorMap) {
        const auto named = scene::namedColorMap(after.colorMap);
        return named ? QObject::tr("Colour map %1").arg(scene::colorMapName(*named))
                     : QObject::tr("Edit the colour map");
    }
    if (after.opacity != before.opacity) {
        return QObject::tr("Edit the opacity curve");
    }
    return QObject::tr("Edit the transfer function");
}

QString describeClip(const ClipState& before, const ClipState& after) {
    const auto onOff = [](bool on, const char* whenOn, const char* whenOff) {
        return QObject::tr(on ? whenOn : whenOff);
    };
    // One box at a time: the one switched on names the change.
    if (after.clipBox && !before.clipBox) {
        return QObject::tr("Clip box on");
    }
    if (after.betweenSlices != before.betweenSlices) {
        return onOff(after.betweenSlices, "Volume between the bounding slices", "Whole volume");
    }
    if (after.clipBox != before.clipBox) {
        return QObject::tr("Clip box off");
    }
    if (after.clipPlane != before.clipPlane) {
        return onOff(after.clipPlane, "Clip plane on", "Clip plane off");
    }
    if (after.inverted != before.inverted) {
        return onOff(after.inverted, "Keep what lies outside the box",
                     "Keep what lies inside the box");
    }
    if (after.slicesClipped != before.slicesClipped) {
        return onOff(after.slicesClipped, "Clip the slices too", "Clip the volume only");
    }
    if (after.planes.size() == 1 && before.planes.size() == 1 &&
        after.planes[0].point == before.planes[0].point) {
        const auto& a = after.planes[0].normal;
        const auto& b = before.planes[0].normal;
        if (a[0] == -b[0] && a[1] == -b[1] && a[2] == -b[2]) {
            return QObject::tr("Flip the clip plane");
        }
    }
    bool samePlanes = after.planes.size() == before.planes.size();
    for (std::size_t i = 0; samePlanes && i < after.planes.size(); ++i) {
        samePlanes = after.planes[i].point == before.planes[i].point &&
                     after.planes[i].normal == before.planes[i].normal;
    }
    if (!samePlanes) {
        return QObject::tr("Move the clip plane");
    }
    if (after.betweenSlices) {
        return QObject::tr("Choose the bounding slices");
    }
    return QObject::tr("Move the clip box");
}

// One gesture: the serial of the press or key that began it, whether it is a mouse press still
// going on (whose changes merge), and the turn of the event loop it came in (one clip action
// goes through several handlers, each changing part of the clip: one command).
struct Gesture {
    int serial = 0;
    bool mouse = false;
    int cascade = 0;
};

// A change from `before` to `after` of one thing (`target`: a slice, or 0). Pushed once done, so
// its first redo does nothing.
template <typename State>
class StateCommand : public QUndoCommand {
  public:
    struct Behaviour {
        std::function<void(const State&)> apply;
        std::function<QString(const State&, const State&)> describe;
        std::function<bool(const State&, const State&)> same;
    };
    StateCommand(Kind kind, int target, State before, State after, Gesture gesture,
                 Behaviour behaviour)
        : kind_(kind),
          target_(target),
          before_(std::move(before)),
          after_(std::move(after)),
          gesture_(gesture),
          behaviour_(std::move(behaviour)) {
        setText(behaviour_.describe(before_, after_));
    }

    int id() const override { return kind_; }
    bool mergeWith(const QUndoCommand* other) override {
        const auto* o = static_cast<const StateCommand*>(other);  // the same id: the same type
        const bool oneDrag =
            gesture_.mouse && o->gesture_.mouse && o->gesture_.serial == gesture_.serial;
        const bool oneAction = kind_ == kClip && o->gesture_.cascade == gesture_.cascade;
        if (o->target_ != target_ || !(oneDrag || oneAction)) {
            return false;
        }
        after_ = o->after_;
        setText(behaviour_.describe(before_, after_));
        setObsolete(behaviour_.same(before_, after_));  // dragged back: nothing to undo
        return true;
    }
    void undo() override { behaviour_.apply(before_); }
    void redo() override {
        if (done_) {
            behaviour_.apply(after_);
        }
        done_ = true;
    }

  private:
    Kind kind_;
    int target_;
    State before_;
    State after_;
    Gesture gesture_;
    Behaviour behaviour_;
    bool done_ = false;
};

}  // namespace

struct UndoController::Impl {
    QObject* owner = nullptr;
    MainWindow* window = nullptr;
    QUndoStack* stack = nullptr;
    QAction* undo = nullptr;
    QAction* redo = nullptr;
    // What the controller saw last, of `scene` (null: not watching).
    scene::Scene* scene = nullptr;
    std::map<scene::SliceId, SlicePose> poses;
    scene::TransferPreset preset;
    ClipState clip;
    // Gestures.
    int serial = 0;
    bool mouseGesture = false;
    Qt::MouseButtons held;
    ulong lastPress = 0;
    int cascade = 0;
    bool cascadeOpen = false;
    bool applying = false;  // an undo or redo is changing things: not a change to record

    bool watching() const { return scene != nullptr && window->scene() == scene && !applying; }

    void refresh() {
        poses.clear();
        if (scene == nullptr || window->scene() != scene) {
            return;
        }
        for (const scene::SliceId id : scene->slices()) {
            poses[id] = poseOf(*scene, id);
        }
        preset = window->transferEditor()->preset();
        clip = clipStateOf(*window);
    }

    void beginGesture(bool mouse) {
        ++serial;
        mouseGesture = mouse;
        // What the gesture changes is measured from here (the widget gets the event after this),
        // whatever changed unseen before.
        if (watching()) {
            refresh();
        }
    }

    // Compares what the window shows with what was seen and records each difference.
    void observe() {
        if (!watching()) {
            return;
        }
        if (!cascadeOpen) {
            ++cascade;
            cascadeOpen = true;
            QTimer::singleShot(0, owner, [this] { cascadeOpen = false; });
        }
        const Gesture gesture{serial, mouseGesture, cascade};
        std::map<scene::SliceId, SlicePose> now;
        for (const scene::SliceId id : scene->slices()) {
            now[id] = poseOf(*scene, id);
            const auto seen = poses.find(id);
            if (seen != poses.end() && !(seen->second == now[id])) {
                pushSliceMove(id, seen->second, now[id], gesture);
            }
        }
        poses = std::move(now);  // slices added or removed are no moves
        const scene::TransferPreset& edited = window->transferEditor()->preset();
        if (!samePreset(edited, preset)) {
            stack->push(new StateCommand<scene::TransferPreset>(
                kTransfer, 0, preset, edited, gesture,
                {[this](const scene::TransferPreset& p) { applyPreset(p); }, describeTransfer,
                 samePreset}));
            preset = edited;
        }
        ClipState clipNow = clipStateOf(*window);
        if (!sameClip(clipNow, clip)) {
            stack->push(new StateCommand<ClipState>(
                kClip, 0, clip, clipNow, gesture,
                {[this](const ClipState& c) { applyClip(c); }, describeClip, sameClip}));
        }
        clip = std::move(clipNow);
    }

    void pushSliceMove(scene::SliceId id, const SlicePose& before, const SlicePose& after,
                       Gesture gesture) {
        const scene::Scene* movedIn = scene;
        const auto describe = [movedIn, id](const SlicePose& from, const SlicePose& to) {
            switch (from.kind) {
                case scene::SliceKind::Axis: {
                    const scene::SurveyFrame& frame = movedIn->frame();
                    const scene::SliceAxis axis = movedIn->sliceAxis(id);
                    const std::string unit = frame.axisUnit(axis);
                    const auto at = [&](std::int64_t index) {
                        return QString::number(frame.surveyValueOf(axis, double(index)), 'g', 10) +
                               (unit.empty() ? QString() : " " + QString::fromStdString(unit));
                    };
                    const QString name = !frame.kriged && axis == scene::SliceAxis::TimeSlice
                                             ? QObject::tr("time slice")
                                             : QString(frame.axisName(axis));
                    return QObject::tr("Move %1 %2 to %3").arg(name, at(from.index), at(to.index));
                }
                case scene::SliceKind::Plane:
                    return QObject::tr("Move the oblique plane");
                case scene::SliceKind::RandomLine:
                    break;
            }
            return QObject::tr("Move the random line");
        };
        stack->push(new StateCommand<SlicePose>(
            kSliceMove, id, before, after, gesture,
            {[this, id](const SlicePose& pose) { applyPose(id, pose); }, describe,
             [](const SlicePose& a, const SlicePose& b) { return a == b; }}));
    }

    // --- Undo and redo: the scene and every panel that shows it ------------------------------

    struct Applying {
        explicit Applying(Impl& owner) : impl(owner) { impl.applying = true; }
        ~Applying() { impl.applying = false; }
        Impl& impl;
    };

    void applyPose(scene::SliceId id, const SlicePose& pose) {
        scene::Scene* s = window->scene();
        if (s == nullptr || s != scene || !s->hasSlice(id) || s->sliceKind(id) != pose.kind) {
            return;  // removed since
        }
        {
            const Applying guard(*this);
            switch (pose.kind) {
                case scene::SliceKind::Axis:
                    s->setSliceIndex(id, pose.index);
                    break;
                case scene::SliceKind::Plane:
                    s->setSlicePlane(id, pose.plane);
                    break;
                case scene::SliceKind::RandomLine:
                    s->setRandomLineNodes(id, pose.nodes);
                    break;
            }
            window->slicesPanel()->syncPositions();
            if (window->view3d()->editedPlane() == id) {
                window->view3d()->editPlane(id);  // the handle goes back with the plane
            }
            if (window->sliceIn2d() == id) {
                window->showSliceIn2d(id);
            }
            window->view3d()->renderNow();
        }
        refresh();
    }

    void applyPreset(const scene::TransferPreset& p) {
        if (window->scene() != scene) {
            return;
        }
        {
            const Applying guard(*this);
            window->transferEditor()->applyPreset(p);  // the window applies it to the scene
        }
        refresh();
    }

    void applyClip(const ClipState& c) {
        if (window->scene() == nullptr || window->scene() != scene) {
            return;
        }
        {
            const Applying guard(*this);
            applyClipState(*window, c);
            window->view3d()->renderNow();
        }
        refresh();
    }
};

UndoController::UndoController(MainWindow* window) : impl_(std::make_unique<Impl>()) {
    Impl& d = *impl_;
    d.owner = this;
    d.window = window;
    d.stack = new QUndoStack(this);
    d.stack->setUndoLimit(500);
    // The window's, so that they are found (and shortcut) as its other actions are.
    d.undo = d.stack->createUndoAction(window, tr("&Undo"));
    d.undo->setObjectName("actionUndo");
    d.undo->setShortcuts(QKeySequence::Undo);
    d.redo = d.stack->createRedoAction(window, tr("&Redo"));
    d.redo->setObjectName("actionRedo");
    d.redo->setShortcuts(
        {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)});

    const auto observe = [this] { impl_->observe(); };
    SlicesPanel* slices = window->slicesPanel();
    connect(slices, &SlicesPanel::sliceMoved, this, observe);
    connect(slices, &SlicesPanel::sceneChanged, this, observe);
    connect(window->view3d(), &SceneView3D::sliceDragged, this, observe);
    connect(window->view3d(), &SceneView3D::clipChanged, this, observe);
    connect(window->sectionTools(), &SectionTools::sceneChanged, this, observe);
    // The window keeps one box at a time: its handlers of these switch the other box off after
    // the panels said the scene changed; connected after them, these see the end of it.
    connect(slices->boxCheck(), &QCheckBox::toggled, this, observe);
    connect(window->sectionTools()->clipBoxAction(), &QAction::toggled, this, observe);
    connect(window->transferEditor(), &TransferFunctionEditor::presetChanged, this, observe);
    qApp->installEventFilter(this);
}

UndoController::~UndoController() {
    qApp->removeEventFilter(this);
    impl_->scene = nullptr;
    impl_->stack->clear();  // the commands call into impl_
}

QUndoStack* UndoController::stack() const {
    return impl_->stack;
}

QAction* UndoController::undoAction() const {
    return impl_->undo;
}

QAction* UndoController::redoAction() const {
    return impl_->redo;
}

void UndoController::clear() {
    impl_->scene = nullptr;
    impl_->poses.clear();
    impl_->stack->clear();
}

void UndoController::reset() {
    clear();
    impl_->scene = impl_->window->scene();
    impl_->refresh();
}

bool UndoController::eventFilter(QObject* watched, QEvent* event) {
    Impl& d = *impl_;
    switch (event->type()) {
        case QEvent::MouseButtonPress:
        case QEvent::MouseButtonDblClick: {
            const auto* mouse = static_cast<const QMouseEvent*>(event);
            d.held = mouse->buttons();
            // One press reaches the window, then each widget up the chain: one gesture.
            if (mouse->timestamp() == 0 || mouse->timestamp() != d.lastPress) {
                d.lastPress = mouse->timestamp();
                d.beginGesture(true);
            }
            break;
        }
        case QEvent::MouseButtonRelease:
            d.held = static_cast<const QMouseEvent*>(event)->buttons();
            if (d.held == Qt::NoButton) {
                // What the release itself does (a drag's last step) still belongs to the press.
                QTimer::singleShot(0, this, [this, serial = d.serial] {
                    if (impl_->serial == serial) {
                        impl_->mouseGesture = false;
                    }
                });
            }
            break;
        case QEvent::KeyPress:
        case QEvent::Wheel:
            if (d.held == Qt::NoButton) {  // a key during a drag is part of it
                d.beginGesture(false);
            }
            break;
        default:
            break;
    }
    return QObject::eventFilter(watched, event);
}

}  // namespace seisview::app
