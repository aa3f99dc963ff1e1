find_package(GTest REQUIRED)
include(GoogleTest)

# Client stubs of gRPC's standard health and reflection services, to test that the
# server offers them. Health is compiled here; reflection's generated code already
# lives in libgrpc++_reflection (same protoc), so only its headers are generated.
set(BATHYRAY_GRPC_PROTO_DIR /usr/share/grpc-proto)
set(BATHYRAY_STD_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${BATHYRAY_STD_GEN})
set(health_base ${BATHYRAY_STD_GEN}/grpc/health/v1/health)
set(reflection_base ${BATHYRAY_STD_GEN}/grpc/reflection/v1alpha/reflection)
add_custom_command(
  OUTPUT ${health_base}.pb.cc ${health_base}.pb.h ${health_base}.grpc.pb.cc ${health_base}.grpc.pb.h
         ${reflection_base}.pb.h ${reflection_base}.grpc.pb.h
  COMMAND ${BATHYRAY_PROTOC} -I${BATHYRAY_GRPC_PROTO_DIR} --cpp_out=${BATHYRAY_STD_GEN}
          --grpc_out=${BATHYRAY_STD_GEN} --plugin=protoc-gen-grpc=${BATHYRAY_GRPC_CPP_PLUGIN}
          grpc/health/v1/health.proto grpc/reflection/v1alpha/reflection.proto
  DEPENDS ${BATHYRAY_GRPC_PROTO_DIR}/grpc/health/v1/health.proto
          ${BATHYRAY_GRPC_PROTO_DIR}/grpc/reflection/v1alpha/reflection.proto
  COMMENT "protoc grpc health and reflection client stubs"
  VERBATIM)
add_library(bathyray_grpc_std_stubs STATIC ${health_base}.pb.cc ${health_base}.grpc.pb.cc
  ${reflection_base}.pb.h ${reflection_base}.grpc.pb.h)
target_include_directories(bathyray_grpc_std_stubs PUBLIC ${BATHYRAY_STD_GEN})
target_link_libraries(bathyray_grpc_std_stubs PUBLIC PkgConfig::GRPCPP grpc++_reflection)

set(BATHYRAY_TEST_TMPDIR ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${BATHYRAY_TEST_TMPDIR})

# One GoogleTest binary per source folder; its tests mirror the folder's files.
function(bathyray_add_test_binary name dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main GTest::gmock bathyray::warnings)
  # GCC 12 warns -Wrestrict falsely on short std::string assignments and concatenations
  # inlined into test bodies (GCC bug 105651); with -Werror that fails CI's build.
  target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
  target_compile_definitions(${name} PRIVATE BATHYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # ::testing::TempDir() is this build tree's own folder, so test runs of two build
  # trees (or a CI run next to a developer's) never write each other's files.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300
    ENVIRONMENT "TEST_TMPDIR=${BATHYRAY_TEST_TMPDIR}")
endfunction()

bathyray_add_test_binary(proto_tests proto bathyray::proto)
bathyray_add_test_binary(render_server_tests render_server bathyray::render_server
  CGAL::CGAL opencv_core opencv_imgcodecs PkgConfig::GDAL bathyray_grpc_std_stubs OpenSSL::SSL OpenSSL::Crypto)
# GDAL: tests write synthetic GeoTIFF scenes (render_server/scene/synthetic_raster.h).
bathyray_add_test_binary(dynamics_client_tests dynamics_client bathyray::dynamics_client
  bathyray::render_server opencv_core opencv_imgcodecs opencv_imgproc OpenSSL::SSL OpenSSL::Crypto
  PkgConfig::GDAL)

# The embedded service module and the sibling tools the client tests reach.
add_dependencies(dynamics_client_tests bathyray_render_service dynamics_client-import
  dynamics_client-dataset)

# The layering the build declares (CMakeLists.txt: bathyray_folder_library), checked
# against every #include; the checker's own self-test first.
add_test(NAME layering.self_test
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.py --self-test)
add_test(NAME layering.includes
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.py
          --source-dir ${PROJECT_SOURCE_DIR} --targets ${BATHYRAY_LAYERING_FILE})
# The thin client links no renderer (ldd).
add_test(NAME layering.thin_client_ldd
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/thin_client_ldd.sh
          $<TARGET_FILE:dynamics_client> $<TARGET_FILE:bathyray_render_service>)
# The shipped console page is the build of its sources.
add_test(NAME ui.bundle_fresh
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ui/bundle_fresh.sh ${PROJECT_SOURCE_DIR})

add_test(NAME e2e.remote_equals_embedded
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/remote_equals_embedded.sh
          $<TARGET_FILE:render_server> $<TARGET_FILE:dynamics_client> ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.remote_equals_embedded PROPERTIES TIMEOUT 300)

# The farm: three servers, one killed with SIGKILL mid-run; outputs identical to one
# server's, and the restarted server takes work again.
add_test(NAME e2e.farm_failover
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/farm_failover.sh
          $<TARGET_FILE:render_server> $<TARGET_FILE:dynamics_client> ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.farm_failover PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# The dataset tool: embedded == two servers, and Ctrl-C + resume == uninterrupted.
add_test(NAME e2e.dataset_farm_resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/dataset_farm_resume.sh
          $<TARGET_FILE:render_server> $<TARGET_FILE:dynamics_client> ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.dataset_farm_resume PROPERTIES TIMEOUT 300)

# The benchmark report generator on a fixture and on one tiny real run of the suite.
add_test(NAME bench.report_tiny
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_report_test.py
          --bin-dir $<TARGET_FILE_DIR:acoustic_suite_bench>)
set_tests_properties(bench.report_tiny PROPERTIES TIMEOUT 120)

# Soak: one render_server under 8 streams x window 4 (load_bench) for ~40 s; no request
# may fail and its RSS must level off after the warm-up.
add_test(NAME e2e.soak
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/soak.sh
          $<TARGET_FILE:render_server> $<TARGET_FILE:load_bench>)
set_tests_properties(e2e.soak PROPERTIES TIMEOUT 300)

# render_server's /metrics flags: loopback by default, the token, --metrics-listen, and
# TLS served or refused (never plain HTTP instead).
add_test(NAME e2e.metrics_security
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/metrics_security.sh $<TARGET_FILE:render_server>)
set_tests_properties(e2e.metrics_security PROPERTIES TIMEOUT 120)

# The control port in lock-step: example_controller (another process) holds depth and
# flies waypoints from the port's sensors; two runs give identical trajectories.
add_test(NAME e2e.control_port
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/control_port.sh
          $<TARGET_FILE:dynamics_client> $<TARGET_FILE:example_controller> ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.control_port PROPERTIES TIMEOUT 300)

# The browser console in headless Chromium (tests/ui/console_test.mjs); screenshots
# (desktop and phone) and the black box go to build/tests/artifacts/ui_console/.
add_test(NAME e2e.ui_console
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/ui_console.sh
          $<TARGET_FILE:dynamics_client> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/artifacts/ui_console)
set_tests_properties(e2e.ui_console PROPERTIES TIMEOUT 300)

# Hostile inputs against a real render_server under a 2 GiB address-space cap (prlimit
# --as), and against the embedded service (dynamics_client render): exact statuses and
# messages, the server alive, serving and rendering after each, its peak RSS per case;
# then a 20 s mixed soak of good and hostile clients. One process, run alone: it reads
# the server's RSS, which other tests' load would blur.
find_package(ZLIB REQUIRED)
file(GLOB BATHYRAY_HOSTILE_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hostile/*.cpp)
add_executable(hostile_tests ${BATHYRAY_HOSTILE_SRCS})
target_link_libraries(hostile_tests PRIVATE bathyray::render_server bathyray_grpc_std_stubs ZLIB::ZLIB
  GTest::gtest GTest::gmock bathyray::warnings)
# The binaries it runs are built with it.
add_dependencies(hostile_tests render_server dynamics_client)
add_test(NAME hostile
  COMMAND hostile_tests --render-server $<TARGET_FILE:render_server>
          --dynamics-client $<TARGET_FILE:dynamics_client>)
set_tests_properties(hostile PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
  ENVIRONMENT "TEST_TMPDIR=${BATHYRAY_TEST_TMPDIR}")

# The Python package (python/bathyray): pytest from Debian's python3-pytest, one ctest
# per test file, against the build tree's package and programs.
file(GLOB BATHYRAY_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(test_file ${BATHYRAY_PY_TESTS})
  get_filename_component(stem ${test_file} NAME_WE)
  string(REGEX REPLACE "^test_" "" short ${stem})
  add_test(NAME python.${short}
           COMMAND ${BATHYRAY_PYTHON3} -m pytest -q -p no:cacheprovider ${test_file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.${short} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;BATHYRAY_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 600)
endforeach()
add_test(NAME python.install
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/install_test.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${BATHYRAY_PYTHON3})
set_tests_properties(python.install PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" TIMEOUT 300)
