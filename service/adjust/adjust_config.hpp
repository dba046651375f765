// The settings of one least-squares GPS/INS adjustment. One flat set of keys serves the
// YAML config (section `engine:`), the per-mission settings of mission_t and the client's
// `--set key=value` overrides; apply_setting() is the only parser of their values.
#pragma once

#include "service/adjust/imu_mounting.hpp"
#include "service/nav/imu_errors.hpp"
#include "service/nav/mechanization.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace geotraj::adjust {

// The IMU grades of the presets (key imu_grade, apply_imu_grade): navigation (ring-laser or
// fibre-optic gyros), tactical, MEMS (an industrial MEMS unit), consumer (a phone or a hobby
// board).
enum class ImuGrade { Navigation, Tactical, Mems, Consumer };

// Where the noise model comes from: the settings as they are, or estimated from the data
// with the settings as starting values (noise_estimation.hpp).
enum class NoiseModelMode { Fixed, Estimate };

struct AdjustConfig {
    // Which IMU sensor errors are unknowns (paper §4): none | bias | bias+scale | full.
    nav::ImuErrorSet sensor_errors = nav::ImuErrorSet::BiasScale;
    nav::Scheme scheme = nav::Scheme::TwoSample;

    // Biases per arc, tied between arcs by their random walk (bias instability over the arc),
    // or one constant bias for the mission. Per arc needs a positive bias instability and is
    // what an IMU whose bias wanders within the flight (MEMS) requires; with a stable bias the
    // ties make it equal to the constant model.
    bool per_arc_biases = true;

    // Antenna phase centre minus IMU centre in the body frame FRD, m; estimated as three
    // more unknowns when estimate_lever_arm is set (then lever_arm_m is the initial value).
    Eigen::Vector3d lever_arm_m = Eigen::Vector3d::Zero();
    bool estimate_lever_arm = false;
    // Without estimate_lever_arm, the smoother tests lever_arm_m against the data (the Wald test
    // of a constant lever-arm correction at outlier_alpha) and, when they reject it, estimates
    // it (smoother.hpp); false holds lever_arm_m whatever the data show.
    bool check_lever_arm = true;

    // Arc length, s; 0 means one arc over the whole mission (the paper's formulation).
    double arc_length_s = 60.0;

    // IMU noise densities for the continuity weights between arcs (and the within-arc std):
    // angle random walk rad/sqrt(s), velocity random walk m/s/sqrt(s), bias instability
    // (gyro rad/s, accel m/s^2) with its correlation time, s.
    double arw_rad_per_sqrt_s = 8.7266e-7;         // 0.003 deg/sqrt(h)
    double vrw_mps_per_sqrt_s = 5.0e-4;            // 0.03 m/s/sqrt(h)
    double gyro_bias_instability_radps = 1.309e-7; // 0.027 deg/h
    double accel_bias_instability_mps2 = 1.5e-4;   // 15 mGal
    double bias_correlation_time_s = 14400.0;

    // A-priori standard deviations of the sensor errors about zero (and of the estimated lever
    // arm about lever_arm_m): weak constraints that keep parameters the flight does not excite
    // (e.g. the scale factor of an axis that never senses a force) at sensible values instead
    // of letting them wander; they barely touch well-observed ones.
    double accel_bias_prior_mps2 = 0.05; // 5000 mGal
    double gyro_bias_prior_radps = 5e-4; // 100 deg/h
    double scale_prior = 0.01;           // 10000 ppm
    double g_sens_prior = 1e-4;          // rad/s per m/s^2
    double lever_arm_prior_m = 2.0;

    // The time-correlated part of the DGPS position errors (smoother only, error_dynamics.hpp):
    // its std, horizontal and vertical, m, and its correlation time, s. The fixes' own std are
    // taken as their white part. 0,0 makes the DGPS errors white.
    Eigen::Vector2d dgps_correlated_std_m{0.005, 0.01};
    double dgps_correlation_time_s = 60.0;
    // Zero-velocity updates (smoother only): in the static periods (static_periods.hpp) the
    // velocity is observed as zero with this std per axis, m/s, once per smoother node (at
    // least every second), each with a zero angular-rate update (smoother.cpp); 0 turns both
    // off. A vehicle at rest on its wheels or gear sways by millimetres in a second (wind,
    // people, engines).
    double zupt_std_mps = 0.005;

    // DGPS: multiply the given std by this factor; velocities used as observations if present.
    double dgps_std_scale = 1.0;
    bool use_dgps_velocity = true;
    // Fixes of lesser quality (geotraj.dgps_t FIX_SINGLE, FIX_DGPS, FIX_FLOAT) are weighted by
    // the std they carry, times these factors: a receiver's std of a float or code solution is
    // often too optimistic. FIX_FIXED keeps its std; FIX_NONE is never an observation.
    double dgps_std_scale_single = 1.0;
    double dgps_std_scale_dgps = 1.0;
    double dgps_std_scale_float = 1.0;

    // Quality control: significance of the global test and of the w-test for outliers,
    // and the maximum number of rejection rounds (0 disables rejection).
    double global_test_alpha = 0.05;
    double outlier_alpha = 0.001;
    int max_rejection_rounds = 10;

    // Gauss-Newton / Levenberg-Marquardt iterations.
    int max_iterations = 20;
    // Converged when every correction is below this fraction of its standard deviation.
    double convergence_tolerance = 0.01;
    // A step reuses the design matrix (only the nominal copy is mechanized: a chord step) while
    // the estimate lies within this many std (its largest component) of where the matrix was
    // computed; 0: the paper's numerical design matrix at every step (adjustment.cpp, iterate).
    // The smoother's relinearizations keep their nodes' transitions by the same rule
    // (smoother.cpp, NodeRefresher).
    double design_reuse_std = 3.0;
    // The rate of the copies that build the design matrix, Hz: IMU data at a higher rate are
    // summed into steps of at least 1/design_rate_hz for them (arc_pass.cpp, DesignSteps); the
    // misclosures still come from the nominal at every sample. 0: every copy at every sample
    // (as with the g-sensitive terms in products of the specific force, which sums do not keep).
    double design_rate_hz = 100.0;

    // Output rate of the trajectory, Hz; 0 = every IMU sample.
    double output_rate_hz = 0.0;

    // IMU gaps up to this long are bridged (the rates interpolated, their error added to the
    // std); a longer gap starts a new arc with fresh initial values, s.
    double max_imu_gap_s = 1.0;
    // A known timing offset between the IMU and the GNSS clocks, added to every DGPS time
    // before the adjustment, s (key gnss_time_offset_ms): a receiver whose position tags are
    // late by 20 ms against the IMU takes -20 ms. Known offsets only; none is estimated.
    double gnss_time_offset_s = 0.0;

    // How the IMU sits in the body (keys imu_axes and imu_mounting_deg; service/adjust/imu_mounting.hpp):
    // the increments are rotated into body FRD before anything else, so the lever arm, the
    // output attitude and the sensor errors are in the body frame. Identity: the IMU's axes
    // are body forward-right-down.
    ImuMounting imu_mounting;

    // Added to the heading of every arc's initial values, rad: for convergence studies (how
    // far off the initial heading may be); 0 in production.
    double initial_heading_offset_rad = 0.0;
    // When the initial values (sensor errors held at zero) still fit the DGPS badly, retry
    // with the initial headings turned by 90, 180 and 270 deg and keep the best start.
    bool heading_search = true;

    // The last stage (smoother.hpp): the error state smoothed around the adjusted solution with
    // the IMU noise, which gives one continuous trajectory, DGPS residuals tested against
    // their innovations and sigma0 from them. Off: the arcs' own mechanizations and the
    // least-squares statistics, as the paper has them.
    bool smoother = true;
    // The grade imu_grade named (its preset was applied when the key was read); none: the
    // settings as they are (the navigation grade's by default), and when their solution rejects
    // many DGPS epochs or does not settle, the adjustment is run again with the presets of the
    // poorer grades in turn (adjustment.hpp).
    std::optional<ImuGrade> imu_grade;
    // With the smoother: the IMU noise densities and the DGPS variance factors estimated from
    // the data (the values above are the starting values), or used as set.
    NoiseModelMode noise_model = NoiseModelMode::Estimate;

    // Worker threads for the arcs (0 = hardware concurrency).
    int threads = 0;
};

// Sets one key (e.g. "arc_length_s", "lever_arm_m" = "0.1,-0.2,-1.0", "sensor_errors" = "bias")
// from its text. Throws std::invalid_argument naming the key and saying what is wrong.
void apply_setting(AdjustConfig &config, std::string_view key, std::string_view value);

// Applies one layer of settings (key -> value pairs, e.g. a std::map): imu_grade first, so that
// the other keys of the layer override its preset whatever their order.
template <typename Settings> void apply_settings(AdjustConfig &config, const Settings &settings) {
    for (const auto &[key, value] : settings) {
        if (key == "imu_grade") {
            apply_setting(config, key, value);
        }
    }
    for (const auto &[key, value] : settings) {
        if (key != "imu_grade") {
            apply_setting(config, key, value);
        }
    }
}

// All keys apply_setting accepts, for help texts and error messages.
std::vector<std::string> setting_keys();

// Throws std::invalid_argument when values are out of range (negative arc length, ...).
void validate(const AdjustConfig &config);

std::string to_string(nav::ImuErrorSet set);
std::string to_string(ImuGrade grade);

// Sets the grade's noise figures (the noise model's settings: the centre of its estimate's
// prior and one of its starts), a-priori std of the sensor errors, bias correlation time and
// arc length (the table in README.md, "Engine settings").
void apply_imu_grade(AdjustConfig &config, ImuGrade grade);

// Sets only the grade's typical noise figures (ARW, VRW and the two bias instabilities; not
// their correlation time): the candidate starts of the noise model's estimate
// (best_noise_start in noise_estimation.hpp).
void apply_grade_noise_figures(AdjustConfig &config, ImuGrade grade);

} // namespace geotraj::adjust
