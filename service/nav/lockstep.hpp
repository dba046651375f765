// Many copies of one strapdown mechanization advanced in lockstep by the same raw samples,
// copy k corrected with its own sensor errors: the inner loop of the numerical design matrix
// (paper §3.2: perturb one unknown at a time, re-run the mechanization, difference).
//
// The copies are held four by four, each state element of four copies in one packet, so that
// a two-sample step (mechanization.hpp) advances four copies in the CPU's vector lanes (the
// last packet is padded with copies of copy 0). Copy k follows the arithmetic of
// mechanize(InsState&, raw, errors[k]) but for the earth terms, which every copy expands to
// first order about the nominal copy's (copy 0) instead of evaluating them: the copies of the
// design matrix stay within metres of it, where the neglected second-order terms are below
// 1e-12 of the values; a copy more than about 60 m (1e-5 rad of latitude) or 100 m in height
// away evaluates its own. Checked against separate steps by tests/nav/lockstep_test.cpp. The
// PaperSimpson scheme steps each copy on its own.
#pragma once

#include "service/nav/imu_errors.hpp"
#include "service/nav/imu_sample.hpp"
#include "service/nav/mechanization.hpp"
#include "service/nav/nav_state.hpp"

#include <Eigen/Core>

#include <array>
#include <span>
#include <vector>

namespace geotraj::nav {

class LockstepCopies {
public:
    // One copy per initial state (all at the time of the first), copy k corrected with
    // errors[k] (as many as states).
    LockstepCopies(std::span<const NavState> initial, std::span<const ImuErrors> errors,
                   Scheme scheme = Scheme::TwoSample);

    // Advances every copy by one raw sample.
    void advance(const ImuSample &raw);

    std::size_t size() const { return size_; }
    // Copy k at the end of the last sample, and one sample earlier (before the first sample:
    // the initial state).
    NavState state(std::size_t k) const;
    NavState previous(std::size_t k) const;

    // The copies' storage, four to a packet (public for the step's functions in lockstep.cpp).
    using Pack = Eigen::Array4d; // one value of four copies
    struct Pack3 {
        Pack x, y, z;
    };
    // The navigation state of four copies (nav_state.hpp), by component.
    struct PackState {
        Pack lat, lon, h;    // rad, rad, m
        Pack3 vel_n;         // NED, m/s
        Pack qw, qx, qy, qz; // q_bn
    };
    // The sensor errors of four copies (imu_errors.hpp).
    struct PackErrors {
        Pack3 accel_bias_mps2, gyro_bias_radps, accel_scale, gyro_scale;
        std::array<std::array<Pack, 6>, 3> gyro_g_sens; // row: gyro axis (imu_errors.hpp)
        bool has_g_sens = false;                        // any of them nonzero
    };
    // Four copies: their state now and one sample earlier, the corrected increments of the
    // last sample (coning, sculling) and their sensor errors.
    struct Chunk {
        PackState now, prev;
        Pack3 prev_dtheta_b, prev_dvel_b;
        PackErrors errors;
    };

private:
    NavState state_of(const PackState &x, int64_t utime, std::size_t k) const;

    std::size_t size_ = 0;
    Scheme scheme_;
    std::vector<ImuErrors> errors_; // the PaperSimpson scheme
    std::vector<InsState> single_;  // the PaperSimpson scheme: each copy on its own
    std::vector<Chunk> chunks_;
    int64_t utime_ = 0, prev_utime_ = 0;
    int samples_ = 0;
};

} // namespace geotraj::nav
