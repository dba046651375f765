# Navigation core: pure functions and value types, Eigen only, no I/O.
add_library(geotraj_nav
    attitude.cpp
    dgps_simulator.cpp
    earth.cpp
    flight_path.cpp
    flight_plan.cpp
    imu_errors.cpp
    imu_simulator.cpp
    lever_arm.cpp
    mechanization.cpp
    quadrature.cpp
    reference_trajectory.cpp
    sim_random.cpp
)
target_include_directories(geotraj_nav PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geotraj_nav PUBLIC Eigen3::Eigen)
geotraj_target_settings(geotraj_nav)
