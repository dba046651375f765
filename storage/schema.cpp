#include "storage/schema.hpp"

#include "storage/database.hpp"
#include "storage/error.hpp"
#include "storage/transaction.hpp"

#include <array>

namespace geotraj::storage {

namespace {

// Version 1: the first schema.
//
// Units are in the column names; times are int64 µs on the GPS time scale; angles rad.
// Doubles that may legitimately be unknown are nullable (SQLite stores NaN as NULL, and the
// API reads NULL back as NaN). The sample, epoch and residual tables are WITHOUT ROWID with
// PRIMARY KEY (mission_id, utime) / (solution_id, utime): the primary key is the clustered
// index that serves the time-range queries, and it makes a re-sent sample a conflict.
constexpr std::string_view kSchemaV1 = R"sql(
PRAGMA application_id = 1195724628;

CREATE TABLE missions (
    id             INTEGER PRIMARY KEY,
    name           TEXT    NOT NULL UNIQUE CHECK (name <> ''),
    source         TEXT    NOT NULL,
    state          TEXT    NOT NULL DEFAULT 'recording'
                   CHECK (state IN ('recording', 'closed', 'processing', 'processed', 'failed', 'aborted')),
    opened_utime   INTEGER NOT NULL,
    closed_utime   INTEGER,
    -- rows of imu_samples / dgps_fixes, kept up to date by the sample writer in the same transaction
    imu_count      INTEGER NOT NULL DEFAULT 0,
    dgps_count     INTEGER NOT NULL DEFAULT 0,
    created_utime  INTEGER NOT NULL,
    updated_utime  INTEGER NOT NULL
) STRICT;

-- A platform records into one mission at a time: its samples go to that mission.
CREATE UNIQUE INDEX missions_recording_source ON missions (source) WHERE state = 'recording';

CREATE TABLE mission_settings (
    mission_id     INTEGER NOT NULL REFERENCES missions (id) ON DELETE CASCADE,
    key            TEXT    NOT NULL CHECK (key <> ''),
    value          TEXT    NOT NULL,
    PRIMARY KEY (mission_id, key)
) STRICT, WITHOUT ROWID;

CREATE TABLE imu_samples (
    mission_id     INTEGER NOT NULL REFERENCES missions (id) ON DELETE CASCADE,
    utime          INTEGER NOT NULL, -- end of the sampling interval
    seq            INTEGER NOT NULL,
    dt_s           REAL    NOT NULL,
    dtheta_x_rad   REAL    NOT NULL,
    dtheta_y_rad   REAL    NOT NULL,
    dtheta_z_rad   REAL    NOT NULL,
    dvel_x_mps     REAL    NOT NULL,
    dvel_y_mps     REAL    NOT NULL,
    dvel_z_mps     REAL    NOT NULL,
    PRIMARY KEY (mission_id, utime)
) STRICT, WITHOUT ROWID;

CREATE TABLE dgps_fixes (
    mission_id     INTEGER NOT NULL REFERENCES missions (id) ON DELETE CASCADE,
    utime          INTEGER NOT NULL,
    seq            INTEGER NOT NULL,
    lat_rad        REAL    NOT NULL,
    lon_rad        REAL    NOT NULL,
    h_m            REAL    NOT NULL, -- ellipsoidal height
    std_n_m        REAL    NOT NULL,
    std_e_m        REAL    NOT NULL,
    std_d_m        REAL    NOT NULL,
    has_velocity   INTEGER NOT NULL CHECK (has_velocity IN (0, 1)),
    vel_n_mps      REAL,
    vel_e_mps      REAL,
    vel_d_mps      REAL,
    std_vel_n_mps  REAL,
    std_vel_e_mps  REAL,
    std_vel_d_mps  REAL,
    fix_type       INTEGER NOT NULL CHECK (fix_type BETWEEN 0 AND 4), -- geotraj.dgps_t FIX_*
    num_sats       INTEGER NOT NULL CHECK (num_sats >= 0),
    PRIMARY KEY (mission_id, utime)
) STRICT, WITHOUT ROWID;

CREATE TABLE jobs (
    id             INTEGER PRIMARY KEY,
    mission_id     INTEGER NOT NULL REFERENCES missions (id) ON DELETE CASCADE,
    state          TEXT    NOT NULL DEFAULT 'queued' CHECK (state IN ('queued', 'running', 'done', 'failed')),
    attempts       INTEGER NOT NULL DEFAULT 0, -- times the job was claimed
    queued_utime   INTEGER NOT NULL,
    started_utime  INTEGER,
    finished_utime INTEGER,
    error_message  TEXT,
    solution_id    INTEGER REFERENCES solutions (id) ON DELETE SET NULL
) STRICT;
CREATE INDEX jobs_state ON jobs (state, id);
CREATE INDEX jobs_mission ON jobs (mission_id, id);
CREATE INDEX jobs_solution ON jobs (solution_id);

-- Settings overriding the service defaults and the mission's settings for one job.
CREATE TABLE job_settings (
    job_id         INTEGER NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
    key            TEXT    NOT NULL CHECK (key <> ''),
    value          TEXT    NOT NULL,
    PRIMARY KEY (job_id, key)
) STRICT, WITHOUT ROWID;

CREATE TABLE solutions (
    id                    INTEGER PRIMARY KEY,
    mission_id            INTEGER NOT NULL REFERENCES missions (id) ON DELETE CASCADE,
    job_id                INTEGER REFERENCES jobs (id) ON DELETE SET NULL,
    status                TEXT    NOT NULL CHECK (status IN ('ok', 'failed')),
    message               TEXT    NOT NULL DEFAULT '',
    created_utime         INTEGER NOT NULL,
    imu_samples           INTEGER NOT NULL,
    imu_missing           INTEGER NOT NULL,
    dgps_epochs           INTEGER NOT NULL,
    dgps_rejected         INTEGER NOT NULL,
    trajectory_epochs     INTEGER NOT NULL, -- rows of trajectory_epochs
    iterations            INTEGER NOT NULL,
    converged             INTEGER NOT NULL CHECK (converged IN (0, 1)),
    sigma0                REAL,             -- a-posteriori std of unit weight, dimensionless
    global_test_passed    INTEGER CHECK (global_test_passed IN (0, 1)), -- NULL: not tested
    residual_rms_n_m      REAL,
    residual_rms_e_m      REAL,
    residual_rms_d_m      REAL,
    lever_arm_x_m         REAL,             -- antenna minus IMU centre, body FRD
    lever_arm_y_m         REAL,
    lever_arm_z_m         REAL,
    processing_time_s     REAL
) STRICT;
CREATE INDEX solutions_mission ON solutions (mission_id, id);
CREATE INDEX solutions_job ON solutions (job_id);

CREATE TABLE trajectory_epochs (
    solution_id    INTEGER NOT NULL REFERENCES solutions (id) ON DELETE CASCADE,
    utime          INTEGER NOT NULL,
    lat_rad        REAL    NOT NULL,
    lon_rad        REAL    NOT NULL,
    h_m            REAL    NOT NULL,
    vel_n_mps      REAL    NOT NULL,
    vel_e_mps      REAL    NOT NULL,
    vel_d_mps      REAL    NOT NULL,
    roll_rad       REAL    NOT NULL,
    pitch_rad      REAL    NOT NULL,
    yaw_rad        REAL    NOT NULL,
    std_n_m        REAL,
    std_e_m        REAL,
    std_d_m        REAL,
    std_vel_n_mps  REAL,
    std_vel_e_mps  REAL,
    std_vel_d_mps  REAL,
    std_roll_rad   REAL,
    std_pitch_rad  REAL,
    std_yaw_rad    REAL,
    PRIMARY KEY (solution_id, utime)
) STRICT, WITHOUT ROWID;

CREATE TABLE dgps_residuals (
    solution_id    INTEGER NOT NULL REFERENCES solutions (id) ON DELETE CASCADE,
    utime          INTEGER NOT NULL,
    residual_n_m   REAL,
    residual_e_m   REAL,
    residual_d_m   REAL,
    w_n            REAL, -- standardized residuals (w-test statistics), dimensionless
    w_e            REAL,
    w_d            REAL,
    rejected       INTEGER NOT NULL CHECK (rejected IN (0, 1)),
    PRIMARY KEY (solution_id, utime)
) STRICT, WITHOUT ROWID;

-- Estimated IMU sensor errors; value and std in `unit` (SI). Read back in insertion order.
CREATE TABLE sensor_errors (
    id             INTEGER PRIMARY KEY,
    solution_id    INTEGER NOT NULL REFERENCES solutions (id) ON DELETE CASCADE,
    name           TEXT    NOT NULL CHECK (name <> ''),
    value          REAL,
    std            REAL,
    unit           TEXT    NOT NULL,
    UNIQUE (solution_id, name)
) STRICT;
)sql";

// Version 2: per mission, the samples the recorder found missing by their sequence numbers
// (imu_t.seq / dgps_t.seq jumps: sent but never received), so that a mission says how many
// samples it lost. Files of version 1 get 0 (nothing was counted then).
constexpr std::string_view kSchemaV2 = R"sql(
ALTER TABLE missions ADD COLUMN imu_missing_by_seq INTEGER NOT NULL DEFAULT 0 CHECK (imu_missing_by_seq >= 0);
ALTER TABLE missions ADD COLUMN dgps_missing_by_seq INTEGER NOT NULL DEFAULT 0 CHECK (dgps_missing_by_seq >= 0);
)sql";

// Version 3: per solution, what the adjustment found in its input (storage::SolutionInputRow):
// IMU gaps bridged and too long to bridge, the IMU clock against its time stamps, the DGPS
// fixes used by type and those not used. NULL in solutions stored before (nothing was
// counted then) and in failed ones; all set or all NULL.
constexpr std::string_view kSchemaV3 = R"sql(
ALTER TABLE solutions ADD COLUMN imu_gaps_bridged INTEGER CHECK (imu_gaps_bridged >= 0);
ALTER TABLE solutions ADD COLUMN imu_gap_breaks INTEGER CHECK (imu_gap_breaks >= 0);
ALTER TABLE solutions ADD COLUMN imu_gap_longest_s REAL;
ALTER TABLE solutions ADD COLUMN imu_gap_total_s REAL;
ALTER TABLE solutions ADD COLUMN imu_clock_ppm REAL;
ALTER TABLE solutions ADD COLUMN imu_clock_corrected INTEGER CHECK (imu_clock_corrected IN (0, 1));
ALTER TABLE solutions ADD COLUMN dgps_fixed INTEGER CHECK (dgps_fixed >= 0);
ALTER TABLE solutions ADD COLUMN dgps_float INTEGER CHECK (dgps_float >= 0);
ALTER TABLE solutions ADD COLUMN dgps_code INTEGER CHECK (dgps_code >= 0);
ALTER TABLE solutions ADD COLUMN dgps_single INTEGER CHECK (dgps_single >= 0);
ALTER TABLE solutions ADD COLUMN dgps_no_position INTEGER CHECK (dgps_no_position >= 0);
ALTER TABLE solutions ADD COLUMN dgps_outside_imu INTEGER CHECK (dgps_outside_imu >= 0);
)sql";

// Version 4: solutions being written. The worker stores a long trajectory in batches, each its
// own short transaction (the recorder writes between them), under a solution row listed here;
// the last transaction completes the row and removes it from this table. A solution listed
// here is not one yet: every read leaves it out, and a start of geotrajd deletes those a crash
// left behind (storage::SolutionRepo's draft calls).
constexpr std::string_view kSchemaV4 = R"sql(
CREATE TABLE solution_drafts (
    solution_id    INTEGER PRIMARY KEY REFERENCES solutions (id) ON DELETE CASCADE,
    epochs         INTEGER NOT NULL DEFAULT 0 CHECK (epochs >= 0) -- rows of trajectory_epochs so far
) STRICT;
)sql";

constexpr std::array<Migration, 4> kMigrations = {{
    {"create the geotraj schema (version 1)", kSchemaV1},
    {"missions count the samples missing by sequence number (version 2)", kSchemaV2},
    {"solutions say what the adjustment found in its input (version 3)", kSchemaV3},
    {"solutions can be stored in batches (version 4)", kSchemaV4},
}};

static_assert(kMigrations.size() == kSchemaVersion, "kSchemaVersion must equal the number of migration steps");
static_assert(kApplicationId == 1195724628, "kSchemaV1 sets PRAGMA application_id to kApplicationId");

} // namespace

std::span<const Migration> schema_migrations() { return kMigrations; }

void throw_newer_schema(const std::string &path, int version, int understood) {
    throw Error("database " + path + " has schema version " + std::to_string(version) +
                " but this geotraj understands up to " + std::to_string(understood) + "; upgrade geotraj");
}

int migrate(Database &db, std::span<const Migration> steps) {
    const int target = static_cast<int>(steps.size());
    int version = db.schema_version();
    if (version > target) {
        throw_newer_schema(db.path(), version, target);
    }
    int applied = 0;
    while (version < target) {
        Transaction tx(db);
        version = db.schema_version(); // another connection may have migrated meanwhile
        if (version > target) {
            throw_newer_schema(db.path(), version, target);
        }
        if (version == target) {
            break; // the transaction rolls back: nothing to do
        }
        const Migration &step = steps[static_cast<size_t>(version)];
        db.exec(std::string(step.sql), "migrate schema version " + std::to_string(version) + " -> " +
                                           std::to_string(version + 1) + " (" + std::string(step.description) + ")");
        // PRAGMA takes no bound parameters; the value is the step number, not user input.
        db.exec("PRAGMA user_version = " + std::to_string(version + 1), "set schema version");
        tx.commit();
        ++version;
        ++applied;
    }
    return applied;
}

} // namespace geotraj::storage
