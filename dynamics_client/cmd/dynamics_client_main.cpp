// dynamics_client: a thin AUV simulator that requests its sensor frames over gRPC.
// `dynamics_client dataset|import|products ...` becomes dynamics_client-dataset|-import|-products with the
// same words (git-style, proto/sibling_tool.h): exec'd, so the tool keeps this process's
// id and gets its signals (a Ctrl-C or a `kill -INT` reaches it alone).
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "dynamics_client/cmd/client_cli.h"
#include "proto/sibling_tool.h"

int main(int argc, char** argv) {
  if (argc >= 2) {
    for (const std::string tool : {"dataset", "import", "products"}) {
      if (tool != argv[1]) continue;
      try {
        const std::string path = bathyray::RequireSiblingTool("dynamics_client-" + tool,
                                                              "dynamics_client " + tool);
        bathyray::ExecSiblingTool(path, std::vector<std::string>(argv, argv + argc));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "dynamics_client: %s\n", e.what());
        return 1;
      }
    }
  }
  return bathyray::DynamicsClientMain(argc, argv);
}
