# C++ headers generated from the .lcm definitions by lcm-gen at build time, into the
# build tree (never committed). Target: geotraj_lcmtypes (header-only, links LCM).
file(GLOB LCM_DEFINITIONS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(LCM_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/include)
set(LCM_GEN_HEADERS)
foreach(def ${LCM_DEFINITIONS})
    get_filename_component(name ${def} NAME_WE)
    list(APPEND LCM_GEN_HEADERS ${LCM_GEN_DIR}/geotraj/${name}.hpp)
endforeach()

# lcm-gen 1.3.1 accepts --cpp-std c++98 or c++11 only; the c++11 headers compile as C++20.
add_custom_command(
    OUTPUT ${LCM_GEN_HEADERS}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${LCM_GEN_DIR}
    COMMAND ${LCM_GEN} --cpp --cpp-std=c++11 --cpp-hpath ${LCM_GEN_DIR} ${LCM_DEFINITIONS}
    DEPENDS ${LCM_DEFINITIONS}
    COMMENT "lcm-gen: C++ headers for the geotraj message types"
    VERBATIM)
add_custom_target(geotraj_lcmtypes_gen DEPENDS ${LCM_GEN_HEADERS})

add_library(geotraj_lcmtypes INTERFACE)
add_dependencies(geotraj_lcmtypes geotraj_lcmtypes_gen)
target_include_directories(geotraj_lcmtypes SYSTEM INTERFACE ${LCM_GEN_DIR})
target_include_directories(geotraj_lcmtypes INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(geotraj_lcmtypes INTERFACE geotraj_lcm)
