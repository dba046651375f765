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
// Measured on noise-free simulated data, started from the true state (the tests
// tests/nav/mechanization_test.cpp and mechanization_flight_test.cpp print these):
//   10-minute survey flight, two 180-deg turns, 200 Hz (this project's simulator), max error:
//     TwoSample     pos 1.0e-5 m, vel 1.3e-8 m/s, att 1.9e-11 rad
//     PaperSimpson  pos 4.0e-2 m, vel 1.4e-4 m/s, att 5.5e-8 rad (first order in dt: the earth
//                   terms held at i-2 over two intervals; 9 cm at 100 Hz, 9 mm at 1 kHz)
//   stationary, 1 h at 100 Hz: TwoSample 3.3e-5 m, PaperSimpson 1.3e-6 m, both 2e-13 rad
//   gnss-ins-sim dev-southern-ew, 508 s at 100 Hz (a third-party simulator whose own
//   discretization leaves 0.254 m): TwoSample 0.256 m at the end (as the data set's
//   independent mechanization), PaperSimpson 0.212 m; attitude 2.8e-5 / 2.2e-5 deg
// so TwoSample is the default.
#pragma once

#include "service/nav/imu_errors.hpp"
#include "service/nav/imu_sample.hpp"
#include "service/nav/nav_state.hpp"

#include <span>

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

// Advances many states in lockstep by the same raw sample, copy k corrected with errors[k]
// (errors.size() == states.size()). The raw sample is read once, not copied per state;
// this is the inner loop of the numerical design matrix (paper §3.2). Copies that share
// copy k-1's errors share its corrected increments; copies within ~60 m of copy 0 expand the
// earth terms (gravity, earth and transport rate) about copy 0's instead of evaluating them,
// which agrees with separate steps to ~1e-12 relative.
void mechanize_lockstep(std::span<InsState> states, std::span<const ImuErrors> errors, const ImuSample &raw,
                        Scheme scheme = Scheme::TwoSample);

} // namespace geotraj::nav
