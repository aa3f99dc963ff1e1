#include "dynamics_client/cmd/render_command.h"

#include <google/protobuf/util/json_util.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "dynamics_client/mission/scene_file.h"
#include "dynamics_client/output/camera_log.h"
#include "dynamics_client/cmd/render_spec.h"
#include "dynamics_client/output/sonar_fan_image.h"
#include "dynamics_client/transport/scene_calls.h"
#include "proto/geodesy.h"
#include "proto/number_text.h"
#include "proto/proto_conversions.h"
#include "proto/scene_upload.h"
#include "proto/units.h"

namespace bathyray {
namespace {

std::string StatusText(const std::string& rpc, const grpc::Status& status) {
  return rpc + " failed (status " + std::to_string(status.error_code()) + "): " +
         status.error_message();
}

// A request the service refused for what it asked (a bad field, a scene or frame too
// large for the server's limits) is bad input, exit code 2 (std::invalid_argument);
// anything else is a run-time failure, exit code 1.
void CheckStatus(const std::string& rpc, const grpc::Status& status) {
  if (status.ok()) return;
  switch (status.error_code()) {
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
    case grpc::StatusCode::NOT_FOUND:
    case grpc::StatusCode::OUT_OF_RANGE:
    case grpc::StatusCode::FAILED_PRECONDITION:
      throw std::invalid_argument(StatusText(rpc, status));
    default:
      throw std::runtime_error(StatusText(rpc, status));
  }
}

}  // namespace

namespace {

std::vector<double> ParseSixNumbers(const std::string& text, const char* option, const char* names) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(v)) {
      throw std::invalid_argument(std::string(option) + ": '" + item + "' is not a finite number in '" + text + "'");
    }
    values.push_back(v);
  }
  if (values.size() != 6) {
    throw std::invalid_argument(std::string(option) + " needs 6 values " + names + ", got " +
                                std::to_string(values.size()) + " in '" + text + "'");
  }
  return values;
}

}  // namespace

v1::Pose ParsePoseArgument(const std::string& text) {
  const std::vector<double> values = ParseSixNumbers(text, "--pose", "N,E,D,ROLL,PITCH,YAW (m, deg)");
  return MakePoseProto({values[0], values[1], values[2]},
                       {values[3] * kDegToRad, values[4] * kDegToRad, values[5] * kDegToRad});
}

v1::Pose ParseGeoPoseArgument(const std::string& text, const v1::SceneInfo& info) {
  const std::vector<double> v = ParseSixNumbers(text, "--pose-geo", "LAT,LON,DEPTH,ROLL,PITCH,YAW (deg, m, deg)");
  if (info.crs_wkt().empty() || !info.has_geo_origin()) {
    throw std::invalid_argument("--pose-geo '" + text + "': the scene '" + info.name() +
                                "' is not georeferenced (its terrain has no CRS); give --pose N,E,D,...");
  }
  if (!(std::abs(v[0]) <= 90.0 && std::abs(v[1]) <= 180.0)) {
    throw std::invalid_argument("--pose-geo '" + text + "': latitude " + MessageNumber(v[0]) + " or longitude " +
                                MessageNumber(v[1]) + " outside [-90, 90] x [-180, 180]");
  }
  const LocalTangentFrame frame(info.geo_origin());
  v1::Pose pose = PoseFromGeo(frame, v[0], v[1], v[2], Eigen::Vector3d(v[3], v[4], v[5]) * kDegToRad);
  const v1::Vector3& p = pose.position_m();
  const v1::Vector3& lo = info.bounds_min_ned_m();
  const v1::Vector3& hi = info.bounds_max_ned_m();
  if (!(p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y())) {
    throw std::invalid_argument("--pose-geo '" + text + "': lat/lon lies outside the terrain (at north " +
                                MessageNumber(p.x()) + " m, east " + MessageNumber(p.y()) +
                                " m of its origin; the terrain spans north " + MessageNumber(lo.x()) + " to " +
                                MessageNumber(hi.x()) + " m, east " + MessageNumber(lo.y()) + " to " +
                                MessageNumber(hi.y()) + " m)");
  }
  return pose;
}

namespace {

void WriteJson(const google::protobuf::Message& result, const std::string& path) {
  google::protobuf::util::JsonPrintOptions print;
  print.preserve_proto_field_names = true;
  print.always_print_primitive_fields = true;
  print.add_whitespace = true;
  std::string json;
  (void)google::protobuf::util::MessageToJsonString(result, &json, print);
  std::ofstream out(path);
  out << json;
  if (!out) throw std::runtime_error(path + ": cannot write");
}

template <typename Request>
void FillContext(const std::string& scene_id, const v1::Pose& pose, uint64_t seed,
                 Request* request) {
  request->mutable_context()->set_scene_id(scene_id);
  *request->mutable_context()->mutable_vehicle_pose_ned() = pose;
  request->mutable_context()->set_seed(seed);
}

}  // namespace

namespace {

// Every call carries the farm's token and a deadline.
void PrepareCall(const RenderConnection& connection, grpc::ClientContext* context) {
  connection.PrepareContext(context);
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
}

}  // namespace

void RunRenderCommand(const RenderCommandOptions& given, RenderConnection& connection) {
  RenderCommandOptions options = given;
  std::optional<v1::SensorConfig> preset;
  if (!options.preset.empty()) {
    preset = LoadRenderPreset(options.preset, options.sensor_given ? options.sensor : "");
    options.sensor = RenderSensorOf(*preset);
  }
  const v1::SensorConfig* const preset_spec = preset ? &*preset : nullptr;
  const bool imaging = options.sensor == "fls" || options.sensor == "msis" || options.sensor == "profiler";
  CheckRenderSensorKind(options.sensor);
  if (!imaging && (!options.image_path.empty() || options.ring_spacing_m != 0.0 || options.pings != 1)) {
    throw std::invalid_argument("--image, --rings and --pings apply to --sensor fls, msis and profiler only");
  }
  if (options.sensor == "fls" && options.pings != 1) {
    throw std::invalid_argument("--pings applies to --sensor msis and profiler only");
  }
  if (!(options.ring_spacing_m >= 0.0) || !std::isfinite(options.ring_spacing_m)) {
    throw std::invalid_argument("--rings must be >= 0 metres");
  }
  if (options.pings == 0 || options.pings > 100000) {
    throw std::invalid_argument("--pings must be in 1 .. 100000, got " + std::to_string(options.pings));
  }
  if (!options.image_path.empty() &&
      std::filesystem::path(options.image_path).extension().string() != ".png") {
    throw std::invalid_argument("--image " + options.image_path + ": the picture is written as .png");
  }
  if (options.sensor != "camera" && (!options.depth_path.empty() || !options.mask_path.empty())) {
    throw std::invalid_argument("--depth and --mask apply to --sensor camera only");
  }
  v1::ImageEncoding encoding = v1::IMAGE_ENCODING_PNG;
  if (options.sensor == "camera") {
    std::string ext = std::filesystem::path(options.out_path).extension().string();
    for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (ext == ".jpg" || ext == ".jpeg") {
      encoding = v1::IMAGE_ENCODING_JPEG;
    } else if (ext != ".png") {
      throw std::invalid_argument("--out " + options.out_path +
                                  ": a camera frame is written as .png or .jpg/.jpeg");
    }
    const std::string depth_ext = std::filesystem::path(options.depth_path).extension().string();
    if (!options.depth_path.empty() && depth_ext != ".png" && depth_ext != ".tiff" &&
        depth_ext != ".tif") {
      throw std::invalid_argument("--depth " + options.depth_path +
                                  ": the extension must be .png (16-bit mm) or .tiff/.tif (float32 m)");
    }
    if (!options.mask_path.empty() &&
        std::filesystem::path(options.mask_path).extension().string() != ".png") {
      throw std::invalid_argument("--mask " + options.mask_path + ": the mask is written as .png");
    }
  }
  if (options.pose.empty() == options.pose_geo.empty()) {
    throw std::invalid_argument("render needs exactly one of --pose N,E,D,ROLL,PITCH,YAW and --pose-geo "
                                "LAT,LON,DEPTH,ROLL,PITCH,YAW");
  }
  v1::Pose pose;
  if (!options.pose.empty()) pose = ParsePoseArgument(options.pose);

  // The scene goes as a bundle of 1 MiB chunks (UploadScene), as runs send it: a server
  // takes only small messages whole.
  const std::vector<v1::SceneUploadChunk> bundle = [&] {
    const v1::SceneDescription scene = LoadSceneFile(options.scene_path);
    return ChunkSceneBundle(scene, ComputeSceneId(scene));
  }();
  v1::SceneInfo info;
  const auto load_scene = [&] { CheckStatus("UploadScene", UploadSceneBundle(connection, bundle, &info)); };
  load_scene();
  for (const std::string& warning : info.warnings()) std::cerr << "warning: " << warning << "\n";
  if (!options.pose_geo.empty()) pose = ParseGeoPoseArgument(options.pose_geo, info);
  // With several servers, round_robin may send the frame to one that lacks the scene
  // (NOT_FOUND): load it there too and ask again; consecutive calls go to different
  // servers, so 2 x servers + 1 attempts reach one that holds it.
  const auto call = [&](auto&& rpc) {
    const size_t attempts = 2 * connection.server_count() + 1;
    for (size_t attempt = 1;; ++attempt) {
      grpc::ClientContext context;
      PrepareCall(connection, &context);
      const grpc::Status status = rpc(&context);
      if (status.error_code() != grpc::StatusCode::NOT_FOUND || attempt >= attempts) {
        return status;
      }
      load_scene();
    }
  };
  if (options.sensor == "echo") {
    v1::EchoSounderRequest request;
    FillContext(info.scene_id(), pose, options.seed, &request);
    *request.mutable_spec() = ResolveEchoSounderSpec(options.spec_path, preset_spec);
    v1::EchoSounderResult result;
    const grpc::Status status = call([&](grpc::ClientContext* context) {
      return connection.stub().RenderEchoSounder(context, request, &result);
    });
    CheckStatus("RenderEchoSounder", status);
    WriteJson(result, options.out_path);
  } else if (options.sensor == "sss") {
    v1::SideScanRequest request;
    FillContext(info.scene_id(), pose, options.seed, &request);
    *request.mutable_spec() = ResolveSideScanSpec(options.spec_path, options.truth, preset_spec);
    v1::SideScanResult result;
    const grpc::Status status = call([&](grpc::ClientContext* context) {
      return connection.stub().RenderSideScan(context, request, &result);
    });
    CheckStatus("RenderSideScan", status);
    WriteJson(result, options.out_path);
  } else if (options.sensor == "camera") {
    v1::CameraRequest request;
    FillContext(info.scene_id(), pose, options.seed, &request);
    *request.mutable_spec() = ResolveCameraSpec(options.spec_path);
    request.mutable_spec()->set_encoding(encoding);
    if (!options.depth_path.empty()) request.mutable_spec()->set_want_depth(true);
    if (!options.mask_path.empty()) request.mutable_spec()->set_want_mask(true);
    v1::CameraResult result;
    const grpc::Status status = call([&](grpc::ClientContext* context) {
      return connection.stub().RenderCamera(context, request, &result);
    });
    CheckStatus("RenderCamera", status);
    WriteImageBytes(result.image(), options.out_path);
    if (!options.depth_path.empty()) {
      WriteDepthImage(result.depth(), result.width_px(), result.height_px(), options.depth_path);
    }
    if (!options.mask_path.empty()) {
      WriteMaskImage(result.mask(), result.width_px(), result.height_px(), options.mask_path);
    }
  } else if (options.sensor == "fls") {
    v1::ImagingSonarRequest request;
    FillContext(info.scene_id(), pose, options.seed, &request);
    *request.mutable_spec() = ResolveFlsSpec(options.spec_path, options.truth, preset_spec);
    v1::ImagingSonarResult result;
    const grpc::Status status = call([&](grpc::ClientContext* context) {
      return connection.stub().RenderFls(context, request, &result);
    });
    CheckStatus("RenderFls", status);
    WriteJson(result, options.out_path);
    if (!options.image_path.empty()) {
      WriteFanPng(DrawFan(FanImageOf(result), FanStyleOf(request.spec().signal(), options.ring_spacing_m)),
                  options.image_path);
    }
  } else if (imaging) {
    v1::ScanningSonarRequest request;
    FillContext(info.scene_id(), pose, options.seed, &request);
    *request.mutable_spec() = ResolveScanningSonarSpec(options.sensor, options.spec_path, preset_spec);
    std::ofstream out(options.out_path);
    if (!out) throw std::runtime_error(options.out_path + ": cannot write");
    google::protobuf::util::JsonPrintOptions print;
    print.preserve_proto_field_names = true;
    print.always_print_primitive_fields = true;
    std::optional<ScanImage> scan;
    std::string line;
    for (uint32_t ping = 0; ping < options.pings; ++ping) {
      request.set_ping_index(ping);
      v1::ScanningSonarResult result;
      const grpc::Status status = call([&](grpc::ClientContext* context) {
        return connection.stub().RenderScanningSonar(context, request, &result);
      });
      CheckStatus("RenderScanningSonar", status);
      line.clear();
      (void)google::protobuf::util::MessageToJsonString(result, &line, print);
      out << line << '\n';
      if (!scan) {
        scan.emplace(request.spec().sector_start_rad(), request.spec().step_angle_rad(),
                     result.bin_count(), result.bin_size_m());
      }
      scan->AddPing(result.head_angle_rad(),
                    std::span<const float>(result.echo_db().data(), result.echo_db_size()));
    }
    out.close();
    if (!out) throw std::runtime_error(options.out_path + ": write failed");
    if (!options.image_path.empty()) {
      WriteFanPng(DrawScan(scan->View(), FanStyleOf(request.spec().signal(), options.ring_spacing_m)),
                  options.image_path);
    }
  } else {
    v1::MultibeamRequest request;
    FillContext(info.scene_id(), pose, options.seed, &request);
    *request.mutable_spec() = ResolveMultibeamSpec(options.spec_path, preset_spec);
    v1::MultibeamResult result;
    const grpc::Status status = call([&](grpc::ClientContext* context) {
      return connection.stub().RenderMultibeam(context, request, &result);
    });
    CheckStatus("RenderMultibeam", status);
    WriteJson(result, options.out_path);
  }
}

}  // namespace bathyray
