cmake_minimum_required(VERSION 3.25) # policies of the project, when run with -P

# The layer check: every quoted #include of a product source must name a header of its own
# folder or of a folder that folder may use (../shared/DESIGN.md, "Layout"). Run on every
# build (root CMakeLists.txt), so a wrong include fails the build, not a review.
#
#   cmake -DSOURCE_DIR=<tree> [-DSTAMP=<file>] -P check_layers.cmake
#
# Includes are written from the project root ("service/nav/earth.hpp"); a relative include
# ("../x.hpp") is refused, since it would escape the check. Every folder of the product
# (lcmtypes, storage, service, client) that holds sources must have a rule below, so a new
# folder states what it may use. tests/ may use everything and is not checked.

# "folder: may include" (prefixes of project paths, space-separated; the folder itself is always allowed)
set(GEOTRAJ_LAYERS
    "lcmtypes:"
    "lcmtypes/geotraj:"
    "storage:"
    "service/nav:"
    "service/sim: service/nav/"
    "service/adjust: service/nav/"
    "service/recorder: storage/"
    "service/worker: service/adjust/ service/nav/ storage/"
    "service: service/adjust/ service/nav/ service/recorder/ service/worker/ storage/"
    "client/cli: storage/ service/nav/ service/adjust/ service/daemon_config.hpp"
    "client/trajectory: client/cli/ storage/ service/nav/ service/adjust/"
    "client/formats: client/trajectory/ client/cli/ storage/ service/nav/ service/adjust/"
    "client/report: client/formats/ client/trajectory/ client/cli/ storage/ service/nav/ service/adjust/"
    "client/commands: client/ service/sim/ service/nav/ service/adjust/ service/daemon_config.hpp storage/"
)

if(NOT SOURCE_DIR)
    message(FATAL_ERROR "check_layers: SOURCE_DIR not set")
endif()

set(violations "")
set(ruled_folders "")
foreach(rule IN LISTS GEOTRAJ_LAYERS)
    string(REGEX REPLACE ":.*$" "" folder "${rule}")
    string(REGEX REPLACE "^[^:]*:[ ]*" "" allowed "${rule}")
    separate_arguments(allowed UNIX_COMMAND "${allowed}")
    list(APPEND allowed "${folder}/")
    list(APPEND ruled_folders "${folder}")
    file(GLOB sources LIST_DIRECTORIES false "${SOURCE_DIR}/${folder}/*.hpp" "${SOURCE_DIR}/${folder}/*.cpp"
         "${SOURCE_DIR}/${folder}/*.h")
    foreach(source IN LISTS sources)
        file(RELATIVE_PATH rel "${SOURCE_DIR}" "${source}")
        file(STRINGS "${source}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
        foreach(line IN LISTS lines)
            string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]*)\".*$" "\\1" header "${line}")
            set(ok FALSE)
            if(NOT header MATCHES "(^|/)\\.\\.?/")
                foreach(prefix IN LISTS allowed)
                    string(FIND "${header}" "${prefix}" at)
                    if(at EQUAL 0)
                        set(ok TRUE)
                        break()
                    endif()
                endforeach()
            endif()
            if(NOT ok)
                string(APPEND violations "\n  ${rel} includes \"${header}\": ${folder}/ may include only ${allowed}")
            endif()
        endforeach()
    endforeach()
endforeach()

# Every product folder holding sources has a rule.
foreach(top lcmtypes storage service client)
    file(GLOB_RECURSE sources LIST_DIRECTORIES false "${SOURCE_DIR}/${top}/*.hpp" "${SOURCE_DIR}/${top}/*.cpp"
         "${SOURCE_DIR}/${top}/*.h")
    foreach(source IN LISTS sources)
        file(RELATIVE_PATH rel "${SOURCE_DIR}" "${source}")
        get_filename_component(dir "${rel}" DIRECTORY)
        if(NOT dir IN_LIST ruled_folders)
            string(APPEND violations "\n  ${rel}: folder ${dir}/ has no rule in cmake/check_layers.cmake")
        endif()
    endforeach()
endforeach()

if(violations)
    message(FATAL_ERROR "check_layers: include across layers:${violations}")
endif()
if(STAMP)
    file(TOUCH "${STAMP}")
endif()
