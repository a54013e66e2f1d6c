#pragma once
// View > Vertical exaggeration…: how many world units one unit of the vertical axis takes in the
// 3-D view (Scene::Options::verticalScale), or automatic.

#include <QDialog>
#include <optional>

class QDoubleSpinBox;

namespace seisview::app {

class VerticalExaggerationDialog : public QDialog {
    Q_OBJECT
  public:
    /// `chosen`: the user's value (0: automatic); `inEffect`: the scale the scene has now;
    /// `unit`: the vertical axis's ("ms", "m", or a kriged grid's z unit); `metres`: whether the
    /// world is the map in metres (a georeferenced survey), where 1 per metre is true scale.
    VerticalExaggerationDialog(QWidget* parent, double chosen, double inEffect, const QString& unit,
                               bool metres);
    /// 0 for automatic.
    double value() const;
    QDoubleSpinBox* spin() const { return spin_; }

  private:
    QDoubleSpinBox* spin_;
};

/// Asks in a modal dialog; nullopt when cancelled.
std::optional<double> askVerticalExaggeration(QWidget* parent, double chosen, double inEffect,
                                              const QString& unit, bool metres);

}  // namespace seisview::app
