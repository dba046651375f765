# The worker: runs queued jobs through the adjustment, stores and publishes the solutions.
# May use: service/adjust, service/nav, storage, lcmtypes.
add_library(geotraj_worker
    job_runner.cpp
    mission_input.cpp
    solution_message.cpp
    solution_rows.cpp
    trajectory_chunks.cpp
    trajectory_draft.cpp
    worker.cpp
)
target_include_directories(geotraj_worker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geotraj_worker PUBLIC geotraj_adjust geotraj_storage geotraj_lcmtypes spdlog::spdlog Threads::Threads)
geotraj_target_settings(geotraj_worker)
