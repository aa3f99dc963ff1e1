// `dynamics_client dataset --config FILE --out DIR [--server ...] [--seed S]
// [--concurrent N] [farm options]`: see dataset/dataset_runner.h. Ctrl-C (SIGINT) or
// SIGTERM stops cleanly: samples in flight are dropped, finished ones kept, and the
// same command resumes; a second Ctrl-C exits at once.
#pragma once

#include <cstdint>
#include <string>

namespace CLI {
class App;
}

namespace bathyray {

class DatasetCommand {
 public:
  explicit DatasetCommand(CLI::App& app);
  bool parsed() const;
  // Exit code: 0 done, 1 samples failed, 130 interrupted.
  int Run();

 private:
  CLI::App* command_ = nullptr;
  std::string config_path_, out_dir_, server_;
  std::string tls_ca_, tls_cert_, tls_key_, tls_server_name_, token_file_;
  uint64_t seed_ = 0;
  uint32_t concurrent_ = 0;
};

}  // namespace bathyray
