#include "render_server/service/sensor_traits.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include <google/protobuf/descriptor.h>

#include "render_server/service/server_metrics.h"

namespace bathyray {
namespace {

// Each kind's name is the field of RenderRequest's and RenderResult's sensor oneof whose
// case it claims and a metrics label; its rpc takes its Request and returns its Result;
// its accessors reach that field.
template <typename Sensor>
void ExpectConsistent() {
  SCOPED_TRACE(std::string(Sensor::kName));
  const google::protobuf::FieldDescriptor* request_field =
      v1::RenderRequest::descriptor()->FindFieldByNumber(Sensor::kCase);
  ASSERT_NE(request_field, nullptr);
  EXPECT_EQ(request_field->name(), Sensor::kName);
  ASSERT_NE(request_field->containing_oneof(), nullptr);
  EXPECT_EQ(request_field->containing_oneof()->name(), "sensor");
  const google::protobuf::FieldDescriptor* result_field =
      v1::RenderResult::descriptor()->FindFieldByName(std::string(Sensor::kName));
  ASSERT_NE(result_field, nullptr);
  ASSERT_NE(result_field->containing_oneof(), nullptr);
  EXPECT_EQ(result_field->containing_oneof()->name(), "sensor");
  EXPECT_TRUE(ServerMetrics::IsKnownSensor(Sensor::kName));
  const google::protobuf::ServiceDescriptor* service =
      v1::RenderRequest::descriptor()->file()->FindServiceByName("RenderService");
  ASSERT_NE(service, nullptr);
  const google::protobuf::MethodDescriptor* rpc = service->FindMethodByName(Sensor::kRpc);
  ASSERT_NE(rpc, nullptr);
  EXPECT_EQ(rpc->input_type(), Sensor::Request::descriptor());
  EXPECT_EQ(rpc->output_type(), Sensor::Result::descriptor());
  EXPECT_EQ(request_field->message_type(), Sensor::Request::descriptor());
  EXPECT_EQ(result_field->message_type(), Sensor::Result::descriptor());

  v1::RenderRequest set;
  set.GetReflection()->MutableMessage(&set, request_field);
  EXPECT_EQ(set.sensor_case(), Sensor::kCase);
  EXPECT_EQ(&Sensor::Of(set), &set.GetReflection()->GetMessage(set, request_field));

  v1::RenderResult result;
  typename Sensor::Result* mutable_result = Sensor::MutableOf(&result);
  ASSERT_TRUE(result.GetReflection()->HasField(result, result_field));
  EXPECT_EQ(&Sensor::Of(result), mutable_result);
  EXPECT_EQ(&Sensor::Of(result), &result.GetReflection()->GetMessage(result, result_field));
}

TEST(SensorTraitsTest, NamesCasesAndAccessorsAgreeWithTheProto) {
  ExpectConsistent<EchoSounderSensor>();
  ExpectConsistent<SideScanSensor>();
  ExpectConsistent<MultibeamSensor>();
  ExpectConsistent<CameraSensor>();
}

TEST(SensorTraitsTest, VisitSensorCallsExactlyTheKindSetAndCoversTheOneof) {
  std::set<std::string> visited;
  for (int i = 0; i < v1::RenderRequest::descriptor()->oneof_decl_count(); ++i) {
    const google::protobuf::OneofDescriptor* oneof = v1::RenderRequest::descriptor()->oneof_decl(i);
    if (oneof->name() != "sensor") continue;
    for (int f = 0; f < oneof->field_count(); ++f) {
      const auto sensor = static_cast<v1::RenderRequest::SensorCase>(oneof->field(f)->number());
      int calls = 0;
      std::string name;
      EXPECT_TRUE(VisitSensor(sensor, [&](auto kind) {
        ++calls;
        name = decltype(kind)::kName;
      }));
      EXPECT_EQ(calls, 1);
      EXPECT_EQ(name, oneof->field(f)->name());
      visited.insert(name);
    }
  }
  EXPECT_EQ(visited.size(), 6u);
  int calls = 0;
  EXPECT_FALSE(VisitSensor(v1::RenderRequest::SENSOR_NOT_SET, [&](auto) { ++calls; }));
  EXPECT_EQ(calls, 0);
}

TEST(SensorTraitsTest, RaysTracedIsTheResultsCountAndZeroForTheCamera) {
  v1::EchoSounderResult echo;
  echo.set_rays_traced(7);
  EXPECT_EQ(EchoSounderSensor::RaysTraced(echo), 7u);
  v1::SideScanResult side_scan;
  side_scan.set_rays_traced(8);
  EXPECT_EQ(SideScanSensor::RaysTraced(side_scan), 8u);
  v1::MultibeamResult multibeam;
  multibeam.set_rays_traced(9);
  EXPECT_EQ(MultibeamSensor::RaysTraced(multibeam), 9u);
  EXPECT_EQ(CameraSensor::RaysTraced(v1::CameraResult()), 0u);
}

TEST(SensorTraitsTest, FieldPathJoinsWithADotOnlyUnderAField) {
  EXPECT_EQ(FieldPath("", "spec"), "spec");
  EXPECT_EQ(FieldPath("camera", "spec.distortion: x"), "camera.spec.distortion: x");
}

}  // namespace
}  // namespace bathyray
