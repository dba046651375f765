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
#include <optional>
#include <type_traits>
#include <vector>

namespace geotraj::adjust {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6xE = Eigen::Matrix<double, 6, kErrorStates>;
using Matrix6x3d = Eigen::Matrix<double, 6, 3>;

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
    // dy / d l_b: how the observation changes with the lever arm (body FRD, m), for its test
    // in filter_nodes (zero for the zero-velocity updates)
    Matrix6x3d G = Matrix6x3d::Zero();
    bool fixed = true; // FIX_FIXED (the variance groups, dgps_group)
    double T = 0.0;    // nu^T S^-1 nu of the innovation
    bool rejected = false;
};

// The variance group (noise_model.hpp) of component i of observation o.
int variance_group(const Observation &o, int component);

enum class NodeKind { Start, Step, Join, Break };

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

// sum_g q_g Q_g + Q_fixed: the process noise of a step or an interval (per unit density of
// each group) with the densities q, as a full matrix.
ErrorMatrix process_noise(const IntervalNoise &Q, const NoiseDensities &q);
// P += that process noise, in the blocks it reaches.
void add_process_noise(ErrorMatrix &P, const IntervalNoise &Q, const NoiseDensities &q);

ErrorMatrix symmetric(const ErrorMatrix &P);

// Phi M for a transition of the nodes' shape (NodeBuilder::step in smoother.cpp): the
// navigation states (the first kSensorErrorStates) move with everything before the DGPS
// errors, the biases (random walks) and the scale factors stay, the DGPS errors only decay
// (error_dynamics.hpp),
//   Phi = [A B 0; 0 I 0; 0 0 d I],
// so that only the first kSensorErrorStates rows are a product (the rest are M's rows, the
// last three times d). Throws std::logic_error when Phi is not of that shape.
ErrorMatrix transition_product(const ErrorMatrix &Phi, const ErrorMatrix &M);
// Phi z and Phi^T r by the same blocks (a state carried forward, a score vector back).
ErrorVector transition_product(const ErrorMatrix &Phi, const ErrorVector &z);
ErrorVector transposed_transition_product(const ErrorMatrix &Phi, const ErrorVector &r);
// Phi P Phi^T by the same blocks (= (Phi (Phi P)^T)^T), symmetrized.
ErrorMatrix propagated_covariance(const ErrorMatrix &Phi, const ErrorMatrix &P);
// Phi^T N Phi by the same blocks, symmetrized: an information matrix N carried back over the
// transition (the backward recursions, noise_estimation.cpp). Throws std::logic_error when Phi
// is not of the nodes' shape.
ErrorMatrix back_propagated_information(const ErrorMatrix &Phi, const ErrorMatrix &N);

struct FilterSettings {
    ErrorVector prior_z = ErrorVector::Zero();     // at the first node
    ErrorMatrix prior_P = ErrorMatrix::Identity(); // its DGPS-error block is set from q (dgps_prior)
    double dgps_tau_s = 60.0;                      // correlation time of the DGPS errors
    NoiseDensities q{};
    DgpsFactors r{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
    bool use_zero_velocity = true; // false: the zero-velocity updates are left out
};

// The stationary variance of each DGPS error state, q tau / 2 (Gelb 1974 eq. 3.8-6), in the
// scaled units: the prior at the first node.
Eigen::Vector3d dgps_prior_variance(const NoiseDensities &q, double tau_s);

// The forward Kalman filter over the nodes (Joseph-form update; Groves 2013 eq. 3.15-3.24).
// The observations marked rejected are left out; every other one's normalized innovation
// nu^T S^-1 nu is kept in its T. Returns the log-likelihood of the used epochs' innovations,
// -1/2 sum (ln det S + nu^T S^-1 nu) (without the constant; Schweppe 1965). Throws
// AdjustError when an innovation covariance is not positive definite.
double filter_nodes(std::vector<Node> &nodes, const FilterSettings &settings);

// What the forward filter used of one observation, kept for a backward pass over the
// innovations (the disturbance smoother of noise_estimation.cpp): its gain, the inverse of its
// innovation covariance, the innovation and R's diagonal (the group factors applied).
// An observation has at most six rows (position and velocity): matrices of that capacity, no
// allocation per observation.
using ObservationVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
using ObservationMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using StateByObservation = Eigen::Matrix<double, kErrorStates, Eigen::Dynamic, 0, kErrorStates, 6>;
// The matrices of an observation of D rows (3 or 6; Eigen::Dynamic for any other count, at most
// six): fixed sizes where D is, so that the filter's and the backward passes' products with them
// are unrolled, not general ones.
constexpr int observation_capacity(int rows) { return rows == Eigen::Dynamic ? 6 : rows; }
template <int D> struct ObservationShapes {
    static constexpr int kMax = observation_capacity(D);
    using ByState = Eigen::Matrix<double, D, kErrorStates, 0, kMax, kErrorStates>;
    using StateBy = Eigen::Matrix<double, kErrorStates, D, 0, kErrorStates, kMax>;
    using Square = Eigen::Matrix<double, D, D, 0, kMax, kMax>;
    using Vector = Eigen::Matrix<double, D, 1, 0, kMax, 1>;
    using ByLever = Eigen::Matrix<double, D, 3, 0, kMax, 3>;
};
// Calls f(std::integral_constant<int, D>{}) with D = rows for the row counts of a fixed shape
// (3: a position, or a velocity at rest; 6: position and velocity, or velocity and rate at rest),
// Eigen::Dynamic for any other.
template <typename F> void with_observation_shape(int rows, F &&f) {
    switch (rows) {
    case 3:
        f(std::integral_constant<int, 3>{});
        break;
    case 6:
        f(std::integral_constant<int, 6>{});
        break;
    default:
        f(std::integral_constant<int, Eigen::Dynamic>{});
        break;
    }
}

struct Innovation {
    std::size_t node = 0; // nodes[node].obs[obs]
    std::size_t obs = 0;
    StateByObservation K;
    ObservationMatrix S_inv;
    ObservationVector nu;
    ObservationVector var;
};
// filter_nodes, keeping each used observation's Innovation in filter order (`innovations` is
// cleared first).
double filter_nodes(std::vector<Node> &nodes, const FilterSettings &settings, std::vector<Innovation> &innovations);

// A constant correction b of the lever arm, l_true = l + b, estimated from the filter's
// innovations by generalized least squares: the regression effects of the augmented Kalman
// filter (de Jong 1991, "The diffuse Kalman filter", §2; Harvey 1989 §3.4.3). With A_k the
// sensitivity of the predicted state to b (A = Phi A over an interval, A -= K E at an update),
// each innovation is nu(b) = nu - E b with E = H A + G, so that
//   b = (sum E^T S^-1 E)^-1 sum E^T S^-1 nu,   cov(b) = (sum E^T S^-1 E)^-1,
// exact for the linear model about the nominal; filter_nodes accumulates the two sums.
struct LeverArmRegression {
    Eigen::Matrix3d information = Eigen::Matrix3d::Zero(); // sum E^T S^-1 E
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();      // sum E^T S^-1 nu
};
double filter_nodes(std::vector<Node> &nodes, const FilterSettings &settings, LeverArmRegression &lever_arm);

// The covariance of observation o's residual e = y - H z_s at smoothed node n (after
// smooth_nodes), with the group factors r: R - H P_s H^T when o is used, R + H P_s H^T (that of
// its prediction by the rest) when it is left out.
Eigen::MatrixXd residual_covariance(const Node &n, const Observation &o, const DgpsFactors &r);

// The outlier test statistic of observation o at smoothed node n (after smooth_nodes): for a
// used observation T = e^T Q_e^-1 e with Q_e its residual_covariance, the test of a bias in
// that observation alone (Baarda 1968; Teunissen 2000 §4.5); for one left out, the same test of
// its prediction by the rest (the two are equal for the same data). chi^2 with the observation's dimension when it is
// right; nullopt when the data do not check it (Q_e near zero: it alone fixes a state).
std::optional<double> outlier_statistic(const Node &n, const Observation &o, const DgpsFactors &r);

// Data snooping on the smoothed residuals (Baarda 1968; Teunissen 2000 §4.5), the outlier
// test of the whole batch rather than of the forward filter's innovations: a filter that
// rejects an epoch predicts the next one worse, rejects that too and, after an outage, may
// never accept a fix again, while the smoothed residual e = y - H z_s of an epoch is judged
// with all the data. Each observation's outlier_statistic is compared with crit_by_dim[dim]:
// of the used ones above, the largest within each window_us is marked rejected (an outlier
// pulls its neighbours' residuals too); a rejected one below is taken back. Returns how many
// changed; the caller filters and smooths again.
int reject_outliers(std::vector<Node> &nodes, const DgpsFactors &r, const std::array<double, 7> &crit_by_dim,
                    int64_t window_us);

// The median of the used DGPS epochs' outlier_statistic over the median of its chi^2
// distribution, at least 1: how much a noise model that is too tight (the settings' before the
// noise model is estimated) inflates every test, so that a gross error can be told from the
// rest by its test over this scale (the median is not moved by a few blunders; Huber 1981
// §5.1, the MAD's principle).
double robust_test_scale(const std::vector<Node> &nodes, const DgpsFactors &r);

// The Rauch-Tung-Striebel recursion back over the filtered nodes (Groves eq. 3.71-3.73).
void smooth_nodes(std::vector<Node> &nodes);

} // namespace geotraj::adjust
