#include "service/adjust/adjust_config.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace geotraj::adjust {

namespace {

std::invalid_argument bad(std::string_view key, std::string_view value, const std::string &why) {
    return std::invalid_argument("setting " + std::string(key) + "=\"" + std::string(value) + "\": " + why);
}

double parse_double(std::string_view key, std::string_view value) {
    double v = 0.0;
    const char *first = value.data();
    const char *last = value.data() + value.size();
    while (first < last && *first == ' ') {
        ++first;
    }
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || ptr == first) {
        throw bad(key, value, "not a number");
    }
    for (const char *p = ptr; p < last; ++p) {
        if (*p != ' ') {
            throw bad(key, value, "trailing characters after the number");
        }
    }
    if (!std::isfinite(v)) {
        throw bad(key, value, "not a finite number");
    }
    return v;
}

bool parse_bool(std::string_view key, std::string_view value) {
    if (value == "true" || value == "1" || value == "yes" || value == "on") {
        return true;
    }
    if (value == "false" || value == "0" || value == "no" || value == "off") {
        return false;
    }
    throw bad(key, value, "expected true or false");
}

// N comma-separated numbers; `what` names them for the error ("three comma-separated numbers x,y,z").
template <int N>
Eigen::Matrix<double, N, 1> parse_numbers(std::string_view key, std::string_view value, const char *what) {
    Eigen::Matrix<double, N, 1> v;
    std::size_t start = 0;
    for (int i = 0; i < N; ++i) {
        const std::size_t comma = value.find(',', start);
        if ((i < N - 1) != (comma != std::string_view::npos)) {
            throw bad(key, value, std::string("expected ") + what);
        }
        v[i] = parse_double(key, value.substr(start, comma == std::string_view::npos ? value.npos : comma - start));
        start = comma + 1;
    }
    return v;
}

Eigen::Vector3d parse_vector3(std::string_view key, std::string_view value) {
    return parse_numbers<3>(key, value, "three comma-separated numbers x,y,z");
}

nav::ImuErrorSet parse_error_set(std::string_view key, std::string_view value) {
    if (value == "none") {
        return nav::ImuErrorSet::None;
    }
    if (value == "bias") {
        return nav::ImuErrorSet::Bias;
    }
    if (value == "bias+scale") {
        return nav::ImuErrorSet::BiasScale;
    }
    if (value == "full") {
        return nav::ImuErrorSet::Full;
    }
    throw bad(key, value, "expected none, bias, bias+scale or full");
}

} // namespace

std::string to_string(nav::ImuErrorSet set) {
    switch (set) {
    case nav::ImuErrorSet::None:
        return "none";
    case nav::ImuErrorSet::Bias:
        return "bias";
    case nav::ImuErrorSet::BiasScale:
        return "bias+scale";
    case nav::ImuErrorSet::Full:
        return "full";
    }
    return "?";
}

std::vector<std::string> setting_keys() {
    return {"sensor_errors",
            "scheme",
            "bias_model",
            "lever_arm_m",
            "estimate_lever_arm",
            "check_lever_arm",
            "arc_length_s",
            "arw_deg_per_sqrt_h",
            "vrw_mps_per_sqrt_h",
            "gyro_bias_instability_deg_per_h",
            "accel_bias_instability_mgal",
            "bias_correlation_time_s",
            "accel_bias_prior_mgal",
            "gyro_bias_prior_deg_per_h",
            "scale_prior_ppm",
            "lever_arm_prior_m",
            "dgps_std_scale",
            "dgps_correlated_std_m",
            "dgps_correlation_time_s",
            "zupt_std_mps",
            "dgps_std_scale_single",
            "dgps_std_scale_dgps",
            "dgps_std_scale_float",
            "use_dgps_velocity",
            "global_test_alpha",
            "outlier_alpha",
            "max_rejection_rounds",
            "max_iterations",
            "convergence_tolerance",
            "design_reuse_std",
            "design_rate_hz",
            "output_rate_hz",
            "max_imu_gap_s",
            "gnss_time_offset_ms",
            "imu_axes",
            "imu_mounting_deg",
            "initial_heading_offset_deg",
            "heading_search",
            "smoother",
            "imu_grade",
            "noise_model",
            "threads"};
}

void apply_setting(AdjustConfig &c, std::string_view key, std::string_view value) {
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    if (key == "sensor_errors") {
        c.sensor_errors = parse_error_set(key, value);
    } else if (key == "scheme") {
        if (value == "two-sample") {
            c.scheme = nav::Scheme::TwoSample;
        } else if (value == "paper") {
            c.scheme = nav::Scheme::PaperSimpson;
        } else {
            throw bad(key, value, "expected two-sample or paper");
        }
    } else if (key == "bias_model") {
        if (value == "per-arc") {
            c.per_arc_biases = true;
        } else if (value == "constant") {
            c.per_arc_biases = false;
        } else {
            throw bad(key, value, "expected per-arc or constant");
        }
    } else if (key == "lever_arm_m") {
        c.lever_arm_m = parse_vector3(key, value);
    } else if (key == "estimate_lever_arm") {
        c.estimate_lever_arm = parse_bool(key, value);
    } else if (key == "check_lever_arm") {
        c.check_lever_arm = parse_bool(key, value);
    } else if (key == "arc_length_s") {
        c.arc_length_s = value == "mission" ? 0.0 : parse_double(key, value);
    } else if (key == "arw_deg_per_sqrt_h") {
        c.arw_rad_per_sqrt_s = parse_double(key, value) * kDeg / 60.0; // sqrt(3600 s) = 60
    } else if (key == "vrw_mps_per_sqrt_h") {
        c.vrw_mps_per_sqrt_s = parse_double(key, value) / 60.0;
    } else if (key == "gyro_bias_instability_deg_per_h") {
        c.gyro_bias_instability_radps = parse_double(key, value) * kDeg / 3600.0;
    } else if (key == "accel_bias_instability_mgal") {
        c.accel_bias_instability_mps2 = parse_double(key, value) * 1e-5; // 1 mGal = 1e-5 m/s^2
    } else if (key == "bias_correlation_time_s") {
        c.bias_correlation_time_s = parse_double(key, value);
    } else if (key == "accel_bias_prior_mgal") {
        c.accel_bias_prior_mps2 = parse_double(key, value) * 1e-5;
    } else if (key == "gyro_bias_prior_deg_per_h") {
        c.gyro_bias_prior_radps = parse_double(key, value) * kDeg / 3600.0;
    } else if (key == "scale_prior_ppm") {
        c.scale_prior = parse_double(key, value) * 1e-6;
    } else if (key == "lever_arm_prior_m") {
        c.lever_arm_prior_m = parse_double(key, value);
    } else if (key == "dgps_correlated_std_m") {
        c.dgps_correlated_std_m = parse_numbers<2>(key, value, "two comma-separated numbers horizontal,vertical");
    } else if (key == "dgps_correlation_time_s") {
        c.dgps_correlation_time_s = parse_double(key, value);
    } else if (key == "zupt_std_mps") {
        c.zupt_std_mps = parse_double(key, value);
    } else if (key == "dgps_std_scale") {
        c.dgps_std_scale = parse_double(key, value);
    } else if (key == "dgps_std_scale_single") {
        c.dgps_std_scale_single = parse_double(key, value);
    } else if (key == "dgps_std_scale_dgps") {
        c.dgps_std_scale_dgps = parse_double(key, value);
    } else if (key == "dgps_std_scale_float") {
        c.dgps_std_scale_float = parse_double(key, value);
    } else if (key == "use_dgps_velocity") {
        c.use_dgps_velocity = parse_bool(key, value);
    } else if (key == "global_test_alpha") {
        c.global_test_alpha = parse_double(key, value);
    } else if (key == "outlier_alpha") {
        c.outlier_alpha = parse_double(key, value);
    } else if (key == "max_rejection_rounds") {
        c.max_rejection_rounds = static_cast<int>(parse_double(key, value));
    } else if (key == "max_iterations") {
        c.max_iterations = static_cast<int>(parse_double(key, value));
    } else if (key == "convergence_tolerance") {
        c.convergence_tolerance = parse_double(key, value);
    } else if (key == "design_reuse_std") {
        c.design_reuse_std = parse_double(key, value);
    } else if (key == "design_rate_hz") {
        c.design_rate_hz = parse_double(key, value);
    } else if (key == "output_rate_hz") {
        c.output_rate_hz = parse_double(key, value);
    } else if (key == "max_imu_gap_s") {
        c.max_imu_gap_s = parse_double(key, value);
    } else if (key == "gnss_time_offset_ms") {
        c.gnss_time_offset_s = parse_double(key, value) * 1e-3;
    } else if (key == "imu_axes") {
        try {
            c.imu_mounting.axes_sb = parse_imu_axes(value);
        } catch (const std::invalid_argument &e) {
            throw bad(key, value, e.what());
        }
    } else if (key == "imu_mounting_deg") {
        c.imu_mounting.euler_rad = parse_vector3(key, value) * kDeg; // roll, pitch, yaw
    } else if (key == "initial_heading_offset_deg") {
        c.initial_heading_offset_rad = parse_double(key, value) * kDeg;
    } else if (key == "heading_search") {
        c.heading_search = parse_bool(key, value);
    } else if (key == "imu_grade") {
        ImuGrade g = ImuGrade::Navigation;
        if (value == "navigation") {
            g = ImuGrade::Navigation;
        } else if (value == "tactical") {
            g = ImuGrade::Tactical;
        } else if (value == "mems") {
            g = ImuGrade::Mems;
        } else if (value == "consumer") {
            g = ImuGrade::Consumer;
        } else {
            throw bad(key, value, "expected navigation, tactical, mems or consumer");
        }
        apply_imu_grade(c, g);
    } else if (key == "smoother") {
        c.smoother = parse_bool(key, value);
    } else if (key == "noise_model") {
        if (value == "estimate") {
            c.noise_model = NoiseModelMode::Estimate;
        } else if (value == "fixed") {
            c.noise_model = NoiseModelMode::Fixed;
        } else {
            throw bad(key, value, "expected estimate or fixed");
        }
    } else if (key == "threads") {
        c.threads = static_cast<int>(parse_double(key, value));
    } else {
        std::string keys;
        for (const auto &k : setting_keys()) {
            keys += (keys.empty() ? "" : ", ") + k;
        }
        throw std::invalid_argument("unknown setting \"" + std::string(key) + "\"; known settings: " + keys);
    }
}

std::string to_string(ImuGrade grade) {
    switch (grade) {
    case ImuGrade::Navigation:
        return "navigation";
    case ImuGrade::Tactical:
        return "tactical";
    case ImuGrade::Mems:
        return "mems";
    case ImuGrade::Consumer:
        break;
    }
    return "consumer";
}

namespace {

// Typical figures of each grade (Groves 2013 §4.4, tables 4.1 and 4.2; Titterton & Weston
// 2004 ch. 8): its noise (the settings of the estimated noise model, the centre of its prior),
// and sensor-error priors wide enough for the grade's turn-on biases and scale factors.
struct Preset {
    double arw_deg_per_sqrt_h, vrw_mps_per_sqrt_h, gyro_bi_deg_per_h, accel_bi_mgal, tau_s;
    double accel_prior_mgal, gyro_prior_deg_per_h, scale_prior_ppm, arc_s;
};

const Preset &preset(ImuGrade grade) {
    static constexpr Preset kPresets[] = {
        {0.003, 0.03, 0.027, 15.0, 14400.0, 5000.0, 100.0, 10000.0, 60.0}, // navigation
        {0.1, 0.05, 1.0, 50.0, 3600.0, 10000.0, 300.0, 10000.0, 60.0},     // tactical
        {0.3, 0.1, 10.0, 200.0, 600.0, 50000.0, 2000.0, 20000.0, 30.0},    // mems
        {1.0, 0.3, 50.0, 1000.0, 300.0, 100000.0, 5000.0, 50000.0, 10.0},  // consumer
    };
    return kPresets[static_cast<int>(grade)];
}

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

} // namespace

void apply_grade_noise_figures(AdjustConfig &c, ImuGrade grade) {
    const Preset &p = preset(grade);
    c.arw_rad_per_sqrt_s = p.arw_deg_per_sqrt_h * kRadPerDeg / 60.0;
    c.vrw_mps_per_sqrt_s = p.vrw_mps_per_sqrt_h / 60.0;
    c.gyro_bias_instability_radps = p.gyro_bi_deg_per_h * kRadPerDeg / 3600.0;
    c.accel_bias_instability_mps2 = p.accel_bi_mgal * 1e-5;
}

void apply_imu_grade(AdjustConfig &c, ImuGrade grade) {
    const Preset &p = preset(grade);
    c.imu_grade = grade;
    apply_grade_noise_figures(c, grade);
    c.bias_correlation_time_s = p.tau_s;
    c.accel_bias_prior_mps2 = p.accel_prior_mgal * 1e-5;
    c.gyro_bias_prior_radps = p.gyro_prior_deg_per_h * kRadPerDeg / 3600.0;
    c.scale_prior = p.scale_prior_ppm * 1e-6;
    c.arc_length_s = p.arc_s;
}

void validate(const AdjustConfig &c) {
    auto require = [](bool ok, const std::string &what) {
        if (!ok) {
            throw std::invalid_argument("invalid adjustment settings: " + what);
        }
    };
    require(!c.smoother || c.noise_model != NoiseModelMode::Estimate ||
                (c.arw_rad_per_sqrt_s > 0.0 && c.vrw_mps_per_sqrt_s > 0.0 && c.gyro_bias_instability_radps > 0.0 &&
                 c.accel_bias_instability_mps2 > 0.0),
            "noise_model estimate starts from the noise figures: arw, vrw and both bias instabilities must be "
            "positive (or set noise_model: fixed)");
    require(c.arc_length_s == 0.0 || c.arc_length_s >= 1.0, "arc_length_s must be 0 (one arc) or at least 1 s");
    require(c.arw_rad_per_sqrt_s > 0.0, "arw_deg_per_sqrt_h must be positive");
    require(c.vrw_mps_per_sqrt_s > 0.0, "vrw_mps_per_sqrt_h must be positive");
    require(c.gyro_bias_instability_radps >= 0.0 && c.accel_bias_instability_mps2 >= 0.0,
            "bias instabilities must not be negative");
    require(c.bias_correlation_time_s > 0.0, "bias_correlation_time_s must be positive");
    require(c.accel_bias_prior_mps2 > 0.0 && c.gyro_bias_prior_radps > 0.0 && c.scale_prior > 0.0 &&
                c.g_sens_prior > 0.0 && c.lever_arm_prior_m > 0.0,
            "a-priori standard deviations must be positive");
    require(c.dgps_std_scale > 0.0, "dgps_std_scale must be positive");
    require(c.dgps_correlated_std_m.minCoeff() >= 0.0 && c.dgps_correlated_std_m.maxCoeff() < 100.0,
            "dgps_correlated_std_m must be two std in [0, 100) m");
    require(c.dgps_correlation_time_s > 0.0, "dgps_correlation_time_s must be positive");
    require(c.zupt_std_mps >= 0.0 && c.zupt_std_mps < 10.0,
            "zupt_std_mps must be in [0, 10) m/s (0: no zero-velocity updates)");
    require(!c.smoother || c.noise_model != NoiseModelMode::Estimate || c.dgps_correlated_std_m.minCoeff() > 0.0,
            "noise_model estimate starts from dgps_correlated_std_m: both must be positive (or set noise_model: "
            "fixed)");
    require(c.dgps_std_scale_single > 0.0 && c.dgps_std_scale_dgps > 0.0 && c.dgps_std_scale_float > 0.0,
            "dgps_std_scale_single, _dgps and _float must be positive");
    require(c.global_test_alpha > 0.0 && c.global_test_alpha < 0.5, "global_test_alpha must be in (0, 0.5)");
    require(c.outlier_alpha > 0.0 && c.outlier_alpha < 0.5, "outlier_alpha must be in (0, 0.5)");
    require(c.max_rejection_rounds >= 0, "max_rejection_rounds must not be negative");
    require(c.max_iterations >= 1, "max_iterations must be at least 1");
    require(c.convergence_tolerance > 0.0, "convergence_tolerance must be positive");
    require(c.design_reuse_std >= 0.0, "design_reuse_std must not be negative");
    require(c.design_rate_hz >= 0.0, "design_rate_hz must not be negative");
    require(c.output_rate_hz >= 0.0, "output_rate_hz must not be negative");
    require(c.max_imu_gap_s > 0.0, "max_imu_gap_s must be positive");
    require(std::abs(c.gnss_time_offset_s) <= 1.0, "gnss_time_offset_ms must lie within -1000 and 1000");
    require(c.threads >= 0, "threads must not be negative");
    require(c.lever_arm_m.allFinite() && c.lever_arm_m.norm() < 100.0, "lever_arm_m must be finite and under 100 m");
}

} // namespace geotraj::adjust
