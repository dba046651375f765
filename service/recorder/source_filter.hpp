// Who may speak to the recorder. LCM multicast authenticates no one and mission_t carries no
// sender: the only name a message holds is its `source`. For samples and for OPEN, CLOSE and
// ABORT it is the platform (whose loggers and flight management send them); for REPROCESS it
// is the requester (`geotraj process` sends the name given with --as, by default the user's
// login name). The recorder keeps to the names its config lists:
//
//  - recorder.sources: the platforms whose samples and missions are recorded;
//  - recorder.control_sources: the names that may send mission_t (OPEN, CLOSE, ABORT of a
//    platform, which must also be in recorder.sources; REPROCESS of any stored mission).
//
// An empty list allows every name (the behaviour without the setting). The names are what the
// sender says it is: the lists keep stray or misconfigured senders (another platform's logger,
// a test replay) out of the database; that no one else can reach the group (ttl=0) and log into
// the machine is the boundary against someone who means harm.
#pragma once

#include "service/recorder/recorder_config.hpp"
#include "service/recorder/recorder_stats.hpp"

#include <geotraj/mission_t.hpp>

#include <optional>
#include <set>
#include <string>

namespace geotraj::recorder {

class SourceFilter {
public:
    // Throws std::invalid_argument when a list holds an empty name.
    explicit SourceFilter(const RecorderConfig &config);

    // Why a sample of the source is dropped, or nullopt when it may be recorded.
    std::optional<Reason> refuse_sample(const std::string &source) const;
    // Why a mission_t is dropped, or nullopt when it may be acted on.
    std::optional<Reason> refuse_control(const geotraj::mission_t &msg) const;

private:
    std::set<std::string> sources_; // empty: all
    std::set<std::string> control_; // empty: all
};

} // namespace geotraj::recorder
