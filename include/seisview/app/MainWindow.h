#pragma once
// The workstation's main window: the views in the middle, the work area manager, headers,
// transfer function and slice controls in docks. A kriged work area is shown as a survey is, in
// its grid's coordinates, with the array shown chosen in the slices panel; it has no SEG-Y
// headers, so their dock is hidden while it is open. A well store opens in the wells dock: its
// wells checked Show are drawn in a kriged work area's 3-D view, the selected one's formation
// column stands beside the 2-D view with the section moved through it, and the wells checked
// Krige can be kriged into a new work area (KrigeDialog), which then opens. Window state, the last
// work area, the work area folder, the recent work areas, the transfer function and the last well
// store persist in QSettings; each work area's session (Session.h) is saved when it is left or the
// window closes, and restored when it opens again. Slice moves, transfer-function edits and clip
// changes can be undone (Edit menu, UndoCommands.h).

#include <QColor>
#include <QMainWindow>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "seisview/scene/Scene.h"
#include "seisview/volume/WorkAreaVolume.h"

class QUndoStack;

namespace seisview::app {

class CreateWorkAreaDialog;
class HeadersPanel;
class KrigeDialog;
class SceneView3D;
class SectionTools;
class SliceView2D;
class SlicesPanel;
class TransferFunctionEditor;
class WellColumnWidget;
class WellsPanel;
class WorkAreaPanel;

class MainWindow : public QMainWindow {
    Q_OBJECT
  public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    /// Opens a work area folder, or offers to make one from a SEG-Y file (the command line's
    /// argument). Errors are shown in a message box; the window stays as it was.
    void openPath(const QString& path);
    /// Opens a work area on a worker thread; workAreaOpened or openFailed follows.
    void openWorkArea(const QString& folder);
    /// The dialog that makes a work area from `segyPath` (empty: the user chooses).
    CreateWorkAreaDialog* createWorkArea(const QString& segyPath = {});

    /// The open work area, or null.
    std::shared_ptr<const volume::OpenWorkArea> workArea() const;
    bool opening() const;

    /// The scene of the open work area, or null.
    scene::Scene* scene() const;
    /// Shows slice `id` in the 2-D view.
    void showSliceIn2d(scene::SliceId id);
    std::optional<scene::SliceId> sliceIn2d() const;
    void setRenderer(scene::RendererKind kind);
    /// MiB the improved renderer's copies of the volume may take (Renderer > Memory for the
    /// volume rendering; kept in the settings); 0, the default: a quarter of the machine's
    /// memory. A survey whose copy does not fit is drawn from its levels of detail.
    void setRendererMemory(int mebibytes);
    int rendererMemory() const;
    /// Shows another array of a kriged work area (Scene::arrayNames): volume, slices, 2-D view,
    /// the transfer function editor's range and histogram follow. Errors go to a message box.
    void showArray(const QString& name);

    /// Volumes of at least this many samples have the improved renderer's first-frame work (the
    /// quantised copy and min-max grid) done on a worker thread, with progress and Cancel in the
    /// status bar, the volume shown when it is ready; smaller ones have it in their first frame.
    static constexpr std::uint64_t kPrepareInBackgroundSamples = 4'000'000;
    /// Switches the volume rendering on (preparing it first where it is big) or off.
    void showVolume(bool on);
    bool preparingVolume() const;
    /// What the status bar's Cancel does: the preparation stops, the volume stays off.
    void cancelVolumePreparation();

    /// A seismic work area shown without a current slice copy (volume/SliceCopy.h) has one
    /// built on a worker thread, with progress and Cancel in the status bar; its time slices and
    /// crosslines read it once it is there. Until then, and where the cache cannot take it (said
    /// in the status bar), they are read from the volume. Leaving the work area cancels it.
    bool buildingSliceCopy() const;
    /// What its Cancel does: nothing is left on disk, the slices stay read from the volume.
    void cancelSliceCopy();
    /// Tests only: while held, a slice copy waits at its next step (until released or
    /// cancelled), so a test can act on one that is surely still building.
    void holdSliceCopyForTesting(bool held);

    /// The 3-D view or the 2-D slice as PNG at `size`; throws std::runtime_error naming the file.
    void export3d(const QString& path, const QSize& size);
    void export2d(const QString& path, const QSize& size);

    /// Opens a well store (an SQLite file or a `postgresql://` connection string) in the wells
    /// panel; errors go to a message box, the store open before stays.
    bool openWellStore(const QString& location);
    /// The kriging dialog for the wells checked Krige (what Wells > Krige… opens), or null with
    /// a message when there is no store or no well checked.
    KrigeDialog* krige();
    /// Shows a well's column beside the 2-D view and, with a kriged work area open, moves the
    /// 2-D view's section (an x or y section: the one shown, else x) through it.
    void showWellInSection(const QString& name);
    /// The colours wells are drawn in (tubes, the column): where a kriged work area is open, the
    /// scene's colours of its formations (scene::formationColors: the store's, when it was kriged
    /// from a store), so that a tube and the model around it agree; the store's for the others.
    std::map<std::string, QColor> wellColours() const;
    std::map<std::string, scene::Rgb8> sceneWellColours() const;

    WorkAreaPanel* workAreaPanel() const;
    HeadersPanel* headersPanel() const;
    WellsPanel* wellsPanel() const;
    WellColumnWidget* wellColumn() const;
    SceneView3D* view3d() const;
    SliceView2D* view2d() const;
    SlicesPanel* slicesPanel() const;
    SectionTools* sectionTools() const;
    TransferFunctionEditor* transferEditor() const;

    /// The vertical exaggeration the user set (Scene::Options::verticalScale: world units per ms,
    /// or per depth or z unit; 1 is true scale in metres), 0 for automatic (the volume about 0.6
    /// times as deep as it is wide). Setting it rebuilds the scene at the new scale with the rest
    /// of the session as it was (the camera looking the same way, fitted again); it is part of
    /// the work area's session.
    void setVerticalExaggeration(double scale);
    double verticalExaggeration() const;
    /// Edit > Undo and Redo: slice moves, transfer-function edits, clip changes.
    QUndoStack* undoStack() const;
    /// Whether work areas' sessions are saved and restored (on by default; `--screenshot` turns
    /// them off so that it shows the defaults).
    void setSessionsEnabled(bool enabled);

  signals:
    void workAreaOpened(const QString& folder);
    void openFailed(const QString& message);
    /// The volume rendering is on and drawn (after its preparation, where it had one).
    void volumeShown();
    /// Its preparation was cancelled (or failed): the volume is off.
    void volumePreparationCancelled();

  protected:
    void closeEvent(QCloseEvent* event) override;
    /// Follows the 2-D view's zoom and size, so that the well column's z axis stays aligned.
    bool eventFilter(QObject* watched, QEvent* event) override;

  private:
    void showWorkArea(std::shared_ptr<const volume::OpenWorkArea> area);
    /// After a frame: closes the work area, saying why, when a file of it was cut short.
    void closeIfCutShort();
    void restoreSettings();
    void saveSettings() const;
    void updateRecentMenu();
    void setupViews();
    void setupWells();
    /// Draws the wells checked Show in a kriged work area's scene.
    void updateWells();
    void alignWellColumn();
    void askExport(bool threeD);
    void abandonVolumePreparation();
    void onVolumePrepared();
    void startSliceCopy();
    void abandonSliceCopy();
    void onSliceCopyBuilt();
    /// The Edit menu, the View menu's vertical exaggeration, undo.
    void setupSession();
    /// Saves the open work area's session; a failure is said in the status bar.
    void saveSession();

    struct Private;
    std::unique_ptr<Private> d_;
};

}  // namespace seisview::app
