#include "seisview/render/ThreadPool.h"

#include <algorithm>

namespace seisview::render {

ThreadPool::ThreadPool(unsigned threads) {
    const unsigned total =
        threads != 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
    for (unsigned w = 1; w < total; ++w) {
        workers_.emplace_back([this, w] { work(w); });
    }
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    for (auto& worker : workers_) {
        worker.join();
    }
}

void ThreadPool::run(std::int64_t count, const std::function<void(std::int64_t, unsigned)>& task) {
    const std::lock_guard<std::mutex> running(runMutex_);
    {
        std::lock_guard<std::mutex> lock(mutex_);
        task_ = &task;
        count_ = count;
        next_ = 0;
        finished_ = 0;
        failure_ = nullptr;
        ++generation_;
    }
    wake_.notify_all();
    drain(0);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return finished_ == count_; });
    task_ = nullptr;
    if (failure_) {
        std::rethrow_exception(failure_);
    }
}

void ThreadPool::drain(unsigned worker) {
    for (;;) {
        std::int64_t index;
        const std::function<void(std::int64_t, unsigned)>* task;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (task_ == nullptr || next_ >= count_) {
                return;
            }
            index = next_++;
            task = task_;
        }
        try {
            (*task)(index, worker);
        } catch (...) {
            std::lock_guard<std::mutex> lock(mutex_);
            if (!failure_) {
                failure_ = std::current_exception();
            }
        }
        bool last;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            last = ++finished_ == count_;
        }
        if (last) {
            done_.notify_all();
        }
    }
}

void ThreadPool::work(unsigned worker) {
    std::uint64_t seen = 0;
    for (;;) {
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
            if (stopping_) {
                return;
            }
            seen = generation_;
        }
        drain(worker);
    }
}

}  // namespace seisview::render
