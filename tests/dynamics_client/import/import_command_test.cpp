// `dynamics_client import neptune|subsim` and `run` on the originals, through the CLI.
#include "dynamics_client/import/import_command.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics_client/cmd/client_cli.h"
#include "tests/dynamics_client/import/import_test_files.h"

namespace bathyray {
namespace {

int Cli(std::vector<std::string> args) {
  args.insert(args.begin(), "dynamics_client");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return DynamicsClientMain(static_cast<int>(argv.size()), argv.data());
}

TEST(ImportCommandTest, NeptuneProjectToFilesThenRun) {
  const std::filesystem::path out = import_test::FreshDir("cli");
  const std::string dir = import_test::DataDir() + "/neptune";
  ASSERT_EQ(Cli({"import", "neptune", dir, "--out", (out / "conv").string(), "--mass-kg", "30",
                 "--inertia-kgm2", "0.27,0.27,0.27"}),
            0);
  EXPECT_TRUE(std::filesystem::is_regular_file(out / "conv" / "import_report.txt"));
  EXPECT_EQ(Cli({"run", "--vehicle", dir + "/URIS.UUV", "--duration", "1", "--thrust", "motor0=500",
                 "--out", (out / "run").string()}),
            0);
  EXPECT_TRUE(std::filesystem::is_regular_file(out / "run" / "sensors" / "downward.csv"));
}

TEST(ImportCommandTest, MalformedInputIsExitCodeTwo) {
  const std::filesystem::path dir = import_test::FreshDir("cli_bad");
  import_test::WriteFile(dir / "BAD.DYN", "Mf <1 0 0\n");
  EXPECT_EQ(Cli({"import", "neptune", (dir / "BAD.DYN").string(), "--out", (dir / "out").string()}), 2);
  import_test::WriteFile(dir / "bad.sub", "<Simulation><World file=\"w.xml\"></Simulation>\n");
  EXPECT_EQ(Cli({"import", "subsim", (dir / "bad.sub").string(), "--out", (dir / "out").string()}), 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
}  // namespace bathyray
