# Benchmarks print figures; they are built with the tests but not run by ctest.
find_package(benchmark REQUIRED)

add_executable(mechanization_bench mechanization_bench.cpp)
target_link_libraries(mechanization_bench PRIVATE geotraj_nav benchmark::benchmark)
geotraj_target_settings(mechanization_bench)

add_executable(adjust_bench adjust_bench.cpp)
target_link_libraries(adjust_bench PRIVATE geotraj_adjust geotraj_sim benchmark::benchmark)
geotraj_target_settings(adjust_bench)

add_executable(storage_bench storage_bench.cpp)
target_link_libraries(storage_bench PRIVATE geotraj_storage geotraj_lcmtypes benchmark::benchmark)
geotraj_target_settings(storage_bench)

# geotraj export of an hour at 200 Hz, each format (runs the executable).
add_executable(export_bench export_bench.cpp)
target_include_directories(export_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(export_bench PRIVATE geotraj_storage benchmark::benchmark)
target_compile_definitions(export_bench PRIVATE GEOTRAJ_EXE="$<TARGET_FILE:geotraj>")
add_dependencies(export_bench geotraj)
geotraj_target_settings(export_bench)

add_executable(report_bench report_bench.cpp)
target_link_libraries(report_bench PRIVATE geotraj_client_report geotraj_test_processed_mission benchmark::benchmark)
geotraj_target_settings(report_bench)

add_executable(pose_bench pose_bench.cpp)
target_link_libraries(pose_bench PRIVATE geotraj_client_formats benchmark::benchmark)
geotraj_target_settings(pose_bench)

# geotrajd ingest over loopback multicast: run by hand in a network namespace,
#     tests/service/in_netns.sh build/tests/bench/ingest_bench
find_program(LCM_LOGPLAYER lcm-logplayer)
add_executable(ingest_bench ingest_bench.cpp)
target_link_libraries(ingest_bench PRIVATE geotraj_storage geotraj_lcmtypes geotraj_client_formats Threads::Threads)
geotraj_target_settings(ingest_bench)
target_compile_definitions(ingest_bench PRIVATE GEOTRAJD_PATH="$<TARGET_FILE:geotrajd>" GEOTRAJ_EXE="$<TARGET_FILE:geotraj>"
                                                LCM_LOGPLAYER_PATH="${LCM_LOGPLAYER}")
add_dependencies(ingest_bench geotrajd geotraj)

# The smoother against the least-squares stage alone over noise realizations of S2 (by hand).
add_executable(smoother_seeds_bench smoother_seeds_bench.cpp)
target_include_directories(smoother_seeds_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(smoother_seeds_bench PRIVATE geotraj_test_scenario)
geotraj_target_settings(smoother_seeds_bench)

# 1, 2 and 4 hours at 400 Hz through geotraj adjust and through geotrajd (by hand, in a network
# namespace): tests/service/in_netns.sh build/tests/bench/long_flight_bench [--hours 1,2,4,8]
add_executable(long_flight_bench long_flight_bench.cpp)
target_link_libraries(long_flight_bench PRIVATE geotraj_storage geotraj_lcmtypes geotraj_client_formats Threads::Threads)
geotraj_target_settings(long_flight_bench)
target_compile_definitions(long_flight_bench PRIVATE GEOTRAJD_PATH="$<TARGET_FILE:geotrajd>"
                                                     GEOTRAJ_EXE="$<TARGET_FILE:geotraj>"
                                                     LCM_LOGPLAYER_PATH="${LCM_LOGPLAYER}")
add_dependencies(long_flight_bench geotrajd geotraj)

# geotraj adjust against KF-GINS (built outside the repository) on the same KF-GINS text files (by hand):
#     build/tests/bench/kf_gins_bench --kf-gins /tmp/kfgins/src/bin/KF-GINS [--data ../shared/data]
add_executable(kf_gins_bench kf_gins_bench.cpp)
target_link_libraries(kf_gins_bench PRIVATE geotraj_client_formats geotraj_sim)
geotraj_target_settings(kf_gins_bench)
target_compile_definitions(kf_gins_bench PRIVATE GEOTRAJ_EXE="$<TARGET_FILE:geotraj>"
                                                 GEOTRAJ_SHARED_DATA="${GEOTRAJ_SHARED_DATA}")
add_dependencies(kf_gins_bench geotraj)
