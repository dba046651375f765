# The service layers: nav <- adjust <- worker <- geotrajd; recorder uses storage; nav <- sim
# (the simulator, for the client and the tests, never for adjust).
add_subdirectory(nav)
add_subdirectory(sim)
add_subdirectory(adjust)
add_subdirectory(recorder)
add_subdirectory(worker)

# geotrajd's YAML config; the client reads it too (database path, LCM URL, channels).
add_library(geotraj_daemon_config daemon_config.cpp)
target_include_directories(geotraj_daemon_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geotraj_daemon_config PUBLIC geotraj_adjust geotraj_lcmtypes PRIVATE yaml-cpp)
geotraj_target_settings(geotraj_daemon_config)

# The daemon: logging, threads, signals.
add_executable(geotrajd geotrajd.cpp)
target_link_libraries(geotrajd PRIVATE geotraj_daemon_config geotraj_recorder geotraj_worker geotraj_adjust CLI11::CLI11 spdlog::spdlog)
geotraj_target_settings(geotrajd)
