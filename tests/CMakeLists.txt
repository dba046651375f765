find_package(GTest REQUIRED)
include(GoogleTest)

# GeographicLib: the independent implementation the geodesy is tested against (Debian has no
# CMake config for it).
find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
find_path(GEOGRAPHICLIB_INCLUDE_DIR NAMES GeographicLib/Geocentric.hpp REQUIRED)

# Unpacked reference data (../shared/data) is found through this path.
set(GEOTRAJ_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "geotraj shared reference data")

function(geotraj_test name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE GEOTRAJ_SHARED_DATA="${GEOTRAJ_SHARED_DATA}")
    geotraj_target_settings(${name})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# A test using LCM: run inside its own network namespace (tests/service/in_netns.sh), with
# multicast on loopback only, never on a real network interface.
function(geotraj_netns_test name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE GTest::gtest_main)
    geotraj_target_settings(${name})
    add_test(NAME ${name} COMMAND ${PROJECT_SOURCE_DIR}/tests/service/in_netns.sh $<TARGET_FILE:${name}>)
    set_tests_properties(${name} PROPERTIES TIMEOUT 120)
endfunction()

geotraj_test(lcmtypes_test lcmtypes/roundtrip_test.cpp)
target_link_libraries(lcmtypes_test PRIVATE geotraj_lcmtypes)

add_subdirectory(nav)
add_subdirectory(sim)
add_subdirectory(storage)
add_subdirectory(bench)
add_subdirectory(adjust)
add_subdirectory(support)
add_subdirectory(client)
add_subdirectory(service)

# The layer check itself: wrong includes fail it, allowed ones pass (cmake/check_layers.cmake).
add_test(NAME layer_check_test
         COMMAND ${CMAKE_COMMAND} -DCHECK=${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/layer_check -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/layer_check_test.cmake)

# The programs the README's first command (deploy/demo.sh) runs are where the build puts them.
add_test(NAME demo_paths_test
         COMMAND ${PROJECT_SOURCE_DIR}/tests/deploy/demo_paths_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
