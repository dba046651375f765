// The database schema as a list of migration steps, versioned by PRAGMA user_version.
//
// Step i takes a file from version i to version i+1 (step 0 creates the schema in an empty
// file). Each step runs in its own IMMEDIATE transaction together with the user_version
// update, so a file is always at exactly one known version. A file newer than this build
// is refused, an older one is migrated when opened read-write.
//
// To change the schema, append a step; never edit a released one. A step that rebuilds a
// table must cope with foreign_keys=ON (it cannot be switched off inside a transaction):
// create the new table, copy, drop the old one, rename, in that order.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace geotraj::storage {

class Database;

struct Migration {
    std::string_view description; // what the step does, for error messages
    std::string_view sql;         // DDL/DML without values, may hold several statements
};

// The geotraj schema: schema_migrations()[i] migrates version i -> i+1.
std::span<const Migration> schema_migrations();

// The schema version this build writes and reads: schema_migrations().size().
inline constexpr int kSchemaVersion = 4;

// SQL, for string-literal concatenation in the repositories' queries: true when the solution
// whose id is the SQL expression `id` is not a draft being written (version 4, solution_drafts).
#define GEOTRAJ_SQL_NOT_A_DRAFT(id) " NOT EXISTS (SELECT 1 FROM solution_drafts d WHERE d.solution_id = " id ")"

// PRAGMA application_id of a geotraj database ("GEOT"), set by step 0.
inline constexpr int32_t kApplicationId = 0x47454f54;

// Applies steps[version..] to db, one transaction per step; returns the number applied.
// Another process may migrate the same file concurrently: each step re-reads the version
// inside its transaction. Throws Error (the transaction rolled back, the file unchanged by
// the failed step) when a step fails, and refuses a file newer than steps.size().
int migrate(Database &db, std::span<const Migration> steps);

// Throws the error for a file whose schema version is newer than this build understands.
[[noreturn]] void throw_newer_schema(const std::string &path, int version, int understood = kSchemaVersion);

} // namespace geotraj::storage
