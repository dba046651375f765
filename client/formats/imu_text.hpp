// The KF-GINS IMU text file: GPS seconds of week, dtheta x y z (rad), dvel x y z (m/s), body
// front-right-down; each row is the increment over the interval ending at its time.
#pragma once

#include "service/nav/imu_sample.hpp"

#include <optional>
#include <string>
#include <vector>

namespace geotraj::client {

// The samples of an IMU file; dt is the difference to the previous row's time (the first row
// takes the second row's). Throws std::runtime_error naming the file and line of a bad row.
std::vector<nav::ImuSample> read_imu_text(const std::string &path, std::optional<int> gps_week);

} // namespace geotraj::client
