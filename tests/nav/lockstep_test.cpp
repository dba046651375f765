// The copies in lockstep (the numerical design matrix's inner loop) against the same copies
// stepped one by one with mechanize(): what the design matrix uses is each copy's difference
// to the nominal copy, and the lockstep's expansion of the earth terms must not show in it.
#include "service/nav/attitude.hpp"
#include "service/nav/lockstep.hpp"
#include "service/nav/mechanization.hpp"
#include "tests/nav/nav_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace {

using namespace geotraj::nav;
using geotraj::test::nav_error;

NavState flight_state() {
    NavState x;
    x.pos = {0.85, 0.16, 1500.0};
    x.vel_n = {50.0, 40.0, -1.0};
    x.q_bn = euler_to_quat({0.1, 0.02, 0.7});
    return x;
}

// 2000 samples of a gentle manoeuvre at 200 Hz with a fast roll of 2 rad/s in the middle (its
// rotation vectors take the trigonometric branch of rotvec_to_quat), stepped in lockstep and one
// copy at a time.
std::vector<InsState> step_both(LockstepCopies &many, const std::vector<NavState> &initial,
                                const std::vector<ImuErrors> &errors, Scheme scheme = Scheme::TwoSample) {
    std::vector<InsState> single;
    for (const NavState &x : initial) {
        single.push_back(ins_start(x));
    }
    ImuSample s;
    s.dt_s = 0.005;
    for (int i = 1; i <= 2000; ++i) {
        s.utime = i * 5000;
        const double roll = i > 900 && i < 1000 ? 0.01 : 0.0;
        s.dtheta_b = Eigen::Vector3d(1e-4 * std::sin(0.01 * i) + roll, 2e-5, 1e-4 * std::cos(0.013 * i));
        s.dvel_b = Eigen::Vector3d(0.01 * std::sin(0.02 * i), 0.002, -0.049);
        many.advance(s);
        for (std::size_t k = 0; k < single.size(); ++k) {
            mechanize(single[k], s, errors[k], scheme);
        }
    }
    return single;
}

// Copy k of the lockstep against its single steps (velocity to vel_tol), and its difference to
// copy 0 against theirs, to 1e-8 of itself.
void expect_matches(const LockstepCopies &many, const std::vector<InsState> &single, double vel_tol) {
    ASSERT_EQ(many.size(), single.size());
    const NavState m0 = many.state(0);
    for (std::size_t k = 0; k < single.size(); ++k) {
        const NavState mk = many.state(k);
        EXPECT_EQ(mk.utime, single[k].nav.utime);
        const auto e = nav_error(mk, single[k].nav);
        EXPECT_LT(e.pos_ned_m.norm(), 1e-9) << k;
        EXPECT_LT(e.vel_ned_mps.norm(), vel_tol) << k;
        EXPECT_LT(e.att_rad, 1e-13) << k;
        const auto p = nav_error(many.previous(k), single[k].nav_prev);
        EXPECT_LT(p.pos_ned_m.norm(), 1e-9) << k;
        if (k > 0) {
            const auto d_many = nav_error(mk, m0);
            const auto d_single = nav_error(single[k].nav, single[0].nav);
            EXPECT_LT((d_many.pos_ned_m - d_single.pos_ned_m).norm(), 1e-8 * d_single.pos_ned_m.norm()) << k;
        }
    }
}

TEST(Lockstep, EqualsSingleSteps) {
    const std::vector<NavState> initial(5, flight_state());
    std::vector<ImuErrors> errors(5);
    for (int k = 0; k < 5; ++k) {
        errors[k].accel_bias_mps2.x() = 1e-3 * k;
        errors[k].gyro_scale.z() = 1e-4 * k;
        errors[k].gyro_g_sens(1, 2) = 1e-6 * k;
    }
    LockstepCopies many(initial, errors);
    const std::vector<InsState> single = step_both(many, initial, errors);
    // the nominal copy evaluates its earth terms: its single steps to rounding
    const auto e0 = nav_error(many.state(0), single[0].nav);
    EXPECT_LT(e0.pos_ned_m.norm(), 1e-11);
    EXPECT_LT(e0.vel_ned_mps.norm(), 1e-12);
    expect_matches(many, single, 1e-11);
    // the copies really differ
    EXPECT_GT(std::abs(many.state(4).pos.lat_rad - many.state(0).pos.lat_rad), 1e-9);
}

// Copies with the same sensor errors and other initial states (the design matrix's initial-value
// perturbations): still the single steps.
TEST(Lockstep, SharedErrorsOtherStartsEqualSingleSteps) {
    ImuErrors e;
    e.accel_bias_mps2 = {1e-3, -2e-3, 5e-4};
    e.gyro_scale = {1e-4, 0.0, -2e-4};
    const std::vector<ImuErrors> errors(4, e);
    std::vector<NavState> initial;
    for (int k = 0; k < 4; ++k) {
        NavState x = flight_state();
        x.pos.h_m += 1.0 * k;
        x.vel_n.y() += 0.1 * k;
        x.q_bn = euler_to_quat({0.1, 0.02, 0.7 + 1e-3 * k});
        initial.push_back(x);
    }
    LockstepCopies many(initial, errors);
    const std::vector<InsState> single = step_both(many, initial, errors);
    // the initial states differ by up to 3 m and 0.3 m/s: the earth terms' expansion errs more
    expect_matches(many, single, 1e-10);
}

// A copy a kilometre above the nominal one evaluates its own earth terms: expanded, its
// gravity would miss the quadratic term of its height (3 dh^2 / a^2 gamma, 7e-7 m/s^2).
TEST(Lockstep, FarCopyEvaluatesItsOwnEarthTerms) {
    std::vector<NavState> initial(2, flight_state());
    initial[1].pos.h_m += 1000.0;
    const std::vector<ImuErrors> errors(2);
    LockstepCopies many(initial, errors);
    const std::vector<InsState> single = step_both(many, initial, errors);
    const auto e = nav_error(many.state(1), single[1].nav);
    EXPECT_LT(e.vel_ned_mps.norm(), 1e-11);
    EXPECT_LT(e.pos_ned_m.norm(), 1e-10);
}

// The paper's scheme steps each copy on its own: exactly the single steps.
TEST(Lockstep, PaperSchemeStepsEachCopy) {
    const std::vector<NavState> initial(3, flight_state());
    std::vector<ImuErrors> errors(3);
    errors[2].gyro_bias_radps.z() = 1e-5;
    LockstepCopies many(initial, errors, Scheme::PaperSimpson);
    const std::vector<InsState> single = step_both(many, initial, errors, Scheme::PaperSimpson);
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(many.state(k).pos.lat_rad, single[k].nav.pos.lat_rad);
        EXPECT_EQ(many.state(k).vel_n, single[k].nav.vel_n);
    }
}

TEST(Lockstep, RefusesMismatchedErrorsAndBadIntervals) {
    const std::vector<NavState> initial(2, flight_state());
    EXPECT_THROW(LockstepCopies(initial, std::vector<ImuErrors>(3)), std::invalid_argument);
    EXPECT_THROW(LockstepCopies({}, {}), std::invalid_argument);
    LockstepCopies many(initial, std::vector<ImuErrors>(2));
    ImuSample s;
    s.utime = 5000;
    s.dt_s = 0.0;
    EXPECT_THROW(many.advance(s), std::invalid_argument);
}

} // namespace
