// A bounded multi-producer queue: push never blocks (it fails when full, the caller counts
// the drop); the consumer takes everything waiting at once, waiting up to a timeout.
// Room is kept for the few items that must not be lost (mission control beside a flood of
// samples): an ordinary push fails at `capacity` items, a reserved one only at
// `capacity + reserve`. One FIFO order for all, so control keeps its place among the samples.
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
    explicit BoundedQueue(size_t capacity, size_t reserve = 0) : capacity_(capacity), reserve_(reserve) {}

    // False (the item dropped) when the queue holds `capacity` items, or `capacity + reserve`
    // for a reserved push.
    bool try_push(T item, bool reserved = false) {
        {
            std::lock_guard lock(mutex_);
            if (items_.size() >= capacity_ + (reserved ? reserve_ : 0)) {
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
    const size_t reserve_;
    mutable std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<T> items_;
    bool woken_ = false;
};

} // namespace geotraj::recorder
