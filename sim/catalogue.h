#pragma once

#include <map>
#include <string>
#include <vector>

namespace cogrec::sim {

// One object the bench can place: its mesh and what physics and the search need to know.
struct CatalogueEntry {
  std::string name;
  std::string mesh_path;  // resolved OBJ path; its MTL names the texture
  enum class Role { kTarget, kOccluder };
  Role role = Role::kTarget;
  double mass_kg = 0.2;
  double friction = 0.8;
  std::string collision = "convex_hull";  // the only collision shape for now
  std::vector<std::string> found_on;      // contexts the object is found on ("table", ...)
  std::string description;
};

struct Catalogue {
  std::string file;
  std::map<std::string, CatalogueEntry> entries;

  // Throws InputError naming `where` when `name` is not in the catalogue; lists the valid names.
  const CatalogueEntry& Get(const std::string& name, const std::string& where) const;
};

// Loads models/catalogue.yaml strictly (unknown keys, missing meshes, bad values are errors).
Catalogue LoadCatalogue(const std::string& path);

}  // namespace cogrec::sim
