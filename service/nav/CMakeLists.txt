# Navigation core: pure functions and value types, Eigen only, no I/O: the WGS84 earth model
# and normal gravity, attitude, strapdown mechanization, the IMU sensor-error model, lever arm.
# May use: Eigen (nothing else of the project).
add_library(geotraj_nav
    attitude.cpp
    earth.cpp
    earth_terms.cpp
    imu_errors.cpp
    lever_arm.cpp
    lockstep.cpp
    mechanization.cpp
)
target_include_directories(geotraj_nav PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geotraj_nav PUBLIC Eigen3::Eigen)
geotraj_target_settings(geotraj_nav)
