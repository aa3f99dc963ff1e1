// The embedded render service module (dynamics_client/transport/embedded_render_service.h):
// found in the build tree, it serves frames over the in-process channel; a missing or
// broken module gives a message naming it, where it was looked for and --server.
#include "dynamics_client/transport/embedded_render_service.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

#include "dynamics_client/transport/render_connection.h"
#include "proto/render_service_module.h"

namespace bathyray {
namespace {

using ::testing::HasSubstr;

// Sets the module variable for one test and restores it.
class ModuleVariable {
 public:
  explicit ModuleVariable(const std::string& value) {
    if (const char* old = std::getenv(kRenderServiceModuleEnv)) old_ = old, had_ = true;
    setenv(kRenderServiceModuleEnv, value.c_str(), 1);
  }
  ~ModuleVariable() {
    if (had_) {
      setenv(kRenderServiceModuleEnv, old_.c_str(), 1);
    } else {
      unsetenv(kRenderServiceModuleEnv);
    }
  }

 private:
  std::string old_;
  bool had_ = false;
};

std::string OpenError() {
  try {
    RenderConnection::Open("");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(EmbeddedRenderServiceTest, LoadsTheModuleAndServesOverTheInProcessChannel) {
  const auto connection = RenderConnection::Open("");
  ASSERT_TRUE(connection->embedded());
  grpc::ClientContext context;
  v1::ListScenesResponse scenes;
  const grpc::Status status = connection->stub().ListScenes(&context, {}, &scenes);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(scenes.scenes_size(), 0);
  EXPECT_GT(connection->EmbeddedWorkerBusy().second, 0);  // its render workers
}

TEST(EmbeddedRenderServiceTest, MissingModuleNamesItAndServer) {
  ModuleVariable variable("/nonexistent/libbathyray_render_service.so");
  const std::string error = OpenError();
  EXPECT_THAT(error, HasSubstr("libbathyray_render_service.so"));
  EXPECT_THAT(error, HasSubstr("/nonexistent/libbathyray_render_service.so"));
  EXPECT_THAT(error, HasSubstr("--server HOST:PORT"));
  EXPECT_THAT(error, HasSubstr(kRenderServiceModuleEnv));
}

TEST(EmbeddedRenderServiceTest, BrokenModuleSaysWhy) {
  const std::string path = ::testing::TempDir() + "/not_a_module.so";
  std::ofstream(path) << "not an ELF file\n";
  ModuleVariable variable(path);
  const std::string error = OpenError();
  EXPECT_THAT(error, HasSubstr("cannot be loaded"));
  EXPECT_THAT(error, HasSubstr("--server HOST:PORT"));
}

TEST(EmbeddedRenderServiceTest, CandidatesStartWithTheVariableAlone) {
  ModuleVariable variable("/opt/x/libbathyray_render_service.so");
  EXPECT_EQ(RenderServiceModuleCandidates(),
            std::vector<std::string>{"/opt/x/libbathyray_render_service.so"});
}

}  // namespace
}  // namespace bathyray
