#include "storage/sample_reader.hpp"

#include "storage/database.hpp"
#include "storage/error.hpp"

#include <algorithm>

namespace geotraj::storage {

namespace {

#define IMU_COLUMNS                                                                                                    \
    "mission_id, utime, seq, dt_s, dtheta_x_rad, dtheta_y_rad, dtheta_z_rad, dvel_x_mps, dvel_y_mps, dvel_z_mps"
#define DGPS_COLUMNS                                                                                                   \
    "mission_id, utime, seq, lat_rad, lon_rad, h_m, std_n_m, std_e_m, std_d_m, has_velocity, vel_n_mps, vel_e_mps,"    \
    " vel_d_mps, std_vel_n_mps, std_vel_e_mps, std_vel_d_mps, fix_type, num_sats"
#define IN_RANGE " WHERE mission_id = ?1 AND utime >= ?2 AND utime < ?3"

void decode_imu(const Statement &st, ImuRow &r) {
    r.mission_id = st.int64(0);
    r.utime = st.int64(1);
    r.seq = st.int64(2);
    r.dt_s = st.real(3);
    r.dtheta_rad = {st.real(4), st.real(5), st.real(6)};
    r.dvel_mps = {st.real(7), st.real(8), st.real(9)};
}

void decode_dgps(const Statement &st, DgpsRow &r) {
    r.mission_id = st.int64(0);
    r.utime = st.int64(1);
    r.seq = st.int64(2);
    r.lat_rad = st.real(3);
    r.lon_rad = st.real(4);
    r.h_m = st.real(5);
    r.std_ned_m = {st.real(6), st.real(7), st.real(8)};
    r.has_velocity = st.boolean(9);
    r.vel_ned_mps = {st.real(10), st.real(11), st.real(12)};
    r.std_vel_ned_mps = {st.real(13), st.real(14), st.real(15)};
    r.fix_type = static_cast<int>(st.int64(16));
    r.num_sats = static_cast<int>(st.int64(17));
}

void bind_range(Statement &st, int64_t mission_id, TimeRange range) {
    st.bind(1, mission_id);
    st.bind(2, range.from_utime);
    st.bind(3, range.to_utime);
}

template <class Row> std::vector<Row> collect(Cursor<Row> cursor) {
    std::vector<Row> out;
    Row row;
    while (cursor.next(row)) {
        out.push_back(row);
    }
    return out;
}

void bind_all(Statement &st, int64_t mission_id) { st.bind(1, mission_id); }
void bind_all(Statement &st, int64_t mission_id, int64_t second) {
    st.bind(1, mission_id);
    st.bind(2, second);
}

// The first row the query gives for its parameters (?1 the mission, ?2 a time or a limit).
template <class Row, class... Params>
std::optional<Row> first_row(Database &db, std::string_view sql, std::string_view what,
                             void (*decode)(const Statement &, Row &), Params... params) {
    Statement &st = db.cached(sql, what);
    StatementReset reset(st);
    bind_all(st, params...);
    if (!st.step()) {
        return std::nullopt;
    }
    Row row;
    decode(st, row);
    return row;
}

// The last `n` rows of a query ordered by time descending, in time order.
template <class Row>
std::vector<Row> last_rows(Database &db, std::string_view sql, std::string_view what, int64_t mission_id, size_t n,
                           void (*decode)(const Statement &, Row &)) {
    Statement &st = db.cached(sql, what);
    StatementReset reset(st);
    bind_all(st, mission_id, static_cast<int64_t>(n));
    std::vector<Row> out;
    while (st.step()) {
        decode(st, out.emplace_back());
    }
    std::reverse(out.begin(), out.end());
    return out;
}

int64_t count(Database &db, std::string_view sql, std::string_view what, int64_t mission_id, TimeRange range) {
    Statement &st = db.cached(sql, what);
    StatementReset reset(st);
    bind_range(st, mission_id, range);
    if (!st.step()) {
        throw Error(std::string(what) + " (" + db.path() + "): count(*) returned no row");
    }
    return st.int64(0);
}

} // namespace

ImuCursor SampleReader::imu(int64_t mission_id, TimeRange range) {
    Statement st =
        db_.prepare("SELECT " IMU_COLUMNS " FROM imu_samples" IN_RANGE " ORDER BY utime", "read IMU samples");
    bind_range(st, mission_id, range);
    return ImuCursor(std::move(st), decode_imu);
}

DgpsCursor SampleReader::dgps(int64_t mission_id, TimeRange range) {
    Statement st = db_.prepare("SELECT " DGPS_COLUMNS " FROM dgps_fixes" IN_RANGE " ORDER BY utime", "read DGPS fixes");
    bind_range(st, mission_id, range);
    return DgpsCursor(std::move(st), decode_dgps);
}

void SampleReader::for_each_imu(int64_t mission_id, TimeRange range, const std::function<void(const ImuRow &)> &fn) {
    ImuCursor cursor = imu(mission_id, range);
    ImuRow row;
    while (cursor.next(row)) {
        fn(row);
    }
}

void SampleReader::for_each_dgps(int64_t mission_id, TimeRange range, const std::function<void(const DgpsRow &)> &fn) {
    DgpsCursor cursor = dgps(mission_id, range);
    DgpsRow row;
    while (cursor.next(row)) {
        fn(row);
    }
}

std::vector<ImuRow> SampleReader::read_imu(int64_t mission_id, TimeRange range) {
    return collect(imu(mission_id, range));
}

std::vector<DgpsRow> SampleReader::read_dgps(int64_t mission_id, TimeRange range) {
    return collect(dgps(mission_id, range));
}

int64_t SampleReader::count_imu(int64_t mission_id, TimeRange range) {
    return count(db_, "SELECT count(*) FROM imu_samples" IN_RANGE, "count IMU samples", mission_id, range);
}

int64_t SampleReader::count_dgps(int64_t mission_id, TimeRange range) {
    return count(db_, "SELECT count(*) FROM dgps_fixes" IN_RANGE, "count DGPS fixes", mission_id, range);
}

std::optional<ImuRow> SampleReader::last_imu(int64_t mission_id) {
    return first_row<ImuRow>(
        db_, "SELECT " IMU_COLUMNS " FROM imu_samples WHERE mission_id = ?1 ORDER BY utime DESC LIMIT 1",
        "read last IMU sample", decode_imu, mission_id);
}

std::optional<DgpsRow> SampleReader::last_dgps(int64_t mission_id) {
    return first_row<DgpsRow>(
        db_, "SELECT " DGPS_COLUMNS " FROM dgps_fixes WHERE mission_id = ?1 ORDER BY utime DESC LIMIT 1",
        "read last DGPS fix", decode_dgps, mission_id);
}

std::vector<ImuRow> SampleReader::last_imu(int64_t mission_id, size_t n) {
    return last_rows<ImuRow>(
        db_, "SELECT " IMU_COLUMNS " FROM imu_samples WHERE mission_id = ?1 ORDER BY utime DESC LIMIT ?2",
        "read last IMU samples", mission_id, n, decode_imu);
}

std::vector<DgpsRow> SampleReader::last_dgps(int64_t mission_id, size_t n) {
    return last_rows<DgpsRow>(
        db_, "SELECT " DGPS_COLUMNS " FROM dgps_fixes WHERE mission_id = ?1 ORDER BY utime DESC LIMIT ?2",
        "read last DGPS fixes", mission_id, n, decode_dgps);
}

std::optional<ImuRow> SampleReader::imu_at(int64_t mission_id, int64_t utime) {
    return first_row<ImuRow>(db_, "SELECT " IMU_COLUMNS " FROM imu_samples WHERE mission_id = ?1 AND utime = ?2",
                             "read IMU sample at a time", decode_imu, mission_id, utime);
}

std::optional<DgpsRow> SampleReader::dgps_at(int64_t mission_id, int64_t utime) {
    return first_row<DgpsRow>(db_, "SELECT " DGPS_COLUMNS " FROM dgps_fixes WHERE mission_id = ?1 AND utime = ?2",
                              "read DGPS fix at a time", decode_dgps, mission_id, utime);
}

} // namespace geotraj::storage
