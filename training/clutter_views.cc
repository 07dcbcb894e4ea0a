#include "training/clutter_views.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>

#include "core/input_error.h"
#include "recognition/cloud_io.h"
#include "sim/catalogue.h"
#include "sim/mesh.h"
#include "sim/test_bench.h"
#include "training/solo_views.h"

namespace cogrec::training {
namespace {

constexpr double kPi = 3.14159265358979;
// Spacing between objects that stand apart, and between a touching pair [m].
constexpr double kApartGapM = 0.03;
constexpr double kTouchingGapM = 0.002;
// Objects keep this far inside the table's edge [m].
constexpr double kEdgeMarginM = 0.02;
// The robot base stands this far from the table's edge and from the walls [m].
constexpr double kMinTableClearanceM = 0.35, kMaxTableClearanceM = 0.9;
constexpr double kWallClearanceM = 0.3;
constexpr int kMaxRedraws = 20;
// Draws of a pair's second for one first before that first is left alone.
constexpr int kMaxPairTries = 20;
// The stacking rule's numbers (TopHolds).
constexpr double kMinTopHalfM = 0.025;
constexpr double kMaxOverhang = 2.0;
// The band below a mesh's highest point that counts as its top [m].
constexpr double kTopBandM = 0.005;

// An object standing at xy with yaw: its footprint's circle for the overlap test.
struct Placed {
  const ClutterGenerator::Footprint* footprint;
  Eigen::Vector2d xy;
  double yaw_rad;
  int partner = -1;  // the object it touches on purpose, whose circle it may overlap
  bool stacked = false;  // dropped on `partner`'s top, at `offset_m` in the partner's frame
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();
};

bool Fits(const std::vector<Placed>& placed, const Placed& candidate,
          const sim::TableConfig& table) {
  const double r = candidate.footprint->Radius();
  const Eigen::Vector2d local = candidate.xy - Eigen::Vector2d(table.center_m[0], table.center_m[1]);
  if (std::abs(local.x()) > table.size_m[0] / 2 - r - kEdgeMarginM ||
      std::abs(local.y()) > table.size_m[1] / 2 - r - kEdgeMarginM) {
    return false;
  }
  for (int k = 0; k < static_cast<int>(placed.size()); ++k) {
    if (k == candidate.partner) continue;
    const double need = r + placed[k].footprint->Radius() + kApartGapM;
    if ((placed[k].xy - candidate.xy).norm() < need) return false;
  }
  return true;
}

// The robot base around the table, facing its centre, at a random side and clearance.
BasePose2d DrawBase(const sim::WorldConfig& world, std::mt19937_64* rng) {
  const sim::TableConfig& table = world.tables.front();
  std::uniform_real_distribution<double> azimuth(-kPi, kPi);
  std::uniform_real_distribution<double> clearance(kMinTableClearanceM, kMaxTableClearanceM);
  for (int attempt = 0;; ++attempt) {
    const double a = azimuth(*rng);
    const double c = std::abs(std::cos(a)), s = std::abs(std::sin(a));
    // Distance from the centre to the table's edge along the azimuth.
    const double edge = std::min(c > 1e-9 ? table.size_m[0] / 2 / c : 1e9,
                                 s > 1e-9 ? table.size_m[1] / 2 / s : 1e9);
    const double d = edge + clearance(*rng);
    BasePose2d base{table.center_m[0] + d * std::cos(a), table.center_m[1] + d * std::sin(a),
                    a + kPi};
    const bool in_room = base.x_m > kWallClearanceM && base.y_m > kWallClearanceM &&
                         base.x_m < world.room.width_m - kWallClearanceM &&
                         base.y_m < world.room.length_m - kWallClearanceM;
    if (in_room || attempt > 1000) return base;
  }
}

}  // namespace

const char* ToString(ClutterArrangement arrangement) {
  switch (arrangement) {
    case ClutterArrangement::kApart: return "apart";
    case ClutterArrangement::kTouching: return "touching";
    case ClutterArrangement::kOcclusion: return "occlusion";
    case ClutterArrangement::kImageEdge: return "image edge";
    case ClutterArrangement::kStacked: return "stacked";
  }
  return "?";
}

std::optional<ClutterArrangement> ParseClutterArrangement(const std::string& text) {
  for (const ClutterArrangement a :
       {ClutterArrangement::kApart, ClutterArrangement::kTouching, ClutterArrangement::kOcclusion,
        ClutterArrangement::kImageEdge, ClutterArrangement::kStacked}) {
    if (text == ToString(a)) return a;
  }
  if (text == "image_edge") return ClutterArrangement::kImageEdge;
  return std::nullopt;
}

bool ClutterViewParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (views < 1) return fail("views: must be at least 1");
  if (first_view < 0) return fail("first_view: must be 0 or more");
  if (min_objects < 1) return fail("min_objects: must be at least 1");
  if (max_objects < min_objects) return fail("max_objects: must be at least min_objects");
  if (arrangements.empty()) return fail("arrangements: must name at least one");
  if (min_object_pixels < 1) return fail("min_object_pixels: must be at least 1");
  return true;
}

bool TopHoldsAnything(double top_half_x_m, double top_half_y_m) {
  return std::min(top_half_x_m, top_half_y_m) >= kMinTopHalfM;
}

bool TopHolds(double top_half_x_m, double top_half_y_m, double radius_m) {
  return TopHoldsAnything(top_half_x_m, top_half_y_m) &&
         radius_m <= kMaxOverhang * std::min(top_half_x_m, top_half_y_m);
}

double ClutterGenerator::Footprint::Radius() const { return std::hypot(half_x_m, half_y_m); }

ClutterGenerator::ClutterGenerator(sim::WorldConfig base, ClutterViewParams params)
    : base_(std::move(base)), params_(std::move(params)) {
  std::string error;
  if (!params_.IsValid(&error)) throw InputError("ClutterViewParams." + error);
  if (base_.tables.empty()) throw InputError(base_.file + ": tables: the clutter views need one");
  footprints_ = CatalogueFootprints(base_.catalogue_path);
}

std::vector<ClutterGenerator::Footprint> CatalogueFootprints(const std::string& catalogue_path) {
  std::vector<ClutterGenerator::Footprint> footprints;
  for (const auto& [name, entry] : sim::LoadCatalogue(catalogue_path).entries) {
    const sim::Mesh mesh = sim::LoadMesh(entry.mesh_path);
    const Eigen::Vector3f lo = mesh.BoundsMin(), hi = mesh.BoundsMax();
    ClutterGenerator::Footprint footprint{name, 0.5 * (hi.x() - lo.x()), 0.5 * (hi.y() - lo.y())};
    for (const Eigen::Vector3f& p : mesh.positions) {
      if (p.z() < hi.z() - kTopBandM) continue;
      footprint.top_half_x_m = std::max(footprint.top_half_x_m, std::abs(double(p.x())));
      footprint.top_half_y_m = std::max(footprint.top_half_y_m, std::abs(double(p.y())));
    }
    footprints.push_back(footprint);
  }
  return footprints;
}

ClutterScene ClutterGenerator::Make(int index, int attempt) const {
  std::seed_seq seeds{params_.seed, static_cast<unsigned>(index), static_cast<unsigned>(attempt)};
  std::mt19937_64 rng(seeds);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  ClutterScene scene;
  scene.arrangement = params_.arrangements[index % params_.arrangements.size()];
  scene.world = base_;
  scene.world.seed = static_cast<unsigned>(rng() % 100000);
  sim::TableConfig table = base_.tables.front();
  table.size_m = {uniform(0.7, 1.2), uniform(0.6, 0.8), uniform(0.65, 0.8)};
  table.center_m = {base_.room.width_m / 2, base_.room.length_m / 2};
  table.yaw_rad = 0.0;
  scene.world.tables = {table};
  scene.base = DrawBase(scene.world, &rng);
  scene.aim_W = Eigen::Vector3d(table.center_m[0], table.center_m[1], table.size_m[2]);
  if (scene.arrangement == ClutterArrangement::kImageEdge) {
    // Half the RGB camera's 62 deg field of view, less a little: the table centre near the side.
    scene.pan_rad = (rng() % 2 ? 1.0 : -1.0) * uniform(20.0, 28.0) * kPi / 180.0;
  }

  const int wanted = std::uniform_int_distribution<int>(params_.min_objects, params_.max_objects)(rng);
  scene.world.objects.clear();
  std::vector<Placed> placed;
  const Eigen::Vector2d camera_xy(scene.base.x_m, scene.base.y_m);
  // The last object placed alone (always the last placed), which the next one pairs with
  // (touching, behind or on it); -1 when the next one stands alone. A first no second fits with after kMaxPairTries stays
  // alone (one at the table's far edge has no room behind it).
  int open_first = -1, pair_tries = 0;
  for (int attempt = 0; attempt < 40 * wanted && static_cast<int>(placed.size()) < wanted;
       ++attempt) {
    const Footprint& footprint = footprints_[rng() % footprints_.size()];
    Placed candidate{&footprint, Eigen::Vector2d::Zero(), uniform(-kPi, kPi)};
    if (open_first >= 0 && ++pair_tries > kMaxPairTries) open_first = -1;
    const Placed* first = open_first >= 0 ? &placed[open_first] : nullptr;
    if (first != nullptr && scene.arrangement == ClutterArrangement::kTouching) {
      // Side by side along the first's x axis, turned alike.
      candidate.yaw_rad = first->yaw_rad;
      const Eigen::Vector2d axis(std::cos(first->yaw_rad), std::sin(first->yaw_rad));
      const double side = rng() % 2 ? 1.0 : -1.0;
      candidate.xy = first->xy + side * (first->footprint->half_x_m + footprint.half_x_m +
                                         kTouchingGapM) * axis;
      candidate.partner = open_first;
    } else if (first != nullptr && scene.arrangement == ClutterArrangement::kOcclusion) {
      // Behind the first along the camera's line of sight, shifted sideways by up to half of it.
      const Eigen::Vector2d ray = (first->xy - camera_xy).normalized();
      const Eigen::Vector2d across(-ray.y(), ray.x());
      const double behind = first->footprint->Radius() + footprint.Radius() + uniform(0.005, 0.05);
      candidate.xy = first->xy + behind * ray +
                     uniform(-0.5, 0.5) * first->footprint->Radius() * across;
      candidate.partner = open_first;
    } else if (first != nullptr && scene.arrangement == ClutterArrangement::kStacked &&
               TopHoldsAnything(first->footprint->top_half_x_m, first->footprint->top_half_y_m)) {
      // On the first's top, its centre within a quarter of the top's half extents of the
      // first's, turned at random; the physics tells whether it stays (RenderClutterView draws
      // again when it does not).
      if (!TopHolds(first->footprint->top_half_x_m, first->footprint->top_half_y_m,
                    footprint.Radius())) {
        continue;
      }
      const double reach_x = kStackReach * first->footprint->top_half_x_m;
      const double reach_y = kStackReach * first->footprint->top_half_y_m;
      candidate.offset_m = Eigen::Vector2d(uniform(-reach_x, reach_x), uniform(-reach_y, reach_y));
      candidate.xy = first->xy + Eigen::Rotation2Dd(first->yaw_rad) * candidate.offset_m;
      candidate.partner = open_first;
      candidate.stacked = true;
    } else {
      candidate.xy = Eigen::Vector2d(table.center_m[0] + uniform(-0.5, 0.5) * table.size_m[0],
                                     table.center_m[1] + uniform(-0.5, 0.5) * table.size_m[1]);
    }
    if (!Fits(placed, candidate, table)) {
      // Drawn again; a pair's second is drawn again for the same first.
      continue;
    }
    // A second stands with its first; one placed alone (also a second whose first holds none
    // on top) is the next one's first.
    open_first = candidate.partner >= 0 ? -1 : static_cast<int>(placed.size());
    pair_tries = 0;
    placed.push_back(candidate);
  }
  for (std::size_t k = 0; k < placed.size(); ++k) {
    sim::ObjectConfig object;
    object.model = placed[k].footprint->model;
    object.name = object.model + "_" + std::to_string(k + 1);
    object.placement.table = table.name;
    if (placed[k].stacked) {
      const Placed& support = placed[placed[k].partner];
      object.placement.on_object = scene.world.objects[placed[k].partner].name;
      object.placement.on_offset_m = {placed[k].offset_m.x(), placed[k].offset_m.y()};
      object.placement.on_yaw_rad = placed[k].yaw_rad - support.yaw_rad;
    } else {
      object.placement.fixed_xy_m = std::array<double, 2>{placed[k].xy.x(), placed[k].xy.y()};
      object.placement.fixed_yaw_rad = placed[k].yaw_rad;
    }
    scene.world.objects.push_back(object);
  }
  return scene;
}

sim::SimFrame RenderClutterView(const ClutterGenerator& generator, int index,
                                const sim::TestBenchOptions& options, ClutterScene* scene,
                                double* tilt_rad) {
  // A drawn world the physics cannot settle (an object toppled or pushed into another) is drawn
  // again.
  ClutterScene drawn;
  std::unique_ptr<sim::TestBench> bench;
  for (int attempt = 0; !bench; ++attempt) {
    drawn = generator.Make(index, attempt);
    try {
      bench = std::make_unique<sim::TestBench>(drawn.world, options);
    } catch (const InputError&) {
      if (attempt >= kMaxRedraws) throw;
    }
  }
  const double tilt = TiltOnto(bench->robot(), drawn.base.ToTransform(), drawn.aim_W);
  sim::SimFrame frame = bench->Capture(drawn.base, drawn.pan_rad, tilt);
  if (scene != nullptr) *scene = std::move(drawn);
  if (tilt_rad != nullptr) *tilt_rad = tilt;
  return frame;
}

std::vector<ClutterView> EvaluateClutterSegmentation(const sim::WorldConfig& base,
                                                     const ClutterViewParams& params,
                                                     const recognition::FrontEndParams& front_end,
                                                     const ClutterViewSink& sink) {
  const ClutterSegmenter front = [&front_end](const recognition::OrganizedCloud& cloud,
                                              const std::optional<RigidTransform>& X_WC,
                                              const std::optional<CameraIntrinsics>& intrinsics) {
    return recognition::RunFrontEnd(cloud, X_WC, intrinsics, front_end);
  };
  return EvaluateClutterSegmentation(base, params, front, sink);
}

std::vector<ClutterView> EvaluateClutterSegmentation(const sim::WorldConfig& base,
                                                     const ClutterViewParams& params,
                                                     const ClutterSegmenter& segmenter,
                                                     const ClutterViewSink& sink) {
  const ClutterGenerator generator(base, params);
  recognition::SegmentationScoreParams score_params;
  score_params.min_object_pixels = params.min_object_pixels;
  sim::TestBenchOptions options;
  options.context = params.context;
  std::vector<ClutterView> views;
  for (int k = params.first_view; k < params.first_view + params.views; ++k) {
    ClutterScene scene;
    double tilt = 0.0;
    const sim::SimFrame frame = RenderClutterView(generator, k, options, &scene, &tilt);
    const recognition::OrganizedCloud cloud = recognition::CloudFromFrame(frame.frame);
    std::vector<int> truth(frame.labels.begin(), frame.labels.end());
    for (int i = 0; i < cloud.size(); ++i) {
      if (!cloud.IsValid(i)) truth[i] = 0;
    }
    const auto start = std::chrono::steady_clock::now();
    const std::vector<recognition::ContextSegments> contexts =
        segmenter(cloud, frame.frame.X_WC, frame.frame.rgb_intrinsics);
    const double front_end_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::vector<std::vector<int>> segments;
    for (const recognition::ContextSegments& context : contexts) {
      for (const recognition::ObjectSegment& segment : context.segments) {
        segments.push_back(segment.pixels);
      }
    }
    ClutterView view;
    view.index = k;
    view.arrangement = scene.arrangement;
    view.objects_placed = static_cast<int>(scene.world.objects.size());
    view.base = scene.base;
    view.pan_rad = scene.pan_rad;
    view.tilt_rad = tilt;
    view.score = recognition::ScoreSegmentation(truth, segments, score_params);
    view.front_end_ms = front_end_ms;
    for (const sim::ObjectConfig& object : scene.world.objects) {
      view.object_names.push_back(object.name);
    }
    if (sink) sink(scene, view, frame, truth, segments);
    views.push_back(view);
  }
  return views;
}

}  // namespace cogrec::training
