#include "dynamics_client/cmd/render_spec.h"

#include <google/protobuf/util/json_util.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "dynamics_client/sensors/default_specs.h"
#include "dynamics_client/sensors/sensor_presets.h"
#include "proto/message_file.h"

namespace bathyray {
namespace {

// The preset's spec when there is one (of Spec's type: the kinds were checked), else
// the defaults.
template <typename Spec>
Spec BaseSpec(Spec defaults, const v1::SensorConfig* preset) {
  if (preset == nullptr) return defaults;
  const auto* field = v1::SensorConfig::GetDescriptor()->FindFieldByNumber(preset->spec_case());
  defaults.CopyFrom(preset->GetReflection()->GetMessage(*preset, field));
  return defaults;
}

template <typename Spec>
Spec MergedOver(Spec defaults, const std::string& spec_path) {
  if (!spec_path.empty()) {
    Spec from_file;
    LoadMessageFile(spec_path, &from_file);
    defaults.MergeFrom(from_file);
  }
  return defaults;
}

}  // namespace

void CheckRenderSensorKind(const std::string& kind) {
  if (kind != "echo" && kind != "sss" && kind != "mbes" && kind != "camera" && kind != "fls" &&
      kind != "msis" && kind != "profiler") {
    throw std::invalid_argument("--sensor '" + kind +
                                "' is not known (known: echo, sss, mbes, camera, fls, msis, profiler)");
  }
}

v1::EchoSounderSpec ResolveEchoSounderSpec(const std::string& spec_path,
                                           const v1::SensorConfig* preset) {
  return MergedOver(BaseSpec(DefaultEchoSounderSpec(), preset), spec_path);
}

v1::SideScanSpec ResolveSideScanSpec(const std::string& spec_path, bool truth,
                                     const v1::SensorConfig* preset) {
  v1::SideScanSpec spec = MergedOver(BaseSpec(DefaultSideScanSpec(), preset), spec_path);
  if (truth) spec.set_ground_truth(true);
  return spec;
}

v1::MultibeamSpec ResolveMultibeamSpec(const std::string& spec_path,
                                       const v1::SensorConfig* preset) {
  return MergedOver(BaseSpec(DefaultMultibeamSpec(), preset), spec_path);
}

v1::ImagingSonarSpec ResolveFlsSpec(const std::string& spec_path, bool truth,
                                    const v1::SensorConfig* preset) {
  v1::ImagingSonarSpec spec = MergedOver(BaseSpec(DefaultFlsSpec(), preset), spec_path);
  if (truth) spec.set_truth(true);
  return spec;
}

v1::ScanningSonarSpec ResolveScanningSonarSpec(const std::string& kind, const std::string& spec_path,
                                               const v1::SensorConfig* preset) {
  return MergedOver(BaseSpec(kind == "msis" ? DefaultMsisSpec() : DefaultProfilerSpec(), preset),
                    spec_path);
}

v1::CameraSpec ResolveCameraSpec(const std::string& spec_path) {
  v1::CameraSpec defaults = DefaultCameraSpec();
  if (!spec_path.empty()) {
    v1::CameraSpec from_file;
    LoadMessageFile(spec_path, &from_file);
    if (from_file.lamps_size() > 0) defaults.clear_lamps();
    // A file that sets the linear gain and no exposure model asks for the linear model.
    if (from_file.noise().gain() != 0.0 && !from_file.has_exposure()) defaults.clear_exposure();
  }
  return MergedOver(defaults, spec_path);
}

std::string RenderSensorOf(const v1::SensorConfig& preset) {
  const std::string kind = SensorKindName(preset);
  if (kind == "echo_sounder") return "echo";
  if (kind == "side_scan") return "sss";
  if (kind == "multibeam") return "mbes";
  if (kind == "fls" || kind == "msis" || kind == "profiler" || kind == "camera") return kind;
  return {};
}

v1::SensorConfig LoadRenderPreset(const std::string& name, const std::string& sensor) {
  v1::SensorConfig preset = LoadPreset(name);
  const std::string kind = RenderSensorOf(preset);
  if (kind.empty()) {
    throw std::invalid_argument("--preset " + name + " is a " + SensorKindName(preset) +
                                ", which the client samples itself; `render` renders only "
                                "echo, sss, mbes, fls, msis and profiler presets");
  }
  if (!sensor.empty() && sensor != kind) {
    throw std::invalid_argument("--preset " + name + " is a " + kind + " but --sensor is " + sensor);
  }
  return preset;
}

void WriteResolvedSpec(const std::string& kind, const std::string& spec_path, bool truth,
                       const std::string& out_path, const v1::SensorConfig* preset) {
  CheckRenderSensorKind(kind);
  std::unique_ptr<google::protobuf::Message> spec;
  if (kind == "echo") {
    spec = std::make_unique<v1::EchoSounderSpec>(ResolveEchoSounderSpec(spec_path, preset));
  } else if (kind == "sss") {
    spec = std::make_unique<v1::SideScanSpec>(ResolveSideScanSpec(spec_path, truth, preset));
  } else if (kind == "mbes") {
    spec = std::make_unique<v1::MultibeamSpec>(ResolveMultibeamSpec(spec_path, preset));
  } else if (kind == "fls") {
    spec = std::make_unique<v1::ImagingSonarSpec>(ResolveFlsSpec(spec_path, truth, preset));
  } else if (kind == "msis" || kind == "profiler") {
    spec = std::make_unique<v1::ScanningSonarSpec>(ResolveScanningSonarSpec(kind, spec_path, preset));
  } else {
    spec = std::make_unique<v1::CameraSpec>(ResolveCameraSpec(spec_path));
  }
  const std::string extension = std::filesystem::path(out_path).extension().string();
  std::string bytes;
  if (extension == ".pb" || extension == ".binpb") {
    bytes = spec->SerializeAsString();
  } else {
    google::protobuf::util::JsonPrintOptions print;
    print.preserve_proto_field_names = true;
    print.add_whitespace = true;
    (void)google::protobuf::util::MessageToJsonString(*spec, &bytes, print);
  }
  std::ofstream out(out_path, std::ios::binary);
  out << bytes;
  out.close();
  if (!out) throw std::runtime_error("--out " + out_path + ": cannot write");
}

}  // namespace bathyray
