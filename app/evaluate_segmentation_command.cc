// cogrec evaluate-segmentation: object-level recall and precision of the recognition front end
// against ground truth, per kind of scene.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/json_file.h"
#include "app/rendered_views.h"
#include "core/input_error.h"
#include "recognition/cloud_io.h"
#include "recognition/front_end.h"
#include "recognition/mosd.h"
#include "recognition/segmentation_score.h"
#include "sim/world_config.h"
#include "training/clutter_views.h"

namespace cogrec::app {
namespace {

namespace fs = std::filesystem;

struct EvaluateSegmentationFlags {
  std::vector<std::string> mosd;
  RenderedViewFlags views;
  double min_iou = 0.5;
  bool per_scene = false;
  std::vector<std::string> set;
  std::string json;
};

// The front-end parameters --set may change, by the name it takes them under.
std::map<std::string, double*> SettableParams(recognition::FrontEndParams* p) {
  return {{"contexts.inlier_distance_m", &p->contexts.inlier_distance_m},
          {"contexts.max_object_height_m", &p->contexts.max_object_height_m},
          {"contexts.min_inlier_fraction", &p->contexts.min_inlier_fraction},
          {"segmentation.max_concave_angle_rad", &p->segmentation.max_concave_angle_rad},
          {"segmentation.min_crease_rise_rad", &p->segmentation.min_crease_rise_rad},
          {"segmentation.max_convex_angle_rad", &p->segmentation.max_convex_angle_rad},
          {"segmentation.min_convex_alignment", &p->segmentation.min_convex_alignment},
          {"segmentation.min_step_to_ray_angle_rad", &p->segmentation.min_step_to_ray_angle_rad},
          {"segmentation.max_colour_distance", &p->segmentation.max_colour_distance},
          {"segmentation.max_occluded_gap_m", &p->segmentation.max_occluded_gap_m},
          {"segmentation.occlusion_margin_m", &p->segmentation.occlusion_margin_m}};
}

// The shipped front-end parameters with each --set NAME=VALUE applied.
recognition::FrontEndParams ParamsWithOverrides(const std::vector<std::string>& sets) {
  recognition::FrontEndParams params;
  const std::map<std::string, double*> settable = SettableParams(&params);
  for (const std::string& set : sets) {
    const std::size_t eq = set.find('=');
    const std::string name = set.substr(0, eq);
    const auto it = settable.find(name);
    if (eq == std::string::npos || it == settable.end()) {
      std::string names;
      for (const auto& [known, value] : settable) names += (names.empty() ? "" : ", ") + known;
      throw InputError("--set " + set + ": expected NAME=VALUE with NAME one of " + names);
    }
    try {
      std::size_t used = 0;
      *it->second = std::stod(set.substr(eq + 1), &used);
      if (used != set.size() - eq - 1) throw std::invalid_argument("trailing characters");
    } catch (const std::exception&) {
      throw InputError("--set " + set + ": the value is not a number");
    }
  }
  std::string error;
  if (!params.IsValid(&error)) throw InputError("--set: " + error);
  return params;
}

struct SceneResult {
  std::string name;
  std::string category;
  recognition::SegmentationScore score;
  double ms = 0.0;
};

// The PCD files a --mosd argument names: the file itself, or every *.pcd under the folder,
// sorted by name.
std::vector<fs::path> PcdFiles(const std::string& argument) {
  const fs::path path(argument);
  if (fs::is_regular_file(path)) return {path};
  if (!fs::is_directory(path)) throw InputError(argument + ": --mosd: no such file or folder");
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(path)) {
    if (entry.is_regular_file() && entry.path().extension() == ".pcd") files.push_back(entry.path());
  }
  if (files.empty()) throw InputError(argument + ": --mosd: the folder holds no .pcd file");
  std::sort(files.begin(), files.end());
  return files;
}

SceneResult ScoreMosdScene(const fs::path& file, const recognition::FrontEndParams& front_params,
                           const recognition::SegmentationScoreParams& params) {
  const recognition::OrganizedCloud cloud = recognition::LoadOrganizedPcd(file.string());
  const std::vector<int> truth =
      recognition::MosdObjectOfPixel(recognition::LoadPcdUintField(file.string(), "label"));
  const auto start = std::chrono::steady_clock::now();
  const std::vector<recognition::ContextSegments> front =
      recognition::RunFrontEnd(cloud, std::nullopt, std::nullopt, front_params);
  SceneResult result;
  result.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                  .count();
  std::vector<std::vector<int>> segments;
  for (const recognition::ContextSegments& context : front) {
    for (const recognition::ObjectSegment& segment : context.segments) {
      segments.push_back(segment.pixels);
    }
  }
  result.name = file.stem().string();
  result.category = recognition::MosdCategory(result.name);
  result.score = recognition::ScoreSegmentation(truth, segments, params);
  return result;
}

// Rendered cluttered tables, one world a view; their category is the arrangement.
std::vector<SceneResult> ScoreRenderedViews(const EvaluateSegmentationFlags& flags,
                                            const recognition::FrontEndParams& front_params) {
  const training::ClutterViewParams params = flags.views.Params();
  const auto start = std::chrono::steady_clock::now();
  const std::vector<training::ClutterView> views =
      training::EvaluateClutterSegmentation(sim::LoadWorldConfig(flags.views.world), params, front_params);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                        .count();
  std::vector<SceneResult> results;
  for (const training::ClutterView& view : views) {
    results.push_back({"view" + std::to_string(view.index), training::ToString(view.arrangement),
                       view.score, ms / views.size()});
  }
  return results;
}

void PrintRow(const std::string& name, int scenes, const recognition::SegmentationScore& s) {
  std::printf("%-18s %6d %7d %5d %6.3f %9.3f %6.2f %5d\n", name.c_str(), scenes, s.objects,
              s.found, s.Recall(), s.Precision(), scenes > 0 ? double(s.extra) / scenes : 0.0,
              s.glued);
}

nlohmann::json ScoreJson(const recognition::SegmentationScore& s) {
  return {{"objects", s.objects},   {"found", s.found},         {"recall", s.Recall()},
          {"segments", s.segments}, {"precision", s.Precision()}, {"extra", s.extra},
          {"glued", s.glued}};
}

int RunEvaluateSegmentation(const EvaluateSegmentationFlags& flags) {
  recognition::SegmentationScoreParams params;
  params.min_iou = flags.min_iou;
  std::string error;
  if (!params.IsValid(&error)) throw InputError("--min-iou: must be in (0, 1]");
  if (flags.mosd.empty() && flags.views.rendered <= 0) {
    throw InputError("give the scenes to score: --mosd PATH (real scenes) or --rendered N");
  }
  if (flags.views.rendered < 0) throw InputError("--rendered: must be 0 or more views");
  if (!flags.json.empty()) CheckJsonFolder(flags.json);
  const recognition::FrontEndParams front_params = ParamsWithOverrides(flags.set);
  std::vector<fs::path> files;
  for (const std::string& argument : flags.mosd) {
    for (const fs::path& file : PcdFiles(argument)) files.push_back(file);
  }
  std::vector<SceneResult> scenes;
  for (const fs::path& file : files) scenes.push_back(ScoreMosdScene(file, front_params, params));
  if (flags.views.rendered > 0) {
    for (SceneResult& view : ScoreRenderedViews(flags, front_params)) scenes.push_back(view);
  }

  std::map<std::string, std::pair<int, recognition::SegmentationScore>> by_category;
  recognition::SegmentationScore total;
  double ms = 0.0;
  if (flags.per_scene) std::printf("scene              objects found segments extra glued   ms\n");
  for (const SceneResult& scene : scenes) {
    auto& [count, score] = by_category[scene.category];
    ++count;
    score += scene.score;
    total += scene.score;
    ms += scene.ms;
    if (flags.per_scene) {
      std::printf("%-18s %7d %5d %8d %5d %5d %4.0f  (%s)\n", scene.name.c_str(),
                  scene.score.objects, scene.score.found, scene.score.segments, scene.score.extra,
                  scene.score.glued, scene.ms, scene.category.c_str());
    }
  }
  std::printf("category           scenes objects found recall precision extra/scene glued\n");
  for (const auto& [category, entry] : by_category) PrintRow(category, entry.first, entry.second);
  PrintRow("all", static_cast<int>(scenes.size()), total);
  std::printf("%.1f ms a scene; IoU >= %g\n", ms / std::max<std::size_t>(1, scenes.size()),
              flags.min_iou);

  if (!flags.json.empty()) {
    nlohmann::json root = {{"min_iou", flags.min_iou}, {"total", ScoreJson(total)}};
    for (const auto& [category, entry] : by_category) {
      root["categories"][category] = ScoreJson(entry.second);
      root["categories"][category]["scenes"] = entry.first;
    }
    for (const SceneResult& scene : scenes) {
      nlohmann::json row = ScoreJson(scene.score);
      row["scene"] = scene.name;
      row["category"] = scene.category;
      row["ms"] = scene.ms;
      root["scenes"].push_back(row);
    }
    WriteJsonFile(flags.json, root);
  }
  return 0;
}

}  // namespace

Action AddEvaluateSegmentationCommand(CLI::App* command) {
  auto flags = std::make_shared<EvaluateSegmentationFlags>();
  command->add_option("--mosd", flags->mosd,
                      "Real scenes with mOSD ground truth: a labelled organized PCD, or a folder "
                      "searched for *.pcd (such as ../shared/data/mOSD); repeatable");
  AddRenderedViewOptions(command, &flags->views,
                         "Also render this many randomized cluttered tables on the bench (3 to 15 "
                         "objects apart, touching, one behind another, or cut by the image edge; "
                         "one world a view) and score them against the rendered labels");
  command->add_option("--min-iou", flags->min_iou,
                      "An object is found when one segment covers it at this intersection over "
                      "union")
      ->capture_default_str();
  command->add_option("--set", flags->set,
                      "Change one front-end parameter, NAME=VALUE (such as "
                      "segmentation.max_occluded_gap_m=0), to compare settings; repeatable");
  command->add_flag("--per-scene", flags->per_scene, "Also print one line a scene");
  command->add_option("--json", flags->json,
                      "Also write the scores per scene and category to this JSON file");
  command->footer(
      "Runs the recognition front end (contexts, octree, segmentation) on each scene and scores "
      "its segments against the ground truth: recall (objects covered by one segment at "
      "--min-iou), precision (segments that cover an object so), extra segments a scene, and "
      "glued objects (a segment holds a quarter of the object and a quarter of it is another "
      "object), per category of scene (mOSD) or arrangement (rendered) and in all. Rendered "
      "objects count when at least 300 of their pixels have depth.");
  return [flags] { return RunEvaluateSegmentation(*flags); };
}

}  // namespace cogrec::app
