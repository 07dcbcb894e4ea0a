#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"
#include "recognition/front_end.h"
#include "recognition/segmentation_score.h"
#include "sim/gl/gl_context.h"
#include "sim/test_bench.h"
#include "sim/world_config.h"

namespace cogrec::training {

// Randomized cluttered tables rendered on the bench, to score the segmentation on scenes no
// parameter was chosen on (issue 12: "measurement that no one can tune to by accident").
enum class ClutterArrangement {
  kApart,      // objects stand at least 3 cm apart
  kTouching,   // objects stand in pairs, side by side 2 mm apart, turned alike
  kOcclusion,  // objects stand in pairs, one behind the other as the camera sees them
  kImageEdge,  // apart, with the camera turned so that the table runs off the image's side
  // Objects in pairs, the second dropped on the first's top (sim::ObjectPlacement::on_object)
  // where that top holds it, else apart.
  kStacked,
};
const char* ToString(ClutterArrangement arrangement);
// The arrangement ToString names ("image edge" also as "image_edge"); nullopt for another text.
std::optional<ClutterArrangement> ParseClutterArrangement(const std::string& text);

struct ClutterViewParams {
  int views = 40;
  int first_view = 0;  // the views are first_view, first_view + 1, ...; each is drawn the same
  unsigned seed = 1;
  // Objects drawn for a table (fewer stand when the table is full).
  int min_objects = 3;
  int max_objects = 15;
  // View k has arrangement arrangements[k % size].
  std::vector<ClutterArrangement> arrangements = {
      ClutterArrangement::kApart, ClutterArrangement::kTouching, ClutterArrangement::kOcclusion,
      ClutterArrangement::kImageEdge, ClutterArrangement::kStacked};
  // Objects with fewer visible pixels with depth than this are not asked for [px].
  int min_object_pixels = 300;
  sim::GlContextKind context = sim::GlContextKind::kOsmesa;

  // False with a message naming the field when a value is out of range.
  bool IsValid(std::string* error) const;
};

struct ClutterView {
  int index = 0;
  ClutterArrangement arrangement = ClutterArrangement::kApart;
  int objects_placed = 0;
  BasePose2d base;
  double pan_rad = 0.0, tilt_rad = 0.0;
  recognition::SegmentationScore score;
  double front_end_ms = 0.0;  // contexts, octree and segmentation of the view's frame
  // The world's object names; the ground truth's object id k is object_names[k - 1].
  std::vector<std::string> object_names;
};

// One randomized view: its world and where the robot looks from.
struct ClutterScene {
  sim::WorldConfig world;
  ClutterArrangement arrangement = ClutterArrangement::kApart;
  BasePose2d base;
  double pan_rad = 0.0;
  Eigen::Vector3d aim_W = Eigen::Vector3d::Zero();  // the camera's tilt aims it here
};

// Draws the worlds of the views: `base`'s room, lights and robot; one table of random size and
// height in the middle of the room, with random catalogue objects arranged as the view's
// arrangement says. Everything of view k is drawn from (params.seed, k).
class ClutterGenerator {
 public:
  // Reads base's catalogue and its meshes' footprints. Throws InputError for invalid params or
  // files.
  ClutterGenerator(sim::WorldConfig base, ClutterViewParams params);
  // attempt > 0 draws another world for the same view (when the physics rejected one).
  ClutterScene Make(int index, int attempt = 0) const;

  struct Footprint {
    std::string model;
    double half_x_m = 0.0, half_y_m = 0.0;  // half extents of the mesh's bounds in its frame
    // Half extents of its top (the vertices within 5 mm of its highest point) about the model's
    // z axis: what another object can stand on.
    double top_half_x_m = 0.0, top_half_y_m = 0.0;
    double Radius() const;
  };

 private:
  sim::WorldConfig base_;
  ClutterViewParams params_;
  std::vector<Footprint> footprints_;
};

// What can be stacked on what, the rule of both clutter placers (this one and the study's world
// generator): a top of half extents (top_half_x_m, top_half_y_m) holds an object at all when
// both are at least 2.5 cm, and holds one whose footprint's circle has `radius_m` when that is
// at most twice the smaller of them; a bottle's neck holds nothing, a can no cereal box.
bool TopHoldsAnything(double top_half_x_m, double top_half_y_m);
bool TopHolds(double top_half_x_m, double top_half_y_m, double radius_m);
// How far from the support's centre a stacked object's centre is drawn, as a fraction of the
// top's half extents.
constexpr double kStackReach = 0.25;

// The xy half extents of every catalogue model's mesh bounds and of its top, by model name.
// Throws InputError when the catalogue or a mesh cannot be read.
std::vector<ClutterGenerator::Footprint> CatalogueFootprints(const std::string& catalogue_path);

// Sees each view once it is scored: its world, the frame rendered, the ground truth the score
// used (per pixel, 0 = none) and the segments (pixel indices), for pictures and world files.
using ClutterViewSink =
    std::function<void(const ClutterScene& scene, const ClutterView& view,
                       const sim::SimFrame& frame, const std::vector<int>& truth,
                       const std::vector<std::vector<int>>& segments)>;

// Renders view `index` of the generator (its world settled by the physics, drawn again when the
// physics rejects it) from its base, tilted onto the table. Fills scene and tilt_rad when given.
// Throws InputError for invalid files and GlContextError when the GL backend cannot start.
sim::SimFrame RenderClutterView(const ClutterGenerator& generator, int index,
                                const sim::TestBenchOptions& options, ClutterScene* scene = nullptr,
                                double* tilt_rad = nullptr);

// What is scored: the segments of each context of one frame (the front end's, or the
// recognizer's after its model-based joins and cuts).
using ClutterSegmenter = std::function<std::vector<recognition::ContextSegments>(
    const recognition::OrganizedCloud& cloud, const std::optional<RigidTransform>& X_WC,
    const std::optional<CameraIntrinsics>& intrinsics)>;

// Renders params.views views from params.first_view on (each its own world, settled by the
// physics) and scores the segments `segmenter` finds against the rendered labels. Throws
// InputError for invalid params or files.
std::vector<ClutterView> EvaluateClutterSegmentation(const sim::WorldConfig& base,
                                                     const ClutterViewParams& params,
                                                     const ClutterSegmenter& segmenter,
                                                     const ClutterViewSink& sink = nullptr);
// The same with the front end's segments (recognition::RunFrontEnd with `front_end`).
std::vector<ClutterView> EvaluateClutterSegmentation(
    const sim::WorldConfig& base, const ClutterViewParams& params,
    const recognition::FrontEndParams& front_end = {}, const ClutterViewSink& sink = nullptr);

}  // namespace cogrec::training
