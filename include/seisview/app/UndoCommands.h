#pragma once
// Undo and redo (a QUndoStack, Edit menu) of what the user does to the scene: slice moves (the
// slices panel's spin box and slider, dragging in 3-D, an oblique plane's handle),
// transfer-function edits and clip changes (the Clip menu, the box between the slices, the clip
// handles). The controller watches the panels' signals and compares what they show with the
// state it saw last, so that the panels need not know about undo. One command per gesture: what
// changes while one mouse press lasts (a drag, a held spin box arrow) merges into one command.

#include <QObject>
#include <memory>

class QAction;
class QUndoStack;

namespace seisview::app {

class MainWindow;

class UndoController : public QObject {
    Q_OBJECT
  public:
    /// Watches `window`'s panels (made before this) and every mouse press and key press of the
    /// application (where gestures begin).
    explicit UndoController(MainWindow* window);
    ~UndoController() override;

    QUndoStack* stack() const;
    /// Edit > Undo (Ctrl+Z) and Redo (Ctrl+Shift+Z), their texts naming the command.
    QAction* undoAction() const;
    QAction* redoAction() const;

    /// Forgets the commands and stops watching: the scene is going.
    void clear();
    /// Watches the window's scene as it is now (opened, its session restored), with no commands.
    void reset();

  protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace seisview::app
