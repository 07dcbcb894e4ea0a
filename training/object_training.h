#pragma once

#include <map>
#include <string>
#include <vector>

#include "recognition/feature_models.h"
#include "recognition/model_training.h"
#include "sim/gl/gl_context.h"
#include "sim/world_config.h"

namespace cogrec::training {

// The bridge between the test bench and recognition: renders each catalogue object alone on a
// table, runs the recognizer on the frames and learns or scores object models. recognition/ never
// sees sim/; this folder sees both.

struct TrainingParams {
  // Horizontal distances from the table centre to the robot base [m].
  std::vector<double> distances_m = {0.9, 1.3, 1.7};
  // Base positions evenly around the table at each distance, the first on the side of the
  // world's robot start. 16 (22.5 degrees apart): a box's geometric numbers change with the side
  // seen, and on views no test scores 8 / 16 / 24 azimuths gave 223 / 232 / 226 of 264 at
  // posterior >= 0.9 (docs/recognition.md).
  int azimuths = 16;
  // Factors on every light's intensity and the ambient level of the world (1 = as in the file).
  std::vector<double> light_scales = {1.0, 0.25};
  // Seed of physics placement and Kinect noise: the same seed gives the same models.
  unsigned seed = 1;
  sim::GlContextKind context = sim::GlContextKind::kOsmesa;
  recognition::ModelTrainingParams fitting;

  // False, with a message naming the field and the rule, when a value is out of range.
  bool IsValid(std::string* error) const;
};

// One rendered look at one object.
struct TrainingView {
  std::string object;
  double distance_m = 0.0;
  double azimuth_rad = 0.0;  // of the base around the table centre, about +z of W
  double light_scale = 1.0;
  // The base would stand inside furniture or a wall: nothing was rendered.
  bool base_collides = false;
  // A recognized segment overlaps the object's ground-truth pixels.
  bool segmented = false;
  int object_pixels = 0;   // ground-truth pixels of the object in the RGB image
  int overlap_pixels = 0;  // of those, inside the chosen segment (its parts, when training joins them)
};

struct TrainingReport {
  std::vector<TrainingView> views;
  double seconds = 0.0;  // wall time of the whole run

  // Views of `object` whose features went into its model, and those rendered without a segment.
  int UsedViews(const std::string& object) const;
  int UnsegmentedViews(const std::string& object) const;
  int CollidingViews(const std::string& object) const;
};

// Learns one model per object of `objects` (catalogue names, in the order given). For each
// object and light scale the world is `base_world` with its room, first table and robot, the
// object alone at the table centre and the lights scaled; the base stands at each distance and
// azimuth facing the table centre, the camera tilted onto the object's mid-height. Throws
// InputError when params are invalid, `base_world` has no table, an object is unknown, or an
// object was segmented in no view; GlContextError when the GL context cannot start.
recognition::ObjectModelSet TrainObjectModels(const sim::WorldConfig& base_world,
                                              const std::vector<std::string>& objects,
                                              const TrainingParams& params,
                                              TrainingReport* report = nullptr);

struct EvaluationParams {
  std::vector<double> distances_m = {1.1, 1.5};
  int azimuths = 8;
  // Azimuths are offset by this fraction of a step so that they fall between training views
  // (with 8 azimuths, half a step would land on the odd ones of TrainingParams' 16: a quarter
  // lies midway).
  double azimuth_offset_steps = 0.25;
  std::vector<double> light_scales = {1.0};
  unsigned seed = 2;
  sim::GlContextKind context = sim::GlContextKind::kOsmesa;
  // Fuse only the nine geometric rows: colour and SIFT rows are set to 0.5 (no evidence).
  bool geometric_only = false;

  bool IsValid(std::string* error) const;
};

// One held-out look, scored.
struct EvaluatedView {
  TrainingView view;
  std::string best_match;        // empty when the object was not segmented
  double best_posterior = 0.0;
  double true_posterior = 0.0;   // posterior of the model of the object itself
  // What the posteriors came from (empty when not segmented): P(M_k | c = o_i) per feature row.
  recognition::FeatureLikelihoods likelihoods;

  // Rendered, and best-matched by the object itself with at least min_posterior.
  bool RecognisedAsItself(double min_posterior) const {
    return !view.base_collides && best_match == view.object && best_posterior >= min_posterior;
  }
};

struct EvaluationReport {
  std::vector<std::string> models;  // the model names, columns of the confusion matrix
  std::vector<EvaluatedView> views; // base_collides views included, unscored
  double seconds = 0.0;

  // counts[true object][best match]; an unsegmented view counts under "(none)".
  std::map<std::string, std::map<std::string, int>> ConfusionMatrix() const;
  // The matrix as text: one row per true object, one column per model and "(none)".
  std::string ConfusionMatrixText() const;
  // Rendered views of `object` recognised as itself with posterior >= min_posterior, and the
  // number of rendered (non-colliding) views.
  int Correct(const std::string& object, double min_posterior) const;
  int Rendered(const std::string& object) const;
};

// Renders `objects` as TrainObjectModels does at the held-out viewpoints of `params` and
// recognises each look with `models`. Throws as TrainObjectModels does, or when `models` is
// invalid or lacks one of `objects`.
EvaluationReport EvaluateRecognition(const sim::WorldConfig& base_world,
                                     const std::vector<std::string>& objects,
                                     const recognition::ObjectModelSet& models,
                                     const EvaluationParams& params);

}  // namespace cogrec::training
