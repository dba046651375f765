#include "service/recorder/source_filter.hpp"

#include <stdexcept>
#include <vector>

namespace geotraj::recorder {
namespace {

std::set<std::string> name_set(const std::vector<std::string> &names, const char *setting) {
    std::set<std::string> out;
    for (const std::string &name : names) {
        if (name.empty()) {
            throw std::invalid_argument(std::string("'") + setting + "' holds an empty name");
        }
        out.insert(name);
    }
    return out;
}

bool allows(const std::set<std::string> &list, const std::string &name) { return list.empty() || list.count(name) > 0; }

} // namespace

SourceFilter::SourceFilter(const RecorderConfig &config)
    : sources_(name_set(config.sources, "recorder.sources")),
      control_(name_set(config.control_sources, "recorder.control_sources")) {}

std::optional<Reason> SourceFilter::refuse_sample(const std::string &source) const {
    return allows(sources_, source) ? std::nullopt : std::optional<Reason>(Reason::SourceNotAllowed);
}

std::optional<Reason> SourceFilter::refuse_control(const geotraj::mission_t &msg) const {
    if (!allows(control_, msg.source)) {
        return Reason::ControlNotAllowed;
    }
    if (msg.action != geotraj::mission_t::REPROCESS && !allows(sources_, msg.source)) {
        return Reason::SourceNotAllowed;
    }
    return std::nullopt;
}

} // namespace geotraj::recorder
