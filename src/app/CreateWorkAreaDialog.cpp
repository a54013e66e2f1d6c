#include "seisview/app/CreateWorkAreaDialog.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QProgressDialog>
#include <QPushButton>

#include "seisview/app/ErrorMessage.h"
#include "ui_CreateWorkAreaDialog.h"

namespace seisview::app {
namespace {

QString axisText(const std::optional<segy::LineAxis>& axis) {
    if (!axis) {
        return QObject::tr("none");
    }
    return QObject::tr("%1 to %2, step %3 (%4 lines)")
        .arg(axis->first)
        .arg(axis->last)
        .arg(axis->step)
        .arg(axis->count);
}

// The formats a user may force, as `seis scan --format` names them.
const segy::SampleFormat kChoosableFormats[] = {
    segy::SampleFormat::Ibm32,  segy::SampleFormat::Int32,  segy::SampleFormat::Int16,
    segy::SampleFormat::Ieee32, segy::SampleFormat::Ieee64, segy::SampleFormat::Int24,
    segy::SampleFormat::Int8,   segy::SampleFormat::Int64,  segy::SampleFormat::UInt32,
    segy::SampleFormat::UInt16, segy::SampleFormat::UInt64, segy::SampleFormat::UInt24,
    segy::SampleFormat::UInt8};

}  // namespace

struct CreateWorkAreaDialog::Private {
    Ui::CreateWorkAreaDialog ui;
    QString workAreaFolder = QDir::homePath();
    QPushButton* convertButton = nullptr;
    ScanJob scanJob;
    ConvertJob convertJob;
    ScanOutcome scan;
    QProgressDialog* progress = nullptr;
};

CreateWorkAreaDialog::CreateWorkAreaDialog(QWidget* parent)
    : QDialog(parent), d_(std::make_unique<Private>()) {
    d_->ui.setupUi(this);
    d_->convertButton = d_->ui.buttonBox->addButton(tr("Convert"), QDialogButtonBox::ActionRole);
    d_->convertButton->setObjectName("convertButton");
    d_->convertButton->setEnabled(false);
    d_->ui.endianCombo->addItem(tr("auto"), "auto");
    d_->ui.endianCombo->addItem(tr("big-endian"), "big");
    d_->ui.endianCombo->addItem(tr("little-endian"), "little");
    d_->ui.formatCombo->addItem(tr("auto (the binary header's)"), "auto");
    for (const segy::SampleFormat format : kChoosableFormats) {
        d_->ui.formatCombo->addItem(
            QString("%1 (%2)").arg(segy::sampleFormatName(format)).arg(static_cast<int>(format)),
            QString(segy::sampleFormatName(format)));
    }

    connect(d_->ui.browseButton, &QPushButton::clicked, this, [this] {
        const QString path =
            QFileDialog::getOpenFileName(this, tr("SEG-Y file"), QFileInfo(source()).absolutePath(),
                                         tr("SEG-Y (*.sgy *.segy *.SGY *.SEGY);;All files (*)"));
        if (!path.isEmpty()) {
            setSource(path);
        }
    });
    connect(d_->ui.sourceEdit, &QLineEdit::editingFinished, this, [this] {
        if (d_->scan.file == nullptr || source() != QString::fromStdString(d_->scan.file->path())) {
            rescan();
        }
    });
    connect(d_->ui.scanButton, &QPushButton::clicked, this, &CreateWorkAreaDialog::rescan);
    connect(d_->ui.cancelScanButton, &QPushButton::clicked, this,
            &CreateWorkAreaDialog::cancelScan);
    connect(&d_->scanJob, &ScanJob::progress, this, [this](double fraction) {
        if (scanning()) {
            d_->ui.statusLabel->setText(
                tr("Scanning %1… %2 %").arg(source()).arg(fraction * 100.0, 0, 'f', 0));
        }
    });
    connect(d_->convertButton, &QPushButton::clicked, this, &CreateWorkAreaDialog::convert);
    connect(&d_->scanJob, &ScanJob::finished, this, &CreateWorkAreaDialog::showScan);
    connect(&d_->convertJob, &ConvertJob::finished, this, &CreateWorkAreaDialog::onConverted);
    connect(&d_->convertJob, &ConvertJob::progress, this, [this](double fraction, double seconds) {
        if (d_->progress != nullptr) {
            d_->progress->setValue(static_cast<int>(fraction * 1000.0));
            d_->progress->setLabelText(tr("Converting %1 (%2 s)")
                                           .arg(QFileInfo(source()).fileName())
                                           .arg(seconds, 0, 'f', 1));
        }
    });
}

CreateWorkAreaDialog::~CreateWorkAreaDialog() = default;

void CreateWorkAreaDialog::setWorkAreaFolder(const QString& folder) {
    d_->workAreaFolder = folder;
}

void CreateWorkAreaDialog::setSource(const QString& segyPath) {
    d_->ui.sourceEdit->setText(segyPath);
    setTarget(QDir(d_->workAreaFolder).filePath(QFileInfo(segyPath).completeBaseName()));
    rescan();
}

QString CreateWorkAreaDialog::source() const {
    return d_->ui.sourceEdit->text();
}

QString CreateWorkAreaDialog::target() const {
    return d_->ui.targetEdit->text();
}

void CreateWorkAreaDialog::setTarget(const QString& folder) {
    d_->ui.targetEdit->setText(folder);
}

segy::OpenOptions CreateWorkAreaDialog::openOptions() const {
    segy::OpenOptions options;
    const QString endian = d_->ui.endianCombo->currentData().toString();
    if (endian != "auto") {
        options.endian = endian == "big" ? segy::Endian::Big : segy::Endian::Little;
    }
    const QString format = d_->ui.formatCombo->currentData().toString();
    if (format != "auto") {
        options.format = segy::sampleFormatFromName(format.toStdString());
    }
    return options;
}

segy::KeyBytes CreateWorkAreaDialog::keyBytes() const {
    return {d_->ui.inlineByteSpin->value(), d_->ui.crosslineByteSpin->value(),
            d_->ui.offsetByteSpin->value()};
}

void CreateWorkAreaDialog::rescan() {
    d_->convertButton->setEnabled(false);
    d_->ui.foundTable->setRowCount(0);
    d_->ui.statusLabel->setText(tr("Scanning %1…").arg(source()));
    d_->ui.cancelScanButton->setEnabled(true);
    d_->scanJob.start(source(), openOptions(), keyBytes());
}

void CreateWorkAreaDialog::cancelScan() {
    d_->scanJob.cancel();
}

void CreateWorkAreaDialog::showScan(const ScanOutcome& outcome) {
    d_->scan = outcome;
    d_->ui.cancelScanButton->setEnabled(false);
    QTableWidget* table = d_->ui.foundTable;
    table->setRowCount(0);
    if (outcome.cancelled) {
        d_->ui.statusLabel->setText(tr("Scan cancelled: scan again to convert."));
        emit scanFinished(false);
        return;
    }
    if (outcome.file == nullptr) {
        d_->ui.statusLabel->setText(outcome.error);
        showError(this, tr("Scan"), outcome.error);
        emit scanFinished(false);
        return;
    }
    const segy::SegyFile& file = *outcome.file;
    const segy::Geometry& geometry = outcome.geometry;
    const segy::Sampling& sampling = file.sampling();
    const auto addRow = [table](const QString& name, const QString& value) {
        const int row = table->rowCount();
        table->insertRow(row);
        table->setItem(row, 0, new QTableWidgetItem(name));
        table->setItem(row, 1, new QTableWidgetItem(value));
    };
    addRow(tr("File size"), tr("%1 bytes").arg(file.fileSize()));
    addRow(tr("Revision"), QString("%1.%2").arg(file.revisionMajor()).arg(file.revisionMinor()));
    addRow(tr("Traces"), QString::number(file.traceCount()));
    addRow(tr("Sample format"), QString("%1 (code %2)")
                                    .arg(segy::sampleFormatName(file.format()))
                                    .arg(static_cast<int>(file.format())));
    addRow(tr("Byte order"), QString("%1 (%2)")
                                 .arg(segy::endianName(file.endian()))
                                 .arg(segy::endianSourceName(file.endianSource())));
    addRow(tr("Sorting"), segy::sortingName(geometry.sorting));
    addRow(tr("Inlines"), axisText(geometry.inlines));
    addRow(tr("Crosslines"), axisText(geometry.crosslines));
    addRow(tr("Samples"), tr("%1 every %2 ms from %3 ms")
                              .arg(sampling.count)
                              .arg(sampling.intervalUs / 1000.0)
                              .arg(sampling.firstMs));
    addRow(tr("Missing traces"), QString::number(geometry.missing.size()));
    addRow(tr("Duplicate traces"), QString::number(geometry.duplicates.size()));
    if (geometry.prestack()) {
        addRow(tr("Offsets"), QString::number(geometry.offsets));
    }
    for (const std::string& warning : file.warnings()) {
        addRow(tr("Warning"), QString::fromStdString(warning));
    }
    table->resizeColumnToContents(0);
    if (!geometry.structured()) {
        d_->ui.statusLabel->setText(
            tr("No grid found: %1").arg(QString::fromStdString(geometry.unstructuredReason)));
    } else {
        d_->ui.statusLabel->setText(tr("Ready to convert."));
    }
    d_->convertButton->setEnabled(true);
    emit scanFinished(true);
}

void CreateWorkAreaDialog::convert() {
    if (converting()) {
        return;
    }
    workarea::ConvertOptions options;
    options.open = openOptions();
    options.keys = keyBytes();
    options.endianOption = d_->ui.endianCombo->currentData().toString().toStdString();
    options.formatOption = d_->ui.formatCombo->currentData().toString().toStdString();
    d_->progress = new QProgressDialog(tr("Converting %1").arg(QFileInfo(source()).fileName()),
                                       tr("Cancel"), 0, 1000, this);
    d_->progress->setObjectName("convertProgress");
    d_->progress->setWindowModality(Qt::WindowModal);
    d_->progress->setMinimumDuration(0);
    d_->progress->setAutoClose(false);
    d_->progress->setAutoReset(false);
    connect(d_->progress, &QProgressDialog::canceled, &d_->convertJob, &ConvertJob::cancel);
    d_->progress->show();
    d_->convertButton->setEnabled(false);
    d_->ui.statusLabel->setText(tr("Converting into %1…").arg(target()));
    d_->convertJob.start(source(), target(), options);
}

void CreateWorkAreaDialog::onConverted(const ConvertOutcome& outcome) {
    if (d_->progress != nullptr) {
        d_->progress->deleteLater();
        d_->progress = nullptr;
    }
    d_->convertButton->setEnabled(d_->scan.file != nullptr);
    if (outcome.result) {
        d_->ui.statusLabel->setText(
            tr("Made %1.").arg(QString::fromStdString(outcome.result->path)));
        emit conversionEnded(true, false);
        emit workAreaCreated(QString::fromStdString(outcome.result->path));
        accept();
        return;
    }
    if (outcome.cancelled) {
        d_->ui.statusLabel->setText(tr("Cancelled: no work area was written."));
    } else {
        d_->ui.statusLabel->setText(outcome.error);
        showError(this, tr("Convert"), outcome.error);
    }
    emit conversionEnded(false, outcome.cancelled);
}

bool CreateWorkAreaDialog::scanning() const {
    return d_->scanJob.running();
}

bool CreateWorkAreaDialog::converting() const {
    return d_->convertJob.running();
}

const ScanOutcome& CreateWorkAreaDialog::lastScan() const {
    return d_->scan;
}

QPushButton* CreateWorkAreaDialog::convertButton() const {
    return d_->convertButton;
}

QPushButton* CreateWorkAreaDialog::cancelScanButton() const {
    return d_->ui.cancelScanButton;
}

QString CreateWorkAreaDialog::statusText() const {
    return d_->ui.statusLabel->text();
}

QProgressDialog* CreateWorkAreaDialog::progressDialog() const {
    return d_->progress;
}

}  // namespace seisview::app
