#include "render_server/camera/camera_renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "proto/units.h"
#include "render_server/camera/camera_projection.h"
#include "render_server/camera/jerlov_water.h"

namespace bathyray {
namespace {

constexpr size_t kMaxScenesPerContext = 4;
// Lamp shadow maps: the widest half-angle a map covers, and its near plane.
constexpr double kMaxShadowHalfAngleRad = 80.0 * kDegToRad;
constexpr double kShadowNearM = 0.05;

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

void CheckGl(const char* what) {
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) {
    throw std::runtime_error(std::string("camera: OpenGL error 0x") +
                             [&] {
                               char buf[16];
                               std::snprintf(buf, sizeof buf, "%x", error);
                               return std::string(buf);
                             }() +
                             " in " + what);
  }
}

GLint Uniform(GLuint program, const char* name) { return glGetUniformLocation(program, name); }

void SetMatrix(GLint location, const Eigen::Matrix4d& m) {
  const Eigen::Matrix4f f = m.cast<float>();
  glUniformMatrix4fv(location, 1, GL_FALSE, f.data());  // Eigen is column-major, as GL
}

void SetVec3(GLint location, const Eigen::Vector3d& v) {
  glUniform3f(location, static_cast<float>(v.x()), static_cast<float>(v.y()),
              static_cast<float>(v.z()));
}

void SetVec3(GLint location, const Eigen::Array3d& v) {
  glUniform3f(location, static_cast<float>(v.x()), static_cast<float>(v.y()),
              static_cast<float>(v.z()));
}

// Frustum planes (a, b, c, d), inside where a x + b y + c z + d >= 0 (Gribb & Hartmann).
std::array<Eigen::Vector4d, 6> FrustumPlanes(const Eigen::Matrix4d& clip_from_world) {
  const Eigen::Matrix4d& m = clip_from_world;
  std::array<Eigen::Vector4d, 6> planes;
  for (int axis = 0; axis < 3; ++axis) {
    planes[2 * axis] = (m.row(3) + m.row(axis)).transpose();
    planes[2 * axis + 1] = (m.row(3) - m.row(axis)).transpose();
  }
  return planes;
}

bool BoxOutside(const std::array<Eigen::Vector4d, 6>& planes, const Eigen::AlignedBox3f& box) {
  for (const Eigen::Vector4d& p : planes) {
    const double x = p.x() >= 0 ? box.max().x() : box.min().x();
    const double y = p.y() >= 0 ? box.max().y() : box.min().y();
    const double z = p.z() >= 0 ? box.max().z() : box.min().z();
    if (p.x() * x + p.y() * y + p.z() * z + p.w() < 0.0) return true;
  }
  return false;
}

}  // namespace

CameraRenderer::CameraRenderer(const ShaderSources& shaders) : shaders_(shaders) {
  context_.MakeCurrent();
  try {
    bare_program_ = BuildProgram(shaders.bare_vert, shaders.bare_frag);
    // The variants used without lamps, and one with every feature compiled in, so that
    // an error anywhere in the sources shows at start-up.
    for (const bool backdrop : {false, true}) {
      Water(0, false, backdrop, false, false, false);
      Water(1, true, backdrop, true, true, true);
    }
  } catch (...) {
    context_.Release();
    throw;
  }
  bare_clip_from_world_ = Uniform(bare_program_, "u_clip_from_world");
  glGenVertexArrays(1, &empty_vao_);
  glGenFramebuffers(1, &fbo_);
  glGenFramebuffers(1, &shadow_fbo_);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  CheckGl("context set-up");
  context_.Release();
}

CameraRenderer::WaterProgram& CameraRenderer::Water(int lamps, bool vignetting, bool backdrop,
                                                    bool linear, bool shadows, bool detail) {
  shadows = shadows && lamps > 0 && !backdrop;
  detail = detail && !backdrop;
  const int key = lamps * 32 + (detail ? 16 : 0) + (shadows ? 8 : 0) + (linear ? 4 : 0) +
                  (vignetting ? 2 : 0) + (backdrop ? 1 : 0);
  for (WaterProgram& p : water_programs_) {
    if (p.key == key) return p;
  }
  const std::string defines = "#define LAMP_COUNT " + std::to_string(lamps) +
                              "\n#define VIGNETTING " + (vignetting ? "1" : "0") +
                              "\n#define BACKDROP " + (backdrop ? "1" : "0") +
                              "\n#define LINEAR_OUTPUT " + (linear ? "1" : "0") +
                              "\n#define SHADOWS " + (shadows ? "1" : "0") +
                              "\n#define SEABED_DETAIL " + (detail ? "1" : "0") + "\n";
  const GLuint w = BuildProgram(shaders_.water_vert, shaders_.water_frag, defines);
  WaterProgram p{key,
                 w,
                 Uniform(w, "u_clip_from_world"),
                 Uniform(w, "u_depth_row"),
                 Uniform(w, "u_camera_W"),
                 Uniform(w, "u_kd"),
                 Uniform(w, "u_c"),
                 Uniform(w, "u_lamp_veil_coef"),
                 Uniform(w, "u_veil"),
                 Uniform(w, "u_surface_irradiance"),
                 Uniform(w, "u_gain"),
                 Uniform(w, "u_albedo"),
                 Uniform(w, "u_texture_contrast"),
                 Uniform(w, "u_object_id"),
                 Uniform(w, "u_far_m"),
                 Uniform(w, "u_ray_W"),
                 Uniform(w, "u_axis_W"),
                 Uniform(w, "u_viewport_px"),
                 Uniform(w, "u_lamp_position_W"),
                 Uniform(w, "u_lamp_axis_W"),
                 Uniform(w, "u_lamp_cos_outer"),
                 Uniform(w, "u_lamp_cos_inner"),
                 Uniform(w, "u_lamp_intensity"),
                 Uniform(w, "u_lamp_clip_from_world"),
                 Uniform(w, "u_lamp_shadow_offset"),
                 Uniform(w, "u_shadow_map"),
                 Uniform(w, "u_material")};
  water_programs_.push_back(p);
  return water_programs_.back();
}

CameraRenderer::~CameraRenderer() {
  try {
    context_.MakeCurrent();
    for (GpuScene& s : scenes_) {
      glDeleteVertexArrays(1, &s.vao);
      glDeleteBuffers(1, &s.vbo);
      glDeleteBuffers(1, &s.ibo);
    }
    const GLuint rbs[] = {color_rb_, depth_rb_, mask_rb_, z_rb_};
    glDeleteRenderbuffers(4, rbs);
    glDeleteFramebuffers(1, &fbo_);
    glDeleteFramebuffers(1, &shadow_fbo_);
    glDeleteTextures(1, &shadow_tex_);
    glDeleteVertexArrays(1, &empty_vao_);
    for (const WaterProgram& p : water_programs_) glDeleteProgram(p.program);
    glDeleteProgram(bare_program_);
    context_.Release();
  } catch (...) {
    // The context goes with OSMesaDestroyContext either way.
  }
}

CameraRenderer::GpuScene& CameraRenderer::Upload(
    const std::shared_ptr<const TiledGeometry>& geometry) {
  ++use_counter_;
  // A copy that only this context still holds belongs to a scene the pool forgot.
  std::erase_if(scenes_, [&](GpuScene& s) {
    if (s.geometry.use_count() > 1 || s.geometry == geometry) return false;
    glDeleteVertexArrays(1, &s.vao);
    glDeleteBuffers(1, &s.vbo);
    glDeleteBuffers(1, &s.ibo);
    return true;
  });
  for (GpuScene& s : scenes_) {
    if (s.geometry == geometry) {
      s.last_use = use_counter_;
      return s;
    }
  }
  if (scenes_.size() >= kMaxScenesPerContext) {
    auto oldest = std::min_element(scenes_.begin(), scenes_.end(), [](const auto& a, const auto& b) {
      return a.last_use < b.last_use;
    });
    glDeleteVertexArrays(1, &oldest->vao);
    glDeleteBuffers(1, &oldest->vbo);
    glDeleteBuffers(1, &oldest->ibo);
    scenes_.erase(oldest);
  }
  GpuScene s;
  s.geometry = geometry;
  s.last_use = use_counter_;
  glGenVertexArrays(1, &s.vao);
  glBindVertexArray(s.vao);
  glGenBuffers(1, &s.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, s.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(geometry->vertices.size() * sizeof(float)),
               geometry->vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &s.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, s.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(geometry->indices.size() * sizeof(uint32_t)),
               geometry->indices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<const void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  CheckGl("scene upload");
  scenes_.push_back(s);
  return scenes_.back();
}

void CameraRenderer::EnsureTargets(int width_px, int height_px, bool linear) {
  if (width_px == target_width_ && height_px == target_height_ && linear == target_linear_) return;
  const GLuint old[] = {color_rb_, depth_rb_, mask_rb_, z_rb_};
  glDeleteRenderbuffers(4, old);
  GLuint rbs[4];
  glGenRenderbuffers(4, rbs);
  color_rb_ = rbs[0];
  depth_rb_ = rbs[1];
  mask_rb_ = rbs[2];
  z_rb_ = rbs[3];
  const GLenum formats[4] = {linear ? GLenum{GL_RGBA32F} : GLenum{GL_RGBA8}, GL_R32F, GL_R16UI, GL_DEPTH_COMPONENT32F};
  for (int i = 0; i < 4; ++i) {
    glBindRenderbuffer(GL_RENDERBUFFER, rbs[i]);
    glRenderbufferStorage(GL_RENDERBUFFER, formats[i], width_px, height_px);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, depth_rb_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, GL_RENDERBUFFER, mask_rb_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, z_rb_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("camera: framebuffer of " + std::to_string(width_px) + " x " +
                             std::to_string(height_px) + " px is incomplete (status " +
                             std::to_string(status) + ")");
  }
  CheckGl("render targets");
  target_width_ = width_px;
  target_height_ = height_px;
  target_linear_ = linear;
}

void CameraRenderer::EnsureShadowMaps(int side_px, int layers) {
  if (side_px == shadow_px_ && layers <= shadow_layers_) return;
  glDeleteTextures(1, &shadow_tex_);
  glGenTextures(1, &shadow_tex_);
  glBindTexture(GL_TEXTURE_2D_ARRAY, shadow_tex_);
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_DEPTH_COMPONENT32F, side_px, side_px, layers, 0,
               GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
  // Hardware 2 x 2 percentage-closer filtering.
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  CheckGl("shadow maps");
  shadow_px_ = side_px;
  shadow_layers_ = layers;
}

template <typename PerMesh>
void CameraRenderer::DrawTiles(const TiledGeometry& geometry,
                               const std::array<Eigen::Vector4d, 6>& planes,
                               const Eigen::Vector3d& p_eye, double focal_px, bool cull,
                               bool full_detail, CameraDrawStats* stats, PerMesh&& per_mesh) {
  for (const MeshTiles& mesh : geometry.meshes) {
    counts_.clear();
    offsets_.clear();
    for (const GeometryTile& tile : mesh.tiles) {
      ++stats->tiles_total;
      int level = 0;
      if (cull) {
        if (BoxOutside(planes, tile.bounds_W)) continue;
        if (!full_detail) {
          const double distance = tile.bounds_W.cast<double>().exteriorDistance(p_eye);
          for (int l = kLodLevels - 1; l > 0; --l) {
            if (focal_px * mesh.lod_cell_m[l] <= kLodMaxCellPixels * distance) {
              level = l;
              break;
            }
          }
        }
      }
      const uint32_t count = tile.index_count[level];
      if (count == 0) continue;
      ++stats->tiles_drawn;
      stats->triangles_drawn += count / 3;
      counts_.push_back(static_cast<GLsizei>(count));
      offsets_.push_back(reinterpret_cast<const void*>(
          static_cast<uintptr_t>(tile.first_index[level]) * sizeof(uint32_t)));
    }
    if (counts_.empty()) continue;
    per_mesh(mesh);
    glMultiDrawElements(GL_TRIANGLES, counts_.data(), GL_UNSIGNED_INT, offsets_.data(),
                        static_cast<GLsizei>(counts_.size()));
  }
}

void CameraRenderer::Render(const std::shared_ptr<const TiledGeometry>& geometry,
                            const RigidTransform& X_WC, const CameraParams& params,
                            const CameraIntrinsics& k, const CameraDrawOptions& options,
                            CameraFrameBuffers* out, CameraDrawStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  const int w = k.width_px, h = k.height_px;
  const bool water = options.shading == CameraShading::kWater;
  const bool linear = water && params.exposure.enabled;
  EnsureTargets(w, h, linear);
  GpuScene& scene = Upload(geometry);

  const int lamp_count = static_cast<int>(std::min<size_t>(params.lamps.size(), kMaxCameraLamps));
  const bool shadows = water && params.lamp_shadows && lamp_count > 0;
  // X_WB = X_WC * X_BC^-1 places the lamps.
  const RigidTransform X_WB = X_WC * params.X_BC.inverse();
  float lamp_clip[16 * kMaxCameraLamps], shadow_offset[kMaxCameraLamps];
  if (shadows) {
    // Depth seen from each lamp over its cone (up to 80 deg), one texture layer each.
    const int side = params.shadow_map_px;
    EnsureShadowMaps(side, lamp_count);
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo_);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    glViewport(0, 0, side, side);
    glUseProgram(bare_program_);
    glBindVertexArray(scene.vao);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.5f, 4.0f);
    for (int i = 0; i < lamp_count; ++i) {
      const CameraLampParams& lamp = params.lamps[static_cast<size_t>(i)];
      const double half = std::min(lamp.cone_half_angle_rad, kMaxShadowHalfAngleRad);
      const CameraIntrinsics k_L = IntrinsicsFromHorizontalFov(side, side, 2.0 * half);
      const Eigen::Vector3d z = (X_WB.linear() * lamp.axis_B).normalized();
      const Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      const Eigen::Vector3d x = helper.cross(z).normalized();
      RigidTransform X_WL = RigidTransform::Identity();
      X_WL.linear().col(0) = x;
      X_WL.linear().col(1) = z.cross(x);
      X_WL.linear().col(2) = z;
      X_WL.translation() = X_WB * lamp.p_BL_B_m;
      const Eigen::Matrix4d lamp_clip_from_world =
          ClipFromCamera(k_L, kShadowNearM, params.far_m) * X_WL.inverse().matrix();
      const Eigen::Matrix4f f = lamp_clip_from_world.cast<float>();
      std::copy(f.data(), f.data() + 16, lamp_clip + 16 * i);
      // Normal offset: about 1.5 shadow texels per metre from the lamp.
      shadow_offset[i] = static_cast<float>(1.5 * 2.0 * std::tan(half) / side);
      glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, shadow_tex_, 0, i);
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw std::runtime_error("camera: shadow map framebuffer of " + std::to_string(side) +
                                 " px is incomplete");
      }
      glClear(GL_DEPTH_BUFFER_BIT);
      SetMatrix(bare_clip_from_world_, lamp_clip_from_world);
      CameraDrawStats shadow_stats;
      DrawTiles(*geometry, FrustumPlanes(lamp_clip_from_world), X_WL.translation(), k_L.fx_px,
                options.cull, params.full_detail, &shadow_stats, [](const MeshTiles&) {});
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    glBindVertexArray(0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D_ARRAY, shadow_tex_);
    CheckGl("shadow pass");
  }

  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, w, h);
  const GLenum buffers[3] = {GL_COLOR_ATTACHMENT0,
                             water && params.want_depth ? GLenum{GL_COLOR_ATTACHMENT1} : GLenum{GL_NONE},
                             water && params.want_mask ? GLenum{GL_COLOR_ATTACHMENT2} : GLenum{GL_NONE}};
  glDrawBuffers(3, buffers);
  glClear(water ? GL_DEPTH_BUFFER_BIT : GL_DEPTH_BUFFER_BIT | GL_COLOR_BUFFER_BIT);

  const RigidTransform X_CW = X_WC.inverse();
  const Eigen::Matrix4d clip_from_camera = ClipFromCamera(k, params.near_m, params.far_m);
  const Eigen::Matrix4d clip_from_world = clip_from_camera * X_CW.matrix();
  const Eigen::Vector3d p_WC = X_WC.translation();
  const double focal_px = std::max(k.fx_px, k.fy_px);

  WaterProgram* surface = nullptr;
  WaterProgram* backdrop = nullptr;
  if (water) {
    const int lamps = lamp_count;
    surface = &Water(lamps, params.vignetting, false, linear, shadows, params.seabed_detail);
    backdrop = &Water(lamps, params.vignetting, true, linear, false, false);
    const WaterOptics optics = JerlovOptics(params.water);
    const Eigen::Vector4d depth_row = X_CW.matrix().row(2).transpose();
    // Pixel ray of (x_ndc, y_ndc): dir_C = A (x, y, 1), see ClipFromCamera.
    Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
    a(0, 0) = 1.0 / clip_from_camera(0, 0);
    a(0, 2) = -clip_from_camera(0, 2) / clip_from_camera(0, 0);
    a(1, 1) = 1.0 / clip_from_camera(1, 1);
    a(1, 2) = -clip_from_camera(1, 2) / clip_from_camera(1, 1);
    const Eigen::Matrix3f ray = (X_WC.linear() * a).cast<float>();
    float positions[3 * kMaxCameraLamps], axes[3 * kMaxCameraLamps], cos_outer[kMaxCameraLamps],
        cos_inner[kMaxCameraLamps], intensity[kMaxCameraLamps];
    for (int i = 0; i < lamps; ++i) {
      const CameraLampParams& lamp = params.lamps[static_cast<size_t>(i)];
      const Eigen::Vector3d p = X_WB * lamp.p_BL_B_m;
      const Eigen::Vector3d u = X_WB.linear() * lamp.axis_B;
      for (int j = 0; j < 3; ++j) {
        positions[3 * i + j] = static_cast<float>(p[j]);
        axes[3 * i + j] = static_cast<float>(u[j]);
      }
      cos_outer[i] = static_cast<float>(std::cos(lamp.cone_half_angle_rad));
      cos_inner[i] = static_cast<float>(std::cos(0.8 * lamp.cone_half_angle_rad));
      intensity[i] = static_cast<float>(lamp.intensity);
    }
    for (WaterProgram* program : {backdrop, surface}) {
      const WaterProgram& u = *program;
      glUseProgram(u.program);
      SetMatrix(u.clip_from_world, clip_from_world);
      glUniform4f(u.depth_row, static_cast<float>(depth_row[0]), static_cast<float>(depth_row[1]),
                  static_cast<float>(depth_row[2]), static_cast<float>(depth_row[3]));
      SetVec3(u.camera, p_WC);
      SetVec3(u.kd, optics.diffuse_attenuation_per_m);
      SetVec3(u.c, optics.beam_attenuation_per_m());
      SetVec3(u.lamp_veil_coef, Eigen::Array3d(optics.scattering_per_m * kLampVeilPhasePerSr));
      SetVec3(u.veil, VeilScattering(optics, params.surface_irradiance, p_WC.z()));
      glUniform1f(u.surface_irradiance, static_cast<float>(params.surface_irradiance));
      // Linear output: pi L, exposed on the CPU (sensor_exposure.h).
      glUniform1f(u.gain, static_cast<float>((linear ? 1.0 : params.gain) * std::numbers::pi));
      glUniform1f(u.far_m, static_cast<float>(params.far_m));
      glUniformMatrix3fv(u.ray, 1, GL_FALSE, ray.data());
      SetVec3(u.axis, Eigen::Vector3d(X_WC.linear().col(2)));
      glUniform2f(u.viewport, static_cast<float>(w), static_cast<float>(h));
      if (lamps > 0) {
        glUniform3fv(u.lamp_position, lamps, positions);
        glUniform3fv(u.lamp_axis, lamps, axes);
        glUniform1fv(u.lamp_cos_outer, lamps, cos_outer);
        glUniform1fv(u.lamp_cos_inner, lamps, cos_inner);
        glUniform1fv(u.lamp_intensity, lamps, intensity);
      }
      if (shadows && program == surface) {
        glUniformMatrix4fv(u.lamp_clip_from_world, lamps, GL_FALSE, lamp_clip);
        glUniform1fv(u.lamp_shadow_offset, lamps, shadow_offset);
        glUniform1i(u.shadow_map, 0);
      }
    }
    // The surface program stays bound for the meshes.
  } else {
    glUseProgram(bare_program_);
    glClearColor(0.f, 0.f, 0.f, 1.f);
    SetMatrix(bare_clip_from_world_, clip_from_world);
  }

  const std::array<Eigen::Vector4d, 6> planes = FrustumPlanes(clip_from_world);
  glBindVertexArray(scene.vao);
  CameraDrawStats local;
  DrawTiles(*geometry, planes, p_WC, focal_px, options.cull, params.full_detail, &local,
            [&](const MeshTiles& mesh) {
              if (!water) return;
              glUniform1ui(surface->object_id, mesh.object_id);
              glUniform3f(surface->albedo, mesh.albedo.x(), mesh.albedo.y(), mesh.albedo.z());
              glUniform1f(surface->texture_contrast,
                          mesh.textured ? static_cast<float>(params.texture_contrast) : 0.0f);
              if (params.seabed_detail) glUniform1i(surface->material, mesh.material);
            });
  if (water) {
    // Open water behind everything: a full-screen triangle on the far plane.
    glBindVertexArray(empty_vao_);
    glUseProgram(backdrop->program);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  glBindVertexArray(0);
  glFinish();
  CheckGl("draw");
  const auto t1 = std::chrono::steady_clock::now();

  out->width_px = w;
  out->height_px = h;
  const size_t pixels = static_cast<size_t>(w) * static_cast<size_t>(h);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  if (linear) {
    out->rgba.clear();
    out->linear_rgb.resize(3 * pixels);
    glReadPixels(0, 0, w, h, GL_RGB, GL_FLOAT, out->linear_rgb.data());
  } else {
    out->linear_rgb.clear();
    out->rgba.resize(4 * pixels);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, out->rgba.data());
  }
  if (water && params.want_depth) {
    out->depth_m.resize(pixels);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, out->depth_m.data());
  } else {
    out->depth_m.clear();
  }
  if (water && params.want_mask) {
    out->mask.resize(pixels);
    glReadBuffer(GL_COLOR_ATTACHMENT2);
    glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_SHORT, out->mask.data());
  } else {
    out->mask.clear();
  }
  CheckGl("read-back");
  const auto t2 = std::chrono::steady_clock::now();
  local.render_s = Seconds(t0, t1);
  local.readback_s = Seconds(t1, t2);
  *stats = local;
}

}  // namespace bathyray
