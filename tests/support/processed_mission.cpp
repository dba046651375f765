// Simulated flights stored and processed through the storage API and the worker's JobRunner.
#include "processed_mission.hpp"

#include "service/nav/attitude.hpp"
#include "service/sim/reference_trajectory.hpp"
#include "storage/job_queue.hpp"
#include "storage/mission_repo.hpp"
#include "storage/sample_writer.hpp"
#include "storage/solution_repo.hpp"

namespace geotraj::test {

Flight short_survey_flight(double duration_s, double imu_rate_hz, double line_length_m, int lines) {
    sim::ImuSimConfig imu = sim::imu_preset("bias-only");
    imu.rate_hz = imu_rate_hz;
    sim::FlightPlan plan = survey_plan(duration_s, lines);
    plan.line_length_m = line_length_m;
    return simulate_flight(plan, imu, sim::DgpsSimConfig{});
}

int64_t store_flight(storage::Database &db, const std::string &name, const std::string &source, const Flight &flight,
                     bool with_dgps, const storage::Settings &settings) {
    storage::MissionRepo missions(db);
    const storage::MissionRow m = missions.create(name, source, flight.imu.samples.front().utime, settings);
    storage::SampleWriter writer(db);
    int64_t seq = 0;
    for (const nav::ImuSample &s : flight.imu.samples) {
        writer.add(storage::ImuRow{m.id,
                                   s.utime,
                                   seq++,
                                   s.dt_s,
                                   {s.dtheta_b[0], s.dtheta_b[1], s.dtheta_b[2]},
                                   {s.dvel_b[0], s.dvel_b[1], s.dvel_b[2]}});
    }
    if (with_dgps) {
        seq = 0;
        for (const nav::DgpsFix &f : flight.dgps.fixes) {
            storage::DgpsRow r;
            r.mission_id = m.id;
            r.utime = f.utime;
            r.seq = seq++;
            r.lat_rad = f.pos.lat_rad;
            r.lon_rad = f.pos.lon_rad;
            r.h_m = f.pos.h_m;
            r.std_ned_m = {f.std_ned_m[0], f.std_ned_m[1], f.std_ned_m[2]};
            r.has_velocity = f.has_velocity;
            r.vel_ned_mps = {f.vel_n[0], f.vel_n[1], f.vel_n[2]};
            r.std_vel_ned_mps = {f.std_vel_ned_mps[0], f.std_vel_ned_mps[1], f.std_vel_ned_mps[2]};
            r.fix_type = f.fix_type;
            r.num_sats = f.num_sats;
            writer.add(r);
        }
    }
    writer.flush();
    missions.close(m.id, flight.imu.samples.back().utime);
    storage::JobQueue(db).enqueue(m.id);
    return m.id;
}

std::vector<worker::JobOutcome> run_queued_jobs(storage::Database &db, const storage::Settings &engine) {
    worker::WorkerConfig config;
    config.engine = engine;
    worker::JobRunner runner(
        db, config, worker::Publisher{[](const geotraj::trajectory_t &) {}, [](const geotraj::solution_t &) {}});
    std::vector<worker::JobOutcome> outcomes;
    while (std::optional<worker::JobOutcome> o = runner.run_next()) {
        outcomes.push_back(*o);
    }
    return outcomes;
}

int64_t store_truth_solution(storage::Database &db, int64_t mission_id, const Flight &flight) {
    storage::SolutionRow summary;
    summary.mission_id = mission_id;
    summary.status = storage::SolutionStatus::Ok;
    summary.message = "simulator truth";
    summary.imu_samples = static_cast<int64_t>(flight.imu.samples.size());
    summary.dgps_epochs = static_cast<int64_t>(flight.dgps.fixes.size());
    summary.converged = true;
    summary.sigma0 = 1.0;
    std::vector<storage::TrajectoryEpochRow> epochs;
    epochs.reserve(flight.imu.samples.size());
    for (const nav::ImuSample &s : flight.imu.samples) {
        const double t_s = static_cast<double>(s.utime - flight.imu_config.t0_utime) * 1e-6;
        const nav::NavState truth = sim::truth_state(flight.traj, t_s, flight.imu_config.t0_utime);
        const nav::Euler rpy = nav::quat_to_euler(truth.q_bn);
        storage::TrajectoryEpochRow e;
        e.utime = s.utime;
        e.lat_rad = truth.pos.lat_rad;
        e.lon_rad = truth.pos.lon_rad;
        e.h_m = truth.pos.h_m;
        e.vel_ned_mps = {truth.vel_n[0], truth.vel_n[1], truth.vel_n[2]};
        e.rpy_rad = {rpy.roll_rad, rpy.pitch_rad, rpy.yaw_rad};
        epochs.push_back(e);
    }
    const int64_t id = storage::SolutionRepo(db).store(summary, epochs, {}, {});
    storage::MissionRepo(db).set_state(mission_id, storage::MissionState::Processed);
    return id;
}

} // namespace geotraj::test
