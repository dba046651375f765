// Every subcommand of `geotraj`, one X(name) each: adding a command is client/commands/cmd_NAME.cpp
// plus one entry here (and the file in client/commands/CMakeLists.txt). The order is that of `geotraj --help`.
#pragma once

// clang-format off
#define GEOTRAJ_CLIENT_COMMANDS(X) \
    X(missions) \
    X(show) \
    X(pose) \
    X(events) \
    X(export) \
    X(report) \
    X(compare) \
    X(process) \
    X(status) \
    X(import) \
    X(simulate) \
    X(adjust)
// clang-format on
