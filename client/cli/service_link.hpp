// How the client reaches a running geotrajd: over LCM, with the URL and channel names of
// geotrajd's own config, to watch its heartbeat and to ask it to (re)process a mission.
#pragma once

#include "client/cli/database_access.hpp"

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace geotraj::client {

struct ServiceOptions {
    DatabaseOptions db; // --db, --config
    std::string lcm_url;
};

// Registers --db, --config and --lcm-url on a subcommand.
void add_service_options(CLI::App &cmd, ServiceOptions &opts);

struct ServiceEndpoint {
    std::string lcm_url;
    std::string mission_channel;
    std::string solution_channel;
    std::string status_channel;
};

// --lcm-url; else the config's (--config, else geotrajd's installed config when it exists,
// else geotrajd's defaults). Channel names always come from that config.
ServiceEndpoint resolve_endpoint(const ServiceOptions &opts);

// An LCM connection; throws std::runtime_error("cannot open LCM at URL ...") when it fails.
std::unique_ptr<lcm::LCM> connect(const ServiceEndpoint &endpoint);

// Every message of one type on one channel, kept in arrival order. Messages arrive only while
// pump() runs: the client is single-threaded.
template <class Msg> class Inbox {
public:
    Inbox(lcm::LCM &lcm, const std::string &channel) : lcm_(lcm) {
        subscription_ = lcm_.subscribe(channel, &Inbox::on_message, this);
        subscription_->setQueueCapacity(10'000);
    }
    ~Inbox() { lcm_.unsubscribe(subscription_); }
    Inbox(const Inbox &) = delete;
    Inbox &operator=(const Inbox &) = delete;

    std::vector<Msg> &messages() { return messages_; }

private:
    void on_message(const lcm::ReceiveBuffer *, const std::string &, const Msg *msg) { messages_.push_back(*msg); }

    lcm::LCM &lcm_;
    lcm::Subscription *subscription_ = nullptr;
    std::vector<Msg> messages_;
};

// Handles LCM messages until `done` returns true (checked after every message and at least
// every 100 ms) or the timeout passes; returns whether done held.
bool pump_until(lcm::LCM &lcm, const std::function<bool()> &done, std::chrono::milliseconds timeout);

} // namespace geotraj::client
