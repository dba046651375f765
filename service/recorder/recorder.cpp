#include "service/recorder/recorder.hpp"

#include "service/recorder/ingest.hpp"
#include "service/recorder/packet_decode.hpp"
#include "storage/database.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <deque>
#include <optional>
#include <stdexcept>
#include <variant>

namespace geotraj::recorder {

namespace {
// Queue room kept for mission control messages beyond queue_capacity: far more than a burst of
// OPEN/CLOSE/ABORT/REPROCESS from every platform could need while the writer catches up.
constexpr size_t kControlReserve = 1000;

std::string source_of(const Message &msg) {
    return std::visit([](const auto &m) { return m.source; }, msg);
}

} // namespace

Recorder::Recorder(const std::string &lcm_url, const std::filesystem::path &db_path, RecorderConfig config)
    : config_(std::move(config)), filter_(config_), lcm_(lcm_url), queue_(config_.queue_capacity, kControlReserve),
      receive_log_(config_.log_interval) {
    if (!lcm_.good()) {
        throw std::runtime_error("cannot open LCM at '" + lcm_url + "'");
    }
    db_ = std::make_unique<storage::Database>(db_path);
    ingest_ = std::make_unique<Ingest>(*db_, config_, counters_);
}

Recorder::~Recorder() {
    try {
        stop();
    } catch (const std::exception &e) {
        spdlog::error("recorder stop failed: {}", e.what());
    }
}

void Recorder::start() {
    if (started_) {
        return;
    }
    const size_t resumed = ingest_->resume(std::chrono::steady_clock::now());
    if (resumed > 0) {
        spdlog::info("resumed {} recording mission(s)", resumed);
    }
    open_ = ingest_->open_missions();
    subscriptions_.push_back(lcm_.subscribe(config_.imu_channel, &Recorder::on_imu, this));
    subscriptions_.push_back(lcm_.subscribe(config_.dgps_channel, &Recorder::on_dgps, this));
    subscriptions_.push_back(lcm_.subscribe(config_.mission_channel, &Recorder::on_mission, this));
    for (lcm::Subscription *s : subscriptions_) {
        s->setQueueCapacity(config_.lcm_queue_capacity);
    }
    started_ = true;
    writer_ = std::thread([this] { writer_loop(); });
    receiver_ = std::thread([this] { receive_loop(); });
    spdlog::info("recorder listening on {}, {}, {}", config_.imu_channel, config_.dgps_channel,
                 config_.mission_channel);
}

void Recorder::stop() {
    if (!started_) {
        return;
    }
    started_ = false;
    stop_receiving_ = true;
    receiver_.join();
    for (lcm::Subscription *s : subscriptions_) {
        lcm_.unsubscribe(s);
    }
    subscriptions_.clear();
    stop_writing_ = true;
    queue_.wake();
    writer_.join();
    spdlog::info("recorder stopped");
}

RecorderStats Recorder::stats() const {
    RecorderStats s = counters_.snapshot();
    s.queue_depth = static_cast<int64_t>(queue_.size());
    std::lock_guard lock(open_mutex_);
    s.open = open_;
    return s;
}

void Recorder::decode_and_push(Kind kind, const lcm::ReceiveBuffer *rbuf, const std::string &channel) {
    const SteadyTime received = std::chrono::steady_clock::now();
    std::string why;
    std::optional<Message> msg = decode_packet(kind, rbuf->data, rbuf->data_size, why);
    if (!msg) {
        counters_.reject(kind, Reason::Undecodable);
        receive_log_.warn(to_string(Reason::Undecodable),
                          std::to_string(rbuf->data_size) + " bytes on " + channel + ": " + why);
        return;
    }
    // Dropped here, before the queue, so that a flood from an unlisted sender takes no room.
    const std::optional<Reason> refused = kind == Kind::Mission
                                              ? filter_.refuse_control(std::get<geotraj::mission_t>(*msg))
                                              : filter_.refuse_sample(source_of(*msg));
    if (refused) {
        counters_.reject(kind, *refused);
        receive_log_.warn(to_string(*refused), "message of '" + source_of(*msg) + "' on " + channel + " dropped");
        return;
    }
    // mission_t (OPEN, CLOSE, ABORT, REPROCESS) may use the room kept for control: a full
    // queue of samples never drops the message that opens or closes their mission.
    const bool control = kind == Kind::Mission;
    if (!queue_.try_push(InboundMessage{std::move(*msg), received}, control)) {
        counters_.reject(kind, Reason::QueueFull);
        receive_log_.warn(to_string(Reason::QueueFull), "message on " + channel + " dropped");
    }
}

void Recorder::on_imu(const lcm::ReceiveBuffer *rbuf, const std::string &channel) {
    ++counters_.imu_received;
    decode_and_push(Kind::Imu, rbuf, channel);
}

void Recorder::on_dgps(const lcm::ReceiveBuffer *rbuf, const std::string &channel) {
    ++counters_.dgps_received;
    decode_and_push(Kind::Dgps, rbuf, channel);
}

void Recorder::on_mission(const lcm::ReceiveBuffer *rbuf, const std::string &channel) {
    ++counters_.mission_received;
    decode_and_push(Kind::Mission, rbuf, channel);
}

void Recorder::receive_loop() {
    while (!stop_receiving_) {
        if (lcm_.handleTimeout(50) < 0) {
            spdlog::error("LCM handle failed");
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
    }
}

void Recorder::writer_loop() {
    std::deque<InboundMessage> batch;
    for (;;) {
        const bool stopping = stop_writing_;
        queue_.pop_all(batch, std::chrono::milliseconds(20));
        for (const InboundMessage &m : batch) {
            ingest_->process(m);
        }
        batch.clear();
        ingest_->tick(std::chrono::steady_clock::now());
        {
            auto open = ingest_->open_missions();
            std::lock_guard lock(open_mutex_);
            open_ = std::move(open);
        }
        if (stopping && queue_.size() == 0) {
            break;
        }
    }
    ingest_->stop();
}

} // namespace geotraj::recorder
