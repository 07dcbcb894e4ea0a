#include "sim/mesh.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include "core/input_error.h"

namespace cogrec::sim {
namespace {

namespace fs = std::filesystem;

fs::path SourceDir() {
  const char* dir = std::getenv("COGREC_SOURCE_DIR");
  return dir != nullptr ? fs::path(dir) : fs::current_path();
}

fs::path CataloguePath() { return SourceDir() / "models" / "catalogue.yaml"; }

// What each catalogue object is meant to measure [m]: x, y (across) and z (height).
const std::map<std::string, Eigen::Vector3f>& IntendedSizes() {
  static const std::map<std::string, Eigen::Vector3f> sizes = {
      {"yellow_cup", {0.085f, 0.085f, 0.095f}},
      {"red_can", {0.066f, 0.066f, 0.122f}},
      {"green_bottle", {0.065f, 0.065f, 0.19f}},
      {"blue_box", {0.10f, 0.06f, 0.14f}},
      {"white_bowl", {0.15f, 0.15f, 0.06f}},
      {"orange_jar", {0.09f, 0.09f, 0.08f}},
      // Corners on the x axis: 7 cm across corners, 7 cos(30 deg) = 6.06 cm across flats.
      {"purple_prism", {0.07f, 0.0606f, 0.11f}},
      {"cereal_box_a", {0.19f, 0.07f, 0.28f}},
      {"cereal_box_b", {0.24f, 0.08f, 0.32f}},
      {"tall_bottle_a", {0.09f, 0.09f, 0.30f}},
      {"tall_bottle_b", {0.075f, 0.075f, 0.28f}},
  };
  return sizes;
}

std::vector<std::string> IntendedNames() {
  std::vector<std::string> names;
  for (const auto& [name, size] : IntendedSizes()) names.push_back(name);
  return names;
}

// The mesh path of catalogue entry `name`, resolved against the catalogue's folder.
std::string MeshPathOf(const std::string& name) {
  const YAML::Node objects = YAML::LoadFile(CataloguePath().string())["objects"];
  const YAML::Node entry = objects[name];
  if (!entry) return "";
  return (CataloguePath().parent_path() / entry["mesh"].as<std::string>()).string();
}

TEST(CatalogueMeshesTest, CatalogueListsExactlyTheIntendedObjects) {
  const YAML::Node objects = YAML::LoadFile(CataloguePath().string())["objects"];
  ASSERT_TRUE(objects.IsMap()) << CataloguePath() << ": objects must be a mapping";
  std::set<std::string> listed;
  for (const auto& entry : objects) listed.insert(entry.first.as<std::string>());
  const std::vector<std::string> names = IntendedNames();
  EXPECT_EQ(listed, std::set<std::string>(names.begin(), names.end()));
}

class CatalogueMeshTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    path_ = MeshPathOf(GetParam());
    ASSERT_FALSE(path_.empty()) << GetParam() << " is not in " << CataloguePath();
    mesh_ = LoadMesh(path_);
  }

  std::string path_;
  Mesh mesh_;
};

TEST_P(CatalogueMeshTest, HasTrianglesNormalsUvsAndTexture) {
  EXPECT_GT(mesh_.indices.size(), 0u);
  EXPECT_EQ(mesh_.indices.size() % 3, 0u);
  EXPECT_LE(mesh_.indices.size() / 3, 3000u) << "keep catalogue meshes modest";
  for (const std::uint32_t i : mesh_.indices) ASSERT_LT(i, mesh_.positions.size());
  EXPECT_EQ(mesh_.normals.size(), mesh_.positions.size());
  EXPECT_EQ(mesh_.uvs.size(), mesh_.positions.size());
  for (const Eigen::Vector3f& n : mesh_.normals) ASSERT_NEAR(n.norm(), 1.0f, 1e-3f);
  for (const Eigen::Vector2f& uv : mesh_.uvs) {
    ASSERT_TRUE((uv.array() >= 0.0f).all() && (uv.array() <= 1.0f).all()) << uv.transpose();
  }
  EXPECT_TRUE((mesh_.texture_width == 256 || mesh_.texture_width == 512) &&
              mesh_.texture_height == 256)
      << mesh_.texture_width << " x " << mesh_.texture_height;
  EXPECT_EQ(mesh_.texture_rgb.size(),
            static_cast<std::size_t>(mesh_.texture_width) * mesh_.texture_height * 3);
}

TEST_P(CatalogueMeshTest, BoundsMatchIntendedSize) {
  const Eigen::Vector3f size = IntendedSizes().at(GetParam());
  const Eigen::Vector3f expected_min(-0.5f * size.x(), -0.5f * size.y(), 0.0f);
  const Eigen::Vector3f expected_max(0.5f * size.x(), 0.5f * size.y(), size.z());
  constexpr float kTolerance = 0.005f;
  EXPECT_LE((mesh_.BoundsMin() - expected_min).cwiseAbs().maxCoeff(), kTolerance)
      << "min " << mesh_.BoundsMin().transpose() << ", want " << expected_min.transpose();
  EXPECT_LE((mesh_.BoundsMax() - expected_max).cwiseAbs().maxCoeff(), kTolerance)
      << "max " << mesh_.BoundsMax().transpose() << ", want " << expected_max.transpose();
}

// Winding and normals agree, and the surface encloses a positive volume: it faces outward.
TEST_P(CatalogueMeshTest, TrianglesFaceOutward) {
  double volume_m3 = 0.0;
  int disagreeing = 0;
  for (std::size_t t = 0; t < mesh_.indices.size(); t += 3) {
    const std::uint32_t a = mesh_.indices[t], b = mesh_.indices[t + 1], c = mesh_.indices[t + 2];
    const Eigen::Vector3d pa = mesh_.positions[a].cast<double>();
    const Eigen::Vector3d pb = mesh_.positions[b].cast<double>();
    const Eigen::Vector3d pc = mesh_.positions[c].cast<double>();
    const Eigen::Vector3d face_normal = (pb - pa).cross(pc - pa);
    volume_m3 += pa.dot(pb.cross(pc)) / 6.0;
    const Eigen::Vector3d vertex_normals =
        (mesh_.normals[a] + mesh_.normals[b] + mesh_.normals[c]).cast<double>();
    if (face_normal.dot(vertex_normals) <= 0.0) ++disagreeing;
  }
  EXPECT_EQ(disagreeing, 0) << "triangles wound against their normals";
  const Eigen::Vector3f box = mesh_.BoundsMax() - mesh_.BoundsMin();
  EXPECT_GT(volume_m3, 0.0);
  EXPECT_LE(volume_m3, 1.0001 * box.prod());
}

TEST_P(CatalogueMeshTest, TextureHasManySiftKeypoints) {
  ASSERT_FALSE(mesh_.texture_rgb.empty());
  const cv::Mat rgb(mesh_.texture_height, mesh_.texture_width, CV_8UC3, mesh_.texture_rgb.data());
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  std::vector<cv::KeyPoint> keypoints;
  cv::SIFT::create()->detect(grey, keypoints);
  RecordProperty("sift_keypoints", static_cast<int>(keypoints.size()));
  EXPECT_GE(keypoints.size(), 100u);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, CatalogueMeshTest, ::testing::ValuesIn(IntendedNames()),
                         [](const auto& info) { return info.param; });

// $COGREC_BIN_DIR, else the build's bin/ beside this test's tests/ folder.
fs::path BinDir() {
  if (const char* dir = std::getenv("COGREC_BIN_DIR")) return dir;
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path() : self.parent_path().parent_path() / "bin";
}

// The committed models are what the generator writes now, byte for byte. Skipped when the
// generator is not built.
TEST(CatalogueMeshesTest, GeneratorReproducesCommittedFiles) {
  const fs::path generator = BinDir() / "cogrec_make_models";
  if (!fs::is_regular_file(generator)) {
    GTEST_SKIP() << generator.string() << " is not built";
  }
  const fs::path out =
      fs::temp_directory_path() / ("cogrec_mesh_test_generated_" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::string command = "'";
  command += generator.string() + "' '" + out.string() + "' > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const auto bytes = [](const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    if (!entry.is_regular_file()) continue;
    const fs::path relative = fs::relative(entry.path(), out);
    EXPECT_EQ(bytes(entry.path()), bytes(SourceDir() / "models" / relative))
        << "models/" << relative.string()
        << " is stale: rerun cogrec_make_models models (see models/README.md)";
    ++files;
  }
  EXPECT_EQ(files, 3 * static_cast<int>(IntendedSizes().size()));
  fs::remove_all(out);
}

// Each test writes its files into a fresh folder of its own under the system temp dir.
class LoadMeshErrorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("cogrec_mesh_test_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }

  fs::path dir_;
};

// The message of the InputError that LoadMesh(path) throws, or "no error".
std::string LoadError(const std::string& path) {
  try {
    LoadMesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// One textured quad; `mtl` is the material library it names.
std::string QuadObj(const std::string& mtl) {
  return "mtllib " + mtl +
         "\n"
         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
         "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
         "usemtl quad\n"
         "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n";
}

TEST_F(LoadMeshErrorTest, MissingFile) {
  const std::string path = (dir_ / "absent.obj").string();
  EXPECT_EQ(LoadError(path), path + ": cannot read: no such file");
}

TEST_F(LoadMeshErrorTest, GarbageObj) {
  const std::string path =
      Write("garbage.obj", "\x01\x7f\xfe not a mesh {{{\nf 9 8 7 6 5\nv banana\n");
  EXPECT_EQ(LoadError(path), path + ": assimp cannot read it: OBJ: vertex index out of range");
}

TEST_F(LoadMeshErrorTest, ObjWithoutTriangles) {
  const std::string path = Write("lines.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nl 1 2\nl 2 3\n");
  EXPECT_EQ(LoadError(path), path + ": has no triangles");
}

TEST_F(LoadMeshErrorTest, NotAnObjAtAll) {
  const std::string path = Write("tiny.obj", "hello\n");
  EXPECT_EQ(LoadError(path), path + ": assimp cannot read it: OBJ-file is too small.");
}

TEST_F(LoadMeshErrorTest, TextureNamedByMaterialIsMissing) {
  Write("quad.mtl", "newmtl quad\nKd 1 1 1\nmap_Kd absent.png\n");
  const std::string path = Write("quad.obj", QuadObj("quad.mtl"));
  EXPECT_EQ(LoadError(path), path +
                                 ": texture 'absent.png' named by material 'quad' not found at " +
                                 (dir_ / "absent.png").string());
}

TEST_F(LoadMeshErrorTest, MaterialLibraryIsMissing) {
  const std::string path = Write("quad.obj", QuadObj("absent.mtl"));
  EXPECT_EQ(LoadError(path), path + ": material library 'absent.mtl' not found at " +
                                 (dir_ / "absent.mtl").string());
}

// mesh.h's texture convention: texture row 0 is v = 1, i.e. the top row of the image file.
TEST_F(LoadMeshErrorTest, TextureRowZeroIsTopOfImageAndVOfOne) {
  cv::Mat bgr(4, 2, CV_8UC3, cv::Scalar(255, 0, 0));  // blue
  bgr.row(0).setTo(cv::Scalar(0, 0, 255));              // top row red
  ASSERT_TRUE(cv::imwrite((dir_ / "quad.png").string(), bgr));
  Write("quad.mtl", "newmtl quad\nKd 0.5 0.25 1\nmap_Kd quad.png\n");
  const Mesh mesh = LoadMesh(Write("quad.obj", QuadObj("quad.mtl")));
  ASSERT_EQ(mesh.texture_width, 2);
  ASSERT_EQ(mesh.texture_height, 4);
  EXPECT_EQ(std::vector<int>(mesh.texture_rgb.begin(), mesh.texture_rgb.begin() + 3),
            (std::vector<int>{255, 0, 0}));
  EXPECT_EQ(std::vector<int>(mesh.texture_rgb.end() - 3, mesh.texture_rgb.end()),
            (std::vector<int>{0, 0, 255}));
  EXPECT_TRUE(mesh.diffuse_rgb.isApprox(Eigen::Vector3f(0.5f, 0.25f, 1.0f)));
  EXPECT_EQ(mesh.indices.size(), 6u);
  // uvs unflipped: the vertex at (0, 1, 0) keeps vt (0, 1).
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    EXPECT_TRUE(mesh.uvs[i].isApprox(mesh.positions[i].head<2>())) << i;
  }
  for (const Eigen::Vector3f& n : mesh.normals) {
    EXPECT_TRUE(n.isApprox(Eigen::Vector3f::UnitZ(), 1e-4f));
  }
}

TEST(MakeBoxMeshTest, TwelveOutwardTrianglesCentredOnTheOrigin) {
  const Eigen::Vector3f size(0.6f, 0.4f, 0.73f);
  const Mesh box = MakeBoxMesh(size, {0.3f, 0.2f, 0.1f});
  EXPECT_EQ(box.indices.size(), 36u);
  EXPECT_EQ(box.normals.size(), box.positions.size());
  EXPECT_EQ(box.uvs.size(), box.positions.size());
  EXPECT_TRUE(box.texture_rgb.empty());
  EXPECT_TRUE(box.diffuse_rgb.isApprox(Eigen::Vector3f(0.3f, 0.2f, 0.1f)));
  EXPECT_TRUE(box.BoundsMin().isApprox(-0.5f * size));
  EXPECT_TRUE(box.BoundsMax().isApprox(0.5f * size));
  for (std::size_t t = 0; t < box.indices.size(); t += 3) {
    const Eigen::Vector3f& a = box.positions[box.indices[t]];
    const Eigen::Vector3f& b = box.positions[box.indices[t + 1]];
    const Eigen::Vector3f& c = box.positions[box.indices[t + 2]];
    const Eigen::Vector3f face_normal = (b - a).cross(c - a).normalized();
    EXPECT_TRUE(face_normal.isApprox(box.normals[box.indices[t]], 1e-5f)) << "triangle " << t / 3;
    // Outward: the normal points away from the centre.
    EXPECT_GT(face_normal.dot((a + b + c) / 3.0f), 0.0f) << "triangle " << t / 3;
  }
}

}  // namespace
}  // namespace cogrec::sim
