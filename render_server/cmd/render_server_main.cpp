// render_server: the Bathyray render service on a TCP port.
#include <malloc.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <thread>

#include <CLI/CLI.hpp>

#include "render_server/scene/scene_memory_estimate.h"
#include "render_server/service/render_server_runner.h"

int main(int argc, char** argv) {
  // Keep freed memory instead of returning it to the kernel: replies of a few MiB
  // would otherwise touch fresh pages every time (10-13 us per 4 KiB page here,
  // 77 MB/s instead of 2 GB/s for a 1 MiB reply).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  // Each malloc arena reserves 64 MiB of address space; under RLIMIT_AS (prlimit --as)
  // the default 8 per core would take much of it for nothing.
  mallopt(M_ARENA_MAX, 2 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  CLI::App app{"Bathyray render server: sonar and camera frames over gRPC, no GPU."};
  bathyray::RenderServerOptions options;
  options.listen_address = "127.0.0.1:50051";
  std::string port_file;
  int max_message_mb = options.limits.max_message_bytes >> 20;
  app.add_option("--listen", options.listen_address,
                 "host:port to listen on (default loopback only; 0.0.0.0:PORT for a LAN; "
                 "port 0 picks a free one)")
      ->capture_default_str();
  app.add_option("--threads", options.threads,
                 "render worker threads (0 = one per core); gRPC's threads only hand over")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--queue", options.max_queued,
                 "requests waiting for a worker, all calls together; beyond it unary calls get "
                 "RESOURCE_EXHAUSTED and streams wait (flow control)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--stream-window", options.stream_window,
                 "requests read from one stream and not yet answered")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  uint64_t memory_limit_mb = 0;
  app.add_option("--memory-limit-mb", memory_limit_mb,
                 "the server's memory ceiling, MiB: scenes, uploads and requests in flight are "
                 "admitted against it before they allocate, and refused (RESOURCE_EXHAUSTED) "
                 "beyond it (0 = three quarters of physical memory, a cgroup limit or "
                 "RLIMIT_AS, whichever is least)")
      ->capture_default_str();
  uint64_t scene_cache_mb = 0;
  app.add_option("--scene-cache-mb", scene_cache_mb,
                 "the scene budget, MiB, part of --memory-limit-mb: held scenes, builds and "
                 "uploads in progress; least recently used scenes are evicted (0 = half of "
                 "--memory-limit-mb, at most 4096)")
      ->capture_default_str();
  int metrics_port = -1;
  std::string metrics_listen;
  CLI::Option* metrics_port_option =
      app.add_option("--metrics-port", metrics_port,
                     "serve Prometheus metrics on http://127.0.0.1:PORT/metrics (loopback "
                     "only; 0 picks a free port); with --token-file it needs 'Authorization: "
                     "Bearer TOKEN', with --tls-cert it is HTTPS")
          ->check(CLI::Range(0, 65535));
  app.add_option("--metrics-listen", metrics_listen,
                 "like --metrics-port on HOST:PORT (0.0.0.0:PORT for a Prometheus on the LAN)")
      ->excludes(metrics_port_option);
  app.add_option("--tls-cert", options.security.tls_cert_file, "PEM server certificate (TLS)")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", options.security.tls_key_file, "PEM private key of --tls-cert")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-client-ca", options.security.tls_client_ca_file,
                 "PEM CA: require client certificates signed by it")
      ->check(CLI::ExistingFile);
  app.add_option("--token-file", options.security.token_file,
                 "file holding a shared token that every call must carry as "
                 "'authorization: Bearer TOKEN' (UNAUTHENTICATED otherwise)")
      ->check(CLI::ExistingFile);
  double drain_s = 30.0;
  app.add_option("--drain-seconds", drain_s,
                 "on SIGTERM/SIGINT, how long in-flight work may finish before it is cancelled")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--terrains", options.terrains_dir,
                 "directory whose files scenes may name instead of sending their content")
      ->check(CLI::ExistingDirectory);
  app.add_option("--port-file", port_file, "write the bound port to this file once serving");
  app.add_option("--max-message-mb", max_message_mb, "largest gRPC message, MiB")
      ->check(CLI::Range(1, 2047))
      ->capture_default_str();
  app.add_option("--max-rays", options.limits.max_rays_per_request, "rays per request limit")
      ->capture_default_str();
  app.add_option("--max-pixels", options.limits.max_camera_pixels,
                 "camera pixels (width x height) per frame limit; the message-size limit is "
                 "raised to fit the largest frame")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--shaders", options.camera.shaders_dir,
                 "directory of the camera's GLSL shaders (default: the source tree's shaders/)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--gl-contexts", options.camera.gl_contexts,
                 "OSMesa contexts, i.e. camera frames rendered at once (0 = 2); llvmpipe shares "
                 "its rasteriser per process, so scale with processes (and LP_NUM_THREADS)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  options.limits.max_message_bytes = max_message_mb << 20;
  options.memory_limit_bytes = memory_limit_mb << 20;
  options.scene_cache_bytes = scene_cache_mb << 20;
  options.drain_timeout = std::chrono::milliseconds(static_cast<int64_t>(drain_s * 1000.0));
  if (options.security.tls_cert_file.empty() != options.security.tls_key_file.empty()) {
    std::fprintf(stderr, "render_server: --tls-cert and --tls-key go together\n");
    return 2;
  }
  const std::string host = options.listen_address.substr(0, options.listen_address.rfind(':'));
  // Loopback unless --metrics-listen says otherwise (before, it followed --listen's host).
  if (metrics_port >= 0) options.metrics_address = "127.0.0.1:" + std::to_string(metrics_port);
  if (!metrics_listen.empty()) options.metrics_address = metrics_listen;

  // Signals are taken by a dedicated thread so that shutdown runs outside a handler.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::unique_ptr<bathyray::RenderServer> server;
  try {
    server = std::make_unique<bathyray::RenderServer>(options);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "render_server: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_server: %s\n", e.what());
    return 1;
  }
  std::printf("render_server: listening on %s:%d (%d render workers; memory limit %s, scene "
              "budget %s, request memory %s)\n",
              host.c_str(), server->port(), server->service().pool().threads(),
              bathyray::FormatBytes(server->service().memory_ceiling().limit_bytes()).c_str(),
              bathyray::FormatBytes(server->service().scenes().max_bytes()).c_str(),
              bathyray::FormatBytes(server->service().request_memory().capacity_bytes()).c_str());
  if (server->metrics_port() > 0) {
    std::printf("render_server: metrics on %s%s\n", server->metrics_url().c_str(),
                options.security.token_file.empty() ? "" : " (bearer token of --token-file)");
  }
  std::fflush(stdout);
  if (!port_file.empty()) {
    const std::string tmp = port_file + ".tmp";
    std::ofstream(tmp) << server->port() << "\n";
    std::rename(tmp.c_str(), port_file.c_str());
  }

  std::thread stopper([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    std::fprintf(stderr, "render_server: signal %d, draining\n", signal);
    server->Shutdown();
    std::fprintf(stderr, "render_server: drained, exiting\n");
  });
  server->Wait();
  stopper.join();
  return 0;
}
