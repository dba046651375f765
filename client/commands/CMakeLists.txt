# The `geotraj` executable: one cmd_NAME.cpp per subcommand (listed in command_list.hpp, in the
# order of `geotraj --help`) and main.cpp. Adding a command is a file here, a line in
# command_list.hpp and one in this list.
# May use: every client folder, service/sim (geotraj simulate), service/adjust, storage,
# service/nav, service/daemon_config, lcmtypes.
add_executable(geotraj
    main.cpp
    cmd_adjust.cpp
    cmd_events.cpp
    cmd_export.cpp
    cmd_import.cpp
    cmd_missions.cpp
    cmd_pose.cpp
    cmd_report.cpp
    cmd_show.cpp
    cmd_simulate.cpp
    cmd_process.cpp
    cmd_status.cpp
    cmd_compare.cpp
    imu_format_option.cpp
    map_frame_option.cpp
)
target_link_libraries(geotraj PRIVATE
    geotraj_client_report geotraj_client_formats geotraj_client_trajectory geotraj_client_cli
    geotraj_sim geotraj_lcmtypes CLI11::CLI11 nlohmann_json::nlohmann_json
)
geotraj_target_settings(geotraj)
