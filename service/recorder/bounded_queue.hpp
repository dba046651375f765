// A bounded multi-producer queue: push never blocks (it fails when full, the caller counts
// the drop); the consumer takes everything waiting at once, waiting up to a timeout.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <utility>

namespace geotraj::recorder {

template <class T> class BoundedQueue {
public:
    explicit BoundedQueue(size_t capacity) : capacity_(capacity) {}

    // False (the item dropped) when the queue holds `capacity` items.
    bool try_push(T item) {
        {
            std::lock_guard lock(mutex_);
            if (items_.size() >= capacity_) {
                return false;
            }
            items_.push_back(std::move(item));
        }
        ready_.notify_one();
        return true;
    }

    // Moves everything waiting into out (appended); waits up to `timeout` when empty.
    void pop_all(std::deque<T> &out, std::chrono::milliseconds timeout) {
        std::unique_lock lock(mutex_);
        ready_.wait_for(lock, timeout, [this] { return !items_.empty() || woken_; });
        woken_ = false;
        while (!items_.empty()) {
            out.push_back(std::move(items_.front()));
            items_.pop_front();
        }
    }

    // Ends a pop_all() that is waiting.
    void wake() {
        {
            std::lock_guard lock(mutex_);
            woken_ = true;
        }
        ready_.notify_all();
    }

    size_t size() const {
        std::lock_guard lock(mutex_);
        return items_.size();
    }

private:
    const size_t capacity_;
    mutable std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<T> items_;
    bool woken_ = false;
};

} // namespace geotraj::recorder
