cmake_minimum_required(VERSION 3.25)
project(geotraj VERSION 0.1.0 LANGUAGES C CXX)

# ---- build settings ---------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings are errors under CI=true, so a warning never lands.
set(GEOTRAJ_WARNINGS -Wall -Wextra -Wpedantic)
if("$ENV{CI}" STREQUAL "true")
    list(APPEND GEOTRAJ_WARNINGS -Werror)
endif()

# The instruction set: x86-64-v3 (AVX2, FMA) when the compiler takes it and the build machine
# runs its code, for the engine's small dense matrix products (the smoother's 24-state filter
# and its noise-model steps; tests/bench/kf_gins_bench.cpp prints the time). The service is
# built where it runs (deploy/install-deps.sh, deploy/demo.sh); GEOTRAJ_X86_64_V3=OFF builds
# for the SSE2 baseline, for binaries that go to other machines.
option(GEOTRAJ_X86_64_V3 "Build for x86-64-v3 (AVX2, FMA) when the build machine runs it" ON)
if(GEOTRAJ_X86_64_V3 AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
    check_cxx_source_runs([[
#include <immintrin.h>
int main() {
    volatile double x = 1.0;
    __m256d a = _mm256_set1_pd(x);
    a = _mm256_fmadd_pd(a, a, a);
    return _mm256_cvtsd_f64(a) == 2.0 ? 0 : 1;
}]] GEOTRAJ_RUNS_X86_64_V3)
    unset(CMAKE_REQUIRED_FLAGS)
    if(GEOTRAJ_RUNS_X86_64_V3)
        add_compile_options(-march=x86-64-v3)
    endif()
endif()

# Every project target calls this; third-party headers are included as SYSTEM. Nothing is
# compiled before the layer check (below) has passed.
function(geotraj_target_settings target)
    target_compile_options(${target} PRIVATE ${GEOTRAJ_WARNINGS})
    add_dependencies(${target} geotraj_layer_check)
endfunction()

# ---- dependencies (Debian packages, see deploy/install-deps.sh) ---------------
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PROJ 9 REQUIRED CONFIG) # map frames of the client (client/trajectory/map_frame.hpp)

# LCM: Debian ships lcm.pc (which needs glib-2.0 to resolve) but no CMake config.
find_package(PkgConfig)
if(PkgConfig_FOUND)
    pkg_check_modules(LCM IMPORTED_TARGET lcm)
endif()
if(TARGET PkgConfig::LCM)
    add_library(geotraj_lcm INTERFACE)
    target_link_libraries(geotraj_lcm INTERFACE PkgConfig::LCM)
else()
    find_library(LCM_LIBRARY NAMES lcm REQUIRED)
    find_path(LCM_INCLUDE_DIR NAMES lcm/lcm-cpp.hpp REQUIRED)
    add_library(geotraj_lcm INTERFACE)
    target_link_libraries(geotraj_lcm INTERFACE ${LCM_LIBRARY})
    target_include_directories(geotraj_lcm SYSTEM INTERFACE ${LCM_INCLUDE_DIR})
endif()
find_program(LCM_GEN lcm-gen REQUIRED)
find_program(LCM_LOGGER lcm-logger REQUIRED)
find_program(LCM_LOGPLAYER lcm-logplayer REQUIRED)

# ---- layers (see ../shared/DESIGN.md, "Layout") -------------------------------
# Includes across layers are checked on every build: a folder that includes a header of a
# folder it may not use fails the build (cmake/check_layers.cmake holds the rules).
file(GLOB_RECURSE GEOTRAJ_PRODUCT_SOURCES CONFIGURE_DEPENDS
    lcmtypes/*.hpp storage/*.hpp storage/*.cpp service/*.hpp service/*.cpp client/*.hpp client/*.cpp)
set(GEOTRAJ_LAYER_STAMP ${PROJECT_BINARY_DIR}/layer_check.stamp)
add_custom_command(
    OUTPUT ${GEOTRAJ_LAYER_STAMP}
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DSTAMP=${GEOTRAJ_LAYER_STAMP}
            -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
    DEPENDS ${GEOTRAJ_PRODUCT_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
    COMMENT "Checking includes across layers"
    VERBATIM)
add_custom_target(geotraj_layer_check ALL DEPENDS ${GEOTRAJ_LAYER_STAMP})

add_subdirectory(lcmtypes)
add_subdirectory(storage)
add_subdirectory(service)
add_subdirectory(client)

# The engine and the service never link the simulator (DESIGN.md: nav <- sim, used by the
# client and the tests only): checked over every target they link, directly or not.
function(geotraj_linked_targets target out)
    set(seen ${${out}})
    if(target IN_LIST seen OR NOT TARGET ${target})
        return()
    endif()
    list(APPEND seen ${target})
    get_target_property(libs ${target} LINK_LIBRARIES)
    get_target_property(ilibs ${target} INTERFACE_LINK_LIBRARIES)
    foreach(lib IN LISTS libs ilibs)
        string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" lib "${lib}")
        if(lib AND NOT lib MATCHES "-NOTFOUND$")
            geotraj_linked_targets(${lib} seen)
        endif()
    endforeach()
    set(${out} ${seen} PARENT_SCOPE)
endfunction()
foreach(target geotraj_nav geotraj_adjust geotraj_storage geotraj_recorder geotraj_worker geotraj_daemon_config
               geotrajd)
    set(linked "")
    geotraj_linked_targets(${target} linked)
    if(geotraj_sim IN_LIST linked)
        message(FATAL_ERROR "${target} links geotraj_sim: the engine and the service must not use the simulator")
    endif()
endforeach()

# ---- tests --------------------------------------------------------------------
include(CTest)
if(BUILD_TESTING)
    add_subdirectory(tests)
endif()
