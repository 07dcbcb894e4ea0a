#include "sim/mesh.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/input_error.h"

// Texture orientation: OBJ and OpenGL put v = 0 at the bottom of the image. assimp is asked not to
// flip UVs and the PNG is stored as decoded, top row first, so texture row 0 is v = 1 as mesh.h
// says; a GL renderer uploading texture_rgb as is samples it at (u, 1 - v).
//
// Every loaded mesh has one normal and one uv per position (uv (0, 0) where the file has none).

namespace cogrec::sim {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  throw InputError(path + ": " + problem);
}

std::string Trim(const std::string& text) {
  std::size_t begin = 0, end = text.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(text[begin]))) ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(text[end - 1]))) --end;
  return text.substr(begin, end - begin);
}

// assimp only logs a warning for a missing OBJ material library and then drops its textures.
void CheckObjMaterialLibraries(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("mtllib", 0) != 0 || line.size() < 7 ||
        !std::isspace(static_cast<unsigned char>(line[6]))) {
      continue;
    }
    // Like assimp, the rest of the line is one file name.
    const std::string name = Trim(line.substr(6));
    const fs::path library = fs::path(path).parent_path() / name;
    if (!fs::is_regular_file(library)) {
      Fail(path, "material library '" + name + "' not found at " + library.string());
    }
  }
}

struct TextureRef {
  std::string name;      // as the material writes it
  std::string material;  // the material's name
};

class SceneMerger {
 public:
  SceneMerger(const aiScene& scene, Mesh* mesh) : scene_(scene), mesh_(*mesh) {}

  void AddNode(const aiNode& node, const aiMatrix4x4& X_MParent) {
    const aiMatrix4x4 X_MNode = X_MParent * node.mTransformation;
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
      AddMesh(*scene_.mMeshes[node.mMeshes[i]], X_MNode);
    }
    for (unsigned i = 0; i < node.mNumChildren; ++i) AddNode(*node.mChildren[i], X_MNode);
  }

  // Diffuse textures named by the materials of the meshes that were added, in order of use.
  const std::vector<TextureRef>& textures() const { return textures_; }
  bool has_colour() const { return has_colour_; }

 private:
  void AddMesh(const aiMesh& in, const aiMatrix4x4& X_MMesh) {
    // aiProcess_SortByPType put points and lines in meshes of their own; they are not drawn.
    if ((in.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) return;
    aiMatrix3x3 normal_matrix(X_MMesh);
    normal_matrix.Inverse().Transpose();
    const auto first = static_cast<std::uint32_t>(mesh_.positions.size());
    for (unsigned i = 0; i < in.mNumVertices; ++i) {
      const aiVector3D p = X_MMesh * in.mVertices[i];
      mesh_.positions.emplace_back(p.x, p.y, p.z);
      aiVector3D n = in.HasNormals() ? normal_matrix * in.mNormals[i] : aiVector3D(0, 0, 1);
      n.NormalizeSafe();
      mesh_.normals.emplace_back(n.x, n.y, n.z);
      if (in.HasTextureCoords(0)) {
        mesh_.uvs.emplace_back(in.mTextureCoords[0][i].x, in.mTextureCoords[0][i].y);
      } else {
        mesh_.uvs.emplace_back(0.0f, 0.0f);
      }
    }
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
      const aiFace& face = in.mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned k = 0; k < 3; ++k) mesh_.indices.push_back(first + face.mIndices[k]);
    }

    const aiMaterial* material =
        in.mMaterialIndex < scene_.mNumMaterials ? scene_.mMaterials[in.mMaterialIndex] : nullptr;
    if (material == nullptr) return;
    aiColor3D kd;
    if (!has_colour_ && material->Get(AI_MATKEY_COLOR_DIFFUSE, kd) == AI_SUCCESS) {
      mesh_.diffuse_rgb = {kd.r, kd.g, kd.b};
      has_colour_ = true;
    }
    aiString texture;
    if (material->GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS) {
      textures_.push_back({texture.C_Str(), material->GetName().C_Str()});
    }
  }

  const aiScene& scene_;
  Mesh& mesh_;
  std::vector<TextureRef> textures_;
  bool has_colour_ = false;
};

void LoadTexture(const std::string& path, const std::vector<TextureRef>& refs, Mesh* mesh) {
  if (refs.empty()) return;
  for (const TextureRef& ref : refs) {
    if (ref.name != refs.front().name) {
      Fail(path, "materials name two diffuse textures ('" + refs.front().name + "' and '" +
                     ref.name + "'); a mesh has one");
    }
  }
  const TextureRef& ref = refs.front();
  if (!ref.name.empty() && ref.name[0] == '*') {
    Fail(path, "texture '" + ref.name + "' of material '" + ref.material +
                   "' is embedded; only texture files are supported");
  }
  std::string name = ref.name;
  for (char& c : name) {
    if (c == '\\') c = '/';
  }
  const fs::path file = fs::path(name).is_absolute() ? fs::path(name)
                                                      : fs::path(path).parent_path() / name;
  if (!fs::is_regular_file(file)) {
    Fail(path, "texture '" + ref.name + "' named by material '" + ref.material +
                   "' not found at " + file.string());
  }
  const cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) {
    Fail(path, "texture '" + ref.name + "' at " + file.string() + " cannot be decoded as an image");
  }
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  mesh->texture_width = rgb.cols;
  mesh->texture_height = rgb.rows;
  mesh->texture_rgb.assign(rgb.data, rgb.data + rgb.total() * rgb.elemSize());
}

}  // namespace

Eigen::Vector3f Mesh::BoundsMin() const {
  if (positions.empty()) return Eigen::Vector3f::Zero();
  Eigen::Vector3f lo = positions.front();
  for (const Eigen::Vector3f& p : positions) lo = lo.cwiseMin(p);
  return lo;
}

Eigen::Vector3f Mesh::BoundsMax() const {
  if (positions.empty()) return Eigen::Vector3f::Zero();
  Eigen::Vector3f hi = positions.front();
  for (const Eigen::Vector3f& p : positions) hi = hi.cwiseMax(p);
  return hi;
}

Mesh LoadMesh(const std::string& path) {
  if (!fs::is_regular_file(path)) Fail(path, "cannot read: no such file");
  std::string extension = fs::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".obj") CheckObjMaterialLibraries(path);

  Assimp::Importer importer;
  // No aiProcess_FlipUVs: see the note on texture orientation at the top of this file.
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_GenSmoothNormals | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr ||
      (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    std::string why = importer.GetErrorString();
    for (char& c : why) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    Fail(path, "assimp cannot read it: " + (why.empty() ? std::string("incomplete scene") : why));
  }

  Mesh mesh;
  SceneMerger merger(*scene, &mesh);
  merger.AddNode(*scene->mRootNode, aiMatrix4x4());
  if (mesh.indices.empty()) Fail(path, "has no triangles");
  LoadTexture(path, merger.textures(), &mesh);
  return mesh;
}

// Furniture boxes are centred on the origin in all three axes (not base at z = 0 like catalogue
// objects): the world places them by their centre. Each face has its own four vertices, so the
// normals are the faces' and the uvs span [0, 1] on every face.
Mesh MakeBoxMesh(const Eigen::Vector3f& size_m, const Eigen::Vector3f& rgb) {
  COGREC_CHECK((size_m.array() > 0.0f).all(), "MakeBoxMesh: every side must be positive");
  const Eigen::Vector3f half = 0.5f * size_m;
  Mesh mesh;
  mesh.diffuse_rgb = rgb;
  for (int axis = 0; axis < 3; ++axis) {
    for (const float sign : {1.0f, -1.0f}) {
      // n, a, b right-handed so that corners c - a - b, c + a - b, c + a + b, c - a + b run
      // counter-clockwise seen from outside.
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = sign;
      Eigen::Vector3f a = Eigen::Vector3f::Zero();
      a[(axis + 1) % 3] = 1.0f;
      const Eigen::Vector3f b = n.cross(a);
      const Eigen::Vector3f centre = n.cwiseProduct(half);
      const Eigen::Vector3f ha = a.cwiseProduct(half), hb = b.cwiseProduct(half);
      const auto first = static_cast<std::uint32_t>(mesh.positions.size());
      const Eigen::Vector3f corners[4] = {centre - ha - hb, centre + ha - hb, centre + ha + hb,
                                          centre - ha + hb};
      const Eigen::Vector2f uvs[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      for (int k = 0; k < 4; ++k) {
        mesh.positions.push_back(corners[k]);
        mesh.normals.push_back(n);
        mesh.uvs.push_back(uvs[k]);
      }
      for (const std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(first + k);
    }
  }
  return mesh;
}

}  // namespace cogrec::sim
