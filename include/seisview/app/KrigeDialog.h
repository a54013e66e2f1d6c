#pragma once
// Kriging from the window: the wells checked in the wells panel, their formation tops sampled at a
// spacing or one property of their values, a method (indicator kriging for formations; ordinary,
// simple, inverse distance), a variogram (model, nugget, partial sill, range, the vertical range
// ratio) drawn over the experimental variogram and fitted to it on request, the neighbours, the
// grid (by default over the samples' extent) and the work area to write. The defaults are those
// of `seis krige`, so that the window and the command agree. The kriging runs on a worker thread
// with a progress bar and Cancel; a cancelled run leaves nothing on disk.

#include <QDialog>
#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <QStringList>
#include <array>
#include <atomic>
#include <memory>
#include <optional>

#include "seisview/borehole/Gridding.h"
#include "seisview/borehole/VariogramFit.h"

class QComboBox;
class QDoubleSpinBox;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace seisview::wells {
class WellStore;
}

namespace seisview::app {

class VariogramPlot;

struct KrigeOutcome {
    std::optional<borehole::KrigeResult> result;  // set on success
    bool cancelled = false;
    QString error;  // the message `seis krige` prints after its prefix
};

/// One kriging into a work area on a worker thread, with progress and cancel (as ConvertJob runs
/// a conversion).
class KrigeJob : public QObject {
    Q_OBJECT
  public:
    explicit KrigeJob(QObject* parent = nullptr);
    ~KrigeJob() override;
    void start(borehole::SampleSet samples, const QString& target,
               const borehole::KrigeOptions& options);
    /// Asks the gridding to stop; it removes what it wrote and finished() reports cancelled.
    void cancel() { cancelRequested_ = true; }
    bool running() const { return watcher_.isRunning(); }
  signals:
    /// fraction of the nodes done, seconds since the start
    void progress(double fraction, double seconds);
    void finished(const seisview::app::KrigeOutcome& outcome);

  private:
    QFutureWatcher<KrigeOutcome> watcher_;
    std::atomic<bool> cancelRequested_{false};
};

class KrigeDialog : public QDialog {
    Q_OBJECT
  public:
    enum class Input { FormationTops, Property };

    /// Krige the samples of `wells` in `store` (read on the GUI thread, now and whenever what is
    /// kriged changes).
    KrigeDialog(std::shared_ptr<wells::WellStore> store, const QStringList& wells,
                QWidget* parent = nullptr);
    ~KrigeDialog() override;

    /// Where the work area goes by default: FOLDER/<store>-<what is kriged>.
    void setWorkAreaFolder(const QString& folder);
    QStringList wells() const { return wells_; }

    /// What is kriged: formation tops (sampled every spacing()) or a property of the values.
    /// Reads the samples again and sets the defaults (method, variogram, bounds) anew.
    void setInput(Input input, const QString& property = {});
    Input input() const;
    QString property() const;
    void setSpacing(double spacing);
    double spacing() const;
    /// Reads the samples of the input chosen (what a change of the input or spacing does, soon
    /// after it). False, with the error shown, when they cannot be read or there are none.
    bool reloadSamples();
    const borehole::SampleSet& samples() const;

    void setMethod(borehole::Method method);
    borehole::Method method() const;
    /// The model the variogram fields describe: a nugget (when not 0) and one structure with the
    /// vertical range ratio as its anisotropy.
    borehole::Variogram variogram() const;
    void setVariogram(borehole::ModelType type, double nugget, double partialSill, double range);
    /// Fits the fields' model to the experimental variogram (gstat's fit.variogram, starting
    /// from the fields, a nugget of a tenth of the sill when it is 0), as the Fit button does.
    bool fit();
    const std::vector<borehole::VariogramBin>& experimental() const;

    void setNeighbours(int neighbours);
    void setGridCounts(const std::array<std::int64_t, 3>& counts);
    /// Bounds: the first and last node on each axis (x, y, z).
    void setBounds(const std::array<double, 3>& first, const std::array<double, 3>& last);
    borehole::GridSpec grid() const;
    /// Bounds back to the samples' extent (as `seis krige` without --bounds).
    void boundsFromSamples();

    QString target() const;
    void setTarget(const QString& folder);
    void setOverwrite(bool overwrite);

    /// Starts the kriging with what the dialog shows (what the Krige button does).
    void run();
    /// What Cancel does: the gridding stops, nothing is written; krigingEnded(false, true).
    void cancel();
    bool running() const;
    QString statusText() const;

    VariogramPlot* plot() const;
    QComboBox* methodCombo() const;
    QComboBox* modelCombo() const;
    QDoubleSpinBox* nuggetSpin() const;
    QDoubleSpinBox* sillSpin() const;
    QDoubleSpinBox* rangeSpin() const;
    QPushButton* fitButton() const;
    QPushButton* runButton() const;
    QPushButton* cancelButton() const;
    QProgressBar* progressBar() const;

  signals:
    /// Every run ends with this, whatever the outcome.
    void krigingEnded(bool succeeded, bool cancelled);
    void workAreaCreated(const QString& path);

  private:
    void buildUi();
    /// The experimental variogram of what the method models; `defaults` sets the variogram's
    /// fields to seis krige's defaults for it.
    void updateExperimental(bool defaults);
    void updatePlot();
    void updateMethodFields();
    void updateNodeCount();
    void proposeTarget();
    void onFinished(const KrigeOutcome& outcome);
    std::vector<borehole::Sample> modelledSamples() const;
    borehole::Anisotropy anisotropy() const;

    std::shared_ptr<wells::WellStore> store_;
    QStringList wells_;
    struct Private;
    std::unique_ptr<Private> d_;
};

}  // namespace seisview::app
