// Helpers for the storage tests: a temporary directory per test, sample rows with
// distinct values, and raw SQLite queries that check the file behind the API's back.
#pragma once

#include "storage/samples.hpp"

#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace geotraj::storage::test {

// A fresh directory under $TMPDIR, removed with everything in it at the end of the test.
using TempDir = geotraj::test::TempDir;

class StorageTest : public ::testing::Test {
protected:
    TempDir dir_;
    std::filesystem::path db_path_ = dir_.path() / "geotraj.sqlite";
};

inline constexpr int64_t kT0 = 1'400'000'000'000'000; // µs, GPS time scale (2024)
inline constexpr int64_t kImuPeriodUs = 5'000;        // 200 Hz

// The i-th IMU sample of a mission: 200 Hz, values that differ from sample to sample.
inline ImuRow imu_sample(int64_t mission_id, int64_t i) {
    const double x = static_cast<double>(i);
    return ImuRow{mission_id, kT0 + i * kImuPeriodUs,         i,
                  0.005,      {1e-6 * x, -2e-6 * x, 3.25e-7}, {0.001 + 1e-9 * x, -0.0004, -0.049033 - 1e-9 * x}};
}

// The i-th DGPS fix of a mission, 1 Hz.
inline DgpsRow dgps_fix(int64_t mission_id, int64_t i, bool with_velocity = true) {
    const double x = static_cast<double>(i);
    DgpsRow r;
    r.mission_id = mission_id;
    r.utime = kT0 + i * 1'000'000;
    r.seq = 1000 + i;
    r.lat_rad = 0.8377580409572781 + 1e-7 * x;
    r.lon_rad = 0.1745329251994330 - 2e-7 * x;
    r.h_m = 1234.5 + 0.1 * x;
    r.std_ned_m = {0.02, 0.025, 0.05};
    r.has_velocity = with_velocity;
    if (with_velocity) {
        r.vel_ned_mps = {60.0 + x, -1.5, 0.25};
        r.std_vel_ned_mps = {0.01, 0.011, 0.02};
    }
    r.fix_type = 4;
    r.num_sats = 12;
    return r;
}

// One value of a query run directly with the SQLite API on its own connection.
inline int64_t raw_int(const std::filesystem::path &db, const std::string &sql) {
    sqlite3 *h = nullptr;
    if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
        const std::string msg = sqlite3_errmsg(h);
        sqlite3_close(h);
        throw std::runtime_error("raw open " + db.string() + ": " + msg);
    }
    sqlite3_stmt *st = nullptr;
    int64_t value = -1;
    if (sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr) != SQLITE_OK || sqlite3_step(st) != SQLITE_ROW) {
        const std::string msg = sqlite3_errmsg(h);
        sqlite3_finalize(st);
        sqlite3_close(h);
        throw std::runtime_error("raw query '" + sql + "': " + msg);
    }
    value = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    sqlite3_close(h);
    return value;
}

// Runs SQL on the file with the SQLite API, outside geotraj (to prepare odd files).
inline void raw_exec(const std::filesystem::path &db, const std::string &sql) {
    sqlite3 *h = nullptr;
    if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
        const std::string msg = sqlite3_errmsg(h);
        sqlite3_close(h);
        throw std::runtime_error("raw open " + db.string() + ": " + msg);
    }
    char *err = nullptr;
    if (sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
        const std::string msg = err != nullptr ? err : "?";
        sqlite3_free(err);
        sqlite3_close(h);
        throw std::runtime_error("raw exec '" + sql + "': " + msg);
    }
    sqlite3_close(h);
}

} // namespace geotraj::storage::test
