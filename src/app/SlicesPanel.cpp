#include "seisview/app/SlicesPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QToolButton>
#include <QVBoxLayout>

namespace seisview::app {
namespace {

const scene::SliceAxis kAxes[] = {scene::SliceAxis::InLine, scene::SliceAxis::CrossLine,
                                  scene::SliceAxis::TimeSlice};
constexpr int kVolumeColorMap = -1;  // the colour combo's entry for the volume's map

}  // namespace

SlicesPanel::SlicesPanel(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    auto* addRowLayout = new QHBoxLayout;
    addRowLayout->addWidget(new QLabel(tr("Add"), this));
    for (const scene::SliceAxis axis : kAxes) {
        auto* button = new QPushButton(scene::sliceAxisName(axis), this);
        button->setObjectName(QString("add%1").arg(scene::sliceAxisName(axis)));
        connect(button, &QPushButton::clicked, this, [this, axis] { addSlice(axis); });
        addRowLayout->addWidget(button);
        addButtons_.push_back(button);
    }
    layout->addLayout(addRowLayout);
    arrayRow_ = new QWidget(this);
    auto* arrayLayout = new QHBoxLayout(arrayRow_);
    arrayLayout->setContentsMargins(0, 0, 0, 0);
    arrayLayout->addWidget(new QLabel(tr("Array"), arrayRow_));
    arrayCombo_ = new QComboBox(arrayRow_);
    arrayCombo_->setObjectName("arrayCombo");
    arrayCombo_->setToolTip(tr("What the volume and the slices show"));
    arrayLayout->addWidget(arrayCombo_, 1);
    layout->addWidget(arrayRow_);
    arrayRow_->hide();
    connect(arrayCombo_, qOverload<int>(&QComboBox::activated), this,
            [this](int) { emit arrayChosen(arrayCombo_->currentText()); });
    volumeCheck_ = new QCheckBox(tr("Volume rendering"), this);
    volumeCheck_->setChecked(true);
    boxCheck_ = new QCheckBox(tr("Only between the bounding slices"), this);
    boxCheck_->setToolTip(
        tr("Render the volume only in the box between the slices checked \"bounds volume\", "
           "on each axis that has two of them"));
    layout->addWidget(volumeCheck_);
    layout->addWidget(boxCheck_);
    auto* scroll = new QScrollArea(this);
    scroll->setWidgetResizable(true);
    auto* rows = new QWidget(scroll);
    rowsLayout_ = new QVBoxLayout(rows);
    rowsLayout_->addStretch(1);
    scroll->setWidget(rows);
    layout->addWidget(scroll, 1);

    // The window decides how the volume comes on (its first frame may be prepared elsewhere).
    connect(volumeCheck_, &QCheckBox::toggled, this, &SlicesPanel::volumeSwitched);
    connect(boxCheck_, &QCheckBox::toggled, this, [this](bool on) {
        if (on) {
            updateBox();
        } else if (scene_ != nullptr) {
            scene_->setVolumeBox(std::nullopt);
        }
        emit sceneChanged();
    });
    setEnabled(false);
}

void SlicesPanel::setScene(scene::Scene* scene) {
    scene_ = scene;
    setEnabled(scene_ != nullptr);
    if (scene_ == nullptr) {
        volumeColorMap_.reset();  // it was the last work area's clip
    }
    if (scene_ != nullptr) {
        boxCheck_->setChecked(false);
    }
    {
        const QSignalBlocker block(arrayCombo_);
        arrayCombo_->clear();
        if (scene_ != nullptr) {
            for (const std::string& name : scene_->arrayNames()) {
                arrayCombo_->addItem(QString::fromStdString(name));
            }
            arrayCombo_->setCurrentText(QString::fromStdString(scene_->shownArray()));
        }
        arrayRow_->setVisible(arrayCombo_->count() > 1);
    }
    for (std::size_t a = 0; a < addButtons_.size(); ++a) {
        // A kriged grid's axes are X, Y and Z; a survey keeps its line and time names.
        addButtons_[a]->setText(scene_ != nullptr && scene_->frame().kriged
                                    ? scene_->frame().axisTitle(kAxes[a])
                                    : scene::sliceAxisName(kAxes[a]));
    }
    rebuild();
}

void SlicesPanel::rebuild() {
    for (auto& [id, row] : rows_) {
        delete row.widget;
    }
    rows_.clear();
    if (scene_ == nullptr) {
        return;
    }
    for (const scene::SliceId id : scene_->slices()) {
        addRow(id);
    }
}

void SlicesPanel::addRow(scene::SliceId id) {
    const scene::SurveyFrame& frame = scene_->frame();
    auto* box = new QWidget(this);
    auto* grid = new QGridLayout(box);
    grid->setContentsMargins(2, 4, 2, 4);
    const scene::SliceKind kind = scene_->sliceKind(id);
    QString name;
    if (kind == scene::SliceKind::Axis) {
        const scene::SliceAxis axis = scene_->sliceAxis(id);
        name = frame.kriged ? frame.axisTitle(axis) : scene::sliceAxisName(axis);
    } else if (kind == scene::SliceKind::Plane) {
        name = tr("oblique plane");
    } else {
        name = tr("random line, %n node(s)", nullptr,
                  static_cast<int>(scene_->randomLineNodes(id).size()));
    }
    auto* title = new QLabel(QString("<b>%1</b>").arg(name), box);
    auto* visible = new QCheckBox(tr("shown"), box);
    visible->setChecked(scene_->sliceVisible(id));
    auto* toView2d = new QToolButton(box);
    toView2d->setText(tr("2-D"));
    toView2d->setToolTip(tr("Show this slice in the 2-D view"));
    auto* remove = new QToolButton(box);
    remove->setText(tr("Remove"));
    grid->addWidget(title, 0, 0);
    grid->addWidget(visible, 0, 1);
    grid->addWidget(toView2d, 0, 2);
    grid->addWidget(remove, 0, 3);

    if (kind != scene::SliceKind::Axis) {
        addSectionControls(id, box, grid);
        return;
    }
    const scene::SliceAxis axis = scene_->sliceAxis(id);
    // Positions in survey units; the spin box steps by the line step or the sample interval.
    const std::int64_t count = frame.count(axis);
    const double first = frame.surveyValueOf(axis, 0.0);
    const double last = frame.surveyValueOf(axis, static_cast<double>(count - 1));
    auto* position = new QDoubleSpinBox(box);
    position->setObjectName(QString("slicePosition%1").arg(id));
    position->setDecimals(axis == scene::SliceAxis::TimeSlice || frame.kriged ? 1 : 0);
    position->setRange(std::min(first, last), std::max(first, last));
    position->setSingleStep(count > 1 ? std::abs(last - first) / (count - 1) : 1.0);
    if (frame.kriged) {
        const std::string unit = frame.axisUnit(axis);
        position->setSuffix(unit.empty() ? QString() : " " + QString::fromStdString(unit));
    } else {
        position->setSuffix(axis == scene::SliceAxis::TimeSlice ? tr(" ms") : QString());
    }
    position->setKeyboardTracking(false);
    position->setValue(scene_->slicePosition(id));
    auto* slider = new QSlider(Qt::Horizontal, box);
    slider->setObjectName(QString("sliceSlider%1").arg(id));
    slider->setRange(0, static_cast<int>(count - 1));
    slider->setValue(static_cast<int>(scene_->sliceIndex(id)));
    grid->addWidget(position, 1, 0, 1, 2);
    grid->addWidget(slider, 1, 2, 1, 2);

    addSectionControls(id, box, grid, 2);
    auto* bounds = new QCheckBox(tr("bounds volume"), box);
    bounds->setObjectName(QString("sliceBounds%1").arg(id));
    bounds->setToolTip(
        tr("With \"Only between the bounding slices\" on, the volume is rendered "
           "between this slice and the other bounding ones of its axis"));
    bounds->setChecked(true);
    grid->addWidget(bounds, 3, 0, 1, 4);
    rows_.at(id).position = position;
    rows_.at(id).slider = slider;
    rows_.at(id).bounds = bounds;

    connect(position, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this, id](double value) {
                scene_->setSlicePosition(id, value);
                syncPositions();  // snapped to the nearest line or sample
                emit sliceMoved(id);
                emit sceneChanged();
            });
    connect(slider, &QSlider::valueChanged, this, [this, id](int index) {
        scene_->setSliceIndex(id, index);
        syncPositions();
        emit sliceMoved(id);
        emit sceneChanged();
    });
    connect(bounds, &QCheckBox::toggled, this, [this] {
        if (boxCheck_->isChecked()) {
            updateBox();
            emit sceneChanged();
        }
    });
}

void SlicesPanel::addSectionControls(scene::SliceId id, QWidget* box, QGridLayout* grid,
                                     int gridRow) {
    auto* visible = qobject_cast<QCheckBox*>(grid->itemAtPosition(0, 1)->widget());
    auto* toView2d = qobject_cast<QToolButton*>(grid->itemAtPosition(0, 2)->widget());
    auto* remove = qobject_cast<QToolButton*>(grid->itemAtPosition(0, 3)->widget());
    auto* opacity = new QDoubleSpinBox(box);
    opacity->setRange(0.0, 1.0);
    opacity->setSingleStep(0.1);
    opacity->setPrefix(tr("opacity "));
    opacity->setValue(scene_->sliceOpacity(id));
    auto* colorMap = new QComboBox(box);
    colorMap->setObjectName(QString("sliceColorMap%1").arg(id));
    colorMap->addItem(tr("volume's"), kVolumeColorMap);
    colorMap->setItemData(0, tr("The transfer function's colour map, as it is edited"),
                          Qt::ToolTipRole);
    for (const scene::ColorMapName map : scene::allColorMaps()) {
        colorMap->addItem(scene::colorMapName(map), static_cast<int>(map));
    }
    colorMap->setCurrentIndex(0);
    if (volumeColorMap_) {
        scene_->setSliceColorMap(id, *volumeColorMap_);
    }
    grid->addWidget(opacity, gridRow, 0, 1, 2);
    grid->addWidget(colorMap, gridRow, 2, 1, 2);
    rowsLayout_->insertWidget(rowsLayout_->count() - 1, box);
    rows_[id] = Row{box, nullptr, nullptr, colorMap, nullptr};
    connect(visible, &QCheckBox::toggled, this, [this, id](bool on) {
        scene_->setSliceVisible(id, on);
        emit sceneChanged();
    });
    connect(opacity, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this, id](double value) {
                scene_->setSliceOpacity(id, value);
                emit sliceChanged(id);
                emit sceneChanged();
            });
    connect(colorMap, qOverload<int>(&QComboBox::activated), this, [this, id, colorMap](int) {
        const int choice = colorMap->currentData().toInt();
        setSliceColorMap(id, choice == kVolumeColorMap
                                 ? std::nullopt
                                 : std::optional(static_cast<scene::ColorMapName>(choice)));
    });
    connect(toView2d, &QToolButton::clicked, this, [this, id] { emit showIn2d(id); });
    connect(remove, &QToolButton::clicked, this, [this, id] {
        scene_->removeSlice(id);
        delete rows_.at(id).widget;
        rows_.erase(id);
        updateBox();
        emit sliceRemoved(id);
        emit sceneChanged();
    });
}

void SlicesPanel::syncPositions() {
    if (scene_ == nullptr) {
        return;
    }
    for (auto& [id, row] : rows_) {
        if (row.position == nullptr) {
            continue;  // an oblique plane or a random line has no position along an axis
        }
        const QSignalBlocker blockSpin(row.position);
        const QSignalBlocker blockSlider(row.slider);
        row.position->setValue(scene_->slicePosition(id));
        row.slider->setValue(static_cast<int>(scene_->sliceIndex(id)));
    }
}

void SlicesPanel::showAddedSlice(scene::SliceId id) {
    if (scene_ == nullptr || !scene_->hasSlice(id) || rows_.count(id) != 0) {
        return;
    }
    addRow(id);
    emit sceneChanged();
}

scene::SliceId SlicesPanel::addSlice(scene::SliceAxis axis) {
    const scene::SliceId id = scene_->addSlice(axis, scene_->frame().count(axis) / 2);
    addRow(id);
    updateBox();
    emit sceneChanged();
    return id;
}

void SlicesPanel::updateBox() {
    if (scene_ == nullptr) {
        return;
    }
    // Off, the box is someone else's (the window's clip box) or none: left as it is.
    if (boxCheck_->isChecked()) {
        const std::vector<scene::SliceId> chosen = boundingSlices();
        if (chosen.empty()) {
            scene_->setVolumeBox(std::nullopt);  // nothing bounds it: the whole volume
        } else {
            scene_->setVolumeBoxBetweenSlices(chosen);
        }
    }
}

void SlicesPanel::setVolumeColorMap(const scene::ColorMap& map) {
    volumeColorMap_ = map;
    if (scene_ == nullptr) {
        return;
    }
    for (const auto& [id, row] : rows_) {
        if (row.followsVolume) {
            scene_->setSliceColorMap(id, map);
            emit sliceChanged(id);
        }
    }
}

QCheckBox* SlicesPanel::boundsCheck(scene::SliceId id) const {
    const auto it = rows_.find(id);
    return it == rows_.end() ? nullptr : it->second.bounds;
}

std::vector<scene::SliceId> SlicesPanel::boundingSlices() const {
    std::vector<scene::SliceId> chosen;
    for (const auto& [id, row] : rows_) {
        if (row.bounds != nullptr && row.bounds->isChecked()) {
            chosen.push_back(id);
        }
    }
    return chosen;
}

void SlicesPanel::setSliceColorMap(scene::SliceId id, std::optional<scene::ColorMapName> map) {
    const auto it = rows_.find(id);
    if (scene_ == nullptr || it == rows_.end()) {
        return;
    }
    Row& row = it->second;
    row.followsVolume = !map;
    row.colorMap->setCurrentIndex(
        row.colorMap->findData(map ? static_cast<int>(*map) : kVolumeColorMap));
    if (map) {
        scene_->setSliceColorMap(id, {*map, scene_->sliceColorMap(id).range});
    } else if (volumeColorMap_) {
        scene_->setSliceColorMap(id, *volumeColorMap_);
    }
    emit sliceChanged(id);
    emit sceneChanged();
}

bool SlicesPanel::followsVolumeColorMap(scene::SliceId id) const {
    const auto it = rows_.find(id);
    return it != rows_.end() && it->second.followsVolume;
}

QComboBox* SlicesPanel::colorMapCombo(scene::SliceId id) const {
    const auto it = rows_.find(id);
    return it == rows_.end() ? nullptr : it->second.colorMap;
}

QDoubleSpinBox* SlicesPanel::positionSpin(scene::SliceId id) const {
    const auto it = rows_.find(id);
    return it == rows_.end() ? nullptr : it->second.position;
}

QSlider* SlicesPanel::positionSlider(scene::SliceId id) const {
    const auto it = rows_.find(id);
    return it == rows_.end() ? nullptr : it->second.slider;
}

}  // namespace seisview::app
