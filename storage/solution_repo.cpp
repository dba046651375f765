#include "storage/solution_repo.hpp"

#include "storage/database.hpp"
#include "storage/error.hpp"
#include "storage/schema.hpp"
#include "storage/transaction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace geotraj::storage {

namespace {

#define SOLUTION_COLUMNS                                                                                               \
    "id, mission_id, job_id, status, message, created_utime, imu_samples, imu_missing, dgps_epochs, dgps_rejected,"    \
    " trajectory_epochs, iterations, converged, sigma0, global_test_passed, residual_rms_n_m, residual_rms_e_m,"       \
    " residual_rms_d_m, lever_arm_x_m, lever_arm_y_m, lever_arm_z_m, processing_time_s, " INPUT_COLUMNS

#define INPUT_COLUMNS                                                                                                  \
    "imu_gaps_bridged, imu_gap_breaks, imu_gap_longest_s, imu_gap_total_s, imu_clock_ppm, imu_clock_corrected,"        \
    " dgps_fixed, dgps_float, dgps_code, dgps_single, dgps_no_position, dgps_outside_imu"

#define EPOCH_COLUMNS                                                                                                  \
    "utime, lat_rad, lon_rad, h_m, vel_n_mps, vel_e_mps, vel_d_mps, roll_rad, pitch_rad, yaw_rad, std_n_m, std_e_m,"   \
    " std_d_m, std_vel_n_mps, std_vel_e_mps, std_vel_d_mps, std_roll_rad, std_pitch_rad, std_yaw_rad"

SolutionRow decode_solution(const Statement &st) {
    SolutionRow s;
    s.id = st.int64(0);
    s.mission_id = st.int64(1);
    s.job_id = st.optional_int64(2);
    s.status = parse_solution_status(st.text(3));
    s.message = st.text(4);
    s.created_utime = st.int64(5);
    s.imu_samples = st.int64(6);
    s.imu_missing = st.int64(7);
    s.dgps_epochs = st.int64(8);
    s.dgps_rejected = st.int64(9);
    s.trajectory_epochs = st.int64(10);
    s.iterations = static_cast<int>(st.int64(11));
    s.converged = st.boolean(12);
    s.sigma0 = st.real(13);
    if (!st.is_null(14)) {
        s.global_test_passed = st.boolean(14);
    }
    s.residual_rms_ned_m = {st.real(15), st.real(16), st.real(17)};
    s.lever_arm_m = {st.real(18), st.real(19), st.real(20)};
    s.processing_time_s = st.real(21);
    if (!st.is_null(22)) {
        SolutionInputRow in;
        in.imu_gaps_bridged = st.int64(22);
        in.imu_gap_breaks = st.int64(23);
        in.imu_gap_longest_s = st.real(24);
        in.imu_gap_total_s = st.real(25);
        in.imu_clock_ppm = st.real(26);
        in.imu_clock_corrected = st.boolean(27);
        in.dgps_fixed = st.int64(28);
        in.dgps_float = st.int64(29);
        in.dgps_code = st.int64(30);
        in.dgps_single = st.int64(31);
        in.dgps_no_position = st.int64(32);
        in.dgps_outside_imu = st.int64(33);
        s.input = in;
    }
    return s;
}

void decode_epoch(const Statement &st, TrajectoryEpochRow &e) {
    e.utime = st.int64(0);
    e.lat_rad = st.real(1);
    e.lon_rad = st.real(2);
    e.h_m = st.real(3);
    e.vel_ned_mps = {st.real(4), st.real(5), st.real(6)};
    e.rpy_rad = {st.real(7), st.real(8), st.real(9)};
    e.std_pos_ned_m = {st.real(10), st.real(11), st.real(12)};
    e.std_vel_ned_mps = {st.real(13), st.real(14), st.real(15)};
    e.std_rpy_rad = {st.real(16), st.real(17), st.real(18)};
}

void bind3(Statement &st, int first, const std::array<double, 3> &v) {
    for (int i = 0; i < 3; ++i) {
        st.bind(first + i, v[static_cast<size_t>(i)]);
    }
}

std::string epoch_name(int64_t utime) { return "trajectory epoch at utime " + std::to_string(utime); }

// The epochs of a span, one at a time.
EpochSource source_of(std::span<const TrajectoryEpochRow> epochs) {
    return [epochs, next = std::size_t{0}](TrajectoryEpochRow &e) mutable {
        if (next == epochs.size()) {
            return false;
        }
        e = epochs[next++];
        return true;
    };
}

// Binds the summary's columns as ?1 ... ?32 in the order of SUMMARY_NAMES below (created_utime ?5).
void bind_summary(Statement &st, const SolutionRow &summary, int64_t created_utime) {
    st.bind(1, summary.mission_id);
    st.bind(2, summary.job_id);
    st.bind(3, to_string(summary.status));
    st.bind(4, summary.message);
    st.bind(5, created_utime);
    st.bind(6, summary.imu_samples);
    st.bind(7, summary.imu_missing);
    st.bind(8, summary.dgps_epochs);
    st.bind(9, summary.dgps_rejected);
    st.bind(10, summary.iterations);
    st.bind(11, summary.converged);
    st.bind(12, summary.sigma0);
    if (summary.global_test_passed) {
        st.bind(13, *summary.global_test_passed);
    } else {
        st.bind_null(13);
    }
    bind3(st, 14, summary.residual_rms_ned_m);
    bind3(st, 17, summary.lever_arm_m);
    st.bind(20, summary.processing_time_s);
    if (const auto &in = summary.input) {
        st.bind(21, in->imu_gaps_bridged);
        st.bind(22, in->imu_gap_breaks);
        st.bind(23, in->imu_gap_longest_s);
        st.bind(24, in->imu_gap_total_s);
        st.bind(25, in->imu_clock_ppm);
        st.bind(26, in->imu_clock_corrected);
        st.bind(27, in->dgps_fixed);
        st.bind(28, in->dgps_float);
        st.bind(29, in->dgps_code);
        st.bind(30, in->dgps_single);
        st.bind(31, in->dgps_no_position);
        st.bind(32, in->dgps_outside_imu);
    } else {
        for (int i = 21; i <= 32; ++i) {
            st.bind_null(i);
        }
    }
}

// The summary's columns in bind_summary's order (trajectory_epochs is counted, not bound).
#define SUMMARY_NAMES                                                                                                  \
    "mission_id, job_id, status, message, created_utime, imu_samples, imu_missing, dgps_epochs, dgps_rejected,"        \
    " iterations, converged, sigma0, global_test_passed, residual_rms_n_m, residual_rms_e_m, residual_rms_d_m,"        \
    " lever_arm_x_m, lever_arm_y_m, lever_arm_z_m, processing_time_s, " INPUT_COLUMNS

// Solutions still being written (solution_drafts) are not solutions yet: every read leaves them
// out, and their epochs (of solution ?1) too.
#define NOT_A_DRAFT GEOTRAJ_SQL_NOT_A_DRAFT("solutions.id")
#define AND_NO_DRAFT_HOLDS_THEM " AND" GEOTRAJ_SQL_NOT_A_DRAFT("?1")

} // namespace

int64_t SolutionRepo::insert_summary(const SolutionRow &summary) {
    Statement &st = db_.cached("INSERT INTO solutions (" SUMMARY_NAMES ", trajectory_epochs)"
                               " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17,"
                               " ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25, ?26, ?27, ?28, ?29, ?30, ?31, ?32, 0)",
                               "insert solution");
    StatementReset reset(st);
    bind_summary(st, summary, db_.now_utime());
    try {
        st.run();
    } catch (const Error &e) {
        throw Error("store solution of mission " + std::to_string(summary.mission_id) + ": " + e.what(),
                    e.sqlite_code());
    }
    return db_.last_insert_rowid();
}

int64_t SolutionRepo::insert_epochs(int64_t solution_id, const EpochSource &epochs) {
    Statement &st = db_.cached("INSERT INTO trajectory_epochs (solution_id, " EPOCH_COLUMNS ")"
                               " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11,"
                               " ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20)",
                               "insert trajectory epoch");
    StatementReset reset(st);
    int64_t count = 0;
    TrajectoryEpochRow e;
    while (epochs(e)) {
        st.bind(1, solution_id);
        st.bind(2, e.utime);
        st.bind(3, e.lat_rad);
        st.bind(4, e.lon_rad);
        st.bind(5, e.h_m);
        bind3(st, 6, e.vel_ned_mps);
        bind3(st, 9, e.rpy_rad);
        bind3(st, 12, e.std_pos_ned_m);
        bind3(st, 15, e.std_vel_ned_mps);
        bind3(st, 18, e.std_rpy_rad);
        try {
            st.run();
        } catch (const Error &ex) {
            throw Error("store " + epoch_name(e.utime) + " of solution " + std::to_string(solution_id) + ": " +
                            ex.what(),
                        ex.sqlite_code());
        }
        st.reset();
        ++count;
    }
    return count;
}

void SolutionRepo::insert_details(int64_t solution_id, std::span<const DgpsResidualRow> residuals,
                                  std::span<const SensorErrorRow> sensor_errors) {
    {
        Statement &st =
            db_.cached("INSERT INTO dgps_residuals (solution_id, utime, residual_n_m, residual_e_m,"
                       " residual_d_m, w_n, w_e, w_d, rejected) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)",
                       "insert DGPS residual");
        StatementReset reset(st);
        for (const DgpsResidualRow &r : residuals) {
            st.bind(1, solution_id);
            st.bind(2, r.utime);
            bind3(st, 3, r.residual_ned_m);
            bind3(st, 6, r.w_ned);
            st.bind(9, r.rejected);
            try {
                st.run();
            } catch (const Error &ex) {
                throw Error("store DGPS residual at utime " + std::to_string(r.utime) + " of solution " +
                                std::to_string(solution_id) + ": " + ex.what(),
                            ex.sqlite_code());
            }
            st.reset();
        }
    }
    Statement &st = db_.cached("INSERT INTO sensor_errors (solution_id, name, value, std, unit)"
                               " VALUES (?1, ?2, ?3, ?4, ?5)",
                               "insert sensor error");
    StatementReset reset(st);
    for (const SensorErrorRow &r : sensor_errors) {
        st.bind(1, solution_id);
        st.bind(2, r.name);
        st.bind(3, r.value);
        st.bind(4, r.std);
        st.bind(5, r.unit);
        try {
            st.run();
        } catch (const Error &ex) {
            throw Error("store sensor error '" + r.name + "' of solution " + std::to_string(solution_id) + ": " +
                            ex.what(),
                        ex.sqlite_code());
        }
        st.reset();
    }
}

void SolutionRepo::set_epoch_count(int64_t solution_id, int64_t count) {
    Statement &st = db_.cached("UPDATE solutions SET trajectory_epochs = ?2 WHERE id = ?1", "count trajectory epochs");
    StatementReset reset(st);
    st.bind(1, solution_id);
    st.bind(2, count);
    st.run();
}

int64_t SolutionRepo::store(const SolutionRow &summary, const EpochSource &epochs,
                            std::span<const DgpsResidualRow> residuals, std::span<const SensorErrorRow> sensor_errors) {
    Transaction tx(db_);
    const int64_t id = insert_summary(summary);
    const int64_t epoch_count = insert_epochs(id, epochs);
    insert_details(id, residuals, sensor_errors);
    set_epoch_count(id, epoch_count);
    tx.commit();
    return id;
}

int64_t SolutionRepo::begin_draft(int64_t mission_id, std::optional<int64_t> job_id) {
    SolutionRow placeholder; // replaced whole by finish_draft
    placeholder.mission_id = mission_id;
    placeholder.job_id = job_id;
    placeholder.status = SolutionStatus::Failed;
    placeholder.message = "being written";
    Transaction tx(db_);
    const int64_t id = insert_summary(placeholder);
    Statement &st = db_.cached("INSERT INTO solution_drafts (solution_id) VALUES (?1)", "begin solution draft");
    StatementReset reset(st);
    st.bind(1, id);
    st.run();
    tx.commit();
    return id;
}

int64_t SolutionRepo::draft_epochs(int64_t draft_id) {
    Statement &st = db_.cached("SELECT epochs FROM solution_drafts WHERE solution_id = ?1", "read solution draft");
    StatementReset reset(st);
    st.bind(1, draft_id);
    if (!st.step()) {
        throw Error("solution " + std::to_string(draft_id) + " (" + db_.path() + ") is not a draft");
    }
    return st.int64(0);
}

void SolutionRepo::append_epochs(int64_t draft_id, std::span<const TrajectoryEpochRow> epochs) {
    Transaction tx(db_);
    const int64_t before = draft_epochs(draft_id);
    const int64_t n = insert_epochs(draft_id, source_of(epochs));
    Statement &st = db_.cached("UPDATE solution_drafts SET epochs = ?2 WHERE solution_id = ?1", "count draft epochs");
    StatementReset reset(st);
    st.bind(1, draft_id);
    st.bind(2, before + n);
    st.run();
    tx.commit();
}

int64_t SolutionRepo::finish_draft(int64_t draft_id, const SolutionRow &summary,
                                   std::span<const DgpsResidualRow> residuals,
                                   std::span<const SensorErrorRow> sensor_errors) {
    Transaction tx(db_);
    const int64_t epoch_count = draft_epochs(draft_id);
    {
        Statement &st = db_.cached("UPDATE solutions SET (" SUMMARY_NAMES ") = (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9,"
                                   " ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25,"
                                   " ?26, ?27, ?28, ?29, ?30, ?31, ?32)"
                                   " WHERE id = ?33 AND mission_id = ?1 AND job_id IS ?2",
                                   "complete solution draft");
        StatementReset reset(st);
        bind_summary(st, summary, db_.now_utime());
        st.bind(33, draft_id);
        st.run();
        if (db_.changes() != 1) {
            throw Error("solution " + std::to_string(draft_id) + " (" + db_.path() +
                        ") was begun for another mission or job than its summary's (mission " +
                        std::to_string(summary.mission_id) + ")");
        }
    }
    insert_details(draft_id, residuals, sensor_errors);
    set_epoch_count(draft_id, epoch_count);
    {
        Statement &st = db_.cached("DELETE FROM solution_drafts WHERE solution_id = ?1", "end solution draft");
        StatementReset reset(st);
        st.bind(1, draft_id);
        st.run();
    }
    tx.commit();
    return epoch_count;
}

bool SolutionRepo::discard_draft(int64_t draft_id, std::size_t batch_epochs) {
    // The epochs first, a batch a transaction (like they were stored), then the row.
    for (;;) {
        Transaction tx(db_);
        Statement &st =
            db_.cached("DELETE FROM trajectory_epochs WHERE solution_id = ?1 AND utime IN"
                       " (SELECT utime FROM trajectory_epochs WHERE solution_id = ?1 ORDER BY utime LIMIT ?2)"
                       " AND EXISTS (SELECT 1 FROM solution_drafts WHERE solution_id = ?1)",
                       "discard the epochs of a solution draft");
        StatementReset reset(st);
        st.bind(1, draft_id);
        st.bind(2, static_cast<int64_t>(std::max<std::size_t>(batch_epochs, 1)));
        st.run();
        const bool more = db_.changes() > 0;
        tx.commit();
        if (!more) {
            break;
        }
    }
    Transaction tx(db_);
    Statement &st =
        db_.cached("DELETE FROM solutions WHERE id = ?1 AND id IN (SELECT solution_id FROM solution_drafts)",
                   "discard solution draft");
    StatementReset reset(st);
    st.bind(1, draft_id);
    st.run();
    const bool discarded = db_.changes() > 0;
    tx.commit();
    return discarded;
}

int64_t SolutionRepo::discard_drafts() {
    Transaction tx(db_);
    Statement &st = db_.cached("DELETE FROM solutions WHERE id IN (SELECT solution_id FROM solution_drafts)",
                               "discard solution drafts");
    StatementReset reset(st);
    st.run();
    const int64_t n = db_.changes();
    tx.commit();
    return n;
}

int64_t SolutionRepo::store(const SolutionRow &summary, std::span<const TrajectoryEpochRow> epochs,
                            std::span<const DgpsResidualRow> residuals, std::span<const SensorErrorRow> sensor_errors) {
    return store(summary, source_of(epochs), residuals, sensor_errors);
}

std::optional<SolutionRow> SolutionRepo::find(int64_t solution_id) {
    Statement &st =
        db_.cached("SELECT " SOLUTION_COLUMNS " FROM solutions WHERE id = ?1 AND" NOT_A_DRAFT, "find solution");
    StatementReset reset(st);
    st.bind(1, solution_id);
    if (!st.step()) {
        return std::nullopt;
    }
    return decode_solution(st);
}

std::vector<SolutionRow> SolutionRepo::list(int64_t mission_id) {
    Statement &st =
        db_.cached("SELECT " SOLUTION_COLUMNS " FROM solutions WHERE mission_id = ?1 AND" NOT_A_DRAFT " ORDER BY id",
                   "list solutions of mission");
    StatementReset reset(st);
    st.bind(1, mission_id);
    std::vector<SolutionRow> out;
    while (st.step()) {
        out.push_back(decode_solution(st));
    }
    return out;
}

EpochCursor SolutionRepo::epochs_cursor(int64_t solution_id, TimeRange range) {
    Statement st =
        db_.prepare("SELECT " EPOCH_COLUMNS " FROM trajectory_epochs"
                    " WHERE solution_id = ?1 AND utime >= ?2 AND utime < ?3" AND_NO_DRAFT_HOLDS_THEM " ORDER BY utime",
                    "read trajectory epochs");
    st.bind(1, solution_id);
    st.bind(2, range.from_utime);
    st.bind(3, range.to_utime);
    return EpochCursor(std::move(st), decode_epoch);
}

void SolutionRepo::for_each_epoch(int64_t solution_id, TimeRange range,
                                  const std::function<void(const TrajectoryEpochRow &)> &fn) {
    EpochCursor cursor = epochs_cursor(solution_id, range);
    TrajectoryEpochRow e;
    while (cursor.next(e)) {
        fn(e);
    }
}

std::vector<TrajectoryEpochRow> SolutionRepo::epochs(int64_t solution_id, TimeRange range) {
    std::vector<TrajectoryEpochRow> out;
    for_each_epoch(solution_id, range, [&](const TrajectoryEpochRow &e) { out.push_back(e); });
    return out;
}

std::optional<EpochSpan> SolutionRepo::epoch_span(int64_t solution_id, TimeRange range) {
    Statement &st = db_.cached("SELECT min(utime), max(utime), count(*) FROM trajectory_epochs"
                               " WHERE solution_id = ?1 AND utime >= ?2 AND utime < ?3" AND_NO_DRAFT_HOLDS_THEM,
                               "read the span of trajectory epochs");
    StatementReset reset(st);
    st.bind(1, solution_id);
    st.bind(2, range.from_utime);
    st.bind(3, range.to_utime);
    if (!st.step() || st.is_null(0)) {
        return std::nullopt;
    }
    return EpochSpan{st.int64(0), st.int64(1), st.int64(2)};
}

std::vector<DgpsResidualRow> SolutionRepo::residuals(int64_t solution_id, TimeRange range) {
    Statement &st = db_.cached("SELECT utime, residual_n_m, residual_e_m, residual_d_m, w_n, w_e, w_d, rejected"
                               " FROM dgps_residuals WHERE solution_id = ?1 AND utime >= ?2 AND utime < ?3"
                               " ORDER BY utime",
                               "read DGPS residuals");
    StatementReset reset(st);
    st.bind(1, solution_id);
    st.bind(2, range.from_utime);
    st.bind(3, range.to_utime);
    std::vector<DgpsResidualRow> out;
    while (st.step()) {
        DgpsResidualRow r;
        r.utime = st.int64(0);
        r.residual_ned_m = {st.real(1), st.real(2), st.real(3)};
        r.w_ned = {st.real(4), st.real(5), st.real(6)};
        r.rejected = st.boolean(7);
        out.push_back(r);
    }
    return out;
}

std::vector<SensorErrorRow> SolutionRepo::sensor_errors(int64_t solution_id) {
    Statement &st = db_.cached("SELECT name, value, std, unit FROM sensor_errors WHERE solution_id = ?1 ORDER BY id",
                               "read sensor errors");
    StatementReset reset(st);
    st.bind(1, solution_id);
    std::vector<SensorErrorRow> out;
    while (st.step()) {
        out.push_back(SensorErrorRow{st.text(0), st.real(1), st.real(2), st.text(3)});
    }
    return out;
}

} // namespace geotraj::storage
