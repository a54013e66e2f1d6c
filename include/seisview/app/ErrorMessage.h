#pragma once
// Errors and questions for the user, in boxes that do not block: the event loop runs on, so the
// window stays usable behind them and the tests can read and answer them.

#include <QMessageBox>
#include <QString>
#include <exception>
#include <functional>

namespace seisview::app {

/// The object name of every box showError opens, so that tests (and users of findChild) find it.
constexpr const char* kErrorBoxName = "seisviewError";
constexpr const char* kQuestionBoxName = "seisviewQuestion";

/// Shows `text` (an exception's message: the same text `seis` prints after "seis COMMAND: ")
/// in a window-modal box over `parent`; the box deletes itself when closed.
QMessageBox* showError(QWidget* parent, const QString& title, const QString& text);

/// Asks a yes/no question in a window-modal box; `onYes` runs when the user answers yes.
QMessageBox* askYesNo(QWidget* parent, const QString& title, const QString& text,
                      std::function<void()> onYes);

/// An exception's message as a QString (the layers' messages are UTF-8).
QString messageOf(const std::exception& error);

}  // namespace seisview::app
