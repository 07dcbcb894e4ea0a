#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/rgbd_frame.h"
#include "sim/catalogue.h"
#include "sim/gl/gl_context.h"
#include "sim/kinect_model.h"
#include "sim/physics_world.h"
#include "sim/renderer.h"
#include "sim/robot_model.h"
#include "sim/world_config.h"

namespace cogrec::sim {

struct TestBenchOptions {
  GlContextKind context = GlContextKind::kOsmesa;
  // Overrides of the world file's seed and of kinect.ideal.
  std::optional<unsigned> seed;
  std::optional<bool> ideal;
};

// One simulated capture: what the robot gets (frame), and the ground-truth instance labels on the
// RGB grid (0 = no object, k = objects()[k-1]) that only the evaluator and tests may read.
struct SimFrame {
  RgbdFrame frame;
  std::vector<std::uint16_t> labels;
};

// The headless test bench: the settled Bullet world of a world file, the robot from its URDF and
// a Kinect v1 rendered offscreen with its sensor effects.
class TestBench {
 public:
  // Loads the catalogue, meshes and URDF, settles the physics and starts the renderer. Throws
  // InputError on bad files and GlContextError when the GL backend cannot start.
  TestBench(WorldConfig world, const TestBenchOptions& options);
  ~TestBench();
  TestBench(const TestBench&) = delete;
  TestBench& operator=(const TestBench&) = delete;

  const WorldConfig& world() const { return world_; }
  const RobotModel& robot() const { return robot_; }
  const PhysicsWorld& physics() const { return *physics_; }
  const KinectModel& kinect() const { return kinect_; }
  const Renderer& renderer() const { return *renderer_; }
  unsigned seed() const { return seed_; }
  // Ground truth for evaluators: the centre of an object's mesh bounding box in the world [m].
  Eigen::Vector3d ObjectCentreW(const SettledObject& object) const;
  // Ground truth for evaluators: the bounding box of an object model's mesh in its own frame O
  // [m] (the world's models only).
  const Eigen::AlignedBox3d& ModelBoundsO(const std::string& model) const {
    return mesh_bounds_O_.at(model);
  }

  // Ground truth for evaluators: how many pixels of the RGB camera at X_WC (the optical frame a
  // capture reports) show the object labelled `label` when it is drawn alone, with nothing in
  // front of it: its unoccluded size in that view. The bench's frames are not affected.
  int UnoccludedPixelCount(int label, const RigidTransform& X_WC);

  // Ground truth for evaluators: the instance labels of the whole scene seen by the RGB camera at
  // X_WC (no sensor effects, no colour or depth drawn). The bench's frames are not affected.
  std::vector<std::uint16_t> RenderLabels(const RigidTransform& X_WC);

  // Starts the frame sequence again at frame 0: the next captures are those of a bench just
  // built from the same world and seed.
  void RestartFrames() { frame_count_ = 0; }

  // Renders the Kinect for a base pose and pan/tilt [rad]. Frame k of the bench draws its noise
  // from (seed, k): the same sequence of captures gives the same frames.
  SimFrame Capture(const BasePose2d& base, double pan_rad, double tilt_rad);

  // The three ideal views a capture renders, for benchmarks that time the stages apart.
  struct Views {
    RenderImages rgb, depth, projector;
    // For each depth pixel, the depth-view pixel its reading comes from (a capture's scratch).
    std::vector<std::uint32_t> depth_source;
    // Wall time of each view, drawn and read back [ms].
    double rgb_ms = 0.0, depth_ms = 0.0, projector_ms = 0.0;
  };
  void RenderViews(const BasePose2d& base, double pan_rad, double tilt_rad, Views* views,
                   RigidTransform* X_WC, RigidTransform* X_WD);
  // Applies the Kinect model to rendered views; `out` keeps its buffers from call to call.
  void ApplySensor(const Views& views, const RigidTransform& X_WC, const RigidTransform& X_WD,
                   std::uint64_t noise_seed, SimFrame* out);

  // Where a pipelined capture's Kinect model spent its time [ms] (the views' times are in
  // Views): the depth stages (noise, shadows, quantisation, registration) on a worker while the
  // RGB view is drawn, and the RGB stage after it.
  struct CaptureTimings {
    double depth_sensor_ms = 0.0, rgb_sensor_ms = 0.0;
  };
  // The same frame as RenderViews followed by ApplySensor, bit for bit, with the depth stages
  // overlapping the RGB view. `views` and `out` keep their buffers from call to call.
  void CaptureInto(const BasePose2d& base, double pan_rad, double tilt_rad,
                   std::uint64_t noise_seed, Views* views, SimFrame* out,
                   CaptureTimings* timings = nullptr);

 private:
  double RenderTimed(const RenderRequest& request, RenderImages* images);
  RenderRequest DepthGridRequest(const RigidTransform& X_WC, bool incidence) const;
  void RenderRgbView(const RigidTransform& X_WC, Views* views);
  void RenderDepthView(const RigidTransform& X_WD, Views* views);
  void RenderProjectorView(const RigidTransform& X_WD, Views* views);
  // The frame's intrinsics and camera poses.
  void SetFrameGeometry(const RigidTransform& X_WC, const RigidTransform& X_WD,
                        RgbdFrame* frame) const;

  WorldConfig world_;
  unsigned seed_;
  RobotModel robot_;
  KinectModel kinect_;
  std::unique_ptr<PhysicsWorld> physics_;
  std::unique_ptr<Renderer> renderer_;
  std::vector<RenderInstance> instances_;  // everything the renderer draws
  std::uint64_t frame_count_ = 0;
  std::map<std::string, Eigen::AlignedBox3d> mesh_bounds_O_;  // bounding box per model
};

}  // namespace cogrec::sim
