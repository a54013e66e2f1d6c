#include "seisview/app/ErrorMessage.h"

#include <QPushButton>

namespace seisview::app {

QMessageBox* showError(QWidget* parent, const QString& title, const QString& text) {
    auto* box = new QMessageBox(QMessageBox::Critical, title, text, QMessageBox::Ok, parent);
    box->setObjectName(kErrorBoxName);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->setTextInteractionFlags(Qt::TextSelectableByMouse);  // paths can be copied
    box->open();
    return box;
}

QMessageBox* askYesNo(QWidget* parent, const QString& title, const QString& text,
                      std::function<void()> onYes) {
    auto* box = new QMessageBox(QMessageBox::Question, title, text,
                                QMessageBox::Yes | QMessageBox::No, parent);
    box->setObjectName(kQuestionBoxName);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->setDefaultButton(QMessageBox::No);
    QObject::connect(box, &QMessageBox::finished, box, [box, onYes = std::move(onYes)](int) {
        if (box->clickedButton() == box->button(QMessageBox::Yes)) {
            onYes();
        }
    });
    box->open();
    return box;
}

QString messageOf(const std::exception& error) {
    return QString::fromUtf8(error.what());
}

}  // namespace seisview::app
