// A scene on its way to a render service: its content id and its upload bundle. A
// bundle is the SceneDescription with every file's bytes inline, serialized and cut into
// SceneUploadChunk slices (render_service.proto) so a client can bring its scene to a farm
// node that lacks it; the server assembles them (render_server/scene/scene_bundle.h) and
// recomputes the id from the content.
//
// A bundle names no server-side files: every SceneFile carries its content (and a .png
// heightmap its sidecar_content), so the id the server computes is the client's.
// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "bathyray/v1/render_service.pb.h"
#include "bathyray/v1/scene.pb.h"

namespace bathyray {

// Largest MaterialMap.materials list accepted (the class codes are stored as int16).
inline constexpr int kMaxMaterialClasses = 256;

// True when the terrain is read with GDAL: every extension but .png, .xyz and .csv, and
// an .asc only when bounds, overview_level, crs or geo_origin is set (so .asc scenes
// without them keep their reader and their ids).
bool ReadsTerrainWithGdal(const v1::Terrain& terrain);

// "" or a message naming the field: terrain given, object ids >= 1 and unique, poses
// finite with unit quaternions, scale >= 0, every file with content; a material map
// (when set) is a .asc file without sidecar and its materials are 1 to 256 names of
// mud, sand, gravel, rock. The map's cells are checked by BuildScene, which parses it.
// bounds, overview_level, crs and geo_origin only for a terrain GDAL reads; bounds finite
// with min < max, geo_origin within [-90, 90] x [-180, 180]. Whether crs names a CRS is
// checked by the reader (PROJ).
std::string ValidateSceneDescription(const v1::SceneDescription& scene);

// SHA-256 over the canonical content (file extensions and bytes, placement numbers,
// object ids, poses, scales, materials; not the scene name). Needs resolved files.
// A material map adds its file and material names, and bounds, overview_level, crs and
// geo_origin are added when set; scenes without them keep their ids.
std::string ComputeSceneId(const v1::SceneDescription& scene);

// True when id is 64 lower-case hex characters (a SHA-256 scene id).
bool IsSceneId(const std::string& id);

// "" or a message naming the first SceneFile of the scene without content (or a .png
// heightmap without sidecar_content, or a file without a name): bundles carry bytes only.
std::string FindFileWithoutContent(const v1::SceneDescription& scene);

// Client side: the serialized description (files inline) cut into chunks of chunk_bytes
// (the last one shorter), offsets ascending from 0, every chunk carrying scene_id and
// total_bytes. Throws std::invalid_argument when a SceneFile has no content, scene_id is
// not a scene id, or chunk_bytes is 0. scene_id is not recomputed here (the caller has
// it from ComputeSceneId); a wrong one is refused by the server.
std::vector<v1::SceneUploadChunk> ChunkSceneBundle(const v1::SceneDescription& scene,
                                                   const std::string& scene_id,
                                                   size_t chunk_bytes = 1u << 20);

}  // namespace bathyray
