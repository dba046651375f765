#include "client/report/input_figures.hpp"

#include <cstdio>

namespace geotraj::client {

adjust::InputFigures input_figures(const storage::SolutionInputRow &row) {
    adjust::InputFigures f;
    f.imu_gaps_bridged = row.imu_gaps_bridged;
    f.imu_gap_breaks = row.imu_gap_breaks;
    f.imu_gap_longest_s = row.imu_gap_longest_s;
    f.imu_gap_total_s = row.imu_gap_total_s;
    f.imu_clock_ppm = row.imu_clock_ppm;
    f.imu_clock_corrected = row.imu_clock_corrected;
    f.dgps_fixed = row.dgps_fixed;
    f.dgps_float = row.dgps_float;
    f.dgps_code = row.dgps_code;
    f.dgps_single = row.dgps_single;
    f.dgps_no_position = row.dgps_no_position;
    f.dgps_outside_imu = row.dgps_outside_imu;
    return f;
}

std::vector<std::string> input_figure_lines(const adjust::InputFigures &f) {
    char buf[320];
    std::vector<std::string> lines;
    if (f.imu_gaps_bridged + f.imu_gap_breaks == 0) {
        lines.emplace_back("IMU gaps: none");
    } else {
        std::snprintf(buf, sizeof buf,
                      "IMU gaps: %lld bridged, %lld too long to bridge (a new arc after each); longest %.3f s, "
                      "%.3f s in all",
                      static_cast<long long>(f.imu_gaps_bridged), static_cast<long long>(f.imu_gap_breaks),
                      f.imu_gap_longest_s, f.imu_gap_total_s);
        lines.emplace_back(buf);
    }
    std::snprintf(buf, sizeof buf, "IMU clock: sample intervals differ from the time stamps by %+.1f ppm%s",
                  f.imu_clock_ppm, f.imu_clock_corrected ? " (rescaled to the time stamps)" : "");
    lines.emplace_back(buf);
    std::snprintf(
        buf, sizeof buf,
        "DGPS fixes used: %lld fixed, %lld float, %lld code-differential, %lld single; not used: %lld without a "
        "position, %lld outside the IMU data",
        static_cast<long long>(f.dgps_fixed), static_cast<long long>(f.dgps_float), static_cast<long long>(f.dgps_code),
        static_cast<long long>(f.dgps_single), static_cast<long long>(f.dgps_no_position),
        static_cast<long long>(f.dgps_outside_imu));
    lines.emplace_back(buf);
    return lines;
}

nlohmann::ordered_json input_figures_json(const adjust::InputFigures &f) {
    nlohmann::ordered_json j;
    j["imu_gaps"] = {{"bridged", f.imu_gaps_bridged},
                     {"breaks", f.imu_gap_breaks},
                     {"longest_s", f.imu_gap_longest_s},
                     {"total_s", f.imu_gap_total_s}};
    j["imu_clock"] = {{"ppm", f.imu_clock_ppm}, {"rescaled", f.imu_clock_corrected}};
    j["dgps_fixes"] = {{"fixed", f.dgps_fixed},
                       {"float", f.dgps_float},
                       {"dgps", f.dgps_code},
                       {"single", f.dgps_single},
                       {"no_position", f.dgps_no_position},
                       {"outside_imu", f.dgps_outside_imu}};
    return j;
}

} // namespace geotraj::client
