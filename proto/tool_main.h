// The shared main of dynamics_client's executables (dynamics_client, -dataset,
// -import): parse the command line with CLI11, run the command, and turn exceptions
// into exit codes with the message on stderr, "dynamics_client: MESSAGE":
// std::invalid_argument (bad input) exits 2, any other exception 1, a parse error
// CLI11's code.
//
// A tool reached git-style (`dynamics_client dataset ...` runs `dynamics_client-dataset
// dataset ...`) parses the same words the thin client was given, so its usage, help
// and errors read as before; run directly (`dynamics_client-dataset --config ...`) the
// command word is put in front.
#pragma once

#include <functional>
#include <string>

namespace CLI {
class App;
}

namespace bathyray {

// `define` adds the options and subcommands to the app and returns the function that
// runs the parsed command (its exit code).
using CommandDefinition = std::function<std::function<int()>(CLI::App& app)>;

int ToolMain(int argc, char** argv, const std::string& description, const CommandDefinition& define);

// As ToolMain for a tool with one subcommand `command` (dataset, import): inserts it as
// the first word when the tool is run directly without it.
int SubcommandToolMain(int argc, char** argv, const std::string& command,
                       const std::string& description, const CommandDefinition& define);

}  // namespace bathyray
