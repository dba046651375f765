#include "storage/transaction.hpp"

#include "storage/database.hpp"

#include <sqlite3.h>

namespace geotraj::storage {

Transaction::Transaction(Database &db) : db_(db), depth_(db.transaction_depth()) {
    if (depth_ == 0) {
        Statement &begin = db_.cached("BEGIN IMMEDIATE", "begin write transaction");
        StatementReset reset(begin);
        begin.run();
    } else {
        // Savepoint names are identifiers, not values: built from the nesting depth only.
        savepoint_ = "geotraj_sp" + std::to_string(depth_);
        db_.exec("SAVEPOINT " + savepoint_, "begin nested transaction");
    }
    ++db_.transaction_depth();
}

Transaction::~Transaction() {
    if (done_) {
        return;
    }
    --db_.transaction_depth();
    // Some errors (SQLITE_FULL, SQLITE_IOERR, SQLITE_NOMEM, ...) make SQLite roll the whole
    // transaction back itself; then there is nothing left to undo.
    if (sqlite3_get_autocommit(db_.handle()) != 0) {
        return;
    }
    // A destructor cannot throw. The rollback can only fail when the connection is already
    // broken, and then the next statement on it reports the error.
    if (savepoint_.empty()) {
        sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
    } else {
        const std::string sql = "ROLLBACK TO " + savepoint_ + "; RELEASE " + savepoint_;
        sqlite3_exec(db_.handle(), sql.c_str(), nullptr, nullptr, nullptr);
    }
}

void Transaction::commit() {
    if (savepoint_.empty()) {
        Statement &commit = db_.cached("COMMIT", "commit transaction");
        StatementReset reset(commit);
        commit.run();
    } else {
        db_.exec("RELEASE " + savepoint_, "commit nested transaction");
    }
    done_ = true;
    --db_.transaction_depth();
}

} // namespace geotraj::storage
