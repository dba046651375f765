# Navigation core: pure functions and value types, Eigen only, no I/O.
add_library(geotraj_nav
    attitude.cpp
    earth.cpp
    imu_errors.cpp
    mechanization.cpp
)
target_include_directories(geotraj_nav PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geotraj_nav PUBLIC Eigen3::Eigen)
geotraj_target_settings(geotraj_nav)
