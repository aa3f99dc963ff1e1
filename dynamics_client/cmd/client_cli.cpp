#include "dynamics_client/cmd/client_cli.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "dynamics_client/cmd/render_command.h"
#include "dynamics_client/sensors/sensor_presets.h"
#include "dynamics_client/cmd/render_spec.h"
#include "dynamics_client/cmd/scene_bundle_command.h"
#include "dynamics_client/mission/stop_signal.h"
#include "dynamics_client/control/control_hook_chain.h"
#include "dynamics_client/control/control_port.h"
#include "dynamics_client/mission/mission_runner.h"
#include "dynamics_client/mission/run_setup.h"
#include "dynamics_client/transport/render_connection.h"
#include "dynamics_client/ui/console_session.h"
#include "proto/sibling_tool.h"

namespace bathyray {
namespace {

// `dynamics_client presets`: one line per preset, then where they were found.
void PrintPresets() {
  const std::vector<PresetSummary> presets = ListPresets();
  const auto number = [](double value, const char* format) {
    if (!(value > 0.0)) return std::string("-");
    char text[32];
    std::snprintf(text, sizeof text, format, value);
    return std::string(text);
  };
  std::printf("%-22s %-13s %9s %8s  %s\n", "name", "kind", "freq_kHz", "range_m", "source");
  for (const PresetSummary& p : presets) {
    std::printf("%-22s %-13s %9s %8s  %s\n", p.name.c_str(), p.kind.c_str(),
                number(p.frequency_hz / 1000.0, "%.1f").c_str(), number(p.max_range_m, "%.0f").c_str(),
                p.source.c_str());
  }
  std::printf("(%zu presets in %s)\n", presets.size(), FindPresetDir().c_str());
}

void PrintSummary(const RunSetup& setup, const RunSummary& s, const RenderConnection& connection,
                  const std::string& out_dir) {
  std::printf("Bathyray run: %s\n", s.scenario_name.c_str());
  std::printf("  scene     %s (id %.12s)\n", setup.scene.name().c_str(), s.scene_id.c_str());
  std::printf("  render    %s\n", connection.description().c_str());
  std::printf("  flown     %.2f s in %llu steps of %g s, %s (wall %.2f s, %.1fx real time)\n",
              s.duration_s, static_cast<unsigned long long>(s.steps), s.step_s, s.pacing.c_str(),
              s.wall_time_s, s.wall_time_s > 0.0 ? s.duration_s / s.wall_time_s : 0.0);
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    const VehicleSummary& v = s.vehicles[i];
    std::printf("  vehicle   %s (%s, %d thrusters, %d fins)\n", v.name.c_str(),
                v.vehicle_name.c_str(), setup.vehicles[i].vehicle.thrusters_size(),
                setup.vehicles[i].vehicle.fins_size());
    std::printf("    start   N %.2f  E %.2f  D %.2f m\n", v.start_ned_m.x(), v.start_ned_m.y(),
                v.start_ned_m.z());
    std::printf("    end     N %.2f  E %.2f  D %.2f m  (%.1f m travelled, max speed %.2f m/s)\n",
                v.end_ned_m.x(), v.end_ned_m.y(), v.end_ned_m.z(), v.distance_m,
                v.max_speed_mps);
    for (const SensorSummary& sensor : v.sensors) {
      std::printf("    %-9s %s: %llu frames, %llu %s", sensor.name.c_str(), sensor.kind.c_str(),
                  static_cast<unsigned long long>(sensor.frames),
                  static_cast<unsigned long long>(sensor.returns),
                  sensor.kind == "side_scan" ? "pings" : "returns");
      if (sensor.returns > 0 && sensor.max_range_m > 0.0) {
        std::printf(", range %.2f .. %.2f m (mean %.2f)", sensor.min_range_m, sensor.max_range_m,
                    sensor.mean_range_m);
      }
      if (sensor.failed > 0) std::printf(", %llu failed", static_cast<unsigned long long>(sensor.failed));
      if (sensor.late > 0) std::printf(", %llu late", static_cast<unsigned long long>(sensor.late));
      std::printf("\n");
    }
  }
  for (const FaultRecord& f : s.faults) {
    std::printf("  fault     t=%.2f s %s %s: %s\n", f.t_s, f.vehicle.c_str(),
                f.started ? "start" : "end", f.description.c_str());
  }
  std::printf("  frames    %llu requested, %llu ok, %llu failed (%llu by scheduled faults), %llu late\n",
              static_cast<unsigned long long>(s.frames_requested),
              static_cast<unsigned long long>(s.frames_ok),
              static_cast<unsigned long long>(s.frames_failed),
              static_cast<unsigned long long>(s.frames_failed_by_faults),
              static_cast<unsigned long long>(s.frames_late));
  if (s.stream_reconnects > 0 || s.frames_resent > 0) {
    std::printf("  stream    reopened %llu times after a break, %llu frames sent again\n",
                static_cast<unsigned long long>(s.stream_reconnects),
                static_cast<unsigned long long>(s.frames_resent));
  }
  if (!s.first_error.empty()) std::printf("  error     %s\n", s.first_error.c_str());
  std::printf("  output    %s/{run.json,summary.json,trajectory.csv,sensors/}\n", out_dir.c_str());
}

// --control-port-file, --ui-port-file: the bound port number, for scripts.
void WritePortFile(const std::string& path, int port) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (file == nullptr) throw std::runtime_error(path + ": cannot write");
  std::fprintf(file, "%d\n", port);
  std::fclose(file);
}

}  // namespace

int DynamicsClientMain(int argc, char** argv) {
  // git-style: `dynamics_client dataset|import ...` runs dynamics_client-dataset|-import
  // with the same words (proto/sibling_tool.h). The binary's main execs them; called in
  // a process (the tests), they run as a child waited for.
  for (const char* tool : {"dataset", "import"}) {
    if (argc >= 2 && std::string(argv[1]) == tool) {
      try {
        const std::string path = RequireSiblingTool(std::string("dynamics_client-") + tool,
                                                    std::string("dynamics_client ") + tool);
        return RunTool(path, std::vector<std::string>(argv, argv + argc));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "dynamics_client: %s\n", e.what());
        return 1;
      }
    }
  }
  CLI::App app{"Bathyray dynamics client: flies an AUV and requests its sensor frames "
               "from render servers (or the embedded render service)."};
  app.require_subcommand(1);

  std::string server;
  std::string scenario_path, vehicle_path, thrust, fins, scene_path, out_dir, pacing;
  double duration_s = 0.0;
  double speedup = 0.0;
  CLI::App* run = app.add_subcommand("run", "fly a scenario, or an open-loop thruster command");
  run->add_option("--scenario", scenario_path,
                  "scenario file (YAML/JSON), SubSim .sub, or NEPTUNE project (folder, .MON, .UUV)")
      ->check(CLI::ExistingPath);
  std::optional<uint64_t> run_seed;
  run->add_option("--seed", run_seed, "scenario seed (replaces the file's seed)");
  run->add_option("--vehicle", vehicle_path, "vehicle file (YAML/JSON, NEPTUNE .DYN/.UUV), for an open-loop run")->check(CLI::ExistingFile);
  run->add_option("--duration", duration_s, "open-loop run length, seconds");
  run->add_option("--thrust", thrust, "open-loop thruster speeds NAME=RPM[,NAME=RPM...]");
  run->add_option("--fin", fins, "open-loop fin angles NAME=DEG[,NAME=DEG...] (REMUS: rudder, stern)");
  run->add_option("--pacing", pacing, "offline (as fast as possible) or real-time; overrides the scenario")
      ->check(CLI::IsMember({"offline", "real-time"}));
  run->add_option("--speedup", speedup, "with --pacing real-time: N x real time")
      ->check(CLI::PositiveNumber);
  run->add_option("--scene", scene_path, "scene or terrain file for an open-loop run "
                                         "(default: terrains/sample_bay.asc)")
      ->check(CLI::ExistingFile);
  run->add_option("--server", server, "render servers HOST:PORT[,HOST:PORT...]; none = embedded");
  run->add_option("--out", out_dir, "output folder")->required();

  ChannelSecurityOptions security;
  size_t lanes = 0;
  const auto add_farm_options = [&](CLI::App* command) {
    command->add_option("--tls-ca", security.tls_ca_file,
                        "PEM CA: connect with TLS and verify the servers against it")
        ->check(CLI::ExistingFile);
    command->add_option("--tls-cert", security.tls_cert_file,
                        "PEM client certificate, for servers that require one")
        ->check(CLI::ExistingFile);
    command->add_option("--tls-key", security.tls_key_file, "PEM private key of --tls-cert")
        ->check(CLI::ExistingFile);
    command->add_option("--tls-server-name", security.tls_server_name,
                        "name to verify in the server certificate (default: the host given)");
    command->add_option("--token-file", security.token_file,
                        "file holding the servers' shared token")
        ->check(CLI::ExistingFile);
  };
  add_farm_options(run);
  run->add_option("--streams", lanes,
                  "render streams kept open (default: two per server); frames are spread "
                  "over them and re-sent elsewhere when a server is lost");

  std::string control_port, control_mode = "real-time", control_port_file;
  double command_timeout_s = 1.0;
  run->add_option("--control-port", control_port,
                  "serve the control port (gRPC VehicleService) on PORT or HOST:PORT "
                  "(PORT alone: 127.0.0.1; 0 picks a free port)");
  run->add_option("--control-mode", control_mode,
                  "real-time (paced to the wall clock) or lock-step (the controller "
                  "advances the clock)")
      ->check(CLI::IsMember({"real-time", "lock-step"}))->capture_default_str();
  run->add_option("--command-timeout", command_timeout_s,
                  "seconds without a command before the failsafe (thrusters 0, fins 0); "
                  "wall time in real-time mode, simulation time in lock-step; 0 = never")
      ->capture_default_str();
  run->add_option("--control-port-file", control_port_file,
                  "write the bound control port number to this file");
  std::string ui_port, ui_root = DefaultConsoleWwwDir(), ui_port_file;
  bool ui_hold = false;
  run->add_option("--ui-port", ui_port,
                  "serve the browser console on PORT or HOST:PORT (PORT alone: 127.0.0.1; "
                  "0.0.0.0:PORT for phones on the LAN; 0 picks a free port); paces the run "
                  "in real time unless --pacing says otherwise");
  run->add_option("--ui-root", ui_root, "folder of the console page (default: this build's)")
      ->capture_default_str();
  run->add_option("--ui-port-file", ui_port_file, "write the bound console port number to this file");
  std::string ui_token_file, ui_tls_cert, ui_tls_key;
  run->add_option("--ui-token-file", ui_token_file,
                  "file holding a token the console requires: 'Authorization: Bearer TOKEN', "
                  "or open the page as http://HOST:PORT/?token=TOKEN")
      ->check(CLI::ExistingFile);
  run->add_option("--ui-tls-cert", ui_tls_cert, "PEM certificate: serve the console over HTTPS/WSS")
      ->check(CLI::ExistingFile);
  run->add_option("--ui-tls-key", ui_tls_key, "PEM private key of --ui-tls-cert")
      ->check(CLI::ExistingFile);
  run->add_flag("--ui-hold", ui_hold, "keep serving the console after the run ends, until Ctrl-C");

  RenderCommandOptions render_options;
  CLI::App* render = app.add_subcommand("render", "render one frame at one pose to JSON");
  render->add_option("--scene", render_options.scene_path, "scene file or bare terrain file")
      ->required()->check(CLI::ExistingFile);
  CLI::Option* sensor_option = render->add_option(
      "--sensor", render_options.sensor,
      "sensor kind: echo, sss (side-scan), mbes (multibeam), camera, fls (forward-looking "
      "imaging), msis (mechanically scanned imaging), profiler")
      ->capture_default_str();
  render->add_option("--preset", render_options.preset,
                     "instrument preset (dynamics_client presets): its spec is the base, --spec "
                     "merges over it; sets --sensor");
  render->add_flag("--truth", render_options.truth,
                   "side-scan: per-sample ground truth; fls: per-cell object id and elevation");
  render->add_option("--image", render_options.image_path,
                     "fls: the fan picture; msis, profiler: the scan picture (.png)");
  render->add_option("--rings", render_options.ring_spacing_m,
                     "fls, msis, profiler: range rings on the picture every M metres (0: none)");
  render->add_option("--pings", render_options.pings,
                     "msis, profiler: pings rendered from ping 0 at the pose (JSON Lines out)")
      ->capture_default_str();
  CLI::Option* pose_option =
      render->add_option("--pose", render_options.pose, "vehicle pose N,E,D,ROLL,PITCH,YAW (m, deg)")
          ->allow_extra_args(false);
  render->add_option("--pose-geo", render_options.pose_geo,
                     "georeferenced scenes: vehicle pose LAT,LON,DEPTH,ROLL,PITCH,YAW (deg, m, deg) instead of --pose")
      ->allow_extra_args(false)->excludes(pose_option);
  render->add_option("--spec", render_options.spec_path, "sensor spec file (YAML/JSON)")
      ->check(CLI::ExistingFile);
  render->add_option("--seed", render_options.seed, "frame seed")->capture_default_str();
  render->add_option("--server", server, "render servers HOST:PORT[,...]; none = embedded");
  render->add_option("--out", render_options.out_path, "output JSON file (camera: FILE.png or .jpg)")->required();
  render->add_option("--depth", render_options.depth_path,
                     "camera: depth image, .png (16-bit mm) or .tiff (float32 m)");
  render->add_option("--mask", render_options.mask_path, "camera: object-id mask, 16-bit .png");
  add_farm_options(render);

  CLI::App* presets = app.add_subcommand(
      "presets", "list the instrument presets (presets/*.yaml): name, kind, frequency, range, source");
  // For clients that do not read Bathyray's files themselves (the Python package).
  std::string spec_sensor = "echo", spec_path, spec_out;
  bool spec_truth = false;
  CLI::App* spec = app.add_subcommand(
      "spec", "write the sensor spec `render` would send (default merged with --spec)");
  CLI::Option* spec_sensor_option = spec->add_option("--sensor", spec_sensor, "sensor kind: echo, sss, mbes, camera, fls, msis, profiler")
      ->capture_default_str();
  spec->add_option("--spec", spec_path, "sensor spec file (YAML/JSON)")->check(CLI::ExistingFile);
  spec->add_flag("--truth", spec_truth, "side-scan, fls: ground truth on");
  std::string spec_preset;
  spec->add_option("--preset", spec_preset, "instrument preset (dynamics_client presets) in place of the default");
  spec->add_option("--out", spec_out, "output: FILE.pb (binary protobuf) or JSON")->required();
  std::string bundle_scene, bundle_out;
  CLI::App* bundle = app.add_subcommand(
      "bundle", "write a scene's upload bundle (files inline) and print its scene id");
  bundle->add_option("--scene", bundle_scene, "scene file or bare terrain file")
      ->required()->check(CLI::ExistingFile);
  bundle->add_option("--out", bundle_out, "output file (binary SceneDescription)")->required();

  // Listed in --help; run by their own executables (above).
  app.add_subcommand("import", "convert NEPTUNE or SubSim files to Bathyray files "
                               "(dynamics_client-import)")->allow_extras();
  app.add_subcommand("dataset", "generate a labelled synthetic side-scan, multibeam and camera dataset "
                                "(dynamics_client-dataset)")
      ->allow_extras();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*run) {
      RunSetup setup;
      if (!scenario_path.empty()) {
        if (!vehicle_path.empty() || !thrust.empty() || !fins.empty() || duration_s != 0.0) {
          throw std::invalid_argument(
              "run: give either --scenario or --vehicle/--duration/--thrust/--fin");
        }
        setup = LoadScenarioRun(scenario_path);
      } else {
        if (vehicle_path.empty() || (thrust.empty() && fins.empty()) || duration_s <= 0.0) {
          throw std::invalid_argument(
              "run: needs --scenario FILE, or --vehicle FILE --duration SECONDS with "
              "--thrust NAME=RPM[,...] and/or --fin NAME=DEG[,...]");
        }
        setup = MakeOpenLoopRun(
            vehicle_path, duration_s,
            thrust.empty() ? std::map<std::string, double>{} : ParseThrustList(thrust),
            scene_path.empty() ? DefaultScenePath() : scene_path,
            fins.empty() ? std::map<std::string, double>{}
                         : ParseNamedValues(fins, "--fin", "degrees"));
      }
      if (run_seed) setup.scenario.set_seed(*run_seed);
      if (!pacing.empty()) {
        setup.scenario.mutable_pacing()->set_mode(pacing == "real-time" ? v1::Pacing::REAL_TIME
                                                                        : v1::Pacing::OFFLINE);
      }
      if (speedup > 0.0) {
        if (setup.scenario.pacing().mode() != v1::Pacing::REAL_TIME) {
          throw std::invalid_argument("run: --speedup needs real-time pacing (--pacing real-time)");
        }
        setup.scenario.mutable_pacing()->set_speedup(speedup);
      }
      if (ui_port.empty() && (!ui_port_file.empty() || ui_hold || !ui_token_file.empty() ||
                              !ui_tls_cert.empty() || !ui_tls_key.empty())) {
        throw std::invalid_argument(
            "run: --ui-port-file, --ui-hold, --ui-token-file, --ui-tls-cert and --ui-tls-key "
            "need --ui-port");
      }
      if (!ui_port.empty() && pacing.empty() && control_port.empty()) {
        setup.scenario.mutable_pacing()->set_mode(v1::Pacing::REAL_TIME);
      }
      auto connection = RenderConnection::Open(server, security);
      ResolveRunGeoInputs(&setup, *connection);
      RunOptions run_options;
      run_options.lanes = lanes;
      run_options.stop = InstallStopSignal(
          "\nrun: stopping at the next step (outputs so far are kept; Ctrl-C again to quit now)\n");
      std::unique_ptr<ControlPort> control;
      if (!control_port.empty()) {
        ControlPortOptions control_options;
        control_options.address = ControlPortAddress(control_port);
        control_options.mode =
            control_mode == "lock-step" ? ControlMode::kLockStep : ControlMode::kRealTime;
        control_options.command_timeout_s = command_timeout_s;
        std::filesystem::create_directories(out_dir);
        control_options.events_csv_path =
            (std::filesystem::path(out_dir) / "control_events.csv").string();
        // Real time paces the run to the wall clock; lock-step runs as fast as the
        // controller grants steps.
        setup.scenario.mutable_pacing()->set_mode(control_options.mode == ControlMode::kRealTime
                                                      ? v1::Pacing::REAL_TIME
                                                      : v1::Pacing::OFFLINE);
        control = std::make_unique<ControlPort>(control_options);
        std::printf("control port %d (%s)\n", control->port(), control_mode.c_str());
        std::fflush(stdout);
        if (!control_port_file.empty()) WritePortFile(control_port_file, control->port());
        run_options.control = control.get();
        run_options.wait_for_frames = control_options.mode == ControlMode::kLockStep;
      } else if (!control_port_file.empty() || command_timeout_s != 1.0 ||
                 control_mode != "real-time") {
        throw std::invalid_argument(
            "run: --control-mode, --command-timeout and --control-port-file need --control-port");
      }
      std::unique_ptr<ConsoleSession> console;
      std::unique_ptr<ControlHookChain> hooks;
      if (!ui_port.empty()) {
        const std::string ui_address = ConsolePortAddress(ui_port);
        ConsoleSessionOptions console_options;
        console_options.address = ui_address;
        console_options.www_dir = ui_root;
        console_options.token_file = ui_token_file;
        console_options.tls_cert_file = ui_tls_cert;
        console_options.tls_key_file = ui_tls_key;
        console_options.out_dir = out_dir;
        console_options.control_port = !control_port.empty();
        console = std::make_unique<ConsoleSession>(setup, *connection, console_options);
        const std::string host = ui_address.substr(0, ui_address.rfind(':'));
        // The token itself is not printed (logs): it is the file's.
        std::printf("console %s://%s:%d/%s\n", console->server().tls() ? "https" : "http",
                    host == "0.0.0.0" ? "127.0.0.1" : host.c_str(), console->server().port(),
                    ui_token_file.empty() ? "" : "?token=TOKEN (TOKEN: the --ui-token-file's)");
        std::fflush(stdout);
        if (!ui_port_file.empty()) WritePortFile(ui_port_file, console->server().port());
        if (run_options.control != nullptr) {
          hooks = std::make_unique<ControlHookChain>(
              std::vector<ControlHook*>{run_options.control, &console->model()});
          run_options.control = hooks.get();
        } else {
          run_options.control = &console->model();
        }
      }
      RunSummary summary;
      try {
        summary = RunMission(setup, *connection, out_dir, run_options);
      } catch (const RunInterrupted&) {
        std::fprintf(stderr, "dynamics_client: run stopped by a signal; outputs in %s are "
                             "incomplete\n", out_dir.c_str());
        return 130;
      }
      if (console) console->server().Flush();
      WriteSummaryJson(summary, (std::filesystem::path(out_dir) / "summary.json").string());
      WriteRunJson(setup, summary, (std::filesystem::path(out_dir) / "run.json").string());
      PrintSummary(setup, summary, *connection, out_dir);
      if (console && ui_hold) {
        std::printf("console: run finished; serving until Ctrl-C\n");
        std::fflush(stdout);
        while (!run_options.stop->load()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      // Frames failed on purpose by the scenario's fault schedule are not a failure.
      return summary.frames_failed == summary.frames_failed_by_faults ? 0 : 1;
    }
    if (*presets) {
      PrintPresets();
      return 0;
    }
    render_options.sensor_given = sensor_option->count() > 0;
    if (*spec) {
      std::optional<v1::SensorConfig> preset;
      std::string kind = spec_sensor;
      if (!spec_preset.empty()) {
        preset = LoadRenderPreset(spec_preset, spec_sensor_option->count() > 0 ? spec_sensor : "");
        kind = RenderSensorOf(*preset);
      }
      WriteResolvedSpec(kind, spec_path, spec_truth, spec_out, preset ? &*preset : nullptr);
      return 0;
    }
    if (*bundle) {
      const SceneBundleFile written = WriteSceneBundle(bundle_scene, bundle_out);
      std::printf("{\"scene_id\": \"%s\", \"bytes\": %zu}\n", written.scene_id.c_str(),
                  written.bytes);
      return 0;
    }
    auto connection = RenderConnection::Open(server, security);
    RunRenderCommand(render_options, *connection);
    std::printf("dynamics_client: wrote %s\n", render_options.out_path.c_str());
    return 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "dynamics_client: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dynamics_client: %s\n", e.what());
    return 1;
  }
}

}  // namespace bathyray
