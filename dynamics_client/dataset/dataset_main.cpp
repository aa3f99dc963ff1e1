// dynamics_client-dataset: labelled synthetic sonar and camera datasets
// (`dynamics_client dataset ...` runs it, git-style; see dataset_command.h). A tool of
// its own so that the thin client links none of what the generator needs (terrain
// synthesis, meshes, OpenCV).
#include <CLI/CLI.hpp>

#include "dynamics_client/dataset/dataset_command.h"
#include "proto/tool_main.h"

int main(int argc, char** argv) {
  return bathyray::SubcommandToolMain(
      argc, argv, "dataset", "Bathyray dataset generator (dynamics_client dataset).",
      [](CLI::App& app) {
        auto command = std::make_shared<bathyray::DatasetCommand>(app);
        return std::function<int()>([command] { return command->Run(); });
      });
}
