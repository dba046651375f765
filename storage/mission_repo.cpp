#include "storage/mission_repo.hpp"

#include "storage/database.hpp"
#include "storage/error.hpp"
#include "storage/schema.hpp"
#include "storage/transaction.hpp"

namespace geotraj::storage {

namespace {

#define MISSION_COLUMNS                                                                                                \
    "m.id, m.name, m.source, m.state, m.opened_utime, m.closed_utime, m.created_utime, m.updated_utime,"               \
    " m.imu_missing_by_seq, m.dgps_missing_by_seq"
constexpr int kMissionColumnCount = 10;

// a solution still being written (storage::SolutionRepo::begin_draft) is not the mission's latest
#define S_NOT_A_DRAFT GEOTRAJ_SQL_NOT_A_DRAFT("s.id")

#define SUMMARY_COLUMNS                                                                                                \
    MISSION_COLUMNS ", m.imu_count, m.dgps_count,"                                                                     \
                    " (SELECT min(utime) FROM imu_samples WHERE mission_id = m.id),"                                   \
                    " (SELECT max(utime) FROM imu_samples WHERE mission_id = m.id),"                                   \
                    " (SELECT min(utime) FROM dgps_fixes WHERE mission_id = m.id),"                                    \
                    " (SELECT max(utime) FROM dgps_fixes WHERE mission_id = m.id),"                                    \
                    " (SELECT max(id) FROM solutions s WHERE mission_id = m.id AND" S_NOT_A_DRAFT "),"                 \
                    " (SELECT max(id) FROM solutions s WHERE mission_id = m.id AND status = 'ok' AND" S_NOT_A_DRAFT    \
                    ")"

MissionRow decode_mission(const Statement &st) {
    MissionRow m;
    m.id = st.int64(0);
    m.name = st.text(1);
    m.source = st.text(2);
    m.state = parse_mission_state(st.text(3));
    m.opened_utime = st.int64(4);
    m.closed_utime = st.optional_int64(5);
    m.created_utime = st.int64(6);
    m.updated_utime = st.int64(7);
    m.imu_missing_by_seq = st.int64(8);
    m.dgps_missing_by_seq = st.int64(9);
    return m;
}

MissionSummary decode_summary(const Statement &st) {
    MissionSummary s;
    s.mission = decode_mission(st);
    int c = kMissionColumnCount;
    s.imu_count = st.int64(c++);
    s.dgps_count = st.int64(c++);
    s.first_imu_utime = st.optional_int64(c++);
    s.last_imu_utime = st.optional_int64(c++);
    s.first_dgps_utime = st.optional_int64(c++);
    s.last_dgps_utime = st.optional_int64(c++);
    s.latest_solution_id = st.optional_int64(c++);
    s.latest_ok_solution_id = st.optional_int64(c++);
    return s;
}

std::optional<MissionRow> find_one(Database &db, std::string_view sql, std::string_view what, const auto &bind_key) {
    Statement &st = db.cached(sql, what);
    StatementReset reset(st);
    bind_key(st);
    if (!st.step()) {
        return std::nullopt;
    }
    return decode_mission(st);
}

} // namespace

MissionRow MissionRepo::create(std::string_view name, std::string_view source, int64_t opened_utime,
                               const Settings &settings) {
    Transaction tx(db_);
    if (find_by_name(name)) {
        throw Error("mission '" + std::string(name) + "' already exists in " + db_.path());
    }
    if (const auto open = recording_of(source)) {
        throw Error("source '" + std::string(source) + "' is already recording mission '" + open->name + "' in " +
                    db_.path() + "; close it before opening mission '" + std::string(name) + "'");
    }
    const int64_t now = db_.now_utime();
    {
        Statement &st = db_.cached("INSERT INTO missions (name, source, state, opened_utime, created_utime, "
                                   "updated_utime) VALUES (?1, ?2, 'recording', ?3, ?4, ?4)",
                                   "insert mission");
        StatementReset reset(st);
        st.bind(1, name);
        st.bind(2, source);
        st.bind(3, opened_utime);
        st.bind(4, now);
        st.run();
    }
    const int64_t id = db_.last_insert_rowid();
    for (const auto &[key, value] : settings) {
        set_setting(id, key, value);
    }
    tx.commit();
    return MissionRow{
        id, std::string(name), std::string(source), MissionState::Recording, opened_utime, std::nullopt, now, now, 0,
        0};
}

std::optional<MissionRow> MissionRepo::find(int64_t id) {
    return find_one(db_, "SELECT " MISSION_COLUMNS " FROM missions m WHERE m.id = ?1", "find mission by id",
                    [&](Statement &st) { st.bind(1, id); });
}

std::optional<MissionRow> MissionRepo::find_by_name(std::string_view name) {
    return find_one(db_, "SELECT " MISSION_COLUMNS " FROM missions m WHERE m.name = ?1", "find mission by name",
                    [&](Statement &st) { st.bind(1, name); });
}

MissionRow MissionRepo::get(int64_t id) {
    auto m = find(id);
    if (!m) {
        throw Error("no mission with id " + std::to_string(id) + " in " + db_.path());
    }
    return *m;
}

std::vector<MissionSummary> MissionRepo::list() {
    Statement &st =
        db_.cached("SELECT " SUMMARY_COLUMNS " FROM missions m ORDER BY m.opened_utime, m.id", "list missions");
    StatementReset reset(st);
    std::vector<MissionSummary> out;
    while (st.step()) {
        out.push_back(decode_summary(st));
    }
    return out;
}

std::optional<MissionSummary> MissionRepo::summary(int64_t id) {
    Statement &st = db_.cached("SELECT " SUMMARY_COLUMNS " FROM missions m WHERE m.id = ?1", "read mission summary");
    StatementReset reset(st);
    st.bind(1, id);
    if (!st.step()) {
        return std::nullopt;
    }
    return decode_summary(st);
}

std::vector<MissionRow> MissionRepo::recording() {
    Statement &st = db_.cached("SELECT " MISSION_COLUMNS
                               " FROM missions m WHERE m.state = 'recording' ORDER BY m.opened_utime, m.id",
                               "list recording missions");
    StatementReset reset(st);
    std::vector<MissionRow> out;
    while (st.step()) {
        out.push_back(decode_mission(st));
    }
    return out;
}

std::optional<MissionRow> MissionRepo::recording_of(std::string_view source) {
    return find_one(db_, "SELECT " MISSION_COLUMNS " FROM missions m WHERE m.source = ?1 AND m.state = 'recording'",
                    "find the recording mission of a source", [&](Statement &st) { st.bind(1, source); });
}

void MissionRepo::set_state(int64_t id, MissionState state) {
    // Every write is an IMMEDIATE transaction: it waits for the lock instead of failing with
    // SQLITE_BUSY_SNAPSHOT when another connection commits between its read and its write.
    Transaction tx(db_);
    {
        Statement &st =
            db_.cached("UPDATE missions SET state = ?2, updated_utime = ?3 WHERE id = ?1", "set mission state");
        StatementReset reset(st);
        st.bind(1, id);
        st.bind(2, to_string(state));
        st.bind(3, db_.now_utime());
        st.run();
    }
    if (db_.changes() == 0) {
        throw Error("set state of mission " + std::to_string(id) + " to " + std::string(to_string(state)) + " (" +
                    db_.path() + "): no such mission");
    }
    tx.commit();
}

void MissionRepo::add_missing_by_seq(int64_t id, int64_t imu, int64_t dgps) {
    if (imu < 0 || dgps < 0) {
        throw Error("add missing samples to mission " + std::to_string(id) + ": negative count");
    }
    Transaction tx(db_);
    {
        Statement &st = db_.cached("UPDATE missions SET imu_missing_by_seq = imu_missing_by_seq + ?2,"
                                   " dgps_missing_by_seq = dgps_missing_by_seq + ?3 WHERE id = ?1",
                                   "count missing samples");
        StatementReset reset(st);
        st.bind(1, id);
        st.bind(2, imu);
        st.bind(3, dgps);
        st.run();
    }
    if (db_.changes() == 0) {
        throw Error("add missing samples to mission " + std::to_string(id) + " (" + db_.path() + "): no such mission");
    }
    tx.commit();
}

bool MissionRepo::close(int64_t id, int64_t closed_utime, MissionState state) {
    if (state != MissionState::Closed && state != MissionState::Aborted) {
        throw Error("close mission " + std::to_string(id) + ": the state after recording is closed or aborted, not " +
                    std::string(to_string(state)));
    }
    Transaction tx(db_);
    get(id); // throws for a missing mission
    Statement &st = db_.cached("UPDATE missions SET state = ?2, closed_utime = ?3, updated_utime = ?4 "
                               "WHERE id = ?1 AND state = 'recording'",
                               "close mission");
    StatementReset reset(st);
    st.bind(1, id);
    st.bind(2, to_string(state));
    st.bind(3, closed_utime);
    st.bind(4, db_.now_utime());
    st.run();
    const bool closed = db_.changes() == 1;
    tx.commit();
    return closed;
}

Settings MissionRepo::settings(int64_t id) {
    Statement &st = db_.cached("SELECT key, value FROM mission_settings WHERE mission_id = ?1 ORDER BY key",
                               "read mission settings");
    StatementReset reset(st);
    st.bind(1, id);
    Settings out;
    while (st.step()) {
        out.emplace(st.text(0), st.text(1));
    }
    return out;
}

void MissionRepo::set_setting(int64_t id, std::string_view key, std::string_view value) {
    Transaction tx(db_);
    {
        Statement &st = db_.cached("INSERT INTO mission_settings (mission_id, key, value) VALUES (?1, ?2, ?3) "
                                   "ON CONFLICT (mission_id, key) DO UPDATE SET value = excluded.value",
                                   "store mission setting");
        StatementReset reset(st);
        st.bind(1, id);
        st.bind(2, key);
        st.bind(3, value);
        st.run();
    }
    tx.commit();
}

std::optional<int64_t> MissionRepo::last_activity_utime(int64_t id) {
    Statement &st =
        db_.cached("SELECT max(m.opened_utime, coalesce(m.closed_utime, m.opened_utime),"
                   " coalesce((SELECT max(utime) FROM imu_samples WHERE mission_id = m.id), m.opened_utime),"
                   " coalesce((SELECT max(utime) FROM dgps_fixes WHERE mission_id = m.id), m.opened_utime))"
                   " FROM missions m WHERE m.id = ?1",
                   "read last activity of mission");
    StatementReset reset(st);
    st.bind(1, id);
    if (!st.step()) {
        return std::nullopt;
    }
    return st.int64(0);
}

} // namespace geotraj::storage
