#include "sim/catalogue.h"

#include <initializer_list>

#include <yaml-cpp/yaml.h>

#include "core/input_error.h"
#include "core/yaml_reader.h"

namespace cogrec::sim {
namespace {

// Declares the keys a mapping may hold and rejects any other before a value is read, so a
// misspelt key is reported as unknown rather than as a missing required one.
void AllowOnly(const YamlReader& reader, std::initializer_list<const char*> keys) {
  for (const char* key : keys) reader.Has(key);
  reader.Finish();
}

// A non-empty list of non-empty strings; YamlReader has no list-of-strings reader.
std::vector<std::string> NonEmptyStrings(const YamlReader& reader, const YAML::Node& map,
                                         const std::string& key) {
  const std::string rule = "must be a non-empty list of names";
  if (!reader.Has(key)) reader.Fail(key, "is required but missing");
  const YAML::Node value = map[key];
  if (!value.IsSequence() || value.size() == 0) {
    reader.Fail(key, rule + ", got " + YamlOneLine(value));
  }
  std::vector<std::string> names;
  for (const auto& item : value) {
    if (!item.IsScalar() || item.Scalar().empty()) {
      reader.Fail(key, rule + ", got " + YamlOneLine(value));
    }
    names.push_back(item.Scalar());
  }
  return names;
}

CatalogueEntry ReadEntry(const YamlReader& reader, const YAML::Node& map,
                         const std::string& name) {
  AllowOnly(reader,
            {"mesh", "role", "mass_kg", "friction", "collision", "found_on", "description"});
  CatalogueEntry entry;
  entry.name = name;
  entry.mesh_path = reader.ExistingPath("mesh");
  reader.String("role");  // required: there is no sensible default role
  entry.role = reader.Choice("role", {"target", "occluder"}, "target") == "occluder"
                   ? CatalogueEntry::Role::kOccluder
                   : CatalogueEntry::Role::kTarget;
  entry.mass_kg = reader.PositiveNumber("mass_kg");
  entry.friction = reader.NonNegativeNumber("friction", entry.friction);
  entry.collision = reader.Choice("collision", {"convex_hull"}, entry.collision);
  entry.found_on = NonEmptyStrings(reader, map, "found_on");
  entry.description = reader.String("description", "");
  return entry;
}

}  // namespace

const CatalogueEntry& Catalogue::Get(const std::string& name, const std::string& where) const {
  const auto found = entries.find(name);
  if (found != entries.end()) return found->second;
  std::string names;
  for (const auto& [known, entry] : entries) names += (names.empty() ? "" : ", ") + known;
  throw InputError(where + ": unknown model '" + name + "' (catalogue " + file +
                   " has: " + names + ")");
}

Catalogue LoadCatalogue(const std::string& path) {
  const YamlReader root = YamlReader::LoadFile(path);
  AllowOnly(root, {"objects"});
  const YamlReader objects = root.Map("objects");
  // YamlReader reads known keys only; the model names are the keys, so list them from the node.
  const YAML::Node objects_node = YAML::LoadFile(path)["objects"];
  if (objects_node.size() == 0) objects.Fail("", "must list at least one model");

  Catalogue catalogue;
  catalogue.file = path;
  for (const auto& item : objects_node) {
    const std::string name = item.first.IsScalar() ? item.first.Scalar() : "";
    if (name.empty()) {
      objects.Fail("", "model names must be non-empty strings, got " + YamlOneLine(item.first));
    }
    const YamlReader entry_reader = objects.Map(name);
    const bool added =
        catalogue.entries.emplace(name, ReadEntry(entry_reader, item.second, name)).second;
    if (!added) objects.Fail(name, "is listed twice");
  }
  objects.Finish();
  return catalogue;
}

}  // namespace cogrec::sim
