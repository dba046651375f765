// geotraj adjust against KF-GINS (i2Nav-WHU's EKF GNSS/INS, an independent program) on the same
// KF-GINS text files, side by side in one run (prints figures; no pass/fail). Issue 12's
// acceptance asks for geotraj's CPU time <= 0.5x KF-GINS's on both cases:
//  A  a 21-minute (1260 s) 100 Hz navigation-grade flight from `geotraj simulate` (zero lever
//     arm); KF-GINS gets the simulator's true initial state and the navigation preset's noise;
//  B  ../shared/data/gnss-ins-sim/dev-mems-ground/ (MEMS, 100 Hz, 1328 s, lever arm, two
//     outages), gunzipped into the temporary folder; geotraj runs with --gps-week 2350 --set
//     lever_arm_m=-0.30,0.10,-1.20 only, KF-GINS with its README's true initial state and noise
//     ("config A").
// A third row, "told", runs geotraj with what KF-GINS is told of the IMU noise and the noise
// model fixed: the cost of the engine without the estimate of its noise model.
// Each program runs as a child process measured by wait4: wall time, CPU time (user + system),
// peak RSS and the bytes it wrote; the CPU ratio geotraj / KF-GINS; for geotraj the engine's own
// split of its time (the summary's processing-time line) and what lies outside it (parse, start
// and exit: the process's wall time minus the engine's). After all timed runs (so that this
// process is still small when it forks them: a child's ru_maxrss starts from its parent's peak),
// untimed and for information, the position errors of all three against the truth through geotraj's
// truth comparison (geotraj adjust --truth run again; KF-GINS's KF_GINS_Navresult.nav read as a
// .nav file).
//
// KF-GINS is never part of this repository: build it elsewhere, e.g. in /tmp/kfgins, and run by hand:
//     build/tests/bench/kf_gins_bench --kf-gins /tmp/kfgins/src/bin/KF-GINS [--data ../shared/data]
//                                     [--skip-accuracy]
// Wall times are meaningful on an idle machine only; CPU times also under load.
#include "../support/temp_dir.hpp"
#include "bench_process.hpp"
#include "client/formats/truth_nav.hpp"
#include "client/trajectory/truth_comparison.hpp"
#include "service/sim/dgps_simulator.hpp"
#include "service/sim/imu_simulator.hpp"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace geotraj::bench;
namespace fs = std::filesystem;
using Vec3 = std::array<double, 3>;

constexpr int kImuRateHz = 100;
constexpr double kFlightA_s = 1260.0;
constexpr double kSecondsPerHour = 3600.0;

struct Options {
    std::string kf_gins;
    std::string data = GEOTRAJ_SHARED_DATA;
    bool accuracy = true;
};

// The state at the start, as KF-GINS wants it: degrees, metres, m/s, ZYX Euler angles in degrees.
struct InitialState {
    Vec3 pos{}; // latitude, longitude (deg), ellipsoidal height (m)
    Vec3 vel{}; // north, east, down, m/s
    Vec3 att{}; // roll, pitch, yaw, deg
};

// What a KF-GINS run needs besides the file paths, in the units of its YAML keys.
struct KfGinsSetup {
    Vec3 init_pos_std{};         // m, N E D
    Vec3 init_vel_std{};         // m/s
    Vec3 init_att_std{};         // deg
    Vec3 init_gyro_bias_std{};   // deg/h
    Vec3 init_accel_bias_std{};  // mGal
    Vec3 init_gyro_scale_std{};  // ppm
    Vec3 init_accel_scale_std{}; // ppm
    Vec3 arw{};                  // deg/sqrt(h)
    Vec3 vrw{};                  // m/s/sqrt(h)
    Vec3 gyro_bias_std{};        // deg/h, Gauss-Markov sigma
    Vec3 accel_bias_std{};       // mGal
    Vec3 gyro_scale_std{};       // ppm
    Vec3 accel_scale_std{};      // ppm
    double corr_time_h = 1.0;    // of all the Gauss-Markov states
    Vec3 lever_arm{};            // antenna from the IMU centre, m, body FRD
};

// One case: the text files both programs read, the truth, and how each program is told the rest.
struct Case {
    std::string name;
    fs::path dir; // the case's temporary folder
    fs::path imu, gnss, truth;
    std::vector<std::string> geotraj_flags;
    KfGinsSetup kf;
};

// One program's timed run.
struct Run {
    Measured m;
    double written_mib = 0.0;
    std::string stages;
};

// The last `n` lines of a log, for an error message.
std::string log_tail(const fs::path &log, std::size_t n = 15) {
    std::ifstream in(log);
    std::vector<std::string> lines;
    std::string line;
    while (std::getline(in, line)) {
        lines.push_back(line);
    }
    std::string out;
    for (std::size_t i = lines.size() > n ? lines.size() - n : 0; i < lines.size(); ++i) {
        out += "\n    " + lines[i];
    }
    return out;
}

// Throws when a measured child failed, naming it, its exit code and the end of its log.
void require_ok(const Measured &m, const std::string &what, const fs::path &log) {
    if (m.exit_code != 0) {
        throw std::runtime_error(what + " failed (exit " + std::to_string(m.exit_code) +
                                 "); the end of its output:" + log_tail(log));
    }
}

void require_file(const fs::path &p, const std::string &what) {
    if (!fs::is_regular_file(p)) {
        throw std::runtime_error(what + " not found: " + p.string());
    }
}

double mib(double bytes) { return bytes / (1024.0 * 1024.0); }

// Bytes of the regular files in a folder, MiB.
double folder_mib(const fs::path &dir) {
    double bytes = 0.0;
    for (const fs::directory_entry &e : fs::directory_iterator(dir)) {
        if (e.is_regular_file()) {
            bytes += static_cast<double>(e.file_size());
        }
    }
    return mib(bytes);
}

// The numbers of one whitespace-separated text line.
std::vector<double> numbers(const std::string &line) {
    std::istringstream in(line);
    std::vector<double> v;
    double x = 0.0;
    while (in >> x) {
        v.push_back(x);
    }
    return v;
}

// The time (s of week) of the first row of a KF-GINS IMU file.
double first_imu_sow(const fs::path &imu) {
    std::ifstream in(imu);
    std::string line;
    if (!std::getline(in, line) || numbers(line).size() < 7) {
        throw std::runtime_error("no IMU row in " + imu.string());
    }
    return numbers(line)[0];
}

// The truth row at `sow` (a .nav file: [week] sow lat lon h vn ve vd roll pitch yaw, degrees).
InitialState truth_at(const fs::path &truth, double sow) {
    std::ifstream in(truth);
    std::string line;
    while (std::getline(in, line)) {
        const std::vector<double> v = numbers(line);
        if (v.size() != 10 && v.size() != 11) {
            continue;
        }
        const std::size_t c = v.size() == 11 ? 1 : 0;
        if (std::abs(v[c] - sow) < 1e-6) {
            return {{v[c + 1], v[c + 2], v[c + 3]}, {v[c + 4], v[c + 5], v[c + 6]}, {v[c + 7], v[c + 8], v[c + 9]}};
        }
    }
    throw std::runtime_error("no truth row at " + std::to_string(sow) + " s in " + truth.string());
}

std::string yaml_number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", x);
    return buf;
}

std::string yaml_vec(const Vec3 &v) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "[ %.12g, %.12g, %.12g ]", v[0], v[1], v[2]);
    return buf;
}

// Our own KF-GINS configuration (its YAML keys; initial IMU errors zero, all 7 IMU columns).
void write_kf_gins_config(const fs::path &path, const Case &c, const fs::path &out_dir, double start_sow,
                          const InitialState &x0) {
    const KfGinsSetup &k = c.kf;
    std::ofstream out(path);
    char start[64];
    std::snprintf(start, sizeof start, "%.6f", start_sow);
    out << "# kf_gins_bench, case " << c.name << "\n"
        << "imupath: \"" << c.imu.string() << "\"\n"
        << "gnsspath: \"" << c.gnss.string() << "\"\n"
        << "outputpath: \"" << out_dir.string() << "\"\n"
        << "imudatalen: 7\n"
        << "imudatarate: " << kImuRateHz << "\n"
        << "starttime: " << start << "\n"
        << "endtime: -1\n"
        << "initpos: " << yaml_vec(x0.pos) << "\n"
        << "initvel: " << yaml_vec(x0.vel) << "\n"
        << "initatt: " << yaml_vec(x0.att) << "\n"
        << "initgyrbias: [ 0, 0, 0 ]\ninitaccbias: [ 0, 0, 0 ]\ninitgyrscale: [ 0, 0, 0 ]\ninitaccscale: [ 0, 0, 0 ]\n"
        << "initposstd: " << yaml_vec(k.init_pos_std) << "\n"
        << "initvelstd: " << yaml_vec(k.init_vel_std) << "\n"
        << "initattstd: " << yaml_vec(k.init_att_std) << "\n"
        << "initbgstd: " << yaml_vec(k.init_gyro_bias_std) << "\n"
        << "initbastd: " << yaml_vec(k.init_accel_bias_std) << "\n"
        << "initsgstd: " << yaml_vec(k.init_gyro_scale_std) << "\n"
        << "initsastd: " << yaml_vec(k.init_accel_scale_std) << "\n"
        << "imunoise:\n"
        << "  arw: " << yaml_vec(k.arw) << "\n"
        << "  vrw: " << yaml_vec(k.vrw) << "\n"
        << "  gbstd: " << yaml_vec(k.gyro_bias_std) << "\n"
        << "  abstd: " << yaml_vec(k.accel_bias_std) << "\n"
        << "  gsstd: " << yaml_vec(k.gyro_scale_std) << "\n"
        << "  asstd: " << yaml_vec(k.accel_scale_std) << "\n"
        << "  corrtime: " << yaml_number(k.corr_time_h) << "\n"
        << "antlever: " << yaml_vec(k.lever_arm) << "\n";
    if (!out) {
        throw std::runtime_error("cannot write " + path.string());
    }
}

Vec3 all(double v) { return {v, v, v}; }

// Case A: `geotraj simulate` writes the KF-GINS files and the truth; KF-GINS is told the
// navigation preset's errors (sim::imu_preset) in its units. The preset draws a constant turn-on
// bias and a Gauss-Markov bias of the same sigma, so the initial bias std is sigma * sqrt(2).
Case simulated_case(const fs::path &dir) {
    const std::string exe = GEOTRAJ_EXE;
    const fs::path files = dir / "kfgins";
    const fs::path log = dir / "simulate.txt";
    const Measured sim = run_measured({exe, "simulate", "--preset", "navigation", "--duration",
                                       std::to_string(kFlightA_s), "--imu-rate", std::to_string(kImuRateHz), "--seed",
                                       "1", "--out", (dir / "flight.lcm").string(), "--kfgins", files.string()},
                                      log.string());
    require_ok(sim, "geotraj simulate", log);
    fs::remove(dir / "flight.lcm");

    namespace sim_ns = geotraj::sim;
    const sim_ns::ImuSimConfig p = sim_ns::imu_preset("navigation");
    const sim_ns::DgpsSimConfig gnss;
    Case c;
    c.name = "A";
    c.dir = dir;
    c.imu = files / "imu.txt";
    c.gnss = files / "gnss.txt";
    c.truth = files / "truth.nav";
    KfGinsSetup &k = c.kf;
    k.init_pos_std = {gnss.noise_std_ned_m.x(), gnss.noise_std_ned_m.y(), gnss.noise_std_ned_m.z()};
    k.init_vel_std = all(0.01);
    k.init_att_std = {0.01, 0.01, 0.02};
    const double gyro_bias_degph = p.gyro_bias_gm_sigma_radps / sim_ns::kRadpsPerDegph;
    const double accel_bias_mgal = p.accel_bias_gm_sigma_mps2 / sim_ns::kMps2PerMilliGal;
    k.init_gyro_bias_std = all(std::hypot(p.gyro_bias_std_radps / sim_ns::kRadpsPerDegph, gyro_bias_degph));
    k.init_accel_bias_std = all(std::hypot(p.accel_bias_std_mps2 / sim_ns::kMps2PerMilliGal, accel_bias_mgal));
    k.init_gyro_scale_std = all(p.gyro_scale_std / sim_ns::kPerPpm);
    k.init_accel_scale_std = all(p.accel_scale_std / sim_ns::kPerPpm);
    k.arw = all(p.gyro_arw_rad_per_sqrts / sim_ns::kRadPerSqrtsPerDegPerSqrth);
    k.vrw = all(p.accel_vrw_mps_per_sqrts / sim_ns::kMpsPerSqrtsPerMpsPerSqrth);
    k.gyro_bias_std = all(gyro_bias_degph);
    k.accel_bias_std = all(accel_bias_mgal);
    k.gyro_scale_std = k.init_gyro_scale_std;
    k.accel_scale_std = k.init_accel_scale_std;
    k.corr_time_h = p.gyro_bias_gm_tau_s / kSecondsPerHour;
    k.lever_arm = {0.0, 0.0, 0.0}; // simulate without --lever-arm
    return c;
}

// Case B: the shared dev-mems-ground files, gunzipped; KF-GINS's settings are its README's
// ("FOR KF-GINS-STYLE PROCESSING", config "A": the generator's noise values).
Case shared_case(const fs::path &dir, const fs::path &data) {
    const fs::path src = data / "gnss-ins-sim" / "dev-mems-ground";
    const char *gzip = fs::exists("/usr/bin/gzip") ? "/usr/bin/gzip" : "/bin/gzip";
    for (const char *name : {"imu.txt", "gnss.txt", "truth.txt"}) {
        const fs::path gz = src / (std::string(name) + ".gz");
        require_file(gz, "case B data");
        const Measured m = run_measured({gzip, "-dc", gz.string()}, (dir / name).string());
        require_ok(m, "gzip -dc " + gz.string(), dir / name);
    }
    Case c;
    c.name = "B";
    c.dir = dir;
    c.imu = dir / "imu.txt";
    c.gnss = dir / "gnss.txt";
    c.truth = dir / "truth.txt";
    c.geotraj_flags = {"--gps-week", "2350", "--set", "lever_arm_m=-0.30,0.10,-1.20"};
    KfGinsSetup &k = c.kf;
    k.init_pos_std = {0.03, 0.03, 0.05};
    k.init_vel_std = all(0.01);
    k.init_att_std = {0.01, 0.01, 0.02};
    k.init_gyro_bias_std = all(4.0);
    k.init_accel_bias_std = all(750.0);
    k.init_gyro_scale_std = all(500.0);
    k.init_accel_scale_std = all(400.0);
    k.arw = all(0.15);
    k.vrw = all(0.05);
    k.gyro_bias_std = all(1.0);
    k.accel_bias_std = all(29.42);
    k.gyro_scale_std = all(400.0);
    k.accel_scale_std = all(300.0);
    k.corr_time_h = 300.0 / kSecondsPerHour;
    k.lever_arm = {-0.30, 0.10, -1.20};
    return c;
}

// Accuracy of a .nav trajectory (KF-GINS's output) against the truth, by geotraj's comparison.
geotraj::client::TruthComparison nav_accuracy(const fs::path &nav, const fs::path &truth) {
    const std::vector<geotraj::nav::NavState> t = geotraj::client::read_truth_nav(truth.string(), std::nullopt);
    geotraj::client::TruthComparer comparer(t);
    for (const geotraj::nav::NavState &x : geotraj::client::read_truth_nav(nav.string(), std::nullopt)) {
        geotraj::adjust::TrajectoryEpoch e;
        e.state = x; // no std: the comparison leaves out error/std
        comparer.add(e);
    }
    return comparer.result();
}

// The numbers after `prefix` on the first line of `log` that starts with it (none when no line does).
std::vector<double> numbers_after(const fs::path &log, const std::string &prefix) {
    const std::string line = line_starting(log.string(), prefix);
    return line.empty() ? std::vector<double>{} : numbers(line.substr(prefix.size()));
}

// The first number after `prefix` (NaN when none).
double number_after(const fs::path &log, const std::string &prefix) {
    const std::vector<double> v = numbers_after(log, prefix);
    return v.empty() ? std::nan("") : v[0];
}

std::string load_average() {
    std::ifstream in("/proc/loadavg");
    std::string a, b, c;
    in >> a >> b >> c;
    return a + " " + b + " " + c;
}

void print_row(const Case &c, const char *program, const Run &r, double ratio) {
    char ratio_text[32] = "-";
    if (ratio > 0.0) {
        std::snprintf(ratio_text, sizeof ratio_text, "%.2f", ratio);
    }
    std::printf("  %-4s %-8s %7.2f %7.2f %9s %8.1f %8.1f   %s\n", c.name.c_str(), program, r.m.wall_s, r.m.cpu_s,
                ratio_text, r.m.peak_rss_mib, r.written_mib, r.stages.c_str());
}

fs::path kf_gins_out(const Case &c) { return c.dir / "kf-gins-out"; }

std::vector<std::string> geotraj_adjust_argv(const Case &c) {
    std::vector<std::string> argv{GEOTRAJ_EXE, "adjust",        "--imu", c.imu.string(),
                                  "--gnss",    c.gnss.string(), "--out", (c.dir / "traj.csv").string()};
    argv.insert(argv.end(), c.geotraj_flags.begin(), c.geotraj_flags.end());
    return argv;
}

// The engine's split of a geotraj run (its processing-time line) and what lies outside it.
std::string stage_split(const Run &r, const fs::path &log) {
    char outside[96];
    std::snprintf(outside, sizeof outside, "outside the engine (parse, start, exit) %.3f s wall; ",
                  r.m.wall_s - number_after(log, "processing time:"));
    return outside + line_starting(log.string(), "processing time");
}

// geotraj told what KF-GINS is told of the IMU noise, the model fixed: ARW, VRW and the bias
// Gauss-Markov sigma and correlation time. geotraj's biases are random walks of that process's
// density 2 sigma^2 / tau (error_dynamics.hpp), a looser model than KF-GINS's Gauss-Markov
// states where the flight is long against tau; KF-GINS's scale-factor processes have no
// counterpart (geotraj's scale factors are constants).
std::vector<std::string> told_noise_flags(const KfGinsSetup &k) {
    auto set = [](const char *key, double value) {
        char text[96];
        std::snprintf(text, sizeof text, "%s=%.9g", key, value);
        return std::vector<std::string>{"--set", text};
    };
    std::vector<std::string> flags{"--set", "noise_model=fixed"};
    for (const auto &f : {set("arw_deg_per_sqrt_h", k.arw[0]), set("vrw_mps_per_sqrt_h", k.vrw[0]),
                          set("gyro_bias_instability_deg_per_h", k.gyro_bias_std[0]),
                          set("accel_bias_instability_mgal", k.accel_bias_std[0]),
                          set("bias_correlation_time_s", k.corr_time_h * kSecondsPerHour)}) {
        flags.insert(flags.end(), f.begin(), f.end());
    }
    return flags;
}

// KF-GINS, then geotraj adjust, then geotraj told KF-GINS's noise figures (told_noise_flags),
// on the case's files; prints their three rows.
void time_case(const Case &c, const Options &o) {
    const double start_sow = first_imu_sow(c.imu);
    const InitialState x0 = truth_at(c.truth, start_sow);
    const fs::path kf_out = kf_gins_out(c);
    fs::create_directories(kf_out);
    const fs::path config = c.dir / "kf-gins.yaml";
    write_kf_gins_config(config, c, kf_out, start_sow, x0);

    Run kf;
    const fs::path kf_log = c.dir / "kf-gins.txt";
    kf.m = run_measured({o.kf_gins, config.string()}, kf_log.string());
    require_ok(kf.m, "KF-GINS (" + config.string() + ")", kf_log);
    const std::string kf_cost = line_starting(kf_log.string(), "Cost ");
    if (kf_cost.empty()) {
        throw std::runtime_error("KF-GINS did not finish; the end of its output:" + log_tail(kf_log));
    }
    kf.written_mib = folder_mib(kf_out);
    kf.stages = "no split; its own clock: " + kf_cost;

    Run gt;
    const fs::path gt_log = c.dir / "adjust.txt";
    gt.m = run_measured(geotraj_adjust_argv(c), gt_log.string());
    require_ok(gt.m, "geotraj adjust", gt_log);
    gt.written_mib = mib(static_cast<double>(fs::file_size(c.dir / "traj.csv")));
    gt.stages = stage_split(gt, gt_log);

    Run told;
    const fs::path told_log = c.dir / "adjust-told.txt";
    std::vector<std::string> told_argv = geotraj_adjust_argv(c);
    const std::vector<std::string> told_flags = told_noise_flags(c.kf);
    told_argv.insert(told_argv.end(), told_flags.begin(), told_flags.end());
    told.m = run_measured(told_argv, told_log.string());
    require_ok(told.m, "geotraj adjust, told the noise", told_log);
    told.written_mib = mib(static_cast<double>(fs::file_size(c.dir / "traj.csv")));
    told.stages = stage_split(told, told_log);

    print_row(c, "KF-GINS", kf, 0.0);
    print_row(c, "geotraj", gt, gt.m.cpu_s / kf.m.cpu_s);
    print_row(c, "told", told, told.m.cpu_s / kf.m.cpu_s);
    std::fflush(stdout);
}

// geotraj's position errors from `adjust --truth` run with `flags` besides the case's; the row.
void print_geotraj_accuracy(const Case &c, const char *label, const std::vector<std::string> &flags,
                            const char *format) {
    const fs::path log = c.dir / (std::string("adjust-truth-") + label + ".txt");
    std::vector<std::string> argv = geotraj_adjust_argv(c);
    argv.insert(argv.end(), flags.begin(), flags.end());
    argv.insert(argv.end(), {"--truth", c.truth.string()});
    require_ok(run_measured(argv, log.string()), "geotraj adjust --truth", log);
    const std::vector<double> rms = numbers_after(log, "  position rms m");
    const std::vector<double> max = numbers_after(log, "  position max m");
    if (rms.size() != 3 || max.size() != 3) {
        throw std::runtime_error("no accuracy table in the output of geotraj adjust --truth:" + log_tail(log));
    }
    std::printf(format, c.name.c_str(), label, number_after(log, "accuracy against truth:"), rms[0], rms[1], rms[2],
                number_after(log, "  position rms 3D"), max[0], max[1], max[2]);
}

// Untimed: position errors of the three runs' trajectories against the truth (geotraj adjust
// --truth run again; KF-GINS's output read by this process, after every timed run).
void accuracy_case(const Case &c) {
    const geotraj::client::TruthComparison k = nav_accuracy(kf_gins_out(c) / "KF_GINS_Navresult.nav", c.truth);
    const char *format = "  %-4s %-8s %7.0f   %7.4f %7.4f %7.4f %8.4f   %7.3f %7.3f %7.3f\n";
    std::printf(format, c.name.c_str(), "KF-GINS", static_cast<double>(k.epochs), k.pos_rms_ned_m.x(),
                k.pos_rms_ned_m.y(), k.pos_rms_ned_m.z(), k.pos_rms_3d_m, k.pos_max_ned_m.x(), k.pos_max_ned_m.y(),
                k.pos_max_ned_m.z());
    print_geotraj_accuracy(c, "geotraj", {}, format);
    print_geotraj_accuracy(c, "told", told_noise_flags(c.kf), format);
    std::fflush(stdout);
}

} // namespace

int main(int argc, char **argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string key = argv[i];
        if (key == "--kf-gins" && i + 1 < argc) {
            o.kf_gins = argv[++i];
        } else if (key == "--data" && i + 1 < argc) {
            o.data = argv[++i];
        } else if (key == "--skip-accuracy") {
            o.accuracy = false;
        } else {
            std::fprintf(stderr, "usage: kf_gins_bench --kf-gins PATH-TO-KF-GINS-BINARY [--data SHARED-DATA-DIR] "
                                 "[--skip-accuracy]\n");
            return 2;
        }
    }
    if (o.kf_gins.empty()) {
        std::fprintf(stderr, "kf_gins_bench: --kf-gins PATH is required (KF-GINS built outside the repository)\n");
        return 1;
    }
    try {
        o.kf_gins = fs::absolute(o.kf_gins).string();
        if (!fs::is_regular_file(o.kf_gins) || access(o.kf_gins.c_str(), X_OK) != 0) {
            throw std::runtime_error("KF-GINS binary not found or not executable: " + o.kf_gins);
        }
        const fs::path b_data = fs::path(o.data) / "gnss-ins-sim" / "dev-mems-ground";
        if (!fs::is_directory(b_data)) {
            throw std::runtime_error("case B data not found: " + b_data.string() + " (pass --data)");
        }
        std::printf("geotraj adjust vs KF-GINS (%s), KF-GINS text files, %d Hz IMU; %u hardware threads; load "
                    "average %s\n",
                    o.kf_gins.c_str(), kImuRateHz, std::thread::hardware_concurrency(), load_average().c_str());
        std::printf("  case A: a simulated navigation-grade flight, %.0f s (geotraj simulate --preset navigation "
                    "--seed 1)\n",
                    kFlightA_s);
        std::printf("  case B: %s\n", b_data.string().c_str());
        const geotraj::test::TempDir dir_a;
        const geotraj::test::TempDir dir_b;
        const std::vector<Case> cases{simulated_case(dir_a.path()), shared_case(dir_b.path(), o.data)};
        std::printf("  %-4s %-8s %7s %7s %9s %8s %8s   %s\n", "case", "program", "wall_s", "cpu_s", "cpu_ratio",
                    "peak_MiB", "out_MiB", "stages");
        for (const Case &c : cases) {
            time_case(c, o);
        }
        std::printf("told = geotraj with KF-GINS's IMU noise figures and noise_model fixed (what KF-GINS is told; "
                    "geotraj estimates them otherwise)\n");
        std::printf("cpu_ratio = geotraj CPU / KF-GINS CPU (user + system, whole process); peak_MiB = the child's "
                    "ru_maxrss, which Linux floors at this process's own peak at the fork (%.1f MiB); load average "
                    "after the timed runs %s\n",
                    peak_rss_mib("self"), load_average().c_str());
        if (o.accuracy) {
            std::printf("\naccuracy against the truth (untimed; geotraj's truth comparison for all), position in m:\n");
            std::printf("  %-4s %-8s %7s   %7s %7s %7s %8s   %7s %7s %7s\n", "case", "program", "epochs", "rms_N",
                        "rms_E", "rms_D", "rms_3D", "max_N", "max_E", "max_D");
            for (const Case &c : cases) {
                accuracy_case(c);
            }
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "kf_gins_bench: %s\n", e.what());
        return 1;
    }
    return 0;
}
