// cogrec evaluate-segmentation: object-level recall and precision of the recognition front end
// against ground truth, per kind of scene.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/json_file.h"
#include "app/rendered_views.h"
#include "core/atomic_output.h"
#include "core/input_error.h"
#include "frame_io/preview.h"
#include "recognition/cloud_io.h"
#include "recognition/feature_models.h"
#include "recognition/front_end.h"
#include "recognition/mosd.h"
#include "recognition/recognizer.h"
#include "recognition/segmentation_score.h"
#include "sim/test_bench.h"
#include "sim/world_config.h"
#include "sim/world_writer.h"
#include "training/clutter_views.h"

namespace cogrec::app {
namespace {

namespace fs = std::filesystem;

struct EvaluateSegmentationFlags {
  std::vector<std::string> mosd;
  RenderedViewFlags views;
  recognition::SegmentationScoreParams score;
  bool per_scene = false;
  std::vector<std::string> set;
  std::string json;
  std::string pictures;
  std::string models;
};

// One parameter --set may change: whether it is the recognizer's own (the part merge and the
// cuts, set with --models only) and how a value is checked and stored.
struct Settable {
  bool recognizer = false;
  std::function<void(double value, const std::string& set)> assign;
};

// Every parameter --set may change, by the name it takes it under: the front end's numbers, and
// the recognizer's numbers, flags (0 or 1) and counts (whole numbers).
std::map<std::string, Settable> SettableParams(recognition::RecognizerParams* p) {
  std::map<std::string, Settable> out;
  auto number = [&](const char* name, double* field, bool recognizer = false) {
    out[name] = {recognizer, [field](double value, const std::string&) { *field = value; }};
  };
  auto flag = [&](const char* name, bool* field) {
    out[name] = {true, [field](double value, const std::string& set) {
                   if (value != 0.0 && value != 1.0) {
                     throw InputError("--set " + set + ": give 0 or 1");
                   }
                   *field = value == 1.0;
                 }};
  };
  auto count = [&](const char* name, int* field) {
    out[name] = {true, [field](double value, const std::string& set) {
                   if (value != std::floor(value) || std::abs(value) > 1e9) {
                     throw InputError("--set " + set + ": give a whole number");
                   }
                   *field = static_cast<int>(value);
                 }};
  };
  recognition::ContextParams& c = p->front_end.contexts;
  number("contexts.inlier_distance_m", &c.inlier_distance_m);
  number("contexts.max_object_height_m", &c.max_object_height_m);
  number("contexts.min_inlier_fraction", &c.min_inlier_fraction);
  recognition::SegmentationParams& g = p->front_end.segmentation;
  number("segmentation.max_concave_angle_rad", &g.max_concave_angle_rad);
  number("segmentation.min_crease_rise_rad", &g.min_crease_rise_rad);
  number("segmentation.max_convex_angle_rad", &g.max_convex_angle_rad);
  number("segmentation.min_convex_alignment", &g.min_convex_alignment);
  number("segmentation.min_step_to_ray_angle_rad", &g.min_step_to_ray_angle_rad);
  number("segmentation.max_colour_distance", &g.max_colour_distance);
  number("segmentation.min_seam_colour_distance", &g.min_seam_colour_distance);
  number("segmentation.seam_band_m", &g.seam_band_m);
  number("segmentation.min_seam_outline_step_m", &g.min_seam_outline_step_m);
  number("segmentation.min_ledge_seam_colour_distance", &g.min_ledge_seam_colour_distance);
  number("segmentation.min_seam_ledge_points", &g.min_seam_ledge_points);
  number("segmentation.min_stepped_seam_colour_distance", &g.min_stepped_seam_colour_distance);
  number("segmentation.min_seam_facing_change", &g.min_seam_facing_change);
  number("segmentation.min_kept_piece_colour_distance", &g.min_kept_piece_colour_distance);
  number("segmentation.convexity_patch_m", &g.convexity_patch_m);
  number("segmentation.max_patch_concave_angle_rad", &g.max_patch_concave_angle_rad);
  number("segmentation.max_occluded_gap_m", &g.max_occluded_gap_m);
  number("segmentation.occlusion_margin_m", &g.occlusion_margin_m);
  number("merge_evidence_tolerance", &p->merge_evidence_tolerance, true);
  number("merge_min_union_evidence", &p->merge_min_union_evidence, true);
  number("split_max_whole_evidence", &p->split_max_whole_evidence, true);
  number("split_min_part_evidence", &p->split_min_part_evidence, true);
  number("split_evidence_gain", &p->split_evidence_gain, true);
  number("split_min_side_shape_evidence", &p->split_min_side_shape_evidence, true);
  number("split_side_step_m", &p->split_side_step_m, true);
  number("split_min_side_part_evidence", &p->split_min_side_part_evidence, true);
  number("split_min_upper_part_height_m", &p->split_min_upper_part_height_m, true);
  flag("merge_parts_of_one_object", &p->merge_parts_of_one_object);
  flag("split_stacked_objects", &p->split_stacked_objects);
  flag("split_touching_objects", &p->split_touching_objects);
  flag("split_lower_top_hidden", &p->split_lower_top_hidden);
  count("split_min_part_cells", &p->split_min_part_cells);
  count("split_min_part_points", &p->split_min_part_points);
  count("split_screened_cuts", &p->split_screened_cuts);
  return out;
}

// The shipped recognizer parameters (front end included) with each --set NAME=VALUE applied;
// `with_models` says whether the recognizer's own ones may be set.
recognition::RecognizerParams ParamsWithOverrides(const std::vector<std::string>& sets,
                                                  bool with_models) {
  recognition::RecognizerParams params;
  const std::map<std::string, Settable> settable = SettableParams(&params);
  for (const std::string& set : sets) {
    const std::size_t eq = set.find('=');
    const std::string name = set.substr(0, eq);
    const auto it = settable.find(name);
    if (eq == std::string::npos || it == settable.end()) {
      std::string front_end, own;
      for (const auto& [known, how] : settable) {
        std::string& list = how.recognizer ? own : front_end;
        list += (list.empty() ? "" : ", ") + known;
      }
      throw InputError("--set " + set + ": expected NAME=VALUE with NAME one of " + front_end +
                       "; with --models also " + own);
    }
    if (it->second.recognizer && !with_models) {
      throw InputError("--set " + set + ": " + name +
                       " is the recognizer's, which runs with --models only");
    }
    double value = 0.0;
    try {
      std::size_t used = 0;
      value = std::stod(set.substr(eq + 1), &used);
      if (used != set.size() - eq - 1) throw std::invalid_argument("trailing characters");
    } catch (const std::exception&) {
      throw InputError("--set " + set + ": the value is not a number");
    }
    it->second.assign(value, set);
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
  // Rendered views: the world's object names by ground-truth id - 1; mOSD scenes have none.
  std::vector<std::string> object_names;

  // How the scene names ground-truth object `id`.
  std::string ObjectName(int id) const {
    if (id >= 1 && id <= static_cast<int>(object_names.size())) return object_names[id - 1];
    return "object " + std::to_string(id);
  }
  // Each glued object and the one its segment holds most of, "a+b, c+d".
  std::string GluedPairs() const {
    std::string text;
    for (const auto& [object, other] : score.glued_pairs) {
      text += (text.empty() ? "" : ", ") + ObjectName(object) + "+" + ObjectName(other);
    }
    return text;
  }
};

// DIR/NAME.png: the segments over the frame's colours beside the ground truth, one colour an
// object, with the scene's score as the caption.
void WriteScenePicture(const fs::path& dir, const SceneResult& scene,
                       const std::vector<std::uint8_t>& rgb, int width, int height,
                       const std::vector<int>& truth,
                       const std::vector<std::vector<int>>& segments) {
  cv::Mat left = SegmentsOverRgb(rgb, width, height, segments);
  cv::Mat right = IdFalseColour(truth, width, height);
  const recognition::SegmentationScore& s = scene.score;
  CaptionImage(&left, scene.name + " (" + scene.category + "): " + std::to_string(s.segments) +
                          " segments, " + std::to_string(s.extra) + " extra");
  CaptionImage(&right, "truth: " + std::to_string(s.objects) + " objects, " +
                           std::to_string(s.found) + " found, " + std::to_string(s.glued) +
                           " glued");
  cv::Mat picture;
  cv::hconcat(left, right, picture);
  WriteImage((dir / (scene.name + ".png")).string(), picture);
}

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

// Scores one labelled mOSD capture; with `pictures`, also writes its picture there.
SceneResult ScoreMosdScene(const fs::path& file, const training::ClutterSegmenter& segmenter,
                           const recognition::SegmentationScoreParams& params,
                           const fs::path& pictures) {
  const recognition::OrganizedCloud cloud = recognition::LoadOrganizedPcd(file.string());
  const std::vector<int> truth =
      recognition::MosdObjectOfPixel(recognition::LoadPcdUintField(file.string(), "label"));
  const auto start = std::chrono::steady_clock::now();
  const std::vector<recognition::ContextSegments> front =
      segmenter(cloud, std::nullopt, std::nullopt);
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
  if (!pictures.empty()) {
    WriteScenePicture(pictures, result, cloud.rgb, cloud.width, cloud.height, truth, segments);
  }
  return result;
}

// Rendered cluttered tables, one world a view; their category is the arrangement. With
// `pictures`, also writes each view's picture there and its world as VIEW.world.yaml, whose first
// lines give the `cogrec render` command that renders the view again.
std::vector<SceneResult> ScoreRenderedViews(const EvaluateSegmentationFlags& flags,
                                            const training::ClutterSegmenter& segmenter,
                                            const fs::path& pictures) {
  const training::ClutterViewParams params = flags.views.Params();
  training::ClutterViewSink sink;
  if (!pictures.empty()) {
    sink = [&](const training::ClutterScene& scene, const training::ClutterView& view,
               const sim::SimFrame& frame, const std::vector<int>& truth,
               const std::vector<std::vector<int>>& segments) {
      const std::string name = "view" + std::to_string(view.index);
      char render[256];
      std::snprintf(render, sizeof(render),
                    "cogrec render %s.world.yaml --robot %.4f,%.4f,%.3f --pan %.3f --tilt %.3f "
                    "--out %s",
                    name.c_str(), view.base.x_m, view.base.y_m, view.base.yaw_rad * 180.0 / M_PI,
                    view.pan_rad * 180.0 / M_PI, view.tilt_rad * 180.0 / M_PI, name.c_str());
      sim::WriteWorldFile(scene.world, (pictures / (name + ".world.yaml")).string(),
                          "cogrec evaluate-segmentation --rendered, seed " +
                              std::to_string(flags.views.seed) + ", " + name + " (" +
                              training::ToString(view.arrangement) + ")\nrender it again: " +
                              render);
      const CameraIntrinsics& K = frame.frame.rgb_intrinsics;
      WriteScenePicture(pictures,
                        {name, training::ToString(view.arrangement), view.score, 0.0, {}},
                        frame.frame.rgb, K.width, K.height, truth, segments);
    };
  }
  const std::vector<training::ClutterView> views = training::EvaluateClutterSegmentation(
      sim::LoadWorldConfig(flags.views.world), params, segmenter, sink);
  std::vector<SceneResult> results;
  for (const training::ClutterView& view : views) {
    results.push_back({"view" + std::to_string(view.index), training::ToString(view.arrangement),
                       view.score, view.front_end_ms, view.object_names});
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
  const recognition::SegmentationScoreParams& params = flags.score;
  if (flags.mosd.empty() && flags.views.rendered == 0) {
    throw InputError("give the scenes to score: --mosd PATH (real scenes) or --rendered N");
  }
  if (!flags.json.empty()) CheckJsonFolder(flags.json);
  const recognition::RecognizerParams recognizer_params =
      ParamsWithOverrides(flags.set, !flags.models.empty());
  const recognition::FrontEndParams& front_params = recognizer_params.front_end;
  // Without models the front end's segments are scored; with them the recognizer's, after the
  // parts it joins and the stacks it cuts by the models' evidence.
  std::optional<recognition::Recognizer> recognizer;
  if (!flags.models.empty()) {
    if (!fs::is_regular_file(flags.models)) {
      throw InputError("--models " + flags.models + ": no such file");
    }
    recognizer.emplace(recognizer_params, recognition::ReadObjectModels(flags.models));
  }
  const training::ClutterSegmenter segmenter =
      [&](const recognition::OrganizedCloud& cloud, const std::optional<RigidTransform>& X_WC,
          const std::optional<CameraIntrinsics>& K) {
        if (recognizer) return recognizer->Recognize(cloud, X_WC, K).front_end;
        return recognition::RunFrontEnd(cloud, X_WC, K, front_params);
      };
  std::vector<fs::path> files;
  for (const std::string& argument : flags.mosd) {
    for (const fs::path& file : PcdFiles(argument)) files.push_back(file);
  }
  std::vector<SceneResult> scenes;
  const auto score_all = [&](const fs::path& pictures) {
    for (const fs::path& file : files) {
      scenes.push_back(ScoreMosdScene(file, segmenter, params, pictures));
    }
    if (flags.views.rendered > 0) {
      for (SceneResult& view : ScoreRenderedViews(flags, segmenter, pictures)) {
        scenes.push_back(view);
      }
    }
  };
  if (flags.pictures.empty()) {
    score_all({});
  } else {
    // The folder of pictures is written whole or not at all.
    WriteAtomically(flags.pictures, OutputKind::kDirectory, score_all);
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
      const std::string glued = scene.GluedPairs();
      std::printf("%-18s %7d %5d %8d %5d %5d %4.0f  (%s)%s%s\n", scene.name.c_str(),
                  scene.score.objects, scene.score.found, scene.score.segments, scene.score.extra,
                  scene.score.glued, scene.ms, scene.category.c_str(),
                  glued.empty() ? "" : "  glued: ", glued.c_str());
    }
  }
  std::printf("category           scenes objects found recall precision extra/scene glued\n");
  for (const auto& [category, entry] : by_category) PrintRow(category, entry.first, entry.second);
  PrintRow("all", static_cast<int>(scenes.size()), total);
  std::printf("%.1f ms a scene (%s); IoU >= %g\n",
              ms / std::max<std::size_t>(1, scenes.size()),
              flags.models.empty() ? "contexts, octree, segmentation" : "recognition with models",
              flags.score.min_iou);

  if (!flags.json.empty()) {
    nlohmann::json root = {{"min_iou", flags.score.min_iou}, {"total", ScoreJson(total)}};
    for (const auto& [category, entry] : by_category) {
      root["categories"][category] = ScoreJson(entry.second);
      root["categories"][category]["scenes"] = entry.first;
    }
    for (const SceneResult& scene : scenes) {
      nlohmann::json row = ScoreJson(scene.score);
      row["scene"] = scene.name;
      row["category"] = scene.category;
      row["ms"] = scene.ms;
      row["glued_pairs"] = nlohmann::json::array();
      for (const auto& [object, other] : scene.score.glued_pairs) {
        row["glued_pairs"].push_back({scene.ObjectName(object), scene.ObjectName(other)});
      }
      root["scenes"].push_back(row);
    }
    WriteJsonFile(flags.json, root);
  }
  return 0;
}

}  // namespace

Action AddEvaluateSegmentationCommand(CLI::App* command) {
  auto flags = std::make_shared<EvaluateSegmentationFlags>();
  auto options = std::make_shared<CommandOptions>(command);
  options->Repeated("--mosd", &flags->mosd,
                    "Real scenes with mOSD ground truth: a labelled organized PCD, or a folder "
                    "searched for *.pcd (such as ../shared/data/mOSD); repeatable");
  DeclareRenderedViewOptions(
      options.get(), &flags->views,
      "Also render this many randomized cluttered tables on the bench (3 to 15 objects, "
      "arranged as --arrangements says; one world a view) and score them against the rendered "
      "labels");
  options->Value("--min-iou", &flags->score.min_iou,
                 "An object is found when one segment covers it at this intersection over union")
      .ShowDefault()
      .Sets("min_iou");
  options->Repeated("--set", &flags->set,
                    "Change one parameter, NAME=VALUE (such as segmentation.max_occluded_gap_m=0; "
                    "with --models also the recognizer's merge and cuts, such as "
                    "split_touching_objects=0), to compare settings; repeatable");
  options->Switch("--per-scene", &flags->per_scene,
                  "Also print one line a scene, with its glued objects (each and the object its "
                  "segment holds most of, by name in rendered views)");
  options->Value("--json", &flags->json,
                 "Also write the scores per scene and category to this JSON file (per scene "
                 "also glued_pairs)");
  options->Value("--models", &flags->models,
                 "Trained object models (such as build/models/object_models.json): score the "
                 "segments the recognizer delivers, after the parts of one object it joins and "
                 "the stacks it cuts by the models' evidence, instead of the front end's");
  options->Value("--pictures", &flags->pictures,
                 "Also write a picture a scene to this folder (segments over the colours beside "
                 "the ground truth) and, for rendered views, the world file with the `cogrec "
                 "render` command that renders the view again");
  command->footer(
      "Runs the recognition front end (contexts, octree, segmentation) on each scene and scores "
      "its segments against the ground truth: recall (objects covered by one segment at "
      "--min-iou), precision (segments that cover an object so), extra segments a scene, and "
      "glued objects (a segment holds a quarter of the object and a quarter of it is another "
      "object), per category of scene (mOSD) or arrangement (rendered) and in all. Rendered "
      "objects count when at least 300 of their pixels have depth.");
  return CheckedAction(options, [flags, options] {
    options->CheckParams(flags->score);
    return RunEvaluateSegmentation(*flags);
  });
}

}  // namespace cogrec::app
