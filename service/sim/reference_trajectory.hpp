// The exact reference (truth) trajectory of a FlightPlan: position, velocity, acceleration,
// attitude, and the inertial angular rate and specific force an ideal strapdown IMU senses,
// all in closed form (or quadrature to rounding level) at any instant.
//
// Construction: the planar path (flight_path.hpp) in metres north/east of the start is
// mapped to geodetic coordinates with the radii at the start,
//   lat = lat0 + n/(M0 + h0),  lon = lon0 + e/((N0 + h0) cos lat0),  h = h0;
// the true velocity is then v^n = (latdot (M + h), londot (N + h) cos lat, -hdot) with M, N at
// the current latitude (Groves 2013 eq. 2.111), so it differs from the planar speed by the
// ellipsoid's curvature change (< 1e-3 m/s on a 10 km line), and truth stays exact.
// Attitude: yaw = planar heading psi, pitch = 0, roll = atan(V psidot / g0) (coordinated turn).
// Frames: n = NED, b = FRD; C_bn = Rz(yaw) Ry(pitch) Rx(roll).
#pragma once

#include "service/nav/attitude.hpp"
#include "service/nav/earth.hpp"
#include "service/nav/nav_state.hpp"
#include "service/sim/flight_path.hpp"
#include "service/sim/flight_plan.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>

namespace geotraj::sim {

struct TrueState {
    double t_s = 0.0;                                           // time from the flight start, s
    nav::Geodetic pos;                                          // IMU centre, WGS84
    Eigen::Vector3d vel_n = Eigen::Vector3d::Zero();            // velocity w.r.t. the earth, NED, m/s
    Eigen::Vector3d accel_n = Eigen::Vector3d::Zero();          // d(vel_n)/dt, m/s^2
    nav::Euler euler;                                           // roll, pitch, yaw (yaw wrapped to (-pi, pi])
    Eigen::Vector3d euler_rate_radps = Eigen::Vector3d::Zero(); // (rolldot, pitchdot, yawdot)
    Eigen::Quaterniond q_bn = Eigen::Quaterniond::Identity();   // attitude, body -> NED
    Eigen::Matrix3d C_bn = Eigen::Matrix3d::Identity();         // the same as a DCM
    Eigen::Vector3d w_nb_b = Eigen::Vector3d::Zero();           // body rate w.r.t. n, FRD, rad/s
    Eigen::Vector3d w_ib_b = Eigen::Vector3d::Zero();           // inertial angular rate (gyro truth), rad/s
    Eigen::Vector3d f_b = Eigen::Vector3d::Zero();              // specific force (accelerometer truth), m/s^2
    Eigen::Vector2d ne_m = Eigen::Vector2d::Zero();             // planar position north/east of the start, m
    double heading_rad = 0.0;                                   // planar heading psi, unwrapped
    double speed_mps = 0.0;                                     // planar speed V
};

// What a strapdown IMU senses at one instant.
struct ImuRates {
    Eigen::Vector3d w_ib_b = Eigen::Vector3d::Zero(); // rad/s, FRD
    Eigen::Vector3d f_b = Eigen::Vector3d::Zero();    // m/s^2, FRD
};

class ReferenceTrajectory {
public:
    // Validates the plan and builds the path; throws std::invalid_argument.
    explicit ReferenceTrajectory(const FlightPlan &plan);

    // The state at t_s in [0, end_s()]; throws std::out_of_range outside.
    TrueState at(double t_s) const;
    // Only the IMU truth at t_s (cheaper than at(); same values).
    ImuRates rates_at(double t_s) const;
    // The same at tau_s after the start of one of path().segments (more precise in time).
    ImuRates rates_on(const FlightSegment &seg, double tau_s) const;

    double end_s() const { return path_.end_s; }
    const FlightPlan &plan() const { return plan_; }
    const FlightPath &path() const { return path_; }

private:
    TrueState evaluate(const FlightSegment &seg, double tau_s, bool full) const;

    FlightPlan plan_;
    FlightPath path_;
    double M0h_m_ = 0.0;    // M(lat0) + h0
    double N0hcos_m_ = 0.0; // (N(lat0) + h0) cos lat0
};

// The truth as a NavState, utime = t0_utime + round(t_s * 1e6).
nav::NavState truth_state(const ReferenceTrajectory &traj, double t_s, int64_t t0_utime);

} // namespace geotraj::sim
