# The service layers: nav <- adjust <- worker <- geotrajd; recorder uses storage.
add_subdirectory(nav)
add_subdirectory(adjust)
add_subdirectory(recorder)
add_subdirectory(worker)

# The daemon: config, logging, threads, signals.
add_executable(geotrajd geotrajd.cpp)
target_link_libraries(geotrajd PRIVATE geotraj_recorder geotraj_worker geotraj_adjust yaml-cpp CLI11::CLI11 spdlog::spdlog)
geotraj_target_settings(geotrajd)
