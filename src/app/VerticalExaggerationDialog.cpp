#include "seisview/app/VerticalExaggerationDialog.h"

#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>

namespace seisview::app {

VerticalExaggerationDialog::VerticalExaggerationDialog(QWidget* parent, double chosen,
                                                       double inEffect, const QString& unit,
                                                       bool metres)
    : QDialog(parent) {
    setObjectName("verticalExaggerationDialog");
    setWindowTitle(tr("Vertical exaggeration"));
    auto* form = new QFormLayout(this);
    spin_ = new QDoubleSpinBox(this);
    spin_->setObjectName("verticalExaggerationSpin");
    spin_->setRange(0.0, 1.0e6);
    spin_->setDecimals(4);
    spin_->setSingleStep(0.1);
    spin_->setSpecialValueText(tr("automatic"));  // 0, the minimum
    spin_->setValue(chosen > 0.0 ? chosen : 0.0);
    const QString per = unit.isEmpty() ? tr("unit") : unit;
    spin_->setSuffix(tr(" per %1").arg(per));
    form->addRow(tr("Vertical exaggeration"), spin_);
    // What the number means depends on the world: metres of map, or line numbers.
    QString meaning;
    if (!metres) {
        meaning = tr("World units (one a line) per %1.").arg(per);
    } else if (unit == "ms") {
        meaning = tr("Metres per ms: 1 is true scale at 2000 m/s two-way.");
    } else {
        meaning = tr("World units per %1: 1 is true scale.").arg(per);
    }
    auto* note = new QLabel(
        meaning + "\n" +
            tr("Automatic makes the volume about 0.6 times as deep as it is wide. Now: %1.")
                .arg(inEffect, 0, 'g', 4),
        this);
    note->setWordWrap(true);
    form->addRow(note);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
}

double VerticalExaggerationDialog::value() const {
    return spin_->value();
}

std::optional<double> askVerticalExaggeration(QWidget* parent, double chosen, double inEffect,
                                              const QString& unit, bool metres) {
    VerticalExaggerationDialog dialog(parent, chosen, inEffect, unit, metres);
    if (dialog.exec() != QDialog::Accepted) {
        return std::nullopt;
    }
    return dialog.value();
}

}  // namespace seisview::app
