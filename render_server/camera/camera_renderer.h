// Rasterises camera frames in one OSMesa context: scene geometry uploaded once per scene
// and kept (a few scenes per context, least recently used evicted), terrain tiles culled
// against the view frustum and far tiles drawn at a coarser level of detail, the water
// shader (or a bare baseline shader for benchmarks), read-back of colour, depth along the
// optical axis and object ids. Rows come out top-down (see camera_projection.h).
//
// Thread safety: one thread at a time, between MakeCurrent and Release.
// Throws ShaderError (construction) and std::runtime_error (GL failures).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "proto/frames.h"
#include "render_server/camera/camera_params.h"
#include "render_server/camera/osmesa_context.h"
#include "render_server/camera/shader_program.h"
#include "render_server/camera/tiled_geometry.h"

namespace bathyray {

// Projected size of a level's cluster cell, pixels, below which a tile may use it.
inline constexpr double kLodMaxCellPixels = 2.0;

enum class CameraShading { kWater, kBare };

struct CameraDrawOptions {
  CameraShading shading = CameraShading::kWater;
  // false: submit every tile at full detail (benchmark baseline).
  bool cull = true;
};

// One rendered frame, rows top-down. rgba is 4 bytes per pixel; with
// params.exposure.enabled the water shading fills linear_rgb instead (pi L per channel,
// unclamped, 3 floats a pixel) and leaves rgba empty.
struct CameraFrameBuffers {
  int width_px = 0;
  int height_px = 0;
  std::vector<uint8_t> rgba;
  std::vector<float> linear_rgb;
  std::vector<float> depth_m;    // only when asked for
  std::vector<uint16_t> mask;    // only when asked for
};

struct CameraDrawStats {
  double render_s = 0.0;
  double readback_s = 0.0;
  uint64_t triangles_drawn = 0;
  uint32_t tiles_drawn = 0;
  uint32_t tiles_total = 0;
};

class CameraRenderer {
 public:
  // Creates the context and compiles the programs in it.
  explicit CameraRenderer(const ShaderSources& shaders);
  ~CameraRenderer();
  CameraRenderer(const CameraRenderer&) = delete;
  CameraRenderer& operator=(const CameraRenderer&) = delete;

  void MakeCurrent() { context_.MakeCurrent(); }
  void Release() { context_.Release(); }
  const OsMesaContext& context() const { return context_; }

  // Renders geometry seen from X_WC (optical frame C in NED) with intrinsics k (the
  // camera's, or an enlarged view for distortion) and the params' water, lamps, gain
  // and vignetting; fills rgba, and depth_m / mask when params.want_depth / want_mask.
  // Precondition: the context is current on this thread.
  void Render(const std::shared_ptr<const TiledGeometry>& geometry, const RigidTransform& X_WC,
              const CameraParams& params, const CameraIntrinsics& k,
              const CameraDrawOptions& options, CameraFrameBuffers* out, CameraDrawStats* stats);

 private:
  struct GpuScene {
    std::shared_ptr<const TiledGeometry> geometry;
    GLuint vao = 0, vbo = 0, ibo = 0;
    uint64_t last_use = 0;
  };
  // One compiled variant of the water program (lamp count, vignetting, backdrop, linear
  // output are compile-time switches) and its uniform locations.
  struct WaterProgram {
    int key = -1;
    GLuint program = 0;
    GLint clip_from_world, depth_row, camera, kd, c, lamp_veil_coef, veil, surface_irradiance,
        gain, albedo, texture_contrast, object_id, far_m, ray, axis, viewport, lamp_position,
        lamp_axis, lamp_cos_outer, lamp_cos_inner, lamp_intensity, lamp_clip_from_world,
        lamp_shadow_offset, shadow_map, material;
  };

  GpuScene& Upload(const std::shared_ptr<const TiledGeometry>& geometry);
  void EnsureTargets(int width_px, int height_px, bool linear);
  WaterProgram& Water(int lamps, bool vignetting, bool backdrop, bool linear, bool shadows,
                      bool detail);
  void EnsureShadowMaps(int side_px, int layers);
  // Submits the tiles of every mesh inside planes, level of detail by distance from
  // p_eye; per_mesh(mesh) runs before each mesh's draw.
  template <typename PerMesh>
  void DrawTiles(const TiledGeometry& geometry, const std::array<Eigen::Vector4d, 6>& planes,
                 const Eigen::Vector3d& p_eye, double focal_px, bool cull, bool full_detail,
                 CameraDrawStats* stats, PerMesh&& per_mesh);

  OsMesaContext context_;
  ShaderSources shaders_;
  std::deque<WaterProgram> water_programs_;  // stable addresses as variants are added
  GLuint bare_program_ = 0;
  GLint bare_clip_from_world_ = -1;
  GLuint empty_vao_ = 0;
  GLuint fbo_ = 0, color_rb_ = 0, depth_rb_ = 0, mask_rb_ = 0, z_rb_ = 0;
  int target_width_ = 0, target_height_ = 0;
  bool target_linear_ = false;
  // Lamp shadow maps: a depth texture array, one layer per lamp.
  GLuint shadow_fbo_ = 0, shadow_tex_ = 0;
  int shadow_px_ = 0, shadow_layers_ = 0;
  std::vector<GpuScene> scenes_;
  uint64_t use_counter_ = 0;
  // Per-draw scratch, reused between frames.
  std::vector<GLsizei> counts_;
  std::vector<const void*> offsets_;
};

}  // namespace bathyray
