// The client's LCM side: endpoint from geotrajd's config, connection, message pump.
#include "client/cli/service_link.hpp"

#include "service/daemon_config.hpp"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace geotraj::client {

void add_service_options(CLI::App &cmd, ServiceOptions &opts) {
    add_database_options(cmd, opts.db);
    cmd.add_option("--lcm-url", opts.lcm_url, "LCM URL of geotrajd (default: `lcm_url` of its config)");
}

ServiceEndpoint resolve_endpoint(const ServiceOptions &opts) {
    const service::DaemonConfig config = load_client_config(opts.db);
    ServiceEndpoint e;
    e.lcm_url = opts.lcm_url.empty() ? config.lcm_url : opts.lcm_url;
    e.mission_channel = config.recorder.mission_channel;
    e.solution_channel = config.solution_channel;
    e.status_channel = config.status_channel;
    return e;
}

std::unique_ptr<lcm::LCM> connect(const ServiceEndpoint &endpoint) {
    auto lcm = std::make_unique<lcm::LCM>(endpoint.lcm_url);
    if (!lcm->good()) {
        throw std::runtime_error("cannot open LCM at " + endpoint.lcm_url +
                                 " (no multicast route? see the README's LCM notes)");
    }
    return lcm;
}

bool pump_until(lcm::LCM &lcm, const std::function<bool()> &done, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!done()) {
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            return false;
        }
        if (lcm.handleTimeout(static_cast<int>(std::min<int64_t>(left.count(), 100))) < 0) {
            throw std::runtime_error("receiving LCM messages failed");
        }
    }
    return true;
}

} // namespace geotraj::client
