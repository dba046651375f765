// Independent work spread over worker threads: the arcs' passes (each arc has its own initial
// values and mechanization) and the smoother's walks over the arcs.
#pragma once

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace geotraj::adjust {

// The number of worker threads a `threads` setting asks for: itself when positive, else the
// machine's hardware threads.
inline int worker_threads(int threads) {
    return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// Runs fn(k) for k in [begin, end), spread over at most `threads` threads (thread t takes
// begin + t, begin + t + n, ...); rethrows the first failure after all have stopped.
template <typename Fn> void parallel_for(int begin, int end, int threads, Fn fn) {
    const int n = std::max(1, std::min(threads, end - begin));
    if (n == 1) {
        for (int k = begin; k < end; ++k) {
            fn(k);
        }
        return;
    }
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(n));
    for (int t = 0; t < n; ++t) {
        pool.emplace_back([&, t] {
            try {
                for (int k = begin + t; k < end; k += n) {
                    fn(k);
                }
            } catch (...) {
                errors[static_cast<std::size_t>(t)] = std::current_exception();
            }
        });
    }
    for (auto &th : pool) {
        th.join();
    }
    for (auto &e : errors) {
        if (e) {
            std::rethrow_exception(e);
        }
    }
}

} // namespace geotraj::adjust
