// A write transaction on a Database (RAII): rolled back unless commit() is called.
//
// The outermost Transaction is BEGIN IMMEDIATE: it takes the write lock at once (waiting up
// to the busy timeout), so it never fails half-way for a lock. A Transaction opened while
// another is active on the same connection is a SAVEPOINT inside it, so repository calls
// that are atomic on their own can be combined into one atomic unit:
//
//     Transaction tx(db);
//     const int64_t id = solutions.store(summary, epochs, residuals, errors);
//     jobs.mark_done(job.id, id);
//     tx.commit();
#pragma once

#include <string>

namespace geotraj::storage {

class Database;

class Transaction {
public:
    explicit Transaction(Database &db);
    ~Transaction();
    Transaction(const Transaction &) = delete;
    Transaction &operator=(const Transaction &) = delete;

    // Makes the changes durable (outermost) or folds them into the enclosing transaction.
    // After a failed commit the destructor rolls back.
    void commit();

private:
    Database &db_;
    int depth_;
    std::string savepoint_; // empty for the outermost transaction
    bool done_ = false;
};

} // namespace geotraj::storage
