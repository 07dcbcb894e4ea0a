#include "training/object_training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "core/input_error.h"
#include "training/solo_views.h"
#include "recognition/cloud_io.h"
#include "recognition/fusion.h"
#include "recognition/recognizer.h"
#include "sim/catalogue.h"
#include "sim/mesh.h"
#include "sim/test_bench.h"

namespace cogrec::training {
namespace {

using Clock = std::chrono::steady_clock;
using recognition::RecognitionResult;
using recognition::RecognizedObject;

constexpr char kNone[] = "(none)";

std::string Number(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", x);
  return text;
}

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

bool CheckViewSet(const std::string& prefix, const std::vector<double>& distances_m, int azimuths,
                  const std::vector<double>& light_scales, std::string* error) {
  auto fail = [&](const std::string& message) {
    if (error) *error = prefix + message;
    return false;
  };
  if (distances_m.empty()) return fail("distances_m: must list at least one distance");
  for (double d : distances_m) {
    if (!(d > 0.0) || !std::isfinite(d)) {
      return fail("distances_m: must be positive distances in metres, got " + Number(d));
    }
  }
  if (azimuths < 1) return fail("azimuths: must be at least 1, got " + std::to_string(azimuths));
  if (light_scales.empty()) return fail("light_scales: must list at least one scale");
  for (double s : light_scales) {
    if (!(s > 0.0) || !std::isfinite(s)) {
      return fail("light_scales: must be positive factors, got " + Number(s));
    }
  }
  return true;
}

// Throws InputError when the world has no table or an object is not in its catalogue.
sim::Catalogue CheckObjects(const sim::WorldConfig& world, const std::vector<std::string>& objects) {
  if (world.tables.empty()) {
    throw InputError(world.file + ": tables: training needs at least one table");
  }
  if (objects.empty()) throw InputError("objects: name at least one catalogue object");
  sim::Catalogue catalogue = sim::LoadCatalogue(world.catalogue_path);
  std::set<std::string> seen;
  for (const std::string& name : objects) {
    catalogue.Get(name, "objects");
    if (!seen.insert(name).second) throw InputError("objects: '" + name + "' is listed twice");
  }
  return catalogue;
}

using LookCallback =
    std::function<void(const TrainingView&, const RecognizedObject* matched)>;

// Renders `object` at every distance and azimuth (offset by `azimuth_offset` steps) under one
// light scale, recognises each look and hands it to `on_look`; colliding poses are handed on
// without rendering.
// With `whole_objects`, the object's parts are joined by their labels (WholeSoloObject), as
// training learns them; without, the object is the one segment covering most of it, as the
// recognizer sees it.
void RenderLooks(const sim::WorldConfig& base_world, const std::string& object,
                 double light_scale, const std::vector<double>& distances_m, int azimuths,
                 double azimuth_offset, unsigned seed, sim::GlContextKind context,
                 const recognition::Recognizer& recognizer, const sim::Catalogue& catalogue,
                 bool whole_objects, const LookCallback& on_look) {
  sim::TestBenchOptions options;
  options.context = context;
  options.seed = seed;
  sim::TestBench bench(SoloWorld(base_world, object, light_scale, seed), options);
  const sim::RobotModel& robot = bench.robot();

  // Aim at the mid-height of the settled object's mesh bounds.
  const sim::Mesh mesh = sim::LoadMesh(catalogue.Get(object, "objects").mesh_path);
  const Eigen::Vector3d mid_O = 0.5 * (mesh.BoundsMin() + mesh.BoundsMax()).cast<double>();
  const Eigen::Vector3d p_WTarget = bench.physics().objects().front().X_WO * mid_O;

  // Azimuth 0 points at the robot's start, so that a single pair of views stays in the room.
  const double azimuth_0 = std::atan2(base_world.robot.start_y_m - p_WTarget.y(),
                                      base_world.robot.start_x_m - p_WTarget.x());
  for (double distance : distances_m) {
    for (int j = 0; j < azimuths; ++j) {
      TrainingView view;
      view.object = object;
      view.distance_m = distance;
      view.azimuth_rad = azimuth_0 + 2.0 * M_PI * (j + azimuth_offset) / azimuths;
      view.light_scale = light_scale;
      const BasePose2d base{p_WTarget.x() + distance * std::cos(view.azimuth_rad),
                            p_WTarget.y() + distance * std::sin(view.azimuth_rad),
                            view.azimuth_rad + M_PI};
      if (bench.physics().BaseCollides(base)) {
        view.base_collides = true;
        on_look(view, nullptr);
        continue;
      }
      const sim::SimFrame frame =
          bench.Capture(base, 0.0, TiltOnto(robot, base.ToTransform(), p_WTarget));
      const recognition::OrganizedCloud cloud = recognition::CloudFromFrame(frame.frame);
      const RecognitionResult result =
          recognizer.Recognize(cloud, frame.frame.X_WC, frame.frame.rgb_intrinsics);
      if (whole_objects) {
        const std::optional<RecognizedObject> whole =
            WholeSoloObject(recognizer, cloud, frame.frame.rgb_intrinsics, result, frame.labels,
                            &view.object_pixels, &view.overlap_pixels);
        view.segmented = whole.has_value();
        on_look(view, whole ? &*whole : nullptr);
        continue;
      }
      const RecognizedObject* matched =
          MatchSoloObject(result, frame.labels, &view.object_pixels, &view.overlap_pixels);
      view.segmented = matched != nullptr;
      on_look(view, matched);
    }
  }
}

}  // namespace

bool TrainingParams::IsValid(std::string* error) const {
  if (!CheckViewSet("TrainingParams.", distances_m, azimuths, light_scales, error)) return false;
  std::string fitting_error;
  if (!fitting.IsValid(&fitting_error)) {
    if (error) *error = "TrainingParams.fitting." + fitting_error;
    return false;
  }
  return true;
}

bool EvaluationParams::IsValid(std::string* error) const {
  if (!CheckViewSet("EvaluationParams.", distances_m, azimuths, light_scales, error)) return false;
  if (!(azimuth_offset_steps >= 0.0 && azimuth_offset_steps < 1.0)) {
    if (error) {
      *error = "EvaluationParams.azimuth_offset_steps: must be in [0, 1), got " +
               Number(azimuth_offset_steps);
    }
    return false;
  }
  return true;
}

int TrainingReport::UsedViews(const std::string& object) const {
  return static_cast<int>(std::count_if(views.begin(), views.end(), [&](const TrainingView& v) {
    return v.object == object && v.segmented;
  }));
}

int TrainingReport::UnsegmentedViews(const std::string& object) const {
  return static_cast<int>(std::count_if(views.begin(), views.end(), [&](const TrainingView& v) {
    return v.object == object && !v.base_collides && !v.segmented;
  }));
}

int TrainingReport::CollidingViews(const std::string& object) const {
  return static_cast<int>(std::count_if(views.begin(), views.end(), [&](const TrainingView& v) {
    return v.object == object && v.base_collides;
  }));
}

recognition::ObjectModelSet TrainObjectModels(const sim::WorldConfig& base_world,
                                              const std::vector<std::string>& objects,
                                              const TrainingParams& params,
                                              TrainingReport* report) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError(error);
  const sim::Catalogue catalogue = CheckObjects(base_world, objects);
  const auto start = Clock::now();
  TrainingReport local;
  TrainingReport& out = report ? *report : local;
  out = {};
  const recognition::Recognizer recognizer;
  recognition::ObjectModelSet models;
  // Per object: the features of each segmented view and the view's pose (distance and azimuth;
  // the same pose under each light).
  std::vector<std::vector<recognition::CandidateFeatures>> all_samples;
  std::vector<std::vector<int>> all_poses;
  for (const std::string& object : objects) {
    std::vector<recognition::CandidateFeatures>& samples = all_samples.emplace_back();
    std::vector<int>& poses = all_poses.emplace_back();
    std::map<std::pair<double, double>, int> pose_ids;
    for (double light : params.light_scales) {
      RenderLooks(base_world, object, light, params.distances_m, params.azimuths, 0.0,
                  params.seed, params.context, recognizer, catalogue, /*whole_objects=*/true,
                  [&](const TrainingView& view, const RecognizedObject* matched) {
                    out.views.push_back(view);
                    if (!matched) return;
                    samples.push_back(matched->features);
                    const auto key = std::make_pair(view.distance_m, view.azimuth_rad);
                    poses.push_back(pose_ids.emplace(key, pose_ids.size()).first->second);
                  });
    }
    if (samples.empty()) {
      throw InputError("objects: '" + object +
                       "' was segmented in no training view; add distances or azimuths");
    }
    models.objects.push_back(recognition::FitObjectModel(object, samples, params.fitting));
  }
  recognition::FitSiftVoteRates(all_samples, all_poses, params.fitting, &models);
  out.seconds = SecondsSince(start);
  return models;
}

std::map<std::string, std::map<std::string, int>> EvaluationReport::ConfusionMatrix() const {
  std::map<std::string, std::map<std::string, int>> counts;
  for (const EvaluatedView& v : views) {
    if (v.view.base_collides) continue;
    ++counts[v.view.object][v.best_match.empty() ? kNone : v.best_match];
  }
  return counts;
}

std::string EvaluationReport::ConfusionMatrixText() const {
  const auto counts = ConfusionMatrix();
  std::vector<std::string> rows;
  for (const EvaluatedView& v : views) {
    if (std::find(rows.begin(), rows.end(), v.view.object) == rows.end()) {
      rows.push_back(v.view.object);
    }
  }
  std::vector<std::string> columns = models;
  columns.push_back(kNone);
  std::ostringstream text;
  char cell[64];
  std::snprintf(cell, sizeof(cell), "%-14s", "true \\ best");
  text << cell;
  // Columns are named by their first five letters to keep the matrix narrow.
  for (const std::string& c : columns) {
    std::snprintf(cell, sizeof(cell), " %6.6s", c.c_str());
    text << cell;
  }
  text << "\n";
  for (const std::string& r : rows) {
    std::snprintf(cell, sizeof(cell), "%-14.14s", r.c_str());
    text << cell;
    const auto row = counts.find(r);
    for (const std::string& c : columns) {
      int n = 0;
      if (row != counts.end() && row->second.count(c) != 0) n = row->second.at(c);
      std::snprintf(cell, sizeof(cell), " %6d", n);
      text << cell;
    }
    text << "\n";
  }
  return text.str();
}

int EvaluationReport::Correct(const std::string& object, double min_posterior) const {
  return static_cast<int>(std::count_if(views.begin(), views.end(), [&](const EvaluatedView& v) {
    return v.view.object == object && v.RecognisedAsItself(min_posterior);
  }));
}

int EvaluationReport::Rendered(const std::string& object) const {
  return static_cast<int>(std::count_if(views.begin(), views.end(), [&](const EvaluatedView& v) {
    return v.view.object == object && !v.view.base_collides;
  }));
}

EvaluationReport EvaluateRecognition(const sim::WorldConfig& base_world,
                                     const std::vector<std::string>& objects,
                                     const recognition::ObjectModelSet& models,
                                     const EvaluationParams& params) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError(error);
  if (!models.IsValid(&error)) throw InputError("models: " + error);
  const sim::Catalogue catalogue = CheckObjects(base_world, objects);
  const std::vector<std::string> names = models.names();
  for (const std::string& object : objects) {
    if (models.Find(object) == nullptr) throw InputError("models: no model of '" + object + "'");
  }
  const auto start = Clock::now();
  EvaluationReport report;
  report.models = names;
  const recognition::Recognizer recognizer({}, models);
  const std::vector<double> priors(names.size(), 1.0 / static_cast<double>(names.size()));
  for (const std::string& object : objects) {
    const int truth = static_cast<int>(std::find(names.begin(), names.end(), object) -
                                       names.begin());
    for (double light : params.light_scales) {
      RenderLooks(base_world, object, light, params.distances_m, params.azimuths,
                  params.azimuth_offset_steps, params.seed, params.context, recognizer, catalogue,
                  /*whole_objects=*/false,
                  [&](const TrainingView& view, const RecognizedObject* matched) {
                    EvaluatedView scored;
                    scored.view = view;
                    if (matched) {
                      std::vector<double> posteriors = matched->posteriors;
                      if (params.geometric_only) {
                        recognition::FeatureLikelihoods geometric = matched->likelihoods;
                        for (int k : {recognition::kColourFeatureRow,
                                      recognition::kSiftFeatureRow}) {
                          std::fill(geometric.per_feature[k].begin(),
                                    geometric.per_feature[k].end(), 0.5);
                        }
                        posteriors = recognition::Posteriors(geometric, priors);
                      }
                      const int best = static_cast<int>(
                          std::max_element(posteriors.begin(), posteriors.end()) -
                          posteriors.begin());
                      scored.best_match = names[best];
                      scored.best_posterior = posteriors[best];
                      scored.true_posterior = posteriors[truth];
                      scored.likelihoods = matched->likelihoods;
                    }
                    report.views.push_back(std::move(scored));
                  });
    }
  }
  report.seconds = SecondsSince(start);
  return report;
}

}  // namespace cogrec::training
