// The smoother's nodes (smoother.hpp): the instants where the filter keeps its values, with
// the transition and the process noise from the node before and the DGPS epochs observed
// there; the forward filter and the Rauch-Tung-Striebel recursion over them. The noise
// estimation (noise_estimation.hpp) reruns both with other variances, without a new pass over
// the IMU data.
#pragma once

#include "service/adjust/error_dynamics.hpp"
#include "service/adjust/noise_model.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace geotraj::adjust {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6xE = Eigen::Matrix<double, 6, kErrorStates>;

// The smoother works on z = D^-1 x, D = diag(units), so that the variances of well-determined
// states are of one order instead of spanning 1e-16 (rad/s)^2 to 1e2 m^2: position m,
// velocity cm/s, attitude 1e-5 rad, accelerometer bias 1e-4 m/s^2, gyro bias 1e-7 rad/s, scale
// factors 1e-4 (the perturbation sizes of unknowns.hpp), DGPS errors cm. Wide priors and held states still
// span many orders; the factorizations are LDLT and LLT with the Joseph-form update.
ErrorVector state_units();

// The DGPS variance group (noise_model.hpp) of an observation component (0..5: N, E, D, vN,
// vE, vD) of a fix with fixed ambiguities or not.
int dgps_group(int component, bool fixed);

// One DGPS epoch as the filter uses it: y = observed minus nominal antenna position (and
// velocity), NED, y = H z + e, e ~ N(0, diag(var) times the group factors); or a zero-velocity
// update in a static period: y = 0 minus the nominal velocity, NED.
struct Observation {
    std::size_t dgps = 0; // the fix (DGPS epochs)
    bool zero_velocity = false;
    int dim = 3;
    Matrix6xE H = Matrix6xE::Zero();
    Vector6d y = Vector6d::Zero();
    Vector6d var = Vector6d::Ones();
    bool fixed = true; // FIX_FIXED (the variance groups, dgps_group)
    double T = 0.0;    // nu^T S^-1 nu of the innovation
    bool rejected = false;
};

// The variance group (noise_model.hpp) of component i of observation o.
int variance_group(const Observation &o, int component);

enum class NodeKind { Start, Step, Join, Break };

// The states the IMU noise reaches: the navigation states and the biases (error_dynamics.hpp).
inline constexpr int kDrivenStates = 15;
using DrivenMatrix = Eigen::Matrix<double, kDrivenStates, kDrivenStates>;

// The process noise of an interval between nodes, per unit density of each group, in the
// blocks it can reach (error_dynamics.hpp): the IMU groups the first 15 states, each DGPS
// error walk only the three DGPS states (which couple to nothing); the scale factors have
// none. A quarter of the full matrices a node would otherwise hold, and the filter, the
// smoother and the noise estimation stream through the nodes.
struct IntervalNoise {
    std::array<DrivenMatrix, 4> imu;           // kVrw .. kGyroBiasWalk
    std::array<Eigen::Matrix3d, 2> dgps;       // kDgpsHorizontalWalk, kDgpsVerticalWalk
    DrivenMatrix fixed = DrivenMatrix::Zero(); // bridged IMU samples; the prior after a break
    IntervalNoise() {
        for (DrivenMatrix &m : imu) {
            m.setZero();
        }
        for (Eigen::Matrix3d &m : dgps) {
            m.setZero();
        }
    }
};

// The interval from the previous node: z_p = Phi z + shift, P_p = Phi P Phi^T +
// sum_g q_g Q_g + Q_fixed. After filter_nodes and smooth_nodes: predicted, filtered and
// smoothed values.
struct Node {
    NodeKind kind = NodeKind::Step;
    int64_t utime = 0;
    ErrorMatrix Phi = ErrorMatrix::Identity();
    ErrorVector shift = ErrorVector::Zero();
    IntervalNoise Q;
    std::vector<Observation> obs;
    ErrorVector z_p, z_f, z_s;
    ErrorMatrix P_p, P_f, P_s;
};

// sum_g q_g Q_g + Q_fixed: the process noise of groups Q (per unit density) with densities q.
ErrorMatrix combined_noise(const std::array<ErrorMatrix, kNoiseGroups> &Q, const ErrorMatrix &Q_fixed,
                           const NoiseDensities &q);
// The process noise of the interval to node n with the densities q.
ErrorMatrix process_noise(const Node &n, const NoiseDensities &q);

ErrorMatrix symmetric(const ErrorMatrix &P);

struct FilterSettings {
    ErrorVector prior_z = ErrorVector::Zero();     // at the first node
    ErrorMatrix prior_P = ErrorMatrix::Identity(); // its DGPS-error block is set from q (dgps_prior)
    double dgps_tau_s = 60.0;                      // correlation time of the DGPS errors
    NoiseDensities q{};
    DgpsFactors r{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
    bool use_zero_velocity = true; // false: the zero-velocity updates are left out
    double crit3 = 0.0;            // innovation test: reject when T exceeds (0 = no test)
    double crit6 = 0.0;
    int threads = 1; // for the noise model's score
};

// The stationary variance of each DGPS error state, q tau / 2 (Gelb 1974 eq. 3.8-6), in the
// scaled units: the prior at the first node.
Eigen::Vector3d dgps_prior_variance(const NoiseDensities &q, double tau_s);

// The forward Kalman filter over the nodes (Joseph-form update; Groves 2013 eq. 3.15-3.24),
// with the innovation test of every DGPS epoch. Returns the log-likelihood of the accepted
// epochs' innovations, -1/2 sum (ln det S + nu^T S^-1 nu) (without the constant; Schweppe
// 1965). Throws AdjustError when an innovation covariance is not positive definite.
double filter_nodes(std::vector<Node> &nodes, const FilterSettings &settings);

// The Rauch-Tung-Striebel recursion back over the filtered nodes (Groves eq. 3.71-3.73).
void smooth_nodes(std::vector<Node> &nodes);

} // namespace geotraj::adjust
