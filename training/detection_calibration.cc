#include "training/detection_calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>

#include "core/input_error.h"
#include "training/clutter_views.h"
#include "training/solo_views.h"
#include "recognition/cloud_io.h"
#include "recognition/recognizer.h"
#include "search/camera_model.h"
#include "sim/catalogue.h"
#include "sim/mesh.h"
#include "sim/test_bench.h"

namespace cogrec::training {
namespace {

constexpr int kNeighbourDraws = 10;

constexpr double kDegToRad = M_PI / 180.0;

std::string Number(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", x);
  return text;
}

std::string List(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + Number(values[i]);
  return out + "]";
}

bool StrictlyIncreasing(const std::vector<double>& v, double lo, double hi) {
  if (v.empty()) return false;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || v[i] < lo || v[i] > hi) return false;
    if (i > 0 && !(v[i] > v[i - 1])) return false;
  }
  return true;
}

// The settled target's mid-height point in W.
Eigen::Vector3d TargetMid(const sim::TestBench& bench, const Eigen::Vector3d& mid_O) {
  return bench.physics().objects().front().X_WO * mid_O;
}

// The base's distance from the target and the table height that put the camera, tilted by
// `angle_rad`, at `distance_m` from the target's mid-height; nullopt when out of reach.
struct Placement {
  double base_distance_m = 0.0;
  double table_height_m = 0.0;
};
std::optional<Placement> PlaceForBin(const sim::RobotModel& robot, const Eigen::Vector3d& p_WTarget,
                                     double mid_above_top_m, double distance_m, double angle_rad,
                                     const CalibrationParams& params) {
  const double tilt = -angle_rad;
  if (tilt < robot.tilt_min_rad() - 1e-4 || tilt > robot.tilt_max_rad() + 1e-4) return std::nullopt;
  const double clamped = std::clamp(tilt, robot.tilt_min_rad(), robot.tilt_max_rad());
  const double horizontal = distance_m * std::cos(angle_rad);
  // The camera sits ahead of the base: a few fixed-point steps find the base distance.
  double base_distance = horizontal;
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();
  for (int step = 0; step < 4; ++step) {
    const BasePose2d base{p_WTarget.x() + base_distance, p_WTarget.y(), M_PI};
    p_WC = robot.X_WRgb(base.ToTransform(), 0.0, clamped).translation();
    base_distance += horizontal - (p_WC.head<2>() - p_WTarget.head<2>()).norm();
  }
  if (!(base_distance > 0.0)) return std::nullopt;
  const double table_height = p_WC.z() - distance_m * std::sin(angle_rad) - mid_above_top_m;
  if (table_height < params.min_table_height_m || table_height > params.max_table_height_m) {
    return std::nullopt;
  }
  return Placement{base_distance, table_height};
}

// `solo` (the target alone at its table's centre) with `count` other catalogue objects, object
// n on the camera side of azimuth n's line of sight (azimuths as the calibration's looks are
// spread), just clear of the target and shifted sideways by 30 to 90 % of its radius, so that it
// hides part of the target from there.
sim::WorldConfig WithNeighbours(sim::WorldConfig solo,
                                const std::vector<ClutterGenerator::Footprint>& footprints,
                                double azimuth_0, int azimuths, int count, std::mt19937_64* rng) {
  const sim::ObjectConfig target = solo.objects.front();
  const auto own = std::find_if(footprints.begin(), footprints.end(),
                                [&](const auto& f) { return f.model == target.model; });
  const double target_radius = own != footprints.end() ? own->Radius() : 0.05;
  const Eigen::Vector2d centre((*target.placement.fixed_xy_m)[0], (*target.placement.fixed_xy_m)[1]);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int n = 0; n < count; ++n) {
    const ClutterGenerator::Footprint* other = nullptr;
    while (other == nullptr || other->model == target.model) {
      other = &footprints[(*rng)() % footprints.size()];
    }
    const double azimuth = azimuth_0 + 2.0 * M_PI * (n % azimuths) / azimuths;
    const Eigen::Vector2d toward(std::cos(azimuth), std::sin(azimuth));
    const Eigen::Vector2d across(-toward.y(), toward.x());
    const double side = unit(*rng) < 0.5 ? -1.0 : 1.0;
    const Eigen::Vector2d xy = centre +
                              (target_radius + other->Radius() + 0.01 + 0.03 * unit(*rng)) * toward +
                              side * (0.3 + 0.6 * unit(*rng)) * target_radius * across;
    sim::ObjectConfig object;
    object.model = other->model;
    object.name = other->model + "_neighbour_" + std::to_string(n + 1);
    object.placement.table = target.placement.table;
    object.placement.fixed_xy_m = std::array<double, 2>{xy.x(), xy.y()};
    object.placement.fixed_yaw_rad = 2.0 * M_PI * unit(*rng);
    solo.objects.push_back(object);
  }
  return solo;
}

}  // namespace

bool CalibrationParams::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = "CalibrationParams." + message;
    return false;
  };
  if (!StrictlyIncreasing(distance_bins_m, 1e-9, std::numeric_limits<double>::max())) {
    return fail("distance_bins_m: must be strictly increasing positive metres, got " +
                List(distance_bins_m));
  }
  if (!StrictlyIncreasing(angle_bins_deg, 0.0, 90.0)) {
    return fail("angle_bins_deg: must be strictly increasing degrees in [0, 90], got " +
                List(angle_bins_deg));
  }
  if (!StrictlyIncreasing(light_bins, 1e-9, 1.0)) {
    return fail("light_bins: must be strictly increasing numbers in (0, 1], got " +
                List(light_bins));
  }
  if (azimuths < 1) return fail("azimuths: must be at least 1, got " + std::to_string(azimuths));
  if (!(min_posterior >= 0.0 && min_posterior <= 1.0)) {
    return fail("min_posterior: must be in [0, 1], got " + Number(min_posterior));
  }
  if (!(min_table_height_m > 0.0 && max_table_height_m > min_table_height_m)) {
    return fail("min_table_height_m, max_table_height_m: must satisfy 0 < min < max, got " +
                Number(min_table_height_m) + ", " + Number(max_table_height_m));
  }
  if (neighbours < 0) return fail("neighbours: must be 0 or more, got " + std::to_string(neighbours));
  if (algorithm.empty()) return fail("algorithm: must name the recognition algorithm");
  return true;
}

search::DetectionModel CalibrateDetection(const sim::WorldConfig& base_world,
                                          const std::string& target,
                                          const recognition::ObjectModelSet& models,
                                          const CalibrationParams& params,
                                          CalibrationReport* report) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError(error);
  if (!models.IsValid(&error)) throw InputError("models: " + error);
  if (base_world.tables.empty()) {
    throw InputError(base_world.file + ": tables: calibration needs at least one table");
  }
  const sim::Catalogue catalogue = sim::LoadCatalogue(base_world.catalogue_path);
  const std::string mesh_path = catalogue.Get(target, "target").mesh_path;
  const std::vector<std::string> names = models.names();
  const auto truth = std::find(names.begin(), names.end(), target);
  if (truth == names.end()) throw InputError("models: no model of '" + target + "'");

  const auto start = std::chrono::steady_clock::now();
  CalibrationReport local;
  CalibrationReport& out = report ? *report : local;
  out = {};
  const recognition::Recognizer recognizer({}, models);
  const std::vector<ClutterGenerator::Footprint> footprints =
      CatalogueFootprints(base_world.catalogue_path);
  const sim::Mesh mesh = sim::LoadMesh(mesh_path);
  const Eigen::Vector3d mid_O = 0.5 * (mesh.BoundsMin() + mesh.BoundsMax()).cast<double>();

  // A probe bench at the world's own table height gives the camera's geometry and how far the
  // target's mid-height settles above the table top.
  sim::TestBenchOptions options;
  options.context = params.context;
  options.seed = params.seed;
  const double world_table_height = base_world.tables.front().size_m[2];
  std::optional<sim::RobotModel> robot;
  double mid_above_top = 0.0;
  Eigen::Vector3d p_WProbe = Eigen::Vector3d::Zero();
  {
    sim::TestBench probe(SoloWorld(base_world, target, 1.0, params.seed, world_table_height),
                         options);
    robot.emplace(probe.robot());
    p_WProbe = TargetMid(probe, mid_O);
    mid_above_top = p_WProbe.z() - world_table_height;
  }

  const std::size_t nd = params.distance_bins_m.size(), na = params.angle_bins_deg.size(),
                    nl = params.light_bins.size();
  out.bins.resize(nd * na * nl);
  for (std::size_t i = 0; i < nd; ++i) {
    for (std::size_t j = 0; j < na; ++j) {
      const double distance = params.distance_bins_m[i];
      const double angle = params.angle_bins_deg[j] * kDegToRad;
      const std::optional<Placement> place =
          PlaceForBin(*robot, p_WProbe, mid_above_top, distance, angle, params);
      for (std::size_t k = 0; k < nl; ++k) {
        CalibrationBin& bin = out.bins[(i * na + j) * nl + k];
        bin.distance_m = distance;
        bin.angle_deg = params.angle_bins_deg[j];
        bin.light = params.light_bins[k];
        if (!place) continue;
        bin.table_height_m = place->table_height_m;
        const sim::WorldConfig solo =
            SoloWorld(base_world, target, params.light_bins[k], params.seed, place->table_height_m);
        // Azimuth 0 points at the robot's start, as in training.
        const Eigen::Vector2d centre((*solo.objects.front().placement.fixed_xy_m)[0],
                                     (*solo.objects.front().placement.fixed_xy_m)[1]);
        const double azimuth_0 = std::atan2(base_world.robot.start_y_m - centre.y(),
                                            base_world.robot.start_x_m - centre.x());
        auto look_from_every_azimuth = [&](sim::TestBench& bench) {
          const Eigen::Vector3d p_WTarget = TargetMid(bench, mid_O);
          for (int a = 0; a < params.azimuths; ++a) {
            const double azimuth = azimuth_0 + 2.0 * M_PI * a / params.azimuths;
            const BasePose2d base{p_WTarget.x() + place->base_distance_m * std::cos(azimuth),
                                  p_WTarget.y() + place->base_distance_m * std::sin(azimuth),
                                  azimuth + M_PI};
            if (bench.physics().BaseCollides(base)) continue;
            // Aim at the settled target.
            const sim::SimFrame frame =
                bench.Capture(base, 0.0, TiltOnto(*robot, base.ToTransform(), p_WTarget, -angle));
            const Eigen::Vector3d p_WC = frame.frame.X_WC.translation();
            const recognition::OrganizedCloud cloud = recognition::CloudFromFrame(frame.frame);
            const recognition::RecognitionResult result =
                recognizer.Recognize(cloud, frame.frame.X_WC, frame.frame.rgb_intrinsics);
            const recognition::RecognizedObject* matched = MatchSoloObject(result, frame.labels);
            ++bin.rendered;
            bin.mean_distance_m += (p_WTarget - p_WC).norm();
            bin.mean_angle_deg += search::ViewingAngleRad(p_WC, p_WTarget) / kDegToRad;
            if (matched == nullptr) continue;
            if (matched->posteriors[truth - names.begin()] >= params.min_posterior) ++bin.detected;
          }
        };
        sim::TestBench alone(solo, options);
        look_from_every_azimuth(alone);
        if (params.neighbours > 0) {
          // Neighbours the physics cannot settle (one toppled or pushed into another) are drawn
          // again, up to kNeighbourDraws times; the bin then has its looks alone only.
          std::mt19937_64 rng(params.seed * 7919u + static_cast<unsigned>((i * na + j) * nl + k));
          for (int draw = 0; draw < kNeighbourDraws; ++draw) {
            std::unique_ptr<sim::TestBench> cluttered;
            try {
              cluttered = std::make_unique<sim::TestBench>(
                  WithNeighbours(solo, footprints, azimuth_0, params.azimuths, params.neighbours,
                                 &rng),
                  options);
            } catch (const InputError&) {
              continue;
            }
            look_from_every_azimuth(*cluttered);
            break;
          }
        }
        if (bin.rendered > 0) {
          bin.mean_distance_m /= bin.rendered;
          bin.mean_angle_deg /= bin.rendered;
          bin.rate = static_cast<double>(bin.detected) / bin.rendered;
        }
      }
    }
  }

  // Bins no look reached take the nearest measured bin (metres, radians and light as they are).
  std::vector<CalibrationBin> measured;
  for (const CalibrationBin& bin : out.bins) {
    if (bin.rendered > 0) measured.push_back(bin);
  }
  if (measured.empty()) {
    throw InputError("calibration: no bin could be rendered (every base pose collides or no "
                     "table height reaches the bins)");
  }
  std::vector<double> rate;
  for (CalibrationBin& bin : out.bins) {
    if (bin.rendered == 0) {
      double best = std::numeric_limits<double>::infinity();
      for (const CalibrationBin& m : measured) {
        const double dd = bin.distance_m - m.distance_m;
        const double da = (bin.angle_deg - m.angle_deg) * kDegToRad;
        const double dl = bin.light - m.light;
        const double d2 = dd * dd + da * da + dl * dl;
        if (d2 < best) {
          best = d2;
          bin.rate = m.rate;
        }
      }
      bin.filled_from_nearest = true;
    }
    rate.push_back(bin.rate);
  }
  std::vector<double> angle_rad = params.angle_bins_deg;
  for (double& a : angle_rad) a *= kDegToRad;
  out.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return search::DetectionModel(params.distance_bins_m, angle_rad, params.light_bins,
                                search::DetectionModel::Interpolation::kTrilinear,
                                {{params.algorithm, std::move(rate)}}, true);
}

std::string DetectionTableYaml(const search::DetectionModel& model, const std::string& source,
                               const std::vector<std::string>& header) {
  std::ostringstream text;
  for (const std::string& line : header) text << "# " << line << "\n";
  std::vector<double> angle_deg = model.angle_bins_rad();
  for (double& a : angle_deg) a /= kDegToRad;
  text << "format: cogrec_detection_table_v1\n"
       << "calibrated: " << (model.calibrated() ? "true" : "false") << "\n"
       << "source: \"" << source << "\"\n"
       << "interpolation: trilinear\n"
       << "distance_bins_m: " << List(model.distance_bins_m()) << "\n"
       << "angle_bins_deg: " << List(angle_deg) << "\n"
       << "light_bins: " << List(model.light_bins()) << "\n"
       << "algorithms:\n";
  const std::vector<std::string> algorithms = model.Algorithms();
  for (std::size_t a = 0; a < algorithms.size(); ++a) {
    text << "  - name: " << algorithms[a] << "\n"
         << "    # detection_rate[distance][angle][light]\n"
         << "    detection_rate:\n";
    for (double distance : model.distance_bins_m()) {
      text << "      - [";
      for (std::size_t j = 0; j < model.angle_bins_rad().size(); ++j) {
        text << (j ? ", " : "") << "[";
        for (std::size_t k = 0; k < model.light_bins().size(); ++k) {
          // At a bin centre the lookup returns that bin's own rate.
          const double r = model.Rate(static_cast<int>(a), distance, model.angle_bins_rad()[j],
                                      model.light_bins()[k]);
          char cell[32];
          std::snprintf(cell, sizeof(cell), "%.4g", r);
          text << (k ? ", " : "") << cell;
        }
        text << "]";
      }
      text << "]  # " << Number(distance) << " m\n";
    }
  }
  return text.str();
}

}  // namespace cogrec::training
