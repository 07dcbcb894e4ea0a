#include "sim/test_bench.h"

#include <chrono>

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
        {renderer->AddMesh(MakeBoxMesh(box.size_m.cast<float>(), rgb)), box.X_WB, 0});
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
    mesh_centre_O_[name] = 0.5 * (mesh.BoundsMin() + mesh.BoundsMax()).cast<double>();
  }
  for (const SettledObject& object : physics_->objects()) {
    instances.push_back(
        {mesh_ids.at(object.model), object.X_WO, static_cast<std::uint16_t>(object.label_id)});
  }
  renderer_->SetInstances(std::move(instances));
  renderer_->SetLights(world_.lights, world_.ambient);
}

TestBench::~TestBench() = default;

Eigen::Vector3d TestBench::ObjectCentreW(const SettledObject& object) const {
  return object.X_WO * mesh_centre_O_.at(object.model);
}

void TestBench::RenderViews(const BasePose2d& base, double pan_rad, double tilt_rad,
                            Views* views, RigidTransform* X_WC, RigidTransform* X_WD) {
  const RigidTransform X_WB = base.ToTransform();
  *X_WC = robot_.X_WRgb(X_WB, pan_rad, tilt_rad);
  *X_WD = robot_.X_WDepth(X_WB, pan_rad, tilt_rad);

  RenderRequest rgb_request;
  rgb_request.intrinsics = kinect_.rgb_intrinsics();
  rgb_request.X_WC = *X_WC;
  rgb_request.depth = false;
  using Clock = std::chrono::steady_clock;
  auto elapsed_ms = [](Clock::time_point since) {
    return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
  };
  auto start = Clock::now();
  renderer_->Render(rgb_request, &views->rgb);
  views->rgb_ms = elapsed_ms(start);

  RenderRequest depth_request;
  depth_request.intrinsics = kinect_.depth_intrinsics();
  depth_request.X_WC = *X_WD;
  depth_request.color = false;
  depth_request.labels = false;
  start = Clock::now();
  renderer_->Render(depth_request, &views->depth);
  views->depth_ms = elapsed_ms(start);
  if (!kinect_.params().ideal) {
    RenderRequest projector_request = depth_request;
    projector_request.X_WC = *X_WD * kinect_.X_DP();
    projector_request.incidence = false;
    start = Clock::now();
    renderer_->Render(projector_request, &views->projector);
    views->projector_ms = elapsed_ms(start);
  }
}

void TestBench::ApplySensor(const Views& views, const RigidTransform& X_WC,
                            const RigidTransform& X_WD, std::uint64_t noise_seed, SimFrame* out) {
  RgbdFrame& frame = out->frame;
  frame.rgb_intrinsics = kinect_.rgb_intrinsics();
  frame.depth_intrinsics = kinect_.depth_intrinsics();
  frame.X_WC = X_WC;
  frame.X_WD = X_WD;
  kinect_.MakeDepth(views.depth, kinect_.params().ideal ? views.depth : views.projector,
                    noise_seed, &frame.raw_disparity, &frame.depth_raw_m);
  kinect_.RegisterDepth(frame.depth_raw_m, X_WC.inverse() * X_WD, &frame.depth_registered_m);
  kinect_.MakeRgb(views.rgb, noise_seed, &frame.rgb);
  out->labels = views.rgb.labels;
}

SimFrame TestBench::Capture(const BasePose2d& base, double pan_rad, double tilt_rad) {
  Views views;
  RigidTransform X_WC, X_WD;
  RenderViews(base, pan_rad, tilt_rad, &views, &X_WC, &X_WD);
  const std::uint64_t noise_seed = (static_cast<std::uint64_t>(seed_) << 32) ^ frame_count_;
  SimFrame frame;
  ApplySensor(views, X_WC, X_WD, noise_seed, &frame);
  frame.frame.timestamp_s = static_cast<double>(frame_count_) / kinect_.params().frame_rate_hz;
  ++frame_count_;
  return frame;
}

}  // namespace cogrec::sim
