#pragma once
// A persistent pool of worker threads that runs a batch of numbered tasks, handed out one at a
// time (dynamic scheduling: a slow tile does not hold up the others).

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace seisview::render {

class ThreadPool {
  public:
    /// `threads` workers (0: one per core); the calling thread works too.
    explicit ThreadPool(unsigned threads = 0);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    unsigned size() const { return static_cast<unsigned>(workers_.size()) + 1; }
    /// Runs task(index, worker) for index in [0, count); returns when all are done. `worker` is in
    /// [0, size()). The first exception a task throws is rethrown here. Callers on several
    /// threads take turns (a task must not call run on its own pool).
    void run(std::int64_t count, const std::function<void(std::int64_t, unsigned)>& task);

  private:
    void work(unsigned worker);
    void drain(unsigned worker);

    std::vector<std::thread> workers_;
    std::mutex runMutex_;  // one batch at a time
    std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable done_;
    const std::function<void(std::int64_t, unsigned)>* task_ = nullptr;
    std::int64_t count_ = 0;
    std::int64_t next_ = 0;
    std::int64_t finished_ = 0;
    std::uint64_t generation_ = 0;
    bool stopping_ = false;
    std::exception_ptr failure_;
};

}  // namespace seisview::render
