#include "service/recorder/recorder_stats.hpp"

namespace geotraj::recorder {

const char *to_string(Reason reason) {
    switch (reason) {
    case Reason::Undecodable:
        return "undecodable packet";
    case Reason::Invalid:
        return "invalid sample";
    case Reason::Duplicate:
        return "duplicate sample";
    case Reason::Conflicting:
        return "conflicting sample";
    case Reason::OutOfOrder:
        return "out-of-order sample";
    case Reason::ImplausibleTime:
        return "implausible time";
    case Reason::NoMission:
        return "no open mission";
    case Reason::QueueFull:
        return "queue full";
    case Reason::SourceNotAllowed:
        return "source not allowed";
    case Reason::ControlNotAllowed:
        return "control not allowed";
    }
    return "unknown reason";
}

RecorderStats RecorderCounters::snapshot() const {
    RecorderStats s;
    s.imu_received = imu_received.load();
    s.dgps_received = dgps_received.load();
    s.mission_received = mission_received.load();
    s.imu_stored = imu_stored.load();
    s.dgps_stored = dgps_stored.load();
    std::array<int64_t, kReasons> by_reason{};
    std::array<int64_t, kKinds> by_kind{};
    for (size_t k = 0; k < kKinds; ++k) {
        for (size_t r = 0; r < kReasons; ++r) {
            const int64_t n = rejected_[k][r].load();
            by_reason[r] += n;
            by_kind[k] += n;
        }
    }
    const auto reason = [&](Reason r) { return by_reason[static_cast<size_t>(r)]; };
    s.rejected_undecodable = reason(Reason::Undecodable);
    s.rejected_invalid = reason(Reason::Invalid);
    s.rejected_duplicate = reason(Reason::Duplicate);
    s.rejected_conflicting = reason(Reason::Conflicting);
    s.rejected_out_of_order = reason(Reason::OutOfOrder);
    s.rejected_implausible_time = reason(Reason::ImplausibleTime);
    s.rejected_no_mission = reason(Reason::NoMission);
    s.rejected_queue_full = reason(Reason::QueueFull);
    s.rejected_source_not_allowed = reason(Reason::SourceNotAllowed);
    s.rejected_control_not_allowed = reason(Reason::ControlNotAllowed);
    s.imu_rejected = by_kind[static_cast<size_t>(Kind::Imu)];
    s.dgps_rejected = by_kind[static_cast<size_t>(Kind::Dgps)];
    s.mission_rejected = by_kind[static_cast<size_t>(Kind::Mission)];
    s.missing_by_seq = missing_by_seq.load();
    s.imu_time_gaps = imu_time_gaps.load();
    s.missions_opened = missions_opened.load();
    s.missions_closed = missions_closed.load();
    s.missions_aborted = missions_aborted.load();
    s.jobs_queued = jobs_queued.load();
    return s;
}

} // namespace geotraj::recorder
