#include "client/formats/lcm_log_writer.hpp"

#include <stdexcept>

namespace geotraj::client {

LogWriter::LogWriter(const std::string &path) : file_(path) {
    file_.close(); // lcm::LogFile opens the temporary file itself
    log_ = std::make_unique<lcm::LogFile>(file_.temp_path(), "w");
    if (!log_->good()) {
        throw std::runtime_error("cannot write " + path);
    }
}

void LogWriter::write_event(const std::string &channel, int64_t utime, std::vector<uint8_t> &data) {
    lcm::LogEvent ev{};
    ev.eventnum = events_;
    ev.timestamp = utime;
    ev.channel = channel;
    ev.datalen = static_cast<int32_t>(data.size());
    ev.data = data.data();
    if (log_->writeEvent(&ev) != 0) {
        throw std::runtime_error("cannot write " + file_.path() + ": writing an LCM log event failed");
    }
    ++events_;
}

void LogWriter::commit() {
    log_.reset(); // closes (and flushes) the event log
    file_.commit();
}

} // namespace geotraj::client
