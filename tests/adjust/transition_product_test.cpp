// The smoother's products with a node transition by its blocks (transition_product, transposed_transition_product,
// propagated_covariance, back_propagated_information in smoother_nodes.hpp) against the dense products, on transitions
// of the error model itself over a turning, climbing step and over a second of them; and the refusal of a transition of
// another shape, which the block product would get wrong, or of one with a NaN.
#include "service/adjust/error_dynamics.hpp"
#include "service/adjust/smoother_nodes.hpp"
#include "tests/adjust/model_step.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>

namespace {

using namespace geotraj::adjust;

// One 0.1-s step of the error model in a banked, climbing turn at 45 deg latitude.
ErrorMatrix model_step() { return error_transition(test::banked_climbing_step(0.1), 60.0).Phi; }

ErrorMatrix random_covariance(unsigned seed) {
    std::mt19937 gen(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    ErrorMatrix L = ErrorMatrix::Zero();
    for (int i = 0; i < kErrorStates; ++i) {
        for (int j = 0; j < kErrorStates; ++j) {
            L(i, j) = n(gen);
        }
    }
    return L * L.transpose() + ErrorMatrix::Identity();
}

TEST(TransitionProduct, EqualsTheDenseProductsForTheErrorModel) {
    const ErrorMatrix step = model_step();
    ErrorMatrix second = ErrorMatrix::Identity(); // ten steps, as a node interval holds them
    for (int i = 0; i < 10; ++i) {
        second = step * second;
    }
    for (const ErrorMatrix &Phi : {step, second}) {
        const ErrorMatrix P = random_covariance(7);
        const ErrorMatrix dense = Phi * P * Phi.transpose();
        EXPECT_LE((transition_product(Phi, P) - Phi * P).norm(), 1e-13 * (Phi * P).norm());
        const ErrorVector z = P.col(3); // any vector
        EXPECT_LE((transition_product(Phi, z) - Phi * z).norm(), 1e-13 * (Phi * z).norm());
        const ErrorMatrix Phi_t = Phi.transpose();
        EXPECT_LE((transposed_transition_product(Phi, z) - Phi_t * z).norm(), 1e-13 * (Phi_t * z).norm());
        EXPECT_LE((propagated_covariance(Phi, P) - dense).norm(), 1e-13 * dense.norm());
        EXPECT_EQ(propagated_covariance(Phi, P), propagated_covariance(Phi, P).transpose());
        const ErrorMatrix back = Phi.transpose() * P * Phi; // P as an information matrix
        EXPECT_LE((back_propagated_information(Phi, P) - back).norm(), 1e-13 * back.norm());
        EXPECT_EQ(back_propagated_information(Phi, P), back_propagated_information(Phi, P).transpose());
    }
}

TEST(TransitionProduct, RefusesATransitionOfAnotherShape) {
    const ErrorMatrix P = random_covariance(8);
    ErrorMatrix scale_drift = model_step(); // a scale factor that moved with a bias
    scale_drift(kDrivenStates, kSensorErrorStates) = 1e-6;
    EXPECT_THROW(transition_product(scale_drift, P), std::logic_error);
    EXPECT_THROW(transition_product(scale_drift, ErrorVector(P.col(0))), std::logic_error);
    EXPECT_THROW(transposed_transition_product(scale_drift, ErrorVector(P.col(0))), std::logic_error);
    ErrorMatrix dgps_coupled = model_step(); // a DGPS error that drove the position
    dgps_coupled(0, kDgpsErrorStates) = 0.1;
    EXPECT_THROW(propagated_covariance(dgps_coupled, P), std::logic_error);
    EXPECT_THROW(back_propagated_information(dgps_coupled, P), std::logic_error);
    ErrorMatrix not_a_number = model_step(); // a bias's row where the transition keeps it
    not_a_number(kSensorErrorStates, kSensorErrorStates) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(propagated_covariance(not_a_number, P), std::logic_error);
    ErrorMatrix infinite = model_step(); // infinities of both signs where the transition has zeros
    infinite(kSensorErrorStates, 0) = std::numeric_limits<double>::infinity();
    infinite(kSensorErrorStates, 1) = -std::numeric_limits<double>::infinity();
    EXPECT_THROW(propagated_covariance(infinite, P), std::logic_error);
}

} // namespace
