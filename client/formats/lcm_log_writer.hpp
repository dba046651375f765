// An LCM log file (LCM's own event-log format, lcm::LogFile) written one message at a time;
// the event time of each message is the message's own time, so lcm-logplayer replays the
// flight at its recorded pace. Written under a temporary name and renamed on commit(), so a
// failed import or simulation never leaves a half-written log.
#pragma once

#include "client/cli/output_file.hpp"

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace geotraj::client {

class LogWriter {
public:
    // Throws std::runtime_error "cannot write PATH: reason".
    explicit LogWriter(const std::string &path);

    template <typename Msg> void write(const std::string &channel, int64_t utime, const Msg &msg) {
        buf_.resize(static_cast<std::size_t>(msg.getEncodedSize()));
        msg.encode(buf_.data(), 0, static_cast<int>(buf_.size()));
        write_event(channel, utime, buf_);
    }
    // One event with already encoded data.
    void write_event(const std::string &channel, int64_t utime, std::vector<uint8_t> &data);

    int64_t events() const { return events_; }
    // Closes the log and gives it its real name.
    void commit();

private:
    OutputFile file_; // the temporary name, reopened by lcm::LogFile
    std::unique_ptr<lcm::LogFile> log_;
    std::vector<uint8_t> buf_;
    int64_t events_ = 0;
};

} // namespace geotraj::client
