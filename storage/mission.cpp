#include "storage/mission.hpp"

#include "storage/error.hpp"

#include <algorithm>
#include <array>

namespace geotraj::storage {

namespace {

constexpr std::array<std::pair<MissionState, std::string_view>, 6> kNames = {{
    {MissionState::Recording, "recording"},
    {MissionState::Closed, "closed"},
    {MissionState::Processing, "processing"},
    {MissionState::Processed, "processed"},
    {MissionState::Failed, "failed"},
    {MissionState::Aborted, "aborted"},
}};

std::optional<int64_t> min_of(std::optional<int64_t> a, std::optional<int64_t> b) {
    if (a && b) {
        return std::min(*a, *b);
    }
    return a ? a : b;
}

std::optional<int64_t> max_of(std::optional<int64_t> a, std::optional<int64_t> b) {
    if (a && b) {
        return std::max(*a, *b);
    }
    return a ? a : b;
}

} // namespace

std::string_view to_string(MissionState state) {
    for (const auto &[s, name] : kNames) {
        if (s == state) {
            return name;
        }
    }
    throw Error("unknown mission state " + std::to_string(static_cast<int>(state)));
}

MissionState parse_mission_state(std::string_view name) {
    for (const auto &[s, n] : kNames) {
        if (n == name) {
            return s;
        }
    }
    throw Error("unknown mission state '" + std::string(name) + "'");
}

std::optional<int64_t> MissionSummary::first_sample_utime() const { return min_of(first_imu_utime, first_dgps_utime); }

std::optional<int64_t> MissionSummary::last_sample_utime() const { return max_of(last_imu_utime, last_dgps_utime); }

} // namespace geotraj::storage
