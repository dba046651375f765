#include "storage/statement.hpp"

#include "storage/database.hpp"
#include "storage/error.hpp"

#include <sqlite3.h>

#include <cmath>
#include <limits>
#include <utility>

namespace geotraj::storage {

Statement::Statement(Database &db, std::string_view sql, std::string what) : db_(&db), what_(std::move(what)) {
    const int rc = sqlite3_prepare_v3(db.handle(), sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT,
                                      &stmt_, nullptr);
    if (rc != SQLITE_OK) {
        sqlite3_finalize(stmt_); // stmt_ is NULL after a failed prepare; finalize(NULL) is a no-op
        stmt_ = nullptr;
        fail(rc, "prepare");
    }
    if (stmt_ == nullptr) {
        throw Error("prepare " + what_ + " (" + db.path() + "): the SQL holds no statement");
    }
}

Statement::~Statement() {
    // sqlite3_finalize returns the error of the last step, already reported by step().
    sqlite3_finalize(stmt_);
}

Statement::Statement(Statement &&other) noexcept
    : db_(other.db_), stmt_(std::exchange(other.stmt_, nullptr)), what_(std::move(other.what_)) {}

Statement &Statement::operator=(Statement &&other) noexcept {
    if (this != &other) {
        sqlite3_finalize(stmt_);
        db_ = other.db_;
        stmt_ = std::exchange(other.stmt_, nullptr);
        what_ = std::move(other.what_);
    }
    return *this;
}

void Statement::fail(int rc, std::string_view action) const {
    std::string what;
    if (!action.empty()) {
        what.append(action).append(" ");
    }
    what.append(what_);
    throw_sqlite_error(db_->handle(), rc, what, db_->path());
}

void Statement::bind(int index, int64_t value) {
    const int rc = sqlite3_bind_int64(stmt_, index, value);
    if (rc != SQLITE_OK) {
        fail(rc, "bind parameter of");
    }
}

void Statement::bind(int index, double value) {
    if (std::isnan(value)) {
        bind_null(index);
        return;
    }
    const int rc = sqlite3_bind_double(stmt_, index, value);
    if (rc != SQLITE_OK) {
        fail(rc, "bind parameter of");
    }
}

void Statement::bind(int index, std::string_view value) {
    const int rc = sqlite3_bind_text64(stmt_, index, value.data(), value.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
    if (rc != SQLITE_OK) {
        fail(rc, "bind parameter of");
    }
}

void Statement::bind(int index, const std::optional<int64_t> &value) {
    if (value) {
        bind(index, *value);
    } else {
        bind_null(index);
    }
}

void Statement::bind_null(int index) {
    const int rc = sqlite3_bind_null(stmt_, index);
    if (rc != SQLITE_OK) {
        fail(rc, "bind parameter of");
    }
}

bool Statement::step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) {
        return true;
    }
    if (rc == SQLITE_DONE) {
        return false;
    }
    fail(rc, "");
}

void Statement::run() {
    while (step()) {
    }
}

void Statement::reset() noexcept {
    sqlite3_reset(stmt_);          // returns the last step's error, already thrown by step()
    sqlite3_clear_bindings(stmt_); // always SQLITE_OK
}

bool Statement::is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }

int64_t Statement::int64(int col) const { return sqlite3_column_int64(stmt_, col); }

double Statement::real(int col) const {
    if (is_null(col)) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    return sqlite3_column_double(stmt_, col);
}

std::string Statement::text(int col) const {
    const unsigned char *p = sqlite3_column_text(stmt_, col);
    if (p == nullptr) {
        // NULL is either an SQL NULL or an out-of-memory error while converting the value.
        if (sqlite3_errcode(db_->handle()) == SQLITE_NOMEM) {
            fail(SQLITE_NOMEM, "read text column of");
        }
        return {};
    }
    const int n = sqlite3_column_bytes(stmt_, col);
    return std::string(reinterpret_cast<const char *>(p), static_cast<size_t>(n));
}

std::optional<int64_t> Statement::optional_int64(int col) const {
    if (is_null(col)) {
        return std::nullopt;
    }
    return int64(col);
}

} // namespace geotraj::storage
