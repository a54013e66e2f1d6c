#include "seisview/app/ConvertJob.h"

#include <QMetaObject>
#include <QtConcurrent>
#include <exception>

#include "seisview/app/ErrorMessage.h"
#include "seisview/app/JobProgress.h"

namespace seisview::app {

ScanOutcome scanSegy(const QString& path, const segy::OpenOptions& open, const segy::KeyBytes& keys,
                     const segy::Progress& progress) {
    ScanOutcome outcome;
    std::shared_ptr<const segy::SegyFile> file;
    try {
        file = std::make_shared<const segy::SegyFile>(path.toStdString(), open);
        outcome.geometry = segy::inferGeometry(*file, keys, progress);
        outcome.file = std::move(file);
    } catch (const segy::ScanCancelled&) {
        outcome.cancelled = true;
        outcome.headersOnly = std::move(file);  // its headers are whole: the panel shows them
    } catch (const std::exception& e) {
        outcome.error = messageOf(e);
        segy::OpenOptions headers = open;
        headers.headersOnly = true;
        try {
            outcome.headersOnly =
                std::make_shared<const segy::SegyFile>(path.toStdString(), headers);
        } catch (const std::exception&) {
            // Not even the headers: the error above says why.
        }
    }
    return outcome;
}

ScanJob::ScanJob(QObject* parent) : QObject(parent) {
    connect(&watcher_, &QFutureWatcher<ScanOutcome>::finished, this,
            [this] { emit finished(watcher_.result()); });
}

ScanJob::~ScanJob() {
    // The worker calls back into this object: stop it before the object goes.
    cancelRequested_ = true;
    watcher_.waitForFinished();
}

void ScanJob::start(const QString& path, const segy::OpenOptions& open,
                    const segy::KeyBytes& keys) {
    // A scan still running is replaced: stopped promptly through its callback, and its outcome
    // dropped (setFuture discards the old future's pending signals).
    cancelRequested_ = true;
    watcher_.waitForFinished();
    cancelRequested_ = false;
    watcher_.setFuture(QtConcurrent::run([this, path, open, keys] {
        const auto report = [this](double fraction) {
            QMetaObject::invokeMethod(
                this, [this, fraction] { emit progress(fraction); }, Qt::QueuedConnection);
            return !cancelRequested_.load();
        };
        return scanSegy(path, open, keys, report);
    }));
}

ConvertJob::ConvertJob(QObject* parent) : QObject(parent) {
    connect(&watcher_, &QFutureWatcher<ConvertOutcome>::finished, this,
            [this] { emit finished(watcher_.result()); });
}

ConvertJob::~ConvertJob() {
    // The worker calls back into this object: stop it before the object goes.
    cancelRequested_ = true;
    watcher_.waitForFinished();
}

void ConvertJob::start(const QString& source, const QString& target,
                       const workarea::ConvertOptions& options) {
    cancelRequested_ = false;
    const std::string sourcePath = source.toStdString();
    const std::string targetPath = target.toStdString();
    watcher_.setFuture(QtConcurrent::run([this, sourcePath, targetPath, options] {
        ConvertOutcome outcome;
        const auto report = relayProgress(this, &ConvertJob::progress, cancelRequested_);
        try {
            outcome.result = workarea::convertToWorkArea(sourcePath, targetPath, options, report);
        } catch (const workarea::ConversionCancelled&) {
            outcome.cancelled = true;
        } catch (const std::exception& e) {
            outcome.error = messageOf(e);
        }
        return outcome;
    }));
}

}  // namespace seisview::app
