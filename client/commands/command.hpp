// One subcommand of the `geotraj` client. Each lives in its own client/commands/cmd_NAME.cpp, which
// defines `Command add_NAME_command(CLI::App &app)`, and has one line in command_list.hpp.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace geotraj::client {

struct Command {
    CLI::App *app = nullptr;  // the subcommand, with its options registered
    std::function<int()> run; // called after parsing when the subcommand was given; throws on failure
};

} // namespace geotraj::client
