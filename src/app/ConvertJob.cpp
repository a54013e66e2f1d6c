#include "seisview/app/ConvertJob.h"

#include <QMetaObject>
#include <QtConcurrent>
#include <exception>

#include "seisview/app/ErrorMessage.h"

namespace seisview::app {

ScanOutcome scanSegy(const QString& path, const segy::OpenOptions& open,
                     const segy::KeyBytes& keys) {
    ScanOutcome outcome;
    try {
        auto file = std::make_shared<const segy::SegyFile>(path.toStdString(), open);
        outcome.geometry = segy::inferGeometry(*file, keys);
        outcome.file = std::move(file);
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

void ScanJob::start(const QString& path, const segy::OpenOptions& open,
                    const segy::KeyBytes& keys) {
    watcher_.waitForFinished();  // a scan still running is short; its result is dropped
    watcher_.setFuture(
        QtConcurrent::run([path, open, keys] { return scanSegy(path, open, keys); }));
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
        const auto report = [this](const workarea::ConvertProgress& p) {
            QMetaObject::invokeMethod(
                this,
                [this, fraction = p.fraction, seconds = p.seconds] {
                    emit progress(fraction, seconds);
                },
                Qt::QueuedConnection);
            return !cancelRequested_.load();
        };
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
