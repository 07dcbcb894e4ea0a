#include "study/world_generator.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "core/input_error.h"
#include "sim/catalogue.h"
#include "training/clutter_views.h"

namespace cogrec::study {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Gaps between the rectangles around objects' mesh bounds [m]: objects that stand apart, a
// touching pair, an occluder and the target it hides.
constexpr double kApartGapM = 0.03;
constexpr double kTouchingGapM = 0.002;
constexpr double kOccluderGapM = 0.01;
// Objects keep this far inside the table's edge [m].
constexpr double kEdgeMarginM = 0.02;
// Tables keep this far from the walls, and the robot's start this far from the tables [m].
constexpr double kWallGapM = 0.05;
constexpr double kStartClearanceM = 0.4;
// The robot's start in a corner: this far from both walls [m].
constexpr double kCornerInsetM = 0.4;
constexpr int kTableTries = 200;
constexpr int kPlacementTriesPerObject = 40;

// An object's footprint on the table: the rectangle around its mesh's xy bounds.
struct Rect {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double half_x = 0.0, half_y = 0.0, yaw = 0.0;
};

// Whether two rectangles are at least `gap` apart (separating axes of both, the first grown by
// the gap).
bool Separated(const Rect& a, const Rect& b, double gap) {
  const Eigen::Vector2d axes[4] = {{std::cos(a.yaw), std::sin(a.yaw)},
                                   {-std::sin(a.yaw), std::cos(a.yaw)},
                                   {std::cos(b.yaw), std::sin(b.yaw)},
                                   {-std::sin(b.yaw), std::cos(b.yaw)}};
  const Eigen::Vector2d d = b.centre - a.centre;
  for (const Eigen::Vector2d& n : axes) {
    auto extent = [&](const Rect& r) {
      return r.half_x * std::abs(std::cos(r.yaw) * n.x() + std::sin(r.yaw) * n.y()) +
             r.half_y * std::abs(-std::sin(r.yaw) * n.x() + std::cos(r.yaw) * n.y());
    };
    if (std::abs(d.dot(n)) >= extent(a) + extent(b) + gap) return true;
  }
  return false;
}

bool InsideTable(const Rect& r, const sim::TableConfig& table) {
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      const Eigen::Vector2d corner =
          r.centre + sx * r.half_x * Eigen::Vector2d(std::cos(r.yaw), std::sin(r.yaw)) +
          sy * r.half_y * Eigen::Vector2d(-std::sin(r.yaw), std::cos(r.yaw));
      const std::array<double, 2> p = sim::InTableFrame(table, corner.x(), corner.y());
      if (std::abs(p[0]) > table.size_m[0] / 2 - kEdgeMarginM ||
          std::abs(p[1]) > table.size_m[1] / 2 - kEdgeMarginM) {
        return false;
      }
    }
  }
  return true;
}

// Distance from a floor point to an axis-aligned table's rectangle (0 inside).
double DistanceToTable(const Eigen::Vector2d& xy, const sim::TableConfig& t) {
  const double dx = std::max(0.0, std::abs(xy.x() - t.center_m[0]) - t.size_m[0] / 2);
  const double dy = std::max(0.0, std::abs(xy.y() - t.center_m[1]) - t.size_m[1] / 2);
  return std::hypot(dx, dy);
}

// The free floor between two axis-aligned tables along the axis they are farthest apart on.
double GapBetween(const sim::TableConfig& a, const sim::TableConfig& b) {
  const double gx = std::abs(a.center_m[0] - b.center_m[0]) - (a.size_m[0] + b.size_m[0]) / 2;
  const double gy = std::abs(a.center_m[1] - b.center_m[1]) - (a.size_m[1] + b.size_m[1]) / 2;
  return std::max(gx, gy);
}

class Draw {
 public:
  Draw(std::uint32_t seed, int attempt) {
    std::seed_seq seeds{seed, static_cast<std::uint32_t>(attempt)};
    rng_.seed(seeds);
  }
  double Uniform(double lo, double hi) {
    return lo == hi ? lo : std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  double Uniform(const Range& i) { return Uniform(i.lo, i.hi); }
  int Count(const Range& i) {
    return std::uniform_int_distribution<int>(static_cast<int>(i.lo), static_cast<int>(i.hi))(rng_);
  }
  template <typename T>
  const T& Pick(const std::vector<T>& items) {
    return items[std::uniform_int_distribution<std::size_t>(0, items.size() - 1)(rng_)];
  }

 private:
  std::mt19937_64 rng_;
};

Range ReadInterval(const YamlReader& reader, const std::string& key, const Range& fallback,
                      bool whole) {
  if (!reader.Has(key)) return fallback;
  const std::vector<double> v = reader.Numbers(key, 2);
  if (v[0] < 0.0 || v[1] < v[0]) {
    reader.Fail(key, "must be [lo, hi] with 0 <= lo <= hi, got [" + std::to_string(v[0]) + ", " +
                         std::to_string(v[1]) + "]");
  }
  if (whole && (v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]))) {
    reader.Fail(key, "must be two whole numbers [min, max]");
  }
  return {v[0], v[1]};
}

const char* ToString(OccluderPlacement p) {
  switch (p) {
    case OccluderPlacement::kNone: return "none";
    case OccluderPlacement::kBetweenTargetAndStart: return "between_target_and_start";
    case OccluderPlacement::kAroundTarget: return "around_target";
  }
  return "";
}
const char* ToString(RobotStart s) {
  switch (s) {
    case RobotStart::kCorner: return "corner";
    case RobotStart::kAnyCorner: return "any_corner";
    case RobotStart::kRandom: return "random";
  }
  return "";
}

template <typename E>
E ReadChoice(const YamlReader& reader, const std::string& key, std::initializer_list<E> values,
             E fallback) {
  std::vector<std::string> names;
  for (E v : values) names.push_back(ToString(v));
  const std::string name = reader.Choice(key, names, ToString(fallback));
  for (E v : values) {
    if (name == ToString(v)) return v;
  }
  return fallback;
}

}  // namespace

WorldDistribution ReadWorldDistribution(const YamlReader& reader,
                                        const WorldDistribution& defaults) {
  WorldDistribution d = defaults;
  if (reader.Has("base")) d.base_world = reader.ExistingPath("base");
  const YamlReader tables = reader.OptionalMap("tables");
  d.table_count = ReadInterval(tables, "count", d.table_count, /*whole=*/true);
  if (d.table_count.lo < 1 || d.table_count.hi > 3) {
    tables.Fail("count", "must lie within [1, 3] (the room holds 1 to 3 tables)");
  }
  d.table_x_m = ReadInterval(tables, "x_m", d.table_x_m, false);
  d.table_y_m = ReadInterval(tables, "y_m", d.table_y_m, false);
  d.table_height_m = ReadInterval(tables, "height_m", d.table_height_m, false);
  for (const auto& [key, i] : {std::pair{"x_m", d.table_x_m}, {"y_m", d.table_y_m},
                               {"height_m", d.table_height_m}}) {
    if (i.lo < 0.2 || i.hi > 1.5) tables.Fail(key, "must lie within [0.2, 1.5] m");
  }
  d.centred = tables.Bool("centred", d.centred);
  d.table_gap_m = tables.PositiveNumber("gap_m", d.table_gap_m);
  tables.Finish();

  const YamlReader clutter = reader.OptionalMap("clutter");
  d.clutter_count = ReadInterval(clutter, "count", d.clutter_count, /*whole=*/true);
  if (d.clutter_count.hi > 30) clutter.Fail("count", "must be at most 30 objects a table");
  d.clutter_models = clutter.StringList("models", d.clutter_models);
  if (clutter.Has("placement")) {
    d.clutter_placements.clear();
    for (const std::string& name : clutter.StringList("placement", {})) {
      if (name == "apart") {
        d.clutter_placements.push_back(ClutterPlacement::kApart);
      } else if (name == "touching") {
        d.clutter_placements.push_back(ClutterPlacement::kTouching);
      } else if (name == "stacked") {
        d.clutter_placements.push_back(ClutterPlacement::kStacked);
      } else {
        clutter.Fail("placement",
                     "unknown placement '" + name + "' (valid: apart, touching, stacked)");
      }
    }
  }
  clutter.Finish();

  const YamlReader occluders = reader.OptionalMap("occluders");
  d.occluder_count = ReadInterval(occluders, "count", d.occluder_count, /*whole=*/true);
  if (d.occluder_count.hi > 4) occluders.Fail("count", "must be at most 4 occluders");
  d.occluder_models = occluders.StringList("models", d.occluder_models);
  d.occluders = ReadChoice(occluders, "where",
                           {OccluderPlacement::kNone, OccluderPlacement::kBetweenTargetAndStart,
                            OccluderPlacement::kAroundTarget},
                           d.occluders);
  occluders.Finish();

  d.light_scale = ReadInterval(reader, "light_scale", d.light_scale, false);
  if (d.light_scale.hi > 4.0) reader.Fail("light_scale", "must lie within [0, 4]");
  d.start = ReadChoice(reader, "robot_start",
                       {RobotStart::kCorner, RobotStart::kAnyCorner, RobotStart::kRandom},
                       d.start);
  reader.Finish();
  if (d.base_world.empty()) reader.Fail("base", "is required: the world whose room, lights, "
                                                "robot and Kinect the generated worlds keep");
  return d;
}

WorldGenerator::WorldGenerator(WorldDistribution distribution, std::string target,
                               FootprintCache* footprints)
    : distribution_(std::move(distribution)), target_(std::move(target)) {
  base_ = sim::LoadWorldConfig(distribution_.base_world);
  if (base_.tables.empty()) {
    throw InputError(base_.file + ": tables: the world generator takes the table colour and "
                                  "thickness from the first table; list one");
  }
  const sim::Catalogue catalogue = sim::LoadCatalogue(base_.catalogue_path);
  const sim::CatalogueEntry& target_entry = catalogue.Get(target_, "targets");
  if (target_entry.role != sim::CatalogueEntry::Role::kTarget ||
      std::find(target_entry.found_on.begin(), target_entry.found_on.end(), "table") ==
          target_entry.found_on.end()) {
    throw InputError("targets: '" + target_ + "' is not a catalogue target found on tables");
  }
  for (const std::string& name : distribution_.clutter_models) catalogue.Get(name, "clutter.models");
  for (const std::string& name : distribution_.occluder_models) {
    catalogue.Get(name, "occluders.models");
  }
  FootprintCache local;
  FootprintCache& cache = footprints ? *footprints : local;
  auto cached = cache.find(base_.catalogue_path);
  if (cached == cache.end()) {
    std::vector<ModelFootprint> measured;
    for (const auto& f : training::CatalogueFootprints(base_.catalogue_path)) {
      measured.push_back({f.model, f.half_x_m, f.half_y_m, f.top_half_x_m, f.top_half_y_m});
    }
    cached = cache.emplace(base_.catalogue_path, std::move(measured)).first;
  }
  for (const ModelFootprint& f : cached->second) {
    const sim::CatalogueEntry& entry = catalogue.entries.at(f.model);
    const bool occluder = entry.role == sim::CatalogueEntry::Role::kOccluder;
    auto listed = [&](const std::vector<std::string>& names) {
      return std::find(names.begin(), names.end(), f.model) != names.end();
    };
    if (f.model == target_) target_footprint_ = f;
    if (f.model != target_ && (distribution_.clutter_models.empty() ? !occluder
                                                                    : listed(distribution_.clutter_models))) {
      clutter_.push_back(f);
    }
    if (distribution_.occluder_models.empty() ? occluder : listed(distribution_.occluder_models)) {
      occluders_.push_back(f);
    }
  }
  if (distribution_.clutter_count.hi > 0 && clutter_.empty()) {
    throw InputError("clutter.models: no model left to draw clutter from");
  }
  if (distribution_.occluder_count.hi > 0 && occluders_.empty()) {
    throw InputError("occluders.models: no occluder model to draw from");
  }
}

namespace {

// What is already on a table: the rectangles of its objects.
struct TableTop {
  const sim::TableConfig* table;
  std::vector<Rect> rects;
  // Index of the last object that stands alone and may get a touching or stacked partner, or
  // -1; and that object's index in the world and its footprint.
  int unpaired = -1;
  int unpaired_object = -1;
  const WorldGenerator::Footprint* unpaired_footprint = nullptr;

  // Adds `r` when it stands inside the table and `gap` from every object (`partner_gap` from
  // `partner`).
  bool TryAdd(const Rect& r, double gap, int partner = -1, double partner_gap = 0.0) {
    if (!InsideTable(r, *table)) return false;
    for (int k = 0; k < static_cast<int>(rects.size()); ++k) {
      if (!Separated(rects[k], r, k == partner ? partner_gap : gap)) return false;
    }
    rects.push_back(r);
    return true;
  }
};

Rect RectOf(const WorldGenerator::Footprint& f, const Eigen::Vector2d& xy, double yaw) {
  return {xy, f.half_x_m, f.half_y_m, yaw};
}

Eigen::Vector2d RandomSpot(const sim::TableConfig& t, Draw* draw) {
  return {t.center_m[0] + draw->Uniform(-0.5, 0.5) * t.size_m[0],
          t.center_m[1] + draw->Uniform(-0.5, 0.5) * t.size_m[1]};
}

sim::ObjectConfig Placed(const std::string& name, const std::string& model,
                         const sim::TableConfig& table, const Rect& r) {
  sim::ObjectConfig object;
  object.name = name;
  object.model = model;
  object.placement.table = table.name;
  object.placement.fixed_xy_m = std::array<double, 2>{r.centre.x(), r.centre.y()};
  object.placement.fixed_yaw_rad = r.yaw;
  return object;
}

// The target at a random spot of `top` and up to `count` occluders where `where` says; the
// objects placed, the target first (none when the target does not fit).
std::vector<sim::ObjectConfig> PlaceTargetGroup(
    const std::string& target_model, const WorldGenerator::Footprint& target_footprint,
    const std::vector<WorldGenerator::Footprint>& occluder_footprints, OccluderPlacement where,
    int count, const Eigen::Vector2d& start, TableTop* top, Draw* draw) {
  std::vector<sim::ObjectConfig> objects;
  const Rect target =
      RectOf(target_footprint, RandomSpot(*top->table, draw), draw->Uniform(-kPi, kPi));
  if (!top->TryAdd(target, kApartGapM)) return objects;
  objects.push_back(Placed(target_model, target_model, *top->table, target));
  const double target_radius = std::hypot(target.half_x, target.half_y);
  const Eigen::Vector2d toward_start = (start - target.centre).normalized();
  for (int i = 0; i < count; ++i) {
    for (int tries = 0; tries < kPlacementTriesPerObject; ++tries) {
      const WorldGenerator::Footprint& f = draw->Pick(occluder_footprints);
      Eigen::Vector2d u = toward_start;
      double lateral = draw->Uniform(-0.5, 0.5) * target_radius;
      if (where == OccluderPlacement::kAroundTarget) {
        const double bearing = draw->Uniform(-kPi, kPi);
        u = Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
      } else if (i > 0) {
        // Further occluders in front fan out sideways, alternately left and right.
        lateral += ((i % 2) ? 1.0 : -1.0) * ((i + 1) / 2) * (2 * f.half_x_m + kApartGapM);
      }
      const Eigen::Vector2d across(-u.y(), u.x());
      const double along = target_radius + f.half_y_m + draw->Uniform(kOccluderGapM, 0.04);
      // Face-on to the line it blocks: the broad side (x) across it.
      const Rect r = RectOf(f, target.centre + along * u + lateral * across,
                            std::atan2(u.y(), u.x()) - kPi / 2);
      if (top->TryAdd(r, kApartGapM, /*partner=*/0, kOccluderGapM)) {
        objects.push_back(Placed("occluder_" + std::to_string(i + 1) + "_" + f.model, f.model,
                                 *top->table, r));
        break;
      }
    }
  }
  return objects;
}

}  // namespace

GeneratedWorld WorldGenerator::Make(std::uint32_t seed, int attempt) const {
  const WorldDistribution& d = distribution_;
  Draw draw(seed, attempt);
  GeneratedWorld out;
  sim::WorldConfig& w = out.world;
  w = base_;
  w.seed = seed;
  w.objects.clear();
  w.tables.clear();
  const double width = w.room.width_m, length = w.room.length_m;

  // The start in a corner is known before the tables, which keep clear of it.
  std::optional<Eigen::Vector2d> start;
  if (d.start != RobotStart::kRandom) {
    int corner = d.start == RobotStart::kAnyCorner ? draw.Count({0, 3}) : 0;
    start = Eigen::Vector2d(corner % 2 ? width - kCornerInsetM : kCornerInsetM,
                            corner / 2 ? length - kCornerInsetM : kCornerInsetM);
  }

  const int tables = draw.Count(d.table_count);
  for (int k = 0; k < tables; ++k) {
    for (int tries = 0; tries < kTableTries; ++tries) {
      sim::TableConfig t = base_.tables.front();
      t.name = "table_" + std::to_string(k + 1);
      t.yaw_rad = 0.0;
      t.size_m = {draw.Uniform(d.table_x_m), draw.Uniform(d.table_y_m),
                  draw.Uniform(d.table_height_m)};
      if (k == 0 && d.centred) {
        t.center_m = {width / 2, length / 2};
      } else {
        const double mx = t.size_m[0] / 2 + kWallGapM, my = t.size_m[1] / 2 + kWallGapM;
        if (2 * mx >= width || 2 * my >= length) continue;
        t.center_m = {draw.Uniform(mx, width - mx), draw.Uniform(my, length - my)};
      }
      bool fits = !start || DistanceToTable(*start, t) >= kStartClearanceM;
      for (const sim::TableConfig& other : w.tables) {
        fits = fits && GapBetween(t, other) >= d.table_gap_m;
      }
      if (fits) {
        w.tables.push_back(t);
        break;
      }
    }
  }
  if (w.tables.empty()) {
    throw InputError("tables: no table of the drawn size fits the room away from the robot's "
                     "start; make them smaller");
  }

  while (!start) {
    const Eigen::Vector2d xy(draw.Uniform(kCornerInsetM, width - kCornerInsetM),
                             draw.Uniform(kCornerInsetM, length - kCornerInsetM));
    bool clear = true;
    for (const sim::TableConfig& t : w.tables) clear = clear && DistanceToTable(xy, t) >= kStartClearanceM;
    if (clear) start = xy;
  }
  // Facing the nearest table.
  const sim::TableConfig* facing = &w.tables.front();
  for (const sim::TableConfig& t : w.tables) {
    if (DistanceToTable(*start, t) < DistanceToTable(*start, *facing)) facing = &t;
  }
  w.robot.start_x_m = start->x();
  w.robot.start_y_m = start->y();
  w.robot.start_yaw_rad = std::atan2(facing->center_m[1] - start->y(), facing->center_m[0] - start->x());
  w.robot.start_pan_rad = 0.0;

  std::vector<TableTop> tops;
  for (const sim::TableConfig& t : w.tables) tops.push_back({&t, {}, -1});
  const int target_table = draw.Count({0, static_cast<double>(w.tables.size() - 1)});
  TableTop& top = tops[target_table];
  out.target_table = top.table->name;

  // The target with its occluders, then everyone's clutter.
  const int occluders = d.occluders == OccluderPlacement::kNone ? 0 : draw.Count(d.occluder_count);
  std::vector<sim::ObjectConfig> group;
  for (int tries = 0; tries < kPlacementTriesPerObject; ++tries) {
    TableTop trial = top;
    std::vector<sim::ObjectConfig> objects = PlaceTargetGroup(
        target_, target_footprint_, occluders_, d.occluders, occluders, *start, &trial, &draw);
    if (objects.size() > group.size()) {
      group = std::move(objects);
      top = std::move(trial);
    }
    if (static_cast<int>(group.size()) == 1 + occluders) break;
  }
  if (group.empty()) throw InputError("tables: the target does not fit on " + top.table->name);
  out.occluders = static_cast<int>(group.size()) - 1;
  w.objects = std::move(group);

  for (TableTop& t : tops) {
    const int wanted = draw.Count(d.clutter_count);
    int placed_here = 0;
    for (int tries = 0; tries < kPlacementTriesPerObject * wanted && placed_here < wanted; ++tries) {
      const Footprint& f = draw.Pick(clutter_);
      const std::string name = f.model + "_" + std::to_string(w.objects.size() + 1);
      const ClutterPlacement how = draw.Pick(d.clutter_placements);
      const bool touching = how == ClutterPlacement::kTouching && t.unpaired >= 0;
      if (how == ClutterPlacement::kStacked && t.unpaired >= 0 &&
          training::TopHoldsAnything(t.unpaired_footprint->top_half_x_m,
                                     t.unpaired_footprint->top_half_y_m)) {
        // On the partner's top; it takes no room of the table's (the physics checks that it
        // stays and touches nothing else).
        const Footprint& support = *t.unpaired_footprint;
        if (!training::TopHolds(support.top_half_x_m, support.top_half_y_m,
                                std::hypot(f.half_x_m, f.half_y_m))) {
          continue;
        }
        sim::ObjectConfig object;
        object.name = name;
        object.model = f.model;
        object.placement.table = t.table->name;
        object.placement.on_object = w.objects[t.unpaired_object].name;
        object.placement.on_offset_m = {
            draw.Uniform(-1, 1) * training::kStackReach * support.top_half_x_m,
            draw.Uniform(-1, 1) * training::kStackReach * support.top_half_y_m};
        object.placement.on_yaw_rad = draw.Uniform(-kPi, kPi);
        w.objects.push_back(object);
        t.unpaired = -1;
        ++placed_here;
        ++out.clutter;
        continue;
      }
      Rect r;
      if (touching) {
        // Side by side along the partner's x axis, turned alike.
        const Rect& partner = t.rects[t.unpaired];
        const Eigen::Vector2d axis(std::cos(partner.yaw), std::sin(partner.yaw));
        const double side = draw.Uniform(0, 1) < 0.5 ? -1.0 : 1.0;
        r = RectOf(f, partner.centre + side * (partner.half_x + f.half_x_m + kTouchingGapM) * axis,
                   partner.yaw);
      } else {
        r = RectOf(f, RandomSpot(*t.table, &draw), draw.Uniform(-kPi, kPi));
      }
      const int index = static_cast<int>(t.rects.size());
      if (!t.TryAdd(r, kApartGapM, touching ? t.unpaired : -1, kTouchingGapM / 2)) continue;
      t.unpaired = touching ? -1 : index;
      t.unpaired_object = static_cast<int>(w.objects.size());
      t.unpaired_footprint = &f;
      w.objects.push_back(Placed(name, f.model, *t.table, r));
      ++placed_here;
      ++out.clutter;
    }
  }

  out.light_scale = draw.Uniform(d.light_scale);
  w.ambient *= out.light_scale;
  for (sim::LightConfig& light : w.lights) light.intensity *= out.light_scale;
  return out;
}

}  // namespace cogrec::study
