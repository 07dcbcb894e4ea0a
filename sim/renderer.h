#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/camera_intrinsics.h"
#include "core/pose.h"
#include "sim/gl/gl_context.h"
#include "sim/mesh.h"
#include "sim/world_config.h"

namespace cogrec::sim {

// One placed copy of an uploaded mesh.
struct RenderInstance {
  int mesh_id = 0;
  RigidTransform X_WO = RigidTransform::Identity();  // mesh frame in the world
  std::uint16_t label = 0;                            // 0 = not an object
  // A closed mesh whose faces run counter-clockwise seen from outside, always seen from outside
  // (the room's boxes): its back faces are hidden by its front faces and are not drawn.
  bool cull_back_faces = false;
};

// What to draw for one view.
struct RenderRequest {
  CameraIntrinsics intrinsics;
  RigidTransform X_WC = RigidTransform::Identity();  // optical frame: x right, y down, z forward
  double near_m = 0.05;
  double far_m = 20.0;
  bool color = true;   // linear radiance RGB
  bool labels = true;  // instance label per pixel
  bool depth = true;   // depth along the optical axis
  // With depth alone: also the incidence cosine. Without it (and without colour and labels) the
  // view is drawn with no fragment shading at all and depth is read from the z-buffer.
  bool incidence = true;
};

// The ideal images of one view, row-major, row 0 at the top.
struct RenderImages {
  int width = 0;
  int height = 0;
  std::vector<float> radiance_rgb;   // linear RGB, 3 floats a pixel (when requested)
  std::vector<float> depth_m;        // z along the optical axis [m]; 0 where nothing was hit
  std::vector<float> cos_incidence;  // cosine between the surface normal and the viewing ray
  std::vector<std::uint16_t> labels; // when requested
};

// Draws textured, lit meshes offscreen with OpenGL 3.3 core into a framebuffer object and reads
// back colour, metric depth, incidence and instance labels. Owns its GL context.
class Renderer {
 public:
  // Throws GlContextError when the context cannot start.
  Renderer(GlContextKind kind, int width, int height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Uploads a mesh and its texture; returns its id.
  int AddMesh(const Mesh& mesh);
  void SetInstances(std::vector<RenderInstance> instances);
  void SetLights(const std::vector<LightConfig>& lights, double ambient);

  // Renders one view. The request's intrinsics must match the renderer's size.
  void Render(const RenderRequest& request, RenderImages* images);

  const std::string& context_description() const;
  GlContextKind context_kind() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cogrec::sim
