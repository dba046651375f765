#include "service/sim/dgps_simulator.hpp"

#include "service/nav/lever_arm.hpp"
#include "service/sim/sim_random.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace geotraj::sim {

namespace {

// Random streams of the DGPS simulator (see SimRng); each epoch of the grid draws, in order:
constexpr uint32_t kStreamWhite = 10;   // position noise N, E, D
constexpr uint32_t kStreamMarkov = 11;  // initial GM error N, E, D; then its driving noise N, E, D per epoch
constexpr uint32_t kStreamOutlier = 12; // one uniform; for an outlier also the size (uniform) and direction (3 normals)
constexpr uint32_t kStreamVelocity = 13; // velocity noise N, E, D (only with_velocity)

void require(bool ok, const std::string &what) {
    if (!ok) {
        throw std::invalid_argument("DGPS simulation: " + what);
    }
}

bool nonneg(const Eigen::Vector3d &v) { return v.allFinite() && (v.array() >= 0.0).all(); }

int64_t interval_us(double rate_hz, const char *what) {
    require(std::isfinite(rate_hz) && rate_hz > 0.0 && rate_hz <= 10'000.0,
            std::string(what) + " rate must be in (0, 10000] Hz (got " + std::to_string(rate_hz) + ")");
    const double us = 1e6 / rate_hz;
    const auto dt_us = static_cast<int64_t>(std::llround(us));
    require(std::abs(us - static_cast<double>(dt_us)) < 1e-6, std::string(what) + " rate " + std::to_string(rate_hz) +
                                                                  " Hz does not give a whole number of microseconds");
    return dt_us;
}

void validate(const DgpsSimConfig &c, int64_t dt_us, int64_t imu_dt_us) {
    require(dt_us % imu_dt_us == 0, "the fix interval (" + std::to_string(dt_us) +
                                        " us) must be a multiple of the IMU interval (" + std::to_string(imu_dt_us) +
                                        " us)");
    require(nonneg(c.noise_std_ned_m) && nonneg(c.gm_sigma_ned_m) && nonneg(c.vel_noise_std_ned_mps),
            "noise standard deviations must be finite and >= 0");
    require(c.gm_tau_s.allFinite() && (c.gm_tau_s.array() > 0.0).all(), "GM correlation times must be positive");
    require(std::isfinite(c.outlier_fraction) && c.outlier_fraction >= 0.0 && c.outlier_fraction <= 1.0,
            "outlier fraction must be in [0, 1]");
    require(std::isfinite(c.outlier_min_m) && std::isfinite(c.outlier_max_m) && c.outlier_min_m >= 0.0 &&
                c.outlier_max_m >= c.outlier_min_m,
            "outlier size range must satisfy 0 <= min <= max");
    require(c.lever_arm_b_m.allFinite(), "lever arm must be finite");
    require(c.offset_us >= 0 && c.offset_us < dt_us, "the fix time offset must be in [0, the fix interval)");
    for (const TimeInterval &o : c.outages) {
        require(std::isfinite(o.start_s) && std::isfinite(o.end_s) && o.start_s < o.end_s,
                "outage [" + std::to_string(o.start_s) + ", " + std::to_string(o.end_s) + ") is empty or not finite");
    }
}

bool in_outage(const DgpsSimConfig &c, double t_s) {
    for (const TimeInterval &o : c.outages) {
        if (t_s >= o.start_s && t_s < o.end_s) {
            return true;
        }
    }
    return false;
}

} // namespace

DgpsSimResult simulate_dgps(const ReferenceTrajectory &traj, const DgpsSimConfig &cfg) {
    const int64_t dt_us = interval_us(cfg.rate_hz, "fix");
    const int64_t imu_dt_us = interval_us(cfg.imu_rate_hz, "IMU");
    validate(cfg, dt_us, imu_dt_us);
    const double dt = static_cast<double>(dt_us) * 1e-6;
    const auto n_epochs =
        static_cast<int64_t>(
            std::floor((traj.end_s() * 1e6 - static_cast<double>(cfg.offset_us)) / static_cast<double>(dt_us) + 1e-9)) +
        1;

    SimRng white_rng(cfg.seed, kStreamWhite);
    SimRng markov_rng(cfg.seed, kStreamMarkov);
    SimRng outlier_rng(cfg.seed, kStreamOutlier);
    SimRng vel_rng(cfg.seed, kStreamVelocity);

    // First-order Gauss-Markov per axis, discretized exactly (as in ImuSimConfig):
    // e_{j+1} = exp(-dt/tau) e_j + sigma sqrt(1 - exp(-2 dt/tau)) w_j, e_0 ~ N(0, sigma^2).
    Eigen::Vector3d phi, q;
    for (int i = 0; i < 3; ++i) {
        phi[i] = std::exp(-dt / cfg.gm_tau_s[i]);
        q[i] = cfg.gm_sigma_ned_m[i] * std::sqrt(-std::expm1(-2.0 * dt / cfg.gm_tau_s[i]));
    }
    Eigen::Vector3d gm = cfg.gm_sigma_ned_m.cwiseProduct(markov_rng.normal3());
    const Eigen::Vector3d std_ned =
        (cfg.noise_std_ned_m.array().square() + cfg.gm_sigma_ned_m.array().square()).sqrt().matrix();

    DgpsSimResult res;
    res.fixes.reserve(static_cast<std::size_t>(n_epochs));
    for (int64_t j = 0; j < n_epochs; ++j) {
        const int64_t t_us = j * dt_us + cfg.offset_us;
        const double t = static_cast<double>(t_us) * 1e-6;
        // the draws of this epoch, in the fixed order
        const Eigen::Vector3d white = cfg.noise_std_ned_m.cwiseProduct(white_rng.normal3());
        Eigen::Vector3d outlier = Eigen::Vector3d::Zero();
        bool is_outlier = false;
        if (cfg.outlier_fraction > 0.0 && outlier_rng.uniform() < cfg.outlier_fraction) {
            is_outlier = true;
            const double size = cfg.outlier_min_m + (cfg.outlier_max_m - cfg.outlier_min_m) * outlier_rng.uniform();
            // an isotropic normal vector, normalized, is uniform on the sphere (Muller 1959)
            Eigen::Vector3d dir = outlier_rng.normal3();
            dir.normalize();
            outlier = size * dir;
        }
        Eigen::Vector3d vel_noise = Eigen::Vector3d::Zero();
        if (cfg.with_velocity) {
            vel_noise = cfg.vel_noise_std_ned_mps.cwiseProduct(vel_rng.normal3());
        }
        const Eigen::Vector3d err_ned = white + gm + outlier;
        gm = phi.cwiseProduct(gm) + q.cwiseProduct(markov_rng.normal3());

        if (in_outage(cfg, t)) {
            continue;
        }
        const TrueState s = traj.at(t);
        nav::DgpsFix fix;
        fix.utime = cfg.t0_utime + t_us;
        // antenna = IMU centre + C_bn l_b, then the errors, all through ECEF (lever_arm.hpp)
        fix.pos = nav::offset_geodetic(s.pos, s.C_bn * cfg.lever_arm_b_m + err_ned);
        fix.std_ned_m = std_ned;
        if (cfg.with_velocity) {
            fix.has_velocity = true;
            fix.vel_n = nav::lever_arm_velocity_n(s.pos, s.vel_n, s.C_bn, s.w_ib_b, cfg.lever_arm_b_m) + vel_noise;
            fix.std_vel_ned_mps = cfg.vel_noise_std_ned_mps;
        }
        fix.fix_type = cfg.fix_type;
        fix.num_sats = cfg.num_sats;
        if (is_outlier) {
            res.outliers.push_back({res.fixes.size(), fix.utime, outlier});
        }
        res.fixes.push_back(fix);
    }
    return res;
}

} // namespace geotraj::sim
