#pragma once
// The controls of the scene's slices: for each, its position in survey units (line number or ms;
// a kriged grid's x, y or z) by spin box or slider, shown or hidden, its opacity and colour map (a
// named one, or the volume's, which it then follows as the transfer function is edited), removal;
// slices added per axis; the volume on or off and limited to the box between the slices chosen to
// bound it (a check per slice); for a kriged work area, which of its arrays is shown.

#include <QWidget>
#include <map>
#include <optional>
#include <vector>

#include "seisview/scene/Scene.h"

class QCheckBox;
class QComboBox;
class QPushButton;
class QDoubleSpinBox;
class QGridLayout;
class QSlider;
class QVBoxLayout;

namespace seisview::app {

class SlicesPanel : public QWidget {
    Q_OBJECT
  public:
    explicit SlicesPanel(QWidget* parent = nullptr);

    /// The scene to control (not owned; null empties the panel).
    void setScene(scene::Scene* scene);
    /// Shows the slices' positions again after they moved elsewhere (dragged in the view).
    void syncPositions();

    QDoubleSpinBox* positionSpin(scene::SliceId id) const;
    QSlider* positionSlider(scene::SliceId id) const;
    QCheckBox* volumeCheck() const { return volumeCheck_; }
    /// The arrays of a kriged work area (estimate, variance, ...); hidden when there is one.
    QComboBox* arrayCombo() const { return arrayCombo_; }
    QCheckBox* boxCheck() const { return boxCheck_; }
    /// Whether the slice bounds the volume when boxCheck() is on (all do until unchecked).
    QCheckBox* boundsCheck(scene::SliceId id) const;
    std::vector<scene::SliceId> boundingSlices() const;
    /// A row for a slice added to the scene elsewhere (an oblique plane, a random line).
    void showAddedSlice(scene::SliceId id);
    /// Adds a slice through the middle of `axis` (what the Add buttons do).
    scene::SliceId addSlice(scene::SliceAxis axis);

    /// The volume's colour map (the transfer function's stops over its clip): the slices that
    /// use it (all, until another map is chosen for one) take it now and whenever it changes.
    void setVolumeColorMap(const scene::ColorMap& map);
    bool followsVolumeColorMap(scene::SliceId id) const;
    /// A named colour map for the slice, or (nullopt) the volume's, followed from now on: what
    /// its colour map list does (a restored session sets it so).
    void setSliceColorMap(scene::SliceId id, std::optional<scene::ColorMapName> map);
    QComboBox* colorMapCombo(scene::SliceId id) const;

  signals:
    /// Something in the scene changed: render it.
    void sceneChanged();
    /// The volume check was switched: the user wants the volume rendering on or off.
    void volumeSwitched(bool on);
    void sliceMoved(scene::SliceId id);
    void sliceChanged(scene::SliceId id);  // colour map or opacity
    void sliceRemoved(scene::SliceId id);
    void showIn2d(scene::SliceId id);
    /// The user chose another array to show (the window shows it: Scene::showArray and the rest).
    void arrayChosen(const QString& name);

  private:
    struct Row {
        QWidget* widget;
        QDoubleSpinBox* position;
        QSlider* slider;
        QComboBox* colorMap;
        QCheckBox* bounds;
        bool followsVolume = true;
    };
    void rebuild();
    void addRow(scene::SliceId id);
    /// What every slice's row has: opacity and colour map (at grid row `gridRow`), and what the
    /// shown, 2-D and remove buttons in its first row do.
    void addSectionControls(scene::SliceId id, QWidget* box, QGridLayout* grid, int gridRow = 1);
    void updateBox();

    scene::Scene* scene_ = nullptr;
    QVBoxLayout* rowsLayout_;
    QCheckBox* volumeCheck_;
    QWidget* arrayRow_;
    QComboBox* arrayCombo_;
    std::vector<QPushButton*> addButtons_;
    QCheckBox* boxCheck_;
    std::map<scene::SliceId, Row> rows_;
    std::optional<scene::ColorMap> volumeColorMap_;
};

}  // namespace seisview::app
