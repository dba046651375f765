// Messages to storage rows: degrees in the messages become radians in storage.
#pragma once

#include "storage/samples.hpp"

#include <geotraj/dgps_t.hpp>
#include <geotraj/imu_t.hpp>

#include <cstdint>

namespace geotraj::recorder {

storage::ImuRow to_row(const geotraj::imu_t &msg, int64_t mission_id);
storage::DgpsRow to_row(const geotraj::dgps_t &msg, int64_t mission_id);

} // namespace geotraj::recorder
