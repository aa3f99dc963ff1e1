// hostile_tests [gtest flags] --render-server PATH --dynamics-client PATH
// (or BATHYRAY_RENDER_SERVER / BATHYRAY_DYNAMICS_CLIENT). Without both, every test fails.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "tests/hostile/hostile_suite.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  using bathyray::hostile::Tools;
  if (const char* path = std::getenv("BATHYRAY_RENDER_SERVER")) Tools().render_server = path;
  if (const char* path = std::getenv("BATHYRAY_DYNAMICS_CLIENT")) Tools().dynamics_client = path;
  for (int i = 1; i + 1 < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--render-server") {
      Tools().render_server = argv[++i];
    } else if (flag == "--dynamics-client") {
      Tools().dynamics_client = argv[++i];
    }
  }
  ::testing::AddGlobalTestEnvironment(new bathyray::hostile::HostileEnvironment);
  return RUN_ALL_TESTS();
}
