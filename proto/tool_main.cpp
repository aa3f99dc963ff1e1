#include "proto/tool_main.h"

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <vector>

#include <CLI/CLI.hpp>

namespace bathyray {

int ToolMain(int argc, char** argv, const std::string& description, const CommandDefinition& define) {
  CLI::App app{description};
  app.require_subcommand(1);
  std::function<int()> run;
  try {
    run = define(app);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dynamics_client: %s\n", e.what());
    return 1;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return run();
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "dynamics_client: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dynamics_client: %s\n", e.what());
    return 1;
  }
}

int SubcommandToolMain(int argc, char** argv, const std::string& command,
                       const std::string& description, const CommandDefinition& define) {
  std::vector<char*> args(argv, argv + argc);
  std::string word = command;
  if (args.size() < 2 || command != args[1]) args.insert(args.begin() + 1, word.data());
  args.push_back(nullptr);
  return ToolMain(static_cast<int>(args.size() - 1), args.data(), description, define);
}

}  // namespace bathyray
