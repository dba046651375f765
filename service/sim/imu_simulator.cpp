#include "service/sim/imu_simulator.hpp"

#include "service/sim/sim_random.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace geotraj::sim {

namespace {

// Random streams of the IMU simulator (see SimRng): each category has its own, so e.g. the
// constant biases drawn for a seed do not change when the noise is switched off.
constexpr uint32_t kStreamConstant = 0; // 12 draws: accel bias, gyro bias, accel scale, gyro scale (x, y, z each)
constexpr uint32_t kStreamMarkov = 1;   // initial accel, gyro GM bias; then per sample accel, gyro driving noise
constexpr uint32_t kStreamWhite = 2;    // per sample: gyro x, y, z, then accel x, y, z

void require(bool ok, const std::string &what) {
    if (!ok) {
        throw std::invalid_argument("IMU simulation: " + what);
    }
}

bool nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

// The sample interval in whole microseconds.
int64_t interval_us(double rate_hz) {
    require(std::isfinite(rate_hz) && rate_hz >= 1.0 && rate_hz <= 10'000.0,
            "rate must be in [1, 10000] Hz (got " + std::to_string(rate_hz) + ")");
    const double us = 1e6 / rate_hz;
    const auto dt_us = static_cast<int64_t>(std::llround(us));
    require(std::abs(us - static_cast<double>(dt_us)) < 1e-6,
            "rate " + std::to_string(rate_hz) + " Hz does not give a whole number of microseconds per sample");
    return dt_us;
}

void validate(const ImuSimConfig &c) {
    require(c.quadrature_points >= 1 && c.quadrature_points <= 64,
            "quadrature points must be in [1, 64] (got " + std::to_string(c.quadrature_points) + ")");
    require(nonneg(c.accel_bias_std_mps2) && nonneg(c.gyro_bias_std_radps) && nonneg(c.accel_scale_std) &&
                nonneg(c.gyro_scale_std),
            "the constant-error standard deviations must be finite and >= 0");
    require(nonneg(c.accel_bias_gm_sigma_mps2) && nonneg(c.gyro_bias_gm_sigma_radps),
            "the Gauss-Markov sigmas must be finite and >= 0");
    require(std::isfinite(c.accel_bias_gm_tau_s) && c.accel_bias_gm_tau_s > 0.0 &&
                std::isfinite(c.gyro_bias_gm_tau_s) && c.gyro_bias_gm_tau_s > 0.0,
            "the Gauss-Markov correlation times must be positive");
    require(nonneg(c.gyro_arw_rad_per_sqrts) && nonneg(c.accel_vrw_mps_per_sqrts),
            "ARW and VRW must be finite and >= 0");
}

// The constant errors: given, or drawn per axis from N(0, std).
nav::ImuErrors constant_errors(const ImuSimConfig &c) {
    if (c.errors) {
        return *c.errors;
    }
    SimRng rng(c.seed, kStreamConstant);
    nav::ImuErrors e;
    e.accel_bias_mps2 = c.accel_bias_std_mps2 * rng.normal3();
    e.gyro_bias_radps = c.gyro_bias_std_radps * rng.normal3();
    e.accel_scale = c.accel_scale_std * rng.normal3();
    e.gyro_scale = c.gyro_scale_std * rng.normal3();
    return e;
}

// One first-order Gauss-Markov vector process, discretized exactly (see ImuSimConfig).
struct Markov3 {
    double phi = 1.0; // exp(-dt/tau)
    double q = 0.0;   // sigma sqrt(1 - exp(-2 dt/tau))
    Eigen::Vector3d b = Eigen::Vector3d::Zero();

    Markov3(double sigma, double tau_s, double dt_s, SimRng &rng) {
        phi = std::exp(-dt_s / tau_s);
        q = sigma * std::sqrt(-std::expm1(-2.0 * dt_s / tau_s)); // 1 - e^-x without cancellation
        b = sigma * rng.normal3();
    }
    void step(SimRng &rng) { b = phi * b + q * rng.normal3(); }
};

} // namespace

ImuSimConfig imu_preset(std::string_view name) {
    ImuSimConfig c;
    if (name == "perfect") {
        return c;
    }
    const bool nav = name == "navigation" || name == "bias-only";
    if (!nav && name != "tactical-mems") {
        std::string known;
        for (const auto &n : imu_preset_names()) {
            known += (known.empty() ? "" : ", ") + n;
        }
        throw std::invalid_argument("unknown IMU preset '" + std::string(name) + "' (known: " + known + ")");
    }
    const double gyro_bias = (nav ? 0.027 : 25.0) * kRadpsPerDegph;
    const double accel_bias = (nav ? 15.0 : 200.0) * kMps2PerMilliGal;
    const double scale = (nav ? 300.0 : 1000.0) * kPerPpm;
    c.gyro_bias_std_radps = gyro_bias;
    c.accel_bias_std_mps2 = accel_bias;
    c.gyro_scale_std = scale;
    c.accel_scale_std = scale;
    if (name == "bias-only") {
        return c;
    }
    const double tau_s = (nav ? 4.0 : 1.0) * 3600.0;
    c.gyro_bias_gm_sigma_radps = gyro_bias;
    c.accel_bias_gm_sigma_mps2 = accel_bias;
    c.gyro_bias_gm_tau_s = tau_s;
    c.accel_bias_gm_tau_s = tau_s;
    c.gyro_arw_rad_per_sqrts = (nav ? 0.003 : 0.1) * kRadPerSqrtsPerDegPerSqrth;
    c.accel_vrw_mps_per_sqrts = (nav ? 0.03 : 0.1) * kMpsPerSqrtsPerMpsPerSqrth;
    return c;
}

std::vector<std::string> imu_preset_names() { return {"navigation", "tactical-mems", "bias-only", "perfect"}; }

nav::ImuSample true_imu_increment(const ReferenceTrajectory &traj, double t_begin_s, double dt_s,
                                  const GaussLegendre &rule) {
    // Split the interval at the segment boundaries inside it: the integrands are analytic within
    // a segment but their derivatives jump at the boundaries (raised-cosine ramps are C1).
    // Each piece is integrated in its segment's own time tau = t - t0: the pieces' lengths then
    // add up to dt_s exactly, and the nodes keep the precision of tau, not of t (an ulp of
    // t ~ 500 s is 1e-13 s, enough to move a turn's roll-rate increments by 1e-12 relative).
    const auto &segs = traj.path().segments;
    auto it = std::upper_bound(segs.begin(), segs.end(), t_begin_s,
                               [](double t, const FlightSegment &s) { return t < s.t0_s; });
    const FlightSegment *seg = it == segs.begin() ? &segs.front() : &*(it - 1);
    Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
    double a = 0.0; // offset from t_begin_s
    while (a < dt_s) {
        double b = dt_s;
        const FlightSegment *next = nullptr;
        if (it != segs.end() && it->t0_s - t_begin_s < dt_s) {
            b = it->t0_s - t_begin_s;
            next = &*it++;
        }
        if (b > a) {
            const double base = t_begin_s - seg->t0_s; // tau at the interval start
            sum += integrate(rule, a, b, [&](double x) {
                const ImuRates r = traj.rates_on(*seg, base + x);
                Eigen::Matrix<double, 6, 1> v;
                v << r.w_ib_b, r.f_b;
                return v;
            });
        }
        if (next != nullptr) {
            seg = next;
        }
        a = b;
    }
    nav::ImuSample out;
    out.dt_s = dt_s;
    out.dtheta_b = sum.head<3>();
    out.dvel_b = sum.tail<3>();
    return out;
}

ImuSimReport simulate_imu(const ReferenceTrajectory &traj, const ImuSimConfig &cfg,
                          const std::function<void(const nav::ImuSample &)> &sink) {
    validate(cfg);
    const int64_t dt_us = interval_us(cfg.rate_hz);
    const double dt = static_cast<double>(dt_us) * 1e-6;
    const auto n_samples = static_cast<int64_t>(std::floor(traj.end_s() * 1e6 / static_cast<double>(dt_us) + 1e-9));
    const GaussLegendre rule = gauss_legendre(cfg.quadrature_points);

    ImuSimReport rep;
    rep.errors = constant_errors(cfg);
    rep.samples = n_samples;
    rep.dt_s = dt;

    SimRng markov_rng(cfg.seed, kStreamMarkov);
    Markov3 accel_gm(cfg.accel_bias_gm_sigma_mps2, cfg.accel_bias_gm_tau_s, dt, markov_rng);
    Markov3 gyro_gm(cfg.gyro_bias_gm_sigma_radps, cfg.gyro_bias_gm_tau_s, dt, markov_rng);
    const bool markov = cfg.accel_bias_gm_sigma_mps2 > 0.0 || cfg.gyro_bias_gm_sigma_radps > 0.0;
    SimRng white_rng(cfg.seed, kStreamWhite);
    const bool white = cfg.gyro_arw_rad_per_sqrts > 0.0 || cfg.accel_vrw_mps_per_sqrts > 0.0;
    // ARW^2 and VRW^2 are the (one-sided) PSDs of the white rate / specific-force noise, and
    // white noise of PSD S integrated over dt has variance S dt: std ARW sqrt(dt), VRW sqrt(dt).
    const double gyro_white = cfg.gyro_arw_rad_per_sqrts * std::sqrt(dt);
    const double accel_white = cfg.accel_vrw_mps_per_sqrts * std::sqrt(dt);
    if (cfg.record_gm_history) {
        rep.accel_gm_mps2.reserve(static_cast<std::size_t>(n_samples));
        rep.gyro_gm_radps.reserve(static_cast<std::size_t>(n_samples));
    }

    nav::ImuErrors err = rep.errors;
    for (int64_t k = 1; k <= n_samples; ++k) {
        const double t_a = static_cast<double>((k - 1) * dt_us) * 1e-6;
        nav::ImuSample truth = true_imu_increment(traj, t_a, dt, rule);
        truth.utime = cfg.t0_utime + k * dt_us;

        err.accel_bias_mps2 = rep.errors.accel_bias_mps2 + accel_gm.b;
        err.gyro_bias_radps = rep.errors.gyro_bias_radps + gyro_gm.b;
        nav::ImuSample raw = nav::apply_imu_errors(truth, err);
        if (white) {
            raw.dtheta_b += gyro_white * white_rng.normal3();
            raw.dvel_b += accel_white * white_rng.normal3();
        }
        if (k == 1) {
            rep.accel_gm_first_mps2 = accel_gm.b;
            rep.gyro_gm_first_radps = gyro_gm.b;
        }
        if (k == n_samples) {
            rep.accel_gm_last_mps2 = accel_gm.b;
            rep.gyro_gm_last_radps = gyro_gm.b;
        }
        if (cfg.record_gm_history) {
            rep.accel_gm_mps2.push_back(accel_gm.b);
            rep.gyro_gm_radps.push_back(gyro_gm.b);
        }
        sink(raw);
        if (markov) {
            accel_gm.step(markov_rng);
            gyro_gm.step(markov_rng);
        }
    }
    return rep;
}

ImuSimResult simulate_imu(const ReferenceTrajectory &traj, const ImuSimConfig &cfg) {
    ImuSimResult res;
    const int64_t dt_us = interval_us(cfg.rate_hz);
    res.samples.reserve(static_cast<std::size_t>(traj.end_s() * 1e6 / static_cast<double>(dt_us)) + 1);
    res.report = simulate_imu(traj, cfg, [&](const nav::ImuSample &s) { res.samples.push_back(s); });
    return res;
}

} // namespace geotraj::sim
