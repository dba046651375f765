#include "service/nav/imu_errors.hpp"

#include <array>
#include <stdexcept>

namespace geotraj::nav {

namespace {

constexpr std::array<const char *, 3> kAxes = {"x", "y", "z"};

// The g-sensitive regressors of eq. 17 for a specific force a (m/s^2):
// (a1, a2, a3, a1 a3, a1 a2, a2 a3).
Eigen::Matrix<double, 6, 1> g_regressors(const Eigen::Vector3d &a) {
    Eigen::Matrix<double, 6, 1> r;
    r << a.x(), a.y(), a.z(), a.x() * a.z(), a.x() * a.y(), a.y() * a.z();
    return r;
}

} // namespace

int imu_error_count(ImuErrorSet set) {
    switch (set) {
    case ImuErrorSet::None:
        return 0;
    case ImuErrorSet::Bias:
        return 6;
    case ImuErrorSet::BiasScale:
        return 12;
    case ImuErrorSet::Full:
        return 30;
    }
    throw std::invalid_argument("unknown ImuErrorSet");
}

std::vector<std::string> imu_error_names(ImuErrorSet set) {
    std::vector<std::string> names;
    const int n = imu_error_count(set);
    for (int i = 0; i < n; ++i) {
        const int axis = i % 3;
        if (i < 3) {
            names.push_back(std::string("accel_bias_") + kAxes[axis]);
        } else if (i < 6) {
            names.push_back(std::string("gyro_bias_") + kAxes[axis]);
        } else if (i < 9) {
            names.push_back(std::string("accel_scale_") + kAxes[axis]);
        } else if (i < 12) {
            names.push_back(std::string("gyro_scale_") + kAxes[axis]);
        } else {
            // 12 + 6*gyro_axis + term
            const int k = i - 12;
            names.push_back("gyro_g_c" + std::to_string(k % 6 + 1) + "_" + kAxes[k / 6]);
        }
    }
    return names;
}

std::string imu_error_unit(int index) {
    if (index < 3) {
        return "m/s^2";
    }
    if (index < 6) {
        return "rad/s";
    }
    if (index < 12) {
        return "1";
    }
    return (index - 12) % 6 < 3 ? "rad/s/(m/s^2)" : "rad/s/(m/s^2)^2";
}

double imu_error_param(const ImuErrors &e, int index) {
    if (index < 0 || index >= 30) {
        throw std::out_of_range("IMU error parameter index " + std::to_string(index));
    }
    if (index < 3) {
        return e.accel_bias_mps2[index];
    }
    if (index < 6) {
        return e.gyro_bias_radps[index - 3];
    }
    if (index < 9) {
        return e.accel_scale[index - 6];
    }
    if (index < 12) {
        return e.gyro_scale[index - 9];
    }
    const int k = index - 12;
    return e.gyro_g_sens(k / 6, k % 6);
}

void set_imu_error_param(ImuErrors &e, int index, double value) {
    if (index < 0 || index >= 30) {
        throw std::out_of_range("IMU error parameter index " + std::to_string(index));
    }
    if (index < 3) {
        e.accel_bias_mps2[index] = value;
    } else if (index < 6) {
        e.gyro_bias_radps[index - 3] = value;
    } else if (index < 9) {
        e.accel_scale[index - 6] = value;
    } else if (index < 12) {
        e.gyro_scale[index - 9] = value;
    } else {
        const int k = index - 12;
        e.gyro_g_sens(k / 6, k % 6) = value;
    }
}

ImuSample apply_imu_errors(const ImuSample &truth, const ImuErrors &e) {
    ImuSample raw = truth;
    const double dt = truth.dt_s;
    // eq. 15 integrated over dt: delta a = B + kappa_A a
    raw.dvel_b = truth.dvel_b + e.accel_scale.cwiseProduct(truth.dvel_b) + e.accel_bias_mps2 * dt;
    // eq. 16-17 integrated over dt: delta w = D0 + c(a) + kappa_G w
    Eigen::Vector3d drift = e.gyro_bias_radps;
    if (dt > 0.0) {
        drift += e.gyro_g_sens * g_regressors(truth.dvel_b / dt);
    }
    raw.dtheta_b = truth.dtheta_b + e.gyro_scale.cwiseProduct(truth.dtheta_b) + drift * dt;
    return raw;
}

ImuSample remove_imu_errors(const ImuSample &raw, const ImuErrors &e) {
    ImuSample out = raw;
    const double dt = raw.dt_s;
    out.dvel_b = (raw.dvel_b - e.accel_bias_mps2 * dt).cwiseQuotient(Eigen::Vector3d::Ones() + e.accel_scale);
    Eigen::Vector3d drift = e.gyro_bias_radps;
    if (dt > 0.0) {
        // the g-sensitive drift depends on the true specific force, recovered just above
        drift += e.gyro_g_sens * g_regressors(out.dvel_b / dt);
    }
    out.dtheta_b = (raw.dtheta_b - drift * dt).cwiseQuotient(Eigen::Vector3d::Ones() + e.gyro_scale);
    return out;
}

} // namespace geotraj::nav
