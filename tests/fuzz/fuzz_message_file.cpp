// libFuzzer target: scenario files (YAML or JSON onto v1::Scenario) through
// ParseMessageText, the in-memory half of LoadMessageFile. It must throw
// std::runtime_error whose message starts with the file name, or fill the message. The
// message may hold bytes of the file that are not UTF-8: it is only printed by the CLI.
//
// yaml-cpp and protobuf's JSON parser are the system's uninstrumented builds: a crash or
// stack overflow in them is seen, coverage inside them is not.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "bathyray/v1/scenario.pb.h"
#include "proto/message_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kFileName = "fuzz_scenario.yaml";
  bathyray::fuzz::RunGuarded<std::runtime_error>(kFileName, [&] {
    bathyray::v1::Scenario scenario;
    bathyray::ParseMessageText(text, kFileName, &scenario);
  }, /*require_utf8=*/false);
  return 0;
}
