# Tests of the geotraj client, in the folders of client/: each folder's unit tests link only
# that folder's library (and what it may use), so a call across layers fails to link;
# commands/ runs the executable.
geotraj_test(client_cli_test
    cli/adjust_config_file_test.cpp
    cli/progress_test.cpp
    cli/time_arg_test.cpp
)
target_link_libraries(client_cli_test PRIVATE geotraj_client_cli)

geotraj_test(client_trajectory_test
    trajectory/epoch_selection_test.cpp
    trajectory/exterior_orientation_test.cpp
    trajectory/map_frame_test.cpp
    trajectory/trajectory_interpolation_test.cpp
    trajectory/trajectory_reader_test.cpp
    trajectory/truth_comparison_test.cpp
)
target_link_libraries(client_trajectory_test PRIVATE geotraj_client_trajectory geotraj_sim ${GEOGRAPHICLIB_LIBRARY})
target_include_directories(client_trajectory_test SYSTEM PRIVATE ${GEOGRAPHICLIB_INCLUDE_DIR})

geotraj_test(client_formats_test
    formats/decimal_text_test.cpp
    formats/event_times_test.cpp
    formats/imu_rates_test.cpp
    formats/malformed_input_test.cpp
    formats/rtklib_pos_test.cpp
    formats/rtklib_tag_test.cpp
    formats/sbet_test.cpp
    formats/text_readers_test.cpp
    formats/trajectory_csv_test.cpp
)
target_link_libraries(client_formats_test PRIVATE geotraj_client_formats)

geotraj_test(client_report_test
    report/display_units_test.cpp
    report/report_parts_test.cpp
)
target_link_libraries(client_report_test PRIVATE geotraj_client_report)

geotraj_test(client_adjust_cli_test commands/adjust_cli_test.cpp)
target_link_libraries(client_adjust_cli_test PRIVATE geotraj_client_formats)
target_compile_definitions(client_adjust_cli_test PRIVATE GEOTRAJ_EXE="$<TARGET_FILE:geotraj>")
add_dependencies(client_adjust_cli_test geotraj)

# The real walk from its logger's raw files (rates, time tag, stale reads, .pos) against its converted files.
geotraj_test(client_raw_walk_cli_test commands/raw_walk_cli_test.cpp)
target_link_libraries(client_raw_walk_cli_test PRIVATE geotraj_client_formats)
target_compile_definitions(client_raw_walk_cli_test PRIVATE GEOTRAJ_EXE="$<TARGET_FILE:geotraj>")
add_dependencies(client_raw_walk_cli_test geotraj)

# The engine's defaults on third-party flights and the real walk, against the optimal smoother.
geotraj_test(client_third_party_flights_test commands/third_party_flights_test.cpp)
target_link_libraries(client_third_party_flights_test PRIVATE geotraj_nav)
target_compile_definitions(client_third_party_flights_test PRIVATE GEOTRAJ_EXE="$<TARGET_FILE:geotraj>")
add_dependencies(client_third_party_flights_test geotraj)

geotraj_test(client_simulate_cli_test commands/simulate_cli_test.cpp)
target_link_libraries(client_simulate_cli_test PRIVATE geotraj_lcmtypes)
target_include_directories(client_simulate_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(client_simulate_cli_test PRIVATE GEOTRAJ_EXE="$<TARGET_FILE:geotraj>")
add_dependencies(client_simulate_cli_test geotraj)

# geotraj import kfgins: the files of geotraj simulate --kfgins give the simulation's LCM log.
geotraj_test(client_import_cli_test commands/import_cli_test.cpp)
target_link_libraries(client_import_cli_test PRIVATE geotraj_lcmtypes)
target_include_directories(client_import_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(client_import_cli_test PRIVATE GEOTRAJ_EXE="$<TARGET_FILE:geotraj>")
add_dependencies(client_import_cli_test geotraj)

# Opening the database and choosing mission and solution, on missions processed by the worker.
geotraj_test(client_database_access_test cli/database_access_test.cpp)
target_link_libraries(client_database_access_test PRIVATE geotraj_client_cli geotraj_test_processed_mission)

# geotraj missions, show, pose and events on a database of processed and truth missions.
geotraj_test(client_query_cli_test commands/query_cli_test.cpp)
target_link_libraries(client_query_cli_test PRIVATE geotraj_client_cli geotraj_test_processed_mission)
target_compile_definitions(client_query_cli_test PRIVATE GEOTRAJ_EXE="$<TARGET_FILE:geotraj>")
add_dependencies(client_query_cli_test geotraj)

# geotraj export on missions processed by the worker: every format read back against the store.
geotraj_test(client_export_cli_test commands/export_cli_test.cpp)
target_link_libraries(client_export_cli_test PRIVATE geotraj_client_formats geotraj_test_processed_mission)
target_compile_definitions(client_export_cli_test PRIVATE GEOTRAJ_EXE="$<TARGET_FILE:geotraj>")
add_dependencies(client_export_cli_test geotraj)

# geotraj status / process against a real geotrajd over LCM, in a private network namespace.
geotraj_netns_test(client_service_cli_test commands/service_cli_test.cpp)
target_link_libraries(client_service_cli_test PRIVATE geotraj_test_processed_mission geotraj_lcmtypes Threads::Threads)
target_compile_definitions(client_service_cli_test PRIVATE GEOTRAJ_EXE="$<TARGET_FILE:geotraj>" GEOTRAJD_PATH="$<TARGET_FILE:geotrajd>")
add_dependencies(client_service_cli_test geotraj geotrajd)

geotraj_test(client_compare_cli_test commands/compare_cli_test.cpp)
target_link_libraries(client_compare_cli_test PRIVATE geotraj_test_processed_mission)
target_compile_definitions(client_compare_cli_test PRIVATE GEOTRAJ_EXE="$<TARGET_FILE:geotraj>")
add_dependencies(client_compare_cli_test geotraj)

# `geotraj report` loaded in headless Chromium (Debian chromium). A missing chromium makes the
# test fail with a clear message, it is not skipped.
find_program(GEOTRAJ_CHROMIUM_EXE chromium)
geotraj_test(client_report_cli_test commands/report_cli_test.cpp commands/headless_chromium.cpp)
target_link_libraries(client_report_cli_test PRIVATE geotraj_test_processed_mission)
target_compile_definitions(client_report_cli_test PRIVATE GEOTRAJ_EXE="$<TARGET_FILE:geotraj>"
                                                          GEOTRAJ_CHROMIUM="${GEOTRAJ_CHROMIUM_EXE}")
add_dependencies(client_report_cli_test geotraj)

# geotraj export, pose and events in a map frame (--crs, --height) against GeographicLib's UTM.
geotraj_test(client_map_frames_cli_test commands/map_frames_cli_test.cpp)
target_link_libraries(client_map_frames_cli_test PRIVATE geotraj_client_formats geotraj_test_processed_mission
                                                         ${GEOGRAPHICLIB_LIBRARY})
target_include_directories(client_map_frames_cli_test SYSTEM PRIVATE ${GEOGRAPHICLIB_INCLUDE_DIR})
target_compile_definitions(client_map_frames_cli_test PRIVATE GEOTRAJ_EXE="$<TARGET_FILE:geotraj>")
add_dependencies(client_map_frames_cli_test geotraj)
