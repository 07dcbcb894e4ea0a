// cogrec_mujoco_peer: MuJoCo's offscreen renderer drawing the bench's room, the peer that the
// Kinect frame's rate is measured against (issue 16 item 3: the full frame at 1.5 times MuJoCo's
// ideal RGB + depth frame rate). scripts/frame-rate-vs-mujoco runs it and cogrec_bench in turn.
//
// The room is the bench's own, not a look-alike: the world file's furniture boxes
// (sim::FurnitureBoxes), its objects' OBJ meshes and textures at the poses Bullet settles them
// in (sim::PhysicsWorld, same seed), its light and ambient level, seen from the Kinect's RGB
// camera at the robot's start (URDF, 640 x 480, 525 px). Written as MJCF to a temporary file,
// loaded by Debian's libmujoco and drawn on an OSMesa compatibility context (MuJoCo's renderer
// is fixed-function OpenGL, which a core context lacks).
//
// This process never creates cogrec's own GL context, so llvmpipe keeps its default thread count
// (one rasteriser per core, or LP_NUM_THREADS): MuJoCo is measured as it runs by default, while
// cogrec's bench picks its own count (sim/gl/gl_context.cc).
//
// BM_MujocoFrame/ideal: one frame = mjv_updateScene, mjr_render, mjr_readPixels of RGB (8 bits)
//   and depth, and the depth buffer turned into metres along the optical axis. No shadows: the
//   ideal images the Kinect model starts from.
// BM_MujocoFrame/shadows: the same with MuJoCo's shadow map on (its default for a light that
//   casts shadows), for reference.
//
// Flags: the benchmark library's, plus --world=FILE (default worlds/homemate_room.yaml),
// --offsamples=N (the multisamples of MuJoCo's offscreen buffer; default 4, MuJoCo's own) and
// --peer_image=FILE.png, which writes the peer's RGB and depth side by side.
#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>

#include "core/input_error.h"
#include "sim/catalogue.h"
#include "sim/furniture.h"
#include "sim/mesh.h"
#include "sim/physics_world.h"
#include "sim/robot_model.h"
#include "sim/world_config.h"

namespace cogrec::sim {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kNearM = 0.05;
constexpr double kFarM = 20.0;

std::string g_world_path = COGREC_SOURCE_DIR "/worlds/homemate_room.yaml";
std::string g_image_path;
int g_offsamples = 4;  // MuJoCo's default

// `text` as an XML attribute value between single quotes.
std::string Attr(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '\'': out += "&apos;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// "x y z" and "w x y z" as MJCF writes them.
std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(9);
  s << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}
std::string Quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  std::ostringstream s;
  s.precision(9);
  s << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  return s.str();
}

// The texture an OBJ's MTL names with map_Kd, or "" when it names none.
std::string TextureOf(const std::string& obj_path) {
  const fs::path obj(obj_path);
  std::ifstream mtl(fs::path(obj).replace_extension(".mtl"));
  std::string line;
  while (std::getline(mtl, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // The last word is the file (options such as -s may come before it).
    if (line.rfind("map_Kd ", 0) == 0) {
      return (obj.parent_path() / line.substr(line.find_last_of(' ') + 1)).string();
    }
  }
  return "";
}

// The MJCF of `world` with its objects where Bullet settled them, and its camera at X_WC
// (optical frame: x right, y down, z forward; MuJoCo's camera looks along -z with y up).
std::string RoomMjcf(const WorldConfig& world, const Catalogue& catalogue,
                     const std::vector<SettledObject>& objects, const RigidTransform& X_WC,
                     double fovy_deg) {
  std::ostringstream x;
  x << "<mujoco model='cogrec room'>\n"
    << "  <visual>\n"
    << "    <global offwidth='" << kWidth << "' offheight='" << kHeight << "'/>\n"
    // MuJoCo multisamples its offscreen buffer 4 times unless told otherwise (--offsamples=0:
    // not antialiased, like the ideal views cogrec's Kinect model starts from).
    << "    <quality offsamples='" << g_offsamples << "'/>\n"
    << "    <map znear='" << kNearM << "' zfar='" << kFarM << "'/>\n"
    << "    <headlight ambient='" << world.ambient << ' ' << world.ambient << ' ' << world.ambient
    << "' diffuse='0 0 0' specular='0 0 0'/>\n"
    << "  </visual>\n"
    // Fixed clip planes in metres: extent 1 makes znear and zfar absolute.
    << "  <statistic extent='1' center='0 0 0'/>\n"
    << "  <asset>\n";
  std::map<std::string, bool> written;
  for (const SettledObject& object : objects) {
    if (written[object.model]) continue;
    written[object.model] = true;
    const std::string mesh = catalogue.Get(object.model, world.file).mesh_path;
    const std::string name = Attr(object.model);
    x << "    <mesh name='" << name << "' file='" << Attr(mesh) << "'/>\n";
    const std::string texture = TextureOf(mesh);
    if (!texture.empty()) {
      x << "    <texture name='" << name << "' type='2d' file='" << Attr(texture) << "'/>\n"
        << "    <material name='" << name << "' texture='" << name
        << "' specular='0' shininess='0'/>\n";
    } else {
      x << "    <material name='" << name << "' specular='0' shininess='0'/>\n";
    }
  }
  x << "  </asset>\n  <worldbody>\n";
  for (const LightConfig& light : world.lights) {
    x << "    <light pos='" << light.position_m[0] << ' ' << light.position_m[1] << ' '
      << light.position_m[2] << "' dir='0 0 -1' cutoff='90' exponent='0' castshadow='true'"
      << " diffuse='" << light.intensity * light.rgb[0] << ' ' << light.intensity * light.rgb[1]
      << ' ' << light.intensity * light.rgb[2] << "' specular='0 0 0'/>\n";
  }
  for (const FurnitureBox& box : FurnitureBoxes(world)) {
    x << "    <geom type='box' size='" << Vec(box.size_m / 2.0) << "' pos='"
      << Vec(box.X_WB.translation()) << "' quat='" << Quat(box.X_WB.linear()) << "' rgba='"
      << box.rgb[0] << ' ' << box.rgb[1] << ' ' << box.rgb[2] << " 1'/>\n";
  }
  for (const SettledObject& object : objects) {
    x << "    <geom type='mesh' mesh='" << Attr(object.model) << "' material='"
      << Attr(object.model) << "' pos='" << Vec(object.X_WO.translation()) << "' quat='" << Quat(object.X_WO.linear())
      << "'/>\n";
  }
  const Eigen::Matrix3d R = X_WC.linear();
  x << "    <camera name='kinect_rgb' pos='" << Vec(X_WC.translation()) << "' xyaxes='"
    << Vec(R.col(0)) << ' ' << Vec(-R.col(1)) << "' fovy='" << fovy_deg << "'/>\n"
    << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

// The settled room, drawn by MuJoCo on its own OSMesa context.
class MujocoRoom {
 public:
  explicit MujocoRoom(const std::string& world_path) {
    const WorldConfig world = LoadWorldConfig(world_path);
    const Catalogue catalogue = LoadCatalogue(world.catalogue_path);
    std::map<std::string, Mesh> meshes;
    for (const ObjectConfig& object : world.objects) {
      if (meshes.count(object.model) == 0) {
        meshes.emplace(object.model, LoadMesh(catalogue.Get(object.model, world.file).mesh_path));
      }
    }
    const RobotModel robot = RobotModel::Load(world.robot.urdf_path);
    const PhysicsWorld physics(world, catalogue, meshes, robot.base_radius_m(), robot.height_m());
    const RobotConfig& start = world.robot;
    const RigidTransform X_WC =
        robot.X_WRgb(BasePose2d{start.start_x_m, start.start_y_m, start.start_yaw_rad}.ToTransform(),
                     start.start_pan_rad, start.start_tilt_rad);
    const double fy = world.kinect.rgb_focal_px;
    const double fovy_deg = 2.0 * std::atan(0.5 * world.kinect.height / fy) * 180.0 / M_PI;
    if (world.kinect.width != kWidth || world.kinect.height != kHeight) {
      throw std::runtime_error(world_path + ": the peer draws 640 x 480 frames only");
    }

    context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (context_ == nullptr) throw std::runtime_error("OSMesaCreateContextExt failed");
    window_.resize(static_cast<std::size_t>(kWidth) * kHeight * 4);
    if (!OSMesaMakeCurrent(context_, window_.data(), GL_UNSIGNED_BYTE, kWidth, kHeight)) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }

    const fs::path mjcf = fs::temp_directory_path() /
                          ("cogrec_mujoco_peer_" + std::to_string(::getpid()) + ".xml");
    {
      std::ofstream out(mjcf);
      out << RoomMjcf(world, catalogue, physics.objects(), X_WC, fovy_deg);
    }
    char error[1000] = "";
    model_ = mj_loadXML(mjcf.c_str(), nullptr, error, sizeof(error));
    fs::remove(mjcf);
    if (model_ == nullptr) throw std::runtime_error(std::string("MuJoCo: ") + error);
    data_ = mj_makeData(model_);
    mj_forward(model_, data_);
    mjv_defaultScene(&scene_);
    mjv_defaultCamera(&camera_);
    mjv_defaultOption(&option_);
    mjr_defaultContext(&render_);
    mjv_makeScene(model_, &scene_, 1000);
    mjr_makeContext(model_, &render_, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &render_);
    if (render_.currentBuffer != mjFB_OFFSCREEN) {
      throw std::runtime_error("MuJoCo: no offscreen framebuffer on this context");
    }
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = 0;
    for (int g = 0; g < model_->ngeom; ++g) {
      triangles_ += model_->geom_type[g] == mjGEOM_MESH
                        ? model_->mesh_facenum[model_->geom_dataid[g]]
                        : 12;  // a box
    }
    const GLubyte* renderer = glGetString(GL_RENDERER);
    renderer_ = renderer != nullptr ? reinterpret_cast<const char*>(renderer) : "unknown";
  }
  ~MujocoRoom() {
    mjr_freeContext(&render_);
    mjv_freeScene(&scene_);
    if (data_ != nullptr) mj_deleteData(data_);
    if (model_ != nullptr) mj_deleteModel(model_);
    if (context_ != nullptr) OSMesaDestroyContext(context_);
  }
  MujocoRoom(const MujocoRoom&) = delete;
  MujocoRoom& operator=(const MujocoRoom&) = delete;

  // One frame: RGB (row 0 at the bottom, as GL reads) and depth along the optical axis [m], 0
  // where nothing was hit.
  void Draw(bool shadows, std::vector<unsigned char>* rgb, std::vector<float>* depth_m) {
    scene_.flags[mjRND_SHADOW] = shadows ? 1 : 0;
    const mjrRect viewport{0, 0, kWidth, kHeight};
    mjv_updateScene(model_, data_, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
    mjr_render(viewport, &scene_, &render_);
    rgb->resize(static_cast<std::size_t>(kWidth) * kHeight * 3);
    depth_m->resize(static_cast<std::size_t>(kWidth) * kHeight);
    mjr_readPixels(rgb->data(), depth_m->data(), viewport, &render_);
    // The window-space depth d of a perspective projection: z = n f / (f - d (f - n)).
    const float n = static_cast<float>(kNearM), f = static_cast<float>(kFarM);
    for (float& d : *depth_m) d = d >= 1.0f ? 0.0f : n * f / (f - d * (f - n));
  }

  int geoms_drawn() const { return scene_.ngeom; }
  long triangles() const { return triangles_; }
  const std::string& renderer() const { return renderer_; }

 private:
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> window_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  mjvScene scene_{};
  mjvCamera camera_{};
  mjvOption option_{};
  mjrContext render_{};
  long triangles_ = 0;
  std::string renderer_;
};

MujocoRoom* Room() {
  static std::unique_ptr<MujocoRoom> room = std::make_unique<MujocoRoom>(g_world_path);
  return room.get();
}

void BM_MujocoFrame(benchmark::State& state, bool shadows) {
  MujocoRoom* room = nullptr;
  try {
    room = Room();
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  std::vector<unsigned char> rgb;
  std::vector<float> depth;
  for (auto _ : state) {
    room->Draw(shadows, &rgb, &depth);
    benchmark::DoNotOptimize(depth.data());
  }
  long hit = 0;
  for (float z : depth) hit += z > 0.0f;
  state.SetItemsProcessed(state.iterations());
  state.counters["geoms"] = room->geoms_drawn();
  state.counters["triangles"] = static_cast<double>(room->triangles());
  state.counters["depth_hit"] = static_cast<double>(hit) / static_cast<double>(depth.size());
  state.counters["offsamples"] = g_offsamples;
  state.SetLabel("MuJoCo " + std::string(mj_versionString()) + ", osmesa: " + room->renderer());
}

BENCHMARK_CAPTURE(BM_MujocoFrame, ideal, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_MujocoFrame, shadows, true)->Unit(benchmark::kMillisecond)->UseRealTime();

// --peer_image: RGB left, depth right (0.5 m black to 4 m white), top row first.
int WriteImage(const std::string& path) {
  std::vector<unsigned char> rgb;
  std::vector<float> depth;
  Room()->Draw(false, &rgb, &depth);
  cv::Mat image(kHeight, 2 * kWidth, CV_8UC3);
  for (int r = 0; r < kHeight; ++r) {
    const int gl_row = kHeight - 1 - r;
    for (int c = 0; c < kWidth; ++c) {
      const unsigned char* p = &rgb[(static_cast<std::size_t>(gl_row) * kWidth + c) * 3];
      image.at<cv::Vec3b>(r, c) = cv::Vec3b(p[2], p[1], p[0]);
      const float z = depth[static_cast<std::size_t>(gl_row) * kWidth + c];
      const double g = z <= 0.0f ? 0.0 : std::clamp((z - 0.5) / 3.5, 0.0, 1.0) * 255.0;
      image.at<cv::Vec3b>(r, kWidth + c) = cv::Vec3b::all(static_cast<unsigned char>(g));
    }
  }
  if (!cv::imwrite(path, image)) {
    std::fprintf(stderr, "cogrec_mujoco_peer: cannot write --peer_image %s\n", path.c_str());
    return 1;
  }
  std::printf("wrote %s\n", path.c_str());
  return 0;
}

}  // namespace
}  // namespace cogrec::sim

int main(int argc, char** argv) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--world=", 0) == 0) {
      cogrec::sim::g_world_path = arg.substr(8);
    } else if (arg.rfind("--peer_image=", 0) == 0) {
      cogrec::sim::g_image_path = arg.substr(13);
    } else if (arg.rfind("--offsamples=", 0) == 0) {
      try {
        cogrec::sim::g_offsamples = std::stoi(arg.substr(13));
      } catch (const std::exception&) {
        cogrec::sim::g_offsamples = -1;
      }
      if (cogrec::sim::g_offsamples < 0 || cogrec::sim::g_offsamples > 16) {
        std::fprintf(stderr, "cogrec_mujoco_peer: --offsamples: must be 0 to 16, got %s\n",
                     arg.substr(13).c_str());
        return 2;
      }
    } else {
      rest.push_back(argv[i]);
    }
  }
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  if (benchmark::ReportUnrecognizedArguments(rest_argc, rest.data())) return 2;
  try {
    cogrec::sim::Room();  // the world's errors as one line and exit 1, not a skipped benchmark
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cogrec_mujoco_peer: %s\n", e.what());
    return 1;
  }
  if (!cogrec::sim::g_image_path.empty()) return cogrec::sim::WriteImage(cogrec::sim::g_image_path);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
