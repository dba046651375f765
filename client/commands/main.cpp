// geotraj: the command-line client. Exit code 0 on success, 1 when a command fails (one
// sentence on stderr), 2 for command-line usage errors.
#include "client/commands/command.hpp"
#include "client/commands/command_list.hpp"

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <vector>

namespace geotraj::client {
#define GEOTRAJ_DECLARE_COMMAND(name) Command add_##name##_command(CLI::App &app);
GEOTRAJ_CLIENT_COMMANDS(GEOTRAJ_DECLARE_COMMAND)
#undef GEOTRAJ_DECLARE_COMMAND
} // namespace geotraj::client

int main(int argc, char **argv) {
    using namespace geotraj::client;
    CLI::App app{"geotraj: post-mission GPS/INS least-squares integration"};
    app.require_subcommand(1);
    std::vector<Command> commands;
#define GEOTRAJ_ADD_COMMAND(name) commands.push_back(add_##name##_command(app));
    GEOTRAJ_CLIENT_COMMANDS(GEOTRAJ_ADD_COMMAND)
#undef GEOTRAJ_ADD_COMMAND
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError &e) {
        const int code = app.exit(e); // prints help or the usage error
        return code == 0 ? 0 : 2;
    }
    for (const Command &c : commands) {
        if (!c.app->parsed()) {
            continue;
        }
        try {
            return c.run();
        } catch (const std::exception &e) {
            std::cerr << "geotraj " << c.app->get_name() << ": " << e.what() << "\n";
            return 1;
        } catch (...) {
            std::cerr << "geotraj " << c.app->get_name() << ": failed with an unknown error\n";
            return 1;
        }
    }
    return 2;
}
