#include "dynamics_client/transport/scene_calls.h"

#include <chrono>
#include <memory>
#include <stdexcept>

namespace bathyray {
namespace {

void PrepareCall(const RenderConnection& connection, grpc::ClientContext* context) {
  connection.PrepareContext(context);
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
}

}  // namespace

grpc::Status UploadSceneBundle(RenderConnection& connection,
                               const std::vector<v1::SceneUploadChunk>& chunks,
                               v1::SceneInfo* info) {
  grpc::ClientContext context;
  PrepareCall(connection, &context);
  std::unique_ptr<grpc::ClientWriter<v1::SceneUploadChunk>> writer =
      connection.stub().UploadScene(&context, info);
  for (const v1::SceneUploadChunk& chunk : chunks) {
    if (!writer->Write(chunk)) break;  // the server answered early: Finish says why
  }
  writer->WritesDone();
  return writer->Finish();
}

grpc::Status FetchSeabedMap(RenderConnection& connection,
                            const std::vector<v1::SceneUploadChunk>& chunks,
                            uint32_t max_cells_per_side, v1::SeabedMap* map) {
  if (chunks.empty()) throw std::invalid_argument("FetchSeabedMap: the scene bundle is empty");
  v1::SceneInfo info;
  grpc::Status status = UploadSceneBundle(connection, chunks, &info);
  if (!status.ok()) return status;
  v1::SeabedMapRequest request;
  request.set_scene_id(chunks.front().scene_id());
  request.set_max_cells_per_side(max_cells_per_side);
  const size_t attempts = 2 * connection.server_count() + 1;
  for (size_t attempt = 1;; ++attempt) {
    grpc::ClientContext context;
    PrepareCall(connection, &context);
    map->Clear();
    status = connection.stub().DescribeSeabedMap(&context, request, map);
    if (status.error_code() != grpc::StatusCode::NOT_FOUND || attempt == attempts) return status;
    status = UploadSceneBundle(connection, chunks, &info);
    if (!status.ok()) return status;
  }
}

}  // namespace bathyray
