// IMU rates (angular rate, specific force at the sample's time) turned into the increments the
// engine integrates: the integral of each over the interval ending at the sample's time, by
// the trapezoidal rule (Groves 2013 ch. 5: the attitude increment alpha_ib^b and the integrated
// specific force upsilon_ib^b are the integrals of w_ib^b and f_ib^b over the interval):
//   dtheta_k = (w_(k-1) + w_k) / 2 dt_k,   dvel_k = (f_(k-1) + f_k) / 2 dt_k,
// where dt_k is the interval from the previous sample. The first sample only starts the
// integration (n samples give n - 1 increments). After a gap (samples lost, the reader's
// nominal interval instead of the time since the sample before) the increment is the sample's
// own rate times that interval, and the engine bridges the gap (service/adjust/input_check.hpp).
// The trapezoid's error over an interval is dt^3/12 times the rate's second derivative: for
// 100 Hz and a turn rate changing by 100 deg/s^2 within 0.1 s, 1e-7 rad per increment.
#pragma once

#include "service/nav/imu_sample.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace geotraj::client {

struct RateSample {
    int64_t utime = 0;
    double dt_s = 0.0;                             // the interval ending at utime (the nominal one after a gap)
    bool after_gap = false;                        // samples were lost before this one
    Eigen::Vector3d w_s = Eigen::Vector3d::Zero(); // angular rate, rad/s, sensor axes
    Eigen::Vector3d f_s = Eigen::Vector3d::Zero(); // specific force, m/s^2, sensor axes
};

std::vector<nav::ImuSample> increments_from_rates(const std::vector<RateSample> &rates);

} // namespace geotraj::client
