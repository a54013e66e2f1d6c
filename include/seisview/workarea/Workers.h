#pragma once
// Long jobs of the work-area writers (conversion, kriging): worker threads that take pieces of
// the job, while the calling thread polls for progress and cancel. One implementation, so that
// every writer stops, joins and reports a worker's failure the same way.

#include <atomic>
#include <functional>

namespace seisview::workarea {

/// Runs work(worker) for worker 0..threads-1, each on a thread of its own; the workers watch
/// `stop` and return early once it is set. Meanwhile the calling thread calls poll() every 100 ms
/// until all have returned; poll returning false sets `stop` (a cancel). A worker's exception
/// sets `stop` and is rethrown here once every worker has returned; so is one from poll() or
/// from starting a thread. No thread outlives the call. Returns false when poll cancelled.
bool runWorkers(unsigned threads, const std::function<void(unsigned worker)>& work,
                std::atomic<bool>& stop, const std::function<bool()>& poll);

}  // namespace seisview::workarea
