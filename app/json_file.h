#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/atomic_output.h"
#include "core/input_error.h"
#include "recognition/fusion.h"
#include "recognition/occlusion_boundary.h"

namespace cogrec::app {

// The --json report file of a subcommand: its folder is checked before any work is done, and the
// file is written whole or not at all.
inline void CheckJsonFolder(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(parent)) {
    throw InputError(path + ": --json: folder " + parent.string() + " does not exist");
  }
}

inline void WriteJsonFile(const std::string& path, const nlohmann::json& root) {
  WriteAtomically(path, OutputKind::kFile, [&](const std::filesystem::path& staging) {
    std::ofstream out(staging);
    out << root.dump(1) << '\n';
    if (!out) throw InputError(path + ": --json: cannot be written");
  });
}

// P(M_k | c = o_i) as {feature name: {object: likelihood}}: the nine geometric rows, colour, SIFT.
inline nlohmann::json LikelihoodsJson(const recognition::FeatureLikelihoods& l) {
  nlohmann::json likelihoods = nlohmann::json::object();
  for (int k = 0; k < recognition::kFeatureCount; ++k) {
    nlohmann::json row = nlohmann::json::object();
    for (std::size_t i = 0; i < l.objects.size(); ++i) row[l.objects[i]] = l.per_feature[k][i];
    likelihoods[std::string(recognition::ToString(static_cast<recognition::Feature>(k)))] = row;
  }
  return likelihoods;
}

}  // namespace cogrec::app
