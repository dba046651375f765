#include "tests/adjust/scenario.hpp"

#include "service/adjust/unknowns.hpp"
#include "service/nav/attitude.hpp"

#include <cmath>
#include <cstdio>

namespace geotraj::test {

adjust::AdjustInput Flight::input() const {
    adjust::AdjustInput in;
    in.imu = imu.samples;
    in.dgps = dgps.fixes;
    return in;
}

sim::FlightPlan survey_plan(double duration_s, int lines) {
    sim::FlightPlan p;
    p.lines = lines;
    p.duration_s = duration_s;
    // lines long enough that `lines` of them with their turns fill the duration
    const double turn_s = 70.0;
    p.line_length_m = std::max(2000.0, (duration_s - turn_s * (lines - 1)) / lines * p.speed_mps);
    return p;
}

Flight simulate_flight(const sim::FlightPlan &plan, const sim::ImuSimConfig &imu, const sim::DgpsSimConfig &dgps) {
    Flight f{sim::ReferenceTrajectory(plan), imu, {}, {}};
    f.imu = sim::simulate_imu(f.traj, imu);
    sim::DgpsSimConfig d = dgps;
    d.imu_rate_hz = imu.rate_hz;
    d.t0_utime = imu.t0_utime;
    f.dgps = sim::simulate_dgps(f.traj, d);
    return f;
}

Accuracy accuracy(const adjust::AdjustResult &result, const Flight &flight, int stride) {
    Accuracy a;
    Eigen::Vector3d sp = Eigen::Vector3d::Zero(), sv = Eigen::Vector3d::Zero(), sa = Eigen::Vector3d::Zero();
    double snorm = 0.0;
    int nnorm = 0;
    const auto &traj = result.trajectory;
    for (std::size_t i = 0; i < traj.size(); i += static_cast<std::size_t>(stride)) {
        const auto &e = traj[i];
        const double t = static_cast<double>(e.state.utime - flight.imu_config.t0_utime) * 1e-6;
        const nav::NavState truth = sim::truth_state(flight.traj, t, flight.imu_config.t0_utime);
        const Eigen::Vector3d dp = adjust::position_difference_ned(e.state.pos, truth.pos);
        const Eigen::Vector3d dv = e.state.vel_n - truth.vel_n;
        const nav::Euler ee = nav::quat_to_euler(e.state.q_bn), et = nav::quat_to_euler(truth.q_bn);
        const Eigen::Vector3d drpy(nav::wrap_pi(ee.roll_rad - et.roll_rad), ee.pitch_rad - et.pitch_rad,
                                   nav::wrap_pi(ee.yaw_rad - et.yaw_rad));
        sp += dp.cwiseAbs2();
        sv += dv.cwiseAbs2();
        sa += drpy.cwiseAbs2();
        a.pos_max_m = std::max(a.pos_max_m, dp.norm());
        for (int k = 0; k < 3; ++k) {
            const double std_p = e.std_pos_ned_m[k], std_v = e.std_vel_ned_mps[k], std_a = e.std_rpy_rad[k];
            if (std_p > 0.0 && std_v > 0.0 && std_a > 0.0) {
                snorm += std::pow(dp[k] / std_p, 2) + std::pow(dv[k] / std_v, 2) + std::pow(drpy[k] / std_a, 2);
                nnorm += 3;
            }
        }
        ++a.epochs;
    }
    const double n = std::max(a.epochs, 1);
    a.pos_rms_ned_m = (sp / n).cwiseSqrt();
    a.vel_rms_ned_mps = (sv / n).cwiseSqrt();
    a.rpy_rms_deg = (sa / n).cwiseSqrt() * 180.0 / M_PI;
    a.pos_rms_m = std::sqrt(sp.sum() / n);
    a.vel_rms_mps = std::sqrt(sv.sum() / n);
    a.normalized_rms = nnorm > 0 ? std::sqrt(snorm / nnorm) : 0.0;
    return a;
}

std::string describe(const Accuracy &a) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "pos RMS N/E/D %.4f %.4f %.4f m (3D %.4f, max %.4f), vel RMS %.5f m/s, roll/pitch/yaw RMS "
                  "%.5f %.5f %.5f deg, RMS(err/std) %.2f over %d epochs",
                  a.pos_rms_ned_m.x(), a.pos_rms_ned_m.y(), a.pos_rms_ned_m.z(), a.pos_rms_m, a.pos_max_m,
                  a.vel_rms_mps, a.rpy_rms_deg.x(), a.rpy_rms_deg.y(), a.rpy_rms_deg.z(), a.normalized_rms, a.epochs);
    return buf;
}

} // namespace geotraj::test
