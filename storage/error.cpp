#include "storage/error.hpp"

#include <sqlite3.h>

namespace geotraj::storage {

Error::Error(const std::string &message, int sqlite_code) : std::runtime_error(message), sqlite_code_(sqlite_code) {}

void throw_sqlite_error(sqlite3 *db, int rc, std::string_view what, std::string_view path) {
    // sqlite3_errmsg describes the most recent failed call on the connection, which is the
    // one that returned rc; sqlite3_extended_errcode refines rc (e.g. SQLITE_CONSTRAINT_UNIQUE).
    const char *detail = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    const int code = db != nullptr ? sqlite3_extended_errcode(db) : rc;
    std::string message;
    message.append(what).append(" (").append(path).append("): ").append(detail != nullptr ? detail : "unknown error");
    throw Error(message, code);
}

} // namespace geotraj::storage
