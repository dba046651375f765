#include "client/commands/imu_format_option.hpp"

#include <stdexcept>

namespace geotraj::client {

void add_imu_format_options(CLI::App &sub, ImuFormatOptions &o, const std::string &imu_path) {
    sub.add_option("--imu-format", o.quantity,
                   "What the IMU file holds: increments (dtheta rad, dvel m/s over the interval ending at the row's "
                   "time; KF-GINS) or rates (angular rate and specific force at the row's time, integrated by the "
                   "trapezoid)")
        ->check(CLI::IsMember({"increments", "rates"}));
    sub.add_option("--imu-units", o.units,
                   "Units of rates: ACCEL,GYRO with ACCEL m/s2 or g (9.80665 m/s^2) and GYRO rad/s or deg/s (default "
                   "m/s2,rad/s)");
    sub.add_option(
        "--imu-columns", o.columns,
        "What each IMU column holds: sow (GPS seconds of week) or tick_ms (a logger's millisecond ticks, "
        "placed by an RTKLIB time tag), gx gy gz, ax ay az, - to ignore one (default sow,gx,gy,gz,ax,ay,az)");
    sub.add_option("--imu-tag", o.tag_path,
                   "RTKLIB time tag of a tick_ms column (default: the IMU file's path + .tag)");
    sub.add_option("--imu-time-fit", o.time_fit,
                   "Put the IMU sample times on least-squares lines: auto (when stale reads show the times are a "
                   "logger's poll times), line, none")
        ->check(CLI::IsMember({"auto", "line", "none"}));
    sub.parse_complete_callback([&o, &imu_path] {
        try {
            o.format = make_imu_text_format(imu_path, o.quantity, o.units, o.columns, o.tag_path, o.time_fit);
        } catch (const std::runtime_error &e) {
            throw CLI::ValidationError(e.what());
        }
    });
}

} // namespace geotraj::client
