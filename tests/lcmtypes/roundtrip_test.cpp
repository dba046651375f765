// Every geotraj message type survives encode -> decode unchanged, and decode refuses a
// buffer whose fingerprint is not the type's (a packet on the wrong channel, or from an
// incompatible build of the message definitions).
#include <geotraj/channels.hpp>
#include <geotraj/dgps_t.hpp>
#include <geotraj/imu_t.hpp>
#include <geotraj/mission_t.hpp>
#include <geotraj/solution_t.hpp>
#include <geotraj/status_t.hpp>
#include <geotraj/trajectory_t.hpp>

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

namespace {

template <typename Msg> std::vector<uint8_t> encode(const Msg &m) {
    std::vector<uint8_t> buf(static_cast<size_t>(m.getEncodedSize()));
    const int n = m.encode(buf.data(), 0, static_cast<int>(buf.size()));
    EXPECT_EQ(n, static_cast<int>(buf.size()));
    return buf;
}

template <typename Msg> Msg decode_ok(const std::vector<uint8_t> &buf) {
    Msg out;
    EXPECT_EQ(out.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
    return out;
}

geotraj::imu_t make_imu() {
    geotraj::imu_t m;
    m.utime = 1'400'000'000'123'456;
    m.seq = 42;
    m.source = "D-GEOT";
    for (int i = 0; i < 3; ++i) {
        m.dtheta[i] = 1e-6 * (i + 1);
        m.dvel[i] = -0.049 + 1e-3 * i;
    }
    m.dt = 0.005;
    return m;
}

TEST(LcmTypes, ImuRoundTrip) {
    const geotraj::imu_t m = make_imu();
    const auto d = decode_ok<geotraj::imu_t>(encode(m));
    EXPECT_EQ(d.utime, m.utime);
    EXPECT_EQ(d.seq, m.seq);
    EXPECT_EQ(d.source, m.source);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(d.dtheta[i], m.dtheta[i]);
        EXPECT_EQ(d.dvel[i], m.dvel[i]);
    }
    EXPECT_EQ(d.dt, m.dt);
}

TEST(LcmTypes, DgpsRoundTrip) {
    geotraj::dgps_t m;
    m.utime = 1'400'000'001'000'000;
    m.seq = 7;
    m.source = "D-GEOT";
    m.lat_deg = 48.7823456789;
    m.lon_deg = 9.1812345678;
    m.height_m = 1234.567;
    m.std_n_m = 0.05;
    m.std_e_m = 0.051;
    m.std_d_m = 0.08;
    m.has_velocity = true;
    m.vel_ned[0] = 70.1;
    m.vel_ned[1] = -0.2;
    m.vel_ned[2] = 0.3;
    m.std_vel_ned_mps[0] = m.std_vel_ned_mps[1] = 0.01;
    m.std_vel_ned_mps[2] = 0.02;
    m.fix_type = geotraj::dgps_t::FIX_FIXED;
    m.num_sats = 14;
    const auto d = decode_ok<geotraj::dgps_t>(encode(m));
    EXPECT_EQ(d.utime, m.utime);
    EXPECT_EQ(d.seq, m.seq);
    EXPECT_EQ(d.source, m.source);
    EXPECT_EQ(d.lat_deg, m.lat_deg);
    EXPECT_EQ(d.lon_deg, m.lon_deg);
    EXPECT_EQ(d.height_m, m.height_m);
    EXPECT_EQ(d.std_n_m, m.std_n_m);
    EXPECT_EQ(d.std_e_m, m.std_e_m);
    EXPECT_EQ(d.std_d_m, m.std_d_m);
    EXPECT_TRUE(d.has_velocity);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(d.vel_ned[i], m.vel_ned[i]);
        EXPECT_EQ(d.std_vel_ned_mps[i], m.std_vel_ned_mps[i]);
    }
    EXPECT_EQ(d.fix_type, geotraj::dgps_t::FIX_FIXED);
    EXPECT_EQ(d.num_sats, 14);
}

TEST(LcmTypes, MissionRoundTrip) {
    geotraj::mission_t m;
    m.utime = 1'400'000'000'000'000;
    m.mission = "2026-12-14_flight1";
    m.source = "D-GEOT";
    m.action = geotraj::mission_t::CLOSE;
    m.setting_keys = {"lever_arm_m", "arc_length_s"};
    m.setting_values = {"0.1,-0.4,-1.05", "300"};
    m.num_settings = 2;
    const auto d = decode_ok<geotraj::mission_t>(encode(m));
    EXPECT_EQ(d.utime, m.utime);
    EXPECT_EQ(d.mission, m.mission);
    EXPECT_EQ(d.source, m.source);
    EXPECT_EQ(d.action, geotraj::mission_t::CLOSE);
    EXPECT_EQ(d.num_settings, 2);
    EXPECT_EQ(d.setting_keys, m.setting_keys);
    EXPECT_EQ(d.setting_values, m.setting_values);
}

TEST(LcmTypes, TrajectoryRoundTrip) {
    geotraj::trajectory_t m;
    m.mission = "flight1";
    m.solution_id = 3;
    m.chunk_index = 1;
    m.chunk_count = 4;
    m.n = 5;
    for (int k = 0; k < m.n; ++k) {
        m.utime.push_back(1'000'000 + 5'000 * k);
        m.lat_deg.push_back(48.0 + 1e-6 * k);
        m.lon_deg.push_back(9.0 + 2e-6 * k);
        m.height_m.push_back(1000.0 + k);
        m.vel_ned.push_back({70.0, 0.1 * k, -0.01});
        m.rpy_deg.push_back({1.0 * k, -0.5, 179.9});
        m.std_pos_ned_m.push_back({0.02, 0.021, 0.03});
        m.std_vel_ned_mps.push_back({0.002, 0.002, 0.003});
        m.std_rpy_deg.push_back({0.001, 0.001, 0.004});
    }
    const auto d = decode_ok<geotraj::trajectory_t>(encode(m));
    EXPECT_EQ(d.mission, m.mission);
    EXPECT_EQ(d.solution_id, 3);
    EXPECT_EQ(d.chunk_index, 1);
    EXPECT_EQ(d.chunk_count, 4);
    EXPECT_EQ(d.n, 5);
    EXPECT_EQ(d.utime, m.utime);
    EXPECT_EQ(d.lat_deg, m.lat_deg);
    EXPECT_EQ(d.lon_deg, m.lon_deg);
    EXPECT_EQ(d.height_m, m.height_m);
    EXPECT_EQ(d.vel_ned, m.vel_ned);
    EXPECT_EQ(d.rpy_deg, m.rpy_deg);
    EXPECT_EQ(d.std_pos_ned_m, m.std_pos_ned_m);
    EXPECT_EQ(d.std_vel_ned_mps, m.std_vel_ned_mps);
    EXPECT_EQ(d.std_rpy_deg, m.std_rpy_deg);
}

TEST(LcmTypes, SolutionRoundTrip) {
    geotraj::solution_t m;
    m.utime = 99;
    m.mission = "flight1";
    m.solution_id = 3;
    m.status = geotraj::solution_t::STATUS_OK;
    m.message = "bridged 2 missing IMU samples";
    m.imu_samples = 120'000;
    m.imu_missing = 2;
    m.dgps_epochs = 600;
    m.dgps_rejected = 3;
    m.trajectory_epochs = 120'000;
    m.chunk_count = 90;
    m.iterations = 4;
    m.converged = true;
    m.sigma0 = 1.02;
    m.residual_rms_ned_m[0] = 0.05;
    m.residual_rms_ned_m[1] = 0.049;
    m.residual_rms_ned_m[2] = 0.08;
    m.error_names = {"accel_bias_x", "gyro_bias_z"};
    m.error_values = {1.5e-4, -1.2e-7};
    m.error_std = {2e-6, 3e-9};
    m.num_errors = 2;
    m.processing_time_s = 1.25;
    const auto d = decode_ok<geotraj::solution_t>(encode(m));
    EXPECT_EQ(d.mission, m.mission);
    EXPECT_EQ(d.solution_id, 3);
    EXPECT_EQ(d.status, geotraj::solution_t::STATUS_OK);
    EXPECT_EQ(d.message, m.message);
    EXPECT_EQ(d.imu_samples, m.imu_samples);
    EXPECT_EQ(d.imu_missing, 2);
    EXPECT_EQ(d.dgps_epochs, 600);
    EXPECT_EQ(d.dgps_rejected, 3);
    EXPECT_EQ(d.trajectory_epochs, m.trajectory_epochs);
    EXPECT_EQ(d.chunk_count, 90);
    EXPECT_EQ(d.iterations, 4);
    EXPECT_TRUE(d.converged);
    EXPECT_EQ(d.sigma0, 1.02);
    EXPECT_EQ(d.residual_rms_ned_m[2], 0.08);
    EXPECT_EQ(d.error_names, m.error_names);
    EXPECT_EQ(d.error_values, m.error_values);
    EXPECT_EQ(d.error_std, m.error_std);
    EXPECT_EQ(d.processing_time_s, 1.25);
}

TEST(LcmTypes, StatusRoundTrip) {
    geotraj::status_t m;
    m.utime = 5;
    m.uptime_s = 12.5;
    m.open_missions = {"a", "b"};
    m.open_sources = {"P1", "P2"};
    m.num_open = 2;
    m.imu_received = 1000;
    m.dgps_received = 5;
    m.imu_stored = 990;
    m.dgps_stored = 5;
    m.rejected_undecodable = 1;
    m.rejected_invalid = 2;
    m.rejected_duplicate = 3;
    m.rejected_out_of_order = 4;
    m.rejected_no_mission = 5;
    m.rejected_queue_full = 6;
    m.rejected_conflicting = 11;
    m.rejected_implausible_time = 12;
    m.rejected_source_not_allowed = 13;
    m.rejected_control_not_allowed = 14;
    m.missing_by_seq = 7;
    m.imu_time_gaps = 15;
    m.queue_depth = 8;
    m.jobs_queued = 1;
    m.jobs_running = 1;
    m.jobs_done = 10;
    m.jobs_failed = 2;
    const auto d = decode_ok<geotraj::status_t>(encode(m));
    EXPECT_EQ(d.open_missions, m.open_missions);
    EXPECT_EQ(d.open_sources, m.open_sources);
    EXPECT_EQ(d.imu_received, 1000);
    EXPECT_EQ(d.imu_stored, 990);
    EXPECT_EQ(d.rejected_undecodable, 1);
    EXPECT_EQ(d.rejected_invalid, 2);
    EXPECT_EQ(d.rejected_duplicate, 3);
    EXPECT_EQ(d.rejected_out_of_order, 4);
    EXPECT_EQ(d.rejected_no_mission, 5);
    EXPECT_EQ(d.rejected_queue_full, 6);
    EXPECT_EQ(d.rejected_conflicting, 11);
    EXPECT_EQ(d.rejected_implausible_time, 12);
    EXPECT_EQ(d.rejected_source_not_allowed, 13);
    EXPECT_EQ(d.rejected_control_not_allowed, 14);
    EXPECT_EQ(d.missing_by_seq, 7);
    EXPECT_EQ(d.imu_time_gaps, 15);
    EXPECT_EQ(d.queue_depth, 8);
    EXPECT_EQ(d.jobs_done, 10);
    EXPECT_EQ(d.jobs_failed, 2);
}

TEST(LcmTypes, WrongTypeIsRejectedByFingerprint) {
    // An imu_t packet arriving on the DGPS channel must not decode as dgps_t.
    const auto buf = encode(make_imu());
    geotraj::dgps_t as_dgps;
    EXPECT_LT(as_dgps.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
    geotraj::mission_t as_mission;
    EXPECT_LT(as_mission.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
}

TEST(LcmTypes, CorruptFingerprintIsRejected) {
    auto buf = encode(make_imu());
    buf[3] ^= 0x5a; // the first 8 bytes are the type's fingerprint
    geotraj::imu_t out;
    EXPECT_LT(out.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
}

TEST(LcmTypes, TruncatedPacketIsRejected) {
    auto buf = encode(make_imu());
    buf.resize(buf.size() - 4);
    geotraj::imu_t out;
    EXPECT_LT(out.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
}

TEST(LcmTypes, FingerprintsDiffer) {
    EXPECT_NE(geotraj::imu_t::getHash(), geotraj::dgps_t::getHash());
    EXPECT_NE(geotraj::trajectory_t::getHash(), geotraj::solution_t::getHash());
    EXPECT_STREQ(geotraj::channels::kImu, "GEOTRAJ_IMU");
}

} // namespace
