# The files geotraj reads and writes: KF-GINS IMU and GNSS text, IMU rates and loggers' CSV, RTKLIB .pos
# and time tags, truth .nav, event times, trajectory and events CSV, SBET/smrmsg, GeoJSON/KML, pose JSON,
# flights as LCM log files.
# May use: client/trajectory, client/cli, storage, service/nav, service/adjust, lcmtypes.
add_library(geotraj_client_formats
    decimal_text.cpp
    event_times.cpp
    events_csv.cpp
    file_time.cpp
    flight_log.cpp
    gnss_file.cpp
    gnss_text.cpp
    html_escape.cpp
    imu_rates.cpp
    imu_text.cpp
    imu_text_format.cpp
    lcm_log_writer.cpp
    numeric_text.cpp
    polled_samples.cpp
    pose_json.cpp
    rtklib_pos.cpp
    rtklib_tag.cpp
    sbet.cpp
    track_files.cpp
    trajectory_csv.cpp
    trajectory_records.cpp
    truth_nav.cpp
)
target_include_directories(geotraj_client_formats PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geotraj_client_formats
    PUBLIC geotraj_client_trajectory geotraj_client_cli geotraj_nav geotraj_lcmtypes nlohmann_json::nlohmann_json
)
geotraj_target_settings(geotraj_client_formats)
