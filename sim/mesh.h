#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cogrec::sim {

// A triangle mesh in its model frame [m] (catalogue objects: z up, base at z = 0, centred on the
// z axis), with one RGB8 texture. `normals` and `uvs` have one entry per position (uv (0, 0) where
// the file has none). Loaded through assimp.
struct Mesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  std::vector<Eigen::Vector2f> uvs;
  std::vector<std::uint32_t> indices;  // three per triangle
  int texture_width = 0;
  int texture_height = 0;
  std::vector<std::uint8_t> texture_rgb;  // texture_width * texture_height * 3, row 0 = v of 1
  Eigen::Vector3f diffuse_rgb{0.8f, 0.8f, 0.8f};  // used when there is no texture

  Eigen::Vector3f BoundsMin() const;
  Eigen::Vector3f BoundsMax() const;
};

// Loads an OBJ or PLY with its diffuse texture. Throws InputError naming the file when it cannot be
// read, has no triangles, or its texture is missing.
Mesh LoadMesh(const std::string& path);

// An untextured box centred on the origin in all three axes, for the room's static furniture.
Mesh MakeBoxMesh(const Eigen::Vector3f& size_m, const Eigen::Vector3f& rgb);

}  // namespace cogrec::sim
