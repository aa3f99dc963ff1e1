find_package(benchmark REQUIRED)

add_executable(echo_sounder_bench echo_sounder_bench.cpp)
target_link_libraries(echo_sounder_bench PRIVATE bathyray::render_server benchmark::benchmark)

add_executable(sonar_bench sonar_bench.cpp)
target_link_libraries(sonar_bench PRIVATE bathyray::render_server benchmark::benchmark)

add_executable(imaging_sonar_bench imaging_sonar_bench.cpp)
target_link_libraries(imaging_sonar_bench PRIVATE bathyray::render_server benchmark::benchmark
  bathyray::warnings)

add_executable(internal_sensors_bench internal_sensors_bench.cpp)
target_link_libraries(internal_sensors_bench PRIVATE bathyray::dynamics_client benchmark::benchmark)

add_executable(dynamics_bench dynamics_bench.cpp)
target_link_libraries(dynamics_bench PRIVATE bathyray::dynamics_client bathyray::render_server
  benchmark::benchmark bathyray::warnings)
target_compile_definitions(dynamics_bench PRIVATE BATHYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(camera_bench camera_bench.cpp)
# benchmark: bench_suite.h (the shared terrain) includes its header.
target_link_libraries(camera_bench PRIVATE bathyray::render_server opencv_core opencv_imgcodecs
  opencv_imgproc benchmark::benchmark)
# The contact sheet reads the catalogue's meshes from the source tree.
target_compile_definitions(camera_bench PRIVATE BATHYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The benchmark suite (scripts/bench.sh): the same workloads and rays in three binaries,
# bench_suite.h. CGAL stays in its own translation unit.
add_executable(acoustic_suite_bench acoustic_suite_bench.cpp)
target_link_libraries(acoustic_suite_bench PRIVATE bathyray::render_server benchmark::benchmark
  bathyray::warnings)
add_executable(cgal_baseline_bench cgal_baseline_bench.cpp)
target_link_libraries(cgal_baseline_bench PRIVATE bathyray::render_server CGAL::CGAL
  benchmark::benchmark bathyray::warnings)
add_executable(raster_baseline_bench raster_baseline_bench.cpp)
target_link_libraries(raster_baseline_bench PRIVATE bathyray::render_server PkgConfig::OSMESA
  benchmark::benchmark bathyray::warnings)

# Load generator for the render farm (issue 6): RenderStream load on servers it is given
# or spawns, in-process, or direct; scripts/load_bench.sh, tests/e2e/soak.sh.
add_executable(load_bench load_bench.cpp)
target_link_libraries(load_bench PRIVATE bathyray::render_server
  opencv_core benchmark::benchmark CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads
  bathyray::warnings)
add_dependencies(load_bench render_server)

# The control port's latency and lock-step throughput against a bare gRPC echo and an
# offline run, in one process run (README "Control latency bench").
add_executable(control_latency_bench control_latency_bench.cpp)
target_link_libraries(control_latency_bench PRIVATE bathyray::dynamics_client CLI11::CLI11
  nlohmann_json::nlohmann_json Threads::Threads bathyray::warnings)
target_compile_definitions(control_latency_bench PRIVATE BATHYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
