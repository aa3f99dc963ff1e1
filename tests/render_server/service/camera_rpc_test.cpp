// The camera through the service: unary and stream give the same bytes, PNG/JPEG decode
// to the requested size, validation names the field, the pixel limit gives
// RESOURCE_EXHAUSTED, the message-size limit fits the largest frame, broken shaders
// stop the server at start-up.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "proto/proto_conversions.h"
#include "render_server/camera/shader_program.h"
#include "render_server/service/render_server_runner.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

using ::testing::HasSubstr;

class CameraRpcTest : public ::testing::Test {
 protected:
  void StartServer(const RenderServerOptions& options) {
    server_ = std::make_unique<RenderServer>(options);
    stub_ = v1::RenderService::NewStub(server_->InProcessChannel());
    v1::LoadSceneRequest load;
    *load.mutable_scene() = testing::FlatSceneWithBox(30.0, 200.0, 200.0, 2.0, 2.0, 1.0);
    grpc::ClientContext context;
    ASSERT_TRUE(stub_->LoadScene(&context, load, &scene_).ok());
  }
  void SetUp() override {
    RenderServerOptions options;
    options.limits.max_camera_pixels = 1024 * 1024;
    options.limits.max_message_bytes = 1 << 20;  // raised to fit the largest frame
    StartServer(options);
  }

  v1::CameraRequest Request(uint32_t width = 128, uint32_t height = 96) const {
    v1::CameraRequest r;
    r.mutable_context()->set_scene_id(scene_.scene_id());
    *r.mutable_context()->mutable_vehicle_pose_ned() =
        MakePoseProto({195.0, 200.0, 27.0}, RollPitchYaw{0.0, -0.4, 0.0});
    r.mutable_context()->set_seed(5);
    r.mutable_context()->set_t_s(1.5);
    v1::CameraSpec* s = r.mutable_spec();
    // Optical z forward (body x), x starboard (body y), y down (body z).
    Eigen::Matrix3d R_BC;
    R_BC << 0, 0, 1, 1, 0, 0, 0, 1, 0;
    ToProto(MakeTransform(Eigen::Vector3d::Zero(), Eigen::Quaterniond(R_BC)), s->mutable_mount_body());
    s->set_width_px(width);
    s->set_height_px(height);
    s->set_horizontal_fov_deg(70.0);
    s->set_near_m(0.1);
    s->set_far_m(100.0);
    s->set_water_type("II");
    s->set_want_depth(true);
    s->set_want_mask(true);
    s->mutable_noise()->set_gaussian_stddev_dn(2.0);
    return r;
  }

  grpc::Status Render(const v1::CameraRequest& request, v1::CameraResult* result) {
    grpc::ClientContext context;
    return stub_->RenderCamera(&context, request, result);
  }

  std::unique_ptr<RenderServer> server_;
  std::unique_ptr<v1::RenderService::Stub> stub_;
  v1::SceneInfo scene_;
};

TEST_F(CameraRpcTest, PngFrameDecodesWithDepthAndMask) {
  v1::CameraResult result;
  ASSERT_TRUE(Render(Request(), &result).ok());
  EXPECT_EQ(result.encoding(), v1::IMAGE_ENCODING_PNG);
  EXPECT_EQ(result.t_s(), 1.5);
  const cv::Mat image = cv::imdecode(
      std::vector<uint8_t>(result.image().begin(), result.image().end()), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 128);
  EXPECT_EQ(image.rows, 96);
  EXPECT_EQ(image.channels(), 3);
  EXPECT_EQ(result.depth().size(), 128u * 96u * 4u);
  EXPECT_EQ(result.mask().size(), 128u * 96u * 2u);
  EXPECT_FALSE(result.has_timing());
}

TEST_F(CameraRpcTest, RawAndJpegEncodings) {
  v1::CameraRequest request = Request();
  request.mutable_spec()->set_encoding(v1::IMAGE_ENCODING_RAW);
  v1::CameraResult raw;
  ASSERT_TRUE(Render(request, &raw).ok());
  EXPECT_EQ(raw.image().size(), 128u * 96u * 3u);
  request.mutable_spec()->set_encoding(v1::IMAGE_ENCODING_JPEG);
  request.mutable_spec()->set_jpeg_quality(95);
  v1::CameraResult jpeg;
  ASSERT_TRUE(Render(request, &jpeg).ok());
  EXPECT_EQ(jpeg.encoding(), v1::IMAGE_ENCODING_JPEG);
  const cv::Mat decoded = cv::imdecode(
      std::vector<uint8_t>(jpeg.image().begin(), jpeg.image().end()), cv::IMREAD_COLOR);
  ASSERT_EQ(decoded.cols, 128);
  // JPEG q95 stays within a few DN of the raw frame on average (BGR vs RGB order).
  double diff = 0;
  for (int v = 0; v < 96; ++v) {
    for (int u = 0; u < 128; ++u) {
      const cv::Vec3b bgr = decoded.at<cv::Vec3b>(v, u);
      for (int ch = 0; ch < 3; ++ch) {
        diff += std::abs(bgr[2 - ch] - static_cast<uint8_t>(raw.image()[3 * (v * 128 + u) + ch]));
      }
    }
  }
  EXPECT_LT(diff / (128 * 96 * 3), 4.0);
}

TEST_F(CameraRpcTest, StreamEqualsUnaryAndFailsAlone) {
  v1::CameraResult unary;
  ASSERT_TRUE(Render(Request(), &unary).ok());
  grpc::ClientContext context;
  auto stream = stub_->RenderStream(&context);
  v1::RenderRequest good;
  good.set_sequence(1);
  *good.mutable_camera() = Request();
  v1::RenderRequest bad = good;
  bad.set_sequence(2);
  bad.mutable_camera()->mutable_spec()->set_water_type("XI");
  // One at a time: a frame is large, and an unread result holds back the next write.
  std::map<uint64_t, v1::RenderResult> results;
  v1::RenderResult r;
  for (const v1::RenderRequest* request : {&good, &bad}) {
    ASSERT_TRUE(stream->Write(*request));
    ASSERT_TRUE(stream->Read(&r));
    results[r.sequence()] = r;
  }
  stream->WritesDone();
  EXPECT_FALSE(stream->Read(&r));
  ASSERT_TRUE(stream->Finish().ok());
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[1].status_code(), 0);
  EXPECT_EQ(results[1].camera().SerializeAsString(), unary.SerializeAsString());
  EXPECT_EQ(results[2].status_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(results[2].status_message(), HasSubstr("camera.spec.water_type"));
}

TEST_F(CameraRpcTest, PixelLimitIsResourceExhausted) {
  v1::CameraResult result;
  const grpc::Status status = Render(Request(2048, 1024), &result);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(), HasSubstr("spec.width_px"));
  EXPECT_THAT(status.error_message(), HasSubstr("2097152"));
}

TEST_F(CameraRpcTest, LargestAllowedFrameFitsTheMessageLimit) {
  // 1024 x 1024 raw RGB + depth + mask = 9 MiB, far above the 1 MiB configured.
  v1::CameraRequest request = Request(1024, 1024);
  request.mutable_spec()->set_encoding(v1::IMAGE_ENCODING_RAW);
  v1::CameraResult result;
  const grpc::Status status = Render(request, &result);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(result.image().size(), 1024u * 1024u * 3u);
  EXPECT_EQ(result.depth().size(), 1024u * 1024u * 4u);
}

TEST_F(CameraRpcTest, BadFieldsAreNamed) {
  struct Case {
    std::function<void(v1::CameraRequest*)> mutate;
    const char* field;
  };
  const Case cases[] = {
      {[](v1::CameraRequest* r) { r->mutable_spec()->clear_mount_body(); }, "spec.mount_body"},
      {[](v1::CameraRequest* r) { r->mutable_spec()->set_width_px(0); }, "spec.width_px"},
      {[](v1::CameraRequest* r) { r->mutable_spec()->set_horizontal_fov_deg(180); }, "spec.horizontal_fov_deg"},
      {[](v1::CameraRequest* r) { r->mutable_spec()->set_fx_px(-3); }, "spec.fx_px"},
      {[](v1::CameraRequest* r) { r->mutable_spec()->set_far_m(0.05); }, "spec.far_m"},
      {[](v1::CameraRequest* r) { r->mutable_spec()->set_near_m(0); }, "spec.near_m"},
      {[](v1::CameraRequest* r) { r->mutable_spec()->set_water_type("IV"); }, "spec.water_type"},
      {[](v1::CameraRequest* r) { r->mutable_spec()->add_lamps()->set_intensity(1); }, "spec.lamps[0].direction_body"},
      {[](v1::CameraRequest* r) { r->mutable_spec()->mutable_noise()->set_salt_pepper_fraction(1.0); },
       "spec.noise.salt_pepper_fraction"},
      {[](v1::CameraRequest* r) { r->mutable_spec()->set_jpeg_quality(101); }, "spec.jpeg_quality"},
      {[](v1::CameraRequest* r) { r->mutable_spec()->mutable_distortion()->set_k1(NAN); }, "spec.distortion.k1"},
      {[](v1::CameraRequest* r) { r->mutable_context()->clear_vehicle_pose_ned(); }, "context.vehicle_pose_ned"},
  };
  for (const Case& c : cases) {
    v1::CameraRequest request = Request();
    c.mutate(&request);
    v1::CameraResult result;
    const grpc::Status status = Render(request, &result);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.field;
    EXPECT_THAT(status.error_message(), HasSubstr(c.field));
  }
}

TEST_F(CameraRpcTest, UnknownSceneIsNotFound) {
  v1::CameraRequest request = Request();
  request.mutable_context()->set_scene_id("feed");
  v1::CameraResult result;
  EXPECT_EQ(Render(request, &result).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(CameraRpcTest, TimingOnlyWhenAsked) {
  v1::CameraRequest request = Request();
  request.mutable_spec()->set_want_timing(true);
  v1::CameraResult result;
  ASSERT_TRUE(Render(request, &result).ok());
  ASSERT_TRUE(result.has_timing());
  EXPECT_GT(result.timing().render_s(), 0.0);
  EXPECT_GT(result.timing().tiles_drawn(), 0u);
  EXPECT_LE(result.timing().tiles_drawn(), result.timing().tiles_total());
}

TEST(CameraServerStartTest, BrokenShaderStopsStartUp) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("bathyray_rpc_shaders_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::copy(DefaultShadersDir(), dir);
  std::ofstream(dir / "water.vert", std::ios::app) << "this is not glsl\n";
  RenderServerOptions options;
  options.camera.shaders_dir = dir;
  try {
    RenderServer server(options);
    FAIL() << "the server started with a broken shader";
  } catch (const ShaderError& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir / "water.vert").string() + ":"));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace bathyray
