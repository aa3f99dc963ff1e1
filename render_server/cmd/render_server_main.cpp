// render_server: the Bathyray render service on a TCP port.
#include <csignal>
#include <cstdio>
#include <fstream>
#include <thread>

#include <CLI/CLI.hpp>

#include "render_server/service/render_server_runner.h"

int main(int argc, char** argv) {
  CLI::App app{"Bathyray render server: sonar and camera frames over gRPC, no GPU."};
  bathyray::RenderServerOptions options;
  options.listen_address = "127.0.0.1:50051";
  std::string port_file;
  int max_message_mb = options.limits.max_message_bytes >> 20;
  app.add_option("--listen", options.listen_address,
                 "host:port to listen on (default loopback only; 0.0.0.0:PORT for a LAN; "
                 "port 0 picks a free one)")
      ->capture_default_str();
  app.add_option("--threads", options.threads, "request threads (0 = one per core)")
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

  // Signals are taken by a dedicated thread so that shutdown runs outside a handler.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::unique_ptr<bathyray::RenderServer> server;
  try {
    server = std::make_unique<bathyray::RenderServer>(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_server: %s\n", e.what());
    return 1;
  }
  const std::string host = options.listen_address.substr(0, options.listen_address.rfind(':'));
  std::printf("render_server: listening on %s:%d\n", host.c_str(), server->port());
  std::fflush(stdout);
  if (!port_file.empty()) {
    const std::string tmp = port_file + ".tmp";
    std::ofstream(tmp) << server->port() << "\n";
    std::rename(tmp.c_str(), port_file.c_str());
  }

  std::thread stopper([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    std::fprintf(stderr, "render_server: signal %d, shutting down\n", signal);
    server->Shutdown();
  });
  server->Wait();
  stopper.join();
  return 0;
}
