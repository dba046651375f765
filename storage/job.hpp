// A processing job: one run of the integration on one mission, with setting overrides.
#pragma once

#include "storage/settings.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace geotraj::storage {

// queued -> running -> done | failed; running -> queued again after a crash.
enum class JobState { Queued, Running, Done, Failed };

std::string_view to_string(JobState state);
JobState parse_job_state(std::string_view name); // throws Error for an unknown name

struct JobRow {
    int64_t id = 0;
    int64_t mission_id = 0;
    JobState state = JobState::Queued;
    int attempts = 0; // times the job was claimed (more than 1: it was re-queued after a crash)
    int64_t queued_utime = 0;
    std::optional<int64_t> started_utime;  // last claim
    std::optional<int64_t> finished_utime; // done or failed
    std::string error_message;             // why it failed, empty otherwise
    std::optional<int64_t> solution_id;
    Settings settings; // overrides of the service defaults and the mission's settings

    bool operator==(const JobRow &) const = default;
};

struct JobCounts {
    int64_t queued = 0;
    int64_t running = 0;
    int64_t done = 0;
    int64_t failed = 0;

    bool operator==(const JobCounts &) const = default;
};

} // namespace geotraj::storage
