# The least-squares GPS/INS integration, no I/O.
# May use: service/nav, Eigen; never service/sim (the root CMakeLists.txt checks the links).
add_library(geotraj_adjust
    adjust_config.cpp
    adjustment.cpp
    alignment.cpp
    arc_pass.cpp
    arcs.cpp
    continuity.cpp
    dgps_track.cpp
    error_dynamics.cpp
    imu_mounting.cpp
    input_check.cpp
    noise_estimation.cpp
    normal_system.cpp
    process_noise.cpp
    rest_rates.cpp
    smoother.cpp
    smoother_nodes.cpp
    static_periods.cpp
    statistics.cpp
    unknowns.cpp
)
target_include_directories(geotraj_adjust PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geotraj_adjust PUBLIC geotraj_nav Threads::Threads)
geotraj_target_settings(geotraj_adjust)
