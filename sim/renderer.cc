#include "sim/renderer.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <string>

#include "core/input_error.h"

namespace cogrec::sim {
namespace {

constexpr int kMaxLights = 8;

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position_O;
layout(location = 1) in vec3 normal_O;
layout(location = 2) in vec2 uv;
uniform mat4 X_WO;
uniform mat4 X_CW;
uniform mat4 projection;
out vec3 p_W;
out vec3 n_W;
out vec2 tex_uv;
out float z_C;
void main() {
  vec4 world = X_WO * vec4(position_O, 1.0);
  vec4 camera = X_CW * world;
  p_W = world.xyz;
  n_W = mat3(X_WO) * normal_O;
  tex_uv = uv;
  z_C = camera.z;
  gl_Position = projection * camera;
}
)";

// Lambertian shading under point lights plus ambient; outputs linear radiance, depth along the
// optical axis with the incidence cosine, and the instance label. kLightCount is defined when the
// program is built: a loop of constant length unrolls, where a uniform-bounded one costs llvmpipe
// as much again as the rest of the shader.
constexpr const char* kFragmentShader = R"(
in vec3 p_W;
in vec3 n_W;
in vec2 tex_uv;
in float z_C;
uniform sampler2D albedo_texture;
uniform vec3 albedo_tint;
uniform vec3 camera_W;
uniform vec3 light_position_W[kLightCount + 1];
uniform vec3 light_rgb[kLightCount + 1];
uniform float ambient;
uniform uint label;
layout(location = 0) out vec4 radiance;
layout(location = 1) out vec2 depth_incidence;
layout(location = 2) out uint label_out;
void main() {
  vec3 n = normalize(n_W);
  vec3 to_camera = normalize(camera_W - p_W);
  // Closed meshes are seen from outside; a back face seen through a gap is lit like its front.
  if (dot(n, to_camera) < 0.0) n = -n;
  vec3 albedo = texture(albedo_texture, tex_uv).rgb * albedo_tint;
  vec3 light = vec3(ambient);
  for (int i = 0; i < kLightCount; ++i) {
    vec3 to_light = light_position_W[i] - p_W;
    float distance = length(to_light);
    // Inverse-square falloff normalised to 2 m, so intensity 1 is an ordinarily lit table.
    float falloff = 4.0 / max(distance * distance, 0.25);
    light += light_rgb[i] * max(dot(n, to_light / distance), 0.0) * falloff;
  }
  radiance = vec4(albedo * light, 1.0);
  depth_incidence = vec2(z_C, dot(n, to_camera));
  label_out = label;
}
)";

// Depth and incidence only, for the depth camera's and the projector's views.
constexpr const char* kGeometryFragmentShader = R"(
in vec3 p_W;
in vec3 n_W;
in vec2 tex_uv;
in float z_C;
uniform vec3 camera_W;
layout(location = 1) out vec2 depth_incidence;
void main() {
  depth_incidence = vec2(z_C, abs(dot(normalize(n_W), normalize(camera_W - p_W))));
}
)";

// Nothing to shade: the z-buffer alone holds the answer.
constexpr const char* kDepthOnlyFragmentShader = R"(
void main() {}
)";

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0, texture = 0;
  GLsizei index_count = 0;
  Eigen::Vector3f tint{1.0f, 1.0f, 1.0f};
};

Eigen::Matrix4f ToMatrix4f(const RigidTransform& X) { return X.matrix().cast<float>(); }

// Clip coordinates straight from the optical frame: pixel row v maps to GL window row v, so the
// framebuffer read back row by row is already the image with row 0 at the top.
Eigen::Matrix4f ProjectionFromIntrinsics(const CameraIntrinsics& K, double near_m, double far_m) {
  Eigen::Matrix4f P = Eigen::Matrix4f::Zero();
  P(0, 0) = static_cast<float>(2.0 * K.fx / K.width);
  P(0, 2) = static_cast<float>(2.0 * (K.cx + 0.5) / K.width - 1.0);
  P(1, 1) = static_cast<float>(2.0 * K.fy / K.height);
  P(1, 2) = static_cast<float>(2.0 * (K.cy + 0.5) / K.height - 1.0);
  P(2, 2) = static_cast<float>((far_m + near_m) / (far_m - near_m));
  P(2, 3) = static_cast<float>(-2.0 * far_m * near_m / (far_m - near_m));
  P(3, 2) = 1.0f;
  return P;
}

}  // namespace

struct Renderer::Impl {
  std::unique_ptr<GlContext> context;
  int width = 0;
  int height = 0;
  GLuint shaded_program = 0;    // colour, depth and labels
  GLuint geometry_program = 0;  // depth and incidence only
  GLuint depth_only_program = 0;  // the z-buffer only
  GLuint framebuffer = 0;
  GLuint radiance_buffer = 0, depth_buffer = 0, label_buffer = 0, zbuffer = 0;
  GLuint white_texture = 0;
  std::vector<GpuMesh> meshes;
  std::vector<RenderInstance> instances;
  std::vector<LightConfig> lights;
  double ambient = 0.15;
  std::vector<float> depth_scratch;  // read-back buffers kept from frame to frame
  std::vector<float> rgba_scratch;
  std::vector<std::pair<double, std::size_t>> draw_order;

  const GladGLContext& gl() const { return context->gl(); }

  // Render's phases, in order.
  // The framebuffer bound with the attachments `request` asks for, cleared; depth test and
  // culling set up.
  void ClearTargets(const RenderRequest& request, bool depth_only) {
    const auto& g = gl();
    g.BindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    g.Viewport(0, 0, width, height);
    const bool depth_attachment = request.depth && !depth_only;
    const GLenum draw_buffers[] = {request.color ? GL_COLOR_ATTACHMENT0 : GLenum(GL_NONE),
                                   depth_attachment ? GL_COLOR_ATTACHMENT1 : GLenum(GL_NONE),
                                   request.labels ? GL_COLOR_ATTACHMENT2 : GLenum(GL_NONE)};
    g.DrawBuffers(3, draw_buffers);
    const float zero4[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    const GLuint zero_label[4] = {0, 0, 0, 0};
    const float far_depth = 1.0f;
    if (request.color) g.ClearBufferfv(GL_COLOR, 0, zero4);
    if (depth_attachment) g.ClearBufferfv(GL_COLOR, 1, zero4);
    if (request.labels) g.ClearBufferuiv(GL_COLOR, 2, zero_label);
    g.ClearBufferfv(GL_DEPTH, 0, &far_depth);
    g.Enable(GL_DEPTH_TEST);
    g.DepthFunc(GL_LESS);
    // The projection keeps the optical frame's y (down) as window rows, which mirrors the image:
    // a face counter-clockwise seen from outside is clockwise in window coordinates.
    g.FrontFace(GL_CW);
    g.CullFace(GL_BACK);
  }

  // `program` in use with the camera's pose and projection, and with `shaded`, the lights.
  void SetViewUniforms(const RenderRequest& request, GLuint program, bool shaded) {
    const auto& g = gl();
    auto uniform = [&](const char* name) { return g.GetUniformLocation(program, name); };
    g.UseProgram(program);
    const Eigen::Matrix4f X_CW = ToMatrix4f(request.X_WC.inverse());
    const Eigen::Matrix4f projection =
        ProjectionFromIntrinsics(request.intrinsics, request.near_m, request.far_m);
    g.UniformMatrix4fv(uniform("X_CW"), 1, GL_FALSE, X_CW.data());
    g.UniformMatrix4fv(uniform("projection"), 1, GL_FALSE, projection.data());
    const Eigen::Vector3f camera_W = request.X_WC.translation().cast<float>();
    g.Uniform3fv(uniform("camera_W"), 1, camera_W.data());
    if (!shaded) return;
    std::vector<float> light_positions, light_rgb;
    for (const auto& light : lights) {
      for (int k = 0; k < 3; ++k) {
        light_positions.push_back(static_cast<float>(light.position_m[k]));
        light_rgb.push_back(static_cast<float>(light.rgb[k] * light.intensity));
      }
    }
    const GLsizei light_count = static_cast<GLsizei>(lights.size());
    if (light_count > 0) {
      g.Uniform3fv(uniform("light_position_W"), light_count, light_positions.data());
      g.Uniform3fv(uniform("light_rgb"), light_count, light_rgb.data());
    }
    g.Uniform1f(uniform("ambient"), static_cast<float>(ambient));
    g.Uniform1i(uniform("albedo_texture"), 0);
    g.ActiveTexture(GL_TEXTURE0);
  }

  // Every instance, nearest first, so that early depth testing skips shading hidden fragments.
  void DrawInstances(const RenderRequest& request, GLuint program, bool shaded) {
    const auto& g = gl();
    const GLint X_WO_location = g.GetUniformLocation(program, "X_WO");
    const GLint tint_location = g.GetUniformLocation(program, "albedo_tint");
    const GLint label_location = g.GetUniformLocation(program, "label");
    draw_order.resize(instances.size());
    for (std::size_t k = 0; k < instances.size(); ++k) {
      draw_order[k] = {(instances[k].X_WO.translation() - request.X_WC.translation()).norm(), k};
    }
    std::sort(draw_order.begin(), draw_order.end());
    for (const auto& [distance, k] : draw_order) {
      const RenderInstance& instance = instances[k];
      const GpuMesh& mesh = meshes[instance.mesh_id];
      const Eigen::Matrix4f X_WO = ToMatrix4f(instance.X_WO);
      g.UniformMatrix4fv(X_WO_location, 1, GL_FALSE, X_WO.data());
      if (shaded) {
        g.Uniform3fv(tint_location, 1, mesh.tint.data());
        g.Uniform1ui(label_location, instance.label);
        g.BindTexture(GL_TEXTURE_2D, mesh.texture != 0 ? mesh.texture : white_texture);
      }
      // Open or badly wound meshes are drawn from both sides.
      if (instance.cull_back_faces) {
        g.Enable(GL_CULL_FACE);
      } else {
        g.Disable(GL_CULL_FACE);
      }
      g.BindVertexArray(mesh.vao);
      g.DrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
    }
    g.BindVertexArray(0);
  }

  // The images `request` asks for read back into `images` (the others emptied).
  void ReadBack(const RenderRequest& request, bool depth_only, RenderImages* images) {
    const auto& g = gl();
    g.BindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    CheckFramebufferBound();
    g.PixelStorei(GL_PACK_ALIGNMENT, 1);
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    images->width = width;
    images->height = height;
    if (request.color) {
      rgba_scratch.resize(pixels * 4);
      g.ReadBuffer(GL_COLOR_ATTACHMENT0);
      g.ReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rgba_scratch.data());
      images->radiance_rgb.resize(pixels * 3);
      for (std::size_t i = 0; i < pixels; ++i) {
        std::memcpy(&images->radiance_rgb[3 * i], &rgba_scratch[4 * i], 3 * sizeof(float));
      }
    } else {
      images->radiance_rgb.clear();
    }
    if (depth_only) {
      // Window depth back to z along the optical axis; the far plane means nothing was hit.
      depth_scratch.resize(pixels);
      g.ReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, depth_scratch.data());
      const double n = request.near_m, f = request.far_m;
      const float a = static_cast<float>((f + n) / (f - n));
      const float b = static_cast<float>(-2.0 * f * n / (f - n));
      images->depth_m.resize(pixels);
      for (std::size_t i = 0; i < pixels; ++i) {
        const float window = depth_scratch[i];
        images->depth_m[i] = window >= 1.0f ? 0.0f : b / (2.0f * window - 1.0f - a);
      }
      images->cos_incidence.clear();
    } else if (request.depth) {
      depth_scratch.resize(pixels * 2);
      g.ReadBuffer(GL_COLOR_ATTACHMENT1);
      g.ReadPixels(0, 0, width, height, GL_RG, GL_FLOAT, depth_scratch.data());
      images->depth_m.resize(pixels);
      images->cos_incidence.resize(pixels);
      for (std::size_t i = 0; i < pixels; ++i) {
        images->depth_m[i] = depth_scratch[2 * i];
        images->cos_incidence[i] = depth_scratch[2 * i + 1];
      }
    } else {
      images->depth_m.clear();
      images->cos_incidence.clear();
    }
    if (request.labels) {
      images->labels.resize(pixels);
      g.ReadBuffer(GL_COLOR_ATTACHMENT2);
      g.ReadPixels(0, 0, width, height, GL_RED_INTEGER, GL_UNSIGNED_SHORT, images->labels.data());
    } else {
      images->labels.clear();
    }
  }


  GLuint CompileShader(GLenum type, const char* source) {
    GLuint shader = gl().CreateShader(type);
    gl().ShaderSource(shader, 1, &source, nullptr);
    gl().CompileShader(shader);
    GLint ok = 0;
    gl().GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      std::array<char, 2048> log{};
      gl().GetShaderInfoLog(shader, log.size(), nullptr, log.data());
      COGREC_CHECK(false, std::string("shader compilation failed: ") + log.data());
    }
    return shader;
  }

  GLuint BuildProgram(const char* fragment_body, int light_count) {
    const std::string fragment_source = "#version 330 core\n#define kLightCount " +
                                        std::to_string(light_count) + "\n" + fragment_body;
    GLuint vs = CompileShader(GL_VERTEX_SHADER, kVertexShader);
    GLuint fs = CompileShader(GL_FRAGMENT_SHADER, fragment_source.c_str());
    GLuint program = gl().CreateProgram();
    gl().AttachShader(program, vs);
    gl().AttachShader(program, fs);
    gl().LinkProgram(program);
    GLint ok = 0;
    gl().GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      std::array<char, 2048> log{};
      gl().GetProgramInfoLog(program, log.size(), nullptr, log.data());
      COGREC_CHECK(false, std::string("shader link failed: ") + log.data());
    }
    gl().DeleteShader(vs);
    gl().DeleteShader(fs);
    return program;
  }

  GLuint MakeColorBuffer(GLenum internal_format) {
    GLuint buffer = 0;
    gl().GenRenderbuffers(1, &buffer);
    gl().BindRenderbuffer(GL_RENDERBUFFER, buffer);
    gl().RenderbufferStorage(GL_RENDERBUFFER, internal_format, width, height);
    return buffer;
  }

  void BuildFramebuffer() {
    gl().GenFramebuffers(1, &framebuffer);
    gl().BindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    radiance_buffer = MakeColorBuffer(GL_RGBA16F);
    depth_buffer = MakeColorBuffer(GL_RG32F);
    label_buffer = MakeColorBuffer(GL_R16UI);
    zbuffer = MakeColorBuffer(GL_DEPTH_COMPONENT32F);
    gl().FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                 radiance_buffer);
    gl().FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER,
                                 depth_buffer);
    gl().FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, GL_RENDERBUFFER,
                                 label_buffer);
    gl().FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, zbuffer);
    const GLenum status = gl().CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw GlContextError(ToString(context->kind()) +
                           ": offscreen framebuffer incomplete (status " +
                           std::to_string(status) + ")");
    }
  }

  // Before reading pixels: the offscreen framebuffer must really be the one bound for reading.
  void CheckFramebufferBound() const {
    GLint bound = 0;
    gl().GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &bound);
    COGREC_CHECK(static_cast<GLuint>(bound) == framebuffer,
                 "offscreen framebuffer is not bound before reading pixels");
    COGREC_CHECK(gl().CheckFramebufferStatus(GL_READ_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE,
                 "offscreen framebuffer is incomplete before reading pixels");
  }

  GLuint UploadTexture(int w, int h, const std::uint8_t* rgb) {
    GLuint texture = 0;
    gl().GenTextures(1, &texture);
    gl().BindTexture(GL_TEXTURE_2D, texture);
    gl().PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl().TexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, w, h, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb);
    gl().GenerateMipmap(GL_TEXTURE_2D);
    gl().TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
    gl().TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl().TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    gl().TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    return texture;
  }
};

Renderer::Renderer(GlContextKind kind, int width, int height) : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0) {
    throw InputError("renderer: image size must be positive, got " + std::to_string(width) +
                     " x " + std::to_string(height));
  }
  impl_->context = MakeGlContext(kind);
  impl_->width = width;
  impl_->height = height;
  impl_->shaded_program = impl_->BuildProgram(kFragmentShader, 0);
  impl_->geometry_program = impl_->BuildProgram(kGeometryFragmentShader, 0);
  impl_->depth_only_program = impl_->BuildProgram(kDepthOnlyFragmentShader, 0);
  impl_->BuildFramebuffer();
  const std::uint8_t white[3] = {255, 255, 255};
  impl_->white_texture = impl_->UploadTexture(1, 1, white);
}

Renderer::~Renderer() {
  auto& gl = impl_->gl();
  impl_->context->MakeCurrent();
  for (auto& mesh : impl_->meshes) {
    gl.DeleteVertexArrays(1, &mesh.vao);
    gl.DeleteBuffers(1, &mesh.vbo);
    gl.DeleteBuffers(1, &mesh.ebo);
    if (mesh.texture != 0) gl.DeleteTextures(1, &mesh.texture);
  }
  gl.DeleteTextures(1, &impl_->white_texture);
  const GLuint buffers[] = {impl_->radiance_buffer, impl_->depth_buffer, impl_->label_buffer,
                            impl_->zbuffer};
  gl.DeleteRenderbuffers(4, buffers);
  gl.DeleteFramebuffers(1, &impl_->framebuffer);
  gl.DeleteProgram(impl_->shaded_program);
  gl.DeleteProgram(impl_->geometry_program);
  gl.DeleteProgram(impl_->depth_only_program);
}

const std::string& Renderer::context_description() const {
  return impl_->context->description();
}

GlContextKind Renderer::context_kind() const { return impl_->context->kind(); }

int Renderer::AddMesh(const Mesh& mesh) {
  impl_->context->MakeCurrent();
  auto& gl = impl_->gl();
  COGREC_CHECK(mesh.positions.size() == mesh.normals.size(), "mesh normals missing");
  std::vector<float> vertices;
  vertices.reserve(mesh.positions.size() * 8);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const Eigen::Vector2f uv = i < mesh.uvs.size() ? mesh.uvs[i] : Eigen::Vector2f::Zero();
    vertices.insert(vertices.end(), {mesh.positions[i].x(), mesh.positions[i].y(),
                                     mesh.positions[i].z(), mesh.normals[i].x(),
                                     mesh.normals[i].y(), mesh.normals[i].z(), uv.x(), uv.y()});
  }
  GpuMesh gpu;
  gl.GenVertexArrays(1, &gpu.vao);
  gl.BindVertexArray(gpu.vao);
  gl.GenBuffers(1, &gpu.vbo);
  gl.BindBuffer(GL_ARRAY_BUFFER, gpu.vbo);
  gl.BufferData(GL_ARRAY_BUFFER, vertices.size() * sizeof(float), vertices.data(),
                GL_STATIC_DRAW);
  gl.GenBuffers(1, &gpu.ebo);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.ebo);
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, mesh.indices.size() * sizeof(std::uint32_t),
                mesh.indices.data(), GL_STATIC_DRAW);
  const GLsizei stride = 8 * sizeof(float);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
  gl.EnableVertexAttribArray(1);
  gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                         reinterpret_cast<void*>(3 * sizeof(float)));
  gl.EnableVertexAttribArray(2);
  gl.VertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                         reinterpret_cast<void*>(6 * sizeof(float)));
  gl.BindVertexArray(0);
  gpu.index_count = static_cast<GLsizei>(mesh.indices.size());
  if (!mesh.texture_rgb.empty()) {
    // Mesh textures store row 0 at v = 1; GL's first row is t = 0.
    const std::size_t row_bytes = static_cast<std::size_t>(mesh.texture_width) * 3;
    std::vector<std::uint8_t> flipped(mesh.texture_rgb.size());
    for (int row = 0; row < mesh.texture_height; ++row) {
      std::memcpy(&flipped[row * row_bytes],
                  &mesh.texture_rgb[(mesh.texture_height - 1 - row) * row_bytes], row_bytes);
    }
    gpu.texture = impl_->UploadTexture(mesh.texture_width, mesh.texture_height, flipped.data());
  } else {
    gpu.tint = mesh.diffuse_rgb;
  }
  impl_->meshes.push_back(gpu);
  return static_cast<int>(impl_->meshes.size()) - 1;
}

void Renderer::SetInstances(std::vector<RenderInstance> instances) {
  for (const auto& instance : instances) {
    COGREC_CHECK(instance.mesh_id >= 0 &&
                     instance.mesh_id < static_cast<int>(impl_->meshes.size()),
                 "render instance names an unknown mesh");
  }
  impl_->instances = std::move(instances);
}

void Renderer::SetLights(const std::vector<LightConfig>& lights, double ambient) {
  COGREC_CHECK(lights.size() <= kMaxLights, "too many lights for the shader");
  if (lights.size() != impl_->lights.size()) {
    impl_->context->MakeCurrent();
    impl_->gl().DeleteProgram(impl_->shaded_program);
    impl_->shaded_program =
        impl_->BuildProgram(kFragmentShader, static_cast<int>(lights.size()));
  }
  impl_->lights = lights;
  impl_->ambient = ambient;
}

void Renderer::Render(const RenderRequest& request, RenderImages* images) {
  Impl& r = *impl_;
  COGREC_CHECK(request.intrinsics.width == r.width && request.intrinsics.height == r.height,
               "render request size differs from the renderer's");
  COGREC_CHECK(request.color || request.labels || request.depth, "render request asks nothing");
  r.context->MakeCurrent();
  const bool depth_only = request.depth && !request.incidence && !request.color && !request.labels;
  r.ClearTargets(request, depth_only);
  const bool shaded = request.color || request.labels;
  const GLuint program =
      shaded ? r.shaded_program : (depth_only ? r.depth_only_program : r.geometry_program);
  r.SetViewUniforms(request, program, shaded);
  r.DrawInstances(request, program, shaded);
  r.ReadBack(request, depth_only, images);
  COGREC_CHECK(r.gl().GetError() == GL_NO_ERROR, "OpenGL error while rendering a view");
}

}  // namespace cogrec::sim
