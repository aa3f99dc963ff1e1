#include "dynamics_client/dataset/dataset_command.h"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "dynamics_client/mission/stop_signal.h"
#include "dynamics_client/dataset/dataset_runner.h"

namespace bathyray {
namespace {

constexpr char kStopMessage[] =
    "\ndataset: stopping: samples in flight are dropped; run the same command again to resume "
    "(Ctrl-C again to quit now)\n";

}  // namespace

DatasetCommand::DatasetCommand(CLI::App& app) {
  command_ = app.add_subcommand(
      "dataset", "generate a labelled synthetic side-scan, multibeam and camera dataset");
  command_->add_option("--config", config_path_, "dataset config (DatasetConfig, YAML/JSON)")
      ->required()->check(CLI::ExistingFile);
  command_->add_option("--out", out_dir_, "output folder (an interrupted run resumes in it)")->required();
  command_->add_option("--server", server_, "render servers HOST:PORT[,HOST:PORT...]; none = embedded");
  command_->add_option("--seed", seed_, "base seed (default: the config's seed)");
  command_->add_option("--concurrent", concurrent_,
                       "samples flown at once (default: the config's, else two per server)");
  command_->add_option("--tls-ca", tls_ca_, "PEM CA: connect with TLS")->check(CLI::ExistingFile);
  command_->add_option("--tls-cert", tls_cert_, "PEM client certificate")->check(CLI::ExistingFile);
  command_->add_option("--tls-key", tls_key_, "PEM private key of --tls-cert")->check(CLI::ExistingFile);
  command_->add_option("--tls-server-name", tls_server_name_, "name to verify in the server certificate");
  command_->add_option("--token-file", token_file_, "file holding the servers' shared token")
      ->check(CLI::ExistingFile);
}

bool DatasetCommand::parsed() const { return command_->parsed(); }

int DatasetCommand::Run() {
  DatasetOptions options;
  options.config_path = config_path_;
  options.out_dir = out_dir_;
  options.servers = server_;
  options.security.tls_ca_file = tls_ca_;
  options.security.tls_cert_file = tls_cert_;
  options.security.tls_key_file = tls_key_;
  options.security.tls_server_name = tls_server_name_;
  options.security.token_file = token_file_;
  if (command_->count("--seed") > 0) options.seed = seed_;
  options.concurrent_samples = concurrent_;
  options.stop = InstallStopSignal(kStopMessage);
  options.progress = stderr;
  options.progress_terminal = isatty(STDERR_FILENO) != 0;
  const DatasetSummary s = RunDataset(options);
  std::printf("Bathyray dataset: %s\n", out_dir_.c_str());
  std::printf("  render    %s\n", s.render_description.c_str());
  std::printf("  samples   %u of %u done (%u resumed), %u failed\n", s.samples_done, s.samples_total,
              s.samples_resumed, s.samples_failed);
  std::printf("  images    %llu, frames %llu, objects placed %llu\n",
              static_cast<unsigned long long>(s.images), static_cast<unsigned long long>(s.frames),
              static_cast<unsigned long long>(s.objects_placed));
  std::printf("  labels   ");
  if (s.labels_per_class.empty()) std::printf(" none");
  for (const auto& [name, count] : s.labels_per_class) {
    std::printf(" %s %llu", name.c_str(), static_cast<unsigned long long>(count));
  }
  std::printf("\n");
  const uint32_t flown = s.samples_done - s.samples_resumed;
  std::printf("  time      %.1f s, %.2f samples/min, %.1f frames/s\n", s.wall_time_s,
              s.wall_time_s > 0.0 ? 60.0 * flown / s.wall_time_s : 0.0,
              s.wall_time_s > 0.0 ? static_cast<double>(s.frames_this_run) / s.wall_time_s : 0.0);
  if (s.renderer_busy_fraction >= 0.0) {
    std::printf("  renderers %.0f %% busy (embedded workers)\n", 100.0 * s.renderer_busy_fraction);
  }
  if (!s.first_error.empty()) std::printf("  error     %s\n", s.first_error.c_str());
  if (s.interrupted) {
    std::printf("  stopped   run the same command again to resume\n");
    return 130;
  }
  if (s.samples_done == s.samples_total) {
    std::printf("  output    %s/{dataset.json,manifest.csv,summary.json,annotations/,yolo/,samples/}\n",
                out_dir_.c_str());
  }
  return s.samples_failed > 0 ? 1 : 0;
}

}  // namespace bathyray
