#include "service/adjust/imu_mounting.hpp"

#include "service/nav/attitude.hpp"

#include <Eigen/LU>

#include <stdexcept>

namespace geotraj::adjust {

namespace {

constexpr const char *kAxesForm = "expected three signed sensor axes for body forward, right, down, such as -y,-x,-z";

} // namespace

Eigen::Matrix3d sensor_to_body(const ImuMounting &m) {
    // Groves's Euler_to_CTM(roll, pitch, yaw) = C_n^b of an attitude = (Rz Ry Rx)^T
    const Eigen::Matrix3d C_euler = nav::euler_to_dcm({m.euler_rad.x(), m.euler_rad.y(), m.euler_rad.z()}).transpose();
    return C_euler * m.axes_sb;
}

bool is_identity(const ImuMounting &m) {
    return m.axes_sb == Eigen::Matrix3d::Identity() && m.euler_rad == Eigen::Vector3d::Zero();
}

Eigen::Matrix3d parse_imu_axes(std::string_view text) {
    Eigen::Matrix3d axes = Eigen::Matrix3d::Zero();
    int used[3] = {0, 0, 0};
    std::size_t start = 0;
    for (int row = 0; row < 3; ++row) {
        const std::size_t comma = text.find(',', start);
        if ((row < 2) != (comma != std::string_view::npos)) {
            throw std::invalid_argument(kAxesForm);
        }
        std::string_view item = text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
        while (!item.empty() && item.front() == ' ') {
            item.remove_prefix(1);
        }
        while (!item.empty() && item.back() == ' ') {
            item.remove_suffix(1);
        }
        double sign = 1.0;
        if (!item.empty() && (item.front() == '-' || item.front() == '+')) {
            sign = item.front() == '-' ? -1.0 : 1.0;
            item.remove_prefix(1);
        }
        if (item.size() != 1 || item[0] < 'x' || item[0] > 'z') {
            throw std::invalid_argument(kAxesForm);
        }
        const int axis = item[0] - 'x';
        if (used[axis]++ > 0) {
            throw std::invalid_argument(std::string("sensor axis ") + item[0] +
                                        " is given twice; each of x, y, z must be given once");
        }
        axes(row, axis) = sign;
        start = comma + 1;
    }
    if (axes.determinant() < 0.0) {
        throw std::invalid_argument("a mirror image (determinant -1), not a rotation: the axes would make a "
                                    "left-handed frame; flip the sign of one axis");
    }
    return axes;
}

std::string format_imu_axes(const Eigen::Matrix3d &axes_sb) {
    std::string s;
    for (int row = 0; row < 3; ++row) {
        for (int axis = 0; axis < 3; ++axis) {
            if (axes_sb(row, axis) != 0.0) {
                if (row > 0) {
                    s.push_back(',');
                }
                if (axes_sb(row, axis) < 0.0) {
                    s.push_back('-');
                }
                s.push_back(static_cast<char>('x' + axis));
            }
        }
    }
    return s;
}

void mount_imu(std::vector<nav::ImuSample> &imu, const ImuMounting &m) {
    if (is_identity(m)) {
        return;
    }
    const Eigen::Matrix3d C_sb = sensor_to_body(m);
    for (nav::ImuSample &s : imu) {
        s.dtheta_b = C_sb * s.dtheta_b;
        s.dvel_b = C_sb * s.dvel_b;
    }
}

} // namespace geotraj::adjust
