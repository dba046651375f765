# Service tests. Those using LCM run inside their own network namespace (geotraj_netns_test,
# tests/CMakeLists.txt).
geotraj_test(service_recorder_checks_test recorder_checks_test.cpp)
target_link_libraries(service_recorder_checks_test PRIVATE geotraj_recorder)

geotraj_test(service_series_check_test series_check_test.cpp)
target_link_libraries(service_series_check_test PRIVATE geotraj_recorder)

geotraj_test(service_ingest_test ingest_test.cpp)
target_link_libraries(service_ingest_test PRIVATE geotraj_recorder)

geotraj_test(service_packet_fuzz_test packet_fuzz_test.cpp)
target_link_libraries(service_packet_fuzz_test PRIVATE geotraj_recorder)

geotraj_netns_test(service_recorder_lcm_test recorder_lcm_test.cpp)
target_link_libraries(service_recorder_lcm_test PRIVATE geotraj_recorder)

# geotrajd as a child process: end to end, bad input, SIGTERM, kill -9 and restart.
geotraj_netns_test(service_geotrajd_test geotrajd_test.cpp)
target_link_libraries(service_geotrajd_test PRIVATE geotraj_storage geotraj_lcmtypes geotraj_client_formats geotraj_test_scenario
                                                    Threads::Threads)
target_compile_definitions(service_geotrajd_test PRIVATE GEOTRAJD_PATH="$<TARGET_FILE:geotrajd>")
add_dependencies(service_geotrajd_test geotrajd)

# The worker's job runner on a simulated flight (no LCM: publishing is captured).
geotraj_test(service_worker_test worker_test.cpp)
target_link_libraries(service_worker_test PRIVATE geotraj_worker geotraj_test_processed_mission)

# One ctest entry per test case of a netns test executable (cases that take a minute each).
# A filter that selects no test (a renamed case) fails instead of passing empty.
function(geotraj_netns_case name executable filter)
    add_test(NAME ${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/in_netns.sh $<TARGET_FILE:${executable}>
                                  --gtest_filter=${filter})
    set_tests_properties(${name} PROPERTIES TIMEOUT 150 FAIL_REGULAR_EXPRESSION "Running 0 tests")
endfunction()

# Simulated flights (geotraj simulate) replayed into geotrajd with the real lcm-logplayer.
# A missing lcm-logplayer fails the tests (liblcm-bin, deploy/install-deps.sh).
find_program(LCM_LOGPLAYER lcm-logplayer)
add_executable(service_replay_test replay_test.cpp)
target_link_libraries(service_replay_test PRIVATE GTest::gtest_main geotraj_storage geotraj_lcmtypes geotraj_client_formats
                                                  Threads::Threads)
geotraj_target_settings(service_replay_test)
target_compile_definitions(service_replay_test PRIVATE GEOTRAJD_PATH="$<TARGET_FILE:geotrajd>"
                                                       GEOTRAJ_EXE="$<TARGET_FILE:geotraj>"
                                                       LCM_LOGPLAYER_PATH="${LCM_LOGPLAYER}")
add_dependencies(service_replay_test geotrajd geotraj)
geotraj_netns_case(service_replay_ten_minutes service_replay_test
                   Replay.TenMinuteFlightAtTwentyTimesSpeedIsStoredProcessedAndPublished)
geotraj_netns_case(service_replay_two_platforms service_replay_test
                   Replay.TwoPlatformsReplayedAtOnceAreRecordedAndProcessedSeparately)
geotraj_netns_case(service_replay_glitched_times service_replay_test
                   Replay.GlitchedTimesAreRejectedAndTheFlightProcessesLikeTheCleanOne)
geotraj_netns_case(service_replay_reprocess service_replay_test
                   Replay.ReprocessOverLcmWithOtherSettingsAddsASecondSolutionAndKeepsTheFirst)
geotraj_netns_case(service_replay_kill_nine service_replay_test
                   Replay.KillNineDuringAReplayThenReplayingAgainCompletesTheMission)

# SIGTERM during a job (cancelled, queued again, run once on restart) and a storage error
# after the claim (the job ends failed with its reason).
add_executable(service_shutdown_test shutdown_test.cpp)
target_link_libraries(service_shutdown_test PRIVATE GTest::gtest_main geotraj_storage geotraj_lcmtypes
                                                    geotraj_test_processed_mission Threads::Threads)
geotraj_target_settings(service_shutdown_test)
target_compile_definitions(service_shutdown_test PRIVATE GEOTRAJD_PATH="$<TARGET_FILE:geotrajd>")
add_dependencies(service_shutdown_test geotrajd)
geotraj_netns_case(service_shutdown_cancels_job service_shutdown_test
                   Shutdown.SigtermDuringAJobStoresNothingAndTheRestartRunsTheJobOnce)
geotraj_netns_case(service_storage_error_fails_job service_shutdown_test
                   Shutdown.AStorageErrorAfterTheClaimEndsTheJobFailedWithItsReason)
