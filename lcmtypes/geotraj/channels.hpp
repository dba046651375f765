// Default LCM channel names; the table in lcmtypes/channels.md documents them.
#pragma once

namespace geotraj::channels {

inline constexpr const char *kImu = "GEOTRAJ_IMU";
inline constexpr const char *kDgps = "GEOTRAJ_DGPS";
inline constexpr const char *kMission = "GEOTRAJ_MISSION";
inline constexpr const char *kTrajectory = "GEOTRAJ_TRAJECTORY";
inline constexpr const char *kSolution = "GEOTRAJ_SOLUTION";
inline constexpr const char *kStatus = "GEOTRAJ_STATUS";

} // namespace geotraj::channels
