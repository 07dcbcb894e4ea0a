#include "sim/test_bench.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <future>
#include <thread>

#include "core/input_error.h"
#include "sim/furniture.h"

namespace cogrec::sim {
namespace {

// Floor, walls and tables: static furniture, label 0, as physics lays them out.
void AddFurniture(const WorldConfig& world, Renderer* renderer,
                  std::vector<RenderInstance>* instances) {
  for (const FurnitureBox& box : FurnitureBoxes(world)) {
    const Eigen::Vector3f rgb = Eigen::Vector3d(box.rgb[0], box.rgb[1], box.rgb[2]).cast<float>();
    instances->push_back(
        {renderer->AddMesh(MakeBoxMesh(box.size_m.cast<float>(), rgb)), box.X_WB, 0,
         /*cull_back_faces=*/true});
  }
}

}  // namespace

TestBench::TestBench(WorldConfig world, const TestBenchOptions& options)
    : world_(std::move(world)),
      seed_(options.seed.value_or(world_.seed)),
      robot_(RobotModel::Load(world_.robot.urdf_path)),
      kinect_([&] {
        KinectParams params = world_.kinect;
        if (options.ideal) params.ideal = *options.ideal;
        return params;
      }()) {
  world_.seed = seed_;
  const Catalogue catalogue = LoadCatalogue(world_.catalogue_path);
  std::map<std::string, Mesh> meshes;
  for (const ObjectConfig& object : world_.objects) {
    if (meshes.count(object.model) == 0) {
      meshes.emplace(object.model, LoadMesh(catalogue.Get(object.model, world_.file).mesh_path));
    }
  }
  physics_ = std::make_unique<PhysicsWorld>(world_, catalogue, meshes, robot_.base_radius_m(),
                                            robot_.height_m());
  renderer_ = std::make_unique<Renderer>(options.context, kinect_.params().width,
                                         kinect_.params().height);
  std::vector<RenderInstance> instances;
  AddFurniture(world_, renderer_.get(), &instances);
  std::map<std::string, int> mesh_ids;
  for (const auto& [name, mesh] : meshes) {
    mesh_ids[name] = renderer_->AddMesh(mesh);
    mesh_bounds_O_[name] = Eigen::AlignedBox3d(mesh.BoundsMin().cast<double>(),
                                               mesh.BoundsMax().cast<double>());
  }
  for (const SettledObject& object : physics_->objects()) {
    instances.push_back(
        {mesh_ids.at(object.model), object.X_WO, static_cast<std::uint16_t>(object.label_id)});
  }
  instances_ = instances;
  renderer_->SetInstances(std::move(instances));
  renderer_->SetLights(world_.lights, world_.ambient);
}

int TestBench::UnoccludedPixelCount(int label, const RigidTransform& X_WC) {
  std::vector<RenderInstance> alone;
  for (const RenderInstance& instance : instances_) {
    if (instance.label != 0 && instance.label == label) alone.push_back(instance);
  }
  if (alone.empty()) return 0;
  // The object alone, then the whole scene again, also when the render throws.
  renderer_->SetInstances(std::move(alone));
  std::vector<std::uint16_t> labels;
  try {
    labels = RenderLabels(X_WC);
  } catch (...) {
    renderer_->SetInstances(instances_);
    throw;
  }
  renderer_->SetInstances(instances_);
  return static_cast<int>(std::count(labels.begin(), labels.end(), label));
}

std::vector<std::uint16_t> TestBench::RenderLabels(const RigidTransform& X_WC) {
  RenderRequest request;
  request.intrinsics = kinect_.rgb_intrinsics();
  request.X_WC = X_WC;
  request.color = false;
  request.depth = false;
  RenderImages images;
  renderer_->Render(request, &images);
  return std::move(images.labels);
}

TestBench::~TestBench() = default;

Eigen::Vector3d TestBench::ObjectCentreW(const SettledObject& object) const {
  return object.X_WO * mesh_bounds_O_.at(object.model).center();
}

namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

}  // namespace

// Draws one view into `images` and returns its wall time, drawn and read back [ms].
double TestBench::RenderTimed(const RenderRequest& request, RenderImages* images) {
  const auto start = Clock::now();
  renderer_->Render(request, images);
  return MsSince(start);
}

// The RGB camera's view: radiance and labels, no depth.
void TestBench::RenderRgbView(const RigidTransform& X_WC, Views* views) {
  RenderRequest request;
  request.intrinsics = kinect_.rgb_intrinsics();
  request.X_WC = X_WC;
  request.depth = false;
  views->rgb_ms = RenderTimed(request, &views->rgb);
}

// Depth on the depth camera's grid, seen from X_WC: the depth camera's own view (with the
// incidence) or the IR projector's (depth only).
RenderRequest TestBench::DepthGridRequest(const RigidTransform& X_WC, bool incidence) const {
  RenderRequest request;
  request.intrinsics = kinect_.depth_intrinsics();
  request.X_WC = X_WC;
  request.color = false;
  request.labels = false;
  request.incidence = incidence;
  return request;
}

void TestBench::RenderDepthView(const RigidTransform& X_WD, Views* views) {
  views->depth_ms = RenderTimed(DepthGridRequest(X_WD, /*incidence=*/true), &views->depth);
}

// The projector's view, for the projector shadow; none in ideal mode.
void TestBench::RenderProjectorView(const RigidTransform& X_WD, Views* views) {
  views->projector_ms = 0.0;
  if (kinect_.params().ideal) return;
  views->projector_ms =
      RenderTimed(DepthGridRequest(X_WD * kinect_.X_DP(), /*incidence=*/false), &views->projector);
}

void TestBench::RenderViews(const BasePose2d& base, double pan_rad, double tilt_rad,
                            Views* views, RigidTransform* X_WC, RigidTransform* X_WD) {
  const RigidTransform X_WB = base.ToTransform();
  *X_WC = robot_.X_WRgb(X_WB, pan_rad, tilt_rad);
  *X_WD = robot_.X_WDepth(X_WB, pan_rad, tilt_rad);
  RenderRgbView(*X_WC, views);
  RenderDepthView(*X_WD, views);
  RenderProjectorView(*X_WD, views);
}

void TestBench::ApplySensor(const Views& views, const RigidTransform& X_WC,
                            const RigidTransform& X_WD, std::uint64_t noise_seed, SimFrame* out) {
  RgbdFrame& frame = out->frame;
  SetFrameGeometry(X_WC, X_WD, &frame);
  kinect_.MakeDepth(views.depth, kinect_.params().ideal ? views.depth : views.projector,
                    noise_seed, &frame.raw_disparity, &frame.depth_raw_m);
  kinect_.RegisterDepth(frame.depth_raw_m, X_WC.inverse() * X_WD, &frame.depth_registered_m);
  kinect_.MakeRgb(views.rgb, noise_seed, &frame.rgb);
  out->labels = views.rgb.labels;
}

void TestBench::SetFrameGeometry(const RigidTransform& X_WC, const RigidTransform& X_WD,
                                 RgbdFrame* frame) const {
  frame->rgb_intrinsics = kinect_.rgb_intrinsics();
  frame->depth_intrinsics = kinect_.depth_intrinsics();
  frame->X_WC = X_WC;
  frame->X_WD = X_WD;
}

// One core draws (depth view, projector view, RGB view) while a worker runs the depth stages as
// soon as their inputs exist: the readings after the depth view, the projector shadow after the
// projector view, then the registration. The RGB stage follows the RGB view on the GL thread.
void TestBench::CaptureInto(const BasePose2d& base, double pan_rad, double tilt_rad,
                            std::uint64_t noise_seed, Views* views, SimFrame* out,
                            CaptureTimings* timings) {
  const RigidTransform X_WB = base.ToTransform();
  const RigidTransform X_WC = robot_.X_WRgb(X_WB, pan_rad, tilt_rad);
  const RigidTransform X_WD = robot_.X_WDepth(X_WB, pan_rad, tilt_rad);
  RgbdFrame& frame = out->frame;
  SetFrameGeometry(X_WC, X_WD, &frame);
  RenderDepthView(X_WD, views);

  // The worker reads views->depth and, once projector_ready, views->projector; it writes only
  // the frame's depth fields and views->depth_source. The GL thread writes the other views.
  std::promise<void> projector_ready;
  std::shared_future<void> projector_done = projector_ready.get_future().share();
  double depth_sensor_ms = 0.0;
  std::exception_ptr depth_error;
  std::thread depth_worker([&] {
    try {
      const auto start = Clock::now();
      // One thread each: the other core is drawing.
      kinect_.MakeUnshadowedDepth(views->depth, noise_seed, &frame.raw_disparity,
                                  &frame.depth_raw_m, &views->depth_source, 1);
      depth_sensor_ms = MsSince(start);
      projector_done.get();  // rethrows when the projector view failed
      const auto resumed = Clock::now();
      kinect_.ApplyProjectorShadow(views->depth, views->projector, views->depth_source,
                                   &frame.raw_disparity, &frame.depth_raw_m, 1);
      kinect_.RegisterDepth(frame.depth_raw_m, X_WC.inverse() * X_WD, &frame.depth_registered_m,
                            1);
      depth_sensor_ms += MsSince(resumed);
    } catch (...) {
      depth_error = std::current_exception();
    }
  });
  try {
    try {
      RenderProjectorView(X_WD, views);
    } catch (...) {
      projector_ready.set_exception(std::current_exception());
      throw;
    }
    projector_ready.set_value();
    RenderRgbView(X_WC, views);
  } catch (...) {
    depth_worker.join();
    throw;
  }
  // The RGB stage on this thread while the worker finishes the depth stages.
  const auto start = Clock::now();
  kinect_.MakeRgb(views->rgb, noise_seed, &frame.rgb, 1);
  out->labels = views->rgb.labels;
  const double rgb_sensor_ms = MsSince(start);
  depth_worker.join();
  if (depth_error) std::rethrow_exception(depth_error);
  if (timings != nullptr) *timings = {depth_sensor_ms, rgb_sensor_ms};
}

SimFrame TestBench::Capture(const BasePose2d& base, double pan_rad, double tilt_rad) {
  const std::uint64_t noise_seed = (static_cast<std::uint64_t>(seed_) << 32) ^ frame_count_;
  Views views;
  SimFrame frame;
  CaptureInto(base, pan_rad, tilt_rad, noise_seed, &views, &frame);
  // Both streams at the bench's own frame clock; SimBackend puts them on its simulated time.
  frame.frame.rgb_time_s = static_cast<double>(frame_count_) / kinect_.params().frame_rate_hz;
  frame.frame.depth_time_s = frame.frame.rgb_time_s;
  ++frame_count_;
  return frame;
}

}  // namespace cogrec::sim
