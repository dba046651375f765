// Streams the rows of one query in order without holding them all in memory:
//
//     ImuCursor cursor = reader.imu(mission_id);
//     ImuRow row;
//     while (cursor.next(row)) { ... }
//
// A cursor holds its own prepared statement and, while rows remain, a read snapshot of the
// database (WAL: it sees the file as it was when reading began and does not block writers).
// It must not outlive its Database.
#pragma once

#include "storage/statement.hpp"

#include <utility>

namespace geotraj::storage {

template <class Row> class Cursor {
public:
    using Decode = void (*)(const Statement &, Row &);

    Cursor(Statement statement, Decode decode) : statement_(std::move(statement)), decode_(decode) {}

    // Reads the next row into row; false (row untouched) after the last one.
    bool next(Row &row) {
        if (done_) {
            return false;
        }
        if (!statement_.step()) {
            close();
            return false;
        }
        decode_(statement_, row);
        return true;
    }

    // Ends the query early and releases its read snapshot.
    void close() noexcept {
        done_ = true;
        statement_.reset();
    }

private:
    Statement statement_;
    Decode decode_;
    bool done_ = false;
};

} // namespace geotraj::storage
