#include "storage/job.hpp"

#include "storage/error.hpp"

#include <array>
#include <utility>

namespace geotraj::storage {

namespace {

constexpr std::array<std::pair<JobState, std::string_view>, 4> kNames = {{
    {JobState::Queued, "queued"},
    {JobState::Running, "running"},
    {JobState::Done, "done"},
    {JobState::Failed, "failed"},
}};

} // namespace

std::string_view to_string(JobState state) {
    for (const auto &[s, name] : kNames) {
        if (s == state) {
            return name;
        }
    }
    throw Error("unknown job state " + std::to_string(static_cast<int>(state)));
}

JobState parse_job_state(std::string_view name) {
    for (const auto &[s, n] : kNames) {
        if (n == name) {
            return s;
        }
    }
    throw Error("unknown job state '" + std::string(name) + "'");
}

} // namespace geotraj::storage
