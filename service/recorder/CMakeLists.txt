# The recorder: LCM subscription, validation, mission lifecycle, hand-off to storage.
# May use: storage, lcmtypes.
add_library(geotraj_recorder
    ingest.cpp
    interval_estimate.cpp
    mission_book.cpp
    packet_decode.cpp
    plausibility.cpp
    rate_limited_log.cpp
    recorder.cpp
    recorder_stats.cpp
    sample_conversion.cpp
    series_sample.cpp
    source_filter.cpp
    status_message.cpp
)
target_include_directories(geotraj_recorder PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geotraj_recorder PUBLIC geotraj_storage geotraj_lcmtypes spdlog::spdlog Threads::Threads)
geotraj_target_settings(geotraj_recorder)
