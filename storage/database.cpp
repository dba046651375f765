#include "storage/database.hpp"

#include "storage/error.hpp"
#include "storage/schema.hpp"

#include <sqlite3.h>

#include <chrono>
#include <system_error>
#include <thread>

namespace geotraj::storage {

Database::Database(const std::filesystem::path &path, OpenMode mode, const OpenOptions &options)
    : path_(path.string()), mode_(mode) {
    try {
        if (mode == OpenMode::ReadOnly) {
            // SQLite would report a missing file as "unable to open database file"; say it plainly.
            std::error_code ec;
            if (!std::filesystem::exists(path, ec)) {
                throw Error("no such database: " + path_ + " (a read-only open never creates one)", SQLITE_CANTOPEN);
            }
            open_connection(SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX);
            configure(options);
            const int version = schema_version();
            if (version > kSchemaVersion) {
                throw_newer_schema(path_, version);
            }
            if (version < kSchemaVersion) {
                throw Error("database " + path_ + " has schema version " + std::to_string(version) +
                            " but this geotraj needs " + std::to_string(kSchemaVersion) +
                            (version == 0 ? " (it is empty or not a geotraj database)" : "") +
                            "; a read-only open does not migrate, open it once read-write (geotrajd) to migrate it");
            }
            check_geotraj_file(version);
        } else {
            open_connection(SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX);
            // SQLite silently opens a write-protected file read-only; a writer must know now.
            if (sqlite3_db_readonly(db_, "main") == 1) {
                throw Error("open database " + path_ + " read-write: the file is write-protected", SQLITE_READONLY);
            }
            configure(options);
            // Refuse a newer file before changing anything in it (even its journal mode).
            const int version = schema_version();
            if (version > kSchemaVersion) {
                throw_newer_schema(path_, version);
            }
            check_geotraj_file(version);
            switch_to_wal(options);
            exec("PRAGMA synchronous=NORMAL", "set synchronous=NORMAL");
            migrate(*this, schema_migrations());
        }
    } catch (...) {
        close();
        throw;
    }
}

Database::~Database() { close(); }

void Database::close() noexcept {
    cache_.clear(); // finalizes the cached statements
    // sqlite3_close_v2 always succeeds for a valid handle: a connection with statements still
    // alive (a cursor outliving its Database, a programming error) becomes a zombie that is
    // closed when the last of them is finalized.
    sqlite3_close_v2(db_);
    db_ = nullptr;
}

void Database::open_connection(int flags) {
    const int rc = sqlite3_open_v2(path_.c_str(), &db_, flags, nullptr);
    if (rc != SQLITE_OK) {
        // On failure db_ is either NULL (out of memory) or a handle that carries the message.
        throw_sqlite_error(db_, rc, mode_ == OpenMode::ReadOnly ? "open database read-only" : "open database", path_);
    }
}

void Database::switch_to_wal(const OpenOptions &options) {
    if (pragma_text("PRAGMA journal_mode", "read journal mode") == "wal") {
        return; // WAL is persistent: set once when the file was created
    }
    // Changing the journal mode needs the file to itself and fails at once with SQLITE_BUSY,
    // without the busy handler, while another connection (another thread of geotrajd opening
    // the new file at the same time) holds a lock: retry until the busy timeout.
    const auto deadline = std::chrono::steady_clock::now() + options.busy_timeout;
    for (;;) {
        try {
            const std::string journal = pragma_text("PRAGMA journal_mode=WAL", "switch to WAL journal mode");
            if (journal != "wal") {
                throw Error("switch to WAL journal mode (" + path_ + "): SQLite kept journal mode '" + journal +
                            "' (the file system may not support WAL's shared memory)");
            }
            return;
        } catch (const Error &e) {
            if ((e.sqlite_code() & 0xff) != SQLITE_BUSY || std::chrono::steady_clock::now() >= deadline) {
                throw;
            }
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

// PRAGMAs take no bound parameters; the values formatted into them below are integers from
// OpenOptions, never text from outside.
void Database::configure(const OpenOptions &options) {
    int rc = sqlite3_extended_result_codes(db_, 1);
    if (rc != SQLITE_OK) {
        throw_sqlite_error(db_, rc, "enable extended result codes", path_);
    }
    rc = sqlite3_busy_timeout(db_, static_cast<int>(options.busy_timeout.count()));
    if (rc != SQLITE_OK) {
        throw_sqlite_error(db_, rc, "set busy timeout", path_);
    }
    // Double-quoted strings are identifiers, never string literals (catches typos in SQL).
    rc = sqlite3_db_config(db_, SQLITE_DBCONFIG_DQS_DML, 0, nullptr);
    if (rc != SQLITE_OK) {
        throw_sqlite_error(db_, rc, "disable double-quoted string literals", path_);
    }
    rc = sqlite3_db_config(db_, SQLITE_DBCONFIG_DQS_DDL, 0, nullptr);
    if (rc != SQLITE_OK) {
        throw_sqlite_error(db_, rc, "disable double-quoted string literals", path_);
    }
    exec("PRAGMA foreign_keys=ON", "enable foreign keys");
    if (pragma_int64("PRAGMA foreign_keys", "check foreign keys") != 1) {
        throw Error("enable foreign keys (" + path_ + "): this SQLite library was built without foreign key support");
    }
    exec("PRAGMA cache_size=-" + std::to_string(options.cache_size_kib), "set cache size");
    exec("PRAGMA temp_store=MEMORY", "set temp_store=MEMORY");
    exec("PRAGMA wal_autocheckpoint=" + std::to_string(options.wal_autocheckpoint_pages), "set wal_autocheckpoint");
    exec("PRAGMA journal_size_limit=" + std::to_string(options.journal_size_limit_bytes), "set journal_size_limit");
}

void Database::check_geotraj_file(int version) {
    if (version == 0) {
        // Step 0 creates the schema; it must not mix geotraj tables into someone else's file.
        // One statement, one snapshot: a file another process migrates meanwhile is not foreign.
        if (pragma_int64("SELECT count(*) FROM sqlite_schema WHERE (SELECT user_version FROM pragma_user_version) = 0",
                         "read schema") != 0) {
            throw Error("database " + path_ +
                        " has schema version 0 but already holds tables: it is not a geotraj database");
        }
        return;
    }
    const int64_t app_id = pragma_int64("PRAGMA application_id", "read application id");
    if (app_id != kApplicationId) {
        throw Error("database " + path_ + " is not a geotraj database (application_id " + std::to_string(app_id) +
                    ", expected " + std::to_string(kApplicationId) + ")");
    }
}

int Database::schema_version() { return static_cast<int>(pragma_int64("PRAGMA user_version", "read schema version")); }

int64_t Database::pragma_int64(const char *sql, std::string_view what) {
    Statement st(*this, sql, std::string(what));
    if (!st.step()) {
        throw Error(std::string(what) + " (" + path_ + "): '" + sql + "' returned no row");
    }
    return st.int64(0);
}

std::string Database::pragma_text(const char *sql, std::string_view what) {
    Statement st(*this, sql, std::string(what));
    if (!st.step()) {
        throw Error(std::string(what) + " (" + path_ + "): '" + sql + "' returned no row");
    }
    return st.text(0);
}

IntegrityReport Database::quick_check() {
    IntegrityReport report;
    // Damage can be bad enough that the check itself stops with SQLITE_CORRUPT: that is a
    // finding, not a failure to check. Other errors (I/O, locks) are thrown.
    const auto is_damage = [](const Error &e) {
        const int primary = e.sqlite_code() & 0xff;
        return primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB;
    };
    try {
        Statement st(*this, "PRAGMA quick_check", "run quick_check");
        while (st.step()) {
            const std::string line = st.text(0);
            if (line != "ok") {
                report.message.append(line).append("\n");
            }
        }
    } catch (const Error &e) {
        if (!is_damage(e)) {
            throw;
        }
        report.message.append(e.what()).append("\n");
    }
    try {
        Statement st(*this, "PRAGMA foreign_key_check", "run foreign_key_check");
        while (st.step()) {
            report.message.append("foreign key violation: row ")
                .append(st.is_null(1) ? std::string("?") : std::to_string(st.int64(1)))
                .append(" of ")
                .append(st.text(0))
                .append(" refers to a missing row of ")
                .append(st.text(2))
                .append("\n");
        }
    } catch (const Error &e) {
        if (!is_damage(e)) {
            throw;
        }
        report.message.append(e.what()).append("\n");
    }
    report.ok = report.message.empty();
    if (report.ok) {
        report.message = "ok";
    } else {
        report.message.pop_back();
    }
    return report;
}

Statement Database::prepare(std::string_view sql, std::string what) { return Statement(*this, sql, std::move(what)); }

Statement &Database::cached(std::string_view sql, std::string_view what) {
    auto it = cache_.find(sql);
    if (it == cache_.end()) {
        it = cache_.emplace(std::string(sql), std::make_unique<Statement>(*this, sql, std::string(what))).first;
    }
    return *it->second;
}

int64_t Database::changes() const { return sqlite3_changes64(db_); }

int64_t Database::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }

void Database::exec(const std::string &sql, std::string_view what) {
    char *message = nullptr;
    const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message);
    if (rc != SQLITE_OK) {
        const std::string detail = message != nullptr ? message : sqlite3_errstr(rc);
        sqlite3_free(message);
        throw Error(std::string(what) + " (" + path_ + "): " + detail, sqlite3_extended_errcode(db_));
    }
}

} // namespace geotraj::storage
