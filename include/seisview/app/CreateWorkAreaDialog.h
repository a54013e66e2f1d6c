#pragma once
// Making a work area from a SEG-Y file: the file is scanned in the background (with progress, and
// a button that cancels it) and what was found is shown (line ranges, samples, format, byte order,
// sorting, missing traces); the byte locations, byte order and format can be changed and the scan
// run again; then the conversion runs on a worker thread behind a progress dialog that can cancel
// it.

#include <QDialog>
#include <memory>

#include "seisview/app/ConvertJob.h"

class QProgressDialog;
class QPushButton;

namespace seisview::app {

class CreateWorkAreaDialog : public QDialog {
    Q_OBJECT
  public:
    explicit CreateWorkAreaDialog(QWidget* parent = nullptr);
    ~CreateWorkAreaDialog() override;

    /// Where new work areas go: the proposed work area is FOLDER/<source name>.
    void setWorkAreaFolder(const QString& folder);
    /// Chooses the SEG-Y file and scans it.
    void setSource(const QString& segyPath);
    QString source() const;
    QString target() const;
    void setTarget(const QString& folder);

    /// Scans the source again with the options shown.
    void rescan();
    /// Stops the scan (what Cancel scan does); scanFinished(false) follows, lastScan() cancelled.
    void cancelScan();
    /// Starts the conversion with the options shown (what the Convert button does).
    void convert();

    bool scanning() const;
    bool converting() const;
    /// The last scan's outcome (its file is null before the first scan and after a failure).
    const ScanOutcome& lastScan() const;
    QPushButton* convertButton() const;
    QPushButton* cancelScanButton() const;
    QString statusText() const;
    /// The progress dialog of the conversion in progress, or null.
    QProgressDialog* progressDialog() const;

  signals:
    void scanFinished(bool ok);
    void workAreaCreated(const QString& path);
    /// Every conversion ends with this, whatever the outcome.
    void conversionEnded(bool succeeded, bool cancelled);

  private:
    void showScan(const ScanOutcome& outcome);
    void onConverted(const ConvertOutcome& outcome);
    segy::OpenOptions openOptions() const;
    segy::KeyBytes keyBytes() const;

    struct Private;
    std::unique_ptr<Private> d_;
};

}  // namespace seisview::app
