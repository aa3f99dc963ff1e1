// Side-scan and multibeam through the service: validation names the field, limits give
// RESOURCE_EXHAUSTED, the stream carries all sensors and equals the unary answers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <thread>

#include "proto/proto_conversions.h"
#include "render_server/service/render_server_runner.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

using ::testing::HasSubstr;

class SonarRpcTest : public ::testing::Test {
 protected:
  void SetUp() override {
    RenderServerOptions options;
    options.limits.max_rays_per_request = 200000;
    options.limits.max_beams = 1024;
    server_ = std::make_unique<RenderServer>(options);
    stub_ = v1::RenderService::NewStub(server_->InProcessChannel());
    v1::LoadSceneRequest load;
    *load.mutable_scene() = testing::FlatScene(30.0);
    grpc::ClientContext context;
    ASSERT_TRUE(stub_->LoadScene(&context, load, &scene_).ok());
  }

  void Context(v1::FrameContext* context, uint64_t seed) const {
    context->set_scene_id(scene_.scene_id());
    *context->mutable_vehicle_pose_ned() = MakePoseProto({200.0, 200.0, 10.0}, RollPitchYaw{});
    context->set_seed(seed);
  }

  static void Signal(v1::SonarSignalSpec* signal) {
    signal->set_frequency_hz(300e3);
    signal->set_source_level_db(210.0);
    signal->set_noise_floor_db(40.0);
    signal->set_speckle(true);
    signal->set_quantisation_min_db(40.0);
    signal->set_quantisation_max_db(200.0);
  }

  v1::SideScanRequest SideScan(uint64_t seed = 1) const {
    v1::SideScanRequest r;
    Context(r.mutable_context(), seed);
    v1::SideScanSpec* s = r.mutable_spec();
    s->mutable_port()->set_depression_angle_rad(0.3);
    s->mutable_starboard()->set_depression_angle_rad(0.3);
    s->set_max_range_m(50.0);
    s->set_samples_per_channel(500);
    s->mutable_along_track()->set_beamwidth_rad(0.02);
    s->mutable_across_track()->set_beamwidth_rad(0.8);
    Signal(s->mutable_signal());
    return r;
  }

  v1::MultibeamRequest Multibeam(uint64_t seed = 1) const {
    v1::MultibeamRequest r;
    Context(r.mutable_context(), seed);
    v1::MultibeamSpec* s = r.mutable_spec();
    *s->mutable_mount_body() = MakePoseProto(Eigen::Vector3d::Zero(), {0.0, -M_PI / 2, 0.0});
    s->set_beam_count(64);
    s->set_swath_angle_rad(2.0);
    s->mutable_along_track()->set_beamwidth_rad(0.02);
    s->mutable_across_track()->set_beamwidth_rad(0.02);
    s->set_max_range_m(80.0);
    s->set_range_resolution_m(0.1);
    Signal(s->mutable_signal());
    return r;
  }

  grpc::Status Render(const v1::SideScanRequest& r, v1::SideScanResult* out) {
    grpc::ClientContext context;
    return stub_->RenderSideScan(&context, r, out);
  }
  grpc::Status Render(const v1::MultibeamRequest& r, v1::MultibeamResult* out) {
    grpc::ClientContext context;
    return stub_->RenderMultibeam(&context, r, out);
  }

  std::unique_ptr<RenderServer> server_;
  std::unique_ptr<v1::RenderService::Stub> stub_;
  v1::SceneInfo scene_;
};

TEST_F(SonarRpcTest, ValidRequestsRender) {
  v1::SideScanResult sss;
  ASSERT_TRUE(Render(SideScan(), &sss).ok());
  EXPECT_EQ(sss.port_size(), 500);
  v1::MultibeamResult mbes;
  ASSERT_TRUE(Render(Multibeam(), &mbes).ok());
  EXPECT_EQ(mbes.beams_size(), 64);
}

TEST_F(SonarRpcTest, BadSideScanFieldsAreNamed) {
  struct Case {
    void (*mutate)(v1::SideScanRequest*);
    grpc::StatusCode code;
    const char* field;
  };
  const Case cases[] = {
      {[](v1::SideScanRequest* r) { r->mutable_spec()->mutable_signal()->set_frequency_hz(5.0); },
       grpc::StatusCode::INVALID_ARGUMENT, "spec.signal.frequency_hz"},
      {[](v1::SideScanRequest* r) { r->mutable_spec()->mutable_signal()->set_tvg("50log"); },
       grpc::StatusCode::INVALID_ARGUMENT, "spec.signal.tvg"},
      {[](v1::SideScanRequest* r) { r->mutable_spec()->mutable_across_track()->set_beamwidth_rad(0); },
       grpc::StatusCode::INVALID_ARGUMENT, "spec.across_track.beamwidth_rad"},
      {[](v1::SideScanRequest* r) { r->mutable_spec()->mutable_port()->set_depression_angle_rad(2); },
       grpc::StatusCode::INVALID_ARGUMENT, "spec.port.depression_angle_rad"},
      {[](v1::SideScanRequest* r) {
         r->mutable_spec()->mutable_signal()->mutable_water()->set_temperature_c(80);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "spec.signal.water.temperature_c"},
      {[](v1::SideScanRequest* r) {
         auto* w = r->mutable_spec()->mutable_signal()->mutable_water();
         auto* a = w->add_sound_speed_profile();
         a->set_depth_m(10);
         a->set_speed_mps(1500);
         auto* b = w->add_sound_speed_profile();
         b->set_depth_m(5);
         b->set_speed_mps(1500);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "spec.signal.water.sound_speed_profile"},
      {[](v1::SideScanRequest* r) { r->mutable_spec()->set_samples_per_channel(10000000); },
       grpc::StatusCode::RESOURCE_EXHAUSTED, "spec.samples_per_channel"},
      {[](v1::SideScanRequest* r) { r->mutable_spec()->set_rays_per_sample(5000); },
       grpc::StatusCode::RESOURCE_EXHAUSTED, "spec.rays_per_sample"},
      {[](v1::SideScanRequest* r) {
         r->mutable_context()->mutable_vehicle_pose_ned()->mutable_orientation()->set_w(0.2);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "context.vehicle_pose_ned.orientation"},
  };
  for (const Case& c : cases) {
    v1::SideScanRequest r = SideScan();
    c.mutate(&r);
    v1::SideScanResult result;
    const grpc::Status status = Render(r, &result);
    EXPECT_EQ(status.error_code(), c.code) << c.field << ": " << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(c.field));
  }
  v1::SideScanResult ok;
  EXPECT_TRUE(Render(SideScan(), &ok).ok());
}

TEST_F(SonarRpcTest, BadMultibeamFieldsAreNamed) {
  struct Case {
    void (*mutate)(v1::MultibeamRequest*);
    grpc::StatusCode code;
    const char* field;
  };
  const Case cases[] = {
      {[](v1::MultibeamRequest* r) { r->mutable_spec()->set_beam_count(0); },
       grpc::StatusCode::INVALID_ARGUMENT, "spec.beam_count"},
      {[](v1::MultibeamRequest* r) { r->mutable_spec()->set_beam_count(5000); },
       grpc::StatusCode::RESOURCE_EXHAUSTED, "spec.beam_count"},
      {[](v1::MultibeamRequest* r) { r->mutable_spec()->set_rays_per_beam(100000); },
       grpc::StatusCode::RESOURCE_EXHAUSTED, "spec.rays_per_beam"},
      // A number the schema does not name (proto3 enums keep unknown numbers).
      {[](v1::MultibeamRequest* r) { r->mutable_spec()->set_spacing(static_cast<v1::MultibeamSpec::Spacing>(7)); },
       grpc::StatusCode::INVALID_ARGUMENT, "spec.spacing must be equiangular or equidistant, got 7"},
      {[](v1::MultibeamRequest* r) {
         r->mutable_spec()->set_spacing(v1::MultibeamSpec::equidistant);
         r->mutable_spec()->set_swath_angle_rad(3.05);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "spec.swath_angle_rad must be < 3 rad for equidistant spacing"},
      {[](v1::MultibeamRequest* r) { r->mutable_spec()->set_swath_angle_rad(4.0); },
       grpc::StatusCode::INVALID_ARGUMENT, "spec.swath_angle_rad"},
      {[](v1::MultibeamRequest* r) { r->mutable_spec()->set_range_resolution_m(1e-7); },
       grpc::StatusCode::RESOURCE_EXHAUSTED, "spec.range_resolution_m"},
      {[](v1::MultibeamRequest* r) {
         r->mutable_spec()->mutable_along_track()->set_shape(static_cast<v1::BeamPatternSpec::Shape>(2));
       },
       grpc::StatusCode::INVALID_ARGUMENT, "spec.along_track.shape must be gaussian or sinc, got 2"},
      {[](v1::MultibeamRequest* r) { r->mutable_spec()->clear_mount_body(); },
       grpc::StatusCode::INVALID_ARGUMENT, "spec.mount_body"},
  };
  for (const Case& c : cases) {
    v1::MultibeamRequest r = Multibeam();
    c.mutate(&r);
    v1::MultibeamResult result;
    const grpc::Status status = Render(r, &result);
    EXPECT_EQ(status.error_code(), c.code) << c.field << ": " << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(c.field));
  }
}

// Batched (stream) equals single (unary) for every sensor kind.
TEST_F(SonarRpcTest, StreamCarriesEverySensorAndEqualsUnary) {
  grpc::ClientContext context;
  auto stream = stub_->RenderStream(&context);
  std::map<uint64_t, v1::RenderResult> results;
  std::thread reader([&] {
    v1::RenderResult result;
    while (stream->Read(&result)) results[result.sequence()] = result;
  });
  for (uint64_t i = 0; i < 6; ++i) {
    v1::RenderRequest request;
    request.set_sequence(i);
    if (i % 2 == 0) {
      *request.mutable_side_scan() = SideScan(i);
    } else {
      *request.mutable_multibeam() = Multibeam(i);
    }
    ASSERT_TRUE(stream->Write(request));
  }
  stream->WritesDone();
  reader.join();
  ASSERT_TRUE(stream->Finish().ok());
  ASSERT_EQ(results.size(), 6u);
  for (uint64_t i = 0; i < 6; ++i) {
    ASSERT_EQ(results[i].status_code(), 0) << results[i].status_message();
    if (i % 2 == 0) {
      v1::SideScanResult single;
      ASSERT_TRUE(Render(SideScan(i), &single).ok());
      EXPECT_EQ(results[i].side_scan().SerializeAsString(), single.SerializeAsString());
    } else {
      v1::MultibeamResult single;
      ASSERT_TRUE(Render(Multibeam(i), &single).ok());
      EXPECT_EQ(results[i].multibeam().SerializeAsString(), single.SerializeAsString());
    }
  }
}

}  // namespace
}  // namespace bathyray
