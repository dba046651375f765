# Storage tests: real SQLite files, in a temporary directory per test.
geotraj_test(storage_schema_test schema_test.cpp)
target_link_libraries(storage_schema_test PRIVATE geotraj_storage SQLite::SQLite3 Threads::Threads)

geotraj_test(storage_missions_test missions_test.cpp)
target_link_libraries(storage_missions_test PRIVATE geotraj_storage SQLite::SQLite3)

geotraj_test(storage_samples_test samples_test.cpp)
target_link_libraries(storage_samples_test PRIVATE geotraj_storage SQLite::SQLite3)

geotraj_test(storage_jobs_test jobs_test.cpp)
target_link_libraries(storage_jobs_test PRIVATE geotraj_storage SQLite::SQLite3 Threads::Threads)

geotraj_test(storage_solutions_test solutions_test.cpp)
target_link_libraries(storage_solutions_test PRIVATE geotraj_storage SQLite::SQLite3)

# kill -9 of a forked writer, before and during a commit.
geotraj_test(storage_crash_test crash_test.cpp)
target_link_libraries(storage_crash_test PRIVATE geotraj_storage SQLite::SQLite3)
