#pragma once
// The headers of a SEG-Y file: the textual header as 40 fixed-width lines of 80 characters, the
// binary header as a table of fields, and any trace's header, stepping through the traces.

#include <QWidget>
#include <memory>

#include "seisview/segy/SegyFile.h"

class QPlainTextEdit;
class QSpinBox;
class QTableWidget;
class QLabel;

namespace seisview::app {

class HeadersPanel : public QWidget {
    Q_OBJECT
  public:
    explicit HeadersPanel(QWidget* parent = nullptr);

    /// Shows the headers of `file` (null clears the panel).
    void setFile(std::shared_ptr<const segy::SegyFile> file);
    const segy::SegyFile* file() const { return file_.get(); }
    /// Shows trace `trace` (0-based) in the trace header table.
    void showTrace(std::int64_t trace);

    QPlainTextEdit* textView() const { return text_; }
    QTableWidget* binaryTable() const { return binary_; }
    QTableWidget* traceTable() const { return trace_; }
    QSpinBox* traceSpin() const { return traceSpin_; }

  private:
    std::shared_ptr<const segy::SegyFile> file_;
    QLabel* title_;
    QPlainTextEdit* text_;
    QTableWidget* binary_;
    QTableWidget* trace_;
    QSpinBox* traceSpin_;
};

}  // namespace seisview::app
