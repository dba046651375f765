#include "client/formats/imu_text.hpp"

#include "client/formats/file_time.hpp"
#include "client/formats/numeric_text.hpp"

namespace geotraj::client {

std::vector<nav::ImuSample> read_imu_text(const std::string &path, std::optional<int> gps_week) {
    const std::vector<TextRow> rows = read_numeric_rows(path, {7});
    if (rows.size() < 2) {
        throw std::runtime_error(path + ": only one IMU row; the sample interval needs at least two");
    }
    std::vector<nav::ImuSample> imu;
    imu.reserve(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::vector<double> &v = rows[i].values;
        nav::ImuSample s;
        s.utime = file_time_to_utime(gps_week, v[0]);
        if (i > 0 && s.utime <= imu.back().utime) {
            throw line_error(path, rows[i].line_no,
                             "time " + format_number(v[0]) + " does not increase (previous " +
                                 format_number(rows[i - 1].values[0]) + ")");
        }
        s.dtheta_b = {v[1], v[2], v[3]};
        s.dvel_b = {v[4], v[5], v[6]};
        if (i > 0) {
            s.dt_s = nav::utime_to_s(s.utime - imu.back().utime);
        }
        imu.push_back(s);
    }
    imu.front().dt_s = imu[1].dt_s;
    return imu;
}

} // namespace geotraj::client
