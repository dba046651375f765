# Storage: the SQLite schema, its migrations and the typed repositories. A leaf layer:
# SQLite and the standard library only; the only code in geotraj that writes SQL.
add_library(geotraj_storage
    clock.cpp
    database.cpp
    error.cpp
    job.cpp
    job_queue.cpp
    mission.cpp
    mission_repo.cpp
    sample_reader.cpp
    sample_writer.cpp
    schema.cpp
    solution.cpp
    solution_repo.cpp
    statement.cpp
    transaction.cpp
)
target_include_directories(geotraj_storage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geotraj_storage PRIVATE SQLite::SQLite3)
geotraj_target_settings(geotraj_storage)
