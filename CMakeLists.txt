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

# Every project target calls this; third-party headers are included as SYSTEM.
function(geotraj_target_settings target)
    target_compile_options(${target} PRIVATE ${GEOTRAJ_WARNINGS})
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
add_subdirectory(lcmtypes)
add_subdirectory(storage)
add_subdirectory(service)
add_subdirectory(client)

# ---- tests --------------------------------------------------------------------
include(CTest)
if(BUILD_TESTING)
    add_subdirectory(tests)
endif()
