// One geotraj database: a single SQLite file in WAL mode holding missions, their IMU and
// DGPS samples, processing jobs and solutions (schema in storage/schema.hpp).
//
// A Database is one SQLite connection. Use it from one thread at a time; every thread (the
// recorder's writer, the worker, a client) opens its own. Several connections and processes
// may use one file at once: WAL lets readers run beside the one writer, and a writer that
// finds the file locked waits up to OpenOptions::busy_timeout before failing.
//
// The repositories (MissionRepo, SampleWriter, SampleReader, JobQueue, SolutionRepo) and
// cursors keep a reference to their Database, which must outlive them.
#pragma once

#include "storage/clock.hpp"
#include "storage/statement.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>

struct sqlite3;

namespace geotraj::storage {

enum class OpenMode {
    ReadWrite, // open or create the file, switch it to WAL, migrate the schema to the current version
    ReadOnly,  // open an existing file at the current schema version; never create, migrate or write
};

struct OpenOptions {
    // How long a statement waits for another connection's lock before failing with SQLITE_BUSY.
    std::chrono::milliseconds busy_timeout{10'000};
    // Page cache of this connection, KiB.
    int cache_size_kib = 16 * 1024;
    // A commit that leaves the WAL longer than this checkpoints it into the database file.
    // Larger than SQLite's 1000 pages so that the pages every batch touches (the right edge
    // of the sample b-tree) are copied back once per many batches, not once per few.
    int wal_autocheckpoint_pages = 4096;
    // After a checkpoint the WAL file is truncated to at most this size.
    int64_t journal_size_limit_bytes = int64_t{64} * 1024 * 1024;
};

// The result of Database::quick_check().
struct IntegrityReport {
    bool ok = false;
    std::string message; // "ok", or one problem per line as SQLite words it
};

class Database {
public:
    // Throws Error when the file cannot be opened, is not an SQLite database, has a schema
    // newer than this build understands, or (ReadOnly) does not exist or is not migrated.
    explicit Database(const std::filesystem::path &path, OpenMode mode = OpenMode::ReadWrite,
                      const OpenOptions &options = {});
    ~Database();
    Database(const Database &) = delete;
    Database &operator=(const Database &) = delete;
    Database(Database &&) = delete;
    Database &operator=(Database &&) = delete;

    static Database open(const std::filesystem::path &path, const OpenOptions &options = {}) {
        return Database(path, OpenMode::ReadWrite, options);
    }
    static Database open_readonly(const std::filesystem::path &path, const OpenOptions &options = {}) {
        return Database(path, OpenMode::ReadOnly, options);
    }

    const std::string &path() const { return path_; }
    bool read_only() const { return mode_ == OpenMode::ReadOnly; }

    // PRAGMA user_version of the file.
    int schema_version();

    // PRAGMA quick_check (b-tree and page structure, NOT NULL / CHECK constraints) plus
    // PRAGMA foreign_key_check. Reads the whole file: seconds for a large database. Damage
    // is reported in the result (ok = false), even when it stops the check itself.
    IntegrityReport quick_check();

    // "Now" for the times the storage layer stamps itself, µs on the GPS time scale.
    int64_t now_utime() const { return clock_(); }
    void set_clock(Clock clock) { clock_ = std::move(clock); }

    // ---- for the classes of storage/ -------------------------------------------------
    sqlite3 *handle() const { return db_; }
    // A new prepared statement, owned by the caller (cursors that outlive one call).
    Statement prepare(std::string_view sql, std::string what);
    // A statement prepared once per connection and reused. The caller resets it before
    // returning (StatementReset); it must not be in use by a caller further up the stack.
    Statement &cached(std::string_view sql, std::string_view what);
    // Runs SQL that returns no rows and takes no values; it may hold several statements.
    void exec(const std::string &sql, std::string_view what);
    // Rows changed by the last INSERT/UPDATE/DELETE, and the rowid of the last INSERT.
    int64_t changes() const;
    int64_t last_insert_rowid() const;
    // Nesting depth of storage::Transaction on this connection.
    int &transaction_depth() { return transaction_depth_; }

private:
    void open_connection(int flags);
    void configure(const OpenOptions &options);
    void check_geotraj_file(int version);
    void switch_to_wal(const OpenOptions &options);
    int64_t pragma_int64(const char *sql, std::string_view what);
    std::string pragma_text(const char *sql, std::string_view what);
    void close() noexcept;

    struct StringHash {
        using is_transparent = void;
        size_t operator()(std::string_view s) const noexcept { return std::hash<std::string_view>{}(s); }
    };

    std::string path_;
    OpenMode mode_;
    sqlite3 *db_ = nullptr;
    Clock clock_ = system_clock_utime;
    int transaction_depth_ = 0;
    std::unordered_map<std::string, std::unique_ptr<Statement>, StringHash, std::equal_to<>> cache_;
};

} // namespace geotraj::storage
