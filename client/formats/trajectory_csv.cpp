#include "client/formats/trajectory_csv.hpp"

#include "client/formats/decimal_text.hpp"

#include "service/nav/attitude.hpp"
#include "service/nav/time.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string_view>

namespace geotraj::client {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// Appends numbers as printf would format them ("%.Nf", "%.Ng"; decimal_text.hpp).
class RowText {
public:
    void fixed(double v, int decimals) { put(append_fixed(end(), buf_ + sizeof buf_, v, decimals)); }
    void general(double v, int digits) { put(append_general(end(), buf_ + sizeof buf_, v, digits)); }
    void integer(int64_t v) {
        const auto r = std::to_chars(end(), buf_ + sizeof buf_, v);
        put(r.ec == std::errc() ? r.ptr : nullptr);
    }
    // v as `width` digits, zeros in front (0 <= v < 10^width)
    void zero_padded(int64_t v, int width) {
        const std::size_t n = std::min(static_cast<std::size_t>(width), sizeof buf_ - n_);
        for (std::size_t i = n; i-- > 0; v /= 10) {
            buf_[n_ + i] = static_cast<char>('0' + v % 10);
        }
        n_ += n;
    }
    void text(std::string_view t) {
        const std::size_t k = std::min(t.size(), sizeof buf_ - n_);
        std::copy_n(t.data(), k, end());
        n_ += k;
    }
    void comma() { text(","); }
    std::string str() const { return std::string(buf_, n_); }

private:
    char *end() { return buf_ + n_; }
    // the end of what was appended (nullptr: no room, nothing appended)
    void put(const char *appended_end) {
        if (appended_end != nullptr) {
            n_ = static_cast<std::size_t>(appended_end - buf_);
        }
    }
    char buf_[640];
    std::size_t n_ = 0;
};

// The row with its position columns given as text.
std::string csv_row(const adjust::TrajectoryEpoch &epoch, std::string_view position, std::string_view tail) {
    const nav::NavState &x = epoch.state;
    const int64_t week = nav::gps_week_of(x.utime);
    const int64_t sow_us = x.utime - week * nav::kMicrosPerWeek; // exact, no rounding through seconds
    const nav::Euler e = nav::quat_to_euler(x.q_bn);
    double yaw_deg = e.yaw_rad * kRadToDeg;
    if (yaw_deg <= -180.0 + 5e-9) { // would print as -180.00000000
        yaw_deg += 360.0;
    }
    const Eigen::Vector3d std_rpy_deg = epoch.std_rpy_rad * kRadToDeg;
    RowText r;
    r.integer(x.utime);
    r.comma();
    r.integer(week);
    r.comma();
    r.integer(sow_us / nav::kMicrosPerSecond);
    r.text(".");
    r.zero_padded(sow_us % nav::kMicrosPerSecond, 6);
    r.comma();
    r.text(position);
    for (int i = 0; i < 3; ++i) {
        r.comma();
        r.fixed(x.vel_n[i], 6);
    }
    for (const double angle : {e.roll_rad * kRadToDeg, e.pitch_rad * kRadToDeg, yaw_deg}) {
        r.comma();
        r.fixed(angle, 8);
    }
    for (const Eigen::Vector3d *sd : {&epoch.std_pos_ned_m, &epoch.std_vel_ned_mps, &std_rpy_deg}) {
        for (int i = 0; i < 3; ++i) {
            r.comma();
            r.general((*sd)[i], 6);
        }
    }
    r.text(tail);
    return r.str();
}

// Latitude and longitude with 10 decimals and a height with 4, comma-separated.
std::string geodetic_columns(double lat_deg, double lon_deg, double h_m) {
    RowText r;
    r.fixed(lat_deg, 10);
    r.comma();
    r.fixed(lon_deg, 10);
    r.comma();
    r.fixed(h_m, 4);
    return r.str();
}

} // namespace

std::string trajectory_csv_row(const adjust::TrajectoryEpoch &epoch) {
    const nav::Geodetic &p = epoch.state.pos;
    return csv_row(epoch, geodetic_columns(p.lat_rad * kRadToDeg, p.lon_rad * kRadToDeg, p.h_m), "");
}

std::string trajectory_map_csv_row(const adjust::TrajectoryEpoch &epoch, const MapPoint &map, bool projected) {
    const nav::Geodetic &p = epoch.state.pos;
    if (!projected) {
        return csv_row(epoch, geodetic_columns(p.lat_rad * kRadToDeg, p.lon_rad * kRadToDeg, map.height_m), "");
    }
    RowText position, tail;
    position.fixed(map.easting_m, 4);
    position.comma();
    position.fixed(map.northing_m, 4);
    position.comma();
    position.fixed(map.height_m, 4);
    tail.comma();
    tail.fixed(map.convergence_rad * kRadToDeg, 9);
    tail.comma();
    tail.fixed(map.scale_factor, 10);
    return csv_row(epoch, position.str(), tail.str());
}

TrajectoryCsvWriter::TrajectoryCsvWriter(const std::string &path)
    : path_(path), part_(path + ".part"), file_(std::fopen(part_.c_str(), "w")) {
    if (file_ == nullptr ||
        std::fprintf(file_, "%.*s\n", static_cast<int>(kTrajectoryCsvHeader.size()), kTrajectoryCsvHeader.data()) < 0) {
        fail();
    }
}

TrajectoryCsvWriter::~TrajectoryCsvWriter() {
    if (file_ != nullptr) { // not closed: an error is on its way already
        std::fclose(file_);
        std::remove(part_.c_str());
    }
}

void TrajectoryCsvWriter::fail() const {
    throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
}

void TrajectoryCsvWriter::write(const adjust::TrajectoryEpoch &epoch) {
    const std::string row = trajectory_csv_row(epoch) + '\n';
    if (std::fwrite(row.data(), 1, row.size(), file_) != row.size()) {
        fail();
    }
}

void TrajectoryCsvWriter::close() {
    const bool ok = std::fflush(file_) == 0 && std::ferror(file_) == 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!ok || !closed || std::rename(part_.c_str(), path_.c_str()) != 0) {
        const int err = errno;
        std::remove(part_.c_str());
        errno = err;
        fail();
    }
}

void write_trajectory_csv(const std::string &path, const std::vector<adjust::TrajectoryEpoch> &trajectory) {
    TrajectoryCsvWriter w(path);
    for (const adjust::TrajectoryEpoch &epoch : trajectory) {
        w.write(epoch);
    }
    w.close();
}

} // namespace geotraj::client
