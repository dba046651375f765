// Strapdown inertial mechanization in the local-level n-frame (NED): the discrete solution
// of the paper's eq. (2) from angle and velocity increments (Seifert & Kleusberg §2).
//
// Two schemes are implemented:
//  * TwoSample (the default): two-sample coning and sculling corrections and a midpoint
//    evaluation of earth rate, transport rate, Coriolis and gravity (Savage 1998; Groves 2013
//    §5.5; Titterton & Weston 2004 §11.2), with the velocity-increment frame rotation kept to
//    second order so a stationary IMU stays put over hours.
//  * PaperSimpson: the paper's eq. (5)-(6) (after Jekeli 2001 §4.3): velocity by Simpson's
//    rule over two sample intervals, i-2 -> i, with the earth terms at i-2; position by the
//    midpoint (leapfrog) rule with the velocity at i-1. Attitude uses the same quaternion
//    update as TwoSample (coning-corrected body rotation, n-frame rotation from the earth
//    terms at i-1).
//
// PaperSimpson is first order in dt in a turning flight: the earth terms are held at i-2 over
// two intervals. The scheme was chosen by the error of each on noise-free data started from
// the true state, which these tests print (and bound):
//   tests/nav/mechanization_flight_test.cpp  MechanizationFlight.TenMinuteSurveyFlightPerfectImu
//                                            (this project's simulator, turns, 200 Hz)
//   tests/nav/mechanization_test.cpp         Mechanization.StationaryOneHourStaysPut (1 h at rest)
//                                            GnssInsSimFlight.PerfectImuDriftWithinBounds (a
//                                            third-party simulator; its own discretization
//                                            floor is in ../shared/data/gnss-ins-sim/dev-southern-ew/)
// TwoSample is the default: the most accurate of the two in the turning flights.
#pragma once

#include "service/nav/imu_errors.hpp"
#include "service/nav/imu_sample.hpp"
#include "service/nav/nav_state.hpp"

namespace geotraj::nav {

enum class Scheme { TwoSample, PaperSimpson };

// A navigation state together with the memory the schemes need from earlier samples.
// Start one with ins_start(); advance it only with the functions below.
struct InsState {
    NavState nav;                                            // state at the end of the last sample
    NavState nav_prev;                                       // state one sample earlier (PaperSimpson, extrapolation)
    Eigen::Vector3d prev_dtheta_b = Eigen::Vector3d::Zero(); // last corrected increments (coning, sculling)
    Eigen::Vector3d prev_dvel_b = Eigen::Vector3d::Zero();
    int samples = 0; // samples integrated so far
};

InsState ins_start(const NavState &initial);

// Advances one state by one (error-free or already corrected) sample.
void mechanize(InsState &s, const ImuSample &sample, Scheme scheme = Scheme::TwoSample);

// Removes the sensor errors `errors` from the raw sample, then advances the state.
void mechanize(InsState &s, const ImuSample &raw, const ImuErrors &errors, Scheme scheme = Scheme::TwoSample);

} // namespace geotraj::nav
