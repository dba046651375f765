find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
find_path(GEOGRAPHICLIB_INCLUDE_DIR NAMES GeographicLib/Geocentric.hpp REQUIRED)

geotraj_test(nav_earth_test earth_test.cpp)
target_link_libraries(nav_earth_test PRIVATE geotraj_nav ${GEOGRAPHICLIB_LIBRARY})
target_include_directories(nav_earth_test SYSTEM PRIVATE ${GEOGRAPHICLIB_INCLUDE_DIR})

geotraj_test(nav_attitude_test attitude_test.cpp)
target_link_libraries(nav_attitude_test PRIVATE geotraj_nav)

geotraj_test(nav_imu_errors_test imu_errors_test.cpp)
target_link_libraries(nav_imu_errors_test PRIVATE geotraj_nav)

geotraj_test(nav_mechanization_test mechanization_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/text_table.cpp)
target_link_libraries(nav_mechanization_test PRIVATE geotraj_nav)

geotraj_test(nav_simulator_test simulator_test.cpp)
target_link_libraries(nav_simulator_test PRIVATE geotraj_nav)
