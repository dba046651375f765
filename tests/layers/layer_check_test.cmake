cmake_minimum_required(VERSION 3.25)
# The layer check (cmake/check_layers.cmake) on small trees made here: a wrong include, a
# relative include and a folder without a rule must fail it with a message naming the file;
# the allowed includes must pass. Run by ctest as
#   cmake -DCHECK=<cmake/check_layers.cmake> -DWORK=<scratch dir> -P layer_check_test.cmake

set(failures "")

# case name, expected: PASS or a regular expression the error must match, then file=content pairs
function(layer_case name expected)
    set(tree "${WORK}/${name}")
    file(REMOVE_RECURSE "${tree}")
    foreach(pair IN LISTS ARGN)
        string(REGEX REPLACE "=.*$" "" path "${pair}")
        string(REGEX REPLACE "^[^=]*=" "" content "${pair}")
        file(WRITE "${tree}/${path}" "${content}\n")
    endforeach()
    execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${tree} -P ${CHECK}
                    RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
    if(expected STREQUAL "PASS")
        if(NOT rc EQUAL 0)
            string(APPEND failures "\n${name}: expected to pass, failed:\n${err}")
        endif()
    elseif(rc EQUAL 0)
        string(APPEND failures "\n${name}: expected to fail (${expected}), passed")
    elseif(NOT err MATCHES "${expected}")
        string(APPEND failures "\n${name}: error does not match '${expected}':\n${err}")
    endif()
    set(failures "${failures}" PARENT_SCOPE)
endfunction()

layer_case(allowed PASS
    "service/nav/earth.hpp=// earth"
    "service/sim/flight.cpp=#include \"service/nav/earth.hpp\""
    "service/adjust/arc.cpp=#include \"service/nav/earth.hpp\"\n#include <vector>"
    "client/commands/cmd_x.cpp=#include \"client/report/r.hpp\"\n#include \"service/sim/flight.hpp\"")
layer_case(engine_includes_simulator
    "service/adjust/arc\\.cpp includes \"service/sim/imu_simulator\\.hpp\": service/adjust/ may include only"
    "service/adjust/arc.cpp=#include \"service/nav/earth.hpp\"\n  #  include \"service/sim/imu_simulator.hpp\"")
layer_case(format_includes_report
    "client/formats/sbet\\.hpp includes \"client/report/svg_plot\\.hpp\""
    "client/formats/sbet.hpp=#include \"client/report/svg_plot.hpp\"")
layer_case(relative_include
    "client/cli/time_arg\\.cpp includes \"\\.\\./commands/command\\.hpp\""
    "client/cli/time_arg.cpp=#include \"../commands/command.hpp\"")
layer_case(folder_without_rule
    "client/plugins/extra\\.cpp: folder client/plugins/ has no rule"
    "client/plugins/extra.cpp=// nothing included")

if(failures)
    message(FATAL_ERROR "layer check test failed:${failures}")
endif()
message(STATUS "layer check: 5 cases as expected")
