#pragma once
// The long work of making a work area, on worker threads: scanning a SEG-Y file and converting
// it. The segy and workarea layers do the work; these classes only run it off the GUI thread and
// report back through queued signals.

#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <atomic>
#include <memory>
#include <optional>

#include "seisview/segy/Geometry.h"
#include "seisview/segy/SegyFile.h"
#include "seisview/workarea/Converter.h"

namespace seisview::app {

/// What a scan of a SEG-Y file found, or why it failed.
struct ScanOutcome {
    std::shared_ptr<const segy::SegyFile> file;  // null when the scan failed
    /// When the file does not open as a whole: its textual and binary headers alone, if those
    /// can be read (they often tell why: a wrong format code, a wrong sample count).
    std::shared_ptr<const segy::SegyFile> headersOnly;
    segy::Geometry geometry;
    QString error;           // the segy layer's message
    bool cancelled = false;  // then headersOnly is the file, opened but not scanned
};

/// Opens `path` and infers its geometry (the same calls `seis scan` makes), telling `progress`
/// the fraction of trace headers read (false cancels). Never throws.
ScanOutcome scanSegy(const QString& path, const segy::OpenOptions& open, const segy::KeyBytes& keys,
                     const segy::Progress& progress = {});

/// One scan on a worker thread, with progress and cancel; finished() carries the outcome.
class ScanJob : public QObject {
    Q_OBJECT
  public:
    explicit ScanJob(QObject* parent = nullptr);
    ~ScanJob() override;
    /// Starts a scan; one still running is cancelled first (its outcome is dropped).
    void start(const QString& path, const segy::OpenOptions& open, const segy::KeyBytes& keys);
    /// Stops the scan within a few thousand trace headers; finished() reports it cancelled.
    void cancel() { cancelRequested_ = true; }
    bool running() const { return watcher_.isRunning(); }
  signals:
    void progress(double fraction);
    void finished(const seisview::app::ScanOutcome& outcome);

  private:
    QFutureWatcher<ScanOutcome> watcher_;
    std::atomic<bool> cancelRequested_{false};
};

struct ConvertOutcome {
    std::optional<workarea::ConvertResult> result;  // set on success
    bool cancelled = false;
    QString error;  // the message `seis convert` prints after its prefix
};

/// One conversion on a worker thread, with progress and cancel.
class ConvertJob : public QObject {
    Q_OBJECT
  public:
    explicit ConvertJob(QObject* parent = nullptr);
    ~ConvertJob() override;
    void start(const QString& source, const QString& target,
               const workarea::ConvertOptions& options);
    /// Asks the converter to stop; it removes what it wrote and finished() reports cancelled.
    void cancel() { cancelRequested_ = true; }
    bool running() const { return watcher_.isRunning(); }
  signals:
    /// fraction of the traces done, seconds since the start
    void progress(double fraction, double seconds);
    void finished(const seisview::app::ConvertOutcome& outcome);

  private:
    QFutureWatcher<ConvertOutcome> watcher_;
    std::atomic<bool> cancelRequested_{false};
};

}  // namespace seisview::app
