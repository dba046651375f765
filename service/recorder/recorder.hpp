// The recorder: subscribes to the IMU, DGPS and mission channels and stores what arrives.
//
// Two threads. The LCM thread runs the handle loop, decodes each packet (raw subscriptions,
// so an undecodable packet is counted, not lost silently), drops what an unlisted sender sent
// (SourceFilter) and pushes the rest with its receive time into a bounded queue (a full queue
// drops and counts). The writer thread, with its own database
// connection, drains the queue through Ingest: validation, missions, batched commits.
#pragma once

#include "service/recorder/bounded_queue.hpp"
#include "service/recorder/inbound_message.hpp"
#include "service/recorder/rate_limited_log.hpp"
#include "service/recorder/recorder_config.hpp"
#include "service/recorder/recorder_stats.hpp"
#include "service/recorder/source_filter.hpp"

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace geotraj::storage {
class Database;
}

namespace geotraj::recorder {

class Ingest;

class Recorder {
public:
    // Opens LCM at `lcm_url` and the database; throws std::runtime_error / storage::Error, or
    // std::invalid_argument for a bad list of sources.
    Recorder(const std::string &lcm_url, const std::filesystem::path &db_path, RecorderConfig config);
    ~Recorder();
    Recorder(const Recorder &) = delete;
    Recorder &operator=(const Recorder &) = delete;

    // Resumes the missions left recording, subscribes and starts both threads.
    void start();
    // Stops receiving, drains the queue, commits and joins the threads. Idempotent.
    void stop();

    RecorderStats stats() const;

private:
    void on_imu(const lcm::ReceiveBuffer *rbuf, const std::string &channel);
    void on_dgps(const lcm::ReceiveBuffer *rbuf, const std::string &channel);
    void on_mission(const lcm::ReceiveBuffer *rbuf, const std::string &channel);
    void decode_and_push(Kind kind, const lcm::ReceiveBuffer *rbuf, const std::string &channel);
    void receive_loop();
    void writer_loop();

    RecorderConfig config_;
    SourceFilter filter_;
    lcm::LCM lcm_;
    std::unique_ptr<storage::Database> db_;
    std::unique_ptr<Ingest> ingest_;
    RecorderCounters counters_;
    BoundedQueue<InboundMessage> queue_;
    RateLimitedLog receive_log_; // used by the LCM thread only
    std::vector<lcm::Subscription *> subscriptions_;

    std::atomic<bool> stop_receiving_{false};
    std::atomic<bool> stop_writing_{false};
    std::thread receiver_;
    std::thread writer_;
    bool started_ = false;

    mutable std::mutex open_mutex_;
    std::vector<OpenMissionInfo> open_;
};

} // namespace geotraj::recorder
