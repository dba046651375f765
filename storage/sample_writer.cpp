#include "storage/sample_writer.hpp"

#include "storage/database.hpp"
#include "storage/error.hpp"
#include "storage/transaction.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace geotraj::storage {

namespace {

constexpr std::string_view kInsertImu =
    "INSERT INTO imu_samples (mission_id, utime, seq, dt_s, dtheta_x_rad, dtheta_y_rad, dtheta_z_rad,"
    " dvel_x_mps, dvel_y_mps, dvel_z_mps) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)"
    " ON CONFLICT (mission_id, utime) DO NOTHING";

constexpr std::string_view kInsertDgps =
    "INSERT INTO dgps_fixes (mission_id, utime, seq, lat_rad, lon_rad, h_m, std_n_m, std_e_m, std_d_m,"
    " has_velocity, vel_n_mps, vel_e_mps, vel_d_mps, std_vel_n_mps, std_vel_e_mps, std_vel_d_mps, fix_type, num_sats)"
    " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18)"
    " ON CONFLICT (mission_id, utime) DO NOTHING";

constexpr std::string_view kAddCounts = "UPDATE missions SET imu_count = imu_count + ?2, dgps_count = dgps_count + ?3,"
                                        " updated_utime = ?4 WHERE id = ?1";

std::string row_name(const char *kind, int64_t mission_id, int64_t utime) {
    return std::string(kind) + " of mission " + std::to_string(mission_id) + " at utime " + std::to_string(utime);
}

void require_finite(double v, const char *field, const char *kind, int64_t mission_id, int64_t utime) {
    if (!std::isfinite(v)) {
        throw Error("invalid " + row_name(kind, mission_id, utime) + ": " + field + " is not finite");
    }
}

void require_finite(const std::array<double, 3> &v, const char *field, const char *kind, int64_t mission_id,
                    int64_t utime) {
    for (double x : v) {
        require_finite(x, field, kind, mission_id, utime);
    }
}

// Rows stored per mission in one batch (a batch rarely spans more than a few missions).
struct MissionCounts {
    int64_t mission_id;
    int64_t imu = 0;
    int64_t dgps = 0;
};

MissionCounts &counts_of(std::vector<MissionCounts> &all, int64_t mission_id) {
    auto it = std::find_if(all.begin(), all.end(), [&](const MissionCounts &c) { return c.mission_id == mission_id; });
    if (it == all.end()) {
        return all.emplace_back(MissionCounts{mission_id});
    }
    return *it;
}

} // namespace

WriteCounts &WriteCounts::operator+=(const WriteCounts &o) {
    imu_inserted += o.imu_inserted;
    imu_ignored += o.imu_ignored;
    dgps_inserted += o.dgps_inserted;
    dgps_ignored += o.dgps_ignored;
    return *this;
}

SampleWriter::SampleWriter(Database &db, SampleWriterOptions options) : db_(db), options_(options) {
    options_.batch_rows = std::max<size_t>(options_.batch_rows, 1);
    imu_.reserve(std::min<size_t>(options_.batch_rows, 100'000));
}

void SampleWriter::add(const ImuRow &row) {
    require_finite(row.dt_s, "dt_s", "IMU sample", row.mission_id, row.utime);
    require_finite(row.dtheta_rad, "dtheta_rad", "IMU sample", row.mission_id, row.utime);
    require_finite(row.dvel_mps, "dvel_mps", "IMU sample", row.mission_id, row.utime);
    imu_.push_back(row);
    if (buffered() >= options_.batch_rows) {
        commit_buffer();
    }
}

void SampleWriter::add(const DgpsRow &row) {
    const char *kind = "DGPS fix";
    require_finite(row.lat_rad, "lat_rad", kind, row.mission_id, row.utime);
    require_finite(row.lon_rad, "lon_rad", kind, row.mission_id, row.utime);
    require_finite(row.h_m, "h_m", kind, row.mission_id, row.utime);
    require_finite(row.std_ned_m, "std_ned_m", kind, row.mission_id, row.utime);
    if (row.has_velocity) {
        require_finite(row.vel_ned_mps, "vel_ned_mps", kind, row.mission_id, row.utime);
        require_finite(row.std_vel_ned_mps, "std_vel_ned_mps", kind, row.mission_id, row.utime);
    }
    if (row.fix_type < 0 || row.fix_type > 4) {
        throw Error("invalid " + row_name(kind, row.mission_id, row.utime) + ": fix_type " +
                    std::to_string(row.fix_type) + " is not one of 0..4");
    }
    if (row.num_sats < 0) {
        throw Error("invalid " + row_name(kind, row.mission_id, row.utime) + ": num_sats " +
                    std::to_string(row.num_sats) + " is negative");
    }
    dgps_.push_back(row);
    if (buffered() >= options_.batch_rows) {
        commit_buffer();
    }
}

WriteCounts SampleWriter::flush() {
    commit_buffer();
    const WriteCounts out = since_flush_;
    since_flush_ = {};
    return out;
}

size_t SampleWriter::discard() {
    const size_t n = buffered();
    imu_.clear();
    dgps_.clear();
    return n;
}

bool SampleWriter::remove_imu(int64_t mission_id, int64_t utime) {
    return remove_row("DELETE FROM imu_samples WHERE mission_id = ?1 AND utime = ?2",
                      "UPDATE missions SET imu_count = imu_count - 1, updated_utime = ?2 WHERE id = ?1",
                      "remove IMU sample", mission_id, utime);
}

bool SampleWriter::remove_dgps(int64_t mission_id, int64_t utime) {
    return remove_row("DELETE FROM dgps_fixes WHERE mission_id = ?1 AND utime = ?2",
                      "UPDATE missions SET dgps_count = dgps_count - 1, updated_utime = ?2 WHERE id = ?1",
                      "remove DGPS fix", mission_id, utime);
}

bool SampleWriter::remove_row(std::string_view delete_sql, std::string_view count_sql, std::string_view what,
                              int64_t mission_id, int64_t utime) {
    Transaction tx(db_);
    Statement &del = db_.cached(delete_sql, what);
    StatementReset reset_delete(del);
    del.bind(1, mission_id);
    del.bind(2, utime);
    del.run();
    if (db_.changes() != 1) {
        return false; // nothing deleted: the transaction rolls back empty
    }
    Statement &update = db_.cached(count_sql, what);
    StatementReset reset_update(update);
    update.bind(1, mission_id);
    update.bind(2, db_.now_utime());
    update.run();
    tx.commit();
    return true;
}

void SampleWriter::commit_buffer() {
    if (imu_.empty() && dgps_.empty()) {
        return;
    }
    WriteCounts batch;
    std::vector<MissionCounts> per_mission;
    Transaction tx(db_);
    if (!imu_.empty()) {
        Statement &st = db_.cached(kInsertImu, "insert IMU sample");
        StatementReset reset(st);
        for (const ImuRow &r : imu_) {
            st.bind(1, r.mission_id);
            st.bind(2, r.utime);
            st.bind(3, r.seq);
            st.bind(4, r.dt_s);
            st.bind(5, r.dtheta_rad[0]);
            st.bind(6, r.dtheta_rad[1]);
            st.bind(7, r.dtheta_rad[2]);
            st.bind(8, r.dvel_mps[0]);
            st.bind(9, r.dvel_mps[1]);
            st.bind(10, r.dvel_mps[2]);
            try {
                st.run();
            } catch (const Error &e) {
                throw Error("store " + row_name("IMU sample", r.mission_id, r.utime) + ": " + e.what(),
                            e.sqlite_code());
            }
            if (db_.changes() == 1) {
                ++batch.imu_inserted;
                ++counts_of(per_mission, r.mission_id).imu;
            } else {
                ++batch.imu_ignored;
            }
            st.reset();
        }
    }
    if (!dgps_.empty()) {
        Statement &st = db_.cached(kInsertDgps, "insert DGPS fix");
        StatementReset reset(st);
        for (const DgpsRow &r : dgps_) {
            st.bind(1, r.mission_id);
            st.bind(2, r.utime);
            st.bind(3, r.seq);
            st.bind(4, r.lat_rad);
            st.bind(5, r.lon_rad);
            st.bind(6, r.h_m);
            st.bind(7, r.std_ned_m[0]);
            st.bind(8, r.std_ned_m[1]);
            st.bind(9, r.std_ned_m[2]);
            st.bind(10, r.has_velocity);
            for (int i = 0; i < 3; ++i) {
                st.bind(11 + i, r.vel_ned_mps[static_cast<size_t>(i)]);
                st.bind(14 + i, r.std_vel_ned_mps[static_cast<size_t>(i)]);
            }
            st.bind(17, r.fix_type);
            st.bind(18, r.num_sats);
            try {
                st.run();
            } catch (const Error &e) {
                throw Error("store " + row_name("DGPS fix", r.mission_id, r.utime) + ": " + e.what(), e.sqlite_code());
            }
            if (db_.changes() == 1) {
                ++batch.dgps_inserted;
                ++counts_of(per_mission, r.mission_id).dgps;
            } else {
                ++batch.dgps_ignored;
            }
            st.reset();
        }
    }
    if (!per_mission.empty()) {
        Statement &st = db_.cached(kAddCounts, "update sample counts of mission");
        StatementReset reset(st);
        const int64_t now = db_.now_utime();
        for (const MissionCounts &c : per_mission) {
            st.bind(1, c.mission_id);
            st.bind(2, c.imu);
            st.bind(3, c.dgps);
            st.bind(4, now);
            st.run();
            st.reset();
        }
    }
    tx.commit();
    imu_.clear();
    dgps_.clear();
    since_flush_ += batch;
    totals_ += batch;
}

} // namespace geotraj::storage
