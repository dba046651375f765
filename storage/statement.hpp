// A prepared SQLite statement (RAII over sqlite3_stmt). Values are only ever bound, never
// formatted into SQL text. Every SQLite return code is checked; a failure throws
// storage::Error naming what the statement does, the database file and SQLite's message.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

struct sqlite3_stmt;

namespace geotraj::storage {

class Database;

class Statement {
public:
    // Prepares sql on db; `what` describes the statement in error messages ("insert IMU sample").
    Statement(Database &db, std::string_view sql, std::string what);
    ~Statement();
    Statement(Statement &&other) noexcept;
    Statement &operator=(Statement &&other) noexcept;
    Statement(const Statement &) = delete;
    Statement &operator=(const Statement &) = delete;

    // Parameters are numbered from 1, as in SQLite. A NaN double binds NULL (SQLite cannot
    // store NaN); real() reads NULL back as NaN.
    void bind(int index, int64_t value);
    void bind(int index, int value) { bind(index, static_cast<int64_t>(value)); }
    void bind(int index, bool value) { bind(index, static_cast<int64_t>(value ? 1 : 0)); }
    void bind(int index, double value);
    void bind(int index, std::string_view value);
    void bind(int index, const char *value) { bind(index, std::string_view(value)); }
    void bind(int index, const std::string &value) { bind(index, std::string_view(value)); }
    void bind(int index, const std::optional<int64_t> &value);
    void bind_null(int index);

    // Runs the statement to its next row: true when a row is available, false when done.
    bool step();
    // Steps a statement that returns no rows (INSERT, UPDATE, ...).
    void run();

    // Makes the statement ready to run again and clears its bindings. Never throws: the only
    // error sqlite3_reset reports is the one the last step() already threw.
    void reset() noexcept;

    // Columns of the current row, numbered from 0.
    bool is_null(int col) const;
    int64_t int64(int col) const;
    double real(int col) const; // NaN for NULL
    bool boolean(int col) const { return int64(col) != 0; }
    std::string text(int col) const;
    std::optional<int64_t> optional_int64(int col) const;

    const std::string &what() const { return what_; }

private:
    [[noreturn]] void fail(int rc, std::string_view action) const;

    Database *db_;
    sqlite3_stmt *stmt_ = nullptr;
    std::string what_;
};

// Resets a statement when leaving a scope, so a cached statement never keeps its read
// snapshot (and the WAL) pinned after an exception.
class StatementReset {
public:
    explicit StatementReset(Statement &statement) : statement_(statement) {}
    ~StatementReset() { statement_.reset(); }
    StatementReset(const StatementReset &) = delete;
    StatementReset &operator=(const StatementReset &) = delete;

private:
    Statement &statement_;
};

} // namespace geotraj::storage
