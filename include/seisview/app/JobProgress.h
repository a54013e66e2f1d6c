#pragma once
// The progress callback a background job hands to the work it runs on a worker thread.

#include <QMetaObject>
#include <atomic>

namespace seisview::app {

/// Called on the worker thread with the work's progress (any type with `fraction` and
/// `seconds`): emits `signal` on `job`'s own thread, and returns false once `cancelled` is set,
/// which stops the work.
template <typename Job>
auto relayProgress(Job* job, void (Job::*signal)(double, double),
                   const std::atomic<bool>& cancelled) {
    return [job, signal, &cancelled](const auto& p) {
        QMetaObject::invokeMethod(
            job,
            [job, signal, fraction = p.fraction, seconds = p.seconds] {
                (job->*signal)(fraction, seconds);
            },
            Qt::QueuedConnection);
        return !cancelled.load();
    };
}

}  // namespace seisview::app
