#include "client/formats/truth_nav.hpp"

#include "client/formats/file_time.hpp"
#include "client/formats/numeric_text.hpp"
#include "service/nav/attitude.hpp"

#include <cmath>

namespace geotraj::client {

namespace {
constexpr double kDeg = M_PI / 180.0;
} // namespace

std::vector<nav::NavState> read_truth_nav(const std::string &path, std::optional<int> gps_week) {
    const TextRows rows = read_numeric_rows(path, {10, 11});
    std::vector<nav::NavState> truth;
    truth.reserve(rows.size());
    FileClock clock(path, gps_week);
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::span<const double> row = rows[i].values;
        const int line_no = rows[i].line_no;
        const std::size_t c = row.size() == 11 ? 1 : 0; // column of the time
        std::optional<int> week = c == 0 ? gps_week : std::nullopt;
        if (c == 1 && gps_week) {
            if (row[0] != std::floor(row[0]) || row[0] < 0.0 || row[0] > 1e5) {
                throw line_error(path, line_no, "GPS week " + format_number(row[0]) + " is not a week number");
            }
            week = static_cast<int>(row[0]);
        }
        nav::NavState x;
        x.utime = c == 1 && week ? file_utime(path, line_no, *week, row[c]) : clock.utime(row[c], line_no);
        if (i > 0 && x.utime <= truth.back().utime) {
            throw line_error(path, line_no,
                             "time " + format_number(row[c]) + " does not increase (previous " +
                                 format_number(rows[i - 1].values[c]) + ")");
        }
        if (std::abs(row[c + 1]) > 90.0) {
            throw line_error(path, line_no, "latitude " + format_number(row[c + 1]) + " deg is outside [-90, 90]");
        }
        x.pos = {row[c + 1] * kDeg, row[c + 2] * kDeg, row[c + 3]};
        x.vel_n = {row[c + 4], row[c + 5], row[c + 6]};
        x.q_bn = nav::euler_to_quat({row[c + 7] * kDeg, row[c + 8] * kDeg, row[c + 9] * kDeg});
        truth.push_back(x);
    }
    return truth;
}

} // namespace geotraj::client
