// The heartbeat message (geotraj.status_t) from the recorder's counters and the job counts.
#pragma once

#include "service/recorder/recorder_stats.hpp"
#include "storage/job.hpp"

#include <geotraj/status_t.hpp>

#include <cstdint>

namespace geotraj::recorder {

geotraj::status_t to_status(const RecorderStats &stats, const storage::JobCounts &jobs, double uptime_s, int64_t utime);

} // namespace geotraj::recorder
