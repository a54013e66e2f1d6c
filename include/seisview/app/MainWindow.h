#pragma once
// The workstation's main window: the views in the middle, the work area manager, headers,
// transfer function and slice controls in docks. A kriged work area is shown as a survey is, in
// its grid's coordinates, with the array shown chosen in the slices panel; it has no SEG-Y
// headers, so their dock is hidden while it is open. Window state, the last work area, the work
// area folder, the recent work areas and the transfer function persist in QSettings.

#include <QMainWindow>
#include <cstdint>
#include <memory>

#include "seisview/scene/Scene.h"
#include "seisview/volume/WorkAreaVolume.h"

namespace seisview::app {

class CreateWorkAreaDialog;
class HeadersPanel;
class SceneView3D;
class SliceView2D;
class SlicesPanel;
class TransferFunctionEditor;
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

    /// The 3-D view or the 2-D slice as PNG at `size`; throws std::runtime_error naming the file.
    void export3d(const QString& path, const QSize& size);
    void export2d(const QString& path, const QSize& size);

    WorkAreaPanel* workAreaPanel() const;
    HeadersPanel* headersPanel() const;
    SceneView3D* view3d() const;
    SliceView2D* view2d() const;
    SlicesPanel* slicesPanel() const;
    TransferFunctionEditor* transferEditor() const;

  signals:
    void workAreaOpened(const QString& folder);
    void openFailed(const QString& message);
    /// The volume rendering is on and drawn (after its preparation, where it had one).
    void volumeShown();
    /// Its preparation was cancelled (or failed): the volume is off.
    void volumePreparationCancelled();

  protected:
    void closeEvent(QCloseEvent* event) override;

  private:
    void showWorkArea(std::shared_ptr<const volume::OpenWorkArea> area);
    void restoreSettings();
    void saveSettings() const;
    void updateRecentMenu();
    void setupViews();
    void askExport(bool threeD);
    void abandonVolumePreparation();
    void onVolumePrepared();

    struct Private;
    std::unique_ptr<Private> d_;
};

}  // namespace seisview::app
