# Command-line plumbing shared by every command: the read-only database and the mission and
# solution choice, the LCM link to geotrajd, times on the command line, the adjustment
# settings file, output files written under a temporary name, the progress bar.
# May use: storage, service/nav, service/adjust (settings), service/daemon_config, lcmtypes.
add_library(geotraj_client_cli
    adjust_config_file.cpp
    database_access.cpp
    gps_time_text.cpp
    output_file.cpp
    progress.cpp
    service_link.cpp
    time_arg.cpp
)
target_include_directories(geotraj_client_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geotraj_client_cli
    PUBLIC geotraj_adjust geotraj_nav geotraj_storage geotraj_daemon_config geotraj_lcmtypes CLI11::CLI11
    PRIVATE yaml-cpp
)
geotraj_target_settings(geotraj_client_cli)
