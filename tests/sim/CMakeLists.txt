# The flight simulator: flight plans and paths, the reference trajectory, IMU and DGPS simulation.
geotraj_test(sim_simulator_test simulator_test.cpp)
target_link_libraries(sim_simulator_test PRIVATE geotraj_sim)
