# The flight simulator: flight plans and paths, the reference trajectory, IMU and DGPS
# simulation with their error models. Product code (`geotraj simulate`, the demo) and the
# tests' data; the engine (service/adjust) never links it, the root CMakeLists.txt checks.
# May use: service/nav, Eigen.
add_library(geotraj_sim
    dgps_simulator.cpp
    flight_path.cpp
    flight_plan.cpp
    imu_simulator.cpp
    quadrature.cpp
    reference_trajectory.cpp
    sim_random.cpp
)
target_include_directories(geotraj_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geotraj_sim PUBLIC geotraj_nav Eigen3::Eigen)
geotraj_target_settings(geotraj_sim)
