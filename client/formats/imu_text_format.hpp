// How an IMU text file is laid out (the --imu-format, --imu-units, --imu-columns, --imu-tag and
// --imu-time-fit options of `geotraj adjust` and `geotraj import`):
//   quantity  increments (the KF-GINS file: angle increments rad, velocity increments m/s over
//             the interval ending at the row's time) or rates (angular rate and specific force
//             at the row's time, in the given units; integrated to increments by the reader,
//             client/formats/imu_rates.hpp);
//   units     of rates: ACCEL,GYRO with ACCEL m/s2 or g (standard gravity 9.80665 m/s^2, CGPM
//             1901) and GYRO rad/s or deg/s; increments are rad and m/s;
//   columns   what each column holds: sow (GPS seconds of week) or tick_ms (a logger's
//             millisecond counter, placed in time by an RTKLIB time tag,
//             client/formats/rtklib_tag.hpp), gx gy gz (angular rate or angle increment), ax ay
//             az (specific force or velocity increment), "-" for a column to ignore; the
//             default is the KF-GINS order sow,gx,gy,gz,ax,ay,az;
//   tag       the time tag of a tick_ms column: FILE.tag beside the IMU file unless given;
//   time fit  auto, line or none: whether the times of the samples are put on a line fitted
//             through them (client/formats/polled_samples.hpp); auto fits when stale reads show
//             the times are a logger's poll times.
// The axes are the sensor's; the engine turns them into the body frame with the engine
// settings imu_axes / imu_mounting_deg (service/adjust/imu_mounting.hpp).
#pragma once

#include <array>
#include <string>

namespace geotraj::client {

enum class ImuQuantity { Increments, Rates };
enum class TimeFit { Auto, Line, None };

struct ImuColumns {
    std::size_t count = 7;                     // columns in a row
    std::size_t time = 0;                      // the time's column
    bool tick_ms = false;                      // the time is a logger's millisecond tick, not seconds of week
    std::array<std::size_t, 3> gyro{1, 2, 3};  // x, y, z
    std::array<std::size_t, 3> accel{4, 5, 6}; // x, y, z
};

struct ImuTextFormat {
    ImuQuantity quantity = ImuQuantity::Increments;
    double accel_to_si = 1.0; // m/s^2 per unit of the file's specific force (rates)
    double gyro_to_si = 1.0;  // rad/s per unit of the file's angular rate (rates)
    std::string units = "m/s2,rad/s";
    ImuColumns columns;
    std::string tag_path; // the RTKLIB time tag of a tick_ms column
    TimeFit time_fit = TimeFit::Auto;
};

// The standard acceleration of gravity (CGPM 1901, ISO 80000-3), m/s^2 per g.
inline constexpr double kStandardGravity_mps2 = 9.80665;

// The option values. Each throws std::runtime_error with one sentence naming the option.
ImuQuantity parse_imu_quantity(const std::string &text);              // "increments" | "rates"
void parse_imu_units(const std::string &text, ImuTextFormat &format); // "g,deg/s", "m/s2,rad/s", ...
ImuColumns parse_imu_columns(const std::string &text);                // "ax,ay,az,gx,gy,gz,tick_ms", ...
TimeFit parse_imu_time_fit(const std::string &text);                  // "auto" | "line" | "none"

// The format of the options as given: `units` empty for the default, `tag_path` empty for
// FILE.tag beside `imu_path` when the columns have a tick. Throws std::runtime_error for
// options that do not go together (units with increments, a tag without a tick_ms column).
ImuTextFormat make_imu_text_format(const std::string &imu_path, const std::string &quantity, const std::string &units,
                                   const std::string &columns, const std::string &tag_path,
                                   const std::string &time_fit);

} // namespace geotraj::client
