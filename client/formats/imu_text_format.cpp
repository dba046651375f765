#include "client/formats/imu_text_format.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace geotraj::client {

namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<std::string> split_commas(const std::string &text) {
    std::vector<std::string> items;
    std::stringstream ss(text);
    for (std::string item; std::getline(ss, item, ',');) {
        const auto first = item.find_first_not_of(' ');
        const auto last = item.find_last_not_of(' ');
        items.push_back(first == std::string::npos ? std::string() : item.substr(first, last - first + 1));
    }
    if (!text.empty() && text.back() == ',') {
        items.emplace_back();
    }
    return items;
}

} // namespace

ImuQuantity parse_imu_quantity(const std::string &text) {
    if (text == "increments") {
        return ImuQuantity::Increments;
    }
    if (text == "rates") {
        return ImuQuantity::Rates;
    }
    throw std::runtime_error("unknown --imu-format '" + text + "': use increments or rates");
}

void parse_imu_units(const std::string &text, ImuTextFormat &format) {
    const std::vector<std::string> u = split_commas(text);
    const std::string usage = "unknown --imu-units '" + text +
                              "': expected ACCEL,GYRO with ACCEL m/s2 or g and GYRO rad/s or deg/s, such as g,deg/s";
    if (u.size() != 2) {
        throw std::runtime_error(usage);
    }
    if (u[0] == "m/s2" || u[0] == "m/s^2") {
        format.accel_to_si = 1.0;
    } else if (u[0] == "g") {
        format.accel_to_si = kStandardGravity_mps2;
    } else {
        throw std::runtime_error(usage);
    }
    if (u[1] == "rad/s") {
        format.gyro_to_si = 1.0;
    } else if (u[1] == "deg/s") {
        format.gyro_to_si = kDeg;
    } else {
        throw std::runtime_error(usage);
    }
    format.units = u[0] + "," + u[1];
}

ImuColumns parse_imu_columns(const std::string &text) {
    const std::vector<std::string> names = split_commas(text);
    const std::string usage = "--imu-columns '" + text + "': ";
    ImuColumns c;
    c.count = names.size();
    int times = 0;
    int seen[6] = {0, 0, 0, 0, 0, 0}; // gx gy gz ax ay az
    for (std::size_t i = 0; i < names.size(); ++i) {
        const std::string &n = names[i];
        if (n == "sow" || n == "tick_ms") {
            ++times;
            c.time = i;
            c.tick_ms = n == "tick_ms";
        } else if (n.size() == 2 && (n[0] == 'g' || n[0] == 'a') && n[1] >= 'x' && n[1] <= 'z') {
            const auto axis = static_cast<std::size_t>(n[1] - 'x');
            (n[0] == 'g' ? c.gyro : c.accel)[axis] = i;
            ++seen[(n[0] == 'g' ? 0 : 3) + axis];
        } else if (n != "-") {
            throw std::runtime_error(usage + "unknown column '" + n +
                                     "'; columns are sow or tick_ms, gx gy gz, ax ay az, and - for one to ignore");
        }
    }
    if (times != 1) {
        throw std::runtime_error(usage + "name exactly one time column, sow or tick_ms");
    }
    for (int k = 0; k < 6; ++k) {
        if (seen[k] != 1) {
            throw std::runtime_error(usage + "name each of gx, gy, gz, ax, ay, az once (" +
                                     std::string(k < 3 ? "g" : "a") + static_cast<char>('x' + k % 3) +
                                     (seen[k] == 0 ? " is missing)" : " is given twice)"));
        }
    }
    return c;
}

TimeFit parse_imu_time_fit(const std::string &text) {
    if (text == "auto") {
        return TimeFit::Auto;
    }
    if (text == "line") {
        return TimeFit::Line;
    }
    if (text == "none") {
        return TimeFit::None;
    }
    throw std::runtime_error("unknown --imu-time-fit '" + text + "': use auto, line or none");
}

ImuTextFormat make_imu_text_format(const std::string &imu_path, const std::string &quantity, const std::string &units,
                                   const std::string &columns, const std::string &tag_path,
                                   const std::string &time_fit) {
    ImuTextFormat f;
    f.quantity = parse_imu_quantity(quantity);
    if (!units.empty()) {
        if (f.quantity == ImuQuantity::Increments) {
            throw std::runtime_error("--imu-units applies to --imu-format rates (increments are in rad and m/s)");
        }
        parse_imu_units(units, f);
    }
    f.columns = parse_imu_columns(columns);
    if (!tag_path.empty() && !f.columns.tick_ms) {
        throw std::runtime_error("--imu-tag places a tick_ms column in time, and --imu-columns '" + columns +
                                 "' has none");
    }
    if (f.columns.tick_ms) {
        f.tag_path = tag_path.empty() ? imu_path + ".tag" : tag_path;
    }
    f.time_fit = parse_imu_time_fit(time_fit);
    return f;
}

} // namespace geotraj::client
