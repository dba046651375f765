// The KF-GINS truth `.nav` file: GPS week, seconds of week, lat, lon (deg), height (m),
// vn ve vd (m/s), roll pitch yaw (deg); also the 10-column variant without the week
// (time_s lat lon h vn ve vd roll pitch yaw), as gnss-ins-sim's truth.txt has it.
#pragma once

#include "service/nav/nav_state.hpp"

#include <optional>
#include <string>
#include <vector>

namespace geotraj::client {

// The truth states. With gps_week the 11-column file's own week column places each row;
// without it every time counts as seconds of week 0, like the IMU and GNSS files then.
// Throws std::runtime_error naming the file and line of a bad row.
std::vector<nav::NavState> read_truth_nav(const std::string &path, std::optional<int> gps_week);

} // namespace geotraj::client
