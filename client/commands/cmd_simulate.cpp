// `geotraj simulate`: a survey flight from the navigation core's simulator, written as an LCM
// log file (mission OPEN, IMU and DGPS messages in time order, CLOSE) that lcm-logplayer
// replays into geotrajd, plus the truth in the KF-GINS .nav format and, with --kfgins, the
// IMU and GNSS text files that `geotraj adjust` reads.
#include "client/commands/command.hpp"
#include "client/formats/flight_log.hpp"
#include "service/nav/attitude.hpp"
#include "service/sim/dgps_simulator.hpp"
#include "service/sim/imu_simulator.hpp"
#include "service/sim/reference_trajectory.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace geotraj::client {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct SimulateOptions {
    std::string preset = "navigation";
    double duration_s = 600.0;
    int lines = 3;
    uint64_t seed = 1;
    double imu_rate_hz = 200.0;
    double dgps_rate_hz = 1.0;
    std::string mission;
    std::string source = "SIM";
    std::vector<double> lever_arm_m;
    std::string out_path;
    std::string truth_path;
    std::string kfgins_dir;
};

// A text file opened for writing, closed on every path.
struct TextFile {
    explicit TextFile(const std::string &path) : f(std::fopen(path.c_str(), "w")) {
        if (f == nullptr) {
            throw std::runtime_error("cannot write " + path);
        }
    }
    ~TextFile() {
        if (f != nullptr) {
            std::fclose(f);
        }
    }
    TextFile(const TextFile &) = delete;
    TextFile &operator=(const TextFile &) = delete;
    std::FILE *f;
};

using nav::gps_sow_of;
using nav::gps_week_of;

int run_simulate(const SimulateOptions &o0) {
    SimulateOptions o = o0;
    if (o.mission.empty()) {
        o.mission = "sim-" + o.preset + "-" + std::to_string(o.seed);
    }
    if (!o.lever_arm_m.empty() && o.lever_arm_m.size() != 3) {
        throw std::invalid_argument("--lever-arm needs three numbers x,y,z (m, body FRD)");
    }
    sim::FlightPlan plan;
    plan.lines = o.lines;
    plan.duration_s = o.duration_s;
    // lines long enough that `lines` of them with their ~70 s turns fill the duration
    plan.line_length_m = std::max(2000.0, (o.duration_s - 70.0 * (o.lines - 1)) / o.lines * plan.speed_mps);
    const sim::ReferenceTrajectory traj(plan);

    sim::ImuSimConfig imu_cfg = sim::imu_preset(o.preset);
    imu_cfg.rate_hz = o.imu_rate_hz;
    imu_cfg.seed = o.seed;
    const sim::ImuSimResult imu = sim::simulate_imu(traj, imu_cfg);
    sim::DgpsSimConfig dgps_cfg;
    dgps_cfg.rate_hz = o.dgps_rate_hz;
    dgps_cfg.imu_rate_hz = o.imu_rate_hz;
    dgps_cfg.t0_utime = imu_cfg.t0_utime;
    dgps_cfg.seed = o.seed + 1000;
    if (!o.lever_arm_m.empty()) {
        dgps_cfg.lever_arm_b_m = {o.lever_arm_m[0], o.lever_arm_m[1], o.lever_arm_m[2]};
    }
    const sim::DgpsSimResult dgps = sim::simulate_dgps(traj, dgps_cfg);

    // The LCM log: OPEN, samples in time order (a fix before the IMU sample of the same time), CLOSE.
    FlightLogHeader header{o.mission, o.source, {}};
    if (!o.lever_arm_m.empty()) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.6f", o.lever_arm_m[0], o.lever_arm_m[1], o.lever_arm_m[2]);
        header.settings.emplace_back("lever_arm_m", buf);
    }
    const FlightLogCounts log = write_flight_log(o.out_path, header, imu.samples, dgps.fixes, "simulate");
    const int64_t t0 = imu_cfg.t0_utime;
    const int64_t t_end = imu.samples.back().utime;

    // Truth at every IMU epoch (and the start), KF-GINS .nav: week sow lat lon h vn ve vd roll pitch yaw.
    auto write_truth = [&](const std::string &path) {
        TextFile out(path);
        for (std::size_t k = 0; k <= imu.samples.size(); ++k) {
            const int64_t u = k == 0 ? t0 : imu.samples[k - 1].utime;
            const nav::NavState x = sim::truth_state(traj, static_cast<double>(u - t0) * 1e-6, t0);
            const nav::Euler e = nav::quat_to_euler(x.q_bn);
            std::fprintf(out.f, "%lld %.6f %.11f %.11f %.6f %.9f %.9f %.9f %.9f %.9f %.9f\n",
                         static_cast<long long>(gps_week_of(u)), gps_sow_of(u), x.pos.lat_rad * kRadToDeg,
                         x.pos.lon_rad * kRadToDeg, x.pos.h_m, x.vel_n.x(), x.vel_n.y(), x.vel_n.z(),
                         e.roll_rad * kRadToDeg, e.pitch_rad * kRadToDeg, e.yaw_rad * kRadToDeg);
        }
    };
    if (!o.truth_path.empty()) {
        write_truth(o.truth_path);
    }
    if (!o.kfgins_dir.empty()) {
        std::filesystem::create_directories(o.kfgins_dir);
        {
            TextFile out(o.kfgins_dir + "/imu.txt");
            for (const nav::ImuSample &s : imu.samples) {
                std::fprintf(out.f, "%.6f %.15e %.15e %.15e %.15e %.15e %.15e\n", gps_sow_of(s.utime), s.dtheta_b.x(),
                             s.dtheta_b.y(), s.dtheta_b.z(), s.dvel_b.x(), s.dvel_b.y(), s.dvel_b.z());
            }
        }
        {
            TextFile out(o.kfgins_dir + "/gnss.txt");
            for (const nav::DgpsFix &f : dgps.fixes) {
                std::fprintf(out.f, "%.6f %.11f %.11f %.6f %.4f %.4f %.4f\n", gps_sow_of(f.utime),
                             f.pos.lat_rad * kRadToDeg, f.pos.lon_rad * kRadToDeg, f.pos.h_m, f.std_ned_m.x(),
                             f.std_ned_m.y(), f.std_ned_m.z());
            }
        }
        write_truth(o.kfgins_dir + "/truth.nav");
    }
    std::printf("mission %s (source %s): %zu IMU samples at %.0f Hz, %zu DGPS fixes, %lld log events; GPS week "
                "%lld, %.3f to %.3f s\n",
                o.mission.c_str(), o.source.c_str(), imu.samples.size(), o.imu_rate_hz, dgps.fixes.size(),
                static_cast<long long>(log.events), static_cast<long long>(gps_week_of(t0)), gps_sow_of(t0),
                gps_sow_of(t_end));
    return 0;
}

} // namespace

Command add_simulate_command(CLI::App &app) {
    auto o = std::make_shared<SimulateOptions>();
    CLI::App *sub = app.add_subcommand("simulate", "Simulate a survey flight into an LCM log file (and truth)");
    sub->add_option("--preset", o->preset, "IMU errors: navigation, tactical-mems, bias-only or perfect")
        ->check(CLI::IsMember(sim::imu_preset_names()));
    sub->add_option("--duration", o->duration_s, "Flight duration, s")->check(CLI::Range(60.0, 36000.0));
    sub->add_option("--lines", o->lines, "Survey lines (joined by 180 deg turns)")->check(CLI::Range(1, 100));
    sub->add_option("--seed", o->seed, "Seed of every random draw");
    sub->add_option("--imu-rate", o->imu_rate_hz, "IMU rate, Hz")->check(CLI::IsMember({100.0, 200.0, 400.0, 500.0}));
    sub->add_option("--dgps-rate", o->dgps_rate_hz, "DGPS rate, Hz")->check(CLI::IsMember({1.0, 2.0, 5.0, 10.0}));
    sub->add_option("--mission", o->mission, "Mission name (default sim-PRESET-SEED)");
    sub->add_option("--source", o->source, "Platform name (default SIM)");
    sub->add_option("--lever-arm", o->lever_arm_m, "Antenna from the IMU centre, x,y,z m (body FRD)")
        ->delimiter(',')
        ->expected(3);
    sub->add_option("--out", o->out_path, "The LCM log file to write")->required();
    sub->add_option("--truth", o->truth_path, "Write the truth as a KF-GINS .nav file");
    sub->add_option("--kfgins", o->kfgins_dir, "Also write imu.txt, gnss.txt and truth.nav into this folder");
    return {sub, [o] { return run_simulate(*o); }};
}

} // namespace geotraj::client
