// The one exception type of the storage layer. Its message says what failed, in which
// database file, and what SQLite said, e.g.
//   "insert IMU sample of mission 3 at utime 1400000000123456 (/var/lib/geotraj/geotraj.sqlite):
//    FOREIGN KEY constraint failed"
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;

namespace geotraj::storage {

class Error : public std::runtime_error {
public:
    // sqlite_code is SQLite's extended result code, 0 for errors found by geotraj itself.
    explicit Error(const std::string &message, int sqlite_code = 0);

    int sqlite_code() const noexcept { return sqlite_code_; }

private:
    int sqlite_code_;
};

// Throws Error("<what> (<path>): <sqlite3_errmsg(db)>") for the failed call that returned rc.
// With db == nullptr the message comes from sqlite3_errstr(rc).
[[noreturn]] void throw_sqlite_error(sqlite3 *db, int rc, std::string_view what, std::string_view path);

} // namespace geotraj::storage
