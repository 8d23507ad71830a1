// SPDX-License-Identifier: Apache-2.0
#include <mpar/renderer/renderer.hpp>

#include "gl_api.hpp"
#include "shaders.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace mpar::render {

const params::Table<RendererSettings>& renderer_parameters() {
  using S = RendererSettings;
  static const params::Table<S> table = {
      params::field("llvmpipe_threads", &S::llvmpipe_threads, "",
                    "LP_NUM_THREADS set before the process's first GL context (0 = leave the environment)")
          .range(0, 64),
      params::field("max_anisotropy", &S::max_anisotropy, "",
                    "anisotropic filtering of mesh textures (1 = off): sharper oblique prints, ~2x on textured pixels")
          .range(1, 16),
      params::field("projector_mipmaps", &S::projector_mipmaps, "",
                    "mipmap the projector frame: less aliasing, ~5 ms per 1080p frame"),
      params::field("projector_nearest", &S::projector_nearest, "",
                    "sample the projector frame nearest-neighbour (~25 % cheaper colour pass); ignored with mipmaps"),
      params::field("shadow_map_scale", &S::shadow_map_scale, "",
                    "shadow map size relative to the projector resolution: sharper shadow edges against time")
          .range(0.1, 4.0),
      params::field("shadow_bias", &S::shadow_bias, "",
                    "shadow depth offset in projector NDC depth, on top of a slope offset: acne against peter-panning")
          .range(0.0, 0.01),
  };
  return table;
}

std::vector<std::string> RendererSettings::violations(const std::string& p) const {
  // Every rule is one field's: no cross-field rules.
  return params::violations(renderer_parameters(), *this, p);
}

void RendererSettings::validate(const std::string& source) const {
  params::throw_if_any(source.empty() ? "renderer settings" : source, violations(""));
}

namespace {

// Every GL call of every Renderer in the process runs under one lock with its context bound to
// the calling thread, and unbinds it after: two renderers in one process (the sim and a
// projection node, or two projection nodes) on an executor's threads crashed llvmpipe when their
// calls overlapped or a context stayed bound to a thread another one then used.
class GlScope {
 public:
  explicit GlScope(GlContext& context) : lock_(mutex()), context_(context) { context_.make_current(); }
  ~GlScope() { context_.release(); }
  GlScope(const GlScope&) = delete;
  GlScope& operator=(const GlScope&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  GlContext& context_;
};

Eigen::Matrix4f to_gl(const Eigen::Matrix4d& m) { return m.cast<float>(); }

struct GpuMesh {
  GLuint vao = 0;
  GLuint buffers[3] = {0, 0, 0};
  GLuint texture = 0;
  GLsizei index_count = 0;
  Eigen::Vector3f albedo_rgb{1.0F, 1.0F, 1.0F};
  int decal_layer = 0;
};

struct Target {
  GLuint fbo = 0;
  GLuint renderbuffers[3] = {0, 0, 0};  // colour RGBA8, z R32F, depth
};

}  // namespace

struct Renderer::Impl {
  RendererSettings settings;
  std::unique_ptr<GlContext> context;
  GlApi gl;
  GLuint colour_programs[2][2] = {{0, 0}, {0, 0}};  // [textured][projector]
  GLuint depth_program = 0;
  GLuint shadow_program = 0;
  GLuint white_texture = 0;
  GLuint projector_texture = 0;
  cv::Size projector_texture_size{0, 0};
  GLuint shadow_fbo = 0;
  GLuint shadow_texture = 0;
  cv::Size shadow_size{0, 0};
  bool shadow_dirty = true;
  bool projector_enabled = true;
  bool projector_posed = false;
  PinholeIntrinsics projector_intrinsics;
  Eigen::Matrix4d projector_clip_from_world = Eigen::Matrix4d::Identity();
  float max_anisotropy = 1.0F;
  std::vector<GpuMesh> meshes;
  std::map<std::pair<int, int>, Target> targets;

  GLuint compile(GLenum type, const char* source, const char* what) {
    const GLuint shader = gl.CreateShader(type);
    gl.ShaderSource(shader, 1, &source, nullptr);
    gl.CompileShader(shader);
    GLint ok = 0;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok == 0) {
      char log[2048] = {0};
      gl.GetShaderInfoLog(shader, sizeof(log), nullptr, log);
      gl.DeleteShader(shader);
      throw std::runtime_error(std::string("renderer: compiling ") + what + " shader failed: " + log);
    }
    return shader;
  }

  GLuint link(const char* vertex, const char* fragment, const char* what) {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex, what);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment, what);
    return link_shaders(vs, fs, what);
  }

  GLuint link_colour_variant(bool textured, bool projector) {
    const std::string fragment = std::string("#version 450 core\n#define MPAR_TEXTURED ") + (textured ? "1" : "0") +
                                 "\n#define MPAR_PROJECTOR " + (projector ? "1" : "0") + "\n" +
                                 shaders::kColourFragment;
    const GLuint vs = compile(GL_VERTEX_SHADER, shaders::kSceneVertex, "colour");
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment.c_str(), "colour");
    const GLuint program = link_shaders(vs, fs, "colour");
    gl.UseProgram(program);
    gl.Uniform1i(gl.GetUniformLocation(program, "u_albedo_texture"), 0);
    gl.Uniform1i(gl.GetUniformLocation(program, "u_projector_texture"), 1);
    gl.Uniform1i(gl.GetUniformLocation(program, "u_shadow_map"), 2);
    return program;
  }

  GLuint link_shaders(GLuint vs, GLuint fs, const char* what) {
    const GLuint program = gl.CreateProgram();
    gl.AttachShader(program, vs);
    gl.AttachShader(program, fs);
    gl.LinkProgram(program);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = 0;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok == 0) {
      char log[2048] = {0};
      gl.GetProgramInfoLog(program, sizeof(log), nullptr, log);
      gl.DeleteProgram(program);
      throw std::runtime_error(std::string("renderer: linking ") + what + " program failed: " + log);
    }
    return program;
  }

  void check(const char* where) {
    const GLenum err = gl.GetError();
    if (err != GL_NO_ERROR) {
      std::ostringstream s;
      s << "renderer: GL error 0x" << std::hex << err << " in " << where;
      throw std::runtime_error(s.str());
    }
  }

  void set_uniform(GLuint program, const char* name, const Eigen::Matrix4d& m) {
    const Eigen::Matrix4f f = to_gl(m);
    gl.UniformMatrix4fv(gl.GetUniformLocation(program, name), 1, GL_FALSE, f.data());
  }

  GLuint make_texture(const cv::Mat& bgr, bool mipmaps) {
    GLuint tex = 0;
    gl.GenTextures(1, &tex);
    gl.BindTexture(GL_TEXTURE_2D, tex);
    upload(bgr, mipmaps, true);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, mipmaps ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    if (mipmaps && max_anisotropy > 1.0F) gl.TexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY, max_anisotropy);
    return tex;
  }

  // Uploads into the bound texture; cv::Mat row 0 becomes texture row 0 (t = 0).
  void upload(const cv::Mat& bgr, bool mipmaps, bool allocate) {
    const cv::Mat contiguous = bgr.isContinuous() ? bgr : bgr.clone();
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (allocate) {
      gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, contiguous.cols, contiguous.rows, 0, GL_BGR, GL_UNSIGNED_BYTE,
                    contiguous.data);
    } else {
      gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, contiguous.cols, contiguous.rows, GL_BGR, GL_UNSIGNED_BYTE,
                       contiguous.data);
    }
    if (mipmaps) gl.GenerateMipmap(GL_TEXTURE_2D);
  }

  Target& target(int width, int height) {
    auto it = targets.find({width, height});
    if (it != targets.end()) return it->second;
    Target t;
    gl.GenFramebuffers(1, &t.fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, t.fbo);
    gl.GenRenderbuffers(3, t.renderbuffers);
    const GLenum formats[3] = {GL_RGBA8, GL_R32F, GL_DEPTH_COMPONENT24};
    const GLenum attachments[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_DEPTH_ATTACHMENT};
    for (int i = 0; i < 3; ++i) {
      gl.BindRenderbuffer(GL_RENDERBUFFER, t.renderbuffers[i]);
      gl.RenderbufferStorage(GL_RENDERBUFFER, formats[i], width, height);
      gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, attachments[i], GL_RENDERBUFFER, t.renderbuffers[i]);
    }
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("renderer: incomplete framebuffer for " + std::to_string(width) + "x" +
                               std::to_string(height));
    }
    return targets.emplace(std::make_pair(width, height), t).first->second;
  }

  void ensure_shadow_map(int width, int height) {
    if (shadow_fbo != 0 && shadow_size == cv::Size(width, height)) return;
    if (shadow_fbo != 0) {
      gl.DeleteFramebuffers(1, &shadow_fbo);
      gl.DeleteTextures(1, &shadow_texture);
    }
    gl.GenTextures(1, &shadow_texture);
    gl.BindTexture(GL_TEXTURE_2D, shadow_texture);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, width, height, 0, GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
    // One tap per fragment: percentage-closer filtering would cost as much as the rest of the shader.
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    gl.GenFramebuffers(1, &shadow_fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_texture, 0);
    const GLenum none = GL_NONE;
    gl.DrawBuffers(1, &none);
    gl.ReadBuffer(GL_NONE);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("renderer: incomplete shadow-map framebuffer");
    }
    shadow_size = cv::Size(width, height);
  }

  void render_shadow_map() {
    const int w = std::max(1, static_cast<int>(std::lround(projector_intrinsics.width * settings.shadow_map_scale)));
    const int h = std::max(1, static_cast<int>(std::lround(projector_intrinsics.height * settings.shadow_map_scale)));
    ensure_shadow_map(w, h);
    gl.BindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    gl.Viewport(0, 0, w, h);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.ClearDepth(1.0);
    gl.Clear(GL_DEPTH_BUFFER_BIT);
    // Slope-scaled offset keeps lit surfaces from shadowing themselves at grazing angles.
    gl.Enable(GL_POLYGON_OFFSET_FILL);
    gl.PolygonOffset(1.5F, 4.0F);
    gl.UseProgram(shadow_program);
    set_uniform(shadow_program, "u_clip_from_world", projector_clip_from_world);
    for (const GpuMesh& m : meshes) {
      if (m.decal_layer != 0) continue;
      gl.BindVertexArray(m.vao);
      gl.DrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
    }
    gl.Disable(GL_POLYGON_OFFSET_FILL);
    check("shadow pass");
    shadow_dirty = false;
  }

  // colour: per-mesh program variant (textured or not); otherwise the depth program throughout.
  void draw_meshes(bool colour, bool projector_on) {
    int max_layer = 0;
    for (const GpuMesh& m : meshes) max_layer = std::max(max_layer, m.decal_layer);
    GLuint current = 0;
    // Top decal layer first, lower layers pushed back by a growing depth offset: where a decal
    // covers its host, the host fails the early depth test and is never shaded (no overdraw).
    for (int layer = max_layer; layer >= 0; --layer) {
      const auto push = static_cast<float>(max_layer - layer);
      if (push == 0.0F) {
        gl.Disable(GL_POLYGON_OFFSET_FILL);
      } else {
        gl.Enable(GL_POLYGON_OFFSET_FILL);
        gl.PolygonOffset(1.0F * push, 4.0F * push);
      }
      for (const GpuMesh& m : meshes) {
        if (m.decal_layer != layer) continue;
        const GLuint program =
            colour ? colour_programs[m.texture != white_texture ? 1 : 0][projector_on ? 1 : 0] : depth_program;
        if (program != current) {
          gl.UseProgram(program);
          current = program;
        }
        if (colour) {
          gl.ActiveTexture(GL_TEXTURE0);
          gl.BindTexture(GL_TEXTURE_2D, m.texture);
          gl.Uniform3f(gl.GetUniformLocation(program, "u_albedo"), m.albedo_rgb.x(), m.albedo_rgb.y(),
                       m.albedo_rgb.z());
        }
        gl.BindVertexArray(m.vao);
        gl.DrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
      }
    }
    gl.Disable(GL_POLYGON_OFFSET_FILL);
  }

  void set_frame_uniforms(GLuint program, const Eigen::Matrix4d& clip_from_world,
                          const Eigen::Isometry3d& T_camera_world, const Lighting& lighting) {
    gl.UseProgram(program);
    set_uniform(program, "u_clip_from_world", clip_from_world);
    set_uniform(program, "u_camera_from_world", T_camera_world.matrix());
    set_uniform(program, "u_projector_clip_from_world", projector_clip_from_world);
    gl.Uniform1f(gl.GetUniformLocation(program, "u_ambient"), static_cast<float>(lighting.ambient));
    gl.Uniform1f(gl.GetUniformLocation(program, "u_brightness"), static_cast<float>(lighting.projector_brightness));
    gl.Uniform1f(gl.GetUniformLocation(program, "u_exposure"), static_cast<float>(lighting.exposure));
    gl.Uniform1f(gl.GetUniformLocation(program, "u_shadow_bias"), static_cast<float>(settings.shadow_bias));
  }
};

Renderer::Renderer(const RendererSettings& settings, std::unique_ptr<GlContext> context)
    : impl_(std::make_unique<Impl>()) {
  settings.validate();
  Impl& d = *impl_;
  d.settings = settings;
  d.context = context ? std::move(context) : create_osmesa_context(settings.llvmpipe_threads);
  const GlScope gl_scope(*d.context);
  d.gl.load(*d.context);
  GlApi& gl = d.gl;
  for (int textured = 0; textured < 2; ++textured) {
    for (int projector = 0; projector < 2; ++projector) {
      d.colour_programs[textured][projector] = d.link_colour_variant(textured != 0, projector != 0);
    }
  }
  d.depth_program = d.link(shaders::kSceneVertex, shaders::kDepthFragment, "depth");
  d.shadow_program = d.link(shaders::kShadowVertex, shaders::kShadowFragment, "shadow");
  float max_aniso = 1.0F;
  gl.GetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &max_aniso);
  gl.GetError();  // an implementation without anisotropy reports an enum error here; 1 is then kept
  d.max_anisotropy = std::min(static_cast<float>(settings.max_anisotropy), std::max(1.0F, max_aniso));
  d.white_texture = d.make_texture(cv::Mat(1, 1, CV_8UC3, cv::Scalar(255, 255, 255)), false);
  d.projector_texture = d.make_texture(cv::Mat(1, 1, CV_8UC3, cv::Scalar(0, 0, 0)), false);
  d.projector_texture_size = cv::Size(1, 1);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  d.check("renderer setup");
}

Renderer::~Renderer() {
  if (!impl_ || !impl_->context) return;
  Impl& d = *impl_;
  const GlScope gl_scope(*d.context);
  GlApi& gl = d.gl;
  for (GpuMesh& m : d.meshes) {
    gl.DeleteVertexArrays(1, &m.vao);
    gl.DeleteBuffers(3, m.buffers);
    if (m.texture != d.white_texture) gl.DeleteTextures(1, &m.texture);
  }
  for (auto& [size, t] : d.targets) {
    gl.DeleteFramebuffers(1, &t.fbo);
    gl.DeleteRenderbuffers(3, t.renderbuffers);
  }
  if (d.shadow_fbo != 0) {
    gl.DeleteFramebuffers(1, &d.shadow_fbo);
    gl.DeleteTextures(1, &d.shadow_texture);
  }
  gl.DeleteTextures(1, &d.white_texture);
  gl.DeleteTextures(1, &d.projector_texture);
  for (auto& row : d.colour_programs) {
    for (GLuint program : row) gl.DeleteProgram(program);
  }
  gl.DeleteProgram(d.depth_program);
  gl.DeleteProgram(d.shadow_program);
}

void Renderer::add_mesh(const Mesh& mesh) {
  if (mesh.uvs.size() != mesh.positions_m.size()) {
    throw std::invalid_argument("renderer: mesh '" + mesh.name + "' has " + std::to_string(mesh.uvs.size()) +
                                " uvs for " + std::to_string(mesh.positions_m.size()) + " positions");
  }
  if (mesh.indices.empty() || mesh.indices.size() % 3 != 0) {
    throw std::invalid_argument("renderer: mesh '" + mesh.name + "' index count must be a positive multiple of 3");
  }
  for (std::uint32_t i : mesh.indices) {
    if (i >= mesh.positions_m.size()) {
      throw std::invalid_argument("renderer: mesh '" + mesh.name + "' has an index out of range");
    }
  }
  for (const auto& p : mesh.positions_m) {
    if (!p.allFinite()) throw std::invalid_argument("renderer: mesh '" + mesh.name + "' has a non-finite vertex");
  }
  if (!mesh.texture_bgr.empty() && mesh.texture_bgr.type() != CV_8UC3) {
    throw std::invalid_argument("renderer: mesh '" + mesh.name + "' texture must be CV_8UC3 (BGR)");
  }
  Impl& d = *impl_;
  const GlScope gl_scope(*d.context);
  GlApi& gl = d.gl;
  GpuMesh m;
  gl.GenVertexArrays(1, &m.vao);
  gl.BindVertexArray(m.vao);
  gl.GenBuffers(3, m.buffers);
  gl.BindBuffer(GL_ARRAY_BUFFER, m.buffers[0]);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.positions_m.size() * 3 * sizeof(float)),
                mesh.positions_m.data(), GL_STATIC_DRAW);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  gl.EnableVertexAttribArray(0);
  gl.BindBuffer(GL_ARRAY_BUFFER, m.buffers[1]);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.uvs.size() * 2 * sizeof(float)), mesh.uvs.data(),
                GL_STATIC_DRAW);
  gl.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  gl.EnableVertexAttribArray(1);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.buffers[2]);
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                mesh.indices.data(), GL_STATIC_DRAW);
  gl.BindVertexArray(0);
  m.index_count = static_cast<GLsizei>(mesh.indices.size());
  m.texture = mesh.texture_bgr.empty() ? d.white_texture : d.make_texture(mesh.texture_bgr, true);
  m.albedo_rgb = mesh.albedo_rgb;
  m.decal_layer = mesh.decal_layer;
  d.meshes.push_back(m);
  d.shadow_dirty = true;
  d.check("add_mesh");
}

void Renderer::set_projector_pose(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& T_projector_world) {
  const auto bad = intrinsics.violations("projector.");
  if (!bad.empty()) throw std::invalid_argument("renderer: " + bad.front());
  Impl& d = *impl_;
  const Eigen::Matrix4d clip = gl_clip_from_camera(intrinsics) * T_projector_world.matrix();
  if (!d.projector_posed || clip != d.projector_clip_from_world || intrinsics.width != d.projector_intrinsics.width ||
      intrinsics.height != d.projector_intrinsics.height) {
    d.shadow_dirty = true;
  }
  d.projector_intrinsics = intrinsics;
  d.projector_clip_from_world = clip;
  d.projector_posed = true;
}

void Renderer::set_projector_image(const cv::Mat& image_bgr) {
  if (image_bgr.empty() || image_bgr.type() != CV_8UC3) {
    throw std::invalid_argument("renderer: projector image must be a non-empty CV_8UC3 (BGR) image");
  }
  Impl& d = *impl_;
  const GlScope gl_scope(*d.context);
  d.gl.BindTexture(GL_TEXTURE_2D, d.projector_texture);
  const bool allocate = image_bgr.size() != d.projector_texture_size;
  d.upload(image_bgr, d.settings.projector_mipmaps, allocate);
  if (allocate) {
    const bool nearest = d.settings.projector_nearest && !d.settings.projector_mipmaps;
    d.gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                       d.settings.projector_mipmaps ? GL_LINEAR_MIPMAP_LINEAR
                       : nearest                    ? GL_NEAREST
                                                    : GL_LINEAR);
    d.gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, nearest ? GL_NEAREST : GL_LINEAR);
    if (d.settings.projector_mipmaps && d.max_anisotropy > 1.0F) {
      d.gl.TexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY, d.max_anisotropy);
    }
    d.projector_texture_size = image_bgr.size();
  }
  d.check("set_projector_image");
}

void Renderer::set_projector_enabled(bool enabled) { impl_->projector_enabled = enabled; }

RenderOutput Renderer::render(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& T_camera_world,
                              const Lighting& lighting, bool want_colour, bool want_depth) {
  RenderOutput out;
  render_into(intrinsics, T_camera_world, lighting, want_colour ? &out.colour_bgr : nullptr,
              want_depth ? &out.depth_m : nullptr);
  return out;
}

void Renderer::render_into(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& T_camera_world,
                           const Lighting& lighting, cv::Mat* colour_bgr, cv::Mat* depth_m) {
  const auto bad = intrinsics.violations("camera.");
  if (!bad.empty()) throw std::invalid_argument("renderer: " + bad.front());
  const bool want_colour = colour_bgr != nullptr;
  const bool want_depth = depth_m != nullptr;
  if (!want_colour && !want_depth) return;
  Impl& d = *impl_;
  const GlScope gl_scope(*d.context);
  GlApi& gl = d.gl;
  const bool projector_on = want_colour && d.projector_enabled && d.projector_posed;
  if (projector_on && d.shadow_dirty) d.render_shadow_map();

  const int w = intrinsics.width;
  const int h = intrinsics.height;
  Target& t = d.target(w, h);
  gl.BindFramebuffer(GL_FRAMEBUFFER, t.fbo);
  gl.Viewport(0, 0, w, h);
  const GLenum both[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  const GLenum depth_only[2] = {GL_NONE, GL_COLOR_ATTACHMENT1};
  gl.DrawBuffers(2, want_colour ? both : depth_only);
  const float black[4] = {0.0F, 0.0F, 0.0F, 1.0F};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float no_hit[4] = {nan, nan, nan, nan};
  if (want_colour) gl.ClearBufferfv(GL_COLOR, 0, black);
  gl.ClearBufferfv(GL_COLOR, 1, no_hit);
  gl.ClearDepth(1.0);
  gl.Clear(GL_DEPTH_BUFFER_BIT);
  gl.Enable(GL_DEPTH_TEST);

  const Eigen::Matrix4d clip_from_world = gl_clip_from_camera(intrinsics) * T_camera_world.matrix();
  if (want_colour) {
    for (auto& row : d.colour_programs)
      d.set_frame_uniforms(row[projector_on ? 1 : 0], clip_from_world, T_camera_world, lighting);
    gl.ActiveTexture(GL_TEXTURE1);
    gl.BindTexture(GL_TEXTURE_2D, d.projector_texture);
    gl.ActiveTexture(GL_TEXTURE2);
    gl.BindTexture(GL_TEXTURE_2D, d.shadow_fbo != 0 ? d.shadow_texture : d.white_texture);
  } else {
    gl.UseProgram(d.depth_program);
    d.set_uniform(d.depth_program, "u_clip_from_world", clip_from_world);
    d.set_uniform(d.depth_program, "u_camera_from_world", T_camera_world.matrix());
  }
  d.draw_meshes(want_colour, projector_on);

  if (want_colour) {
    colour_bgr->create(h, w, CV_8UC3);
    CV_Assert(colour_bgr->isContinuous());
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.ReadPixels(0, 0, w, h, GL_BGR, GL_UNSIGNED_BYTE, colour_bgr->data);
  }
  if (want_depth) {
    depth_m->create(h, w, CV_32F);
    CV_Assert(depth_m->isContinuous());
    gl.ReadBuffer(GL_COLOR_ATTACHMENT1);
    gl.ReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, depth_m->data);
  }
  d.check("render");
}

std::string Renderer::backend_description() const {
  Impl& d = *impl_;
  const GlScope gl_scope(*d.context);
  const auto* renderer = reinterpret_cast<const char*>(d.gl.GetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(d.gl.GetString(GL_VERSION));
  return d.context->description() + ", " + (renderer ? renderer : "?") + ", GL " + (version ? version : "?");
}

}  // namespace mpar::render
