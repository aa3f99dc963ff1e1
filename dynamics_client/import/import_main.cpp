// dynamics_client-import: NEPTUNE and SubSim files to Bathyray files (`dynamics_client
// import ...` runs it, git-style; see import_command.h), and the importer of `run` on
// the originals: `dynamics_client-import import --emit-run PATH` and `--emit-vehicle
// PATH` write an ImportedRun / ImportedVehicle (imported_run.proto) to standard output
// (dynamics_client/mission/imported_run.h). A tool of its own so that the thin client
// links none of what importing needs (Coin, Assimp, OpenCV).
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "dynamics_client/import/import_command.h"
#include "dynamics_client/import/import_run.h"
#include "proto/tool_main.h"

namespace bathyray {
namespace {

template <typename Message>
void SetFailure(const std::exception& e, bool invalid_argument, Message* answer) {
  answer->Clear();
  answer->mutable_failure()->set_message(e.what());
  answer->mutable_failure()->set_invalid_argument(invalid_argument);
}

// The answer goes to the standard output this process was given; anything the
// importers print meanwhile goes to stderr instead, so it cannot corrupt the answer.
int Emit(const std::string& mode, const std::string& path) {
  std::fflush(stdout);
  const int answer_fd = dup(STDOUT_FILENO);
  if (answer_fd < 0 || dup2(STDERR_FILENO, STDOUT_FILENO) < 0) {
    std::fprintf(stderr, "dynamics_client-import: cannot set up its output: %s\n", std::strerror(errno));
    return 1;
  }
  std::string bytes;
  if (mode == "--emit-run") {
    v1::ImportedRun answer;
    try {
      answer = ImportForRun(path);
    } catch (const std::invalid_argument& e) {
      SetFailure(e, true, &answer);
    } catch (const std::exception& e) {
      SetFailure(e, false, &answer);
    }
    bytes = answer.SerializeAsString();
  } else {
    v1::ImportedVehicle answer;
    try {
      *answer.mutable_vehicle() = ImportVehicleForRun(path);
    } catch (const std::invalid_argument& e) {
      SetFailure(e, true, &answer);
    } catch (const std::exception& e) {
      SetFailure(e, false, &answer);
    }
    bytes = answer.SerializeAsString();
  }
  std::fflush(stdout);
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = write(answer_fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return 1;
    written += static_cast<size_t>(n);
  }
  close(answer_fd);
  return 0;
}

}  // namespace
}  // namespace bathyray

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "import") == 0 &&
      (std::strcmp(argv[2], "--emit-run") == 0 || std::strcmp(argv[2], "--emit-vehicle") == 0)) {
    return bathyray::Emit(argv[2], argv[3]);
  }
  return bathyray::SubcommandToolMain(
      argc, argv, "import", "Bathyray importer of NEPTUNE and SubSim files (dynamics_client import).",
      [](CLI::App& app) {
        auto command = std::make_shared<bathyray::ImportCommand>(app);
        return std::function<int()>([command] { return command->Run(); });
      });
}
