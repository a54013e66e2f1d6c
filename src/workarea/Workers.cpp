#include "seisview/workarea/Workers.h"

#include <chrono>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace seisview::workarea {

bool runWorkers(unsigned threads, const std::function<void(unsigned)>& work,
                std::atomic<bool>& stop, const std::function<bool()>& poll) {
    std::vector<std::thread> pool;
    std::exception_ptr failure;
    std::mutex failureMutex;
    std::atomic<unsigned> running{0};
    bool cancelled = false;
    try {
        for (unsigned w = 0; w < threads; ++w) {
            ++running;
            try {
                pool.emplace_back([&, w] {
                    try {
                        work(w);
                    } catch (...) {
                        std::lock_guard<std::mutex> lock(failureMutex);
                        if (!failure) {
                            failure = std::current_exception();
                        }
                        stop = true;
                    }
                    --running;
                });
            } catch (...) {
                --running;
                throw;
            }
        }
        auto lastPoll = std::chrono::steady_clock::time_point{};
        while (running.load() > 0) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            const auto now = std::chrono::steady_clock::now();
            if (poll && !cancelled && now - lastPoll >= std::chrono::milliseconds(100)) {
                lastPoll = now;
                if (!poll()) {
                    cancelled = true;
                    stop = true;
                }
            }
        }
    } catch (...) {
        // A thread that cannot start, or a poll that throws: stop the workers that run, then
        // pass the exception on.
        stop = true;
        for (auto& thread : pool) {
            thread.join();
        }
        throw;
    }
    for (auto& thread : pool) {
        thread.join();
    }
    if (failure) {
        std::rethrow_exception(failure);
    }
    return !cancelled;
}

}  // namespace seisview::workarea
