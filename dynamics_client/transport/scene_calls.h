// Unary calls about a whole scene, for the tools that need one outside a run's frame
// stream: uploading its bundle (UploadScene, as a run's stream does on its lanes) and
// asking for its seabed map (DescribeSeabedMap, the browser console's map).
//
// With several servers behind one round_robin channel a call may reach a server that
// lacks the scene (NOT_FOUND): DescribeSeabedMap then uploads it there and asks again,
// 2 x servers + 1 times at most, since consecutive calls go to different servers.
// Thread safety: as the connection's stub (any thread).
#pragma once

#include <vector>

#include <grpcpp/grpcpp.h>

#include "bathyray/v1/render_service.pb.h"
#include "dynamics_client/transport/render_connection.h"

namespace bathyray {

// Sends the chunks (ChunkSceneBundle, proto/scene_upload.h) in order; the server's status.
grpc::Status UploadSceneBundle(RenderConnection& connection,
                               const std::vector<v1::SceneUploadChunk>& chunks,
                               v1::SceneInfo* info);

// The scene's seabed map, uploading the bundle first and again where it is missing.
grpc::Status FetchSeabedMap(RenderConnection& connection,
                            const std::vector<v1::SceneUploadChunk>& chunks,
                            uint32_t max_cells_per_side, v1::SeabedMap* map);

}  // namespace bathyray
